#!/usr/bin/env bash
# Regenerates the reproduction study: docs/data/ (every `iaca sweep` as JSON, and
# the random layouts it runs on), then docs/reproduction.md and docs/figures/*.png
# from them with `iaca study report` (which also runs the paper's protocol: 20 blocks of
# 100 runs at each turn limit). Release build; about 6.5 minutes on 2 cores.
#
#   docs/reproduce.sh            # from anywhere in the repository
#
# Table 1: 1000 runs per algorithm and turn limit. Sensitivity (w, Q, α) and the
# random layouts: 400 runs per algorithm and point. Run k of a point uses seed 1 + k.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo build --release --quiet --bin iaca
iaca=target/release/iaca
data=docs/data
rm -rf "$data"
mkdir -p "$data/layouts"

turns=aircraft.max_turn_deg=45,90,135
start=$(date +%s)
sweep() { # OUT SCENARIO ARGS...: one sweep, its table to the log only
  local out=$1 scenario=$2
  shift 2
  echo "sweep $scenario $* -> $out" >&2
  "$iaca" sweep "$scenario" "$@" --seed 1 --json "$data/$out" >/dev/null
}

"$iaca" study layouts "$data/layouts" --count 8 --seed 1 >/dev/null
for stat in best last; do
  sweep "table1-$stat.json" scenarios/paper.toml --vary "$turns" \
    --algorithms former-iaca,iaca,aca --runs 1000 --statistic "$stat"
  sweep "sensitivity-w-$stat.json" scenarios/paper.toml --vary colony.w=0.1,0.3,0.5,0.7,0.9 \
    --vary "$turns" --algorithms former-iaca,iaca --runs 400 --statistic "$stat"
  sweep "sensitivity-q-$stat.json" scenarios/paper.toml --vary colony.q=0.06,15,60,120,240,480 \
    --vary "$turns" --algorithms former-iaca,iaca --runs 400 --statistic "$stat"
  sweep "sensitivity-alpha-$stat.json" scenarios/paper.toml --vary colony.alpha=0,1,2.5,4 \
    --vary "$turns" --algorithms former-iaca,iaca --runs 400 --statistic "$stat"
  for layout in "$data"/layouts/random-*.toml; do
    name=$(basename "$layout" .toml)
    sweep "layout-$name-$stat.json" "$layout" --vary "$turns" \
      --algorithms former-iaca,iaca --runs 400 --statistic "$stat"
  done
done
seconds=$(( $(date +%s) - start ))

"$iaca" study report "$data" --out docs --sweep-seconds "$seconds"
echo "sweeps: ${seconds} s; total: $(( $(date +%s) - start )) s" >&2

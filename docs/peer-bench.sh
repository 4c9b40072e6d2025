#!/usr/bin/env bash
# peer-bench.sh — whole-process wall time of the peer's ACO benchmark
# (Harshith0308/parallel-aco-pathfinding, branch research-paper, paper/bench/aco_bench)
# against `iaca compare`, on the same world, one thread each, 20 runs per invocation.
#
# Usage:
#   PEER_BIN=/path/to/aco_bench [IACA_BIN=target/release/iaca] [SCENARIO=scenarios/peer-discs.toml] \
#     bash peer-bench.sh [N]
#
# Environment (all optional except PEER_BIN):
#   PEER_BIN   the peer binary, built beforehand by the user (bash paper/bench/build.sh);
#              this script neither downloads nor builds it.
#   IACA_BIN   our binary (default: target/release/iaca).
#   SCENARIO   our scenario of the same world (default: scenarios/peer-discs.toml).
#   PEER_GRID  the peer's --grid file; default: written by this script (awk) from the six discs.
#   N          pairs to time (default 11; the first argument overrides it).
#   WARMUP     untimed pairs before the timed ones (default 1).
#   RUNS       runs per invocation (default 20).
#   CPU        if set, both processes are pinned to this CPU with taskset.
#
# Each pair runs both invocations back to back; the order alternates from pair
# to pair (peer first, then iaca first, ...) so slow drift hits both equally.
# Wall time is taken with bash's $EPOCHREALTIME (microseconds, no fork) around
# the whole process. Prints every pair, the median (and min/max) of each, and
# the median of the per-pair ratios peer/iaca. Needs bash >= 5 and awk only.
set -euo pipefail

N="${1:-${N:-11}}"
WARMUP="${WARMUP:-1}"
RUNS="${RUNS:-20}"
IACA_BIN="${IACA_BIN:-target/release/iaca}"
SCENARIO="${SCENARIO:-scenarios/peer-discs.toml}"

die() { echo "peer-bench: $*" >&2; exit 1; }
[[ -n "${PEER_BIN:-}" ]] || die "set PEER_BIN to the peer's aco_bench binary (build it first with its build.sh)"
[[ -x "$PEER_BIN" ]] || die "PEER_BIN=$PEER_BIN is not an executable file"
[[ -x "$IACA_BIN" ]] || die "IACA_BIN=$IACA_BIN is not an executable file"
[[ -f "$SCENARIO" ]] || die "SCENARIO=$SCENARIO not found"
[[ "$N" =~ ^[1-9][0-9]*$ ]] || die "N must be a positive integer, got '$N'"
[[ "$WARMUP" =~ ^[0-9]+$ ]] || die "WARMUP must be a non-negative integer"
[[ -n "${EPOCHREALTIME:-}" ]] || die "needs bash >= 5 (\$EPOCHREALTIME)"

WORK="$(mktemp -d "${TMPDIR:-/tmp}/peer-bench.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT

# --- the peer's world as a --grid file ---------------------------------------
# Format read by aco_bench's load_grid: "N start_r start_c goal_r goal_c", then N
# rows of N chars, '1' = obstacle. Row r = our x (node i), column c = our y (node j).
# A cell is blocked iff its distance to a disc centre is <= r, as a node inside
# (rim included) a wind-shear cylinder is blocked in ours.
if [[ -z "${PEER_GRID:-}" ]]; then
  PEER_GRID="$WORK/world50.txt"
  awk 'BEGIN {
    N = 50; split("10 20 20 40 16 32", CX, " "); split("25 10 26 22 40 36", CY, " ");
    split("5 5 5 5 5 4", R, " ");
    print N, 0, 10, 40, 40
    for (r = 0; r < N; r++) {
      line = ""
      for (c = 0; c < N; c++) {
        b = 0
        for (k = 1; k <= 6; k++) { dx = r - CX[k]; dy = c - CY[k]; if (dx*dx + dy*dy <= R[k]*R[k]) b = 1 }
        line = line b
      }
      print line
    }
  }' > "$PEER_GRID"
fi
[[ -f "$PEER_GRID" ]] || die "PEER_GRID=$PEER_GRID not found"
peer_grid_n="$(head -n1 "$PEER_GRID" | awk '{print $1}')"

# --- sanity: both worlds block the same number of nodes ----------------------
peer_blocked="$(tail -n +2 "$PEER_GRID" | tr -cd 1 | wc -c | tr -d ' ')"
iaca_check="$("$IACA_BIN" check "$SCENARIO")" || die "iaca check $SCENARIO failed"
iaca_blocked="$(awk '/^blocked/ {print $2; exit}' <<<"$iaca_check")"
echo "world: peer grid blocks $peer_blocked cells, iaca check blocks ${iaca_blocked:-?} nodes"
echo "$iaca_check" | awk '/^optimum/'
if [[ "$peer_blocked" != "${iaca_blocked:-}" ]]; then
  echo "peer-bench: WARNING: the blocked counts differ, the worlds are not the same" >&2
fi

PIN=()
if [[ -n "${CPU:-}" ]]; then PIN=(taskset -c "$CPU"); fi

# The two whole-process invocations, one thread each.
PEER_CMD=(env OMP_NUM_THREADS=1 "${PIN[@]}" "$PEER_BIN" --grid "$PEER_GRID" --N "$peer_grid_n"
          --ants 20 --iters 50 --threads 1 --repeats "$RUNS" --warmup 0)
IACA_CMD=(env RAYON_NUM_THREADS=1 "${PIN[@]}" "$IACA_BIN" compare "$SCENARIO" --runs "$RUNS"
          --algorithms iaca --threads 1 --ants 20 --iterations 50)
echo "peer: ${PEER_CMD[*]}"
echo "iaca: ${IACA_CMD[*]}"


# time_one NAME OUTFILE -> prints elapsed microseconds; fails on a non-zero exit
time_one() {
  local name="$1" out="$2" t0 t1 rc=0
  if [[ "$name" == peer ]]; then
    t0="${EPOCHREALTIME//[!0-9]/}"; "${PEER_CMD[@]}" >"$out" 2>&1 || rc=$?; t1="${EPOCHREALTIME//[!0-9]/}"
  else
    t0="${EPOCHREALTIME//[!0-9]/}"; "${IACA_CMD[@]}" >"$out" 2>&1 || rc=$?; t1="${EPOCHREALTIME//[!0-9]/}"
  fi
  if (( rc != 0 )); then cat "$out" >&2; die "$name exited with status $rc"; fi
  echo $(( t1 - t0 ))
}

for ((w = 0; w < WARMUP; w++)); do
  time_one peer "$WORK/peer.out" >/dev/null
  time_one iaca "$WORK/iaca.out" >/dev/null
done

: >"$WORK/times"
printf '%-5s %-10s %12s %12s %10s\n' pair order peer_ms iaca_ms peer/iaca
for ((k = 1; k <= N; k++)); do
  if (( k % 2 )); then
    tp="$(time_one peer "$WORK/peer.out")"; ti="$(time_one iaca "$WORK/iaca.out")"; order=peer,iaca
  else
    ti="$(time_one iaca "$WORK/iaca.out")"; tp="$(time_one peer "$WORK/peer.out")"; order=iaca,peer
  fi
  echo "$tp $ti" >>"$WORK/times"
  awk -v k="$k" -v o="$order" -v p="$tp" -v i="$ti" \
    'BEGIN { printf "%-5d %-10s %12.3f %12.3f %10.3f\n", k, o, p/1000, i/1000, p/i }'
done

# The results of the last invocation of each: peer CSV rows and iaca's table.
peer_lens="$(awk -F, '$1 == "c_openmp" { n++; if ($12 == 1) { s[$10]++ } else miss++ }
  END { out = ""; for (v in s) out = out sprintf("%s%s x%d", out == "" ? "" : ", ", v, s[v]);
        printf "%d rows; best_length %s%s", n, out, miss ? sprintf("; %d runs without a path", miss) : "" }' \
  "$WORK/peer.out")"
iaca_line="$(awk '$1 == "iaca" && NF >= 6' "$WORK/iaca.out")"

median() { sort -g | awk '{ a[NR] = $1 } END { if (NR % 2) print a[(NR + 1) / 2]; else print (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
mp="$(awk '{ print $1 / 1000 }' "$WORK/times" | median)"
mi="$(awk '{ print $2 / 1000 }' "$WORK/times" | median)"
mr="$(awk '{ print $1 / $2 }' "$WORK/times" | median)"
spread() { sort -g | awk 'NR == 1 { lo = $1 } { hi = $1 } END { printf "min %.3f, max %.3f", lo, hi }'; }
sp="$(awk '{ print $1 / 1000 }' "$WORK/times" | spread)"
si="$(awk '{ print $2 / 1000 }' "$WORK/times" | spread)"

echo
echo "peer result (last invocation): $peer_lens"
echo "iaca result (last invocation): ${iaca_line:-?}   (columns: success mean max min km, ms/run, vs opt.)"
printf 'median wall, %d pairs, %d runs each, 1 thread:\n' "$N" "$RUNS"
printf '  peer  %10.3f ms   (%s)\n' "$mp" "$sp"
printf '  iaca  %10.3f ms   (%s)\n' "$mi" "$si"
printf '  median of per-pair ratios peer/iaca: %.3f\n' "$mr"

#!/usr/bin/env python3
"""The iaca-plus ablation table of the README: each improvement alone, all, and all
but each, on the shipped 50 x 50 scenarios, from `iaca compare` (run after
`cargo build --release`): `python3 scenarios/plus/ablation.py [RUNS]`."""
import json, subprocess, sys
import os
B = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "target", "release", "iaca")
ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
JSON = os.path.join(ROOT, "target", "ablation.json")
OFF = {"backtrack": "--plus-backtrack 0", "best": "--plus-p-best 0", "heur": "--plus-heuristic-floor 0",
       "detour": "--plus-local-search-legs 0", "short": "--plus-shortcut-legs 0"}
ALL_OFF = " ".join(OFF.values())
configs = [("none (= iaca)", ALL_OFF)]
names = {"backtrack": "backtrack", "best": "best-so-far + MMAS bounds", "heur": "heuristic", "detour": "detour LS (4 legs)", "short": "shortcut LS (128 legs)"}
for k in OFF:
    configs.append((f"{names[k]} only", " ".join(v for kk, v in OFF.items() if kk != k)))
configs.append(("all (defaults)", ""))
for k in OFF:
    configs.append((f"all but {names[k]}", OFF[k]))
configs.append(("all, plus_safety_km = 0", "--plus-safety-km 0"))
scen = ["paper", "plus/plus-scatter-50", "plus/plus-passages-50", "plus/plus-slalom-50", "maze", "easy"]
runs = int(sys.argv[1]) if len(sys.argv) > 1 else 100
out = {}
for s in scen:
    for name, flags in configs:
        cmd = f"{B} compare scenarios/{s}.toml --runs {runs} --algorithms iaca,iaca-plus,optimal {flags} --json {JSON}"
        # A failed call must not leave the previous call's JSON to be read.
        if os.path.exists(JSON):
            os.remove(JSON)
        done = subprocess.run(cmd, shell=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, cwd=ROOT, text=True)
        if done.returncode != 0:
            sys.exit(f"ablation: `{cmd}` failed ({done.returncode}):\n{done.stderr}")
        d = json.load(open(JSON))["results"]
        r = {a["algorithm"]: a for a in d}
        p, i, o = r["iaca-plus"], r["iaca"], r["optimal"]
        gap = (p["mean_km"] / o["mean_km"] - 1) * 100 if p["mean_km"] else None
        ratio = p["mean_ms"] / i["mean_ms"]
        out[(s, name)] = (p["found"], gap, p["mean_ms"], ratio)
        print(s, name, out[(s, name)], flush=True)
hdr = "| iaca-plus switches | " + " | ".join(s.split("/")[-1] for s in scen) + " |"
print(hdr)
print("|---|" + "---|" * len(scen))
for name, _ in configs:
    cells = []
    for s in scen:
        f, g, ms, ratio = out[(s, name)]
        if g is None:
            cells.append(f"0/{runs}, —")
        else:
            g = round(g, 2) + 0.0  # no "-0.00" from rounding noise
            cells.append(f"{f}/{runs}, {g:+.2f} %, {ms:.1f} ms ({ratio:.1f}×)")
    print(f"| {name} | " + " | ".join(cells) + " |")

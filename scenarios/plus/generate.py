#!/usr/bin/env python3
"""Writes the iaca-plus layouts (scenarios/plus/*.toml): three kinds of the paper's
layout (100 km x 100 km x 4 km, random peaks and wind-shear cylinders, tight
passages, many turns), each on a 50 x 50, 200 x 200 and 1000 x 1000 grid. The threats
are the same on every grid of a kind; only the pitch changes. Deterministic
(Python's random with fixed seeds): `python3 scenarios/plus/generate.py`."""
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
AIRCRAFT = """[aircraft]
clearance_km = 0.3
max_turn_deg = 45.0
max_climb_deg = 15.0
max_dive_deg = 20.0
max_range_km = {range_km}
"""


def scatter(rng):
    """Random peaks and cylinders over the whole area, denser near the diagonal."""
    peaks, shears = [], []
    for _ in range(10):
        peaks.append(([rng.uniform(10, 90), rng.uniform(10, 90)], rng.uniform(2.0, 5.5),
                      [rng.uniform(5, 9), rng.uniform(5, 9)]))
    for _ in range(12):
        t = rng.uniform(0.15, 0.85)
        c = [100 * t + rng.uniform(-25, 25), 100 * t + rng.uniform(-25, 25)]
        shears.append(([min(max(c[0], 5), 95), min(max(c[1], 5), 95)], rng.uniform(3.0, 7.0),
                       rng.uniform(3.0, 4.5)))
    return "random peaks and wind-shear cylinders, denser along the diagonal", \
        [4.0, 4.0], [94.0, 96.0], 300.0, peaks, shears


def passages(rng):
    """Three walls of overlapping cylinders, each with one narrow gap, gaps alternating."""
    peaks, shears = [], []
    for k, (y, gap) in enumerate([(25.0, 82.0), (50.0, 16.0), (75.0, 70.0)]):
        x = 0.0
        while x <= 100.0:
            if abs(x - gap) > 6.0:
                shears.append(([x, y + rng.uniform(-1.0, 1.0)], 3.6, 4.5))
            x += 4.0
    for _ in range(6):
        peaks.append(([rng.uniform(5, 95), rng.uniform(5, 95)], rng.uniform(2.0, 4.0),
                      [rng.uniform(4, 7), rng.uniform(4, 7)]))
    return "three walls of cylinders with one narrow gap each, the gaps alternating sides", \
        [50.0, 4.0], [40.0, 96.0], 400.0, peaks, shears


def slalom(rng):
    """Staggered rows of cylinders between start and goal: many turns."""
    peaks, shears = [], []
    for row in range(6):
        y = 15.0 + 14.0 * row
        off = 0.0 if row % 2 == 0 else 10.0
        x = 5.0 + off
        while x < 100.0:
            shears.append(([x + rng.uniform(-1.5, 1.5), y + rng.uniform(-1.5, 1.5)],
                           rng.uniform(4.0, 5.5), rng.uniform(3.5, 4.5)))
            x += 20.0
    for _ in range(5):
        peaks.append(([rng.uniform(5, 95), rng.uniform(5, 95)], rng.uniform(2.5, 5.0),
                      [rng.uniform(5, 8), rng.uniform(5, 8)]))
    return "six staggered rows of cylinders between start and goal, many turns", \
        [30.0, 2.0], [70.0, 98.0], 300.0, peaks, shears


def write(kind, make, seed, grid):
    rng = random.Random(seed)
    what, start, goal, range_km, peaks, shears = make(rng)
    name = f"plus-{kind}-{grid}"
    out = [f"# iaca-plus layout ({kind}, {grid} x {grid}): {what}.",
           "# Written by scenarios/plus/generate.py.",
           f'name = "{name}"', "", "[space]", "extent_km = [100.0, 100.0]", "ceiling_km = 4.0",
           f"grid = [{grid}, {grid}]", "base_altitude_km = 0.0", "", "[mission]",
           f"start_km = [{start[0]:.1f}, {start[1]:.1f}]", f"goal_km = [{goal[0]:.1f}, {goal[1]:.1f}]",
           "", AIRCRAFT.format(range_km=f"{range_km:.1f}")]
    for c, h, s in peaks:
        out += ["[[peak]]", f"center_km = [{c[0]:.1f}, {c[1]:.1f}]", f"height_km = {h:.2f}",
                f"spread_km = [{s[0]:.1f}, {s[1]:.1f}]", ""]
    for c, r, h in shears:
        out += ["[[wind_shear]]", f"center_km = [{c[0]:.1f}, {c[1]:.1f}]", f"radius_km = {r:.2f}",
                f"height_km = {h:.2f}", ""]
    with open(os.path.join(HERE, f"{name}.toml"), "w") as f:
        f.write("\n".join(out))


for kind, make, seed in [("scatter", scatter, 11), ("passages", passages, 12), ("slalom", slalom, 13)]:
    for grid in (50, 200, 1000):
        write(kind, make, seed, grid)

#!/usr/bin/env python3
"""The tensile disk's fragments and crack directions, read from recorded runs.

    scripts/crack_axes.py RUN_DIR [RUN_DIR ...] [--markdown] [--random-sets 20]

For each run folder (holding summary.json, snapshot_*.csv, fragments_*.csv) prints
the fragments >= 1 % of the last fragment table's total mass and their mean mass
against Grady-Kipp's rho0 L^2 (3.17 kg/m per unit depth at the areal rate 2 v0/R;
validation/src/verification/tensile_disk.rs), the radial-crack fraction and the
lattice-axis fraction of the crack directions.

A crack direction is found as `disk.radial_crack_fraction` finds it
(validation/src/cracks.rs): at each node failed (D >= 1) in the last snapshot, placed
at its position in the first, the principal axis of the failed nodes within 2.01
spacings, kept if there are at least two of them and the neighbourhood is at least
twice as long as wide. The radial fraction is the share of those directions within
45 degrees of the radius (it equals the run's figure); the axis fraction the share
within 22.5 degrees of the x or the y axis. Neither is 1/2 for random failure on a
square lattice (the neighbours sit along its rows, columns and diagonals), so both
are also given for sets of the same number of nodes drawn at random from the run's
initial positions (the mean over --random-sets draws, seeded, so repeatable).

Standard library only (no numpy), so it runs wherever shatter builds.
"""

import argparse
import csv
import glob
import json
import math
import os
import random
from collections import defaultdict

# Grady-Kipp's fragment mass per unit depth for the disk's case file (kg/m).
GK_MASS = 3.17
NEIGHBOURHOOD_SPACINGS = 2.01
LINE_ASPECT = 2.0


def read_rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def directions(points, radius):
    """Counts (oriented, radial, along an axis) of the points' crack directions."""
    cells = defaultdict(list)
    for k, (x, y) in enumerate(points):
        cells[(math.floor(x / radius), math.floor(y / radius))].append(k)
    oriented = radial = axis = 0
    for k, (x, y) in enumerate(points):
        cx, cy = math.floor(x / radius), math.floor(y / radius)
        n, sxx, sxy, syy = 0, 0.0, 0.0, 0.0
        for gx in (cx - 1, cx, cx + 1):
            for gy in (cy - 1, cy, cy + 1):
                for j in cells.get((gx, gy), []):
                    dx, dy = points[j][0] - x, points[j][1] - y
                    if j == k or dx * dx + dy * dy > radius * radius:
                        continue
                    n += 1
                    sxx += dx * dx
                    sxy += dx * dy
                    syy += dy * dy
        mean = 0.5 * (sxx + syy)
        spread = math.sqrt(0.25 * (sxx - syy) ** 2 + sxy * sxy)
        if n < 2 or mean + spread < LINE_ASPECT * (mean - spread):
            continue
        a = 0.5 * math.atan2(2.0 * sxy, sxx - syy)
        oriented += 1
        along = abs(math.cos(a) * x + math.sin(a) * y) / max(math.hypot(x, y), 1e-300)
        if along >= math.sqrt(0.5):
            radial += 1
        t = math.degrees(a) % 90.0
        if t <= 22.5 or t >= 67.5:
            axis += 1
    return oriented, radial, axis


def analyse(run, random_sets):
    with open(os.path.join(run, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    radius = NEIGHBOURHOOD_SPACINGS * summary["spacing"]
    snaps = sorted(glob.glob(os.path.join(run, "snapshot_*.csv")))
    first, last = read_rows(snaps[0]), read_rows(snaps[-1])
    failed = {int(float(r["id"])) for r in last if float(r["damage"]) >= 1.0}
    start = [(float(r["x"]), float(r["y"])) for r in first]
    ids = [int(float(r["id"])) for r in first]
    points = [p for p, i in zip(start, ids) if i in failed]
    oriented, radial, axis = directions(points, radius)
    rng = random.Random(0)
    random_radial = random_axis = 0.0
    for _ in range(random_sets):
        o, r, a = directions(rng.sample(start, len(points)), radius)
        random_radial += r / max(o, 1) / random_sets
        random_axis += a / max(o, 1) / random_sets
    tables = sorted(glob.glob(os.path.join(run, "fragments_*.csv")))
    masses = [float(r["mass"]) for r in read_rows(tables[-1])]
    large = [m for m in masses if m >= 0.01 * sum(masses)]
    return {
        "run": run,
        "fragments": len(large),
        "mean_over_gk": sum(large) / max(len(large), 1) / GK_MASS,
        "failed": len(points),
        "oriented": oriented,
        "radial": radial / max(oriented, 1),
        "axis": axis / max(oriented, 1),
        "random_radial": random_radial,
        "random_axis": random_axis,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--markdown", action="store_true")
    parser.add_argument("--random-sets", type=int, default=20)
    args = parser.parse_args()
    keys = ["run", "fragments", "mean_over_gk", "failed", "oriented", "radial",
            "axis", "random_radial", "random_axis"]
    if args.markdown:
        print("| " + " | ".join(keys) + " |")
        print("|" + "---|" * len(keys))
    for run in args.runs:
        row = analyse(run, args.random_sets)
        cells = [f"{row[k]:.2f}" if isinstance(row[k], float) else str(row[k]) for k in keys]
        print(("| " + " | ".join(cells) + " |") if args.markdown else "  ".join(cells))


if __name__ == "__main__":
    main()

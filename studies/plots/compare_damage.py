#!/usr/bin/env python3
"""The modal rung's damage against the full plate's, bag by bag (docs/damage.md): for each
mode, the per-bag difference of the smallest load factor of the run (onset.csv) and of the
largest index under the bag (damage_map.csv, columns within the bag's radius), with its mean
and standard error over the bags; and the peak force's (summary.csv).

usage: compare_damage.py BAG_RADIUS_M PLATE_DIR,MODAL_DIR [PLATE_DIR,MODAL_DIR ...]
Prints a markdown table."""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from spread import mean_se  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def load_factors(run):
    return {r["mode"]: float(r["smallest_load_factor"]) for r in rows(os.path.join(run, "onset.csv"))}


def under_bag(run, radius):
    largest = {}
    for r in rows(os.path.join(run, "damage_map.csv")):
        if math.hypot(float(r["x_m"]), float(r["y_m"])) <= radius:
            largest[r["mode"]] = max(largest.get(r["mode"], -math.inf), float(r["index"]))
    return largest


def peak_force(run):
    r = rows(os.path.join(run, "summary.csv"))[0]
    for key in ("peak_force_N", "peak_force"):
        if key in r:
            return float(r[key])
    raise SystemExit(f"{run}/summary.csv: no peak force column")


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    radius = float(sys.argv[1])
    pairs = [a.split(",") for a in sys.argv[2:]]
    diffs = {}
    for plate, modal in pairs:
        for measure, of in (("smallest load factor", load_factors),
                            ("largest index under the bag", lambda r: under_bag(r, radius))):
            a, b = of(plate), of(modal)
            for mode in a:
                if a[mode] > 0 and math.isfinite(a[mode]) and math.isfinite(b.get(mode, math.nan)):
                    diffs.setdefault((measure, mode), []).append(100 * (b[mode] / a[mode] - 1))
        diffs.setdefault(("peak force", ""), []).append(
            100 * (peak_force(modal) / peak_force(plate) - 1))
    print(f"| measure | mode | bags | modal - plate [%] |\n|---|---|---|---|")
    for (measure, mode), d in diffs.items():
        m, se = mean_se(d)
        print(f"| {measure} | {mode} | {len(d)} | {m:+.2f} +- {se:.2f} |")


if __name__ == "__main__":
    main()

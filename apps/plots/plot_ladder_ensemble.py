"""Each rung against the full plate over bag seeds (scripts/ensemble-rungs.sh): the mean
difference of the peak force, impulse, pulse and largest deflection, with its standard error,
as a table (OUT/ladder_ensemble.csv, printed) and a chart (OUT/ladder_ensemble.png).
usage: plot_ladder_ensemble.py OUT SEED..."""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

FORCE_N, IMPULSE_NS = 1.0471975511966e4, 1.0471975511966e-2  # the default scene's units
RUNGS = ["rigid_plane", "spring_mass", "modal_plate"]


def pulse(d):
    """Span of the 100 T_c windows above 2 % of the peak, in T_c."""
    rows = list(csv.DictReader(open(os.path.join(d, "force.csv"))))
    t = [float(r["t"]) for r in rows]
    f = [float(r["F"]) for r in rows]
    on = [ti for ti, fi in zip(t, f) if fi >= 0.02 * max(f)]
    return on[-1] - on[0] + (t[1] - t[0]) if on else 0.0


def deflection(d):
    path = os.path.join(d, "deflection.csv")
    if not os.path.exists(path):
        return float("nan")
    return max(abs(float(r["w"])) for r in csv.DictReader(open(path)))


def measures(d):
    s = next(csv.DictReader(open(os.path.join(d, "summary.csv"))))
    return {"peak force": float(s["peak_force"]) * FORCE_N, "impulse": float(s["impulse"]) * IMPULSE_NS,
            "pulse": pulse(d), "largest deflection": deflection(d)}


def mean_and_error(x):
    n = len(x)
    m = sum(x) / n
    sd = math.sqrt(sum((a - m) ** 2 for a in x) / (n - 1))
    return m, sd / math.sqrt(n)


def main(out, seeds):
    runs = {(s, r): measures(os.path.join(out, f"{s}_{r}")) for s in seeds for r in RUNGS + ["plate"]}
    names = ["peak force", "impulse", "pulse", "largest deflection"]
    rows = []
    for r in RUNGS:
        for n in names:
            ref = [runs[(s, "plate")][n] for s in seeds]
            diff = [runs[(s, r)][n] - runs[(s, "plate")][n] for s in seeds]
            if any(math.isnan(x) for x in diff):
                continue
            m, e = mean_and_error(diff)
            base = sum(ref) / len(ref)
            rows.append((r.replace("_", " "), n, 100 * m / base, 100 * e / base))
    with open(os.path.join(out, "ladder_ensemble.csv"), "w") as f:
        f.write("rung,measure,mean_difference_percent,standard_error_percent\n")
        for row in rows:
            f.write("%s,%s,%.3f,%.3f\n" % row)
    print(f"{len(seeds)} bag seeds, each rung minus the full plate, in % of the plate's mean:")
    for row in rows:
        print("  %-12s %-19s %+6.2f +- %.2f" % row)
    fig, ax = plt.subplots(figsize=(9, 4.2))
    width = 0.25
    for k, r in enumerate(RUNGS):
        sel = [row for row in rows if row[0] == r.replace("_", " ")]
        xs = [names.index(row[1]) + (k - 1) * width for row in sel]
        ax.bar(xs, [row[2] for row in sel], width, yerr=[row[3] for row in sel], capsize=3,
               label=r.replace("_", " "))
        for x, row in zip(xs, sel):  # bars past the axis: their value written at its edge
            if abs(row[2]) > 10:
                ax.text(x, 9.3 if row[2] > 0 else -9.3, "%+.0f %%" % row[2], ha="center",
                        va="top" if row[2] > 0 else "bottom", fontsize=8)
    ax.set_ylim(-10, 10)
    ax.axhline(0, color="k", lw=0.8)
    for tol in (-1, 1):
        ax.axhline(tol, color="grey", ls=":", lw=0.8)
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names)
    ax.set_ylabel("rung - full plate [% of the plate's mean]")
    ax.set_title(f"default coupled scene, {len(seeds)} bag seeds: mean difference +- standard error")
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "ladder_ensemble.png"), dpi=110)


if __name__ == "__main__":
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])

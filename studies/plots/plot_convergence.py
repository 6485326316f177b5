"""The full plate's mesh convergence (meshes.csv, converged.csv and rungs.csv of `softimpact
convergence`): for each measure, its mean over the bags on each mesh with one standard error,
against the mesh's unknowns (the sequence joined by a line, the meshes judged beside it as
squares), the converged value with its error as a band, and the other rungs as dashed lines;
the last panel, each mesh's and rung's run time.

usage: plot_convergence.py MESHES_CSV CONVERGED_CSV RUNGS_CSV OUT_PNG
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

from figures import save_figure  # noqa: E402


# One colour a rung, whichever panels it appears in.
COLOURS = {"modal plate": "C1", "rigid plane": "C2", "spring mass": "C3"}


def log_x(ax):
    ax.set_xscale("log")
    ax.xaxis.set_minor_formatter(NullFormatter())


def main(meshes_path, converged_path, rungs_path, out):
    meshes = list(csv.DictReader(open(meshes_path)))
    converged = {r["measure"]: r for r in csv.DictReader(open(converged_path))}
    rungs = list(csv.DictReader(open(rungs_path)))
    names = list(converged)
    cols = 3
    rows = math.ceil((len(names) + 1) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows), squeeze=False)
    flat = [a for row in axes for a in row]
    for ax, name in zip(flat, names):
        for beside, fmt, label in ((False, "o-", "full plate"), (True, "s", "full plate, beside")):
            m = [r for r in meshes
                 if r["measure"] == name and (r["in_sequence"] != "yes") == beside]
            if not m:
                continue
            x = [float(r["unknowns"]) for r in m]
            y = [float(r["mean"]) for r in m]
            e = [float(r["standard_error"]) for r in m]
            ax.errorbar(x, y, yerr=e, fmt=fmt, color="C0", mfc="white" if beside else "C0",
                        capsize=3, label=label)
            for xi, yi, r in zip(x, y, m):
                ax.annotate(r["mesh"], (xi, yi), fontsize=6, xytext=(3, 3),
                            textcoords="offset points")
        c = converged[name]
        v, err = float(c["value"]), float(c["error"])
        ax.axhline(v, color="k", lw=0.8)
        ax.axhspan(v - err, v + err, color="k", alpha=0.12, label="converged")
        for r in (r for r in rungs if r["measure"] == name):
            ax.axhline(float(r["mean"]), color=COLOURS.get(r["rung"], "C4"), ls="--", lw=0.8,
                       label=r["rung"])
        log_x(ax)
        unit = c["unit"]
        ax.set_title(name + (" (%s)" % unit if unit else ""), fontsize=9)
        ax.tick_params(labelsize=7)
    flat[0].legend(fontsize=6)
    ax = flat[len(names)]
    for beside, fmt, label in ((False, "o-", "full plate"), (True, "s", "full plate, beside")):
        m = [r for r in meshes
             if r["measure"] == names[0] and (r["in_sequence"] != "yes") == beside]
        ax.plot([float(r["unknowns"]) for r in m], [float(r["wall_s"]) for r in m], fmt,
                color="C0", mfc="white" if beside else "C0", label=label)
    for r in (r for r in rungs if r["measure"] == names[0]):
        ax.axhline(float(r["wall_s"]), color=COLOURS.get(r["rung"], "C4"), ls="--", lw=0.8,
                   label=r["rung"])
    log_x(ax)
    ax.set_yscale("log")
    ax.set_title("run time (s), mean over the bags", fontsize=9)
    ax.set_xlabel("the plate's unknowns", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(fontsize=6)
    for a in flat[len(names) + 1:]:
        a.axis("off")
    fig.suptitle("Mesh convergence of the full plate under the bag", fontsize=10)
    fig.tight_layout()
    save_figure(fig, out, dpi=100)


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    main(*sys.argv[1:])

"""The load on the target in physical units, one row per target: left, the window-averaged
pressure in rings around the impact axis against time (rings.csv); right, the pressure on the
x-y grid in the window of the largest force (grid.csv). Colour scales shared by each column.

usage: plot_plate_pressure.py OUT_PNG LENGTH_M FORCE_N TIME_S DIR1 LABEL1 [DIR2 LABEL2 ...]
(each DIR a `softimpact run` output; LENGTH_M, FORCE_N, TIME_S: the scene's r_moy, K_moy r_moy
and T_c in SI)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figures import save_figure  # noqa: E402
import numpy as np  # noqa: E402


def rings(d, mpa, length_mm, time_ms):
    rows = list(csv.DictReader(open(os.path.join(d, "rings.csv"))))
    times = sorted({float(r["t"]) for r in rows})
    n = max(int(r["ring"]) for r in rows) + 1
    width = float(rows[0]["r_outer"]) - float(rows[0]["r_inner"])
    p = np.zeros((n, len(times)))
    ti = {t: i for i, t in enumerate(times)}
    for r in rows:
        p[int(r["ring"]), ti[float(r["t"])]] = float(r["pressure"]) * mpa
    used = np.nonzero(p.max(axis=1) > 0)[0]
    top = min(n, used.max() + 2) if used.size else n
    return p[:top], [0, times[-1] * time_ms, 0, top * width * length_mm]


def peak_window(d, mpa, length_mm, time_ms):
    rows = list(csv.DictReader(open(os.path.join(d, "grid.csv"))))
    total = {}
    for r in rows:
        total[r["t"]] = total.get(r["t"], 0.0) + float(r["force"])
    t = max(total, key=total.get)
    cells = [r for r in rows if r["t"] == t]
    xs = sorted({float(r["x"]) for r in cells})
    ys = sorted({float(r["y"]) for r in cells})
    h = xs[1] - xs[0]
    g = np.zeros((len(ys), len(xs)))
    for r in cells:
        g[int(r["iy"]), int(r["ix"])] = float(r["force"]) / (h * h) * mpa
    half = h / 2
    loaded = [max(abs(float(r["x"])), abs(float(r["y"]))) for r in cells if float(r["force"]) > 0]
    reach = ((max(loaded) if loaded else xs[-1]) + 2 * h) * length_mm
    extent = [(xs[0] - half) * length_mm, (xs[-1] + half) * length_mm,
              (ys[0] - half) * length_mm, (ys[-1] + half) * length_mm]
    return g, extent, float(t) * time_ms, reach


def main(out, length_m, force_n, time_s, runs):
    mpa = force_n / length_m ** 2 / 1e6  # the scene's pressure unit in MPa
    length_mm, time_ms = length_m * 1e3, time_s * 1e3
    ring_maps = [rings(d, mpa, length_mm, time_ms) for d, _ in runs]
    grids = [peak_window(d, mpa, length_mm, time_ms) for d, _ in runs]
    ring_top = max(m.max() for m, _ in ring_maps) or 1.0
    grid_top = max(g.max() for g, *_ in grids) or 1.0
    fig, axes = plt.subplots(len(runs), 2, figsize=(11, 2.9 * len(runs) + 0.6), squeeze=False)
    reach = max(r for *_, r in grids)
    for row, ((d, label), (p, ext), (g, gext, t_end, _)) in enumerate(zip(runs, ring_maps, grids)):
        a = axes[row][0].imshow(p, origin="lower", aspect="auto", cmap="viridis", extent=ext,
                                vmin=0, vmax=ring_top, interpolation="nearest")
        axes[row][0].set_ylabel("%s\nradius [mm]" % label)
        b = axes[row][1].imshow(g, origin="lower", aspect="equal", cmap="magma", extent=gext,
                                vmin=0, vmax=grid_top, interpolation="nearest")
        axes[row][1].set_xlim(-reach, reach)
        axes[row][1].set_ylim(-reach, reach)
        axes[row][1].set_title("window ending at %.3g ms (the largest force)" % t_end, fontsize=9)
        axes[row][1].set_ylabel("y [mm]")
        fig.colorbar(a, ax=axes[row][0], label="ring pressure [MPa]")
        fig.colorbar(b, ax=axes[row][1], label="pressure [MPa]")
    axes[-1][0].set_xlabel("t [ms] (window-averaged)")
    axes[-1][1].set_xlabel("x [mm]")
    axes[0][0].set_title("pressure around the impact axis in space and time", fontsize=9)
    fig.tight_layout()
    save_figure(fig, out, dpi=100)


if __name__ == "__main__":
    a = sys.argv[1:]
    if len(a) < 6 or (len(a) - 4) % 2:
        sys.exit(__doc__)
    main(a[0], float(a[1]), float(a[2]), float(a[3]), list(zip(a[4::2], a[5::2])))

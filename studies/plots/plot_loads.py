"""Space-time picture of the load on the target: window-averaged force per ring around the
impact axis, against time.

usage: plot_loads.py RINGS_CSV OUT_PNG TITLE [RINGS_CSV OUT_PNG TITLE ...]
(several pictures in one call: one start of Python and matplotlib for all)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figures import save_figure  # noqa: E402
import numpy as np  # noqa: E402


def main(path, out, title):
    rows = list(csv.DictReader(open(path)))
    if not rows:
        return
    times = sorted({float(r["t"]) for r in rows})
    rings = sorted({int(r["ring"]) for r in rows})
    width = float(rows[0]["r_outer"]) - float(rows[0]["r_inner"])
    p = np.zeros((len(rings), len(times)))
    ti = {t: i for i, t in enumerate(times)}
    for r in rows:
        p[int(r["ring"]), ti[float(r["t"])]] = float(r["pressure"])
    used = np.nonzero(p.max(axis=1) > 0)[0]
    top = (used.max() + 2) if used.size else len(rings)
    dt = times[0]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    im = ax.imshow(p[:top], origin="lower", aspect="auto", cmap="viridis",
                   extent=[0, times[-1], 0, top * width], interpolation="nearest")
    fig.colorbar(im, ax=ax, label="mean pressure (K_moy / r_moy), window-averaged")
    ax.set_xlabel("t (T_c), windows of %g" % dt)
    ax.set_ylabel("distance from the impact axis (r_moy)")
    ax.set_title("Load on the target in space and time: " + title)
    fig.tight_layout()
    save_figure(fig, out, dpi=110)


if __name__ == "__main__":
    args = sys.argv[1:]
    if not args or len(args) % 3:
        sys.exit(__doc__)
    # A picture that fails leaves the others to be drawn, and says which one it was.
    failed = []
    for k in range(0, len(args), 3):
        try:
            main(*args[k:k + 3])
        except Exception as e:  # noqa: BLE001
            print("plot_loads.py: %s: %s" % (args[k], e), file=sys.stderr)
            failed.append(args[k + 1])
    if failed:
        sys.exit("plot_loads.py: not drawn: " + ", ".join(failed))

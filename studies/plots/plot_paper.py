"""Figures 3a, 3b and 4 of French (2009) from a `softimpact paper` output folder.

usage: plot_paper.py DIR   (reads DIR/test<N>_force.csv, writes DIR/fig3a.png, fig3b.png, fig4.png)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figures import save_figure  # noqa: E402

LABELS = {1: "1: v0=0.005 R=23 a=0.01", 2: "2: v0=0.013 R=23 a=0.01", 3: "3: v0=0.02 R=23 a=0.01",
          4: "4: v0=0.02 R=9 a=0.01", 5: "5: v0=0.02 R=17 a=0.01", 6: "6: v0=0.005 R=23 a=0.9",
          7: "7: v0=0.02 R=9 a=0.9"}
FIGURES = [("fig3a.png", [1, 2, 3], "Fig. 3a: impact speed varies (R = 23, alpha = 0.01)"),
           ("fig3b.png", [4, 5, 3], "Fig. 3b: bag radius varies (v0 = 0.02, alpha = 0.01)"),
           ("fig4.png", [1, 6, 4, 7], "Fig. 4: damping varies (tests 1/6 and 4/7)")]


def read_force(path):
    t, f = [0.0], [0.0]
    with open(path) as fh:
        for row in csv.DictReader(fh):
            t.append(float(row["t"]))
            f.append(float(row["F"]))
    return t, f


def main(folder):
    for name, tests, title in FIGURES:
        fig, ax = plt.subplots(figsize=(7, 4.2))
        drawn = 0
        t_end = 0.0
        for n in tests:
            path = os.path.join(folder, "test%d_force.csv" % n)
            if not os.path.exists(path):
                continue
            t, f = read_force(path)
            ax.step(t, f, where="pre", label=LABELS[n])
            drawn += 1
            # Show the pulse, not the long tail of grains that linger on the target.
            peak = max(f)
            t_end = max(t_end, max(ti for ti, fi in zip(t, f) if fi > 0.01 * peak))
        if not drawn:
            plt.close(fig)
            continue
        ax.set_xlim(0, 1.15 * t_end)
        ax.set_xlabel("t (T_c); curves drawn until 1 % of their peak, the CSV holds the rest")
        ax.set_ylabel("contact force F (K_moy r_moy), window-averaged")
        ax.set_title(title)
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        save_figure(fig, os.path.join(folder, name), dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])

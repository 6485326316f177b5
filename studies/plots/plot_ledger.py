"""The energy ledger of each target over time, stacked, as fractions of the incident energy.

usage: plot_ledger.py OUT_PNG TIME_UNIT_S DIR1 LABEL1 [DIR2 LABEL2 ...]
(each DIR a `softimpact run` output with energy.csv; TIME_UNIT_S: the scene's T_c in s)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figures import save_figure  # noqa: E402

PARTS = [("kinetic", "impactor kinetic"),
         (("contact_elastic", "joint_elastic", "target_elastic"), "contact and joint elastic"),
         ("dissipated", "dissipated"),
         ("target_kinetic", "target kinetic"),
         ("target_strain", "target strain")]


def main(out, time_s, runs):
    fig, axes = plt.subplots(1, len(runs), figsize=(3.2 * len(runs) + 1, 3.6), sharey=True,
                             squeeze=False)
    for ax, (d, label) in zip(axes[0], runs):
        rows = list(csv.DictReader(open(d + "/energy.csv")))
        t = [float(r["t"]) * time_s * 1e3 for r in rows]
        e0 = float(rows[0]["total"])
        stack = []
        for key, _ in PARTS:
            keys = key if isinstance(key, tuple) else (key,)
            stack.append([sum(float(r[k]) for k in keys) / e0 for r in rows])
        ax.stackplot(t, stack, labels=[name for _, name in PARTS])
        total = [float(r["total"]) / e0 for r in rows]
        ax.plot(t, total, "k", lw=0.8, label="sum (1: closed)")
        ax.set_title(label, fontsize=9)
        ax.set_xlabel("t [ms]")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("fraction of the initial energy")
    axes[0][-1].legend(fontsize=7, loc="center right")
    fig.tight_layout()
    save_figure(fig, out, dpi=110)


if __name__ == "__main__":
    args = sys.argv[3:]
    if len(sys.argv) < 5 or len(args) % 2:
        sys.exit(__doc__)
    main(sys.argv[1], float(sys.argv[2]), list(zip(args[::2], args[1::2])))

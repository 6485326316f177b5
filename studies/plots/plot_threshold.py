"""The threshold speed of damage onset per bag seed (threshold.csv of `softimpact threshold`):
each seed's final bracket (no onset at its low end, onset at its high end) and its middle, the
mean over the bracketed seeds with one standard deviation; beside it, the force on the plate
at onset.

usage: plot_threshold.py THRESHOLD_CSV OUT_PNG MODE
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figures import save_figure  # noqa: E402


def main(path, out, mode):
    rows = list(csv.DictReader(open(path)))
    found = [r for r in rows if r["statement"] == "bracketed"]
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.8))
    for k, r in enumerate(rows):
        lo = float(r["low_m_s"]) if r["low_m_s"] else np.nan
        hi = float(r["high_m_s"]) if r["high_m_s"] else np.nan
        if r["statement"] == "bracketed":
            left.errorbar(k, 0.5 * (lo + hi), yerr=0.5 * (hi - lo), fmt="o", color="C0",
                          capsize=4)
        else:
            v = hi if np.isfinite(hi) else lo
            left.plot(k, v, "v" if np.isfinite(hi) else "^", color="C3")
            left.annotate(r["statement"], (k, v), fontsize=6, rotation=90, va="bottom")
    if found:
        v = np.array([0.5 * (float(r["low_m_s"]) + float(r["high_m_s"])) for r in found])
        m = v.mean()
        sd = v.std(ddof=1) if v.size > 1 else 0.0
        left.axhline(m, color="k", lw=0.8)
        left.axhspan(m - sd, m + sd, color="k", alpha=0.1)
        left.set_title("threshold %.3g m/s (sd %.2g, %d bags)" % (m, sd, v.size), fontsize=9)
        f = np.array([float(r["F_onset_N"]) for r in found])
        right.bar(range(len(found)), f, color="C1")
        right.set_xticks(range(len(found)))
        right.set_xticklabels([r["seed"] for r in found], fontsize=7, rotation=45)
        right.set_title("force on the plate at onset (N), window mean", fontsize=9)
    left.set_xticks(range(len(rows)))
    left.set_xticklabels([r["seed"] for r in rows], fontsize=7, rotation=45)
    left.set_xlabel("bag seed")
    left.set_ylabel("impact speed (m/s)")
    right.set_xlabel("bag seed")
    fig.suptitle("Damage onset (%s): the lowest impact speed" % mode, fontsize=10)
    fig.tight_layout()
    save_figure(fig, out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])

"""The rungs of the model ladder on one scene: window force and centre deflection against time.

usage: plot_coupling.py OUT_PNG DIR1 LABEL1 [DIR2 LABEL2 ...]
(each DIR a `softimpact run` output: force.csv, deflection.csv if the target deforms, and
summary.csv; times in T_c = 1 us and forces in K_moy r_moy = 10.47 kN for the coupled scene)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FORCE_N, TIME_MS = 1.0471975511966e4, 1e-3


def column(path, name):
    return [float(r[name]) for r in csv.DictReader(open(path))]


def main(out, runs):
    fig, (af, aw) = plt.subplots(1, 2, figsize=(11, 4.2))
    for d, label in runs:
        t, f = column(d + "/force.csv", "t"), column(d + "/force.csv", "F")
        af.step([x * TIME_MS for x in t], [y * FORCE_N / 1e3 for y in f], where="pre", label=label)
        try:
            tw, w = column(d + "/deflection.csv", "t_s"), column(d + "/deflection.csv", "w_m")
            aw.plot([x * 1e3 for x in tw], [y * 1e3 for y in w], label=label)
        except FileNotFoundError:
            aw.plot([], [], label=label + " (rigid: none)")
    af.set_xlabel("t [ms]")
    af.set_ylabel("force on the target, 100 T_c windows [kN]")
    aw.set_xlabel("t [ms]")
    aw.set_ylabel("deflection under the impact point [mm]")
    for a in (af, aw):
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle("test-3 bag (R = 23 mm, 20 m/s) on the 4 mm composite coupon, every rung")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    args = sys.argv[2:]
    if len(sys.argv) < 4 or len(args) % 2:
        sys.exit(__doc__)
    main(sys.argv[1], list(zip(args[::2], args[1::2])))

"""The rungs of the model ladder on one scene: window force and centre deflection against time.

usage: plot_coupling.py OUT_PNG FORCE_UNIT_N TIME_UNIT_S TITLE DIR1 LABEL1 [DIR2 LABEL2 ...]
(each DIR a `softimpact run` output: force.csv, deflection.csv if the target deforms; the
units: the scene's K_moy r_moy in N and T_c in s, 10471.975511966 and 1e-6 for the default
coupled scene)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figures import save_figure  # noqa: E402

def column(path, name):
    return [float(r[name]) for r in csv.DictReader(open(path))]


def main(out, force_n, time_s, title, runs):
    fig, (af, aw) = plt.subplots(1, 2, figsize=(11, 4.2))
    for d, label in runs:
        t, f = column(d + "/force.csv", "t"), column(d + "/force.csv", "F")
        af.step([x * time_s * 1e3 for x in t], [y * force_n / 1e3 for y in f], where="pre",
                label=label)
        try:
            tw, w = column(d + "/deflection.csv", "t_s"), column(d + "/deflection.csv", "w_m")
            aw.plot([x * 1e3 for x in tw], [y * 1e3 for y in w], label=label)
        except FileNotFoundError:
            aw.plot([], [], label=label + " (rigid: none)")
    af.set_xlabel("t [ms]")
    af.set_ylabel("force on the target, window means [kN]")
    aw.set_xlabel("t [ms]")
    aw.set_ylabel("deflection under the impact point [mm]")
    for a in (af, aw):
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, out, dpi=110)


if __name__ == "__main__":
    args = sys.argv[5:]
    if len(sys.argv) < 7 or len(args) % 2:
        sys.exit(__doc__)
    main(sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4],
         list(zip(args[::2], args[1::2])))

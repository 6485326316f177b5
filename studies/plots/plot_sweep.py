"""Speed against accuracy: error of the force history (against the finest time step) versus
wall time, with the chaos floor and the failure region of velocity Verlet marked.

usage: plot_sweep.py SWEEP_CSV OUT_PNG
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figures import save_figure  # noqa: E402


def main(path, out):
    rows = list(csv.DictReader(open(path)))
    ok = [r for r in rows if r["status"] == "ok" and float(r["error"]) > 0]
    bad = [r for r in rows if r["status"] != "ok"]
    crit = float(rows[0]["critical_dt_estimate"])
    floor = float(rows[0]["chaos_floor"])
    floor_l = float(rows[0]["chaos_floor_loading"])
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.6))
    for key, label, style in (("error", "whole history", "o-"),
                              ("loading_error", "loading phase (to the peak)", "s-"),
                              ("peak_error", "peak force", "^-")):
        xs = [float(r["wall_seconds"]) for r in ok if float(r[key]) > 0]
        ys = [float(r[key]) for r in ok if float(r[key]) > 0]
        a1.loglog(xs, ys, style, label=label)
    for r in ok:
        a1.annotate("dt=%s" % r["dt"], (float(r["wall_seconds"]), float(r["error"])), fontsize=7,
                    xytext=(3, 3), textcoords="offset points")
    a1.axhline(floor, color="gray", ls=":", label="chaos floor, whole history")
    a1.axhline(floor_l, color="gray", ls="--", label="chaos floor, loading phase")
    a1.set_xlabel("wall time of the run (s)")
    a1.set_ylabel("relative error vs the finest dt")
    a1.set_title("Test %s: error against cost" % rows[0]["test"])
    a1.grid(alpha=0.3, which="both")
    a1.legend(fontsize=7)
    dts = [float(r["dt"]) for r in ok]
    a2.loglog(dts, [float(r["error"]) for r in ok], "o-", label="whole history")
    a2.loglog(dts, [float(r["loading_error"]) for r in ok], "s-", label="loading phase")
    if ok:
        c = float(ok[-1]["loading_error"]) / dts[-1] ** 2
        a2.loglog(dts, [c * d * d for d in dts], "k:", label="slope 2")
    if bad:
        first_bad = min(float(r["dt"]) for r in bad)
        a2.axvspan(first_bad, max(float(r["dt"]) for r in rows) * 1.2, color="red", alpha=0.15,
                   label="diverged (caught by the blow-up check)")
    a2.axvline(crit, color="orange", ls="--", label="guard: estimated critical dt %.3g" % crit)
    a2.axhline(floor, color="gray", ls=":", label="chaos floor (1e-6 perturbation)")
    a2.axhline(floor_l, color="gray", ls="--")
    a2.set_xlabel("time step dt (T_c)")
    a2.set_ylabel("relative error")
    a2.set_title("Error against time step")
    a2.grid(alpha=0.3, which="both")
    a2.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(*sys.argv[1:])

"""Speed against accuracy: error of the force history (against the finest time step) versus
wall time, with the failure region of velocity Verlet marked.

usage: plot_sweep.py SWEEP_CSV OUT_PNG
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(path, out):
    rows = list(csv.DictReader(open(path)))
    ok = [r for r in rows if r["status"] == "ok" and float(r["error"]) > 0]
    bad = [r for r in rows if r["status"] != "ok"]
    crit = float(rows[0]["critical_dt_estimate"])
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.3))
    a1.loglog([float(r["wall_seconds"]) for r in ok], [float(r["error"]) for r in ok], "o-")
    for r in ok:
        a1.annotate("dt=%s" % r["dt"], (float(r["wall_seconds"]), float(r["error"])), fontsize=8,
                    xytext=(4, 4), textcoords="offset points")
    a1.set_xlabel("wall time (s)")
    a1.set_ylabel("relative L2 error of F(t_k) vs finest dt")
    a1.set_title("Test %s: error against cost" % rows[0]["test"])
    a1.grid(alpha=0.3, which="both")
    dts = [float(r["dt"]) for r in ok]
    errs = [float(r["error"]) for r in ok]
    a2.loglog(dts, errs, "o-", label="stable runs")
    if ok:
        c = errs[0] / dts[0] ** 2
        a2.loglog(dts, [c * d * d for d in dts], "k:", label="slope 2")
    if bad:
        first_bad = min(float(r["dt"]) for r in bad)
        a2.axvspan(first_bad, max(float(r["dt"]) for r in rows) * 1.2, color="red", alpha=0.15,
                   label="diverged (blow-up caught)")
    a2.axvline(crit, color="orange", ls="--", label="guard: estimated critical dt %.3g" % crit)
    a2.set_xlabel("time step dt (T_c)")
    a2.set_ylabel("relative L2 error")
    a2.set_title("Error against time step")
    a2.grid(alpha=0.3, which="both")
    a2.legend(fontsize=8)
    fig.tight_layout()
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, out)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(*sys.argv[1:])

"""Speed against accuracy on the default coupled scene (scripts/speed-accuracy-coupled.sh): for
each knob (DEM step, coupling rate, plate mesh, rung), each setting's wall time against its
error from the knob's finest setting (for the rung: the full plate) over the bag seeds (mean of
the per-seed differences, standard error as the bar), with the chaos floor (the median standard
error: what the seeds cannot resolve) and the energy ledger's error, which the chaos does not
touch. Writes OUT/speed_accuracy_coupled.csv and OUT/speed_accuracy_coupled.png, prints a
markdown table. With --table, draws the chart from a speed_accuracy_coupled.csv instead
(docs/speed_accuracy_coupled.csv: the table of docs/coupled_experiment.md, whose knobs were
measured on different days).

usage: plot_speed_accuracy_coupled.py OUT
       plot_speed_accuracy_coupled.py --table CSV OUT.png
"""
import csv
import glob
import math
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figures import save_figure  # noqa: E402

from spread import mean_se  # noqa: E402

FORCE_N, TIME_S = 1.0471975511966e4, 1e-6  # the default coupled scene's units
KNOBS = [("dt", "DEM step [T_c], rigid plane", lambda v: float(v)),
         ("rate", "coupling rate n, modal plate", lambda v: float(v)),
         ("mesh", "plate mesh (window cells), full plate",
          lambda v: -math.prod(int(c) for c in v.split("x"))),
         ("rung", "rung, against the full plate",
          lambda v: ["plate", "modal", "spring", "rigid"].index(v))]
MEASURES = ["peak", "pulse", "impulse", "deflection"]


def rows(path):
    return list(csv.DictReader(open(path)))


def measures(d):
    """One run's peak [N], pulse [ms] (windows above 2 % of the peak), impulse [N s], largest
    deflection [mm], ledger error (of the incident energy) and wall time [s]."""
    s = rows(os.path.join(d, "summary.csv"))[0]
    f = rows(os.path.join(d, "force.csv"))
    t = [float(r["t"]) for r in f]
    F = [float(r["F"]) for r in f]
    on = [k for k, x in enumerate(F) if x >= 0.02 * float(s["peak_force"])]
    pulse = (t[on[-1]] - t[on[0]] + (t[1] - t[0])) * TIME_S * 1e3 if on else 0.0
    e = [float(r["total"]) for r in rows(os.path.join(d, "energy.csv"))]
    defl = os.path.join(d, "deflection.csv")
    w = max(float(r["w_m"]) for r in rows(defl)) * 1e3 if os.path.exists(defl) else 0.0
    return {"peak": float(s["peak_force"]) * FORCE_N, "pulse": pulse,
            "impulse": float(s["impulse"]) * FORCE_N * TIME_S, "deflection": w,
            "ledger": max(abs(x - e[0]) for x in e) / float(s["E_incident"]),
            "wall": float(s["wall_seconds"])}


def knob(out, key, order):
    settings = {}
    for d in glob.glob(os.path.join(out, key + "_*")):
        if not os.path.isdir(d):
            continue
        runs = {os.path.basename(s)[4:]: measures(s)
                for s in glob.glob(os.path.join(d, "seed*")) if os.path.exists(s + "/summary.csv")}
        if runs:
            settings[os.path.basename(d)[len(key) + 1:]] = runs
    if not settings:
        return []
    names = sorted(settings, key=order)
    ref = settings[names[0]]  # the finest setting
    out_rows = []
    for n in names:
        seeds = sorted(set(settings[n]) & set(ref))
        r = {"knob": key, "setting": n, "seeds": len(seeds),
             "wall": mean_se([settings[n][s]["wall"] for s in seeds])[0],
             "ledger": mean_se([settings[n][s]["ledger"] for s in seeds])[0]}
        for m in MEASURES:
            if ref[seeds[0]][m] == 0 or settings[n][seeds[0]][m] == 0:  # the rigid plane's
                r[m] = (float("nan"), float("nan"))
                continue
            r[m] = mean_se([100 * (settings[n][s][m] / ref[s][m] - 1) for s in seeds])
        out_rows.append(r)
    return out_rows


def main(out):
    table = []
    for key, _, order in KNOBS:
        table += knob(out, key, order)
    if not table:
        sys.exit("plot_speed_accuracy_coupled.py: no runs in " + out)
    with open(os.path.join(out, "speed_accuracy_coupled.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["knob", "setting", "seeds", "wall_s", "ledger_error"] +
                   [m + x for m in MEASURES for x in ("_pct", "_pct_se")])
        for r in table:
            w.writerow([r["knob"], r["setting"], r["seeds"], r["wall"], r["ledger"]] +
                       [v for m in MEASURES for v in r[m]])
    print("| knob | setting | bags | wall [s] | peak [%] | pulse [%] | impulse [%] | largest "
          "deflection [%] | ledger error |\n|---|---|---|---|---|---|---|---|---|")
    for r in table:
        cells = ["%+.2f ± %.2f" % r[m] if not math.isnan(r[m][0]) else "(none)" for m in MEASURES]
        print("| %s | %s | %d | %.1f | %s | %.2e |" % (r["knob"], r["setting"], r["seeds"],
                                                       r["wall"], " | ".join(cells), r["ledger"]))
    draw(table, os.path.join(out, "speed_accuracy_coupled.png"))


def read_table(path):
    """The rows of a speed_accuracy_coupled.csv."""
    table = []
    for c in csv.DictReader(open(path)):
        r = {"knob": c["knob"], "setting": c["setting"], "seeds": int(c["seeds"]),
             "wall": float(c["wall_s"]), "ledger": float(c["ledger_error"])}
        for m in MEASURES:
            r[m] = (float(c[m + "_pct"]), float(c[m + "_pct_se"]))
        table.append(r)
    if not table:
        sys.exit("plot_speed_accuracy_coupled.py: no rows in " + path)
    return table


def draw(table, png):
    fig, axes = plt.subplots(2, 2, figsize=(11.5, 8.8))
    for ax, (key, label, _) in zip(axes.flat, KNOBS):
        pts = [r for r in table if r["knob"] == key]
        if not pts:
            ax.set_visible(False)
            continue
        # The rungs are no sequence: points, and those past the top (the spring mass's
        # deflection, about 50 %) written at the top instead.
        rungs = key == "rung"
        top = 10.0
        for m, colour in zip(MEASURES, ("C0", "C1", "C2", "C3")):
            ok = [r for r in pts if not math.isnan(r[m][0])]
            shown = [r for r in ok if not rungs or abs(r[m][0]) <= top]
            ax.errorbar([r["wall"] for r in shown], [abs(r[m][0]) for r in shown],
                        yerr=[r[m][1] for r in shown], fmt="o" if rungs else "o-", color=colour,
                        capsize=3, label=m)
            for r in ok:
                if rungs and abs(r[m][0]) > top:
                    ax.annotate("%s %s %+.0f %%" % (r["setting"], m, r[m][0]), (r["wall"], top),
                                color=colour, fontsize=7, xytext=(3, -10),
                                textcoords="offset points")
        floor = statistics.median(r["peak"][1] for r in pts[1:]) if len(pts) > 1 else 0
        ax.axhline(floor, color="grey", ls="--", label="chaos floor (peak, median s.e.)")
        for r in pts:
            ax.annotate(r["setting"], (r["wall"], abs(r["peak"][0])), fontsize=7,
                        xytext=(3, 3), textcoords="offset points")
        ax2 = ax.twinx()
        ax2.plot([r["wall"] for r in pts], [100 * r["ledger"] for r in pts],
                 "k^" if rungs else "k^:", label="ledger error")
        ax2.set_ylabel("ledger error [% of incident energy]")
        ax.set_xscale("log")
        ax.set_ylim(0, top if rungs else None)
        ax.set_xlabel("wall time of a run [s]")
        ax.set_ylabel("|difference from the finest| [%]")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3)
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, fontsize=7)
    fig.suptitle("Speed against accuracy over %d bags (mean ± standard error)"
                 % max(r["seeds"] for r in table), fontsize=11)
    fig.tight_layout()
    save_figure(fig, png, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--table":
        draw(read_table(sys.argv[2]), sys.argv[3])
    elif len(sys.argv) == 2:
        main(sys.argv[1])
    else:
        sys.exit(__doc__)

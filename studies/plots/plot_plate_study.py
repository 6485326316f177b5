"""When does the plate matter (scripts/plate-study.sh): for every plate and speed in OUT, the
full plate's peak force and pulse over the rigid plane's (mean of the per-seed ratios, standard
error as the error bar) against the bag-to-plate stiffness ratio and against Olsson's
impactor-to-plate mass ratio (criteria.csv, as auto computes them); and each rung's peak-force
difference from the full plate, the measurement behind auto's rule. Writes OUT/plate_study.csv,
OUT/plate_study.png and prints the table in markdown. With --table, draws the chart from a
plate_study.csv instead (docs/plate_study.csv: the table of docs/coupled_experiment.md, whose
rows pool batches of bags that are no longer on the machine).

usage: plot_plate_study.py OUT
       plot_plate_study.py --table CSV OUT.png
"""
import csv
import glob
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figures import save_figure  # noqa: E402

from spread import mean_se, pooled  # noqa: E402

RUNGS = ["rigid plane", "spring mass", "modal plate"]


def study(folder):
    rows = list(csv.DictReader(open(os.path.join(folder, "ensemble.csv"))))
    crit = list(csv.DictReader(open(os.path.join(folder, "criteria.csv"))))
    by = {(r["seed"], r["target"]): r for r in rows}
    seeds = list(dict.fromkeys(r["seed"] for r in rows))
    name = os.path.basename(folder)
    plate, speed = name.rsplit("_v", 1)
    out = {"plate": plate, "speed_m_s": 1000 * float(speed), "seeds": len(seeds),
           "stiffness_ratio": mean_se([float(c["stiffness_ratio"]) for c in crit])[0],
           "mass_ratio": mean_se([float(c["mass_ratio"]) for c in crit])[0],
           "periods_in_contact": mean_se([float(c["periods_in_contact"]) for c in crit])[0],
           "auto_pick": crit[0]["auto_pick"]}
    for key, col in (("peak", "peak_force_N"), ("pulse", "pulse_ms"), ("impulse", "impulse_Ns")):
        out[key] = mean_se([float(by[(s, "plate")][col]) / float(by[(s, "rigid plane")][col])
                            for s in seeds])
    for rung in RUNGS:
        out[rung] = mean_se([100 * (float(by[(s, rung)]["peak_force_N"]) /
                                    float(by[(s, "plate")]["peak_force_N"]) - 1) for s in seeds])
    return out


def main(out):
    studies = [study(os.path.dirname(p)) for p in sorted(glob.glob(os.path.join(out, "*_v*",
                                                                                "ensemble.csv")))]
    if not studies:
        sys.exit("plot_plate_study.py: no */ensemble.csv in " + out)
    studies.sort(key=lambda s: (s["speed_m_s"], s["stiffness_ratio"]))
    with open(os.path.join(out, "plate_study.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["plate", "speed_m_s", "seeds", "stiffness_ratio", "mass_ratio",
                    "periods_in_contact", "peak_ratio", "peak_ratio_se", "pulse_ratio",
                    "pulse_ratio_se", "impulse_ratio", "impulse_ratio_se"] +
                   [r.replace(" ", "_") + x for r in RUNGS for x in ("_peak_pct", "_peak_pct_se")]
                   + ["auto_pick"])
        for s in studies:
            w.writerow([s["plate"], s["speed_m_s"], s["seeds"], s["stiffness_ratio"],
                        s["mass_ratio"], s["periods_in_contact"], *s["peak"], *s["pulse"],
                        *s["impulse"]] + [v for r in RUNGS for v in s[r]] + [s["auto_pick"]])
    print("| plate | v0 [m/s] | bags | k_bag / k_plate | mass ratio | contact / T_1 | peak plate/rigid"
          " | pulse plate/rigid | rigid - plate [%] | spring mass - plate [%] | modal - plate [%] "
          "| auto picks (1 %) |\n|---|---|---|---|---|---|---|---|---|---|---|---|")
    for s in studies:
        print("| %s | %.0f | %d | %.3g | %.3g | %.3g | %.4f ± %.4f | %.4f ± %.4f | %+.2f ± %.2f "
              "| %+.2f ± %.2f | %+.2f ± %.2f | %s |" % (
                  s["plate"], s["speed_m_s"], s["seeds"], s["stiffness_ratio"], s["mass_ratio"],
                  s["periods_in_contact"], *s["peak"], *s["pulse"], *s["rigid plane"],
                  *s["spring mass"], *s["modal plate"], s["auto_pick"]))
    draw(studies, os.path.join(out, "plate_study.png"))


def read_table(path):
    """The studies of a plate_study.csv (the impulse columns may be absent)."""
    def pair(r, key):
        return float(r[key]), float(r[key + "_se"])
    studies = []
    for r in csv.DictReader(open(path)):
        s = {"plate": r["plate"], "speed_m_s": float(r["speed_m_s"]), "seeds": int(r["seeds"]),
             "stiffness_ratio": float(r["stiffness_ratio"]), "mass_ratio": float(r["mass_ratio"]),
             "peak": pair(r, "peak_ratio"), "pulse": pair(r, "pulse_ratio")}
        for rung in RUNGS:
            s[rung] = pair(r, rung.replace(" ", "_") + "_peak_pct")
        studies.append(s)
    if not studies:
        sys.exit("plot_plate_study.py: no rows in " + path)
    return studies


def print_pooled(studies):
    """The modal rung's peak difference from the full plate pooled over the scenes
    (spread.pooled), at 13 and 20 m/s and at every speed: what a scene the study did not run
    may expect. (The other rungs' differences follow the scene, as auto's rule models them:
    pooling them means nothing.)"""
    for name, chosen in (("13 and 20 m/s", [s for s in studies if s["speed_m_s"] > 6]),
                         ("every speed", studies)):
        for rung in ["modal plate"]:
            mu, se, tau, q, df, bound = pooled([s[rung][0] for s in chosen],
                                               [s[rung][1] for s in chosen])
            print("%s over %d scenes at %s: mean %+.2f +- %.2f %%, between-scene spread %.2f %%, "
                  "Q = %.1f on %d degrees of freedom; a new scene within %.2f %% (95 %%)"
                  % (rung, len(chosen), name, mu, se, tau, q, df, bound))


def draw(studies, png):
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    speeds = sorted({s["speed_m_s"] for s in studies})
    marks = dict(zip(speeds, "osD^v"))
    for ax, key, label in ((axes[0], "stiffness_ratio", "bag stiffness / plate stiffness"),
                           (axes[1], "mass_ratio", "impactor mass / free plate mass (Olsson)")):
        for measure, colour in (("peak", "C0"), ("pulse", "C1")):
            for v in speeds:
                pts = [s for s in studies if s["speed_m_s"] == v]
                ax.errorbar([s[key] for s in pts], [s[measure][0] for s in pts],
                            yerr=[s[measure][1] for s in pts], fmt=marks[v], color=colour,
                            capsize=3, label="%s, %.0f m/s" % (measure, v))
                for s in pts:
                    ax.annotate(s["plate"].replace("_", " "), (s[key], s[measure][0]),
                                fontsize=6, xytext=(3, 3), textcoords="offset points")
        ax.axhline(1, color="k", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("full plate / rigid plane")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    # The rule auto follows (coupling/model_ladder.cc) against each rung's measured bound,
    # |mean| + standard error of its peak difference from the full plate.
    ax = axes[2]
    for k, (rung, colour) in enumerate(zip(RUNGS, ("C0", "C1", "C2"))):
        x = [s["stiffness_ratio"] * (1 + 0.04 * (k - 1)) for s in studies]
        ax.plot(x, [abs(s[rung][0]) + s[rung][1] for s in studies], "o", color=colour,
                label=rung + ", measured")
    r = [10 ** (e / 20) for e in range(-50, 11)]
    ax.plot(r, [100 * (math.sqrt(1 + x) - 1) for x in r], ":", color="C0",
            label="two springs in series")
    ax.plot(r, [300 * (math.sqrt(1 + x) - 1) for x in r], "-", color="C0",
            label="auto: rigid plane, 3 x series")
    ax.axhline(26, color="C1", ls="-", label="auto: spring mass, 26 %")
    ax.axhline(2, color="C2", ls="-", label="auto: modal plate, 2 %")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("bag stiffness / plate stiffness")
    ax.set_ylabel("|peak - full plate's| + s.e. [%]")
    ax.set_title("each rung's error against auto's rule", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fewest, most = min(s["seeds"] for s in studies), max(s["seeds"] for s in studies)
    bags = "%d" % fewest if fewest == most else "%d to %d" % (fewest, most)
    fig.suptitle("When the plate matters: %s bags per point, mean ± standard error" % bags,
                 fontsize=11)
    fig.tight_layout()
    save_figure(fig, png, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--table":
        studies = read_table(sys.argv[2])
        draw(studies, sys.argv[3])
        print_pooled(studies)
    elif len(sys.argv) == 2:
        main(sys.argv[1])
    else:
        sys.exit(__doc__)

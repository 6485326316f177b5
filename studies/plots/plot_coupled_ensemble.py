"""Every target over bag seeds (softimpact coupled --seeds): left, each target's peak force,
pulse and impulse against the rigid plane's; right, each rung's peak force, impulse, pulse and
largest deflection against the full plate's. Mean difference over the seeds, in per cent, with
its standard error as the error bar.

usage: plot_coupled_ensemble.py OUT_PNG ENSEMBLE_CSV
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figures import save_figure  # noqa: E402

from spread import mean_se  # noqa: E402

COLUMNS = {"peak force": "peak_force_N", "pulse": "pulse_ms", "impulse": "impulse_Ns",
           "largest deflection": "max_deflection_mm"}



def differences(rows, targets, seeds, ref, measure):
    """target -> (mean, standard error) of 100 (x / x_ref - 1) over the seeds."""
    col = COLUMNS[measure]
    by = {(r["seed"], r["target"]): float(r[col]) for r in rows}
    out = {}
    for t in targets:
        if t == ref or by[(seeds[0], ref)] == 0 or by[(seeds[0], t)] == 0:
            continue  # the rigid plane has no deflection
        out[t] = mean_se([100 * (by[(s, t)] / by[(s, ref)] - 1) for s in seeds])
    return out


def panel(ax, rows, targets, seeds, ref, measures, title):
    width = 0.8 / len(measures)
    others = [t for t in targets if t != ref]
    for k, measure in enumerate(measures):
        d = differences(rows, targets, seeds, ref, measure)
        if not d:
            continue
        x = [i + (k - (len(measures) - 1) / 2) * width for i, t in enumerate(others) if t in d]
        ax.bar(x, [d[t][0] for t in others if t in d], width,
               yerr=[d[t][1] for t in others if t in d], capsize=3, label=measure)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(range(len(others)))
    ax.set_xticklabels(others)
    ax.set_ylabel("difference [%]")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)


def main(out, path):
    rows = list(csv.DictReader(open(path)))
    seeds = list(dict.fromkeys(r["seed"] for r in rows))
    targets = list(dict.fromkeys(r["target"] for r in rows))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    panel(axes[0], rows, targets, seeds, targets[0], ["peak force", "pulse", "impulse"],
          "against the rigid plane (%d bags)" % len(seeds))
    panel(axes[1], rows, targets, seeds, targets[-1],
          ["peak force", "pulse", "impulse", "largest deflection"],
          "against the full plate (%d bags)" % len(seeds))
    fig.tight_layout()
    save_figure(fig, out, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])

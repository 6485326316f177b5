"""The threshold study (scripts/threshold-study.sh, docs/damage.md): the threshold speed of
damage onset and the force on the plate at onset against the composite coupon's thickness,
mean and standard deviation over the bags, beside the delamination threshold load of a point
impact on a quasi-isotropic plate: Davies and Zhang's F = pi sqrt(32 D* G_IIc / 3) and
Suemasu's pi sqrt(32 D* G_IIc / (n + 2)) for n delaminations, with Olsson's effective bending
stiffness of the orthotropic laminate D* = sqrt(D11 D22 (A + 1) / 2),
A = (D12 + 2 D66) / sqrt(D11 D22). The laminate: [45/0/-45/90]_2s of IM7/8552 (the plate
file's defaults, fem/plate_parameters.h: E11 171.4, E22 9.08, G12 5.29 GPa, nu12 0.32;
G_IIc 788 N/m, Camanho et al. 2007).

usage: plot_threshold_study.py STUDY_DIR OUT_PNG   (prints the table it draws)
"""
import csv
import glob
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figures import save_figure  # noqa: E402

E11, E22, G12, NU12, G_IIC = 171.4e9, 9.08e9, 5.29e9, 0.32, 788.0
LAYUP = [45, 0, -45, 90] * 2
LAYUP = LAYUP + LAYUP[::-1]


def bending_stiffness(h):
    """D11, D22, D12, D66 of the laminate of thickness h (classical laminate theory)."""
    nu21 = NU12 * E22 / E11
    d = 1 - NU12 * nu21
    q11, q22, q12, q66 = E11 / d, E22 / d, NU12 * E22 / d, G12
    D = np.zeros((3, 3))
    t = h / len(LAYUP)
    for k, a in enumerate(LAYUP):
        c, s = math.cos(math.radians(a)), math.sin(math.radians(a))
        qb11 = q11 * c**4 + 2 * (q12 + 2 * q66) * s * s * c * c + q22 * s**4
        qb22 = q11 * s**4 + 2 * (q12 + 2 * q66) * s * s * c * c + q22 * c**4
        qb12 = (q11 + q22 - 4 * q66) * s * s * c * c + q12 * (s**4 + c**4)
        qb66 = (q11 + q22 - 2 * q12 - 2 * q66) * s * s * c * c + q66 * (s**4 + c**4)
        z0 = -h / 2 + k * t
        z1 = z0 + t
        w = (z1**3 - z0**3) / 3
        D[0, 0] += qb11 * w
        D[1, 1] += qb22 * w
        D[0, 1] += qb12 * w
        D[2, 2] += qb66 * w
    return D[0, 0], D[1, 1], D[0, 1], D[2, 2]


def point_load_threshold(h, n=1):
    """Suemasu's pi sqrt(32 D* G_IIc / (n + 2)); n = 1 is Davies and Zhang's."""
    d11, d22, d12, d66 = bending_stiffness(h)
    a = (d12 + 2 * d66) / math.sqrt(d11 * d22)
    d_star = math.sqrt(d11 * d22 * (a + 1) / 2)
    return math.pi * math.sqrt(32 * d_star * G_IIC / (n + 2))


def main(study, out):
    rows = []
    for path in sorted(glob.glob(os.path.join(study, "composite_*mm", "threshold.csv"))):
        h = float(re.search(r"composite_([0-9.]+)mm", path).group(1)) * 1e-3
        found = [r for r in csv.DictReader(open(path)) if r["statement"] == "bracketed"]
        v = np.array([float(r["threshold_m_s"]) for r in found])
        f = np.array([float(r["F_onset_N"]) for r in found])
        modes = sorted({r["mode"] for r in found})
        rows.append((h, v, f, modes))
    if not rows:
        sys.exit("plot_threshold_study.py: no composite_*mm/threshold.csv in " + study)
    rows.sort()
    print("| h (mm) | bags | threshold (m/s) | force at onset (N) | first modes | "
          "Davies-Zhang (N) | Suemasu n=2, 3 (N) |")
    print("|---|---|---|---|---|---|---|")
    for h, v, f, modes in rows:
        sd = lambda x: x.std(ddof=1) if x.size > 1 else float("nan")  # noqa: E731
        print("| %g | %d | %.3g +- %.2g | %.4g +- %.2g | %s | %.4g | %.4g, %.4g |" % (
            h * 1e3, v.size, v.mean(), sd(v), f.mean(), sd(f), ", ".join(modes),
            point_load_threshold(h), point_load_threshold(h, 2), point_load_threshold(h, 3)))
    hs = np.array([r[0] for r in rows]) * 1e3
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    mean = lambda x: x.mean() if x.size else np.nan  # noqa: E731
    spread = lambda x: x.std(ddof=1) if x.size > 1 else 0.0  # noqa: E731
    left.errorbar(hs, [mean(r[1]) for r in rows], yerr=[spread(r[1]) for r in rows], fmt="o-",
                  capsize=4)
    left.set_xlabel("plate thickness (mm)")
    left.set_ylabel("threshold impact speed (m/s)")
    left.set_title("the bag's threshold speed (mean, sd over bags)", fontsize=9)
    right.errorbar(hs, [mean(r[2]) for r in rows], yerr=[spread(r[2]) for r in rows], fmt="o-",
                   capsize=4, label="the bag: force on the plate at onset")
    fine = np.linspace(hs.min() * 0.8, hs.max() * 1.1, 100)
    right.plot(fine, [point_load_threshold(h * 1e-3) for h in fine], "k-",
               label="point impact, Davies-Zhang (1 delamination)")
    for n in (2, 3):
        right.plot(fine, [point_load_threshold(h * 1e-3, n) for h in fine], "k--", lw=0.8,
                   label="Suemasu, 2 and 3 delaminations" if n == 2 else None)
    right.set_xlabel("plate thickness (mm)")
    right.set_ylabel("force (N)")
    right.legend(fontsize=7)
    right.set_title("force at onset against the point-impact threshold loads", fontsize=9)
    fig.tight_layout()
    save_figure(fig, out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(*sys.argv[1:])

#!/usr/bin/env python3
"""Error against cost of the plate's three dynamic methods on one transient, plus mesh refinement.

The transient: a Gaussian force pulse (1 kN peak, sigma 10 us, centred at 50 us) along -z at the
top-face centre of the aluminium coupon (150 x 100 x 4 mm) clamped over its 125 x 75 mm window
(fem/examples/transient_coupon_aluminium.prm). Observable: the mid-plane centre deflection w(t)
for t <= 200 us. Error: max_t |w - w_ref| / max_t |w_ref|, w_ref the finest Newmark run on the
same mesh. Cost: wall time of the time stepping (plus the eigen solve for modal) as printed by
the command.

Usage: /usr/bin/python3 docs/plate_methods.py PATH/TO/softimpact [plate]  (writes docs/plate_methods.png)
  e.g. /usr/bin/python3 docs/plate_methods.py build-fem/bin/softimpact_plate_dev
"""
import os
import re
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "..", "fem", "examples", "transient_coupon_aluminium.prm")


def run(exe, work, name, method, dt, cells=(12, 8), cutoff=50e3):
    text = open(EXAMPLE).read()
    out = os.path.join(work, name)
    text = text.replace("Method = auto", f"Method = {method}")
    text = text.replace("Time step = 0", f"Time step = {dt:.6g}")
    text = text.replace("Output directory = plate-transient", f"Output directory = {out}")
    text = text.replace("Output every = 50", "Output every = 0")
    text = text.replace("Cells x = 12", f"Cells x = {cells[0]}")
    text = text.replace("Cells y = 8", f"Cells y = {cells[1]}")
    text += f"subsection Modal\n  set Frequency cut-off = {cutoff:.6g}\nend\n"
    prm = os.path.join(work, name + ".prm")
    open(prm, "w").write(text)
    log = subprocess.run(exe + [prm], check=True, capture_output=True, text=True).stdout
    m = re.search(r"wall time: prepare ([0-9.e+-]+) s, stepping ([0-9.e+-]+) s", log)
    cost = float(m.group(1)) + float(m.group(2))
    dofs = int(re.search(r"([0-9]+) dofs", log).group(1))
    data = np.genfromtxt(os.path.join(out, "transient.csv"), delimiter=",", names=True)
    dt_crit = float(re.search(r"explicit critical step ([0-9.e+-]+) s", log).group(1))
    print(f"{name:>24s}: {dofs} dofs, cost {cost:.2f} s", flush=True)
    return data["time"], data["centre_deflection_mid"], cost, dofs, dt_crit


def error(run_, ref):
    t, w = run_[0], run_[1]
    keep = t <= ref[0][-1] * (1 + 1e-12)  # the last step may overshoot the end time: no extrapolation
    t, w = t[keep], w[keep]
    wr = np.interp(t, ref[0], ref[1])
    return np.max(np.abs(w - wr)) / np.max(np.abs(ref[1]))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    exe = sys.argv[1:] if len(sys.argv) > 2 else [sys.argv[1], "plate"]
    with tempfile.TemporaryDirectory() as work:
        ref = run(exe, work, "newmark_ref", "newmark", 2.5e-8)
        dt_crit = ref[4]  # printed by the command for this mesh
        results = {"explicit": [], "newmark": [], "modal": []}
        for f in (0.9, 0.45, 0.225):
            r = run(exe, work, f"explicit_{f}", "explicit", f * dt_crit)
            results["explicit"].append((r[2], error(r, ref), f"{f} dt_c"))
        for dt in (4e-6, 2e-6, 1e-6, 5e-7, 2.5e-7, 1e-7):
            r = run(exe, work, f"newmark_{dt:g}", "newmark", dt)
            results["newmark"].append((r[2], error(r, ref), f"{dt * 1e6:g} us"))
        for cutoff in (20e3, 50e3, 100e3):
            r = run(exe, work, f"modal_{cutoff:g}", "modal", 5e-7, cutoff=cutoff)
            results["modal"].append((r[2], error(r, ref), f"{cutoff / 1e3:g} kHz"))
        mesh = []
        for cells in ((6, 4), (12, 8), (24, 16), (36, 24)):
            r = run(exe, work, f"mesh_{cells[0]}", "newmark", 2.5e-7, cells=cells)
            mesh.append((cells, r))

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    style = {"explicit": "o-", "newmark": "s-", "modal": "^-"}
    for k, pts in results.items():
        c, e, lab = zip(*pts)
        ax.loglog(c, e, style[k], label=k)
        for ci, ei, li in pts:
            ax.annotate(li, (ci, ei), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.axhline(0.01, color="gray", lw=0.8, ls="--")
    ax.set_xlabel("wall time of the run's dynamics [s] (1 core)")
    ax.set_ylabel("max |w - w_ref| / max |w_ref|")
    ax.set_title("12x8 window mesh (5481 dofs), ref: Newmark dt = 25 ns")
    ax.legend()
    finest = mesh[-1][1]
    for cells, r in mesh:
        bx.plot(r[0] * 1e6, -r[1] * 1e6, label=f"{cells[0]}x{cells[1]} window cells ({r[3]} dofs), "
                f"{100 * error(r, finest):.1f} % vs finest")
    bx.set_xlabel("t [us]")
    bx.set_ylabel("mid-plane centre deflection [um]")
    bx.set_title("mesh refinement (Newmark dt = 0.25 us)")
    bx.legend(fontsize=7)
    fig.tight_layout()
    png = os.path.join(HERE, "plate_methods.png")
    fig.savefig(png + ".tmp.png", dpi=120)
    os.replace(png + ".tmp.png", png)
    print("wrote", png)
    for k, pts in results.items():
        for c, e, lab in pts:
            print(f"{k:9s} {lab:>10s}: cost {c:7.2f} s, error {e:.2e}")
    for cells, r in mesh:
        print(f"mesh {cells}: {r[3]} dofs, peak {np.max(np.abs(r[1])):.4e} m, vs finest {error(r, finest):.2e}")


if __name__ == "__main__":
    main()

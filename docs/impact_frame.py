"""One frame of a run's ParaView series (impact.pvd) as a picture, for the docs: the frame of the
largest load, the plate's top face coloured by its deflection and the grains by the force on
them, seen from the side and from below the top face.

usage: /usr/bin/python3 docs/impact_frame.py RUN_DIR OUT_PNG
(needs Debian's python3-vtk9 to read the .vtu files; not a dependency of the build)
"""
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import vtk  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402


def read(path):
    r = vtk.vtkXMLPUnstructuredGridReader() if path.endswith(".pvtu") \
        else vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def main(d, out):
    entries = re.findall(r'timestep="([^"]+)" part="(\d)" file="([^"]+)"',
                         open(d + "/impact.pvd").read())
    frames = {}
    for t, part, f in entries:
        frames.setdefault(float(t), {})[int(part)] = d + "/" + f
    load = {t: vtk_to_numpy(read(p[1]).GetCellData().GetArray("force")).sum()
            for t, p in frames.items() if 1 in p}
    t = max(load, key=load.get)
    grains = read(frames[t][0])
    g = vtk_to_numpy(grains.GetPoints().GetData())
    n = int(vtk_to_numpy(grains.GetPointData().GetArray("radius")).size)
    g = g[:n]
    f = np.linalg.norm(vtk_to_numpy(grains.GetPointData().GetArray("force"))[:n], axis=1)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    if 2 in frames[t]:
        plate = read(frames[t][2])
        x = vtk_to_numpy(plate.GetPoints().GetData())
        u = vtk_to_numpy(plate.GetPointData().GetArray("displacement"))
        top = np.abs(x[:, 2]) < 1e-9
        sc = axes[1].tricontourf(x[top, 0] * 1e3, x[top, 1] * 1e3, -u[top, 2] * 1e3, 30,
                                 cmap="viridis")
        fig.colorbar(sc, ax=axes[1], label="deflection of the top face [mm]")
        cx, cy = 0.5 * (x[:, 0].min() + x[:, 0].max()), 0.5 * (x[:, 1].min() + x[:, 1].max())
        side = top & (np.abs(x[:, 1] - cy) < 1e-3)
        order = np.argsort(x[side, 0])
        axes[0].plot(x[side, 0][order] * 1e3, (x[side, 2] + u[side, 2])[order] * 1e3, "k-",
                     lw=1.5, label="plate's top face (y = centre)")
    else:
        cx = cy = 0.0
    near = np.abs(g[:, 1] - cy) < 3e-3
    s = axes[0].scatter(g[near, 0] * 1e3, g[near, 2] * 1e3, c=f[near], s=6, cmap="magma_r")
    fig.colorbar(s, ax=axes[0], label="force on the grain [N]")
    axes[0].set_aspect("equal")
    reach = np.abs(g[:, 0] - cx).max() * 1e3 + 3
    axes[0].set_xlim(cx * 1e3 - reach, cx * 1e3 + reach)
    axes[0].set_xlabel("x [mm]")
    axes[0].set_ylabel("z [mm]")
    axes[0].set_title("the bag's grains within 3 mm of the centre plane, t = %.3g ms" % (t * 1e3),
                      fontsize=9)
    axes[0].legend(fontsize=8, loc="upper right")
    touching = f > 0
    axes[1].scatter(g[touching & (g[:, 2] < 2.5e-3), 0] * 1e3,
                    g[touching & (g[:, 2] < 2.5e-3), 1] * 1e3, s=2, c="w", alpha=0.5)
    axes[1].set_aspect("equal")
    axes[1].set_xlabel("x [mm]")
    axes[1].set_ylabel("y [mm]")
    axes[1].set_title("the plate under the bag (white: grains on the face)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])

"""What the impact does to the plate, in pictures (docs/damage.md):

- OUT_PREFIX + "damage.png": the force on the plate and, under it, each mode's nearness to
  onset, 1 / load factor (1 = onset; comparable across criteria, unlike their indices), against
  time, window by window;
- OUT_PREFIX + "damage_map.png": plan views of the envelope over the run, the delamination
  index at each interface (what a C-scan shows, interface by interface), and the matrix and
  fibre indices of each ply (Hashin's tension and compression modes together), with the bag's
  footprint (a circle of its radius about the impact point).

usage: plot_damage.py DAMAGE_CSV MAP_CSV OUT_PREFIX BAG_RADIUS_M TITLE
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figures import save_figure  # noqa: E402


def history(path, out, title):
    rows = list(csv.DictReader(open(path)))
    if not rows:
        return
    modes = [c[: -len("_load_factor")] for c in rows[0] if c.endswith("_load_factor")]
    t = np.array([float(r["t_s"]) for r in rows]) * 1e6
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    top.step(t, [float(r["F_N"]) for r in rows], where="post", color="k")
    top.set_ylabel("force on the plate (N), window mean")
    top.set_title("Damage onset: " + title)
    for m in modes:
        factor = np.array([float(r[m + "_load_factor"]) for r in rows])
        nearness = np.where(np.isfinite(factor) & (factor > 0), 1 / factor, 0)
        bottom.plot(t, nearness, marker=".", label=m.replace("_", " "))
    bottom.axhline(1, color="r", lw=0.8, ls="--")
    bottom.text(t[0], 1.02, "onset", color="r", fontsize=8, va="bottom")
    bottom.set_ylabel("1 / load factor, at the window's end")
    bottom.set_xlabel("t (us)")
    bottom.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    save_figure(fig, out, dpi=110)


def edges(centres):
    """Cell edges from the cells' centres (midpoints; half a spacing beyond the ends)."""
    c = np.array(sorted(set(centres)))
    if c.size == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def plan_maps(path, out, radius, title):
    rows = list(csv.DictReader(open(path)))
    if not rows:
        return
    # Group: delamination per interface; matrix and fibre per ply (the pair's larger index).
    groups = {"delamination": {}, "matrix": {}, "fibre": {}}
    for r in rows:
        mode = r["mode"]
        kind = ("delamination" if mode == "delamination" else
                "matrix" if mode.startswith("matrix") else
                "fibre" if mode.startswith("fibre") else None)
        if kind is None:
            continue
        key = (int(r["ply"]), float(r["x_m"]), float(r["y_m"]))
        groups[kind][key] = max(groups[kind].get(key, 0.0), float(r["index"]))
    kinds = [k for k in groups if groups[k]]
    if not kinds:
        return
    xs = sorted({k[1] for k in groups[kinds[0]]})
    ys = sorted({k[2] for k in groups[kinds[0]]})
    ex, ey = edges(xs) * 1e3, edges(ys) * 1e3
    layers = max(max(k[0] for k in groups[kind]) for kind in kinds)
    columns = min(layers, 8)
    rows_per_kind = math.ceil(layers / columns)
    fig, axes = plt.subplots(rows_per_kind * len(kinds), columns,
                             figsize=(1.6 * columns + 1.2, 1.6 * rows_per_kind * len(kinds) + 0.8),
                             squeeze=False)
    for a in axes.flat:
        a.set_axis_off()
    for g, kind in enumerate(kinds):
        values = groups[kind]
        top = max(values.values()) or 1.0
        n = max(k[0] for k in values)
        for layer in range(1, n + 1):
            grid = np.full((len(ys), len(xs)), np.nan)
            for (ply, x, y), v in values.items():
                if ply == layer:
                    grid[ys.index(y), xs.index(x)] = v
            a = axes[g * rows_per_kind + (layer - 1) // columns, (layer - 1) % columns]
            a.set_axis_on()
            mesh = a.pcolormesh(ex, ey, grid, vmin=0, vmax=top, cmap="magma", shading="flat")
            a.add_patch(plt.Circle((0, 0), radius * 1e3, fill=False, color="c", lw=0.8))
            a.set_aspect("equal")
            a.set_xticks([])
            a.set_yticks([])
            name = ("interface %d/%d" % (layer, layer + 1) if kind == "delamination"
                    else "ply %d" % layer)
            a.set_title(name, fontsize=7)
        first = axes[g * rows_per_kind, 0]
        first.set_ylabel(kind, fontsize=9)
        fig.colorbar(mesh, ax=list(axes[g * rows_per_kind:(g + 1) * rows_per_kind].flat),
                     label=kind + " index, max", shrink=0.8)
    fig.suptitle("Envelope over the run (plan view; circle: the bag's radius, mm): " + title,
                 fontsize=9)
    save_figure(fig, out, dpi=100)


if __name__ == "__main__":
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    damage, damage_map, prefix, radius, title = sys.argv[1:]
    failed = []
    for draw, args in ((history, (damage, prefix + "damage.png", title)),
                       (plan_maps, (damage_map, prefix + "damage_map.png", float(radius),
                                    title))):
        try:
            draw(*args)
        except Exception as e:  # noqa: BLE001
            print("plot_damage.py: %s: %s" % (args[0], e), file=sys.stderr)
            failed.append(args[1])
    if failed:
        sys.exit("plot_damage.py: not drawn: " + ", ".join(failed))

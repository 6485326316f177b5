"""How every chart is saved: under a temporary name beside its place, then renamed over it, so
that a chart is whole or absent (never half written), and the figure closed."""
import os

import matplotlib.pyplot as plt


def save_figure(fig, out, dpi=110):
    folder, name = os.path.split(out)
    tmp = os.path.join(folder, "." + name + ".tmp.png")
    try:
        fig.savefig(tmp, dpi=dpi)
        os.replace(tmp, out)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.remove(tmp)

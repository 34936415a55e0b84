# SPDX-License-Identifier: Apache-2.0
"""What the plot scripts of this folder share: LABEL=FILE run arguments and writing a figure."""


def parse_run(arg):
    """'LABEL=FILE' → (label, file); a bare FILE is its own label (labels may hold '=', file names not)."""
    label, _, path = arg.rpartition("=")
    return (label or path), path


def save_figure(fig, path):
    """Writes `fig` (a matplotlib figure, its axes already filled) to the PNG `path` and says so."""
    for ax in fig.axes:
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"plot: {path}")


def pyplot():
    """matplotlib.pyplot without a display."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt

"""What the plot scripts share: Debian's matplotlib without a display, CSV rows, atomic saves.

Exit codes the CLI reads: 3 a file could not be written, 4 matplotlib is missing."""
import csv
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: F401  (the scripts take it from here)
except ImportError:
    sys.stderr.write(f"{os.path.basename(sys.argv[0])}: python3-matplotlib is missing (tools/bootstrap installs it)\n")
    sys.exit(4)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def save(fig, out, dpi):
    """Writes the figure under a temporary name, then renames it: a kill leaves no torn PNG."""
    temporary = out + ".tmp.png"
    try:
        fig.savefig(temporary, dpi=dpi)
        os.replace(temporary, out)
    except OSError as e:  # a full disk, a read-only folder: exit 3, which the CLI reports as such
        if os.path.exists(temporary):
            os.remove(temporary)
        sys.stderr.write(f"{out}: cannot write: {e.strerror}\n")
        sys.exit(3)


def legend_below(fig, ax, height_in):
    """The axes' legend under the panels, in rows of at most three, with room kept for it."""
    handles, labels = ax.get_legend_handles_labels()
    columns = min(3, len(labels))
    lines = math.ceil(len(labels) / columns)
    fig.legend(handles, labels, loc="lower center", ncol=columns, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, (0.2 * lines + 0.15) / height_in, 1, 1))

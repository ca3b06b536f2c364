"""Helpers shared by the plotting scripts (plot_run.py, plot_saturated.py, plot_drainage.py)."""
import os
import sys


def fail(message):
    """Prints 'SCRIPT: error: message' to stderr and exits with status 2 (bad input)."""
    print(f"{os.path.basename(sys.argv[0])}: error: {message}", file=sys.stderr)
    sys.exit(2)


def read_xy(path):
    """The first two columns of a granflow profile CSV ('#' comments, an 'x,...' header)."""
    xs, ys = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or line.startswith("x"):
                continue
            x, y = line.strip().split(",")[:2]
            xs.append(float(x))
            ys.append(float(y))
    return xs, ys

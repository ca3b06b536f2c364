#!/usr/bin/python3
"""Plots a porous drainage run (solver two_phase with a porous section) to PNG, as the
dissertation's §5.4 organises its figures:

  RUN/phreatic_surfaces.png  the phreatic surface (pore-water pressure 0 in the medium) at every
                             profile time on one chart, with the free surface (gamma = 0.5) of
                             the clear water and the porous zone shaded (Figs 5.5-5.9)
  RUN/reservoir_level.png    the clear-water level at the upstream wall against time (Fig 5.11)
                             and, where monitored, the water volume drained through the domain's
                             sides (-boundary_inflow)

  scripts/plot_drainage.py RUN [--porous X0,X1]

Reads RUN/profiles/{phreatic,free_surface}_t*.csv and RUN/monitors.csv (monitors
residual_height, boundary_inflow; boundary_inflow may be missing). --porous shades the porous
zone (default -2.43,0: the urea cases). Needs python3-matplotlib (scripts/install-deps.sh).
"""
import argparse
import csv
import glob
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_common import fail, read_xy  # noqa: E402


def times_of(run, kind):
    found = {}
    for path in glob.glob(os.path.join(run, "profiles", f"{kind}_t*.csv")):
        match = re.search(rf"{kind}_t([0-9.]+)\.csv$", path)
        if match:
            found[float(match.group(1))] = path
    return dict(sorted(found.items()))


def label_of(seconds):
    return f"{seconds / 60:g} min" if seconds >= 60 else f"{seconds:g} s"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run")
    parser.add_argument("--porous", default="-2.43,0", help="x0,x1 of the porous zone to shade")
    args = parser.parse_args()
    run = args.run
    monitors = os.path.join(run, "monitors.csv")
    if not os.path.isfile(monitors):
        fail(f"{monitors}: no such file (is '{run}' a run folder?)")
    try:
        x0, x1 = (float(v) for v in args.porous.split(","))
    except ValueError:
        fail(f"--porous: expected two numbers 'x0,x1', got '{args.porous}'")

    phreatic = times_of(run, "phreatic")
    if not phreatic:
        fail(f"{run}/profiles: no phreatic_t*.csv (does the case have profile_times and a porous section?)")
    free = times_of(run, "free_surface")
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.axvspan(x0, x1, color="0.9", label="porous zone")
    colours = plt.cm.viridis([i / max(1, len(phreatic) - 1) for i in range(len(phreatic))])
    for colour, (t, path) in zip(colours, phreatic.items()):
        xs, zs = read_xy(path)
        ax.plot(xs, zs, color=colour, label=f"phreatic, {label_of(t)}")
        if t in free:
            fx, fz = read_xy(free[t])
            ax.plot(fx, fz, color=colour, linestyle=":", linewidth=1)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(f"{os.path.basename(os.path.normpath(run))}: phreatic surface (solid), free surface (dotted)")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    out = os.path.join(run, "phreatic_surfaces.png")
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")

    with open(monitors) as f:
        rows = list(csv.DictReader(f))
    if not rows or "residual_height" not in rows[0]:
        fail(f"{monitors}: no residual_height column (add it to output.monitors)")
    t_min = [float(r["time"]) / 60 for r in rows]
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t_min, [float(r["residual_height"]) for r in rows], color="tab:blue")
    ax.set_xlabel("t (min)")
    ax.set_ylabel("clear-water level at the upstream wall (m)", color="tab:blue")
    if "boundary_inflow" in rows[0]:
        drained = ax.twinx()
        drained.plot(t_min, [-float(r["boundary_inflow"]) for r in rows], color="tab:red")
        drained.set_ylabel("water drained through the sides (m$^2$)", color="tab:red")
    ax.set_title("reservoir level (Fig 5.11)")
    fig.tight_layout()
    out = os.path.join(run, "reservoir_level.png")
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()

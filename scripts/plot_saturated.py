#!/usr/bin/python3
"""Plots a coupled-mixture run (solver coupled_mixture) to PNG, as the dissertation's chapter 6
organises its figures:

  RUN/mixture_and_water.png  one panel per profile time: the mixture's gamma = 0.5 profile and
                             the pore water's phreatic surface (and free surface), as Fig 6.10
  RUN/volumes.png            volume lost upstream and gained downstream of the gate, the mixture
                             and water discharges through the gate section (Fig 7.1), the front
                             position (Fig 6.8) and the mixture's largest speed

  scripts/plot_saturated.py RUN [--xlim X0,X1]

Reads profiles/{profile,phreatic,free_surface}_t*.csv and monitors.csv (monitors upstream_volume,
downstream_volume, gate_discharge, water_gate_discharge, front, mixture_max_speed; those missing
are left out). Needs python3-matplotlib (scripts/install-deps.sh).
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


def profile_times(run):
    times = []
    for path in glob.glob(os.path.join(run, "profiles", "profile_t*.csv")):
        match = re.search(r"profile_t([0-9.]+)\.csv$", path)
        if match:
            times.append(match.group(1))
    return sorted(times, key=float)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run")
    parser.add_argument("--xlim", default=None, help="x0,x1 of the profile panels")
    args = parser.parse_args()
    run = args.run.rstrip("/")
    times = profile_times(run)
    if not times:
        fail(f"{run}: no profiles/profile_t*.csv (set output.profile_times)")
    columns = min(len(times), 2)
    rows = (len(times) + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(7 * columns, 2.4 * rows), squeeze=False)
    for n, stamp in enumerate(times):
        ax = axes[n // columns][n % columns]
        x, h = read_xy(os.path.join(run, "profiles", f"profile_t{stamp}.csv"))
        ax.plot(x, h, color="saddlebrown", label="mixture (gamma = 0.5)")
        for name, style, label in (("phreatic", "b-", "phreatic surface"),
                                   ("free_surface", "c:", "water free surface")):
            path = os.path.join(run, "profiles", f"{name}_t{stamp}.csv")
            if os.path.exists(path):
                px, pz = read_xy(path)
                ax.plot(px, pz, style, lw=1.0, label=label)
        ax.set_title(f"t = {float(stamp):g} s", fontsize=9)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
        ax.grid(alpha=0.3)
        if args.xlim:
            ax.set_xlim(*[float(v) for v in args.xlim.split(",")])
        if n == 0:
            ax.legend(fontsize=7)
    for n in range(len(times), rows * columns):
        axes[n // columns][n % columns].axis("off")
    fig.tight_layout()
    out = os.path.join(run, "mixture_and_water.png")
    fig.savefig(out, dpi=110)
    print(f"plot_saturated.py: wrote {out}")

    path = os.path.join(run, "monitors.csv")
    if not os.path.exists(path):
        fail(f"{run}: no monitors.csv")
    with open(path) as f:
        data = list(csv.DictReader(f))
    if not data:
        fail(f"{path}: no rows")
    t = [float(r["time"]) for r in data]

    def series(name):
        return [float(r[name]) for r in data] if name in data[0] else None

    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    up, down = series("upstream_volume"), series("downstream_volume")
    if up and down:
        axes[0].plot(t, [up[0] - v for v in up], label="volume lost upstream")
        axes[0].plot(t, [v - down[0] for v in down], "--", label="volume gained downstream")
    axes[0].set_ylabel("mixture volume (m^2)")
    for name, label in (("gate_discharge", "mixture discharge at the gate"),
                        ("water_gate_discharge", "pore-water discharge at the gate")):
        values = series(name)
        if values:
            axes[1].plot(t, values, label=label)
    axes[1].set_ylabel("discharge (m^2/s)")
    front, speed = series("front"), series("mixture_max_speed")
    if front:
        axes[2].plot(t, front, label="front x (m)")
    if speed:
        axes[2].plot(t, speed, label="mixture max |u| (m/s)")
    axes[2].set_xlabel("t (s)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(run, "volumes.png")
    fig.savefig(out, dpi=110)
    print(f"plot_saturated.py: wrote {out}")


if __name__ == "__main__":
    main()

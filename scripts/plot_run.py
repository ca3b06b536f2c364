#!/usr/bin/python3
"""Plots granflow run folders to PNG: the gamma = 0.5 interface profiles h(x) at every profile
time (one chart, runs distinguished by line style, times by colour) and the front position
against time (the `front` monitor); a panel that no run has data for is left out.

  scripts/plot_run.py RUN [RUN ...] [--out FILE.png] [--title TEXT] [--labels A,B,...]
                      [--xlim X0,X1] [--times T1,T2,...|last]
                      [--reference-front CSV:TCOL:XCOL[:TSCALE:XSCALE]]

--times keeps the profiles at those times (to 1e-6 s) or each run's last one (a final deposit).

Default output: RUN/profiles.png for one run, ./runs.png for several. Needs python3-matplotlib
(Debian), installed by scripts/install-deps.sh. Reads profiles/profile_t*.csv and monitors.csv;
a run without them is an error naming the folder.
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


def read_profiles(run):
    files = glob.glob(os.path.join(run, "profiles", "profile_t*.csv"))
    profiles = []
    for path in files:
        match = re.search(r"profile_t([0-9.eE+-]+)\.csv$", path)
        if not match:
            continue
        xs, hs = read_xy(path)
        profiles.append((float(match.group(1)), xs, hs))
    return sorted(profiles)


def read_monitor(run, column):
    path = os.path.join(run, "monitors.csv")
    if not os.path.exists(path):
        return [], []
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows or column not in rows[0]:
        return [], []
    return [float(r["time"]) for r in rows], [float(r[column]) for r in rows]


def select_times(profiles, wanted, run):
    """The profiles at the times of `wanted` ("T1,T2,..." or "last"); all when it is None."""
    if not wanted or not profiles:
        return profiles
    if wanted == "last":
        return profiles[-1:]
    try:
        times = [float(v) for v in wanted.split(",")]
    except ValueError:
        fail(f"--times {wanted!r}: expected numbers separated by commas, or last")
    chosen = [p for p in profiles if any(abs(p[0] - t) <= 1e-6 for t in times)]
    if len(chosen) != len(times):
        have = ", ".join(f"{p[0]:g}" for p in profiles)
        fail(f"{run}: --times {wanted}: not every time has a profile (there are: {have})")
    return chosen


def read_reference_front(spec):
    """([t], [x]) of --reference-front CSV:TCOL:XCOL[:TSCALE:XSCALE]."""
    parts = spec.split(":")
    if len(parts) < 3:
        fail(f"--reference-front {spec!r}: expected CSV:TCOL:XCOL[:TSCALE:XSCALE]")
    path, tcol, xcol = parts[0], parts[1], parts[2]
    tscale = float(parts[3]) if len(parts) > 3 else 1.0
    xscale = float(parts[4]) if len(parts) > 4 else 1.0
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return [float(r[tcol]) * tscale for r in rows], [float(r[xcol]) * xscale for r in rows]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--out")
    parser.add_argument("--title", default="")
    parser.add_argument("--labels")
    parser.add_argument("--xlim")
    parser.add_argument("--reference-front")
    parser.add_argument("--times", help="T1,T2,... or last: the profiles to draw (default all)")
    args = parser.parse_args()
    labels = args.labels.split(",") if args.labels else [os.path.basename(os.path.normpath(r)) for r in args.runs]
    if len(labels) != len(args.runs):
        fail(f"--labels has {len(labels)} names for {len(args.runs)} runs")
    out = args.out or (os.path.join(args.runs[0], "profiles.png") if len(args.runs) == 1 else "runs.png")

    # Read everything first: a panel with nothing to draw (no run has a `front` monitor, or none
    # has profiles) is left out rather than drawn empty with matplotlib's "no artists" warning.
    data = []
    for run in args.runs:
        if not os.path.isdir(run):
            fail(f"{run}: no such run folder")
        profiles = select_times(read_profiles(run), args.times, run)
        times, fronts = read_monitor(run, "front")
        if not profiles and not times:
            fail(f"{run}: no profiles/profile_t*.csv and no front monitor to plot")
        data.append((profiles, times, fronts))
    reference = read_reference_front(args.reference_front) if args.reference_front else None
    draw_profiles = any(profiles for profiles, _, _ in data)
    draw_front = reference is not None or any(times for _, times, _ in data)
    for name, drawn, what in (("profile", draw_profiles, "profiles/profile_t*.csv"),
                              ("front", draw_front, "front monitor")):
        if not drawn:
            print(f"plot_run.py: no run has a {what}: {name} panel left out")
    if draw_profiles and draw_front:
        fig, (ax_profiles, ax_front) = plt.subplots(2, 1, figsize=(10, 8),
                                                    gridspec_kw={"height_ratios": [3, 2]})
    else:
        fig, ax = plt.subplots(1, 1, figsize=(10, 5))
        ax_profiles, ax_front = (ax, None) if draw_profiles else (None, ax)
    styles = ["-", "--", ":", "-."]
    for index, ((profiles, times, fronts), label) in enumerate(zip(data, labels)):
        # Times by colour; a run with a single profile (a final deposit) gets a colour of its own.
        colours = ([f"C{index % 10}"] if len(profiles) == 1 else
                   plt.cm.viridis([i / max(1, len(profiles) - 1) for i in range(len(profiles))]))
        for (t, xs, hs), colour in zip(profiles, colours):
            ax_profiles.plot(xs, hs, styles[index % len(styles)], color=colour, lw=1.2,
                             label=f"{label} t = {t:g} s")
        if times:
            ax_front.plot(times, fronts, styles[index % len(styles)], label=label)
    if reference:
        ax_front.plot(*reference, "ko", label="reference")
    if ax_profiles:
        ax_profiles.set_xlabel("x (m)")
        ax_profiles.set_ylabel("interface height h (m), γ = 0.5")
        if args.xlim:
            ax_profiles.set_xlim(*[float(v) for v in args.xlim.split(",")])
        ax_profiles.legend(fontsize=7, ncol=2)
        ax_profiles.grid(alpha=0.3)
    if ax_front:
        ax_front.set_xlabel("t (s)")
        ax_front.set_ylabel("front x (m)")
        ax_front.legend(fontsize=8)
        ax_front.grid(alpha=0.3)
    (ax_profiles or ax_front).set_title(args.title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"plot_run.py: wrote {out}")


if __name__ == "__main__":
    main()

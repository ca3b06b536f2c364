#!/usr/bin/python3
"""Plots a groundwater run (solver richards) to PNG:

  RUN/phreatic_surfaces.png  the phreatic surface (h = 0, profiles/phreatic_t*.csv) at every
                             profile time on one chart of the section, with the soil regions,
                             the source regions (wells, drains) and the patches of the sides
                             drawn from RUN/case.yaml
  RUN/groundwater_fluxes.png the rate through each boundary, patch and source against time
                             (the <name>_inflow / <name>_outflow monitors; outflows drawn
                             negative), and below it the cumulative volumes (<name>_*_volume,
                             storage_change) with the balance residual in the legend

  scripts/plot_groundwater.py RUN

2-D runs (a 3-D run's surfaces are drawn against x only). Reads RUN/case.yaml,
RUN/monitors.csv and RUN/profiles/phreatic_t*.csv. Needs python3-matplotlib and python3-yaml
(scripts/install-deps.sh).
"""
import argparse
import csv
import glob
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402
from plot_common import fail, read_xy  # noqa: E402

try:
    import yaml
except ImportError:  # the regions are then left out
    yaml = None


def time_unit(end):
    """(divisor, label) for times up to `end` seconds."""
    if end >= 5 * 86400:
        return 86400.0, "days"
    if end >= 5 * 3600:
        return 3600.0, "h"
    if end >= 300:
        return 60.0, "min"
    return 1.0, "s"


def surfaces_of(run):
    found = {}
    for path in glob.glob(os.path.join(run, "profiles", "phreatic_t*.csv")):
        match = re.search(r"phreatic_t([0-9.]+)\.csv$", path)
        if match:
            found[float(match.group(1))] = path
    return dict(sorted(found.items()))


def read_monitors(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail(f"{path}: no rows")
    return {key: [float(row[key]) for row in rows] for key in rows[0]}


def draw_regions(axes, case):
    """Soil regions (grey), source regions (blue: wells, green: drains), patches (thick edges)."""
    richards = case.get("richards", {}) if case else {}
    for region in richards.get("soil_regions", []) or []:
        (x0, z0), (x1, z1) = region["min"][:2], region["max"][:2]
        axes.add_patch(Rectangle((x0, z0), x1 - x0, z1 - z0, color="0.85", zorder=0))
        axes.text(x0 + 0.5, z1 - 0.5, region["soil"], va="top", fontsize=8, color="0.4")
    for source in richards.get("sources", []) or []:
        colour = "tab:green" if source.get("type") == "drain" else "tab:blue"
        shape = source.get("region", {})
        if shape.get("type") == "box":
            (x0, z0), (x1, z1) = shape["min"][:2], shape["max"][:2]
            axes.add_patch(Rectangle((x0, z0), x1 - x0, z1 - z0, color=colour, alpha=0.5,
                                     zorder=1, label=f"{source['name']} ({source['type']})"))
        elif shape.get("type") == "disk":
            axes.add_patch(Circle(shape["centre"][:2], shape["radius"], color=colour, alpha=0.5,
                                  zorder=1, label=f"{source['name']} ({source['type']})"))
    grid = case.get("grid", {}) if case else {}
    origin = grid.get("origin", [0.0, 0.0])
    extent = grid.get("extent", [1.0, 1.0])
    x_lo, x_hi = origin[0], origin[0] + extent[0]
    z_lo, z_hi = origin[-1], origin[-1] + extent[-1]
    for side, condition in (richards.get("boundaries", {}) or {}).items():
        if not isinstance(condition, dict):
            continue
        for patch in condition.get("patches", []) or []:
            if side in ("x_min", "x_max"):
                x = x_lo if side == "x_min" else x_hi
                z0, z1 = patch.get("z", [z_lo, z_hi])
                axes.plot([x, x], [z0, z1], lw=5, alpha=0.6, solid_capstyle="butt",
                          label=f"{patch['name']} ({patch['type']})")
            elif side in ("z_min", "z_max"):
                z = z_lo if side == "z_min" else z_hi
                x0, x1 = patch.get("x", [x_lo, x_hi])
                axes.plot([x0, x1], [z, z], lw=5, alpha=0.6, solid_capstyle="butt",
                          label=f"{patch['name']} ({patch['type']})")
    axes.set_xlim(x_lo, x_hi)
    axes.set_ylim(z_lo, z_hi)


def plot_surfaces(run, case, unit):
    surfaces = surfaces_of(run)
    if not surfaces:
        fail(f"{run}: no profiles/phreatic_t*.csv (output.profile_times, phreatic_surface)")
    figure, axes = plt.subplots(figsize=(10, 4.5))
    draw_regions(axes, case)
    colours = plt.cm.viridis([i / max(1, len(surfaces) - 1) for i in range(len(surfaces))])
    for colour, (t, path) in zip(colours, surfaces.items()):
        x, z = read_xy(path)
        axes.plot(x, z, color=colour, label=f"t = {t / unit[0]:g} {unit[1]}")
    axes.set_xlabel("x (m)")
    axes.set_ylabel("z (m)")
    axes.set_title(f"{case.get('name', os.path.basename(run)) if case else run}: phreatic surface "
                   "(h = 0)")
    axes.legend(fontsize=7, ncol=2, loc="upper right")
    figure.tight_layout()
    out = os.path.join(run, "phreatic_surfaces.png")
    figure.savefig(out, dpi=120)
    plt.close(figure)
    return out


def plot_fluxes(run, monitors, unit):
    time = [t / unit[0] for t in monitors["time"]]
    rates = [k for k in monitors if re.search(r"_(inflow|outflow)$", k)]
    volumes = [k for k in monitors if re.search(r"_(inflow|outflow)_volume$", k)]
    if not rates and not volumes:
        fail(f"{run}: monitors.csv has no <boundary>_inflow / _outflow columns")
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for key in rates:
        values = monitors[key]
        if not any(values):
            continue
        sign = -1.0 if key.endswith("_outflow") else 1.0
        top.plot(time, [sign * v for v in values], label=key + (" (-)" if sign < 0 else ""))
    top.axhline(0.0, color="0.5", lw=0.5)
    top.set_ylabel("rate (m³/s; 2-D: per metre)")
    top.set_title("flux through each boundary and source: inflow > 0, outflow < 0")
    top.legend(fontsize=7)
    for key in volumes:
        values = monitors[key]
        if any(values):
            sign = -1.0 if "_outflow_" in key else 1.0
            bottom.plot(time, [sign * v for v in values],
                        label=key + (" (-)" if sign < 0 else ""))
    if "storage_change" in monitors:
        residual = monitors.get("balance_residual", [float("nan")])[-1]
        bottom.plot(time, monitors["storage_change"], "k--",
                    label=f"storage_change (balance residual {residual:.1e})")
    bottom.axhline(0.0, color="0.5", lw=0.5)
    bottom.set_xlabel(f"t ({unit[1]})")
    bottom.set_ylabel("cumulative volume (m³; 2-D: per metre)")
    bottom.legend(fontsize=7)
    figure.tight_layout()
    out = os.path.join(run, "groundwater_fluxes.png")
    figure.savefig(out, dpi=120)
    plt.close(figure)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run")
    args = parser.parse_args()
    run = args.run
    monitors_path = os.path.join(run, "monitors.csv")
    if not os.path.exists(monitors_path):
        fail(f"{run}: no monitors.csv")
    case = None
    case_path = os.path.join(run, "case.yaml")
    if yaml and os.path.exists(case_path):
        with open(case_path) as f:
            case = yaml.safe_load(f)
    if case and case.get("solver", {}).get("type") != "richards":
        fail(f"{run}: not a richards run")
    monitors = read_monitors(monitors_path)
    unit = time_unit(monitors["time"][-1])
    print(plot_surfaces(run, case, unit))
    print(plot_fluxes(run, monitors, unit))


if __name__ == "__main__":
    main()

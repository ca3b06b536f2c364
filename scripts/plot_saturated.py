#!/usr/bin/python3
"""Plots a coupled-mixture run (solver coupled_mixture) to PNG, as the dissertation's chapter 6
organises its figures:

  RUN/mixture_and_water.png  one panel per profile time: the mixture's gamma = 0.5 profile and
                             the pore water's phreatic surface (and free surface), as Fig 6.10
  RUN/volumes.png            volume lost upstream and gained downstream of the gate, the mixture
                             and water discharges through the gate section (Fig 7.1), the front
                             position (Fig 6.8) and the mixture's largest speed
  RUN/velocity.png           the mixture's speed and velocity vectors at the profile times that
                             have a VTK frame (fields.pvd with the field "velocity"), as Fig 6.9;
                             the largest speed (and, with a gate, the largest downstream of it)
                             is printed for each

  scripts/plot_saturated.py RUN [--xlim X0,X1]

A run whose solver (manifest.yaml's `solver`, else case.yaml's solver.type) is not
coupled_mixture is refused with a one-line error, exit status 2, and nothing is written.

Reads profiles/{profile,phreatic,free_surface}_t*.csv and monitors.csv (monitors upstream_volume,
downstream_volume, gate_discharge, water_gate_discharge, front, mixture_max_speed; those missing
are left out) and the VTK frames (fields.pvd; velocity.png is skipped, with a message, where no
frame falls on a profile time) and the gate's position from case.yaml. Needs python3-matplotlib,
python3-numpy and python3-yaml (scripts/install-deps.sh).
"""
import argparse
import csv
import glob
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_common import fail, read_pvtr, read_xy, vtk_frames  # noqa: E402


def profile_times(run):
    times = []
    for path in glob.glob(os.path.join(run, "profiles", "profile_t*.csv")):
        match = re.search(r"profile_t([0-9.]+)\.csv$", path)
        if match:
            times.append(match.group(1))
    return sorted(times, key=float)


def run_solver(run):
    """The solver type of a run folder: manifest.yaml's `solver`, else case.yaml's solver.type;
    None when neither says."""
    path = os.path.join(run, "manifest.yaml")
    if os.path.exists(path):
        with open(path) as f:
            match = re.search(r'^solver: "([^"]*)"', f.read(), re.MULTILINE)
        if match:
            return match.group(1)
    path = os.path.join(run, "case.yaml")
    if os.path.exists(path):
        import yaml

        with open(path) as f:
            case = yaml.safe_load(f)
        solver = case.get("solver") if isinstance(case, dict) else None
        if isinstance(solver, dict) and solver.get("type"):
            return str(solver["type"])
    return None


def panel_grid(count):
    """A figure of `count` profile-like panels in up to two columns: (fig, axes, columns)."""
    columns = min(count, 2)
    rows = (count + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(7 * columns, 2.4 * rows), squeeze=False)
    return fig, axes, columns


def save_panels(fig, axes, used, out):
    """Blanks the panels past `used`, writes the figure to `out` and says so."""
    rows, columns = axes.shape
    for n in range(used, rows * columns):
        axes[n // columns][n % columns].axis("off")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"plot_saturated.py: wrote {out}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run")
    parser.add_argument("--xlim", default=None, help="x0,x1 of the profile panels")
    args = parser.parse_args()
    run = args.run.rstrip("/")
    # Refuse anything but a coupled run before writing a file: a dry run's profiles would give
    # three plausible-looking PNGs with no pore water in them.
    if not os.path.isdir(run):
        fail(f"{run}: no such run folder")
    solver = run_solver(run)
    if solver != "coupled_mixture":
        what = f'its solver is "{solver}"' if solver else "it has no manifest.yaml or case.yaml naming its solver"
        fail(f"{run}: not a coupled-mixture run ({what}; this script plots solver coupled_mixture "
             "only, scripts/plot_run.py plots the others); nothing written")
    times = profile_times(run)
    if not times:
        fail(f"{run}: no profiles/profile_t*.csv (set output.profile_times)")
    fig, axes, columns = panel_grid(len(times))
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
    save_panels(fig, axes, len(times), os.path.join(run, "mixture_and_water.png"))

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
    plot_velocity(run, times, args.xlim)


def gate_position(run):
    """x of the gate from the run's case.yaml (None without a gate or a case.yaml)."""
    import yaml

    path = os.path.join(run, "case.yaml")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        case = yaml.safe_load(f)
    gate = case.get("gate") if isinstance(case, dict) else None
    return float(gate["position"]) if isinstance(gate, dict) and "position" in gate else None


def plot_velocity(run, times, xlim):
    """velocity.png: |u| of the mixture (where gamma > 0.5), every few cells' vector, and the
    gamma = 0.5 contour, one panel per profile time with a frame (Fig 6.9)."""
    import numpy as np

    frames = vtk_frames(run)
    chosen = []
    for stamp in times:
        match = [path for t, path in frames if abs(t - float(stamp)) <= 1e-6 * max(1.0, t)]
        if match:
            chosen.append((float(stamp), match[0]))
    if not chosen:
        print(f"plot_saturated.py: {run}: no VTK frame at a profile time; velocity.png skipped")
        return
    gate = gate_position(run)
    top = 0.0
    panels = []
    for t, path in chosen:
        arrays, xf, zf = read_pvtr(path)
        if "velocity" not in arrays or "gamma" not in arrays:
            fail(f"{path}: no 'velocity' or 'gamma' field (add them to output.fields)")
        gamma, u = arrays["gamma"], arrays["velocity"]
        speed, mixture = np.hypot(u[:, :, 0], u[:, :, 1]), gamma > 0.5
        if not mixture.any():
            print(f"plot_saturated.py: t = {t:g} s: no cell with gamma > 0.5; panel left out")
            continue
        top = max(top, float(speed[mixture].max()))
        panels.append((t, xf, zf, gamma, u, np.ma.masked_where(gamma <= 0.5, speed)))
    if not panels:
        print(f"plot_saturated.py: {run}: no frame holds the mixture; velocity.png skipped")
        return
    fig, axes, columns = panel_grid(len(panels))
    for n, (t, xf, zf, gamma, u, speed) in enumerate(panels):
        ax = axes[n // columns][n % columns]
        mesh = ax.pcolormesh(xf, zf, speed, vmin=0.0, vmax=top, cmap="viridis", shading="flat")
        xc, zc = 0.5 * (xf[1:] + xf[:-1]), 0.5 * (zf[1:] + zf[:-1])
        ax.contour(xc, zc, gamma, levels=[0.5], colors="k", linewidths=0.8)
        step_x, step_z = max(1, len(xc) // 60), max(1, len(zc) // 12)
        keep = (gamma > 0.5)[::step_z, ::step_x]
        X, Z = np.meshgrid(xc[::step_x], zc[::step_z])
        ax.quiver(X[keep], Z[keep], u[::step_z, ::step_x, 0][keep], u[::step_z, ::step_x, 1][keep],
                  color="white", scale=20.0, width=0.002)
        largest = float(speed.max())
        where = np.unravel_index(int(np.argmax(speed)), speed.shape)
        line = (f"t = {t:g} s: largest mixture speed {largest:.12g} m/s at x = "
                f"{xc[where[1]]:.4g}, z = {zc[where[0]]:.4g} m")
        title = f"t = {t:g} s: largest mixture speed {largest:.2f} m/s"
        if gate is not None:
            downstream = float(speed.filled(0.0)[:, xc > gate].max(initial=0.0))
            line += f"; downstream of the gate {downstream:.12g} m/s"
            title += f" (downstream of the gate {downstream:.2f})"
            ax.axvline(gate, color="grey", ls="--", lw=0.8)
        print(f"plot_saturated.py: {line}")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
        ax.set_aspect("auto")
        if xlim:
            ax.set_xlim(*[float(v) for v in xlim.split(",")])
        fig.colorbar(mesh, ax=ax, label="|u| (m/s)")
    save_panels(fig, axes, len(panels), os.path.join(run, "velocity.png"))


if __name__ == "__main__":
    main()

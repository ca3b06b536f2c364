#!/usr/bin/python3
"""The μs sweep of the dissertation's §4.10.1 (Fig 4.13a) through granflow.sweep: the Mangeney
et al. glass-bead collapse on a horizontal channel (cases/mangeney_slope0_mui.yaml, μ(I) with
(μs, μ2, I0) = (0.48, 0.73, 0.279)), μs over the dissertation's range [0.38, 0.48] with μ2 and
I0 kept, and a plot of each variant's front against time and its last profile h(x).

    examples/python/mangeney_sweep.py                     # the full runs, to t = 1.2 s
    examples/python/mangeney_sweep.py --end 0.2 --jobs 2  # cut short (profiles up to 0.2 s)
    examples/python/mangeney_sweep.py --cells 240 32      # a coarser grid (5 mm cells)

The runs go to runs/mangeney_mu_s_sweep[_endT][_NXxNZ]/<variant> (--folder); a second call
reuses the finished ones. Prints the sweep's table and writes the figure to FOLDER/fronts.png
(--out).
Expected (docs/validation.md, Mangeney sweeps; Fig 4.13a): less friction runs further, so the
front at the end moves forward as μs goes down, by 47.4 mm from μs = 0.48 to 0.38, and the column
at the back wall ends lower. The script prints the run-out difference it got.
"""

import argparse
import os
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

import granflow  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
MU_S_KEY = "materials.beads.mu_s"


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--case", default=str(REPO / "cases" / "mangeney_slope0_mui.yaml"),
                        help="the base case (default: %(default)s)")
    parser.add_argument("--mu-s", type=float, nargs="+", default=[0.38, 0.43, 0.48],
                        help="the μs values (default: %(default)s)")
    parser.add_argument("--end", type=float, default=None,
                        help="end time in s (default: the case's, 1.2 s); profile times past "
                             "it are dropped")
    parser.add_argument("--cells", type=int, nargs=2, default=None, metavar=("NX", "NZ"),
                        help="another grid (default: the case's 480 x 64, 2.5 mm cells)")
    parser.add_argument("--jobs", type=int, default=2, help="runs at once (default 2)")
    parser.add_argument("--ranks", type=int, default=1, help="MPI ranks per run (default 1)")
    parser.add_argument("--folder", default=None,
                        help="sweep folder (default: runs/mangeney_mu_s_sweep, with _endT and "
                             "_NXxNZ for --end and --cells, so that short runs keep apart)")
    parser.add_argument("--out", default=None, help="figure (default: FOLDER/fronts.png)")
    return parser.parse_args()


def fixed_overrides(case_path, end, cells):
    """Single-valued sweep parameters for a shortened or coarsened run: time.end, the profile
    times up to it (a profile time past the end is refused by the case check), grid.cells."""
    with open(case_path, encoding="utf-8") as f:
        case = yaml.safe_load(f)
    fixed = {}
    if end is not None:
        fixed["time.end"] = [end]
        kept = [t for t in case.get("output", {}).get("profile_times", []) if t <= end]
        fixed["output.profile_times"] = [kept]  # one value: the list itself
    if cells is not None:
        fixed["grid.cells"] = [list(cells)]
    return fixed


def plot(table, out):
    figure, (fronts, deposits) = plt.subplots(1, 2, figsize=(12, 4.5))
    furthest = 0.0
    for _, row in table.iterrows():
        if row["status"] not in ("completed", "reused"):
            continue
        run = granflow.read_run(row["folder"])
        label = f"μs = {row[MU_S_KEY]:g}"
        monitors = run.monitors
        fronts.plot(monitors["time"], monitors["front"], label=label)
        furthest = max(furthest, monitors["front"].max())
        if run.profile_times:
            last = run.profile_times[-1]
            profile = run.profile(last, kind="profile")
            deposits.plot(profile["x"], profile["h"], label=f"{label}, t = {last:g} s")
    fronts.set_xlabel("t (s)")
    fronts.set_ylabel("front x_f (m)")
    fronts.set_title("front position (monitor `front`)")
    deposits.set_xlabel("x (m)")
    deposits.set_ylabel("h (m)")
    deposits.set_title("last profile h(x)")
    deposits.set_xlim(-0.2, furthest + 0.1)  # the column starts at x = -0.2 m
    for axes in (fronts, deposits):
        axes.grid(True, alpha=0.3)
        axes.legend()
    figure.suptitle("Mangeney et al., slope 0°, μ(I): sensitivity to μs (dissertation §4.10.1)")
    figure.tight_layout()
    figure.savefig(out, dpi=120)


def main():
    args = parse_arguments()
    parameters = {MU_S_KEY: args.mu_s}
    parameters.update(fixed_overrides(args.case, args.end, args.cells))
    folder = args.folder or ("runs/mangeney_mu_s_sweep" +
                             (f"_end{args.end:g}" if args.end is not None else "") +
                             (f"_{args.cells[0]}x{args.cells[1]}" if args.cells else ""))
    began = time.monotonic()
    table = granflow.sweep(args.case, parameters, ranks=args.ranks, jobs=args.jobs,
                           folder=folder)
    elapsed = time.monotonic() - began
    columns = [MU_S_KEY, "status", "wall_time_s", "final_time", "final_front"]
    print(table[columns].to_string(index=False))
    print(f"sweep: {len(table)} variants in {elapsed:.1f} s")
    done = table[table["status"].isin(["completed", "reused"])].sort_values(MU_S_KEY)
    if len(done) > 1:
        low, high = done.iloc[0], done.iloc[-1]
        print(f"front at t = {low['final_time']:g} s: μs = {low[MU_S_KEY]:g} runs "
              f"{1e3 * (low['final_front'] - high['final_front']):.1f} mm further than "
              f"μs = {high[MU_S_KEY]:g}")
    out = args.out or os.path.join(folder, "fronts.png")
    plot(table, out)
    print(f"figure: {out}")
    failed = table[~table["status"].isin(["completed", "reused"])]
    for _, row in failed.iterrows():
        print(f"{row['variant']}: {row['status']}: {row['error']}", file=sys.stderr)
    return 1 if len(failed) else 0


if __name__ == "__main__":
    sys.exit(main())

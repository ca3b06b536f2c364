#!/bin/bash
# The 3-D granular cost (issue 25): cases/mangeney_slope0_mui_3d.yaml (μ(I) glass beads in the
# 0.1 m channel) at several grids, serial and on 2 ranks, interleaved.
#
# Usage: bench/granular_3d.sh [REPS] [GRID:END ...]
#   REPS default 3; GRID is NXxNYxNZ, END the simulated time (default: 120x20x32:0.1, the shipped
#   grid, 77k cells, and 240x40x64:0.03, 614k cells). 480x80x128 is 4.9 M cells.
# Per run: cells, steps, wall s, µs per cell-step (wall and process CPU time: on a loaded
# machine the CPU figure is the steadier), the viscous stage's share, CG iterations per step
# (all solves), the wall outside the stages (run.log), peak resident memory per cell (bytes,
# rank 0's process for 2 ranks, whose grid is half). Then medians per grid and ranks, and the
# 2-rank efficiency (serial wall / (2 × 2-rank wall)).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
reps=${1:-3}
shift || true
grids=("$@")
((${#grids[@]} > 0)) || grids=(120x20x32:0.1 240x40x64:0.03)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$root/build/granflow" "$work/granflow"

run_one() {  # run_one GRID END RANKS REP
  local grid=$1 end=$2 ranks=$3 rep=$4 out=$work/run cells
  IFS=x read -r nx ny nz <<< "$grid"
  cells=$((nx * ny * nz))
  rm -rf "$out"
  local launcher=()
  ((ranks > 1)) && launcher=(mpirun -np "$ranks" --bind-to none)
  /usr/bin/time -f "%e %U %S %M" -o "$work/time" "${launcher[@]}" "$work/granflow" run \
    "$root/cases/mangeney_slope0_mui_3d.yaml" --set "grid.cells=[$nx,$ny,$nz]" \
    --set "time.end=$end" --set "output.profile_times=[$end]" --set "output.field_interval=$end" \
    --set "output.checkpoint_interval=0" --output "$out" > /dev/null
  read -r wall user system rss_kb < "$work/time"
  python3 - "$out" "$cells" "$ranks" "$rep" "$wall" "$user" "$system" "$rss_kb" "$grid" <<'PY'
import csv, re, sys
out, cells, ranks, rep, wall, user, system, rss_kb, grid = sys.argv[1:]
cells, ranks = int(cells), int(ranks)
rows = list(csv.DictReader(open(f"{out}/monitors.csv")))
steps = int(rows[-1]["step"])
iterations = sum(int(r["linear_iterations"]) for r in rows[1:]) / max(steps, 1)
log = open(f"{out}/run.log").read()
loop = float(re.search(r"finished: .* ([0-9.]+) s wall", log).group(1))
viscous = float(re.search(r"time in momentum/viscous: [0-9.]+ s \(([0-9.]+) %\)", log).group(1))
stages = re.search(r"time in the stages ([0-9.]+) s, the driver ([0-9.]+) s, neither ([0-9.]+)", log)
outside = float(stages.group(2)) + float(stages.group(3))
cpu = float(user) + float(system)
per_rank_cells = cells / ranks
print(f"{grid} ranks {ranks} rep {rep} cells {cells} steps {steps} wall_s {float(wall):.2f} "
      f"loop_s {loop:.2f} us_per_cell_step {1e6 * loop / (cells * steps):.3f} "
      f"cpu_us_per_cell_step {1e6 * cpu / (cells * steps):.3f} viscous_pct {viscous:.1f} "
      f"iterations_per_step {iterations:.1f} outside_stages_s {outside:.2f} "
      f"bytes_per_cell {1024 * int(rss_kb) / per_rank_cells:.0f}")
PY
}

for ((r = 0; r < reps; ++r)); do
  for spec in "${grids[@]}"; do
    grid=${spec%%:*} end=${spec#*:}
    if ((r % 2 == 0)); then order=(1 2); else order=(2 1); fi
    for ranks in "${order[@]}"; do run_one "$grid" "$end" "$ranks" "$r"; done
  done
done | tee "$work/raw"
python3 - "$work/raw" <<'PY'
import statistics, sys
runs = {}
for line in open(sys.argv[1]):
    f = line.split()
    values = dict(zip(f[5::2], map(float, f[6::2])))
    runs.setdefault((f[0], int(f[2])), []).append(values)
print("grid          ranks  µs/cell-step  cpu µs/cell-step  viscous %  its/step  B/cell  2-rank eff.")
for (grid, ranks), rs in sorted(runs.items()):
    med = lambda k: statistics.median(r[k] for r in rs)
    eff = ""
    if ranks == 2 and (grid, 1) in runs:
        serial = statistics.median(r["loop_s"] for r in runs[(grid, 1)])
        eff = f"{serial / (2 * med('loop_s')):.2f}"
    print(f"{grid:13s} {ranks:5d}  {med('us_per_cell_step'):12.3f}  {med('cpu_us_per_cell_step'):16.3f}"
          f"  {med('viscous_pct'):9.1f}  {med('iterations_per_step'):8.1f}  {med('bytes_per_cell'):6.0f}  {eff}")
PY

#!/bin/bash
# The cost of driving granflow from Python: granflow.Simulation(case).run() in process against
# `granflow run CASE` of the same build, on the same case (default: the water column,
# cases/water_dam_break.yaml, to its end 0.4 s).
#
# Usage: bench/python_overhead.sh [REPS] [CASE]     (REPS default 5)
# Serial runs, interleaved (cli, python, python, cli, ...), so drifting load hits both alike.
# Two times per run: the process's wall time (start-up and, for Python, the import included) and
# the manifest's wall_time_s (the step loop and its outputs). Prints a raw line per run, then the
# medians and the median of the per-repetition ratios python/cli for each.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
reps=${1:-5}
case_file=$(realpath "${2:-$root/cases/water_dam_break.yaml}")
exe=${GRANFLOW_EXECUTABLE:-$root/build/granflow}
python=/usr/bin/python3
export PYTHONPATH="$root/python:$(dirname "$exe")/python${PYTHONPATH:+:$PYTHONPATH}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

manifest_wall() { awk '$1 == "wall_time_s:" { print $2 }' "$1/manifest.yaml"; }
run_one() {  # run_one KIND REP: prints "KIND REP process_s loop_s"
  local out=$work/$1_$2 start end
  start=$(date +%s.%N)
  if [ "$1" = cli ]; then
    "$exe" run "$case_file" --output "$out" > /dev/null
  else
    "$python" -c 'import sys, granflow; granflow.Simulation(sys.argv[1], output=sys.argv[2]).run()' \
      "$case_file" "$out"
  fi
  end=$(date +%s.%N)
  echo "$1 $2 $(echo "$end - $start" | bc -l) $(manifest_wall "$out")"
  rm -rf "$out"
}

echo "case $case_file, $reps repetitions, binary $exe"
for ((r = 0; r < reps; ++r)); do
  if ((r % 2 == 0)); then order=(cli python); else order=(python cli); fi
  for kind in "${order[@]}"; do run_one "$kind" "$r"; done
done | tee "$work/raw"
"$python" - "$work/raw" <<'PY'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1])]
times = {}
for kind, rep, process, loop in rows:
    times.setdefault(kind, {})[int(rep)] = (float(process), float(loop))
reps = sorted(times["cli"])
for index, what in ((0, "process wall"), (1, "loop (manifest wall_time_s)")):
    cli = [times["cli"][r][index] for r in reps]
    py = [times["python"][r][index] for r in reps]
    ratio = statistics.median(p / c for p, c in zip(py, cli))
    print(f"{what}: median cli {statistics.median(cli):.3f} s, python {statistics.median(py):.3f} s,"
          f" median ratio python/cli {ratio:.4f}")
PY

#!/bin/bash
# Rebillout benchmark (issue 4): cases/rebillout_h04_gate9.yaml (PET, H0 = 0.4 m, full 3.24 m
# reservoir, gate at 9 m/s, 600 x 67 cells of 7.5 mm) to t = 1.5 s, serial and on 2 ranks.
# Usage: bench/rebillout.sh [REPS]   (default 1; runs interleaved serial, 2 ranks)
# Prints per run: wall s (manifest), steps, cell-steps/s, and the share of the time-step stages
# from PETSc -log_view; then the medians. Builds nothing: copies build/granflow first.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
reps=${1:-1}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
[ -x "$root/build/granflow" ] || { echo "rebillout.sh: build/granflow missing (run setup.sh)" >&2; exit 2; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cp "$root/build/granflow" "$work/granflow"
sed -e 's/field_interval: 0.1/field_interval: 0.0/' "$root/cases/rebillout_h04_gate9.yaml" > "$work/case.yaml"
for ((rep = 1; rep <= reps; rep++)); do
  for ranks in 1 2; do
    out=$work/r$ranks
    mpirun --oversubscribe -np "$ranks" "$work/granflow" run "$work/case.yaml" --output "$out" --force \
      -log_view > "$work/log$ranks.txt" 2>&1
    wall=$(awk '/wall_time_s/ {print $2}' "$out/manifest.yaml")
    steps=$(($(wc -l < "$out/monitors.csv") - 2))
    shares=$(awk '/^Summary of Stages/ {on = 1; next} on && /^-----/ {on = 0}
        on && /^ *[0-9]+: / { line = $0; sub(/^ *[0-9]+: */, "", line); split(line, f, ":")
          split(f[2], v, " "); if (f[1] != "Main Stage") printf "%s %s ", f[1], v[2] }' "$work/log$ranks.txt")
    printf "ranks %d wall %.1f s steps %d cell-steps/s %.3g stages(%%): %s\n" "$ranks" "$wall" "$steps" \
      "$(awk -v w="$wall" -v s="$steps" 'BEGIN {print 40200 * s / w}')" "$shares" | tee -a "$work/results.txt"
  done
done
median() { sort -g | awk '{ w[++n] = $1 } END { m = (n % 2) ? w[(n + 1) / 2] : (w[n / 2] + w[n / 2 + 1]) / 2
  printf "median wall %.1f s (min %.1f, max %.1f, %d runs)", m, w[1], w[n], n }'; }
for ranks in 1 2; do
  echo "ranks $ranks: $(awk -v r="$ranks" '$2 == r { print $4 }' "$work/results.txt" | median)"
done

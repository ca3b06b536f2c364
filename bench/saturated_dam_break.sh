#!/bin/bash
# Saturated dam-break benchmark (issue 7): the coupled mixture solver on the c = 0.5 Pa case of
# the dissertation's chapter 6 (cases/saturated_pet_c05.yaml, 393 x 50 cells of 1 cm, to 2.5 s).
#
# Usage: bench/saturated_dam_break.sh [REPS] [CASE]     (REPS defaults to 3; any cwd)
#
# Expects build/granflow (copied to a scratch folder first). Each repetition runs serial, then on
# 2 ranks (interleaved, so drifting load hits both alike), and prints a raw line per run; then a
# table per rank count: median wall s (min-max; manifest wall_time_s), steps, cell-steps/s, and
# the share of the step loop in the mixture solver (every stage action but the pore water) and in
# the pore-water solver (post_step/pore_water), from the "time in" lines of run.log (rank 0).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
reps=${1:-3}
case_file=${2:-$root/cases/saturated_pet_c05.yaml}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cp "$root/build/granflow" "$scratch/granflow"
results=$scratch/results.txt
for rep in $(seq 1 "$reps"); do
  for ranks in 1 2; do
    out=$scratch/run_${ranks}_$rep
    if [ "$ranks" = 1 ]; then
      "$scratch/granflow" run "$case_file" --output "$out" --force >/dev/null
    else
      mpiexec --oversubscribe -np 2 "$scratch/granflow" run "$case_file" --output "$out" --force >/dev/null
    fi
    wall=$(awk '/^wall_time_s:/ {print $2}' "$out/manifest.yaml")
    steps=$(awk '/^steps:/ {print $2}' "$out/manifest.yaml")
    water=$(awk '/time in post_step\/pore_water: / {gsub(/[(%)]/, "", $0); print $NF}' "$out/run.log")
    echo "rep $rep ranks $ranks wall_s $wall steps $steps pore_water_share_pct $water" | tee -a "$results"
  done
done
cells=$(awk '/cells:/ {gsub(/[\[\],]/, " "); print $2 * $3; exit}' "$case_file")
echo
echo "| ranks | wall s median (min-max) | steps | cell-steps/s | mixture solver % | pore-water solver % |"
echo "|---|---|---|---|---|---|"
for ranks in 1 2; do
  awk -v r="$ranks" -v cells="$cells" 'BEGIN {n = 0} $4 == r {w[n] = $6; s = $8; p[n] = $10; n++}
    END {
      for (i = 0; i < n; i++) for (j = i + 1; j < n; j++) if (w[j] < w[i]) {t = w[i]; w[i] = w[j]; w[j] = t}
      for (i = 0; i < n; i++) for (j = i + 1; j < n; j++) if (p[j] < p[i]) {t = p[i]; p[i] = p[j]; p[j] = t}
      med = (n % 2) ? w[int(n / 2)] : 0.5 * (w[n / 2 - 1] + w[n / 2])
      share = (n % 2) ? p[int(n / 2)] : 0.5 * (p[n / 2 - 1] + p[n / 2])
      printf "| %d | %.1f (%.1f-%.1f) | %d | %.3g | %.0f | %.0f |\n", r, med, w[0], w[n - 1], s, cells * s / med, 100 - share, share
    }' "$results"
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"

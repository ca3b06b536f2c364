#!/bin/bash
# Transient urea drainage benchmark (issue 5): cases/urea_drainage_transient.yaml (the channel
# ending at the seepage face, 324 x 50 cells of 1 cm, to 40 min), serial and on 2 ranks,
# interleaved repetitions. Prints figures; not a test.
#
# Usage: bench/urea_drainage.sh [REPS] [END_S] [CASE]    (any cwd)
#   REPS   repetitions of the serial/2-rank pair (default 3; medians printed at the end)
#   END_S  simulated seconds (default 2400 = 40 min); a shorter run drops the profile times past
#          it and also prints the wall time scaled linearly to 2400 s (an estimate)
#   CASE   another case file, e.g. cases/urea_drainage_transient_full.yaml (the whole channel of
#          Fig 5.4, whose run-off limits Δt to ~1.4 ms: hours for 40 min)
# Builds nothing: expects build/granflow (copied to a scratch folder first, so a rebuild mid-run
# cannot mix binaries). Per run: the solver wall time (manifest.yaml wall_time_s), steps, mean
# Δt, cell-steps per second, and the share of the step loop per stage (run.log "time in").
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
reps=${1:-3}
end=${2:-2400}
case_file=${3:-$root/cases/urea_drainage_transient.yaml}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cp "$root/build/granflow" "$scratch/granflow"

# The case with time.end = END_S and only the profile times <= END_S.
python3 - "$case_file" "$scratch/case.yaml" "$end" <<'PY'
import re, sys
source, target, end = sys.argv[1], sys.argv[2], float(sys.argv[3])
text = open(source).read()
text = re.sub(r"(\n  end: )[0-9.e+]+", lambda m: m.group(1) + repr(end), text, count=1)
def keep(m):
    times = [t for t in m.group(2).split(",") if float(t) <= end]
    return m.group(1) + "[" + ", ".join(t.strip() for t in times) + "]"
text = re.sub(r"(profile_times: )\[([^\]]*)\]", keep, text)
open(target, "w").write(text)
PY
cells=$("$scratch/granflow" check "$scratch/case.yaml" | sed -n 's/.*, \([0-9]*\) cells).*/\1/p')

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
results=$scratch/results.tsv
echo "# urea drainage benchmark: $(basename "$case_file"), $cells cells, $end s simulated, $reps repetition(s), $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores"
printf '%-6s %4s %10s %9s %10s %14s %14s  %s\n' ranks rep "wall s" steps "mean dt" "cell-steps/s" "wall@2400s" \
  "share: properties / VOF / momentum / pressure %"
for rep in $(seq 1 "$reps"); do
  for ranks in 1 2; do
    out=$scratch/run_np${ranks}_$rep
    if [ "$ranks" = 1 ]; then
      "$scratch/granflow" run "$scratch/case.yaml" --output "$out" --force > "$out.log" 2>&1
    else
      mpirun -np "$ranks" "$scratch/granflow" run "$scratch/case.yaml" --output "$out" --force \
        > "$out.log" 2>&1
    fi
    wall=$(sed -n 's/^wall_time_s: //p' "$out/manifest.yaml")
    steps=$(sed -n 's/^steps: //p' "$out/manifest.yaml")
    simulated=$(sed -n 's/^simulated_time_s: //p' "$out/manifest.yaml")
    shares=$(awk '/time in / {v = $(NF - 1); gsub(/[(]/, "", v); printf "%s%s", sep, v; sep = " / "}' "$out/run.log")
    awk -v r="$ranks" -v n="$rep" -v w="$wall" -v s="$steps" -v t="$simulated" -v c="$cells" \
      -v sh="$shares" 'BEGIN {
      printf "%-6s %4d %10.2f %9d %10.3e %14.3e %14.0f  %s\n", r, n, w, s, t / s, c * s / w, w * 2400 / t, sh }' |
      tee -a "$results"
    rm -rf "$out"
  done
done
echo "medians (wall s, serial and 2 ranks; ratio serial / 2 ranks):"
awk 'BEGIN {n1 = 0; n2 = 0}
  $1 == 1 {w1[n1++] = $3} $1 == 2 {w2[n2++] = $3}
  function median(a, n,   i, j, t) {
    for (i = 0; i < n; i++) for (j = i + 1; j < n; j++) if (a[j] < a[i]) {t = a[i]; a[i] = a[j]; a[j] = t}
    return n % 2 ? a[int(n / 2)] : (a[n / 2 - 1] + a[n / 2]) / 2 }
  END { m1 = median(w1, n1); m2 = median(w2, n2)
        printf "  serial %.2f s, 2 ranks %.2f s, ratio %.2f\n", m1, m2, m1 / m2 }' "$results"
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"

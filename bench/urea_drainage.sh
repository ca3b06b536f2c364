#!/bin/bash
# Transient urea drainage benchmark (issue 5): cases/urea_drainage_transient.yaml (467 x 50 cells,
# 1 cm, to 40 min), serial and on 2 ranks. Prints figures; not a test.
#
# Usage: bench/urea_drainage.sh [END_S]      (any cwd; END_S: simulated seconds, default 2400)
#
# The full 40 min (2400 s) is ~1.7e6 steps here (the water falling off the seepage face and
# running along the empty zone limits Δt to ~1.4 ms), hours on a shared 2-core VM: a shorter END_S runs the same
# case to END_S (profile times past it dropped) and the script also prints the wall time scaled
# linearly to 2400 s (an estimate: Δt varies as the drainage slows).
# Builds nothing: expects build/granflow (copied to a scratch folder first). Per run it prints the
# solver wall time (manifest.yaml wall_time_s), steps, mean Δt, and cell-steps per second.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
end=${1:-2400}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cp "$root/build/granflow" "$scratch/granflow"

# The case with time.end = END_S and only the profile times <= END_S.
python3 - "$root/cases/urea_drainage_transient.yaml" "$scratch/case.yaml" "$end" <<'PY'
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

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
cells=$((467 * 50))
printf '%-6s %10s %9s %10s %14s %16s\n' ranks "wall s" steps "mean dt" "cell-steps/s" "wall@2400s est"
for ranks in 1 2; do
  out=$scratch/run_np$ranks
  if [ "$ranks" = 1 ]; then
    "$scratch/granflow" run "$scratch/case.yaml" --output "$out" --force > "$out.log" 2>&1
  else
    mpirun --oversubscribe -np "$ranks" "$scratch/granflow" run "$scratch/case.yaml" \
      --output "$out" --force > "$out.log" 2>&1
  fi
  wall=$(sed -n 's/^wall_time_s: //p' "$out/manifest.yaml")
  steps=$(sed -n 's/^steps: //p' "$out/manifest.yaml")
  simulated=$(sed -n 's/^simulated_time_s: //p' "$out/manifest.yaml")
  awk -v r="$ranks" -v w="$wall" -v s="$steps" -v t="$simulated" -v c="$cells" 'BEGIN {
    printf "%-6s %10.2f %9d %10.3e %14.3e %16.0f\n", r, w, s, t / s, c * s / w, w * 2400 / t }'
done
echo "simulated time per run: $end s of 2400; load average: $(cut -d' ' -f1-3 /proc/loadavg)"

#!/bin/bash
# Two granflow binaries side by side on the same cases: is a refactor as fast as before?
#
# Usage: bench/binary_speed.sh OLD_BINARY NEW_BINARY [REPS] [CASE[:END]...]
#   REPS defaults to 5; CASE is a name in cases/ (default: water_dam_break rebillout_h04_gate9:0.5),
#   :END cuts time.end (profile times after it dropped, as scripts/monitor-snapshot.sh does).
# Serial runs, interleaved per repetition (old, new, old, new ...; the order alternates between
# repetitions), so drifting machine load hits both alike. Both binaries are copied into a
# scratch folder first. The time is the manifest's wall_time_s (the step loop and outputs, not
# the process start). Prints one raw line per run, then per case the median wall of each and
# the median of the per-repetition ratios new/old.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
(($# >= 2)) || { sed -n '2,11p' "$0" >&2; exit 2; }
old=$1 new=$2
reps=${3:-5}
shift $(($# >= 3 ? 3 : 2))
cases=("$@")
((${#cases[@]} > 0)) || cases=(water_dam_break rebillout_h04_gate9:0.5)

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$old" "$work/old"
cp "$new" "$work/new"
cp -r "$root/cases" "$work/cases"

cut_case() {  # cut_case NAME END: cases/NAME.yaml with time.end = END, into $work/cases/NAME_cut.yaml
  awk -v end="$2" '
    /^time:/ { in_time = 1; print; next }
    /^[^ #]/ { in_time = 0 }
    in_time && !done && $1 == "end:" { sub(/end:.*/, "end: " end); done = 1 }
    $1 == "profile_times:" {
      list = $0; sub(/^[^[]*\[/, "", list); sub(/\].*$/, "", list)
      n = split(list, times, /, */); kept = ""
      for (t = 1; t <= n; ++t) if (times[t] + 0 <= end + 0) kept = kept (kept == "" ? "" : ", ") times[t]
      sub(/\[.*\]/, "[" kept "]")
    }
    { print }' "$root/cases/$1.yaml" > "$work/cases/$1_cut.yaml"
}

results=$work/results.txt
: > "$results"
for entry in "${cases[@]}"; do
  name=${entry%%:*}
  file=$work/cases/$name.yaml
  if [[ "$entry" == *:* ]]; then
    cut_case "$name" "${entry#*:}"
    file=$work/cases/${name}_cut.yaml
  fi
  for ((rep = 1; rep <= reps; ++rep)); do
    order=(old new)
    ((rep % 2 == 0)) && order=(new old)
    for which in "${order[@]}"; do
      out=$work/run_${which}
      "$work/$which" run "$file" --output "$out" --force > "$work/log" 2>&1 ||
        { echo "binary_speed: $which failed on $entry:"; tail -5 "$work/log"; exit 1; }
      wall=$(awk '/^wall_time_s:/ {print $2}' "$out/manifest.yaml")
      echo "case $entry rep $rep binary $which wall_s $wall" | tee -a "$results"
    done
  done
done

python3 - "$results" << 'EOF'
import statistics, sys
runs = {}
for line in open(sys.argv[1]):
    f = line.split()
    runs.setdefault(f[1], {}).setdefault(f[5], {})[int(f[3])] = float(f[7])
print(f"{'case':32} {'old s':>8} {'new s':>8} {'median new/old':>15} {'min':>6} {'max':>6}")
for case, by in runs.items():
    ratios = [by["new"][r] / by["old"][r] for r in by["old"] if r in by["new"]]
    print(f"{case:32} {statistics.median(by['old'].values()):8.2f} "
          f"{statistics.median(by['new'].values()):8.2f} {statistics.median(ratios):15.3f} "
          f"{min(ratios):6.3f} {max(ratios):6.3f}")
EOF
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"

#!/bin/bash
# Snapshots of monitors.csv for a fixed set of runs, to prove that a refactor changes no result.
#
#   scripts/monitor-snapshot.sh make GRANFLOW_BINARY DIR [CASE...]   run the set, keep monitors.csv
#   scripts/monitor-snapshot.sh compare DIR_BEFORE DIR_AFTER         every column bit for bit
#
# The set (issue 24) is each case on 1 and 2 ranks, some cut short by rewriting time.end in a
# copy of the case (the output schedule is kept, since it shapes the time steps; profile times
# after the new end are dropped). A subset can
# be named after DIR. `compare` prints, per file, IDENTICAL or the largest relative difference
# of any column and where it is; it exits 1 when any file differs or is missing.
set -euo pipefail

readonly ROOT="$(cd "$(dirname "$0")/.." && pwd)"
# case name and the end time to cut it to ('-' keeps the case's own)
readonly RUNS=(
  "water_dam_break -"
  "lagree_column_a626 -"
  "evangelista_sand_b_h02 -"
  "rebillout_h04_gate9 0.5"
  "mangeney_slope0_mui_3d 0.1"
  "saturated_pet_c05 0.5"
  "urea_drainage_transient 60"
  "celia_problem2 -"
  "urea_steady_richards -"
)
readonly RANKS=(1 2)

usage() {
  sed -n '2,10p' "$0" >&2
  exit 2
}

cut_case() {  # cut_case CASE END OUT: a copy of the case with time.end replaced
  local case_file="$ROOT/cases/$1.yaml" end="$2" out="$3"
  if [[ "$end" == "-" ]]; then
    cp "$case_file" "$out"
    return
  fi
  # time: is a top-level block; replace the first 'end:' inside it
  awk -v end="$end" '
    /^time:/ { in_time = 1; print; next }
    /^[^ #]/ { in_time = 0 }
    in_time && !done && $1 == "end:" { sub(/end:.*/, "end: " end); done = 1 }
    $1 == "profile_times:" {  # keep the times up to the new end (the case refuses later ones)
      list = $0; sub(/^[^[]*\[/, "", list); sub(/\].*$/, "", list)
      n = split(list, times, /, */); kept = ""
      for (t = 1; t <= n; ++t) if (times[t] + 0 <= end + 0) kept = kept (kept == "" ? "" : ", ") times[t]
      sub(/\[.*\]/, "[" kept "]")
    }
    { print }
    END { if (!done) exit 1 }' "$case_file" > "$out"
}

make_snapshots() {
  local binary="$1" dir="$2"
  shift 2
  [[ -x "$binary" ]] || { echo "monitor-snapshot: no executable '$binary'" >&2; exit 2; }
  binary="$(cd "$(dirname "$binary")" && pwd)/$(basename "$binary")"
  mkdir -p "$dir"
  # (global: the EXIT trap runs after this function returns)
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
  cp -r "$ROOT/cases" "$work/cases"
  "$binary" --version > "$dir/VERSION"
  local entry name end ranks
  for entry in "${RUNS[@]}"; do
    read -r name end <<< "$entry"
    if (($# > 0)) && [[ " $* " != *" $name "* ]]; then continue; fi
    # data files are named relative to the case file's folder: the cut copy goes in a copy of cases/
    cut_case "$name" "$end" "$work/cases/$name.yaml"
    for ranks in "${RANKS[@]}"; do
      local start=$SECONDS
      "$ROOT/scripts/granflow-mpirun" -np "$ranks" "$binary" run "$work/cases/$name.yaml" \
        --output "$work/${name}_np$ranks" > "$work/${name}_np$ranks.log" 2>&1 ||
        { echo "monitor-snapshot: $name on $ranks ranks failed:"; tail -5 "$work/${name}_np$ranks.log"; exit 1; }
      cp "$work/${name}_np$ranks/monitors.csv" "$dir/${name}_np$ranks.csv"
      echo "$name np$ranks: $(($(wc -l < "$dir/${name}_np$ranks.csv") - 1)) rows, $((SECONDS - start)) s"
    done
  done
}

compare_snapshots() {
  local before="$1" after="$2" status=0 file
  for file in "$before"/*.csv; do
    local name
    name="$(basename "$file")"
    if [[ ! -f "$after/$name" ]]; then
      echo "$name: MISSING in $after"
      status=1
      continue
    fi
    if cmp -s "$file" "$after/$name"; then
      echo "$name: IDENTICAL"
      continue
    fi
    status=1
    python3 - "$file" "$after/$name" << 'EOF'
import csv, math, sys
a, b = (list(csv.reader(open(p))) for p in sys.argv[1:3])
name = sys.argv[1].rsplit("/", 1)[-1]
if a[0] != b[0] or len(a) != len(b):
    print(f"{name}: DIFFERENT shape (columns {a[0] == b[0]}, rows {len(a)} vs {len(b)})")
    sys.exit()
worst = (0.0, None, None)
for row, (ra, rb) in enumerate(zip(a[1:], b[1:]), start=1):
    for col, (x, y) in enumerate(zip(ra, rb)):
        if x == y:
            continue
        try:
            fx, fy = float(x), float(y)
            rel = abs(fx - fy) / max(abs(fx), abs(fy), 1e-300)
        except ValueError:
            rel = math.inf
        if rel > worst[0]:
            worst = (rel, row, a[0][col])
print(f"{name}: DIFFERENT, largest relative difference {worst[0]:.3e} (row {worst[1]}, {worst[2]})")
EOF
  done
  return $status
}

case "${1:-}" in
  make) (($# >= 3)) || usage; shift; make_snapshots "$@" ;;
  compare) (($# == 3)) || usage; compare_snapshots "$2" "$3" ;;
  *) usage ;;
esac

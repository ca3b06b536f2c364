#!/bin/bash
# Granular-column benchmark (issue 4): granflow's mu(I) collapse of the a = 6.26 column of Lagree,
# Staron & Popinet (2011) against the Gerris anchor (../shared/anchors/gerris_column626: AMR to
# level 10, finest cell L0/32), both to t* = 2.32, front against the contact-dynamics grains.
#
# Usage: bench/granular_column.sh [REPS] [CELLS_PER_L0 ...] [--with-gerris]
#   REPS (default 3) repetitions, interleaved: granflow at each resolution, then Gerris.
#   CELLS_PER_L0 (default 16 32): granflow's uniform grid, cases/lagree_column_a626.yaml rescaled
#   (16 is the shipped case: 192 x 112 cells; 32 is Gerris' finest cell everywhere: 384 x 224).
# Prints one line per run (wall s, steps, front error % at t* = 0.66 0.95 1.24 1.52 2.28, mean
# |error|), then the median wall per code and resolution. Gerris needs: apt-get install gerris.
# Builds nothing: copies build/granflow to a scratch folder first.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
summary=$root/../shared/reference/granular/column_a6.26_contact_dynamics_summary.csv
anchor=$root/../shared/anchors/gerris_column626
reps=3; with_gerris=0; resolutions=()
for arg in "$@"; do
  case "$arg" in
    --with-gerris) with_gerris=1 ;;
    *) if [ -z "${reps_set:-}" ]; then reps=$arg; reps_set=1; else resolutions+=("$arg"); fi ;;
  esac
done
[ ${#resolutions[@]} -eq 0 ] && resolutions=(16 32)
[ -x "$root/build/granflow" ] || { echo "granular_column.sh: build/granflow missing (run setup.sh)" >&2; exit 2; }
[ -f "$summary" ] || { echo "granular_column.sh: $summary missing" >&2; exit 2; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cp "$root/build/granflow" "$work/granflow"

front_errors() {  # front_errors MONITORS.csv (time, a "front" column) -> "e1 e2 ... mean"
  # The front at t: scripts/column_fronts.awk's local fit, as tests/integration/cli_test.sh reads it.
  awk -F, -v reference="$summary" -f "$root/scripts/column_fronts.awk" "$1" | awk '
    $2 == "nan" { printf "n/a "; n++; next }
    { e = 100 * ($2 - $3) / $3; printf "%+.1f ", e; m += (e < 0 ? -e : e); n++ }
    END { printf "mean|e| %.2f", m / n }'
}

results=$work/results.txt
for ((rep = 1; rep <= reps; rep++)); do
  for cells in "${resolutions[@]}"; do
    nx=$((12 * cells)); nz=$((7 * cells))
    sed -e "s/cells: \[192, 112\]/cells: [$nx, $nz]/" -e "s/field_interval: 0.5/field_interval: 0.0/" \
      "$root/cases/lagree_column_a626.yaml" > "$work/column$cells.yaml"
    "$work/granflow" run "$work/column$cells.yaml" --output "$work/g$cells" --force > "$work/log" 2>&1
    wall=$(awk '/wall_time_s/ {print $2}' "$work/g$cells/manifest.yaml")
    steps=$(($(wc -l < "$work/g$cells/monitors.csv") - 2))
    line="granflow L0/$cells ${nx}x$nz wall $wall s steps $steps front % $(front_errors "$work/g$cells/monitors.csv")"
    echo "$line"; echo "$line" >> "$results"
  done
  if [ "$with_gerris" = 1 ]; then
    command -v gerris2D > /dev/null || { echo "granular_column.sh: gerris2D not installed" >&2; exit 2; }
    mkdir -p "$work/gerris"; ( cd "$work/gerris" && rm -f front
      /usr/bin/time -f "%e" -o time.txt gerris2D -m "$anchor/column626.gfs" > /dev/null 2> stderr.txt || true )
    wall=$(tail -1 "$work/gerris/time.txt")
    awk '/time:/ { for (i = 1; i <= NF; i++) { if ($i == "time:") t = $(i + 1); if ($i == "infty:") x = $(i + 1) }
                   print t "," x }' "$work/gerris/front" | sed '1i time,front' > "$work/gerris/front.csv"
    line="gerris AMR-L0/32 wall $wall s front % $(front_errors "$work/gerris/front.csv")"
    echo "$line"; echo "$line" >> "$results"
  fi
done
echo "== medians over $reps repetitions (load average: $(cut -d' ' -f1-3 /proc/loadavg)) =="
median() { sort -g | awk '{ w[++n] = $1 } END { m = (n % 2) ? w[(n + 1) / 2] : (w[n / 2] + w[n / 2 + 1]) / 2
  printf "median wall %.1f s (min %.1f, max %.1f, %d runs)", m, w[1], w[n], n }'; }
for code in $(awk '{print $1 "_" $2}' "$results" | sort -u); do
  printf "%-24s %s\n" "$code" "$(awk -v key="$code" '$1 "_" $2 == key { for (i = 1; i <= NF; i++) if ($i == "wall") print $(i + 1) }' "$results" | median)"
done

#!/bin/bash
# Water-column benchmark: granflow's two-phase solver against OpenFOAM 1912 interFoam (issue 3).
#
# Case: Martin & Moyce (1952) n^2 = 2 column, a = 0.2 m, tank 1.6 x 0.5 m, 320 x 100 cells of 5 mm,
# to t = 0.4 s at CFL 0.5 (cases/water_dam_break.yaml; the interFoam twin is
# ../shared/anchors/openfoam_water_column/run.sh, maxCo = maxAlphaCo = 0.5, identical grid).
#
# Usage: bench/water_column.sh [REPS] [--with-openfoam]        (REPS defaults to 3; any cwd)
#
# Builds nothing: expects build/granflow and build/tests/integration/dambreak_compare. Both are
# copied into a scratch folder first, so a rebuild by someone else mid-run cannot mix binaries.
# Each repetition runs, in this order (interleaved, so drifting machine load hits all alike):
#   granflow serial, [interFoam serial], granflow 2 ranks, [interFoam 2 ranks]
# and prints one raw line per run. At the end it prints a table per (code, ranks):
#   median wall s (min/max)  - solver wall: granflow manifest.yaml wall_time_s; interFoam the last
#                              ClockTime of log.interFoam (whole seconds; excludes blockMesh,
#                              setFields, decomposePar, reconstructPar)
#   proc s                   - median elapsed of the whole process (granflow incl. PETSc/MPI start and
#                              output; interFoam the whole run.sh incl. mesh and field set-up)
#   steps, us per cell-step, cell-steps/s (32000 cells x steps / solver wall)
#   peak RSS MiB             - /usr/bin/time -v "Maximum resident set size", largest rank (granflow:
#                              measured per rank; interFoam: largest process in run.sh's tree)
#   front error % shifted (+0.175 T, the issue's figure) and unshifted, mean over Table 2, T >= 0.4;
#   residual-height max error (granflow only: front.py of the anchor does not compute it)
# then the median ratio interFoam/granflow of the solver wall (per rank count), the load average,
# and the agreement of granflow's 2-rank run with the serial one (max |front difference| in
# monitors.csv, the serial front interpolated to the 2-rank output times).
# Note: granflow's front error comes from dambreak_compare (monitors.csv front), interFoam's from
# the anchor's front.py (bottom-row alpha > 0.5 at the 0.02 s field writes): same data, same metric,
# different front extraction.
# Scratch folders (mktemp) are removed on exit. OpenFOAM needs: apt-get install openfoam openfoam-examples
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
anchor=$(cd "$root/../shared/anchors/openfoam_water_column" 2>/dev/null && pwd || true)
reference=$(cd "$root/../shared/reference/dambreak" 2>/dev/null && pwd || true)
case_file=$root/cases/water_dam_break.yaml

reps=3; with_of=0
for arg in "$@"; do
  case $arg in
    --with-openfoam) with_of=1 ;;
    ''|*[!0-9]*) echo "usage: $0 [REPS] [--with-openfoam]" >&2; exit 2 ;;
    *) reps=$arg ;;
  esac
done
[ "$reps" -ge 1 ] || { echo "REPS must be >= 1" >&2; exit 2; }

for f in "$root/build/granflow" "$root/build/tests/integration/dambreak_compare" /usr/bin/time; do
  [ -x "$f" ] || { echo "missing $f (build the project; apt-get install time)" >&2; exit 1; }
done
[ -n "$reference" ] || { echo "missing ../shared/reference/dambreak" >&2; exit 1; }
if [ $with_of = 1 ]; then
  [ -n "$anchor" ] && [ -x "$anchor/run.sh" ] || { echo "missing anchor run.sh" >&2; exit 1; }
  [ -f /usr/share/openfoam/etc/bashrc ] || { echo "OpenFOAM missing: apt-get install openfoam openfoam-examples" >&2; exit 1; }
fi

scratch=$(mktemp -d "${TMPDIR:-/tmp}/water_column.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$scratch/bin"
cp "$root/build/granflow" "$root/build/tests/integration/dambreak_compare" "$scratch/bin/"
granflow=$scratch/bin/granflow; compare=$scratch/bin/dambreak_compare
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
results=$scratch/results.tsv   # code ranks rep wall proc steps rss_mib front_shift front_0 resid load1
: > "$results"
cells=32000

load1() { cut -d' ' -f1 /proc/loadavg; }
elapsed_s() {  # "Elapsed (wall clock) time (h:mm:ss or m:ss): 1:02.03" -> seconds
  awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, p, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + p[i]; print s}' "$1"
}

run_granflow() {  # ranks rep
  local np=$1 rep=$2 out=$scratch/gf_np$1_rep$2 ld; ld=$(load1)
  local -a cmd=("$granflow" run "$case_file" --output "$out" --force)
  if [ "$np" = 1 ]; then
    /usr/bin/time -v -o "$out.time" "${cmd[@]}" > "$out.log" 2>&1
  else  # time each rank separately, and the whole mpirun
    /usr/bin/time -v -o "$out.time" mpirun -np "$np" bash -c \
      '/usr/bin/time -v -o "$0.time.rank$OMPI_COMM_WORLD_RANK" "$@"' "$out" "${cmd[@]}" > "$out.log" 2>&1
  fi
  local wall steps rss proc fs f0 resid
  wall=$(awk '/^wall_time_s:/ {print $2}' "$out/manifest.yaml")
  steps=$(awk '/^steps:/ {print $2}' "$out/manifest.yaml")
  proc=$(elapsed_s "$out.time")
  rss=$(cat "$out".time* | awk '/Maximum resident set size/ {if ($6 > m) m = $6} END {printf "%.1f", m / 1024}')
  read -r fs resid < <("$compare" "$out" "$reference" 0.2 | awk '/^front_error_percent/ {print $2, $4}')
  f0=$("$compare" "$out" "$reference" 0.2 --shift 0 | awk '/^front_error_percent/ {print $2}')
  printf 'granflow\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$np" "$rep" "$wall" "$proc" "$steps" "$rss" \
    "$fs" "$f0" "$resid" "$ld" | tee -a "$results"
  cp "$out/monitors.csv" "$scratch/monitors_np$np.csv"
  rm -rf "$out"
}

run_interfoam() {  # ranks rep
  local np=$1 rep=$2 out=$scratch/of_np$1_rep$2 ld; ld=$(load1)
  /usr/bin/time -v -o "$out.time" "$anchor/run.sh" "$np" "$out/case" > "$out.log" 2>&1
  local wall steps rss proc fs f0
  wall=$(awk '/ClockTime =/ {w = $(NF-1)} END {print w}' "$out/case/log.interFoam")
  steps=$(awk '/^steps / {print $2}' "$out.log")
  proc=$(elapsed_s "$out.time")
  rss=$(awk '/Maximum resident set size/ {printf "%.1f", $6 / 1024}' "$out.time")
  python3 "$anchor/front.py" "$out/case" > "$out.front"
  fs=$(awk '/^T shift 0.175/ {sub("%", "", $7); print $7}' "$out.front")
  f0=$(awk '/^T shift 0.0:/ {sub("%", "", $7); print $7}' "$out.front")
  printf 'interFoam\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$np" "$rep" "$wall" "$proc" "$steps" "$rss" \
    "$fs" "$f0" "n/a" "$ld" | tee -a "$results"
  rm -rf "$out"
}

echo "# water column benchmark, $reps repetition(s), $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, uptime:$(uptime | sed 's/.*load/ load/')"
echo "# $(grep -m1 -o 'granflow [^,]*' <("$granflow" --version 2>&1) || true) binary md5 $(md5sum < "$granflow" | cut -c1-12)"
printf '# code\tranks\trep\twall_s\tproc_s\tsteps\trss_MiB\tfront_err_shift%%\tfront_err_0%%\tresid_h_max_err\tload1_at_start\n'
for rep in $(seq 1 "$reps"); do
  run_granflow 1 "$rep"
  [ $with_of = 1 ] && run_interfoam 1 "$rep"
  run_granflow 2 "$rep"
  [ $with_of = 1 ] && run_interfoam 2 "$rep"
done
echo "# done, uptime:$(uptime | sed 's/.*load/ load/')"
echo

python3 - "$results" "$scratch/monitors_np1.csv" "$scratch/monitors_np2.csv" "$cells" <<'EOF'
import sys, csv, statistics as st
res, m1, m2, cells = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
rows = [l.rstrip('\n').split('\t') for l in open(res) if l.strip()]
groups = {}
for r in rows:
    groups.setdefault((r[0], int(r[1])), []).append(r)
def med(vals): return st.median(vals)
def num(s):
    try: return float(s)
    except ValueError: return None
print(f"{'code':<10}{'ranks':>5}{'n':>3}{'wall s med (min-max)':>24}{'proc s':>8}{'steps':>7}"
      f"{'us/cell-step':>13}{'cell-steps/s':>13}{'RSS MiB':>9}{'front% +0.175':>14}{'front% 0':>9}{'resid h err':>12}")
walls = {}
for key in sorted(groups, key=lambda k: (k[1], k[0] != 'granflow')):
    g = groups[key]
    w = [float(r[3]) for r in g]; walls[key] = med(w)
    steps = med([float(r[5]) for r in g])
    cs = cells * steps / med(w)
    def m(i, fmt):
        v = [num(r[i]) for r in g if num(r[i]) is not None]
        return format(med(v), fmt) if v else 'n/a'
    print(f"{key[0]:<10}{key[1]:>5}{len(g):>3}{f'{med(w):.2f} ({min(w):.2f}-{max(w):.2f})':>24}{m(4, '.1f'):>8}"
          f"{steps:>7.0f}{1e6 / cs:>13.2f}{cs:>13.3g}{m(6, '.0f'):>9}{m(7, '.2f'):>14}{m(8, '.2f'):>9}{m(9, '.4f'):>12}")
for np_ in sorted({k[1] for k in groups}):
    a, b = ('interFoam', np_), ('granflow', np_)
    if a in groups and b in groups:
        gf = {r[2]: float(r[3]) for r in groups[b]}
        per = [float(r[3]) / gf[r[2]] for r in groups[a] if r[2] in gf]
        print(f"ratio interFoam/granflow, {np_} rank(s): median of walls {walls[a] / walls[b]:.2f}x; "
              f"median of per-repetition ratios {med(per):.2f}x (min {min(per):.2f}, max {max(per):.2f})")
def load(p):
    d = list(csv.DictReader(open(p)))
    return [float(r['time']) for r in d], [float(r['front']) for r in d], int(d[-1]['step'])
try:
    t1, f1, s1 = load(m1); t2, f2, s2 = load(m2)
except OSError:
    sys.exit(0)
def interp(t, ts, fs):
    import bisect
    i = min(max(bisect.bisect_left(ts, t), 1), len(ts) - 1)
    t0, t1_ = ts[i - 1], ts[i]
    return fs[i - 1] + (fs[i] - fs[i - 1]) * ((t - t0) / (t1_ - t0) if t1_ > t0 else 0)
diffs = [(abs(f - interp(t, t1, f1)), t) for t, f in zip(t2, f2) if t1[0] <= t <= t1[-1]]
same = [abs(a - b) for (ta, a), (tb, b) in zip(zip(t1, f1), zip(t2, f2)) if ta == tb]
dmax, tmax = max(diffs)
print(f"granflow 2 ranks vs serial (last repetition): steps {s2} vs {s1}; max |front diff| {dmax:.3g} m "
      f"(= {dmax / 0.005:.2f} cells, at t = {tmax:.3f} s); {len(same)} output times coincide exactly, "
      f"max diff there {max(same) if same else float('nan'):.3g} m")
EOF

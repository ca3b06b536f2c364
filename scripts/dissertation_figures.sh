#!/usr/bin/env bash
# The dissertation's comparison figures (Pophet 2019, chapters 4 and 6) drawn from granflow runs:
# for each figure, runs the shipped cases it needs (those without a completed run folder under
# RUNS) and draws them on one chart with scripts/plot_run.py (profiles above, fronts below).
#
#   scripts/dissertation_figures.sh [--runs DIR] [--out DIR] [--np N] [--list|--check] [FIGURE ...]
#
#   FIGURE   4.5 4.8 4.10 4.11 4.13 4.14 4.15 6.7 6.11 (default: all of them)
#   --runs   run folders, one per case, named after it (default runs/)
#   --out    where the PNGs go, fig<N>.png (default figures/)
#   --np     MPI ranks per run (default 1)
#   --list   print each figure's cases and stop
#   --check  check that every case exists and lists each profile time its figure draws; stop
#
# Cost, serial on this project's 2-core machines: all figures about 25 minutes (the Rebillout
# runs 45-90 s each, the Mangeney runs about 50 s, the saturated runs about 90 s). The experiments'
# data are not in ../shared/reference/ (the dissertation gives them as images), so the charts
# hold the simulations only. Needs a build (build/granflow) and python3-matplotlib.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
granflow="$here/build/granflow"
runs=runs out=figures np=1 list=0 check=0 figures=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --np) np=$2; shift 2 ;;
    --list) list=1; shift ;;
    --check) check=1; shift ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "dissertation_figures.sh: error: unknown option $1" >&2; exit 2 ;;
    *) figures+=("$1"); shift ;;
  esac
done
[ ${#figures[@]} -gt 0 ] || figures=(4.5 4.8 4.10 4.11 4.13 4.14 4.15 6.7 6.11)
[[ "$np" =~ ^[1-9][0-9]*$ ]] || { echo "dissertation_figures.sh: error: --np $np: not a rank count" >&2; exit 2; }

# figure -> "cases|plot_run.py options|title"
describe() {
  case "$1" in
    4.5) echo "rebillout_h04_gate9 rebillout_h04_no_gate|--times 0.18,0.28,0.5,1.5|Fig 4.5: Rebillout H0 = 0.4 m, with the 9 m/s gate and without it" ;;
    4.8) echo "rebillout_h02_gate9 rebillout_h03_gate9 rebillout_h04_gate9|--times last|Fig 4.8: Rebillout final deposits, H0 = 0.2, 0.3, 0.4 m" ;;
    4.10) echo "rebillout_h04_gate1p5 rebillout_h04_gate3 rebillout_h04_gate5 rebillout_h04_gate9 rebillout_h04_no_gate|--times last|Fig 4.10: Rebillout fronts for gate speeds 1.5, 3, 5, 9 m/s and no gate" ;;
    4.11) echo "evangelista_sand_a_h02 evangelista_sand_a_h03 evangelista_sand_b_h02 evangelista_sand_b_h03|--times last|Fig 4.11: Evangelista final deposits, sands A and B" ;;
    4.13) echo "mangeney_slope0_mui mangeney_slope0_mui_mus038 mangeney_slope0_mui_mu2068 mangeney_slope0_mui_mu2078 mangeney_slope0_mui_i004|--times last --xlim=-0.2,0.4|Fig 4.13: Mangeney, slope 0, mu(I) parameter sweeps (final deposits)" ;;
    4.14) echo "mangeney_slope0_constant mangeney_slope0_mui|--times 0.06,0.2,1.2 --xlim=-0.2,0.4|Fig 4.14: Mangeney, slope 0, constant friction against mu(I)" ;;
    4.15) echo "mangeney_slope0_mui mangeney_slope16_mui mangeney_slope22_mui mangeney_slope0_constant mangeney_slope16_constant mangeney_slope22_constant|--times last|Fig 4.15: Mangeney final deposits on slopes of 0, 16 and 22 deg" ;;
    6.7) echo "saturated_pet_c0 saturated_pet_c03 saturated_pet_c05|--times 0.4,1.2,2.5|Fig 6.7: saturated PET, cohesion 0, 0.3, 0.5 Pa" ;;
    6.11) echo "saturated_pet_phi30 saturated_pet_c05|--times 0.4,1.2,2.5|Fig 6.11: saturated PET, friction angle 30 and 35 deg" ;;
    *) return 1 ;;
  esac
}

for figure in "${figures[@]}"; do
  describe "$figure" > /dev/null || {
    echo "dissertation_figures.sh: error: no figure $figure (4.5 4.8 4.10 4.11 4.13 4.14 4.15 6.7 6.11)" >&2
    exit 2
  }
done
if [ "$list" = 1 ]; then
  for figure in "${figures[@]}"; do
    IFS='|' read -r cases _ title <<< "$(describe "$figure")"
    echo "$title: $cases"
  done
  exit 0
fi
if [ "$check" = 1 ]; then
  uses=0
  for figure in "${figures[@]}"; do
    IFS='|' read -r cases options _ <<< "$(describe "$figure")"
    times=$(sed -n 's/.*--times \([0-9.,]*\).*/\1/p' <<< "$options" | tr ',' ' ')
    for name in $cases; do
      file="$here/cases/$name.yaml"
      [ -f "$file" ] || { echo "dissertation_figures.sh: error: Fig $figure: no $file" >&2; exit 1; }
      listed=$(sed -n 's/^ *profile_times: *\[\(.*\)\].*/\1/p' "$file" | tr -d ' ' | tr ',' ' ')
      for t in $times; do
        awk -v t="$t" -v listed="$listed" 'BEGIN { n = split(listed, v, " ")
          for (i = 1; i <= n; i++) if (v[i] - t < 1e-9 && t - v[i] < 1e-9) exit 0; exit 1 }' || {
          echo "dissertation_figures.sh: error: Fig $figure: $file has no profile time $t (profile_times: $listed)" >&2
          exit 1
        }
      done
      uses=$((uses + 1))
    done
  done
  echo "dissertation_figures.sh: ${#figures[@]} figures, $uses case uses: every case exists and has its figure's profile times"
  exit 0
fi
[ -x "$granflow" ] || { echo "dissertation_figures.sh: error: no $granflow (build first: ./setup.sh)" >&2; exit 1; }
mkdir -p "$runs" "$out"

run_case() {  # runs cases/NAME.yaml into RUNS/NAME unless a completed run is there
  local name=$1 folder="$runs/$1"
  if [ -f "$folder/manifest.yaml" ] && grep -q '^status: "completed"' "$folder/manifest.yaml"; then
    echo "dissertation_figures.sh: $name: using the completed run in $folder"
    return
  fi
  echo "dissertation_figures.sh: $name: running into $folder"
  local command=("$granflow" run "$here/cases/$name.yaml" --output "$folder" --force)
  [ "$np" -gt 1 ] && command=(mpirun -np "$np" "${command[@]}")
  "${command[@]}" > "$runs/$name.out" 2>&1 || {
    echo "dissertation_figures.sh: error: $name failed; see $runs/$name.out" >&2
    exit 1
  }
}

for figure in "${figures[@]}"; do
  IFS='|' read -r cases options title <<< "$(describe "$figure")"
  folders=()
  for name in $cases; do
    run_case "$name"
    folders+=("$runs/$name")
  done
  # shellcheck disable=SC2086  # options holds several words on purpose
  "$here/scripts/plot_run.py" "${folders[@]}" $options --title "$title" --out "$out/fig${figure/./_}.png"
done

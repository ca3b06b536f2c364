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
#   --run-case CASE.yaml   run (or resume) just that case into RUNS/<file name without .yaml>,
#            through the same code as the figures' cases, and draw nothing (the tests use it)
#
# Stopping and resuming: Ctrl-C (SIGINT), SIGTERM or SIGHUP stops the running case cleanly
# (granflow writes a checkpoint); the script says it was interrupted and exits 128 + the signal
# (130, 143, 129). Run it again and each case whose folder is "interrupted" (or still "running",
# from a harder kill, with a checkpoint) continues from its newest checkpoint in the same folder
# (granflow run --restart CKPT --output FOLDER); a completed run is used as it is; any other
# folder (failed, diverged, or no checkpoint) is run again from scratch with --force.
#
# Cost, serial on this project's 2-core machines: all figures about 25 minutes (the Rebillout
# runs 45-90 s each, the Mangeney runs about 50 s, the saturated runs about 90 s). The experiments'
# data are not in ../shared/reference/ (the dissertation gives them as images), so the charts
# hold the simulations only. Needs a build (build/granflow) and python3-matplotlib.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
granflow="$here/build/granflow"
runs=runs out=figures np=1 list=0 check=0 single_case='' figures=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --np) np=$2; shift 2 ;;
    --list) list=1; shift ;;
    --check) check=1; shift ;;
    --run-case) single_case=$2; shift 2 ;;
    -h|--help) sed -n '2,27p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "dissertation_figures.sh: error: unknown option $1" >&2; exit 2 ;;
    *) figures+=("$1"); shift ;;
  esac
done
if [ -n "$single_case" ]; then
  if [ ${#figures[@]} -gt 0 ] || [ "$list" = 1 ] || [ "$check" = 1 ]; then
    echo "dissertation_figures.sh: error: --run-case runs one case: no FIGURE, --list or --check with it" >&2
    exit 2
  fi
  [ -f "$single_case" ] || { echo "dissertation_figures.sh: error: --run-case $single_case: no such file" >&2; exit 2; }
fi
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
mkdir -p "$runs"

# Ctrl-C reaches granflow from the terminal as well, but a SIGTERM sent to this script alone
# would not: granflow runs in the background and a trap passes the signal on as SIGTERM (a
# background job of a script ignores SIGINT until granflow installs its handler, SIGTERM never),
# waits for granflow's checkpoint and says "interrupted" instead of "failed".
child='' current=''
on_signal() {  # on_signal NAME EXIT_CODE
  trap '' INT TERM HUP  # a second Ctrl-C must not cut the checkpoint short
  if [ -n "$child" ]; then
    kill -TERM "$child" 2> /dev/null || true
    wait "$child" 2> /dev/null || true
  fi
  echo "dissertation_figures.sh: interrupted by SIG$1${current:+ while running $current}; run the same command again to resume from its newest checkpoint" >&2
  exit "$2"
}
trap 'on_signal INT 130' INT
trap 'on_signal TERM 143' TERM
trap 'on_signal HUP 129' HUP  # a closed terminal: granflow stops on SIGHUP the same way

newest_checkpoint() {  # newest_checkpoint FOLDER: the highest-numbered checkpoints/step_*.h5, or nothing
  # step_N is zero-padded, so the names sort in step order; only complete files have this name.
  [ -d "$1/checkpoints" ] || return 0
  find "$1/checkpoints" -maxdepth 1 -name 'step_*.h5' 2> /dev/null | sort | tail -n 1
}

run_case() {  # run_case NAME CASE_FILE: runs CASE_FILE into RUNS/NAME unless a completed run is there
  local name=$1 file=$2 folder="$runs/$1" status='' checkpoint=''
  if [ -f "$folder/manifest.yaml" ]; then
    status=$(sed -n 's/^status: "\(.*\)"$/\1/p' "$folder/manifest.yaml")
  fi
  if [ "$status" = completed ]; then
    echo "dissertation_figures.sh: $name: using the completed run in $folder"
    return
  fi
  local why=${status:+ from scratch (it was \"$status\")}
  if [ "$status" = interrupted ] || [ "$status" = running ]; then
    checkpoint=$(newest_checkpoint "$folder")
    why=" from scratch (it was \"$status\", no checkpoint to resume from)"
  fi
  local command=("$granflow" run "$file" --output "$folder")
  if [ -n "$checkpoint" ]; then
    echo "dissertation_figures.sh: $name: resuming the $status run in $folder from $checkpoint"
    command+=(--restart "$checkpoint")
  else
    # --force only ever empties a granflow run folder (one with manifest.yaml), never other data.
    echo "dissertation_figures.sh: $name: running into $folder$why"
    command+=(--force)
  fi
  # granflow-mpirun: plain mpirun exits 1 when signalled, whatever its ranks did.
  [ "$np" -gt 1 ] && command=("$here/scripts/granflow-mpirun" -np "$np" "${command[@]}")
  # Appended, so that the output of an interrupted attempt stays with the one that resumed it.
  echo "== $(date -u +%FT%TZ): ${command[*]}" >> "$runs/$name.out"
  current=$name
  "${command[@]}" >> "$runs/$name.out" 2>&1 &
  child=$!
  local code=0
  wait "$child" || code=$?
  child='' current=''
  if [ "$code" -eq 130 ] || [ "$code" -eq 143 ]; then  # stopped by a signal sent to granflow itself
    echo "dissertation_figures.sh: $name: interrupted (granflow exit $code); run again to resume it; see $runs/$name.out" >&2
    exit "$code"
  elif [ "$code" -ne 0 ]; then
    echo "dissertation_figures.sh: error: $name failed (granflow exit $code); see $runs/$name.out" >&2
    exit 1
  fi
}

if [ -n "$single_case" ]; then
  run_case "$(basename "$single_case" .yaml)" "$single_case"
  exit 0
fi

mkdir -p "$out"
for figure in "${figures[@]}"; do
  IFS='|' read -r cases options title <<< "$(describe "$figure")"
  folders=()
  for name in $cases; do
    run_case "$name" "$here/cases/$name.yaml"
    folders+=("$runs/$name")
  done
  # shellcheck disable=SC2086  # options holds several words on purpose
  "$here/scripts/plot_run.py" "${folders[@]}" $options --title "$title" --out "$out/fig${figure/./_}.png"
done

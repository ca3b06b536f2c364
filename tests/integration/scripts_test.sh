#!/usr/bin/env bash
# Tests of the helper scripts and tools around granflow (scripts/, tests/tools/), one scenario
# per CTest test:
#   scripts_test.sh SCENARIO BUILD_DIR SOURCE_DIR
# Each scenario works in its own scratch folder and exits non-zero with a message on failure.
source "$(dirname "$0")/../support/cli_harness.sh" "$@"
figures="$source_dir/scripts/dissertation_figures.sh"
python=/usr/bin/python3  # Debian's, with matplotlib (scripts/install-deps.sh)

case "$scenario" in
figures_interrupt_resume)
  # scripts/dissertation_figures.sh --run-case (the figures' own run_case): Ctrl-C (SIGINT to the
  # script's process group, as a terminal sends it) and then SIGTERM to the script alone each stop
  # the run with "interrupted" and 130 / 143; each rerun resumes the interrupted run from its
  # newest checkpoint in the same folder, and the end state equals an uninterrupted run's.
  # vortex_long cut to 1 s (about 6 s serial; it writes no interval checkpoints, so each resume
  # starts from the checkpoint written on the signal).
  sed 's/end: 8.0/end: 1.0/' "$cases/vortex_long.yaml" > vortex_resume.yaml
  grep -q '^  end: 1.0$' vortex_resume.yaml || fail "cannot set time.end 1.0 in the case copy"
  folder=runs/vortex_resume
  interrupt() {  # interrupt SIGNAL FRAME CODE: start the script, signal it once FRAME exists
    set -m  # the script in a process group of its own, which does not ignore SIGINT
    "$figures" --runs runs --run-case vortex_resume.yaml >out.txt 2>err.txt &
    local pid=$!
    set +m
    for _ in $(seq 1 300); do [ -s "$folder/fields/$2.pvtr" ] && break; sleep 0.1; done
    [ -s "$folder/fields/$2.pvtr" ] || { cat out.txt err.txt >&2; fail "no $2 within 30 s"; }
    if [ "$1" = INT ]; then kill -INT -- "-$pid"; else kill -TERM "$pid"; fi
    local code=0
    wait "$pid" || code=$?
    cat out.txt err.txt
    [ "$code" -eq "$3" ] || fail "SIG$1: the script exited $code, expected $3"
    expect_text err.txt "interrupted by SIG$1 while running vortex_resume"
    if grep -q "failed" err.txt; then fail "SIG$1 reported as a failure"; fi
    [ "$(status_of "$folder")" = interrupted ] || fail "SIG$1: status $(status_of "$folder"), expected interrupted"
    [ -n "$(ls "$folder"/checkpoints/step_*.h5)" ] || fail "SIG$1: no checkpoint written"
  }
  interrupt INT frame_00002 130
  checkpoint=$(ls "$folder"/checkpoints/step_*.h5 | tail -1)
  interrupt TERM frame_00008 143
  expect_text out.txt "resuming the interrupted run in $folder from $checkpoint"
  expect_text "$folder/run.log" "restarted from $checkpoint"
  checkpoint=$(ls "$folder"/checkpoints/step_*.h5 | tail -1)
  expect_code 0 "$figures" --runs runs --run-case vortex_resume.yaml; cat out.txt
  expect_text out.txt "resuming the interrupted run in $folder from $checkpoint"
  expect_text "$folder/run.log" "restarted from $checkpoint"
  [ "$(status_of "$folder")" = completed ] || fail "status $(status_of "$folder") after the resume, expected completed"
  # The three starts as run.out records them: from scratch, then twice --restart, never --force.
  grep '^== ' runs/vortex_resume.out > starts.txt
  [ "$(wc -l < starts.txt)" -eq 3 ] || { cat starts.txt >&2; fail "expected 3 starts in vortex_resume.out"; }
  if tail -n +2 starts.txt | grep -q -- "--force"; then cat starts.txt >&2; fail "a resume used --force"; fi
  [ "$(grep -c -- "--restart" starts.txt)" -eq 2 ] || { cat starts.txt >&2; fail "expected 2 restarts"; }
  # Resuming twice changed nothing: the same last frame as a run never stopped.
  expect_code 0 "$granflow" run vortex_resume.yaml --output straight
  expect_code 0 "$build/tests/integration/vtk_compare" straight "$folder"; cat out.txt
  # A completed run is used as it is.
  expect_code 0 "$figures" --runs runs --run-case vortex_resume.yaml
  expect_text out.txt "using the completed run in $folder"
  ;;
figures_rerun_choice)
  # What the rerun does with each kind of folder (vortex_small: 1 s, checkpoints at t = 0.5, 1):
  # "running" (a killed run) with checkpoints resumes from the newest; "running" without one, and
  # "diverged", run again from scratch with --force; the folder is completed each time.
  expect_code 0 "$granflow" run "$cases/vortex_small.yaml" --output runs/vortex_small
  rm "$(ls runs/vortex_small/checkpoints/step_*.h5 | tail -1)"  # resume from t = 0.5, not the end
  checkpoint=$(ls runs/vortex_small/checkpoints/step_*.h5 | tail -1)
  [ -n "$checkpoint" ] || fail "no interval checkpoint in vortex_small"
  sed -i 's/^status: .*/status: "running"/' runs/vortex_small/manifest.yaml
  expect_code 0 "$figures" --runs runs --run-case "$cases/vortex_small.yaml"; cat out.txt
  expect_text out.txt "resuming the running run in runs/vortex_small from $checkpoint"
  expect_text runs/vortex_small/run.log "restarted from $checkpoint"
  [ "$(status_of runs/vortex_small)" = completed ] || fail "not completed after resuming a running run"
  rm -r runs/vortex_small/checkpoints
  sed -i 's/^status: .*/status: "running"/' runs/vortex_small/manifest.yaml
  expect_code 0 "$figures" --runs runs --run-case "$cases/vortex_small.yaml"; cat out.txt
  expect_text out.txt 'from scratch (it was "running", no checkpoint to resume from)'
  if grep -q "restarted from" runs/vortex_small/run.log; then fail "a run with no checkpoint was restarted"; fi
  [ "$(status_of runs/vortex_small)" = completed ] || fail "not completed after running from scratch"
  sed -i 's/^status: .*/status: "diverged"/' runs/vortex_small/manifest.yaml
  expect_code 0 "$figures" --runs runs --run-case "$cases/vortex_small.yaml"; cat out.txt
  expect_text out.txt 'from scratch (it was "diverged")'
  [ "$(status_of runs/vortex_small)" = completed ] || fail "not completed after a diverged run"
  expect_code 2 "$figures" --run-case "$cases/vortex_small.yaml" 4.5
  expect_text err.txt "--run-case runs one case"
  ;;
plot_run_no_front)
  # scripts/plot_run.py on a run whose monitors have no front column: a PNG with the profiles
  # only, a note that the front panel is left out, and nothing on stderr (no matplotlib warning).
  sed 's/monitors: \[volume, gamma_min, gamma_max, kinetic_energy, front, residual_height\]/monitors: [volume, gamma_min, gamma_max, kinetic_energy]/' \
    "$cases/vortex_small.yaml" > nofront.yaml
  if grep -q front nofront.yaml; then fail "cannot drop the front monitor from the case copy"; fi
  expect_code 0 "$granflow" run nofront.yaml --output nofront
  if head -1 nofront/monitors.csv | grep -q front; then fail "monitors.csv still has a front column"; fi
  expect_code 0 "$python" "$source_dir/scripts/plot_run.py" nofront --out nofront.png; cat out.txt
  [ -s nofront.png ] || fail "no PNG written"
  expect_text out.txt "front panel left out"
  [ ! -s err.txt ] || { cat err.txt >&2; fail "plot_run.py wrote to stderr"; }
  # With the front monitor: both panels, no note, and no warning either.
  expect_code 0 "$granflow" run "$cases/vortex_small.yaml" --output withfront
  expect_code 0 "$python" "$source_dir/scripts/plot_run.py" withfront nofront --out both.png
  [ -s both.png ] || fail "no PNG written for two runs"
  if grep -q "left out" out.txt; then fail "a panel left out although one run has a front"; fi
  [ ! -s err.txt ] || { cat err.txt >&2; fail "plot_run.py wrote to stderr"; }
  ;;
plot_saturated_dry)
  # scripts/plot_saturated.py refuses a dry (advection) run: exit 2, one line on stderr naming the
  # run folder and its solver, and no PNG written.
  expect_code 0 "$granflow" run "$cases/vortex_small.yaml" --output dry
  expect_code 2 "$python" "$source_dir/scripts/plot_saturated.py" dry
  cat err.txt
  [ "$(wc -l < err.txt)" -eq 1 ] || fail "expected a one-line error"
  expect_text err.txt "plot_saturated.py: error: dry: not a coupled-mixture run"
  expect_text err.txt 'its solver is "advection"'
  [ -z "$(find dry -name '*.png')" ] || fail "PNGs written for a dry run: $(find dry -name '*.png')"
  ;;
plot_groundwater)
  # scripts/plot_groundwater.py on the shipped recharge strip cut to 30 days: both PNGs, their
  # paths on stdout and nothing on stderr; a run of another solver is refused (exit 2, one line).
  expect_code 0 "$granflow" run "$source_dir/cases/recharge_strip.yaml" --output strip \
    --set time.end=2592000 --set "output.profile_times=[0, 1296000, 2592000]"
  expect_code 0 "$python" "$source_dir/scripts/plot_groundwater.py" strip; cat out.txt
  [ -s strip/phreatic_surfaces.png ] && [ -s strip/groundwater_fluxes.png ] || fail "PNGs missing"
  expect_text out.txt "strip/groundwater_fluxes.png"
  [ ! -s err.txt ] || { cat err.txt >&2; fail "plot_groundwater.py wrote to stderr"; }
  expect_code 0 "$granflow" run "$cases/vortex_small.yaml" --output other
  expect_code 2 "$python" "$source_dir/scripts/plot_groundwater.py" other
  [ "$(wc -l < err.txt)" -eq 1 ] || fail "expected a one-line error"
  expect_text err.txt "plot_groundwater.py: error: other: not a richards run"
  ;;
dambreak_compare)
  # tests/tools/dambreak_compare on a synthetic run (a = 0.1 m; the front held at 2a, the residual
  # height at a): its front error and residual-height error equal those computed here from the
  # tables, with the default n^2 = 2, with --n2 2 given, and with --n2 1 on n^2 = 1 tables written
  # here (the shared folder has none: H = h / (n^2 a) then doubles); --n2 1 on the shared folder
  # is refused, naming the missing table.
  tool="$build/tests/integration/dambreak_compare"
  reference="$source_dir/../shared/reference/dambreak"
  mkdir run mine
  printf 'time,dt,step,front,residual_height\n0,0.001,0,0.2,0.1\n0.5,0.001,500,0.2,0.1\n' > run/monitors.csv
  cp "$reference/martin_moyce_1952_n2eq2_front.csv" mine/martin_moyce_1952_n2eq1_front.csv
  cp "$reference/martin_moyce_1952_n2eq2_height.csv" mine/martin_moyce_1952_n2eq1_height.csv
  check() {  # check N2 REFERENCE_DIR [options]: the tool's last line against the tables
    local n2=$1 dir=$2; shift 2
    expect_code 0 "$tool" run "$dir" 0.1 "$@"
    tail -1 out.txt
    local front height
    front=$(awk -F, '!/^#/ && $1 + 0 >= 0.4 { s += (2 - $2 > 0 ? 2 - $2 : $2 - 2) / $2; n++ } END { printf "%.2f", 100 * s / n }' \
      "$dir/martin_moyce_1952_n2eq${n2}_front.csv")
    height=$(awk -F, -v n2="$n2" '!/^#/ && /^[0-9]/ && $1 + 0 <= 3 { d = 1 / n2 - $2; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.4f", m }' \
      "$dir/martin_moyce_1952_n2eq${n2}_height.csv")
    echo "expected: front_error_percent $front residual_height_max_error $height (n2 $n2)"
    awk -v f="$front" -v h="$height" -v n2="$n2" '/^front_error_percent/ {
        found = 1; if ($2 != f || $4 != h || $6 != n2",") bad = 1 } END { exit !(found && !bad) }' out.txt ||
      fail "n^2 = $n2: printed $(tail -1 out.txt), expected front $front, residual height $height"
  }
  check 2 "$reference"
  default=$(tail -1 out.txt)
  check 2 "$reference" --n2 2
  [ "$(tail -1 out.txt)" = "$default" ] || fail "--n2 2 differs from the default"
  check 1 mine --n2 1
  [ "$(tail -1 out.txt)" != "$default" ] || fail "--n2 1 printed the n^2 = 2 result"
  expect_code 2 "$tool" run "$reference" 0.1 --n2 1
  expect_text err.txt "no Martin & Moyce table for n^2 = 1: $reference/martin_moyce_1952_n2eq1_front.csv is missing"
  expect_code 2 "$tool" run "$reference" 0.1 --n2 two; expect_text err.txt "--n2 two: not a number"
  ;;
*)
  fail "unknown scenario"
  ;;
esac
echo "PASS ($scenario)"

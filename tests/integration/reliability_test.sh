#!/usr/bin/env bash
# Run folders, checkpoints, signals and errors through the real program (issue 19), one scenario
# per CTest test:
#   reliability_test.sh SCENARIO BUILD_DIR SOURCE_DIR
# Each scenario says which items of the issue it shows; each failed on main at e271e76.
source "$(dirname "$0")/../support/cli_harness.sh" "$@"
compare="$build/tests/integration/vtk_compare"
vortex="$cases/vortex_small.yaml"

tree_digest() {  # tree_digest FOLDER: one digest of every file's name and content
  (cd "$1" && find . -type f -print0 | sort -z | xargs -0 md5sum) | md5sum
}
wait_for() {  # wait_for FILE [SECONDS]: until FILE exists and is not empty
  local tries=$((${2:-30} * 10))
  for _ in $(seq 1 "$tries"); do [ -s "$1" ] && return 0; sleep 0.1; done
  fail "$1 did not appear within ${2:-30} s"
}
# patch_double FILE FROM TO: replaces the middle one of the 8-byte little-endian doubles FROM
# in FILE by TO (a checkpoint's field data: many equal values, unlike its few attributes).
patch_double() {
  python3 - "$@" <<'EOF'
import struct, sys
path, old, new = sys.argv[1], struct.pack('<d', float(sys.argv[2])), struct.pack('<d', float(sys.argv[3]))
data = bytearray(open(path, 'rb').read())
hits, at = [], data.find(old)
while at >= 0:
    hits.append(at)
    at = data.find(old, at + 1)
if len(hits) < 10:
    sys.exit(f"{path}: only {len(hits)} values {sys.argv[2]}")
at = hits[len(hits) // 2]
data[at:at + 8] = new
open(path, 'wb').write(data)
EOF
}

case "$scenario" in
checkpoint_identity)
  # Item 1: a checkpoint carries its grid, solver, fields, settings and per-field checksums; a
  # mismatch is an error naming what differs; deliberate changes of time/output are allowed and
  # recorded. Item 16: a checkpoint whose data are NaN says so.
  expect_code 0 "$granflow" run "$vortex" --output small
  checkpoint=small/checkpoints/step_00000050.h5
  [ -s "$checkpoint" ] || fail "no interval checkpoint at step 50"
  # Another grid (the issue's case: a larger grid's checkpoint into a smaller case ran silently).
  sed 's/cells: \[40, 32\]/cells: [20, 16]/' "$vortex" > coarse.yaml
  expect_code 2 "$granflow" run coarse.yaml --output coarse --restart "$checkpoint"
  expect_text err.txt "the checkpoint's grid (2-D, cells 40 x 32"
  expect_text err.txt "is not this case's (2-D, cells 20 x 16"
  [ ! -e coarse ] || fail "a refused restart created its folder"
  # Another solver.
  expect_code 2 "$granflow" run "$cases/hydrostatic.yaml" --output other --restart "$checkpoint"
  expect_text err.txt "the checkpoint is of solver 'advection', this case (solver.type) is 'two_phase'"
  # Other physics: refused, unless accepted; either way named and recorded.
  sed 's/density: 1000,/density: 999,/' "$vortex" > denser.yaml
  expect_code 2 "$granflow" run denser.yaml --output denser --restart "$checkpoint"
  expect_text err.txt "the case's materials settings differ from those the checkpoint was written with"
  expect_code 0 "$granflow" run denser.yaml --output denser --restart "$checkpoint" --accept-changed-settings
  expect_text denser/manifest.yaml 'restart_changed_settings: "materials"'
  # A longer end time: allowed, recorded, and the run goes on to it.
  sed 's/end: 1.0/end: 1.25/' "$vortex" > longer.yaml
  expect_code 0 "$granflow" run longer.yaml --output longer --restart "$checkpoint"
  expect_text longer/manifest.yaml 'restart_changed_settings: "time"'
  expect_text longer/manifest.yaml 'simulated_time_s: 1.25'
  # One value changed in the file: the checksum catches it.
  cp "$checkpoint" damaged.h5 && patch_double damaged.h5 1.0 0.75
  expect_code 2 "$granflow" run "$vortex" --output damaged --restart damaged.h5
  expect_text err.txt "field 'gamma' fails its checksum"
  # NaN in the data: said as such (item 16), not "diverged" later.
  cp "$checkpoint" nan.h5 && patch_double nan.h5 1.0 nan
  expect_code 2 "$granflow" run "$vortex" --output nan --restart nan.h5
  expect_text err.txt "field 'gamma' holds non-finite values (NaN or infinity): the checkpoint is damaged"
  # Not a checkpoint at all.
  echo "not hdf5" > text.h5
  expect_code 2 "$granflow" run "$vortex" --output text --restart text.h5
  expect_text err.txt "text.h5: not a readable granflow checkpoint"
  # The intact one on 2 ranks (checksums do not depend on the decomposition) equals the 1-rank run.
  expect_code 0 "${mpirun_cmd[@]}" 2 "$granflow" run "$vortex" --output two --restart "$checkpoint"
  expect_code 0 "$compare" small two --tolerance 1e-12; cat out.txt
  ;;
restart_folders)
  # Item 2: a restart continues only its own run folder (or a copy of it) or goes to a new one;
  # without --output it continues its own. Item 3: a refused restart leaves a completed run's
  # folder untouched. Item 6: a checkpoint at or past time.end is refused.
  expect_code 0 "$granflow" run "$vortex" --output first
  expect_code 0 "$granflow" run "$vortex"  # a second, completed run in runs/vortex_small
  other=$(tree_digest runs/vortex_small)
  mine=$(tree_digest first)
  # Into another run's folder, explicitly: refused, nothing touched.
  expect_code 2 "$granflow" run "$vortex" --restart first/checkpoints/step_00000050.h5 \
    --output runs/vortex_small
  expect_text err.txt "run folder runs/vortex_small holds another run than the checkpoint's (first)"
  [ "$(tree_digest runs/vortex_small)" = "$other" ] || fail "another run's folder was changed"
  # Without --output: the checkpoint's own folder, not runs/<name> (which holds the other run).
  expect_code 0 "$granflow" run "$vortex" --restart first/checkpoints/step_00000050.h5
  expect_text first/run.log "restarted from first/checkpoints/step_00000050.h5"
  [ "$(tree_digest runs/vortex_small)" = "$other" ] || fail "runs/vortex_small was written"
  expect_code 0 "$compare" first runs/vortex_small; cat out.txt
  # A pruned (missing) checkpoint named in a completed run's folder: exit 2, folder untouched.
  mine=$(tree_digest first)
  expect_code 2 "$granflow" run "$vortex" --restart first/checkpoints/step_00000010.h5 --output first
  expect_text err.txt "first/checkpoints/step_00000010.h5: checkpoint file not found"
  [ "$(tree_digest first)" = "$mine" ] || fail "a failed restart changed the completed run"
  expect_text first/manifest.yaml 'status: "completed"'
  # The final checkpoint (t = 1 = time.end) and a shorter case: nothing left to run (item 6).
  expect_code 2 "$granflow" run "$vortex" --restart first/checkpoints/step_00000100.h5
  expect_text err.txt "not before the case's time.end = 1 s: nothing is left to run"
  sed -e 's/end: 1.0/end: 0.4/' -e 's/profile_times: \[0.5\]/profile_times: [0.25]/' "$vortex" > shorter.yaml
  expect_code 2 "$granflow" run shorter.yaml --restart first/checkpoints/step_00000050.h5
  expect_text err.txt "the checkpoint is at t = 0.5 s, not before the case's time.end = 0.4 s"
  [ "$(tree_digest first)" = "$mine" ] || fail "a refused restart changed the completed run"
  # A copy of the folder is the same run (same run_id): it may be continued, and --force with
  # --restart does not empty it (the frames before the checkpoint stay).
  cp -r first copy
  expect_code 0 "$granflow" run "$vortex" --restart first/checkpoints/step_00000050.h5 --output copy --force
  [ -s copy/fields/frame_00001_p0000.vtr ] || fail "a restart with --force emptied its folder"
  [ "$(wc -l < copy/monitors.csv)" -eq "$(wc -l < first/monitors.csv)" ] || fail "monitor rows lost"
  # A new folder continues the run under a new run_id and says which it continues.
  expect_code 0 "$granflow" run "$vortex" --restart first/checkpoints/step_00000050.h5 --output new
  id=$(sed -n 's/^run_id: "\(.*\)"$/\1/p' first/manifest.yaml)
  expect_text new/manifest.yaml "continues_run_id: \"$id\""
  ;;
folder_lock)
  # Item 4: a live run holds a lock on its folder; --force (or a restart) into it is refused;
  # the lock of a killed run is detected and reported by the next run.
  "$granflow" run "$cases/vortex_long.yaml" --output live >live.out 2>&1 &
  pid=$!
  wait_for live/fields/frame_00001.pvtr
  expect_code 2 "$granflow" run "$vortex" --output live --force
  expect_text err.txt "run folder live is in use by another run (pid $pid on "
  [ -s live/fields/frame_00001.pvtr ] || fail "--force emptied a live run's folder"
  kill -9 "$pid"; wait "$pid" || true
  [ -e live/.granflow.lock ] || fail "the killed run left no lock file to detect"
  expect_code 0 "$granflow" run "$vortex" --output live --force
  expect_text err.txt "found the lock of a run that did not end cleanly (pid $pid on "
  expect_text live/run.log "found the lock of a run that did not end cleanly (pid $pid on "
  [ ! -e live/.granflow.lock ] || fail "a finished run left its lock file"
  [ -z "$(find live -name '*.tmp')" ] || fail "temporary files left behind"
  ;;
large_end_time)
  # Item 5: the time step never exceeds max_dt however long the run (time.end 1e9 took 0.1 s
  # steps against max_dt 0.005 s, and the kinetic energy jumped from 1.07 J to 455 J, beyond
  # the column's whole potential energy, rho g a (2a)^2 / 2 = 157 J per metre). Item 12:
  # the monitors of a batch run (no terminal) are in monitors.csv as they are computed, with a
  # progress line in run.log at the --progress-interval.
  sed 's/^  end: 0.4$/  end: 1.0e9/' "$source_dir/cases/water_dam_break.yaml" > long_end.yaml
  grep -q '^  end: 1.0e9$' long_end.yaml || fail "cannot set time.end in the case copy"
  "$granflow" run long_end.yaml --output run --progress-interval 1 >run.out 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do
    [ -f run/monitors.csv ] && [ "$(wc -l < run/monitors.csv)" -gt 40 ] && break
    sleep 0.1
  done
  rows=$(wc -l < run/monitors.csv)
  [ "$rows" -gt 40 ] || fail "monitors.csv has $rows lines while the run is going (not streamed)"
  sleep 2.5
  grep -q "info progress: t = .* step .* ETA" run/run.log || { cat run/run.log >&2; fail "no progress line in run.log"; }
  kill -TERM "$pid"; set +e; wait "$pid"; code=$?; set -e
  [ "$code" -eq 143 ] || fail "SIGTERM run exited $code"
  awk -F, 'NR == 1 { for (c = 1; c <= NF; c++) if ($c == "kinetic_energy") kc = c; next }
    $2 > dt { dt = $2 } $kc > ke { ke = $kc }
    END { printf "%d steps: largest dt %.17g s (max_dt 0.005), largest kinetic energy %.4g J\n", NR - 1, dt, ke
          exit !(NR > 40 && dt <= 0.005 && ke < 157) }' run/monitors.csv || fail "dt above max_dt or energy jump"
  ;;
hangup_pipe)
  # Item 7: SIGHUP (a closed terminal) and SIGPIPE (output piped into head) stop the run like
  # SIGTERM: a checkpoint, manifest "interrupted", exit 128 + signal.
  "$granflow" run "$cases/vortex_long.yaml" --output hup >hup.out 2>&1 &
  pid=$!
  wait_for hup/fields/frame_00001.pvtr
  kill -HUP "$pid"; set +e; wait "$pid"; code=$?; set -e
  [ "$code" -eq 129 ] || { cat hup.out >&2; fail "SIGHUP run exited $code, expected 129"; }
  expect_text hup/manifest.yaml 'status: "interrupted"'
  expect_text hup/run.log "stopped by signal 1 (SIGHUP)"
  ls hup/checkpoints/step_*.h5 >/dev/null || fail "no checkpoint after SIGHUP"
  # Standard output into `head -1`, which exits after the first line: the next line written
  # raises SIGPIPE. Without a terminal the progress line is off: a checkpoint's log line, about
  # a second in, does it.
  sed 's/^  field_interval: 0.05$/  field_interval: 0.05\n  checkpoint_interval: 0.05/' \
    "$cases/vortex_long.yaml" > chatty.yaml
  grep -q "checkpoint_interval: 0.05" chatty.yaml || fail "cannot set checkpoint_interval"
  set +e
  "$granflow" run chatty.yaml --output pipe 2>pipe.err | head -1 >/dev/null
  code=${PIPESTATUS[0]}
  set -e
  [ "$code" -eq 141 ] || { cat pipe.err >&2; fail "piped run exited $code, expected 141"; }
  expect_text pipe/manifest.yaml 'status: "interrupted"'
  expect_text pipe/run.log "(SIGPIPE)"
  checkpoint=$(ls pipe/checkpoints/step_*.h5 | tail -1)
  sed 's/end: 8.0/end: 0.3/' chatty.yaml > short.yaml
  expect_code 0 "$granflow" run short.yaml --output pipe --restart "$checkpoint"
  ;;
stop_in_substeps)
  # Item 8: a stop signal is seen inside a step's sub-steps, so even a run whose single driver
  # step is thousands of Richards substeps stops within seconds (it ignored SIGTERM for 400 s).
  # Celia problem 2 at 0.2 mm cells, with substeps that fail beyond 3 Newton iterations and a
  # step that grows 50-fold after each success: its first driver step takes about 4 s (3408
  # Newton iterations), its second about 17 s. The signal comes 1 s into the second.
  sed -e 's/cells: \[1, 120\]/cells: [1, 3000]/' -e 's/max_dt: 2000/max_dt: 95000/' \
      -e 's/field_interval: 19000/field_interval: 0/' -e 's/profile_times: \[.*\]/profile_times: []/' \
      -e 's/^    iteration: newton$/    iteration: newton\n    max_iterations: 3\n    dt_increase: 50\n    min_dt: 1.0e-9/' \
      "$source_dir/cases/celia_problem2.yaml" > one_step.yaml
  grep -q "dt_increase: 50" one_step.yaml || fail "cannot set the numerics in the case copy"
  "$granflow" run one_step.yaml --output slow >slow.out 2>&1 &
  pid=$!
  for _ in $(seq 1 300); do
    [ -f slow/monitors.csv ] && [ "$(awk -F, 'END { print $3 }' slow/monitors.csv)" = 1 ] && break
    sleep 0.1
  done
  [ "$(awk -F, 'END { print $3 }' slow/monitors.csv)" = 1 ] || fail "step 1 not done within 30 s"
  sleep 1
  kill -0 "$pid" 2>/dev/null || fail "the run ended before it could be stopped"
  start=$(date +%s.%N)
  kill -TERM "$pid"; set +e; wait "$pid"; code=$?; set -e
  took=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
  echo "stopped $took s after SIGTERM"
  [ "$code" -eq 143 ] || { cat slow.out >&2; fail "exited $code, expected 143"; }
  awk -v t="$took" 'BEGIN { exit !(t < 3) }' || fail "took $took s to stop (limit 3 s)"
  expect_text slow/manifest.yaml 'status: "interrupted"'
  # The checkpoint is the state of the last completed step (the abandoned one is rolled back).
  step=$(awk -F, 'END { print $3 }' slow/monitors.csv)
  [ -s "slow/checkpoints/$(printf 'step_%08d.h5' "$step")" ] || fail "no checkpoint of step $step"
  ;;
mpirun_signals)
  # Item 9: under mpirun, a stop signal gives 128 + signal. Sent to the ranks (as schedulers do),
  # plain mpirun passes 143 on; sent to mpirun itself, Open MPI exits 1 whatever the ranks did,
  # so scripts/granflow-mpirun stands in for it: Ctrl-C (SIGINT to its process group) gives 130
  # and SIGTERM 143, each after a checkpoint on every rank.
  "${mpirun_cmd[@]}" 2 "$granflow" run "$cases/vortex_long.yaml" --output ranks >ranks.out 2>&1 &
  pid=$!
  wait_for ranks/fields/frame_00001.pvtr
  pkill -TERM -f "^$granflow run $cases/vortex_long.yaml --output ranks"
  set +e; wait "$pid"; code=$?; set -e
  [ "$code" -eq 143 ] || { cat ranks.out >&2; fail "ranks signalled: mpirun exited $code, expected 143"; }
  wrapper="$source_dir/scripts/granflow-mpirun"
  for signal in INT TERM; do
    # A background job of a script ignores SIGINT, and so would the wrapper: env restores it.
    setsid env --default-signal=INT "$wrapper" --oversubscribe -np 2 "$granflow" run "$cases/vortex_long.yaml" \
      --output "wrapped_$signal" >"wrapped_$signal.out" 2>&1 &
    pid=$!
    wait_for "wrapped_$signal/fields/frame_00001.pvtr"
    kill "-$signal" -- "-$pid"  # the whole process group, as a terminal's Ctrl-C
    set +e; wait "$pid"; code=$?; set -e
    want=$([ "$signal" = INT ] && echo 130 || echo 143)
    [ "$code" -eq "$want" ] || { cat "wrapped_$signal.out" >&2; fail "SIG$signal: exited $code, expected $want"; }
    expect_text "wrapped_$signal/manifest.yaml" 'status: "interrupted"'
    expect_text "wrapped_$signal/manifest.yaml" "ranks: 2"
    ls "wrapped_$signal"/checkpoints/step_*.h5 >/dev/null || fail "no checkpoint after SIG$signal"
  done
  ;;
disk_full)
  # Items 10 and 11: a full disk stops the run with one line naming the cause, no temporary
  # files, the last good checkpoint kept and loadable, and the failure in run.log and the
  # manifest (status "failed", the message). Needs a small file system: a 1.2 MB tmpfs. (Before:
  # "error while writing ...", 0.5 MB .tmp files left, the manifest "running".)
  mkdir -p small
  mount -t tmpfs -o size=1200k tmpfs small 2>mount.err || {
    echo "cannot mount a tmpfs here ($(cat mount.err)): this check needs root in a container that allows mounts"
    exit 77
  }
  trap 'umount "$work/small" 2>/dev/null; rm -rf "$work"' EXIT
  # Frames and checkpoints of about 330 kB: frame 0, then at t = 0.05 frame 1 and a checkpoint
  # fit; frame 2 at t = 0.1 does not.
  sed 's/^  fields: \[gamma\]/  fields: [gamma]\n  checkpoint_interval: 0.05/' \
    "$cases/vortex_long.yaml" > filling.yaml
  grep -q "checkpoint_interval: 0.05" filling.yaml || fail "cannot set checkpoint_interval"
  expect_code 1 "$granflow" run filling.yaml --output small/run
  cat err.txt
  [ "$(grep -c . err.txt)" -le 3 ] || fail "more than 3 lines on standard error"
  expect_text err.txt "no space left on device"
  [ -z "$(find small -name '*.tmp')" ] || { find small -name '*.tmp' >&2; fail "temporary files left behind"; }
  expect_text small/run/manifest.yaml 'status: "failed"'
  expect_text small/run/manifest.yaml "no space left on device"
  expect_text small/run/run.log "error cannot write"
  expect_text small/run/run.log "the last good checkpoint is small/run/checkpoints/step_"
  checkpoint=$(sed -n 's/^last_checkpoint: "\(.*\)"$/\1/p' small/run/manifest.yaml)
  [ -s "$checkpoint" ] || fail "the last good checkpoint $checkpoint is gone"
  cp "$checkpoint" good.h5
  umount small; trap 'rm -rf "$work"' EXIT
  sed 's/end: 8.0/end: 0.5/' filling.yaml > resume.yaml
  expect_code 0 "$granflow" run resume.yaml --output resumed --restart good.h5
  ;;
input_errors)
  # Items 13-15: errors that reach PETSc name the key and exit 2; check allocates no grid and
  # prints the memory the run needs; exit 2 for a missing checkpoint or an existing folder.
  sed 's/cells: \[40, 32\]/cells: [40000, 40000]/' "$vortex" > huge.yaml
  /usr/bin/time -q -f "%e %M" -o check_cost.txt "$granflow" check huge.yaml >out.txt 2>err.txt &&
    fail "huge grid accepted"
  expect_text err.txt "huge.yaml:5: grid.cells: 1600000000 cells need about"
  expect_text err.txt "of memory on this machine"
  read -r seconds kilobytes < check_cost.txt
  echo "check of 1.6e9 cells: $seconds s, $kilobytes kB"
  awk -v s="$seconds" -v k="$kilobytes" 'BEGIN { exit !(s < 5 && k < 200000) }' || fail "check took $seconds s, $kilobytes kB"
  expect_code 2 "$granflow" run huge.yaml --output huge; [ ! -e huge ] || fail "refused run wrote output"
  expect_code 0 "$granflow" check "$vortex"; expect_text out.txt "1280 cells); memory needed about"
  { cat "$vortex"; echo 'solver_options: {vof: "-ksp_type no_such_ksp"}'; } > bad_ksp.yaml
  expect_code 2 "$granflow" check bad_ksp.yaml
  expect_text err.txt 'bad_ksp.yaml:26: solver_options.vof: PETSc refuses the options "-ksp_type no_such_ksp"'
  expect_text err.txt "KSP type no_such_ksp"
  # The same options on the command line: refused before anything is allocated, exit 2.
  expect_code 2 "$granflow" run "$vortex" --output cl -viscous_pc_type no_such_pc
  expect_text err.txt "PETSc refuses the command line's -viscous_... options: PETSc error 86: Unable to find requested PC type no_such_pc"
  [ ! -e cl ] || fail "a refused run wrote output"
  sed 's/cells: \[40, 32\]/cells: [3, 3]/' "$vortex" > tiny.yaml
  expect_code 2 timeout 60 "${mpirun_cmd[@]}" 4 "$granflow" run tiny.yaml --output tiny
  expect_text err.txt "tiny.yaml:5: grid.cells: 4 ranks split the grid into 2 blocks along axis 0, some 1 cell(s) wide"
  sed 's/fields: \[gamma, velocity, density, viscosity\]/fields: [gamma, pressure]/' "$vortex" > nopressure.yaml
  expect_code 2 "$granflow" check nopressure.yaml
  expect_text err.txt "nopressure.yaml:17: output.fields: field 'pressure' is not produced by solver 'advection'"
  expect_code 2 "$granflow" run "$vortex" --output x --restart missing.h5
  expect_text err.txt "missing.h5: checkpoint file not found"
  mkdir -p exists && touch exists/file
  expect_code 2 "$granflow" run "$vortex" --output exists; expect_text err.txt "already exists"
  ;;
*)
  fail "unknown scenario"
  ;;
esac
echo "PASS ($scenario)"

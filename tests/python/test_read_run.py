"""granflow.read_run on short water-column runs (cases/water_dam_break.yaml on a 64 x 20 grid to
t = 0.05 s): monitors, profiles and fields against the manifest, the monitors and a 2-rank run.

    GRANFLOW_EXECUTABLE=build/granflow PYTHONPATH=python /usr/bin/python3 -m pytest \
        tests/python/test_read_run.py
"""

import glob
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import granflow
from granflow._executable import granflow_executable

REPO = Path(__file__).resolve().parents[2]
CELLS = (64, 20)
EXTENT = (1.6, 0.5)


def _executable_or_skip():
    try:
        return granflow_executable()
    except FileNotFoundError as error:
        pytest.skip(f"no granflow binary: {error}")


def _edit(text, pattern, replacement):
    edited, count = re.subn(pattern, replacement, text)
    assert count == 1, f"the case no longer has {pattern!r}"
    return edited


def small_water_column(folder):
    """cases/water_dam_break.yaml made small: 64 x 20 cells to t = 0.05 s, a frame every
    0.01 s, profiles at 0.02 and 0.05 s."""
    text = (REPO / "cases" / "water_dam_break.yaml").read_text()
    text = _edit(text, r"cells: \[320, 100\]", f"cells: [{CELLS[0]}, {CELLS[1]}]")
    text = _edit(text, r"end: 0\.4", "end: 0.05")
    text = _edit(text, r"field_interval: 0\.02",
                 "field_interval: 0.01\n  profile_times: [0.02, 0.05]")
    text = _edit(text, r"checkpoint_interval: 0\.2", "checkpoint_interval: 0")
    path = Path(folder) / "water_column_small.yaml"
    path.write_text(text)
    return path


def _run(command, env=None):
    done = subprocess.run(command, capture_output=True, text=True, env=env)
    assert done.returncode == 0, f"{' '.join(map(str, command))} failed:\n{done.stderr}"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    executable = _executable_or_skip()
    folder = tmp_path_factory.mktemp("read_run")
    case = small_water_column(folder)
    _run([executable, "run", str(case), "--output", str(folder / "one_rank")])
    mpirun = shutil.which("mpirun")
    assert mpirun, "mpirun is not on PATH (the 2-rank comparison needs it)"
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    _run([mpirun, "-np", "2", executable, "run", str(case), "--output", str(folder / "two_ranks")],
         env=env)
    return granflow.read_run(folder / "one_rank"), granflow.read_run(folder / "two_ranks")


def test_manifest_and_monitors(runs):
    run, _ = runs
    assert run.status == "completed"
    steps = int(run.manifest["steps"])
    monitors = run.monitors
    # monitor_interval 0: one row at step 0, then one per step.
    assert len(monitors) == steps + 1
    assert np.array_equal(monitors["step"].to_numpy(), np.arange(steps + 1))
    assert abs(monitors["time"].iloc[-1] - float(run.manifest["simulated_time_s"])) <= 1e-15
    assert abs(np.sum(monitors["dt"]) - 0.05) <= 1e-12
    assert "end: 0.05" in run.case_text


def test_field_shape_coordinates_and_volume(runs):
    run, _ = runs
    times = run.frame_times
    assert len(times) == 6 and abs(times[-1] - 0.05) <= 1e-12
    gamma = run.field("gamma")
    assert gamma.shape == CELLS == run.grid.shape
    assert run.grid.axes == ("x", "z")
    for a in range(2):
        assert len(run.grid.nodes[a]) == CELLS[a] + 1
        assert np.max(np.abs(run.grid.spacing[a] - EXTENT[a] / CELLS[a])) <= 1e-15
    # The column 0.2 m x 0.4 m at t = 0: cells with centres inside it are full of water.
    x, z = np.meshgrid(*run.grid.centres, indexing="ij")
    initial = run.field("gamma", time=0.0)
    assert np.array_equal(initial, ((x < 0.2) & (z < 0.4)).astype(float))
    volume = run.grid.cell_volume
    v0, v_end = np.sum(initial * volume), np.sum(gamma * volume)
    assert abs(v0 - 0.08) <= 1e-14
    assert abs(v_end - v0) <= 1e-10 * v0
    monitored = run.monitors.set_index("time")["volume"]
    assert abs(v_end - monitored.iloc[-1]) <= 1e-12 * v0
    velocity = run.field("velocity")
    assert velocity.shape == CELLS + (2,)
    # The water falls: the mean vertical velocity of the water is negative, the front moves on.
    assert np.sum(velocity[..., 1] * gamma) < 0
    assert np.sum(velocity[..., 0] * gamma) > 0


def test_profiles(runs):
    run, _ = runs
    assert np.allclose(run.profile_times, [0.02, 0.05], rtol=0, atol=1e-12)
    profile = run.profile(0.05)
    assert np.max(np.abs(profile["x"].to_numpy() - run.grid.centres[0])) <= 1e-9
    # h(x) = sum(gamma dz) over the column: its integral over x is the heavy-phase volume
    # (profiles carry 10 significant digits).
    dx = EXTENT[0] / CELLS[0]
    volume = run.monitors.set_index("time")["volume"].iloc[-1]
    assert abs(np.sum(profile["h"]) * dx - volume) <= 1e-8 * volume
    with pytest.raises(KeyError, match=r"0\.02, 0\.05"):
        run.profile(0.03)
    with pytest.raises(KeyError, match="gamma.*velocity.*pressure"):
        run.field("no_such_field")
    with pytest.raises(FileNotFoundError, match="no_such_run"):
        granflow.read_run(Path(run.folder).parent / "no_such_run")


def test_two_ranks_assemble_to_the_one_rank_field(runs):
    one, two = runs
    assert int(two.manifest["ranks"]) == 2
    frame = os.path.join(two.folder, "fields", "frame_00000_p*.vtr")
    assert len(glob.glob(frame)) == 2
    assert one.frame_times == two.frame_times
    assert np.array_equal(one.grid.nodes[0], two.grid.nodes[0])
    for name in ("gamma", "velocity", "pressure"):
        # The initial frame is the initial state, set cell by cell (the pressure is 0 before
        # the first solve): bit for bit on any number of ranks.
        assert np.array_equal(one.field(name, time=0.0), two.field(name, time=0.0)), name
        # Later frames: the pressure solves' sums run in another order on 2 ranks, so the
        # fields agree to round-off only (about 1e-15 relative over these 10 steps).
        for t in one.frame_times[1:]:
            a, b = one.field(name, time=t), two.field(name, time=t)
            assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(a)), (name, t)

"""granflow.Simulation in process: the same run as the command line, bit for bit; fields read,
changed and written back; run(until) lands on its time; the whole field gathered on 2 ranks."""

import os
import subprocess
import sys

import numpy as np
import pandas
import pytest

import granflow
from conftest import REPO, run_cli, small_water_column


def test_stepping_from_python_equals_granflow_run(granflow_exe, tmp_path):
    case_file = small_water_column(tmp_path)
    run_cli(granflow_exe, "run", case_file, "--output", tmp_path / "cli")
    sim = granflow.Simulation(case_file, output=tmp_path / "py")
    while not sim.finished:
        sim.step()
    sim.finish()
    cli = (tmp_path / "cli" / "monitors.csv").read_bytes()
    assert (tmp_path / "py" / "monitors.csv").read_bytes() == cli
    frames = sorted((tmp_path / "cli" / "fields").glob("*.vtr"))
    assert len(frames) >= 3
    for frame in frames:  # the final fields, and every frame before
        assert (tmp_path / "py" / "fields" / frame.name).read_bytes() == frame.read_bytes()
    monitors = sim.monitors
    assert isinstance(monitors, pandas.DataFrame)
    assert len(monitors) == sim.steps + 1  # every step and the initial state
    # run() to the end is the command line's loop too.
    whole = granflow.Simulation(case_file, output=tmp_path / "py_run")
    assert whole.run() == pytest.approx(whole.end_time, abs=1e-12)
    assert (tmp_path / "py_run" / "monitors.csv").read_bytes() == cli


def test_fields_round_trip_and_changes_are_seen(tmp_path):
    sim = granflow.Simulation(small_water_column(tmp_path), output=tmp_path / "run")
    layouts = sim.field_layouts()
    assert layouts["gamma"] == "cell" and layouts["velocity_x"] == "face_x"
    grid = sim.grid
    gamma = sim.field("gamma")
    assert gamma.shape == tuple(grid["cells"])
    assert sim.field("velocity_x").shape == (grid["cells"][0] + 1, grid["cells"][1])
    cell_area = np.prod(grid["spacing"])
    volume = gamma.sum() * cell_area
    assert volume == pytest.approx(sim.monitors["volume"][0], rel=1e-12)
    assert volume == pytest.approx(0.2 * 0.4, rel=0.01)  # the column, 0.2 m x 0.4 m
    # [i, j] is (x, y): the column stands at the left wall.
    assert gamma[0, 0] == 1.0 and gamma[-1, 0] == 0.0 and gamma[0, -1] == 0.0
    sim.set_field("gamma", gamma * 0.5)
    assert np.array_equal(sim.field("gamma"), gamma * 0.5)
    sim.step()
    after = sim.field("gamma").sum() * cell_area
    assert after == pytest.approx(volume * 0.5, rel=1e-10)  # the step carried the halved column
    with pytest.raises(ValueError, match="neither this rank's block"):
        sim.set_field("gamma", np.zeros((3, 3)))
    with pytest.raises(KeyError, match="no field 'gama'"):
        sim.field("gama")


def test_run_until_lands_on_the_time(tmp_path):
    sim = granflow.Simulation(small_water_column(tmp_path, end=0.05), output=tmp_path / "run")
    assert sim.run(until=0.0123) == pytest.approx(0.0123, abs=1e-14)
    assert not sim.finished
    sim.run()
    assert sim.time == pytest.approx(0.05, abs=1e-14) and sim.finished


def test_a_case_error_from_python(tmp_path):
    case = granflow.Case.load(small_water_column(tmp_path))
    with pytest.raises(granflow.CaseError, match="grid.cells"):
        case["grid.cells"] = [0, 4]


GATHER_SCRIPT = """
import sys, numpy as np, granflow
sim = granflow.Simulation(sys.argv[1], output=sys.argv[2], force=True)
sim.run(until=0.02)
whole = sim.field("gamma", gather=True)
block = sim.field("gamma")
if sim.grid["rank"] == 0:
    np.save(sys.argv[3], whole)
    print("ranks", sim.grid["ranks"], "block", block.shape, "whole", whole.shape)
else:
    assert whole is None
"""


def test_two_ranks_gather_the_serial_field(tmp_path):
    case_file = small_water_column(tmp_path)
    script = tmp_path / "gather.py"
    script.write_text(GATHER_SCRIPT)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    outputs = {}
    for ranks in (1, 2):
        result = subprocess.run(["mpirun", "-np", str(ranks), "--oversubscribe", sys.executable,
                                 str(script), str(case_file), str(tmp_path / f"np{ranks}"),
                                 str(tmp_path / f"np{ranks}.npy")],
                                capture_output=True, text=True, env=env, timeout=120)
        assert result.returncode == 0, result.stderr
        assert f"ranks {ranks}" in result.stdout
        outputs[ranks] = np.load(tmp_path / f"np{ranks}.npy")
    assert outputs[1].shape == (48, 16)
    # The two decompositions agree to round-off (sums in the solvers are reordered).
    assert np.max(np.abs(outputs[2] - outputs[1])) < 1e-9

"""granflow.sweep on a tiny water column (32 x 10 cells to t = 0.05 s, well under a second a run):
three variants, a resume after one run is deleted and another marked interrupted, a bad key.

    GRANFLOW_EXECUTABLE=build/granflow PYTHONPATH=python /usr/bin/python3 -m pytest \
        tests/python/test_sweep.py
"""

import math
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import granflow
from granflow._executable import granflow_executable
from granflow.sweep import format_value

REPO = Path(__file__).resolve().parents[2]
KEY = "materials.water.viscosity"
VALUES = [1.0e-3, 1.0e-2, 1.0e-1]


def _executable_or_skip():
    try:
        return granflow_executable()
    except FileNotFoundError as error:
        pytest.skip(f"no granflow binary: {error}")


def tiny_case_text():
    text = (REPO / "cases" / "water_dam_break.yaml").read_text()
    for pattern, replacement in ((r"cells: \[320, 100\]", "cells: [32, 10]"),
                                 (r"end: 0\.4", "end: 0.05"),
                                 (r"checkpoint_interval: 0\.2", "checkpoint_interval: 0")):
        text, count = re.subn(pattern, replacement, text)
        assert count == 1, f"the case no longer has {pattern!r}"
    return text


@pytest.fixture()
def tiny_case(tmp_path):
    _executable_or_skip()
    path = tmp_path / "tiny.yaml"
    path.write_text(tiny_case_text())
    return path


def _finals(table):
    return table[[c for c in table.columns if c.startswith("final_")]]


def test_format_value_round_trips():
    assert format_value(True) == "true" and format_value(False) == "false"
    assert format_value(3) == "3" and format_value(np.int64(-4)) == "-4"
    assert format_value([0.06, 1, "a"]) == "[0.06, 1, a]"
    rng = np.random.default_rng(20)
    for x in np.concatenate([rng.normal(size=50), 10.0 ** rng.uniform(-300, 300, size=50)]):
        assert float(format_value(x)) == x  # repr: the shortest text of the same double
    for x in (math.inf, -math.inf, math.nan):  # no case value may be one
        with pytest.raises(ValueError, match="finite"):
            format_value(x)
    assert format_value("no_slip") == "no_slip" and format_value("yes") == '"yes"'


def test_sweep_runs_and_resumes(tiny_case, tmp_path):
    folder = tmp_path / "sweep"
    first = granflow.sweep(tiny_case, {KEY: VALUES}, jobs=2, folder=folder, progress=False)
    assert list(first["status"]) == ["completed"] * 3
    assert list(first["variant"]) == [f"viscosity={v!r}" for v in VALUES]
    assert [float(v) for v in first[KEY]] == VALUES
    for _, row in first.iterrows():
        run = granflow.read_run(row["folder"])
        assert run.manifest["overrides"] == [f"{KEY}={format_value(row[KEY])}"]
        assert int(row["final_step"]) == int(run.manifest["steps"])
        assert abs(row["final_time"] - 0.05) <= 1e-12
        assert abs(row["final_volume"] - 0.08) <= 1e-12
        assert (folder / f"{row['variant']}.log").is_file()
    # The overrides reach the physics: the stiffer the water, the less kinetic energy.
    energy = first["final_kinetic_energy"].to_numpy()
    assert np.all(np.diff(energy) < -1e-6 * energy[0])
    on_disk = pd.read_csv(folder / "sweep.csv", float_precision="round_trip")
    assert np.array_equal(_finals(on_disk).to_numpy(), _finals(first).to_numpy())

    # Delete one run: exactly that one runs again, the other two are reused.
    shutil.rmtree(first["folder"][1])
    second = granflow.sweep(tiny_case, {KEY: VALUES}, jobs=2, folder=folder, progress=False)
    assert list(second["status"]) == ["reused", "completed", "reused"]
    assert second["returncode"][1] == 0 and second["elapsed_s"][1] > 0
    assert second["elapsed_s"][0] == 0 and second["elapsed_s"][2] == 0
    # A rerun is the same run: its final monitors equal the first ones bit for bit.
    assert np.array_equal(_finals(second).to_numpy(), _finals(first).to_numpy())

    # A run that did not complete (here marked interrupted) runs again, over its folder.
    manifest = Path(first["folder"][2]) / "manifest.yaml"
    manifest.write_text(manifest.read_text().replace('status: "completed"',
                                                     'status: "interrupted"'))
    assert granflow.read_run(first["folder"][2]).status == "interrupted"
    third = granflow.sweep(tiny_case, {KEY: VALUES}, jobs=2, folder=folder, progress=False)
    assert list(third["status"]) == ["reused", "reused", "completed"]
    assert np.array_equal(_finals(third).to_numpy(), _finals(first).to_numpy())
    log = (folder / "sweep.log").read_text()
    assert log.count("viscosity=0.001: reused") == 2
    assert log.count("viscosity=0.1: start") == 2


def test_sweep_of_a_case_object(tiny_case, tmp_path):
    # A Case from a file runs that file with its own overrides first (relative paths in it
    # keep resolving from its folder); the manifest records both, in that order.
    case = granflow.Case.load(tiny_case)
    case["time.end"] = 0.02
    folder = tmp_path / "object_sweep"
    table = granflow.sweep(case, {"time.cfl": [0.25]}, jobs=1, folder=folder, progress=False)
    assert not (folder / "base.yaml").exists()
    assert list(table["status"]) == ["completed"]
    assert abs(table["final_time"][0] - 0.02) <= 1e-12
    run = granflow.read_run(table["folder"][0])
    assert os.path.samefile(run.manifest["case_file"], tiny_case)
    assert run.manifest["overrides"] == ["time.end=0.02", "time.cfl=0.25"]
    assert int(table["final_step"][0]) == int(run.manifest["steps"])
    # A Case made from text has no file: it is saved as the sweep's base.yaml.
    text_case = granflow.Case(tiny_case.read_text().replace("end: 0.05", "end: 0.02"))
    folder = tmp_path / "text_sweep"
    table = granflow.sweep(text_case, {"time.cfl": [0.25]}, jobs=1, folder=folder,
                           progress=False)
    assert (folder / "base.yaml").read_text() == text_case.text
    assert abs(table["final_time"][0] - 0.02) <= 1e-12


def test_bad_key_is_refused_before_anything_runs(tiny_case, tmp_path):
    folder = tmp_path / "bad"
    with pytest.raises(ValueError, match=r"materials\.water\.viscosty"):
        granflow.sweep(tiny_case, {"materials.water.viscosty": [1e-3, 2e-3]}, folder=folder,
                       progress=False)
    assert not folder.exists()
    # A bad value of a good key too (viscosity must be positive).
    with pytest.raises(ValueError, match=r"viscosity"):
        granflow.sweep(tiny_case, {KEY: [1e-3, -1.0]}, folder=folder, progress=False)
    assert not folder.exists()


def test_sweep_on_two_ranks(tiny_case, tmp_path):
    parameters = {KEY: VALUES[:1]}
    one = granflow.sweep(tiny_case, parameters, ranks=1, folder=tmp_path / "one", progress=False)
    two = granflow.sweep(tiny_case, parameters, ranks=2, folder=tmp_path / "two", progress=False)
    assert list(two["status"]) == ["completed"]
    assert int(granflow.read_run(two["folder"][0]).manifest["ranks"]) == 2
    assert int(two["final_step"][0]) == int(one["final_step"][0])
    # The same run split in two: the monitors agree to round-off (sums in another order).
    for column in ("final_volume", "final_kinetic_energy", "final_front"):
        a, b = one[column][0], two[column][0]
        assert abs(a - b) <= 1e-12 * abs(a), column

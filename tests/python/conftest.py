"""Shared fixtures of the Python tests: the granflow binary, the repository, and small cases.

CTest runs each test file with PYTHONPATH naming python/ and build/python, and GRANFLOW_EXECUTABLE
naming the command-line binary of the same build (python/CMakeLists.txt)."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def granflow_exe():
    exe = os.environ.get("GRANFLOW_EXECUTABLE") or str(REPO / "build" / "granflow")
    if not os.path.exists(exe):
        pytest.skip(f"no granflow binary at {exe} (set GRANFLOW_EXECUTABLE)")
    return exe


@pytest.fixture(scope="session")
def repo():
    return REPO


def small_water_column(folder, end=0.06, cells=(48, 16)):
    """The Martin & Moyce column (cases/water_dam_break.yaml) on a coarse grid and cut short:
    about a second to run. Returns the case file's path."""
    text = (REPO / "cases" / "water_dam_break.yaml").read_text()
    text = text.replace("cells: [320, 100]", f"cells: [{cells[0]}, {cells[1]}]")
    text = text.replace("end: 0.4", f"end: {end}")
    text = text.replace("field_interval: 0.02", "field_interval: 0.03")
    text = text.replace("checkpoint_interval: 0.2", "checkpoint_interval: 0.03")
    assert f"cells: [{cells[0]}, {cells[1]}]" in text and f"end: {end}" in text
    path = pathlib.Path(folder) / "column.yaml"
    path.write_text(text)
    return path


def run_cli(exe, *args, ranks=1, check=True):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    command = [str(a) for a in args]
    command = ([exe] if ranks == 1 else ["mpirun", "-np", str(ranks), "--oversubscribe", exe]) + command
    result = subprocess.run(command, capture_output=True, text=True, env=env)
    if check and result.returncode != 0:
        raise AssertionError(f"{' '.join(command)} exited {result.returncode}:\n{result.stderr}")
    return result

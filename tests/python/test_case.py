"""granflow.Case: keys read and set, the edit checked at once with the command line's message."""

import pytest

import granflow
from conftest import REPO

CASE = REPO / "cases" / "lagree_column_a626.yaml"


def test_reads_keys_as_written():
    case = granflow.Case.load(CASE)
    assert case.name == "lagree_column_a626"
    assert case.path == str(CASE)
    cells = case["grid.cells"]
    assert case["grid.cells[1]"] == cells[1] and len(cells) == 2
    with pytest.raises(KeyError, match="time.nothing"):
        case["time.nothing"]


def test_set_edits_the_text_and_records_the_override():
    case = granflow.Case.load(CASE)
    cfl = case["time.cfl"]
    case["time.cfl"] = cfl / 3
    assert case["time.cfl"] == cfl / 3
    case["time.max_dt"] = 1e-3  # absent or present: set either way
    assert case["time.max_dt"] == 1e-3
    assert case.overrides == [f"time.cfl={cfl / 3!r}", "time.max_dt=0.001"]
    assert case.text.splitlines()[0] == CASE.read_text().splitlines()[0]  # comments kept


def test_a_bad_key_raises_case_error_naming_key_and_line():
    case = granflow.Case.load(CASE)
    before = case.text
    with pytest.raises(granflow.CaseError) as error:
        case["time.ned"] = 2
    assert error.value.key == "time.ned"
    assert error.value.file == str(CASE)
    lines = case.text.splitlines()
    time_line = next(i for i, l in enumerate(lines, 1) if l.startswith("time:"))
    assert time_line < error.value.line <= len(lines) + 1
    assert f"{CASE}:{error.value.line}: time.ned: unknown key" in str(error.value)
    assert case.text == before  # refused edits leave the case as it was


def test_a_bad_value_gives_the_command_lines_message(granflow_exe, tmp_path):
    from conftest import run_cli

    case = granflow.Case.load(CASE)
    with pytest.raises(granflow.CaseError) as error:
        case["time.end"] = "soon"
    cli = run_cli(granflow_exe, "check", CASE, "--set", "time.end=soon", check=False)
    assert cli.returncode == 2
    assert cli.stderr.strip() == f"granflow: error: {error.value}"


def test_save_never_overwrites_unasked(tmp_path):
    case = granflow.Case.load(CASE)
    target = tmp_path / "copy.yaml"
    case.save(target)
    with pytest.raises(FileExistsError):
        case.save(target)
    case["time.cfl"] = 0.125
    case.save(target, overwrite=True)
    assert granflow.Case.load(target)["time.cfl"] == 0.125


def test_values_become_yaml():
    from granflow.case import to_yaml

    assert to_yaml(0.1) == "0.1" and float(to_yaml(1 / 3)) == 1 / 3
    assert to_yaml(True) == "true" and to_yaml([1, 2.5]) == "[1, 2.5]"
    assert to_yaml("no_slip") == "no_slip" and to_yaml("yes") == '"yes"'
    with pytest.raises(ValueError):
        to_yaml(float("nan"))

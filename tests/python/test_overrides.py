"""`granflow run CASE --set KEY=VALUE`: the run equals, bit for bit, the run of the case file
edited by hand, and the run folder records the overrides."""

import pathlib

import yaml

from conftest import run_cli, small_water_column


def test_set_equals_the_edited_file(granflow_exe, tmp_path):
    case = small_water_column(tmp_path)
    edited = tmp_path / "edited.yaml"
    text = case.read_text()
    text = text.replace("water: {density: 1000, viscosity: 1.0e-3}",
                        "water: {density: 1000, viscosity: 2.0e-3}")
    text = text.replace("  max_dt: 0.005\n", "  max_dt: 0.004\n")
    edited.write_text(text)
    run_cli(granflow_exe, "run", edited, "--output", tmp_path / "by_file")
    run_cli(granflow_exe, "run", case, "--output", tmp_path / "by_set",
            "--set", "materials.water.viscosity=2.0e-3", "--set", "time.max_dt=0.004")
    by_file = (tmp_path / "by_file" / "monitors.csv").read_bytes()
    by_set = (tmp_path / "by_set" / "monitors.csv").read_bytes()
    assert len(by_file.splitlines()) > 5
    assert by_set == by_file
    frames = sorted((tmp_path / "by_file" / "fields").glob("*.vtr"))
    assert frames
    for frame in frames:
        assert (tmp_path / "by_set" / "fields" / frame.name).read_bytes() == frame.read_bytes()
    # The overrides are in the manifest, in order, and case.yaml is the edited case.
    manifest = yaml.safe_load((tmp_path / "by_set" / "manifest.yaml").read_text())
    assert manifest["overrides"] == ["materials.water.viscosity=2.0e-3", "time.max_dt=0.004"]
    assert (tmp_path / "by_set" / "case.yaml").read_text() == text
    # The unchanged case would differ (the overrides did something).
    run_cli(granflow_exe, "run", case, "--output", tmp_path / "plain")
    assert (tmp_path / "plain" / "monitors.csv").read_bytes() != by_file


def test_bad_overrides_exit_2_naming_the_key(granflow_exe, tmp_path):
    case = small_water_column(tmp_path)
    for assignment, message in [
        ("materials.water.viscosty=1", f"{case}:14: materials.water.viscosty: unknown key"),
        ("time.end=-1", f"{case}:10: time.end: out of range"),
        ("time.end", "--set time.end: write KEY=VALUE"),
        ("grid.cells[5]=3", f"{case}:0: grid.cells[5]: there is no grid.cells[5] to set"),
    ]:
        result = run_cli(granflow_exe, "run", case, "--set", assignment, "--output",
                         tmp_path / "never", check=False)
        assert result.returncode == 2, assignment
        assert message in result.stderr, (assignment, result.stderr)
        assert not pathlib.Path(tmp_path / "never").exists()

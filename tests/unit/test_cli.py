import pandas as pd
import pytest
import xarray as xr
from typer.testing import CliRunner

from slipgait.cli import app, parse_angles

runner = CliRunner()


def test_help_lists_commands_and_units():
    result = runner.invoke(app, ["--help"])
    assert result.exit_code == 0 and "simulate" in result.output
    result = runner.invoke(app, ["simulate", "--help"])
    assert result.exit_code == 0
    for unit in ("[J]", "[m]", "[m/s]", "[deg]", "[N/m]", "[kg]"):
        assert unit in result.output


def test_simulate_prints_steps_and_writes_files(tmp_path):
    csv, nc, png = tmp_path / "t.csv", tmp_path / "t.nc", tmp_path / "t.png"
    result = runner.invoke(app, ["simulate", "--energy", "820", "--r", "0.97", "--vy", "0",
                                 "--alpha", "69", "--steps", "3", "--out", str(csv),
                                 "--figure", str(png)])
    assert result.exit_code == 0, result.output
    assert result.output.count("walk") == 3
    assert len(pd.read_csv(csv)) > 100 and png.stat().st_size > 10_000
    result = runner.invoke(app, ["simulate", "-E", "820", "--r", "0.97", "--alpha", "69,70",
                                 "--out", str(nc)])
    assert result.exit_code == 0, result.output
    assert xr.open_dataset(nc).sizes["leg"] == 2


@pytest.mark.parametrize("args, message", [
    (["--alpha", "95"], "`alpha` must lie in (0, 90] deg"),
    (["--alpha", "abc"], "`--alpha` must be numbers"),
    (["--alpha", "69,70", "--steps", "3"], "`--steps` is 3"),
    (["--alpha", "69", "--energy", "100"], "`E` must be a finite energy"),
    (["--alpha", "69", "--r", "0.5"], "outside the feasible region"),
    (["--alpha", "69", "--k", "-5"], "`k` must be a finite number"),
    (["--alpha", "69", "--touchdown-rule", "maybe"], "`touchdown_rule` must be one of"),
    (["--alpha", "69", "--out", "t.xlsx"], "`--out` must end in .csv or .nc"),
])
def test_bad_input_gives_one_line_and_exit_code_2(args, message):
    base = {"--energy": "820", "--r": "0.97"}
    for i in range(0, len(args), 2):
        base[args[i]] = args[i + 1]
    argv = ["simulate"] + [item for pair in base.items() for item in pair]
    result = runner.invoke(app, argv)
    assert result.exit_code == 2
    assert message in result.output
    assert "Traceback" not in result.output


def test_parse_angles_repeats_a_single_angle():
    assert parse_angles("69", 3) == [69.0, 69.0, 69.0]
    assert parse_angles("69, 70", None) == [69.0, 70.0]

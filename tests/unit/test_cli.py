import os
import io
import re
import signal
import time
from pathlib import Path

import numpy as np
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
    result = runner.invoke(app, ["simulate", "-E", "820", "--r", "0.97", "--alpha", "69",
                                 "--dt", "0.01", "--out", str(nc)])
    assert result.exit_code == 0, result.output
    np.testing.assert_allclose(np.diff(xr.open_dataset(nc)["time"].values), 0.01, atol=1e-12)


@pytest.mark.parametrize("args, message", [
    (["--alpha", "95"], "`--alpha` must lie in [0.01, 90] deg"),
    (["--alpha", "abc"], "`--alpha` must be 'start:stop:step' or comma-separated"),
    (["--alpha", "69,70", "--steps", "3"], "`--steps` is 3"),
    (["--alpha", "69", "--energy", "100"], "`--energy` must be a finite energy"),
    (["--alpha", "69", "--r", "0.5"], "outside the feasible region"),
    (["--alpha", "69", "--k", "-5"], "`--k` must be a finite number"),
    (["--alpha", "69", "--touchdown-rule", "maybe"],
     "'maybe' is not one of loading, first-crossing, falling"),
    (["--alpha", "69", "--retraction-rate", "-10"],
     "`--retraction-rate` must be a finite number in [0, 2000] deg/s, got -10.0"),
    (["--alpha", "69", "--retraction-rate", "nan"], "`--retraction-rate` must be a finite"),
    (["--alpha", "69", "--retraction-rate", "5000"], "got 5000.0"),
    (["--alpha", "69", "--out", "t.xlsx"], "`--out` must end in .csv, .nc"),
    (["--alpha", "69", "--dt", "0"], "`--dt` must be a sampling interval"),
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


def test_maps_and_regions_commands(tmp_path):
    cache = str(tmp_path / "cache")
    result = runner.invoke(app, ["maps", "--energies", "800,840", "--grid", "quick",
                                 "--cache-dir", cache, "--out", str(tmp_path / "m.zarr")])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "m.zarr").exists() and "840" in result.output
    result = runner.invoke(app, ["regions", "--energies", "800,840", "--grid", "quick",
                                 "--delta-alphas", "1,2", "--cache-dir", cache,
                                 "--out", str(tmp_path / "r.nc"),
                                 "--figure", str(tmp_path / "r.png")])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "r.nc").exists() and (tmp_path / "r.png").stat().st_size > 10_000
    assert "Regions as % of the feasible area of S" in result.output


@pytest.mark.parametrize("args, message", [
    (["maps", "--grid", "huge"], "Invalid value for '--grid': 'huge' is not one of paper, quick"),
    (["maps", "--energies", "7x"], "`--energies` must be"),
    (["regions", "--delta-alphas", "a"], "`--delta-alphas` must be 'start:stop:step' or comma"),
    (["regions", "--energies", "800", "--grid", "quick", "--rule", "square"],
     "'square' is not one of cell, nearest"),
])
def test_maps_and_regions_bad_input(args, message, tmp_path):
    result = runner.invoke(app, args + ["--cache-dir", str(tmp_path)])
    assert result.exit_code == 2, result.output
    assert message in result.output


def test_gaits_command(tmp_path):
    csv = tmp_path / "g.csv"
    result = runner.invoke(app, ["gaits", "--energy", "840", "--gait", "walk", "--grid", "quick",
                                 "--out", str(csv), "--figure", str(tmp_path / "g.png")])
    assert result.exit_code == 0, result.output
    table = pd.read_csv(csv)
    assert (table.gait == "walk").all() and len(table) >= 3
    result = runner.invoke(app, ["gaits", "--energy", "840", "--gait", "hop"])
    assert result.exit_code == 2 and "'hop' is not one of walk, grounded_run, run, all" in \
        result.output


def test_analyze_command(tmp_path):
    t = np.arange(0.0, 10.0, 0.005)
    y = np.where(t < 5, np.cos(2 * np.pi * 1.8 * t), np.cos(2 * np.pi * 2.5 * t + 1.0))
    path = tmp_path / "rec.csv"
    pd.DataFrame({"time": t, "hip": 0.95 + 0.03 * y}).to_csv(path, index=False)
    result = runner.invoke(app, ["analyze", str(path), "--hip-column", "hip",
                                 "--figure", str(tmp_path / "tp.png")])
    assert result.exit_code == 0, result.output
    assert "phase change" in result.output and (tmp_path / "tp_phase.png").exists()
    result = runner.invoke(app, ["analyze", str(path)])
    assert result.exit_code == 2 and "Give at least one signal" in result.output


@pytest.mark.parametrize("signal", ["ramp", "noise", "steady"])
def test_analyze_says_when_there_is_no_transition(tmp_path, signal):
    """A ramp and noise have no oscillation; one steady oscillation has no gait change: none of
    them has a transition or a phase change (one did: 'transition at t = 12.89 s; +11.3°')."""
    t = np.arange(0.0, 25.0, 0.005)
    hip = {"ramp": 0.9 + 0.01 * t,
           "noise": np.random.default_rng(0).normal(0.95, 0.01, t.size),
           "steady": 0.95 + 0.03 * np.cos(2 * np.pi * 1.8 * t)}[signal]
    path = tmp_path / "rec.csv"
    pd.DataFrame({"time": t, "hip_height": hip}).to_csv(path, index=False)
    result = runner.invoke(app, ["analyze", str(path)])
    assert result.exit_code == 0, result.output
    expected = "no gait change" if signal == "steady" else "no oscillation"
    assert f"no transition found ({expected})" in result.output
    assert "phase change" not in result.output


def test_transition_command(tmp_path):
    csv = tmp_path / "t.csv"
    result = runner.invoke(app, ["transition", "--energy", "840", "--grid", "quick",
                                 "--from", "walk", "--strategy", "froude", "--csv", str(csv),
                                 "--figure", str(tmp_path / "t.png")])
    assert result.exit_code == 0, result.output
    assert "mechanism" in result.output and len(pd.read_csv(csv)) >= 3
    assert (tmp_path / "t.png").exists()
    result = runner.invoke(app, ["transition", "--from", "swim"])
    assert result.exit_code == 2 and "'swim' is not one of walk, run" in result.output


def test_hop_command_reports_absence_cleanly():
    result = runner.invoke(app, ["hop", "--energy", "780", "--grid", "quick"])
    assert result.exit_code == 2 and "hopping" in result.output


def test_strategies_command(tmp_path):
    csv = tmp_path / "s.csv"
    result = runner.invoke(app, ["strategies", "--grid", "quick", "--csv", str(csv)],
                           env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    table = pd.read_csv(csv)
    assert list(table.strategy) == ["const. Froude number", "const. hip excursion",
                                    "fitting experiment"]
    assert "experiment (paper, quoted)" in result.output


def test_montecarlo_command(tmp_path):
    out, png, survival_map = tmp_path / "mc.nc", tmp_path / "s.png", tmp_path / "m.png"
    args = ["montecarlo", "--energies", "820", "--grid", "quick", "--walkers", "30", "--steps",
            "5", "--seed", "3", "--cache-dir", str(tmp_path / "cache")]
    result = runner.invoke(app, args + ["--out", str(out), "--figure", str(png),
                                        "--map-figure", str(survival_map)])
    assert result.exit_code == 0, result.output
    assert "robust" in result.output and "survived" in result.output
    assert xr.open_dataset(out).sizes["walker"] == 30
    assert png.stat().st_size > 10_000 and survival_map.stat().st_size > 10_000
    again = runner.invoke(app, args)
    assert _table(again.output) == _table(result.output)  # the same seed, the same table
    bad = runner.invoke(app, args + ["--policy", "best"])
    assert bad.exit_code == 2 and "'best' is not one of interval, symmetric" in bad.output


def _table(output: str) -> str:
    """The rich table printed in a command's output (without progress bars)."""
    return output[output.index("┏"):output.index("┘") + 1]


def test_sweep_command(tmp_path):
    out, png = tmp_path / "sweep.nc", tmp_path / "sweep.png"
    result = runner.invoke(app, ["sweep", "--param", "k", "--values", "15000:25000:10000",
                                 "--energies", "800,840", "--cache-dir", str(tmp_path / "c"),
                                 "--out", str(out), "--figure", str(png)])
    assert result.exit_code == 0, result.output
    assert "Sweep of leg stiffness k" in result.output and "25000" in result.output
    assert xr.open_dataset(out).sizes["value"] == 2 and png.stat().st_size > 10_000
    bad = runner.invoke(app, ["sweep", "--param", "g", "--values", "9,10"])
    assert bad.exit_code == 2 and "'g' is not one of m, k, r0, retraction_rate" in bad.output


@pytest.mark.parametrize("command", [["sweep", "--param", "k", "--values", "20000",
                                      "--energies", "800"],
                                     ["calibrate", "--values", "20000,25000", "--grid", "quick"],
                                     ["maps", "-E", "800", "--grid", "quick"],
                                     ["regions", "-E", "800", "--grid", "quick"]])
def test_a_scheduler_address_alone_sends_the_maps_to_dask(command, tmp_path, monkeypatch):
    import slipgait.maps

    monkeypatch.setattr(slipgait.maps, "SCHEDULER_TIMEOUT_S", 1)
    result = runner.invoke(app, [*command, "--scheduler", "tcp://127.0.0.1:9", "--cache-dir",
                                 str(tmp_path)])
    assert result.exit_code == 2 and "Cannot reach the Dask scheduler" in result.output


@pytest.mark.parametrize("options, executor, scheduler", [
    ([], None, None), (["--dask"], "dask", None),
    (["--scheduler", "tcp://10.0.0.1:8786"], None, "tcp://10.0.0.1:8786")])
def test_reproduce_sends_its_maps_where_dask_and_scheduler_say(options, executor, scheduler,
                                                              tmp_path, monkeypatch):
    """``reproduce --dask`` / ``--scheduler`` reach the stages' ``Resources``, whose ``maps``
    keywords the map stages hand to ``compute_maps``; the sweep of the retraction study takes
    them from there too. (That the stages use ``resources.maps`` is read in report.py; no test
    runs a whole reproduction on Dask.)"""
    import slipgait.report

    seen = []
    monkeypatch.setattr(slipgait.report, "stages",
                        lambda pipeline, setting: seen.append(setting.resources))
    result = runner.invoke(app, ["reproduce", "--quick", "--no-finer", "--out", str(tmp_path),
                                 *options])
    assert result.exit_code == 0, result.output
    (resources,) = seen
    assert (resources.executor, resources.scheduler) == (executor, scheduler)
    assert (resources.maps["executor"], resources.maps["scheduler"]) == (executor, scheduler)


def test_maps_on_a_local_dask_cluster_equal_the_maps_here(tmp_path, capsys):
    """``slipgait maps --dask``: a LocalCluster computes the same maps, bit for bit."""
    import xarray as xr

    here, there = tmp_path / "here.zarr", tmp_path / "there.zarr"
    for out, options in ((here, []), (there, ["--dask"])):
        result = runner.invoke(app, ["maps", "-E", "800", "--grid", "quick", "--cache-dir",
                                     str(tmp_path / out.stem), "--out", str(out), *options])
        assert result.exit_code == 0, result.output
    xr.testing.assert_identical(xr.open_zarr(here).load(), xr.open_zarr(there).load())


SIMULATE = ["simulate", "-E", "820", "--r", "0.97", "--alpha", "69"]


def _unwritable_outputs(tmp_path):
    """Output paths that cannot be written, each with the words of its message."""
    a_file = tmp_path / "file.txt"
    a_file.write_text("x")
    (tmp_path / "folder.png").mkdir()
    return [(tmp_path / "missing" / "t.png", "does not exist"),
            (a_file / "t.png", "is not a folder"),
            (tmp_path / "folder.png", "is a folder"),
            (tmp_path / "noext", "must end in"),
            (Path(""), "needs a file name"),
            (tmp_path / ".png", "needs a file name")]


def test_unwritable_figures_fail_before_the_work(tmp_path):
    for path, words in _unwritable_outputs(tmp_path):
        result = runner.invoke(app, SIMULATE + ["--figure", str(path)])
        assert result.exit_code == 2, (path, result.output)
        assert words in result.output and "Steps at" not in result.output, path
        assert len(result.output.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file.txt", "folder.png"]


@pytest.mark.parametrize("command", [
    ["regions", "-E", "800", "--grid", "quick", "--out"],
    ["gaits", "-E", "840", "--gait", "walk", "--grid", "quick", "--out"],
    ["sweep", "--param", "k", "--values", "2e4", "-E", "800", "--out"],
    ["montecarlo", "-E", "820", "--grid", "quick", "--walkers", "3", "--map-figure"],
    ["transition", "--grid", "quick", "-o"],
    ["strategies", "--grid", "quick", "--csv"],
    ["maps", "-E", "800", "--grid", "quick", "--out"],
])
def test_every_output_option_is_checked_before_the_work(command, tmp_path, monkeypatch):
    import slipgait.maps

    def no_work(*args, **kwargs):
        raise AssertionError("computed before checking the output")

    monkeypatch.setattr(slipgait.maps, "compute_maps", no_work)
    result = runner.invoke(app, command + [str(tmp_path / "missing" / "x.nc")])
    assert result.exit_code == 2, result.output
    assert "does not exist" in result.output or "must end in" in result.output


def test_maps_out_never_deletes_a_users_folder(tmp_path):
    mine = tmp_path / "mine.zarr"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    result = runner.invoke(app, ["maps", "-E", "800", "--grid", "quick", "--cache-dir",
                                 str(tmp_path / "cache"), "--out", str(mine)])
    assert result.exit_code == 2 and "not a slipgait map store" in result.output
    assert (mine / "notes.txt").read_text() == "keep"


@pytest.mark.parametrize("command", [
    SIMULATE + ["--out"], SIMULATE + ["--figure"],
    ["gaits", "-E", "840", "--gait", "walk", "--grid", "quick", "--out"],
])
def test_an_output_that_is_a_fifo_is_refused_before_any_work(tmp_path, command):
    """Writing into a FIFO blocks for ever: anything but a regular file or a new name is
    refused up front."""
    fifo = tmp_path / ("out.png" if command[-1] == "--figure" else "out.csv")
    os.mkfifo(fifo)
    result = runner.invoke(app, command + [str(fifo)])
    assert result.exit_code == 2 and "is not a regular file" in result.output, result.output


def test_a_suffix_in_capitals_picks_the_same_format(tmp_path):
    """``walk.CSV`` is a CSV table (it was netCDF written into a file named .CSV)."""
    out = tmp_path / "walk.CSV"
    result = runner.invoke(app, SIMULATE + ["--out", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_text().startswith("t,")


def test_written_paths_are_the_printed_ones(tmp_path):
    png = tmp_path / "walk.png"
    result = runner.invoke(app, SIMULATE + ["--figure", str(png)])
    assert result.exit_code == 0 and f"figure written to {png}" in result.output
    assert png.exists()


@pytest.mark.parametrize("value", ["[/x]", "[bold]69[/bold]", "69 [m]"])
def test_user_text_is_printed_literally(value):
    result = runner.invoke(app, ["simulate", "-E", "820", "--r", "0.97", "--alpha", value])
    assert result.exit_code == 2, result.output
    assert value in result.output and "Traceback" not in result.output


@pytest.mark.parametrize("args, message", [
    (["simulate", "-E", "820", "--r", "0.97", "--alpha", "69,,70"], "comma-separated"),
    (["simulate", "-E", "820", "--r", "0.97", "--alpha", "69", "--steps",
      "99999999999999999999"], "`--steps` must be at most 10000"),
    (["maps", "--grid", "quick", "-E", "840,840"], "840 J more than once"),
    (["maps", "--grid", "quick", "-E", "780:900:1e-3"], "120001 values"),
    (["montecarlo", "--walkers", str(10**12)], "`--walkers` must be an integer in"),
    (["montecarlo", "--steps", str(10**12)], "`--steps` must be an integer in"),
    (["sweep", "--param", "k", "--values", "2e4,,3e4"], "comma-separated"),
    (["analyze", ""], "is not a regular file"),
    (["analyze", "/dev/zero"], "is not a regular file"),
    # an OverflowError traceback before
    (["maps", "--grid", "quick", "-E", "780:inf:10"], "(finite), got '780:inf:10'"),
    (["regions", "--grid", "quick", "--delta-alphas", "1:inf:1"], "(finite), got '1:inf:1'"),
    (["sweep", "--param", "m", "--values", "70:inf:1"], "(finite), got '70:inf:1'"),
    (["maps", "--grid", "quick", "-E", "1:1e308:1e-308"], "more than 1e15 values"),
    # a ZeroDivisionError, an IndexError before
    (["animate", "-E", "820", "--r", "0.97", "--alpha", "69", "--fps", "0", "--out", "a.gif"],
     "`--fps` must be in [1, 60]"),
    (["animate", "-E", "820", "--r", "0.8896278862959915", "--alpha", "69", "--out", "a.gif"],
     "nothing to film: the walker does not move"),
])
def test_bad_values_are_one_clear_line(args, message, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, args + (["--cache-dir", str(tmp_path)]
                                        if args[0] in ("maps", "montecarlo", "sweep") else []))
    assert result.exit_code == 2, result.output
    assert message in result.output and "Traceback" not in result.output


def test_the_command_line_starts_without_the_heavy_libraries():
    """``slipgait --help`` needs neither numba, xarray nor pandas (the API loads lazily); the
    start-up time itself is measured in benchmarks/bench_cli_help.py."""
    import subprocess
    import sys

    code = ("import sys, slipgait.cli; "
            "print(sorted(m for m in ('numba', 'xarray', 'pandas') if m in sys.modules))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True).stdout.strip()
    assert loaded == "[]"
    import slipgait

    assert slipgait.Outcome.WALK == 1 and "compute_maps" in dir(slipgait)


def test_plane_command_draws_the_regions_at_chosen_energies(tmp_path, monkeypatch):
    import slipgait.figures.region_plane as region_plane

    drawn = {}
    original = region_plane.region_plane_figure

    def spy(regions, energies, delta_alpha, **kwargs):
        fig = original(regions, energies, delta_alpha, **kwargs)
        drawn.update(energies=energies, panels=len([ax for ax in fig.axes if ax.get_title()]),
                     boundaries=[sum(line.get_color() == "0.3" for line in ax.lines)
                                 for ax in fig.axes if ax.get_title()])
        return fig

    monkeypatch.setattr(region_plane, "region_plane_figure", spy)
    png = tmp_path / "plane.png"
    result = runner.invoke(app, ["plane", "-E", "800,840", "--grid", "quick", "--figure",
                                 str(png), "--out", str(tmp_path / "plane.nc"), "--cache-dir",
                                 str(tmp_path / "cache")])
    assert result.exit_code == 0, result.output
    assert png.stat().st_size > 10_000 and f"figure written to {png}" in result.output
    import xarray as xr

    with xr.open_dataset(tmp_path / "plane.nc") as written:  # the regions drawn
        assert written.energy.values.tolist() == [800.0, 840.0]
        assert written.delta_alpha.values.tolist() == [1.0] and "robust_walk" in written
    # the boundary of S (both halves) on each panel, from the regions' own model
    assert drawn == {"energies": [800.0, 840.0], "panels": 2, "boundaries": [2, 2]}
    too_many = runner.invoke(app, ["plane", "-E", "780:900:10", "--grid", "quick"])
    assert too_many.exit_code == 2 and "at most 6" in too_many.output


def test_calibrate_command_prints_every_claim_and_writes_the_figure(tmp_path, monkeypatch):
    import slipgait.calibration as calibration
    from slipgait.claims import QUANTITIES

    def synthetic(params, grid=None, **kwargs):
        drift = (params.k - 25_000.0) / 5000.0
        return {name: q.paper + drift * q.tolerance for name, q in QUANTITIES.items()}

    monkeypatch.setattr(calibration, "evaluate_claims_at", synthetic)
    out, png = tmp_path / "cal.nc", tmp_path / "cal.png"
    result = runner.invoke(app, ["calibrate", "--values", "15000:35000:5000", "--out", str(out),
                                 "--figure", str(png)], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    assert "best 25000" in result.output and "froude_fit_start" in result.output
    assert xr.open_dataset(out).sizes == {"value": 5, "claim": len(QUANTITIES)}
    assert png.stat().st_size > 10_000
    bad = runner.invoke(app, ["calibrate", "--values", "20000"])
    assert bad.exit_code == 2 and "needs 2 to 50 distinct values" in bad.output


@pytest.mark.parametrize("args, quick", [([], False), (["--quick"], True),
                                         (["--grid", "quick"], True),
                                         (["--grid", "paper"], False),
                                         (["--quick", "--grid", "quick"], True)])
def test_reproduce_takes_the_grid_by_name(args, quick, tmp_path, monkeypatch):
    from slipgait import report

    seen = {}

    def fake(out, quick, console, preset, **kwargs):
        seen["quick"] = quick
        return report.Reproduction(tmp_path / "report.html", [])

    monkeypatch.setattr(report, "reproduce", fake)
    result = runner.invoke(app, ["reproduce", "--out", str(tmp_path / "r"), *args])
    assert result.exit_code == 0, result.output
    assert seen == {"quick": quick}


@pytest.mark.parametrize("args, message", [
    (["--grid", "fine"], "'fine' is not one of paper, quick"),
    (["--quick", "--grid", "paper"], "`--quick` asks for the quick grid"),
])
def test_reproduce_refuses_a_wrong_or_contradicting_grid(args, message, tmp_path):
    result = runner.invoke(app, ["reproduce", "--out", str(tmp_path / "r"), *args])
    assert result.exit_code == 2 and message in result.output
    assert not (tmp_path / "r").exists()


def test_tables_as_csv_and_json_hold_only_data_on_stdout(tmp_path):
    import json

    args = ["simulate", "-E", "820", "--r", "0.97", "--alpha", "69", "--steps", "3",
            "--out", str(tmp_path / "t.nc")]
    csv = runner.invoke(app, args + ["--format", "csv"])
    assert csv.exit_code == 0, csv.output
    table = pd.read_csv(io.StringIO(csv.stdout))
    assert len(table) == 3 and list(table["gait / failure"]) == ["walk"] * 3
    assert "# Steps at E = 820 J" in csv.stderr  # the title beside, not in, the table
    assert "written" in csv.stderr and "written" not in csv.stdout
    lines = runner.invoke(app, args + ["--format", "json"]).stdout.splitlines()
    document = json.loads(lines[0])
    assert len(lines) == 1 and document["title"] == "Steps at E = 820 J"
    assert len(document["rows"]) == 3 and document["rows"][0]["alpha [deg]"] == 69
    assert isinstance(document["rows"][0]["r' [m]"], float)  # numbers, not text
    bad = runner.invoke(app, args + ["--format", "xml"])
    assert bad.exit_code == 2 and "'xml' is not one of table, csv, json" in bad.output


@pytest.mark.parametrize("args", [
    ["maps", "-E", "800"], ["regions", "-E", "800"], ["gaits", "-E", "840", "--gait", "walk"],
    ["montecarlo", "-E", "820", "--walkers", "5", "--steps", "3"], ["cache", "list"],
    ["cache", "info"]])
def test_csv_stdout_is_one_table_for_one_read_csv(args, tmp_path_factory):
    """``maps``, ``montecarlo``, ``cache list`` and ``gaits`` printed a ``# title`` line (and
    ``gaits`` a second table) first, so that ``pd.read_csv`` read one column or 42 x 1."""
    cache = str(tmp_path_factory.getbasetemp() / "csv-cache")
    runner.invoke(app, ["maps", "-E", "800", "--grid", "quick", "--cache-dir", cache])
    grid = [] if args[0] == "cache" else ["--grid", "quick"]
    result = runner.invoke(app, args + grid + ["--cache-dir", cache, "--format", "csv"])
    assert result.exit_code == 0, result.output
    table = pd.read_csv(io.StringIO(result.stdout))
    assert table.shape[1] > 1 and len(table) >= 1
    assert not any(str(column).startswith("#") for column in table.columns)
    assert "\n# " in "\n" + result.stderr  # the title, on stderr


def test_tables_are_never_cut_in_a_narrow_terminal():
    result = runner.invoke(app, ["simulate", "-E", "820", "--r", "0.97", "--alpha", "69"],
                           env={"COLUMNS": "30"})
    assert result.exit_code == 0, result.output
    assert "…" not in result.stdout and "walk" in result.stdout


@pytest.mark.parametrize("command", ["simulate", "maps", "regions", "plane", "gaits",
                                     "transition", "hop", "strategies", "sweep", "calibrate",
                                     "montecarlo"])
def test_every_computing_command_takes_the_model_options(command):
    help_text = runner.invoke(app, [command, "--help"]).output
    for option in ("--m ", "--k ", "--r0 ", "--g ", "--touchdown-rule", "--retraction-rate"):
        assert option in help_text, (command, option)
    required = {"simulate": ["-E", "820", "--r", "0.97", "--alpha", "69"],
                "gaits": ["-E", "820"], "sweep": ["--param", "m", "--values", "70,80"]}
    bad = runner.invoke(app, [command, *required.get(command, []), "--k", "-5"])
    assert bad.exit_code == 2 and "`--k` must be a finite number" in bad.output, bad.output


@pytest.mark.parametrize("command", ["maps", "regions", "plane", "gaits", "transition", "hop",
                                     "strategies", "sweep", "calibrate", "montecarlo"])
def test_every_command_that_computes_maps_takes_threads_and_cache_dir(command):
    help_text = runner.invoke(app, [command, "--help"]).output
    assert "--threads" in help_text and "--cache-dir" in help_text, command


def test_threads_and_cache_dir_reach_the_maps_of_a_transition(tmp_path, monkeypatch):
    """``transition`` used to compute its maps in the user's cache on all threads whatever was
    asked; now both options reach ``compute_maps``."""
    import slipgait.maps as maps_module

    seen = {}

    def spy(*args, **kwargs):
        seen.update(kwargs)
        raise ValueError("stop here")

    monkeypatch.setattr(maps_module, "compute_maps", spy)
    monkeypatch.setattr("slipgait.transitions.compute_maps", spy)
    result = runner.invoke(app, ["transition", "--grid", "quick", "--threads", "1",
                                 "--cache-dir", str(tmp_path)])
    assert result.exit_code == 2 and "stop here" in result.output
    assert seen["threads"] == 1 and seen["cache_dir"] == tmp_path and seen["progress"] is True


@pytest.mark.parametrize("command", [
    ["regions", "-E", "840"], ["plane", "-E", "840"], ["gaits", "-E", "840"],
    ["transition", "-E", "840"], ["hop", "-E", "840"], ["strategies", "-E", "840"],
    ["sweep", "--param", "k", "--values", "2e4,3e4", "-E", "840"], ["montecarlo", "-E", "840"],
])
@pytest.mark.parametrize("delta", ["-1", "nan", "46"])
def test_a_bad_delta_alpha_is_refused_before_any_map(command, delta, tmp_path, monkeypatch):
    """A bad Δα cost 8–10 minutes of paper-grid maps before its one-line error."""
    from slipgait import maps as maps_module

    def trap(*args, **kwargs):
        raise AssertionError("a map was computed before the input was checked")

    monkeypatch.setattr(maps_module, "compute_block", trap)
    result = runner.invoke(app, command + ["--grid", "quick", "-d", delta,
                                           "--cache-dir", str(tmp_path)])
    assert result.exit_code == 2, result.output
    assert re.search(r"delta.alphas?` must be", result.output), result.output


def test_a_delta_alpha_given_twice_is_refused_before_any_map(tmp_path, monkeypatch):
    from slipgait import maps as maps_module

    monkeypatch.setattr(maps_module, "compute_block", None)
    result = runner.invoke(app, ["regions", "-E", "840", "--grid", "quick", "--delta-alphas",
                                 "1,1", "--cache-dir", str(tmp_path)])
    assert result.exit_code == 2 and "more than once" in result.output, result.output


def test_an_ascii_terminal_gets_question_marks_not_a_crash(tmp_path):
    """With an ASCII-only stdout, ``gaits`` failed after its work on the 'α' of a header."""
    import subprocess
    import sys

    result = subprocess.run(
        [sys.executable, "-c", "from slipgait.cli import app; app()", "gaits", "-E", "840",
         "--gait", "walk", "--grid", "quick"],
        capture_output=True, env=os.environ | {"PYTHONIOENCODING": "ascii"}, timeout=600)
    assert result.returncode == 0, result.stderr.decode(errors="replace")
    assert b"walk" in result.stdout and b"?" in result.stdout


def test_a_failed_netcdf_write_leaves_no_partial_file(tmp_path, monkeypatch):
    """A full disk gave 'RuntimeError: NetCDF: HDF error' (exit 1) and a partial file."""
    def full_disk(self, path, *args, **kwargs):
        Path(path).write_bytes(b"\x89HDF partial")
        raise RuntimeError("NetCDF: HDF error")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", full_disk)
    out = tmp_path / "walk.nc"
    result = runner.invoke(app, SIMULATE + ["--out", str(out)])
    assert result.exit_code == 2 and "could not write" in result.output, result.output
    assert "HDF error" in result.output and "Traceback" not in result.output
    assert list(tmp_path.iterdir()) == []
    out.write_text("before")  # an existing file stays as it was
    result = runner.invoke(app, SIMULATE + ["--out", str(out)])
    assert result.exit_code == 2 and out.read_text() == "before"


@pytest.mark.parametrize("args, out, companion", [
    (["gaits", "-E", "840", "--gait", "walk", "--grid", "quick"], "g.csv", "g_columns.csv"),
    (["transition", "--grid", "quick"], "t.csv", "t_columns.csv"),
    (["strategies", "--grid", "quick"], "s.csv", "s_columns.csv"),
    (["analyze", "--sample"], "f.png", "f_phase.png")])
def test_a_companion_file_is_replaced_only_if_slipgait_wrote_it(args, out, companion, tmp_path):
    """The ``_columns.csv`` beside ``gaits``/``transition``/``strategies``/``hop --out`` and
    ``analyze``'s ``_phase`` figure overwrote a user's file of that name with exit 0."""
    option = "--figure" if out.endswith(".png") else "--out"
    mine = tmp_path / companion
    mine.write_bytes(b"mine")
    result = runner.invoke(app, args + [option, str(tmp_path / out)])
    assert result.exit_code == 2 and "was not written by slipgait" in result.output
    assert companion in result.output and "Traceback" not in result.output
    assert mine.read_bytes() == b"mine" and not (tmp_path / out).exists()  # before any work
    mine.unlink()
    first = runner.invoke(app, args + [option, str(tmp_path / out)])
    assert first.exit_code == 0, first.output
    again = runner.invoke(app, args + [option, str(tmp_path / out)])  # its own: replaced
    assert again.exit_code == 0, again.output


def test_python_dash_m_runs_the_command_line():
    import subprocess
    import sys

    result = subprocess.run([sys.executable, "-m", "slipgait", "--version"], capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0 and result.stdout.startswith("slipgait "), result.stderr


def test_simulate_never_replaces_a_companion_file_it_did_not_write(tmp_path):
    """``--out s.csv`` also writes s_steps.csv, s_events.csv, s_columns.csv: a user's file of
    such a name is refused before the work, one of an earlier run replaced."""
    out = tmp_path / "s.csv"
    mine = tmp_path / "s_steps.csv"
    mine.write_text("my,own,notes\n1,2,3\n")
    result = runner.invoke(app, SIMULATE + ["--out", str(out)])
    assert result.exit_code == 2 and "was not written by slipgait" in result.output
    assert mine.read_text() == "my,own,notes\n1,2,3\n" and not out.exists()
    mine.unlink()
    assert runner.invoke(app, SIMULATE + ["--out", str(out)]).exit_code == 0
    again = runner.invoke(app, SIMULATE + ["--out", str(out)])  # its own files: replaced
    assert again.exit_code == 0 and "s_columns.csv" in again.output


def test_montecarlo_never_replaces_a_per_energy_file_it_did_not_write(tmp_path, monkeypatch):
    from slipgait import maps as maps_module

    monkeypatch.setattr(maps_module, "compute_block", None)  # refused before any map
    (tmp_path / "mc-820J.nc").write_bytes(b"not netCDF")
    result = runner.invoke(app, ["montecarlo", "-E", "820,840", "--grid", "quick", "--out",
                                 str(tmp_path / "mc.nc"), "--cache-dir", str(tmp_path / "c")])
    assert result.exit_code == 2 and "mc-820J.nc" in result.output, result.output
    assert (tmp_path / "mc-820J.nc").read_bytes() == b"not netCDF"


def test_cache_commands_list_summarise_and_clear(tmp_path):
    import json

    from slipgait import SLIPParams, __version__
    from slipgait.maps import Grid, compute_maps

    compute_maps([840.0], Grid(n_r=9, n_vy=9, alpha_min=60.0, alpha_max=90.0, alpha_step=2.0),
                 SLIPParams(retraction_rate=40.0), cache_dir=tmp_path)
    listed = runner.invoke(app, ["cache", "list", "--cache-dir", str(tmp_path), "--format",
                                 "csv"])
    assert listed.exit_code == 0 and listed.stdout.count("\n") == 2  # header, one map
    assert "\n840," in listed.stdout  # the model by what differs from the paper's
    assert f',"swing_law retract, retraction_rate 40 deg/s",{__version__},yes,' in listed.stdout
    info = runner.invoke(app, ["cache", "info", "--cache-dir", str(tmp_path), "--format",
                               "json"])
    summary = json.loads(info.stdout)
    assert info.exit_code == 0 and len(summary["rows"]) == 1
    assert summary["rows"][0]["maps"] == 1 and summary["rows"][0]["usable"] == "yes"
    assert summary["rows"][0]["version"] == __version__
    assert summary["rows"][0]["model"] == "swing_law retract, retraction_rate 40 deg/s"
    other = runner.invoke(app, ["cache", "clear", "--yes", "--version", "0.0.1",
                                "--cache-dir", str(tmp_path)])
    assert other.exit_code == 0 and "removed 0 map(s)" in other.output
    kept = runner.invoke(app, ["cache", "clear", "--cache-dir", str(tmp_path)], input="n\n")
    assert kept.exit_code == 1 and len(list(tmp_path.glob("map-*.zarr"))) == 1  # asked, no
    cleared = runner.invoke(app, ["cache", "clear", "--yes", "--cache-dir", str(tmp_path)])
    assert cleared.exit_code == 0 and "removed 1 map(s)" in cleared.output
    assert not list(tmp_path.glob("map-*.zarr"))
    bad = runner.invoke(app, ["cache", "clear", "--yes", "--older-than", "-2", "--cache-dir",
                              str(tmp_path)])
    assert bad.exit_code == 2 and "`--older-than` must be" in bad.output


@pytest.mark.parametrize("args, k, rule", [
    ([], 20_000.0, "loading"), (["--preset", "paper-calibrated"], 18_000.0, "loading"),
    (["--preset", "paper_calibrated", "--k", "30000", "--touchdown-rule", "first_crossing"],
     30_000.0, "first-crossing"),
    (["--retraction-rate", "75"], 20_000.0, "loading")])
def test_every_model_command_takes_a_preset_and_changes_to_it(args, k, rule, monkeypatch):
    import importlib

    step = importlib.import_module("slipgait.step")  # the module (slipgait.step is a function)
    seen = {}

    def spy(E, r, vy, alphas, params=None, options=None, *rest, **kwargs):
        seen["params"], seen["options"] = params, options
        raise ValueError("stop here")

    monkeypatch.setattr(step, "simulate", spy)
    result = runner.invoke(app, ["simulate", "-E", "820", "--r", "0.97", "--alpha", "69", *args])
    assert result.exit_code == 2 and "stop here" in result.output, result.output
    assert (seen["params"].k, seen["params"].touchdown_rule) == (k, rule)
    assert seen["params"].retraction_rate == (75.0 if "--retraction-rate" in args else 0.0)
    assert (seen["options"].rtol, seen["options"].atol) == (1e-10, 1e-12)


def test_every_model_command_takes_the_solver_tolerances(monkeypatch, tmp_path):
    """--rtol and --atol, once on simulate only, reach the maps of every model command."""
    import importlib

    maps = importlib.import_module("slipgait.maps")
    seen = []

    def spy(energies, grid=None, params=None, options=None, **kwargs):
        seen.append(options)
        raise ValueError("stop here")

    monkeypatch.setattr(maps, "compute_maps", spy)
    for command in (["maps"], ["regions"], ["plane"], ["strategies"]):
        result = runner.invoke(app, [*command, "-E", "840", "--grid", "quick", "--rtol", "1e-9",
                                     "--atol", "1e-11", "--cache-dir", str(tmp_path)])
        assert result.exit_code == 2 and "stop here" in result.output, (command, result.output)
    assert [(o.rtol, o.atol) for o in seen] == [(1e-9, 1e-11)] * 4


def test_hop_writes_its_table_and_prints_it_in_every_format(tmp_path, monkeypatch):
    import json

    import slipgait.transitions as transitions

    cycle = transitions.HopCycle(r=0.97, vy=0.01, alpha=70.0, alpha_interval=(69.5, 70.5),
                                 middle=(0.95, -0.02), beta=75.0, beta_interval=(74.0, 76.0),
                                 closure=1e-10, trajectory=None)
    monkeypatch.setattr(transitions, "find_hopping", lambda *a, **k: cycle)
    out = tmp_path / "hop.csv"
    result = runner.invoke(app, ["hop", "--grid", "quick", "--out", str(out), "--format",
                                 "json"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout.splitlines()[0])
    assert [row["gait"] for row in document["rows"]] == ["walk", "run"]
    assert document["rows"][1]["alpha"] == 75.0 and document["units"]["alpha"] == "deg"
    assert out.read_text().splitlines()[0] == "gait,r,vy,alpha,interval_low,interval_high"
    units = (tmp_path / "hop_columns.csv").read_text().splitlines()
    assert units[0] == "column,units,meaning" and units[2].startswith("r,m,")
    printed = runner.invoke(app, ["hop", "--grid", "quick", "--format", "csv"])
    assert printed.stdout == out.read_text()  # --out and --format csv: the same table, alone
    assert printed.stderr.startswith("# Hopping cycle at E = 840 J")
    assert "# units: gait, r [m], vy [m/s], alpha [deg]" in printed.stderr


def test_simulate_says_where_and_why_a_walker_stops():
    """The README's walker (69° every step from r = 0.97 m) falls at step 6 of 10: that was a
    table ending in a failure, without a word."""
    failed = runner.invoke(app, ["simulate", "-E", "820", "--r", "0.97", "--alpha", "69",
                                 "--steps", "10"])
    assert failed.exit_code == 0
    assert "the walker failed at step 6 of 10 (liftoff before midstance)" in failed.output
    assert "slipgait gaits -E 820" in failed.output
    steady = runner.invoke(app, ["simulate", "-E", "820", "--r", "0.97", "--alpha", "73.7697",
                                 "--steps", "3"])
    assert steady.exit_code == 0 and "the walker failed" not in steady.output



def test_a_sweep_takes_the_retraction_rate_spelt_either_way():
    help_text = runner.invoke(app, ["sweep", "--help"]).output
    assert "[m|k|r0|retraction_rate|energy]" in help_text
    bad = runner.invoke(app, ["sweep", "--param", "retraction-rate", "--values", "-5"])
    assert bad.exit_code == 2 and "`--retraction-rate` must be" in bad.output, bad.output


def test_an_interrupt_ends_in_one_line_and_leaves_every_file_whole_or_absent(tmp_path):
    """SIGINT while an output file was written left a traceback or partial files (3 of 9 runs):
    interrupted at many moments, the command says one line, exits 130, and each group of files
    it writes together (a trajectory's four CSV files) is all there or not at all."""
    import subprocess
    import sys

    group = {"walk.csv", "walk_steps.csv", "walk_events.csv", "walk_columns.csv"}
    args = [sys.executable, "-m", "slipgait", "simulate", "-E", "820", "--r", "0.97",
            "--alpha", "69", "--steps", "40", "--dt", "1e-4", "--out", "walk.csv",
            "--figure", "walk.png"]
    for delay, signum in zip(np.linspace(0.8, 3.0, 8), [signal.SIGINT, signal.SIGTERM] * 4):
        folder = tmp_path / f"run-{delay:.1f}"
        folder.mkdir()
        process = subprocess.Popen(args, cwd=folder, stdout=subprocess.DEVNULL,
                                   stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        process.send_signal(signum)
        _, stderr = process.communicate(timeout=120)
        names = {path.name for path in folder.iterdir()}
        assert "Traceback" not in stderr, (delay, stderr)
        # 130, or ended by the signal (a shell shows 128 + n) when it came after the command
        # had finished, during the interpreter's exit (Python ends by SIGINT after an
        # interrupt it could not hand to the command)
        assert process.returncode in (0, 130, -signum, -signal.SIGINT), (delay,
                                                                        process.returncode,
                                                                        stderr)
        if stderr.strip():
            assert stderr.strip().splitlines()[-1].startswith("interrupted: "), stderr
        assert names - {"walk.png"} in (set(), group), (delay, names)  # never a part
        assert not any(name.startswith(".") for name in names), names  # no temporary left


def test_analyze_prints_its_phase_change_as_data():
    """``analyze --format json|csv`` left out the phase change, the command's main result."""
    import json

    printed = runner.invoke(app, ["analyze", "--sample", "--format", "csv"])
    assert printed.exit_code == 0, printed.output
    table = pd.read_csv(io.StringIO(printed.stdout))
    assert table.finding.tolist() == ["transition"]
    assert -180.0 < float(table["phase change [deg]"].iloc[0]) <= 180.0
    lines = runner.invoke(app, ["analyze", "--sample", "--format", "json"]).stdout.splitlines()
    first = json.loads(lines[0])
    assert first["title"].startswith("Phase change")
    assert isinstance(first["rows"][0]["phase change [deg]"], float)
    assert json.loads(lines[1])["title"] == "Touchdowns"


def test_an_interrupt_during_the_first_compile_ends_in_one_line(tmp_path):
    """Interrupted while numba compiled (a fresh clone in CI), the one line was followed by
    llvmlite's 'Exception ignored in … Traceback' from finalizers at exit."""
    import subprocess
    import sys

    for delay, signum in ((1.2, signal.SIGTERM), (2.5, signal.SIGINT)):
        cache = tmp_path / f"numba-{signum}"  # nothing compiled: the kernels compile now
        process = subprocess.Popen(
            [sys.executable, "-m", "slipgait", "simulate", "-E", "820", "--r", "0.97",
             "--alpha", "69", "--steps", "2"], env={**os.environ, "NUMBA_CACHE_DIR": str(cache)},
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        process.send_signal(signum)
        _, stderr = process.communicate(timeout=300)
        assert process.returncode in (130, -signal.SIGINT), (delay, stderr)
        assert "Traceback" not in stderr and "Exception ignored" not in stderr, stderr
        assert stderr.strip().splitlines()[-1].startswith("interrupted: "), stderr


def test_an_interrupt_a_finalizer_swallowed_still_ends_in_one_line(monkeypatch):
    """SIGINT landing in a finalizer during numba's compile is swallowed there, and the compile
    then fails with another error: once under load, exit code 1 and "RuntimeError: no compiled
    object yet for <Library 'finish'>" after "Exception ignored in …"."""
    import sys

    import typer

    from slipgait.cli import fail_cleanly

    monkeypatch.setattr(sys, "unraisablehook", sys.unraisablehook)  # restored after
    heard = []

    @fail_cleanly
    def compiling(swallowed: bool):
        try:
            signal.raise_signal(signal.SIGINT)
        except KeyboardInterrupt:
            heard.append(sys.unraisablehook)  # as a finalizer that swallows it
            if not swallowed:
                raise
        raise RuntimeError("no compiled object yet for <Library 'finish'>")

    for swallowed in (True, False):
        with pytest.raises(typer.Exit) as stopped:
            compiling(swallowed)
        assert stopped.value.exit_code == 130
    assert all(hook.func.__name__ == "_interrupt_again" for hook in heard)
    assert sys.unraisablehook.__name__ == "_quiet"  # nothing 'ignored' printed at exit

    @fail_cleanly
    def compiled_on():
        """The compile survived the swallowed interrupt, and the command ran to its end (a
        SIGTERM 1.2 s into a first ``simulate`` exited 0 in the suite)."""
        try:
            signal.raise_signal(signal.SIGTERM)
        except KeyboardInterrupt:
            pass
        return "done"

    with pytest.raises(typer.Exit) as stopped:
        compiled_on()
    assert stopped.value.exit_code == 130

    @fail_cleanly
    def broken():
        raise RuntimeError("a bug")

    with pytest.raises(RuntimeError, match="a bug"):  # without an interrupt: as it was
        broken()


def test_an_interrupt_a_finalizer_swallowed_is_sent_again_and_stops_the_work(monkeypatch):
    """The swallowed ``KeyboardInterrupt`` reaches ``sys.unraisablehook`` (as a finalizer's
    error does); the hook signals again, and the command stops before its next step."""
    import sys

    import typer

    from slipgait.cli import fail_cleanly

    monkeypatch.setattr(sys, "unraisablehook", sys.unraisablehook)  # restored after
    steps = []

    class Finalized:
        def __del__(self):
            signal.raise_signal(signal.SIGINT)  # lands in the finalizer: swallowed there

    @fail_cleanly
    def compiling():
        Finalized()  # collected at once
        for step in range(300):  # 3 s of work
            steps.append(step)
            time.sleep(0.01)

    with pytest.raises(typer.Exit) as stopped:
        compiling()
    assert stopped.value.exit_code == 130
    assert len(steps) < 100, len(steps)  # stopped within a second, not at the end


def test_a_sweep_of_thousands_of_maps_says_its_cost_and_needs_yes(tmp_path):
    """``sweep --param retraction_rate`` with 2001 values started silently."""
    args = ["sweep", "--param", "retraction_rate", "--values", "0:2000:1", "--cache-dir",
            str(tmp_path)]
    result = runner.invoke(app, args)
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "This sweep computes 26,013 return maps on quick grid: about" in result.output
    assert "Give --yes to start it" in result.output
    assert list(tmp_path.iterdir()) == []  # nothing computed

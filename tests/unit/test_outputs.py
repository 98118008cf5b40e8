"""Output paths are checked before any work: each bad path has its own clear message."""

import os

import pytest

from slipgait.outputs import (check_output_file, check_output_folder, figure_suffixes,
                              write_atomically)


def test_figure_suffixes_are_matplotlibs():
    assert {".png", ".pdf", ".svg"} <= set(figure_suffixes())


def test_a_good_file_passes_and_bad_ones_are_named(tmp_path):
    assert check_output_file(tmp_path / "a.csv", "--csv", (".csv",)) == tmp_path / "a.csv"
    (tmp_path / "plain").write_text("x")
    for path, match in [(tmp_path / "a.txt", "must end in .csv"),
                        (tmp_path / "no" / "a.csv", "does not exist"),
                        (tmp_path / "plain" / "a.csv", "is not a folder")]:
        with pytest.raises(ValueError, match=f"`--csv`.*{match}"):
            check_output_file(path, "--csv", (".csv",))


def test_folders_may_be_created_below_a_writable_one(tmp_path):
    assert check_output_folder(tmp_path / "new" / "deeper", "--out") == tmp_path / "new" / "deeper"
    (tmp_path / "plain").write_text("x")
    with pytest.raises(ValueError, match="is a file"):
        check_output_folder(tmp_path / "plain" / "out", "--out")
    with pytest.raises(ValueError, match="is not a folder"):
        check_output_folder(tmp_path / "plain", "--out")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_read_only_folders_are_refused(tmp_path):
    tmp_path.chmod(0o555)
    try:
        with pytest.raises(ValueError, match="is not writable"):
            check_output_file(tmp_path / "a.png", "--figure", figure_suffixes())
    finally:
        tmp_path.chmod(0o755)


def test_complex_columns_are_written_as_real_and_imaginary_numbers(tmp_path):
    import pandas as pd

    from slipgait.outputs import write_table_csv

    frame = pd.DataFrame({"gait": ["walk", "run"], "multiplier_1": [1.81 + 0j, 0.5 - 0.25j],
                          "period": [0.4, 0.3]})
    columns = {"gait": ("text", "gait"), "multiplier_1": ("1", "first multiplier"),
               "period": ("s", "duration of a step")}
    back = pd.read_csv(write_table_csv(frame, tmp_path / "g.csv", columns))
    assert list(back.columns) == ["gait", "multiplier_1_real", "multiplier_1_imag", "period"]
    assert back.multiplier_1_real.tolist() == [1.81, 0.5]
    assert back.multiplier_1_imag.tolist() == [0.0, -0.25]
    described = pd.read_csv(tmp_path / "g_columns.csv")
    assert described.column.tolist() == list(back.columns)
    assert described.units.tolist() == ["text", "1", "1", "s"]
    assert described.meaning[2] == "first multiplier (imag part)"


def test_a_table_is_never_written_without_the_units_of_every_column(tmp_path):
    import pandas as pd

    from slipgait.outputs import write_table_csv

    frame = pd.DataFrame({"r": [0.97], "mystery": [1.0]})
    with pytest.raises(ValueError, match="'mystery' has no units"):
        write_table_csv(frame, tmp_path / "t.csv", {"r": ("m", "leg length")})
    assert not list(tmp_path.iterdir())  # checked before anything is written


def test_the_claim_values_and_the_hopping_steps_have_their_described_columns():
    """(The report's and the commands' other tables are written through ``write_table_csv``,
    which refuses an undescribed column: the reproduction and CLI tests write them all.)"""
    from slipgait import claims, transitions

    values = claims.claim_values(dict.fromkeys(claims.QUANTITIES, 1.0))
    assert list(values.columns) == list(claims.VALUE_COLUMNS)
    assert values.ours.tolist() == [1.0] * len(claims.QUANTITIES)
    cycle = transitions.HopCycle(0.97, 0.0, 70.0, 75.0, (69.0, 71.0), (74.0, 76.0),
                                 (0.95, 0.0), 1e-10, None)
    assert list(cycle.steps.columns) == list(transitions.HOP_COLUMNS)
    assert cycle.steps.alpha.tolist() == [70.0, 75.0]


def test_pgf_is_offered_only_with_its_tex_system(tmp_path):
    """matplotlib runs TeX for every text of a .pgf figure: without it, ``--figure x.pgf``
    was a traceback after the work."""
    import shutil

    import matplotlib

    if shutil.which(matplotlib.rcParams["pgf.texsystem"]) is not None:
        assert ".pgf" in figure_suffixes()
        return
    assert ".pgf" not in figure_suffixes() and ".png" in figure_suffixes()
    with pytest.raises(ValueError, match="must end in"):
        check_output_file(tmp_path / "x.pgf", "--figure", figure_suffixes())


def test_every_netcdf_the_package_writes_describes_itself(tmp_path):
    """Opened with plain xarray: CF global attributes (Conventions, title, history, source,
    references, version) and a long_name and units on every variable."""
    import xarray as xr

    import slipgait as sg
    from slipgait.calibration import calibrate
    from slipgait.claims import QUANTITIES
    from slipgait.maps import Grid
    from slipgait.montecarlo import monte_carlo
    from slipgait.outputs import CONVENTIONS, undescribed_variables, write_netcdf
    from slipgait.sweeps import sweep

    grid, cache = Grid.quick(), tmp_path / "cache"
    maps = sg.compute_maps([840.0], grid, cache_dir=cache)
    written = {
        "maps": write_netcdf(maps, tmp_path / "maps.nc", "slipgait return maps"),
        "regions": write_netcdf(sg.compute_regions(maps, [1.0]), tmp_path / "regions.nc",
                                "slipgait regions"),
        "trajectory": sg.simulate(840.0, 0.97, 0.0, [68.0]).to_netcdf(tmp_path / "t.nc"),
        "walkers": write_netcdf(monte_carlo(840.0, "walk", 1.0, n_walkers=10, n_steps=2,
                                            seed=1, grid=grid, cache_dir=cache),
                                tmp_path / "mc.nc", "slipgait Monte Carlo walkers"),
        "sweep": write_netcdf(sweep("k", "20000,25000", energies="840", grid=grid,
                                    cache_dir=cache), tmp_path / "sweep.nc", "slipgait sweep"),
        "calibration": write_netcdf(calibrate("15000:25000:5000", evaluate=lambda p: {
            n: q.paper for n, q in QUANTITIES.items()}), tmp_path / "cal.nc",
            "slipgait calibration")}
    for what, path in written.items():
        with xr.open_dataset(path) as ds:
            assert ds.attrs["Conventions"] == CONVENTIONS, what
            assert {"title", "history", "source", "references", "slipgait_version"} <= set(
                ds.attrs), what
            assert "arXiv:1403.0879" in ds.attrs["references"]
            assert undescribed_variables(ds) == [], what


def test_a_written_file_has_the_mode_open_would_give_it(tmp_path):
    """Written through a private temporary file, every output was readable by its owner only
    (0600): a report copied to a shared folder could not be opened by the group."""
    import os

    from slipgait.outputs import write_atomically

    mask = os.umask(0o022)
    try:
        path = write_atomically(tmp_path / "t.txt", lambda target: target.write_text("x"))
    finally:
        os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o644


def test_an_output_that_is_a_link_is_written_through(tmp_path):
    """An output path that was a symbolic link was replaced by a file: the link's target kept
    its old content, and the link was gone."""
    from typer.testing import CliRunner

    from slipgait.cli import app

    target = tmp_path / "real" / "steps.csv"
    target.parent.mkdir()
    target.write_text("old")
    link = tmp_path / "steps.csv"
    link.symlink_to(target)
    write_atomically(link, lambda temporary: temporary.write_text("new"))
    assert link.is_symlink() and target.read_text() == "new"
    figure = tmp_path / "walk.png"
    figure.symlink_to(tmp_path / "real" / "walk.png")  # dangling: the target is created
    result = CliRunner().invoke(app, ["simulate", "-E", "820", "--r", "0.97", "--alpha", "69",
                                      "--steps", "2", "--figure", str(figure)])
    assert result.exit_code == 0, result.output
    assert figure.is_symlink() and (tmp_path / "real" / "walk.png").stat().st_size > 10_000
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_an_interrupt_during_held_renames_acts_after_them():
    """Interrupts were held off with a signal mask of the main thread only; the kernel hands a
    signal to any thread that does not block it, so Python ran the handler mid-rename."""
    import signal
    import threading

    from slipgait.outputs import interrupts_held

    done = []
    worker = threading.Thread(target=lambda: done.append(True))
    # Python's own handler, whatever an earlier test in this process left installed (a fresh
    # clone's CI run once found none raised here, while every local run did)
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt):
            with interrupts_held():
                os.kill(os.getpid(), signal.SIGINT)  # noted, not acted on
                worker.start()
                worker.join()
                done.append("after the signal")
        assert done == [True, "after the signal"]  # the block ran to its end, then the
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # interrupt
    finally:
        signal.signal(signal.SIGINT, before)


def test_raised_interrupts_are_noted_and_the_unraisable_hook_is_restored_after(monkeypatch):
    """Within ``interrupts_raised`` a SIGTERM is noted and raised as Ctrl-C is; the hook that
    silences and re-sends swallowed interrupts lasts only as long as the block (the Python API's
    ``reproduce`` in a notebook must leave the session's hook as it found it)."""
    import signal
    import sys

    from slipgait.outputs import interrupts_raised

    monkeypatch.setattr(sys, "unraisablehook", sys.unraisablehook)  # restored after
    before, handler, noted = sys.unraisablehook, signal.getsignal(signal.SIGTERM), []
    with pytest.raises(KeyboardInterrupt):
        with interrupts_raised(noted.append):
            assert sys.unraisablehook is before  # no interrupt yet: untouched
            signal.raise_signal(signal.SIGTERM)
    assert noted == [signal.SIGTERM]
    assert sys.unraisablehook is before
    assert signal.getsignal(signal.SIGTERM) is handler


def test_a_swallowed_interrupt_is_not_sent_again_once_the_block_has_ended(monkeypatch):
    """Re-sent after the block, Python's own SIGINT handler would raise a bare
    ``KeyboardInterrupt`` wherever the main thread then is (a traceback at exit)."""
    import signal
    import sys
    import time
    import types

    from slipgait import outputs
    from slipgait.outputs import interrupts_raised

    monkeypatch.setattr(sys, "unraisablehook", sys.unraisablehook)  # restored after
    monkeypatch.setattr(outputs, "REDELIVERY", 0.05)
    with interrupts_raised(lambda signum: None):
        try:
            signal.raise_signal(signal.SIGINT)
        except KeyboardInterrupt:
            swallowing = sys.unraisablehook  # what a finalizer's error would reach
    swallowing(types.SimpleNamespace(exc_type=KeyboardInterrupt))  # after the block's end
    time.sleep(0.2)  # a KeyboardInterrupt sent now fails this test

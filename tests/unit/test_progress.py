"""Progress where the output is not a terminal: plain lines, ending with what happened."""

import io

import pytest

from slipgait import progress


class Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_log_progress_ends_with_a_completed_line_and_logs_between():
    stream, clock = io.StringIO(), Clock()
    with progress._log_progress(10, "return maps", stream, clock) as advance:
        for _ in range(10):
            clock.now += 7.0
            advance(1)
    lines = stream.getvalue().splitlines()
    assert lines[-1] == "return maps: 10/10 completed in 0:01:10"
    assert lines[:-1] == ["return maps: 5/10 after 0:00:35"]  # one line per 30 s


def test_log_progress_says_where_an_interrupted_run_stopped():
    stream, clock = io.StringIO(), Clock()
    with pytest.raises(KeyboardInterrupt):
        with progress._log_progress(10, "walkers", stream, clock) as advance:
            advance(3)
            clock.now = 3725.0
            raise KeyboardInterrupt
    assert stream.getvalue().splitlines() == ["walkers: stopped at 3/10 after 1:02:05"]


def test_map_progress_off_a_terminal_writes_plain_lines(capsys):
    with progress.map_progress(4, True, "calibration values") as advance:
        advance(4)
    err = capsys.readouterr().err
    assert err.strip() == "calibration values: 4/4 completed in 0:00:00"
    assert "━" not in err  # no frozen bar


def test_in_a_notebook_the_bar_is_tqdms(monkeypatch, capsys):
    """In Jupyter rich's bar needs ipywidgets and plain lines fill a red box: tqdm draws there
    (here, without ipywidgets, its text bar on stderr)."""
    class Console:
        def __init__(self, **kwargs):
            self.is_terminal, self.is_jupyter = False, True

    monkeypatch.setattr(progress, "Console", Console)
    with progress.map_progress(4, True, "return maps") as advance:
        advance(3)
        advance(1)
    err = capsys.readouterr().err
    assert "return maps: 100%" in err and "4/4" in err and "completed" not in err


def test_disabled_progress_writes_nothing(capsys):
    with progress.map_progress(4, False) as advance:
        advance(4)
    assert capsys.readouterr() == ("", "")


@pytest.mark.parametrize("terminal, jupyter, ci, expected", [
    (True, False, None, True), (False, True, None, True), (False, False, None, False),
    (True, False, "true", False)])
def test_progress_by_default_where_a_person_watches(monkeypatch, terminal, jupyter, ci,
                                                    expected):
    """None (the default of every long function) shows progress on a terminal or in a
    notebook, never in a log or under CI; True and False are obeyed."""
    class Console:  # what rich detects about standard error
        def __init__(self, **kwargs):
            self.is_terminal, self.is_jupyter = terminal, jupyter

    monkeypatch.setattr(progress, "Console", Console)
    if ci is None:
        monkeypatch.delenv("CI", raising=False)
    else:
        monkeypatch.setenv("CI", ci)
    assert progress.wanted(None) is expected
    assert progress.wanted(True) is True and progress.wanted(False) is False


def test_a_map_computation_says_first_how_much_work_it_is(tmp_path, capsys):
    import slipgait as sg
    from slipgait.maps import Grid, work_estimate

    line = work_estimate([840.0, 850.0], Grid.paper(), sg.SLIPParams(), 2)
    assert line.startswith("2 return maps to compute on Grid.paper() (121 × 121 states × 451 "
                           "angles, ") and "on 2 threads here" in line
    low, high = line.split("about ")[1].split(" on ")[0].split(" ")[0].split("–")
    assert 0 < float(low) < float(high)  # a range, as the machines' speed swings 2×
    sg.compute_maps([840.0], Grid.quick(), cache_dir=tmp_path, progress=True, threads=1)
    assert "1 return map to compute on Grid.quick()" in capsys.readouterr().err
    sg.compute_maps([840.0], Grid.quick(), cache_dir=tmp_path, progress=True, threads=1)
    assert "to compute" not in capsys.readouterr().err  # cached: nothing to estimate


@pytest.mark.parametrize("seconds, ci, lines", [
    (10.0, None, []),
    (70.0, None, ["return maps: 2/4 after 0:00:35", "return maps: 4/4 completed in 0:01:10"]),
    (70.0, "true", [])])
def test_by_default_a_log_gets_lines_for_work_that_lasts(monkeypatch, capsys, seconds, ci,
                                                         lines):
    """A script writing a log (``python study.py > log 2>&1``) had no progress at all by
    default; now lines every 30 s for long work, nothing for a short call, nothing under CI."""
    clock = Clock()
    monkeypatch.setattr(progress.time, "monotonic", clock)
    if ci is None:
        monkeypatch.delenv("CI", raising=False)
    else:
        monkeypatch.setenv("CI", ci)
    assert not progress.watched()  # pytest's captured stderr is not a terminal
    with progress.map_progress(4, None) as advance:
        for _ in range(4):
            clock.now += seconds / 4
            advance(1)
    assert capsys.readouterr().err.splitlines() == lines
    assert progress.noticed(None) is (ci is None)
    assert progress.noticed(True) and not progress.noticed(False)


def test_a_first_map_says_its_kernels_compile_in_the_estimate_and_only_there(tmp_path, capsys,
                                                                             monkeypatch):
    """A fresh install's first quick map said "about 1 s" and then took a minute compiling;
    its estimate now holds the compile, and the compile note is not said twice."""
    import importlib

    import slipgait as sg
    from slipgait.maps import COMPILE_S, Grid, work_seconds

    step = importlib.import_module("slipgait.step")  # the module (``sg.step`` is a function)

    monkeypatch.setattr(step, "_COMPILE_SAID", set())
    monkeypatch.setattr(step, "compiles_first", lambda kernel, model: True)  # as with no disk cache
    sg.compute_maps([840.0], Grid.quick(), cache_dir=tmp_path, progress=True, threads=1)
    err = capsys.readouterr().err
    assert "compiling the step kernels first (once" in err
    assert step.COMPILE_NOTE not in err  # the estimate said it
    steps, low, high = work_seconds([840.0], Grid.quick(), sg.SLIPParams(), 1, compiling=True)
    warm = work_seconds([840.0], Grid.quick(), sg.SLIPParams(), 1)
    assert (low - warm[1], high - warm[2]) == pytest.approx(COMPILE_S)
    sg.step(840.0, 0.97, 0.0, 69.0)  # a kernel compiling later in the process: said once
    assert step.COMPILE_NOTE not in capsys.readouterr().err


def test_a_moving_swing_legs_map_is_estimated_at_what_retraction_costs():
    """A retracting leg's map took 1.2–1.9× the held leg's (docs/numerics.md); its estimate
    said the held leg's time (61 s measured against 'about 22–63 s')."""
    import slipgait as sg
    from slipgait.maps import MOVING_LEG_SHARE, Grid, work_seconds

    held = work_seconds([840.0], Grid.quick(), sg.SLIPParams(), 1)
    for params in (sg.SLIPParams(retraction_rate=50.0),
                   sg.SLIPParams(retraction_rate=50.0, swing_law="retract-from-apex")):
        steps, low, high = work_seconds([840.0], Grid.quick(), params, 1)
        assert steps == held[0]
        assert (low / held[1], high / held[2]) == pytest.approx(MOVING_LEG_SHARE)
    # a law whose coefficient is 0 never moves the leg: the held leg's estimate
    assert work_seconds([840.0], Grid.quick(), sg.SLIPParams(swing_law="retract"), 1) == held

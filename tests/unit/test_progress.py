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


def test_disabled_progress_writes_nothing(capsys):
    with progress.map_progress(4, False) as advance:
        advance(4)
    assert capsys.readouterr() == ("", "")

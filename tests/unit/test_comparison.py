"""Strategy comparison and phase-change tables from simulated transitions."""

import numpy as np
import pytest

from slipgait.comparison import (EXPERIMENT_PHASE_DEG, phase_change, phase_change_band,
                                 phase_table, strategy_table, transition_hip_signal)
from slipgait.maps import Grid, compute_maps
from slipgait.transitions import plan_transition

GRID = Grid(n_r=41, n_vy=41, alpha_min=55.0, alpha_max=90.0, alpha_step=0.25)


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    maps = compute_maps([840.0], GRID, cache_dir=tmp_path_factory.mktemp("cache"))
    return tuple(plan_transition(840.0, 1.0, start, "froude", grid=GRID, maps=maps)
                 for start in ("walk", "run"))


def test_hip_signal_keeps_the_lead_steps_asked_for(pair):
    whole = transition_hip_signal(pair[0])
    assert np.allclose(np.diff(whole.t), np.diff(whole.t)[0])
    assert whole.t[0] == 0.0 and whole.t[-1] == pytest.approx(pair[0].trajectory.t[-1],
                                                               abs=0.01)
    two = transition_hip_signal(pair[0], lead_steps=2)  # two of the four steady steps dropped
    assert two.t[0] == pytest.approx(2 * pair[0].start.period, rel=1e-6)


def test_phase_band_holds_every_choice_and_the_central_one(pair):
    band = phase_change_band(pair[0])
    assert band["low"] <= band["central"] <= band["high"]
    assert band["central"] == phase_change(pair[0])
    other = phase_change(pair[0], lead_steps=2, guard_periods=1.5, origin="gait change")
    assert any(band["low"] <= other + turn <= band["high"] for turn in (-360, 0, 360))


def test_tables_have_a_number_behind_each_mark(pair):
    table = strategy_table({"const. Froude": pair})
    row = table.iloc[0]
    for column in ("steps", "v_x", "Δr", "F_y", "Δα", "Δφ"):
        assert row[column][0] in "✓✗" and "(" in row[column]
    assert -180 < row.phase_walk_to_run <= 180
    assert row.phase_walk_to_run_low <= row.phase_walk_to_run <= row.phase_walk_to_run_high
    phases = phase_table(table)
    assert phases.iloc[-1]["W→R [deg]"] == EXPERIMENT_PHASE_DEG["walk"]
    assert phases.iloc[-1].strategy.endswith("(paper, quoted)")

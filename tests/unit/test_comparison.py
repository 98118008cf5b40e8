"""Strategy comparison and phase-change tables from simulated transitions."""

import numpy as np
import pytest

from slipgait.comparison import (EXPERIMENT_PHASE_DEG, phase_table, strategy_table,
                                 transition_hip_signal)
from slipgait.maps import Grid, compute_maps
from slipgait.transitions import plan_transition

GRID = Grid(n_r=41, n_vy=41, alpha_min=55.0, alpha_max=90.0, alpha_step=0.25)


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    maps = compute_maps([840.0], GRID, cache_dir=tmp_path_factory.mktemp("cache"))
    return tuple(plan_transition(840.0, 1.0, start, "froude", grid=GRID, maps=maps)
                 for start in ("walk", "run"))


def test_hip_signal_covers_lead_steps_and_transition(pair):
    recording = transition_hip_signal(pair[0], lead_steps=4)
    assert np.allclose(np.diff(recording.t), np.diff(recording.t)[0])
    total = 4 * pair[0].start.period + pair[0].trajectory.t[-1]
    assert recording.t[-1] == pytest.approx(total, abs=0.05)


def test_tables_have_a_number_behind_each_mark(pair):
    table = strategy_table({"const. Froude": pair})
    row = table.iloc[0]
    for column in ("steps", "v_x", "Δr", "F_y", "Δα", "Δφ"):
        assert row[column][0] in "✓✗" and "(" in row[column]
    assert -180 < row.phase_walk_to_run <= 180
    phases = phase_table(table)
    assert phases.iloc[-1]["W→R [deg]"] == EXPERIMENT_PHASE_DEG["walk"]
    assert phases.iloc[-1].strategy.endswith("(paper, quoted)")

"""Strategy comparison and phase-change tables from simulated transitions."""

import numpy as np
import pytest

from slipgait.analysis.phase import wrap_degrees
from slipgait.comparison import (EXPERIMENT_PHASE_DEG, PHASE_GUARD_PERIODS, PHASE_LEAD_STEPS,
                                 phase_analysis, phase_change, phase_change_band, phase_table,
                                 strategy_table, transition_hip_signal)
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


def test_phase_band_spans_only_the_choices_the_paper_leaves_open(pair):
    """Appendix C fixes the origin of time at the highest frequency peak: the band runs over
    the steady steps kept and the fit guard only (it also tried the gait change as origin,
    which widened every band past 90°)."""
    band = phase_change_band(pair[0])
    central = band["central"]
    assert -180 < central <= 180 and central == phase_change(pair[0])
    values = [central + wrap_degrees(phase_change(pair[0], lead, guard) - central)
              for lead in PHASE_LEAD_STEPS for guard in PHASE_GUARD_PERIODS]
    assert (band["low"], band["high"]) == (min(values), max(values))
    assert phase_analysis(pair[0]).phase_change_deg == central  # what fig_PhaseDiff shows
    assert band["low"] <= central <= band["high"]


def test_tables_have_a_number_behind_each_mark(pair):
    table = strategy_table({"const. Froude": pair})
    row = table.iloc[0]
    for column in ("steps", "v_x", "Δr", "F_y", "Δα", "Δφ"):
        assert row[column][0] in "✓✗" and "(" in row[column]
    assert -180 < row.phase_walk_to_run <= 180
    assert row.phase_walk_to_run_low <= row.phase_walk_to_run <= row.phase_walk_to_run_high
    phases = phase_table(table)
    assert phases.iloc[-1]["walk_to_run"] == EXPERIMENT_PHASE_DEG["walk"]
    assert phases.iloc[0]["walk_to_run_low"] <= phases.iloc[0]["walk_to_run"]
    assert phases.iloc[-1].strategy.endswith("(paper, quoted)")


def _angles(start, transition, target):
    import pandas as pd
    from types import SimpleNamespace

    return SimpleNamespace(start=pd.Series({"alpha": start}), target=pd.Series({"alpha": target}),
                           transition=pd.DataFrame({"alpha": transition}))


def test_the_angle_mark_needs_a_progressive_change_not_any_change():
    """'the system moves progressively from one gait to the other changing the angle of attack
    at each step': 66.7 → 73.5 → 78.8 → 73.0 → 82.8 → 79.3 changes, but not progressively (the
    old mark passed on any change)."""
    from slipgait.comparison import angle_steps, is_progressive

    assert not is_progressive(_angles(66.7, [73.5, 78.8, 73.0, 82.8], 79.3))
    assert is_progressive(_angles(66.7, [70.0, 74.0, 77.0], 79.3))
    assert is_progressive(_angles(79.3, [77.0, 72.0], 66.7))
    assert not is_progressive(_angles(66.7, [66.7, 74.0], 79.3))  # no change at one step
    np.testing.assert_allclose(angle_steps(_angles(66.7, [70.0], 79.3)), [3.3, 9.3])


def test_steps_at_the_end_of_the_angle_axis_are_named():
    """Two run→walk transitions of the paper grid step at α = 90°, the end of the axis: their
    admissible interval may reach past it. The table and the GRF figure say so."""
    from slipgait.comparison import axis_end_note, steps_at_axis_end

    at_end = _angles(79.2, [77.6, 90.0, 65.7], 66.7)
    assert steps_at_axis_end(at_end, 90.0) == [2]
    assert steps_at_axis_end(at_end, 89.5) == [2]  # a shorter axis: 90 is beyond it anyway
    inside = _angles(66.7, [70.0, 74.0], 79.3)
    assert axis_end_note((inside, at_end), 90.0) == (
        "; R→W step 2 at α = 90°, the end of the angle axis")
    assert axis_end_note((inside, inside), 90.0) == ""


def test_the_force_mark_reads_the_captions_criteria_in_both_directions(pair):
    """Walk→run: the earlier peak bigger than the later one exactly before the transition;
    run→walk: the force lower in the last running step. It once asked every strategy for a
    reduction over more than one step, which the paper attributes to the fitting strategy
    alone."""
    from slipgait.comparison import grf_progression, start_gait_contacts

    walk_to_run, run_to_walk = pair
    ok, ratios = grf_progression(walk_to_run)
    assert ok == (len(ratios) >= 1 and ratios[-1] > 1.0)
    ok, peaks = grf_progression(run_to_walk)
    assert ok == (len(peaks) >= 2 and peaks[-1] < peaks[-2])
    assert len(peaks) == len(start_gait_contacts(run_to_walk))
    row = strategy_table({"const. Froude": pair}).iloc[0]
    assert "W→R walking 1st/2nd peak" in row["F_y"] and "R→W running peak" in row["F_y"]


def test_a_contact_landing_on_a_step_boundary_belongs_to_the_step_that_made_it(pair):
    """A running step that lands at α = 90° touches down on the step's end: its contact (the
    last running one, 1.85 m g on the paper grid) was given to the next, walking, step and
    left out of the running peaks."""
    from slipgait.comparison import start_gait_contacts

    for result in pair:
        contacts = start_gait_contacts(result)
        landed = result.trajectory.landings().t.to_numpy()
        steps = result.steps.set_index("index")
        made = [np.flatnonzero(np.abs(landed - t) <= 1e-9) for t in contacts.t_start]
        assert all(steps.gait[m[0]] == result.steps.gait.iloc[0] for m in made if m.size)
        boundary = np.cumsum(result.trajectory.steps["duration"])
        at_boundary = [t for t in landed if np.any(np.abs(boundary - t) <= 1e-9)]
        for t in at_boundary:  # a landing on a boundary, by a step of the start gait, is kept
            step = int(np.flatnonzero(np.abs(landed - t) <= 1e-9)[0])
            if steps.gait[step] == result.steps.gait.iloc[0] and step >= int(
                    steps.index[steps.phase == "lead"].max()):
                assert np.any(np.abs(contacts.t_start.to_numpy() - t) <= 1e-9)


@pytest.mark.parametrize("start, column, values, steps, progressive", [
    ("walk", "peak_ratio", [1.0, 1.5, 1.8], 1, True),   # the earlier peak bigger at the end
    ("walk", "peak_ratio", [1.5, 1.4], 1, True),        # bigger, if less so than before
    ("walk", "peak_ratio", [1.2, 0.9], 1, False),       # the later peak bigger before the change
    ("walk", "peak_ratio", [], 1, False),               # no walking contact
    ("run", "first_peak", [2.0, 2.2, 1.8], 1, True),    # lower in the last running step
    ("run", "first_peak", [2.0, 1.8, 1.9], 1, False),   # higher in the last running step
    ("run", "first_peak", [2.0], 1, False),             # one contact: nothing to compare
    ("run", "first_peak", [2.0, 1.9, 1.7], 2, True),    # fitting: reduced in more than one step
    ("run", "first_peak", [2.0, 2.2, 1.7], 2, False),   # fitting: rises first
])
def test_the_force_criterion_on_known_contacts(monkeypatch, start, column, values, steps,
                                               progressive):
    import pandas as pd
    from types import SimpleNamespace

    import slipgait.comparison as comparison

    peaks = pd.DataFrame({"peak_ratio": values, "first_peak": values})
    monkeypatch.setattr(comparison, "start_gait_contacts", lambda result: peaks)
    result = SimpleNamespace(steps=pd.DataFrame({"gait": [start]}))
    assert comparison.grf_progression(result, steps) == (progressive, values)

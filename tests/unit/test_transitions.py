import numpy as np
import pytest

import slipgait as sg
from slipgait.maps import Grid, compute_maps
from slipgait.transitions import HOLD_STEPS, NoTransition, plan_transition

GRID = Grid(n_r=41, n_vy=41, alpha_min=55.0, alpha_max=90.0, alpha_step=0.25)
E = 840.0


@pytest.fixture(scope="module")
def maps(tmp_path_factory):
    return compute_maps([E], GRID, cache_dir=tmp_path_factory.mktemp("cache"))


@pytest.fixture(scope="module", params=[("walk", "froude"), ("run", "hip")])
def transition(request, maps):
    start, strategy = request.param
    return plan_transition(E, 1.0, start, strategy, grid=GRID, maps=maps)


def test_every_step_lands_where_the_plan_says(transition):
    steps = transition.steps
    codes = {"walk": sg.Outcome.WALK, "run": sg.Outcome.RUN}
    for now, after in zip(steps.itertuples(), list(steps.itertuples())[1:]):
        res = sg.step(E, now.r, now.vy, now.alpha)
        assert res.outcome == codes[now.gait]
        assert res.r == pytest.approx(after.r, abs=1e-12)
        assert res.vy == pytest.approx(after.vy, abs=1e-12)


def test_angles_lie_in_admissible_intervals(transition):
    for row in transition.steps.itertuples():
        assert row.interval_low <= row.alpha <= row.interval_high
        assert row.interval_high - row.interval_low >= 1.0 - 1e-9
        inside = np.arange(row.interval_low, row.interval_high + 1e-9, GRID.alpha_step)
        codes, _, _ = sg.step_batch(E, row.r, row.vy, inside)
        assert np.all(codes == {"walk": 1, "run": 3}[row.gait])


def test_ends_on_the_target_fixed_point(transition):
    last = transition.trajectory.steps.iloc[-1]
    target = transition.target
    cell = (GRID.axes(E, sg.SLIPParams())[0][1] - GRID.axes(E, sg.SLIPParams())[0][0])
    assert abs(last.r_next - target.r) <= 2 * cell
    assert (transition.steps.phase == "hold").sum() == HOLD_STEPS
    assert transition.steps.gait.iloc[-1] == target.gait
    assert transition.mechanism in (1, 2)
    assert transition.trajectory.completed


def test_impossible_request_says_why(maps):
    low = compute_maps([780.0], GRID, cache_dir=None, use_cache=False)
    with pytest.raises(NoTransition, match="no symmetric robust run gait"):
        plan_transition(780.0, 1.0, "walk", grid=GRID, maps=low)


@pytest.mark.parametrize("kwargs, match", [(dict(start="hop"), "`start` must be"),
                                           (dict(strategy="fast"), "`strategy` must be one of"),
                                           (dict(strategy="hip-ratio"), "needs a positive")])
def test_bad_arguments(kwargs, match, maps):
    with pytest.raises(ValueError, match=match):
        plan_transition(E, 1.0, grid=GRID, maps=maps, **kwargs)

"""The apex map of running (``slipgait.apex``): conservation, the laws' landing angles, fixed
points and basins on cases with known answers, and bad input."""

import math

import numpy as np
import pytest

from slipgait import Outcome, SLIPParams
from slipgait import EventKind, Phase
from slipgait.apex import (apex_basin, apex_energy, apex_fixed_points, apex_heights, apex_path,
                           apex_step, foot_height, iterate_apex)

E5 = apex_energy(5.0, 1.0)
"""The energy of 5 m/s at an apex of 1 m (Seyfarth, Geyer & Herr 2003, Fig. 3) [J]."""
RETRACTING = SLIPParams(swing_law="retract-from-apex", retraction_rate=50.0)


def test_apex_energy_is_potential_plus_kinetic():
    p = SLIPParams()
    assert apex_energy(5.0, 1.0, p) == pytest.approx(p.m * p.g + 0.5 * p.m * 25.0, rel=1e-15)


@pytest.mark.parametrize("params", [SLIPParams(), RETRACTING])
@pytest.mark.parametrize("legs", ["monopod", "bipedal"])
def test_a_step_keeps_its_energy(params, legs):
    y = apex_heights(E5, 62.0, params, n=40)
    res = apex_step(E5, y, 62.0, params, legs=legs)
    run = res.outcome == Outcome.RUN
    assert run.sum() >= 10
    energy = params.m * params.g * res.y_next[run] + 0.5 * params.m * res.vx_next[run] ** 2
    assert np.max(np.abs(energy - E5)) < 1e-7


def test_a_held_leg_lands_at_its_angle_and_a_retracting_one_turns_for_the_fall():
    """Held: the landing angle is α. Retracting from the apex at ω: it is α + ω·t with t the
    fall from the apex to the touchdown height r0·sin(landing angle)."""
    y = np.array([1.0, 1.2, 1.5])
    held = apex_step(E5, y, 64.0, legs="monopod")
    assert np.all(held.landing_angle == 64.0)
    moved = apex_step(E5, y, 64.0, RETRACTING, legs="monopod")
    fall = np.sqrt(2.0 * (y - np.sin(np.radians(moved.landing_angle))) / RETRACTING.g)
    assert np.allclose(moved.landing_angle, 64.0 + 50.0 * fall, atol=1e-9, rtol=0)


def test_the_held_monopod_at_68_deg_has_a_stable_fixed_point_and_an_unstable_one():
    """Seyfarth et al. 2002 (their 68° at 5 m/s): two fixed points, the lower one stable."""
    points = apex_fixed_points(E5, 68.0, legs="monopod")
    assert [point.stable for point in points] == [True, False]
    for point in points:
        assert float(apex_step(E5, point.height, 68.0, legs="monopod").y_next) == \
            pytest.approx(point.height, abs=1e-9)
        assert point.landing_angle == 68.0


@pytest.mark.parametrize("alpha", [60.0, 64.0])
def test_the_basin_holds_the_fixed_point_and_its_ends_converge(alpha):
    """The ends converge and the next scanned start above the highest does not. Between them
    a basin may have holes (at 64° starts of about 1.07–1.74 m fail), which the extremes do
    not claim to exclude."""
    stable = apex_fixed_points(E5, alpha, RETRACTING, legs="monopod")[0]
    assert stable.stable
    low, high = apex_basin(E5, alpha, stable, RETRACTING, legs="monopod")
    assert low < stable.height < high
    above = apex_heights(E5, alpha, RETRACTING)
    above = above[above > high][0]
    path = iterate_apex(E5, [low, high, above], alpha, 200, RETRACTING, legs="monopod")
    assert np.allclose(path[-1, :2], stable.height, atol=1e-4)
    assert not abs(path[-1, 2] - stable.height) < 1e-4


def test_iterates_are_nan_from_the_first_failure_on():
    path = iterate_apex(E5, [0.95, 2.2], 70.0, 5, legs="monopod")
    assert path.shape == (6, 2)
    failed = np.flatnonzero(np.isnan(path[:, 1]))
    assert failed.size and np.all(np.isnan(path[failed[0]:, 1]))
    one = iterate_apex(E5, 0.95, 70.0, 5, legs="monopod")  # a scalar start: one column less
    assert one.shape == (6,) and np.array_equal(one, path[:, 0], equal_nan=True)


@pytest.mark.parametrize("params, alpha", [(SLIPParams(), 68.0), (RETRACTING, 60.0)])
def test_a_path_passes_through_the_maps_apexes_and_keeps_its_energy(params, alpha):
    """The recorded path is the map's own steps: each step starts at the apex ``iterate_apex``
    gives, the body moves forward without a jump, and the energy (gravity, motion and the
    stance spring) stays the start's along every sample."""
    path = apex_path(E5, 1.25, alpha, 6, params, legs="monopod")
    samples = path.samples
    apexes = iterate_apex(E5, [1.25], alpha, 6, params, legs="monopod")[:, 0]
    assert path.outcomes == [Outcome.RUN] * 6
    starts = samples.groupby("step").first()
    np.testing.assert_allclose(starts.y, apexes[:-1], rtol=0, atol=1e-12)
    assert samples.y.iloc[-1] == pytest.approx(apexes[-1], abs=1e-12)
    assert np.all(np.diff(samples.x) >= 0.0) and np.all(np.diff(samples.t) >= 0.0)
    assert np.max(np.abs(np.diff(samples.x))) < 0.1  # no jump where the steps join
    stance = samples.phase == Phase.SINGLE_STANCE
    length = np.hypot(samples.x - samples.foot, samples.y).where(stance, params.r0)
    energy = (params.m * params.g * samples.y + 0.5 * params.m * (samples.vx**2 + samples.vy**2)
              + 0.5 * params.k * (params.r0 - length) ** 2)
    assert np.max(np.abs(energy - E5)) < 1e-6
    touchdowns = path.events[path.events.kind == EventKind.FLIGHT_TOUCHDOWN]
    lands = apex_step(E5, apexes[:-1], alpha, params, legs="monopod").landing_angle
    np.testing.assert_allclose(touchdowns.landing_angle, lands, rtol=0, atol=1e-12)


def test_a_path_ends_at_the_step_that_fails():
    path = apex_path(E5, 2.2, 70.0, 5, legs="monopod")
    assert path.outcomes[-1] != Outcome.RUN and len(path.outcomes) <= 5
    assert path.samples.step.max() == len(path.outcomes) - 1
    with pytest.raises(ValueError, match="`n_steps` must be a whole number"):
        apex_path(E5, 1.25, 70.0, 0, legs="monopod")


def test_the_bipedal_stance_can_become_a_grounded_run():
    """The other leg, held at 68°, reaches the ground before lift-off of a low run: the
    monopod's stable run at 5 m/s is a grounded run of the bipedal model."""
    stable = apex_fixed_points(E5, 68.0, legs="monopod")[0]
    res = apex_step(E5, stable.height, 68.0, legs="bipedal")
    assert Outcome(int(res.outcome)) == Outcome.GROUNDED_RUN and math.isnan(res.y_next)


@pytest.mark.parametrize("kwargs, message", [
    ({"y_apex": 0.8, "alpha": 60.0}, "at or below the foot's height"),
    ({"y_apex": 2.3}, "potential energy"),
    ({"alpha": 95.0}, "`alpha` must lie in"),
    ({"y_apex": math.nan}, "`y_apex` must be finite"),
    ({"legs": "tripod"}, "`legs` must be one of"),
    ({"params": SLIPParams(retraction_rate=50.0)}, "whose clock starts on S"),
    ({"params": SLIPParams(leg_damping=100.0)}, "loses energy"),
])
def test_bad_input_is_refused_in_one_line(kwargs, message):
    arguments = {"E": E5, "y_apex": 1.0, "alpha": 68.0, **kwargs}
    with pytest.raises(ValueError, match=message) as error:
        apex_step(**arguments)
    assert "\n" not in str(error.value)


def test_foot_height_is_the_legs_reach():
    assert foot_height(30.0, SLIPParams(r0=2.0)) == pytest.approx(1.0)

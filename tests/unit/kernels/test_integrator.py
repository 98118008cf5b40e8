"""The DOP853 integrator and its event location against closed forms."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from slipgait.kernels.codes import TouchdownRule
from slipgait.kernels.dynamics import (GUARD_FORWARD, GUARD_GROUND, GUARD_LIFTOFF_FIRST,
                                       GUARD_TOUCHDOWN, N_GUARDS, Touchdown, guard,
                                       guard_direction, rhs)
from slipgait.kernels.codes import SwingLaw
from slipgait.kernels.model import Model
from slipgait.kernels.integrator import (NO_EVENT, PATH_COLUMNS, RATE_AFTER, RATE_BEFORE,
                                         VALUE_AFTER, VALUE_BEFORE, WORKSPACE_ROWS, PhaseContext,
                                         PhaseRecorder, Tolerances, crossed, dense_coefficients,
                                         dense_state, integrate_phase, may_cross, phase_guards,
                                         rk_step, store_step, touchdown_may_cross)
from slipgait.kernels.recording import no_recorder

M, K, R0, G = 80.0, 20_000.0, 1.0, 9.81
MODEL = Model(M, K, R0, G)
TOL = Tolerances(1e-10, 1e-12, 0.05, 10.0)
OMEGA = math.sqrt(K / M)
R_EQ = R0 - M * G / K


def quiet_phase():
    """The ``PhaseRecorder`` of a single stance phase that records nothing."""
    quiet = no_recorder()
    return PhaseRecorder(False, quiet.samples, quiet.counts, 1, 0.0, math.nan, quiet.clock)


def single_stance(guards, feet, touchdown_height, alpha):
    """The ``PhaseContext`` of single stance on ``feet[0]`` watching ``guards``."""
    return PhaseContext(phase_guards(*guards), feet, 1, MODEL,
                        Touchdown(touchdown_height, alpha, int(TouchdownRule.LOADING)))


@pytest.mark.parametrize("before, after, direction, expected", [
    (-1.0, 1.0, 1, True), (-1.0, 1.0, -1, False), (-1.0, 1.0, 0, True),
    (1.0, -1.0, -1, True), (1.0, -1.0, 1, False), (0.0, 1.0, 1, True), (0.0, -1.0, 1, False),
    (-1.0, -0.5, 0, False), (0.0, 0.0, 0, False),
])
def test_crossed(before, after, direction, expected):
    assert crossed(before, after, direction) == expected


def test_vertical_bounce_lifts_off_at_the_closed_form_time():
    """Body above its foot, moving up: y = R_EQ + A sin(ωt); lift-off where y = r0."""
    v0 = 1.0
    amplitude = v0 / OMEGA
    s = np.array([0.0, R_EQ, 0.0, v0])
    feet = np.array([0.0, math.nan])
    context = single_stance((GUARD_LIFTOFF_FIRST, GUARD_GROUND, GUARD_FORWARD), feet, 2.0,
                            math.radians(80.0))
    index, second, t, _ = integrate_phase(s, 0.0, 1e-3, 10.0, context, TOL, quiet_phase(),
                                          np.empty((WORKSPACE_ROWS, 4)))
    expected = math.asin((R0 - R_EQ) / amplitude) / OMEGA
    assert index == 0 and second == NO_EVENT
    assert t == pytest.approx(expected, abs=1e-10)  # rtol-level: y is known to ~1e-11 m
    assert s[1] == pytest.approx(R0, abs=1e-11)
    assert s[3] == pytest.approx(v0 * math.cos(OMEGA * expected), abs=1e-10)


def test_time_bound_without_event_returns_no_event():
    s = np.array([0.0, R_EQ + 0.001, 0.0, 0.0])
    context = single_stance((GUARD_LIFTOFF_FIRST,), np.array([0.0, math.nan]), 2.0, 1.0)
    index, _, t, _ = integrate_phase(s, 0.0, 1e-3, 0.5, context, TOL, quiet_phase(),
                                     np.empty((WORKSPACE_ROWS, 4)))
    assert index == NO_EVENT and t == pytest.approx(0.5)
    assert s[1] == pytest.approx(R_EQ + 0.001 * math.cos(OMEGA * 0.5), abs=1e-11)


def test_dense_output_matches_a_true_step():
    s = np.array([0.05, 0.95, 1.1, -0.2])
    feet = np.array([0.0, math.nan])
    f = np.empty(4)
    rhs(s, feet, 1, MODEL, f)
    K_ = np.empty((16, 4))
    s_new, stage, probe, direct = (np.empty(4) for _ in range(4))
    h = 0.02
    rk_step(s, f, h, K_, feet, 1, MODEL, s_new)
    F = np.empty((7, 4))
    dense_coefficients(s, s_new, h, K_, feet, 1, MODEL, F, stage)
    dense_state(s, F, 1.0, probe)
    np.testing.assert_allclose(probe, s_new, atol=1e-15)
    dense_state(s, F, 0.37, probe)
    rk_step(s, f, 0.37 * h, np.empty((16, 4)), feet, 1, MODEL, direct)
    np.testing.assert_allclose(probe, direct, atol=1e-11)


HEIGHTS = st.sampled_from([0.9, 0.95, 0.97, 1.0]) | st.floats(0.85, 1.05)
SPEEDS = st.sampled_from([-0.3, 0.0, 0.3]) | st.floats(-1.0, 1.0)


@settings(max_examples=300, deadline=None)
@given(y_before=HEIGHTS, y_after=HEIGHTS, vy_before=SPEEDS, vy_after=SPEEDS,
       alpha=st.floats(1.0, 1.5), t=st.floats(0.0, 0.6),
       law=st.sampled_from(list(SwingLaw)),
       coefficient=st.sampled_from([0.0, 0.0, 1.0, 5.0]) | st.floats(-0.5, 30.0),
       rule=st.sampled_from(list(TouchdownRule)))
def test_touchdown_pre_check_on_a_stored_row_equals_may_cross(y_before, y_after, vy_before,
                                                              vy_after, alpha, t, law,
                                                              coefficient, rule):
    """The replay skips a stored step by ``touchdown_may_cross``; it must decide exactly as
    ``may_cross`` on the guard table of that step would, for a held leg and every law."""
    s, s_new = np.array([0.1, y_before, 1.0, vy_before]), np.array([0.2, y_after, 1.0, vy_after])
    h = 0.01
    path = np.zeros((1, PATH_COLUMNS))
    store_step(path[0], t, h, s, np.zeros(4), s_new)
    guards = np.array([GUARD_TOUCHDOWN])
    table = np.empty((4, 1))
    feet = np.array([0.0, math.nan])
    model = Model(M, K, R0, G, int(law), coefficient)
    touchdown = Touchdown(R0 * math.sin(alpha), alpha, int(rule))
    table[VALUE_BEFORE, 0], table[RATE_BEFORE, 0] = guard(GUARD_TOUCHDOWN, s, t, feet, model,
                                                          touchdown)
    table[VALUE_AFTER, 0], table[RATE_AFTER, 0] = guard(GUARD_TOUCHDOWN, s_new, t + h, feet,
                                                        model, touchdown)
    direction = guard_direction(GUARD_TOUCHDOWN, int(rule))
    assert touchdown_may_cross(path, 0, feet, touchdown, model, direction) == may_cross(
        guards, table, int(rule))


def test_a_phase_with_more_guards_than_the_workspace_holds_is_refused():
    """The guard table has MAX_GUARDS columns and numba does not check bounds: a fifth guard
    must be refused where the phase is declared, not written past the workspace."""
    from slipgait.kernels.integrator import MAX_GUARDS

    assert phase_guards(0, 1, 4, 5).tolist() == [0, 1, 4, 5]
    with pytest.raises(ValueError, match=f"1 to MAX_GUARDS = {MAX_GUARDS} guards.*got 5"):
        phase_guards(0, 1, 2, 3, 4)
    with pytest.raises(ValueError, match="distinct codes"):
        phase_guards(0, 0)
    with pytest.raises(ValueError, match="distinct codes"):
        phase_guards(0, N_GUARDS)
    with pytest.raises(ValueError, match="got 0"):
        phase_guards()


@pytest.mark.parametrize("rule", list(TouchdownRule))
def test_guard_directions_as_documented(rule):
    """The direction table: touchdown either way except under ``falling``; lift-off and
    midstance upward; ground, forward speed and the touchdown in flight downward."""
    from slipgait.kernels import dynamics as d

    touchdown = -1 if rule == TouchdownRule.FALLING else 0
    expected = {d.GUARD_TOUCHDOWN: touchdown, d.GUARD_LIFTOFF_FIRST: 1,
                d.GUARD_LIFTOFF_SECOND: 1, d.GUARD_MIDSTANCE: 1, d.GUARD_GROUND: -1,
                d.GUARD_FORWARD: -1, d.GUARD_FLIGHT_TOUCHDOWN: -1}
    assert len(expected) == d.N_GUARDS
    assert {kind: guard_direction(kind, int(rule)) for kind in expected} == expected

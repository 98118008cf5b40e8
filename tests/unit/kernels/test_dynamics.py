"""Guards and resets of the SLIP, each on both sides and at the crossing."""

import math

import numpy as np
import pytest

from slipgait.kernels.codes import TouchdownRule
from slipgait.kernels.dynamics import (GUARD_LIFTOFF_FIRST, Touchdown,
                                       extends_past_rest_length, flight_touchdown_time, guard,
                                       landing_angle, leg_length_motion, midstance_guard,
                                       rest_length_dip_time, touchdown_at, touchdown_guard,
                                       touchdown_loads, touchdown_reset)
from slipgait.kernels.integrator import COINCIDENCE_S
from slipgait.kernels.codes import SwingLaw
from slipgait.kernels.model import IN_FLIGHT, Model, leg_force

K, R0, G = 20_000.0, 1.0, 9.81
ALPHA = math.radians(70.0)


LOADING = int(TouchdownRule.LOADING)
HELD_MODEL = Model(80.0, K, R0, G)
FEET = np.array([0.0, math.nan])


def _foot_height(y, vy, t, touchdown, model=HELD_MODEL, n_legs=IN_FLIGHT, x=0.1, vx=1.0):
    """``touchdown_guard`` of a body at height y with vertical speed vy."""
    return touchdown_guard(x, y, vx, vy, t, FEET, n_legs, touchdown, model)


def test_touchdown_guard_sign_around_the_height():
    held = touchdown_at(ALPHA, HELD_MODEL, LOADING)
    height = R0 * math.sin(ALPHA)
    assert _foot_height(height + 1e-6, -0.2, 0.3, held) == ((height + 1e-6) - height, -0.2)
    assert _foot_height(height, 0.1, 0.3, held) == (0.0, 0.1)
    assert _foot_height(height - 1e-6, 0.0, 0.3, held)[0] < 0


@pytest.mark.parametrize("t", [0.0, 0.05, 0.2, 0.31])
def test_retracting_touchdown_guard_follows_the_turning_leg(t):
    """With ω > 0 the foot of a leg at angle α + ω·t is at y − r0·sin(α + ω·t); its rate,
    v_y − r0·ω·cos(α + ω·t), is the central difference of the guard along a flight."""
    omega = math.radians(150.0)
    model = Model(80.0, K, R0, G, int(SwingLaw.RETRACT), omega)
    retracting = touchdown_at(ALPHA, model, LOADING)
    state = np.array([0.1, 0.9, 1.0, -0.3])
    assert landing_angle(state, t, FEET, IN_FLIGHT, retracting, model) == ALPHA + omega * t

    def foot_height(time):  # body in flight from y = 0.98 with v_y = 0.4
        y, vy = 0.98 + 0.4 * time - 0.5 * G * time**2, 0.4 - G * time
        return _foot_height(y, vy, time, retracting, model)

    value, rate = foot_height(t)
    y = 0.98 + 0.4 * t - 0.5 * G * t**2
    assert value == pytest.approx(y - R0 * math.sin(ALPHA + omega * t), abs=1e-15)
    dt = 1e-6
    assert rate == pytest.approx((foot_height(t + dt)[0] - foot_height(t - dt)[0]) / (2 * dt),
                                 abs=1e-7)


def test_held_leg_lands_at_its_angle_at_any_time():
    held = Touchdown(R0 * math.sin(ALPHA), ALPHA, LOADING)
    state = np.array([0.1, 0.9, 1.0, -0.3])
    for model in (HELD_MODEL, Model(80.0, K, R0, G, int(SwingLaw.RETRACT), 0.0)):
        for n_legs in (IN_FLIGHT, 1):  # bit for bit: the maps of ω = 0 are today's
            assert landing_angle(state, 0.37, FEET, n_legs, held, model) == ALPHA


@pytest.mark.parametrize("law, coefficient", [(SwingLaw.RETRACT_FROM_APEX, 1.0),
                                               (SwingLaw.FEEDBACK, -0.3)])
@pytest.mark.parametrize("n_legs", [IN_FLIGHT, 1])
@pytest.mark.parametrize("t", [0.0, 0.12, 0.3])
def test_each_moving_law_has_the_rate_of_its_angle(law, coefficient, n_legs, t):
    """The touchdown guard's rate is the time derivative of the foot's height, for the laws
    whose angle follows the state (the apex law turns only in flight, after the apex; the
    feedback law turns with a_y, from the stance leg's force in stance): the central
    difference along the motion, in flight and in single stance on the foot at 0."""
    from slipgait.kernels.dynamics import rhs

    model = Model(80.0, K, R0, G, int(law), coefficient)
    touchdown = touchdown_at(ALPHA, model, LOADING)
    feet = np.array([0.0, math.nan])
    s0 = np.array([0.05, 0.93, 1.1, -0.4])

    f = np.empty(4)
    rhs(s0, feet, 1, model, f)

    def along(tau):  # the state tau [s] after s0: the parabola in flight; in stance the line
        if n_legs == IN_FLIGHT:  # along the state's derivative, whose slope at 0 is exact
            return np.array([s0[0] + s0[2] * tau, s0[1] + s0[3] * tau - 0.5 * G * tau**2,
                             s0[2], s0[3] - G * tau])
        return s0 + f * tau

    def height(time):
        s = along(time - t)
        return touchdown_guard(s[0], s[1], s[2], s[3], time, feet, n_legs, touchdown, model)

    value, rate = height(t)
    dt = 1e-6
    expected = (height(t + dt)[0] - height(t - dt)[0]) / (2 * dt)
    assert rate == pytest.approx(expected, rel=1e-4, abs=1e-6)


def test_touchdown_reset_places_foot_at_rest_length():
    x, y = 0.3, R0 * math.sin(ALPHA)
    foot = touchdown_reset(x, ALPHA, R0)
    assert math.hypot(x - foot, y) == pytest.approx(R0, abs=1e-15)
    assert foot > x


@pytest.mark.parametrize("vx, vy, loads", [(1.0, -0.5, True), (1.0, 0.0, True),
                                           (0.1, 1.0, False)])
def test_touchdown_loads_both_sides(vx, vy, loads):
    assert touchdown_loads(vx, vy, ALPHA) == loads


def test_touchdown_loads_at_the_crossing():
    vx = 1.0
    vy_crossing = vx * math.cos(ALPHA) / math.sin(ALPHA)
    assert touchdown_loads(vx, vy_crossing * (1 - 1e-9), ALPHA)
    assert not touchdown_loads(vx, vy_crossing * (1 + 1e-9), ALPHA)


def _liftoff_guard(y, vy, model=HELD_MODEL):
    return guard(GUARD_LIFTOFF_FIRST, np.array([0.0, y, 0.0, vy]), 0.0, np.array([0.0, np.nan]),
                 model, touchdown_at(ALPHA, model, LOADING))


def test_liftoff_guard_and_force_around_rest_length():
    assert _liftoff_guard(R0 - 1e-6, 0.0)[0] < 0 < _liftoff_guard(R0 + 1e-6, 0.0)[0]
    assert _liftoff_guard(R0, 0.0)[0] == 0
    assert _liftoff_guard(R0, 0.3)[1] == pytest.approx(0.3)  # the rate: the leg extends
    fx, fy = leg_force(0.0, 0.95, 0.0, 0.0, 0.0, HELD_MODEL)
    assert fx == 0.0 and fy == pytest.approx(K * 0.05)
    fx, fy = leg_force(0.1, 0.9, 0.0, 0.0, 0.0, HELD_MODEL)
    assert fx > 0 and fy > 0  # pushes away from the foot


def test_a_damped_leg_pushes_less_while_it_extends_and_lifts_off_where_its_force_is_zero():
    """Force k(r0 − L) − c·L': with the leg extending at 0.5 m/s the damper takes c·0.5 off
    the spring's push; the lift-off guard is −force/k, zero where the force is, and its rate
    is the central difference along the stance."""
    from slipgait.kernels.dynamics import rhs

    damped = Model(80.0, K, R0, G, leg_damping=200.0)
    fx, fy = leg_force(0.0, 0.95, 0.0, 0.5, 0.0, damped)
    assert fx == 0.0 and fy == pytest.approx(K * 0.05 - 200.0 * 0.5)
    y_zero = R0 - 200.0 / K * 0.5  # where k(r0 − L) = c·L'
    assert _liftoff_guard(y_zero, 0.5, damped)[0] == pytest.approx(0.0, abs=1e-15)
    assert _liftoff_guard(y_zero - 1e-6, 0.5, damped)[0] < 0 < _liftoff_guard(y_zero + 1e-6,
                                                                                0.5, damped)[0]
    s0, f = np.array([0.02, 0.97, 0.3, 0.4]), np.empty(4)
    rhs(s0, FEET, 1, damped, f)
    dt = 1e-7
    values = [guard(GUARD_LIFTOFF_FIRST, s0 + f * d, 0.0, FEET, damped,
                    touchdown_at(ALPHA, damped, LOADING))[0] for d in (-dt, dt)]
    rate = guard(GUARD_LIFTOFF_FIRST, s0, 0.0, FEET, damped, touchdown_at(ALPHA, damped,
                                                                          LOADING))[1]
    assert rate == pytest.approx((values[1] - values[0]) / (2 * dt), rel=1e-5)


def test_midstance_guard_sign():
    assert midstance_guard(-0.1, 0.0) < 0 == midstance_guard(0.0, 0.0) < midstance_guard(0.1, 0.0)


def test_flight_touchdown_time_closed_form():
    y, vy, height = 0.95, 0.4, 0.93
    t = flight_touchdown_time(y, vy, height, G)
    assert y + vy * t - 0.5 * G * t * t == pytest.approx(height, abs=1e-15)
    assert vy - G * t < 0  # descending
    assert flight_touchdown_time(0.9, 0.1, 0.95, G) == -1.0  # apex below the height
    assert flight_touchdown_time(0.9, -0.1, 0.95, G) == -1.0  # below and falling


def test_leg_length_motion_and_dip_time():
    # Foot right below the body, falling at 1 m/s: shortening, and it keeps shortening.
    s = np.array([0.0, R0, 1.0, -1.0])
    rate, curvature = leg_length_motion(s, np.array([1.0, -1.0, 0.0, -G]), 0.0)
    assert rate == pytest.approx(-1.0) and curvature == pytest.approx(1.0 / R0 - G)
    assert rest_length_dip_time(rate, curvature) == math.inf
    # Rising: lengthening, no dip.
    s = np.array([0.0, R0, 1.0, 0.5])
    assert rest_length_dip_time(*leg_length_motion(s, np.array([1.0, 0.5, 0.0, -G]), 0.0)) \
        == math.inf
    # Foot far ahead, fast forward motion over it: the leg shortens then lengthens again.
    s = np.array([-0.3, math.sqrt(R0**2 - 0.09), 5.0, 0.0])
    dip = rest_length_dip_time(*leg_length_motion(s, np.array([5.0, 0.0, 0.0, -G]), 0.0))
    assert 0 < dip < math.inf


@pytest.mark.parametrize("excess, rate, curvature, extends", [
    (0.0, 0.5, -G, True),         # at rest length, lengthening
    (1e-12, 0.5, -G, True),       # a rounding error longer, lengthening
    (0.0, 0.0, -G, False),        # L' = 0 and L'' < 0: on S at r0 with v_y = 0, v_x² < g·r0
    (0.0, 0.0, 5.0, True),        # L' = 0 and L'' > 0: v_x² > g·r0
    (-1e-9, 0.0, -G, False),      # just shorter, at rest: never reaches r0
    (-1e-9, 1e-6, -G, False),     # just shorter, lengthening too slowly to get there at once
    (-1e-12, 0.5, -G, True),      # a rounding error shorter, lengthening: at once
    (1e-12, -0.5, -G, False),     # just touched down, a rounding error long, shortening
])
def test_extends_past_rest_length(excess, rate, curvature, extends):
    assert extends_past_rest_length(excess, rate, curvature, COINCIDENCE_S) is extends

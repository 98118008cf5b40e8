"""Equations of motion of the bipedal SLIP and its guards and resets (numba, SI units, radians).

Cartesian state ``s = (x, y, vx, vy)`` of the body [m, m, m/s, m/s]; feet are points on the
ground (y = 0) at horizontal positions ``feet[i]`` [m]. ``model`` is a ``model.Model`` record,
whose laws (the swing leg's angle, the stance leg's force) are ``model.py``'s.
Nothing here knows of phases' order, outcomes or recording: that is ``stepmap.py``.

Adding a guard (an event that can end a phase):

1. give it a code ``GUARD_...`` below (the next free integer);
2. return its value, which crosses zero at the event, and its time derivative in ``guard``
   (nan if its extrema need not be tracked);
3. add its column to ``GUARD_DIRECTIONS`` (which crossing fires it, under each touchdown rule)
   and say in ``guard_accepts`` whether a located crossing is a real event (most are);
4. watch it in a phase: add its code to that phase's ``integrator.phase_guards`` in
   ``stepmap.py`` (which refuses more than ``integrator.MAX_GUARDS``) and handle its index where
   the phase's function maps the guard that fired to what happens next;
5. test it against the independent integrator (``tests/reference``).
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from .codes import TouchdownRule
from .model import IN_FLIGHT, acceleration, swing_leg_angle, swing_leg_moves

STATE_SIZE = 4
VERTICAL = 0.5 * math.pi
"""The largest landing angle of a swing leg [rad]: a leg turned past the vertical would land
behind the body, so it never lands (``lands_past_vertical``)."""
LOADING = int(TouchdownRule.LOADING)
FALLING = int(TouchdownRule.FALLING)


class Touchdown(NamedTuple):
    """How the swing leg lands in this step, as the kernels take it (numba types it as a tuple
    of two floats and an integer; build it with ``touchdown_at``)."""

    height: float
    """Body height at which the swing leg, at rest length and angle ``alpha``, reaches the
    ground: ``r0·sin α`` [m] (where a held leg lands)."""
    alpha: float
    """Angle of attack from the horizontal chosen on S [rad], from which the swing-leg law
    moves the leg (``model.swing_leg_angle``; nan while it is not yet chosen)."""
    rule: int
    """``TouchdownRule`` code."""


@njit(cache=True, inline="always")
def touchdown_at(alpha, model, rule):
    """The ``Touchdown`` record of a leg of rest length ``model.r0`` chosen at ``alpha`` [rad]
    on S, under touchdown rule ``rule``."""
    return Touchdown(model.r0 * math.sin(alpha), alpha, rule)


@njit(cache=True, inline="always")
def landing_angle(s, t, feet, n_legs, touchdown, model):
    """Angle of the swing leg from the horizontal [rad] at state ``s`` and time ``t`` [s] of
    the step, in stance on ``feet[:n_legs]`` (``model.IN_FLIGHT``: none), by the swing-leg law
    (``model.swing_leg_angle``)."""
    return swing_leg_angle(touchdown.alpha, t, s[0], s[1], s[2], s[3], feet, n_legs, model)[0]


@njit(cache=True, inline="always")
def lands_past_vertical(angle):
    """Whether a swing leg at ``angle`` [rad] from the horizontal is turned past the vertical
    (``VERTICAL``): its foot would be behind the body, so it fails the step instead of
    landing. A held leg never is (α ≤ 90°); a retracting one is once α + ω·t > 90°, and the
    bound keeps it from landing after a full turn, where sin α(t) comes round again."""
    return angle > VERTICAL


@njit(cache=True)
def rhs(s, feet, n_legs, model, out):
    """Time derivative of the state in stance on the first ``n_legs`` feet (1 or 2).

    ``out`` receives ``(vx, vy, ax, ay)`` [m/s, m/s, m/s², m/s²].
    """
    ax, ay = acceleration(s[0], s[1], s[2], s[3], feet, n_legs, model)
    out[0] = s[2]
    out[1] = s[3]
    out[2] = ax
    out[3] = ay


@njit(cache=True, inline="always")
def touchdown_guard(x, y, vx, vy, t, feet, n_legs, touchdown, model):
    """Height of the swing leg's foot above the ground [m] with the body at ``(x, y)`` moving
    at ``(vx, vy)`` at time ``t`` [s] of the step, in stance on ``feet[:n_legs]``
    (``model.IN_FLIGHT``: none), and its rate [m/s]; zero when the swing leg reaches the ground.

    The swing leg of rest length r0 at angle α(t) from the horizontal (``swing_leg_angle``)
    reaches down to ``y − r0·sin α(t)``, so its rate is ``v_y − r0·α'(t)·cos α(t)``. A held leg
    (``swing_leg_moves`` false) has the stored ``touchdown.height`` and the rate ``v_y``,
    computed without the trigonometry (the guard is evaluated several times per integration
    step).
    """
    if not swing_leg_moves(model):
        return y - touchdown.height, vy
    angle, rate = swing_leg_angle(touchdown.alpha, t, x, y, vx, vy, feet, n_legs, model)
    return y - model.r0 * math.sin(angle), vy - model.r0 * rate * math.cos(angle)


@njit(cache=True)
def touchdown_loads(vx, vy, alpha):
    """Whether a leg touching down at angle ``alpha`` [rad] is compressed by the motion.

    At touchdown the foot sits at ``(x + r0 cos α, 0)`` and the leg has length r0; its rate of
    change is ``dL/dt = −vx·cos α + vy·sin α``. The leg loads (can push) only if that is negative.
    """
    return -vx * math.cos(alpha) + vy * math.sin(alpha) < 0.0


@njit(cache=True)
def touchdown_reset(x, alpha, r0):
    """Position of the new foot [m]: ahead of the body by ``r0·cos α``."""
    return x + r0 * math.cos(alpha)


@njit(cache=True)
def leg_length_motion(s, f, foot):
    """First and second time derivatives of the length of the leg on ``foot``.

    ``L' = ((x − foot)·v_x + y·v_y)/L`` and ``L'' = (|v|² + (x − foot)·a_x + y·a_y − L'²)/L``,
    with ``f = (vx, vy, ax, ay)`` the time derivative of the state ``s``. Returns
    ``(L', L'')`` [m/s, m/s²].
    """
    dx, y, vx, vy = s[0] - foot, s[1], s[2], s[3]
    length = math.sqrt(dx * dx + y * y)
    rate = (dx * vx + y * vy) / length
    curvature = (vx * vx + vy * vy + dx * f[2] + y * f[3] - rate * rate) / length
    return rate, curvature


@njit(cache=True)
def extends_past_rest_length(excess, rate, curvature, duration):
    """Whether a leg near rest length is longer than r0 and extending ``duration`` [s] from now.

    ``excess = L − r0`` [m] with ``L'`` and ``L''`` of ``leg_length_motion``, on the leg's
    second-order Taylor model ``excess + L'·τ + L''·τ²/2``. A leg at rest length at the start
    of a phase (just touched down, or on S with r = r0) is decided by its motion, not by the
    sign of ``L'`` alone: at ``L' = 0`` it lifts off only if ``L'' > 0`` (on S with v_y = 0 that
    is v_x² > g·r0), and a leg shorter than r0 by a rounding error lifts off at once only if
    its motion really takes it past r0 within ``duration``.
    """
    later = excess + duration * (rate + 0.5 * curvature * duration)
    return later >= 0.0 and rate + curvature * duration > 0.0


@njit(cache=True)
def rest_length_dip_time(rate, curvature):
    """How long a leg at rest length and shortening stays shorter than r0 [s].

    With ``L' < 0`` and ``L'' > 0`` (``leg_length_motion``) the leg comes back to r0 after about
    ``τ = −2L'/L''`` (a parabola); a short dip can hide inside one integration step whose ends
    both have L ≥ r0, so the integrator keeps its first step below τ. Returns +inf when the leg
    is not shortening or keeps shortening.
    """
    if rate >= 0.0 or curvature <= 0.0:
        return math.inf
    return -2.0 * rate / curvature


@njit(cache=True, inline="always")
def midstance_guard(x, foot):
    """Zero when the body is vertically above the stance foot: the section S [m]."""
    return x - foot


@njit(cache=True)
def flight_touchdown_time(y, vy, touchdown_height, g):
    """Time of ballistic flight until the body descends to ``touchdown_height`` [s].

    Solves ``y + vy·t − g·t²/2 = touchdown_height`` for its later root; returns −1 when the
    body never comes down to that height from above (its apex is below it, or it starts below
    it moving down).
    """
    discriminant = vy * vy + 2.0 * g * (y - touchdown_height)
    if discriminant < 0.0:
        return -1.0
    t = (vy + math.sqrt(discriminant)) / g
    if t < 0.0:
        return -1.0
    return t


# Guards as data: each phase of a step watches four guards, named by these codes, so that one
# integrator serves every phase (see the guard arrays of ``stepmap``, e.g. TO_TOUCHDOWN_GUARDS).
GUARD_TOUCHDOWN = 0
"""Swing leg reaches the ground: ``touchdown_guard``."""
GUARD_LIFTOFF_FIRST = 1
"""Leg on ``feet[0]`` reaches rest length while extending: leg length − r0 crosses upward."""
GUARD_LIFTOFF_SECOND = 2
"""Leg on ``feet[1]`` reaches rest length while extending: leg length − r0 crosses upward."""
GUARD_MIDSTANCE = 3
"""Body above ``feet[0]``: ``midstance_guard``."""
GUARD_GROUND = 4
"""Body reaches the ground: y = 0 while descending."""
GUARD_FORWARD = 5
"""Forward speed reaches zero while decreasing."""
GUARD_FLIGHT_TOUCHDOWN = 6
"""Swing leg reaches the ground from above, in flight: ``touchdown_guard`` crossing downward
under every rule (a moving swing leg only, ``swing_leg_moves``: a held leg's flight is solved
in closed form, ``flight_touchdown_time``)."""
N_GUARDS = 7
"""Number of guard codes (``GUARD_TOUCHDOWN`` … ``GUARD_FLIGHT_TOUCHDOWN``)."""

GUARD_DIRECTIONS = np.array([
    # touchdown, lift-off first, lift-off second, midstance, ground, forward, flight touchdown
    [0, 1, 1, 1, -1, -1, -1],  # TouchdownRule.LOADING
    [0, 1, 1, 1, -1, -1, -1],  # TouchdownRule.FIRST_CROSSING
    [-1, 1, 1, 1, -1, -1, -1],  # TouchdownRule.FALLING: touchdown only while descending
], dtype=np.int64)
"""Crossing direction that fires each guard, indexed ``[rule code, guard code]``: +1 upward,
−1 downward, 0 either way."""
if GUARD_DIRECTIONS.shape != (len(TouchdownRule), N_GUARDS):
    raise ValueError(f"GUARD_DIRECTIONS must have one row per touchdown rule and one column "
                     f"per guard code, {(len(TouchdownRule), N_GUARDS)}, not "
                     f"{GUARD_DIRECTIONS.shape}.")


@njit(cache=True, inline="always")
def guard(kind, s, t, feet, model, touchdown):
    """Value of guard ``kind`` at state ``s`` and time ``t`` [s] of the step [m or m/s], and its
    time derivative.

    The guard fires where its value crosses zero. The derivative [m/s] serves to find an
    extremum inside a step, where a guard may cross zero and come back; it is nan for the
    speed guard, whose extrema are not tracked. Only the touchdown guards depend on ``t``
    and on ``touchdown`` (a ``Touchdown``), through the swing-leg law.
    """
    if kind == GUARD_TOUCHDOWN:  # from single stance on feet[0]
        return touchdown_guard(s[0], s[1], s[2], s[3], t, feet, 1, touchdown, model)
    if kind == GUARD_GROUND:
        return s[1], s[3]
    if kind == GUARD_MIDSTANCE:
        return midstance_guard(s[0], feet[0]), s[2]
    if kind == GUARD_FORWARD:
        return s[2], math.nan
    if kind == GUARD_FLIGHT_TOUCHDOWN:  # last: watched only in a moving swing leg's flight
        return touchdown_guard(s[0], s[1], s[2], s[3], t, feet, IN_FLIGHT, touchdown, model)
    return liftoff_guard(s, guard_foot(kind, feet), feet, model)


@njit(cache=True, inline="always")
def liftoff_guard(s, foot, feet, model):
    """The lift-off guard of the leg on ``foot`` and its rate: where the leg's force
    (``model.leg_force``) reaches zero while it extends. Without damping that is
    ``L − r0`` [m] with rate ``L'``; with damping c it is ``−force/k = L − r0 + (c/k)·L'``, whose
    rate ``L' + (c/k)·L''`` takes the acceleration in stance on every foot of ``feet`` in
    stance (the second is nan in single stance)."""
    dx = s[0] - foot
    length = math.sqrt(dx * dx + s[1] * s[1])
    rate = (dx * s[2] + s[1] * s[3]) / length
    if model.leg_damping == 0.0:
        return length - model.r0, rate
    n_legs = 1 if math.isnan(feet[1]) else 2
    ax, ay = acceleration(s[0], s[1], s[2], s[3], feet, n_legs, model)
    curvature = (s[2] * s[2] + s[3] * s[3] + dx * ax + s[1] * ay - rate * rate) / length
    ratio = model.leg_damping / model.k
    return length - model.r0 + ratio * rate, rate + ratio * curvature


@njit(cache=True, inline="always")
def guard_foot(kind, feet):
    """Foot of the leg watched by a lift-off guard, or nan for other guards."""
    if kind == GUARD_LIFTOFF_FIRST:
        return feet[0]
    if kind == GUARD_LIFTOFF_SECOND:
        return feet[1]
    return math.nan


@njit(cache=True, inline="always")
def guard_direction(kind, rule):
    """Crossing direction that fires guard ``kind`` under touchdown rule ``rule``: +1 upward,
    −1 downward, 0 either way (``GUARD_DIRECTIONS``)."""
    return GUARD_DIRECTIONS[rule, kind]


@njit(cache=True)
def guard_accepts(kind, s, t, feet, model, touchdown):
    """Whether a located crossing of guard ``kind`` at time ``t`` [s] is a real event.

    A touchdown needs the body ahead of the stance foot; under the ``loading`` rule a crossing
    at which the new leg (at its angle then, ``landing_angle``) would not load leaves the leg
    in swing and is passed over, and under the ``falling`` rule so does one while the body
    rises (a moving swing leg can reach the ground then; a held one cannot). A crossing with
    the leg turned past the vertical (``lands_past_vertical``) is taken under every rule: the
    step ends there and fails (``stepmap.after_first_stance``).
    """
    if kind != GUARD_TOUCHDOWN and kind != GUARD_FLIGHT_TOUCHDOWN:
        return True
    if s[0] <= feet[0]:
        return False
    angle = landing_angle(s, t, feet, 1 if kind == GUARD_TOUCHDOWN else IN_FLIGHT, touchdown,
                          model)
    if lands_past_vertical(angle):
        return True
    if touchdown.rule == LOADING:
        return touchdown_loads(s[2], s[3], angle)
    if touchdown.rule == FALLING:
        return s[3] <= 0.0
    return True

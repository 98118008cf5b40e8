"""An independent step map: the model of docs/model.md written again on scipy ``solve_ivp``.

Shares no code with ``slipgait.kernels``: equations, guards and phase logic are restated here
and integrated by DOP853 at rtol = atol = 1e-12 with terminal events, so that the kernels can be
checked against it.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from slipgait import Outcome, SLIPParams

RTOL = ATOL = 1e-12
"""Tolerances of the reference (docs/numerics.md, 'What the tests check')."""
T_MAX = 10.0
"""Time bound of a step [s], as ``SolverOptions.max_time_s``."""
RESTART_S = 1e-9
"""After passing over a crossing the touchdown rule does not take, integrate this long without
events [s] so the same root is not found again at the restart."""
FLIGHT_MAX_STEP_S = 0.01
"""Largest step of an integrated flight [s]: scipy finds events only where a guard changes sign
between steps, and a flight's steps would otherwise grow to the whole flight."""


MAX_TURN_PER_STEP_DEG = 1.0
"""Largest turn of a retracting swing leg within one step [deg] while its touchdown is
watched: near the vertical the foot's height can dip below the ground and come back within a
few degrees (at 2000 deg/s in 8 ms), which a longer step would pass over unseen."""


def _touchdown_solver(solver, p: SLIPParams):
    """``solver`` with its steps kept short enough (``MAX_TURN_PER_STEP_DEG``) for a
    retracting leg's touchdown to be seen."""
    if p.retraction_rate == 0.0:
        return solver
    turn_step = MAX_TURN_PER_STEP_DEG / p.retraction_rate
    return {**solver, "max_step": min(solver.get("max_step", math.inf), turn_step)}


def _stance_rhs(feet, p: SLIPParams):
    def rhs(_t, s):
        x, y, vx, vy = s
        ax, ay = 0.0, -p.g
        for foot in feet:
            length = math.hypot(x - foot, y)
            if length < p.r0:
                push = p.k * (p.r0 - length) / (p.m * length)
                ax += push * (x - foot)
                ay += push * y
        return [vx, vy, ax, ay]

    return rhs


def _event(fun, direction):
    """A terminal event of ``fun(t, s)`` firing on crossings in ``direction``."""
    def event(t, s):
        return fun(t, s)

    event.terminal = True
    event.direction = direction
    return event


def _integrate(s, feet, events, p, t0, solver):
    """Integrate stance from ``s`` at ``t0``; return (index of the event or None, t, state)."""
    sol = solve_ivp(_stance_rhs(feet, p), (t0, T_MAX), s, events=events, **solver)
    for index, times in enumerate(sol.t_events):
        if len(times):
            return index, times[0], sol.y_events[index][0]
    return None, sol.t[-1], sol.y[:, -1]


def _failure_events():
    """The body reaching the ground, and the forward speed reaching zero."""
    return [_event(lambda t, z: z[1], -1), _event(lambda t, z: z[2], -1)]


def _swing_angle(alpha, p: SLIPParams):
    """The swing leg's angle from the horizontal at time t of the step [rad]."""
    omega = math.radians(p.retraction_rate)
    return lambda t: alpha + omega * t


def _past_vertical(angle):
    """Whether a swing leg at ``angle`` from the horizontal is turned past the vertical: it
    fails the step at such a crossing, whatever the touchdown rule."""
    return angle > math.pi / 2


def _landing_failure(s, angle):
    """The failure of a touchdown with the leg at ``angle`` (None when it lands)."""
    if _past_vertical(angle):
        return Outcome.LANDING_PAST_VERTICAL
    if not _loads(s, angle):
        return Outcome.NO_LOAD_TOUCHDOWN
    return None


def _loads(s, angle):
    """Whether a leg touching down at ``angle`` is compressed by the motion."""
    return s[3] * math.sin(angle) - s[2] * math.cos(angle) < 0


def _until_touchdown(s, t, feet, others, angle, direction, p, solver):
    """Integrate until the swing leg, at ``angle(t)``, reaches the ground in ``direction`` and
    the touchdown rule takes the crossing, or another event of ``others`` fires.

    Returns (index: 0 the touchdown, 1 + i event i of ``others``, None the time bound; t; s).
    """
    solver = _touchdown_solver(solver, p)
    while True:
        touchdown = _event(lambda t, z: z[1] - p.r0 * math.sin(angle(t)), direction)
        index, t, s = _integrate(s, feet, [touchdown, *others], p, t, solver)
        if index != 0:
            return index, t, s
        passed_over = not _past_vertical(angle(t)) and (
            (p.touchdown_rule == "loading" and not _loads(s, angle(t)))
            or (p.touchdown_rule == "falling" and s[3] > 0))
        if not passed_over:
            return index, t, s
        sol = solve_ivp(_stance_rhs(feet, p), (t, t + RESTART_S), s, **solver)
        s, t = sol.y[:, -1], t + RESTART_S


def _flight(s, t, alpha, angle, p, solver):
    """Flight from lift-off to touchdown: (fell, t, s). A held leg lands where the parabola
    meets r0·sin α (closed form); a retracting one where the integrated flight meets
    r0·sin α(t), from above."""
    if p.retraction_rate == 0.0:
        height = p.r0 * math.sin(alpha)
        discriminant = s[3] ** 2 + 2 * p.g * (s[1] - height)
        t_flight = (s[3] + math.sqrt(discriminant)) / p.g if discriminant >= 0 else -1.0
        if t_flight < 0:
            return True, t, s
        s = np.array([s[0] + s[2] * t_flight, height, s[2], s[3] - p.g * t_flight])
        return False, t + t_flight, s
    ground = _event(lambda t, z: z[1], -1)
    index, t, s = _until_touchdown(s, t, [], [ground], angle, -1,
                                   p, {**solver, "max_step": FLIGHT_MAX_STEP_S})
    return index != 0, t, s


def reference_step(E: float, r: float, vy: float, alpha_deg: float, p: SLIPParams,
                   method: str = "DOP853", rtol: float = RTOL, atol: float = ATOL):
    """Reference P_alpha: return (Outcome, r_next, vy_next).

    ``method``, ``rtol`` and ``atol`` go to ``solve_ivp`` (the benchmarks vary them).
    """
    solver = {"method": method, "rtol": rtol, "atol": atol}
    alpha = math.radians(alpha_deg)
    angle = _swing_angle(alpha, p)
    vx = math.sqrt(2.0 / p.m * (E - 0.5 * p.k * (p.r0 - r) ** 2 - p.m * p.g * r) - vy**2)
    if vx <= 0.0:  # the leg is vertical and stays so: no step can move forward
        return Outcome.BACKWARDS, math.nan, math.nan
    s, t = np.array([0.0, r, vx, vy]), 0.0
    # Phase 1: single stance on the foot at x = 0.
    liftoff = _event(lambda t, z: math.hypot(z[0], z[1]) - p.r0, 1)
    index, t, s = _until_touchdown(s, t, [0.0], [liftoff, *_failure_events()], angle,
                                   -1 if p.touchdown_rule == "falling" else 0, p, solver)
    if index is None:
        return Outcome.TIMEOUT, math.nan, math.nan
    if index >= 2:
        return (Outcome.FALL if index == 2 else Outcome.BACKWARDS), math.nan, math.nan
    if index == 0:
        failure = _landing_failure(s, angle(t))
        if failure is not None:
            return failure, math.nan, math.nan
        gait = Outcome.WALK if s[3] < 0 else Outcome.GROUNDED_RUN
        front = s[0] + p.r0 * math.cos(angle(t))
        rear_off = _event(lambda t, z: math.hypot(z[0], z[1]) - p.r0, 1)
        front_off = _event(lambda t, z: math.hypot(z[0] - front, z[1]) - p.r0, 1)
        index, t, s = _integrate(s, [0.0, front], [rear_off, front_off, *_failure_events()], p,
                                 t, solver)
        if index != 0:
            failure = {None: Outcome.TIMEOUT, 1: Outcome.FRONT_LIFTOFF, 2: Outcome.FALL,
                       3: Outcome.BACKWARDS}[index]
            return failure, math.nan, math.nan
    else:
        gait = Outcome.RUN
        fell, t, s = _flight(s, t, alpha, angle, p, solver)
        if fell:
            return Outcome.FALL, math.nan, math.nan
        failure = _landing_failure(s, angle(t))
        if failure is not None:
            return failure, math.nan, math.nan
        front = s[0] + p.r0 * math.cos(angle(t))
    midstance = _event(lambda t, z: z[0] - front, 1)
    liftoff = _event(lambda t, z: math.hypot(z[0] - front, z[1]) - p.r0, 1)
    index, t, s = _integrate(s, [front], [midstance, liftoff, *_failure_events()], p, t, solver)
    if index != 0:
        failure = {None: Outcome.TIMEOUT, 1: Outcome.LIFTOFF_BEFORE_MIDSTANCE, 2: Outcome.FALL,
                   3: Outcome.BACKWARDS}[index]
        return failure, math.nan, math.nan
    return gait, s[1], s[3]

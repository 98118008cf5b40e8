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
"""After passing over a non-loading crossing, integrate this long without events [s] so the
same root is not found again at the restart."""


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
    def event(t, s):
        return fun(s)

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
    return [_event(lambda z: z[1], -1), _event(lambda z: z[2], -1)]


def reference_step(E: float, r: float, vy: float, alpha_deg: float, p: SLIPParams,
                   method: str = "DOP853", rtol: float = RTOL, atol: float = ATOL):
    """Reference P_alpha: return (Outcome, r_next, vy_next).

    ``method``, ``rtol`` and ``atol`` go to ``solve_ivp`` (the benchmarks vary them).
    """
    solver = {"method": method, "rtol": rtol, "atol": atol}
    alpha = math.radians(alpha_deg)
    height = p.r0 * math.sin(alpha)
    vx = math.sqrt(2.0 / p.m * (E - 0.5 * p.k * (p.r0 - r) ** 2 - p.m * p.g * r) - vy**2)
    if vx <= 0.0:  # the leg is vertical and stays so: no step can move forward
        return Outcome.BACKWARDS, math.nan, math.nan
    s, t = np.array([0.0, r, vx, vy]), 0.0
    falling_only = p.touchdown_rule == "falling"
    # Phase 1: single stance on the foot at x = 0.
    while True:
        touchdown = _event(lambda z: z[1] - height, -1 if falling_only else 0)
        liftoff = _event(lambda z: math.hypot(z[0], z[1]) - p.r0, 1)
        index, t, s = _integrate(s, [0.0], [touchdown, liftoff, *_failure_events()], p, t, solver)
        if index != 0:
            break
        loads = s[3] * math.sin(alpha) - s[2] * math.cos(alpha) < 0
        if loads or p.touchdown_rule != "loading":
            break
        sol = solve_ivp(_stance_rhs([0.0], p), (t, t + RESTART_S), s, **solver)
        s, t = sol.y[:, -1], t + RESTART_S
    if index is None:
        return Outcome.TIMEOUT, math.nan, math.nan
    if index >= 2:
        return (Outcome.FALL if index == 2 else Outcome.BACKWARDS), math.nan, math.nan
    if index == 0:
        if not loads:
            return Outcome.NO_LOAD_TOUCHDOWN, math.nan, math.nan
        gait = Outcome.WALK if s[3] < 0 else Outcome.GROUNDED_RUN
        front = s[0] + p.r0 * math.cos(alpha)
        rear_off = _event(lambda z: math.hypot(z[0], z[1]) - p.r0, 1)
        front_off = _event(lambda z: math.hypot(z[0] - front, z[1]) - p.r0, 1)
        index, t, s = _integrate(s, [0.0, front], [rear_off, front_off, *_failure_events()], p,
                                 t, solver)
        if index != 0:
            failure = {None: Outcome.TIMEOUT, 1: Outcome.FRONT_LIFTOFF, 2: Outcome.FALL,
                       3: Outcome.BACKWARDS}[index]
            return failure, math.nan, math.nan
    else:
        gait = Outcome.RUN
        discriminant = s[3] ** 2 + 2 * p.g * (s[1] - height)
        t_flight = (s[3] + math.sqrt(discriminant)) / p.g if discriminant >= 0 else -1.0
        if t_flight < 0:
            return Outcome.FALL, math.nan, math.nan
        s = np.array([s[0] + s[2] * t_flight, height, s[2], s[3] - p.g * t_flight])
        t += t_flight
        front = s[0] + p.r0 * math.cos(alpha)
    midstance = _event(lambda z: z[0] - front, 1)
    liftoff = _event(lambda z: math.hypot(z[0] - front, z[1]) - p.r0, 1)
    index, t, s = _integrate(s, [front], [midstance, liftoff, *_failure_events()], p, t, solver)
    if index != 0:
        failure = {None: Outcome.TIMEOUT, 1: Outcome.LIFTOFF_BEFORE_MIDSTANCE, 2: Outcome.FALL,
                   3: Outcome.BACKWARDS}[index]
        return failure, math.nan, math.nan
    return gait, s[1], s[3]

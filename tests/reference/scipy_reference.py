"""An independent step map: the model of docs/model.md written again on scipy ``solve_ivp``.

Shares no code with ``slipgait.kernels``: equations, guards, phase logic and the model's laws
(each swing-leg law of ``SWING_LAWS``, the damped leg) are restated here and integrated by DOP853
at rtol = atol = 1e-12 with terminal events, so that the kernels can be checked against it. The
state carries a fifth component, the energy a damped leg has lost [J]: what its damper
dissipated (c·L'² integrated) and what its spring still held when it lifted off, compressed
(a damped leg lifts off where its force is zero, before rest length; the massless leg's
spring energy goes with it).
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
START_ABOVE_ZERO = 1e-9
"""A lift-off event further above zero than this at the start of a phase fires at once [m]."""
FLIGHT_MAX_STEP_S = 0.01
"""Largest step of an integrated flight [s]: scipy finds events only where a guard changes sign
between steps, and a flight's steps would otherwise grow to the whole flight."""


MAX_TURN_PER_STEP_DEG = 1.0
"""Largest turn of a moving swing leg within one step [deg] while its touchdown is watched:
near the vertical the foot's height can dip below the ground and come back within a few
degrees (at 2000 deg/s in 8 ms), which a longer step would pass over unseen."""
MAX_VERTICAL_ACCELERATION = 50.0
"""Bound of the body's vertical acceleration [m/s²] (5 g) for the step bound of the feedback
law, whose leg turns at c·a_y."""


def swing_angle(alpha, p: SLIPParams):
    """The swing leg's angle from the horizontal [rad] as ``angle(t, z, in_flight)`` at time t
    of the step and state z, by the law of ``p`` (docs/model.md, 'Swing-leg laws'), restated:
    held at α; α + ω·t from S; from the apex of a flight, α + ω·(time since the apex) with the
    apex v_y/g before now in flight (held in stance); α + c·v_y for the feedback law."""
    law = p.swing_law_name
    omega = math.radians(p.retraction_rate)
    gain = math.radians(p.swing_gain)
    if law == "retract":
        return lambda t, z, in_flight: alpha + omega * t
    if law == "retract-from-apex":
        return lambda t, z, in_flight: alpha + (omega * max(0.0, -z[3] / p.g) if in_flight
                                                else 0.0)
    if law == "feedback":
        return lambda t, z, in_flight: alpha + gain * z[3]
    return lambda t, z, in_flight: alpha


def _touchdown_solver(solver, p: SLIPParams):
    """``solver`` with its steps kept short enough (``MAX_TURN_PER_STEP_DEG``) for a moving
    leg's touchdown to be seen."""
    turn_rate = {"held": 0.0, "retract": p.retraction_rate,
                 "retract-from-apex": p.retraction_rate,
                 "feedback": abs(p.swing_gain) * MAX_VERTICAL_ACCELERATION}[p.swing_law_name]
    if turn_rate == 0.0:
        return solver
    turn_step = MAX_TURN_PER_STEP_DEG / turn_rate
    return {**solver, "max_step": min(solver.get("max_step", math.inf), turn_step)}


def _leg_push(x, y, vx, vy, foot, p: SLIPParams):
    """Force of the leg on ``foot`` divided by m·L [1/s²], pushing only: k(r0 − L) − c·L'."""
    length = math.hypot(x - foot, y)
    lengthening = ((x - foot) * vx + y * vy) / length
    force = p.k * (p.r0 - length) - p.leg_damping * lengthening
    return max(force, 0.0) / (p.m * length), lengthening


def _stance_rhs(feet, p: SLIPParams):
    def rhs(_t, s):
        x, y, vx, vy, _ = s
        ax, ay, dissipation = 0.0, -p.g, 0.0
        for foot in feet:
            push, lengthening = _leg_push(x, y, vx, vy, foot, p)
            ax += push * (x - foot)
            ay += push * y
            if push > 0.0:
                dissipation += p.leg_damping * lengthening**2
        return [vx, vy, ax, ay, dissipation]

    return rhs


def _released(s, foot, p: SLIPParams):
    """Energy still in the spring of the leg on ``foot`` as it lifts off [J]: ½k(r0 − L)²
    (0 for an undamped leg, which lifts off at rest length)."""
    return 0.5 * p.k * (p.r0 - math.hypot(s[0] - foot, s[1])) ** 2


def _liftoff(foot, p: SLIPParams):
    """The leg on ``foot`` lifts off where its force k(r0 − L) − c·L' reaches zero while it
    extends: −force/k crossing upward (L − r0 without damping)."""
    def fun(t, z):
        length = math.hypot(z[0] - foot, z[1])
        lengthening = ((z[0] - foot) * z[2] + z[1] * z[3]) / length
        return length - p.r0 + p.leg_damping / p.k * lengthening

    event = _event(fun, 1)
    event.liftoff = True
    return event


def _event(fun, direction):
    """A terminal event of ``fun(t, s)`` firing on crossings in ``direction``."""
    def event(t, s):
        return fun(t, s)

    event.terminal = True
    event.direction = direction
    return event


def _integrate(s, feet, events, p, t0, solver):
    """Integrate stance from ``s`` at ``t0``; return (index of the event or None, t, state).

    A lift-off event that is already above zero at the start fires there: a damped leg whose
    force would pull lifts off at once (a leg only pushes)."""
    for index, event in enumerate(events):
        if getattr(event, "liftoff", False) and event(t0, s) > START_ABOVE_ZERO:
            return index, t0, s
    sol = solve_ivp(_stance_rhs(feet, p), (t0, T_MAX), s, events=events, **solver)
    for index, times in enumerate(sol.t_events):
        if len(times):
            return index, times[0], sol.y_events[index][0]
    return None, sol.t[-1], sol.y[:, -1]


def _failure_events():
    """The body reaching the ground, and the forward speed reaching zero."""
    return [_event(lambda t, z: z[1], -1), _event(lambda t, z: z[2], -1)]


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
    """Integrate until the swing leg, at ``angle(t, z, in_flight)``, reaches the ground in
    ``direction`` and the touchdown rule takes the crossing, or another event of ``others``
    fires (in flight when ``feet`` is empty).

    Returns (index: 0 the touchdown, 1 + i event i of ``others``, None the time bound; t; s).
    """
    solver = _touchdown_solver(solver, p)
    in_flight = not feet
    while True:
        touchdown = _event(lambda t, z: z[1] - p.r0 * math.sin(angle(t, z, in_flight)),
                           direction)
        index, t, s = _integrate(s, feet, [touchdown, *others], p, t, solver)
        if index != 0:
            return index, t, s
        landing = angle(t, s, in_flight)
        passed_over = not _past_vertical(landing) and (
            (p.touchdown_rule == "loading" and not _loads(s, landing))
            or (p.touchdown_rule == "falling" and s[3] > 0))
        if not passed_over:
            return index, t, s
        sol = solve_ivp(_stance_rhs(feet, p), (t, t + RESTART_S), s, **solver)
        s, t = sol.y[:, -1], t + RESTART_S


def _flight(s, t, alpha, angle, p, solver):
    """Flight from lift-off to touchdown: (fell, t, s). A held leg lands where the parabola
    meets r0·sin α (closed form); a moving one where the integrated flight meets
    r0·sin α(t), from above."""
    if p.swing_law_name == "held":
        height = p.r0 * math.sin(alpha)
        discriminant = s[3] ** 2 + 2 * p.g * (s[1] - height)
        t_flight = (s[3] + math.sqrt(discriminant)) / p.g if discriminant >= 0 else -1.0
        if t_flight < 0:
            return True, t, s
        s = np.array([s[0] + s[2] * t_flight, height, s[2], s[3] - p.g * t_flight, s[4]])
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
    return reference_step_energy(E, r, vy, alpha_deg, p, method, rtol, atol)[:3]


def reference_step_energy(E: float, r: float, vy: float, alpha_deg: float, p: SLIPParams,
                          method: str = "DOP853", rtol: float = RTOL, atol: float = ATOL):
    """``reference_step`` with the next forward speed and the energy the damped legs lost
    (dissipated, and left in their springs at lift-off): (Outcome, r_next, vy_next,
    vx_next, lost [J]), nan after a failure."""
    failed = (math.nan,) * 4
    solver = {"method": method, "rtol": rtol, "atol": atol}
    alpha = math.radians(alpha_deg)
    angle = swing_angle(alpha, p)
    vx = math.sqrt(2.0 / p.m * (E - 0.5 * p.k * (p.r0 - r) ** 2 - p.m * p.g * r) - vy**2)
    if vx <= 0.0:  # the leg is vertical and stays so: no step can move forward
        return Outcome.BACKWARDS, *failed
    s, t = np.array([0.0, r, vx, vy, 0.0]), 0.0
    # Phase 1: single stance on the foot at x = 0.
    index, t, s = _until_touchdown(s, t, [0.0], [_liftoff(0.0, p), *_failure_events()], angle,
                                   -1 if p.touchdown_rule == "falling" else 0, p, solver)
    if index is None:
        return Outcome.TIMEOUT, *failed
    if index >= 2:
        return (Outcome.FALL if index == 2 else Outcome.BACKWARDS), *failed
    if index == 0:
        landing = angle(t, s, False)
        failure = _landing_failure(s, landing)
        if failure is not None:
            return failure, *failed
        gait = Outcome.WALK if s[3] < 0 else Outcome.GROUNDED_RUN
        front = s[0] + p.r0 * math.cos(landing)
        index, t, s = _integrate(s, [0.0, front], [_liftoff(0.0, p), _liftoff(front, p),
                                                   *_failure_events()], p, t, solver)
        if index != 0:
            failure = {None: Outcome.TIMEOUT, 1: Outcome.FRONT_LIFTOFF, 2: Outcome.FALL,
                       3: Outcome.BACKWARDS}[index]
            return failure, *failed
        s[4] += _released(s, 0.0, p)
    else:
        gait = Outcome.RUN
        s = s.copy()
        s[4] += _released(s, 0.0, p)
        fell, t, s = _flight(s, t, alpha, angle, p, solver)
        if fell:
            return Outcome.FALL, *failed
        landing = angle(t, s, True)
        failure = _landing_failure(s, landing)
        if failure is not None:
            return failure, *failed
        front = s[0] + p.r0 * math.cos(landing)
    midstance = _event(lambda t, z: z[0] - front, 1)
    index, t, s = _integrate(s, [front], [midstance, _liftoff(front, p), *_failure_events()], p,
                             t, solver)
    if index != 0:
        failure = {None: Outcome.TIMEOUT, 1: Outcome.LIFTOFF_BEFORE_MIDSTANCE, 2: Outcome.FALL,
                   3: Outcome.BACKWARDS}[index]
        return failure, *failed
    return gait, s[1], s[3], s[2], s[4]


def reference_apex_step(E: float, y: float, alpha_deg: float, p: SLIPParams,
                        legs: str = "bipedal", rtol: float = RTOL, atol: float = ATOL):
    """Reference apex map of running, restated from docs/model.md ('The apex map of
    running'): from the apex (0, y) with v_y = 0 and v_x from E, flight until the swing leg
    (at ``alpha_deg`` at the apex, moved by its law) lands, stance on the new foot until it
    lifts off (the bipedal model: to midstance, then with the other leg watched at its angle of
    attack), then the rise to the next apex. Returns (Outcome, y_next, landing angle [deg]),
    nan after a failure."""
    solver = {"method": "DOP853", "rtol": rtol, "atol": atol}
    alpha = math.radians(alpha_deg)
    angle = swing_angle(alpha, p)
    vx = math.sqrt(2.0 * (E - p.m * p.g * y) / p.m)
    fell, t, s = _flight(np.array([0.0, y, vx, 0.0, 0.0]), 0.0, alpha, angle, p, solver)
    if fell:
        return Outcome.FALL, math.nan, math.nan
    landing = angle(t, s, True)
    failure = _landing_failure(s, landing)
    if failure is not None:
        return failure, math.nan, math.nan
    front = s[0] + p.r0 * math.cos(landing)
    failure, s = (_monopod_stance if legs == "monopod" else _bipedal_stance)(
        s, t, front, angle, p, solver)
    if failure is not None:
        return failure, math.nan, math.degrees(landing)
    if s[3] <= 0.0:
        return Outcome.NO_APEX, math.nan, math.degrees(landing)
    return Outcome.RUN, s[1] + s[3] ** 2 / (2.0 * p.g), math.degrees(landing)


def _monopod_stance(s, t, front, angle, p, solver):
    """One leg on ``front`` from touchdown to lift-off: (failure or None, state)."""
    index, t, s = _integrate(s, [front], [_liftoff(front, p), *_failure_events()], p, t, solver)
    return {0: None, None: Outcome.TIMEOUT, 1: Outcome.FALL, 2: Outcome.BACKWARDS}[index], s


def _bipedal_stance(s, t, front, angle, p, solver):
    """The bipedal model's stance on ``front``: to midstance, then on until lift-off unless
    the other leg, at its angle of attack, touches down first (a walk or grounded run)."""
    midstance = _event(lambda t, z: z[0] - front, 1)
    index, t, s = _integrate(s, [front], [midstance, _liftoff(front, p), *_failure_events()], p,
                             t, solver)
    if index != 0:
        return {None: Outcome.TIMEOUT, 1: Outcome.LIFTOFF_BEFORE_MIDSTANCE, 2: Outcome.FALL,
                3: Outcome.BACKWARDS}[index], s
    index, t, s = _until_touchdown(s, t, [front], [_liftoff(front, p), *_failure_events()], angle,
                                   -1 if p.touchdown_rule == "falling" else 0, p, solver)
    if index == 0:
        return (Outcome.WALK if s[3] < 0 else Outcome.GROUNDED_RUN), s
    return {1: None, None: Outcome.TIMEOUT, 2: Outcome.FALL, 3: Outcome.BACKWARDS}[index], s

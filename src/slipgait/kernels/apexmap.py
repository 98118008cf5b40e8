"""The apex map of running (numba): from the apex of one flight to the apex of the next.

The section of Seyfarth, Geyer & Herr (2003) for the spring-mass runner (docs/model.md, 'The
apex map of running'): the body at the top of a flight, (y, v_x) with v_y = 0, falls until the
swing leg touches down, runs through one stance and rises to the next apex. Kernel coordinates:
the step starts at t = 0 with the body at (0, y).

The stance is the bipedal model's or the monopod's (``bipedal``):

- bipedal: on the new foot to midstance (``stepmap.to_midstance``'s guards) and then as the
  first phase of a step from S (``stepmap.TO_TOUCHDOWN_GUARDS``): where the other leg, at its
  angle of attack, reaches the ground before the stance leg lifts off, the step becomes a walk
  or a grounded run, which has no flight apex (outcome WALK or GROUNDED_RUN, no next apex);
- monopod: one stance from touchdown to lift-off with no other leg (their model).

Reuses the S map's flight, landing and phase machinery; only the order of the phases and the
end on the apex are new. A recording step (``Recorder`` with ``record``) writes the samples of
its flight, stance and rise to the next apex (ending on it) and its touchdown and lift-off
events, as a step from S does (``recording.py``), for the paths of ``apex.apex_path``.
"""

import math

import numpy as np
from numba import njit, prange

from .codes import EventKind, Outcome
from .dynamics import (GUARD_FORWARD, GUARD_GROUND, GUARD_LIFTOFF_FIRST, STATE_SIZE,
                       landing_angle, touchdown_at, touchdown_reset)
from .integrator import WORKSPACE_ROWS, PhaseContext, integrate_phase, phase_guards
from .model import IN_FLIGHT
from .recording import Recorder, record_event, record_sample, uniform_times
from .stepmap import (BACKWARDS, FLIGHT, FLIGHT_SAMPLES, GROUNDED_RUN, INITIAL_STEP_S,
                      LIFTOFF_BEFORE_MIDSTANCE, RUN, SINGLE_STANCE, TO_MIDSTANCE_GUARDS,
                      TO_TOUCHDOWN_GUARDS, WALK, _flight_state, _phase_recorder, _placeholders,
                      common_failure, fly, landing_failure, moves_forward)

NO_APEX = int(Outcome.NO_APEX)
EVENT_FLIGHT_TOUCHDOWN = int(EventKind.FLIGHT_TOUCHDOWN)
EVENT_LIFTOFF = int(EventKind.LIFTOFF)
MONOPOD_STANCE_GUARDS = phase_guards(GUARD_LIFTOFF_FIRST, GUARD_GROUND, GUARD_FORWARD)
"""The monopod's stance, touchdown to lift-off: the lift-off ends it as planned; the body
reaching the ground or its forward speed reaching zero fail it."""
Y_NEXT, VX_NEXT, LANDING_ANGLE, DURATION = range(4)
"""Rows of the ``values`` output of ``apex_map_batch``: the next apex height [m], its forward
speed [m/s], the landing angle of the step [rad] and its duration [s]."""


@njit(cache=True)
def apex_map(y, vx, alpha, model, rule, tol, bipedal, recorder):
    """One step of the apex map from the apex (y, v_x) of a flight.

    Parameters
    ----------
    y : float
        Apex height of the body [m].
    vx : float
        Forward speed at the apex [m/s].
    alpha : float
        Angle of the swing leg at the apex from the horizontal [rad] (their α_R), from which
        the swing-leg law moves it.
    model : model.Model
        The model record.
    rule : int
        ``TouchdownRule`` code.
    tol : integrator.Tolerances
        Tolerances, largest integration step [s] and time limit of the step [s].
    bipedal : bool
        The bipedal model's stance (the other leg can touch down) or the monopod's.
    recorder : recording.Recorder
        Where the step records its samples and events, at its clock's times (``record``
        False: nowhere).

    Returns
    -------
    outcome : int
        ``Outcome.RUN`` when the body reaches another apex, else the failure: FALL (no
        touchdown from above, or the ground), BACKWARDS, NO_LOAD_TOUCHDOWN,
        LANDING_PAST_VERTICAL, LIFTOFF_BEFORE_MIDSTANCE (bipedal), WALK or GROUNDED_RUN (the
        other leg touched down: bipedal), NO_APEX or TIMEOUT.
    y_next : float
        The next apex height [m]; nan when the step failed.
    vx_next : float
        The forward speed at the next apex [m/s]; nan when the step failed.
    landing : float
        The landing angle [rad]; nan when the leg did not land.
    duration : float
        Time of the step [s]; when it failed, the time of the failure.
    """
    nan = math.nan
    work = np.empty((WORKSPACE_ROWS + 2, STATE_SIZE))
    s, feet = work[WORKSPACE_ROWS], work[WORKSPACE_ROWS + 1, :2]
    s[0], s[1], s[2], s[3] = 0.0, y, vx, 0.0
    feet[0], feet[1] = -math.inf, nan  # no foot behind the body: every touchdown is ahead
    if recorder.record and recorder.clock[0] == 0.0:
        record_sample(recorder.samples, recorder.counts, 0.0, s, FLIGHT, nan, nan, model)
    if not moves_forward(vx):
        return BACKWARDS, nan, nan, nan, 0.0
    touchdown = touchdown_at(alpha, model, rule)
    failure, t, h = fly(s, 0.0, INITIAL_STEP_S, feet, model, touchdown, tol, recorder, work)
    if failure != 0:
        return failure, nan, nan, nan, t
    landing = landing_angle(s, t, feet, IN_FLIGHT, touchdown, model)
    failure = landing_failure(s, landing)
    if failure != 0:
        return failure, nan, nan, nan, t
    feet[0] = touchdown_reset(s[0], landing, model.r0)
    if recorder.record:
        record_event(recorder.events, recorder.counts, t, EVENT_FLIGHT_TOUCHDOWN, s, landing)
    stance = _phase_recorder(recorder, SINGLE_STANCE, feet[0], nan)
    if bipedal:
        failure, t, h = _bipedal_stance(s, t, h, feet, model, touchdown, tol, stance, work)
    else:
        index, _, t, h = integrate_phase(
            s, t, h, tol.max_time_s, PhaseContext(MONOPOD_STANCE_GUARDS, feet, 1, model,
                                                  touchdown), tol, stance, work)
        failure = 0 if index == 0 else common_failure(index + 1)
    if failure != 0:
        return failure, nan, nan, landing, t
    if recorder.record:
        record_event(recorder.events, recorder.counts, t, EVENT_LIFTOFF, s)
    if s[3] <= 0.0:
        return NO_APEX, nan, nan, landing, t
    rise = s[3] / model.g
    if recorder.record:
        _record_rise(s, t, rise, model, recorder, work[0])
    return RUN, s[1] + 0.5 * s[3] * rise, s[2], landing, t + rise


@njit(cache=True)
def _record_rise(s, t, rise, model, recorder, probe):
    """Record the ballistic rise from the lift-off ``s`` at ``t`` [s] to the apex ``rise`` [s]
    later: at the clock's times before the apex (``FLIGHT_SAMPLES`` even steps on a clock of
    the integrator's nodes), then on the apex itself, where the next step starts."""
    if recorder.clock[0] > 0.0:
        times = uniform_times(recorder.clock, t, t + rise)
    else:
        times = t + rise * np.arange(1, FLIGHT_SAMPLES) / FLIGHT_SAMPLES
    for time in np.append(times[times < t + rise], t + rise):
        _flight_state(s[0], s[1], s[2], s[3], time - t, model.g, probe)
        record_sample(recorder.samples, recorder.counts, time, probe, FLIGHT, math.nan,
                      math.nan, model)


@njit(cache=True)
def _bipedal_stance(s, t, h, feet, model, touchdown, tol, recorder, work):
    """The bipedal model's stance on ``feet[0]`` from touchdown to lift-off: to midstance, then
    on with the other leg watched at its angle of attack (the first phase of a step from S).
    Returns ``(failure, t, h)``: 0 at the lift-off, else the ``Outcome`` code."""
    index, _, t, h = integrate_phase(
        s, t, h, tol.max_time_s, PhaseContext(TO_MIDSTANCE_GUARDS, feet, 1, model, touchdown),
        tol, recorder, work)
    if index == 1:
        return LIFTOFF_BEFORE_MIDSTANCE, t, h
    if index != 0:
        return common_failure(index), t, h
    index, _, t, h = integrate_phase(
        s, t, h, tol.max_time_s, PhaseContext(TO_TOUCHDOWN_GUARDS, feet, 1, model, touchdown),
        tol, recorder, work)
    if index == 0:
        return (WALK if s[3] < 0.0 else GROUNDED_RUN), t, h
    if index == 1:
        return 0, t, h
    return common_failure(index), t, h


@njit(cache=True, parallel=True)
def apex_map_batch(y, vx, alpha, model, rule, tol, bipedal, outcome, values):
    """``apex_map`` over flat arrays of apexes and angles, in parallel over numba threads, into
    ``outcome`` (n,) and ``values`` (4, n) (rows Y_NEXT … DURATION). Each element is computed
    independently, so results do not depend on the number of threads."""
    # Never written when not recording, so the threads may share these placeholders.
    samples, events, counts, clock = _placeholders()
    for i in prange(y.shape[0]):
        quiet = Recorder(False, samples, events, counts, clock)
        code, y1, vx1, landing, duration = apex_map(y[i], vx[i], alpha[i], model, rule, tol,
                                                    bipedal, quiet)
        outcome[i] = code
        values[Y_NEXT, i] = y1
        values[VX_NEXT, i] = vx1
        values[LANDING_ANGLE, i] = landing
        values[DURATION, i] = duration

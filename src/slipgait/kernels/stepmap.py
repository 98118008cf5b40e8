"""The step map P_alpha on the section S, single and batched (numba).

One step (docs/model.md): single stance on foot A from S until the swing leg touches down
(double stance: walking or grounded running) or leg A lifts off (flight: running); then single
stance on the new foot B until the body is above it, which is the next state on S.
Kernel coordinates: the step starts at t = 0 with foot A at x = 0 and the body at (0, r).

Each phase is a function that calls ``integrate_phase`` with a ``PhaseContext`` holding the
phase's guard array (index 0 is the planned end, e.g. TO_TOUCHDOWN_GUARDS) and maps the index
of the guard that fired to the next phase or to a failure ``Outcome``. A step carries how the
swing leg lands as a ``dynamics.Touchdown`` record and what it records as a
``recording.Recorder``. Adding a phase:

1. declare its guards with ``integrator.phase_guards`` (codes of ``dynamics``; a new event is a
   new guard, see the recipe in ``dynamics``), the planned end first and ``common_failure``'s
   guards after it;
2. write its function after ``double_stance``: integrate with the feet in stance, record its
   events (a new ``EventKind`` if it starts or ends in a new way), return a failure code or 0;
3. call it from ``after_first_stance`` or ``to_midstance`` where the step enters it, and give
   every new way of failing its own ``Outcome`` code (add codes, never renumber them);
4. mirror it in the independent reference integrator (``tests/reference/scipy_reference.py``)
   and check the two agree on random states.
"""

import math
from collections import namedtuple

import numpy as np
from numba import njit, prange

from .codes import EventKind, Outcome, Phase
from .dynamics import (
    GUARD_FLIGHT_TOUCHDOWN,
    GUARD_FORWARD,
    GUARD_GROUND,
    GUARD_LIFTOFF_FIRST,
    GUARD_LIFTOFF_SECOND,
    GUARD_MIDSTANCE,
    GUARD_TOUCHDOWN,
    STATE_SIZE,
    flight_touchdown_time,
    landing_angle,
    lands_past_vertical,
    touchdown_at,
    touchdown_loads,
    touchdown_reset,
)
from .model import IN_FLIGHT, swing_leg_moves
from .integrator import (NO_EVENT, PATH_COLUMNS, WORKSPACE_ROWS, PhaseContext, PhaseRecorder,
                         copy_state, integrate_phase, integrate_phase_path, phase_guards,
                         replay_path)
from .recording import (CLOCK_SIZE, EVENT_COLUMNS, SAMPLE_COLUMNS, Recorder, no_recorder,
                        record_event, record_sample, uniform_times)
from .tableau import INTERPOLATOR_POWER

# Each phase watches four guards; index 0 ends the phase as planned, index 1 is the leg lifting
# off, 2 the body reaching the ground, 3 the forward speed reaching zero.
TO_TOUCHDOWN_GUARDS = phase_guards(GUARD_TOUCHDOWN, GUARD_LIFTOFF_FIRST, GUARD_GROUND,
                                   GUARD_FORWARD)
DOUBLE_STANCE_GUARDS = phase_guards(GUARD_LIFTOFF_FIRST, GUARD_LIFTOFF_SECOND, GUARD_GROUND,
                                    GUARD_FORWARD)
TO_MIDSTANCE_GUARDS = phase_guards(GUARD_MIDSTANCE, GUARD_LIFTOFF_FIRST, GUARD_GROUND,
                                   GUARD_FORWARD)
FLIGHT_GUARDS = phase_guards(GUARD_FLIGHT_TOUCHDOWN, GUARD_GROUND)
"""The guards of a flight integrated numerically (a moving swing leg, ``fly``)."""
ANGLE_FREE_GUARDS = TO_TOUCHDOWN_GUARDS[1:]
"""The guards of the first single stance phase that do not depend on the angle of attack (all
but the first, the touchdown)."""

FLIGHT_SAMPLES = 32
"""Samples recorded along an analytic flight phase."""
INITIAL_STEP_S = 1e-3
"""First trial step [s]; the controller adapts it within a few steps."""

WALK = int(Outcome.WALK)
GROUNDED_RUN = int(Outcome.GROUNDED_RUN)
RUN = int(Outcome.RUN)
FALL = int(Outcome.FALL)
BACKWARDS = int(Outcome.BACKWARDS)
NO_LOAD_TOUCHDOWN = int(Outcome.NO_LOAD_TOUCHDOWN)
LANDING_PAST_VERTICAL = int(Outcome.LANDING_PAST_VERTICAL)
FRONT_LIFTOFF = int(Outcome.FRONT_LIFTOFF)
DOUBLE_TO_FLIGHT = int(Outcome.DOUBLE_TO_FLIGHT)
LIFTOFF_BEFORE_MIDSTANCE = int(Outcome.LIFTOFF_BEFORE_MIDSTANCE)
TIMEOUT = int(Outcome.TIMEOUT)
INFEASIBLE = int(Outcome.INFEASIBLE)
FLIGHT = int(Phase.FLIGHT)
SINGLE_STANCE = int(Phase.SINGLE_STANCE)
DOUBLE_STANCE = int(Phase.DOUBLE_STANCE)
EVENT_MIDSTANCE = int(EventKind.MIDSTANCE)
EVENT_TOUCHDOWN = int(EventKind.TOUCHDOWN)
EVENT_LIFTOFF = int(EventKind.LIFTOFF)
EVENT_FLIGHT_TOUCHDOWN = int(EventKind.FLIGHT_TOUCHDOWN)
EVENT_REAR_LIFTOFF = int(EventKind.REAR_LIFTOFF)
EVENT_FAILURE = int(EventKind.FAILURE)

R_NEXT, VY_NEXT, VX_NEXT, DURATION = range(4)
"""Rows of the ``values`` output of the batched step maps: the next state on S [m, m/s, m/s]
and the step's duration [s], as ``step_map`` returns them (its outcome goes to ``outcome``).
Outputs travel as two plain arrays, not a named tuple of arrays: numba's parallel loops do not
take named tuples holding arrays (numba issues 4846 and 5872)."""


@njit(cache=True)
def common_failure(index):
    """Outcome of a phase that ended on guard ``index`` other than 0 and 1."""
    if index == 2:
        return FALL
    if index == 3:
        return BACKWARDS
    return TIMEOUT


@njit(cache=True)
def fly(s, t, h, feet, model, touchdown, tol, recorder, work):
    """Advance ``s`` through ballistic flight from lift-off at ``t`` [s] to touchdown.

    Returns ``(failure, t, h)``: ``failure`` 0 with ``s`` the state at touchdown at time ``t``,
    or FALL (the swing leg never reaches the ground from above: ``s`` and ``t`` stay those of
    the lift-off) or TIMEOUT. A leg held at its angle lands where the parabola meets
    ``r0·sin α`` (``flight_touchdown_time``); a moving one (``model.swing_leg_moves``) is
    integrated (``fly_moving_leg``).
    """
    if swing_leg_moves(model):
        return fly_moving_leg(s, t, h, feet, model, touchdown, tol, recorder, work)
    g = model.g
    record, samples, counts, clock = (recorder.record, recorder.samples, recorder.counts,
                                      recorder.clock)
    probe = work[0]
    duration = flight_touchdown_time(s[1], s[3], touchdown.height, g)
    if duration < 0.0:
        return FALL, t, h
    x0, y0, vy0 = s[0], s[1], s[3]
    if record and clock[0] > 0.0:
        for time in uniform_times(clock, t, t + duration):
            _flight_state(x0, y0, s[2], vy0, time - t, g, probe)
            record_sample(samples, counts, time, probe, FLIGHT, math.nan, math.nan, model)
    elif record:
        for i in range(1, FLIGHT_SAMPLES + 1):
            tau = duration * i / FLIGHT_SAMPLES
            _flight_state(x0, y0, s[2], vy0, tau, g, probe)
            record_sample(samples, counts, t + tau, probe, FLIGHT, math.nan, math.nan, model)
    _flight_state(x0, y0, s[2], vy0, duration, g, probe)
    copy_state(s, probe)
    return 0, t + duration, h


@njit(cache=True)
def fly_moving_leg(s, t, h, feet, model, touchdown, tol, recorder, work):
    """``fly`` for a moving swing leg: the foot's height ``y − r0·sin α(t)`` has no
    closed-form zero, so flight (no leg in stance) is integrated by ``integrate_phase`` with
    the flight touchdown and the ground as guards. Its stages are exact on the parabola (the
    error estimate vanishes, so the steps grow to ``max_step_s``), and the touchdown is
    located on the dense output as every other event."""
    x0, y0, vx0, vy0 = s[0], s[1], s[2], s[3]
    index, _, t_end, h = integrate_phase(
        s, t, h, tol.max_time_s, PhaseContext(FLIGHT_GUARDS, feet, IN_FLIGHT, model, touchdown),
        tol,
        _phase_recorder(recorder, FLIGHT, math.nan, math.nan), work)
    if index == 0:
        return 0, t_end, h
    s[0], s[1], s[2], s[3] = x0, y0, vx0, vy0  # a failure is reported at the lift-off
    return (FALL if index == 1 else TIMEOUT), t, h


@njit(cache=True, inline="always")
def _flight_state(x0, y0, vx, vy0, tau, g, out):
    """Ballistic state ``tau`` [s] after (x0, y0) with speed (vx, vy0)."""
    out[0] = x0 + vx * tau
    out[1] = y0 + vy0 * tau - 0.5 * g * tau * tau
    out[2] = vx
    out[3] = vy0 - g * tau


@njit(cache=True)
def step_map(r, vy, vx, alpha, model, rule, tol, recorder):
    """One step of P_alpha from the state (r, vy, vx) on S.

    Parameters
    ----------
    r : float
        Leg length on S [m].
    vy : float
        Vertical speed on S [m/s].
    vx : float
        Forward speed on S [m/s].
    alpha : float
        Angle of attack from the horizontal [rad].
    model : model.Model
        Mass [kg], leg stiffness [N/m], rest length [m], gravity [m/s²] and the laws of the
        swing leg and the stance legs.
    rule : int
        ``TouchdownRule`` code.
    tol : integrator.Tolerances
        Tolerances, largest integration step [s] and time limit of the step [s].
    recorder : recording.Recorder
        Whether and where to append samples and events (``clock`` chooses the sample times);
        ``recording.no_recorder()`` for none.

    Returns
    -------
    outcome : int
        ``Outcome`` code.
    r_next : float
        Next leg length on S [m]; nan when the step failed.
    vy_next : float
        Next vertical speed on S [m/s]; nan when the step failed.
    vx_next : float
        Next forward speed on S [m/s]; nan when the step failed.
    duration : float
        Time of the step [s]; when it failed, the time of the failure (of the lift-off for a
        flight that never comes down).
    """
    work = np.empty((WORKSPACE_ROWS + 2, STATE_SIZE))
    s, feet = work[WORKSPACE_ROWS], work[WORKSPACE_ROWS + 1, :2]
    start_on_section(s, feet, r, vy, vx)
    if recorder.record:
        record_event(recorder.events, recorder.counts, 0.0, EVENT_MIDSTANCE, s)
        if recorder.clock[0] == 0.0:
            record_sample(recorder.samples, recorder.counts, 0.0, s, SINGLE_STANCE, 0.0,
                          math.nan, model)
    if not moves_forward(vx):
        return finish(BACKWARDS, s, 0.0, recorder)
    touchdown = touchdown_at(alpha, model, rule)
    index, _, t, h = integrate_phase(s, 0.0, INITIAL_STEP_S, tol.max_time_s,
                                     PhaseContext(TO_TOUCHDOWN_GUARDS, feet, 1, model, touchdown),
                                     tol, _phase_recorder(recorder, SINGLE_STANCE, 0.0, math.nan),
                                     work)
    return after_first_stance(index, s, t, h, feet, model, touchdown, tol, recorder, work)


@njit(cache=True, inline="always")
def _phase_recorder(recorder, phase, start_foot, new_foot):
    """The ``PhaseRecorder`` of a phase with code ``phase`` and these recorded feet [m]."""
    return PhaseRecorder(recorder.record, recorder.samples, recorder.counts, phase, start_foot,
                         new_foot, recorder.clock)


@njit(cache=True, inline="always")
def moves_forward(vx):
    """Whether a step from S with forward speed ``vx`` [m/s] can start at all.

    At v_x = 0 (the ends of the feasible range of r) the leg is vertical and stays so: the
    body bounces in place for ever and the forward-speed guard, already at zero, never
    crosses it. Such a state goes BACKWARDS at t = 0 instead of integrating to the time limit.
    """
    return vx > 0.0


@njit(cache=True)
def start_on_section(s, feet, r, vy, vx):
    """Kernel coordinates at the start of a step: body at (0, r), foot A at x = 0."""
    s[0], s[1], s[2], s[3] = 0.0, r, vx, vy
    feet[0], feet[1] = 0.0, math.nan


@njit(cache=True)
def after_first_stance(index, s, t, h, feet, model, touchdown, tol, recorder, work):
    """The rest of a step, from the end of the first single stance phase.

    ``index`` is the guard of TO_TOUCHDOWN_GUARDS that ended that phase (NO_EVENT: time
    bound), ``s`` the state then, at time ``t`` [s] with next step size ``h`` [s]; the swing leg
    lands as ``touchdown`` (a ``dynamics.Touchdown``). Returns as ``step_map``.
    """
    r0 = model.r0
    record, events, counts = recorder.record, recorder.events, recorder.counts
    if index == 0:
        alpha = landing_angle(s, t, feet, 1, touchdown, model)
        failure = landing_failure(s, alpha)
        if failure != 0:
            return finish(failure, s, t, recorder)
        gait = WALK if s[3] < 0.0 else GROUNDED_RUN
        feet[1] = touchdown_reset(s[0], alpha, r0)
        if record:
            record_event(events, counts, t, EVENT_TOUCHDOWN, s, alpha)
        failure, t, h = double_stance(s, t, h, feet, model, touchdown, tol, recorder, work)
        if failure != 0:
            return finish(failure, s, t, recorder)
    elif index == 1:
        gait = RUN
        if record:
            record_event(events, counts, t, EVENT_LIFTOFF, s)
        failure, t, h = fly(s, t, h, feet, model, touchdown, tol, recorder, work)
        if failure != 0:
            return finish(failure, s, t, recorder)
        alpha = landing_angle(s, t, feet, IN_FLIGHT, touchdown, model)
        failure = landing_failure(s, alpha)
        if failure != 0:
            return finish(failure, s, t, recorder)
        feet[1] = touchdown_reset(s[0], alpha, r0)
        if record:
            record_event(events, counts, t, EVENT_FLIGHT_TOUCHDOWN, s, alpha)
    else:
        return finish(common_failure(index), s, t, recorder)
    feet[0], feet[1] = feet[1], math.nan
    return to_midstance(s, t, h, feet, gait, model, touchdown, tol, recorder, work)


@njit(cache=True, inline="always")
def landing_failure(s, alpha):
    """How a touchdown at state ``s`` with the swing leg at ``alpha`` [rad] fails, or 0 when
    the leg lands: LANDING_PAST_VERTICAL for a leg turned past the vertical (under every
    rule), NO_LOAD_TOUCHDOWN for one the motion would not compress (a crossing the touchdown
    rule takes although the leg cannot load: ``first-crossing``)."""
    if lands_past_vertical(alpha):
        return LANDING_PAST_VERTICAL
    if not touchdown_loads(s[2], s[3], alpha):
        return NO_LOAD_TOUCHDOWN
    return 0


@njit(cache=True)
def double_stance(s, t, h, feet, model, touchdown, tol, recorder, work):
    """Double stance on ``feet`` (rear, front) until the rear leg lifts off.

    Returns ``(failure, t, h)`` with ``failure`` 0 when the rear leg lifted off first (``s`` is
    then the state at that instant), else the failure ``Outcome`` code.
    """
    index, second, t, h = integrate_phase(
        s, t, h, tol.max_time_s, PhaseContext(DOUBLE_STANCE_GUARDS, feet, 2, model, touchdown),
        tol, _phase_recorder(recorder, DOUBLE_STANCE, feet[0], feet[1]), work)
    if (index == 0 and second == 1) or (index == 1 and second == 0):
        return DOUBLE_TO_FLIGHT, t, h
    if index == 1:
        return FRONT_LIFTOFF, t, h
    if index != 0:
        return common_failure(index), t, h
    if recorder.record:
        record_event(recorder.events, recorder.counts, t, EVENT_REAR_LIFTOFF, s)
    return 0, t, h


@njit(cache=True)
def to_midstance(s, t, h, feet, gait, model, touchdown, tol, recorder, work):
    """Last phase of a step: single stance on the new foot ``feet[0]`` until the body is above
    it."""
    nan = math.nan
    foot = feet[0]
    if recorder.record and recorder.clock[0] == 0.0:
        record_sample(recorder.samples, recorder.counts, t, s, SINGLE_STANCE, nan, foot, model)
    index, _, t, h = integrate_phase(
        s, t, h, tol.max_time_s, PhaseContext(TO_MIDSTANCE_GUARDS, feet, 1, model, touchdown),
        tol, _phase_recorder(recorder, SINGLE_STANCE, nan, foot), work)
    if index == 1:
        return finish(LIFTOFF_BEFORE_MIDSTANCE, s, t, recorder)
    if index != 0:
        return finish(common_failure(index), s, t, recorder)
    if recorder.record:
        record_event(recorder.events, recorder.counts, t, EVENT_MIDSTANCE, s)
    return gait, s[1], s[3], s[2], t


@njit(cache=True)
def finish(outcome, s, t, recorder):
    """Return tuple of a failed step, recording the failure event."""
    if recorder.record:
        record_event(recorder.events, recorder.counts, t, EVENT_FAILURE, s)
    nan = math.nan
    return outcome, nan, nan, nan, t


@njit(cache=True, parallel=True)
def step_map_batch(r, vy, vx, alpha, model, rule, tol, outcome, values):
    """``step_map`` over flat arrays of states and angles, in parallel over numba threads, into
    ``outcome`` (n,) and ``values`` (4, n) (rows R_NEXT … DURATION).

    ``vx`` is nan where the state is infeasible (outcome INFEASIBLE, not computed). Each element
    is computed independently, so results do not depend on the number of threads.
    """
    # Never written when not recording, so the threads may share these placeholders.
    samples, events, counts, clock = _placeholders()
    for i in prange(r.shape[0]):
        if math.isnan(vx[i]):
            _infeasible(outcome, values, i)
            continue
        quiet = Recorder(False, samples, events, counts, clock)
        _store(outcome, values, i, step_map(r[i], vy[i], vx[i], alpha[i], model, rule, tol,
                                            quiet))


@njit(cache=True)
def _placeholders():
    """The arrays of ``recording.no_recorder()`` as a plain tuple, to cross into a parallel
    loop (which cannot take the named tuple)."""
    return (np.empty((1, SAMPLE_COLUMNS)), np.empty((1, EVENT_COLUMNS)),
            np.zeros(2, dtype=np.int64), np.zeros(CLOCK_SIZE))


@njit(cache=True, inline="always")
def _store(outcome, values, i, result):
    """Element ``i`` of the outputs = a ``step_map`` result."""
    code, r1, vy1, vx1, t = result
    outcome[i] = code
    values[R_NEXT, i] = r1
    values[VY_NEXT, i] = vy1
    values[VX_NEXT, i] = vx1
    values[DURATION, i] = t


@njit(cache=True, inline="always")
def _infeasible(outcome, values, i):
    """Element ``i`` of the outputs (a row of them for 2-D outputs): an infeasible start, not
    computed."""
    outcome[i] = INFEASIBLE
    for row in range(values.shape[0]):
        values[row, i] = math.nan


AngleScan = namedtuple("AngleScan", ["capacity", "stride"])
"""How ``step_map_angles`` scans the angles of one state: ``capacity``, the steps of a shared
first phase kept in memory; ``stride``, 1 to integrate every angle, k > 1 to integrate every
k-th angle (and the last) first and then the angles between, except deep inside a band of
falls or roll-backs (``fill_failure_bands``)."""
SharedPhase = namedtuple("SharedPhase", ["index", "t", "h", "n_steps", "path", "dense", "end"])
"""The first single stance of a state integrated once with the α-free guards: the guard that
ended it (NO_EVENT: time bound), its end time and next step size [s], its accepted steps
(``path``, ``n_steps`` rows; more than the capacity means not stored), their dense outputs as
cached by ``replay_path``, and the state at its end."""
StepInputs = namedtuple("StepInputs", ["state", "model", "rule", "tol"])
"""What every angle's step from one state shares: the state on S (r [m], vy, vx [m/s]), the
``model.Model``, the ``TouchdownRule`` code and the ``integrator.Tolerances``."""
BAND_FAILURES = (FALL, BACKWARDS)
"""The failures a strided scan fills in without integrating (``fill_failure_bands``): the
body falling or rolling back, which fill wide bands along α. The other failures are not
filled: slivers of one to three walking angles sit inside bands of lift-off before midstance
(measured on the paper grid: 1 607 such cells, 1–3 angles wide, the same at rtol 1e-10 to
1e-12, so no tolerance noise), and of grounded running inside front lift-off."""


@njit(cache=True)
def angle_step(j, alphas, inputs, first, recorder, work):
    """The step from ``inputs.state`` (r, vy, vx) with angle ``alphas[j]`` [rad], its first
    single stance replayed from the shared phase ``first`` (a ``SharedPhase``) with the
    touchdown guard of that angle added; as ``step_map`` (bit for bit)."""
    (r, vy, vx), model, rule, tol = inputs
    alpha = alphas[j]
    if first.n_steps > first.path.shape[0]:
        return step_map(r, vy, vx, alpha, model, rule, tol, recorder)
    s, feet = work[WORKSPACE_ROWS], work[WORKSPACE_ROWS + 1, :2]
    start_on_section(s, feet, r, vy, vx)
    touchdown = touchdown_at(alpha, model, rule)
    index, _, t, h = replay_path(
        first.path, first.n_steps, first.dense, 1,
        PhaseContext(TO_TOUCHDOWN_GUARDS, feet, 1, model, touchdown), s, work)
    if index == NO_EVENT:  # the touchdown never came first: the shared ending
        index = NO_EVENT if first.index == NO_EVENT else first.index + 1
        copy_state(s, first.end)
        t, h = first.t, first.h
    return after_first_stance(index, s, t, h, feet, model, touchdown, tol, recorder, work)


@njit(cache=True)
def step_map_angles(r, vy, vx, alphas, model, rule, tol, scan, outcome, values):
    """``step_map`` from one state on S for every angle of ``alphas``, sharing the first phase.

    Until the swing leg touches down the motion does not depend on α, so the first single
    stance is integrated once, with the α-free guards only, its accepted steps kept
    (``integrate_phase_path``), and replayed for each α with its touchdown guard added
    (``replay_path``): each integrated angle equals ``step_map``'s result bit for bit. A first
    phase of more than ``scan.capacity`` steps falls back to ``step_map`` for each angle. With
    ``scan.stride`` > 1 the failure bands along α are filled rather than integrated
    (``fill_failure_bands``). Outputs are over ``alphas``: ``outcome`` (n_alpha,) and
    ``values`` (4, n_alpha), as for ``step_map_batch``.
    """
    work = np.empty((WORKSPACE_ROWS + 3, STATE_SIZE))
    s, feet, end = work[WORKSPACE_ROWS], work[WORKSPACE_ROWS + 1, :2], work[WORKSPACE_ROWS + 2]
    recorder = no_recorder()
    if not moves_forward(vx):
        for j in range(alphas.shape[0]):
            _store(outcome, values, j, step_map(r, vy, vx, alphas[j], model, rule, tol,
                                                recorder))
        return
    path = np.empty((scan.capacity, PATH_COLUMNS))
    dense = np.empty((scan.capacity, INTERPOLATOR_POWER, STATE_SIZE))
    start_on_section(s, feet, r, vy, vx)
    angle_free = PhaseContext(ANGLE_FREE_GUARDS, feet, 1, model, touchdown_at(math.nan, model,
                                                                              rule))
    shared, _, t_shared, h_shared, n_steps = integrate_phase_path(
        s, 0.0, INITIAL_STEP_S, tol.max_time_s, angle_free, tol,
        _phase_recorder(recorder, SINGLE_STANCE, 0.0, math.nan), work, path)
    copy_state(end, s)
    dense[:min(n_steps, scan.capacity), 0, 0] = math.nan  # no dense output computed yet
    first = SharedPhase(shared, t_shared, h_shared, n_steps, path, dense, end)
    inputs = StepInputs((r, vy, vx), model, rule, tol)
    if scan.stride <= 1:
        for j in range(alphas.shape[0]):
            _store(outcome, values, j, angle_step(j, alphas, inputs, first, recorder, work))
        return
    fill_failure_bands(scan.stride, alphas, inputs, first, recorder, work, outcome, values)


@njit(cache=True)
def fill_failure_bands(stride, alphas, inputs, first, recorder, work, outcome, values):
    """Scan the angles of one state by bands: integrate every ``stride``-th angle and the last
    (the coarse scan), then integrate every angle between two neighbours of the coarse scan
    unless the four coarse angles around them (those two and one more on each side, where
    the axis has one) all fell or all rolled back (``BAND_FAILURES``): the angles between get
    that failure (``values`` nan, the duration too: not computed). A band of another outcome
    narrower than ``stride`` angles there is not seen; docs/numerics.md has what that costs
    (on the paper grid: no completed step)."""
    n = alphas.shape[0]
    j = 0
    while True:
        _store(outcome, values, j, angle_step(j, alphas, inputs, first, recorder, work))
        if j == n - 1:
            break
        j = min(j + stride, n - 1)
    a = 0
    while a < n - 1:
        b = min(a + stride, n - 1)
        if _deep_in_failure_band(outcome, a, b, stride):
            for k in range(a + 1, b):
                outcome[k] = outcome[a]
                for row in range(values.shape[0]):
                    values[row, k] = math.nan
        else:
            for k in range(a + 1, b):
                _store(outcome, values, k, angle_step(k, alphas, inputs, first, recorder,
                                                      work))
        a = b


@njit(cache=True, inline="always")
def _deep_in_failure_band(outcome, a, b, stride):
    """Whether the coarse angles ``a`` < ``b`` (``stride`` apart, ``b`` the last angle or not)
    and their coarse neighbours on either side (where the axis has them) share one of the
    ``BAND_FAILURES``."""
    code = outcome[a]
    if code != outcome[b] or code not in BAND_FAILURES:
        return False
    if a > 0 and outcome[max(a - stride, 0)] != code:
        return False
    n = outcome.shape[0]
    return b == n - 1 or outcome[min(b + stride, n - 1)] == code


@njit(cache=True, parallel=True)
def step_map_angles_batch(r, vy, vx, alphas, model, rule, tol, scan, outcome, values):
    """``step_map_angles`` for flat arrays of states, in parallel, into ``outcome``
    (n_states, n_alpha) and ``values`` (n_states, 4, n_alpha).

    ``vx`` is nan where the state is infeasible (outcome INFEASIBLE, not computed).
    """
    for i in prange(r.shape[0]):
        if math.isnan(vx[i]):
            outcome[i] = INFEASIBLE
            values[i] = math.nan
            continue
        step_map_angles(r[i], vy[i], vx[i], alphas, model, rule, tol, scan, outcome[i],
                        values[i])

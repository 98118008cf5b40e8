"""Adaptive Runge–Kutta integration of one contact phase up to its first event (numba).

Why our own integrator: the step map runs ~10^7 times inside compiled parallel loops and needs
event location there. We checked the maintained candidates (December 2026): CyRK 0.20's numba
solver ``nbsolve_ivp`` has no events, and its Cython solvers cannot be called from numba;
numerous-solver 3.1 handles events only in its object-oriented, Python-driven solver loop;
numbalsoda (LSODA) has no event location. None can be called from ``prange`` loops with event
location, so this module implements DOP853 itself: one generic step routine over the
coefficient arrays of ``tableau.py`` (as SciPy's ``rk_step``), SciPy's and Hairer's step-size
controller, events located by the Illinois root finder on the 7th-order dense output, and the
state at an event computed by a true Runge–Kutta step of the located length.

The small functions called once or more per step (guards, crossing tests, stage states, and in
``dynamics`` the forces) are inlined by numba (``inline="always"``): a call that passes arrays
costs reference counting, and inlining them made the map kernel 1.2–1.5 times faster with
bit-identical results.
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from .dynamics import (GUARD_TOUCHDOWN, N_GUARDS, STATE_SIZE, Touchdown,
                       extends_past_rest_length, guard, guard_accepts, guard_direction,
                       guard_foot, leg_length_motion, rest_length_dip_time, rhs,
                       touchdown_guard)
from .model import Model, acceleration
from .recording import record_sample, uniform_times
from .tableau import A, D, E3, E5, ERROR_EXPONENT, INTERPOLATOR_POWER, N_STAGES, N_STAGES_EXTENDED


class Tolerances(NamedTuple):
    """The integration tolerances as the kernels take them (a tuple of four floats for numba;
    build it with floats, as ``model.Model``)."""

    rtol: float
    """Relative tolerance of the local error estimate."""
    atol: float
    """Absolute tolerance of the local error estimate [m, m/s]."""
    max_step_s: float
    """Largest integration step [s]."""
    max_time_s: float
    """Longest a step of the map may take before it counts as a timeout [s]."""


SAFETY = 0.9
"""Step-size safety factor of the standard controller (Hairer, Nørsett & Wanner II.4)."""
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
ROOT_TOLERANCE = 1e-14
"""Width of the final bracket of an event, as a fraction of the step; ~1e-17 s at our steps."""
COINCIDENCE_S = 1e-9
"""Two events closer than this [s] count as simultaneous (e.g. both legs lifting off)."""
REST_LENGTH_TOLERANCE = 1e-9
"""A lift-off guard this close to zero [m] at the start of a phase means a leg at rest length."""
DIP_STEP_FRACTION = 0.25
"""First step of a phase, as a fraction of the shortest rest-length dip (see
``dynamics.rest_length_dip_time``)."""
MIN_STEP_S = 1e-13
"""A step below this [s] means the controller has failed; the phase ends as a timeout."""

RECORD_SUBSTEPS = 4
"""When recording, samples per integration step (from the dense output), for smooth curves."""

MAX_GUARDS = STATE_SIZE
"""Most guards a phase may watch: their values sit in workspace rows of width STATE_SIZE
(``phase_guards`` refuses more)."""


def phase_guards(*codes: int) -> np.ndarray:
    """The guard array of a phase: the guard codes it watches, the planned end first.

    Declares a phase's guards once, at import (numba does not check bounds, so a phase with
    more guards than the workspace holds would write past it).

    Raises
    ------
    ValueError
        For more than MAX_GUARDS guards, none, a repeated code or one that is not a guard code
        of ``dynamics``.
    """
    if not 1 <= len(codes) <= MAX_GUARDS:
        raise ValueError(f"A phase watches 1 to MAX_GUARDS = {MAX_GUARDS} guards (the guard "
                         f"table's rows have {STATE_SIZE} columns), got {len(codes)}: "
                         f"{list(codes)}.")
    if len(set(codes)) != len(codes) or not all(code in range(N_GUARDS) for code in codes):
        raise ValueError(f"Guards must be distinct codes 0 to {N_GUARDS - 1} of "
                         f"``dynamics``, got {list(codes)}.")
    return np.array(codes, dtype=np.int64)


class PhaseContext(NamedTuple):
    """What a contact phase is integrated with (numba types it as a tuple)."""

    guards: np.ndarray
    """Codes of the guards the phase watches (``phase_guards``); index 0 is its planned end."""
    feet: np.ndarray
    """Horizontal positions of the feet [m]; the first ``n_legs`` are in stance."""
    n_legs: int
    """Legs in stance (1 or 2)."""
    model: Model
    """The model record."""
    touchdown: Touchdown
    """How the swing leg lands (``dynamics.touchdown_at``)."""


class PhaseRecorder(NamedTuple):
    """Where and how a phase records its samples (``recording.record_sample``)."""

    record: bool
    """Whether to record at all."""
    samples: np.ndarray
    """Sample rows (capacity, SAMPLE_COLUMNS)."""
    counts: np.ndarray
    """(n_samples, n_events) so far."""
    phase: int
    """``Phase`` code written with each sample."""
    start_foot: float
    """Position of the step's starting foot [m], nan while that leg is in swing."""
    new_foot: float
    """Position of the new foot [m], nan while that leg is in swing."""
    clock: np.ndarray
    """``recording`` clock choosing the sample times."""
WORKSPACE_ROWS = N_STAGES_EXTENDED + INTERPOLATOR_POWER + 4 + 4 + 1
"""Rows of the work array of ``integrate_phase``: stages, dense output, four state-sized
vectors, the guard table (four rows: VALUE_BEFORE ... RATE_AFTER) and the state at the start of
a step (``STEP_START_ROW``, kept when recording on a uniform clock), allocated once per step by
the caller."""
STEP_START_ROW = WORKSPACE_ROWS - 1

VALUE_BEFORE, VALUE_AFTER, RATE_BEFORE, RATE_AFTER = 0, 1, 2, 3
"""Rows of a phase's guard table ``G`` (4, n_guards): the value of each guard at the start and
at the end of a step, and its rate of change there."""

NO_EVENT = -1
"""Returned by ``integrate_phase`` when the time bound passed before any guard fired."""
PATH_COLUMNS = 2 + 3 * STATE_SIZE
"""Columns of one accepted step stored by ``integrate_phase_path``: t, h, s, rhs(s), s_new."""


@njit(cache=True)
def rk_step(s, f, h, K, feet, n_legs, model, s_new):
    """One DOP853 step of size ``h`` [s] from ``s`` with ``f = rhs(s)``.

    Fills rows 0..N_STAGES of the stage matrix ``K`` (N_STAGES_EXTENDED, STATE_SIZE), row
    N_STAGES with ``rhs(s_new)``, and ``s_new`` with the 8th-order solution. This is the hot
    loop: each stage state lives in four scalars and zero coefficients are skipped, which
    measured 2.3 times faster than going through a stage array and ``rhs``.
    """
    for j in range(STATE_SIZE):
        K[0, j] = f[j]
    for i in range(1, N_STAGES):
        a0 = a1 = a2 = a3 = 0.0
        for q in range(i):
            c = A[i, q]
            if c != 0.0:
                a0 += c * K[q, 0]
                a1 += c * K[q, 1]
                a2 += c * K[q, 2]
                a3 += c * K[q, 3]
        vx, vy = s[2] + h * a2, s[3] + h * a3
        ax, ay = acceleration(s[0] + h * a0, s[1] + h * a1, vx, vy, feet, n_legs, model)
        K[i, 0] = vx
        K[i, 1] = vy
        K[i, 2] = ax
        K[i, 3] = ay
    _stage_state(s, h, K, N_STAGES, s_new)  # row N_STAGES of A holds the weights B
    _stage_derivative(s_new, feet, n_legs, model, K, N_STAGES)


@njit(cache=True, inline="always")
def _stage_state(s, h, K, i, out):
    """State at which stage ``i`` is evaluated: ``s + h·Σ_q A[i, q]·K[q]``.

    Indexes the global tableau directly (a row view would defeat numba's constant folding) and
    skips its zero coefficients.
    """
    a0 = a1 = a2 = a3 = 0.0
    for q in range(i):
        c = A[i, q]
        if c != 0.0:
            a0 += c * K[q, 0]
            a1 += c * K[q, 1]
            a2 += c * K[q, 2]
            a3 += c * K[q, 3]
    out[0] = s[0] + h * a0
    out[1] = s[1] + h * a1
    out[2] = s[2] + h * a2
    out[3] = s[3] + h * a3


@njit(cache=True, inline="always")
def _stage_derivative(state, feet, n_legs, model, K, i):
    """Row ``i`` of ``K`` = rhs(state)."""
    ax, ay = acceleration(state[0], state[1], state[2], state[3], feet, n_legs, model)
    K[i, 0] = state[2]
    K[i, 1] = state[3]
    K[i, 2] = ax
    K[i, 3] = ay


@njit(cache=True)
def error_norm(K, h, s, s_new, rtol, atol):
    """DOP853's combined 5th/3rd-order error estimate, scaled by ``atol + rtol·max(|s|, |s_new|)``.

    As Hairer's DOP853 and SciPy: ``|h|·‖e5‖² / sqrt((‖e5‖² + 0.01‖e3‖²)·n)``.
    """
    e5 = _weighted_stages(E5, K, N_STAGES + 1)
    e3 = _weighted_stages(E3, K, N_STAGES + 1)
    err5 = 0.0
    err3 = 0.0
    for j in range(STATE_SIZE):
        scale = atol + rtol * max(abs(s[j]), abs(s_new[j]))
        err5 += (e5[j] / scale) ** 2
        err3 += (e3[j] / scale) ** 2
    if err5 == 0.0 and err3 == 0.0:
        return 0.0
    return abs(h) * err5 / math.sqrt((err5 + 0.01 * err3) * STATE_SIZE)


@njit(cache=True, inline="always")
def _weighted_stages(weights, K, n):
    """``Σ_q weights[q]·K[q]`` over the first ``n`` stages, skipping zero weights, as a 4-tuple.

    Each component sums in the order of q, so skipping the zeros changes no bit; the four
    components accumulate side by side (as in ``rk_step``), which measured faster than a loop
    over them.
    """
    a0 = a1 = a2 = a3 = 0.0
    for q in range(n):
        c = weights[q]
        if c != 0.0:
            a0 += c * K[q, 0]
            a1 += c * K[q, 1]
            a2 += c * K[q, 2]
            a3 += c * K[q, 3]
    return a0, a1, a2, a3


@njit(cache=True)
def dense_coefficients(s, s_new, h, K, feet, n_legs, model, F, stage):
    """Coefficients ``F`` (INTERPOLATOR_POWER, STATE_SIZE) of the step's dense output.

    Evaluates the three extra stages into rows N_STAGES + 1.. of ``K`` first.
    """
    for i in range(N_STAGES + 1, N_STAGES_EXTENDED):
        _stage_state(s, h, K, i, stage)
        _stage_derivative(stage, feet, n_legs, model, K, i)
    for j in range(STATE_SIZE):
        delta = s_new[j] - s[j]
        F[0, j] = delta
        F[1, j] = h * K[0, j] - delta
        F[2, j] = 2.0 * delta - h * (K[N_STAGES, j] + K[0, j])
    for row in range(INTERPOLATOR_POWER - 3):
        acc = _weighted_stages(D[row], K, N_STAGES_EXTENDED)
        for j in range(STATE_SIZE):
            F[3 + row, j] = h * acc[j]


@njit(cache=True)
def dense_state(s, F, theta, out):
    """State at ``t + θ·h`` from the dense output of the step (0 ≤ θ ≤ 1)."""
    for j in range(STATE_SIZE):
        acc = 0.0
        for i in range(INTERPOLATOR_POWER):
            acc += F[INTERPOLATOR_POWER - 1 - i, j]
            acc *= theta if i % 2 == 0 else 1.0 - theta
        out[j] = s[j] + acc


@njit(cache=True, inline="always")
def copy_state(destination, source):
    """``destination[:] = source`` for two states, element by element.

    A slice assignment (or a row such as ``K[i]`` on its right) builds array views, and each
    view costs numba a reference-count increment and decrement (atomic, through a call); the
    element copy builds none. In the loop over accepted steps this measured ~4 % of a map
    step (``compare_map_kernel.py``, six pairs of simultaneous runs, bit-identical outputs).
    """
    for j in range(STATE_SIZE):
        destination[j] = source[j]


@njit(cache=True, inline="always")
def crossed(before, after, direction):
    """Whether a guard went from ``before`` to ``after`` through zero in ``direction``.

    A guard that starts exactly at zero fires only if it then moves the right way (a state on
    S with the leg at rest length and rising lifts off at once).
    """
    upward = (before < 0.0 <= after) or (before <= 0.0 < after)
    downward = (before > 0.0 >= after) or (before >= 0.0 > after)
    return (direction >= 0 and upward) or (direction <= 0 and downward)


@njit(cache=True, inline="always")
def may_hide_crossings(before, after, rate_before, rate_after, direction):
    """Whether a guard that does not change sign over a step may still cross zero and come
    back inside it, in its firing direction.

    Only an extremum pointing towards zero can: a maximum of a negative guard for upward
    firing, a minimum of a positive guard for downward firing. Other extrema (the body's
    apex for the ground guard, a leg's deepest compression for its lift-off guard) are
    skipped, which saves the dense output on most steps that have an extremum.
    """
    if not rate_before * rate_after < 0.0:  # no extremum, or no rate (nan) for this guard
        return False
    maximum = rate_before > 0.0
    if direction >= 0 and maximum and before < 0.0 and after < 0.0:
        return True
    return direction <= 0 and not maximum and before > 0.0 and after > 0.0


@njit(cache=True, inline="always")
def guard_on_interpolant(kind, rate, s, F, t, h, theta, context, probe):
    """Guard value (or its rate, if ``rate``) at fraction ``theta`` of the step of size ``h``
    [s] from ``(t, s)``."""
    dense_state(s, F, theta, probe)
    value, derivative = guard(kind, probe, t + theta * h, context.feet, context.model,
                              context.touchdown)
    return derivative if rate else value


@njit(cache=True)
def illinois(kind, rate, s, F, t, h, bracket, context, probe):
    """Zero of the guard or its rate in ``bracket = (a, fa, b, fb)``: fractions a < b of the
    step of size ``h`` [s] from ``(t, s)`` with the values fa, fb there (fa·fb ≤ 0)."""
    a, fa, b, fb = bracket
    for _ in range(200):
        if abs(b - a) <= ROOT_TOLERANCE or fb == 0.0:
            break
        c = b - fb * (b - a) / (fb - fa)
        fc = guard_on_interpolant(kind, rate, s, F, t, h, c, context, probe)
        if fc * fb < 0.0:
            a, fa = b, fb
        else:
            fa *= 0.5
        b, fb = c, fc
    return b


@njit(cache=True)
def guard_crossing(i, G, s, F, t, h, context, probe):
    """Fraction of the step of size ``h`` [s] from ``(t, s)`` of the first accepted crossing of
    guard ``i``, or 2.0 if none.

    Where the guard's rate changes sign inside the step, the step is split at the extremum so
    that a guard crossing zero and coming back within one step is not missed.
    """
    kind = context.guards[i]
    direction = guard_direction(kind, context.touchdown.rule)
    before, after = G[VALUE_BEFORE, i], G[VALUE_AFTER, i]
    split, f_split = 1.0, after  # the end of the first bracket: the extremum, if any
    n_brackets = 1
    if may_hide_crossings(before, after, G[RATE_BEFORE, i], G[RATE_AFTER, i], direction):
        split = illinois(kind, True, s, F, t, h, (0.0, G[RATE_BEFORE, i], 1.0,
                                                  G[RATE_AFTER, i]), context, probe)
        f_split = guard_on_interpolant(kind, False, s, F, t, h, split, context, probe)
        n_brackets = 2
    start, f_start = 0.0, before
    for j in range(n_brackets):
        end, f_end = (split, f_split) if j == 0 else (1.0, after)
        if crossed(f_start, f_end, direction):
            theta = illinois(kind, False, s, F, t, h, (start, f_start, end, f_end), context,
                             probe)
            dense_state(s, F, theta, probe)
            if guard_accepts(kind, probe, t + theta * h, context.feet, context.model,
                             context.touchdown):
                return theta
        start, f_start = end, f_end
    return 2.0


@njit(cache=True)
def first_event(G, s, F, t, h, context, probe):
    """Earliest accepted guard crossing inside the step of size ``h`` [s] from ``(t, s)`` whose
    dense output is ``F``.

    Returns ``(index, theta, second)``: the index into ``guards`` of the first event (or
    NO_EVENT), its step fraction, and the index of a second event within COINCIDENCE_S of it
    (or NO_EVENT).
    """
    first, second = NO_EVENT, NO_EVENT
    theta_first, theta_second = 2.0, 2.0
    for i in range(context.guards.shape[0]):
        theta = guard_crossing(i, G, s, F, t, h, context, probe)
        if theta < theta_first:
            first, theta_second, second, theta_first = i, theta_first, first, theta
        elif theta < theta_second:
            second, theta_second = i, theta
    if second != NO_EVENT and (theta_second - theta_first) * h > COINCIDENCE_S:
        second = NO_EVENT
    return first, theta_first, second


@njit(cache=True, inline="always")
def may_cross(guards, G, rule):
    """Whether some guard changed sign in its firing direction, or has an extremum, in the step
    whose guard table is ``G``."""
    for i in range(guards.shape[0]):
        direction = guard_direction(guards[i], rule)
        before, after = G[VALUE_BEFORE, i], G[VALUE_AFTER, i]
        if crossed(before, after, direction):
            return True
        if may_hide_crossings(before, after, G[RATE_BEFORE, i], G[RATE_AFTER, i], direction):
            return True
    return False


@njit(cache=True)
def rest_length_start(guards, values, s, f, feet, h):
    """Handle legs that start the phase at rest length (just touched down, or r = r0 on S).

    A lift-off guard within REST_LENGTH_TOLERANCE of zero is decided by the leg's motion
    (``dynamics.extends_past_rest_length``): a leg that is longer than r0 and extending within
    COINCIDENCE_S lifts off at once, which the sign test of ``crossed`` could miss for a guard
    that starts a rounding error above zero. Every other such leg is integrated as usual, its
    first step kept below a quarter of any dip below r0. A lift-off guard that starts above
    the tolerance belongs to a damped leg that would pull (on S, extending fast near rest
    length: ``dynamics.liftoff_guard``): it lifts off at once, since a leg only pushes (an
    undamped leg starts no phase longer than r0).
    Returns ``(index, h)``: the guard index of a leg that lifts off at once or NO_EVENT, and
    the first step size.
    """
    for i in range(guards.shape[0]):
        foot = guard_foot(guards[i], feet)
        if math.isnan(foot):
            continue
        if values[i] > REST_LENGTH_TOLERANCE:
            return i, h
        if values[i] < -REST_LENGTH_TOLERANCE:
            continue
        rate, curvature = leg_length_motion(s, f, foot)
        if extends_past_rest_length(values[i], rate, curvature, COINCIDENCE_S):
            return i, h
        h = min(h, DIP_STEP_FRACTION * rest_length_dip_time(rate, curvature))
    return NO_EVENT, h


@njit(cache=True)
def integrate_phase(s, t, h, t_end, context, tol, recorder, work):
    """Integrate stance on ``context.feet[:context.n_legs]`` from ``(t, s)`` until a guard of
    ``context.guards`` fires (``context`` a ``PhaseContext``).

    ``s`` is overwritten with the state at the event; ``tol`` is a ``Tolerances`` record.
    ``recorder`` is a ``PhaseRecorder``; when its ``record`` is set, samples are appended
    (``recording.record_sample``): with ``clock[0] == 0`` the
    state after each accepted step, RECORD_SUBSTEPS − 1 states inside it and the state at the
    event; with a sampling interval ``clock[0] > 0`` the states at the clock's times from the
    dense output (``recording.uniform_times``).
    ``work`` is scratch space of shape (WORKSPACE_ROWS, STATE_SIZE).
    Returns ``(index, second, t, h)``: the guard index that fired (NO_EVENT past ``t_end``),
    a simultaneous second one (or NO_EVENT), the event time [s] and the next step size [s].
    """
    index, second, t, h, _ = integrate_phase_path(s, t, h, t_end, context, tol, recorder, work,
                                                  None)
    return index, second, t, h


@njit(cache=True)
def integrate_phase_path(s, t, h, t_end, context, tol, recorder, work, path):
    """``integrate_phase`` that also stores its accepted steps in the rows of ``path``.

    Row ``n`` of ``path`` (shape (capacity, PATH_COLUMNS)) receives accepted step ``n`` as
    ``store_step`` lays it out, while rows last; ``path=None`` keeps nothing and compiles
    without the storing (numba prunes the branch), as fast as before it existed.
    Returns ``(index, second, t, h, n_steps)``, where ``n_steps`` counts every accepted step
    (the last one holds the event); when it exceeds the capacity, ``path`` is incomplete.
    """
    rtol, atol, max_step = tol.rtol, tol.atol, tol.max_step_s
    guards, feet, n_legs, model, touchdown = context
    record = recorder.record
    uniform = record and recorder.clock[0] > 0.0
    K, F, f, s_new, stage, probe, G = _workspace(work, guards.shape[0])
    _guards_at(context, s, t, G, VALUE_BEFORE, RATE_BEFORE)
    rhs(s, feet, n_legs, model, f)
    index, h = rest_length_start(guards, G[VALUE_BEFORE], s, f, feet, h)
    if index != NO_EVENT:
        return index, NO_EVENT, t, h, 0
    n_steps = 0
    while t < t_end:
        h = min(h, max_step, t_end - t)
        if h < MIN_STEP_S:
            break
        rk_step(s, f, h, K, feet, n_legs, model, s_new)
        err = error_norm(K, h, s, s_new, rtol, atol)
        if err > 1.0:
            h *= max(MIN_FACTOR, SAFETY * err**ERROR_EXPONENT)
            continue
        if path is not None:
            if n_steps < path.shape[0]:
                store_step(path[n_steps], t, h, s, f, s_new)
        n_steps += 1
        _guards_at(context, s_new, t + h, G, VALUE_AFTER, RATE_AFTER)
        dense_ready = False
        if may_cross(guards, G, touchdown.rule):
            if uniform:  # the event overwrites s; the samples before it need the step's start
                work[STEP_START_ROW, :] = s
            index, second, theta = event_in_step(s, f, s_new, t, h, K, F, probe, G, context)
            if index != NO_EVENT:
                if uniform:
                    record_on_clock(recorder, work[STEP_START_ROW], F, t, h, t + theta * h,
                                    model, probe)
                elif record:
                    _record(recorder, t + theta * h, s, model)
                return index, second, t + theta * h, h, n_steps
            dense_ready = True
        if record and not dense_ready:
            dense_coefficients(s, s_new, h, K, feet, n_legs, model, F, stage)
        if uniform:
            record_on_clock(recorder, s, F, t, h, t + h, model, probe)
        elif record:
            for j in range(1, RECORD_SUBSTEPS):
                dense_state(s, F, j / RECORD_SUBSTEPS, probe)
                _record(recorder, t + h * j / RECORD_SUBSTEPS, probe, model)
        factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err**ERROR_EXPONENT)
        t += h
        copy_state(s, s_new)  # these copies element by element: no array views (copy_state)
        for j in range(STATE_SIZE):
            f[j] = K[N_STAGES, j]
        for i in range(G.shape[1]):
            G[VALUE_BEFORE, i] = G[VALUE_AFTER, i]
            G[RATE_BEFORE, i] = G[RATE_AFTER, i]
        h *= factor
        if record and not uniform:
            _record(recorder, t, s, model)
    return NO_EVENT, NO_EVENT, t, h, n_steps


@njit(cache=True, inline="always")
def _record(recorder, t, s, model):
    """Append the state ``s`` at time ``t`` [s] as a sample of the recorder's phase."""
    record_sample(recorder.samples, recorder.counts, t, s, recorder.phase, recorder.start_foot,
                  recorder.new_foot, model)


@njit(cache=True)
def record_on_clock(recorder, s, F, t, h, t_end, model, probe):
    """Record the states at the clock's times in [t, t_end] of the step of size ``h`` [s]
    from ``(t, s)`` whose dense output is ``F`` (``recording.uniform_times``)."""
    for tk in uniform_times(recorder.clock, t, t_end):
        dense_state(s, F, (tk - t) / h, probe)
        _record(recorder, tk, probe, model)


@njit(cache=True)
def _workspace(work, n_guards):
    """Views into the work array: stages, dense output, four states, the guard table."""
    K = work[:N_STAGES_EXTENDED]
    F = work[N_STAGES_EXTENDED:N_STAGES_EXTENDED + INTERPOLATOR_POWER]
    row = N_STAGES_EXTENDED + INTERPOLATOR_POWER
    return (K, F, work[row], work[row + 1], work[row + 2], work[row + 3],
            work[row + 4:row + 8, :n_guards])


@njit(cache=True, inline="always")
def _guards_at(context, s, t, G, value_row, rate_row):
    """Values and rates of every guard of ``context`` at state ``s`` and time ``t`` [s], into
    rows of the guard table ``G``."""
    guards = context.guards
    for i in range(guards.shape[0]):
        G[value_row, i], G[rate_row, i] = guard(guards[i], s, t, context.feet, context.model,
                                                context.touchdown)


@njit(cache=True)
def event_in_step(s, f, s_new, t, h, K, F, probe, G, context):
    """First event inside the accepted step of size ``h`` [s] from ``(t, s)`` to ``s_new``
    (stages in ``K``), for a step where ``may_cross``.

    Fills the step's dense output ``F`` (with ``probe`` as the scratch state of its extra
    stages, free until the event search writes it) and returns as ``event_on_dense``.
    """
    dense_coefficients(s, s_new, h, K, context.feet, context.n_legs, context.model, F, probe)
    return event_on_dense(s, f, s_new, t, h, K, F, probe, G, context)


@njit(cache=True)
def event_on_dense(s, f, s_new, t, h, K, F, probe, G, context):
    """First event inside the step of size ``h`` [s] from ``(t, s)`` whose dense output is
    ``F``.

    Returns ``(index, second, theta)`` as ``first_event``; when a guard fired, ``s`` is set to
    the state at the event, computed by a true Runge–Kutta step of length ``theta·h`` (which
    overwrites ``K`` and ``s_new``).
    """
    index, theta, second = first_event(G, s, F, t, h, context, probe)
    if index != NO_EVENT:
        rk_step(s, f, theta * h, K, context.feet, context.n_legs, context.model, s_new)
        copy_state(s, s_new)
    return index, second, theta


STORED_START, STORED_END = 2, 2 + 2 * STATE_SIZE
"""Columns of a path row where the state at the start and at the end of the step begin."""


@njit(cache=True)
def store_step(row, t, h, s, f, s_new):
    """Lay out an accepted step in a row of a path: ``t, h, s, f = rhs(s), s_new``."""
    row[0], row[1] = t, h
    for j in range(STATE_SIZE):
        row[STORED_START + j] = s[j]
        row[STORED_START + STATE_SIZE + j] = f[j]
        row[STORED_END + j] = s_new[j]


@njit(cache=True, inline="always")
def touchdown_may_cross(path, n, feet, touchdown, model, direction):
    """``may_cross`` for the touchdown guard alone over stored step ``n`` of ``path``, on the
    stored times, heights and vertical speeds without copying the states: the same
    arithmetic, so the same decision bit for bit, at a fraction of the cost (most stored
    steps of a replay are passed over by it). Evaluating ``guard`` on views of the row
    instead, for any guards, measured ~8 % slower per map step (seven alternations): the
    views and the guard dispatch cost what the copy did."""
    t, h = path[n, 0], path[n, 1]
    before, rate_before = touchdown_guard(
        path[n, STORED_START], path[n, STORED_START + 1], path[n, STORED_START + 2],
        path[n, STORED_START + 3], t, feet, 1, touchdown, model)
    after, rate_after = touchdown_guard(
        path[n, STORED_END], path[n, STORED_END + 1], path[n, STORED_END + 2],
        path[n, STORED_END + 3], t + h, feet, 1, touchdown, model)
    if crossed(before, after, direction):
        return True
    return may_hide_crossings(before, after, rate_before, rate_after, direction)


@njit(cache=True)
def replay_path(path, n_steps, dense, n_new, context, s, work):
    """First event of the guards of ``context`` along the accepted steps stored in ``path``.

    ``path`` holds a phase integrated with ``context.guards[n_new:]`` only;
    ``context.guards[:n_new]`` are new.
    Each stored step is decided exactly as ``integrate_phase`` would have with all the guards:
    the accepted steps do not depend on the guards until one fires, and the old guards cannot
    fire before the last stored step (their phase would have ended there), so only the new
    guards are watched before it. A phase integrated once with fewer guards is thus replayed
    with more, bit for bit, at the cost of the new guards alone.
    ``dense`` (capacity, INTERPOLATOR_POWER, STATE_SIZE) caches the dense output of the stored
    steps between replays: ``dense[n, 0, 0]`` is nan until step ``n`` needed it (the caller
    sets it so before the first replay). Replays of the same path for neighbouring angles
    mostly search the same few steps, and the cache saves them a Runge–Kutta step and the
    dense output each.
    Returns ``(index, second, t, h)`` with ``s`` set to the state at the event, or NO_EVENT
    (and ``s`` undefined) if no guard fires along the path.
    """
    guards, feet, n_legs, model, touchdown = context
    K, _, f, s_new, stage, probe, G = _workspace(work, guards.shape[0])
    new_guards = guards[:n_new]
    touchdown_only = n_new == 1 and guards[0] == GUARD_TOUCHDOWN
    touchdown_direction = guard_direction(GUARD_TOUCHDOWN, touchdown.rule)
    for n in range(n_steps):
        if touchdown_only and n < n_steps - 1 and not touchdown_may_cross(
                path, n, feet, touchdown, model, touchdown_direction):
            continue  # the decision ``may_cross`` makes below, read off the stored row
        watched = PhaseContext(guards if n == n_steps - 1 else new_guards, feet, n_legs, model,
                               touchdown)
        t, h = path[n, 0], path[n, 1]
        for j in range(STATE_SIZE):
            s[j] = path[n, STORED_START + j]
            f[j] = path[n, STORED_START + STATE_SIZE + j]
            s_new[j] = path[n, STORED_END + j]
        _guards_at(watched, s, t, G, VALUE_BEFORE, RATE_BEFORE)
        _guards_at(watched, s_new, t + h, G, VALUE_AFTER, RATE_AFTER)
        if not may_cross(watched.guards, G, touchdown.rule):
            continue
        F = dense[n]
        if math.isnan(F[0, 0]):
            rk_step(s, f, h, K, feet, n_legs, model, s_new)  # the stages, for the dense output
            dense_coefficients(s, s_new, h, K, feet, n_legs, model, F, stage)
        index, second, theta = event_on_dense(s, f, s_new, t, h, K, F, probe, G, watched)
        if index != NO_EVENT:
            return index, second, t + theta * h, h
    return NO_EVENT, NO_EVENT, math.nan, math.nan

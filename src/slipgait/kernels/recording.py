"""Recording of trajectory samples and events into preallocated arrays (numba).

A ``Recorder`` holds whether to record and four arrays: ``samples`` (capacity, SAMPLE_COLUMNS),
``events`` (capacity, EVENT_COLUMNS), ``counts`` = (n_samples, n_events) and ``clock``
(CLOCK_SIZE). Rows past the capacity are counted but not written, so the caller can detect
overflow and retry with more room.

``clock = (dt, k, t0)`` chooses where samples are taken. With ``dt = 0`` they sit on the
integrator's nodes (with a few dense-output points between them, and one at each event). With
``dt > 0`` [s] they sit on the uniform times ``k·dt`` of the whole trajectory, from the dense
output: ``k`` is the index of the next sample and ``t0`` [s] the trajectory time at which this
step's kernel time 0 lies, so that one clock runs on across the steps of a simulation.
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from .model import leg_force

SAMPLE_COLUMNS = 12
"""t [s], x, y [m], vx, vy [m/s], phase code, start-foot x [m], new-foot x [m] (nan when in
swing), start-leg force (fx, fy) [N], new-leg force (fx, fy) [N]."""

EVENT_COLUMNS = 7
"""t [s], event kind code, x, y [m], vx, vy [m/s], the landing leg's angle from the
horizontal [rad] (at a touchdown; nan at other events)."""

CLOCK_SIZE = 3
"""``(dt [s], k, t0 [s])``: sampling interval (0: the integrator's nodes), index of the next
sample, trajectory time of kernel time 0."""


class Recorder(NamedTuple):
    """What a step records into (numba types it as a tuple); ``no_recorder()`` for a step that
    records nothing."""

    record: bool
    """Whether the step records at all."""
    samples: np.ndarray
    """Sample rows (capacity, SAMPLE_COLUMNS)."""
    events: np.ndarray
    """Event rows (capacity, EVENT_COLUMNS)."""
    counts: np.ndarray
    """(n_samples, n_events) written or counted so far (int64)."""
    clock: np.ndarray
    """``(dt, k, t0)``: which sample times (CLOCK_SIZE)."""


@njit(cache=True)
def no_recorder():
    """The ``Recorder`` of a step that records nothing (its placeholder arrays are never
    written, so parallel steps may share them)."""
    return Recorder(False, np.empty((1, SAMPLE_COLUMNS)), np.empty((1, EVENT_COLUMNS)),
                    np.zeros(2, dtype=np.int64), np.zeros(CLOCK_SIZE))


@njit(cache=True)
def uniform_times(clock, t, t_end):
    """The clock's sample times in kernel time that lie in [t, t_end] [s], in order; the clock
    moves past them (each time is taken once, by the first interval that holds it)."""
    dt, t0 = clock[0], clock[2]
    first = clock[1]
    last = first
    while (last * dt - t0) <= t_end:
        last += 1.0
    clock[1] = last
    times = np.arange(first, last) * dt - t0
    return times[times >= t]


@njit(cache=True)
def record_sample(samples, counts, t, s, phase, start_foot, new_foot, model):
    """Append one sample; a foot position of nan marks that leg as in swing."""
    n = counts[0]
    counts[0] = n + 1
    if n >= samples.shape[0]:
        return
    samples[n, 0] = t
    for j in range(4):
        samples[n, 1 + j] = s[j]
    samples[n, 5] = phase
    samples[n, 6] = start_foot
    samples[n, 7] = new_foot
    for column, foot in ((8, start_foot), (10, new_foot)):
        fx, fy = (0.0, 0.0) if math.isnan(foot) else leg_force(s[0], s[1], s[2], s[3], foot,
                                                                model)
        samples[n, column] = fx
        samples[n, column + 1] = fy


@njit(cache=True)
def record_event(events, counts, t, kind, s, angle=math.nan):
    """Append one event row; ``angle`` [rad] is the landing leg's at a touchdown."""
    n = counts[1]
    counts[1] = n + 1
    if n >= events.shape[0]:
        return
    events[n, 0] = t
    events[n, 1] = kind
    for j in range(4):
        events[n, 2 + j] = s[j]
    events[n, 6] = angle

"""Recording of trajectory samples and events into preallocated arrays (numba).

A recorder is three arrays: ``samples`` (capacity, SAMPLE_COLUMNS), ``events`` (capacity,
EVENT_COLUMNS) and ``counts`` = (n_samples, n_events). Rows past the capacity are counted but not
written, so the caller can detect overflow and retry with more room.
"""

import math

from numba import njit

from .dynamics import leg_force

SAMPLE_COLUMNS = 12
"""t [s], x, y [m], vx, vy [m/s], phase code, start-foot x [m], new-foot x [m] (nan when in
swing), start-leg force (fx, fy) [N], new-leg force (fx, fy) [N]."""

EVENT_COLUMNS = 6
"""t [s], event kind code, x, y [m], vx, vy [m/s]."""


@njit(cache=True)
def record_sample(samples, counts, t, s, phase, start_foot, new_foot, model):
    """Append one sample; a foot position of nan marks that leg as in swing."""
    n = counts[0]
    counts[0] = n + 1
    if n >= samples.shape[0]:
        return
    k, r0 = model[1], model[2]
    samples[n, 0] = t
    for j in range(4):
        samples[n, 1 + j] = s[j]
    samples[n, 5] = phase
    samples[n, 6] = start_foot
    samples[n, 7] = new_foot
    for column, foot in ((8, start_foot), (10, new_foot)):
        fx, fy = (0.0, 0.0) if math.isnan(foot) else leg_force(s[0], s[1], foot, k, r0)
        samples[n, column] = fx
        samples[n, column + 1] = fy


@njit(cache=True)
def record_event(events, counts, t, kind, s):
    """Append one event row."""
    n = counts[1]
    counts[1] = n + 1
    if n >= events.shape[0]:
        return
    events[n, 0] = t
    events[n, 1] = kind
    for j in range(4):
        events[n, 2 + j] = s[j]

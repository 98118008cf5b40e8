"""Biomechanical observables of trajectories: Froude numbers, hip excursion, duty factor, step
length, vertical ground reaction force peaks (paper §3.3; docs/model.md, 'Gaits, observables
and claims').

Functions of ``Trajectory`` objects and states on S; no simulation here.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
import pandas as pd
from scipy.signal import find_peaks

from .params import SLIPParams
from .trajectory import LEGS, Trajectory

CONTACT_START = ("touchdown", "flight_touchdown")
CONTACT_END = ("rear_liftoff", "liftoff")


def froude_at_section(vx: ArrayLike, r: ArrayLike, params: SLIPParams) -> np.ndarray:
    """Froude number of the paper, ω²·r0/g with ω = v_x/r on S [1].

    Parameters
    ----------
    vx : float or ndarray
        Forward speed on S [m/s].
    r : float or ndarray
        Leg length on S [m].
    """
    omega = np.asarray(vx, float) / np.asarray(r, float)
    return omega**2 * params.r0 / params.g


def froude_mean_speed(traj: Trajectory) -> float:
    """Froude number from the mean forward speed, v̄²/(g·r0) [1], over the whole trajectory."""
    distance = traj.x[-1] - traj.x[0]
    return float((distance / (traj.t[-1] - traj.t[0])) ** 2 / (traj.params.g * traj.params.r0))


def excursion_pp(y: ArrayLike) -> float:
    """Peak-to-peak range of the body heights ``y`` [m]."""
    return float(np.max(y) - np.min(y))


def height_amplitude(y: ArrayLike) -> float:
    """Amplitude of the vertical oscillation of the body heights ``y`` [m]: half their
    peak-to-peak range (``excursion_pp``)."""
    return 0.5 * excursion_pp(y)


def _heights(traj: Trajectory, step: int | None) -> np.ndarray:
    """The body heights [m] of one step of ``traj``, or of all of it for None."""
    return traj.y if step is None else traj.y[traj.step == step]


def hip_excursion_pp(traj: Trajectory, step: int | None = None) -> float:
    """Peak-to-peak height of the body [m], over one step or the whole trajectory."""
    return excursion_pp(_heights(traj, step))


def hip_amplitude(traj: Trajectory, step: int | None = None) -> float:
    """Amplitude of the vertical oscillation of the hip [m]: half its peak-to-peak height
    (``height_amplitude``). This is the paper's "hip excursion" ("the amplitude of the vertical
    oscillations of the hip", §3.3)."""
    return height_amplitude(_heights(traj, step))


def step_lengths(traj: Trajectory) -> np.ndarray:
    """Distance travelled from midstance to midstance in each completed step [m]."""
    events = traj.events
    return np.diff(events["x"].to_numpy()[events["kind"].to_numpy() == "midstance"])


def contact_intervals(traj: Trajectory, leg: int) -> list[tuple[float, float]]:
    """Time intervals [s] during which ``leg`` is on the ground, from the events table.

    In step i leg ``i % 2`` stands from the start of the step until it lifts off, and the
    other leg from its touchdown to the end of the step, where its contact goes on into the
    next step; the two pieces form one interval.
    """
    intervals = []
    start = float(traj.t[0])
    for step, times, kinds in _events_by_step(traj.events):
        end = float(times[-1])
        lift = [t for t, k in zip(times, kinds) if k in CONTACT_END]
        land = [t for t, k in zip(times, kinds) if k in CONTACT_START]
        if leg == step % 2:
            piece = (start, lift[0] if lift else end)
        elif land:
            piece = (land[0], end)
        else:
            start = end
            continue
        if intervals and intervals[-1][1] == piece[0]:  # one contact across midstance
            piece = (intervals.pop()[0], piece[1])
        intervals.append(piece)
        start = end
    return intervals


def _events_by_step(events):
    """``(step, times, kinds)`` of each step's events in step order, as ``groupby("step")``
    gives them (a third of a millisecond less per trajectory, without pandas' grouping)."""
    steps = events["step"].to_numpy()
    order = np.argsort(steps, kind="stable")
    steps, times, kinds = steps[order], events["t"].to_numpy()[order], \
        events["kind"].to_numpy()[order]
    for rows in np.split(np.arange(steps.size), np.flatnonzero(np.diff(steps)) + 1):
        if rows.size:
            yield int(steps[rows[0]]), times[rows], kinds[rows]


def duty_factor(traj: Trajectory, leg: int = 0) -> float:
    """Fraction of the trajectory's duration that ``leg`` is on the ground [1].

    Simulate a whole number of strides (an even number of steps) for the duty factor of a
    periodic gait.
    """
    total = traj.t[-1] - traj.t[0]
    return float(sum(end - start for start, end in contact_intervals(traj, leg)) / total)


def step_duty_factors(traj: Trajectory) -> np.ndarray:
    """Per step, the mean over both legs of the fraction of the step that each leg is on the
    ground [1], shape (number of steps,).

    Over a symmetric gait this equals the stride duty factor of ``duty_factor``. Each leg's
    contacts are found once for all steps.
    """
    contacts = [contact_intervals(traj, leg) for leg in LEGS]
    factors = []
    for step in range(int(traj.step[-1]) + 1):
        times = traj.t[traj.step == step]
        start, end = float(times[0]), float(times[-1])
        contact = 0.0
        for intervals in contacts:
            for low, high in intervals:
                contact += max(0.0, min(high, end) - max(low, start))
        factors.append(contact / (len(LEGS) * (end - start)))
    return np.array(factors)


def grf_peaks(traj: Trajectory) -> pd.DataFrame:
    """Peaks of the vertical GRF (/ m·g) of each leg's contact: one row per contact.

    Columns: ``leg``, ``t_start``, ``t_end`` [s], ``n_peaks``, ``first_peak``,
    ``second_peak`` (nan with a single peak), ``peak_ratio`` (first / second).
    """
    rows = []
    for leg in LEGS:
        for start, end in contact_intervals(traj, leg):
            inside = (traj.t >= start) & (traj.t <= end)
            force = traj.grf_y[inside, leg]
            peaks, _ = find_peaks(np.concatenate([[0.0], force, [0.0]]))
            values = force[peaks - 1] if peaks.size else np.array([force.max(initial=0.0)])
            first = float(values[0])
            second = float(values[-1]) if values.size > 1 else np.nan
            rows.append({"leg": leg, "t_start": start, "t_end": end, "n_peaks": int(values.size),
                         "first_peak": first, "second_peak": second,
                         "peak_ratio": first / second if values.size > 1 else np.nan})
    return pd.DataFrame(rows).sort_values("t_start", ignore_index=True)

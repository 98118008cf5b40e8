"""Phase of hip oscillations before and after a gait transition (paper appendix C).

The analytic signal of the detrended hip height (Hilbert transform) gives an unwrapped phase;
its time derivative, the instantaneous frequency, peaks at the transition. Straight lines
fitted to the phase before and after it (outside a guard window) give each gait's phase at the
transition instant; their difference, wrapped to (−180°, 180°], is the phase change.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.signal import detrend, hilbert

from .recording import Recording, make_recording

GUARD_S = 0.5
"""Default half-width of the window around the transition left out of the fits [s]."""
EDGE_S = 0.5
"""Default time cut from both ends of the record, where the Hilbert transform is distorted [s]."""


@dataclass(frozen=True)
class PhaseAnalysis:
    """Result of ``analyze_phase``; the arrays are on the recording's time samples.

    Attributes
    ----------
    t : ndarray
        Time [s].
    signal : ndarray
        Hip height with mean and linear trend removed [m].
    analytic : ndarray of complex
        Analytic signal of ``signal``.
    phase : ndarray
        Unwrapped phase [rad].
    frequency : ndarray
        Instantaneous frequency, dφ/dt / 2π [Hz].
    transition_time : float
        Time of the highest peak of ``frequency`` [s].
    fit_before, fit_after : tuple of float
        (slope [rad/s], phase at the transition [rad]) of the straight-line fits.
    phase_change_deg : float
        Phase after minus phase before at the transition, in (−180, 180] [deg].
    guard_s, edge_s : float
        Windows excluded from the fits [s].
    """

    t: np.ndarray
    signal: np.ndarray
    analytic: np.ndarray
    phase: np.ndarray
    frequency: np.ndarray
    transition_time: float
    fit_before: tuple[float, float]
    fit_after: tuple[float, float]
    phase_change_deg: float
    guard_s: float
    edge_s: float

    def fit_masks(self) -> tuple[np.ndarray, np.ndarray]:
        """Samples used by the fits before and after the transition."""
        return fit_masks(self.t, self.transition_time, self.guard_s, self.edge_s)


def fit_masks(t: np.ndarray, transition_time: float, guard_s: float,
              edge_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Samples of the phase fits: inside the record less ``edge_s`` at both ends, and farther
    than ``guard_s`` from the transition, before and after it."""
    inner = (t >= t[0] + edge_s) & (t <= t[-1] - edge_s)
    return inner & (t <= transition_time - guard_s), inner & (t >= transition_time + guard_s)


def wrap_degrees(angle: float) -> float:
    """An angle [deg] brought into (−180, 180]."""
    wrapped = (angle + 180.0) % 360.0 - 180.0
    return 180.0 if wrapped == -180.0 else wrapped


def _line_at(t, phase, mask, t0) -> tuple[float, float]:
    if mask.sum() < 3:
        raise ValueError("Too few samples to fit the phase on one side of the transition; "
                         "use a longer record or smaller `guard_s`/`edge_s`.")
    slope, intercept = np.polyfit(t[mask] - t0, phase[mask], 1)
    return float(slope), float(intercept)


def analyze_phase(recording: Recording | None = None, *, t: ArrayLike | None = None,
                  hip_height: ArrayLike | None = None,
                  guard_s: float = GUARD_S, edge_s: float = EDGE_S,
                  transition_time: float | None = None) -> PhaseAnalysis:
    """Phase change of the hip oscillation across a transition.

    Parameters
    ----------
    recording : Recording, optional
        A recording with ``hip_height``; or give ``t`` [s] and ``hip_height`` [m] arrays.
    guard_s : float
        Half-width of the window around the transition left out of the fits [s].
    edge_s : float
        Time cut from both ends of the record before fitting [s].
    transition_time : float, optional
        Use this transition instant [s] instead of the frequency peak.

    Returns
    -------
    PhaseAnalysis

    Raises
    ------
    ValueError
        Without a hip-height signal, for windows that leave too few samples, or bad input.
    """
    if recording is None:
        recording = make_recording(t, hip_height=hip_height)
    if recording.hip_height is None:
        raise ValueError("The phase analysis needs a `hip_height` signal.")
    for name, value in (("guard_s", guard_s), ("edge_s", edge_s)):
        if not np.isfinite(value) or value < 0:
            raise ValueError(f"`{name}` must be a non-negative time [s], got {value!r}.")
    t = recording.t
    signal = detrend(recording.hip_height - recording.hip_height.mean())
    analytic = hilbert(signal)
    phase = np.unwrap(np.angle(analytic))
    frequency = np.gradient(phase, t) / (2 * np.pi)
    inner = (t >= t[0] + edge_s) & (t <= t[-1] - edge_s)
    if transition_time is None:
        if not inner.any():
            raise ValueError("`edge_s` leaves no samples; use a longer record.")
        transition_time = float(t[inner][np.argmax(frequency[inner])])
    before, after = fit_masks(t, transition_time, guard_s, edge_s)
    fit_before = _line_at(t, phase, before, transition_time)
    fit_after = _line_at(t, phase, after, transition_time)
    change = wrap_degrees(np.degrees(fit_after[1] - fit_before[1]))
    return PhaseAnalysis(t, signal, analytic, phase, frequency, float(transition_time),
                         fit_before, fit_after, change, guard_s, edge_s)

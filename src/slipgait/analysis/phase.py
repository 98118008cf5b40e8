"""Phase of hip oscillations before and after a gait transition (paper appendix C).

The analytic signal of the detrended hip height (Hilbert transform) gives an unwrapped phase;
its time derivative, the instantaneous frequency, peaks at the transition. Straight lines
fitted to the phase before and after it (outside a guard window) give each gait's phase at the
transition instant; their difference, wrapped to (−180°, 180°], is the phase change.

A phase change is reported only for what the analysis can see (``PhaseAnalysis.finding``):
the phase must follow each line closely (a regular oscillation on both sides: a ramp or noise
has no phase to speak of), and the two lines must differ (in frequency or in phase at the
transition) by more than their scatter explains, or there was no gait change to measure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.signal import detrend, hilbert

from .recording import Recording, recording_with

GUARD_S = 0.5
"""Default half-width of the window around the transition left out of the fits [s]."""
EDGE_S = 0.5
"""Default time cut from both ends of the record, where the Hilbert transform is distorted [s]."""
REGULARITY_RAD = 1.0
"""Largest RMS scatter of the phase about each fitted line [rad] (a sixth of a cycle) of a
regular oscillation. Measured: a ramp and white noise scatter by 2–20 rad, a sinusoid with
noise at 3 dB SNR by 3–4 rad; a sinusoid at 20 dB by 0.07 rad (its phase jump found within
1°), at 10 dB by 0.23 rad (off by 45°: ``reason`` gives the scatter); the SLIP's hip height,
periodic but not sinusoidal, wobbles by 0.2–0.9 rad about the line within each cycle when the
fits reach into the transition steps."""
FREQUENCY_CHANGE = 0.05
"""Relative change of the fitted frequency that counts as a change of gait by itself."""
JUMP_SCATTERS = 3.0
"""A phase jump at the transition counts as a change of gait when it exceeds this many times
the combined scatter of the two fits."""
MIN_JUMP_DEG = 5.0
"""Smallest phase jump [deg] that counts as a change of gait whatever the scatter: the ends of
a fit window distort a steady oscillation's phase by a few degrees."""
TRANSITION = "transition"
NO_GAIT_CHANGE = "no gait change"
NO_OSCILLATION = "no oscillation"
FINDINGS = (TRANSITION, NO_GAIT_CHANGE, NO_OSCILLATION)
"""What ``analyze_phase`` can find: a transition with its phase change, a regular oscillation
whose frequency and phase do not change, or no regular oscillation at all."""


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
    fit_before : tuple of float
        (slope [rad/s], phase at the transition [rad]) of the straight line fitted before it.
    fit_after : tuple of float
        The same for the straight line fitted after it.
    phase_change_deg : float
        Phase after minus phase before at the transition, in (−180, 180] [deg]; nan unless
        ``finding`` is ``"transition"``.
    guard_s : float
        Half-width of the window around the transition left out of the fits [s].
    edge_s : float
        Time cut from each end of the record, where the Hilbert transform is distorted [s].
    scatter_before : float
        RMS of the phase about the line fitted before the transition [rad].
    scatter_after : float
        RMS of the phase about the line fitted after it [rad].
    finding : str
        One of ``FINDINGS``: ``"transition"``, ``"no gait change"`` or ``"no oscillation"``.
    reason : str
        Why, in one sentence with the numbers that decided it.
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
    scatter_before: float
    scatter_after: float
    finding: str
    reason: str

    def __repr__(self) -> str:
        """One line: the finding, and for a transition its time and phase change."""
        found = (f"transition at t = {self.transition_time:.3f} s, phase change "
                 f"{self.phase_change_deg:+.1f}°" if self.finding == "transition"
                 else self.finding)
        return f"PhaseAnalysis({found}; {self.t.size} samples, {self.t[-1] - self.t[0]:.2f} s)"

    def _repr_html_(self) -> str:
        """In a notebook: the summary above the numbers that decided it."""
        import pandas as pd

        from ..outputs import notebook_html

        return notebook_html(repr(self), pd.DataFrame([{
            "finding": self.finding, "transition t [s]": self.transition_time,
            "phase change [deg]": self.phase_change_deg,
            "scatter before [rad]": self.scatter_before, "scatter after [rad]": self.scatter_after,
            "reason": self.reason}]))

    def fit_masks(self) -> tuple[np.ndarray, np.ndarray]:
        """Samples used by the fits before and after the transition."""
        return fit_masks(self.t, self.transition_time, self.guard_s, self.edge_s)


def fit_masks(t: np.ndarray, transition_time: float, guard_s: float,
              edge_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Samples of the phase fits: inside the record less ``edge_s`` at both ends, and farther
    than ``guard_s`` from the transition, before and after it."""
    inner = (t >= t[0] + edge_s) & (t <= t[-1] - edge_s)
    return inner & (t <= transition_time - guard_s), inner & (t >= transition_time + guard_s)


def _fittable_instants(t: np.ndarray, phase: np.ndarray, guard_s: float,
                       edge_s: float) -> np.ndarray:
    """Samples that, as the transition instant, leave each fit at least three samples and one
    mean period of the whole record (so that a frequency peak of a steady oscillation near an
    end of the record is not read as a transition)."""
    inner = (t >= t[0] + edge_s) & (t <= t[-1] - edge_s)
    usable = np.flatnonzero(inner)
    if usable.size == 0:
        return inner
    cycles = abs(phase[-1] - phase[0]) / (2 * np.pi)
    period = (t[-1] - t[0]) / cycles if cycles > 0 else 0.0
    times = t[usable]
    before = np.searchsorted(times, t - guard_s, side="right")
    after = usable.size - np.searchsorted(times, t + guard_s, side="left")
    long_enough = (t - guard_s - times[0] >= period) & (times[-1] - t - guard_s >= period)
    return inner & (before >= 3) & (after >= 3) & long_enough


def wrap_degrees(angle: float) -> float:
    """An angle [deg] brought into (−180, 180]."""
    wrapped = (angle + 180.0) % 360.0 - 180.0
    return 180.0 if wrapped == -180.0 else wrapped


def _line_at(t, phase, mask, t0) -> tuple[float, float, float]:
    """(slope [rad/s], phase at ``t0`` [rad], RMS scatter about the line [rad]) of a
    least-squares line through the phase on ``mask``."""
    if mask.sum() < 3:
        raise ValueError("Too few samples to fit the phase on one side of the transition; "
                         "use a longer record or smaller `guard_s`/`edge_s`.")
    (slope, intercept), residuals, *_ = np.polyfit(t[mask] - t0, phase[mask], 1, full=True)
    scatter = np.sqrt(residuals[0] / mask.sum()) if residuals.size else 0.0
    return float(slope), float(intercept), float(scatter)


def judge(fit_before, fit_after) -> tuple[str, str]:
    """The finding (one of ``FINDINGS``) and its reason, from two ``_line_at`` fits."""
    (slope_b, phase_b, scatter_b), (slope_a, phase_a, scatter_a) = fit_before, fit_after
    for side, slope, scatter in (("before", slope_b, scatter_b), ("after", slope_a, scatter_a)):
        if slope <= 0.0:
            return NO_OSCILLATION, (f"the hip height does not oscillate {side} the transition: "
                                    f"its phase does not advance ({slope / (2 * np.pi):.2f} Hz)")
        if scatter > REGULARITY_RAD:
            return NO_OSCILLATION, (
                f"the hip height does not oscillate regularly {side} the transition: its phase "
                f"scatters by {scatter:.2f} rad about the fitted line (a regular oscillation: "
                f"at most {REGULARITY_RAD} rad) at {slope / (2 * np.pi):.2f} Hz")
    frequency_change = abs(slope_a - slope_b) / (0.5 * (slope_a + slope_b))
    jump = abs(np.angle(np.exp(1j * (phase_a - phase_b))))
    scatter = float(np.hypot(scatter_b, scatter_a))
    allowed = max(JUMP_SCATTERS * scatter, np.radians(MIN_JUMP_DEG))
    numbers = (f"frequency {slope_b / (2 * np.pi):.2f} → {slope_a / (2 * np.pi):.2f} Hz "
               f"({frequency_change:.1%}), phase jump {np.degrees(jump):.1f}° against a scatter "
               f"of {np.degrees(scatter):.1f}°")
    if frequency_change < FREQUENCY_CHANGE and jump <= allowed:
        return NO_GAIT_CHANGE, f"one steady oscillation throughout: {numbers}"
    return TRANSITION, numbers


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
        Its ``finding`` says whether there was a transition to measure (``phase_change_deg``
        is nan otherwise) and ``reason`` why.

    Raises
    ------
    ValueError
        Without a hip-height signal, for windows that leave too few samples, or bad input.

    Examples
    --------
    >>> import slipgait as sg
    >>> phase = sg.analyze_phase(sg.load_recording(sg.sample_recording()))
    >>> round(float(phase.phase_change_deg), 1)  # degrees
    105.1
    """
    recording = recording_with("hip_height", recording, t, hip_height)
    for name, value in (("guard_s", guard_s), ("edge_s", edge_s)):
        if not np.isfinite(value) or value < 0:
            raise ValueError(f"`{name}` must be a non-negative time [s], got {value!r}.")
    t = recording.t
    signal = detrend(recording.hip_height - recording.hip_height.mean())
    analytic = hilbert(signal)
    phase = np.unwrap(np.angle(analytic))
    frequency = np.gradient(phase, t) / (2 * np.pi)
    if transition_time is None:
        candidates = _fittable_instants(t, phase, guard_s, edge_s)
        if not candidates.any():
            raise ValueError("`edge_s` and `guard_s` leave too few samples to fit the phase on "
                             "both sides of any instant; use a longer record.")
        transition_time = float(t[candidates][np.argmax(frequency[candidates])])
    before, after = fit_masks(t, transition_time, guard_s, edge_s)
    fit_before = _line_at(t, phase, before, transition_time)
    fit_after = _line_at(t, phase, after, transition_time)
    finding, reason = judge(fit_before, fit_after)
    change = wrap_degrees(np.degrees(fit_after[1] - fit_before[1]))
    return PhaseAnalysis(t, signal, analytic, phase, frequency, float(transition_time),
                         fit_before[:2], fit_after[:2],
                         change if finding == TRANSITION else np.nan, guard_s, edge_s,
                         fit_before[2], fit_after[2], finding, reason)

"""Touchdown instants and angles of attack from the angle of one limb (paper appendix B).

The limb swings forward fast and rotates back slowly in stance; at foot impact its angular
velocity drops sharply. Touchdowns are the sharpest drops of angular velocity after each swing;
the angle there, measured from the vertical, becomes the angle of attack from the horizontal.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.signal import find_peaks

from .recording import Recording, recording_with

SWING_PROMINENCE = 0.15
"""A swing is a peak of forward angular velocity standing out by this fraction of the trace's
velocity range, 1st to 99th percentile (``scipy.signal.find_peaks`` prominence): each swing is
judged by its own height, so slow walking swings before fast running ones are found too."""
SWING_FRACTION = 0.5
"""A swing ends where its angular velocity falls below this fraction of its own peak."""
INTERVAL_SPREAD = (0.5, 1.8)
"""Touchdown intervals outside these multiples of their median make the sequence implausible
(a missed swing, a held limb): it is reported with a warning."""
LINE_SAMPLES = 4
"""Samples on each side of a touchdown used to refine its angle by two straight lines."""


@dataclass(frozen=True)
class TouchdownAnalysis:
    """Result of ``detect_touchdowns``.

    Attributes
    ----------
    t : ndarray
        Time [s].
    angle : ndarray
        Limb angle from the vertical [deg].
    angular_velocity : ndarray
        d(angle)/dt [deg/s].
    touchdown_times : ndarray
        Touchdown instants [s].
    touchdown_angles : ndarray
        Limb angle from the vertical at touchdown [deg].
    alpha : ndarray
        Angle of attack from the horizontal, 90° − touchdown angle [deg].
    alpha_change : ndarray
        ``alpha`` minus its mean over the reference touchdowns (steady walking) [deg].
    """

    t: np.ndarray
    angle: np.ndarray
    angular_velocity: np.ndarray
    touchdown_times: np.ndarray
    touchdown_angles: np.ndarray
    alpha: np.ndarray
    alpha_change: np.ndarray

    def __repr__(self) -> str:
        """One line: how many touchdowns, and the range of the angle of attack."""
        span = (f", alpha {np.min(self.alpha):.1f}–{np.max(self.alpha):.1f}°"
                if self.alpha.size else "")
        return (f"TouchdownAnalysis({self.touchdown_times.size} touchdowns over "
                f"{self.t[-1] - self.t[0]:.2f} s{span})")

    def _repr_html_(self) -> str:
        """In a notebook: the summary above one row per touchdown."""
        import pandas as pd

        from ..outputs import notebook_html

        return notebook_html(repr(self), pd.DataFrame({
            "t [s]": self.touchdown_times, "limb angle from vertical [deg]": self.touchdown_angles,
            "alpha [deg]": self.alpha, "change vs steady walking [deg]": self.alpha_change}))


def _refined_angle(t, angle, i):
    """Angle at the kink near sample i: where the lines through the last swing samples and
    the first stance samples meet (the sample's own angle when that fails)."""
    before = slice(max(i - LINE_SAMPLES, 0), i + 1)
    after = slice(i, min(i + LINE_SAMPLES + 1, t.size))
    if before.stop - before.start < 2 or after.stop - after.start < 2:
        return float(angle[i]), float(t[i])
    swing = np.polyfit(t[before], angle[before], 1)
    stance = np.polyfit(t[after], angle[after], 1)
    if np.isclose(swing[0], stance[0]):
        return float(angle[i]), float(t[i])
    t_kink = (stance[1] - swing[1]) / (swing[0] - stance[0])
    if not t[max(i - 1, 0)] <= t_kink <= t[min(i + 1, t.size - 1)]:
        return float(angle[i]), float(t[i])
    return float(np.polyval(stance, t_kink)), float(t_kink)


def _swing_ends(velocity: np.ndarray) -> np.ndarray:
    """Last sample of each swing: after each prominent peak of forward angular velocity, the
    sample before it falls below ``SWING_FRACTION`` of that peak."""
    spread = np.percentile(velocity, 99) - np.percentile(velocity, 1)  # robust to spikes
    swings, _ = find_peaks(velocity, prominence=SWING_PROMINENCE * spread)
    ends = []
    for peak in swings[velocity[swings] > 0]:
        below = np.flatnonzero(velocity[peak:] < SWING_FRACTION * velocity[peak])
        ends.append(peak + below[0] - 1 if below.size else velocity.size - 2)
    return np.unique(ends)


def _check_plausible(times: np.ndarray) -> None:
    """Warn when a touchdown interval stands out from both its neighbours (longer than
    ``INTERVAL_SPREAD[1]`` times the longer one: a missed swing or a held limb; shorter than
    ``INTERVAL_SPREAD[0]`` times the shorter one: a spurious touchdown). A change of gait,
    where the intervals change once and stay, is not flagged."""
    if times.size < 3:
        return
    intervals = np.diff(times)
    before, after = np.r_[intervals[1], intervals[:-1]], np.r_[intervals[1:], intervals[-2]]
    low, high = INTERVAL_SPREAD
    odd = (intervals > high * np.maximum(before, after)) | \
          (intervals < low * np.minimum(before, after))
    if odd.any():
        first = int(np.flatnonzero(odd)[0])
        warnings.warn(f"irregular touchdown intervals: {int(odd.sum())} of {intervals.size} "
                      f"differ from both neighbours by more than {low:g}–{high:g}× (the first "
                      f"after t = {times[first]:.3g} s, {intervals[first]:.3g} s long); check "
                      "the detected touchdowns.", UserWarning, stacklevel=3)


def detect_touchdowns(recording: Recording | None = None, *, t: ArrayLike | None = None,
                      limb_angle: ArrayLike | None = None,
                      reference_steps: int = 3) -> TouchdownAnalysis:
    """Touchdowns and angles of attack from a limb-angle trace.

    Parameters
    ----------
    recording : Recording, optional
        A recording with ``limb_angle`` (from the vertical, positive forward, [deg]); or give
        ``t`` [s] and ``limb_angle`` arrays.
    reference_steps : int
        Touchdowns at the start taken as steady walking, the reference of ``alpha_change``.

    Raises
    ------
    ValueError
        Without a limb-angle signal, or when fewer than two swings are found.
    """
    recording = recording_with("limb_angle", recording, t, limb_angle)
    if not isinstance(reference_steps, int) or reference_steps < 1:
        raise ValueError(f"`reference_steps` must be a positive integer, got {reference_steps!r}.")
    t, angle = recording.t, recording.limb_angle
    velocity = np.gradient(angle, t)
    deceleration = -np.gradient(velocity, t)
    ends = _swing_ends(velocity)
    peaks, _ = find_peaks(deceleration)
    times, angles = [], []
    backward = np.flatnonzero(velocity < 0)
    for end in ends:
        later = backward[backward > end]
        stance_start = int(later[0]) if later.size else t.size - 1
        following = peaks[(peaks > end - LINE_SAMPLES) & (peaks <= stance_start + LINE_SAMPLES)]
        if following.size == 0:
            continue
        i = int(following[np.argmax(deceleration[following])])
        value, when = _refined_angle(t, angle, i)
        angles.append(value)
        times.append(when)
    if len(times) < 2:
        raise ValueError(f"Found {len(times)} touchdown(s); the limb-angle trace needs at least "
                         "two swings (angle from the vertical, positive forward).")
    _check_plausible(np.array(times))
    touchdown_angles = np.array(angles)
    alpha = 90.0 - touchdown_angles
    reference = alpha[:min(reference_steps, alpha.size)].mean()
    return TouchdownAnalysis(t, angle, velocity, np.array(times), touchdown_angles, alpha,
                             alpha - reference)

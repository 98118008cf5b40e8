"""A sample recording shipped with the package, so that every ``analyze`` example runs: the
hip height and one limb's angle of a simulated walk → run transition, with measurement noise,
as a motion-capture system would give them.

Made by ``make_sample_recording`` (``python -m slipgait.samples`` rewrites the shipped file):
the paper's constant-Froude walk → run transition at 840 J and Δα = 1° on the 61 × 61 grid of
the calibration screening (α every 0.25°), sampled at 200 Hz, with Gaussian noise of 0.5 mm on
the hip height and 0.05° on the limb angle (seed 1), the noise of a marker-based system.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

import numpy as np
import pandas as pd

from .outputs import write_frame_csv

SAMPLE_RATE_HZ = 200.0
"""Samples per second of the sample recording."""
HIP_NOISE_M = 0.0005
"""Standard deviation of the noise on the hip height [m]."""
ANGLE_NOISE_DEG = 0.05
"""Standard deviation of the noise on the limb angle [deg]."""


def sample_recording() -> Path:
    """The shipped sample recording: a CSV with columns ``time`` [s], ``hip_height`` [m] and
    ``limb_angle`` [deg from the vertical, positive forward], for ``analysis.load_recording``
    and ``slipgait analyze``."""
    return Path(str(files("slipgait") / "data" / "recording.csv"))


def limb_angle(t: np.ndarray, x: np.ndarray, y: np.ndarray, foot: np.ndarray) -> np.ndarray:
    """Angle from the vertical [deg], positive forward, of the leg whose foot is at ``foot``
    [m] (nan in swing): in stance the line from the hip (x, y) to the foot; in swing a smooth
    forward swing (half a cosine) from the angle at lift-off to the angle at the next
    touchdown, held where a swing has no stance on one side."""
    angle = np.degrees(np.arctan2(foot - x, y))
    stance = np.isfinite(angle)
    edges = np.flatnonzero(np.diff(stance.astype(int)))
    for start in (edges + 1)[~stance[edges + 1]] if edges.size else ():
        later = np.flatnonzero(stance[start:])
        end = start + later[0] if later.size else len(t)
        before = angle[start - 1]
        after = angle[end] if end < len(t) else before
        span = t[min(end, len(t) - 1)] - t[start - 1]
        share = (t[start:end] - t[start - 1]) / span if span > 0 else np.ones(end - start)
        angle[start:end] = before + (after - before) * 0.5 * (1 - np.cos(np.pi * share))
    first = np.flatnonzero(np.isfinite(angle))
    angle[:first[0]] = angle[first[0]] if first.size else 0.0
    return angle


def make_sample_recording(path: str | Path | None = None, seed: int = 1) -> pd.DataFrame:
    """Simulate the sample recording (see the module docstring) and write it to ``path`` (the
    shipped file by default); returns the table."""
    from .comparison import PaperStrategy
    from .maps import Grid
    from .transitions import plan_transition

    result = plan_transition(840.0, 1.0, "walk", PaperStrategy.CONSTANT_FROUDE.strategy,
                             grid=Grid(n_r=61, n_vy=61, alpha_step=0.25))
    traj = result.trajectory
    keep = np.concatenate([[True], np.diff(traj.t) > 0])  # one sample per time (events)
    t, x, y, foot = traj.t[keep], traj.x[keep], traj.y[keep], traj.foot_x[keep, 0]
    time = np.arange(0.0, t[-1], 1.0 / SAMPLE_RATE_HZ)
    rng = np.random.default_rng(seed)
    table = pd.DataFrame({
        "time": time,
        "hip_height": np.interp(time, t, y) + rng.normal(0.0, HIP_NOISE_M, time.size),
        "limb_angle": np.interp(time, t, limb_angle(t, x, y, foot))
        + rng.normal(0.0, ANGLE_NOISE_DEG, time.size)})
    write_frame_csv(table.round({"time": 3, "hip_height": 5, "limb_angle": 3}),
                    sample_recording() if path is None else Path(path))
    return table


if __name__ == "__main__":
    make_sample_recording()
    print(f"wrote {sample_recording()}")

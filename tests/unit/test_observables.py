"""Observables on hand-built trajectories with known answers."""

import numpy as np
import pandas as pd
import pytest

from slipgait import SLIPParams, Trajectory
from slipgait.observables import (contact_intervals, duty_factor, froude_at_section,
                                  froude_mean_speed, grf_peaks, hip_amplitude, hip_excursion_pp,
                                  step_duty_factors, step_lengths)

P = SLIPParams()


def hand_built():
    """Two steps of 1 s at 1.5 m/s, height 0.95 ± 0.03 m; leg 0 stands 0–0.7 s and 1.3–2 s,
    leg 1 stands 0.3–1.7 s; a two-hump force on leg 1 during its stance."""
    t = np.linspace(0.0, 2.0, 2001)
    n = t.size
    x = 1.5 * t
    y = 0.95 + 0.03 * np.cos(2 * np.pi * t)
    foot = np.full((n, 2), np.nan)
    leg0 = (t <= 0.7) | (t >= 1.3)
    leg1 = (t >= 0.3) & (t <= 1.7)
    foot[leg0, 0] = 0.0
    foot[leg1, 1] = 1.0
    force = np.zeros((n, 2))
    s = (t[leg1] - 0.3) / 1.4
    force[leg1, 1] = P.m * P.g * (np.sin(np.pi * s) + 0.4 * np.sin(3 * np.pi * s))
    events = pd.DataFrame([
        (0, 0.0, "midstance", 0.0), (0, 0.3, "touchdown", 0.45), (0, 0.7, "rear_liftoff", 1.05),
        (0, 1.0, "midstance", 1.5), (1, 1.3, "touchdown", 1.95), (1, 1.7, "rear_liftoff", 2.55),
        (1, 2.0, "midstance", 3.0)], columns=["step", "t", "kind", "x"])
    return Trajectory(E=820.0, params=P, t=t, x=x, y=y, vx=np.full(n, 1.5),
                      vy=np.gradient(y, t), phase=np.ones(n, np.int8),
                      step=(t >= 1.0).astype(int), foot_x=foot, force_x=np.zeros((n, 2)),
                      force_y=force, events=events, steps=pd.DataFrame())


def test_duty_factor_of_hand_built_contacts():
    traj = hand_built()
    assert contact_intervals(traj, 0) == [(0.0, 0.7), (1.3, 2.0)]
    assert contact_intervals(traj, 1) == [(0.3, 1.7)]
    assert duty_factor(traj, 0) == pytest.approx(0.7)
    assert duty_factor(traj, 1) == pytest.approx(0.7)
    # each step: leg 0 stands 0.7 s of its 1 s, leg 1 0.7 s (0.3–1.0, then 1.0–1.7)
    np.testing.assert_allclose(step_duty_factors(traj), [0.7, 0.7], atol=0.01)


def test_hip_excursion_and_step_length():
    traj = hand_built()
    assert hip_excursion_pp(traj) == pytest.approx(0.06, abs=1e-6)
    assert hip_amplitude(traj) == pytest.approx(0.03, abs=1e-6)  # the paper's: half of it
    np.testing.assert_allclose(step_lengths(traj), [1.5, 1.5])


def test_froude_definitions_on_known_states():
    assert froude_at_section(1.0, 1.0, P) == pytest.approx(1.0 / 9.81)
    assert froude_at_section(2.0, 0.5, P) == pytest.approx(16.0 / 9.81)
    assert froude_mean_speed(hand_built()) == pytest.approx(1.5**2 / 9.81)


def test_grf_peaks_find_both_humps():
    peaks = grf_peaks(hand_built())
    leg1 = peaks[peaks.leg == 1].iloc[0]
    assert leg1.n_peaks == 2
    assert leg1.peak_ratio == pytest.approx(1.0, abs=1e-3)  # symmetric humps

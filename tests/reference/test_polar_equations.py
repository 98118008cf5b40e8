"""The paper's polar equations of motion (appendix A) against the Cartesian kernels.

Single stance (eq. s-chart) and double stance (eq. d-chart) are written here in the paper's
variables: leg length r, angle θ of the front leg from the horizontal growing clockwise, origin
at the front foot, ``x = −r cos θ``, ``y = r sin θ``.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import slipgait as sg
from slipgait import Phase

P = sg.SLIPParams()
POSITION_TOLERANCE = 1e-8
"""Largest allowed difference of body position [m], as for the step map (docs/numerics.md,
'What the tests check')."""


def polar_rhs(rear_distance):
    """Paper's equations; ``rear_distance`` is x_TO (None in single stance)."""
    k_m = P.k / P.m

    def rhs(_t, z):
        r, theta, r_dot, theta_dot = z
        r_ddot = k_m * (P.r0 - r) + r * theta_dot**2 - P.g * math.sin(theta)
        theta_ddot = -(2 * r_dot * theta_dot + P.g * math.cos(theta)) / r
        if rear_distance is not None:
            r_rear = math.sqrt(r**2 + rear_distance**2 - 2 * r * rear_distance * math.cos(theta))
            stretch = 1 - P.r0 / r_rear
            r_ddot += k_m * stretch * (rear_distance * math.cos(theta) - r)
            theta_ddot -= k_m * stretch * rear_distance * math.sin(theta) / r
        return [r_dot, theta_dot, r_ddot, theta_ddot]

    return rhs


def to_polar(x, y, vx, vy, foot):
    dx = x - foot
    r = math.hypot(dx, y)
    theta = math.atan2(y, -dx)
    return [r, theta, (dx * vx + y * vy) / r, (vx * math.sin(theta) + vy * math.cos(theta)) / r]


def polar_positions(z):
    r, theta = z[0], z[1]
    return -r * np.cos(theta), r * np.sin(theta)


@pytest.fixture(scope="module")
def walking_trajectory():
    return sg.simulate(820.0, 0.97, 0.0, [69.0])


@pytest.mark.parametrize("phase", [Phase.SINGLE_STANCE, Phase.DOUBLE_STANCE])
def test_polar_equations_give_the_kernel_trajectory(walking_trajectory, phase):
    tr = walking_trajectory
    front = 1  # leg 1 is the new (front) leg of step 0
    if phase == Phase.SINGLE_STANCE:
        mask = (tr.phase == phase) & ~np.isnan(tr.foot_x[:, front])
        rear_distance = None
    else:
        mask = tr.phase == phase
    index = np.nonzero(mask)[0]
    foot = tr.foot_x[index[0], front]
    if phase == Phase.DOUBLE_STANCE:
        rear_distance = foot - tr.foot_x[index[0], 0]
    start = index[0]
    z0 = to_polar(tr.x[start], tr.y[start], tr.vx[start], tr.vy[start], foot)
    times = tr.t[index]
    sol = solve_ivp(polar_rhs(rear_distance), (times[0], times[-1]), z0, method="DOP853",
                    rtol=1e-12, atol=1e-12, t_eval=times)
    x_rel, y = polar_positions(sol.y)
    assert len(times) > 5
    np.testing.assert_allclose(x_rel + foot, tr.x[index], atol=POSITION_TOLERANCE, rtol=0)
    np.testing.assert_allclose(y, tr.y[index], atol=POSITION_TOLERANCE, rtol=0)

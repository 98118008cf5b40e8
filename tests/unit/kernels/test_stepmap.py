"""The step map's phases and batched layouts, called as the kernels take them."""

import math

import numpy as np

from slipgait import Outcome, SLIPParams
from slipgait.kernels.dynamics import touchdown_at
from slipgait.kernels.integrator import WORKSPACE_ROWS, Tolerances
from slipgait.kernels.model import Model
from slipgait.kernels.recording import no_recorder
from slipgait.kernels.stepmap import (DURATION, R_NEXT, VX_NEXT, VY_NEXT, AngleScan,
                                      double_stance, step_map, step_map_angles_batch,
                                      step_map_batch)
from slipgait.section import vx_from_energy

P = SLIPParams()
MODEL = Model(P.m, P.k, P.r0, P.g)
TOL = Tolerances(1e-10, 1e-12, 0.05, 10.0)
LOADING = 0


def test_both_legs_lifting_off_together_is_double_to_flight():
    """A symmetric double stance rising straight up: both legs reach r0 at the same instant."""
    touchdown = touchdown_at(math.radians(70.0), MODEL, LOADING)
    state = np.array([0.0, 0.9, 0.0, 0.5])
    failure, _, _ = double_stance(state, 0.0, 1e-3, np.array([-0.3, 0.3]), MODEL, touchdown,
                                  TOL, no_recorder(), np.empty((WORKSPACE_ROWS, 4)))
    assert failure == Outcome.DOUBLE_TO_FLIGHT
    state = np.array([0.0, 0.9, 0.2, 0.5])  # moving forward: the rear leg lifts first
    failure, _, _ = double_stance(state, 0.0, 1e-3, np.array([-0.3, 0.3]), MODEL, touchdown,
                                  TOL, no_recorder(), np.empty((WORKSPACE_ROWS, 4)))
    assert failure == 0


def test_batched_outputs_hold_step_map_results_in_their_rows():
    r, vy = np.array([0.97, 0.95, 0.5]), np.array([0.0, 0.1, 0.0])
    vx = vx_from_energy(840.0, r, vy, P)  # nan for the infeasible third state
    alpha = np.radians([68.0, 75.0, 70.0])
    outcome, values = np.empty(3, dtype=np.int8), np.empty((4, 3))
    step_map_batch(r, vy, vx, alpha, MODEL, LOADING, TOL, outcome, values)
    for i in range(2):
        code, r1, vy1, vx1, t = step_map(r[i], vy[i], vx[i], alpha[i], MODEL, LOADING, TOL,
                                         no_recorder())
        assert outcome[i] == code
        assert [values[R_NEXT, i], values[VY_NEXT, i], values[VX_NEXT, i],
                values[DURATION, i]] == [r1, vy1, vx1, t] or math.isnan(r1)
    assert outcome[2] == Outcome.INFEASIBLE and np.isnan(values[:, 2]).all()
    grid_outcome, grid_values = np.empty((3, 3), dtype=np.int8), np.empty((3, 4, 3))
    step_map_angles_batch(r, vy, vx, alpha, MODEL, LOADING, TOL, AngleScan(1024, 1),
                          grid_outcome, grid_values)
    assert np.array_equal(np.diag(grid_outcome), outcome)
    assert np.array_equal(grid_values[[0, 1], :, [0, 1]], values[:, :2].T, equal_nan=True)
    assert (grid_outcome[2] == Outcome.INFEASIBLE).all()

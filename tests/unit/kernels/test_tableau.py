"""The DOP853 coefficients satisfy the order conditions they promise (checked in exact-enough
floating point): consistent stages, 8th-order quadrature, the low-order tree conditions, and
error estimators that vanish on constant derivatives."""

import math

import numpy as np
import pytest

from slipgait.kernels.tableau import A, C, E3, E5, N_STAGES, N_STAGES_EXTENDED, ORDER

B = A[N_STAGES, :N_STAGES]
"""The 8th-order weights (row N_STAGES of A)."""
TOL = 1e-13


def test_stage_times_are_the_row_sums():
    for i in range(1, N_STAGES_EXTENDED):
        assert A[i, :i].sum() == pytest.approx(C[i], abs=TOL), i
    assert np.all(np.triu(A) == 0.0)  # explicit: no stage depends on itself or later ones


@pytest.mark.parametrize("k", range(1, ORDER + 1))
def test_weights_integrate_polynomials_to_order_eight(k):
    c = C[:N_STAGES]
    assert B @ c ** (k - 1) == pytest.approx(1.0 / k, abs=TOL)


def test_tree_conditions_to_order_four():
    a, c = A[:N_STAGES, :N_STAGES], C[:N_STAGES]
    assert B @ (a @ c) == pytest.approx(1 / 6, abs=TOL)
    assert B @ (c * (a @ c)) == pytest.approx(1 / 8, abs=TOL)
    assert B @ (a @ c**2) == pytest.approx(1 / 12, abs=TOL)
    assert B @ (a @ (a @ c)) == pytest.approx(1 / 24, abs=TOL)


def test_higher_trees_along_the_chain():
    """The tall trees b·A^(k−1)·c = 1/(k+1)! hold to order 8 too."""
    a, c = A[:N_STAGES, :N_STAGES], C[:N_STAGES]
    vector = c.copy()
    for order in range(2, ORDER + 1):
        assert B @ vector == pytest.approx(1 / math.factorial(order), abs=TOL), order
        vector = a @ vector


def test_error_estimators_vanish_for_a_constant_derivative():
    assert E5.sum() == pytest.approx(0.0, abs=TOL)
    assert E3.sum() == pytest.approx(0.0, abs=TOL)
    assert np.abs(E5).max() > 1e-3 and np.abs(E3).max() > 1e-3  # and are not zero

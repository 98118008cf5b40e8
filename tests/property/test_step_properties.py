"""Properties of the step map on arbitrary states of S (hypothesis)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import slipgait as sg
from slipgait.section import r_range, total_energy

P = sg.SLIPParams()
ENERGY_TOLERANCE = 1e-9


@st.composite
def states(draw):
    """(E, r, vy, alpha) with (r, vy) in the feasible region of S at E."""
    E = draw(st.floats(780.0, 900.0))
    low, high = r_range(E, P)
    r = draw(st.floats(low, high))
    reach = np.sqrt(max(2 / P.m * (E - 0.5 * P.k * (P.r0 - r) ** 2 - P.m * P.g * r), 0.0))
    vy = draw(st.floats(-1.0, 1.0)) * reach * (1 - 1e-9)
    alpha = draw(st.floats(55.0, 90.0))
    return E, r, vy, alpha


@settings(max_examples=150, deadline=None)
@given(states())
def test_completed_step_conserves_energy(state):
    E = state[0]
    res = sg.step(*state)
    if res.outcome.is_gait:
        assert abs(total_energy(res.r, res.vy, res.vx, P) - E) / E < ENERGY_TOLERANCE
    else:
        assert np.isnan(res.r) and np.isnan(res.vy)


@settings(max_examples=100, deadline=None)
@given(states(), st.floats(0.0, 400.0))
def test_a_step_with_a_retracting_leg_conserves_energy(state, retraction_rate):
    """Retraction moves only where the massless swing leg lands, never the body's energy."""
    E = state[0]
    params = sg.SLIPParams(retraction_rate=retraction_rate)
    res = sg.step(*state, params=params)
    if res.outcome.is_gait:
        assert abs(total_energy(res.r, res.vy, res.vx, params) - E) / E < ENERGY_TOLERANCE


@settings(max_examples=60, deadline=None)
@given(st.lists(states(), min_size=1, max_size=8))
def test_step_and_step_batch_agree(batch):
    E, r, vy, alpha = map(np.array, zip(*batch))
    codes, r1, vy1 = sg.step_batch(E, r, vy, alpha)
    for i, state in enumerate(batch):
        res = sg.step(*state)
        assert codes[i] == res.outcome
        np.testing.assert_array_equal([r1[i], vy1[i]], [res.r, res.vy])

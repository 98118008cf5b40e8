"""The compiled apex map of running against the independent scipy DOP853 reference
(docs/numerics.md, 'What the tests check'), for both stances and both laws it takes."""

from collections import Counter

import numpy as np
import pytest

from slipgait import Outcome, SLIPParams
from slipgait.apex import apex_energy, apex_step, foot_height

from .scipy_reference import reference_apex_step

N_APEXES = 80
HEIGHT_TOLERANCE = 1e-8
"""Largest allowed |Δy_next| [m], as for the step map's next states."""
BOUNDARY_PROBE_DEG = 1e-5
"""A disagreement of outcomes counts as at an outcome boundary when the kernel's outcome
changes within this many degrees of the angle."""


def _random_apexes(n, seed):
    """Apexes at the energies of 3 and 5 m/s at 1 m (their figures), angles of 58–74° and
    heights between the foot's height and 2.2 m (the attracted heights of their Fig. 3)."""
    rng = np.random.default_rng(seed)
    E = np.where(rng.random(n) < 0.5, apex_energy(3.0), apex_energy(5.0))
    alpha = rng.uniform(58.0, 74.0, n)
    p = SLIPParams()
    top = np.minimum(2.2, E / (p.m * p.g) - 0.02)
    low = foot_height(alpha, p) + 0.005
    return E, low + rng.random(n) * (top - low), alpha


@pytest.mark.parametrize("legs", ["monopod", "bipedal"])
@pytest.mark.parametrize("law, rate", [("held", 0.0), ("retract-from-apex", 50.0)])
def test_apex_map_agrees_with_the_reference(legs, law, rate):
    """Outcomes agree away from outcome boundaries; next apex heights and landing angles to
    1e-8; the sample holds runs and failures."""
    params = SLIPParams(swing_law=law, retraction_rate=rate)
    E, y, alpha = _random_apexes(N_APEXES, seed=5)
    ours = apex_step(E, y, alpha, params, legs=legs)
    compared, seen = 0, Counter()
    for i in range(N_APEXES):
        outcome, y_ref, landing_ref = reference_apex_step(E[i], y[i], alpha[i], params, legs)
        seen[outcome] += 1
        if outcome != ours.outcome[i]:
            nearby = apex_step(E[i], y[i], alpha[i] + np.array([-1, 1]) * BOUNDARY_PROBE_DEG,
                               params, legs=legs).outcome
            assert np.any(nearby != ours.outcome[i]), (E[i], y[i], alpha[i], outcome)
            continue
        if outcome == Outcome.RUN:
            assert abs(ours.y_next[i] - y_ref) <= HEIGHT_TOLERANCE
            assert abs(ours.landing_angle[i] - landing_ref) <= HEIGHT_TOLERANCE
            compared += 1
    assert compared >= 15 and sum(n for o, n in seen.items() if not o.is_gait) >= 5, seen

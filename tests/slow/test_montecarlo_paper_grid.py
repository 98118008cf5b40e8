"""Robustness by simulation on the paper grid (slow: about a minute per gait with the maps
cached, more to compute them; run with -m slow).

Kept out of CI; its measured numbers are in the Monte Carlo issue's closing note and the README.
"""

import pytest

from slipgait.maps import Grid
from slipgait.montecarlo import monte_carlo

SURVIVAL_INSIDE_RHO = 0.99


@pytest.mark.slow
@pytest.mark.parametrize("gait, energy", [("walk", 820.0), ("run", 860.0)])
def test_walkers_inside_rho_keep_their_gait_for_100_steps(gait, energy):
    result = monte_carlo(energy, gait, 1.0, "interval", 1200, 100, seed=1, grid=Grid.paper())
    robust, viable, outside = result["survival_rate"].values
    print(gait, energy, robust, viable, outside)
    assert robust >= SURVIVAL_INSIDE_RHO
    assert robust > viable > outside

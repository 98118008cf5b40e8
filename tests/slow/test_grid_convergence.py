"""Grid convergence of robust areas (slow: about 8 minutes on 2 cores; run with -m slow).

Kept out of CI; its measured numbers are in the regions issue's closing note.
"""

import dataclasses

import pytest

from slipgait.maps import Grid, compute_maps
from slipgait.regions import compute_regions

ENERGY = 820.0
DELTA_ALPHA = 1.0
MAX_RELATIVE_CHANGE = 0.05


@pytest.mark.slow
def test_robust_areas_converge_when_the_grid_is_refined():
    coarse = Grid.paper()
    fine = dataclasses.replace(coarse, n_r=2 * coarse.n_r - 1, n_vy=2 * coarse.n_vy - 1,
                               alpha_step=coarse.alpha_step / 2)
    areas = {}
    for name, grid in (("coarse", coarse), ("fine", fine)):
        regions = compute_regions(compute_maps([ENERGY], grid), DELTA_ALPHA)
        areas[name] = {gait: float(regions[f"fraction_robust_{gait}"].squeeze())
                       for gait in ("walk", "run")}
    print(areas)
    for gait in ("walk", "run"):
        change = abs(areas["fine"][gait] - areas["coarse"][gait]) / areas["coarse"][gait]
        assert change < MAX_RELATIVE_CHANGE, (gait, areas)

import numpy as np
import pytest

import slipgait as sg
from slipgait import Outcome
from slipgait.gaits import robust_froude_range, stability_multipliers, symmetric_gaits
from slipgait.maps import Grid, compute_maps
from slipgait.regions import compute_regions

SCAN = Grid(n_r=2, n_vy=2, alpha_min=55.0, alpha_max=90.0, alpha_step=0.5)


@pytest.fixture(scope="module")
def gaits_840():
    return symmetric_gaits(840.0, "all", n_r=25, grid=SCAN)


def test_finds_walking_and_running(gaits_840):
    counts = gaits_840.groupby("gait").size()
    assert counts["walk"] >= 3 and counts["run"] >= 3


def test_each_gait_is_a_fixed_point(gaits_840):
    codes = {"walk": Outcome.WALK, "run": Outcome.RUN, "grounded_run": Outcome.GROUNDED_RUN}
    for row in gaits_840.itertuples():
        res = sg.step(840.0, row.r, 0.0, row.alpha)
        assert res.outcome == codes[row.gait]
        assert abs(res.r - row.r) < 1e-9 and abs(res.vy) < 1e-10


def test_observables_are_plausible(gaits_840):
    walk = gaits_840[gaits_840.gait == "walk"]
    run = gaits_840[gaits_840.gait == "run"]
    assert walk.duty_factor.between(0.5, 1.0).all()  # double support: each foot > half
    assert run.duty_factor.between(0.0, 0.5).all()   # flight: each foot < half
    assert (gaits_840.hip_excursion_pp > 0).all()
    np.testing.assert_allclose(gaits_840.step_length / gaits_840.period,
                               np.sqrt(gaits_840.froude_mean_speed * 9.81), rtol=1e-9)


def test_multipliers_match_an_independent_estimate(gaits_840):
    """Forward differences with another step agree with the central-difference multipliers.

    Forward differences err by O(h) times the map's curvature: ~1e-4 at h = 1e-6 here.
    """
    row = gaits_840[gaits_840.gait == "walk"].iloc[len(gaits_840[gaits_840.gait == "walk"]) // 2]
    h = 1e-6
    base = sg.step(840.0, row.r, 0.0, row.alpha)
    dr = sg.step(840.0, row.r + h, 0.0, row.alpha)
    dv = sg.step(840.0, row.r, h, row.alpha)
    jacobian = np.array([[(dr.r - base.r) / h, (dv.r - base.r) / h],
                         [(dr.vy - base.vy) / h, (dv.vy - base.vy) / h]])
    independent = np.sort_complex(np.linalg.eigvals(jacobian))
    multipliers, on_boundary = stability_multipliers(840.0, row.r, row.alpha, sg.SLIPParams())
    np.testing.assert_allclose(np.sort_complex(multipliers), independent, atol=1e-3)
    assert not on_boundary


def test_multipliers_are_never_differenced_across_an_outcome_boundary():
    """At α = 75° and 840 J the step from (r, 0) turns from running to grounded running near
    r = 0.9306 m: locate it, then take multipliers a hair inside the running side."""
    from scipy.optimize import brentq

    p, alpha = sg.SLIPParams(), 75.0
    code = lambda r: float(sg.step(840.0, r, 0.0, alpha).outcome == sg.Outcome.RUN) - 0.5
    boundary = brentq(code, 0.9300, 0.9315, xtol=1e-12)
    inside = boundary - 5e-7 if code(boundary - 5e-7) > 0 else boundary + 5e-7
    near, flagged = stability_multipliers(840.0, inside, alpha, p)
    away = inside + 2e-5 * np.sign(inside - boundary)  # well inside running: central
    reference, away_flagged = stability_multipliers(840.0, away, alpha, p)
    assert flagged and not away_flagged
    assert np.all(np.isfinite(near)) and np.max(np.abs(near)) < 10
    np.testing.assert_allclose(np.sort(np.abs(near)), np.sort(np.abs(reference)), atol=0.05)


def test_robust_flag_from_regions(tmp_path):
    grid = Grid(n_r=21, n_vy=21, alpha_min=55.0, alpha_max=90.0, alpha_step=0.5)
    regions = compute_regions(compute_maps([840.0], grid, cache_dir=tmp_path), [1.0, 2.0])
    table = symmetric_gaits(840.0, "run", n_r=21, grid=grid, regions=regions, delta_alpha=1.0)
    mask = regions["robust_run"].sel(energy=840.0, delta_alpha=1.0)
    j = int(np.argmin(np.abs(mask.vy.values)))
    for row in table.itertuples():
        i = int(np.argmin(np.abs(mask.r.values - row.r)))
        assert row.robust == bool(mask.values[i, j])
    froude = robust_froude_range(regions)
    assert float(froude.froude_max_run.sel(energy=840.0, delta_alpha=1.0)) >= \
        float(froude.froude_min_run.sel(energy=840.0, delta_alpha=1.0))


def test_bad_input():
    with pytest.raises(ValueError, match="`gait` must be one of"):
        symmetric_gaits(840.0, "skip")
    with pytest.raises(ValueError, match="`E` must be a finite energy"):
        symmetric_gaits(100.0)

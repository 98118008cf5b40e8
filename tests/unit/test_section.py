import numpy as np
import pytest

from slipgait import SLIPParams
from slipgait.section import (apex, check_energy, feasible_boundary, is_feasible, r_range,
                              total_energy, vx_from_energy, vy_limit)

P = SLIPParams()


def test_vx_from_energy_conserves_energy():
    r, vy = np.array([0.95, 0.97, 0.99]), np.array([0.1, -0.2, 0.0])
    vx = vx_from_energy(840.0, r, vy, P)
    np.testing.assert_allclose(total_energy(r, vy, vx, P), 840.0, rtol=1e-14)
    assert np.all(vx > 0)


def test_infeasible_states_give_nan():
    vx = vx_from_energy(800.0, np.array([0.5, 1.01, 0.96]), np.array([0.0, 0.0, 5.0]), P)
    assert np.all(np.isnan(vx))
    assert not np.any(is_feasible(800.0, np.array([0.5, 1.01, 0.96]), np.array([0, 0, 5.0]), P))


def test_apex_is_fastest_state():
    r_apex, vy, vx_max = apex(840.0, P)
    assert r_apex == pytest.approx(P.r0 - P.m * P.g / P.k)
    assert vy == 0.0
    r = np.linspace(*r_range(840.0, P), 101)
    assert np.all(np.nan_to_num(vx_from_energy(840.0, r, 0.0, P)) <= vx_max + 1e-12)


@pytest.mark.parametrize("E, r_low, r_high, vy_max", [(780.0, 0.93, 0.99, 0.5),
                                                       (900.0, 0.85, 1.0, 1.8)])
def test_feasible_region_extent_matches_issue_description(E, r_low, r_high, vy_max):
    low, high = r_range(E, P)
    assert low == pytest.approx(r_low, abs=0.01)
    assert high == pytest.approx(r_high, abs=0.01)
    assert vy_limit(E, P) == pytest.approx(vy_max, abs=0.05)


def test_boundary_has_zero_forward_speed():
    r, vy = feasible_boundary(820.0, P, n=51)
    inner = slice(1, -1)
    vx = vx_from_energy(820.0, r[inner], vy[inner] * (1 - 1e-12), P)
    assert np.all(vx < 1e-5)
    assert np.all(np.isnan(vx_from_energy(820.0, r[inner], vy[inner] * 1.001, P)))


@pytest.mark.parametrize("E", [700.0, float("nan"), 1e6])
def test_energy_out_of_range_raises(E):
    with pytest.raises(ValueError, match=r"`E` must be a finite energy in \(769.4"):
        check_energy(E, P)

import numpy as np
import pytest

from slipgait import Grid, SLIPParams
from slipgait.gaits import symmetric_gaits, transition_energy
from slipgait.maps import compute_maps
from slipgait.regions import compute_regions
from slipgait.sweeps import sweep, sweep_energies

GRID = Grid.quick()
ENERGIES = "800:880:40"


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("sweep-cache")


@pytest.fixture(scope="module")
def stiffness(cache):
    return sweep("k", "15000:25000:10000", ENERGIES, grid=GRID, cache_dir=cache)


def test_stiffness_sweep_layout(stiffness):
    assert dict(stiffness.sizes) == {"value": 2, "energy_index": 3}
    np.testing.assert_array_equal(stiffness["value"].values, [15000.0, 25000.0])
    np.testing.assert_array_equal(stiffness["energy"].values, [[800, 840, 880]] * 2)
    assert stiffness["value"].attrs["units"] == "N/m"
    assert stiffness["transition_energy"].attrs["units"] == "J"


def test_sweep_values_equal_a_direct_computation(stiffness, cache):
    """Each value is exactly the pipeline run by hand with that stiffness."""
    params = SLIPParams(k=25000.0)
    regions = compute_regions(compute_maps(ENERGIES, GRID, params, cache_dir=cache), 1.0)
    np.testing.assert_array_equal(stiffness["fraction_robust_walk"].values[1],
                                  regions["fraction_robust_walk"].values[:, 0])
    tables = {float(E): symmetric_gaits(float(E), "all", params, n_r=GRID.n_r, grid=GRID,
                                        regions=regions.sel(energy=[E]), delta_alpha=1.0)
              for E in regions.energy.values}
    expected = transition_energy(tables)
    got = float(stiffness["transition_energy"].values[1])
    assert got == expected or (np.isnan(got) and np.isnan(expected))


def test_stiffness_changes_the_robust_regions(stiffness):
    soft, stiff = stiffness["fraction_robust_run"].values
    assert not np.array_equal(soft, stiff)


def test_mass_sweep_scales_the_energies(cache):
    result = sweep("m", [80.0, 88.0], "800", grid=GRID, cache_dir=cache)
    np.testing.assert_allclose(result["energy"].values[:, 0], [800.0, 880.0])
    unscaled = sweep_energies("800", SLIPParams(m=88.0), scale=False)
    np.testing.assert_array_equal(unscaled, [800.0])


def test_energy_sweep_finds_one_crossing_over_all_energies(cache):
    result = sweep("energy", "820:880:20", grid=GRID, cache_dir=cache)
    np.testing.assert_array_equal(result["energy"].values[:, 0], result["value"].values)
    regions = compute_regions(compute_maps("820:880:20", GRID, cache_dir=cache), 1.0)
    expected = transition_energy({float(E): symmetric_gaits(
        float(E), "all", n_r=GRID.n_r, grid=GRID, regions=regions.sel(energy=[E]),
        delta_alpha=1.0) for E in regions.energy.values})
    np.testing.assert_array_equal(result["transition_energy"].values,
                                  np.full(4, expected))


@pytest.mark.parametrize("kwargs, match", [
    ({"parameter": "g", "values": [9.81]}, "`parameter` must be one of"),
    ({"parameter": "k", "values": "1:x"}, "`values` must be"),
    ({"parameter": "k", "values": [-5.0]}, "k"),
    ({"parameter": "k", "values": []}, "at least one value"),
    ({"parameter": "energy", "values": [100.0]}, "E"),
    ({"parameter": "k", "values": [2e4], "executor": "mpi"}, "`executor`"),
])
def test_bad_sweeps_are_refused_before_any_work(kwargs, match):
    with pytest.raises(ValueError, match=match):
        sweep(grid=GRID, **kwargs)

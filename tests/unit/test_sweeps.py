import numpy as np
import pytest

from slipgait import Grid, SLIPParams
from slipgait.gaits import symmetric_gaits, transition_energy
from slipgait.maps import compute_maps
from slipgait.regions import compute_regions
from slipgait.sweeps import (SWEEP_COLUMNS, retraction_answers, sweep, sweep_columns,
                             sweep_energies, sweep_frame)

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


def test_a_cached_sweep_shows_its_gait_searches(stiffness, cache, capsys):
    """With its maps cached, a sweep's time is the symmetric-gait searches: a bar of them per
    value, not silence after the maps' bars."""
    capsys.readouterr()
    again = sweep("k", "15000:25000:10000", ENERGIES, grid=GRID, cache_dir=cache,
                  progress=True)
    err = capsys.readouterr().err
    assert err.count("symmetric gaits: 3/3 completed") == 2, err
    assert again.identical(stiffness)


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


@pytest.fixture(scope="module")
def retraction(cache):
    return sweep("retraction-rate", [0.0, 50.0], "840:880:40", grid=GRID, cache_dir=cache)


def test_a_retraction_sweep_is_the_pipeline_run_with_each_rate(retraction, cache):
    """Each rate's robust areas and self-stable angles are those of the maps, regions and
    symmetric gaits of that model, computed by hand."""
    assert retraction.attrs["parameter"] == "retraction_rate"
    assert retraction["value"].attrs["units"] == "deg/s"
    assert retraction.attrs["delta_alpha"] == 1.0
    assert retraction.attrs["swept_swing_law"] == "retract"  # the base at ω = 0 reads "held"
    params = SLIPParams(retraction_rate=50.0)
    regions = compute_regions(compute_maps("840:880:40", GRID, params, cache_dir=cache), 1.0)
    np.testing.assert_array_equal(retraction["fraction_robust_run"].values[1],
                                  regions["fraction_robust_run"].values[:, 0])
    table = symmetric_gaits(880.0, "run", params, n_r=GRID.n_r, grid=GRID,
                            regions=regions.sel(energy=[880.0]), delta_alpha=1.0)
    stable = table.alpha[table.max_multiplier < 1.0]
    assert int(retraction["stable_count_run"].values[1, 1]) == len(stable)
    if len(stable):
        assert float(retraction["stable_alpha_min_run"].values[1, 1]) == stable.min()
        assert float(retraction["stable_alpha_max_run"].values[1, 1]) == stable.max()
    assert retraction["stable_alpha_min_run"].attrs["units"] == "degree"
    assert not np.array_equal(retraction["fraction_robust_walk"].values[0],
                              retraction["fraction_robust_walk"].values[1])


def test_a_sweep_records_the_swing_law_it_swept(cache):
    """A sweep of the retraction rate from 0 with ``retract-from-apex`` recorded the held leg
    as its model: at ω = 0 the law is the held leg. ``swept_swing_law`` names the law."""
    result = sweep("retraction_rate", [0.0, 25.0], [880.0], grid=GRID, cache_dir=cache,
                   params=SLIPParams(swing_law="retract-from-apex"))
    assert result.attrs["param_swing_law"] == "held"
    assert result.attrs["swept_swing_law"] == "retract-from-apex"


def test_the_retraction_answers_quote_the_sweeps_numbers(retraction):
    answers = retraction_answers(retraction)
    assert len(answers) == 6  # three gaits, the transition, the stable angles, Seyfarth
    held, fast = (100 * retraction["fraction_robust_walk"].values[i] for i in (0, 1))
    change = fast - held
    walking = answers.answer[answers.question.str.contains("robust walking")].iloc[0]
    assert (f"larger at {int((change > 0).sum())}, smaller at {int((change < 0).sum())} of 2 "
            f"energies ({change.min():+.1f} to {change.max():+.1f} points)") in walking
    transition = answers.answer[answers.question.str.contains("transition")].iloc[0]
    assert "at ω = 0" in transition and "at ω = 50" in transition
    with pytest.raises(ValueError, match="includes 0 deg/s"):
        retraction_answers(retraction.isel(value=[1]))


def test_a_sweep_as_a_table_has_a_row_per_value_and_energy(retraction):
    frame = sweep_frame(retraction)
    assert list(frame.columns) == ["retraction_rate", *SWEEP_COLUMNS] and len(frame) == 4
    assert frame.retraction_rate.tolist() == [0.0, 0.0, 50.0, 50.0]
    assert sweep_columns("retraction_rate")["retraction_rate"] == (
        "deg/s", "swing-leg retraction rate ω")
    assert frame.robust_run.iloc[3] == pytest.approx(
        100 * float(retraction["fraction_robust_run"].values[1, 1]))
    assert frame.transition_energy.iloc[0] == frame.transition_energy.iloc[1] or np.isnan(
        frame.transition_energy.iloc[0])


@pytest.mark.parametrize("kwargs, match", [
    ({"parameter": "omega", "values": [50.0]}, "`parameter` must be one of"),
    ({"parameter": "retraction_rate", "values": [-5.0]}, "`retraction_rate` must be"),
    ({"parameter": "retraction_rate", "values": [2500.0]}, r"\[0, 2000\] deg/s"),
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

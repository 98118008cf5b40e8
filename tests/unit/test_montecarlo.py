import numpy as np
import pandas as pd
import pytest
import xarray as xr

from slipgait import Grid, SLIPParams
from slipgait.maps import compute_maps
from slipgait.montecarlo import (NO_ANGLE, AngleTables, interval_angles,
                                 monte_carlo, monte_carlo_by_energy, start_classes,
                                 survival_curves,
                                 symmetric_angles_for)
from slipgait.regions import compute_regions, contains
from slipgait.section import is_feasible

E = 820.0


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("mc-cache")


def run(cache, **kwargs):
    arguments = dict(E=E, gait="walk", delta_alpha=1.0, policy="interval", n_walkers=60,
                     n_steps=12, seed=5, grid=Grid.quick(), cache_dir=cache)
    return monte_carlo(**(arguments | kwargs))


def tables(admissible_rows, n_alpha=11):
    """Synthetic tables on a 3 × 3 grid over [0, 2]², angles 0..10°, the same everywhere."""
    axis = np.array([0.0, 1.0, 2.0])
    masks = []
    for row in admissible_rows:
        mask = np.zeros((3, 3, n_alpha), dtype=bool)
        mask[:, :, list(row)] = True
        masks.append(mask)
    return AngleTables(np.arange(n_alpha, dtype=float), axis, axis, tuple(masks), points=3)


def test_interval_policy_draws_inside_the_best_admissible_run():
    rng = np.random.default_rng(0)
    r, vy = rng.uniform(0.0, 1.99, 200), rng.uniform(0.0, 1.99, 200)
    into_robust = tables([range(3, 7), range(0, 2), range(0, 11)])
    alpha = interval_angles(into_robust, r, vy, rng)
    assert np.all((alpha >= 3.0) & (alpha <= 6.0))
    assert np.ptp(alpha) > 2.0  # spread over the interval, not a point
    # ρ offers only two angles (< Δα): the run into V is taken; then the gait's own run.
    alpha = interval_angles(tables([range(3, 5), range(6, 10), range(0, 11)]), r, vy, rng)
    assert np.all((alpha >= 6.0) & (alpha <= 9.0))
    alpha = interval_angles(tables([range(3, 5), range(6, 8), range(1, 4)]), r, vy, rng)
    assert np.all((alpha >= 1.0) & (alpha <= 3.0))


def test_interval_policy_uses_the_corners_of_the_cell_and_has_no_angle_off_the_grid():
    into_robust = tables([[], [], []])
    into_robust.admissible[0][0:2, 0:2, 2:6] = True  # every corner of cell (0, 0)
    into_robust.admissible[0][2, 2, 7:10] = True  # a point of another cell only
    rng = np.random.default_rng(1)
    alpha = interval_angles(into_robust, np.array([0.4, 1.9, 5.0]), np.array([0.4, 1.9, 0.5]),
                            rng)
    assert 2.0 <= alpha[0] <= 5.0
    assert 7.0 <= alpha[1] <= 9.0  # nearest point (2, 2) when the cell's corners disagree
    assert np.isnan(alpha[2])  # off the grid: no admissible angle


def test_symmetric_policy_draws_around_the_nearest_symmetric_gait():
    table = pd.DataFrame({"r": [0.95, 0.99], "alpha": [70.0, 75.0]})
    rng = np.random.default_rng(2)
    r = np.array([0.951, 0.985, 0.96])
    alpha = symmetric_angles_for(table, r, np.zeros(3), 2.0, 0.1, 1.0, rng)
    assert 69.0 <= alpha[0] <= 71.0 and 74.0 <= alpha[1] <= 76.0 and 69.0 <= alpha[2] <= 71.0


def test_survival_curves_count_walkers_still_going():
    steps = np.array([0, 3, 5, 5, 2])
    classes = np.array([0, 0, 0, 1, 1])
    curves, n = survival_curves(steps, classes, 5)
    assert list(n) == [3, 2, 0]
    np.testing.assert_allclose(curves[0], [1, 2 / 3, 2 / 3, 2 / 3, 1 / 3, 1 / 3])
    np.testing.assert_allclose(curves[1], [1, 1, 1, 0.5, 0.5, 0.5])
    assert np.all(np.isnan(curves[2]))


def test_monte_carlo_is_deterministic_for_a_seed(cache):
    first, again, other = run(cache), run(cache), run(cache, seed=6)
    xr.testing.assert_identical(first, again)
    assert not np.array_equal(first["r_start"].values, other["r_start"].values)


def test_results_do_not_depend_on_threads(cache):
    xr.testing.assert_identical(run(cache, threads=1), run(cache, threads=2))


def test_stratified_starts_are_feasible_and_classified(cache):
    result = run(cache, n_walkers=90)
    r, vy = result["r_start"].values, result["vy_start"].values
    assert np.all(is_feasible(E, r, vy, SLIPParams()))
    assert list(result["walkers"].values) == [30, 30, 30]
    maps = compute_maps([E], Grid.quick(), cache_dir=cache)
    one = compute_regions(maps, [1.0]).isel(energy=0, delta_alpha=0)
    np.testing.assert_array_equal(result["walker_class"].values,
                                  start_classes(r, vy, one, "walk", "cell"))
    robust = contains(one["robust_walk"].values, r, vy, one["r"].values, one["vy"].values)
    assert np.array_equal(robust, result["walker_class"].values == 0)


def test_walks_end_by_gait_change_failure_or_completion(cache):
    result = run(cache, n_walkers=90)
    steps, ends = result["steps"].values, result["end_code"].values
    assert np.all((steps == 12) == (ends == 0))
    assert np.all(ends[steps < 12] != 0)
    assert set(np.unique(ends)) - {0, NO_ANGLE} <= set(range(2, 18))  # never "walk"
    flags = result["end_code"].attrs
    decode = dict(zip(flags["flag_values"].tolist(), flags["flag_meanings"].split()))
    assert decode[0] == "survived" and decode[NO_ANGLE] == "no_angle" and decode[10] == "fall"
    assert set(np.unique(ends)) <= set(decode)
    curves = result["survival"].values
    assert np.all(np.diff(curves, axis=1) <= 0) and np.all(curves[:, 0] == 1.0)
    rates = result["survival_rate"].values
    assert rates[0] > rates[2]  # robust starts outlast starts outside V


def test_symmetric_policy_runs(cache):
    result = run(cache, policy="symmetric", n_walkers=30)
    assert result.attrs["policy"] == "symmetric"
    assert result["steps"].values.max() >= 1


def test_symmetric_policy_takes_every_gait_name(cache, monkeypatch):
    """The symmetric policy passes the gait on as spelled (it used to turn grounded_run into
    the refused "grounded-run")."""
    import slipgait.gaits

    asked = []

    def no_gaits(E, gait, *args, **kwargs):
        asked.append(slipgait.gaits.Gait.parse(gait).value)
        return pd.DataFrame(columns=slipgait.gaits.COLUMNS)

    monkeypatch.setattr(slipgait.gaits, "symmetric_gaits", no_gaits)
    with pytest.raises(ValueError, match="No symmetric grounded run gait exists at E = 820 J"):
        run(cache, gait="grounded_run", policy="symmetric", n_walkers=3)
    assert asked == ["grounded_run"]


@pytest.mark.parametrize("kwargs, match", [
    ({"starts": "corner"}, "`starts` must be 'stratified' or 'uniform'"),
    ({"gait": "Walk"}, "`gait` must be one of"), ({"rule": "Cell"}, "`rule` must be one of"),
    ({"policy": "best"}, "`policy` must be one of"), ({"seed": -1}, "seed"),
])
def test_bad_input_is_refused_before_any_map_is_computed(monkeypatch, kwargs, match):
    def no_maps(*args, **kw):
        raise AssertionError("maps computed before the input was checked")

    monkeypatch.setattr("slipgait.montecarlo.compute_maps", no_maps)
    with pytest.raises(ValueError, match=match):
        monte_carlo(**({"E": E} | kwargs))


@pytest.mark.parametrize("kwargs, match", [
    ({"gait": "hop"}, "gait"), ({"policy": "best"}, "policy"), ({"n_walkers": 0}, "n_walkers"),
    ({"n_steps": 1.5}, "n_steps"), ({"seed": -1}, "seed"), ({"starts": "corner"}, "starts"),
    ({"E": 10.0}, "E"),
])
def test_bad_input_is_refused(cache, kwargs, match):
    with pytest.raises(ValueError, match=match):
        run(cache, **kwargs)



def test_by_energy_equals_one_run_per_energy(cache):
    arguments = dict(gait="walk", n_walkers=30, n_steps=5, seed=5, grid=Grid.quick(),
                     cache_dir=cache)
    results = monte_carlo_by_energy("820,830", **arguments)
    assert list(results) == [820.0, 830.0]
    for energy, result in results.items():
        xr.testing.assert_identical(result, monte_carlo(energy, **arguments))


@pytest.mark.parametrize("energies, kwargs, match", [
    ("820,10", {}, "E"), ("820,820", {}, "more than once"), ("820", {"policy": "best"}, "policy"),
    ("820,860", {"n_walkers": 0}, "n_walkers"),
])
def test_by_energy_refuses_bad_input_before_any_map(monkeypatch, energies, kwargs, match):
    def no_maps(*args, **kw):
        raise AssertionError("maps computed before the input was checked")

    monkeypatch.setattr("slipgait.montecarlo.compute_maps", no_maps)
    with pytest.raises(ValueError, match=match):
        monte_carlo_by_energy(energies, **kwargs)


def test_the_seed_defaults_alike_on_the_command_line_and_in_python():
    """``--seed`` defaulted to 1 and ``monte_carlo(seed=...)`` to 0: the same call gave
    different walkers from the shell and from Python."""
    import inspect

    import typer

    from slipgait.cli import app
    from slipgait.montecarlo import DEFAULT_SEED, monte_carlo

    assert inspect.signature(monte_carlo).parameters["seed"].default == DEFAULT_SEED
    command = typer.main.get_command(app).commands["montecarlo"]
    seed = next(p for p in command.params if "--seed" in p.opts)
    assert seed.default == DEFAULT_SEED

"""Regions on small synthetic maps with hand-computed answers, and their properties."""

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from slipgait import Outcome
from slipgait.maps import Grid, compute_maps
from slipgait.regions import compute_regions, image_cells, run_points

W, R, F = int(Outcome.WALK), int(Outcome.RUN), int(Outcome.FALL)
N_R, N_VY, N_A = 5, 3, 6
R_AXIS = np.linspace(0.90, 0.98, N_R)


def synthetic(outcome, target, n_vy=N_VY):
    """Maps of one energy: ``outcome[i][a]`` and image grid index ``target[i][a]`` along r."""
    outcome = np.array(outcome, dtype=np.int8)[:, None, :].repeat(n_vy, axis=1)
    target = np.array(target, dtype=float)[:, None, :].repeat(n_vy, axis=1)
    vy_axis = np.linspace(-0.1, 0.1, n_vy)
    dr = R_AXIS[1] - R_AXIS[0]
    r_next = np.where(np.isnan(target), np.nan, R_AXIS[0] + dr * target)
    vy_next = np.where(np.isnan(target), np.nan, vy_axis[n_vy // 2])
    dims = ("energy", "r_index", "vy_index", "alpha")
    return xr.Dataset(
        {"outcome": (dims, outcome[None]), "r_next": (dims, r_next[None]),
         "vy_next": (dims, vy_next[None])},
        coords={"energy": [800.0], "alpha": np.arange(60.0, 60.0 + N_A),
                "r": (("energy", "r_index"), R_AXIS[None]),
                "vy": (("energy", "vy_index"), vy_axis[None])})


nan = np.nan
# States 0..4 along r. Walking angles and where each lands (grid index in r):
# 0 <-> 1 walk into each other over 3 angles (span 2 deg): robust for delta <= 2.
# 2 walks into 3 over 3 angles; 3 walks into 4; 4 walks off the grid: 4, then 3, then 2 fall out.
OUTCOME = [[W, W, W, F, F, F], [W, W, W, F, F, F], [W, W, W, F, F, F], [W, W, W, R, R, R],
           [W, W, W, W, F, F]]
TARGET = [[1, 1, 1, nan, nan, nan], [0, 0, 0, nan, nan, nan], [3, 3, 3, nan, nan, nan],
          [4, 4, 4, 0, 0, 0], [9, 9, 9, 9, nan, nan]]


def test_run_points_counts_span_between_first_and_last_angle():
    assert run_points(0.0, 0.1) == 1
    assert run_points(0.3, 0.1) == 4
    assert run_points(1.0, 0.5) == 3
    assert run_points(0.25, 0.1) == 4


def test_hand_computed_viable_and_robust_sets():
    reg = compute_regions(synthetic(OUTCOME, TARGET), [1.0, 2.0, 3.0], rule="nearest")
    viable = reg["viable_walk"].isel(energy=0, vy_index=1).values
    robust = reg["robust_walk"].isel(energy=0, vy_index=1).values
    np.testing.assert_array_equal(viable[0], [1, 1, 1, 1, 1])  # delta 1
    np.testing.assert_array_equal(viable[2], [0, 0, 0, 0, 1])  # delta 3: only state 4 has 4
    np.testing.assert_array_equal(robust[0], [1, 1, 0, 0, 0])  # the chain 2->3->4->off dies
    np.testing.assert_array_equal(robust[1], [1, 1, 0, 0, 0])
    np.testing.assert_array_equal(robust[2], [0, 0, 0, 0, 0])
    assert float(reg["max_interval_walk"].isel(energy=0)) == 3.0


def test_transition_to_robust_walking_by_running():
    reg = compute_regions(synthetic(OUTCOME, TARGET), 2.0, rule="nearest")
    to_walk = reg["transition_to_walk"].isel(energy=0, delta_alpha=0, vy_index=1).values
    np.testing.assert_array_equal(to_walk, [0, 0, 0, 1, 0])  # state 3 runs into state 0
    intervals = reg.isel(energy=0, vy_index=1)
    assert float(intervals["interval_run"][3]) == 2.0
    assert float(intervals["interval_run_start"][3]) == 63.0
    assert float(intervals["interval_run_end"][3]) == 65.0


def test_cell_rule_needs_all_corners():
    """Images halfway between grid points: the cell rule needs both neighbours in the set."""
    outcome = [[W] * 3 + [F] * 3, [W] * 3 + [F] * 3, [W] * 3 + [F] * 3, [F] * 6, [F] * 6]
    target = [[0.5] * 3 + [nan] * 3, [0.5] * 3 + [nan] * 3, [2.5] * 3 + [nan] * 3,
              [nan] * 6, [nan] * 6]
    maps = synthetic(outcome, target, n_vy=3)
    cell = compute_regions(maps, 1.0, rule="cell")["robust_walk"].isel(energy=0, delta_alpha=0)
    near = compute_regions(maps, 1.0, rule="nearest")["robust_walk"].isel(energy=0,
                                                                          delta_alpha=0)
    # Rows 0 and 1 land in the cell between r-points 0 and 1, all of whose corners are robust;
    # row 2 lands between 2 and 3, and 3 always falls: the cell rule drops row 2.
    assert cell.values[:2].all() and not cell.values[2:].any()
    # Nearest: 0.5 rounds to 0 and 2.5 to 2 (half to even), so row 2 lands on itself.
    assert near.values[:3].all() and not near.values[3:].any()


def test_image_cells_marks_off_grid_and_failed_steps():
    axis = np.array([0.0, 1.0, 2.0])
    i, _ = image_cells(np.array([0.5, 1.99, 2.0, -0.1, np.nan]), np.zeros(5), axis, axis, "cell")
    np.testing.assert_array_equal(i, [0, 1, -1, -1, -1])
    i, _ = image_cells(np.array([0.4, 1.6, 2.0, 2.6, np.nan]), np.zeros(5), axis, axis, "nearest")
    np.testing.assert_array_equal(i, [0, 2, 2, -1, -1])


@pytest.mark.parametrize("bad, match", [(dict(delta_alpha=-1.0), "`delta_alpha` must be"),
                                        (dict(delta_alpha=50.0), "`delta_alpha` must be"),
                                        (dict(rule="square"), "`rule` must be one of")])
def test_bad_arguments_raise(bad, match):
    kwargs = dict(delta_alpha=1.0, rule="cell") | bad
    with pytest.raises(ValueError, match=match):
        compute_regions(synthetic(OUTCOME, TARGET), **kwargs)


def test_not_a_map_raises():
    with pytest.raises(ValueError, match="lacks the variables"):
        compute_regions(xr.Dataset({"x": ("a", [1, 2])}), 1.0)


def test_refined_largest_interval_starts_from_the_grid_value(tmp_path):
    from slipgait.regions import refine_max_interval

    grid = Grid(n_r=15, n_vy=15, alpha_min=60.0, alpha_max=90.0, alpha_step=1.0)
    maps = compute_maps([800.0, 840.0], grid, cache_dir=tmp_path)
    regions = compute_regions(maps, [1.0])
    table = refine_max_interval(maps, regions, factors=(1, 2))
    best = max(float(regions[f"max_interval_{g}"].max()) for g in ("walk", "run", "grounded_run"))
    assert table.interval.iloc[0] == pytest.approx(best)
    assert list(table.angle_step) == [1.0, 0.5]
    assert set(table.columns) >= {"gait", "energy", "r", "vy", "r_step", "vy_step"}


@pytest.mark.parametrize("delta", [-1.0, float("nan"), 46.0])
def test_every_function_taking_delta_alpha_checks_it_before_any_map(delta, monkeypatch):
    """The library functions, not only the commands: a bad Δα costs no computation."""
    from slipgait import maps as maps_module
    from slipgait.gaits import symmetric_gaits
    from slipgait.maps import Grid
    from slipgait.montecarlo import monte_carlo
    from slipgait.sweeps import sweep
    from slipgait.transitions import find_hopping, plan_transition

    monkeypatch.setattr(maps_module, "compute_block", None)  # any map computed would fail
    grid = Grid.quick()
    calls = [lambda: plan_transition(840.0, delta, grid=grid),
             lambda: find_hopping(840.0, delta, grid=grid),
             lambda: symmetric_gaits(840.0, "walk", grid=grid, delta_alpha=delta),
             lambda: monte_carlo(840.0, delta_alpha=delta, grid=grid),
             lambda: sweep("k", [2e4], [840.0], delta, grid)]
    for call in calls:
        with pytest.raises(ValueError, match="`delta_alpha` must be finite angles"):
            call()


def test_steps_into_counts_single_angles_and_admissible_runs_apart():
    from slipgait.regions import steps_into

    maps = synthetic(OUTCOME, TARGET)
    reg = compute_regions(maps, [2.0, 3.0], rule="nearest")
    # robust walking at Δα = 2° (states 0 and 1) as the target at both Δα
    target = reg["robust_walk"].isel(delta_alpha=0).broadcast_like(reg["robust_walk"])
    reg = reg.assign(walk_at_two=target.transpose(*reg["robust_walk"].dims))
    wide = steps_into(maps, reg, 800.0, 2.0, "run", "feasible", "walk_at_two")
    narrow = steps_into(maps, reg, 800.0, 3.0, "run", "feasible", "walk_at_two")
    # state 3 runs into state 0 at 63-65 deg: three angles span 2 deg, not 3
    for result, admissible in ((wide, [0, 0, 0, 1, 0]), (narrow, [0, 0, 0, 0, 0])):
        np.testing.assert_array_equal(result["any_angle"][:, 1], [0, 0, 0, 1, 0])
        np.testing.assert_array_equal(result["admissible"][:, 1], admissible)
    assert not steps_into(maps, reg, 800.0, 2.0, "walk", "feasible", "walk_at_two")[
        "any_angle"][3:, 1].any()  # states 3 and 4 walk only to 4 and off the grid


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n_states=st.integers(1, 300),
       n_angles=st.integers(1, 120), coarse=st.integers(1, 12),
       share=st.floats(0.05, 0.95))
def test_the_patchs_longest_run_is_argmax_over_every_state_while_stepping_fewer(
        seed, n_states, n_angles, coarse, share):
    """``longest_run_of_patch`` skips states whose first scan bounds their run below the best
    found: its answer must be brute force's (first state of a tie included)."""
    from slipgait.gridsets import longest_runs
    from slipgait.regions import longest_run_of_patch

    rng = np.random.default_rng(seed)
    # runs of WALK of random lengths, as a map's angles give them, among falls
    codes = np.where(rng.random((n_states, n_angles)) < share, int(Outcome.WALK),
                     int(Outcome.FALL)).astype(np.int8)
    codes = np.sort(codes, axis=1) if seed % 3 == 0 else codes  # one long run each, too
    asked = []

    def outcomes(states, angles):
        columns = np.searchsorted(alpha, angles)
        asked.append(len(states) * len(angles))
        return codes[np.ix_(states, columns)]

    alpha = np.linspace(60.0, 80.0, n_angles)
    length = longest_runs((codes == Outcome.WALK)[:, None, :])[0][:, 0]
    best, points = longest_run_of_patch(outcomes, n_states, alpha, int(Outcome.WALK), coarse)
    assert (best, points) == (int(np.argmax(length)), int(length.max()))
    first_scan = n_states * len(alpha[::coarse]) if coarse > 1 else 0
    assert sum(asked) <= codes.size + first_scan  # at worst brute force and the first scan


def test_the_patchs_states_that_cannot_reach_the_best_run_are_not_stepped_at_every_angle():
    from slipgait.regions import PATCH_BATCH, longest_run_of_patch

    n_states, n_angles, coarse = 10 * PATCH_BATCH, 200, 10
    codes = np.full((n_states, n_angles), int(Outcome.FALL), dtype=np.int8)
    codes[:, 50:100] = Outcome.WALK  # every state: 50 angles
    codes[123, 20:180] = Outcome.WALK  # one state: 160
    asked = []

    def outcomes(states, angles):
        asked.append((len(states), len(angles)))
        return codes[np.ix_(states, np.searchsorted(alpha, angles))]

    alpha = np.arange(n_angles, dtype=float)
    assert longest_run_of_patch(outcomes, n_states, alpha, int(Outcome.WALK), coarse) == (123, 160)
    assert asked == [(n_states, n_angles // coarse), (PATCH_BATCH, n_angles)]

"""The grid-set rules: membership of images by rule, admissible runs, and one validation of
the rule at every entry point."""

import numpy as np
import pytest

import slipgait as sg
from slipgait import gridsets, montecarlo
from slipgait.gridsets import MembershipRule, contains, image_cells, in_runs, members_at, run_bounds

from .test_regions import synthetic

R_AXIS = np.array([0.0, 1.0, 2.0])
VY_AXIS = np.array([0.0, 1.0, 2.0])


@pytest.mark.parametrize("rule", ["cell", "nearest", MembershipRule.CELL, MembershipRule.NEAREST])
def test_membership_rule_accepts_its_names_and_members(rule):
    assert gridsets.membership_rule(rule) is MembershipRule(rule)


@pytest.mark.parametrize("rule", ["Cell", "NEAREST", "", "corner", None, 0, 1.0])
def test_membership_rule_refuses_anything_else(rule):
    with pytest.raises(ValueError, match=r"`rule` must be one of \['cell', 'nearest'\]"):
        gridsets.membership_rule(rule)


def test_cell_rule_needs_all_four_corners_and_nearest_one_point():
    mask = np.ones((3, 3), dtype=bool)
    mask[1, 1] = False  # a corner of all four cells
    r, vy = np.array([0.4, 0.4, 1.6, 1.6, 2.0]), np.array([0.4, 1.6, 0.4, 1.6, 2.0])
    assert not contains(mask, r, vy, R_AXIS, VY_AXIS, "cell").any()
    assert contains(mask, r, vy, R_AXIS, VY_AXIS, "nearest").tolist() == [True] * 4 + [True]
    assert not contains(mask, [1.1], [0.9], R_AXIS, VY_AXIS, "nearest")[0]  # nearest is (1, 1)
    mask[1, 1] = True
    assert contains(mask, r[:4], vy[:4], R_AXIS, VY_AXIS, "cell").all()
    # on the last grid line there is no cell above, and off the grid nothing is inside
    assert not contains(mask, [2.0, -0.1, np.nan], [2.0, 0.5, 0.5], R_AXIS, VY_AXIS,
                        "cell").any()


@pytest.mark.parametrize("rule", ["cell", "nearest"])
def test_members_at_with_layers_equals_each_layer_alone(rule):
    rng = np.random.default_rng(3)
    layers = rng.random((6, 5, 7)) < 0.7
    r, vy = rng.uniform(-0.5, 5.5, 200), rng.uniform(-0.5, 4.5, 200)
    i, j = image_cells(r, vy, np.arange(6.0), np.arange(5.0), rule)
    together = members_at(layers, i, j, rule)
    assert together.shape == (200, 7)
    for a in range(7):
        np.testing.assert_array_equal(together[:, a], members_at(layers[:, :, a], i, j, rule))
    # and the cell rule is the four-corner conjunction written out with numpy
    if rule == "cell":
        ok = (i >= 0) & (j >= 0)
        a, b = np.where(ok, i, 0), np.where(ok, j, 0)
        corners = (layers[a, b] & layers[a + 1, b] & layers[a, b + 1] & layers[a + 1, b + 1])
        np.testing.assert_array_equal(together, ok[:, None] & corners)


def test_in_runs_and_run_bounds():
    good = np.array([1, 1, 0, 1, 1, 1, 0, 1], dtype=bool)
    assert in_runs(good, 3).tolist() == [False, False, False, True, True, True, False, False]
    assert in_runs(good, 1).tolist() == good.tolist()
    alphas = np.arange(60.0, 68.0)
    assert run_bounds(good, 4, alphas) == (63.0, 65.0)
    assert run_bounds(good, 0, alphas) == (60.0, 61.0)


def test_every_entry_point_refuses_a_wrong_rule_before_working(monkeypatch):
    maps = synthetic([[1] * 6] * 5, [[2] * 6] * 5)
    with pytest.raises(ValueError, match="`rule` must be one of"):
        sg.compute_regions(maps, 1.0, rule="Cell")
    with pytest.raises(ValueError, match="`rule` must be one of"):
        image_cells([0.5], [0.5], R_AXIS, VY_AXIS, "Cell")
    with pytest.raises(ValueError, match="`rule` must be one of"):
        members_at(np.ones((3, 3), bool), np.array([0]), np.array([0]), "nearest ")

    def no_maps(*args, **kwargs):
        raise AssertionError("maps computed before the rule was checked")

    monkeypatch.setattr(montecarlo, "compute_maps", no_maps)
    with pytest.raises(ValueError, match="`rule` must be one of"):
        montecarlo.monte_carlo(820.0, rule="Cell")

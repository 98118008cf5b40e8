"""The calibrator on synthetic objectives with known optima: it finds them, its interval holds
the truth, held-out claims never steer it, and bad requests are clear errors."""

import dataclasses

import numpy as np
import pytest

import slipgait.claims as claims
from slipgait.calibration import HELD_OUT, TRAINING, calibrate, misfits, objective

TRUE_K = 27_500.0
QUANTITIES = dict(claims.QUANTITIES)
"""The claims as declared, kept apart from any patch a test makes."""


def synthetic(params):
    """Every claim at the paper's value at k = TRUE_K, drifting away linearly: one tolerance
    per 5 kN/m for training claims, the other way (and three times faster) for held-out ones."""
    drift = (params.k - TRUE_K) / 5000.0
    return {name: q.paper + (drift if name in TRAINING else -3 * drift) * q.tolerance
            for name, q in QUANTITIES.items()}


def test_the_optimum_of_a_synthetic_objective_is_found_and_held_by_the_interval():
    ds = calibrate("15000:40000:2500", evaluate=synthetic)
    assert float(ds.best) == TRUE_K
    assert float(ds.interval_low) <= TRUE_K <= float(ds.interval_high)
    assert float(ds.objective.sel(value=TRUE_K)) == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(ds.misfit.sel(value=30_000.0, claim=list(TRAINING)), 0.5)
    assert set(ds.subset.values) == {"training", "held-out"}
    assert ds.attrs["held_out_duty_walk"] == "improves"  # at 20 kN/m it is 4.5 tolerances off


def test_held_out_claims_never_move_the_chosen_value(monkeypatch):
    before = calibrate("15000:40000:2500", evaluate=synthetic)
    moved = dataclasses.replace(claims.QUANTITIES["transition_energy"], paper=700.0)
    monkeypatch.setitem(claims.QUANTITIES, "transition_energy", moved)
    after = calibrate("15000:40000:2500", evaluate=synthetic)
    assert float(after.best) == float(before.best)
    assert float(after.misfit.sel(value=TRUE_K, claim="transition_energy")) != 0.0


def test_an_optimum_off_the_grid_is_its_nearest_value_and_the_interval_widens_with_flatness():
    ds = calibrate([10_000.0, 20_000.0, 26_000.0, 40_000.0], evaluate=synthetic)
    assert float(ds.best) == 26_000.0
    assert float(ds.interval_low) == 26_000.0 and float(ds.interval_high) == 26_000.0


def test_a_value_that_cannot_produce_a_claim_is_never_best():
    def holes(params):
        values = synthetic(params)
        if params.k == TRUE_K:
            values["hip_fit_start"] = float("nan")
        return values

    ds = calibrate("20000:35000:2500", evaluate=holes)
    assert np.isinf(float(ds.objective.sel(value=TRUE_K))) and float(ds.best) != TRUE_K


def test_misfit_and_objective():
    q = claims.QUANTITIES["froude_constant"]
    assert misfits({"froude_constant": q.paper + 2 * q.tolerance})["froude_constant"] == \
        pytest.approx(2.0)
    assert objective([3.0, 4.0]) == pytest.approx(np.sqrt(12.5))
    assert objective([1.0, np.nan]) == float("inf")


@pytest.mark.parametrize("kwargs, error, match", [
    (dict(values="20000"), ValueError, "needs 2 to 50 distinct values"),
    (dict(values=[2e4, 2e4]), ValueError, "distinct"),
    (dict(values=[-1.0, 2e4]), ValueError, "`k` must be a finite number"),
    (dict(values="1:100000:1"), ValueError, "giving 1 to 10000 values"),
    (dict(values=[2e4, 3e4], parameter="g"), ValueError, "`parameter` must be one of"),
    (dict(values=[2e4, 3e4], training=("speed",)), ValueError, "Unknown claim"),
    (dict(values=[2e4, 3e4], training=(), held_out=HELD_OUT), ValueError, "at least one"),
    (dict(values=[2e4, 3e4], held_out=("froude_constant",)), ValueError, "in both"),
])
def test_bad_requests_are_clear_errors(kwargs, error, match):
    with pytest.raises(error, match=match):
        calibrate(evaluate=synthetic, **kwargs)


def test_calibrate_param_is_a_choice_on_the_command_line():
    """``calibrate --param`` was free text (an unknown name failed after the setup) while
    ``sweep --param`` was a choice listed in --help."""
    from typer.testing import CliRunner

    from slipgait.cli import app

    result = CliRunner().invoke(app, ["calibrate", "--param", "m"])
    assert result.exit_code == 2 and "'m' is not one of k" in result.output
    assert "[k]" in CliRunner().invoke(app, ["calibrate", "--help"]).output

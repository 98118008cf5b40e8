import dataclasses

import numpy as np
import pytest

from slipgait import SLIPParams, SolverOptions


def test_paper_preset():
    p = SLIPParams.paper()
    assert (p.m, p.k, p.r0, p.g) == (80.0, 20_000.0, 1.0, 9.81)
    assert p.touchdown_rule == "loading"
    assert p == SLIPParams()


def test_a_default_parameter_object_is_built_once_and_is_the_default():
    """Every function given None for its parameters shares one default of each kind (building
    ``SLIPParams()`` was a fifth of a ``step``); it is the default, and asking for another
    kind or passing one's own object gives that."""
    from slipgait import Grid
    from slipgait.params import check_instance

    for kind in (SLIPParams, SolverOptions, Grid):
        shared = check_instance(None, kind, "x")
        assert shared is check_instance(None, kind, "x") and shared == kind()
    own = SLIPParams(k=25_000.0)
    assert check_instance(own, SLIPParams, "params") is own
    assert check_instance(None, Grid, "grid", Grid.quick) == Grid.quick()
    with pytest.raises(TypeError, match="`params` must be a SLIPParams"):
        check_instance("paper", SLIPParams, "params")


def test_minimum_energy_is_rest_on_compressed_leg():
    p = SLIPParams()
    weight = p.m * p.g
    compression = weight / p.k
    rest_energy = 0.5 * p.k * compression**2 + weight * (p.r0 - compression)
    assert p.minimum_energy == pytest.approx(rest_energy, rel=1e-14)


@pytest.mark.parametrize("field, value, match", [
    ("m", -1.0, r"`m` must be a finite number in \(0, 10000\] kg, got -1.0"),
    ("k", float("nan"), r"`k` must be a finite number"),
    ("r0", 0.0, r"`r0` must be"),
    ("g", float("inf"), r"`g` must be"),
    ("touchdown_rule", "sometimes", r"`touchdown_rule` must be one of"),
    ("retraction_rate", -1.0,
     r"`retraction_rate` must be a finite number in \[0, 2000\] deg/s, got -1.0"),
    ("retraction_rate", float("nan"), r"`retraction_rate` must be a finite number"),
    ("retraction_rate", 2000.5, r"`retraction_rate` must be .* got 2000.5"),
])
def test_invalid_parameters_raise(field, value, match):
    with pytest.raises(ValueError, match=match):
        dataclasses.replace(SLIPParams(), **{field: value})


def test_wrong_type_raises():
    with pytest.raises(TypeError, match="`m` must be a real number"):
        SLIPParams(m="80")


def test_too_soft_leg_raises():
    with pytest.raises(ValueError, match="legs cannot carry the body"):
        SLIPParams(k=500.0)


def test_params_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        SLIPParams().m = 70.0


@pytest.mark.parametrize("field, value", [("rtol", 0.0), ("rtol", 1e-2), ("atol", -1e-12),
                                          ("max_step_s", 0.0), ("max_time_s", float("nan"))])
def test_invalid_solver_options_raise(field, value):
    with pytest.raises(ValueError, match=f"`{field}` must be"):
        SolverOptions(**{field: value})


def test_named_presets():
    from slipgait.params import PRESETS

    assert SLIPParams.preset("paper") == SLIPParams()
    calibrated = SLIPParams.preset("paper-calibrated")
    assert calibrated.k == PRESETS["paper-calibrated"]["k"] and calibrated.m == SLIPParams().m
    with pytest.raises(ValueError, match="`preset` must be one of paper, paper-calibrated"):
        SLIPParams.preset("fast")


def test_numpy_numbers_are_accepted_and_stored_as_floats():
    """A stiffness from ``np.arange`` is a number like any other, and the same model gives
    the same cache key whichever type its numbers came in."""
    from slipgait.maps import Grid, map_key

    for k in (np.int64(20_000), np.float32(20_000.0), 20_000):
        p = SLIPParams(k=k)
        assert type(p.k) is float and p == SLIPParams()
        assert map_key(800.0, Grid.quick(), p, SolverOptions()) == map_key(
            800.0, Grid.quick(), SLIPParams(), SolverOptions())
    with pytest.raises(TypeError, match="must be a real number"):
        SLIPParams(k=np.bool_(True))


def test_parameters_round_trip_through_a_datasets_attributes():
    from slipgait import SLIPParams

    params = SLIPParams(k=25_000.0, touchdown_rule="falling")
    attrs = {**params.as_attrs(), "grid_n_r": 61}
    assert attrs["param_k"] == 25_000.0 and SLIPParams.from_attrs(attrs) == params
    assert SLIPParams.from_attrs({"param_k": 30_000.0}) == SLIPParams(k=30_000.0)
    with pytest.raises(ValueError, match="carries no model parameters"):
        SLIPParams.from_attrs({"grid_n_r": 61})


def test_a_retraction_rate_of_zero_and_up_to_2000_deg_per_s_is_accepted():
    assert SLIPParams().retraction_rate == 0.0
    assert SLIPParams(retraction_rate=2000).retraction_rate == 2000.0
    with pytest.raises(TypeError, match="`retraction_rate` must be a real number"):
        SLIPParams(retraction_rate="50")

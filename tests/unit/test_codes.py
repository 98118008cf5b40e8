"""One spelling of the gait names, checked the same way at every entry point."""

import pytest

import slipgait as sg
from slipgait import Gait, Outcome, gaits, montecarlo, transitions


def test_gait_names_outcomes_and_labels():
    assert [g.value for g in Gait] == ["walk", "grounded_run", "run"]
    assert [g.outcome for g in Gait] == [Outcome.WALK, Outcome.GROUNDED_RUN, Outcome.RUN]
    assert Gait.GROUNDED_RUN.label == "grounded run" and f"robust_{Gait.GROUNDED_RUN}" == \
        "robust_grounded_run"
    assert [g.noun for g in Gait] == ["walking", "grounded running", "running"]


def test_gait_names_read_hyphens_and_underscores_alike():
    """One spelling in the API and the CLI, ``grounded_run``; ``grounded-run`` (as the
    touchdown rules and strategies are spelt) is read as it, and so are rules and strategies
    spelt with underscores."""
    from slipgait import SLIPParams
    from slipgait.codes import STRATEGIES, same_spelling

    assert Gait.parse("grounded-run") is Gait.GROUNDED_RUN and Gait.parse("run") is Gait.RUN
    assert SLIPParams(touchdown_rule="first_crossing").touchdown_rule == "first-crossing"
    assert SLIPParams.preset("paper_calibrated") == SLIPParams.preset("paper-calibrated")
    assert same_spelling("hip_ratio", STRATEGIES) == "hip-ratio"
    assert same_spelling("hip ratio", STRATEGIES) is None


@pytest.mark.parametrize("value", ["grounded run", "Walk", "", "walking", None, 1, ["run"]])
def test_gait_parse_refuses_other_spellings_and_types(value):
    choices = r"\['walk', 'grounded_run', 'run'\]"
    with pytest.raises(ValueError, match=r"`gait` must be one of " + choices):
        Gait.parse(value)


def _no_maps(*args, **kwargs):
    raise AssertionError("work started before the gait was checked")


@pytest.mark.parametrize("call", [
    lambda: gaits.symmetric_gaits(820.0, "grounded run"),
    lambda: montecarlo.monte_carlo(820.0, gait="Walk"),
    lambda: transitions.plan_transition(840.0, start="grounded_run"),
    lambda: transitions.plan_transition(840.0, start=["walk"]),
])
def test_every_entry_point_refuses_an_unknown_gait_first(call, monkeypatch):
    for module in (gaits, montecarlo, transitions):
        monkeypatch.setattr(module, "step_batch", _no_maps, raising=False)
        monkeypatch.setattr(module, "compute_maps", _no_maps, raising=False)
    with pytest.raises(ValueError, match="must be one of"):
        call()


def test_touchdown_rule_names_are_the_kernel_codes_spelled_out():
    from slipgait.kernels.codes import TouchdownRule
    from slipgait.params import TOUCHDOWN_RULES

    assert TOUCHDOWN_RULES == ("loading", "first-crossing", "falling")  # docs/model.md
    assert [int(TouchdownRule.from_spelling(name)) for name in TOUCHDOWN_RULES] == [0, 1, 2]
    with pytest.raises(ValueError, match="unknown touchdown rule 'first_crossing'"):
        TouchdownRule.from_spelling("first_crossing")


def test_the_kernels_take_float_records():
    """The model and tolerances reach the kernels as named records of floats, whatever numbers
    the user gave (integers would compile other, integer-arithmetic specialisations)."""
    from slipgait.kernels.integrator import Tolerances
    from slipgait.kernels.model import Model
    from slipgait.step import _kernel_arguments

    model, rule, tol = _kernel_arguments(sg.SLIPParams(m=80, k=20000, touchdown_rule="falling"),
                                         sg.SolverOptions(max_time_s=10))
    assert isinstance(model, Model) and isinstance(tol, Tolerances)
    assert all(type(value) is float for value in (*model[:4], *model[5:], *tol))
    assert type(model.swing_law) is int  # the law's code, an integer by design
    assert (model.m, model.k, model.r0, tol.max_time_s) == (80.0, 20000.0, 1.0, 10.0)
    assert type(rule) is int and rule == 2


def test_an_outcome_prints_as_its_label_and_stays_its_code():
    """``print(res.outcome)`` printed ``1``."""
    assert str(Outcome.WALK) == "walk" and f"{Outcome.GROUNDED_RUN}" == "grounded run"
    assert int(Outcome.WALK) == 1 and Outcome.WALK == 1 and repr(Outcome.RUN) == "<Outcome.RUN: 3>"

"""The model seam (docs/model.md, 'Swing-leg laws' and 'Leg damping'; docs/development.md, 'A
new swing-leg law'): laws as data, one parameter list, maps that refuse a lossy leg."""

import dataclasses
import importlib
import inspect
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import slipgait as sg
from slipgait.cli import app
from slipgait.codes import SwingLaw
from slipgait.kernels.model import Model
from slipgait.params import coefficient_field, swing_coefficient_fields
from slipgait.step import kernel_model

runner = CliRunner()
KERNEL_MODULES = ("apexmap", "codes", "dynamics", "integrator", "model", "recording", "sets",
                  "stepmap", "tableau")
MAX_KERNEL_PARAMETERS = 10


def test_kernel_functions_take_at_most_ten_parameters():
    """Beyond ten, a kernel's arguments are a record waiting to be named (CHANGELOG); every
    module of ``kernels`` is read (the list fails when one is added without it)."""
    seen = 0
    for name in KERNEL_MODULES:
        module = importlib.import_module(f"slipgait.kernels.{name}")
        for function_name, value in vars(module).items():
            python = getattr(value, "py_func", None)
            if python is None or python.__module__ != module.__name__:
                continue
            seen += 1
            count = len(inspect.signature(python).parameters)
            assert count <= MAX_KERNEL_PARAMETERS, f"{name}.{function_name} takes {count}"
    assert seen > 50
    modules = {path.stem for path in Path(sg.__file__).parent.joinpath("kernels").glob("*.py")}
    assert modules - {"__init__"} == set(KERNEL_MODULES)


def test_every_field_reaches_the_kernels():
    """A field of SLIPParams fills a slot of the kernels' Model, or is the rule, the law or a
    law's coefficient: a new parameter cannot be left out of the kernels by mistake."""
    coefficients = set(swing_coefficient_fields())
    for spec in dataclasses.fields(sg.SLIPParams):
        slot = spec.metadata["kernel"]
        if slot is None:
            assert spec.name in {"touchdown_rule", "swing_law"} | coefficients, spec.name
        else:
            assert slot in Model._fields, spec.name
    model = kernel_model(sg.SLIPParams(k=21_000.0, leg_damping=50.0, retraction_rate=90.0,
                                       swing_law="retract-from-apex"))
    assert model.k == 21_000.0 and model.leg_damping == 50.0
    assert model.swing_law == SwingLaw.RETRACT_FROM_APEX
    assert model.swing_coefficient == pytest.approx(math.radians(90.0))
    assert all(isinstance(value, float) for value in model[:4])


def test_every_moving_law_has_one_coefficient_field():
    """A law is declared by its code (kernels/model.py) and the field of its coefficient
    (``swing_laws``, params.py): a law left without one, or a field naming a law that does not
    exist, would be the held leg silently."""
    declared = [law for laws in swing_coefficient_fields().values() for law in laws]
    assert sorted(declared) == sorted(law.spelling for law in SwingLaw if law != SwingLaw.HELD)
    assert coefficient_field("held") is None
    for law in declared:
        name = coefficient_field(law)
        assert sg.SLIPParams(swing_law=law, **{name: 5.0}).swing_law_name == law


@pytest.mark.parametrize("kwargs, message", [
    ({"swing_law": "hold"}, "`swing_law` must be one of"),
    ({"swing_law": "held", "retraction_rate": 50.0},
     "`retraction_rate` is the coefficient of the swing-leg law 'retract' or "
     "'retract-from-apex', not of 'held'"),
    ({"swing_law": "feedback", "retraction_rate": 50.0}, "not of 'feedback'"),
    ({"swing_law": "retract", "swing_gain": 5.0}, "`swing_gain` is the coefficient of the "
                                                  "swing-leg law 'feedback'"),
    ({"swing_gain": 5.0, "retraction_rate": 5.0}, "belong to different swing-leg laws"),
    ({"swing_gain": 91.0}, r"`swing_gain` must be a finite number in \[-90, 90\]"),
    ({"swing_gain": math.inf}, "`swing_gain` must be a finite number"),
    ({"leg_damping": -1.0}, r"`leg_damping` must be a finite number in \[0, 100000\]"),
    ({"leg_damping": math.nan}, "`leg_damping` must be a finite number"),
])
def test_bad_laws_and_coefficients_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        sg.SLIPParams(**kwargs)


def test_one_model_has_one_spelling():
    """A retraction rate alone means 'retract' (as before the seam); a law whose coefficient
    is 0 is the held leg: equal parameters, one cache key, the same steps."""
    assert sg.SLIPParams(retraction_rate=50.0) == sg.SLIPParams(swing_law="retract",
                                                                retraction_rate=50.0)
    assert dataclasses.replace(sg.SLIPParams(), retraction_rate=25.0).swing_law_name == "retract"
    assert sg.SLIPParams(swing_law="retract_from_apex", retraction_rate=0.0) == sg.SLIPParams()
    assert sg.SLIPParams(swing_gain=4.0).swing_law_name == "feedback"
    assert len({sg.SLIPParams(), sg.SLIPParams(swing_law="feedback")}) == 1
    attrs = sg.SLIPParams(swing_law="retract-from-apex", retraction_rate=50.0).as_attrs()
    assert attrs["param_swing_law"] == "retract-from-apex"
    assert sg.SLIPParams.from_attrs(attrs).swing_law_name == "retract-from-apex"


def test_the_landing_angle_is_the_kernels():
    """The angle a step's leg lands at is recorded by the kernel at its touchdown, by the law:
    the held leg at α, the leg retracting from the apex at α + ω·(time since the apex) in a
    running step, which is −v_y/g at its touchdown."""
    held = sg.simulate(860.0, 0.90, 0.0, [78.0] * 2)
    assert np.allclose(held.steps.landing_alpha, 78.0, rtol=0, atol=0)
    omega = 60.0
    params = sg.SLIPParams(swing_law="retract-from-apex", retraction_rate=omega)
    run = sg.simulate(860.0, 0.90, 0.0, [78.0] * 2, params)
    assert list(run.steps.outcome) == ["run", "run"]
    landings = run.landings()
    since_apex = -landings.vy.to_numpy() / params.g
    assert np.all(since_apex > 0)
    assert np.allclose(run.steps.landing_alpha, 78.0 + omega * since_apex, atol=1e-12)


def test_a_damped_leg_is_simulated_and_refused_by_maps(tmp_path):
    params = sg.SLIPParams(leg_damping=100.0)
    traj = sg.simulate(820.0, 0.97, 0.0, [69.0] * 3, params, dt=0.002)
    energy = traj.energy()
    assert energy[-1] < energy[0] - 1.0
    assert np.all(np.diff(energy) < 1e-6)  # lost, never gained
    result = sg.step(820.0, 0.97, 0.0, 69.0, params)
    assert result.energy_change < -1.0
    assert abs(sg.step(820.0, 0.97, 0.0, 69.0).energy_change) < 1e-6
    for call in (lambda: sg.compute_maps([820.0], grid=sg.Grid.quick(), params=params,
                                         cache_dir=tmp_path),
                 lambda: sg.step_batch([820.0], [0.97], [0.0], [69.0], params),
                 lambda: sg.step_angles(820.0, [0.97], [0.0], [69.0], params)):
        with pytest.raises(ValueError, match="loses energy in every step"):
            call()
    assert not list(tmp_path.iterdir())


def test_the_cli_takes_the_laws_and_refuses_a_damped_map(tmp_path):
    ok = runner.invoke(app, ["simulate", "-E", "860", "--r", "0.9", "--alpha", "78",
                             "--steps", "2", "--swing-law", "retract-from-apex",
                             "--retraction-rate", "50"])
    assert ok.exit_code == 0 and ok.output.count("run") >= 2, ok.output
    damped = runner.invoke(app, ["simulate", "-E", "820", "--r", "0.97", "--alpha", "69",
                                 "--leg-damping", "100"])
    assert damped.exit_code == 0, damped.output
    refused = runner.invoke(app, ["maps", "-E", "820", "--grid", "quick", "--leg-damping", "100",
                                  "--cache-dir", str(tmp_path)])
    assert refused.exit_code == 2, refused.output
    assert "`--leg-damping` = 100 N s/m loses energy in every step" in refused.output
    assert len(refused.output.strip().splitlines()) == 1 and "Traceback" not in refused.output
    mixed = runner.invoke(app, ["simulate", "-E", "820", "--r", "0.97", "--alpha", "69",
                                "--swing-law", "feedback", "--retraction-rate", "50"])
    assert mixed.exit_code == 2 and "`--retraction-rate` is the coefficient" in mixed.output
    unknown = runner.invoke(app, ["simulate", "-E", "820", "--r", "0.97", "--alpha", "69",
                                  "--swing-law", "hold"])
    assert unknown.exit_code == 2 and "'hold' is not one of held" in unknown.output
    help_text = runner.invoke(app, ["simulate", "--help"]).output
    for option in ("--swing-law", "--retraction-rate", "--swing-gain", "--leg-damping"):
        assert option in help_text


def test_retraction_from_is_another_spelling_of_the_law():
    """Seyfarth, Geyer & Herr's 'retraction from the apex' spelled as they say it: the same
    model as ``swing_law``, and a contradiction refused."""
    from_apex = sg.SLIPParams(retraction_rate=50.0, retraction_from="apex")
    assert from_apex == sg.SLIPParams(retraction_rate=50.0, swing_law="retract-from-apex")
    assert dataclasses.replace(from_apex, k=21_000.0).swing_law_name == "retract-from-apex"
    assert sg.SLIPParams(retraction_rate=50.0, retraction_from="S").swing_law_name == "retract"
    with pytest.raises(ValueError, match="`retraction_from` must be 'S' or 'apex'"):
        sg.SLIPParams(retraction_from="top")
    with pytest.raises(ValueError, match="but `swing_law` is 'retract'"):
        sg.SLIPParams(retraction_from="apex", swing_law="retract")


def test_with_swing_law_sets_one_law_and_clears_the_others():
    feedback = sg.SLIPParams(retraction_rate=50.0).with_swing_law("feedback", -3.0)
    assert (feedback.swing_law_name, feedback.swing_gain, feedback.retraction_rate) == (
        "feedback", -3.0, 0.0)
    assert sg.SLIPParams().with_swing_law("retract_from_apex", 0.0) == sg.SLIPParams()
    with pytest.raises(ValueError, match="'held' has no coefficient"):
        sg.SLIPParams().with_swing_law("held", 1.0)
    with pytest.raises(ValueError, match="`swing_law` must be one of"):
        sg.SLIPParams().with_swing_law("hop", 1.0)

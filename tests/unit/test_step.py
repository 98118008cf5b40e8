import dataclasses

import numpy as np
import pytest

import slipgait as sg
from slipgait import Outcome, SLIPParams, SolverOptions
from slipgait.section import apex, vx_from_energy, vy_limit
from slipgait.step import SHARED_PHASE_STEPS

from ..conftest import random_states

P = SLIPParams()

# Hand-built states (E [J], r [m], vy [m/s], alpha [deg]) for each outcome under the default rule.
STATES = {
    Outcome.WALK: (818.4, 0.9781, 0.0156, 72.72),
    Outcome.GROUNDED_RUN: (891.2, 0.9194, -0.1792, 70.63),
    Outcome.RUN: (881.3, 0.9119, -0.0233, 78.68),
    Outcome.FALL: (787.3, 0.9638, -0.3057, 85.79),
    Outcome.BACKWARDS: (786.5, 0.9503, -0.1196, 56.58),
    Outcome.FRONT_LIFTOFF: (885.6, 0.9145, -0.4311, 67.65),
    Outcome.LIFTOFF_BEFORE_MIDSTANCE: (876.6, 0.9726, 0.0502, 65.0),
}
# Rises through the touchdown height with the new leg unable to load.
NO_LOAD_STATE = (808.14, 0.94266, 0.9333, 86.42)


@pytest.mark.parametrize("outcome", list(STATES))
def test_each_outcome_reached_by_a_constructed_state(outcome):
    assert sg.step(*STATES[outcome]).outcome == outcome


def test_no_load_touchdown_fails_only_under_first_crossing():
    strict = SLIPParams(touchdown_rule="first-crossing")
    assert sg.step(*NO_LOAD_STATE, params=strict).outcome == Outcome.NO_LOAD_TOUCHDOWN
    assert sg.step(*NO_LOAD_STATE).outcome != Outcome.NO_LOAD_TOUCHDOWN


def test_timeout_when_the_body_hardly_moves():
    E = P.minimum_energy + 0.5 * P.m * 0.3**2
    r_apex = apex(E, P)[0]
    res = sg.step(E, r_apex, vy_limit(E, P) * (1 - 1e-9), 90.0,
                  options=SolverOptions(max_time_s=1.0))
    assert res.outcome == Outcome.TIMEOUT
    assert res.duration == pytest.approx(1.0)


@pytest.mark.parametrize("E", [780.0, 840.0, 900.0])
def test_state_without_forward_speed_goes_backwards_at_once(E):
    """The ends of the feasible r range at v_y = 0 have v_x = 0: the leg is vertical and stays
    so, and the step is classified at t = 0 (it integrated to the 10 s limit: TIMEOUT)."""
    r_axis = sg.Grid.quick().axes(E, P)[0]
    for r in r_axis[[0, -1]]:
        if vx_from_energy(E, r, 0.0, P) > 0.0:
            continue  # r = r0 from 785 J up, where v_x > 0
        res = sg.step(E, r, 0.0, 70.0)
        assert (res.outcome, res.duration) == (Outcome.BACKWARDS, 0.0)
        codes = sg.step_angles(E, [r], [0.0], [60.0, 70.0, 80.0])[0]
        assert np.all(codes == Outcome.BACKWARDS)


def _first_events(E, r, vy, params=P):
    events = sg.simulate(E, r, vy, [70.0], params=params).events
    return list(events["kind"][:2]), float(events["t"].iloc[1])


def test_rest_length_start_decided_by_the_leg_motion():
    """On S with r = r0 and v_y = 0 the leg has L' = 0: slow (v_x² < g·r0) it compresses and
    the step goes on in stance to touchdown; fast (v_x² > g·r0) it extends and lifts off at
    t = 0; rising (v_y > 0) it lifts off at t = 0 too."""
    kinds, t = _first_events(820.0, P.r0, 0.0)
    assert kinds == ["midstance", "touchdown"] and t > 0.1
    fast = SLIPParams(m=1.0)  # 20 J at r0 leaves v_x² = 2·(20 − g·r0) > g·r0
    assert _first_events(20.0, fast.r0, 0.0, fast) == (["midstance", "liftoff"], 0.0)
    assert _first_events(820.0, P.r0, 0.3) == (["midstance", "liftoff"], 0.0)


def test_infeasible_start_in_batch_is_marked_not_computed():
    codes, r1, vy1 = sg.step_batch(820.0, np.array([0.97, 0.5]), 0.0, 69.0)
    assert codes[1] == Outcome.INFEASIBLE and np.isnan(r1[1]) and np.isnan(vy1[1])
    assert codes[0] != Outcome.INFEASIBLE


def test_step_batch_broadcasts():
    alphas = np.linspace(65.0, 75.0, 5)
    codes, r1, _ = sg.step_batch(820.0, np.array([[0.96], [0.97]]), 0.0, alphas)
    assert codes.shape == r1.shape == (2, 5)
    assert codes.dtype == np.int8


def test_results_identical_with_one_and_two_threads():
    states = random_states(400, seed=4)
    E, r, vy, alpha = map(np.array, zip(*states))
    one = sg.step_batch(E, r, vy, alpha, threads=1)
    two = sg.step_batch(E, r, vy, alpha, threads=2)
    for a, b in zip(one, two):
        np.testing.assert_array_equal(a, b)


def test_map_kernel_identical_with_one_and_two_threads():
    # step_angles hands states to threads one at a time, in whatever order they come free.
    r, vy = np.meshgrid(np.linspace(0.93, 0.99, 7), np.linspace(-0.4, 0.4, 7), indexing="ij")
    alpha = np.arange(60.0, 80.0, 0.5)
    one = sg.step_angles(840.0, r, vy, alpha, threads=1)
    two = sg.step_angles(840.0, r, vy, alpha, threads=2)
    for a, b in zip(one, two):
        np.testing.assert_array_equal(a, b)


def test_falling_rule_has_no_grounded_running():
    state = STATES[Outcome.GROUNDED_RUN]
    falling = dataclasses.replace(P, touchdown_rule="falling")
    assert sg.step(*state, params=falling).outcome != Outcome.GROUNDED_RUN
    states = random_states(300, seed=5)
    E, r, vy, alpha = map(np.array, zip(*states))
    codes, _, _ = sg.step_batch(E, r, vy, alpha, params=falling)
    assert not np.any(codes == Outcome.GROUNDED_RUN)


def test_walking_identical_under_all_rules():
    """A walking step touches down while falling with a loading leg: every rule agrees."""
    results = [sg.step(*STATES[Outcome.WALK], params=SLIPParams(touchdown_rule=rule))
               for rule in ("loading", "first-crossing", "falling")]
    assert all(res.outcome == Outcome.WALK for res in results)
    assert results[0] == results[1] == results[2]


@pytest.mark.parametrize("kwargs, error, match", [
    (dict(alpha=95.0), ValueError, r"`alpha` must lie in \[0.01, 90\] deg .*got 95.0"),
    (dict(alpha=0.0), ValueError, r"`alpha` must lie in \[0.01, 90\] deg"),
    (dict(alpha=0.0099), ValueError, r"`alpha` must lie in \[0.01, 90\] deg"),
    (dict(E="820"), TypeError, r"`E` must be a real number"),
    (dict(r="0.97"), TypeError, r"`r` must be a real number"),
    (dict(alpha=True), TypeError, r"`alpha` must be a real number"),
    (dict(params="paper"), TypeError, r"`params` must be a SLIPParams"),
    (dict(options={}), TypeError, r"`options` must be a SolverOptions"),
    (dict(alpha=float("nan")), ValueError, r"`alpha` must lie"),
    (dict(r=float("inf")), ValueError, r"`r` must be finite \[m\]"),
    (dict(vy=float("nan")), ValueError, r"`vy` must be finite \[m/s\]"),
    (dict(E=500.0), ValueError, r"`E` must be a finite energy"),
    (dict(r=0.5), ValueError, r"outside the feasible region of S"),
    (dict(vy=3.0), ValueError, r"outside the feasible region of S"),
    (dict(r=np.array([0.97, 0.98])), TypeError, r"use `step_batch` for arrays"),
])
def test_bad_input_raises(kwargs, error, match):
    args = dict(E=820.0, r=0.97, vy=0.0, alpha=69.0) | kwargs
    with pytest.raises(error, match=match):
        sg.step(**args)


def test_bad_batch_input_raises():
    with pytest.raises(ValueError, match=r"`alpha` must lie in \[0.01, 90\] deg"):
        sg.step_batch(820.0, [0.97, 0.98], 0.0, [69.0, -1.0])
    with pytest.raises(ValueError, match=r"`threads` must be an integer"):
        sg.step_batch(820.0, 0.97, 0.0, 69.0, threads=0)


@pytest.mark.parametrize("rule, retraction_rate", [("loading", 0.0), ("first-crossing", 0.0),
                                                    ("falling", 0.0), ("loading", 120.0),
                                                    ("falling", 300.0)])
@pytest.mark.parametrize("E", [780.0, 860.0])
def test_step_angles_equals_step_batch_bit_for_bit(rule, retraction_rate, E):
    """Sharing the first stance phase among angles changes nothing, under every touchdown rule
    and with a retracting swing leg, also when the shared phase overflows its capacity and
    each angle is recomputed."""
    params = SLIPParams(touchdown_rule=rule, retraction_rate=retraction_rate)
    grid = sg.Grid(n_r=7, n_vy=7, alpha_step=1.5)
    r_axis, vy_axis = grid.axes(E, params)
    expected = sg.step_batch(E, r_axis[:, None, None], vy_axis[None, :, None],
                             grid.alpha[None, None, :], params)
    assert len(np.unique(expected[0])) >= 6  # many outcomes, incl. infeasible corners
    for capacity in (SHARED_PHASE_STEPS, 3, 0):
        shared = sg.step_angles(E, r_axis[:, None], vy_axis[None, :], grid.alpha, params,
                                capacity=capacity)
        for got, want in zip(shared, expected):
            assert got.shape == want.shape
            assert np.array_equal(got, want, equal_nan=True)


@pytest.mark.parametrize("stride", [2, 3, 4, 7])
def test_a_strided_scan_integrates_its_angles_exactly_and_fills_only_failure_bands(stride):
    """Every cell of a strided scan is the full scan's, bit for bit, or lies strictly between
    two angles of the coarse scan that fell or rolled back alike, as did the coarse angle
    beyond each, and got that code (with nan next states); so a run of gait angles it
    misses is shorter than the stride."""
    params = SLIPParams()
    grid = sg.Grid(n_r=6, n_vy=6, alpha_min=55.0, alpha_max=90.0, alpha_step=0.1)
    E = 840.0
    r_axis, vy_axis = grid.axes(E, params)
    full = sg.step_angles(E, r_axis[:, None], vy_axis[None, :], grid.alpha, params, stride=1)
    scan = sg.step_angles(E, r_axis[:, None], vy_axis[None, :], grid.alpha, params,
                          stride=stride)
    n = grid.alpha.size
    coarse = sorted({*range(0, n, stride), n - 1})
    same = (scan[0] == full[0]) & np.isclose(scan[1], full[1], rtol=0, atol=0, equal_nan=True)
    filled = np.zeros(full[0].shape, dtype=bool)
    codes = full[0]
    for g, (a, b) in enumerate(zip(coarse[:-1], coarse[1:])):
        around = coarse[max(g - 1, 0):g + 3]
        alike = np.all(codes[..., around] == codes[..., a][..., None], axis=-1) & np.isin(
            codes[..., a], [Outcome.FALL, Outcome.BACKWARDS])
        filled[..., a + 1:b] = alike[..., None]
        assert np.array_equal(scan[0][..., a + 1:b][alike], np.broadcast_to(
            full[0][..., a][..., None], full[0][..., a + 1:b].shape)[alike])
    assert np.all(same | filled) and filled.mean() > 0.1  # many failures not integrated
    assert np.all(np.isnan(scan[1][filled])) and np.all(np.isnan(scan[2][filled]))
    integrated = ~filled
    for got, want in zip(scan, full):
        assert np.array_equal(got[integrated], want[integrated], equal_nan=True)


def test_maps_scanned_by_the_default_stride_give_the_regions_of_a_full_scan():
    """The default scan (every 4th angle at 0.1°) resolves every Δα above 0.2° exactly; a
    smaller Δα is refused on its maps."""
    strided = sg.Grid(n_r=13, n_vy=13, alpha_min=55.0, alpha_max=90.0, alpha_step=0.1)
    assert strided.angle_stride == 4 and strided.delta_alpha_floor == pytest.approx(0.2)
    full = dataclasses.replace(strided, angle_stride=1)
    deltas = [0.25, 0.5, 1.0, 2.0]
    a = sg.compute_regions(sg.compute_maps([800.0, 860.0], strided, use_cache=False), deltas)
    b = sg.compute_regions(sg.compute_maps([800.0, 860.0], full, use_cache=False), deltas)
    masks = [name for name in b.data_vars if b[name].dtype == bool]
    assert len(masks) > 10
    for name in masks:
        assert np.array_equal(a[name].values, b[name].values), name
    with pytest.raises(ValueError, match="must be above 0.2 deg"):
        sg.compute_regions(sg.compute_maps([800.0], strided, use_cache=False), [0.2])


def test_step_angles_rejects_bad_input():
    with pytest.raises(ValueError, match="alpha"):
        sg.step_angles(820.0, 0.97, 0.0, [[60.0, 70.0]])
    with pytest.raises(ValueError, match="alpha"):
        sg.step_angles(820.0, 0.97, 0.0, [95.0])
    with pytest.raises(ValueError, match="capacity"):
        sg.step_angles(820.0, 0.97, 0.0, [60.0], capacity=-1)
    with pytest.raises(ValueError, match="stride"):
        sg.step_angles(820.0, 0.97, 0.0, [60.0], stride=0)
    with pytest.raises(ValueError, match="r"):
        sg.step_angles(820.0, np.nan, 0.0, [60.0])


def test_a_capacity_beyond_memory_is_refused():
    """``capacity=10**12`` was a SystemError from inside numba's allocation."""
    with pytest.raises(ValueError, match="`capacity` must be an integer in"):
        sg.step_angles(820.0, [0.97], [0.0], [70.0], capacity=10**12)


@pytest.mark.parametrize("rule", ["loading", "first-crossing", "falling"])
def test_no_step_lands_with_its_leg_past_the_vertical(rule):
    """Every completed step of a fast-retracting leg lands at or before 90°; the state of the
    report (840 J, r = 0.8976 m, 1000 deg/s) ran a step landing at 449.9° before the bound."""
    params = SLIPParams(touchdown_rule=rule, retraction_rate=1000.0)
    landed = []
    for alpha in np.arange(45.0, 90.01, 1.5):
        step = sg.simulate(840.0, 0.8976, 0.0, [alpha], params).steps.iloc[0]
        if Outcome(int(step.code)).is_gait:
            landed.append(step.landing_alpha)
        else:
            assert np.isnan(step.landing_alpha) or step.landing_alpha <= 90.0
    assert all(0.0 < angle <= 90.0 for angle in landed), landed
    codes = sg.step_batch(840.0, 0.8976, 0.0, np.arange(45.0, 90.01, 1.5), params)[0]
    assert Outcome.LANDING_PAST_VERTICAL in set(Outcome(int(c)) for c in codes)


def test_work_beyond_memory_is_refused_before_anything_is_allocated():
    """``step_batch``/``step_angles``/``symmetric_gaits`` raised numpy's ArrayMemoryError
    (2–93 GiB) instead of one line; broadcast views cost nothing, so the refusal is cheap."""
    from slipgait.step import step_angles

    huge = np.broadcast_to(0.97, (10**6, 10**5))
    with pytest.raises(ValueError, match=r"100,000,000,000 steps at once would need about "
                                         r"7300\.0 GB, more than half of this machine"):
        sg.step_batch(820.0, huge, 0.0, 69.0)
    with pytest.raises(ValueError, match=r"10,000,000,000 steps at once would need"):
        step_angles(820.0, np.broadcast_to(0.97, (10**7,)), 0.0, np.linspace(10.0, 80.0, 1000))
    with pytest.raises(ValueError, match=r"A scan of 100,000,000 leg lengths × 451 angles"):
        sg.symmetric_gaits(840.0, n_r=10**8)


def test_the_first_call_of_an_uncompiled_kernel_says_it_compiles(monkeypatch, capsys):
    """On a fresh install the first ``simulate`` and the first map each compiled for about a
    minute and printed nothing; a retracting leg's model compiles a copy of its own (a
    minute more), which a held leg's compiled copy does not stand for."""
    import importlib
    from types import SimpleNamespace

    import numba

    step_module = importlib.import_module("slipgait.step")  # sg.step is the function
    held = step_module.kernel_model(SLIPParams())
    retracting = step_module.kernel_model(SLIPParams(retraction_rate=50.0))

    reads = []

    def kernel(*on_disk, in_process=()):
        index = {((numba.float64, numba.typeof(model)), "magic", "hashes"): "file"
                 for model in on_disk}
        return SimpleNamespace(signatures=[(numba.typeof(model),) for model in in_process],
                               _cache=SimpleNamespace(_cache_file=SimpleNamespace(
                                   _load_index=lambda: reads.append(1) or index)))

    monkeypatch.setattr(step_module, "_COMPILE_SAID", set())
    monkeypatch.setattr(step_module, "_COMPILE_CHECKED", set())
    assert not step_module.compiles_first(kernel(held), held)  # on disk: loads at once
    assert not step_module.compiles_first(kernel(in_process=[held]), held)
    assert step_module.compiles_first(kernel(held), retracting)
    assert step_module.compiles_first(kernel(in_process=[held]), retracting)
    kernels = [kernel(held), kernel(), kernel(), kernel(held), SimpleNamespace(signatures=[])]
    step_module.announce_compile(kernels[4], held)  # another numba: silent rather than guess
    before = len(reads)
    step_module.announce_compile(kernels[0], held)
    step_module.announce_compile(kernels[0], held)  # one kernel and type: its index read once
    assert capsys.readouterr().err == "" and len(reads) == before + 1
    step_module.announce_compile(kernels[1], held)
    step_module.announce_compile(kernels[2], held)  # said once a process for each model type
    assert capsys.readouterr().err.count("compiling the step kernels once") == 1
    step_module.announce_compile(kernels[3], retracting)
    assert capsys.readouterr().err.count("compiling the step kernels once") == 1


def test_which_model_types_are_compiled_is_read_off_numbas_own_index():
    """``compiles_first`` reads numba's real cache index: a kernel that ran in this process
    for the held leg holds that model's type on disk too."""
    import importlib

    step_module = importlib.import_module("slipgait.step")
    from slipgait.kernels.stepmap import step_map_batch

    sg.step_batch(840.0, [0.97], 0.0, 69.0)
    held = step_module.kernel_model(SLIPParams())
    assert not step_module.compiles_first(step_map_batch, held)
    index = step_map_batch._cache._cache_file._load_index()
    assert any(type(held).__name__ in str(key[0]) for key in index)


@pytest.mark.parametrize("swing", [{}, {"retraction_rate": 50.0}])
def test_step_heights_are_the_simulated_steps_heights_bit_for_bit(swing):
    from slipgait.step import step_heights

    params = SLIPParams(**swing)
    for E, r, vy, alpha in [(820.0, 0.97, 0.0, 69.0), (840.0, 0.99, 0.1, 80.0),
                            (900.0, 0.95, -0.2, 60.0), (780.0, 0.98, 0.0, 85.0)]:
        traj = sg.simulate(E, r, vy, [alpha], params)
        np.testing.assert_array_equal(step_heights(E, r, vy, alpha, params), traj.y)
    with pytest.raises(ValueError, match="alpha"):
        step_heights(820.0, 0.97, 0.0, 95.0)


def test_a_batch_of_one_state_among_scalars_passes_numba_no_broadcast_view():
    """``step_batch(E, [r], vy, alpha)`` broadcast to one element, which
    ``np.ascontiguousarray`` kept as a view: numba warned (FutureWarning) that it would
    refuse it; the apex map's batch likewise. The suite turns warnings into errors."""
    codes, r1, _ = sg.step_batch(840.0, [0.97], 0.0, 69.0)
    assert codes.shape == r1.shape == (1,)
    assert np.shape(sg.apex_step(840.0, [0.95], 70.0).outcome) == (1,)


def test_quiet_steps_share_one_recorder_that_none_of_them_writes():
    """``step`` and ``angle_stepper`` share one placeholder recorder (making it was a third of
    a step's time outside the kernel): after walks, runs and failures of both swing-leg
    models it still holds nothing, so no step can see another's records."""
    import importlib

    stepping = importlib.import_module("slipgait.step")
    quiet = stepping._quiet_recorder()
    before = [array.copy() for array in quiet[1:]]
    retracting = dataclasses.replace(P, retraction_rate=50.0)
    outcomes = {sg.step(E, r, vy, alpha, params).outcome
                for (E, r, vy, alpha), params in zip(random_states(40, seed=11),
                                                     [P, retracting] * 20)}
    assert {Outcome.WALK, Outcome.RUN} <= outcomes and len(outcomes) >= 4
    assert stepping._quiet_recorder() is quiet and not quiet.record
    for array, old in zip(quiet[1:], before):
        np.testing.assert_array_equal(array, old)
    np.testing.assert_array_equal(quiet.counts, [0, 0])


def test_an_angle_stepper_steps_as_step_does_at_every_angle():
    """``angle_stepper`` checks the state once; each of its steps is ``step``'s, bit for bit
    (the symmetric gaits' Brent searches call it), and a bad state or angle is refused."""
    from slipgait.step import angle_stepper

    retracting = dataclasses.replace(P, retraction_rate=50.0)
    outcomes = set()
    for (E, r, vy, _), params in zip(random_states(12, seed=7), [P, retracting] * 6):
        stepper = angle_stepper(E, r, vy, params)
        for alpha in np.linspace(55.0, 88.0, 7):
            np.testing.assert_equal(dataclasses.astuple(stepper(alpha)),
                                    dataclasses.astuple(sg.step(E, r, vy, alpha, params)))
            outcomes.add(stepper(alpha).outcome)
    assert {Outcome.WALK, Outcome.RUN} <= outcomes  # completed steps compared, not only nan
    with pytest.raises(ValueError, match="outside the feasible region"):
        angle_stepper(820.0, 0.5, 0.0)
    with pytest.raises(ValueError, match="`alpha` must lie in"):
        angle_stepper(820.0, 0.97, 0.0)(95.0)

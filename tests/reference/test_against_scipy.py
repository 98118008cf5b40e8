"""The compiled step map against the independent scipy DOP853 reference (docs/numerics.md,
'What the tests check')."""

from collections import Counter

import numpy as np
import pytest

import slipgait as sg
from slipgait import Outcome, SLIPParams

from ..conftest import random_states
from .scipy_reference import reference_step, reference_step_energy

N_STATES = 400
STATE_TOLERANCE = 1e-8
"""Largest allowed |Δr'| [m] and |Δv_y'| [m/s] (docs/numerics.md, 'What the tests check')."""
BOUNDARY_PROBE_DEG = 1e-5
"""A disagreement counts as at an outcome boundary when the kernel's outcome changes within
this many degrees of the angle."""
MAX_BOUNDARY_FRACTION = 0.02
BOUNDARY_PROBE_M = 1e-5
"""A disagreement of a model variant also counts as at an outcome boundary when the kernel's
outcome changes within this many metres of the state's r (a damped leg's lift-off guard that
only grazes zero before the touchdown, where no angle matters)."""


@pytest.fixture(scope="module")
def comparison():
    states = random_states(N_STATES, seed=11)
    E, r, vy, alpha = map(np.array, zip(*states))
    codes, r1, vy1 = sg.step_batch(E, r, vy, alpha)
    reference = [reference_step(*state, SLIPParams()) for state in states]
    return states, codes, r1, vy1, reference


def test_sample_covers_every_gait_and_failures(comparison):
    _, codes, *_ = comparison
    seen = Counter(Outcome(int(c)) for c in codes)
    for gait in (Outcome.WALK, Outcome.GROUNDED_RUN, Outcome.RUN):
        assert seen[gait] >= 5, seen
    assert sum(n for o, n in seen.items() if not o.is_gait) >= 50, seen


def _near_boundary(state, outcome):
    E, r, vy, alpha = state
    nearby = [sg.step(E, r, vy, alpha + d).outcome
              for d in (-BOUNDARY_PROBE_DEG, BOUNDARY_PROBE_DEG)]
    return any(o != outcome for o in nearby)


def test_same_outcome_away_from_boundaries(comparison):
    states, codes, _, _, reference = comparison
    mismatches = [i for i, ref in enumerate(reference) if ref[0] != codes[i]]
    assert len(mismatches) <= MAX_BOUNDARY_FRACTION * len(states)
    for i in mismatches:
        assert _near_boundary(states[i], Outcome(int(codes[i]))), states[i]


def test_next_state_agrees_to_1e_8(comparison):
    _, codes, r1, vy1, reference = comparison
    compared = 0
    for i, (outcome, r_ref, vy_ref) in enumerate(reference):
        if outcome == codes[i] and outcome.is_gait:
            assert abs(r1[i] - r_ref) <= STATE_TOLERANCE
            assert abs(vy1[i] - vy_ref) <= STATE_TOLERANCE
            compared += 1
    assert compared >= 60


@pytest.mark.parametrize("rule", ["first-crossing", "falling"])
def test_other_touchdown_rules_agree(rule):
    params = SLIPParams(touchdown_rule=rule)
    states = random_states(100, seed=12)
    disagreements = 0
    for state in states:
        ours = sg.step(*state, params=params)
        outcome, r_ref, vy_ref = reference_step(*state, params)
        if outcome != ours.outcome:
            disagreements += 1
            continue
        if outcome.is_gait:
            assert abs(ours.r - r_ref) <= STATE_TOLERANCE
            assert abs(ours.vy - vy_ref) <= STATE_TOLERANCE
    assert disagreements <= MAX_BOUNDARY_FRACTION * len(states)


def _agreement(params, seed, n_states=120, alphas=(60.0, 90.0)):
    """Kernel against reference on ``n_states`` random states with angles in ``alphas``
    [deg]: outcomes away from boundaries, next states to 1e-8 for the gaits; returns the
    outcomes compared."""
    states = random_states(n_states, seed=seed, alphas=alphas)
    E, r, vy, alpha = map(np.array, zip(*states))
    results = [sg.step(*state, params=params) for state in states]
    compared, mismatches = Counter(), []
    for i, state in enumerate(states):
        outcome, r_ref, vy_ref = reference_step(*state, params)
        if outcome != results[i].outcome:
            mismatches.append(i)
            continue
        compared[outcome] += 1
        if outcome.is_gait:
            assert abs(results[i].r - r_ref) <= STATE_TOLERANCE, (state, results[i])
            assert abs(results[i].vy - vy_ref) <= STATE_TOLERANCE, (state, results[i])
    assert len(mismatches) <= MAX_BOUNDARY_FRACTION * len(states), mismatches
    for i in mismatches:
        E, r, vy, alpha = states[i]
        nearby = [sg.step(E, r, vy, alpha + d, params).outcome
                  for d in (-BOUNDARY_PROBE_DEG, BOUNDARY_PROBE_DEG)]
        nearby += [sg.step(E, r + d, vy, alpha, params).outcome  # a lift-off that grazes
                   for d in (-BOUNDARY_PROBE_M, BOUNDARY_PROBE_M)]  # zero: before touchdown,
        assert any(o != results[i].outcome for o in nearby), states[i]  # α changes nothing
    return compared


@pytest.mark.parametrize("rule, retraction_rate", [("loading", 40.0), ("loading", 150.0),
                                                    ("loading", 600.0), ("first-crossing", 150.0),
                                                    ("falling", 150.0)])
def test_a_retracting_swing_leg_agrees(rule, retraction_rate):
    """With swing-leg retraction (the leg's angle α + ω·t, docs/model.md) the compiled map and
    the reference agree as without: outcomes away from boundaries, next states to 1e-8, for
    walking, grounded running, running (whose flight is then integrated) and failures."""
    params = SLIPParams(touchdown_rule=rule, retraction_rate=retraction_rate)
    compared = _agreement(params, seed=21)
    assert compared[Outcome.WALK] >= 3 and sum(compared.values()) >= 100, compared
    if retraction_rate <= 150.0 and rule != "first-crossing":
        assert compared[Outcome.RUN] >= 3, compared
    codes = sg.step_batch(*map(np.array, zip(*random_states(120, seed=21))), params)[0]
    assert Counter(Outcome(int(c)) for c in codes) == Counter(
        sg.step(*state, params=params).outcome for state in random_states(120, seed=21))


LAW_CASES = [("held", {}), ("retract", {"retraction_rate": 50.0}),
             ("retract-from-apex", {"retraction_rate": 50.0}),
             ("retract-from-apex", {"retraction_rate": 300.0}),
             ("feedback", {"swing_gain": -20.0}), ("feedback", {"swing_gain": 15.0})]
"""Every swing-leg law with coefficients that move the leg (``test_every_swing_law_is_checked``
fails for a law added without a case here, and so without its reference counterpart)."""


def test_every_swing_law_is_checked():
    assert {law for law, _ in LAW_CASES} == set(sg.SLIPParams.__dataclass_fields__[
        "swing_law"].metadata["choices"])


@pytest.mark.parametrize("law, coefficients", LAW_CASES)
def test_each_swing_law_agrees(law, coefficients):
    """Each swing-leg law against the reference, which restates it apart
    (``scipy_reference.swing_angle``): outcomes, next states to 1e-8, angles of 55–85°."""
    params = SLIPParams(swing_law=law, **coefficients)
    compared = _agreement(params, seed=31, alphas=(55.0, 85.0))
    assert sum(compared[g] for g in (Outcome.WALK, Outcome.GROUNDED_RUN, Outcome.RUN)) >= 10, \
        compared


@pytest.mark.parametrize("damping", [100.0, 400.0])
def test_a_damped_leg_agrees_and_loses_what_its_dampers_dissipate(damping):
    """A damped leg (force k(r0 − L) − c·L', pushing only, lift-off where it reaches zero)
    against the reference: next states to 1e-8, and the energy a step loses (``energy_change``,
    from the kernel's next state) is what the reference's fifth state adds up to 1e-6 J: the
    dampers' integrated power c·L'² and the spring energy ½k(r0 − L)² of each leg that lifts
    off still compressed (a massless leg's spring empties as it leaves the ground)."""
    params = SLIPParams(leg_damping=damping)
    compared = _agreement(params, seed=41, n_states=80)
    assert sum(compared[g] for g in (Outcome.WALK, Outcome.GROUNDED_RUN, Outcome.RUN)) >= 10, \
        compared
    losses = []
    for state in random_states(80, seed=41):
        ours = sg.step(*state, params=params)
        outcome, *_, lost = reference_step_energy(*state, params)
        if outcome == ours.outcome and outcome.is_gait:
            assert ours.energy_change < 0.0
            assert abs(ours.energy_change + lost) <= 1e-6, (state, ours, lost)
            losses.append(-ours.energy_change)
    assert len(losses) >= 10 and min(losses) > 1e-3


@pytest.mark.parametrize("rule", ["loading", "first-crossing", "falling"])
@pytest.mark.parametrize("retraction_rate", [1000.0, 2000.0])
def test_a_leg_turned_past_the_vertical_never_lands(rule, retraction_rate):
    """At rates that turn the swing leg past the vertical before it reaches the ground, the
    kernel and the reference (which states the bound apart) both fail those steps as
    LANDING_PAST_VERTICAL under every rule (a leg at 1000 deg/s completed a 'run' landing at
    449.9°, after a full turn, before the bound), and agree on the rest."""
    params = SLIPParams(touchdown_rule=rule, retraction_rate=retraction_rate)
    states = random_states(60, seed=23)
    E, r, vy, alpha = map(np.array, zip(*states))
    codes = sg.step_batch(E, r, vy, alpha, params)[0]
    reference = [reference_step(*state, params)[0] for state in states]
    past = [Outcome(int(c)) == Outcome.LANDING_PAST_VERTICAL for c in codes]
    assert sum(past) >= 10, Counter(Outcome(int(c)) for c in codes)
    assert sum(ours != ref for ours, ref in zip(codes, reference)) \
        <= MAX_BOUNDARY_FRACTION * len(states)


PAPER_ENERGIES = np.arange(780.0, 901.0, 10.0)
"""The energies of the paper's analyses [J] (``slipgait reproduce``)."""
REST_LENGTH_ANGLES = np.arange(50.0, 89.0, 5.0)


def _agrees_with_reference(E, r, alpha, outcome, r1, vy1):
    ref, r_ref, vy_ref = reference_step(E, r, 0.0, alpha, SLIPParams())
    if ref != outcome:
        return False
    return not ref.is_gait or max(abs(r1 - r_ref), abs(vy1 - vy_ref)) <= STATE_TOLERANCE


@pytest.mark.parametrize("E", PAPER_ENERGIES)
def test_grid_state_at_rest_length_agrees(E):
    """The map's grid point (r0, 0) (on every energy's r axis from 785 J up), and states within
    a rounding error of it: the leg starts at rest length with no speed along it, and must not
    lift off at once (it did: such steps flew and went backwards)."""
    low, high = sg.Grid.paper().axes(E, SLIPParams())[0][[0, -1]]
    for r in {high, high - 1e-12, high - 1e-9}:
        codes, r1, vy1 = sg.step_angles(E, [r], [0.0], REST_LENGTH_ANGLES)[:3]
        for j, alpha in enumerate(REST_LENGTH_ANGLES):
            assert _agrees_with_reference(E, r, alpha, codes[0, j], r1[0, j], vy1[0, j]), (
                E, r, alpha, Outcome(int(codes[0, j])))


def test_rest_length_state_at_vertical_touchdown_is_the_limit_from_below():
    """At α = 90° the touchdown height is r0 itself, so from (r0, 0) both guards start at zero;
    the step is then the limit of the steps from just below r0 (scipy's reference instead
    reports whatever its convention for an event at t = 0 gives)."""
    for E in PAPER_ENERGIES[1:]:
        at = sg.step(E, SLIPParams().r0, 0.0, 90.0)
        below = sg.step(E, SLIPParams().r0 - 1e-12, 0.0, 90.0)
        assert at.outcome == below.outcome == reference_step(E, SLIPParams().r0 - 1e-12, 0.0,
                                                             90.0, SLIPParams())[0]

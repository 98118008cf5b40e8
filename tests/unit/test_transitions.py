import numpy as np
import pandas as pd
import pytest

import slipgait as sg
from slipgait.maps import Grid, compute_maps
from slipgait.gaits import symmetric_gaits
from slipgait.transitions import HOLD_STEPS, LEAD_STEPS, NoTransition, plan_transition

GRID = Grid(n_r=41, n_vy=41, alpha_min=55.0, alpha_max=90.0, alpha_step=0.25)
E = 840.0


@pytest.fixture(scope="module")
def maps(tmp_path_factory):
    return compute_maps([E], GRID, cache_dir=tmp_path_factory.mktemp("cache"))


@pytest.fixture(scope="module", params=[("walk", "froude"), ("run", "hip")])
def transition(request, maps):
    start, strategy = request.param
    return plan_transition(E, 1.0, start, strategy, grid=GRID, maps=maps)


def test_every_step_lands_where_the_plan_says(transition):
    steps = transition.steps
    codes = {"walk": sg.Outcome.WALK, "run": sg.Outcome.RUN}
    for now, after in zip(steps.itertuples(), list(steps.itertuples())[1:]):
        res = sg.step(E, now.r, now.vy, now.alpha)
        assert res.outcome == codes[now.gait]
        assert res.r == pytest.approx(after.r, abs=1e-12)
        assert res.vy == pytest.approx(after.vy, abs=1e-12)


def test_angles_lie_in_admissible_intervals(transition):
    for row in transition.steps.itertuples():
        assert row.interval_low <= row.alpha <= row.interval_high
        assert row.interval_high - row.interval_low >= 1.0 - 1e-9
        inside = np.arange(row.interval_low, row.interval_high + 1e-9, GRID.alpha_step)
        codes, _, _ = sg.step_batch(E, row.r, row.vy, inside)
        assert np.all(codes == {"walk": 1, "run": 3}[row.gait])


def test_ends_on_the_target_fixed_point(transition):
    last = transition.trajectory.steps.iloc[-1]
    target = transition.target
    cell = (GRID.axes(E, sg.SLIPParams())[0][1] - GRID.axes(E, sg.SLIPParams())[0][0])
    assert abs(last.r_next - target.r) <= 2 * cell
    assert (transition.steps.phase == "hold").sum() == HOLD_STEPS
    assert transition.steps.gait.iloc[-1] == target.gait
    assert transition.mechanism in (1, 2)
    assert transition.trajectory.completed


def test_steady_lead_steps_come_first(transition):
    lead = transition.steps.iloc[:LEAD_STEPS]
    assert (lead.phase == "lead").all() and (lead.alpha == transition.start.alpha).all()
    np.testing.assert_allclose(lead.r, transition.start.r, atol=1e-8)
    np.testing.assert_allclose(lead.vy, 0.0, atol=1e-8)
    assert not transition.transition.phase.isin(["lead", "hold"]).any()
    assert len(transition.transition) == len(transition.steps) - LEAD_STEPS - HOLD_STEPS


@pytest.fixture(scope="module")
def robust_walks(maps):
    regions = sg.compute_regions(maps, 1.0)
    table = symmetric_gaits(E, "walk", grid=GRID, regions=regions, delta_alpha=1.0)
    return table[table.robust == True]  # noqa: E712


@pytest.mark.parametrize("strategy, ratio", [("froude", None), ("hip", None),
                                             ("hip-ratio", 1.6)])
def test_every_strategy_starts_from_the_same_stated_gait(maps, robust_walks, strategy, ratio):
    result = plan_transition(E, 1.0, "walk", strategy, ratio, grid=GRID, maps=maps)
    fastest = robust_walks.froude.max()
    assert result.start.froude == pytest.approx(fastest)  # the rule: fastest in Froude first


def test_start_froude_picks_the_nearest_start_gait(maps, robust_walks):
    wanted = float(robust_walks.froude.median())
    result = plan_transition(E, 1.0, "walk", "froude", grid=GRID, maps=maps,
                             start_froude=wanted)
    nearest = robust_walks.froude.iloc[int(np.argmin(np.abs(robust_walks.froude - wanted)))]
    assert result.start.froude == pytest.approx(nearest)
    with pytest.raises(ValueError, match="`start_froude` must be a positive"):
        plan_transition(E, 1.0, "walk", grid=GRID, maps=maps, start_froude=-1.0)


def test_impossible_request_says_why(maps):
    low = compute_maps([780.0], GRID, cache_dir=None, use_cache=False)
    with pytest.raises(NoTransition, match="no symmetric robust run gait"):
        plan_transition(780.0, 1.0, "walk", grid=GRID, maps=low)


@pytest.mark.parametrize("kwargs, match", [(dict(start="hop"), "`start` must be"),
                                           (dict(strategy="fast"), "`strategy` must be one of"),
                                           (dict(strategy="hip-ratio"), "needs a positive")])
def test_bad_arguments(kwargs, match, maps):
    with pytest.raises(ValueError, match=match):
        plan_transition(E, 1.0, grid=GRID, maps=maps, **kwargs)


HOP_GRID = Grid(n_r=61, n_vy=61, alpha_min=55.0, alpha_max=90.0, alpha_step=0.2)
"""The one-step transition regions need a finer grid than GRID to hold a hopping cycle."""


@pytest.fixture(scope="module")
def hop_maps(tmp_path_factory):
    return compute_maps([E], HOP_GRID, cache_dir=tmp_path_factory.mktemp("hop"))


def test_hopping_cycle_closes_and_is_valid(hop_maps):
    from slipgait.transitions import MIN_PHASE_S, find_hopping, shortest_phase

    hop = find_hopping(E, 1.0, grid=HOP_GRID, maps=hop_maps)
    assert hop.closure < 1e-9
    assert hop.alpha_interval[0] <= hop.alpha <= hop.alpha_interval[1]
    assert hop.beta_interval[0] <= hop.beta <= hop.beta_interval[1]
    for low, high in (hop.alpha_interval, hop.beta_interval):  # not cut by the axis' ends
        assert HOP_GRID.alpha_min < low and high < HOP_GRID.alpha_max
    assert shortest_phase(hop.trajectory) >= MIN_PHASE_S
    steps = hop.trajectory.steps
    assert list(steps.outcome) == ["walk", "run", "walk", "run"]
    assert steps.r_next.iloc[-1] == pytest.approx(hop.r, abs=1e-8)
    assert steps.vy_next.iloc[-1] == pytest.approx(hop.vy, abs=1e-8)


def test_degenerate_cycles_are_refused_with_the_reason(hop_maps, monkeypatch):
    import slipgait.transitions as transitions

    monkeypatch.setattr(transitions, "MIN_PHASE_S", 10.0)  # no phase lasts 10 s
    with pytest.raises(NoTransition, match="gives a valid cycle .* every phase at least 10000"):
        transitions.find_hopping(E, 1.0, grid=HOP_GRID, maps=hop_maps)


def test_no_hopping_at_low_energy():
    from slipgait.transitions import find_hopping

    low = compute_maps([780.0], GRID, use_cache=False)
    with pytest.raises(NoTransition, match="no robust hopping|no one-step"):
        find_hopping(780.0, 1.0, grid=GRID, maps=low)


def test_constant_hip_strategy_keeps_the_hip_excursion_closest_among_shortest_plans(
        maps, monkeypatch):
    import slipgait.transitions as transitions

    def deviation(result):
        steps = result.steps[result.steps.phase != "lead"]
        return float(np.max(np.abs(steps.hip_amplitude - result.start.hip_amplitude)))

    kept = plan_transition(E, 1.0, "walk", "hip", grid=GRID, maps=maps)
    original = transitions._choose
    monkeypatch.setattr(transitions, "_choose",
                        lambda *args: original(*args[:6]))  # without the hip target
    plain = plan_transition(E, 1.0, "walk", "hip", grid=GRID, maps=maps)
    assert kept.start.r == plain.start.r and kept.target.r == plain.target.r
    # Both choose among the moves fewest planned steps from the target at every step; the
    # realised lengths can differ because their continuous states differ. The hip target
    # must not lengthen the plan (on this grid it is the shorter since the r = r0 fix).
    assert len(kept.transition) <= len(plain.transition)
    assert deviation(kept) <= deviation(plain)


def test_transitions_of_a_chosen_length_are_made_exactly(maps):
    """The paper: "the number of steps … can be select[ed] in a wide range, at least from 3 to
    8 steps". A plan of exactly n steps has n transition steps, each admissible, and ends on the
    symmetric target gait; lengths the move graph cannot make are None."""
    from slipgait.transitions import transition_lengths

    made = transition_lengths(E, 1.0, "walk", "froude", lengths=(n for n in (1, 3, 8)),
                              grid=GRID, maps=maps)  # a generator: read once (it gave {})
    assert sorted(made) == [1, 3, 8]
    assert made[1] is None  # no single step joins robust walking to robust running here
    for n in (3, 8):
        result = made[n]
        assert result is not None and len(result.transition) == n
        assert len(result.steps) == LEAD_STEPS + n + HOLD_STEPS
        assert f"in {n} transition steps ({LEAD_STEPS + n + HOLD_STEPS} with" in repr(result)
        assert np.all(result.transition.interval_high - result.transition.interval_low >= 1.0
                      - 1e-9)
        assert (result.steps.phase == "hold").sum() == HOLD_STEPS
        assert (result.steps[result.steps.phase == "hold"].gait == "run").all()
    with pytest.raises(ValueError, match="`n_steps` must be an integer"):
        plan_transition(E, 1.0, "walk", "froude", grid=GRID, maps=maps, n_steps=0)


def test_a_transition_prints_in_one_line(maps):
    result = plan_transition(E, 1.0, "walk", "froude", grid=GRID, maps=maps)
    text = repr(result)
    assert text.startswith("TransitionResult(froude: walk (Froude ") and "\n" not in text
    assert f"in {len(result.transition)} transition steps" in text and len(text) < 200


def test_exact_reach_extended_equals_reach_computed_at_once(maps):
    from slipgait.transitions import _exact_steps, _nearest_point, _prepare

    prepared = _prepare(E, 1.0, "walk", None, None, GRID, maps, {"threads": None})
    target = plan_transition(E, 1.0, "walk", "froude", grid=GRID, maps=maps).target
    goal = _nearest_point(prepared.setting, float(target.r), 0.0)
    whole = _exact_steps(prepared.setting, prepared.graph, goal, 6)
    short = _exact_steps(prepared.setting, prepared.graph, goal, 2)
    np.testing.assert_array_equal(
        _exact_steps(prepared.setting, prepared.graph, goal, 6, short), whole)
    np.testing.assert_array_equal(prepared.reach(goal, 2), short)
    np.testing.assert_array_equal(prepared.reach(goal, 6), whole)  # extended in place
    assert whole[0].sum() == 1 and whole[3:].any()  # the goal, then the nodes that reach it


def test_plans_in_a_shared_preparations_block_prepare_once_and_are_the_plans_without(
        maps, monkeypatch):
    from slipgait import transitions
    from slipgait.transitions import shared_preparations, transition_lengths

    def plans():
        return [plan_transition(E, 1.0, "walk", strategy, grid=GRID, maps=maps)
                for strategy in ("froude", "hip")] \
            + list(transition_lengths(E, 1.0, "walk", "froude", lengths=[3, 4], grid=GRID,
                                      maps=maps).values())

    alone = plans()
    made = []
    anew = transitions._prepared_anew
    monkeypatch.setattr(transitions, "_prepared_anew", lambda *a: made.append(a) or anew(*a))
    with shared_preparations():
        with shared_preparations():  # nested: the outer block's
            shared = plans()
        plan_transition(E, 1.0, "run", "froude", grid=GRID, maps=maps)  # another start
        plan_transition(E, 1.0, "walk", "froude", grid=GRID, maps=maps.copy())  # other maps
    assert len(made) == 3
    plans()  # outside a block: each plan its own preparation
    assert len(made) == 6
    for one, other in zip(alone, shared, strict=True):
        assert one is not None and one.mechanism == other.mechanism
        pd.testing.assert_frame_equal(one.steps, other.steps)
        pd.testing.assert_series_equal(one.target, other.target)


def test_a_preparations_plans_step_each_continuous_state_once(maps, monkeypatch):
    """The executions of one preparation's plans come back to the same states: each is
    stepped at every angle once, and the steps kept are read-only (shared by the plans)."""
    from slipgait import transitions
    from slipgait.transitions import transition_lengths

    states, kept = [], []
    stepping = transitions.step_angles

    def counted(E, r, vy, *args, **kwargs):
        states.append((float(r), float(vy)))
        kept.append(stepping(E, r, vy, *args, **kwargs))
        return kept[-1]

    monkeypatch.setattr(transitions, "step_angles", counted)
    made = transition_lengths(E, 1.0, "walk", "froude", lengths=[2, 3, 4, 5], grid=GRID,
                              maps=maps)
    assert sum(result is not None for result in made.values()) >= 2
    assert len(states) > 10 and len(set(states)) == len(states)  # none stepped twice
    with pytest.raises(ValueError, match="read-only"):
        kept[0][1][0] = 0.0


def test_the_constant_hip_strategy_weighs_each_candidate_step_once(maps, monkeypatch):
    from slipgait import transitions
    from slipgait.transitions import transition_lengths

    weighed = []
    heights = transitions.step_heights

    def counted(E, r, vy, alpha, *args):
        weighed.append((float(r), float(vy), float(alpha)))
        return heights(E, r, vy, alpha, *args)

    monkeypatch.setattr(transitions, "step_heights", counted)
    made = transition_lengths(E, 1.0, "walk", "hip", lengths=[2, 3, 4], grid=GRID, maps=maps)
    assert any(result is not None for result in made.values())
    assert len(weighed) > 10 and len(set(weighed)) == len(weighed)


def test_a_preparation_orders_its_pairs_once_per_strategy_and_each_plan_holds_copies(
        maps, monkeypatch):
    from slipgait import transitions
    from slipgait.transitions import transition_lengths

    orders = []
    ordering = transitions._pairs
    monkeypatch.setattr(transitions, "_pairs", lambda *a: orders.append(a[3]) or ordering(*a))
    made = [m for m in transition_lengths(E, 1.0, "walk", "froude", lengths=[3, 4, 5],
                                          grid=GRID, maps=maps).values() if m is not None]
    assert orders == ["froude"] and len(made) >= 2
    with transitions.shared_preparations():  # the same pair planned twice
        one, other = (plan_transition(E, 1.0, "walk", "froude", grid=GRID, maps=maps)
                      for _ in range(2))
    one.start["r"] = -1.0  # a user's edit of one result
    assert other.start["r"] > 0


def test_every_pair_has_its_fewest_steps_and_each_length_is_executed_once():
    """'the variety of transitions': each pair of symmetric robust gaits by its shortest
    transition on the move graph; a length is shown executed on the continuous state in
    exactly that many steps by the first pair of that length that holds to it."""
    from slipgait.transitions import fewest_transition_steps

    table = fewest_transition_steps(840.0, 1.0, "walk", grid=Grid.quick())
    assert len(table) > 1 and table.steps.min() >= 1
    executed = table.dropna(subset=["executed_steps"])
    assert (executed.executed_steps == executed.steps).all()  # exactly its planned length
    assert executed.steps.is_unique and set(executed.steps) <= set(table.steps.dropna())
    shortest = plan_transition(840.0, 1.0, "walk", grid=Grid.quick())
    pair = table[np.isclose(table.start_r, shortest.start.r)
                 & np.isclose(table.target_r, shortest.target.r)]
    assert len(shortest.transition) >= table.steps.min()  # never shorter than every pair
    assert not pair.empty

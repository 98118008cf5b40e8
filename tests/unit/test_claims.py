"""The claims logic on hand-built inputs: each verdict is reachable, tolerances are shown, and
the transition energy follows the paper's measure (Froude number)."""

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from slipgait.claims import evaluate_claims
from slipgait.study import StudyResults
from slipgait.gaits import transition_energy


def _gaits(walk_froude, run_froude, walk_vx=(), run_vx=()):
    """A symmetric-gait table with robust walking and running at the given values."""
    rows = [{"gait": "walk", "froude": f, "vx": v, "robust": True}
            for f, v in zip(walk_froude, walk_vx or walk_froude)]
    rows += [{"gait": "run", "froude": f, "vx": v, "robust": True}
             for f, v in zip(run_froude, run_vx or run_froude)]
    return pd.DataFrame(rows, columns=["gait", "froude", "vx", "robust"])


def test_transition_energy_is_where_running_covers_walkings_froude_range():
    tables = {820.0: _gaits([0.10, 0.30], [0.05, 0.20]),   # walking reaches faster
              830.0: _gaits([0.02, 0.15], [0.05, 0.20]),   # running fastest, not slowest
              840.0: _gaits([0.06, 0.15], [0.05, 0.20]),   # walking's range inside running's
              850.0: _gaits([], [0.05, 0.20])}
    assert transition_energy(tables, "froude") == 840.0
    assert transition_energy(tables, "vx") == 830.0  # maxima meet: the older, v_x rule
    assert np.isnan(transition_energy({820.0: tables[820.0]}))
    with pytest.raises(ValueError, match="`measure` must be one of"):
        transition_energy(tables, "speed")


def test_v_x_and_froude_can_rank_the_gaits_differently():
    # running at small r: a lower v_x can be a higher Froude number ω² r0 / g, ω = v_x / r
    tables = {840.0: _gaits([0.10, 0.12], [0.09, 0.14], walk_vx=[1.3, 1.4], run_vx=[1.0, 1.2])}
    assert transition_energy(tables, "froude") == 840.0
    assert np.isnan(transition_energy(tables, "vx"))


def _regions(grounded_fraction, interval):
    delta = xr.DataArray([0.25, 1.0], dims="delta_alpha")
    data = {"fraction_robust_grounded_run": xr.full_like(delta, grounded_fraction),
            **{f"max_interval_{g}": xr.DataArray([interval]) for g in
               ("walk", "run", "grounded_run")}}
    return xr.Dataset(data, coords={"delta_alpha": delta})


@pytest.mark.parametrize("fraction, interval, verdicts", [
    (0.05, 23.4, ["agrees", "agrees"]),
    (0.20, 20.6, ["differs", "differs"]),
])
def test_region_claims_verdicts_follow_their_tolerances(fraction, interval, verdicts):
    refinement = pd.DataFrame({"factor": [1, 10], "interval": [interval - 0.1, interval],
                               "gait": "walk", "energy": 810.0})
    table = evaluate_claims(StudyResults(regions=_regions(fraction, interval),
                                         refinement=refinement))
    assert list(table.verdict[:2]) == verdicts
    assert table.loc[1, "tolerance"].startswith("±1°")
    assert (table.loc[:1, "cause"] == "").tolist() == [v == "agrees" for v in verdicts]


def test_a_missing_hopping_cycle_differs_with_a_cause_and_gait_claims_show_tolerances():
    table = evaluate_claims(StudyResults())
    assert list(table.verdict) == ["differs"]
    assert table.cause.iloc[0]
    gaits = {840.0: _gaits([0.06, 0.15], [0.05, 0.20])}
    rows = evaluate_claims(StudyResults(gaits=gaits))
    assert rows.verdict.iloc[0] == "agrees" and "±10 J" in rows.tolerance.iloc[0]
    assert "v_x" in rows.claim.iloc[1]


def test_not_comparable_carries_its_reason():
    from slipgait.claims import _row

    row = _row("phase change", "36°", "+141°", "—", None, "Hilbert phase", "swings with choices")
    assert row["verdict"] == "not comparable" and row["cause"] == "swings with choices"


@pytest.mark.parametrize("bands, verdict", [
    ([(20.0, 50.0), (30.0, 60.0)], "agrees"),
    ([(60.0, 90.0), (30.0, 60.0)], "differs"),
    ([(-60.0, 120.0), (30.0, 60.0)], "not comparable"),  # inside only a 180° band
    ([(-172.0, -60.0), (-112.0, 30.0)], "differs"),  # wide, but every choice is far off
    ([(380.0, 400.0), (30.0, 60.0)], "agrees"),  # 36.3° is 396.3° modulo 360°
    ([(20.0, 50.0), (np.nan, np.nan)], "not comparable"),  # a choice found no transition
])
def test_phase_claims_follow_their_bands(bands, verdict):
    """A band wider than 90° made the fitting strategy 'not comparable' although its 9
    analysis choices all lie 73–79° from the paper's values: outside a band differs."""
    from types import SimpleNamespace

    from slipgait.claims import _phase_row

    row = SimpleNamespace(strategy="const. Froude number", phase_walk_to_run=35.0,
                          phase_run_to_walk=40.0)
    result = _phase_row(row, (36.3, 35.3), bands)
    assert result["verdict"] == verdict
    assert (result["cause"] != "") == (verdict != "agrees")


def _transition_steps(start, lead, middle, hold):
    """Steps of one transition: steady lead steps of ``start``, transition steps, steady hold
    steps of the other gait, each given as its duty factors."""
    other = "run" if start == "walk" else "walk"
    rows = ([("lead", start, d) for d in lead] + [("before", start, d) for d in middle]
            + [("hold", other, d) for d in hold])
    return SimpleNamespace(steps=pd.DataFrame(rows, columns=["phase", "gait", "duty_factor"]))


def test_duty_factor_is_judged_on_each_transitions_steady_gaits():
    """Steady walking at 0.62 with transition steps at 0.85 averages to ~0.7: the claim about
    the gaits must see the 0.62 (it agreed on the average)."""
    from slipgait.claims import _duty_row

    pair = (_transition_steps("walk", [0.62] * 4, [0.85] * 4, [0.40] * 3),
            _transition_steps("run", [0.40] * 4, [0.45], [0.70] * 3))
    row = _duty_row({"a": pair})
    assert row["verdict"] == "differs" and row["ours"] == "0.62–0.70 / 0.40–0.40"
    good = (_transition_steps("walk", [0.70] * 4, [0.85] * 4, [0.40] * 3), pair[1])
    assert _duty_row({"a": good})["verdict"] == "agrees"


@pytest.mark.parametrize("extra, verdict", [(0.005, "agrees"), (0.06, "differs")])
def test_grounded_running_coverage_is_measured_against_the_papers_words(extra, verdict):
    """'for a Δα bigger than 0.5° grounded running does not cover different initial conditions
    from walking and running': the coverage with all gaits minus without grounded running."""
    delta = xr.DataArray([0.25, 1.0], dims="delta_alpha")
    energy = xr.DataArray([820.0, 830.0], dims="energy")
    base = xr.zeros_like(energy * delta) + 0.5
    regions = xr.Dataset({
        "fraction_robust_grounded_run": base * 0.0,
        "fraction_coverage_walk_run": base,
        "fraction_coverage_all": base + xr.where((energy == 820.0) & (delta == 1.0), extra, 0.0),
        "fraction_transition_to_grounded_run": base * 0.1,
    }, coords={"delta_alpha": delta, "energy": energy})
    table = evaluate_claims(StudyResults(regions=regions))
    row = table[table.claim.str.startswith("for Δα > 0.5° grounded running")].iloc[0]
    assert row.verdict == verdict and "820 J, Δα = 1°" in row.ours
    bound = table[table.claim.str.contains("less than 10 %")].iloc[0]
    assert bound.verdict == "agrees" and bound.ours == "≤ 5.0 %"


def _walking_scan(robust_r, all_r):
    """A symmetric-gait table: walking at every r of ``all_r``, robust at ``robust_r``, with a
    Froude number rising with r."""
    return pd.DataFrame({"gait": "walk", "r": all_r, "froude": 0.1 * np.asarray(all_r),
                         "vx": 1.0, "robust": np.isin(all_r, robust_r)})


def test_milestones_of_symmetric_walking_are_measured_on_the_papers_grid_energies():
    """§3.1: walking meets the apex up to 810 J, is pushed right at 830 J, and its top speed
    kinks there; each an exact energy of the shared 10 J grid."""
    from slipgait.claims import _milestone_claims

    attrs = {"param_m": 80.0, "param_g": 9.81, "param_k": 20_000.0, "param_r0": 1.0}
    r = np.round(np.arange(0.950, 0.9905, 0.001), 4)  # the apex is at r = 0.96076 m
    # r0 = 1 m is the upper end from 785 J up: "rightmost" is r > (0.96076 + 1) / 2 = 0.9804
    gaits = {800.0: _walking_scan(r, r), 810.0: _walking_scan(r[5:30], r),
             820.0: _walking_scan(r[15:35], r), 830.0: _walking_scan(r[31:], r),
             840.0: _walking_scan(r[38:], r)}
    gaits[830.0]["froude"], gaits[840.0]["froude"] = 0.05, 0.06  # slowed down at 830 J
    rows = _milestone_claims(gaits, xr.Dataset(attrs=attrs))
    assert [row["ours"] for row in rows] == ["810 J", "830 J", "830 J"]
    assert [row["verdict"] for row in rows] == ["agrees"] * 3
    # the paper grid's case: the top speed still rises at 830 J and drops at 840 J, where the
    # slope-vertex reading (830 J, 'agrees') named the last energy before the slowdown
    gaits[830.0]["froude"] = gaits[820.0]["froude"].max() + 0.03
    gaits[840.0]["froude"] = 0.05
    assert _milestone_claims(gaits, xr.Dataset(attrs=attrs))[2]["ours"] == "840 J"
    gaits[830.0] = _walking_scan(r[8:], r)  # still at the apex at 830 J: both move
    rows = _milestone_claims(gaits, xr.Dataset(attrs=attrs))
    assert [row["ours"] for row in rows[:2]] == ["830 J", "840 J"]
    assert [row["verdict"] for row in rows[:2]] == ["differs", "differs"]


def _lengths(*made, planned=(1, 10)):
    """A lengths study: the fewest steps of the pairs of each direction ``made``, and a
    strategy planned for exactly each length of ``planned`` (it makes them all, by idling)."""
    from slipgait.comparison import FEWEST

    exact = list(range(planned[0], planned[1] + 1))
    return pd.DataFrame(
        [{"strategy": FEWEST, "direction": d, "made": m, "shortest": min(m, default=np.nan),
          "longest": max(m, default=np.nan), "tried": "30 pairs, 30 joined"}
         for d, m in zip(("W→R", "R→W"), made)]
        + [{"strategy": "s", "direction": d, "made": exact, "shortest": exact[0],
            "longest": exact[-1], "tried": f"{planned[0]}–{planned[1]}"}
           for d in ("W→R", "R→W")])


@pytest.mark.parametrize("lengths, verdict", [
    (_lengths([3, 4, 5], [3, 4, 5, 6]), "differs"),      # the paper's 7–8 missing
    (_lengths([3, 4, 5, 6, 7, 8], [4, 5]), "agrees"),     # every length some pair's fewest
    (_lengths([4, 5, 6, 7, 8, 9], [4, 5]), "differs"),    # no transition of 3 steps
    (None, "differs"),                                    # only the shortest plans: 3–5
])
def test_transition_lengths_must_span_the_papers_three_to_eight(lengths, verdict):
    """'can be selected in a wide range, at least from 3 to 8 steps' is a span to be shown; it
    agreed with 3–5 because every count lay inside 3–8, then with 3–10 because a plan of any
    length idles on the start gait: the planned rows (1–10 here) never decide it."""
    from slipgait.claims import _length_row

    row = _length_row(lengths, [3, 4, 5, 3, 4, 4])
    assert row["verdict"] == verdict
    assert (row["cause"] != "") == (verdict != "agrees")

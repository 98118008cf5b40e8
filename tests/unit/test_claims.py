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
    from slipgait.claims import claim_row

    row = claim_row("phase change", "36°", "+141°", "—", None, "Hilbert phase",
                    "swings with choices")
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


def _areas(walk, grounded, run, deltas=(0.75, 1.5, 2.0), energies=(780.0, 790.0)):
    """Regions holding only robust areas [fraction of S], one value per energy × Δα each."""
    coords = {"energy": list(energies), "delta_alpha": list(deltas)}
    shape = (len(energies), len(deltas))
    return xr.Dataset({f"fraction_robust_{name}": (("energy", "delta_alpha"),
                                                   np.broadcast_to(value, shape).astype(float))
                       for name, value in (("walk", walk), ("grounded_run", grounded),
                                           ("run", run))}, coords=coords)


def test_grounded_running_less_robust_fails_where_walking_has_gone():
    from slipgait.claims import _grounded_robustness_row

    assert _grounded_robustness_row(_areas(0.3, 0.1, 0.2))["verdict"] == "agrees"
    assert _grounded_robustness_row(_areas(0.3, 0.0, 0.0))["verdict"] == "agrees"  # none
    row = _grounded_robustness_row(_areas([[0.3, 0.3, 0.3], [0.0, 0.0, 0.0]], 0.05, 0.2))
    assert row["verdict"] == "differs" and "790 J" in row["cause"] and "3 of 6" in row["ours"]


def test_walking_missing_at_low_energies_is_judged_per_delta_alpha():
    from slipgait.claims import _walking_at_low_energies_row

    # robust walking at 780 and 790 J for Δα = 0.75°; none at 780 J for Δα = 1.5° and 2°
    gone = _areas([[0.3, 0.0, 0.0], [0.3, 0.1, 0.0]], 0.0, 0.2)
    assert _walking_at_low_energies_row(gone)["verdict"] == "agrees"
    kept = _areas([[0.3, 0.3, 0.2], [0.3, 0.1, 0.1]], 0.0, 0.2)  # at 1.5° and 2° everywhere
    row = _walking_at_low_energies_row(kept)
    assert row["verdict"] == "differs" and "1.5°, 2°" in row["cause"]


def test_band_sign_decides_a_direction_only_for_a_band_without_0_or_180():
    from slipgait.claims import _band_sign

    assert _band_sign(38.0, 81.0) == 1.0
    assert _band_sign(-172.0, -117.0) == -1.0
    assert _band_sign(-112.0, 38.0) == 0.0
    assert _band_sign(165.0, 228.0) == 0.0  # crosses 180
    assert _band_sign(190.0, 200.0) == -1.0  # −170 … −160
    assert np.isnan(_band_sign(np.nan, 1.0))


def _phase_table(run_to_walk_bands, walk_to_run=(87.0, 151.0)):
    names = ["const. Froude number", "const. hip excursion", "fitting experiment"]
    rows = [{"strategy": name, "phase_walk_to_run": sum(walk_to_run) / 2,
             "phase_walk_to_run_low": walk_to_run[0], "phase_walk_to_run_high": walk_to_run[1],
             "phase_run_to_walk": sum(band) / 2, "phase_run_to_walk_low": band[0],
             "phase_run_to_walk_high": band[1]} for name, band in zip(names, run_to_walk_bands)]
    return pd.DataFrame(rows)


def test_phase_directions_and_sizes_against_the_experiment():
    from slipgait.claims import _phase_statement_rows

    rows = _phase_statement_rows(_phase_table([(38, 81), (37, 65), (-112, 38)]))
    assert [row["verdict"] for row in rows] == ["not comparable", "differs", "agrees"]
    assert "fitting experiment" in rows[0]["cause"]
    # the experiment's +86.8° inside every R→W band and −35° at the W→R size: all hold
    rows = _phase_statement_rows(_phase_table([(60, 100)] * 3, walk_to_run=(30.0, 40.0)))
    assert [row["verdict"] for row in rows] == ["agrees", "agrees", "agrees"]
    rows = _phase_statement_rows(_phase_table([(-100, -60)] * 3, walk_to_run=(-40.0, -30.0)))
    assert rows[0]["verdict"] == "differs" and rows[1]["verdict"] == "differs"
    assert rows[2]["verdict"] == "agrees"  # −100…−60 holds no +86.8°: none in accordance
    rows = _phase_statement_rows(_phase_table([(60, 100)] * 3, walk_to_run=(-40.0, -30.0)))
    assert rows[2]["verdict"] == "differs" and "const. hip excursion" in rows[2]["cause"]


def test_hopping_phase_order_is_read_from_one_cycle():
    from slipgait.claims import _hopping_statement

    def hop(phases, steps):
        return SimpleNamespace(trajectory=SimpleNamespace(phase=np.array(phases),
                                                          step=np.array(steps)))

    # single, double, single (walking step), flight, single (running step), then cycle 2
    row = _hopping_statement(hop([1, 2, 2, 1, 1, 0, 1, 2], [0, 0, 0, 0, 1, 1, 1, 2]))[0]
    assert row["verdict"] == "agrees"
    row = _hopping_statement(hop([1, 0, 1, 1, 2, 1], [0, 0, 0, 1, 1, 1]))[0]  # run, then walk
    assert row["verdict"] == "differs" and "flight → single stance → double" in row["ours"]


def test_mechanism_energies_are_judged_on_the_paper_grid_energies():
    from slipgait.claims import _mechanism_statements

    energies = [820.0, 830.0, 840.0, 850.0]

    def regions(entry, run_to_walk, walk_to_run):
        data = {f"fraction_{name}": (("energy", "delta_alpha"), np.array(value)[:, None])
                for name, value in (("mechanism1_entry", entry),
                                    ("mechanism2_run_to_walk", run_to_walk),
                                    ("mechanism2_walk_to_run", walk_to_run))}
        return xr.Dataset(data, coords={"energy": energies, "delta_alpha": [1.0]})

    rows = _mechanism_statements(None, regions([0, .1, .1, 0], [0, .1, .2, 0], [0, 0, .1, 0]))
    assert [row["verdict"] for row in rows] == ["agrees"] * 3  # no maps: no reversibility row
    rows = _mechanism_statements(None, regions([0, 0, .1, 0], [.1, .1, .2, 0], [.1, 0, 0, 0]))
    assert [row["verdict"] for row in rows] == ["differs"] * 3
    assert "840 J" in rows[0]["cause"] and "820 J" in rows[2]["cause"]


def test_a_verdict_that_changes_on_the_finer_grid_is_resolution_sensitive():
    from slipgait.claims import with_finer_grid

    def table(*rows):
        return pd.DataFrame([{"claim": claim, "ours": ours, "verdict": verdict, "cause": cause}
                             for claim, ours, verdict, cause in rows])

    grid = table(("a", "840 J", "agrees", ""), ("b", "0.160", "differs", "measured: low"),
                 ("c", "3–5", "differs", "measured"))
    finer = table(("a", "850 J", "differs", "x"), ("b", "0.158", "differs", "measured: low"))
    merged = with_finer_grid(grid, finer, 1.5)
    assert list(merged.verdict) == ["resolution-sensitive", "differs", "differs"]
    assert merged.cause[0] == ("resolution-sensitive: agrees on the grid (840 J), differs on the "
                               "1.5× finer grid (850 J)")
    assert merged["finer grid"].tolist() == ["no: 850 J (differs)", "yes: 0.158 (differs)",
                                             "not evaluated: no value on the 1.5× finer grid"]
    assert (with_finer_grid(grid, None, 1.5)["finer grid"] == "not evaluated").all()
    assert list(grid.verdict) == ["agrees", "differs", "differs"]  # the input is kept


def test_phase_bands_are_widened_over_the_finer_grid_by_whole_turns():
    from slipgait.claims import phase_bands_over_grids

    grid = _phase_table([(38, 81), (37, 65), (-112, 38)], walk_to_run=(87.0, 151.0))
    finer = _phase_table([(17, 65), (47, 65), (np.nan, np.nan)], walk_to_run=(-200.0, -190.0))
    widened = phase_bands_over_grids(grid, finer)
    assert widened.loc[0, ["phase_run_to_walk_low", "phase_run_to_walk_high"]].tolist() == \
        [17, 81]
    assert widened.loc[1, ["phase_run_to_walk_low", "phase_run_to_walk_high"]].tolist() == \
        [37, 65]
    assert np.isnan(widened.loc[2, "phase_run_to_walk_low"])  # no band on the finer grid
    # −200…−190° is +160…+170° turned once: it widens 87…151° up to 170°, not down to −200°
    assert widened.loc[0, ["phase_walk_to_run_low", "phase_walk_to_run_high"]].tolist() == \
        [87, 170]
    assert phase_bands_over_grids(grid, None) is grid
    assert "grids" in widened.attrs["bands"] and not grid.attrs
    # the paper's R→W 35.3° at constant Froude: 3° outside the grid's band, inside the widened
    from slipgait.claims import _phase_row

    def cause(table):
        row = table.iloc[0]
        bands = [(row[f"phase_{d}_low"], row[f"phase_{d}_high"])
                 for d in ("walk_to_run", "run_to_walk")]
        return _phase_row(row, (36.3, 35.3), bands, table.attrs.get("bands", "choices"))["cause"]

    assert "51° outside our band, 3° outside our band" in cause(grid)
    assert "51° outside our band, inside (W→R, R→W)" in cause(widened)
    assert "the grids (this and the finer one)" in cause(widened)

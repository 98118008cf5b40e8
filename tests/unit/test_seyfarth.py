"""Seyfarth, Geyer & Herr (2003) on the apex map: ``reproduce --paper seyfarth2003`` on small
scans writes their figures, tables and claims; the figures draw what the tables hold; their
claims quote whole sentences of their captions and summary; bad options are refused."""

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from slipgait import EventKind
from slipgait.cli import app
from slipgait.figures.seyfarth import (PATH_WINDOW_M, apex_return_maps_figure, apex_runs_figure,
                                       return_map_surface_figure, stiffness_figure)
from slipgait.report_page import SEYFARTH_SECTIONS, VERDICTS
from slipgait.seyfarth import (SEYFARTH, SeyfarthSettings, return_map_curves,
                               return_map_surface, seyfarth_claims, stable_range,
                               steady_state_paths, steps_to_steady)
from slipgait.seyfarth_report import reproduce_seyfarth

from ..conftest import assert_quotes_whole_sentences
from .composition import assert_composes

SMALL = SeyfarthSettings(alpha_range=(52.0, 74.0, 1.0), heights=150,
                         stiffness_range=(10_000.0, 70_000.0, 5_000.0), periodic_steps=120)
"""Scans small enough for the suite (α_R every 1°, 150 heights, k every 5 kN/m)."""
SENTENCES = Path(__file__).parents[1] / "data" / "seyfarth2003_sentences.txt"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("seyfarth")
    result = reproduce_seyfarth(out, settings=SMALL)
    return out, result


def _table(out, name):
    return pd.read_csv(out / f"{name}.csv")


def test_every_registered_output_is_written_and_no_stage_fails(run):
    out, result = run
    assert result.failed == []
    for section in SEYFARTH_SECTIONS:
        for output in section.outputs:
            suffix = ".png" if output.draws else ".csv"
            assert (out / f"{output.name}{suffix}").exists(), output.name
    page = result.report.read_text(encoding="utf-8")
    assert "Seyfarth, Geyer &amp; Herr (2003)" in page and "Preview on coarse scans" in page
    assert all(f'id="{section.anchor}"' in page for section in SEYFARTH_SECTIONS)


def test_the_held_monopod_is_stable_near_68_deg_at_5_m_s_and_nowhere_at_3_m_s(run):
    """Seyfarth et al. 2002's self-stable running at 5 m/s (68°) and their Fig. 4A (none at
    3 m/s with the leg held), on the small scan."""
    ranges = _table(run[0], "table_seyfarth_ranges").set_index(["legs", "speed", "rate"])
    held = ranges.loc[("monopod", 5.0, 0.0)]
    assert held.alpha_min <= 68.0 <= held.alpha_max
    assert ranges.loc[("monopod", 3.0, 0.0)].angles == 0


def test_claims_have_verdicts_evidence_and_quote_whole_sentences(run):
    claims = _table(run[0], "table_claims")
    assert len(claims) >= 9 and set(claims.verdict) <= set(VERDICTS)
    assert claims["bipedal stance"].str.contains(r"\((?:agrees|differs|not comparable)\)$").all()
    assert_quotes_whole_sentences(claims.why, SENTENCES)
    assert (claims.verdict == "agrees").sum() >= 1 and claims.ours.str.len().min() > 0
    assert claims["finer grid"].str.match(r"(yes|no): ").all()  # checked on finer scans
    turned = claims["finer grid"].str.startswith("no")
    assert (claims.verdict[turned] == "resolution-sensitive").all()


def test_a_claim_turns_when_its_measurement_does(run):
    """The range claim reads the widths: reversing them makes it differ."""
    out = run[0]
    tables = {name: _table(out, f"table_seyfarth_{name}") for name in
              ("fixed_points", "ranges", "attraction", "runs", "stiffness")}
    from slipgait.seyfarth import SeyfarthResults

    ranges = tables["ranges"].copy()
    fast = (ranges.speed == 5.0) & (ranges.legs == "monopod")
    ranges.loc[fast, "width"] = ranges.loc[fast, "width"].to_numpy()[::-1]
    claims = seyfarth_claims(SeyfarthResults(tables["fixed_points"], ranges,
                                             tables["attraction"], tables["runs"],
                                             tables["stiffness"]))
    first = claims.iloc[0]
    assert first.claim.startswith("the range of α_R") and first.verdict == "differs"


def test_fig_2s_sensitivity_holds_its_run_and_reaches_the_claim(run):
    """The table of Fig. 2's open choices holds the runs' own count at their band and angle,
    and the claim quotes its ranges, retracting fewer in every case or not, as the table
    says."""
    from slipgait.seyfarth import SeyfarthResults

    out = run[0]
    sensitivity = _table(out, "table_seyfarth_steady_sensitivity")
    runs = _table(out, "table_seyfarth_runs")
    for rate, alpha in ((50.0, SMALL.start_alpha), (0.0, SMALL.held_alpha)):
        row = sensitivity[(sensitivity.rate == rate) & np.isclose(sensitivity.alpha, alpha)
                          & (sensitivity.band == SMALL.steady_tolerance)]
        ours = runs[(runs.legs == "monopod") & (runs.rate == rate)].steady_from.iloc[0]
        assert len(row) == 1 and int(row.steady_from.iloc[0]) == ours
    claims = _table(out, "table_claims")
    steady = claims[claims.claim.str.contains("settles in fewer steps")].ours.iloc[0]
    assert "retracting fewer in every case" in steady
    slow = sensitivity.copy()
    slow.loc[slow.rate == 50.0, "steady_from"] = 30  # retraction made slow: the claim says so
    tables = {name: _table(out, f"table_seyfarth_{name}") for name in
              ("fixed_points", "ranges", "attraction", "runs", "stiffness")}
    claims = seyfarth_claims(SeyfarthResults(**tables, sensitivity=slow))
    steady = claims[claims.claim.str.contains("settles in fewer steps")].ours.iloc[0]
    assert "retracting 30–30" in steady and "retracting not fewer in every case" in steady


def test_the_return_map_figure_draws_each_characteristic_map_and_fixed_point(run):
    out = run[0]
    attraction = _table(out, "table_seyfarth_attraction")
    curves = return_map_curves(attraction, SMALL)
    fig = apex_return_maps_figure(curves, attraction, 5.0)
    assert_composes(lambda **where: apex_return_maps_figure(curves, attraction, 5.0, **where))
    panels = [ax for ax in fig.axes if ax.get_title()]
    assert [ax.get_title() for ax in panels] == ["(a) ω_R = 0 deg/s", "(b) ω_R = 25 deg/s",
                                                 "(c) ω_R = 50 deg/s"]
    fast = attraction[(attraction.legs == "monopod") & (attraction.speed == 5.0)]
    for ax, rate in zip(panels, (0.0, 25.0, 50.0)):
        here = fast[fast.rate == rate]
        labels = [text.get_text() for text in ax.get_legend().get_texts()]
        assert labels == [f"α_R = {a:g}° ({m})" for a, m in zip(here.alpha, here.characteristic)]
        dots = [line for line in ax.lines if line.get_marker() == "o"]
        assert sorted(float(d.get_xdata()[0]) for d in dots) == pytest.approx(
            sorted(here.height))


def _leg_angles(ax, colour) -> list[float]:
    """The angles from the horizontal [deg] of the two-point lines of ``colour`` in ``ax``
    (legs drawn from the body to the foot, or from the foot up)."""
    return [math.degrees(math.atan2(abs(np.diff(line.get_ydata())[0]),
                                    abs(np.diff(line.get_xdata())[0])))
            for line in ax.lines if len(line.get_xdata()) == 2 and line.get_color() == colour
            and line.get_ydata()[1] == 0.0]


def test_fig_2_draws_both_paths_with_their_legs_at_touchdown(run):
    """Their Fig. 2 as captioned: the paths (a), the held leg landing at its angle every step
    (b), the retracted leg landing off the steady angle α0* at first and on it once steady
    (c), the apex heights (d)."""
    runs = _table(run[0], "table_seyfarth_runs")
    paths = steady_state_paths(SEYFARTH)
    fig = apex_runs_figure(runs, paths)
    assert_composes(lambda **where: apex_runs_figure(runs, paths, **where))
    a, b, c, d = fig.axes
    assert [ax.get_title()[:3] for ax in fig.axes] == ["(a)", "(b)", "(c)", "(d)"]
    legend = [t.get_text() for t in a.get_legend().get_texts()]
    assert any(label.startswith("held at 68°") for label in legend)
    assert any(label.startswith("ω_R = 50 deg/s, α_R = 60°") for label in legend)
    for ax, rate in ((b, 0.0), (c, 50.0)):
        touchdowns = paths[rate].events
        touchdowns = touchdowns[(touchdowns.kind == EventKind.FLIGHT_TOUCHDOWN)
                                & (touchdowns.x <= PATH_WINDOW_M)]
        legs = _leg_angles(ax, ax.lines[0].get_color())
        assert legs == pytest.approx(list(touchdowns.landing_angle), abs=1e-9)
        steady = [line for line in ax.lines if line.get_color() == "red"]
        assert len(steady) == len(touchdowns) >= 2
    steady_angle = float(runs[(runs.legs == "monopod") & (runs.rate == 50.0)]
                         .landing_angle.dropna().iloc[-1])
    retracted = _leg_angles(c, c.lines[0].get_color())
    assert abs(retracted[0] - steady_angle) > 1.0 and retracted[-1] == pytest.approx(
        steady_angle, abs=0.5)  # steady: apexes within 1 cm, landing within ~0.2°
    held = _leg_angles(b, b.lines[0].get_color())
    assert held == pytest.approx([68.0] * len(held), abs=1e-9)
    assert len([line for line in d.lines if line.get_marker() == "o"]) >= 2


def test_the_stiffness_figure_draws_every_rate(run):
    out = run[0]
    stiffness = _table(out, "table_seyfarth_stiffness")
    fig = stiffness_figure(stiffness)
    assert_composes(lambda **where: stiffness_figure(stiffness, **where))
    assert len(fig.axes[1].get_legend().get_texts()) == stiffness[
        stiffness.legs == "monopod"].rate.nunique()


def test_the_surface_marks_68_deg_and_the_control_isolines():
    surface = return_map_surface(SMALL, alphas=np.array([64.0, 68.0, 72.0]))
    assert float(surface.sel(alpha0=68.0).max()) > 1.5  # the map reaches high apexes
    fig = return_map_surface_figure(surface)
    assert_composes(lambda **where: return_map_surface_figure(surface, **where))
    slices = fig.axes[0]
    red = [line for line in slices.lines if line.get_color() == "red"]
    assert len(red) == 1 and red[0].get_label() == "α0 = 68°"


def test_steps_to_steady_counts_from_the_last_apex_outside_the_band():
    path = np.array([1.25, 1.1, 1.004, 0.999, 1.0, 1.0])
    assert steps_to_steady(path, 1.0, 0.01) == 2
    assert steps_to_steady(np.array([1.25, 1.3, np.nan]), 1.0, 0.01) == -1


def test_stable_range_of_a_scan_without_stable_points_is_empty():
    scan = pd.DataFrame({"alpha": [60.0, 61.0], "stable": [False, False]})
    assert stable_range(scan)[2] == 0


def test_the_cli_refuses_the_other_papers_options(tmp_path):
    result = CliRunner().invoke(app, ["reproduce", "--paper", "seyfarth2003", "--k", "30000",
                                      "-o", str(tmp_path / "x")])
    assert result.exit_code == 2
    assert "do not apply" in result.output and "Traceback" not in result.output


def test_the_default_settings_scan_every_tenth_of_a_degree():
    assert np.diff(SEYFARTH.alphas) == pytest.approx(0.1)

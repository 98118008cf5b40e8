"""End-to-end: ``slipgait reproduce --quick`` writes every figure, table and a report."""

import os
import re
import signal
import time
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from slipgait.cli import app
from slipgait.study import PAPER, Stage

from ..conftest import assert_quotes_whole_sentences, quoted_parts

FIGURES = ["fig_VxVblStbl_abc", "fig_VxVblStbl_d", "fig_VxVblStbl_efg", "fig_Viability3",
           "fig_Viability4", "fig_TrnstionRegion_a", "fig_TrnstionRegion_b",
           "fig_GRFTransition", "fig_DFE", "fig_angleW2R", "fig_angleR2W", "fig_TransPoint",
           "fig_PhaseDiff", "fig_beyond_montecarlo_survival", "fig_beyond_retraction",
           "fig_beyond_retraction_step"]
TABLES = ["table_region_areas", "table_symmetric_gaits_840J", "table_StrategiesComp",
          "table_SummPhaseDiff", "table_touchdown_rule_sensitivity", "table_claims",
          "table_montecarlo_survival", "table_transition_lengths", "table_retraction",
          "table_retraction_answers"]


class Images(HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.tables = 0, 0

    def handle_starttag(self, tag, attrs):
        self.images += tag == "img" and dict(attrs).get("src", "").startswith("data:image/png")
        self.tables += tag == "table"


@pytest.fixture(scope="module")
def output(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduction")
    cache = tmp_path_factory.mktemp("cache")
    result = CliRunner().invoke(app, ["reproduce", "--quick", "--out", str(out), "--cache-dir",
                                      str(cache), "--threads", "2"], env={"COLUMNS": "120"})
    assert result.exit_code == 0, result.output
    (out / "cached-maps.txt").write_text(str(len(list(cache.glob("map-*.zarr")))))
    (out / "console.txt").write_text(result.output, encoding="utf-8")
    return out


def test_every_figure_and_table_is_written(output):
    for name in FIGURES:
        for suffix in (".png", ".pdf"):
            assert (output / f"{name}{suffix}").stat().st_size > 5_000, name
    for name in TABLES:
        assert len(pd.read_csv(output / f"{name}.csv")) > 0, name
        assert (output / f"{name}.md").read_text().count("|") > 4


def test_every_stage_caches_its_maps_in_the_cache_dir_asked_for(output):
    # one map per energy of 780:900:10 for each of the three touchdown rules (sensitivity),
    # each retraction rate but 0 and the finer grid of the claims; the other stages reuse the
    # loading rule's without retraction
    rates = len(PAPER.retraction_rates) - 1
    assert int((output / "cached-maps.txt").read_text()) == (3 + rates + 1) * 13


def test_report_parses_and_embeds_figures(output):
    parser = Images()
    text = (output / "report.html").read_text(encoding="utf-8")
    parser.feed(text)
    assert parser.images >= len(FIGURES) and parser.tables >= 3
    for stage in ("maps", "regions", "transitions", "sensitivity"):
        assert stage in text


def test_report_reads_in_the_papers_order_with_labels_and_complete_tables(output):
    text = (output / "report.html").read_text(encoding="utf-8")
    assert text.index('id="contents"') < text.index('id="claims"') < text.index("<figure")
    order = [text.index(f'id="{name}"') for name in ("fig_SectionS", "fig_VxVblStbl_abc",
                                                     "fig_Viability3", "fig_TrnstionRegion_a",
                                                     "fig_GRFHopping" if 'id="fig_GRFHopping"'
                                                     in text else "fig_DFE",
                                                     "fig_angleW2R", "fig_TransPoint")]
    assert order == sorted(order)
    for label in ("Fig. VxVblStbl (a)–(c).", "Fig. TrnstionRegion (b).", "Table SummPhaseDiff."):
        assert label in text
    areas = pd.read_csv(output / "table_region_areas.csv")
    assert f"({len(areas)} rows)" in text and len(areas) == 13 * 8  # no table cut short
    assert "Grid.quick() — a preview" in text and "touchdown_rule loading" in text  # the model
    assert 'class="agrees"' in text and "(1.8" not in text  # no raw complex numbers


def test_the_report_counts_the_verdicts_shows_the_claims_whole_and_links_its_files(output):
    import re

    text = (output / "report.html").read_text(encoding="utf-8")
    claims = pd.read_csv(output / "table_claims.csv")
    counts = claims.verdict.value_counts()
    line = re.search(r'<p class="verdicts">(.*?)</p>', text, re.S).group(1)
    assert f"{len(claims)} claims:" in line
    plural = {"agrees": "agree", "differs": "differ"}
    for verdict, count in counts.items():
        assert f"{count} {verdict if count == 1 else plural.get(verdict, verdict)}</span>" in line
    section = text[text.index('id="claims"'):text.index('id="model"')]
    assert 'class="scroll"' not in section  # every row on the page, no inner scroll box
    links = set(re.findall(r'href="([^"#][^"]*)"', text))
    assert {"fig_DFE.png", "fig_DFE.pdf", "table_claims.csv"} <= links
    assert ("stages.log" in links) == (output / "stages.log").exists()
    assert all((output / link).exists() for link in links), sorted(
        link for link in links if not (output / link).exists())
    assert 'href="#fig_DFE"' in text  # a permalink per figure
    assert '<h3 id="input-parameters">parameters</h3>' in text and "<td class=\"input\">k" in text


def test_the_retraction_section_answers_with_the_sweeps_numbers_and_links_its_netcdf(output):
    import xarray as xr

    from slipgait.sweeps import retraction_answers

    text = (output / "report.html").read_text(encoding="utf-8")
    assert 'id="retraction"' in text and "Beyond the paper: swing-leg retraction" in text
    sweep = xr.open_dataset(output / "table_retraction.nc")
    assert sweep["value"].values.tolist() == list(PAPER.retraction_rates)
    assert sweep["value"].attrs["units"] == "deg/s" and sweep["energy"].attrs["units"] == "J"
    assert sweep.attrs["Conventions"].startswith("CF")
    answers = pd.read_csv(output / "table_retraction_answers.csv")
    assert answers.answer.tolist() == retraction_answers(sweep).answer.tolist()
    assert '<a href="table_retraction.nc">netCDF</a>' in text
    table = pd.read_csv(output / "table_retraction.csv")
    assert len(table) == len(PAPER.retraction_rates) * 13
    assert table.columns[0] == "retraction_rate" and set(table.retraction_rate) == set(
        PAPER.retraction_rates)
    assert "swing-leg law" in text and "held at α, as in the paper" in text  # the banner


def test_claims_have_a_verdict_each(output):
    claims = pd.read_csv(output / "table_claims.csv")
    assert len(claims) >= 10
    assert set(claims.verdict) <= {"agrees", "differs", "not comparable", "resolution-sensitive"}
    # every claim evaluated again on the 1.5× finer grid (transitions and hopping there too)
    holds = claims["finer grid"].str.extract(r"^(yes|no):")[0]
    assert holds.notna().mean() > 0.9, claims.loc[holds.isna(), ["claim", "finer grid"]]
    assert ((holds == "no") == (claims.verdict == "resolution-sensitive")).all()
    assert claims.why.notna().all() and claims.tolerance.notna().all()
    assert claims[claims.verdict != "agrees"].cause.notna().all()
    assert claims.claim.str.contains("Froude number as in Fig. VxVblStbl d").any()
    # every verdict follows from the paper's own words, quoted in the row (the v_x reading
    # of the transition energy too: it had none)
    quoted = claims.why.str.contains("'")
    assert quoted.all(), claims.claim[~quoted].tolist()
    sensitivity = pd.read_csv(output / "table_touchdown_rule_sensitivity.csv")
    assert set(sensitivity.touchdown_rule) == {"loading", "first-crossing", "falling"}


def _reproduce_with(stages, tmp_path, monkeypatch):
    """Run ``slipgait reproduce`` with its stages replaced by ``stages(pipeline)``."""
    import slipgait.report as report

    monkeypatch.setattr(report, "stages", lambda pipeline, setting: stages(pipeline))
    return CliRunner().invoke(app, ["reproduce", "--quick", "--out", str(tmp_path)])


def test_a_failed_stage_exits_non_zero_and_the_report_says_which(tmp_path, monkeypatch):
    from slipgait.transitions import NoTransition

    def absent():
        raise NoTransition("no cycle here")

    def stages(pipeline):
        pipeline.run(Stage.REGIONS, lambda: 1 / 0)
        pipeline.run(Stage.REGION_FIGURES, lambda: 2, needs=(Stage.REGIONS,))
        pipeline.run(Stage.HOPPING, absent)

    result = _reproduce_with(stages, tmp_path, monkeypatch)
    assert result.exit_code == 1 and "stage(s) failed: regions" in result.output
    assert "Traceback" not in result.output
    text = (tmp_path / "report.html").read_text(encoding="utf-8")
    assert "Stages failed: regions" in text and "skipped: needs regions" in text
    assert "no result: no cycle here" in text and "Preview on the quick grid" in text
    assert "ZeroDivisionError" in (tmp_path / "stages.log").read_text()
    assert 'href="stages.log"' in text  # the tracebacks, one click away


A = {"a": ("1", "a number")}
"""The description of the one-column tables written by these tests."""


def test_the_report_folder_holds_exactly_one_run(tmp_path, monkeypatch):
    """What the last run wrote is removed by the next (its manifest); the user's files stay
    (a user's stages.log was deleted, and stale figures stayed beside a newer report)."""
    def first(pipeline):
        pipeline.run(Stage.REGION_FIGURES,
                     lambda: pipeline.table("table_region_areas", pd.DataFrame({"a": [1]}), A))

    def second(pipeline):
        pipeline.run(Stage.GAITS, lambda: pipeline.table("table_symmetric_gaits_840J",
                                                         pd.DataFrame({"a": [2]}), A))

    (tmp_path / "notes.txt").write_text("mine")
    assert _reproduce_with(first, tmp_path, monkeypatch).exit_code == 0
    assert (tmp_path / "table_region_areas.csv").exists()
    assert _reproduce_with(second, tmp_path, monkeypatch).exit_code == 0
    names = {path.name for path in tmp_path.iterdir()}
    assert "table_region_areas.csv" not in names and "table_region_areas.md" not in names
    assert "table_region_areas_columns.csv" not in names
    assert {"table_symmetric_gaits_840J.csv", "report.html", "notes.txt"} <= names
    assert (tmp_path / "notes.txt").read_text() == "mine"


@pytest.mark.parametrize("name", ["stages.log", "report.html"])
def test_a_users_file_of_the_reports_names_is_refused_up_front(tmp_path, monkeypatch, name):
    (tmp_path / name).write_text("mine")
    result = _reproduce_with(lambda pipeline: 1 / 0, tmp_path, monkeypatch)
    assert result.exit_code == 2 and "was not written by slipgait reproduce" in result.output
    assert (tmp_path / name).read_text() == "mine"


def test_only_findings_without_result_exit_zero(tmp_path, monkeypatch):
    from slipgait.transitions import NoTransition

    def absent():
        raise NoTransition("no cycle here")

    result = _reproduce_with(lambda pipeline: pipeline.run(Stage.HOPPING, absent), tmp_path,
                             monkeypatch)
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize("swallowed", [False, True])
def test_an_interrupt_stops_the_run_keeps_the_report_and_exits_130(tmp_path, monkeypatch,
                                                                   swallowed):
    ran = []

    def interrupt():
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1.0)
        except KeyboardInterrupt:
            if not swallowed:
                raise
        return 1  # a library that swallowed the interrupt

    def stages(pipeline):
        pipeline.run(Stage.MAPS, lambda: ran.append("first") or 1)
        pipeline.run(Stage.HOPPING, interrupt)
        pipeline.run(Stage.REFINEMENT, lambda: ran.append("third"))

    result = _reproduce_with(stages, tmp_path, monkeypatch)
    assert result.exit_code == 130 and "interrupted" in result.output
    assert ran == ["first"]
    text = (tmp_path / "report.html").read_text(encoding="utf-8")
    assert "Interrupted" in text and "hopping" in text and "interval refinement" not in text


def test_another_preset_shows_the_numeric_claims_beside_the_paper_preset(tmp_path, monkeypatch):
    import slipgait.report as report
    from slipgait.claims import QUANTITIES

    seen = []

    def stages(pipeline, setting):
        seen.append(setting.params.k)
        pipeline.run(Stage.CLAIMS, lambda: pd.DataFrame({"claim": ["x"], "verdict": ["agrees"]}))

    def default_claims(params, grid, **kwargs):
        return {name: q.paper for name, q in QUANTITIES.items()}

    monkeypatch.setattr(report, "stages", stages)
    monkeypatch.setattr(report, "evaluate_claims_at", default_claims)
    result = CliRunner().invoke(app, ["reproduce", "--quick", "--preset", "paper-calibrated",
                                      "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert seen == [report.SLIPParams.preset("paper-calibrated").k]
    table = pd.read_csv(tmp_path / "table_claims_by_preset.csv")
    assert len(table) == len(QUANTITIES) and table["agrees (paper)"].all()
    assert "ours (paper-calibrated)" in table.columns
    assert "preset &#39;paper-calibrated&#39;" in (tmp_path / "report.html").read_text()
    bad = CliRunner().invoke(app, ["reproduce", "--preset", "fast", "--out", str(tmp_path / "x")])
    assert bad.exit_code == 2 and not (tmp_path / "x").exists()


def test_model_options_change_the_preset_and_reach_every_stage(tmp_path, monkeypatch):
    import slipgait.report as report
    from slipgait.claims import QUANTITIES

    seen = []

    def stages(pipeline, setting):
        seen.append(setting)
        pipeline.run(Stage.CLAIMS, lambda: pd.DataFrame({"claim": ["x"], "verdict": ["agrees"]}))

    monkeypatch.setattr(report, "stages", stages)
    monkeypatch.setattr(report, "evaluate_claims_at",
                        lambda params, grid, **kwargs: seen.append(kwargs) or
                        {name: q.paper for name, q in QUANTITIES.items()})
    result = CliRunner().invoke(app, ["reproduce", "--quick", "--k", "25000", "--touchdown-rule",
                                      "falling", "--threads", "1", "--cache-dir",
                                      str(tmp_path / "cache"), "--out", str(tmp_path / "out")])
    assert result.exit_code == 0, result.output
    setting, claims_at = seen
    assert (setting.params.k, setting.params.m, setting.params.touchdown_rule) == (
        25000.0, 80.0, "falling")
    assert (setting.threads, setting.resources.cache_dir) == (1, tmp_path / "cache")
    assert claims_at["resources"] == setting.resources
    assert "ours (custom)" in pd.read_csv(tmp_path / "out" / "table_claims_by_preset.csv")
    assert "(custom)" in (tmp_path / "out" / "report.html").read_text()
    bad = CliRunner().invoke(app, ["reproduce", "--k", "-1", "--out", str(tmp_path / "x")])
    assert bad.exit_code == 2 and "k" in bad.output and not (tmp_path / "x").exists()


@pytest.mark.parametrize("kwargs, match", [({"threads": 0}, "threads"),
                                           ({"params": "paper"}, "params"),
                                           ({"preset": "fast"}, "preset"),
                                           ({"executor": "spark"}, "executor"),
                                           ({"executor": "local", "scheduler": "tcp://h:1"},
                                            "scheduler"),
                                           ({"paper": "seyfarth2003", "executor": "dask"},
                                            "`executor` do not apply")])
def test_bad_input_to_reproduce_is_refused_before_any_stage(kwargs, match, tmp_path,
                                                              monkeypatch):
    import slipgait.report as report

    monkeypatch.setattr(report, "stages", lambda *args: pytest.fail("a stage ran"))
    with pytest.raises((ValueError, TypeError), match=match):
        report.reproduce(tmp_path / "out", quick=True, **kwargs)
    assert not (tmp_path / "out").exists()


def test_long_stages_show_progress(output):
    text = (output / "console.txt").read_text(encoding="utf-8")
    for stage, bar in (("sensitivity", "return maps"), ("robustness by simulation", "walkers")):
        start = text.index(f"stage {stage}")
        assert bar in text[start:text.index(f"{stage}: ok", start)], stage


def test_the_report_says_which_code_made_it_and_when(output):
    """A gallery or table copied from a run must say its commit and date, written by the run
    (they were typed by hand into the README)."""
    import re

    from slipgait.report import source_commit

    text = (output / "report.html").read_text(encoding="utf-8")
    commit = source_commit()
    assert commit == "unknown" or re.fullmatch(r"[0-9a-f]{7,}\+?", commit)
    assert f"commit {commit}" in text
    assert re.search(r"20\d\d-\d\d-\d\d \d\d:\d\d UTC", text)


def test_an_output_the_report_does_not_know_is_refused(tmp_path):
    """A misspelt label would land on the page without section or caption: refused."""
    from rich.console import Console

    from slipgait.report import Pipeline

    pipeline = Pipeline(tmp_path, Console(quiet=True))
    with pytest.raises(ValueError, match="not registered in report_page.SECTIONS"):
        pipeline.table("table_region_area", pd.DataFrame({"a": [1]}), A)
    pipeline.table("table_region_areas", pd.DataFrame({"a": [1]}), A)
    assert (tmp_path / "table_region_areas.csv").exists()


def test_every_output_the_pipeline_writes_is_registered_with_the_function_that_draws_it():
    """Read off the sources of ``report`` and ``seyfarth_report``: each
    ``pipeline.figure(name, draw(...))`` names a registered figure drawn by that function, each
    ``pipeline.table(name, ...)`` a registered table, and every registered output is written
    by some stage."""
    import ast
    import inspect

    import slipgait.report as report
    import slipgait.seyfarth_report as seyfarth_report
    from slipgait.report_page import OUTPUTS

    written = set()
    source = inspect.getsource(report) + "\n" + inspect.getsource(seyfarth_report)
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
                and node.func.attr in ("figure", "table") and node.args \
                and isinstance(node.args[0], ast.Constant):
            name = node.args[0].value
            written.add(name)
            assert name in OUTPUTS, name
            if node.func.attr == "figure":
                drawn = node.args[1].func.id
                assert OUTPUTS[name].draws.__name__ == drawn, (name, drawn)
            else:
                assert OUTPUTS[name].draws is None, name
    assert written == set(OUTPUTS)


def test_table_cells_are_read_as_numbers_not_exponents():
    from slipgait.report_page import format_value

    assert format_value(20000.0) == "20000" and format_value(0.000123456) == "0.0001235"
    assert format_value(840.0) == "840" and format_value(2.5e9) == "2.5e+09"
    assert format_value(float("nan")) == "—" and format_value("loading") == "loading"


def test_a_planted_manifest_deletes_nothing_of_the_users(tmp_path, monkeypatch):
    """``reproduce`` deleted any file its folder's manifest named: a manifest edited to name a
    user's file got that file deleted. Only a file still as the run wrote it (its digest) is."""
    import json

    from slipgait.report import MANIFEST, MANIFEST_FORMAT, file_digest

    def first(pipeline):
        pipeline.run(Stage.REGION_FIGURES,
                     lambda: pipeline.table("table_region_areas", pd.DataFrame({"a": [1]}), A))

    assert _reproduce_with(first, tmp_path, monkeypatch).exit_code == 0
    manifest = json.loads((tmp_path / MANIFEST).read_text())
    assert manifest["format"] == MANIFEST_FORMAT
    assert manifest["files"]["table_region_areas.csv"] == [file_digest(
        tmp_path / "table_region_areas.csv")]
    (tmp_path / "notes.txt").write_text("mine")
    outside = tmp_path.parent / f"{tmp_path.name}-outside.txt"
    outside.write_text("mine too")
    (tmp_path / "table_region_areas.md").write_text("edited by me")  # changed since the run
    manifest["files"].update({"notes.txt": ["0" * 64], f"../{outside.name}": ["0" * 64],
                              str(outside): [file_digest(outside)]})
    (tmp_path / MANIFEST).write_text(json.dumps(manifest))
    result = _reproduce_with(lambda pipeline: None, tmp_path, monkeypatch)
    assert result.exit_code == 0, result.output
    assert (tmp_path / "notes.txt").read_text() == "mine" and outside.read_text() == "mine too"
    assert (tmp_path / "table_region_areas.md").read_text() == "edited by me"
    assert not (tmp_path / "table_region_areas.csv").exists()  # the run's own, unchanged


@pytest.mark.parametrize("manifest", ['{"files": ["notes.txt"]}', "{not json"])
def test_a_manifest_that_cannot_be_trusted_is_refused_with_the_true_reason(tmp_path, monkeypatch,
                                                                           manifest):
    """A folder an earlier version wrote was refused as 'not written by slipgait reproduce'."""
    from slipgait.report import MANIFEST

    (tmp_path / MANIFEST).write_text(manifest)
    (tmp_path / "notes.txt").write_text("mine")
    (tmp_path / "report.html").write_text("an earlier run's")
    result = _reproduce_with(lambda pipeline: None, tmp_path, monkeypatch)
    assert result.exit_code == 2 and "Traceback" not in result.output
    reason = "earlier slipgait" if manifest.startswith('{"') else "cannot be read"
    assert reason in result.output and "nothing was removed" in result.output
    assert "was not written by slipgait reproduce" not in result.output
    assert (tmp_path / "notes.txt").read_text() == "mine"
    assert (tmp_path / "report.html").read_text() == "an earlier run's"


def test_reproduce_refuses_an_empty_output_folder(tmp_path, monkeypatch):
    """``reproduce --out ''`` started the whole reproduction (into the current folder)."""
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(app, ["reproduce", "--quick", "--out", ""])
    assert result.exit_code == 2 and "`--out` needs a folder name, got ''" in result.output
    assert list(tmp_path.iterdir()) == []


KILLED_RUN = """
import sys, time
import pandas as pd
import slipgait.report as report
from slipgait.study import Stage

def stages(pipeline, setting):
    for index in range(200):
        pipeline.run(Stage.REGION_FIGURES, lambda: pipeline.table(
            "table_region_areas", pd.DataFrame({"a": range(index * 50)}),
            {"a": ("1", "a number")}))
        pipeline.run(Stage.REGIONS, lambda: 1 / 0)  # a traceback in stages.log each time
        print("wrote", index, flush=True)

report.stages = stages
report.reproduce(sys.argv[1], quick=True)
"""


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGKILL])
def test_a_rerun_after_a_killed_run_finds_only_its_own_files(tmp_path, monkeypatch, signum):
    """A rerun after SIGTERM failed its stages on the killed run's own files (the manifest was
    written only at the end). Killed at many moments, the next run always clears them."""
    import subprocess
    import sys

    script = tmp_path / "killed.py"
    script.write_text(KILLED_RUN)
    out = tmp_path / "out"
    for delay in (0.0, 0.1, 0.3):
        process = subprocess.Popen([sys.executable, str(script), str(out)],
                                   stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        while not process.stdout.readline().startswith("wrote"):  # mid-run from here on
            assert process.poll() is None
        time.sleep(delay)
        process.send_signal(signum)
        process.wait(timeout=60)
        process.stdout.close()
        result = _reproduce_with(lambda pipeline: pipeline.table(
            "table_region_areas", pd.DataFrame({"a": [1]}), A), out, monkeypatch)
        assert result.exit_code == 0, (delay, result.output)
        assert pd.read_csv(out / "table_region_areas.csv").a.tolist() == [1]
        assert not (out / "stages.log").exists()  # the killed run's, removed
        hidden = [path.name for path in out.iterdir() if path.name.startswith("..")]
        assert hidden == [], hidden


def test_a_second_interrupt_while_the_report_is_written_is_said_and_ignored(tmp_path,
                                                                           monkeypatch):
    """Ctrl-C twice during ``reproduce``: the second cut the report short (2 of 4 runs)."""
    import slipgait.report as report

    written = report.render_report

    def interrupted_twice(*args, **kwargs):
        for _ in range(2):
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)
        return written(*args, **kwargs)

    monkeypatch.setattr(report, "render_report", interrupted_twice)

    def stages(pipeline):
        pipeline.run(Stage.MAPS, lambda: os.kill(os.getpid(), signal.SIGINT) or time.sleep(1))

    for _ in range(4):
        result = _reproduce_with(stages, tmp_path, monkeypatch)
        assert result.exit_code == 130, result.output
        assert "writing the report of the finished stages first" in result.output
        assert "Interrupted" in (tmp_path / "report.html").read_text(encoding="utf-8")


def test_the_temporaries_of_a_killed_run_are_removed_and_nothing_else(tmp_path, monkeypatch):
    """A run killed while writing its manifest left ``..slipgait-reproduction.<random>.json``
    (1 of 6 kills): the next run removes the temporaries named as the run's own writes
    name them, never a hidden file of the user's."""
    ours = ["..slipgait-reproduction.1jt4f4db.json", ".fig_VxVblStbl_d.k2m9x0ab.png", ".table_region_areas_columns.a1b2c3d4.csv",
            ".stages.zz9_8y7x.log"]
    mine = [".notes.abcdefgh.txt", ".fig_VxVblStbl_d.png", ".vacation.k2m9x0ab.png"]
    for name in ours + mine:
        (tmp_path / name).write_text("x")
    assert _reproduce_with(lambda pipeline: None, tmp_path, monkeypatch).exit_code == 0
    left = {path.name for path in tmp_path.iterdir()}
    assert not left & set(ours) and set(mine) <= left


@pytest.mark.parametrize("beyond", [False, True])
def test_the_studies_beyond_the_paper_run_when_asked(tmp_path, beyond):
    """The paper-grid reproduction took 77 min, 57 of them in the retraction study it always
    ran: the studies beyond the paper run with ``--beyond`` (and on the quick grid, as a
    preview); otherwise each is listed as skipped and the banner says how to get it."""
    from rich.console import Console

    import slipgait.report as report

    pipeline = report.Pipeline(tmp_path, Console(quiet=True))
    ran = []
    pipeline.run = lambda stage, *args, **kwargs: ran.append(stage) or object()
    setting = report.Setting(report.Grid.paper(), report.SLIPParams(), beyond=beyond)
    report.stages(pipeline, setting)
    studies = {Stage.MONTE_CARLO, Stage.RETRACTION}
    assert (studies <= set(ran)) == beyond and Stage.CLAIMS in ran
    skipped = [row["stage"] for row in pipeline.stages if row["status"].startswith("skipped")]
    assert sorted(skipped) == ([] if beyond else sorted(s.label for s in studies))
    said = " ".join(report._banner(pipeline, quick=False))
    assert ("`slipgait reproduce --beyond` runs them" in said) == (not beyond)


PAPER_SENTENCES = Path(__file__).parents[1] / "data" / "paper_sentences.txt"


def test_every_claim_quotes_whole_sentences_of_the_paper(output):
    assert_quotes_whole_sentences(pd.read_csv(output / "table_claims.csv").why, PAPER_SENTENCES)


def test_the_quote_check_refuses_a_cut_sentence():
    cut = "'The hip excursion has an amplitude of 5.2 cm in walking and 8.3 cm': amplitude"
    text = PAPER_SENTENCES.read_text(encoding="utf-8")
    part = quoted_parts(cut)[0]
    assert part in text and f"{part}." not in text  # in the paper, but not a sentence's end

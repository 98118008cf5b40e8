"""End-to-end: ``slipgait reproduce --quick`` writes every figure, table and a report."""

from html.parser import HTMLParser

import pandas as pd
import pytest
from typer.testing import CliRunner

from slipgait.cli import app

FIGURES = ["fig_VxVblStbl_abc", "fig_VxVblStbl_d", "fig_VxVblStbl_efg", "fig_Viability3",
           "fig_Viability4", "fig_TrnstionRegion_a", "fig_TrnstionRegion_b",
           "fig_GRFTransition", "fig_DFE", "fig_angleW2R", "fig_angleR2W", "fig_TransPoint",
           "fig_PhaseDiff", "fig_beyond_montecarlo_survival"]
TABLES = ["table_region_areas", "table_symmetric_gaits_840J", "table_StrategiesComp",
          "table_SummPhaseDiff", "table_touchdown_rule_sensitivity", "table_claims",
          "table_montecarlo_survival"]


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
    result = CliRunner().invoke(app, ["reproduce", "--quick", "--out", str(out)],
                                env={"SLIPGAIT_CACHE_DIR": str(cache), "COLUMNS": "120"})
    assert result.exit_code == 0, result.output
    return out


def test_every_figure_and_table_is_written(output):
    for name in FIGURES:
        for suffix in (".png", ".pdf"):
            assert (output / f"{name}{suffix}").stat().st_size > 5_000, name
    for name in TABLES:
        assert len(pd.read_csv(output / f"{name}.csv")) > 0, name
        assert (output / f"{name}.md").read_text().count("|") > 4


def test_report_parses_and_embeds_figures(output):
    parser = Images()
    text = (output / "report.html").read_text(encoding="utf-8")
    parser.feed(text)
    assert parser.images >= len(FIGURES) and parser.tables >= 3
    for stage in ("maps", "regions", "transitions", "sensitivity"):
        assert stage in text


def test_claims_have_a_verdict_each(output):
    claims = pd.read_csv(output / "table_claims.csv")
    assert len(claims) >= 10
    assert set(claims.verdict) <= {"agrees", "differs"}
    assert claims.why.notna().all()
    sensitivity = pd.read_csv(output / "table_touchdown_rule_sensitivity.csv")
    assert set(sensitivity.touchdown_rule) == {"loading", "first-crossing", "falling"}

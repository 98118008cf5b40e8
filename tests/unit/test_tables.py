"""Result tables: cells formatted once, the same in CSV, JSON and the CLI's rich tables."""

import csv
import io
import json
import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from slipgait import tables
from slipgait.tables import DASH, TextTable


def test_rows_must_fill_the_columns():
    with pytest.raises(ValueError, match="rows of \\[1\\] cells for 2 columns"):
        TextTable("t", ("a", "b"), (("1",),))


def test_csv_and_json_hold_the_same_cells():
    table = TextTable("Steps at E = 820 J", ("step", "r' [m]", "gait"),
                      (("0", "0.970000", "walk"), ("1", DASH, "fall, ground")))
    text = table.to_csv()
    assert list(csv.reader(io.StringIO(text))) == [
        ["step", "r' [m]", "gait"], ["0", "0.970000", "walk"], ["1", DASH, "fall, ground"]]
    document = json.loads(table.to_json())
    assert document["title"] == table.title and document["columns"] == list(table.columns)
    assert document["rows"] == [{"step": 0, "r' [m]": 0.97, "gait": "walk"},
                                {"step": 1, "r' [m]": DASH, "gait": "fall, ground"}]
    assert isinstance(document["rows"][0]["step"], int)  # a count, not 0.0


def test_csv_is_the_table_alone():
    """``maps --format csv`` printed a '# title' line first, so one ``pandas.read_csv`` gave
    a single column."""
    table = TextTable("Outcome over (state, angle) points [%]", ("E [J]", "walk"),
                      (("840", "3.4"),))
    frame = pd.read_csv(io.StringIO(table.to_csv()))
    assert list(frame.columns) == ["E [J]", "walk"] and frame.shape == (1, 2)


def test_a_nan_or_inf_cell_stays_text_in_records():
    table = TextTable("t", ("x",), (("nan",), ("inf",), ("-2.5",)))
    assert [row["x"] for row in table.records()] == ["nan", "inf", -2.5]


def test_number_and_span():
    assert tables.number(math.nan, ".3f") == DASH and tables.number(0.12345, ".3f") == "0.123"
    assert tables.span(np.array([3.0, np.nan, 1.0]), ".1f") == "1.0–3.0"
    assert tables.span(np.array([np.nan]), ".1f") == DASH


def test_steps_table_marks_the_missing_next_state():
    steps = pd.DataFrame({"step": [0, 1], "alpha": [69.0, 69.0], "outcome": ["walk", "fall"],
                          "r_next": [0.97, np.nan], "vy_next": [0.01, np.nan],
                          "vx_next": [1.1, np.nan], "duration": [0.4, 0.2]})
    table = tables.steps_table(steps, 820.0)
    assert table.title == "Steps at E = 820 J" and len(table.columns) == 7
    assert table.rows[0] == ("0", "69", "walk", "0.970000", "+0.010000", "1.100000", "0.4000")
    assert table.rows[1][3:6] == (DASH, DASH, DASH)


def test_areas_table_lists_every_gait_in_percent():
    names = [f"fraction_{n}" for n in tables.AREA_NAMES]
    regions = xr.Dataset({name: (("energy", "delta_alpha"), np.full((2, 1), 0.125 * (k + 1)))
                          for k, name in enumerate(names)},
                         coords={"energy": [800.0, 820.0], "delta_alpha": [1.0]})
    table = tables.areas_table(regions)
    assert table.columns[2:] == ("robust walk", "robust grounded run", "robust run",
                                 "transition to walk", "transition to grounded run",
                                 "transition to run")
    assert table.rows[1] == ("820", "1", "12.5", "25.0", "37.5", "50.0", "62.5", "75.0")


def test_fractions_table_leaves_out_the_point_count():
    fractions = pd.DataFrame({"energy": [820.0], "feasible_points": [1000], "walk": [0.25],
                              "fall": [0.75]})
    table = tables.fractions_table(fractions)
    assert table.columns == ("E [J]", "walk", "fall") and table.rows == (("820", "25.0", "75.0"),)

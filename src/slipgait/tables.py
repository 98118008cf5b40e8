"""Results as printable tables: a title, column headers and formatted cells.

Each function turns one kind of result (gaits, regions, maps, trajectories, transitions, Monte
Carlo, sweeps, calibrations, touchdowns) into a ``TextTable`` whose cells are the numbers as the
command line shows them. The CLI prints them as rich tables, CSV or JSON (``--format``); a
notebook can print ``table.to_csv()`` or read ``table.records()``. Nothing is computed here.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .codes import Gait, Outcome
from .params import MODEL_FIELDS, describe_model

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr

    from .analysis import TouchdownAnalysis
    from .transitions import TransitionResult

DASH = "—"
"""Cell of a value that does not exist (no next state after a failure, no walker of a class)."""


@dataclass(frozen=True)
class TextTable:
    """A table of text cells.

    Attributes
    ----------
    title : str
        What the table shows, with the energy or setting it belongs to.
    columns : tuple of str
        Column headers, with units in brackets.
    rows : tuple of tuple of str
        Cells, one tuple per row, as many as ``columns``.
    align_left : bool
        Whether the columns hold words rather than numbers (printed left-aligned).
    """

    title: str
    columns: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    align_left: bool = False

    def __post_init__(self) -> None:
        widths = {len(row) for row in self.rows}
        if widths - {len(self.columns)}:
            raise ValueError(f"table {self.title!r}: rows of {sorted(widths)} cells for "
                             f"{len(self.columns)} columns.")

    def records(self) -> list[dict[str, float | str]]:
        """One dict per row, column → cell; cells that read as finite numbers become floats."""
        return [dict(zip(self.columns, map(_json_value, row))) for row in self.rows]

    def to_csv(self) -> str:
        """The table as CSV text: the header and the rows, nothing else (one
        ``pandas.read_csv`` reads it; the title is ``title``)."""
        text = io.StringIO()
        writer = csv.writer(text, lineterminator="\n")
        writer.writerow(self.columns)
        writer.writerows(self.rows)
        return text.getvalue()

    def to_json(self) -> str:
        """The table as one JSON object: ``title``, ``columns``, ``rows`` (``records``)."""
        return json.dumps({"title": self.title, "columns": list(self.columns),
                           "rows": self.records()}, ensure_ascii=False)


def _json_value(text: str) -> int | float | str:
    """A cell as a number where it reads as a finite one (an integer where it is written as
    one: a count stays ``3``, not ``3.0``), else as text."""
    try:
        return int(text)
    except ValueError:
        pass
    try:
        value = float(text)
    except ValueError:
        return text
    return value if np.isfinite(value) else text


def _table(title: str, columns: Sequence[str], rows: Iterable[Sequence[str]],
           align_left: bool = False) -> TextTable:
    return TextTable(title, tuple(columns), tuple(tuple(row) for row in rows), align_left)


def number(value: float, spec: str) -> str:
    """``value`` formatted by ``spec``, or a dash for nan."""
    return DASH if value != value else format(value, spec)


def span(values: ArrayLike, spec: str) -> str:
    """'low–high' of the finite values, or a dash when there are none."""
    values = np.asarray(values, dtype=float).ravel()
    values = values[np.isfinite(values)]
    if values.size == 0:
        return DASH
    return f"{format(values.min(), spec)}–{format(values.max(), spec)}"


def steps_table(steps: pd.DataFrame, energy: float) -> TextTable:
    """The steps of a trajectory (``Trajectory.steps``): angle, outcome, next state, duration."""
    rows = [(str(row.step), f"{row.alpha:.4g}", row.outcome, number(row.r_next, ".6f"),
             number(row.vy_next, "+.6f"), number(row.vx_next, ".6f"), f"{row.duration:.4f}")
            for row in steps.itertuples()]
    return _table(f"Steps at E = {energy:g} J",
                  ("step", "alpha [deg]", "gait / failure", "r' [m]", "vy' [m/s]", "vx' [m/s]",
                   "duration [s]"), rows)


def fractions_table(fractions: pd.DataFrame) -> TextTable:
    """Outcome fractions per energy (``maps.outcome_fractions``), in % of feasible points."""
    names = [c for c in fractions.columns if c not in ("energy", "feasible_points")]
    rows = [(f"{row['energy']:g}", *(f"{100 * row[c]:.1f}" for c in names))
            for _, row in fractions.iterrows()]
    return _table("Outcome of the step over feasible (state, angle) grid points [%]",
                  ("E [J]", *names), rows)


AREA_NAMES = tuple(f"{kind}_{gait}" for kind in ("robust", "transition_to") for gait in Gait)
"""Regions whose areas ``areas_table`` lists."""


def areas_table(regions: xr.Dataset) -> TextTable:
    """Robust and transition areas per energy and Δα (``compute_regions``), % of feasible S."""
    rows = []
    for energy in regions.energy.values:
        for delta in regions.delta_alpha.values:
            row = regions.sel(energy=energy, delta_alpha=delta)
            rows.append((f"{energy:g}", f"{delta:g}",
                         *(f"{100 * float(row[f'fraction_{n}']):.1f}" for n in AREA_NAMES)))
    return _table("Regions as % of the feasible area of S",
                  ("E [J]", "Δα [deg]", *(n.replace("_", " ") for n in AREA_NAMES)), rows)


GAIT_COLUMNS = (("gait", "gait", "{}"), ("r", "r [m]", "{:.4f}"),
                ("alpha", "α [deg]", "{:.3f}"), ("vx", "vx [m/s]", "{:.3f}"),
                ("froude", "Froude", "{:.3f}"), ("hip_amplitude", "hip amp. [cm]", "{:.2f}"),
                ("hip_excursion_pp", "hip p-p [cm]", "{:.2f}"),
                ("duty_factor", "duty", "{:.3f}"), ("step_length", "step [m]", "{:.3f}"),
                ("period", "period [s]", "{:.3f}"), ("max_multiplier", "|λ|max", "{:.3g}"),
                ("robust", "robust", "{}"))
"""Columns of ``gaits_table``: column of ``symmetric_gaits``, header, format."""


def gaits_table(gaits: pd.DataFrame, energy: float) -> TextTable:
    """Symmetric gaits (``symmetric_gaits``); hip excursions in cm."""
    rows = []
    for _, row in gaits.iterrows():
        values = dict(row)
        values["hip_amplitude"] = 100 * values["hip_amplitude"]
        values["hip_excursion_pp"] = 100 * values["hip_excursion_pp"]
        values["robust"] = DASH if values["robust"] is None else values["robust"]
        rows.append(tuple(fmt.format(values[name]) for name, _, fmt in GAIT_COLUMNS))
    return _table(f"Symmetric gaits at E = {energy:g} J ({len(gaits)} found)",
                  (header for _, header, _ in GAIT_COLUMNS), rows)


def phase_result_table(result) -> TextTable:
    """The phase change a recording's hip oscillation makes across its transition
    (``analysis.analyze_phase``): the finding, its time, the change and why, in one row."""
    found = result.finding == "transition"
    return _table("Phase change of the hip oscillation",
                  ("finding", "transition t [s]", "phase change [deg]", "reason"),
                  ((result.finding, f"{result.transition_time:.3f}" if found else DASH,
                    f"{result.phase_change_deg:+.1f}" if found else DASH, result.reason),),
                  align_left=True)


def touchdowns_table(touchdowns: TouchdownAnalysis) -> TextTable:
    """Touchdowns detected in a recording (``analysis.detect_touchdowns``)."""
    rows = [tuple(f"{value:.3f}" for value in row)
            for row in zip(touchdowns.touchdown_times, touchdowns.touchdown_angles,
                           touchdowns.alpha, touchdowns.alpha_change)]
    return _table("Touchdowns", ("t [s]", "limb angle from vertical [deg]", "alpha [deg]",
                                 "change vs steady walking [deg]"), rows)


TRANSITION_COLUMNS = (("index", "{}"), ("phase", "{}"), ("gait", "{}"), ("alpha", "{:.2f}"),
                      ("interval_low", "{:.2f}"), ("interval_high", "{:.2f}"),
                      ("r", "{:.4f}"), ("vy", "{:+.4f}"), ("vx", "{:.3f}"),
                      ("froude", "{:.3f}"), ("hip_amplitude", "{:.4f}"),
                      ("duty_factor", "{:.3f}"))
"""Columns of ``transition_table``: column of ``TransitionResult.steps`` and format."""


def transition_table(result: TransitionResult, energy: float, delta_alpha: float) -> TextTable:
    """The steps of a planned transition (``plan_transition``)."""
    rows = [tuple(fmt.format(row[name]) for name, fmt in TRANSITION_COLUMNS)
            for _, row in result.steps.iterrows()]
    return _table(f"Transition at E = {energy:g} J, Δα = {delta_alpha:g} deg",
                  (name for name, _ in TRANSITION_COLUMNS), rows)


MARK_COLUMNS = ("strategy", "steps", "v_x", "Δr", "F_y", "Δα", "Δφ")
"""Columns of ``strategies_table`` (those of ``comparison.strategy_table``)."""


def strategies_table(strategies: pd.DataFrame, energy: float) -> TextTable:
    """The strategy comparison with experiment (``comparison.strategy_table``)."""
    rows = [tuple(str(row[c]) for c in MARK_COLUMNS) for _, row in strategies.iterrows()]
    return _table(f"Strategies vs experiment at E = {energy:g} J (✓ qualitative match)",
                  MARK_COLUMNS, rows, align_left=True)


def phase_changes_table(phases: pd.DataFrame) -> TextTable:
    """Phase change of the hip oscillation per strategy (``comparison.phase_table``)."""
    def band(row, direction):
        low, high = row[f"{direction}_low"], row[f"{direction}_high"]
        if low != low and high != high:
            return ""
        return f"{number(low, '+.0f')} to {number(high, '+.0f')}"

    rows = [(row.strategy, f"{row.walk_to_run:+.1f}", band(row, "walk_to_run"),
             f"{row.run_to_walk:+.1f}", band(row, "run_to_walk"))
            for _, row in phases.iterrows()]
    return _table("Phase change of the hip oscillation [deg]: central choice and band over the "
                  "analysis choices",
                  ("strategy", "W→R [deg]", "W→R band [deg]", "R→W [deg]", "R→W band [deg]"),
                  rows)


def survival_table(results: Sequence[xr.Dataset]) -> TextTable:
    """Monte Carlo survival per energy and start class (``monte_carlo``, one per energy)."""
    first = results[0].attrs
    rows = []
    for result in results:
        energy = f"{result.attrs['energy']:g}"
        for index, name in enumerate(result["start_class"].values):
            members = result["walker_class"].values == index
            if not members.any():
                rows.append((energy, str(name), "0", DASH, DASH, DASH))
                continue
            rows.append((energy, str(name), str(int(members.sum())),
                         f"{100 * float(result['survival_rate'][index]):.1f}",
                         f"{result['steps'].values[members].mean():.1f}",
                         _common_ends(result["end_code"].values[members])))
    return _table(f"Walkers keeping {first['gait'].replace('_', ' ')} for {first['n_steps']} "
                  f"steps (Δα = {first['delta_alpha']:g}°, {first['policy']} policy, seed "
                  f"{first['seed']})",
                  ("E [J]", "start", "walkers", "survived [%]", "mean steps", "ends (most)"),
                  rows)


def _common_ends(ends: np.ndarray) -> str:
    """The two most frequent ways walks ended early, with their counts."""
    from .montecarlo import NO_ANGLE

    codes, counts = np.unique(ends[ends != 0], return_counts=True)
    order = np.argsort(-counts, kind="stable")[:2]
    names = ["no angle" if c == NO_ANGLE else Outcome(int(c)).label for c in codes[order]]
    return ", ".join(f"{name} {n}" for name, n in zip(names, counts[order])) or DASH


def sweep_table(result: xr.Dataset) -> TextTable:
    """Per swept value (``sweeps.sweep``): transition energy, robust areas, Froude ranges."""
    name, unit = result["value"].attrs["long_name"], result["value"].attrs["units"]
    rows = []
    for index, value in enumerate(result["value"].values):
        row = result.isel(value=index)
        energy = row["energy"].values
        cells = [f"{value:g}", f"{energy.min():.0f}–{energy.max():.0f}",
                 number(float(row["transition_energy"]), ".0f")]
        for gait in (Gait.WALK, Gait.RUN):
            cells.append(span(100 * row[f"fraction_robust_{gait}"].values, ".1f"))
        for gait in (Gait.WALK, Gait.RUN):
            cells.append(span(np.concatenate([row[f"froude_min_{gait}"].values,
                                              row[f"froude_max_{gait}"].values]), ".2f"))
        cells.append(span(np.concatenate([row["stable_alpha_min_run"].values,
                                          row["stable_alpha_max_run"].values]), ".1f"))
        rows.append(cells)
    return _table(f"Sweep of {name}",
                  (f"{result.attrs['parameter']} [{unit}]", "E [J]", "transition E [J]",
                   "robust walk [% of S]", "robust run [% of S]", "Froude robust walk",
                   "Froude robust run", "self-stable run α [deg]"), rows)


def calibration_table(result: xr.Dataset) -> TextTable:
    """Every claim at the best and at the default value of a calibration (``calibrate``)."""
    best, default = float(result["best"]), result.attrs["default_value"]
    unit = result["value"].attrs["units"]
    at_default = default in result["value"].values
    rows = []
    for claim in result["claim"].values:
        row = result.sel(claim=claim)
        now = row.sel(value=best)
        then = row.sel(value=default) if at_default else None
        rows.append((str(claim), str(row["subset"].values), f"{float(row['paper']):g}",
                     number(float(now["ours"]), ".3g"), number(float(now["misfit"]), "+.2f"),
                     DASH if then is None else number(float(then["ours"]), ".3g"),
                     DASH if then is None else number(float(then["misfit"]), "+.2f"),
                     result.attrs.get(f"held_out_{claim}", "")))
    return _table(f"Calibration of {result.attrs['parameter']}: best {best:g} {unit} (interval "
                  f"{float(result['interval_low']):g}–{float(result['interval_high']):g} {unit});"
                  f" default {default:g}",
                  ("claim", "subset", "paper", f"ours at {best:g}", "misfit", "at default",
                   "misfit at default", "held out"), rows)


def cache_table(entries, folder) -> TextTable:
    """The maps in a cache folder (``maps.cache_entries``), one row each, with the total."""
    rows = tuple((f"{row.energy:g}", row.grid, _model_text(row), str(row.version), _usable(row),
                  f"{row.megabytes:.1f}", str(row.modified))
                 for row in entries.itertuples())
    total = float(entries.megabytes.sum()) if len(entries) else 0.0
    usable = int(entries.current.sum()) if len(entries) else 0
    return _table(f"Map cache {folder}: {len(entries)} maps, {usable} usable by this slipgait, "
                  f"{total:.1f} MB",
                  ("E [J]", "grid", "model", "version", "usable", "size [MB]",
                   "modified [UTC]"), rows)


def _model_text(entry) -> str:
    """The model of one cache entry (a row of ``maps.cache_entries``) as the fields that
    differ from the paper's preset (``params.describe_model``)."""
    return describe_model({name: getattr(entry, name) for name in MODEL_FIELDS},
                          changes_only=True)


def _usable(entry) -> str:
    """Whether this slipgait can use one cache entry (a row of ``maps.cache_entries``), or why
    the cache does not count it as its own."""
    if not entry.cache_entry:
        return f"no: {entry.note}"
    return "yes" if entry.current else "no"


def cache_summary_table(entries, folder) -> TextTable:
    """The maps of a cache folder (``maps.cache_entries``) by the slipgait version that wrote
    them, grid and model: how many, their energies, whether this slipgait can use them, their
    size and when the newest was written."""
    model = ["version", "grid", *MODEL_FIELDS, "current"]
    rows = []
    for key, group in entries.groupby(model, sort=True, dropna=False) if len(entries) else ():
        version, grid, *values, current = key
        rows.append((str(version), grid, describe_model(dict(zip(MODEL_FIELDS, values)),
                                                        changes_only=True),
                     "yes" if current else "no", str(len(group)), span(group.energy, "g"),
                     f"{group.megabytes.sum():.1f}", str(group.modified.max())))
    total = float(entries.megabytes.sum()) if len(entries) else 0.0
    return _table(f"Map cache {folder}: {len(entries)} maps, {total:.1f} MB",
                  ("version", "grid", "model", "usable", "maps", "energies [J]", "size [MB]",
                   "newest [UTC]"), rows)


def hop_table(cycle, energy: float, delta_alpha: float) -> TextTable:
    """A hopping cycle (``transitions.find_hopping``): its two states and two angles, each with
    its admissible interval (``HopCycle.steps``), and how closely the cycle closes."""
    rows = [(row.gait, f"{row.r:.5f}", f"{row.vy:+.5f}", f"{row.alpha:.2f}",
             f"{row.interval_low:.2f}", f"{row.interval_high:.2f}")
            for row in cycle.steps.itertuples()]
    return _table(f"Hopping cycle at E = {energy:g} J, Δα = {delta_alpha:g}° (closes to "
                  f"{cycle.closure:.1e})",
                  ("step", "r [m]", "v_y [m/s]", "angle [deg]", "interval low [deg]",
                   "interval high [deg]"), rows)

"""``reproduce --paper seyfarth2003``: Seyfarth, Geyer & Herr (2003) on the apex map, their
figures, their claims beside ours and a report page as the paper's reproduction writes it
(``report.Pipeline``: stages, interrupts, files checked before they are replaced)."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import pandas as pd
from rich.console import Console

from .figures.seyfarth import (apex_return_maps_figure, apex_runs_figure,
                               return_map_surface_figure, stiffness_figure)
from .outputs import check_output_folder, recording_writes
from .params import SLIPParams, SolverOptions, check_instance
from .report import (Pipeline, Reproduction, _interrupts_deferred, _remember_interrupts,
                     clear_previous_run, run_facts, run_warnings, source_commit)
from .apex import apex_energy
from .claims import with_finer_grid
from .report_page import SEYFARTH_PAGE, render_report
from .seyfarth import (ATTRACTION_COLUMNS, FIXED_POINT_COLUMNS, RANGE_COLUMNS, RUN_COLUMNS,
                       SENSITIVITY_COLUMNS, SEYFARTH, SEYFARTH_CLAIM_COLUMNS, STIFFNESS_COLUMNS,
                       SeyfarthResults, SeyfarthSettings, attraction_table, fixed_point_table,
                       range_table, return_map_curves, return_map_surface, seyfarth_claims,
                       stiffness_table, steady_state_paths, steady_state_runs,
                       steady_state_sensitivity)
from .step import numba_threads
from .study import PAPER, Stage

FINER_FACTOR = PAPER.finer_factor
"""How much finer the scans of the claims' resolution check are in α_R, apex height and leg
stiffness (1.5, as the paper's finer grid)."""


def reproduce_seyfarth(out: str | Path = "reproduction-seyfarth2003", quick: bool = False,
                       console: Console | None = None, threads: int | None = None,
                       settings: SeyfarthSettings | None = None) -> Reproduction:
    """Compute Seyfarth, Geyer & Herr (2003) on the apex map and write their figures, the
    tables, their claims beside ours and ``report.html`` to ``out``.

    Parameters
    ----------
    out : path
        Output folder (created; its nearest existing parent must be writable).
    quick : bool
        Coarser scans (``SeyfarthSettings.quick``: angles every 0.5°): a preview.
    threads : int, optional
        Numba threads (default: all cores).
    settings : SeyfarthSettings, optional
        Scans of one's own instead of ``SEYFARTH`` (or its quick form); their model and
        figures stay theirs.

    Returns
    -------
    Reproduction
        The report file and the names of failed stages.
    """
    if settings is None:
        settings = SEYFARTH.quick() if quick else SEYFARTH
    settings = check_instance(settings, SeyfarthSettings, "settings")
    commit = source_commit()
    out = check_output_folder(out, "out")
    out.mkdir(parents=True, exist_ok=True)
    pipeline = Pipeline(out, console or Console())
    clear_previous_run(out)
    started = time.perf_counter()
    with recording_writes(pipeline.entered), numba_threads(threads):
        with _remember_interrupts(pipeline):
            try:
                _stages(pipeline, settings)
            except KeyboardInterrupt:
                pipeline.interrupted = True
        with _interrupts_deferred(pipeline.console):
            report = _write_report(pipeline, settings, commit,
                                   time.perf_counter() - started)
            pipeline.wrote(report)
    pipeline.console.print(f"report written to {report}", markup=False, soft_wrap=True)
    if pipeline.interrupted:
        raise KeyboardInterrupt
    return Reproduction(report, pipeline.failed)


def _stages(pipeline: Pipeline, settings: SeyfarthSettings) -> None:
    """The stages in order; each writes its figures and tables."""
    fixed = pipeline.run(Stage.APEX_FIXED_POINTS, _fixed_points, pipeline, settings)
    ranges = range_table(fixed) if fixed is not None else None
    attraction = pipeline.run(Stage.APEX_RETURN_MAPS, _return_maps, pipeline, fixed, settings,
                              needs=(Stage.APEX_FIXED_POINTS,))
    runs, sensitivity = pipeline.run(Stage.APEX_RUNS, _runs, pipeline, settings) or (None,
                                                                                     None)
    stiffness = pipeline.run(Stage.APEX_STIFFNESS, _stiffness, pipeline, ranges, settings,
                             needs=(Stage.APEX_FIXED_POINTS,))
    pipeline.run(Stage.APEX_SURFACE, lambda: pipeline.figure(
        "fig_seyfarth_6", return_map_surface_figure(return_map_surface(settings))))
    results = SeyfarthResults(fixed, ranges, attraction, runs, stiffness, sensitivity)
    needs = (Stage.APEX_FIXED_POINTS, Stage.APEX_RETURN_MAPS, Stage.APEX_RUNS,
             Stage.APEX_STIFFNESS)
    finer = pipeline.run(Stage.SEYFARTH_FINER, _finer_claims, settings, needs=needs)
    pipeline.run(Stage.SEYFARTH_CLAIMS, _claims, pipeline, results, finer, needs=needs)


def _fixed_points(pipeline, settings):
    fixed = fixed_point_table(settings)
    pipeline.table("table_seyfarth_fixed_points", fixed, FIXED_POINT_COLUMNS)
    pipeline.table("table_seyfarth_ranges", range_table(fixed), RANGE_COLUMNS)
    return fixed


def _return_maps(pipeline, fixed, settings):
    attraction = attraction_table(fixed, settings)
    pipeline.table("table_seyfarth_attraction", attraction, ATTRACTION_COLUMNS)
    curves = return_map_curves(attraction, settings)
    pipeline.figure("fig_seyfarth_3", apex_return_maps_figure(curves, attraction, 5.0))
    pipeline.figure("fig_seyfarth_4", apex_return_maps_figure(curves, attraction, 3.0))
    return attraction


def _runs(pipeline, settings):
    runs = steady_state_runs(settings)
    pipeline.table("table_seyfarth_runs", runs, RUN_COLUMNS)
    pipeline.figure("fig_seyfarth_2", apex_runs_figure(runs, steady_state_paths(settings)))
    sensitivity = steady_state_sensitivity(settings)
    pipeline.table("table_seyfarth_steady_sensitivity", sensitivity, SENSITIVITY_COLUMNS)
    return runs, sensitivity


def _stiffness(pipeline, ranges, settings):
    stiffness = stiffness_table(ranges, settings)
    pipeline.table("table_seyfarth_stiffness", stiffness, STIFFNESS_COLUMNS)
    pipeline.figure("fig_seyfarth_5", stiffness_figure(stiffness))
    return stiffness


def _finer_claims(settings: SeyfarthSettings) -> pd.DataFrame:
    """Their claims measured again on scans ``FINER_FACTOR`` times finer."""
    finer = settings.finer(FINER_FACTOR)
    fixed = fixed_point_table(finer)
    ranges = range_table(fixed)
    return seyfarth_claims(SeyfarthResults(fixed, ranges, attraction_table(fixed, finer),
                                           steady_state_runs(finer),
                                           stiffness_table(ranges, finer)))


def _claims(pipeline, results, finer):
    claims = with_finer_grid(seyfarth_claims(results), finer, FINER_FACTOR)
    pipeline.table("table_claims", claims, SEYFARTH_CLAIM_COLUMNS)
    return claims


def _write_report(pipeline: Pipeline, settings: SeyfarthSettings, commit: str,
                  seconds: float) -> Path:
    """The report page: banner, their claims beside ours, the figures and tables."""
    params = SLIPParams()
    claims = pipeline.results.get(Stage.SEYFARTH_CLAIMS)
    if claims is None:
        claims = pd.DataFrame({"claim": ["(the claims stage gave no table)"]})
    first, last, step = settings.alpha_range
    banner = [("model", f"{params.describe()}; the leg held, or retracted from the apex "
                        "(retract-from-apex); their monopod's stance and the bipedal model's"),
              ("energies", ", ".join(f"{speed:g} m/s at an apex of 1 m: "
                                     f"{apex_energy(speed, 1.0, params):.1f} J"
                                     for speed in settings.speeds)),
              ("scans", f"α_R {first:g}–{last:g}° every {step:g}°, {settings.heights} apex "
                        "heights"),
              *run_facts(commit, seconds)]
    warnings = run_warnings(pipeline)
    if step > SEYFARTH.alpha_range[2]:
        warnings.append(f"Preview on coarse scans (angles every {step:g}°): every verdict "
                        "below is a preview; `slipgait reproduce --paper seyfarth2003` scans "
                        f"every {SEYFARTH.alpha_range[2]:g}°.")
    inputs = [("parameters", params.as_dict()), ("solver", SolverOptions().as_dict()),
              ("settings", dataclasses.asdict(settings))]
    return render_report(pipeline.out / "report.html", claims, pipeline.files, pipeline.stages,
                         banner, warnings, inputs,
                         pipeline.log.name if pipeline.log.exists() else None,
                         page=SEYFARTH_PAGE)

"""``reproduce``: the whole pipeline on the paper preset — figures, tables, an HTML report with a
claims table beside the paper's numbers, and a touchdown-rule sensitivity table.

Each stage is timed; a stage that fails is reported and the rest still runs. The numbers come
from the public API and the pictures from the figure modules; this module runs them as stages
(status, interrupts, ``stages.log``), writes their tables and hands the results to
``report_page`` for the HTML page.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import re
import subprocess
import time
import traceback
from pathlib import Path

import pandas as pd
from rich.console import Console
from rich.text import Text

from ._version import __version__
from .calibration import evaluate_claims_at
from .claims import (CLAIM_COLUMNS, VALUE_COLUMNS, claim_values, evaluate_claims,
                     measure_quantities, phase_bands_over_grids, with_finer_grid)
from .codes import PAPERS, Gait
from .comparison import (LENGTH_COLUMNS, PHASE_COLUMNS, STRATEGY_COLUMNS, PaperStrategy,
                         paper_transition_lengths, paper_transitions, phase_analysis,
                         phase_table, strategy_table)
from .figures.angle_sequence import angle_sequence_figure
from .figures.dfe import dfe_figure
from .figures.froude_hip import froude_hip_figure
from .figures.froude_range import froude_range_figure
from .figures.grf_transitions import grf_transitions_figure
from .figures.hopping import hopping_figure
from .figures.phase_difference import phase_difference_figure
from .figures.region_plane import region_plane_figure
from .figures.retraction import retracted_step_figure, retraction_figure
from .figures.robust_areas import robust_areas_figure
from .figures.section_s import section_s_figure
from .figures.survival import survival_figure
from .figures.transition_point import transition_point_figure
from .figures.transition_regions import transition_regions_figure
from .figures.viability import viability_figure
from .gaits import COLUMNS as GAIT_COLUMNS
from .gaits import robust_froude_range, symmetric_gaits_by_energy, transition_energy
from .maps import Grid, compute_maps
from .montecarlo import DEFAULT_SEED, monte_carlo
from .outputs import (Columns, check_output_folder, column_descriptions, columns_path,
                      interrupts_handled_by, interrupts_raised, real_columns, recording_writes,
                      write_atomically, write_figure, write_netcdf, write_table_csv)
from .params import TOUCHDOWN_RULES, SLIPParams, SolverOptions, check_instance
from .regions import REFINEMENT_COLUMNS, REFINEMENTS, compute_regions, refine_max_interval
from .report_page import OUTPUTS, render_report
from .step import simulate
from .sweeps import ANSWER_COLUMNS, retraction_answers, sweep, sweep_columns, sweep_frame
from .study import PAPER, Resources, Stage, StudyResults, TransitionStudy, study_results
from .transitions import NoTransition, find_hopping, shared_preparations


class Pipeline:
    """Runs named stages, keeping their results, wall times and failures.

    A stage ends ``ok``, with ``no result`` (the model has none to give, e.g. no hopping cycle
    on this grid: a finding, said in one line), ``skipped`` (a stage it needs gave nothing) or
    ``failed`` (an error: one line here, the traceback in ``stages.log``). An interrupt (Ctrl-C)
    is remembered even if a library swallows its ``KeyboardInterrupt``: the next stage boundary
    raises it again, so the run stops, keeps what is finished and says it was interrupted.
    """

    def __init__(self, out: Path, console):
        self.out = out
        self.console = console
        self.results: dict[Stage, object] = {}
        self.stages: list[dict] = []
        self.files: list[Path] = []
        self.digests: dict[str, list[str]] = {}  # name → SHA-256 of what this run wrote there
        self.interrupted = False
        self.log = out / "stages.log"

    def entered(self, temporary: Path, path: Path) -> None:
        """Enter a finished output file in the folder's manifest with the digest of its
        content, just before it is renamed to ``path`` (``outputs.recording_writes``): a rerun
        after a kill at any moment then removes it, and only it, as long as it is unchanged."""
        if path.parent == self.out and path.name != MANIFEST:
            # until the rename is done, what this run wrote there before is still there
            before = self.digests.get(path.name, [])[:1]
            self.digests[path.name] = [file_digest(temporary), *before]
            write_manifest(self.out, self.digests)

    def wrote(self, *paths: Path) -> None:
        """List files this run has written, for the report page."""
        self.files += [path for path in paths if path not in self.files]

    def _log_failure(self, name: str) -> None:
        """Add the traceback of the failed stage ``name`` to ``stages.log`` (rewritten whole,
        atomically, so that the manifest always holds the digest of what is there)."""
        earlier = self.log.read_text(encoding="utf-8") if self.log.exists() else ""
        text = f"{earlier}--- stage {name}\n{traceback.format_exc()}\n"
        write_atomically(self.log, lambda target: target.write_text(text, encoding="utf-8"))

    @property
    def failed(self) -> list[str]:
        """Names of the stages that failed."""
        return [stage["stage"] for stage in self.stages if stage["status"].startswith("failed")]

    def check_interrupt(self) -> None:
        """Raise ``KeyboardInterrupt`` if an interrupt arrived (even one swallowed since)."""
        if self.interrupted:
            raise KeyboardInterrupt

    def skip(self, stage: Stage, reason: str) -> None:
        """Record ``stage`` as skipped for ``reason``, without running it."""
        self.results[stage] = None
        self.stages.append({"stage": stage.label, "status": f"skipped: {reason}",
                            "seconds": 0.0})
        self.console.print(Text(f"  {stage.label}: skipped: {reason}"))

    def run(self, stage: Stage, function, *args, needs: tuple[Stage, ...] = ()):
        """Run ``stage`` as ``function(*args)``, unless a stage in ``needs`` gave nothing."""
        name = stage.label
        self.check_interrupt()
        self.console.print(Text.assemble(("stage ", "bold"), f"{name} …"))
        start = time.perf_counter()
        result, missing = None, [need for need in needs if self.results.get(need) is None]
        try:
            if missing:
                status = f"skipped: needs {', '.join(need.label for need in missing)}"
            else:
                result = function(*args)
                status = "ok"
        except KeyboardInterrupt:
            self.interrupted = True
        except NoTransition as err:
            status = f"no result: {err}"
        except Exception as err:  # a failed stage is reported; the others go on
            status = f"failed: {type(err).__name__}: {err}"
            self._log_failure(name)
        seconds = time.perf_counter() - start
        if self.interrupted:  # what an interrupted stage returned may be partial
            result, status = None, "interrupted"
        self.results[stage] = result
        self.stages.append({"stage": name, "status": status, "seconds": round(seconds, 1)})
        style = "red" if status.startswith(("failed", "interrupted")) else None
        self.console.print(Text(f"  {name}: {status} ({seconds:.1f} s)", style=style))
        self.check_interrupt()
        return result

    def study(self) -> StudyResults:
        """What the stages computed so far, as typed results."""
        return study_results(self.results)

    def figure(self, name: str, fig) -> None:
        """Write a figure as PNG and PDF under its paper label (one of ``report_page.OUTPUTS``)."""
        _check_registered(name)
        for suffix in (".png", ".pdf"):
            path = self._target(f"{name}{suffix}")
            write_figure(fig, path, dpi=130)
            self.wrote(path)

    def table(self, name: str, frame: pd.DataFrame, columns: Columns) -> None:
        """Write a table (its name one of ``report_page.OUTPUTS``) as CSV with the units and
        meaning of its columns beside it (``outputs.write_table_csv``), and as Markdown with
        the units in its header."""
        _check_registered(name)
        csv, md = self._target(f"{name}.csv"), self._target(f"{name}.md")
        described = self._target(columns_path(csv).name)
        write_table_csv(frame, csv, columns)
        units = column_descriptions(frame, columns).units
        headers = [f"{column} [{unit}]" if unit not in ("1", "text") else column
                   for column, unit in zip(real_columns(frame).columns, units)]
        text = real_columns(frame).to_markdown(index=False, headers=headers)
        write_atomically(md, lambda target: target.write_text(text, encoding="utf-8"))
        self.wrote(csv, described, md)

    def dataset(self, name: str, dataset) -> None:
        """Write the netCDF file of a registered table (``<name>.nc``, CF attributes and
        units: ``outputs.write_netcdf``), linked beside the table on the page."""
        _check_registered(name)
        path = self._target(f"{name}.nc")
        write_netcdf(dataset, path, f"slipgait reproduce: {OUTPUTS[name].label}")
        self.wrote(path)

    def _target(self, name: str) -> Path:
        """Where this run writes ``name``: refused (the stage fails) if a file of that name is
        there that this run did not write (``clear_previous_run`` removed an earlier run's
        files, unless they were changed since)."""
        path = self.out / name
        if (path.exists() or path.is_symlink()) and path not in self.files:
            raise ValueError(f"{str(path)!r} is there and this run did not write it: a file of "
                             "yours, or an earlier run's changed since it was written (the "
                             "folder's manifest holds its digest); it is left untouched")
        return path


def _check_registered(name: str) -> None:
    """Refuse an output the report page does not know (it would have no section, caption or
    paper label)."""
    if name not in OUTPUTS:
        raise ValueError(f"Output {name!r} is not registered in report_page.SECTIONS: give it "
                         "a section, a label and a caption there.")


@dataclasses.dataclass(frozen=True)
class Reproduction:
    """What ``reproduce`` wrote and how its stages ended.

    Attributes
    ----------
    report : Path
        The HTML report.
    failed : list of str
        Names of the stages that failed (empty when all ran).
    """

    report: Path
    failed: list


def _remember_interrupts(pipeline: Pipeline):
    """Set ``pipeline.interrupted`` on SIGINT or SIGTERM, then raise ``KeyboardInterrupt`` as
    SIGINT does (``outputs.interrupts_raised``: one a finalizer swallows is raised again)."""
    return interrupts_raised(lambda signum: setattr(pipeline, "interrupted", True))


def _interrupts_deferred(console):
    """Say, and otherwise ignore, an interrupt while the report of the finished stages is
    written (a few seconds): a second Ctrl-C cut the report short."""
    def handler(signum, frame):
        console.print("interrupted: writing the report of the finished stages first (a few "
                      "seconds)", style="yellow")

    return interrupts_handled_by(handler)


@dataclasses.dataclass(frozen=True)
class Setting:
    """What every stage computes with: the grid, the model, where and on how many threads the
    maps are computed, whether the studies beyond the paper and the claims on a finer grid
    run, and the commit of the code loaded when the run started (``source_commit``)."""

    grid: Grid
    params: SLIPParams
    resources: Resources = Resources()
    beyond: bool = True
    finer: bool = True
    commit: str = "unknown"

    @property
    def threads(self) -> int | None:
        """Numba threads of every stage."""
        return self.resources.threads


def reproduce(out: str | Path = "reproduction", quick: bool = False,
              console: Console | None = None, preset: str = "paper", *,
              params: SLIPParams | None = None, cache_dir: str | Path | None = None,
              threads: int | None = None, beyond: bool | None = None,
              finer: bool = True, paper: str = "martinez-salazar",
              executor: str | None = None, scheduler: str | None = None) -> Reproduction:
    """Run the pipeline and write every figure, table and ``report.html`` to ``out``.

    Parameters
    ----------
    out : path
        Output folder (created; its nearest existing parent must be writable).
    quick : bool
        Use ``Grid.quick()`` everywhere (a preview: 1–4 minutes on the 2-core machines of
        record), else ``Grid.paper()``.
    preset : str
        Model parameters, ``SLIPParams.preset(preset)``: ``"paper"`` (default) or
        ``"paper-calibrated"``. With a model other than the paper preset the numeric claims
        are also measured with the paper preset and shown side by side
        (``table_claims_by_preset``).
    params : SLIPParams, optional
        Model parameters instead of the preset's (the report calls them ``custom``); as for
        another preset, the numeric claims are also shown with the paper preset.
    cache_dir : path, optional
        As for ``compute_maps``: the cache folder of every stage's maps (default
        ``$SLIPGAIT_CACHE_DIR`` or the user cache).
    threads : int, optional
        Numba threads of every stage (default: all cores).
    beyond : bool, optional
        Also run the studies beyond the paper (robustness by simulation, swing-leg
        retraction). Default: on the quick grid, as a preview of each; not on the paper grid,
        where the retraction alone computes 52 more maps (most of an hour here).
    finer : bool
        Evaluate every claim again on a grid ``PAPER.finer_factor`` (1.5) times finer in every
        axis, and mark a claim whose verdict changes there resolution-sensitive (default). On
        the paper grid this computes 13 maps of 3.4 times the cost each.
    paper : {"martinez-salazar", "seyfarth2003"}
        Which paper (``PAPERS``): the paper of this package (default), or Seyfarth, Geyer &
        Herr (2003) on the apex map (``seyfarth_report.reproduce_seyfarth``, their model:
        ``preset``, ``params``, ``cache_dir``, ``beyond``, ``finer``, ``executor`` and
        ``scheduler`` do not apply and are refused; ``quick`` gives coarser scans).
    executor : {"local", "dask"}, optional
        Where every stage's return maps are computed, as for ``compute_maps`` (default: here;
        "dask" when a ``scheduler`` is given). The sweeps of the studies beyond the paper go
        there too; the few maps of the Monte Carlo study are computed here.
    scheduler : str, optional
        A Dask scheduler's address ("tcp://host:port"); with "dask" and none, a LocalCluster
        of one worker per core, its dashboard link printed.

    Returns
    -------
    Reproduction
        The report file and the names of failed stages; the report says how each stage ended.

    Raises
    ------
    ValueError, TypeError
        For an unknown preset, a bad ``params``, ``threads``, executor or output folder,
        before any stage runs.
    KeyboardInterrupt
        After an interrupt, once the report of the finished stages is written.
    """
    if paper == "seyfarth2003":
        return _reproduce_seyfarth(out, quick, console, threads, preset=preset, params=params,
                                   cache_dir=cache_dir, beyond=beyond, finer=finer,
                                   executor=executor, scheduler=scheduler)
    if paper not in PAPERS:
        raise ValueError(f"`paper` must be one of {list(PAPERS)}, got {paper!r}.")
    preset_params = SLIPParams.preset(preset)
    params = preset_params if params is None else check_instance(params, SLIPParams, "params")
    label = preset if params == preset_params else "custom"
    setting = Setting(Grid.quick() if quick else Grid.paper(), params,
                      Resources(cache_dir, threads, progress=True, executor=executor,
                                scheduler=scheduler),
                      beyond=quick if beyond is None else bool(beyond), finer=bool(finer),
                      commit=source_commit())  # the code loaded now, whatever lands meanwhile
    out = check_output_folder(out, "out")
    out.mkdir(parents=True, exist_ok=True)
    pipeline = Pipeline(out, console or Console())
    clear_previous_run(out)
    started = time.perf_counter()
    with recording_writes(pipeline.entered):
        with _remember_interrupts(pipeline):
            try:
                stages(pipeline, setting)
                if params != SLIPParams():
                    pipeline.run(Stage.CLAIMS_BY_PRESET, _claims_by_preset, pipeline, setting,
                                 label, needs=(Stage.CLAIMS,))
            except KeyboardInterrupt:
                pipeline.interrupted = True
        with _interrupts_deferred(pipeline.console):
            report = write_report(pipeline, setting, quick, time.perf_counter() - started,
                                  label)
            pipeline.wrote(report)
    pipeline.console.print(f"report written to {report}", markup=False, soft_wrap=True)
    if pipeline.interrupted:
        raise KeyboardInterrupt
    return Reproduction(report, pipeline.failed)


def _reproduce_seyfarth(out, quick, console, threads, **others) -> Reproduction:
    """``reproduce(paper="seyfarth2003")``: refuses the options of the other paper, given."""
    given = [name for name, value in others.items()
             if value not in (None, "paper") and not (name == "finer" and value is True)]
    if given:
        raise ValueError(f"`paper` = 'seyfarth2003' computes their model on the apex map; "
                         f"{', '.join(f'`{name}`' for name in given)} do not apply to it.")
    from .seyfarth_report import reproduce_seyfarth  # it builds on this module's pipeline

    return reproduce_seyfarth(out, quick=quick, console=console, threads=threads)


BEYOND_SKIPPED = "beyond the paper (`slipgait reproduce --beyond` runs it)"
"""Status of a study beyond the paper when it was not asked for."""


MANIFEST = ".slipgait-reproduction.json"
"""File in a report folder listing what the last ``reproduce`` into it wrote, each file with
the SHA-256 digests of the contents the run may have left there (``MANIFEST_FORMAT``)."""
MANIFEST_FORMAT = 2
"""Layout of the manifest: 2 maps each file name to a list of digests (the last content
written, and the one before while a rewrite is renamed into place); 1 (before 2026-12-20)
listed names only, so a file of the user's could not be told from the run's."""
RUN_FILES = ("stages.log", "report.html")
"""Files every run may write whatever its stages do: never replaced unless a run wrote them."""


def file_digest(path: Path) -> str:
    """SHA-256 of the content of the file ``path`` (hex)."""
    digest = hashlib.sha256()
    with path.open("rb") as stream:
        for block in iter(lambda: stream.read(2**20), b""):
            digest.update(block)
    return digest.hexdigest()


def clear_previous_run(out: Path) -> list[Path]:
    """Remove from the report folder ``out`` what an earlier ``reproduce`` wrote there, so that
    the folder holds exactly one run; returns the removed paths. Only a file its manifest
    names that is still as that run wrote it (same digest) is removed: anything else in the
    folder, a file the manifest names but changed since included, stays untouched.

    Raises
    ------
    ValueError
        If a file this run writes whatever happens (``RUN_FILES``) is there and is not an
        earlier run's unchanged output, or the manifest cannot be trusted (unreadable, or of
        an earlier layout): nothing is removed.
    """
    listed = _manifest(out)
    for name in RUN_FILES:
        path = out / name
        if (path.exists() or path.is_symlink()) and not _unchanged(path, listed):
            why = ("changed since the run that wrote it" if name in listed
                   else "not in the folder's manifest")
            raise ValueError(f"`out`: {str(path)!r} was not written by slipgait reproduce as "
                             f"it is now ({why}); it is left untouched: choose another folder "
                             "or move it.")
    removed = []
    for name in listed:
        path = out / name
        if _unchanged(path, listed):
            path.unlink()
            removed.append(path)
    for path in _killed_writes(out):
        path.unlink(missing_ok=True)
        removed.append(path)
    (out / MANIFEST).unlink(missing_ok=True)
    return removed


TEMPORARY_FILE = re.compile(r"\.(?P<stem>.+)\.[a-z0-9_]{8}(?P<suffix>\.[a-z]+)")
"""Name of a file ``outputs.write_atomically`` is writing: ``.<stem>.<8 random><suffix>``."""


def _killed_writes(out: Path) -> list[Path]:
    """The temporary files a run killed outright (SIGKILL) left in ``out`` while writing one
    of the files a reproduction writes (the manifest, ``RUN_FILES`` or a registered output):
    named exactly as ``write_atomically`` names them, so that no file of the user's is taken
    for one."""
    ours = {MANIFEST, *RUN_FILES}
    for name in OUTPUTS:
        ours |= {f"{name}{suffix}" for suffix in (".png", ".pdf", ".csv", ".md", ".nc")}
        ours.add(columns_path(out / f"{name}.csv").name)
    return [path for path in out.iterdir()
            if (match := TEMPORARY_FILE.fullmatch(path.name)) is not None and path.is_file()
            and not path.is_symlink() and f"{match['stem']}{match['suffix']}" in ours]


def _unchanged(path: Path, listed: dict[str, list[str]]) -> bool:
    """Whether ``path`` is a regular file of the manifest ``listed`` with one of its digests
    there."""
    return (path.name in listed and path.is_file() and not path.is_symlink()
            and file_digest(path) in listed[path.name])


def _manifest(out: Path) -> dict[str, list[str]]:
    """The files the manifest of ``out`` lists, name → digests (none without a manifest).

    Raises
    ------
    ValueError
        If it cannot be read, or is of an earlier layout (names without digests).
    """
    path = out / MANIFEST
    if not path.exists():
        return {}
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
        files = manifest["files"]
        if manifest.get("format") != MANIFEST_FORMAT or not isinstance(files, dict):
            raise ValueError(
                f"`out`: {str(out)!r} holds a run of an earlier slipgait, whose manifest "
                f"{MANIFEST} lists file names without their contents, so its outputs cannot be "
                "told from files of yours; nothing was removed: move its outputs (the files "
                "the manifest lists) or choose another folder.")
    except (OSError, UnicodeError, json.JSONDecodeError, KeyError, TypeError, AttributeError):
        raise ValueError(f"`out`: the manifest {str(path)!r} of an earlier run cannot be read, "
                         "so its outputs cannot be told from files of yours; nothing was "
                         "removed: delete the manifest with those outputs, or choose another "
                         "folder.") from None
    return {name: [digest for digest in digests if isinstance(digest, str)]
            for name, digests in files.items()
            if isinstance(name, str) and isinstance(digests, list) and Path(name).name == name
            and name not in (MANIFEST, "", ".", "..")}


def write_manifest(out: Path, digests: dict[str, list[str]]) -> None:
    """List the files a run wrote into ``out`` with their digests (the next run removes
    exactly those still unchanged), replacing the manifest atomically."""
    text = json.dumps({"format": MANIFEST_FORMAT, "files": dict(sorted(digests.items()))},
                      indent=1)
    write_atomically(out / MANIFEST, lambda target: target.write_text(text, encoding="utf-8"))


def stages(pipeline: Pipeline, setting: Setting) -> None:
    """The pipeline's stages in order."""
    params, resources = setting.params, setting.resources
    maps = pipeline.run(Stage.MAPS, lambda: compute_maps(PAPER.energies, setting.grid, params,
                                                         **resources.maps))
    regions = pipeline.run(Stage.REGIONS, lambda: compute_regions(maps, list(PAPER.deltas)),
                           needs=(Stage.MAPS,))
    pipeline.run(Stage.REGION_FIGURES, _region_figures, pipeline, regions, needs=(Stage.REGIONS,))
    pipeline.run(Stage.REFINEMENT, _interval_refinement, pipeline, maps, regions, setting,
                 needs=(Stage.REGIONS,))
    gaits = pipeline.run(Stage.GAITS, _gaits, pipeline, regions, setting,
                         needs=(Stage.REGIONS,))
    pipeline.run(Stage.GAIT_FIGURES, _gait_figures, pipeline, regions, gaits, params,
                 needs=(Stage.GAITS,))
    transitions = pipeline.run(Stage.TRANSITIONS, _transitions, pipeline, maps, regions, gaits,
                               setting, needs=(Stage.GAITS,))
    pipeline.run(Stage.HOPPING, _hopping, pipeline, maps, regions, setting,
                 needs=(Stage.REGIONS,))
    pipeline.run(Stage.PHASE, _phase_figures, pipeline, transitions,
                 needs=(Stage.TRANSITIONS,))
    pipeline.run(Stage.SENSITIVITY, _sensitivity, pipeline, setting)
    for stage, study in ((Stage.MONTE_CARLO, _monte_carlo), (Stage.RETRACTION, _retraction)):
        if setting.beyond:
            pipeline.run(stage, study, pipeline, setting)
        else:
            pipeline.skip(stage, BEYOND_SKIPPED)
    if setting.finer:
        pipeline.run(Stage.FINER_GRID, _finer_grid_study, setting)
    else:
        pipeline.skip(Stage.FINER_GRID, "not asked for (`slipgait reproduce --finer` runs it)")
    pipeline.run(Stage.CLAIMS, _claims, pipeline)


def _claims_by_preset(pipeline, setting, label):
    """The numeric claims with this run's model (``label``) beside the paper preset's, each
    judged."""
    default = evaluate_claims_at(SLIPParams(), setting.grid, resources=setting.resources,
                                 refinement_factors=REFINEMENTS)
    shared = ["claim", "unit", "paper", "tolerance"]
    ours = measure_quantities(pipeline.study())
    table = claim_values(ours)[shared]
    columns = {name: VALUE_COLUMNS[name] for name in shared}
    for preset, values in ((label, ours), ("paper", default)):
        measured = claim_values(values)
        table[f"ours ({preset})"], table[f"agrees ({preset})"] = measured.ours, measured.agrees
        columns |= {f"ours ({preset})": ("unit column", f"our value with the {preset} model"),
                    f"agrees ({preset})": ("1", f"true when the {preset} model's value agrees")}
    pipeline.table("table_claims_by_preset", table, columns)
    return table


def _finer_grid_study(setting) -> StudyResults:
    """What the claims read, computed on the grid ``PAPER.finer_factor`` times finer in every
    axis (maps at the paper's energies, regions, the refined interval, symmetric gaits,
    transitions and their lengths, hopping), without figures."""
    grid, params, threads = setting.grid.finer(PAPER.finer_factor), setting.params, \
        setting.threads
    E, delta = PAPER.transition_energy, PAPER.transition_delta
    maps = compute_maps(PAPER.energies, grid, params, **setting.resources.maps)
    regions = compute_regions(maps, list(PAPER.deltas))
    gaits = symmetric_gaits_by_energy(regions, params, grid=grid, delta_alpha=delta,
                                      threads=threads)
    found = {"maps": maps, "regions": regions, "gaits": gaits,
             "refinement": refine_max_interval(maps, regions, params, threads=threads)}
    try:
        pairs, lengths = _strategies_and_lengths(maps, grid, params, threads)
        found["transitions"] = TransitionStudy(pairs, strategy_table(pairs, grid.alpha_max),
                                               lengths)
    except NoTransition:
        pass  # the transition claims are then not evaluated on the finer grid
    try:
        found["hopping"] = find_hopping(E, delta, params=params, grid=grid, maps=maps,
                                        threads=threads)
    except NoTransition:
        pass
    return StudyResults(**found)


def _claims(pipeline):
    """The claims table from the stages that ran (those that gave nothing are left out), each
    with whether it holds on the finer grid, the phase bands over both grids."""
    study, finer = pipeline.study(), pipeline.results.get(Stage.FINER_GRID)
    if finer is not None and study.transitions is not None and finer.transitions is not None:
        table = phase_bands_over_grids(study.transitions.table, finer.transitions.table)
        study = dataclasses.replace(study, transitions=dataclasses.replace(
            study.transitions, table=table))
    table = with_finer_grid(evaluate_claims(study),
                            None if finer is None else evaluate_claims(finer),
                            PAPER.finer_factor)
    pipeline.table("table_claims", table, CLAIM_COLUMNS)
    pipeline.table("table_claim_values", claim_values(measure_quantities(pipeline.study())),
                   VALUE_COLUMNS)
    return table


def _monte_carlo(pipeline, setting):
    """Beyond the paper: walkers with noisy angles keep robust walking (820 J) and running
    (860 J) for 100 steps? Survival per start class, interval policy, Δα = 1°."""
    results = [monte_carlo(E, gait, PAPER.transition_delta, "interval", PAPER.monte_carlo_walkers,
                           100, seed=DEFAULT_SEED, grid=setting.grid, params=setting.params,
                           progress=True, cache_dir=setting.resources.cache_dir,
                           threads=setting.threads)
               for gait, E in PAPER.monte_carlo]
    pipeline.figure("fig_beyond_montecarlo_survival", survival_figure(results))
    rows = [{"gait": r.attrs["gait"], "energy": r.attrs["energy"], "start": str(name),
             "walkers": int(r["walkers"][i]), "survival_100_steps": float(r["survival_rate"][i])}
            for r in results for i, name in enumerate(r["start_class"].values)]
    pipeline.table("table_montecarlo_survival", pd.DataFrame(rows), SURVIVAL_COLUMNS)
    return results


def _retraction(pipeline, setting):
    """Beyond the paper: swing-leg retraction through the robustness machinery — robust areas,
    transition energy and self-stable symmetric running against the retraction rate, at the
    paper's energies and Δα = 1°, on this run's grid; and one retracted step."""
    result = sweep("retraction_rate", PAPER.retraction_rates, PAPER.energies,
                   PAPER.transition_delta, grid=setting.grid, params=setting.params,
                   cache_dir=setting.resources.cache_dir, threads=setting.threads,
                   progress=True, executor=setting.resources.executor,
                   scheduler=setting.resources.scheduler)
    pipeline.figure("fig_beyond_retraction", retraction_figure(result))
    pipeline.table("table_retraction_answers", retraction_answers(result), ANSWER_COLUMNS)
    pipeline.table("table_retraction", sweep_frame(result), sweep_columns("retraction_rate"))
    pipeline.dataset("table_retraction", result)
    E, r, vy, alpha = PAPER.retraction_step
    pipeline.figure("fig_beyond_retraction_step", retracted_step_figure({
        rate: simulate(E, r, vy, [alpha], dataclasses.replace(setting.params,
                                                              retraction_rate=rate))
        for rate in PAPER.retraction_rates}))
    return result


def _interval_refinement(pipeline, maps, regions, setting):
    """The largest admissible interval refined around the state that attains it."""
    table = refine_max_interval(maps, regions, setting.params, threads=setting.threads)
    pipeline.table("table_largest_interval_refinement", table, REFINEMENT_COLUMNS)
    return table


def _region_figures(pipeline, regions):
    pipeline.figure("fig_VxVblStbl_abc", robust_areas_figure(regions))
    pipeline.figure("fig_Viability3", viability_figure(regions, [780.0, 790.0, 800.0, 810.0]))
    pipeline.figure("fig_Viability4", viability_figure(regions, [820.0, 840.0, 860.0, 880.0]))
    names = [f"fraction_{kind}_{gait}" for kind in ("robust", "transition_to") for gait in Gait]
    areas = regions[names].to_dataframe().reset_index()[["energy", "delta_alpha", *names]]
    pipeline.table("table_region_areas", areas, _described_by(regions, areas.columns))
    return areas


def _gaits(pipeline, regions, setting):
    tables = symmetric_gaits_by_energy(regions, setting.params, grid=setting.grid,
                                       delta_alpha=PAPER.transition_delta,
                                       threads=setting.threads)
    pipeline.table("table_symmetric_gaits_840J", tables[PAPER.transition_energy], GAIT_COLUMNS)
    return tables


def _illustrated_steps(gaits, params) -> dict:
    """One step of the fastest symmetric robust walking and running at the transition energy
    (the section S illustration)."""
    E = PAPER.transition_energy
    table = gaits[E]
    robust = table[table.robust == True]  # noqa: E712
    steps = {}
    for gait in (Gait.WALK, Gait.RUN):
        rows = robust[robust.gait == gait]
        if len(rows):
            row = rows.loc[rows.froude.idxmax()]
            steps[f"{gait.noun} step at E = {E:g} J, α = {row.alpha:.1f}°"] = \
                simulate(E, float(row.r), 0.0, [float(row.alpha)], params)
    return steps


def _gait_figures(pipeline, regions, gaits, params):
    pipeline.figure("fig_VxVblStbl_d", froude_range_figure(robust_froude_range(regions, params),
                                                           gaits, PAPER.transition_delta))
    pipeline.figure("fig_SectionS", section_s_figure(_illustrated_steps(gaits, params)))
    shown = [800.0, 830.0, 840.0]
    pipeline.figure("fig_VxVblStbl_efg", region_plane_figure(
        regions, shown, PAPER.transition_delta,
        symmetric={E: gaits[E] for E in shown if E in gaits}, letters="efg"))


def _transitions(pipeline, maps, regions, gaits, setting) -> TransitionStudy:
    """The strategies' transitions, their tables and figures, and the lengths table."""
    E, delta = PAPER.transition_energy, PAPER.transition_delta
    pairs, lengths = _strategies_and_lengths(maps, setting.grid, setting.params,
                                             setting.threads)
    table = strategy_table(pairs, setting.grid.alpha_max)
    pipeline.table("table_StrategiesComp",
                   table.drop(columns=[c for c in table.columns if c.startswith("phase_")]),
                   STRATEGY_COLUMNS)
    pipeline.table("table_SummPhaseDiff", phase_table(table), PHASE_COLUMNS)
    panels = {(strategy, start): pair[k] for strategy, pair in pairs.items()
              for k, start in enumerate((Gait.WALK, Gait.RUN))}
    pipeline.figure("fig_GRFTransition", grf_transitions_figure(panels, setting.grid.alpha_max))
    hip, froude = pairs[PaperStrategy.CONSTANT_HIP], pairs[PaperStrategy.CONSTANT_FROUDE]
    pipeline.figure("fig_DFE", dfe_figure({"(a) constant hip excursion": hip[0],
                                           "(b) constant Froude number": froude[0]}))
    pipeline.figure("fig_angleW2R", angle_sequence_figure(
        {f"walk → run, {strategy}": pair[0] for strategy, pair in pairs.items()}))
    pipeline.figure("fig_angleR2W", angle_sequence_figure(
        {f"run → walk, {strategy}": pair[1] for strategy, pair in pairs.items()}))
    pipeline.figure("fig_TrnstionRegion_a", transition_regions_figure(
        regions, PAPER.transition_region_energies, delta,
        examples={f"walk → run, constant hip excursion (mechanism {hip[0].mechanism})":
                  hip[0].path(),
                  f"run → walk, constant hip excursion (mechanism {hip[1].mechanism})":
                  hip[1].path()},
        example_energy=E))
    arrows = {"constant hip excursion": hip[0], "constant Froude number": froude[0],
              "fitted to the experiment": pairs[PaperStrategy.FITTING_EXPERIMENT][0]}
    pipeline.figure("fig_TrnstionRegion_b", froude_hip_figure(
        gaits[E], E, arrows={name: (result.start, result.target)
                             for name, result in arrows.items()}))
    pipeline.table("table_transition_lengths",
                   lengths.assign(made=[", ".join(map(str, m)) for m in lengths.made]),
                   LENGTH_COLUMNS)
    return TransitionStudy(pairs, table, lengths)


def _strategies_and_lengths(maps, grid, params, threads):
    """The paper's strategies in both directions and the transition lengths at the transition
    energy and Δα on ``maps``, their plans sharing preparations
    (``transitions.shared_preparations``)."""
    E, delta = PAPER.transition_energy, PAPER.transition_delta
    inputs = {"params": params, "grid": grid, "maps": maps, "threads": threads}
    with shared_preparations():
        return (paper_transitions(E, delta, **inputs),
                paper_transition_lengths(E, delta, **inputs))


def _hopping(pipeline, maps, regions, setting):
    E, delta = PAPER.transition_energy, PAPER.transition_delta
    cycle = find_hopping(E, delta, params=setting.params, grid=setting.grid, maps=maps,
                         threads=setting.threads)
    pipeline.figure("fig_GRFHopping", hopping_figure(regions.sel(energy=E, delta_alpha=delta),
                                                     cycle))
    return cycle


def _phase_figures(pipeline, transitions: TransitionStudy):
    """The appendix C figures of the first strategy's walk→run transition, with the analysis
    (and so the phase change) of the phase-change table's central choice."""
    strategy, (first, _) = next(iter(transitions.pairs.items()))
    analysis = phase_analysis(first)
    title = f"{strategy}, walk → run"
    pipeline.figure("fig_TransPoint", transition_point_figure(analysis, title))
    pipeline.figure("fig_PhaseDiff", phase_difference_figure(analysis, title))


def _sensitivity(pipeline, setting):
    """Robust areas and the walk/run speed crossing under each touchdown rule (quick grid)."""
    grid = Grid.quick()
    rows = []
    for rule in TOUCHDOWN_RULES:
        variant = dataclasses.replace(setting.params, touchdown_rule=rule)
        regions = compute_regions(compute_maps(PAPER.energies, grid, variant,
                                               **setting.resources.maps),
                                  PAPER.transition_delta)
        crossing = transition_energy(symmetric_gaits_by_energy(regions, variant, grid=grid,
                                                               threads=setting.threads))
        for E in regions.energy.values:
            one = regions.sel(energy=E).isel(delta_alpha=0)
            rows.append({"touchdown_rule": rule, "energy": float(E),
                         **{f"robust_{gait}": 100 * float(one[f"fraction_robust_{gait}"])
                            for gait in Gait},
                         "transition_energy": crossing})
    table = pd.DataFrame(rows)
    pipeline.table("table_touchdown_rule_sensitivity", table, SENSITIVITY_COLUMNS)
    return table


SURVIVAL_COLUMNS = {
    "gait": ("text", "gait the walkers keep"), "energy": ("J", "total energy"),
    "start": ("text", "start class: robust (inside ρ), viable (in V outside ρ), outside V"),
    "walkers": ("1", "walkers of the class"),
    "survival_100_steps": ("1", "fraction still in the gait after 100 steps"),
}
"""Units and meaning of the columns of ``table_montecarlo_survival``."""
SENSITIVITY_COLUMNS = {
    "touchdown_rule": ("text", "swing-leg touchdown rule"), "energy": ("J", "total energy"),
    **{f"robust_{gait}": ("%", f"robust {gait} area, % of the feasible area of S at Δα = 1°")
       for gait in Gait},
    "transition_energy": ("J", "first energy where robust running covers walking's Froude "
                               "range, under this rule"),
}
"""Units and meaning of the columns of ``table_touchdown_rule_sensitivity``."""


def _described_by(dataset, names) -> Columns:
    """Units and meaning of the columns ``names`` from the attributes of the variables and
    coordinates of ``dataset`` they come from."""
    return {name: (dataset[name].attrs.get("units", "1"), dataset[name].attrs["long_name"])
            for name in names}


def source_commit() -> str:
    """The git commit of the package's sources (short hash, ``+`` when they have uncommitted
    changes), or ``unknown`` outside a git checkout: written into every report, so that a
    gallery or table copied from it says which code made it."""
    folder = Path(__file__).resolve().parent
    try:
        commit = subprocess.run(["git", "-C", str(folder), "rev-parse", "--short", "HEAD"],
                                capture_output=True, text=True, timeout=10, check=True)
        dirty = subprocess.run(["git", "-C", str(folder), "status", "--porcelain", "--", "."],
                               capture_output=True, text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return commit.stdout.strip() + ("+" if dirty.stdout.strip() else "")


def run_warnings(pipeline: Pipeline) -> list[str]:
    """What a reader of any reproduction's page must see first about its run: an interruption,
    failed stages."""
    lines = []
    if pipeline.interrupted:
        lines.append("Interrupted: only the stages listed below ran.")
    if pipeline.failed:
        lines.append(f"Stages failed: {', '.join(pipeline.failed)} (tracebacks in "
                     f"{pipeline.log.name}); what depends on them is missing.")
    return lines


def run_facts(commit: str, seconds: float) -> list[tuple[str, str]]:
    """The banner rows of any reproduction about its run: the code, the date, the wall time."""
    return [("slipgait", f"{__version__}, commit {commit} (at the run's start)"),
            ("run", time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())),
            ("wall time", f"{seconds / 60:.1f} min ({seconds:.0f} s)")]


def _banner(pipeline: Pipeline, quick: bool) -> list[str]:
    """Warnings a reader must see first: interruption, failed stages, a preview grid."""
    lines = run_warnings(pipeline)
    if quick:
        lines.append("Preview on the quick grid (Grid.quick()): every verdict below is a "
                     "preview; the paper grid gives the reproduction.")
    if any(stage["status"] == f"skipped: {BEYOND_SKIPPED}" for stage in pipeline.stages):
        lines.append("The studies beyond the paper (robustness by simulation, swing-leg "
                     "retraction) did not run: `slipgait reproduce --beyond` runs them "
                     "(on the paper grid the retraction alone computes 52 more maps).")
    return lines


def write_report(pipeline: Pipeline, setting: Setting, quick: bool, seconds: float,
                 label: str = "paper") -> Path:
    """The report page (``report_page.render_report``): banner, claims, figures and tables in
    the paper's order, the stages and every input; ``label`` names the model (a preset or
    ``custom``)."""
    grid, params = setting.grid, setting.params
    claims = pipeline.results.get(Stage.CLAIMS)
    if claims is None:
        claims = pd.DataFrame({"claim": ["(the claims stage gave no table)"]})
    banner = [("grid", f"{'Grid.quick() — a preview' if quick else 'Grid.paper()'}: "
                       f"{grid.n_r} × {grid.n_vy} states, α {grid.alpha_min:g}–"
                       f"{grid.alpha_max:g}° every {grid.alpha_step:g}°"),
              ("model", f"{params.describe()} "
                        f"({'custom' if label == 'custom' else f'preset {label!r}'})"),
              ("swing-leg law", params.describe_swing_law()),
              ("energies, Δα", f"{PAPER.energies} J; Δα ∈ "
                               f"{{{', '.join(f'{d:g}' for d in PAPER.deltas)}}}°"),
              *run_facts(setting.commit, seconds)]
    inputs = [("parameters", params.as_dict()), ("solver", SolverOptions().as_dict()),
              ("grid", dataclasses.asdict(grid))]
    return render_report(pipeline.out / "report.html", claims, pipeline.files, pipeline.stages,
                         banner, _banner(pipeline, quick), inputs,
                         pipeline.log.name if pipeline.log.exists() else None)

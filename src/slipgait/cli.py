"""Command-line interface (typer): parses options, calls the public API, writes files.

No computation here. Bad input ends with a one-line message on stderr and exit code 2.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import re
import sys
from pathlib import Path

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table
from rich.text import Text

from . import tables
from ._version import __version__
from .outputs import (NETCDF_SUFFIXES, TABLE_SUFFIXES, check_companion_file, check_output_file,
                      check_table_file, columns_path, figure_suffixes, figure_writer,
                      interrupts_raised, is_slipgait_figure, phase_figure_path,
                      table_csv_text, table_json_text, units_line, write_figure,
                      write_files_atomically, write_netcdf, write_table_csv)
from .codes import (CALIBRATION_PARAMETERS, PAPERS, POLICIES, STRATEGIES, Gait,
                    same_spelling)
from .params import PRESETS, SWEEP_PARAMETERS, SLIPParams, SolverOptions, parse_numbers

app = typer.Typer(
    name="slipgait",
    help="Bipedal spring-loaded inverted pendulum (SLIP): step maps, robust gaits and "
    "walk-run transitions. Angles are degrees from the horizontal; SI units elsewhere. "
    "An option named in the singular (--energy, --delta-alpha) takes one value, in the "
    "plural (--energies, --delta-alphas) a list; names of choices read '-' and '_' alike.",
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)
console = Console()
error_console = Console(stderr=True)

GRIDS = ("paper", "quick")
"""The grid presets of ``--grid``: ``Grid.paper()`` and ``Grid.quick()``."""
MEMBERSHIP_RULES = ("cell", "nearest")
"""The image membership rules of ``--rule`` (``gridsets.MembershipRule``)."""
STARTS = ("stratified", "uniform")
"""Where Monte Carlo walkers start (``montecarlo.monte_carlo``'s ``starts``)."""


def choice(default, *names: str, choices, help: str):
    """A ``typer.Option`` taking one of ``choices``: listed in the help, completed by the shell,
    '-' and '_' read alike (``grounded-run`` is ``grounded_run``); anything else is a usage
    error naming the choices."""
    choices = tuple(str(c) for c in choices)

    def parse(value):
        if value is None:
            return None
        name = same_spelling(str(value), choices)
        if name is None:
            raise typer.BadParameter(f"{value!r} is not one of {', '.join(choices)}.")
        return name

    return typer.Option(default, *names, parser=parse, metavar=f"[{'|'.join(choices)}]",
                        autocompletion=lambda incomplete: [c for c in choices
                                                           if c.startswith(incomplete)],
                        help=help)


def fail_cleanly(command):
    """Turn a ValueError/TypeError from the API, or an OSError from writing a file, into a
    one-line message (user text printed literally, never read as markup) and exit code 2; an
    interrupt (Ctrl-C, SIGTERM) into one line and exit code 130 (every file is written whole
    or not at all: ``outputs.write_files_atomically``)."""

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        interrupts = []
        try:
            with interrupts_raised(interrupts.append):
                result = command(*args, **kwargs)
        except KeyboardInterrupt:
            _say_interrupted()
        except Exception as err:
            if interrupts:  # the interrupt landed where it was swallowed, and broke the work
                _say_interrupted()
            if not isinstance(err, (ValueError, TypeError, OSError)):
                raise
            message = str(err) if not isinstance(err, OSError) or err.strerror is None else (
                f"{err.filename}: {err.strerror}" if err.filename else err.strerror)
            message = typed_names(message, command)
            error_console.print(Text("error: ", style="bold red") + Text(message),
                                highlight=False, soft_wrap=True)
            raise typer.Exit(code=2) from err
        if interrupts:  # swallowed where it landed, and the work ran on to its end
            _say_interrupted()
        return result

    return wrapper


def _say_interrupted() -> None:
    """End an interrupted command: one line, exit code 130 (nothing unraisable printed after:
    a compile cut short leaves llvmlite objects whose finalizers fail at exit, each printing
    "Exception ignored in … Traceback")."""
    error_console.print(Text("interrupted: ", style="bold red")
                        + Text("stopped; the files written before it are whole, none is "
                               "half-written"), highlight=False, soft_wrap=True)
    sys.unraisablehook = _quiet
    raise typer.Exit(code=130) from None


API_NAMES = {"E": "energy", "n_walkers": "walkers", "n_steps": "steps",
             "older_than_days": "older_than", "parameter": "param"}
"""Arguments of the Python API whose option has another name (``E`` is ``--energy``)."""


def typed_names(message: str, command) -> str:
    """``message`` with each backticked argument name of the Python API (`` `E` ``) replaced by
    the option of ``command`` (a command function of this module) that sets it
    (`` `--energy` ``), so that an error names what was typed; other names stay."""
    options = {}
    for name, parameter in inspect.signature(command).parameters.items():
        declared = [d for d in getattr(parameter.default, "param_decls", None) or ()
                    if d.startswith("--")]
        if hasattr(parameter.default, "param_decls"):  # a typer option: its long name
            options[name] = max(declared, key=len) if declared else f"--{name.replace('_', '-')}"

    def option(match: re.Match) -> str:
        name = API_NAMES.get(match[1], match[1])
        return f"`{options[name]}`" if name in options else match[0]

    return re.sub(r"`([A-Za-z_][A-Za-z_0-9]*)`", option, message)


def _quiet(unraisable) -> None:
    """An ``sys.unraisablehook`` that prints nothing (after an interrupt, see ``fail_cleanly``)."""


TABLE_FORMATS = ("table", "csv", "json")
"""How ``--format`` prints a command's tables: rich tables, CSV, or one JSON object per table."""
_FORMAT = {"value": "table"}
WIDEST_TABLE = 10_000
"""Widest table [characters] ``show`` lays out; a table is never squeezed below its natural
width, so no cell is cut to "…" in a narrow terminal or a pipe."""


def with_table_format(command):
    """Give ``command`` the ``--format`` option. With csv or json its tables are the only thing
    on stdout (messages go to stderr), so the output can be piped into other tools."""
    signature = inspect.signature(command)
    added = inspect.Parameter(
        "table_format", inspect.Parameter.KEYWORD_ONLY, annotation=str,
        default=choice("table", "--format", choices=TABLE_FORMATS,
                       help="How tables are printed: a table, CSV, or JSON (one object per "
                            "table: title, columns, rows)."))

    @functools.wraps(command)
    def wrapper(*args, table_format: str, **kwargs):
        previous = _FORMAT["value"], console.stderr
        _FORMAT["value"], console.stderr = table_format, table_format != "table"
        try:
            return command(*args, **kwargs)
        finally:
            _FORMAT["value"], console.stderr = previous

    wrapper.__signature__ = signature.replace(
        parameters=[*signature.parameters.values(), added])
    return wrapper


def show(table: tables.TextTable, data=None, main: bool = True) -> None:
    """Print ``table`` in the command's ``--format``: whole, never cut. ``data``, a (frame,
    columns) pair, is the table the command writes with ``--out``: csv and json then print it,
    the same numbers in the same units as the file (``outputs.table_csv_text``), while
    ``table`` is what the terminal shows. In csv, stdout holds the command's ``main`` table
    alone, so that one ``pandas.read_csv`` reads it: its title and units go to stderr as
    ``#`` lines, and a second table (``main=False``) goes there whole."""
    if _FORMAT["value"] == "csv":
        text = table.to_csv() if data is None else table_csv_text(*data)
        units = "" if data is None else f"# units: {units_line(*data)}\n"
        sys.stderr.write(f"# {table.title}\n{units}")
        (sys.stdout if main else sys.stderr).write(text)
        sys.stdout.flush()
        return
    if _FORMAT["value"] == "json":
        sys.stdout.write((table.to_json() if data is None else
                          table_json_text(*data, table.title)) + "\n")
        return
    rich_table = Table(title=escape(table.title))
    for column in table.columns:
        rich_table.add_column(escape(column), justify="left" if table.align_left else "right")
    for row in table.rows:
        rich_table.add_row(*(Text(cell) for cell in row))
    natural = console.measure(rich_table, options=console.options.update_width(WIDEST_TABLE))
    width = max(console.width, natural.maximum)
    wide = console if width == console.width else Console(
        width=width, file=console.file, force_terminal=console.is_terminal)
    wide.print(rich_table)


def _write_table(frame, out: Path, columns) -> None:
    """Write a command's table to ``out`` with its column descriptions beside it
    (``outputs.write_table_csv``) and say where both went."""
    write_table_csv(frame, out, columns)
    _say_written(f"table written to {out} (units: {columns_path(out)})")


def _say_written(message: str) -> None:
    """Print a message naming written files literally and unwrapped, so a path can be copied."""
    console.print(message, markup=False, highlight=False, soft_wrap=True)


def _save(dataset, out: Path | None, what: str, figure: Path | None, draw) -> None:
    """Write ``dataset`` to the netCDF file ``out`` and ``draw(dataset)`` to ``figure``, each
    when given, and say so."""
    if out is not None:
        write_netcdf(dataset, out, f"slipgait {what}")
        _say_written(f"{what} written to {out}")
    if figure is not None:
        write_figure(draw(dataset), figure)
        _say_written(f"figure written to {figure}")


def _file(path: Path | None, option: str, suffixes: tuple[str, ...] | None = None):
    """``path`` checked as an output file before the work starts (None passes through);
    figures by default."""
    if path is None:
        return None
    return check_output_file(path, option, suffixes or figure_suffixes())


def _version(value: bool) -> None:
    if value:
        console.print(f"slipgait {__version__}")
        raise typer.Exit()


@app.callback()
def main(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                      help="Show the version and exit.")) -> None:
    """Bipedal SLIP model of Martinez Salazar, Carbajal & Ivanenko."""
    for stream in (sys.stdout, sys.stderr):  # an ASCII terminal shows '?' for α, not a crash
        if callable(getattr(stream, "reconfigure", None)):
            stream.reconfigure(errors="replace")


THREADS = typer.Option(None, "--threads", min=1, help="Numba threads (default: all cores).")
"""The ``--threads`` option, the same on every command that computes maps."""
CACHE_DIR = typer.Option(None, "--cache-dir", help="Cache folder of the maps (default: "
                                                    "$SLIPGAIT_CACHE_DIR or the user cache "
                                                    "folder).")
"""The ``--cache-dir`` option, the same on every command that computes maps."""
PLANNING_ENERGY = typer.Option(840.0, "--energy", "-E", help="Total energy E [J].")
"""The ``--energy`` option of the commands that plan at one energy (``transition``, ``hop``,
``strategies``): the paper's 840 J by default."""
DELTA_ALPHA = typer.Option(1.0, "--delta-alpha", "-d",
                           help="Smallest admissible angle interval [deg].")
"""The ``--delta-alpha`` option of the commands that take one Δα, 1° by default."""
DASK = typer.Option(False, "--dask", help="Compute the return maps with Dask: on the workers "
                                          "of --scheduler, else on a LocalCluster of one "
                                          "worker per core here (its dashboard's link "
                                          "printed).")
"""The ``--dask`` option, the same on every command that can send its maps to Dask."""
SCHEDULER = typer.Option(None, "--scheduler", metavar="ADDRESS",
                         help="Dask scheduler address (tcp://host:port): compute the return "
                              "maps on its workers (--dask implied). Default: here.")
"""The ``--scheduler`` option, the same on every command that can send its maps to Dask."""

MODEL = None
"""Marks the ``params`` argument of a command: ``with_model_options`` replaces it by the model
options --m, --k, --r0, --g, --touchdown-rule and --retraction-rate and passes the
``SLIPParams`` they make."""
SOLVER_OPTIONS = {"rtol": "Relative tolerance of the integrator (maps computed with other "
                          "tolerances are cached apart).",
                  "atol": "Absolute tolerance of the integrator [m, m/s]."}
"""The solver options every model command takes with the model (``SolverOptions``)."""
SOLVER = None
"""Marks the ``options`` argument of a command: ``with_model_options`` replaces it by --rtol
and --atol and passes the ``SolverOptions`` they make."""
MODEL_OPTIONS = {spec.name: spec.metadata for spec in dataclasses.fields(SLIPParams)}
"""The model's options, one per field of ``SLIPParams`` (``--m``, ``--touchdown-rule``,
``--leg-damping`` ...), with the help and choices its metadata gives (``params.parameter``)."""


def with_model_options(command):
    """Give ``command`` the model options, one definition for every command: ``--preset`` and
    changes to it (``--m``, ``--k``, ...); the command itself receives ``params``, the
    ``SLIPParams`` they make."""
    return _model_options(command, changes=False)


def with_model_changes(command):
    """Give ``command`` the model options as changes to a preset it chooses itself: each
    defaults to unset, and the command receives ``params`` as the dict of the options given
    (empty if none)."""
    return _model_options(command, changes=True)


def _model_options(command, changes: bool):
    """``command`` with its ``params`` argument replaced by the options of MODEL_OPTIONS (and,
    unless ``changes``, ``--preset``): as a ``SLIPParams``, or with ``changes`` as the dict
    of the options given."""
    defaults = SLIPParams()
    signature = inspect.signature(command)
    kept = [p for p in signature.parameters.values() if p.name != "params"]
    added = []
    for name, meta in MODEL_OPTIONS.items():
        value = getattr(defaults, name)
        shown = "unset" if value is None else f"{value:g}" if isinstance(value, float) else value
        help_text = f"{meta['help']} Default: the preset's ({shown} in 'paper')."
        option = (choice(None, f"--{name.replace('_', '-')}", choices=meta["choices"],
                         help=help_text)
                  if meta["choices"] else typer.Option(None, help=help_text))
        added.append(inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=option,
                                       annotation=(str if meta["choices"] else float) | None))
    solver = not changes and "options" in signature.parameters
    if solver:
        kept = [p for p in kept if p.name != "options"]
        defaults_solver = SolverOptions()
        for name, text in SOLVER_OPTIONS.items():
            added.append(inspect.Parameter(
                name, inspect.Parameter.KEYWORD_ONLY, annotation=float,
                default=typer.Option(getattr(defaults_solver, name), f"--{name}", help=text)))
    if not changes:
        added.insert(0, inspect.Parameter(
            "preset", inspect.Parameter.KEYWORD_ONLY, annotation=str,
            default=choice("paper", "--preset", choices=PRESETS,
                           help="Model parameters: 'paper' (80 kg, 20 kN/m, 1 m) or "
                                "'paper-calibrated' (the calibrated leg stiffness); the "
                                "options below change single values of it.")))

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        fields = {name: value for name in MODEL_OPTIONS
                  if (value := kwargs.pop(name)) is not None}
        if changes:
            return command(*args, params=fields, **kwargs)
        base = SLIPParams.preset(kwargs.pop("preset"))
        if solver:
            kwargs["options"] = SolverOptions(**{name: kwargs.pop(name)
                                                 for name in SOLVER_OPTIONS})
        return command(*args, params=dataclasses.replace(base, **fields), **kwargs)

    wrapper.__signature__ = signature.replace(parameters=kept + added)
    return wrapper


def parse_angles(text: str, steps: int | None) -> list[float]:
    """Angles from ``"69"`` or ``"69,70,71"`` [deg]; a single angle is repeated ``steps`` times."""
    from .step import MAX_SIMULATED_STEPS

    if steps is not None and steps > MAX_SIMULATED_STEPS:
        raise ValueError(f"`--steps` must be at most {MAX_SIMULATED_STEPS}, got {steps}.")
    angles = list(parse_numbers(text, "--alpha", "deg"))
    if len(angles) == 1:
        return angles * (steps or 1)
    if steps is not None and steps != len(angles):
        raise ValueError(f"`--steps` is {steps} but `--alpha` lists {len(angles)} angles.")
    return angles


@app.command()
@fail_cleanly
@with_table_format
@with_model_options
def simulate(
    energy: float = typer.Option(..., "--energy", "-E", help="Total energy E [J]."),
    r: float = typer.Option(..., "--r", help="Leg length (body height) on S [m]."),
    vy: float = typer.Option(0.0, "--vy", help="Vertical speed on S [m/s]."),
    alpha: str = typer.Option(..., "--alpha", "-a",
                              help="Angle of attack from the horizontal [deg], in [0.01, 90]: one "
                                   "value for every step, or one per step, comma-separated."),
    steps: int = typer.Option(None, "--steps", "-n", min=1,
                              help="Number of steps (default: one per angle given)."),
    out: Path = typer.Option(None, "--out", "-o",
                             help="Write the trajectory: .csv for a table, .nc for netCDF."),
    figure: Path = typer.Option(None, "--figure", "-f",
                                help="Write a figure (body path, vertical GRF per leg, phases "
                                     "shaded); the suffix picks the format (.png, .pdf, .svg)."),
    dt: float = typer.Option(None, "--dt",
                             help="Sample the trajectory every dt seconds (1e-5 to 1) from the "
                                  "integrator's dense output; default: at its own steps."),
    params: SLIPParams = MODEL,
    options: SolverOptions = SOLVER,
) -> None:
    """Simulate steps from a state on the section S and print one row per step."""
    from .step import simulate as run
    from .trajectory import csv_paths, is_trajectory_csv

    out = _file(out, "--out", TABLE_SUFFIXES + NETCDF_SUFFIXES)
    if out is not None and out.suffix.lower() == ".csv":
        for companion in csv_paths(out)[1:]:
            check_companion_file(companion, "--out", out, is_trajectory_csv)
    figure = _file(figure, "--figure")
    angles = parse_angles(alpha, steps)
    traj = run(energy, r, vy, angles, params, options, dt=dt)
    show(tables.steps_table(traj.steps, energy))
    _say_why_it_stopped(traj, len(angles))
    if out is not None:
        if out.suffix.lower() == ".csv":
            _say_written("trajectory written to " + ", ".join(map(str, traj.to_csv(out))))
        else:
            traj.to_netcdf(out)
            _say_written(f"trajectory written to {out}")
    if figure is not None:
        save_trajectory_figure(traj, figure)


@app.command()
@fail_cleanly
@with_model_options
def animate(
    energy: float = typer.Option(None, "--energy", "-E", help="Total energy E [J]."),
    out: Path = typer.Option(..., "--out", "-o",
                             help="The animation: .gif (pillow) or .mp4 (needs ffmpeg)."),
    trajectory: Path = typer.Option(None, "--trajectory", "-t",
                                    help="Film a trajectory saved by `simulate --out traj.nc` "
                                         "(instead of -E and a state or a gait)."),
    gait: str = choice(None, "--gait", choices=tuple(Gait),
                       help="Animate the fastest symmetric gait of this kind at E (instead of "
                            "--r and --alpha)."),
    r: float = typer.Option(None, "--r", help="Leg length (body height) on S [m]."),
    vy: float = typer.Option(0.0, "--vy", help="Vertical speed on S [m/s]."),
    alpha: str = typer.Option(None, "--alpha", "-a",
                              help="Angle of attack [deg]: one for every step, or one per "
                                   "step, comma-separated."),
    steps: int = typer.Option(None, "--steps", "-n", min=1,
                              help="Number of steps (default: one per angle, 4 for --gait)."),
    fps: float = typer.Option(25.0, "--fps", help="Frames per second of the film, 1 to 60."),
    speed: float = typer.Option(0.5, "--speed",
                                help="Film time over model time, 0.05 to 5 (0.5: half speed)."),
    params: SLIPParams = MODEL,
    options: SolverOptions = SOLVER,
) -> None:
    """Animate steps from a state on S, a symmetric gait or a saved trajectory: the body, the
    legs on the ground and the swing leg at its angle of attack."""
    from .figures.animation import (check_animation_writer, check_film, trajectory_animation,
                                    write_animation)
    from .trajectory import Trajectory

    out = _file(out, "--out", (".gif", ".mp4"))
    check_animation_writer(out)
    check_film(fps, speed)
    if trajectory is not None:
        if any(value is not None for value in (energy, gait, r, alpha, steps)):
            raise ValueError("give either `--trajectory` (its energy and model are the file's) "
                             "or `-E` with a state or a gait, not both.")
        traj = Trajectory.from_netcdf(trajectory)
    else:
        traj = _simulated_for_film(energy, gait, r, vy, alpha, steps, speed / fps, params,
                                   options)
    write_animation(trajectory_animation(traj, fps, speed), out, fps)
    _say_written(f"animation of {len(traj.steps)} steps ({traj.t[-1]:.2f} s) written to {out}")


def _simulated_for_film(energy, gait, r, vy, alpha, steps, frame_interval, params, options):
    """The trajectory ``animate`` films without ``--trajectory``: from ``--r``, ``--vy`` and
    ``--alpha``, or the fastest symmetric ``--gait`` at E, sampled at least every frame
    (``frame_interval`` [s] of model time)."""
    from .step import simulate as run

    if energy is None:
        raise ValueError("give `-E` (the energy) with `--r` and `--alpha` or `--gait`, or "
                         "`--trajectory`.")
    if gait is not None:
        if r is not None or alpha is not None:
            raise ValueError("give either `--gait` or `--r` and `--alpha`, not both.")
        r, alpha = _fastest_symmetric(energy, gait, params, options)
        steps = steps or 4
    elif r is None or alpha is None:
        raise ValueError("give `--r` and `--alpha` (a state and its angles), or `--gait`.")
    return run(energy, r, vy, parse_angles(alpha, steps), params, options,
               dt=min(frame_interval, 0.01))


def _fastest_symmetric(energy, gait, params, options) -> tuple[float, str]:
    """(r [m], angle as text [deg]) of the fastest symmetric gait of kind ``gait`` at E."""
    from .gaits import symmetric_gaits

    table = symmetric_gaits(energy, gait, params, options)
    if table.empty:
        raise ValueError(f"no symmetric {gait} gait at E = {energy:g} J.")
    row = table.loc[table.froude.idxmax()]
    console.print(f"fastest symmetric {gait}: r = {row.r:.4f} m, alpha = {row.alpha:.3f} deg, "
                  f"Froude {row.froude:.3f}")
    return float(row.r), repr(float(row.alpha))


@app.command()
@fail_cleanly
@with_table_format
@with_model_options
def maps(
    energies: str = typer.Option("780:900:10", "--energies", "-E",
                                 help="Energies [J]: 'start:stop:step' (inclusive) or a "
                                      "comma-separated list."),
    grid: str = choice("paper", "--grid", choices=GRIDS,
                             help="State/angle grid: 'paper' (121 x 121 states, alpha 45-90 "
                                  "deg every 0.1 deg) or 'quick' (31 x 31, every 0.5 deg)."),
    out: Path = typer.Option(None, "--out", "-o", help="Also write the maps to this .zarr store."),
    scheduler: str = SCHEDULER,
    dask: bool = DASK,
    threads: int = THREADS,
    cache_dir: Path = CACHE_DIR,
    params: SLIPParams = MODEL,
    options: SolverOptions = SOLVER,
) -> None:
    """Compute (or load from the cache) return maps and print the outcome fractions."""
    from .maps import check_maps_target, compute_maps, outcome_fractions, write_maps

    if out is not None:
        check_maps_target(out, "--out")
    ds = compute_maps(energies, _grid(grid), params, options, cache_dir=cache_dir, threads=threads,
                      progress=True, executor=_executor(dask), scheduler=scheduler)
    show(tables.fractions_table(outcome_fractions(ds)))
    if out is not None:
        _say_written(f"maps written to {write_maps(ds, out)}")


@app.command()
@fail_cleanly
@with_table_format
@with_model_options
def regions(
    energies: str = typer.Option("780:900:10", "--energies", "-E",
                                 help="Energies [J]: 'start:stop:step' (inclusive) or a "
                                      "comma-separated list."),
    delta_alphas: str = typer.Option("0.5,1,2", "--delta-alphas", "-d",
                                     help="Smallest admissible angle intervals [deg]: a "
                                          "comma-separated list or 'start:stop:step'."),
    grid: str = choice("paper", "--grid", choices=GRIDS,
                       help="State/angle grid: 'paper' or 'quick'."),
    rule: str = choice("cell", "--rule", choices=MEMBERSHIP_RULES,
                             help="Image membership: 'cell' (all four corners of its grid cell "
                                  "in the set) or 'nearest' (nearest grid point)."),
    out: Path = typer.Option(None, "--out", "-o", help="Write the regions to a .nc file."),
    figure: Path = typer.Option(None, "--figure", "-f",
                                help="Write the robust-region figure (areas vs energy per "
                                     "delta alpha); the suffix picks the format."),
    scheduler: str = SCHEDULER,
    dask: bool = DASK,
    threads: int = THREADS,
    cache_dir: Path = CACHE_DIR,
    params: SLIPParams = MODEL,
    options: SolverOptions = SOLVER,
) -> None:
    """Viable, robust and transition regions; prints their areas as % of the feasible S."""
    from .maps import compute_maps
    from .regions import compute_regions

    deltas = parse_numbers(delta_alphas, "--delta-alphas", "deg")
    out = _file(out, "--out", NETCDF_SUFFIXES)
    figure = _file(figure, "--figure")
    maps_ds = compute_maps(energies, _grid_for(grid, deltas), params, options, cache_dir=cache_dir,
                           threads=threads, progress=True, executor=_executor(dask),
                           scheduler=scheduler)
    reg = compute_regions(maps_ds, deltas, rule=rule)
    show(tables.areas_table(reg))
    from .figures.robust_areas import robust_areas_figure

    _save(reg, out, "regions", figure, robust_areas_figure)


@app.command()
@fail_cleanly
@with_model_options
def plane(
    energies: str = typer.Option("800,830,840", "--energies", "-E",
                                 help="Energies [J], one panel each: 'start:stop:step' "
                                      "(inclusive) or a comma-separated list (at most 6)."),
    delta_alpha: float = DELTA_ALPHA,
    figure: Path = typer.Option(Path("regions_plane.png"), "--figure", "-f",
                                help="Figure file; the suffix picks the format."),
    out: Path = typer.Option(None, "--out", "-o", help="Also write the regions drawn to a .nc "
                                                       "file."),
    grid: str = choice("paper", "--grid", choices=GRIDS,
                       help="State/angle grid: 'paper' or 'quick'."),
    rule: str = choice("cell", "--rule", choices=MEMBERSHIP_RULES,
                       help="Image membership: 'cell' or 'nearest'."),
    threads: int = THREADS,
    cache_dir: Path = CACHE_DIR,
    params: SLIPParams = MODEL,
    options: SolverOptions = SOLVER,
) -> None:
    """Draw robust and transition regions in the (r, v_y) plane of S at chosen energies, with
    the boundary of S, its apex and the symmetric gaits (paper fig. VxVblStbl e-g)."""
    from .figures.region_plane import region_plane_figure
    from .gaits import symmetric_gaits
    from .maps import compute_maps, parse_energies
    from .regions import compute_regions

    figure = _file(figure, "--figure")
    out = _file(out, "--out", NETCDF_SUFFIXES)
    values = [float(E) for E in parse_energies(energies)]
    if len(values) > MAX_PLANE_PANELS:
        raise ValueError(f"`--energies` gives {len(values)} panels; at most "
                         f"{MAX_PLANE_PANELS} fit one figure.")
    the_grid = _grid_for(grid, delta_alpha)
    maps_ds = compute_maps(values, the_grid, params, options, cache_dir=cache_dir, threads=threads,
                           progress=True)
    regions_ds = compute_regions(maps_ds, [delta_alpha], rule=rule)
    symmetric = {E: symmetric_gaits(E, "all", params, options, grid=the_grid,
                                    regions=regions_ds.sel(energy=[E]))
                 for E in values}
    _save(regions_ds, out, "regions", figure,
          lambda ds: region_plane_figure(ds, values, delta_alpha, symmetric=symmetric))


MAX_PLANE_PANELS = 6
"""Most energies (panels) of one ``plane`` figure."""


@app.command()
@fail_cleanly
@with_table_format
@with_model_options
def gaits(
    energy: float = typer.Option(..., "--energy", "-E", help="Total energy E [J]."),
    gait: str = choice("all", "--gait", choices=[*Gait, "all"],
                             help="Which symmetric gaits: walk, run, grounded_run or all."),
    delta_alpha: float = typer.Option(None, "--delta-alpha", "-d",
                                      help="Mark which gaits are robust for this smallest "
                                           "admissible interval [deg] (computes the maps at "
                                           "this energy, cached)."),
    grid: str = choice("paper", "--grid", choices=GRIDS,
                             help="Angle grid of the scan and of the robust flag: 'paper' or "
                                  "'quick'."),
    out: Path = typer.Option(None, "--out", "-o", "--csv",
                             help="Write the table to this CSV file (--csv: the old name)."),
    figure: Path = typer.Option(None, "--figure", "-f",
                                help="Write Froude number vs hip excursion of the gaits."),
    threads: int = THREADS,
    cache_dir: Path = CACHE_DIR,
    params: SLIPParams = MODEL,
    options: SolverOptions = SOLVER,
) -> None:
    """Symmetric gaits on the v_y = 0 line of S: angle, speed, Froude, hip excursion, duty
    factor, step length, period, stability multipliers, robustness."""
    from .gaits import COLUMNS as GAIT_COLUMNS
    from .gaits import symmetric_gaits

    out = None if out is None else check_table_file(out, "--out")
    figure = _file(figure, "--figure")
    the_grid = _grid(grid) if delta_alpha is None else _grid_for(grid, delta_alpha)
    table = symmetric_gaits(energy, gait, params, options, grid=the_grid, delta_alpha=delta_alpha,
                            cache_dir=cache_dir, threads=threads, progress=True)
    show(tables.gaits_table(table, energy), (table, GAIT_COLUMNS))
    if out is not None:
        _write_table(table, out, GAIT_COLUMNS)
    if figure is not None:
        from .figures.froude_hip import froude_hip_figure

        write_figure(froude_hip_figure(table, energy, robust_only=delta_alpha is not None),
                     figure)
        _say_written(f"figure written to {figure}")


@app.command()
@fail_cleanly
@with_table_format
def analyze(
    recording: Path = typer.Argument(None, help="CSV with a time column [s] and hip height [m] "
                                                 "and/or limb angle from the vertical [deg]."),
    sample: bool = typer.Option(False, "--sample", help="Analyze the sample recording shipped "
                                                        "with slipgait (a simulated walk → run "
                                                        "transition with noise)."),
    time_column: str = typer.Option("time", "--time-column", help="Name of the time column."),
    hip_column: str = typer.Option(None, "--hip-column",
                                   help="Name of the hip-height column (default: hip_height)."),
    angle_column: str = typer.Option(None, "--angle-column",
                                     help="Name of the limb-angle column (default: limb_angle)."),
    guard: float = typer.Option(0.5, "--guard", help="Half-width of the window around the "
                                                     "transition left out of the fits [s]."),
    figure: Path = typer.Option(None, "--figure", "-f",
                                help="Write the transition-point figure here, and the phase fits "
                                     "beside it (suffix _phase)."),
) -> None:
    """Phase change of the hip oscillation across a transition, and touchdown angles."""
    from .analysis import analyze_phase, detect_touchdowns, load_recording
    from .samples import sample_recording

    if (recording is None) == (not sample):
        raise ValueError("Give a recording (a CSV file) or --sample, not both or neither.")
    recording = sample_recording() if sample else recording
    figure = _file(figure, "--figure")
    second = None if figure is None else check_companion_file(
        phase_figure_path(figure), "--figure", figure, is_slipgait_figure)
    rec = load_recording(recording, time_column, hip_column, angle_column)
    if rec.hip_height is not None:
        result = analyze_phase(rec, guard_s=guard)
        if _FORMAT["value"] != "table":  # the command's main result, as data on stdout
            show(tables.phase_result_table(result))
        elif result.finding == "transition":
            console.print(f"transition at t = {result.transition_time:.3f} s; phase change "
                          f"{result.phase_change_deg:+.1f} deg (in (-180, 180]): "
                          f"{escape(result.reason)}")
        else:
            console.print(f"no transition found ({result.finding}): {escape(result.reason)}")
        if figure is not None:
            from .figures.phase_difference import phase_difference_figure
            from .figures.transition_point import transition_point_figure

            write_files_atomically({
                figure: figure_writer(transition_point_figure(result), figure),
                second: figure_writer(phase_difference_figure(result), second)})
            _say_written(f"figures written to {figure} and {second}")
    if rec.limb_angle is not None:
        show(tables.touchdowns_table(detect_touchdowns(rec)), main=rec.hip_height is None)


@app.command()
@fail_cleanly
@with_table_format
@with_model_options
def transition(
    energy: float = PLANNING_ENERGY,
    delta_alpha: float = typer.Option(1.0, "--delta-alpha", "-d",
                                      help="Smallest admissible angle interval of every step "
                                           "[deg]."),
    start: str = choice(Gait.WALK, "--from", choices=(Gait.WALK, Gait.RUN), help="Start gait."),
    strategy: str = choice("froude", "--strategy", choices=STRATEGIES,
                                 help="Pairing of start and target gaits: froude (same Froude "
                                      "number), hip (same hip excursion) or hip-ratio."),
    ratio: float = typer.Option(None, "--ratio",
                                help="Target / start hip excursion, for --strategy hip-ratio."),
    grid: str = choice("paper", "--grid", choices=GRIDS,
                       help="Grid of the plan: 'paper' or 'quick'."),
    out: Path = typer.Option(None, "--out", "-o", "--csv",
                             help="Write the table of steps to this CSV file (--csv: the old "
                                  "name)."),
    figure: Path = typer.Option(None, "--figure", "-f",
                                help="Write the body path and vertical GRF per leg."),
    threads: int = THREADS,
    cache_dir: Path = CACHE_DIR,
    params: SLIPParams = MODEL,
    options: SolverOptions = SOLVER,
) -> None:
    """Plan and execute a walk-run transition between symmetric robust gaits."""
    from .transitions import STEP_COLUMNS, plan_transition

    out = None if out is None else check_table_file(out, "--out")
    figure = _file(figure, "--figure")
    result = plan_transition(energy, delta_alpha, start, strategy, ratio, params=params,
                             options=options,
                             grid=_grid_for(grid, delta_alpha), cache_dir=cache_dir,
                             threads=threads, progress=True)
    for name, gait in (("start", result.start), ("target", result.target)):
        console.print(f"{name}: symmetric {gait.gait}, r = {gait.r:.4f} m, alpha = "
                      f"{gait.alpha:.3f} deg, Froude {gait.froude:.3f}, hip excursion "
                      f"{100 * gait.hip_amplitude:.2f} cm (amplitude), duty factor "
                      f"{gait.duty_factor:.3f}")
    console.print(f"mechanism {result.mechanism}, {len(result.steps)} steps")
    show(tables.transition_table(result, energy, delta_alpha), (result.steps, STEP_COLUMNS))
    _write_plan(result.steps, result.trajectory, out, figure, STEP_COLUMNS)


@app.command()
@fail_cleanly
@with_table_format
@with_model_options
def hop(
    energy: float = PLANNING_ENERGY,
    delta_alpha: float = DELTA_ALPHA,
    grid: str = choice("paper", "--grid", choices=GRIDS, help="Grid: 'paper' or 'quick'."),
    out: Path = typer.Option(None, "--out", "-o", help="Write the cycle's table to this CSV "
                                                       "file."),
    figure: Path = typer.Option(None, "--figure", "-f",
                                help="Write the body path and vertical GRF per leg of two "
                                     "cycles."),
    threads: int = THREADS,
    cache_dir: Path = CACHE_DIR,
    params: SLIPParams = MODEL,
    options: SolverOptions = SOLVER,
) -> None:
    """Find a robust hopping cycle: a walking step then a running step back to the start."""
    from .transitions import HOP_COLUMNS, find_hopping

    out = None if out is None else check_table_file(out, "--out")
    figure = _file(figure, "--figure")
    cycle = find_hopping(energy, delta_alpha, params, options, grid=_grid_for(grid, delta_alpha),
                         cache_dir=cache_dir, threads=threads, progress=True)
    show(tables.hop_table(cycle, energy, delta_alpha), (cycle.steps, HOP_COLUMNS))
    _write_plan(cycle.steps, cycle.trajectory, out, figure, HOP_COLUMNS)


def _write_plan(steps, trajectory, out, figure, columns) -> None:
    """Write a plan's table of ``steps`` (described by ``columns``) to ``out`` and the figure of
    its ``trajectory`` to ``figure``, each when asked for (not None)."""
    if out is not None:
        _write_table(steps, out, columns)
    if figure is not None:
        save_trajectory_figure(trajectory, figure)


@app.command()
@fail_cleanly
@with_table_format
@with_model_options
def strategies(
    energy: float = PLANNING_ENERGY,
    delta_alpha: float = DELTA_ALPHA,
    grid: str = choice("paper", "--grid", choices=GRIDS, help="Grid: 'paper' or 'quick'."),
    out: Path = typer.Option(None, "--out", "-o", "--csv",
                             help="Write the comparison table to this CSV file (--csv: the old "
                                  "name)."),
    threads: int = THREADS,
    cache_dir: Path = CACHE_DIR,
    params: SLIPParams = MODEL,
    options: SolverOptions = SOLVER,
) -> None:
    """The paper's strategy comparison and phase-change tables from simulated transitions."""
    from .comparison import (PHASE_COLUMNS, STRATEGY_COLUMNS, paper_transitions, phase_table,
                             strategy_table)
    from .maps import compute_maps

    out = None if out is None else check_table_file(out, "--out")
    the_grid = _grid_for(grid, delta_alpha)
    maps = compute_maps([energy], the_grid, params, options, cache_dir=cache_dir, threads=threads,
                        progress=True)
    pairs = paper_transitions(energy, delta_alpha, params=params, options=options,
                              grid=the_grid, maps=maps, threads=threads)
    table = strategy_table(pairs, the_grid.alpha_max)
    phases = phase_table(table)
    show(tables.strategies_table(table, energy), (table, STRATEGY_COLUMNS))
    show(tables.phase_changes_table(phases), (phases, PHASE_COLUMNS), main=False)
    if out is not None:
        _write_table(table, out, STRATEGY_COLUMNS)


@app.command()
@fail_cleanly
@with_table_format
@with_model_options
def sweep(
    param: str = choice(..., "--param", "-p", choices=SWEEP_PARAMETERS,
                        help="Parameter to sweep: " + ", ".join(
                            f"{name} ({words} [{unit}])"
                            for name, (words, unit) in SWEEP_PARAMETERS.items()) + "."),
    values: str = typer.Option(..., "--values", "-v",
                               help="Its values: 'start:stop:step' (inclusive) or a "
                                    "comma-separated list, e.g. 10000:40000:5000."),
    energies: str = typer.Option("780:900:10", "--energies", "-E",
                                 help="Energies [J] at each value (scaled by m*g*r0 relative "
                                      "to the paper preset unless --no-scale-energies)."),
    scale_energies: bool = typer.Option(True, "--scale-energies/--no-scale-energies",
                                        help="Keep E/(m g r0) as for the paper preset."),
    delta_alpha: float = DELTA_ALPHA,
    grid: str = choice("quick", "--grid", choices=GRIDS,
                       help="Grid of the maps: 'quick' (default for "
                                                     "sweeps) or 'paper'."),
    scheduler: str = SCHEDULER,
    dask: bool = DASK,
    out: Path = typer.Option(None, "--out", "-o", help="Write the sweep to a .nc file."),
    figure: Path = typer.Option(None, "--figure", "-f",
                                help="Write the sweep figure (suffix picks the format)."),
    yes: bool = typer.Option(False, "--yes", "-y",
                             help="Start a sweep of more than 300 maps without asking."),
    threads: int = THREADS,
    cache_dir: Path = CACHE_DIR,
    params: SLIPParams = MODEL,
    options: SolverOptions = SOLVER,
) -> None:
    """Sweep stiffness, mass, leg length, swing-leg retraction or energy: transition energy,
    robust areas, Froude range, self-stable angles at each value."""
    from .maps import duration_span
    from .sweeps import MAPS_WITHOUT_ASKING, sweep_cost
    from .sweeps import sweep as run

    out = _file(out, "--out", NETCDF_SUFFIXES)
    figure = _file(figure, "--figure")
    the_grid = _grid_for(grid, delta_alpha)
    maps, low, high = sweep_cost(param, values, energies, the_grid, params, scale_energies,
                                 threads)
    if maps > MAPS_WITHOUT_ASKING and not yes:
        raise ValueError(f"This sweep computes {maps:,} return maps on {grid} grid: about "
                         f"{duration_span(low, high)} here where none is cached. Give --yes "
                         "to start it, or fewer values or energies.")
    result = run(param, values, energies, delta_alpha, the_grid, params,
                 options, scale_energies=scale_energies,
                 executor=_executor(dask), scheduler=scheduler,
                 cache_dir=cache_dir, threads=threads, progress=True)
    show(tables.sweep_table(result))
    from .figures.sweep import sweep_figure

    _save(result, out, "sweep", figure, sweep_figure)


@app.command()
@fail_cleanly
@with_table_format
@with_model_options
def calibrate(
    values: str = typer.Option("10000:40000:2500", "--values", "-v",
                               help="Values of the parameter: 'start:stop:step' (inclusive) or "
                                    "a comma-separated list [N/m for k]."),
    param: str = choice("k", "--param", "-p", choices=CALIBRATION_PARAMETERS,
                        help="Parameter to calibrate: k [N/m]."),
    grid: str = choice("quick", "--grid", choices=GRIDS,
                       help="Grid of the maps: 'quick' (a screening, "
                                                     "the default) or 'paper'."),
    out: Path = typer.Option(None, "--out", "-o", help="Write the calibration to a .nc file."),
    figure: Path = typer.Option(None, "--figure", "-f",
                                help="Write the misfit of each claim against the parameter."),
    scheduler: str = SCHEDULER,
    dask: bool = DASK,
    threads: int = THREADS,
    cache_dir: Path = CACHE_DIR,
    params: SLIPParams = MODEL,
    options: SolverOptions = SOLVER,
) -> None:
    """Which value of an unstated parameter reproduces the paper? Fit the training claims,
    validate on the held-out ones, print every claim at the best value and at the default."""
    from .calibration import calibrate as run
    from .study import Resources

    out = _file(out, "--out", NETCDF_SUFFIXES)
    figure = _file(figure, "--figure")
    resources = Resources(cache_dir, threads, executor=_executor(dask), scheduler=scheduler)
    result = run(values, param, _grid(grid), params, progress=True, resources=resources,
                 options=options)
    show(tables.calibration_table(result))
    from .figures.calibration import calibration_figure

    _save(result, out, "calibration", figure, calibration_figure)


@app.command()
@fail_cleanly
@with_table_format
@with_model_options
def montecarlo(
    energy: str = typer.Option("820", "--energies", "-E",
                               help="Total energies [J]: one, 'start:stop:step' or a "
                                    "comma-separated list (as --energies of maps and regions)."),
    gait: str = choice(Gait.WALK, "--gait", choices=Gait, help="Gait to keep."),
    delta_alpha: float = typer.Option(1.0, "--delta-alpha", "-d",
                                      help="Width of the angle intervals [deg]."),
    policy: str = choice("interval", "--policy", choices=POLICIES,
                               help="'interval': alpha uniform in an admissible interval of "
                                    "the region data; 'symmetric': uniform in alpha* +- "
                                    "delta/2 of the nearest symmetric gait."),
    walkers: int = typer.Option(1000, "--walkers", min=1, help="Number of walkers (at most "
                                                               "10 000 000)."),
    steps: int = typer.Option(100, "--steps", min=1, help="Steps each walker is asked to take "
                                                          "(at most 100 000)."),
    seed: int = typer.Option(1, "--seed", min=0,  # montecarlo.DEFAULT_SEED (no import at start)
                             help="Seed: the same seed, the same result."),
    starts: str = choice("stratified", "--starts", choices=STARTS,
                               help="'stratified' (a third of the walkers inside rho, in V "
                                    "minus rho, outside V) or 'uniform' over S."),
    grid: str = choice("paper", "--grid", choices=GRIDS,
                       help="Grid of maps and regions: 'paper' or "
                                                     "'quick'."),
    rule: str = choice("cell", "--rule", choices=MEMBERSHIP_RULES,
                       help="Region membership: 'cell' or 'nearest'."),
    out: Path = typer.Option(None, "--out", "-o", help="Write the walkers and survival curves "
                                                       "to a .nc file (one per energy)."),
    figure: Path = typer.Option(None, "--figure", "-f",
                                help="Write survival vs steps (one panel per energy)."),
    map_figure: Path = typer.Option(None, "--map-figure",
                                    help="Write the map of survival over S (first energy)."),
    threads: int = THREADS,
    cache_dir: Path = CACHE_DIR,
    params: SLIPParams = MODEL,
    options: SolverOptions = SOLVER,
) -> None:
    """Check robustness by simulation: walkers pick noisy angles; who keeps the gait?"""
    from .montecarlo import monte_carlo_by_energy

    from .maps import parse_energies
    from .montecarlo import is_walkers_file, walkers_paths

    out = _file(out, "--out", NETCDF_SUFFIXES)
    paths = {} if out is None else walkers_paths(out, parse_energies(energy))
    for path in paths.values():
        if path != out:
            check_companion_file(path, "--out", out, is_walkers_file)
    figure, map_figure = _file(figure, "--figure"), _file(map_figure, "--map-figure")
    results = list(monte_carlo_by_energy(
        energy, gait=gait, delta_alpha=delta_alpha, policy=policy, n_walkers=walkers,
        n_steps=steps, seed=seed, grid=_grid_for(grid, delta_alpha), params=params,
        options=options, starts=starts, rule=rule, cache_dir=cache_dir, threads=threads,
        progress=True).values())
    show(tables.survival_table(results))
    for result in results if out is not None else ():
        path = paths[float(result.attrs["energy"])]
        write_netcdf(result, path, "slipgait Monte Carlo walkers")
        _say_written(f"walkers written to {path}")
    if figure is not None:
        from .figures.survival import survival_figure

        write_figure(survival_figure(results), figure)
        _say_written(f"figure written to {figure}")
    if map_figure is not None:
        from .figures.survival import survival_map_figure

        write_figure(survival_map_figure(results[0]), map_figure)
        _say_written(f"figure written to {map_figure}")


def _say_why_it_stopped(traj, asked: int) -> None:
    """After a simulation that ended in a failure before the steps asked for, one line saying
    where and why, and what a walker that keeps going needs."""
    from .codes import Outcome

    last = traj.steps.iloc[-1]
    if Outcome(int(last.code)).is_gait:
        return
    console.print(f"the walker failed at step {int(last.step)} of {asked} "
                  f"({last.outcome}): with the same angle every step the state drifts unless it "
                  "starts on a symmetric gait of that angle; `slipgait gaits -E "
                  f"{traj.E:g}` lists them (r and alpha), or give one angle per step.",
                  markup=False, highlight=False, soft_wrap=True)


def save_trajectory_figure(traj, path: Path) -> None:
    """Write the body-path and GRF figure of a trajectory and say so."""
    from .figures.trajectory import trajectory_figure

    write_figure(trajectory_figure(traj), path)
    _say_written(f"figure written to {path}")


@app.command()
@fail_cleanly
@with_model_changes
def reproduce(
    out: str = typer.Option("reproduction", "--out", "-o", metavar="FOLDER",
                            help="Output folder."),
    quick: bool = typer.Option(False, "--quick",
                               help="Coarse grid everywhere: a preview in 1-4 minutes "
                                    "(the same as --grid quick)."),
    grid: str = choice(None, "--grid", choices=GRIDS,
                             help="State/angle grid of every stage: 'paper' (default) or "
                                  "'quick'."),
    preset: str = choice("paper", "--preset", choices=PRESETS,
                               help="Model parameters: 'paper' (80 kg, 20 kN/m, 1 m) or "
                                    "'paper-calibrated' (the calibrated leg stiffness; the "
                                    "numeric claims are shown beside the paper preset's). "
                                    "--m, --k, --r0, --g, --touchdown-rule and "
                                    "--retraction-rate change single values of it (the "
                                    "report then says 'custom')."),
    beyond: bool = typer.Option(False, "--beyond",
                                help="Also run the studies beyond the paper (robustness by "
                                     "simulation, swing-leg retraction; most of an hour more "
                                     "on the paper grid). The quick grid runs them anyway, as "
                                     "a preview."),
    finer: bool = typer.Option(True, "--finer/--no-finer",
                               help="Evaluate every claim again on a grid 1.5 times finer in "
                                    "every axis; a claim whose verdict changes there is "
                                    "'resolution-sensitive' (default; on the paper grid 13 "
                                    "more maps of 3.4 times the cost each)."),
    paper: str = choice("martinez-salazar", "--paper", choices=PAPERS,
                        help="Which paper: 'martinez-salazar' (this package's, default) or "
                             "'seyfarth2003' (Seyfarth, Geyer & Herr 2003, swing-leg "
                             "retraction, on the apex map: about 3 minutes, --quick 30 s)."),
    scheduler: str = SCHEDULER,
    dask: bool = DASK,
    threads: int = THREADS,
    cache_dir: Path = CACHE_DIR,
    params: dict = MODEL,
) -> None:
    """Reproduce the paper: every figure (PNG, PDF), table (CSV, Markdown) and report.html.

    Exits 1 when a stage failed (the report says which), 130 when interrupted (the report of
    the finished stages is written first)."""
    import dataclasses

    from .report import reproduce as run

    model = dataclasses.replace(SLIPParams.preset(preset), **params) if params else None

    if grid is not None:
        _grid(grid)  # an unknown name is refused here
        if quick and grid != "quick":
            raise ValueError(f"`--quick` asks for the quick grid but `--grid` is {grid!r}; "
                             "give one of them.")
        quick = grid == "quick"
    try:
        result = run(out, quick=quick, console=console, preset=preset, params=model,
                     cache_dir=cache_dir, threads=threads, beyond=True if beyond else None,
                     finer=finer, paper=paper, executor=_executor(dask),
                     scheduler=scheduler)
    except KeyboardInterrupt:
        error_console.print(Text("interrupted: the report holds the finished stages",
                                 style="bold red"))
        raise typer.Exit(code=130) from None
    if result.failed:
        error_console.print(Text("error: ", style="bold red")
                            + Text(f"stage(s) failed: {', '.join(result.failed)}; see "
                                   f"{result.report}"))
        raise typer.Exit(code=1)


cache_app = typer.Typer(help="List, summarise or clear the cache of return maps.",
                        no_args_is_help=True, rich_markup_mode=None)
app.add_typer(cache_app, name="cache")


@cache_app.command("list")
@fail_cleanly
@with_table_format
def cache_list(cache_dir: Path = CACHE_DIR) -> None:
    """Every map in the cache: energy, grid, model, the slipgait version that wrote it, whether
    this slipgait can use it, its size and age."""
    from .maps import cache_entries, default_cache_dir

    folder = default_cache_dir() if cache_dir is None else cache_dir
    show(tables.cache_table(cache_entries(folder), folder))


@cache_app.command("info")
@fail_cleanly
@with_table_format
def cache_info(cache_dir: Path = CACHE_DIR) -> None:
    """The cache in summary: its maps by the slipgait version that wrote them, grid and
    model — how many, their energies, whether this slipgait can use them, their size."""
    from .maps import cache_entries, default_cache_dir

    folder = default_cache_dir() if cache_dir is None else cache_dir
    show(tables.cache_summary_table(cache_entries(folder), folder))


@cache_app.command("clear")
@fail_cleanly
def cache_clear(
    stale: bool = typer.Option(False, "--stale", help="Only maps this slipgait cannot use "
                                                      "(another version or kernel code)."),
    older_than: float = typer.Option(None, "--older-than", help="Only maps not modified for "
                                                                "this many days."),
    version: str = typer.Option(None, "--version", help="Only maps written by this slipgait "
                                                        "version (see `slipgait cache info`)."),
    yes: bool = typer.Option(False, "--yes", "-y", help="Do not ask before removing."),
    cache_dir: Path = CACHE_DIR,
) -> None:
    """Remove maps from the cache (all, or --stale / --older-than DAYS / --version V). Only
    entries the cache wrote are removed; every other folder is left and named (exit 1 when
    nothing could be removed)."""
    from .maps import cache_entries, clear_cache, default_cache_dir

    folder = default_cache_dir() if cache_dir is None else cache_dir
    entries = cache_entries(folder)
    if not yes and len(entries):
        typer.confirm(f"Remove maps from {folder} ({'stale ones' if stale else 'all'}"
                      f"{f', older than {older_than:g} days' if older_than is not None else ''}"
                      f"{f', of version {version}' if version is not None else ''})?",
                      abort=True)
    cleared = clear_cache(folder, stale_only=stale, older_than_days=older_than,
                          version=version)
    _say_written(f"removed {len(cleared.removed)} map(s) from {folder}, "
                 f"{cleared.megabytes:.1f} MB")
    for path, reason in cleared.left.items():
        _say_written(f"left {path}: {reason}")
    if cleared.left and not cleared.removed:
        raise typer.Exit(1)


def _grid_for(name: str, delta_alpha):
    """The ``Grid`` preset called ``name``, after checking the Δα [deg] to be used on it (one
    value or several): both before any map is computed."""
    from .regions import check_delta_alpha

    grid = _grid(name)
    check_delta_alpha(delta_alpha, grid.alpha_span, grid.delta_alpha_floor)
    return grid


def _executor(dask: bool) -> str | None:
    """The ``executor`` of ``compute_maps`` for ``--dask``: "dask", else None (which is Dask
    exactly when a scheduler is given)."""
    return "dask" if dask else None


def _grid(name: str):
    """The ``Grid`` preset called ``name``."""
    from .maps import Grid

    if name not in GRIDS:
        raise ValueError(f"`--grid` must be one of {list(GRIDS)}, got {name!r}.")
    return getattr(Grid, name)()  # Grid.paper() or Grid.quick()

"""Output paths checked before any work starts (a missing folder, a folder in place of a file, an
unknown suffix or a read-only target is a one-line error up front, not a traceback after a long
computation), and tables written as CSV that any reader parses as numbers.
"""

from __future__ import annotations

import _thread
import contextlib
import contextvars
import functools
import os
import signal
import sys
import threading
from collections.abc import Callable, Mapping
from enum import IntEnum
from pathlib import Path

TABLE_SUFFIXES = (".csv",)
NETCDF_SUFFIXES = (".nc",)


def figure_suffixes() -> tuple[str, ...]:
    """File suffixes matplotlib can write here (``.png``, ``.pdf``, ``.svg``, …): ``.pgf``
    only where its TeX system (``rcParams["pgf.texsystem"]``) is installed, since matplotlib
    runs it for every text of a figure."""
    import shutil

    import matplotlib
    from matplotlib.backend_bases import FigureCanvasBase

    names = sorted(FigureCanvasBase.get_supported_filetypes())
    if shutil.which(matplotlib.rcParams["pgf.texsystem"]) is None:
        names.remove("pgf")
    return tuple(f".{name}" for name in names)


def _writable_folder(folder: Path, name: str) -> None:
    """Raise ``ValueError`` unless ``folder`` is an existing folder we may write into."""
    if not folder.exists():
        raise ValueError(f"`{name}`: the folder {str(folder)!r} does not exist; create it first.")
    if not folder.is_dir():
        raise ValueError(f"`{name}`: {str(folder)!r} is not a folder.")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f"`{name}`: the folder {str(folder)!r} is not writable.")


def check_output_file(path: str | Path, name: str, suffixes: tuple[str, ...]) -> Path:
    """The file ``path`` to write, after checking it can be written as given.

    Parameters
    ----------
    path : path
        Where the file goes; its folder must exist.
    name : str
        The option or argument, for messages (e.g. ``"--figure"``).
    suffixes : tuple of str
        Allowed suffixes (``(".csv",)``; ``figure_suffixes()`` for figures): the suffix picks
        the format, so a path without one is refused rather than silently extended.

    Raises
    ------
    ValueError
        If the name is empty, the suffix is not allowed, ``path`` is a folder or another
        non-regular file (a FIFO), or its folder is missing or not writable (for a symbolic
        link, the folder of the file it points to: ``write_atomically`` writes through it).
    """
    path = Path(path)
    if not str(path).strip() or not path.name or path.name.startswith("."):
        raise ValueError(f"`{name}` needs a file name, got {str(path)!r}.")
    if path.suffix.lower() not in suffixes:
        raise ValueError(f"`{name}` must end in {', '.join(suffixes)}, got {str(path)!r}.")
    if path.is_dir():
        raise ValueError(f"`{name}`: {str(path)!r} is a folder, not a file.")
    if path.exists() and not path.is_file():  # a FIFO would block the writer for ever
        raise ValueError(f"`{name}`: {str(path)!r} is not a regular file (a pipe, device or "
                         "socket); give a file or a new name.")
    _writable_folder((path.resolve() if path.is_symlink() else path).parent, name)
    if path.exists() and not os.access(path, os.W_OK):
        raise ValueError(f"`{name}`: {str(path)!r} is not writable.")
    return path


def check_companion_file(path: str | Path, name: str, named: Path, is_ours) -> Path:
    """A file a command writes besides the one the user named ``named`` (``walk_steps.csv``
    beside ``walk.csv``, ``mc-820J.nc`` for ``mc.nc``), checked before the work: it may be
    replaced only if it is missing or ``is_ours(path)`` says this package wrote it.

    Raises
    ------
    ValueError
        If it cannot be written (as ``check_output_file``), or exists and is not ours: it is
        never replaced silently.
    """
    path = check_output_file(path, name, (Path(path).suffix.lower(),))
    if path.exists() and not is_ours(path):
        raise ValueError(f"`{name}` {str(named)!r} also writes {str(path)!r}, which exists and "
                         "was not written by slipgait; it is left untouched: move it or choose "
                         "another name.")
    return path


def check_output_folder(path: str | Path, name: str) -> Path:
    """The folder ``path`` to write into (created later if missing), after checking that it,
    or the nearest folder above it that exists, is a writable folder.

    Raises
    ------
    ValueError
        If ``path`` is empty or a file, or cannot be created or written.
    """
    if not str(path).strip():  # before Path(), which reads '' as '.'
        raise ValueError(f"`{name}` needs a folder name, got {str(path)!r}.")
    path = Path(path)
    existing = path
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if existing != path and not existing.is_dir():
        raise ValueError(f"`{name}`: {str(existing)!r} is a file, so {str(path)!r} cannot be "
                         "created.")
    _writable_folder(existing, name)
    return path


INTERRUPTS = (signal.SIGINT, signal.SIGTERM)
"""Signals that interrupt a command: held off while finished files are renamed into place."""
_BEFORE_REPLACE: contextvars.ContextVar = contextvars.ContextVar("before_replace", default=None)
"""What ``write_atomically`` calls, as ``hook(temporary, path)``, once a file is complete and
just before it is renamed into place (``recording_writes``)."""


@contextlib.contextmanager
def recording_writes(hook):
    """Within this block, every ``write_atomically`` calls ``hook(temporary, path)`` with the
    finished temporary file before renaming it to ``path``: ``reproduce`` enters each output's
    digest in its manifest there, so that a run killed at any moment leaves no output of its
    own that the next run could not recognise."""
    token = _BEFORE_REPLACE.set(hook)
    try:
        yield
    finally:
        _BEFORE_REPLACE.reset(token)


@contextlib.contextmanager
def interrupts_handled_by(handler):
    """Within the block, ``INTERRUPTS`` (SIGINT, SIGTERM) call ``handler(signum, frame)``;
    the handlers before are restored when it ends. Yields them (number → handler), or None in
    a thread other than the main one, which cannot set handlers (Python runs them there only)."""
    if threading.current_thread() is not threading.main_thread():
        yield None
        return
    previous = {number: signal.signal(number, handler) for number in INTERRUPTS}
    try:
        yield previous
    finally:
        for number, before in previous.items():
            signal.signal(number, before)


@contextlib.contextmanager
def interrupts_raised(noted: Callable[[int], None]):
    """Within the block, an interrupt (``INTERRUPTS``: Ctrl-C, and SIGTERM, so that a run a
    batch system stops ends as cleanly) calls ``noted(signum)``, then raises
    ``KeyboardInterrupt`` as Ctrl-C does.

    Raised inside a finalizer (numba's compile runs llvmlite's), the ``KeyboardInterrupt`` is
    swallowed there, printed as "Exception ignored in …", and the work either fails later with
    another error (seen once under load: "RuntimeError: no compiled object yet for <Library
    'finish'>") or goes on (seen in the suite: a SIGTERM 1.2 s into a first ``simulate``,
    which then ran to its end and exited 0). So from the first interrupt to the end of the
    block, a swallowed interrupt is signalled again (``_interrupt_again``) and nothing
    unraisable is printed; ``sys.unraisablehook`` is restored when the block ends. ``noted``
    lets the caller end the run as interrupted whatever the work did after."""
    hook, ended = sys.unraisablehook, threading.Event()

    def handler(signum, frame):
        noted(signum)
        sys.unraisablehook = functools.partial(_interrupt_again, signum, ended)
        raise KeyboardInterrupt

    try:
        with interrupts_handled_by(handler):
            yield
    finally:
        ended.set()
        sys.unraisablehook = hook


def _interrupt_again(signum: int, ended: threading.Event, unraisable) -> None:
    """An ``sys.unraisablehook`` after an interrupt: prints nothing, and if what a finalizer
    swallowed is the interrupt's ``KeyboardInterrupt``, signals ``signum`` to the main thread
    once more ``REDELIVERY`` seconds later, from a timer thread (signalled now, the handler
    would raise inside this hook and be swallowed again), so the work stops then rather than
    at its end; one swallowed again is sent again. Not once the block has ``ended``: its
    handler is gone by then, and Python's own would raise a bare ``KeyboardInterrupt``."""
    if issubclass(unraisable.exc_type, KeyboardInterrupt):
        timer = threading.Timer(REDELIVERY, _interrupt_unless, (signum, ended))
        timer.daemon = True
        timer.start()


def _interrupt_unless(signum: int, ended: threading.Event) -> None:
    """Signal ``signum`` to the main thread unless the block has ``ended``."""
    if not ended.is_set():
        _thread.interrupt_main(signum)


REDELIVERY = 0.01
"""Delay [s] before a swallowed interrupt is signalled again (``_interrupt_again``)."""


@contextlib.contextmanager
def interrupts_held():
    """Within the block, an interrupt (``INTERRUPTS``) is noted, not acted on; when the block
    ends, the handler it would have run runs (the default of SIGTERM ends the process then), so
    that renames of finished files are never cut between. In a thread other than the main one
    the block holds nothing (a signal mask would not do either: the kernel hands the signal to
    any thread that does not block it, numba's workers included)."""
    noted = []
    with interrupts_handled_by(lambda number, frame: noted.append((number, frame))) as previous:
        yield
    for number, frame in noted[:1]:  # what the first interrupt would have done, now
        handler = previous[number]
        if callable(handler):
            handler(number, frame)
        elif handler == signal.SIG_DFL:
            signal.raise_signal(number)


def write_atomically(path: str | Path, write) -> Path:
    """Call ``write(temporary)`` for a temporary file beside ``path`` (same folder, same
    suffix), then rename it to ``path``: a write that fails (a full disk, an interrupt) leaves
    no partial file and an existing ``path`` as it was (``write_files_atomically`` for one
    file)."""
    return write_files_atomically({Path(path): write})[0]


def write_files_atomically(writes: Mapping[Path, Callable[[Path], object]]) -> list[Path]:
    """Write several files as one: ``write(temporary)`` for each, into a temporary file beside
    its path (same folder, same suffix), and only once all are complete rename them into
    place, with interrupts held off for the renames (``interrupts_held``). A write that fails
    or is interrupted leaves none of the files changed and no temporary behind.
    ``recording_writes`` hooks in before each rename; a path that is a symbolic link is
    written through (the file it points to is replaced, the link stays). Returns the paths,
    in order.

    Raises
    ------
    OSError
        If a write fails, in one line naming its path (netCDF's ``RuntimeError: NetCDF: HDF
        error`` on a full disk included).
    """
    import tempfile

    targets = [path.resolve() if path.is_symlink() else path for path in map(Path, writes)]
    temporaries: list[Path] = []
    try:
        for target, write in zip(targets, writes.values()):
            handle, name = tempfile.mkstemp(dir=target.parent, prefix=f".{target.stem}.",
                                            suffix=target.suffix)
            temporaries.append(Path(name))
            os.close(handle)
            temporaries[-1].chmod(0o666 & ~_umask())  # mkstemp makes it private; as open() would
            try:
                write(temporaries[-1])
            except (OSError, RuntimeError) as err:
                raise OSError(f"could not write {target} ({type(err).__name__}: {err}); nothing "
                              "was written there") from err
        hook = _BEFORE_REPLACE.get()
        with interrupts_held():
            for temporary, target in zip(temporaries, targets):
                if hook is not None:
                    hook(temporary, target)
                os.replace(temporary, target)
    finally:
        for temporary in temporaries:
            temporary.unlink(missing_ok=True)
    return list(map(Path, writes))


def _umask() -> int:
    """The process's file-mode creation mask (read by setting it and setting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


FIGURE_SIGNATURE = "slipgait"
"""Written into every figure's metadata (PNG ``Software``, the ``Creator`` of the other
formats), so that a figure file can be told as ours (``is_slipgait_figure``)."""
FIGURE_METADATA_KEY = {".png": "Software", ".pdf": "Creator", ".svg": "Creator",
                       ".svgz": "Creator", ".eps": "Creator", ".ps": "Creator"}
"""The metadata field of each figure format that holds ``FIGURE_SIGNATURE`` (matplotlib
writes no metadata into the others, JPEG, TIFF, …: a file of theirs is never taken for
ours)."""


def figure_writer(figure, path: str | Path, dpi: int = 150) -> Callable[[Path], None]:
    """What writes a matplotlib figure meant for ``path`` to a (temporary) file: in the format
    of ``path``'s suffix, signed in its metadata (``FIGURE_SIGNATURE``)."""
    key = FIGURE_METADATA_KEY.get(Path(path).suffix.lower())
    signed = {} if key is None else {"metadata": {key: FIGURE_SIGNATURE}}
    return lambda target: figure.savefig(target, dpi=dpi, **signed)


def write_figure(figure, path: str | Path, dpi: int = 150) -> Path:
    """Save a matplotlib figure (the format from the suffix), atomically, signed in its
    metadata (``figure_writer``)."""
    return write_atomically(path, figure_writer(figure, path, dpi))


def phase_figure_path(path: str | Path) -> Path:
    """Where ``slipgait analyze --figure path`` draws its second figure, the phase fits:
    ``<stem>_phase<suffix>`` beside it."""
    path = Path(path)
    return path.with_name(f"{path.stem}_phase{path.suffix}")


def is_slipgait_figure(path: str | Path) -> bool:
    """Whether the figure file ``path`` was written by slipgait (its signature in the
    metadata); a file that cannot be read is not."""
    import gzip

    path = Path(path)
    try:
        content = path.read_bytes()
        if path.suffix.lower() == ".svgz":
            content = gzip.decompress(content)
    except (OSError, EOFError):  # gzip.BadGzipFile is an OSError
        return False
    return (path.suffix.lower() in FIGURE_METADATA_KEY
            and FIGURE_SIGNATURE.encode() in content)


def real_columns(frame: pd.DataFrame) -> pd.DataFrame:  # noqa: F821 (pandas loads lazily)
    """``frame`` with each complex column replaced by its ``<name>_real`` and ``<name>_imag``
    parts, so that a CSV holds numbers, never text such as ``(1.81+0j)``."""
    import pandas as pd

    columns = {}
    for name in frame.columns:
        values = frame[name]
        if values.map(lambda v: isinstance(v, complex)).any():
            parts = values.to_numpy(dtype=complex)
            columns[f"{name}_real"], columns[f"{name}_imag"] = parts.real, parts.imag
        else:
            columns[name] = values
    return pd.DataFrame(columns, index=frame.index)


def frame_writer(frame: pd.DataFrame) -> Callable[[Path], None]:  # noqa: F821
    """What writes a table as CSV to a (temporary) file, with numbers only in its numeric
    columns (``real_columns``)."""
    return lambda target: real_columns(frame).to_csv(target, index=False)


def write_frame_csv(frame: pd.DataFrame, path: str | Path) -> Path:  # noqa: F821
    """Write a table as CSV (``frame_writer``), atomically; no description beside it
    (``write_table_csv`` adds one)."""
    return write_atomically(path, frame_writer(frame))


Columns = Mapping[str, tuple[str, str]]
"""Units and meaning of a table's columns: column name → (units, meaning); ``"1"`` for a
number without unit, ``"text"`` for a label."""


def column_descriptions(frame: pd.DataFrame, columns: Columns) -> pd.DataFrame:  # noqa: F821
    """The units and meaning of every column of ``real_columns(frame)``: a table of
    ``column``, ``units``, ``meaning`` (the ``_real``/``_imag`` parts of a complex column
    described by its own entry).

    Raises
    ------
    ValueError
        If a column has no entry in ``columns`` (a table is never written undescribed).
    """
    import pandas as pd

    rows = []
    for name in real_columns(frame).columns:
        stem, _, part = name.rpartition("_")
        if name in columns:
            units, meaning = columns[name]
        elif part in ("real", "imag") and stem in columns:
            units, meaning = columns[stem][0], f"{columns[stem][1]} ({part} part)"
        else:
            raise ValueError(f"column {name!r} has no units or meaning in the table's "
                             "description")
        rows.append({"column": name, "units": units, "meaning": meaning})
    return pd.DataFrame(rows, columns=["column", "units", "meaning"])


COLUMNS_HEADER = "column,units,meaning"
"""The header of every columns table ``write_table_csv`` writes."""


def is_columns_table(path: str | Path) -> bool:
    """Whether the CSV file ``path`` is a columns table ``write_table_csv`` wrote (its header
    line); a file that cannot be read is not."""
    try:
        with open(path, encoding="utf-8") as file:
            return file.readline(1 << 10).rstrip("\r\n") == COLUMNS_HEADER
    except (OSError, UnicodeDecodeError):
        return False


def check_table_file(path: str | Path, name: str) -> Path:
    """A table file ``write_table_csv`` may write, checked before the work: ``path`` as an
    output file (``check_output_file``) and its columns table beside it, which may be
    replaced only if slipgait wrote it (``check_companion_file``).

    Raises
    ------
    ValueError
        As ``check_output_file``, or if ``<stem>_columns.csv`` exists and is not ours.
    """
    path = check_output_file(path, name, TABLE_SUFFIXES)
    check_companion_file(columns_path(path), name, path, is_columns_table)
    return path


def columns_path(path: str | Path) -> Path:
    """Where ``write_table_csv`` describes the columns of the table at ``path``:
    ``<stem>_columns.csv`` beside it."""
    path = Path(path)
    return path.with_name(f"{path.stem}_columns.csv")


def write_table_csv(frame: pd.DataFrame, path: str | Path,  # noqa: F821
                    columns: Columns) -> Path:
    """Write a table as CSV (numbers only in its numeric columns) and beside it
    ``<stem>_columns.csv`` with the units and meaning of each column, both atomically; the
    description, and that a columns file already there is ours (``is_columns_table``), are
    checked before anything is written. Returns the table's path.

    Raises
    ------
    ValueError
        For a column without a description, or a ``<stem>_columns.csv`` of someone else's.
    """
    described = column_descriptions(frame, columns)
    check_companion_file(columns_path(path), "path", Path(path), is_columns_table)
    return write_files_atomically({Path(path): frame_writer(frame),
                                   columns_path(path): frame_writer(described)})[0]


def table_json_text(frame: pd.DataFrame, columns: Columns, title: str) -> str:  # noqa: F821
    """The table ``write_table_csv`` writes as one JSON object: ``title``, ``columns``,
    ``units`` and ``meanings`` (column → text) and ``rows`` (one object per row; nan as
    null)."""
    import json

    described = column_descriptions(frame, columns)
    frame = real_columns(frame)
    rows = json.loads(frame.to_json(orient="records", force_ascii=False))
    return json.dumps({"title": title, "columns": list(frame.columns),
                       "units": dict(zip(described.column, described.units)),
                       "meanings": dict(zip(described.column, described.meaning)),
                       "rows": rows}, ensure_ascii=False)


def table_csv_text(frame: pd.DataFrame, columns: Columns) -> str:  # noqa: F821
    """The table ``write_table_csv`` writes, as CSV text: its header and rows, nothing else, so
    that one ``pandas.read_csv`` reads what a command prints (``units_line`` says the
    units)."""
    column_descriptions(frame, columns)  # an undescribed column is refused here too
    return real_columns(frame).to_csv(index=False)


def units_line(frame: pd.DataFrame, columns: Columns) -> str:  # noqa: F821
    """The units of the columns ``table_csv_text`` prints, as one line: ``alpha [deg], r [m],
    gait``."""
    described = column_descriptions(frame, columns)
    return ", ".join(name if unit in ("1", "text") else f"{name} [{unit}]"
                     for name, unit in zip(described.column, described.units))


def cf_flags(codes: dict[str, int]) -> dict:
    """CF attributes (conventions §3.5) that let any netCDF reader decode a categorical
    variable: ``flag_values`` and the matching space-separated ``flag_meanings``.

    Parameters
    ----------
    codes : dict
        Meaning (one word, e.g. ``"grounded_run"``) → integer code.
    """
    import numpy as np

    return {"flag_values": np.array(list(codes.values()), dtype=np.int8),
            "flag_meanings": " ".join(codes)}


def enum_flags(enum: type[IntEnum]) -> dict:
    """``cf_flags`` of an ``IntEnum`` (``Outcome``, ``Phase``, ``EventKind``): lower-case names."""
    return cf_flags({member.name.lower(): int(member) for member in enum})


def notebook_html(summary: str, table) -> str:
    """What a notebook shows for a result object: its one-line summary (escaped) above a table
    (``pandas.DataFrame.to_html``, numbers to 4 significant digits)."""
    import html

    return (f"<p><code>{html.escape(summary)}</code></p>"
            + table.to_html(index=False, float_format=lambda v: f"{v:.4g}", border=0))


CONVENTIONS = "CF-1.10"
"""The metadata conventions every netCDF file slipgait writes follows."""
REFERENCES = ("Martinez Salazar H. R., Carbajal J. P., Ivanenko Y. P. (2014), Robustness: a new "
              "SLIP model based criterion for gait transitions in bipedal locomotion, "
              "arXiv:1403.0879 [cs.RO], doi:10.48550/arXiv.1403.0879")
"""The paper the model and its analyses implement, as the files' ``references``."""


def cf_global_attributes(title: str, command: str | None = None) -> dict[str, str]:
    """The CF global attributes of a file slipgait writes: ``Conventions``, ``title``,
    ``source`` (the package and its version), ``references`` (the paper), ``history`` (when and
    by which command line it was written) and ``slipgait_version``."""
    import sys
    import time

    from ._version import __version__

    command = " ".join(sys.argv) if command is None else command
    written = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    return {"Conventions": CONVENTIONS, "title": title,
            "source": f"slipgait {__version__}", "references": REFERENCES,
            "history": f"{written} written by slipgait {__version__}: {command}",
            "slipgait_version": __version__}


def write_netcdf(dataset, path: str | Path, title: str) -> Path:
    """Write ``dataset`` to the netCDF file ``path`` atomically (``write_atomically``) with the
    CF global attributes (``cf_global_attributes``) added to its own; an earlier ``history``
    of the dataset is kept below the new line. Returns the path."""
    attributes = cf_global_attributes(title)
    if dataset.attrs.get("history"):
        attributes["history"] += "\n" + dataset.attrs["history"]
    described = dataset.assign_attrs({**dataset.attrs, **attributes})
    return write_atomically(path, described.to_netcdf)


def undescribed_variables(dataset) -> list[str]:
    """Variables and coordinates of ``dataset`` without a ``long_name`` (or ``standard_name``)
    or, for numbers that are not flags, without ``units``: what a CF reader could not label.
    Values whose unit differs along a dimension (the calibration's claims) name the variable
    holding their units in ``unit_variable`` instead."""
    missing = []
    for name, variable in {**dataset.coords, **dataset.data_vars}.items():
        attrs = variable.attrs
        named = "long_name" in attrs or "standard_name" in attrs
        numeric = (variable.dtype.kind in "iuf" and "flag_values" not in attrs
                   and "unit_variable" not in attrs)
        if not named or (numeric and "units" not in attrs):
            missing.append(str(name))
    return missing

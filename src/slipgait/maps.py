"""Return maps of P_alpha over grids of (energy, r, v_y, alpha): computed, cached on disk, reused.

Owns the ``Grid`` description, the map ``xarray.Dataset`` and its zarr cache (one store per
energy, written atomically and checksummed). Calls ``step.step_angles``; knows no set theory.
"""

from __future__ import annotations

import contextlib
import glob
import hashlib
import json
import math
import os
import re
import shutil
import socket
import tempfile
import time
import warnings
from collections.abc import Iterator
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np
import pandas as pd
import platformdirs
import xarray as xr
import zarr
from numpy.typing import ArrayLike

from . import section
from ._version import __version__
from .kernels import SOURCES_DIGEST
from .kernels.codes import Outcome
from .outputs import enum_flags, interrupts_held
from .params import (
    MODEL_FIELDS,
    SLIPParams,
    SolverOptions,
    check_instance,
    check_number,
    parse_distinct,
)
from .progress import map_progress, noticed, say, wanted
from .section import check_energy, r_range, vy_limit
from .step import (ALPHA_MIN_DEG, MAX_STRIDE, check_conserves_energy, check_fits_in_memory,
                   check_stride, check_threads, step_angles)

CACHE_ENV = "SLIPGAIT_CACHE_DIR"
"""Environment variable that overrides the cache folder."""
ROWS_PER_BLOCK = 8
"""Grid rows in r computed per call of the kernels: the unit of progress (and of the progress
bar), a few seconds of work on the paper grid."""
MAP_VARIABLES = ("outcome", "r_next", "vy_next")
MAP_COORDINATES = ("energy", "r", "vy", "alpha")
EXECUTORS = ("local", "dask")
SCHEDULER_TIMEOUT_S = 10
"""Seconds to wait for a Dask scheduler given by address before giving up."""
CACHE_FORMAT = 3
"""Layout of a stored energy map (part of the cache key): bump it when the layout changes.
3: the checksum covers coordinates and attributes, and each entry stores its inputs."""
ENTRY_PATTERN = "map-*.zarr"
"""Names of the cache entries, one energy's map each (``_Cache``)."""
ENTRY_NAME = re.compile(r"map-(?P<key>[0-9a-f]{24})\.zarr")
"""The exact name the cache gives an entry: ``map-<map_key>.zarr``."""
TEMPORARY_MARK = ".tmp-"
"""Infix of a store being written: ``map-<key>.zarr.tmp-<host>-<pid>-<random>``."""
TEMPORARY_MARKER = "slipgait-temporary"
"""File inside every temporary store of the cache: only folders with the exact name pattern
(``TEMPORARY_NAME``) and this file are ever removed as stale, never a user's folder named
alike."""
TEMPORARY_NAME = re.compile(r"(?P<store>.+\.zarr)" + re.escape(TEMPORARY_MARK)
                            + r"(?P<host>.+)-(?P<pid>\d+)-[a-z0-9_]{8}")
"""Name of a store being written (a cache entry, or a ``write_maps`` store): the store's name,
the writer's host and process id, eight random characters."""
STALE_TEMPORARY_S = 3600.0
"""Age [s] after which a temporary store whose writer cannot be seen alive (written on another
host) is removed."""


RESOLVED_DELTA_ALPHA = 0.25
"""Δα [deg] from which a grid's default angle scan gives exactly the regions of a full scan
(``Grid.angle_stride``): the paper's smallest Δα."""


def default_stride(alpha_step: float) -> int:
    """The default ``Grid.angle_stride`` for an angle step [deg]: the largest k ≥ 2 with
    (k − 2)·``alpha_step`` < ``RESOLVED_DELTA_ALPHA`` (4 for 0.1°, 2 from 0.25° up)."""
    return int(min(MAX_STRIDE, 1 + max(1, math.ceil(RESOLVED_DELTA_ALPHA / alpha_step
                                                     - 1e-9))))


@dataclass(frozen=True)
class Grid:
    """Grid of states on S and angles of attack for return maps.

    For each energy the r axis spans ``section.r_range(E)`` and the v_y axis
    ``[-vy_limit(E), vy_limit(E)]`` (the feasible region shrinks with energy, so each energy has
    its own axes); points outside the feasible region are marked, not computed.

    Parameters
    ----------
    n_r : int
        Points on the r axis, in [2, 2001]; default 121.
    n_vy : int
        Points on the v_y axis, in [2, 2001]; default 121.
    alpha_min : float
        Start of the angle axis [deg], within [0.01, 90]; default 45.
    alpha_max : float
        End of the angle axis [deg], within [0.01, 90]; default 90.
    alpha_step : float
        Spacing of the angle axis [deg], in (0, 10]; the range must be a whole number of steps
        (to 1e-9 of a step), so that the axis ends exactly at ``alpha_max``; default 0.1.
    angle_stride : int, optional
        How the angles of a state are scanned, in [1, ``step.MAX_STRIDE``]: 1 integrates every
        angle; k > 1 integrates every k-th angle first and, deep inside a band of falls or
        roll-backs, gives the angles between that failure without integrating them
        (``step.step_angles``). A band of steps of one gait narrower than k angles there
        would not be seen: it spans at most (k − 2)·``alpha_step``, so the regions of every
        Δα above that (``delta_alpha_floor``) are exactly those of the full scan, and a
        smaller Δα is refused (on the paper grid no completed step is missed at all:
        docs/numerics.md). Default: the largest stride that resolves every Δα ≥
        ``RESOLVED_DELTA_ALPHA`` (0.25°, the paper's smallest), at least 2: 4 on the paper
        grid, 2 from 0.25° steps up.
    """

    n_r: int = 121
    n_vy: int = 121
    alpha_min: float = 45.0
    alpha_max: float = 90.0
    alpha_step: float = 0.1
    angle_stride: int | None = None

    def __post_init__(self) -> None:
        for name in ("n_r", "n_vy"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or not 2 <= value <= 2001:
                raise ValueError(f"`{name}` must be an integer in [2, 2001], got {value!r}.")
        check_number("alpha_min", self.alpha_min, "deg", ALPHA_MIN_DEG * (1 - 1e-12), 90.0)
        check_number("alpha_max", self.alpha_max, "deg", ALPHA_MIN_DEG * (1 - 1e-12), 90.0)
        check_number("alpha_step", self.alpha_step, "deg", 0.0, 10.0)
        if self.alpha_max < self.alpha_min:
            raise ValueError(f"`alpha_max` ({self.alpha_max!r} deg) must not be below "
                             f"`alpha_min` ({self.alpha_min!r} deg).")
        if self.angle_stride is None:  # frozen: set through object.__setattr__
            object.__setattr__(self, "angle_stride", default_stride(self.alpha_step))
        check_stride(self.angle_stride, "angle_stride")
        steps = (self.alpha_max - self.alpha_min) / self.alpha_step
        if abs(steps - round(steps)) > 1e-9:
            raise ValueError(f"The angle range {self.alpha_min:g}–{self.alpha_max:g} deg is not "
                             f"a whole number of `alpha_step` = {self.alpha_step:g} deg "
                             f"({steps:.4g} steps); change `alpha_max` or `alpha_step`.")

    @classmethod
    def paper(cls) -> Grid:
        """The default: 121 × 121 states, α from 45° to 90° every 0.1°, scanned every fourth
        angle (Δα > 0.2° resolved exactly)."""
        return cls()

    @classmethod
    def quick(cls) -> Grid:
        """A coarse grid for tests and previews: 31 × 31 states, α every 0.5°, scanned every
        second angle (every Δα > 0 resolved exactly)."""
        return cls(n_r=31, n_vy=31, alpha_step=0.5)

    def finer(self, factor: float = 1.5) -> Grid:
        """This grid with ``factor`` times as many intervals on each axis (r, v_y and the
        angles), the angle range kept: the grid on which a claim is checked to hold
        (``claims``). The angle stride is the default for the finer angle step."""
        check_number("factor", factor, "1", 1.0, 10.0)
        spacing = self.alpha_step / factor
        return Grid(n_r=round((self.n_r - 1) * factor) + 1,
                    n_vy=round((self.n_vy - 1) * factor) + 1, alpha_min=self.alpha_min,
                    alpha_max=self.alpha_max, alpha_step=spacing)

    @property
    def delta_alpha_floor(self) -> float:
        """The Δα [deg] its maps resolve: every Δα above it (and, with ``angle_stride`` 1,
        every Δα ≥ 0) gives exactly the regions of a full scan; −inf for a full scan."""
        return -math.inf if self.angle_stride == 1 else (self.angle_stride - 2) * self.alpha_step

    @classmethod
    def of_maps(cls, attrs: dict) -> Grid | None:
        """The grid a map Dataset was computed on, from its attributes (``compute_maps``
        writes them), or None for a Dataset without them; maps written before
        ``angle_stride`` existed scanned every angle."""
        axes = [field for field in fields(cls) if field.name != "angle_stride"]
        if any(f"grid_{field.name}" not in attrs for field in axes):
            return None
        return cls(**{field.name: type(field.default)(attrs[f"grid_{field.name}"])
                      for field in axes},
                   angle_stride=int(attrs.get("grid_angle_stride", 1)))

    @property
    def alpha_span(self) -> float:
        """Width of the angle axis [deg], the largest Δα it can hold."""
        return self.alpha_max - self.alpha_min

    @property
    def alpha(self) -> np.ndarray:
        """The angle axis [deg]."""
        n = int(round((self.alpha_max - self.alpha_min) / self.alpha_step)) + 1
        return np.round(self.alpha_min + self.alpha_step * np.arange(n), 10)

    def axes(self, E: float, params: SLIPParams) -> tuple[np.ndarray, np.ndarray]:
        """The r axis [m] and v_y axis [m/s] at energy ``E`` [J]."""
        limit = vy_limit(E, params)
        return np.linspace(*r_range(E, params), self.n_r), np.linspace(-limit, limit, self.n_vy)


def default_cache_dir() -> Path:
    """The cache folder: ``$SLIPGAIT_CACHE_DIR`` if set, else the user's cache folder."""
    return Path(os.environ.get(CACHE_ENV) or platformdirs.user_cache_dir("slipgait"))


CODE_DIGEST = hashlib.sha256((SOURCES_DIGEST + Path(section.__file__).read_text()).encode()
                             ).hexdigest()
"""Digest of the code a map's values come from: the kernel sources and ``section.py`` (v_x
from the energy, the ends of the r axis). Part of every map's cache key and attributes, so
that an edit of that code (the package version unchanged, as during development) never
serves a map of the old code."""


def _map_inputs(E: float, grid: Grid, params: SLIPParams, options: SolverOptions) -> str:
    """Every input of one energy's map, the package version and the code digest, as canonical
    JSON."""
    inputs = {"E": float(E), "grid": asdict(grid), "params": params.as_dict(),
              "options": options.as_dict(), "version": __version__,
              "format": CACHE_FORMAT, "code": CODE_DIGEST}
    return json.dumps(inputs, sort_keys=True)


def map_key(E: float, grid: Grid, params: SLIPParams, options: SolverOptions) -> str:
    """Cache key of one energy's map: a hash of every input, the package version and the
    digest of the code that computes it (``CODE_DIGEST``)."""
    return hashlib.sha256(_map_inputs(E, grid, params, options).encode()).hexdigest()[:24]


def _checksum(ds: xr.Dataset) -> str:
    """Digest of every byte a load uses: the map arrays, all coordinates and the attributes
    (but the checksum itself), stored with them and checked on load."""
    digest = hashlib.sha256()
    for name in MAP_VARIABLES + MAP_COORDINATES:
        digest.update(name.encode())
        digest.update(np.ascontiguousarray(ds[name].values).tobytes())
    attrs = {key: value for key, value in ds.attrs.items() if key != "checksum"}
    digest.update(json.dumps(attrs, sort_keys=True, default=str).encode())
    return digest.hexdigest()


def _map_attrs(grid: Grid, params: SLIPParams, options: SolverOptions) -> dict:
    """Every input of a map, as flat JSON-friendly attrs."""
    attrs = params.as_attrs()
    attrs |= {f"solver_{k}": v for k, v in options.as_dict().items()}
    attrs |= {f"grid_{k}": v for k, v in asdict(grid).items()}
    attrs |= {"slipgait_version": __version__, "slipgait_code_sha256": CODE_DIGEST,
              "outcome_codes": json.dumps({o.name: int(o) for o in Outcome})}
    return attrs


def _block_rows(grid: Grid) -> list[tuple[int, int]]:
    """The (start, stop) row ranges in r of the blocks an energy is computed in."""
    return [(start, min(start + ROWS_PER_BLOCK, grid.n_r))
            for start in range(0, grid.n_r, ROWS_PER_BLOCK)]


def compute_block(E: float, rows: tuple[int, int], grid: Grid, params: SLIPParams,
                  options: SolverOptions,
                  threads: int | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The map of the r rows ``rows = (start, stop)`` at energy E: the unit of work of every
    executor. Returns ``(outcome, r_next, vy_next)``, each (stop − start, n_vy, n_alpha)."""
    r_axis, vy_axis = grid.axes(E, params)
    start, stop = rows
    return step_angles(E, r_axis[start:stop, None], vy_axis[None, :], grid.alpha, params,
                       options, threads, stride=grid.angle_stride)


def _energy_from_blocks(E: float, grid: Grid, params: SLIPParams, blocks) -> xr.Dataset:
    """Assemble one energy's map from its blocks (any iterable, consumed one block at a time),
    in the order of ``_block_rows``."""
    r_axis, vy_axis = grid.axes(E, params)
    shape = (1, grid.n_r, grid.n_vy, grid.alpha.size)
    outcome = np.empty(shape, dtype=np.int8)
    r_next, vy_next = np.empty(shape), np.empty(shape)
    for (start, stop), block in zip(_block_rows(grid), blocks):
        outcome[0, start:stop], r_next[0, start:stop], vy_next[0, start:stop] = block
    return _maps_dataset(np.array([E]), r_axis[None], vy_axis[None], grid.alpha, outcome,
                         r_next, vy_next)


def _compute_local(energies, grid, params, options, threads, advance):
    """Yield ``(E, map)`` for each energy, computed here block by block on numba threads."""
    def blocks(E):
        for rows in _block_rows(grid):
            block = compute_block(E, rows, grid, params, options, threads)
            advance(rows[1] - rows[0])  # before the yield: the last block is never resumed
            yield block

    for E in energies:  # each block goes into place as it is computed
        yield E, _energy_from_blocks(E, grid, params, blocks(E))


def check_executor(executor: str | None, scheduler: str | None) -> str:
    """The executor a computation runs on: ``executor`` checked, or by default "dask" when a
    ``scheduler`` address is given and "local" otherwise.

    Raises
    ------
    ValueError
        For an executor not in ``EXECUTORS``, or a scheduler with ``executor="local"``.
    """
    if executor is None:
        return "local" if scheduler is None else "dask"
    if executor not in EXECUTORS:
        raise ValueError(f"`executor` must be one of {', '.join(EXECUTORS)}, got {executor!r}.")
    if scheduler is not None and executor != "dask":
        raise ValueError("`scheduler` needs executor='dask'.")
    return executor


DASHBOARD_ADDRESS = ":0"
"""Where a LocalCluster serves its Dask dashboard: a free port (two clusters never collide);
the link is printed when it starts."""


@contextlib.contextmanager
def dask_client(scheduler: str | None,
                progress: bool | None = None) -> Iterator["distributed.Client"]:  # noqa: F821
    """A Dask client: to ``scheduler`` ("tcp://host:port") if given, else the current client,
    else a LocalCluster of one single-threaded worker process per core with its dashboard on
    (``DASHBOARD_ADDRESS``), closed afterwards. The dashboard's link is printed unless
    ``progress`` is False or, by default, under CI (``progress.noticed``): in a log too."""
    from distributed import Client, LocalCluster

    if scheduler is None:
        try:
            current = Client.current()
        except ValueError:  # no client in this process
            current = None
        if current is not None:
            yield _announced(current, progress)
            return
        with LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True,
                          dashboard_address=DASHBOARD_ADDRESS) as cluster, \
                Client(cluster) as client:
            yield _announced(client, progress)
        return
    _probe_scheduler(scheduler)
    try:
        client = Client(scheduler, timeout=SCHEDULER_TIMEOUT_S)
    except (OSError, TimeoutError) as err:
        raise ValueError(f"Cannot reach the Dask scheduler at {scheduler!r}: {err}") from err
    with client:
        yield _announced(client, progress)


def _announced(client, progress: bool | None):
    """``client``, after printing where its dashboard is (if it has one; ``noticed``)."""
    if noticed(progress) and client.dashboard_link:
        say(f"Dask dashboard: {client.dashboard_link}")
    return client


MAX_HANDSHAKE_BYTES = 2**20
"""Largest first message accepted from a scheduler [bytes]; Dask's handshake is about 100."""


def _probe_scheduler(address: str) -> None:
    """Check, within ``SCHEDULER_TIMEOUT_S`` in all, that a ``tcp://`` address speaks Dask.

    A Dask scheduler sends its handshake as soon as a connection is accepted: an 8-byte length,
    then that many bytes of frames. distributed bounds the TCP connection by its ``timeout`` but
    not the handshake that follows: a server that accepts and stays silent, or sends a
    plausible length and then nothing, holds ``Client()`` for ever, and other bytes raise from
    inside its framing (``struct.error``) or ask for exabytes of memory. So the whole handshake
    is read here, under one deadline, and decoded with distributed's own functions
    (``unpack_frames``, ``loads``) before ``Client`` connects. (A client made in a thread given
    up on after the deadline was tried: failed clients collected in other threads deadlocked
    distributed's shared event loop.) Other protocols (tls, inproc) are left to distributed.
    """
    from distributed.comm.addressing import parse_address, parse_host_port

    protocol, location = parse_address(address)
    if protocol != "tcp":
        return
    failure = f"The Dask scheduler at {address!r}"
    deadline = time.monotonic() + SCHEDULER_TIMEOUT_S
    try:
        with socket.create_connection(parse_host_port(location),
                                      timeout=SCHEDULER_TIMEOUT_S) as probe:
            header = _receive(probe, 8, deadline)
            size = int.from_bytes(header, "little") if len(header) == 8 else 0
            if not 0 < size <= MAX_HANDSHAKE_BYTES:
                raise _NotDask("not with a Dask handshake")
            message = _receive(probe, size, deadline)
    except TimeoutError as err:
        raise ValueError(f"{failure} accepted the connection but did not complete a Dask "
                         f"handshake within {SCHEDULER_TIMEOUT_S} s; is it a Dask "
                         "scheduler?") from err
    except _NotDask as err:
        raise ValueError(f"{failure} answered, but {err}; is it a Dask scheduler?") from None
    except (OSError, ValueError) as err:
        raise ValueError(f"Cannot reach the Dask scheduler at {address!r}: {err}") from err
    if len(message) < size or not _is_handshake(message):
        raise ValueError(f"{failure} answered, but not with a Dask handshake; is it a Dask "
                         "scheduler?")


class _NotDask(Exception):
    """The server's first bytes are not a Dask handshake."""


def _receive(connection: socket.socket, size: int, deadline: float) -> bytes:
    """Up to ``size`` bytes from ``connection`` before ``deadline`` (``time.monotonic``), fewer
    when the peer closes; ``TimeoutError`` when the deadline passes first."""
    data = bytearray()
    while len(data) < size:
        left = deadline - time.monotonic()
        if left <= 0:
            raise TimeoutError
        connection.settimeout(left)
        chunk = connection.recv(size - len(data))
        if not chunk:
            break
        data += chunk
    return bytes(data)


def _is_handshake(message: bytes) -> bool:
    """Whether ``message`` decodes, by distributed's own framing, to Dask's handshake (a dict)."""
    from distributed.protocol.core import loads
    from distributed.protocol.utils import unpack_frames

    try:
        return isinstance(loads(unpack_frames(message), deserialize=False), dict)
    except Exception:  # noqa: BLE001 — any failure to decode is "not a handshake"
        return False


def _compute_dask(energies, grid, params, options, threads, advance, scheduler, progress):
    """Yield ``(E, map)`` as the blocks of each energy come back from Dask workers.

    Every block of every energy is submitted at once (the workers stay busy across energies);
    an energy is yielded, to be stored by the caller, as soon as all its blocks are back. A
    worker that dies loses its blocks, which Dask computes again elsewhere.
    """
    from distributed import as_completed

    rows = _block_rows(grid)
    with dask_client(scheduler, progress) as client:
        futures = {client.submit(compute_block, E, block, grid, params, options, threads or 1,
                                 key=f"slipgait-map-{map_key(E, grid, params, options)}-{index}"):
                   (E, index) for E in energies for index, block in enumerate(rows)}
        done = {E: [None] * len(rows) for E in energies}
        try:
            for future in as_completed(futures):
                E, index = futures[future]
                done[E][index] = future.result()
                future.release()
                advance(rows[index][1] - rows[index][0])
                if all(block is not None for block in done[E]):
                    yield E, _energy_from_blocks(E, grid, params, done.pop(E))
        finally:
            client.cancel(list(futures))


def _maps_dataset(energies, r_axes, vy_axes, alpha, outcome, r_next, vy_next) -> xr.Dataset:
    """Wrap map arrays (n_E, n_r, n_vy, n_alpha) with coordinates, units and names."""
    dims = ("energy", "r_index", "vy_index", "alpha")
    return xr.Dataset(
        {"outcome": (dims, outcome, {"long_name": "outcome code of the step (slipgait.Outcome)",
                                     **enum_flags(Outcome)}),
         "r_next": (dims, r_next, {"units": "m", "long_name": "leg length on S after the step"}),
         "vy_next": (dims, vy_next,
                     {"units": "m/s", "long_name": "vertical speed on S after the step"})},
        coords={"energy": ("energy", energies, {"units": "J", "long_name": "total energy"}),
                "r": (("energy", "r_index"), r_axes,
                      {"units": "m", "long_name": "leg length on S"}),
                "vy": (("energy", "vy_index"), vy_axes,
                       {"units": "m/s", "long_name": "vertical speed on S"}),
                "alpha": ("alpha", alpha, {"units": "deg", "long_name": "angle of attack"})},
    )


def _load_cached(path: Path, inputs: str) -> xr.Dataset | None:
    """A stored energy map made from ``inputs`` (``_map_inputs``), or None: missing, or (with a
    warning, and removed) unreadable, damaged, or made from other inputs."""
    if not path.exists():
        return None
    try:
        ds = xr.open_zarr(path, consolidated=True).load()
        if ds.attrs.get("inputs") != inputs:
            problem = "made from other inputs than its name says"
        elif ds.attrs.get("checksum") != _checksum(ds):
            problem = "checksum mismatch"
        else:
            return ds
    except Exception as err:  # any failure to read is a damaged entry, never valid data
        problem = f"unreadable: {type(err).__name__}: {err}"
    warnings.warn(f"Damaged cache entry {path} ({problem}); recomputing it.", RuntimeWarning,
                  stacklevel=3)
    shutil.rmtree(path, ignore_errors=True)
    return None


def _store(ds: xr.Dataset, path: Path, inputs: str) -> None:
    """Write an energy map atomically: to a temporary folder, then rename into place.

    Raises
    ------
    OSError
        If the folder cannot be written (read-only, full); nothing is left behind.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    ds = ds.assign_attrs(inputs=inputs)
    ds = ds.assign_attrs(checksum=_checksum(ds))
    tmp = _temporary_folder(path, "a map being written")
    try:
        ds.to_zarr(tmp / "store.zarr", mode="w", zarr_format=2, consolidated=True)
        try:
            os.replace(tmp / "store.zarr", path)
        except OSError:  # another writer renamed its identical entry into place first
            if not path.exists():
                raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _process_running(pid: int) -> bool:
    """Whether process ``pid`` exists on this host."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # it exists, under another user
        return True
    return True


def _temporary_folder(path: Path, what: str) -> Path:
    """A new temporary folder beside the store ``path``, named and marked so that, if its
    writer is killed, the next run can tell it was left (``_is_stale``)."""
    tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=(
        f"{path.name}{TEMPORARY_MARK}{socket.gethostname()}-{os.getpid()}-")))
    (tmp / TEMPORARY_MARKER).write_text(f"{what} by slipgait\n")
    return tmp


def _is_stale(tmp: Path, store: re.Pattern = ENTRY_NAME) -> bool:
    """Whether ``tmp`` is a temporary folder of this package, of a store named as ``store``
    matches, left by a writer that is gone: one on this host that no longer runs, or, from
    another host, one older than ``STALE_TEMPORARY_S``. A folder without the exact name
    pattern and marker file is never stale."""
    match = TEMPORARY_NAME.fullmatch(tmp.name)
    if (match is None or store.fullmatch(match["store"]) is None
            or not (tmp / TEMPORARY_MARKER).is_file()):
        return False
    if match["host"] == socket.gethostname():
        return not _process_running(int(match["pid"]))
    return time.time() - tmp.stat().st_mtime > STALE_TEMPORARY_S


_ZARR_CHUNK = re.compile(r"\d+(\.\d+)*")
REMOVING_MARK = "removing"
"""Last part (eight letters, as ``TEMPORARY_NAME`` wants) of the name an entry takes while
``clear_cache`` deletes it: a temporary name, so that a removal cut short is finished as stale
by the next run, and the entry is never read half-deleted."""


def _holds_only_zarr(path: Path, variables: tuple[str, ...] | None = None) -> bool:
    """Whether the folder ``path`` holds a zarr (format 2) group and nothing else: its
    metadata files and arrays (named in ``variables``, when given) of metadata and chunks."""
    for entry in path.iterdir():
        if entry.name in (".zattrs", ".zgroup", ".zmetadata") and entry.is_file():
            continue
        if entry.is_symlink() or not entry.is_dir() or (variables is not None
                                                        and entry.name not in variables):
            return False
        if not all(part.is_file() and not part.is_symlink()
                   and (part.name in (".zarray", ".zattrs") or _ZARR_CHUNK.fullmatch(part.name))
                   for part in entry.iterdir()):
            return False
    return True


def entry_problem(path: Path) -> str | None:
    """Why the cache cannot confirm that it wrote the folder ``path`` (None when it did): an
    entry is named ``map-<key>.zarr``, holds a zarr group and nothing else, and its stored
    inputs (``_map_inputs``) hash to that key. Only such entries are ever removed by
    ``clear_cache``; a user's folder named alike, a store written there with ``maps --out``
    or an entry edited by hand are left."""
    match = ENTRY_NAME.fullmatch(path.name)
    if match is None:
        return "not named as the cache names its maps"
    if path.is_symlink() or not path.is_dir():
        return "not a folder"
    try:
        inputs = json.loads((path / ".zattrs").read_text()).get("inputs")
        if not isinstance(inputs, str):
            return "no stored inputs (not written by this cache, or by a release before 0.2)"
        if hashlib.sha256(inputs.encode()).hexdigest()[:24] != match["key"]:
            return "its stored inputs do not match its name"
        if not _holds_only_zarr(path):
            return "holds files other than the map's"
    except (OSError, ValueError, AttributeError) as err:
        return f"unreadable ({type(err).__name__})"
    return None


def _grid_text(grid: dict) -> str:
    """One entry's grid as the listing shows it."""
    return (f"{grid['n_r']} × {grid['n_vy']}, α {grid['alpha_min']:g}–{grid['alpha_max']:g}° "
            f"every {grid['alpha_step']:g}°, scanned by {grid.get('angle_stride', 1)}")


UNKNOWN_MODEL = {spec.name: "?" if spec.metadata["choices"] else np.nan
                 for spec in fields(SLIPParams)}
"""A model parameter a cache entry does not say: '?' for words, nan for numbers."""
ENTRY_COLUMNS = ["path", "energy", "grid", *MODEL_FIELDS, "version", "current", "cache_entry",
                 "note", "megabytes", "modified"]


def _entry_row(path: Path) -> dict:
    """One row of ``cache_entries``: what the folder ``path`` holds, as far as it can be read
    (``"?"`` and nan for what cannot)."""
    problem = entry_problem(path)
    row = {"path": str(path), "energy": np.nan, "grid": "?",
           **UNKNOWN_MODEL, "version": "?", "current": False, "cache_entry": problem is None, "note": problem or "",
           "megabytes": sum(f.stat().st_size for f in path.rglob("*") if f.is_file()) / 1e6,
           "modified": time.strftime("%Y-%m-%d %H:%M", time.gmtime(path.stat().st_mtime))}
    try:
        inputs = json.loads(zarr.open_group(str(path), mode="r").attrs["inputs"])
        grid, params = inputs.get("grid", {}), inputs.get("params", {})
        row.update(energy=float(inputs["E"]), version=str(inputs.get("version", "?")),
                   **{name: params.get(name, UNKNOWN_MODEL[name]) for name in MODEL_FIELDS})
        row["grid"] = _grid_text(grid)
        row["current"] = (problem is None and inputs.get("version") == __version__
                          and inputs.get("code") == CODE_DIGEST)
    except Exception as err:  # noqa: BLE001 — whatever an entry holds is listed, never a crash
        row["note"] = row["note"] or f"attributes unreadable ({type(err).__name__})"
    return row


def cache_entries(folder: str | Path | None = None) -> pd.DataFrame:
    """The maps in the cache ``folder`` (default: ``default_cache_dir()``), one row for each
    folder named ``map-*.zarr``: ``path``, ``energy`` [J], ``grid`` (n_r × n_vy, α range and
    step), one column per model parameter (``params.MODEL_FIELDS``, in the units of
    ``SLIPParams``; '?' where the entry does not say), ``version`` (of slipgait that wrote it), ``current`` (whether this slipgait can
    use it: same version and kernel code), ``cache_entry`` (whether the cache wrote it,
    ``entry_problem``), ``note`` (why not, or what could not be read), ``megabytes`` and
    ``modified`` (UTC). What cannot be read is listed with ``"?"`` and nan, never an error."""
    folder = default_cache_dir() if folder is None else Path(folder)
    rows = []
    for path in sorted(folder.glob(ENTRY_PATTERN)) if folder.is_dir() else ():
        if TEMPORARY_MARK in path.name or path.is_symlink() or not path.is_dir():
            continue
        with contextlib.suppress(OSError):  # removed meanwhile by another process
            rows.append(_entry_row(path))
    return pd.DataFrame(rows, columns=ENTRY_COLUMNS)


@dataclass(frozen=True)
class CacheClearing:
    """What ``clear_cache`` did: the entries it ``removed``, the ``megabytes`` they held, and
    what it ``left`` of what was asked (path → why: a folder the cache did not write, or one
    that could not be removed)."""

    removed: list[Path]
    megabytes: float
    left: dict[Path, str]

    def __repr__(self) -> str:
        return (f"CacheClearing(removed {len(self.removed)} map(s), {self.megabytes:.1f} MB; "
                f"left {len(self.left)})")


def _remove_entry(path: Path) -> None:
    """Delete one cache entry: renamed first to a temporary name (a read-only folder refuses
    that, and nothing is touched), then deleted.

    Raises
    ------
    OSError
        If it cannot be renamed or deleted; the reason is the error's.
    """
    doomed = path.with_name(f"{path.name}{TEMPORARY_MARK}{socket.gethostname()}-{os.getpid()}-"
                            f"{REMOVING_MARK}")
    (path / TEMPORARY_MARKER).write_text("a map being removed by slipgait\n")
    try:
        os.rename(path, doomed)
    except OSError:
        (path / TEMPORARY_MARKER).unlink(missing_ok=True)
        raise
    shutil.rmtree(doomed)


def clear_cache(folder: str | Path | None = None, stale_only: bool = False,
                older_than_days: float | None = None,
                version: str | None = None) -> CacheClearing:
    """Remove maps from the cache ``folder`` (default: ``default_cache_dir()``): all of them,
    or only those this slipgait cannot use (``stale_only``: another version or kernel code),
    and/or only those not modified for ``older_than_days`` days, and/or only those written by
    slipgait ``version``. Only entries the cache wrote (``entry_problem``) are removed; every
    other folder asked for is left and said in ``CacheClearing.left``, as is an entry that
    could not be removed (a read-only folder).

    Raises
    ------
    ValueError
        For a negative or non-finite ``older_than_days``.
    """
    if older_than_days is not None and not (np.isfinite(older_than_days)
                                            and older_than_days >= 0):
        raise ValueError(f"`older_than_days` must be a number of days >= 0, got "
                         f"{older_than_days!r}.")
    entries = cache_entries(folder)
    if stale_only:
        entries = entries[~entries.current.astype(bool)]
    if older_than_days is not None:
        cutoff = time.time() - 86400.0 * older_than_days
        entries = entries[[Path(path).stat().st_mtime < cutoff for path in entries.path]]
    if version is not None:
        entries = entries[entries.version == version]
    removed, megabytes, left = [], 0.0, {}
    for row in entries.itertuples():
        path = Path(row.path)
        if not row.cache_entry:
            left[path] = f"not written by the cache: {row.note}"
            continue
        try:
            _remove_entry(path)
        except OSError as err:
            left[path] = f"could not be removed: {err.strerror or err}"
            continue
        removed.append(path)
        megabytes += row.megabytes
    return CacheClearing(removed, megabytes, left)


def remove_stale_temporaries(folder: Path) -> list[Path]:
    """Remove the temporary stores of interrupted writers (killed before they could clean up)
    from the cache ``folder``; returns the removed paths."""
    removed = []
    for tmp in folder.glob(f"map-*.zarr{TEMPORARY_MARK}*"):
        try:
            stale = _is_stale(tmp)
        except OSError:  # removed meanwhile by its writer
            continue
        if stale:
            shutil.rmtree(tmp, ignore_errors=True)
            removed.append(tmp)
    return removed


def parse_energies(energies: ArrayLike | str) -> np.ndarray:
    """Distinct energies [J] from numbers or a string ``"780:900:10"`` (inclusive) or
    ``"780,800"`` (``params.parse_distinct``: each energy is one row of the maps).

    Raises
    ------
    ValueError
        If the text is malformed, no energy is given, or an energy is given twice.
    """
    return parse_distinct(energies, "energies", "J")


STEP_COST_S = (7e-6, 15e-6)
"""Time of one (state, angle) step of a map on one core [s], the range measured on the 2-core
machines of record (``benchmarks/compare_map_kernel.py``: 6.9–11.8 µs on feasible states of
the paper grid, 2026-12-18; their speed swings 2× from day to day)."""
STRIDED_SHARE = (0.6, 0.8)
"""Time of a map scanned by bands (``Grid.angle_stride`` > 1) over that of the full scan: 0.65
at 840 J and about 0.73 at 780 J on the paper grid (``compare_map_kernel.py --full``, side by
side, 2026-12-18)."""
MOVING_LEG_SHARE = (1.2, 1.9)
"""Time of a map with a swing leg that moves (``SLIPParams.swing_law_name`` not ``held``) over
the held leg's: 1.21–1.87× for both retraction laws at 50 deg/s, paper grid, 780 and 840 J
(docs/numerics.md, 'Why a retracting map costs more', 2026-12-23)."""


COMPILE_S = (50.0, 100.0)
"""Time [s] the step kernels take to compile before the first map of a fresh install (no
compiled copy on disk): 78 s for a quick-grid map whose steps take 1 s, measured with an empty
``NUMBA_CACHE_DIR`` (2026-12-23), 59–63 s under load before (issue #40)."""


def work_seconds(energies, grid: Grid, params: SLIPParams, threads: int | None,
                 compiling: bool = False) -> tuple[int, float, float]:
    """How much a map computation is: the feasible (state, angle) steps of ``energies`` [J]
    on ``grid``, and the least and most time [s] they take here (``STEP_COST_S`` over
    ``threads``, all cores when None, ``MOVING_LEG_SHARE`` more for a swing leg that moves;
    with ``compiling``, ``COMPILE_S`` first)."""
    import numba

    steps = 0
    for E in energies:
        r, vy = grid.axes(float(E), params)
        steps += int(np.count_nonzero(section.is_feasible(float(E), r[:, None], vy[None, :],
                                                          params))) * grid.alpha.size
    cores = threads or numba.config.NUMBA_NUM_THREADS
    share = STRIDED_SHARE if grid.angle_stride > 1 else (1.0, 1.0)
    law = MOVING_LEG_SHARE if params.swing_law_name != "held" else (1.0, 1.0)
    low, high = (steps * cost * part * moving / cores + (first if compiling else 0.0)
                 for cost, part, moving, first in zip(STEP_COST_S, share, law, COMPILE_S))
    return steps, low, high


def work_estimate(energies, grid: Grid, params: SLIPParams, threads: int | None,
                  compiling: bool = False) -> str:
    """One line saying how much a map computation is and about how long it takes here
    (``work_seconds``; with Dask pass None for ``threads`` and read it per worker), the
    compile of the step kernels included when they are ``compiling`` first."""
    import numba

    steps, low, high = work_seconds(energies, grid, params, threads, compiling)
    cores = threads or numba.config.NUMBA_NUM_THREADS
    name = ("Grid.paper()" if grid == Grid.paper() else "Grid.quick()" if grid == Grid.quick()
            else "this grid")
    count = len(energies)
    return (f"{count} return map{'s' if count > 1 else ''} to compute on {name} "
            f"({grid.n_r} × {grid.n_vy} states × {grid.alpha.size} angles, {steps:,} feasible "
            f"steps): about {duration_span(low, high)} on {cores} "
            f"thread{'s' if cores > 1 else ''} here"
            + (", compiling the step kernels first (once: later runs start at once)"
               if compiling else "") + "; each is cached for next time.")


def _say_work_estimate(missing, grid: Grid, params: SLIPParams, threads: int | None,
                       on_dask: bool) -> None:
    """Say ``work_estimate`` of the ``missing`` energies' maps, computed here on ``threads`` or
    ``on_dask`` (whose workers compile apart); when the map kernel compiles here first, the
    line says so and stands for the kernels' ``COMPILE_NOTE``."""
    from .kernels.stepmap import step_map_angles_batch
    from .step import compile_announced, compiles_first, kernel_model

    model = kernel_model(params)
    compiling = not on_dask and compiles_first(step_map_angles_batch, model)
    say(work_estimate(missing, grid, params, None if on_dask else threads, compiling))
    if compiling:
        compile_announced(model)


def duration_span(low: float, high: float) -> str:
    """A range of durations [s]: ``20–40 s``, ``4–9 min``, ``40 s–2 min`` (one value when both
    read alike)."""
    (a, unit_a), (b, unit_b) = _duration(low), _duration(high)
    if unit_a != unit_b:
        return f"{a} {unit_a}–{b} {unit_b}"
    return f"{a} {unit_a}" if a == b else f"{a}–{b} {unit_a}"


def _duration(seconds: float) -> tuple[str, str]:
    """A duration [s] as (number, unit): seconds below 90 s, minutes below 90 min, else
    hours."""
    if seconds < 90:
        return f"{max(seconds, 1):.0f}", "s"
    if seconds < 5400:
        return f"{seconds / 60:.0f}", "min"
    return f"{seconds / 3600:.1f}", "h"


def compute_maps(energies: ArrayLike | str, grid: Grid | None = None,
                 params: SLIPParams | None = None,
                 options: SolverOptions | None = None, cache_dir: str | Path | None = None,
                 threads: int | None = None, progress: bool | None = None,
                 use_cache: bool = True, executor: str | None = None,
                 scheduler: str | None = None) -> xr.Dataset:
    """Return maps of P_alpha over a grid of states and angles at each energy.

    Parameters
    ----------
    energies : array_like or str
        Total energies [J], e.g. ``[780, 790]`` or ``"780:900:10"`` (inclusive).
    grid : Grid, optional
        State and angle grid; ``Grid.paper()`` by default.
    params : SLIPParams, optional
        Model parameters (the paper preset by default).
    options : SolverOptions, optional
        Solver options (the defaults by default).
    cache_dir : path, optional
        Cache folder; default ``$SLIPGAIT_CACHE_DIR`` or the user's cache folder.
    threads : int, optional
        Numba threads per block (default: all cores; 1 per Dask task).
    progress : bool, optional
        Show a progress bar with ETA, after a line estimating the work; default: where a
        person watches (a terminal or a notebook), not in logs or CI (``progress.watched``).
    use_cache : bool
        Read and write the cache (default True).
    executor : {"local", "dask"}, optional
        Where the blocks of (energy, r rows) run: here on numba threads, or on Dask workers.
        Both give the same Dataset bit for bit. Default: "dask" when a ``scheduler`` is
        given, else "local" (``check_executor``).
    scheduler : str, optional
        With ``executor="dask"``: address of a running scheduler ("tcp://host:port"); by
        default the current ``distributed.Client`` or, if none, a LocalCluster of one worker
        process per core for this call.

    Returns
    -------
    xarray.Dataset
        Dims ``(energy, r_index, vy_index, alpha)``; variables ``outcome`` (int8 ``Outcome``
        codes with CF flags, ``INFEASIBLE`` outside S), ``r_next`` [m], ``vy_next`` [m/s]
        (nan where the step failed); coordinates ``r(energy, r_index)`` [m],
        ``vy(energy, vy_index)`` [m/s], ``alpha`` [deg], ``energy`` [J]; attrs with every
        input.

    Raises
    ------
    ValueError
        For an energy given twice or out of range, an output larger than this machine's
        memory, a thread count this machine does not allow (checked even when every energy is
        cached), an unknown executor, or an unreachable (or non-Dask) scheduler.
    TypeError
        For a ``grid``, ``params`` or ``options`` of the wrong type.

    Notes
    -----
    Each energy is stored as its own zarr store, named by a hash of all inputs and the package
    version, written atomically with a checksum of every byte a load uses and the inputs that
    made it. Identical inputs load instead of recomputing, changed inputs never reuse stale
    data, an interrupted run keeps the energies it finished (the temporary stores of killed
    writers are removed by the next run), a damaged entry is recomputed with a warning, and a
    cache folder that cannot be written gives one warning and no caching. With Dask the
    blocks come back to this process, which alone writes the cache (workers need no shared
    disk); concurrent writers of one entry (several processes or sweeps) cannot tear it: each
    writes a private temporary store and renames it into place, the first one winning.

    Examples
    --------
    >>> import slipgait as sg
    >>> maps = sg.compute_maps([840.0], sg.Grid.quick(), progress=False)
    >>> maps["outcome"].dims
    ('energy', 'r_index', 'vy_index', 'alpha')
    """
    executor = check_executor(executor, scheduler)
    check_threads(threads)  # also when every energy comes from the cache
    grid = check_instance(grid, Grid, "grid")
    params = check_instance(params, SLIPParams, "params")
    check_conserves_energy(params)
    options = check_instance(options, SolverOptions, "options")
    values = check_energy(parse_energies(energies), params)
    shape = (values.size, grid.n_r, grid.n_vy, grid.alpha.size)
    _check_memory(shape)
    folder = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    cache = _Cache(folder, grid, params, options) if use_cache else None
    # Filled energy by energy, so memory holds the output and one energy's map, no more.
    arrays = {"outcome": np.empty(shape, dtype=np.int8), "r_next": np.empty(shape),
              "vy_next": np.empty(shape), "r": np.empty((values.size, grid.n_r)),
              "vy": np.empty((values.size, grid.n_vy))}
    position = {float(E): index for index, E in enumerate(values)}
    with map_progress(len(values) * grid.n_r, enabled=progress) as advance:
        missing = []
        for E in position:
            ds = cache.load(E) if cache else None
            if ds is None:
                missing.append(E)
                continue
            _fill(arrays, position[E], ds)
            advance(grid.n_r)
        if missing and wanted(progress):
            _say_work_estimate(missing, grid, params, threads, on_dask=executor == "dask")
        if executor == "dask":
            computed = _compute_dask(missing, grid, params, options, threads, advance, scheduler,
                                     progress)
        else:
            computed = _compute_local(missing, grid, params, options, threads, advance)
        for E, ds in computed:
            if cache:
                cache.store(E, ds)
            _fill(arrays, position[E], ds)
            del ds  # not held while the next energy is computed
    result = _maps_dataset(values, arrays["r"], arrays["vy"], grid.alpha, arrays["outcome"],
                           arrays["r_next"], arrays["vy_next"])
    return result.assign_attrs(_map_attrs(grid, params, options))


class _Cache:
    """The cache folder of one grid, parameter set and solver options: loads and stores energy
    maps; a folder that cannot be written (read-only, full) degrades, with one warning, to
    computing without storing."""

    def __init__(self, folder: Path, grid: Grid, params: SLIPParams, options: SolverOptions):
        self.folder, self.grid, self.params, self.options = folder, grid, params, options
        self.writable = True
        if folder.is_dir():
            remove_stale_temporaries(folder)

    def _entry(self, E: float) -> tuple[Path, str]:
        key = map_key(E, self.grid, self.params, self.options)
        return (self.folder / f"map-{key}.zarr",
                _map_inputs(E, self.grid, self.params, self.options))

    def load(self, E: float) -> xr.Dataset | None:
        return _load_cached(*self._entry(E))

    def store(self, E: float, ds: xr.Dataset) -> None:
        if not self.writable:
            return
        try:
            _store(ds, *self._entry(E))
        except OSError as err:
            self.writable = False
            warnings.warn(f"Cannot write the map cache in {self.folder} ({err.strerror or err});"
                          " computing without caching.", RuntimeWarning, stacklevel=3)


def _check_memory(shape: tuple[int, ...]) -> None:
    """Refuse an output that cannot fit in half this machine's memory (17 bytes a grid
    point)."""
    check_fits_in_memory(17 * math.prod(shape), f"The maps ({shape[0]} energies × "
                         f"{math.prod(shape[1:]):,} grid points)",
                         "give fewer energies or a coarser grid")


def _fill(arrays: dict, index: int, ds: xr.Dataset) -> None:
    """Copy one energy's map into row ``index`` of the output arrays."""
    for name, target in arrays.items():
        target[index] = ds[name].values[0]


def write_maps(ds: xr.Dataset, path: str | Path) -> Path:
    """Write maps to the zarr store ``path``, replacing only a map store written before.

    The new store is written beside ``path`` and renamed into place, so an interrupted write
    leaves the previous store whole; a write killed outright is finished by the next one
    (``recover_store``).

    Raises
    ------
    ValueError
        If ``path`` does not end in ``.zarr``, or exists and is not a slipgait map store holding
        nothing else (a user's folder, the cache folder): it is never deleted.
    """
    path = check_maps_target(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    recover_store(path)
    tmp = _temporary_folder(path, "maps being written")
    try:
        ds.to_zarr(tmp / "new.zarr", mode="w", zarr_format=2, consolidated=True)
        with interrupts_held():  # the old store moves aside and the new one in, both
            if path.exists():
                os.replace(path, tmp / "old.zarr")
            os.replace(tmp / "new.zarr", path)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return path


def recover_store(path: Path) -> Path | None:
    """Finish what a ``write_maps`` to ``path`` killed outright (SIGKILL, a power cut) left
    beside it: if it was killed between moving the old store aside and the new one in, the old
    store is put back; the temporary folder is removed. Returns the restored store, if any."""
    restored = None
    name = re.compile(re.escape(path.name))
    for tmp in sorted(path.parent.glob(f"{glob.escape(path.name)}{TEMPORARY_MARK}*")):
        try:
            if not _is_stale(tmp, name):
                continue
            if not path.exists() and _is_map_store(tmp / "old.zarr"):
                os.replace(tmp / "old.zarr", path)
                restored = path
        except OSError:  # removed meanwhile by its writer
            continue
        shutil.rmtree(tmp, ignore_errors=True)
    return restored


def check_maps_target(path: str | Path, name: str = "out") -> Path:
    """``path`` if ``write_maps`` may write there (see its Raises), checked before the work."""
    from .outputs import check_output_folder

    path = check_output_folder(path, name)
    if path.suffix != ".zarr":
        raise ValueError(f"`{name}` must end in .zarr, got {str(path)!r}.")
    if path.exists() and not _is_map_store(path):
        raise ValueError(f"`{name}` {str(path)!r} exists and is not a slipgait map store (or "
                         "holds other files); it is left untouched: choose another path.")
    return path


def _is_map_store(path: Path) -> bool:
    """Whether ``path`` is a zarr store of maps written by slipgait and holds nothing else."""
    try:
        attrs = json.loads((path / ".zattrs").read_text())
        return ("slipgait_version" in attrs and "grid_n_r" in attrs
                and _holds_only_zarr(path, MAP_VARIABLES + MAP_COORDINATES))
    except (OSError, ValueError):
        return False


def select(ds: xr.Dataset, name: str, **indexers) -> xr.Dataset:
    """``ds.sel(**indexers)`` of a Dataset passed as argument ``name``.

    Raises
    ------
    TypeError
        If ``ds`` is not an ``xarray.Dataset``.
    ValueError
        If it lacks a dimension or one of the values asked for (listing those it has).
    """
    if not isinstance(ds, xr.Dataset):
        raise TypeError(f"`{name}` must be an xarray.Dataset (from compute_maps or "
                        f"compute_regions), got {type(ds).__name__}.")
    for dim, value in indexers.items():
        if dim not in ds.dims:
            raise ValueError(f"`{name}` has no `{dim}` dimension; pass the Dataset of "
                             "compute_maps or compute_regions.")
        have = ds[dim].values
        if not np.all(np.isin(np.atleast_1d(value), have)):
            raise ValueError(f"`{name}` has no {dim} = {value!r}; it has "
                             f"{', '.join(f'{v:g}' for v in have)}.")
    return ds.sel(**indexers)


def stack_energies(datasets: list[xr.Dataset]) -> xr.Dataset:
    """Concatenate per-energy datasets along ``energy``; ``r`` and ``vy`` always get the energy
    dimension (each energy has its own axes), even for a single energy."""
    stacked = []
    for ds in datasets:
        E = np.atleast_1d(ds["energy"].values)
        ds = ds.drop_vars("energy").expand_dims(energy=E)
        stacked.append(ds.assign_coords(r=ds["r"].expand_dims(energy=E),
                                        vy=ds["vy"].expand_dims(energy=E)))
    return xr.concat(stacked, dim="energy", coords="minimal", compat="equals", join="exact")


def outcome_fractions(ds: xr.Dataset) -> "pandas.DataFrame":  # noqa: F821
    """Fraction of each outcome among the feasible (state, angle) points, per energy."""
    import pandas as pd

    rows = []
    for E in ds.energy.values:
        codes = ds["outcome"].sel(energy=E).values
        feasible = codes[codes != Outcome.INFEASIBLE]
        row = {"energy": float(E), "feasible_points": int(feasible.size)}
        for outcome in Outcome:
            if outcome != Outcome.INFEASIBLE:
                row[outcome.label] = float(np.mean(feasible == outcome)) if feasible.size else 0.0
        rows.append(row)
    return pd.DataFrame(rows)

"""Return maps of P_alpha over grids of (energy, r, v_y, alpha): computed, cached on disk, reused.

Owns the ``Grid`` description, the map ``xarray.Dataset`` and its zarr cache (one store per
energy, written atomically and checksummed). Calls ``step.step_angles``; knows no set theory.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import shutil
import tempfile
import warnings
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import platformdirs
import xarray as xr

from ._version import __version__
from .kernels.codes import Outcome
from .params import SLIPParams, SolverOptions, check_number
from .section import check_energy, r_range, vy_limit
from .step import step_angles

CACHE_ENV = "SLIPGAIT_CACHE_DIR"
"""Environment variable that overrides the cache folder."""
ROWS_PER_BLOCK = 8
"""Grid rows in r computed per call of the kernels: the unit of progress (and of the progress
bar), a few seconds of work on the paper grid."""
MAP_VARIABLES = ("outcome", "r_next", "vy_next")
EXECUTORS = ("local", "dask")
SCHEDULER_TIMEOUT_S = 10
"""Seconds to wait for a Dask scheduler given by address before giving up."""
CACHE_FORMAT = 2
"""Layout of a stored energy map (part of the cache key): bump it when the layout changes."""


@dataclass(frozen=True)
class Grid:
    """Grid of states on S and angles of attack for return maps.

    For each energy the r axis spans ``section.r_range(E)`` and the v_y axis
    ``[-vy_limit(E), vy_limit(E)]`` (the feasible region shrinks with energy, so each energy has
    its own axes); points outside the feasible region are marked, not computed.

    Parameters
    ----------
    n_r, n_vy : int
        Points on the r and v_y axes, in [2, 2001].
    alpha_min, alpha_max : float
        Range of the angle axis [deg], within (0, 90].
    alpha_step : float
        Spacing of the angle axis [deg], in (0, 10].
    """

    n_r: int = 121
    n_vy: int = 121
    alpha_min: float = 45.0
    alpha_max: float = 90.0
    alpha_step: float = 0.1

    def __post_init__(self) -> None:
        for name in ("n_r", "n_vy"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or not 2 <= value <= 2001:
                raise ValueError(f"`{name}` must be an integer in [2, 2001], got {value!r}.")
        check_number("alpha_min", self.alpha_min, "deg", 0.0, 90.0)
        check_number("alpha_max", self.alpha_max, "deg", 0.0, 90.0)
        check_number("alpha_step", self.alpha_step, "deg", 0.0, 10.0)
        if self.alpha_max < self.alpha_min:
            raise ValueError(f"`alpha_max` ({self.alpha_max!r} deg) must not be below "
                             f"`alpha_min` ({self.alpha_min!r} deg).")

    @classmethod
    def paper(cls) -> Grid:
        """The default: 121 × 121 states, α from 45° to 90° every 0.1°."""
        return cls()

    @classmethod
    def quick(cls) -> Grid:
        """A coarse grid for tests and previews: 31 × 31 states, α every 0.5°."""
        return cls(n_r=31, n_vy=31, alpha_step=0.5)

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


def map_key(E: float, grid: Grid, params: SLIPParams, options: SolverOptions) -> str:
    """Cache key of one energy's map: a hash of every input and the package version."""
    inputs = {"E": float(E), "grid": asdict(grid), "params": params.as_dict(),
              "options": options.as_dict(), "version": __version__,
              "format": CACHE_FORMAT}
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()[:24]


def _checksum(ds: xr.Dataset) -> str:
    """Digest of the map arrays, stored with them and checked on load."""
    digest = hashlib.sha256()
    for name in MAP_VARIABLES:
        digest.update(np.ascontiguousarray(ds[name].values).tobytes())
    return digest.hexdigest()


def _map_attrs(grid: Grid, params: SLIPParams, options: SolverOptions) -> dict:
    """Every input of a map, as flat JSON-friendly attrs."""
    attrs = {f"param_{k}": v for k, v in params.as_dict().items()}
    attrs |= {f"solver_{k}": v for k, v in options.as_dict().items()}
    attrs |= {f"grid_{k}": v for k, v in asdict(grid).items()}
    attrs |= {"slipgait_version": __version__,
              "outcome_codes": json.dumps({o.name: int(o) for o in Outcome})}
    return attrs


def _block_rows(grid: Grid) -> list[tuple[int, int]]:
    """The (start, stop) row ranges in r of the blocks an energy is computed in."""
    return [(start, min(start + ROWS_PER_BLOCK, grid.n_r))
            for start in range(0, grid.n_r, ROWS_PER_BLOCK)]


def compute_block(E: float, rows: tuple[int, int], grid: Grid, params: SLIPParams,
                  options: SolverOptions, threads: int | None):
    """The map of the r rows ``rows = (start, stop)`` at energy E: the unit of work of every
    executor. Returns ``(outcome, r_next, vy_next)``, each (stop − start, n_vy, n_alpha)."""
    r_axis, vy_axis = grid.axes(E, params)
    start, stop = rows
    return step_angles(E, r_axis[start:stop, None], vy_axis[None, :], grid.alpha, params,
                       options, threads)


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
            yield compute_block(E, rows, grid, params, options, threads)
            advance(rows[1] - rows[0])

    for E in energies:  # each block goes into place as it is computed
        yield E, _energy_from_blocks(E, grid, params, blocks(E))


@contextlib.contextmanager
def dask_client(scheduler: str | None):
    """A Dask client: to ``scheduler`` ("tcp://host:port") if given, else the current client,
    else a LocalCluster of one single-threaded worker process per core, closed afterwards."""
    from distributed import Client, LocalCluster

    if scheduler is None:
        try:
            current = Client.current()
        except ValueError:  # no client in this process
            current = None
        if current is not None:
            yield current
            return
        with LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            yield client
        return
    try:
        client = Client(scheduler, timeout=SCHEDULER_TIMEOUT_S)
    except (OSError, TimeoutError) as err:
        raise ValueError(f"Cannot reach the Dask scheduler at {scheduler!r}: {err}") from err
    with client:
        yield client


def _compute_dask(energies, grid, params, options, threads, advance, scheduler):
    """Yield ``(E, map)`` as the blocks of each energy come back from Dask workers.

    Every block of every energy is submitted at once (the workers stay busy across energies);
    an energy is yielded, to be stored by the caller, as soon as all its blocks are back. A
    worker that dies loses its blocks, which Dask computes again elsewhere.
    """
    from distributed import as_completed

    rows = _block_rows(grid)
    with dask_client(scheduler) as client:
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
        {"outcome": (dims, outcome, {"long_name": "outcome code of the step (slipgait.Outcome)"}),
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


def _load_cached(path: Path) -> xr.Dataset | None:
    """A stored energy map, or None (with a warning) if missing, unreadable or damaged."""
    if not path.exists():
        return None
    try:
        ds = xr.open_zarr(path).load()
        problem = None if ds.attrs.get("checksum") == _checksum(ds) else "checksum mismatch"
    except Exception as err:  # any failure to read is a damaged entry, never valid data
        problem = f"unreadable: {err}"
    if problem is None:
        return ds
    warnings.warn(f"Damaged cache entry {path} ({problem}); recomputing it.", RuntimeWarning,
                  stacklevel=3)
    shutil.rmtree(path, ignore_errors=True)
    return None


def _store(ds: xr.Dataset, path: Path) -> None:
    """Write an energy map atomically: to a temporary folder, then rename into place."""
    path.parent.mkdir(parents=True, exist_ok=True)
    ds = ds.assign_attrs(checksum=_checksum(ds))
    tmp = Path(tempfile.mkdtemp(prefix=path.name + ".", dir=path.parent))
    try:
        ds.to_zarr(tmp / "store.zarr", mode="w", zarr_format=2)
        try:
            os.replace(tmp / "store.zarr", path)
        except OSError:  # another writer renamed its identical entry into place first
            if not path.exists():
                raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def parse_energies(energies) -> np.ndarray:
    """Energies [J] from numbers or a string ``"780:900:10"`` (inclusive) or ``"780,800"``."""
    if isinstance(energies, str):
        text = energies.strip()
        try:
            if ":" in text:
                start, stop, step = (float(x) for x in text.split(":"))
                if step <= 0:
                    raise ValueError
                values = np.arange(start, stop + step / 2, step)
            else:
                values = np.array([float(x) for x in text.split(",") if x.strip()])
        except ValueError as err:
            raise ValueError(f"`energies` must be 'start:stop:step' or comma-separated numbers "
                             f"[J], got {energies!r}.") from err
    else:
        values = np.atleast_1d(np.asarray(energies, dtype=float))
    if values.size == 0:
        raise ValueError("`energies` needs at least one energy [J].")
    return values


def compute_maps(energies, grid: Grid | None = None, params: SLIPParams | None = None,
                 options: SolverOptions | None = None, cache_dir: str | Path | None = None,
                 threads: int | None = None, progress: bool = False,
                 use_cache: bool = True, executor: str = "local",
                 scheduler: str | None = None) -> xr.Dataset:
    """Return maps of P_alpha over a grid of states and angles at each energy.

    Parameters
    ----------
    energies : array_like or str
        Total energies [J], e.g. ``[780, 790]`` or ``"780:900:10"`` (inclusive).
    grid : Grid, optional
        State and angle grid; ``Grid.paper()`` by default.
    params, options : optional
        Model parameters and solver options (paper preset and defaults).
    cache_dir : path, optional
        Cache folder; default ``$SLIPGAIT_CACHE_DIR`` or the user's cache folder.
    threads : int, optional
        Numba threads per block (default: all cores; 1 per Dask task).
    progress : bool
        Show a progress bar with ETA.
    use_cache : bool
        Read and write the cache (default True).
    executor : {"local", "dask"}
        Where the blocks of (energy, r rows) run: here on numba threads, or on Dask workers.
        Both give the same Dataset bit for bit.
    scheduler : str, optional
        With ``executor="dask"``: address of a running scheduler ("tcp://host:port"); by
        default the current ``distributed.Client`` or, if none, a LocalCluster of one worker
        process per core for this call.

    Returns
    -------
    xarray.Dataset
        Dims ``(energy, r_index, vy_index, alpha)``; variables ``outcome`` (int8 ``Outcome``
        codes, ``INFEASIBLE`` outside S), ``r_next`` [m], ``vy_next`` [m/s] (nan where the
        step failed); coordinates ``r(energy, r_index)`` [m], ``vy(energy, vy_index)`` [m/s],
        ``alpha`` [deg], ``energy`` [J]; attrs with every input.

    Notes
    -----
    Each energy is stored as its own zarr store, named by a hash of all inputs and the package
    version, written atomically with a checksum. Identical inputs load instead of recomputing,
    changed inputs never reuse stale data, an interrupted run keeps the energies it finished,
    and a damaged entry is recomputed with a warning. With Dask the blocks come back to this
    process, which alone writes the cache (workers need no shared disk); concurrent writers of
    one entry (several processes or sweeps) cannot tear it: each writes a private temporary
    store and renames it into place, the first one winning.
    """
    from .progress import map_progress

    if executor not in EXECUTORS:
        raise ValueError(f"`executor` must be one of {', '.join(EXECUTORS)}, got {executor!r}.")
    if scheduler is not None and executor != "dask":
        raise ValueError("`scheduler` needs executor='dask'.")
    grid = grid or Grid.paper()
    params = params or SLIPParams()
    options = options or SolverOptions()
    values = check_energy(parse_energies(energies), params)
    folder = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    # Filled energy by energy, so memory holds the output and one energy's map, no more.
    shape = (values.size, grid.n_r, grid.n_vy, grid.alpha.size)
    arrays = {"outcome": np.empty(shape, dtype=np.int8), "r_next": np.empty(shape),
              "vy_next": np.empty(shape), "r": np.empty((values.size, grid.n_r)),
              "vy": np.empty((values.size, grid.n_vy))}
    paths = {float(E): folder / f"map-{map_key(E, grid, params, options)}.zarr" for E in values}
    position = {float(E): index for index, E in enumerate(values)}
    with map_progress(len(values) * grid.n_r, enabled=progress) as advance:
        missing = []
        for E, path in paths.items():
            ds = _load_cached(path) if use_cache else None
            if ds is None:
                missing.append(E)
                continue
            _fill(arrays, position[E], ds)
            advance(grid.n_r)
        if executor == "dask":
            computed = _compute_dask(missing, grid, params, options, threads, advance, scheduler)
        else:
            computed = _compute_local(missing, grid, params, options, threads, advance)
        for E, ds in computed:
            if use_cache:
                _store(ds, paths[E])
            _fill(arrays, position[E], ds)
            del ds  # not held while the next energy is computed
    result = _maps_dataset(values, arrays["r"], arrays["vy"], grid.alpha, arrays["outcome"],
                           arrays["r_next"], arrays["vy_next"])
    return result.assign_attrs(_map_attrs(grid, params, options))


def _fill(arrays: dict, index: int, ds: xr.Dataset) -> None:
    """Copy one energy's map into row ``index`` of the output arrays."""
    for name, target in arrays.items():
        target[index] = ds[name].values[0]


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

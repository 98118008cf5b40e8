"""Return maps of P_alpha over grids of (energy, r, v_y, alpha): computed, cached on disk, reused.

Owns the ``Grid`` description, the map ``xarray.Dataset`` and its zarr cache (one store per
energy, written atomically and checksummed). Calls ``step.step_batch``; knows no set theory.
"""

from __future__ import annotations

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
from .step import step_batch

CACHE_ENV = "SLIPGAIT_CACHE_DIR"
"""Environment variable that overrides the cache folder."""
ROWS_PER_BLOCK = 8
"""Grid rows in r computed per call of the kernels: the unit of progress (and of the progress
bar), a few seconds of work on the paper grid."""
MAP_VARIABLES = ("outcome", "r_next", "vy_next")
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


def _compute_energy(E: float, grid: Grid, params: SLIPParams, options: SolverOptions,
                    threads: int | None, advance) -> xr.Dataset:
    """The map at one energy, block by block of r rows; ``advance(n)`` reports rows done."""
    r_axis, vy_axis = grid.axes(E, params)
    alpha = grid.alpha
    shape = (1, grid.n_r, grid.n_vy, alpha.size)
    outcome = np.empty(shape, dtype=np.int8)
    r_next, vy_next = np.empty(shape), np.empty(shape)
    for start in range(0, grid.n_r, ROWS_PER_BLOCK):
        rows = slice(start, min(start + ROWS_PER_BLOCK, grid.n_r))
        block = step_batch(E, r_axis[rows, None, None], vy_axis[None, :, None],
                           alpha[None, None, :], params, options, threads)
        outcome[0, rows], r_next[0, rows], vy_next[0, rows] = block
        advance(rows.stop - rows.start)
    return _maps_dataset(np.array([E]), r_axis[None], vy_axis[None], alpha, outcome, r_next,
                         vy_next)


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
        os.replace(tmp / "store.zarr", path)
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
                 use_cache: bool = True) -> xr.Dataset:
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
        Numba threads (default: all cores).
    progress : bool
        Show a progress bar with ETA.
    use_cache : bool
        Read and write the cache (default True).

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
    and a damaged entry is recomputed with a warning.
    """
    from .progress import map_progress

    grid = grid or Grid.paper()
    params = params or SLIPParams()
    options = options or SolverOptions()
    values = check_energy(parse_energies(energies), params)
    folder = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    # Filled energy by energy, so memory holds the output and one energy's map, no more.
    shape = (values.size, grid.n_r, grid.n_vy, grid.alpha.size)
    outcome = np.empty(shape, dtype=np.int8)
    r_next, vy_next = np.empty(shape), np.empty(shape)
    r_axes, vy_axes = np.empty((values.size, grid.n_r)), np.empty((values.size, grid.n_vy))
    with map_progress(len(values) * grid.n_r, enabled=progress) as advance:
        for index, E in enumerate(values):
            path = folder / f"map-{map_key(E, grid, params, options)}.zarr"
            ds = _load_cached(path) if use_cache else None
            if ds is None:
                ds = _compute_energy(float(E), grid, params, options, threads, advance)
                if use_cache:
                    _store(ds, path)
            else:
                advance(grid.n_r)
            for target, name in ((outcome, "outcome"), (r_next, "r_next"),
                                 (vy_next, "vy_next"), (r_axes, "r"), (vy_axes, "vy")):
                target[index] = ds[name].values[0]
            del ds
    result = _maps_dataset(values, r_axes, vy_axes, grid.alpha, outcome, r_next, vy_next)
    return result.assign_attrs(_map_attrs(grid, params, options))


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

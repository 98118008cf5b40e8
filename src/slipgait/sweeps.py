"""Parameter sweeps beyond the paper: how the transition energy, the robust areas and the Froude
range of robust gaits move with leg stiffness, body mass, leg length or energy.

For each value of the swept parameter: return maps (``maps.compute_maps``, on the local or the
Dask executor), regions at Δα, symmetric gaits with their robust flag at each energy, then the
transition energy where the speeds of symmetric robust walking and running meet (paper §3.1).
"""

from __future__ import annotations

import contextlib
import dataclasses
from pathlib import Path

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from .codes import Gait
from .study import PAPER
from .gaits import robust_froude_range, symmetric_gaits, transition_energy
from .maps import Grid, check_executor, compute_maps, dask_client, parse_energies
from .params import SLIPParams, SolverOptions, check_instance
from .regions import check_delta_alpha, compute_regions
from .section import check_energy

SWEEP_PARAMETERS = {"k": ("leg stiffness k", "N/m"), "m": ("body mass m", "kg"),
                    "r0": ("leg rest length r0", "m"), "energy": ("energy E", "J")}
"""Parameters a sweep may vary: name → (description, unit)."""
ENERGY_DECIMALS = 9
"""Scaled energies are rounded to this many decimals [J], so that a factor of one gives back
the very energies asked for (and their cached maps)."""
GAIT_NAMES = tuple(gait.value for gait in Gait)


def sweep_energies(energies: ArrayLike | str, params: SLIPParams, scale: bool) -> np.ndarray:
    """Energies [J] of one parameter set: ``energies`` as given, or, with ``scale``, multiplied
    by m·g·r0 of ``params`` over that of the paper preset, so that a heavier or taller model is
    studied over the same range of E / (m·g·r0)."""
    values = parse_energies(energies)
    if not scale:
        return values
    paper = SLIPParams()
    factor = (params.m * params.g * params.r0) / (paper.m * paper.g * paper.r0)
    return np.round(values * factor, ENERGY_DECIMALS)


def parse_values(text: str) -> np.ndarray:
    """Sweep values from ``"10000:40000:5000"`` (inclusive) or ``"1e4,2e4"``."""
    try:
        return parse_energies(text)
    except ValueError as err:
        raise ValueError(f"`values` must be 'start:stop:step' or comma-separated numbers, got "
                         f"{text!r}.") from err


def sweep(parameter: str, values: ArrayLike | str,
          energies: ArrayLike | str = PAPER.energies, delta_alpha: float = 1.0,
          grid: Grid | None = None, params: SLIPParams | None = None,
          options: SolverOptions | None = None, scale_energies: bool = True,
          executor: str | None = None, scheduler: str | None = None,
          cache_dir: str | Path | None = None, threads: int | None = None,
          progress: bool | None = None) -> xr.Dataset:
    """Sweep one model parameter (or the energy) and follow the robust gaits.

    Parameters
    ----------
    parameter : {"k", "m", "r0", "energy"}
        What varies: stiffness [N/m], mass [kg], rest length [m], or the energy [J] itself.
    values : array_like or str
        Its values, e.g. ``"10000:40000:5000"`` (inclusive) or a sequence.
    energies : array_like or str
        Energies [J] studied at each value (ignored for ``parameter="energy"``), by default
        780–900 J every 10 J.
    delta_alpha : float
        Δα [deg] of the robust regions.
    grid : Grid, optional
        Grid of the maps (``Grid.quick()`` by default: a sweep computes many maps).
    params : SLIPParams, optional
        Base model parameters, the swept one replaced (the paper preset by default).
    options : SolverOptions, optional
        Solver options (the defaults by default).
    scale_energies : bool
        Scale ``energies`` by m·g·r0 relative to the paper preset at each value (see
        ``sweep_energies``); it changes nothing for a stiffness sweep.
    executor : {"local", "dask"}, optional
        As for ``compute_maps``; with Dask the symmetric-gait searches run on the workers too.
    scheduler : str, optional
        As for ``compute_maps``: a Dask scheduler address (selects the Dask executor).
    cache_dir : path, optional
        As for ``compute_maps``: the maps' cache folder.
    threads : int, optional
        As for ``compute_maps``: numba threads (default: all cores).
    progress : bool, optional
        As for ``compute_maps``: a progress bar while maps are computed.

    Returns
    -------
    xarray.Dataset
        Dims ``(value, energy_index)`` with coordinates ``value`` (the parameter, its unit in
        attrs) and ``energy(value, energy_index)`` [J]: ``fraction_robust_<gait>`` (of the
        feasible area of S), ``froude_min_<gait>``/``froude_max_<gait>`` over the robust
        regions, ``speed_walk``/``speed_run`` (fastest symmetric robust gait, v_x on S [m/s]),
        and ``transition_energy`` (value) [J]; for an energy sweep, the one crossing over all
        values, repeated.
    """
    if parameter not in SWEEP_PARAMETERS:
        raise ValueError(f"`parameter` must be one of {', '.join(SWEEP_PARAMETERS)}, got "
                         f"{parameter!r}.")
    executor = check_executor(executor, scheduler)
    values = parse_values(values) if isinstance(values, str) else np.atleast_1d(
        np.asarray(values, dtype=float))
    if values.size == 0:
        raise ValueError("`values` needs at least one value.")
    grid = check_instance(grid, Grid, "grid", Grid.quick)
    check_delta_alpha([delta_alpha], grid.alpha_span, grid.delta_alpha_floor)
    base = check_instance(params, SLIPParams, "params")
    cases = _cases(parameter, values, energies, base, scale_energies)
    client = (dask_client(scheduler, progress) if executor == "dask" else
              contextlib.nullcontext())
    with client:
        rows = [_one_value(case_params, case_energies, delta_alpha, grid, options, executor,
                           cache_dir, threads, progress)
                for case_params, case_energies in cases]
    return _sweep_dataset(parameter, values, rows)


def _cases(parameter, values, energies, base: SLIPParams, scale: bool):
    """(parameters, energies) of each value; invalid values fail here, before any work."""
    if parameter == "energy":
        return [(base, check_energy(np.array([value]), base)) for value in values]
    cases = []
    for value in values:
        case = dataclasses.replace(base, **{parameter: float(value)})
        cases.append((case, check_energy(sweep_energies(energies, case, scale), case)))
    return cases


def _one_value(params, energies, delta_alpha, grid, options, executor, cache_dir, threads,
               progress) -> dict:
    """Robust areas, Froude ranges, fastest robust gaits and gait tables at one parameter set."""
    maps = compute_maps(energies, grid, params, options, cache_dir=cache_dir, threads=threads,
                        progress=progress, executor=executor)
    regions = compute_regions(maps, [delta_alpha])
    froude = robust_froude_range(regions, params).isel(delta_alpha=0)
    tables = _gait_tables(regions, params, options, grid, delta_alpha, executor)
    one = regions.isel(delta_alpha=0)
    row = {"energy": maps["energy"].values, "tables": tables}
    for gait in GAIT_NAMES:
        row[f"fraction_robust_{gait}"] = one[f"fraction_robust_{gait}"].values
    for gait in (Gait.WALK, Gait.RUN):
        for bound in ("min", "max"):
            row[f"froude_{bound}_{gait}"] = froude[f"froude_{bound}_{gait}"].values
        row[f"speed_{gait}"] = np.array([_fastest(tables[E], gait) for E in sorted(tables)])
    return row


def _gait_tables(regions, params, options, grid, delta_alpha, executor) -> dict:
    """Symmetric gaits with the robust flag at each energy, on the Dask workers if asked."""
    energies = [float(E) for E in regions["energy"].values]
    arguments = [(E, "all", params, options, grid.n_r, grid, regions.sel(energy=[E]),
                  delta_alpha) for E in energies]
    if executor == "dask":
        from distributed import get_client

        client = get_client()
        futures = [client.submit(symmetric_gaits, *args, pure=False) for args in arguments]
        return dict(zip(energies, client.gather(futures)))
    return {E: symmetric_gaits(*args) for E, args in zip(energies, arguments)}


def _fastest(table, gait: str) -> float:
    """Largest v_x on S [m/s] of the symmetric robust gaits of one kind, nan if none."""
    robust = table[(table.gait == gait) & (table.robust == True)]  # noqa: E712
    return float(robust.vx.max()) if len(robust) else float("nan")


def _sweep_dataset(parameter: str, values: np.ndarray, rows: list[dict]) -> xr.Dataset:
    """Stack the per-value rows (same number of energies each) into a Dataset."""
    description, unit = SWEEP_PARAMETERS[parameter]
    dims = ("value", "energy_index")
    data = {name: (dims, np.stack([row[name] for row in rows]))
            for name in rows[0] if name not in ("energy", "tables")}
    if parameter == "energy":
        crossing = transition_energy({E: t for row in rows for E, t in row["tables"].items()})
        crossings = np.full(values.size, crossing)
    else:
        crossings = np.array([transition_energy(row["tables"]) for row in rows])
    data["transition_energy"] = ("value", crossings,
                                 {"units": "J", "long_name": "symmetric robust running "
                                                             "covers walking's Froude range"})
    ds = xr.Dataset(data, coords={
        "value": ("value", values, {"units": unit, "long_name": description}),
        "energy": (dims, np.stack([row["energy"] for row in rows]),
                   {"units": "J", "long_name": "total energy"})})
    for gait in (Gait.WALK, Gait.RUN):
        ds[f"speed_{gait}"].attrs = {"units": "m/s",
                                     "long_name": f"fastest symmetric robust {gait}, v_x on S"}
        for bound in ("min", "max"):
            ds[f"froude_{bound}_{gait}"].attrs = {
                "units": "1", "long_name": f"{bound}imum Froude number of robust {gait.noun}"}
    for gait in Gait:
        ds[f"fraction_robust_{gait}"].attrs = {
            "units": "1", "long_name": f"robust {gait.noun}, fraction of the feasible area of S"}
    return ds.assign_attrs(parameter=parameter)

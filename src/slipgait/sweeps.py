"""Parameter sweeps beyond the paper: how the transition energy, the robust areas, the Froude
range of robust gaits and the angles of self-stable gaits move with leg stiffness, body mass,
leg length, swing-leg retraction or energy.

For each value of the swept parameter: return maps (``maps.compute_maps``, on the local or the
Dask executor), regions at Δα, symmetric gaits with their robust flag and multipliers at each
energy, then the transition energy where the Froude range of symmetric robust running covers
walking's (paper §3.1).
"""

from __future__ import annotations

import contextlib
import dataclasses
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr
from numpy.typing import ArrayLike

from .codes import Gait, same_spelling
from .study import PAPER
from .gaits import robust_froude_range, symmetric_gaits, transition_energy
from .maps import Grid, check_executor, compute_maps, dask_client, parse_energies, work_seconds
from .params import SWEEP_PARAMETERS, SLIPParams, SolverOptions, check_instance, parse_distinct
from .progress import map_progress
from .regions import check_delta_alpha, compute_regions
from .section import check_energy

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
    parameter : {"k", "m", "r0", "retraction_rate", "energy"}
        What varies: stiffness [N/m], mass [kg], rest length [m], swing-leg retraction rate
        [deg/s], or the energy [J] itself.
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
        ``stable_alpha_min_<gait>``/``stable_alpha_max_<gait>`` [deg] (the angles of attack
        of the self-stable symmetric gaits: both multipliers of modulus below 1; nan if none)
        and ``stable_count_<gait>``, and ``transition_energy`` (value) [J]; for an energy
        sweep, the one crossing over all values, repeated. Attributes: ``parameter``,
        ``delta_alpha`` [deg], the base model (``param_<field>``; the swept field varies) and
        ``swept_swing_law``, the swing-leg law of the swept models (a retraction sweep's base
        at ω = 0 is the held leg, so its ``param_swing_law`` cannot tell ``retract`` from
        ``retract-from-apex``).
    """
    executor = check_executor(executor, scheduler)
    grid = check_instance(grid, Grid, "grid", Grid.quick)
    check_delta_alpha([delta_alpha], grid.alpha_span, grid.delta_alpha_floor)
    base = check_instance(params, SLIPParams, "params")
    parameter, values, cases = _sweep_cases(parameter, values, energies, base, scale_energies)
    client = (dask_client(scheduler, progress) if executor == "dask" else
              contextlib.nullcontext())
    with client:
        rows = [_one_value(case_params, case_energies, delta_alpha, grid, options, executor,
                           cache_dir, threads, progress)
                for case_params, case_energies in cases]
    moving = {case_params.swing_law_name for case_params, _ in cases} - {"held"}
    return _sweep_dataset(parameter, values, rows).assign_attrs(
        delta_alpha=float(delta_alpha), **base.as_attrs(),
        swept_swing_law=moving.pop() if moving else base.swing_law_name)


def _sweep_cases(parameter: str, values, energies, base: SLIPParams, scale: bool):
    """The swept ``parameter`` as spelled in ``SWEEP_PARAMETERS``, its ``values`` and the
    (parameters, energies) of each value; invalid input fails here, before any work."""
    known = same_spelling(parameter, SWEEP_PARAMETERS)
    if known is None:
        raise ValueError(f"`parameter` must be one of {', '.join(SWEEP_PARAMETERS)}, got "
                         f"{parameter!r}.")
    values = parse_distinct(values, "values", SWEEP_PARAMETERS[known][1])
    if known == "energy":
        return known, values, [(base, check_energy(np.array([value]), base)) for value in values]
    cases = []
    for value in values:
        case = dataclasses.replace(base, **{known: float(value)})
        cases.append((case, check_energy(sweep_energies(energies, case, scale), case)))
    return known, values, cases


MAPS_WITHOUT_ASKING = 300
"""Return maps a sweep computes before ``slipgait sweep`` asks for ``--yes`` (the paper's
energies at 23 values)."""


def sweep_cost(parameter: str, values: ArrayLike | str,
               energies: ArrayLike | str = PAPER.energies, grid: Grid | None = None,
               params: SLIPParams | None = None, scale_energies: bool = True,
               threads: int | None = None) -> tuple[int, float, float]:
    """What ``sweep`` with these arguments computes: the number of return maps, and the least
    and most time [s] they take on ``threads`` here when none is cached (``maps.work_seconds``
    of the first value's maps, times the number of values).

    Raises
    ------
    ValueError
        For input ``sweep`` refuses.
    """
    grid = check_instance(grid, Grid, "grid", Grid.quick)
    base = check_instance(params, SLIPParams, "params")
    _, _, cases = _sweep_cases(parameter, values, energies, base, scale_energies)
    first_params, first_energies = cases[0]
    _, low, high = work_seconds(first_energies[:1], grid, first_params, threads)
    maps = sum(len(case_energies) for _, case_energies in cases)
    return maps, low * maps, high * maps


def _one_value(params, energies, delta_alpha, grid, options, executor, cache_dir, threads,
               progress) -> dict:
    """Robust areas, Froude ranges, fastest robust gaits and gait tables at one parameter set."""
    maps = compute_maps(energies, grid, params, options, cache_dir=cache_dir, threads=threads,
                        progress=progress, executor=executor)
    regions = compute_regions(maps, [delta_alpha])
    froude = robust_froude_range(regions, params).isel(delta_alpha=0)
    tables = _gait_tables(regions, params, options, grid, delta_alpha, executor, progress)
    one = regions.isel(delta_alpha=0)
    row = {"energy": maps["energy"].values, "tables": tables}
    for gait in GAIT_NAMES:
        row[f"fraction_robust_{gait}"] = one[f"fraction_robust_{gait}"].values
    for gait in (Gait.WALK, Gait.RUN):
        for bound in ("min", "max"):
            row[f"froude_{bound}_{gait}"] = froude[f"froude_{bound}_{gait}"].values
        row[f"speed_{gait}"] = np.array([_fastest(tables[E], gait) for E in sorted(tables)])
    for gait in GAIT_NAMES:
        stable = [_stable_angles(tables[E], gait) for E in sorted(tables)]
        row[f"stable_alpha_min_{gait}"] = np.array([a.min() if a.size else np.nan
                                                    for a in stable])
        row[f"stable_alpha_max_{gait}"] = np.array([a.max() if a.size else np.nan
                                                    for a in stable])
        row[f"stable_count_{gait}"] = np.array([a.size for a in stable])
    return row


def _stable_angles(table, gait: str) -> np.ndarray:
    """Angles of attack [deg] of the self-stable symmetric gaits of one kind (both multipliers
    of modulus below 1)."""
    return table.alpha[(table.gait == gait) & (table.max_multiplier < 1.0)].to_numpy(float)


def _gait_tables(regions, params, options, grid, delta_alpha, executor, progress) -> dict:
    """Symmetric gaits with the robust flag at each energy, on the Dask workers if asked, with
    a bar of the energies searched (a cached sweep spends its time here, after its maps)."""
    energies = [float(E) for E in regions["energy"].values]
    arguments = [(E, "all", params, options, grid.n_r, grid, regions.sel(energy=[E]),
                  delta_alpha) for E in energies]
    if executor == "dask":
        from distributed import get_client

        client = get_client()
        futures = [client.submit(symmetric_gaits, *args, pure=False) for args in arguments]
        return dict(zip(energies, client.gather(futures)))
    tables = {}
    with map_progress(len(energies), progress, "symmetric gaits") as advance:
        for E, args in zip(energies, arguments):
            tables[E] = symmetric_gaits(*args, progress=False)
            advance(1)
    return tables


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
        for bound in ("min", "max"):
            ds[f"stable_alpha_{bound}_{gait}"].attrs = {
                "units": "degree", "long_name": f"{bound}imum angle of attack of self-stable "
                                                f"symmetric {gait.noun}"}
        ds[f"stable_count_{gait}"].attrs = {
            "units": "1", "long_name": f"self-stable symmetric {gait.noun} found on the v_y = 0 "
                                       "line"}
    return ds.assign_attrs(parameter=parameter)


SWEEP_COLUMNS = {
    "energy": ("J", "total energy"),
    **{f"robust_{gait}": ("%", f"robust {gait.noun}, of the feasible area of S")
       for gait in Gait},
    **{f"stable_alpha_{bound}_{gait}": ("deg", f"{bound}imum angle of attack on S of the "
                                               f"self-stable symmetric {gait.noun}")
       for gait in Gait for bound in ("min", "max")},
    **{f"stable_count_{gait}": ("1", f"self-stable symmetric {gait.noun} found")
       for gait in Gait},
    "transition_energy": ("J", "transition energy of this value (symmetric robust running "
                               "covers walking's Froude range)"),
}
"""Units and meaning of the columns of ``sweep_frame`` after the first, the swept parameter's
(``sweep_columns``)."""


def sweep_columns(parameter: str) -> dict:
    """Units and meaning of the columns of ``sweep_frame`` for a sweep of ``parameter``: the
    parameter itself (named as ``SWEEP_PARAMETERS``), then ``SWEEP_COLUMNS``."""
    description, unit = SWEEP_PARAMETERS[parameter]
    return {parameter: (unit, description)} | SWEEP_COLUMNS


def sweep_frame(result: xr.Dataset) -> pd.DataFrame:
    """A sweep (``sweep``) as one row per (value, energy), areas in %: the swept parameter's
    column (named after it, e.g. ``retraction_rate``), then ``SWEEP_COLUMNS``."""
    parameter = result.attrs["parameter"]
    rows = []
    for index, value in enumerate(result["value"].values):
        one = result.isel(value=index)
        for j, energy in enumerate(one["energy"].values):
            row = {parameter: float(value), "energy": float(energy)}
            for gait in Gait:
                row[f"robust_{gait}"] = 100 * float(one[f"fraction_robust_{gait}"][j])
            for gait in Gait:
                for bound in ("min", "max"):
                    row[f"stable_alpha_{bound}_{gait}"] = float(
                        one[f"stable_alpha_{bound}_{gait}"][j])
            for gait in Gait:
                row[f"stable_count_{gait}"] = int(one[f"stable_count_{gait}"][j])
            row["transition_energy"] = float(one["transition_energy"])
            rows.append(row)
    return pd.DataFrame(rows, columns=list(sweep_columns(parameter)))


MODERATE_RETRACTION_RATE = 100.0
"""Retraction rates up to this [deg/s] count as moderate in ``retraction_answers``' comparison
with Seyfarth, Geyer & Herr (2003), whose running example retracts at 50 deg/s."""
ANSWER_COLUMNS = {"question": ("text", "the question of the retraction study"),
                  "answer": ("text", "what the sweep measured, with its numbers")}
"""Units and meaning of the columns of ``retraction_answers``."""


def retraction_answers(result: xr.Dataset) -> pd.DataFrame:
    """The questions a retraction sweep (``sweep("retraction_rate", ...)`` including ω = 0)
    answers, each in numbers: the robust areas per gait against ω = 0 at every energy, the
    transition energy, and the angles of attack of self-stable symmetric running, set beside
    the monopod result of Seyfarth et al. (2003).

    Raises
    ------
    ValueError
        If ``result`` is not a sweep of the retraction rate that includes ω = 0.
    """
    if result.attrs.get("parameter") != "retraction_rate" or 0.0 not in result["value"].values:
        raise ValueError("`result` must be a sweep of 'retraction_rate' that includes 0 deg/s.")
    rates = result["value"].values
    held = result.sel(value=0.0)
    rows = []
    for gait in Gait:
        parts = [_area_change(result.sel(value=rate), held, gait, rate) for rate in rates
                 if rate != 0.0]
        rows.append({"question": f"Does retraction widen robust {gait.noun}? (Δα = "
                                 f"{result.attrs['delta_alpha']:g}°, against ω = 0)",
                     "answer": "; ".join(parts)})
    crossings = [f"{_energy_text(float(result.sel(value=rate).transition_energy))} at "
                 f"ω = {rate:g}" for rate in rates]
    rows.append({"question": "Does it move the walk–run transition energy (Froude ranges)?",
                 "answer": "; ".join(crossings)})
    ranges = [_stable_range_text(result.sel(value=rate), rate) for rate in rates]
    rows.append({"question": "Angles of attack on S of self-stable symmetric running "
                             "(both multipliers |λ| < 1)",
                 "answer": "; ".join(ranges)})
    rows.append({"question": "Does that range widen with moderate retraction (ω ≤ "
                             f"{MODERATE_RETRACTION_RATE:g} deg/s), as Seyfarth et al. (2003) "
                             "find for the monopod?",
                 "answer": _seyfarth_verdict(result)})
    return pd.DataFrame(rows, columns=list(ANSWER_COLUMNS))


def _area_change(one: xr.Dataset, held: xr.Dataset, gait: Gait, rate: float) -> str:
    """'ω = 25: larger at 9, smaller at 3 of 13 energies (−4.2 to +8.4 points)'."""
    change = 100 * (one[f"fraction_robust_{gait}"].values - held[f"fraction_robust_{gait}"].values)
    larger, smaller = int((change > 0).sum()), int((change < 0).sum())
    return (f"ω = {rate:g}: larger at {larger}, smaller at {smaller} of {change.size} energies "
            f"({change.min():+.1f} to {change.max():+.1f} points)")


def _energy_text(energy: float) -> str:
    """'840 J', or 'none' where running never covers walking's Froude range."""
    return f"{energy:g} J" if np.isfinite(energy) else "none"


def _stable_widths(one: xr.Dataset) -> np.ndarray:
    """Width [deg] of the self-stable running angles at each energy, nan where there are
    none."""
    return one["stable_alpha_max_run"].values - one["stable_alpha_min_run"].values


def _stable_range_text(one: xr.Dataset, rate: float) -> str:
    """'ω = 50: 62.9–69.7° at 8 of 13 energies (widest 2.8°)', or 'ω = 0: none'."""
    low, high = one["stable_alpha_min_run"].values, one["stable_alpha_max_run"].values
    found = np.isfinite(low)
    if not found.any():
        return f"ω = {rate:g}: none"
    widest = np.nanmax(_stable_widths(one))
    return (f"ω = {rate:g}: {np.nanmin(low):.1f}–{np.nanmax(high):.1f}° at {int(found.sum())} "
            f"of {found.size} energies (widest at one energy {widest:.1f}°)")


def _seyfarth_verdict(result: xr.Dataset) -> str:
    """Whether self-stable symmetric running covers more energies or a wider range of angles
    at some moderate ω > 0 than at ω = 0."""
    def extent(rate):
        one = result.sel(value=rate)
        widths = _stable_widths(one)
        found = np.isfinite(widths)
        return int(found.sum()), float(np.nanmax(widths)) if found.any() else -np.inf

    held = extent(0.0)
    moderate = [rate for rate in result["value"].values if 0 < rate <= MODERATE_RETRACTION_RATE]
    if not moderate:
        return "not measured: no moderate retraction rate in the sweep"
    wider = [rate for rate in moderate if extent(rate) > held]
    if not wider:
        return ("no: at no moderate ω does self-stable symmetric running cover more energies "
                "or a wider range of angles than at ω = 0")
    others = [rate for rate in moderate if rate not in wider]
    but = f", not at ω = {_rates_text(others)}" if others else ""
    if held[0] == 0:
        return f"yes, and more: none at ω = 0; found at ω = {_rates_text(wider)}{but}"
    return f"yes: more energies or a wider range at ω = {_rates_text(wider)}{but}"


def _rates_text(rates) -> str:
    """'25, 100 deg/s'."""
    return f"{', '.join(f'{rate:g}' for rate in rates)} deg/s"

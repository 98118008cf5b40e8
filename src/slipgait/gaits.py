"""Symmetric gaits on the v_y = 0 line of S, their stability and observables (docs/model.md,
'Gaits, observables and claims').

A symmetric gait is a state (r, 0) and an angle α with P_α(r, 0) = (r, 0). Uses the step map
(``step_angles``, ``angle_stepper``), the observables (``observables``) and, for the robust
flag, region masks.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr
from scipy.optimize import brentq

from .codes import Gait, Outcome
from .gridsets import MembershipRule, contains
from .maps import Grid
from .observables import (duty_factor, froude_at_section, froude_mean_speed, hip_amplitude,
                          hip_excursion_pp, step_lengths)
from .params import SLIPParams, SolverOptions, check_instance
from .section import check_energy, r_range, vx_from_energy
from .step import (BATCH_BYTES_PER_STEP, angle_stepper, check_fits_in_memory, simulate,
                   step_angles, step_batch)

VY_TOLERANCE = 1e-10
"""|v_y'| [m/s] to which the angle of a symmetric gait is refined."""
FIXED_POINT_TOLERANCE = 1e-9
"""|r' − r| [m] below which a root of v_y' is a fixed point (others are not symmetric)."""
JACOBIAN_STEP = 1e-6
"""Central-difference step in r [m] and v_y [m/s] for the stability multipliers."""
COLUMNS = {
    "gait": ("text", "walk, grounded_run or run"),
    "r": ("m", "leg length on S (v_y = 0) of the fixed point"),
    "alpha": ("deg", "angle of attack from the horizontal, chosen on S"),
    "landing_alpha": ("deg", "angle the new leg touches down at, by the swing-leg law "
                             "(alpha for the held leg)"),
    "vx": ("m/s", "forward speed on S"),
    "froude": ("1", "Froude number ω² r0 / g with ω = v_x / r on S (the paper's)"),
    "froude_mean_speed": ("1", "Froude number of the mean forward speed, v̄² / (g r0)"),
    "hip_amplitude": ("m", "hip excursion: half the peak-to-peak body height over a stride"),
    "hip_excursion_pp": ("m", "peak-to-peak body height over a stride"),
    "duty_factor": ("1", "fraction of a stride one foot is on the ground"),
    "step_length": ("m", "forward distance between the footholds of two steps"),
    "period": ("s", "duration of one step"),
    "multiplier_1": ("1", "first eigenvalue of the return map's Jacobian"),
    "multiplier_2": ("1", "second eigenvalue of the return map's Jacobian"),
    "max_multiplier": ("1", "largest modulus of the two multipliers"),
    "on_boundary": ("1", "true when a state within 2e-6 has another outcome"),
    "robust": ("1", "true when (r, 0) is in the robust region for Δα (empty without Δα)"),
}
"""Units and meaning of the columns of ``symmetric_gaits``, in their order."""


def _gaits(gait: str) -> list[Gait]:
    """The gaits asked for: one by name, or every gait for ``"all"``."""
    if gait == "all":
        return list(Gait)
    try:
        return [Gait.parse(gait)]
    except ValueError:
        raise ValueError(f"`gait` must be one of {[g.value for g in Gait] + ['all']}, "
                         f"got {gait!r}.") from None


def symmetric_angles(E: float, r: float, outcome: Outcome, alphas: np.ndarray,
                     vy_next: np.ndarray, codes: np.ndarray, params: SLIPParams,
                     options: SolverOptions | None) -> list[float]:
    """Angles [deg] of the symmetric gaits of one gait at (r, 0), from a scan over ``alphas``.

    Sign changes of v_y' between neighbouring angles of the gait are refined by Brent's
    method; roots with r' ≠ r are dropped.
    """
    found = []
    same = (codes[:-1] == outcome) & (codes[1:] == outcome)
    brackets = np.nonzero(same & (np.sign(vy_next[:-1]) != np.sign(vy_next[1:])))[0]
    if brackets.size == 0:
        return found
    stepper = angle_stepper(E, r, 0.0, params, options)
    for a in brackets:
        try:
            alpha = brentq(lambda angle: stepper(angle).vy, alphas[a], alphas[a + 1],
                           xtol=1e-13, rtol=1e-15)
        except ValueError:  # the gait changed inside the bracket (nan)
            continue
        res = stepper(alpha)
        if res.outcome == outcome and abs(res.vy) < VY_TOLERANCE \
                and abs(res.r - r) < FIXED_POINT_TOLERANCE:
            found.append(alpha)
    return found


def stability_multipliers(E: float, r: float, alpha: float, params: SLIPParams,
                          options: SolverOptions | None = None) -> tuple[np.ndarray, bool]:
    """Eigenvalues of the Jacobian of (r, v_y) ↦ (r', v_y') at a state, never differenced
    across an outcome boundary.

    Along each axis the derivative is a central difference (step ``JACOBIAN_STEP``) when the
    steps on both sides have the outcome of the state itself, else a second-order one-sided
    difference on the side that does (points at h and 2h); with neither side it is nan.

    Returns
    -------
    multipliers : ndarray of complex, shape (2,)
        The gait is stable when both have modulus below 1 (nan when an axis has no side
        within the gait).
    on_boundary : bool
        Whether a side of the state lies across an outcome boundary (within 2h).
    """
    h = JACOBIAN_STEP
    offsets = np.array([[0.0, 0.0]] + [[sign * k * h * (axis == 0), sign * k * h * (axis == 1)]
                                       for axis in (0, 1) for sign in (1, -1) for k in (1, 2)])
    codes, r1, vy1 = step_batch(E, r + offsets[:, 0], offsets[:, 1], alpha, params, options)
    images = np.stack([r1, vy1])  # (component, point)
    columns, on_boundary = [], False
    for axis in (0, 1):
        plus, minus = 1 + 4 * axis + np.array([0, 1]), 1 + 4 * axis + np.array([2, 3])
        plus_ok, minus_ok = (np.all(codes[side] == codes[0]) for side in (plus, minus))
        on_boundary |= not (plus_ok and minus_ok)
        if plus_ok and minus_ok:
            columns.append((images[:, plus[0]] - images[:, minus[0]]) / (2 * h))
        elif plus_ok:
            columns.append((-3 * images[:, 0] + 4 * images[:, plus[0]] - images[:, plus[1]])
                           / (2 * h))
        elif minus_ok:
            columns.append((3 * images[:, 0] - 4 * images[:, minus[0]] + images[:, minus[1]])
                           / (2 * h))
        else:
            columns.append(np.full(2, np.nan))
    jacobian = np.column_stack(columns)
    if not np.all(np.isfinite(jacobian)):
        return np.full(2, np.nan, dtype=complex), True
    return np.linalg.eigvals(jacobian).astype(complex), bool(on_boundary)


def _gait_row(E, name, r, alpha, params, options, robust):
    """Table row of one symmetric gait: observables over one stride (two steps)."""
    traj = simulate(E, r, 0.0, [alpha, alpha], params, options)
    vx = float(vx_from_energy(E, r, 0.0, params))
    multipliers, on_boundary = stability_multipliers(E, r, alpha, params, options)
    return {"gait": name, "r": r, "alpha": alpha,
            "landing_alpha": float(traj.steps["landing_alpha"].iloc[0]), "vx": vx,
            "froude": float(froude_at_section(vx, r, params)),
            "froude_mean_speed": froude_mean_speed(traj), "hip_amplitude": hip_amplitude(traj),
            "hip_excursion_pp": hip_excursion_pp(traj),
            "duty_factor": duty_factor(traj, 0), "step_length": float(step_lengths(traj)[0]),
            "period": float(traj.steps["duration"].iloc[0]),
            "multiplier_1": multipliers[0], "multiplier_2": multipliers[1],
            "max_multiplier": float(np.max(np.abs(multipliers))), "on_boundary": on_boundary,
            "robust": robust}


def _regions_for_flag(E, grid, params, options, regions, delta_alpha, compute):
    """Regions at E for one Δα (selected, or computed when not given, ``compute`` holding
    ``compute_maps``'s cache_dir, threads and progress), or None."""
    if regions is None and delta_alpha is None:
        return None
    if regions is None:
        from .maps import compute_maps
        from .regions import compute_regions

        maps = compute_maps([E], grid, params, options, **compute)
        return compute_regions(maps, delta_alpha).sel(energy=E).isel(delta_alpha=0)
    from .maps import select

    one = select(regions, "regions", energy=E)
    if delta_alpha is not None:
        return select(one, "regions", delta_alpha=delta_alpha)
    return one.isel(delta_alpha=0)


def _robust_at(regions: xr.Dataset | None, name: str, r: float):
    """Whether (r, 0) is in the robust region of the gait (nearest grid point), or None."""
    if regions is None:
        return None
    mask = regions[f"robust_{name}"]
    return bool(contains(mask.values, r, 0.0, mask["r"].values, mask["vy"].values,
                         MembershipRule.NEAREST)[0])


def symmetric_gaits(E: float, gait: str = "all", params: SLIPParams | None = None,
                    options: SolverOptions | None = None, n_r: int = 121,
                    grid: Grid | None = None, regions: xr.Dataset | None = None,
                    delta_alpha: float | None = None, *, cache_dir: str | Path | None = None,
                    threads: int | None = None, progress: bool | None = None) -> pd.DataFrame:
    """Every symmetric gait on the v_y = 0 line of S at energy E.

    Parameters
    ----------
    E : float
        Total energy [J].
    gait : {"walk", "run", "grounded_run", "all"}
        Which gaits to look for.
    params : SLIPParams, optional
        Model parameters (the paper preset by default).
    options : SolverOptions, optional
        Solver options (the defaults by default).
    n_r : int
        Leg lengths scanned, evenly over ``section.r_range(E)``.
    grid : Grid, optional
        Its angle axis is the scan that brackets the angles (default ``Grid.paper()``).
    regions : xarray.Dataset, optional
        Output of ``compute_regions`` holding E; fills ``robust`` from the nearest grid point.
    delta_alpha : float, optional
        Δα [deg] of the robust flag: selects it in ``regions``, or, without ``regions``, the
        regions are computed at E on ``grid`` (maps cached as by ``compute_maps``). With
        neither, ``robust`` is None.
    cache_dir : path, optional
        As for ``compute_maps``: the maps' cache folder.
    threads : int, optional
        Numba threads of the maps and of the scan (default: all cores).
    progress : bool, optional
        As for ``compute_maps``: a progress bar while maps are computed.

    Returns
    -------
    pandas.DataFrame
        One row per gait: ``gait``, ``r`` [m], ``alpha`` [deg] (chosen on S),
        ``landing_alpha`` [deg] (at touchdown, by the swing-leg law: ``alpha`` if held),
        ``vx`` [m/s] on S,
        ``froude`` (ω²·r0/g, ω = v_x/r), ``froude_mean_speed`` (v̄²/(g·r0)),
        ``hip_amplitude`` [m] (the paper's hip excursion: half the peak-to-peak height of the
        body over a stride), ``hip_excursion_pp`` [m] (peak to peak), ``duty_factor`` (per
        foot over a stride), ``step_length`` [m], ``period`` [s] (one step), ``multiplier_1``,
        ``multiplier_2`` (complex eigenvalues of the return map's Jacobian, never differenced
        across an outcome boundary: see ``stability_multipliers``), ``max_multiplier`` (their
        largest modulus), ``on_boundary`` (a neighbouring state within 2e-6 has another
        outcome: the gait sits on the boundary between two gaits, its multipliers are
        one-sided), ``robust``.

    Examples
    --------
    >>> import slipgait as sg
    >>> walks = sg.symmetric_gaits(840.0, "walk", n_r=41)
    >>> len(walks), round(float(walks.froude.max()), 3)
    (10, 0.195)
    """
    params = check_instance(params, SLIPParams, "params")
    E = float(check_energy(E, params))
    gaits = _gaits(gait)
    if not isinstance(n_r, int) or n_r < 2:
        raise ValueError(f"`n_r` must be an integer of at least 2, got {n_r!r}.")
    grid = check_instance(grid, Grid, "grid")
    check_fits_in_memory(n_r * grid.alpha.size * BATCH_BYTES_PER_STEP,
                         f"A scan of {n_r:,} leg lengths × {grid.alpha.size:,} angles",
                         "give a smaller `n_r`")  # before any map is computed
    if delta_alpha is not None:
        from .regions import check_delta_alpha

        check_delta_alpha([delta_alpha], grid.alpha_span, grid.delta_alpha_floor)
    alphas = grid.alpha
    regions = _regions_for_flag(E, grid, params, options, regions, delta_alpha,
                                {"cache_dir": cache_dir, "threads": threads,
                                 "progress": progress})
    low, high = r_range(E, params)
    r_values = np.linspace(low, high, n_r)[1:-1]  # the ends have v_x = 0
    codes, _, vy_next = step_angles(E, r_values, 0.0, alphas, params, options, threads=threads)
    rows = []
    for one in gaits:
        for i, r in enumerate(r_values):
            for alpha in symmetric_angles(E, float(r), one.outcome, alphas, vy_next[i],
                                          codes[i], params, options):
                rows.append(_gait_row(E, one.value, float(r), alpha, params, options,
                                      _robust_at(regions, one, float(r))))
    return pd.DataFrame(rows, columns=list(COLUMNS))


def symmetric_gaits_by_energy(regions: xr.Dataset, params: SLIPParams | None = None,
                              options: SolverOptions | None = None, grid: Grid | None = None,
                              delta_alpha: float | None = None, *,
                              threads: int | None = None) -> dict[float, pd.DataFrame]:
    """``symmetric_gaits`` of every gait at each energy of ``regions`` [J], flagged robust from
    them (at ``delta_alpha``, or their first Δα), scanning ``grid.n_r`` leg lengths on
    ``threads`` numba threads (default: all cores)."""
    grid = check_instance(grid, Grid, "grid")
    return {float(E): symmetric_gaits(float(E), "all", params, options, n_r=grid.n_r, grid=grid,
                                      regions=regions, delta_alpha=delta_alpha, threads=threads)
            for E in regions["energy"].values}


TRANSITION_MEASURES = ("froude", "vx")


def transition_energy(gaits_by_energy: dict, measure: str = "froude") -> float:
    """Lowest energy [J] where symmetric robust running offers every speed of robust walking.

    The paper's transition energy (§3.1, read off Fig. VxVblStbl(d), which plots Froude
    numbers): at it "symmetric robust running and walking share all the possible velocities".

    Parameters
    ----------
    gaits_by_energy : dict
        Energy [J] → ``symmetric_gaits`` table with the ``robust`` flag.
    measure : {"froude", "vx"}
        ``"froude"`` (the paper's measure, ω²·r0/g with ω = v_x/r on S): the first energy, in
        increasing order, at which the Froude range of symmetric robust walking lies inside that
        of symmetric robust running. ``"vx"``: the first energy at which the fastest symmetric
        robust running is at least as fast in v_x as the fastest robust walking. Either way, an
        energy with robust running and no robust walking counts.

    Returns
    -------
    float
        The energy [J], or nan if it is never reached.
    """
    if measure not in TRANSITION_MEASURES:
        raise ValueError(f"`measure` must be one of {', '.join(TRANSITION_MEASURES)}, got "
                         f"{measure!r}.")
    for E in sorted(gaits_by_energy):
        table = gaits_by_energy[E]
        robust = table[table.robust == True]  # noqa: E712  (None where not computed)
        walk = robust[robust.gait == Gait.WALK][measure]
        run = robust[robust.gait == Gait.RUN][measure]
        if not len(run):
            continue
        if not len(walk) or (run.max() >= walk.max()
                             and (measure == "vx" or run.min() <= walk.min())):
            return float(E)
    return float("nan")


def robust_froude_range(regions: xr.Dataset, params: SLIPParams | None = None) -> xr.Dataset:
    """Smallest and largest Froude number (paper definition) over each robust region.

    Returns ``froude_min_<gait>`` and ``froude_max_<gait>`` on (energy, delta_alpha), nan where
    the region is empty (robust-region figure, panel d).
    """
    params = check_instance(params, SLIPParams, "params")
    E = regions["energy"].values[:, None, None]
    r = regions["r"].values[:, :, None]
    vy = regions["vy"].values[:, None, :]
    froude = xr.DataArray(froude_at_section(vx_from_energy(E, r, vy, params), r, params),
                          dims=("energy", "r_index", "vy_index"))
    out = {}
    for name in (Gait.WALK, Gait.RUN, Gait.GROUNDED_RUN):
        values = froude.where(regions[f"robust_{name}"])
        out[f"froude_min_{name}"] = values.min(("r_index", "vy_index"))
        out[f"froude_max_{name}"] = values.max(("r_index", "vy_index"))
    return xr.Dataset(out)

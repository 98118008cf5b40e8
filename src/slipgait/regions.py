"""Viability, robustness and transition regions on S (docs/model.md, 'Sets on S'; paper §2.1
and §3.2).

Takes stored return maps (``maps.compute_maps``) and returns boolean masks, areas and the
longest admissible angle intervals, per energy and Δα. The grid-set rules
(membership, runs, the fixed point) are ``gridsets``; this module applies them per energy and
Δα and wraps the results.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from .codes import Gait, Outcome
from .gridsets import (
    MembershipRule,
    admissible_into,
    contains,
    image_cells,
    longest_runs,
    membership_rule,
    robust_set,
    run_points,
)
from .maps import Grid, stack_energies
from .params import SLIPParams, SolverOptions
from .section import is_feasible

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["compute_regions", "contains", "image_cells", "refine_max_interval",
           "run_points", "steps_into"]

"""Gait names used in mask names (``viable_walk``...) and their outcome codes (from ``Gait``)."""


def _check_maps(maps: xr.Dataset) -> float:
    """Validate a maps Dataset; return its angle spacing [deg]."""
    if not isinstance(maps, xr.Dataset):
        raise TypeError(f"`maps` must be the xarray.Dataset of `compute_maps`, got "
                        f"{type(maps).__name__}.")
    missing = {"outcome", "r_next", "vy_next"} - set(maps.data_vars)
    if missing:
        raise ValueError(f"`maps` lacks the variables {sorted(missing)}; pass the Dataset of "
                         "`compute_maps`.")
    alpha = maps["alpha"].values
    steps = np.diff(alpha)
    if alpha.size < 2 or not np.allclose(steps, steps[0], rtol=1e-6):
        raise ValueError("`maps` needs a uniform angle axis with at least two angles.")
    return float(steps[0])


def check_delta_alpha(delta_alpha: ArrayLike, span: float,
                      floor: float = -np.inf) -> np.ndarray:
    """Smallest admissible angle intervals Δα [deg] as a 1-D array, after checking them.

    ``span`` [deg] is the width of the angle axis (``Grid.alpha_span``, or of a map's axis);
    ``floor`` [deg] the Δα its maps resolve (``Grid.delta_alpha_floor``: a map scanned every
    k-th angle resolves only Δα above it). Called by every command and function that takes Δα
    before its first map is computed, so that a bad value costs no computation.

    Raises
    ------
    ValueError
        Unless every value is a finite angle in [0, span] above ``floor``, given once.
    """
    values = np.atleast_1d(np.asarray(delta_alpha, dtype=float))
    if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)) \
            or np.any(values < 0) or np.any(values > span):
        raise ValueError(f"`delta_alpha` must be finite angles in [0, {span:g}] deg (the span "
                         f"of the angle axis), got {np.asarray(delta_alpha).tolist()!r}.")
    if np.any(values <= floor):
        raise ValueError(f"`delta_alpha` must be above {floor:g} deg on maps scanned every "
                         f"few angles (`Grid.angle_stride`), got {values.tolist()!r}; use a "
                         "Grid with a smaller angle_stride (1: every angle) for a smaller Δα.")
    if np.unique(values).size != values.size:
        raise ValueError(f"`delta_alpha` lists a value more than once: {values.tolist()!r}.")
    return values


def _energy_regions(outcome, r_next, vy_next, r_axis, vy_axis, angle_step, deltas, rule):
    """All masks of one energy for each Δα: dict name → bool array (n_delta, n_r, n_vy)."""
    image_i, image_j = image_cells(r_next, vy_next, r_axis, vy_axis, rule)
    feasible = (outcome != Outcome.INFEASIBLE).any(axis=2)
    good = {gait: outcome == gait.outcome for gait in Gait}
    runs = {name: longest_runs(mask)[0] for name, mask in good.items()}
    masks: dict[str, list] = {}
    for delta in deltas:
        points = run_points(delta, angle_step)
        viable = {name: runs[name] >= points for name in Gait}
        robust = {name: robust_set(good[name], image_i, image_j, rule, viable[name], points)
                  for name in Gait}
        into = {(src, dst): admissible_into(good[src], image_i, image_j, rule, robust[dst],
                                            points, feasible)
                for src in Gait for dst in Gait if src != dst}
        result = {}
        for name in Gait:
            result[f"viable_{name}"] = viable[name]
            result[f"robust_{name}"] = robust[name]
            others = [into[(src, name)] for src in Gait if src != name]
            result[f"transition_to_{name}"] = np.logical_or.reduce(others) & ~robust[name]
        walk, run = Gait.WALK, Gait.RUN
        bridge = viable[walk] & ~robust[walk] & result["transition_to_run"]
        result["mechanism1_bridge"] = bridge
        result["mechanism1_entry"] = robust[walk] & admissible_into(
            good[walk], image_i, image_j, rule, bridge, points, feasible)
        result["mechanism2_walk_to_run"] = robust[walk] & into[(walk, run)]
        result["mechanism2_run_to_walk"] = robust[run] & into[(run, walk)]
        result["coverage_all"] = np.logical_or.reduce(
            [result[f"{kind}_{name}"] for kind in ("robust", "transition_to") for name in Gait])
        result["coverage_walk_run"] = (robust[walk] | robust[run]
                                       | (into[(walk, run)] & ~robust[run])
                                       | (into[(run, walk)] & ~robust[walk]))
        for name, mask in result.items():
            masks.setdefault(name, []).append(mask)
    return {name: np.stack(value) for name, value in masks.items()}, feasible, good


def _intervals(good, alpha):
    """Longest run of each gait per state as (length, start, end) [deg], nan where none."""
    out = {}
    for name, mask in good.items():
        length, start = longest_runs(mask)
        has = length > 0
        first = np.where(has, alpha[np.clip(start, 0, None)], np.nan)
        last = np.where(has, alpha[np.clip(start + length - 1, 0, None)], np.nan)
        out[f"interval_{name}"] = np.where(has, last - first, 0.0)
        out[f"interval_{name}_start"] = first
        out[f"interval_{name}_end"] = last
    return out


MASK_DESCRIPTIONS = {
    "viable": "viable {gait}: an admissible run of {gait} angles",
    "robust": "robust {gait}: greatest set with admissible {gait} runs into itself",
    "transition_to": "viable transition to robust {gait} by another gait, from outside it",
}
MECHANISM_DESCRIPTIONS = {
    "mechanism1_bridge": "non-robust viable walking with an admissible step into robust running",
    "mechanism1_entry": "robust walking with an admissible walking step into mechanism1_bridge",
    "mechanism2_walk_to_run": "robust walking with an admissible walking step into robust running",
    "mechanism2_run_to_walk": "robust running with an admissible running step into robust walking",
    "coverage_all": "robust in some gait or with a viable transition to a robust gait",
    "coverage_walk_run": "robust walking or running, or a viable walk-run transition between them",
}


def _describe(name: str) -> str:
    if name in MECHANISM_DESCRIPTIONS:
        return MECHANISM_DESCRIPTIONS[name]
    for prefix, text in MASK_DESCRIPTIONS.items():
        if name.startswith(prefix + "_"):
            return text.format(gait=name[len(prefix) + 1:].replace("_", " "))
    return name


def compute_regions(maps: xr.Dataset, delta_alpha: ArrayLike,
                    rule: str | MembershipRule = MembershipRule.CELL) -> xr.Dataset:
    """Viability, robustness and transition regions of stored return maps.

    Parameters
    ----------
    maps : xarray.Dataset
        Return maps from ``compute_maps`` (dims energy, r_index, vy_index, alpha).
    delta_alpha : float or sequence of float
        Smallest admissible angle interval Δα [deg]: a state needs a run of consecutive grid
        angles spanning at least Δα (see ``run_points``).
    rule : {"cell", "nearest"} or MembershipRule
        Whether an image point lies in a set: ``"cell"`` (default, conservative) when all four
        corners of its grid cell are in the set, ``"nearest"`` when its nearest grid point is
        (``gridsets.MembershipRule``).

    Returns
    -------
    xarray.Dataset
        Masks on dims ``(energy, delta_alpha, r_index, vy_index)``: ``viable_<gait>``,
        ``robust_<gait>``, ``transition_to_<gait>`` for gait in walk, grounded_run, run, and the
        mechanisms of paper §3.2 (``mechanism1_bridge``, ``mechanism1_entry``,
        ``mechanism2_walk_to_run``, ``mechanism2_run_to_walk``), the coverage of S by robust
        gaits and transitions with and without grounded running (``coverage_all``,
        ``coverage_walk_run``, paper fig. VxVblStbl c); ``feasible`` (energy, r_index,
        vy_index); per mask ``area_<mask>`` [m·m/s] and ``fraction_<mask>`` (of the feasible
        area) on (energy, delta_alpha); per gait the longest run of its angles,
        ``interval_<gait>`` [deg] with ``interval_<gait>_start`` and ``_end``, and its largest
        value over S, ``max_interval_<gait>`` (energy).

    Raises
    ------
    ValueError
        For a Dataset that is not a return map, Δα out of range, or an unknown rule.

    Examples
    --------
    >>> import slipgait as sg
    >>> maps = sg.compute_maps([840.0], sg.Grid.quick(), progress=False)
    >>> regions = sg.compute_regions(maps, [1.0])
    >>> round(float(regions["fraction_robust_walk"].sel(energy=840.0, delta_alpha=1.0)), 3)
    0.099
    """
    rule = membership_rule(rule)
    angle_step = _check_maps(maps)
    alpha = maps["alpha"].values
    grid = Grid.of_maps(maps.attrs)
    deltas = check_delta_alpha(delta_alpha, float(alpha[-1] - alpha[0]),
                               -np.inf if grid is None else grid.delta_alpha_floor)
    per_energy = []
    for E in maps["energy"].values:
        one = maps.sel(energy=E)
        r_axis, vy_axis = one["r"].values, one["vy"].values
        masks, feasible, good = _energy_regions(
            one["outcome"].values, one["r_next"].values, one["vy_next"].values, r_axis, vy_axis,
            angle_step, deltas, rule)
        per_energy.append(_energy_dataset(masks, feasible, _intervals(good, alpha), r_axis,
                                          vy_axis, deltas))
    result = stack_energies([ds.assign_coords(energy=E)
                             for ds, E in zip(per_energy, maps["energy"].values)])
    result = result.assign_coords(energy=maps["energy"])
    return result.assign_attrs(maps.attrs | {"membership_rule": rule.value,
                                             "angle_step_deg": angle_step})


def _energy_dataset(masks, feasible, intervals, r_axis, vy_axis, deltas) -> xr.Dataset:
    """Wrap one energy's masks, areas and intervals."""
    cell_area = (r_axis[1] - r_axis[0]) * (vy_axis[1] - vy_axis[0])
    feasible_count = feasible.sum()
    plane = ("r_index", "vy_index")
    data = {"feasible": (plane, feasible, {"long_name": "grid point is a state of S"}),
            "feasible_area": ((), feasible_count * cell_area,
                              {"units": "m m/s", "long_name": "area of S on the grid"})}
    for name, mask in masks.items():
        data[name] = (("delta_alpha",) + plane, mask, {"long_name": _describe(name)})
        count = mask.sum(axis=(1, 2))
        data[f"area_{name}"] = ("delta_alpha", count * cell_area,
                                {"units": "m m/s", "long_name": f"area of {name}"})
        data[f"fraction_{name}"] = ("delta_alpha", count / max(feasible_count, 1),
                                    {"units": "1", "long_name": f"{name} / feasible area"})
    for name, values in intervals.items():
        gait = name.split("_", 1)[1].replace("_start", "").replace("_end", "")
        data[name] = (plane, values, {"units": "deg",
                                      "long_name": f"longest run of {gait} angles"})
        if not name.endswith(("_start", "_end")):
            data[f"max_{name}"] = ((), float(np.max(np.where(feasible, values, 0.0))),
                                   {"units": "deg", "long_name": f"largest {name} over S"})
    return xr.Dataset(data, coords={
        "delta_alpha": ("delta_alpha", deltas, {"units": "deg",
                                                "long_name": "smallest admissible interval"}),
        "r": ("r_index", r_axis, {"units": "m", "long_name": "leg length on S"}),
        "vy": ("vy_index", vy_axis, {"units": "m/s", "long_name": "vertical speed on S"})})


def steps_into(maps: xr.Dataset, regions: xr.Dataset, E: float, delta_alpha: float,
               gait: Gait | str, source: str, target: str) -> dict[str, np.ndarray]:
    """The states of one region that a single step of ``gait`` takes into another.

    Parameters
    ----------
    maps : xarray.Dataset
        Return maps (``compute_maps``).
    regions : xarray.Dataset
        Their regions (``compute_regions`` of the same maps).
    E : float
        Energy [J], one of both Datasets'.
    delta_alpha : float
        Smallest admissible interval [deg], one of the regions'.
    gait : Gait or str
        The gait of the step.
    source : str
        Mask name of ``regions`` whose states step (``robust_run``...).
    target : str
        Mask name of ``regions`` they step into (``mechanism1_bridge``...).

    Returns
    -------
    dict
        ``source`` (n_r, n_vy) the source region; ``any_angle``: its states with at least one
        angle whose ``gait`` step lands in ``target``; ``admissible``: those with a run of such
        angles spanning ``delta_alpha`` (a robust step), by the regions' membership rule.
    """
    gait = Gait(gait)
    one, sets = maps.sel(energy=E), regions.sel(energy=E, delta_alpha=delta_alpha)
    rule = membership_rule(regions.attrs.get("membership_rule", MembershipRule.CELL))
    image_i, image_j = image_cells(one["r_next"].values, one["vy_next"].values,
                                   one["r"].values, one["vy"].values, rule)
    good = one["outcome"].values == gait.outcome
    start, members = sets[source].values, sets[target].values
    points = run_points(delta_alpha, _check_maps(maps))
    return {"source": start,
            "any_angle": admissible_into(good, image_i, image_j, rule, members, 1, start),
            "admissible": admissible_into(good, image_i, image_j, rule, members, points, start)}


REFINEMENTS = (1, 2, 5, 10)
"""Factors by which ``refine_max_interval`` divides the grid's angle and state spacings."""
REFINE_HALF_WIDTH = 2
"""Half-width of the refined state patch around the best grid state, in grid cells."""


REFINEMENT_COLUMNS = {
    "factor": ("1", "refinement of the angle and state axes (1: the map's own grid)"),
    "angle_step": ("deg", "angle step of the refined axis"),
    "r_step": ("m", "leg-length step of the refined states"),
    "vy_step": ("m/s", "vertical-speed step of the refined states"),
    "gait": ("text", "gait of the longest run of angles"),
    "energy": ("J", "energy where the map's largest interval is attained"),
    "interval": ("deg", "largest admissible interval found at this refinement"),
    "r": ("m", "leg length on S of the state that attains it"),
    "vy": ("m/s", "vertical speed on S of that state"),
}
"""Units and meaning of the columns of ``refine_max_interval``."""


def refine_max_interval(maps: xr.Dataset, regions: xr.Dataset, params: SLIPParams | None = None,
                        options: SolverOptions | None = None,
                        factors: tuple[int, ...] = REFINEMENTS, *,
                        threads: int | None = None) -> pd.DataFrame:
    """The largest admissible interval of any gait, refined around the state that attains it.

    The grid's largest interval (``max_interval_<gait>``, over all energies and gaits) is found
    at one grid state; around it a patch of ±``REFINE_HALF_WIDTH`` cells in r and v_y is
    sampled ``factor`` times finer, and the angles around the run ``factor`` times finer, and
    the longest run of that gait's angles from any state of the patch is measured again (on
    ``threads`` numba threads, default all cores).

    Returns
    -------
    pandas.DataFrame
        One row per factor: ``factor``, ``angle_step`` [deg], ``r_step`` [m], ``vy_step``
        [m/s], ``interval`` [deg] (longest run, (n − 1)·δα), ``gait``, ``energy`` [J], and the
        state ``r`` [m], ``vy`` [m/s] attaining it.
    """
    import pandas as pd

    from .params import check_instance
    from .step import step_angles

    params = check_instance(params, SLIPParams, "params")
    gait, E = max(((g, float(E)) for g in Gait for E in regions.energy.values),
                  key=lambda key: float(regions[f"max_interval_{key[0]}"].sel(energy=key[1])))
    one = regions.sel(energy=E).isel(delta_alpha=0)
    i, j = np.unravel_index(int(np.nanargmax(one[f"interval_{gait}"].values)),
                            one[f"interval_{gait}"].shape)
    r_axis, vy_axis = one["r"].values, one["vy"].values
    dr, dvy = r_axis[1] - r_axis[0], vy_axis[1] - vy_axis[0]
    da = float(maps["alpha"].values[1] - maps["alpha"].values[0])
    low = float(one[f"interval_{gait}_start"].values[i, j]) - 2 * da
    high = float(one[f"interval_{gait}_end"].values[i, j]) + 2 * da
    rows = []
    for factor in factors:
        points = 2 * REFINE_HALF_WIDTH * factor + 1
        r = r_axis[i] + dr * np.linspace(-REFINE_HALF_WIDTH, REFINE_HALF_WIDTH, points)
        vy = vy_axis[j] + dvy * np.linspace(-REFINE_HALF_WIDTH, REFINE_HALF_WIDTH, points)
        alpha = np.arange(max(low, maps["alpha"].values[0]), min(high, 90.0) + 1e-9,
                          da / factor)
        rr, vv = np.meshgrid(r, vy, indexing="ij")
        feasible = is_feasible(E, rr, vv, params)
        patch = rr[feasible], vv[feasible]
        best, points = longest_run_of_patch(
            lambda states, angles: step_angles(E, *(axis[states] for axis in patch), angles,
                                               params, options, threads=threads)[0],
            feasible.sum(), alpha, Gait(gait).outcome, factor)
        rows.append({"factor": factor, "angle_step": da / factor, "r_step": dr / factor,
                     "vy_step": dvy / factor, "gait": gait, "energy": E,
                     "interval": (points - 1) * da / factor,
                     "r": float(patch[0][best]), "vy": float(patch[1][best])})
    return pd.DataFrame(rows)


PATCH_BATCH = 64
"""States ``longest_run_of_patch`` steps at once over the whole angle axis (enough to keep
the threads of ``step_angles`` busy; a batch is also where it checks whether to stop)."""


def longest_run_of_patch(outcomes, n_states: int, alpha: np.ndarray, outcome: int,
                         coarse: int) -> tuple[int, int]:
    """The state with the longest run of ``outcome`` over the angles ``alpha``, exactly as if
    every state were stepped at every angle, while stepping most of them at few angles.

    Every state is first stepped at every ``coarse``-th angle (``alpha[::coarse]``: angles of
    ``alpha``, so the same outcomes). A run on the whole axis contains a run of L of those
    angles (L ≥ 0), so it holds at most (L + 1)·``coarse`` angles: the longest run of the
    first scan bounds the state's. The states are then stepped at every angle, the highest
    bound first, in batches of ``PATCH_BATCH``, until no state left can reach the longest run
    found. Those skipped fall short of it, so the state returned is the one ``argmax`` over
    every state's run gives (the first of a tie). Measured on the quick grid's patch at
    factor 10 (1681 states, 451 angles): 158 states reach the bound, so about a fifth of the
    steps.

    Parameters
    ----------
    outcomes : callable
        ``outcomes(states, angles)``: the ``Outcome`` codes (len(states), len(angles)) of the
        states at indices ``states`` stepped at ``angles`` [deg].
    n_states : int
        Number of states.
    alpha : ndarray, 1-D
        The angle axis [deg].
    outcome : int
        The ``Outcome`` code whose runs are measured.
    coarse : int
        Step of the first scan, in angles of ``alpha`` (1: every state at every angle).

    Returns
    -------
    (int, int)
        Index of the state and the length of its run, in angles (0 when none has one).
    """
    def runs(codes):
        return longest_runs((codes == outcome)[:, None, :])[0][:, 0]

    everyone = np.arange(n_states)
    if coarse == 1:
        length = runs(outcomes(everyone, alpha))
    else:
        bound = (runs(outcomes(everyone, alpha[::coarse])) + 1) * coarse
        length = np.full(n_states, -1)
        order = np.argsort(-bound, kind="stable")
        for start in range(0, n_states, PATCH_BATCH):
            batch = order[start:start + PATCH_BATCH]
            batch = batch[bound[batch] >= length.max(initial=0)]
            if batch.size == 0:  # the bounds fall from here on
                break
            length[batch] = runs(outcomes(batch, alpha))
    best = int(np.argmax(length))
    return best, int(length[best])

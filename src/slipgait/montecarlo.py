"""Robustness checked by simulation: walkers choosing their angles of attack with noise.

The robust regions claim that a walker keeps its gait for ever while it picks angles from an
interval of width Δα. ``monte_carlo`` tests that claim: walkers start on continuous states of
S, draw each angle uniformly from an interval chosen by a policy, and step with the true step
map (``step.step_batch``, not the grid) until they fail or change gait. Survival is reported
for starts inside ρ^G(Δα), inside V^G(Δα) ∖ ρ^G and outside V^G.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
import xarray as xr

from .codes import POLICIES, Gait, Outcome, same_spelling
from .gridsets import (
    MembershipRule,
    contains,
    image_cells,
    lands_in,
    longest_runs,
    members_at,
    membership_rule,
    run_points,
)
from .maps import Grid, compute_maps, select
from .outputs import cf_flags
from .params import SLIPParams, SolverOptions, check_instance
from .regions import check_delta_alpha, compute_regions
from .section import check_energy, is_feasible, r_range, vy_limit
from .step import step_batch

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

START_CLASSES = ("robust", "viable", "outside")
"""Where a walker starts: in ρ^G(Δα), in V^G(Δα) ∖ ρ^G, or in S ∖ V^G."""
SURVIVED = 0
"""``end_code`` of a walker that completed every step in its gait."""
NO_ANGLE = -1
"""``end_code`` of a walker whose state offers no angle of its gait (interval policy)."""
MAX_START_DRAWS = 200
"""Rounds of rejection sampling (4 × n_walkers draws each) before a start class that is still
short of walkers is left with fewer (it is empty or tiny at this energy)."""


@dataclass(frozen=True)
class AngleTables:
    """What the interval policy needs at one energy: the angle axis and, for each target set
    (ρ, V, the gait itself), which angles of each grid state step into it."""

    alpha: np.ndarray
    r_axis: np.ndarray
    vy_axis: np.ndarray
    admissible: tuple[np.ndarray, ...]
    points: int


@dataclass(frozen=True)
class _Request:
    """A checked ``monte_carlo`` request: what the walkers do and what the result records."""

    E: float
    gait: str
    delta_alpha: float
    policy: str
    n_steps: int
    seed: int
    starts: str
    rule: MembershipRule
    grid: Grid
    params: SLIPParams
    options: SolverOptions | None


@dataclass(frozen=True)
class _Walkers:
    """Where the walkers started (``r`` [m], ``vy`` [m/s], start class) and how they did."""

    r: np.ndarray
    vy: np.ndarray
    classes: np.ndarray
    steps: np.ndarray
    end_code: np.ndarray


def _gait_key(gait: str) -> str:
    return Gait.parse(gait).value


MAX_WALKERS = 10_000_000
"""Most walkers of one run (a few arrays of this length are held)."""
MAX_STEPS = 100_000
"""Most steps a walker is asked to take (1000 walkers of this many steps take about 20 min)."""


def _check_count(name: str, value, low: int = 1, high: int = 2**63 - 1) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) \
            or not low <= value <= high:
        raise ValueError(f"`{name}` must be an integer in [{low}, {high}], got {value!r}.")
    return int(value)


def angle_tables(maps: xr.Dataset, regions: xr.Dataset, gait: str, delta_alpha: float,
                 rule: str) -> AngleTables:
    """Admissible angles of every grid state of one energy, into ρ, into V and of the gait.

    ``admissible[k][i, j, a]`` is True when angle ``a`` from grid state (i, j) is a step of the
    gait whose image lies (by ``rule``) in target ``k`` = ρ^G(Δα), V^G(Δα), or anywhere.
    """
    outcome = maps["outcome"].values[0]
    r_axis, vy_axis = maps["r"].values[0], maps["vy"].values[0]
    good = outcome == Gait(gait).outcome
    image_i, image_j = image_cells(maps["r_next"].values[0], maps["vy_next"].values[0], r_axis,
                                   vy_axis, rule)
    one = select(regions, "regions", delta_alpha=delta_alpha).isel(energy=0)
    targets = [lands_in(good, image_i, image_j, rule, one[f"{kind}_{gait}"].values)
               for kind in ("robust", "viable")]
    alpha = maps["alpha"].values
    step = float(alpha[1] - alpha[0])
    return AngleTables(alpha, r_axis, vy_axis, (*targets, good), run_points(delta_alpha, step))


def interval_angles(tables: AngleTables, r: np.ndarray, vy: np.ndarray,
                    rng: np.random.Generator) -> np.ndarray:
    """Angles [deg] drawn by the interval policy for states (r, vy); nan where none exists.

    For each target in turn (ρ, then V, then any step of the gait), the admissible angles
    common to the four corners of the state's grid cell, else those of its nearest grid point;
    the first longest run of at least Δα is the interval, and α is drawn uniformly in it
    (from its first to its last grid angle). Without a run of Δα into any target, the longest
    run of gait angles at the nearest point is used, and nan returned where there is none.
    """
    cell, nearest = MembershipRule.CELL, MembershipRule.NEAREST
    corner_i, corner_j = image_cells(r, vy, tables.r_axis, tables.vy_axis, cell)
    near_i, near_j = image_cells(r, vy, tables.r_axis, tables.vy_axis, nearest)
    low = np.full(r.shape, np.nan)
    high = np.full(r.shape, np.nan)
    pending = np.ones(r.shape, dtype=bool)
    for admissible in tables.admissible:
        for candidate in (members_at(admissible, corner_i, corner_j, cell),
                          members_at(admissible, near_i, near_j, nearest)):
            length, start = (a[:, 0] for a in longest_runs(candidate[:, None, :]))
            found = pending & (length >= tables.points)
            _take_runs(tables.alpha, length, start, found, low, high)
            pending &= ~found
    # the last candidate was the gait's own angles at the nearest point: any run will do
    _take_runs(tables.alpha, length, start, pending & (length > 0), low, high)
    return low + (high - low) * rng.random(r.shape)


def _take_runs(alpha, length, start, chosen, low, high) -> None:
    """Store the first and last angle [deg] of the chosen runs."""
    low[chosen] = alpha[start[chosen]]
    high[chosen] = alpha[start[chosen] + length[chosen] - 1]


def symmetric_angles_for(gaits_table: pd.DataFrame, r: np.ndarray, vy: np.ndarray,
                         delta_alpha: float, r_scale: float,
                         vy_scale: float, rng: np.random.Generator) -> np.ndarray:
    """Angles [deg] drawn by the symmetric policy: uniform in α* ± Δα/2 around the angle α* of
    the symmetric gait nearest to each state (distance in r and v_y relative to the extent of S).
    """
    r_star = gaits_table["r"].to_numpy()
    alpha_star = gaits_table["alpha"].to_numpy()
    distance = np.hypot((r[:, None] - r_star[None, :]) / r_scale, vy[:, None] / vy_scale)
    centre = alpha_star[np.argmin(distance, axis=1)]
    return np.clip(centre + delta_alpha * (rng.random(r.shape) - 0.5), None, 90.0)


def start_classes(r: np.ndarray, vy: np.ndarray, regions_one: xr.Dataset, gait: str,
                  rule: str) -> np.ndarray:
    """Index into START_CLASSES of each state: in ρ^G, in V^G ∖ ρ^G, or outside V^G."""
    r_axis, vy_axis = regions_one["r"].values, regions_one["vy"].values
    robust = contains(regions_one[f"robust_{gait}"].values, r, vy, r_axis, vy_axis, rule)
    viable = contains(regions_one[f"viable_{gait}"].values, r, vy, r_axis, vy_axis, rule)
    return np.where(robust, 0, np.where(viable, 1, 2))


def start_states(E: float, regions_one: xr.Dataset, gait: str, n_walkers: int, starts: str,
                 params: SLIPParams, rng: np.random.Generator,
                 rule: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Start states drawn uniformly over the feasible region of S, and their classes.

    ``starts="stratified"`` gives each class of START_CLASSES a third of the walkers (fewer
    where a class is empty or tiny at this energy); ``"uniform"`` draws over all of S.
    Returns ``(r, vy, start_class)``.
    """
    quotas = _quotas(n_walkers, starts)
    low, high = r_range(E, params)
    limit = vy_limit(E, params)
    chosen: list[np.ndarray] = []
    counts = np.zeros(len(START_CLASSES), dtype=int)
    for _ in range(MAX_START_DRAWS):
        if counts.sum() >= n_walkers:
            break
        r = rng.uniform(low, high, 4 * n_walkers)
        vy = rng.uniform(-limit, limit, 4 * n_walkers)
        states = np.stack([r, vy], axis=1)[is_feasible(E, r, vy, params)]
        if quotas is None:
            chosen.append(states[: n_walkers - counts.sum()])
            counts[0] += len(chosen[-1])
            continue
        classes = start_classes(states[:, 0], states[:, 1], regions_one, gait, rule)
        for index, quota in enumerate(quotas):
            chosen.append(states[classes == index][: quota - counts[index]])
            counts[index] += len(chosen[-1])
    states = np.concatenate(chosen)
    return states[:, 0], states[:, 1], start_classes(states[:, 0], states[:, 1], regions_one,
                                                     gait, rule)


def _quotas(n_walkers: int, starts: str) -> np.ndarray | None:
    """Walkers per start class (None: no quota, uniform over S)."""
    if starts == "uniform":
        return None
    if starts == "stratified":
        quotas = np.full(len(START_CLASSES), n_walkers // len(START_CLASSES))
        quotas[: n_walkers % len(START_CLASSES)] += 1
        return quotas
    raise ValueError(f"`starts` must be 'stratified' or 'uniform', got {starts!r}.")


DEFAULT_SEED = 1
"""Seed of ``monte_carlo`` unless given, on the command line (``--seed``) and in the report
alike (the API's was 0 while the others used 1)."""


def monte_carlo(E: float, gait: str = Gait.WALK, delta_alpha: float = 1.0,
                policy: str = "interval", n_walkers: int = 1000, n_steps: int = 100,
                seed: int = DEFAULT_SEED, grid: Grid | None = None, params: SLIPParams | None = None,
                options: SolverOptions | None = None, starts: str = "stratified",
                rule: str = "cell", cache_dir: str | Path | None = None,
                threads: int | None = None,
                progress: bool | None = None) -> xr.Dataset:
    """Walkers stepping with noisy angles of attack: how long each keeps its gait.

    Parameters
    ----------
    E : float
        Total energy [J].
    gait : {"walk", "run", "grounded_run"}
        The gait the walkers try to keep.
    delta_alpha : float
        Width Δα [deg] of the angle intervals (and of the robust regions compared with).
    policy : {"interval", "symmetric"}
        ``"interval"``: at each step an admissible interval of the region data for the current
        state (``interval_angles``), α uniform in it. ``"symmetric"``: α uniform in
        [α* − Δα/2, α* + Δα/2] around the angle α* of the nearest symmetric gait.
    n_walkers : int
        Walkers, at most ``MAX_WALKERS``.
    n_steps : int
        Steps each walker is asked to take, at most ``MAX_STEPS``.
    seed : int
        Seed of the random generator: the same seed gives the same result.
    grid : Grid, optional
        Grid of the maps and regions (``Grid.paper()`` by default).
    params : SLIPParams, optional
        Model parameters (the paper preset by default).
    options : SolverOptions, optional
        Solver options (the defaults by default).
    starts : {"stratified", "uniform"}
        Starts drawn uniformly over S, a third in each class of START_CLASSES
        (``"stratified"``), or uniformly over all of S.
    rule : {"cell", "nearest"}
        Membership rule of the regions (``regions.compute_regions``).
    cache_dir : path, optional
        As for ``compute_maps``: the maps' cache folder.
    threads : int, optional
        Numba threads of the maps and of the walkers' steps (default: all cores).
    progress : bool, optional
        As for ``compute_maps``: a progress bar while maps are computed.

    Returns
    -------
    xarray.Dataset
        Per walker (dim ``walker``): ``r_start`` [m], ``vy_start`` [m/s], ``walker_class``
        (index into ``START_CLASSES``, the ``start_class`` labels), ``steps`` (steps taken in
        the gait), ``end_code``
        (``SURVIVED`` 0, ``NO_ANGLE`` −1, else the ``Outcome`` of the step that ended the
        walk: another gait or a failure). Per class (dim ``start_class``): ``walkers``,
        ``survival`` on ``step`` 0..n_steps (fraction still in the gait after that many steps)
        and ``survival_rate`` (after all n_steps). ``robust_region`` and ``viable_region`` on
        the grid (``r_index``, ``vy_index``) the starts were classified by. Attrs hold every
        input.

    Raises
    ------
    ValueError
        For bad input, or no symmetric gait of this kind at E (symmetric policy).

    Examples
    --------
    >>> import slipgait as sg
    >>> mc = sg.monte_carlo(820.0, "walk", 1.0, n_walkers=100, n_steps=20,
    ...                     grid=sg.Grid.quick(), progress=False)
    >>> {str(start): round(float(rate), 2) for start, rate in zip(mc.start_class.values,
    ...                                                           mc.survival_rate.values)}
    {'robust': 1.0, 'viable': 0.42, 'outside': 0.03}
    """
    from .progress import map_progress

    request = _check_request(E, gait, delta_alpha, policy, n_steps, seed, starts, rule, grid,
                             params, options)
    n_walkers = _check_count("n_walkers", n_walkers, high=MAX_WALKERS)
    maps = compute_maps([request.E], request.grid, request.params, request.options,
                        cache_dir=cache_dir, threads=threads, progress=progress)
    regions = compute_regions(maps, [request.delta_alpha], request.rule)
    regions_one = regions.isel(energy=0, delta_alpha=0)
    rng = np.random.default_rng(request.seed)
    r, vy, classes = start_states(request.E, regions_one, request.gait, n_walkers,
                                  request.starts, request.params, rng, request.rule)
    choose = _policy(request, maps, regions, threads)
    steps, end_code = _walk(request, r, vy, choose, rng, threads,
                            lambda: map_progress(request.n_steps, progress,
                                                 "steps, all walkers at once"))
    return _result(request, _Walkers(r, vy, classes, steps, end_code), regions_one)


WALKERS_ATTRS = ("energy", "gait", "delta_alpha", "policy", "n_steps", "seed")
"""Attributes every walkers dataset of ``monte_carlo`` carries: its fingerprint."""


def walkers_paths(path: str | Path, energies) -> dict[float, Path]:
    """Where ``slipgait montecarlo --out path`` writes each energy's walkers [J → file]:
    ``path`` itself for one energy, ``<stem>-<E>J<suffix>`` beside it for several."""
    path = Path(path)
    values = [float(E) for E in energies]
    if len(values) == 1:
        return {values[0]: path}
    return {E: path.with_stem(f"{path.stem}-{E:g}J") for E in values}


def is_walkers_file(path: str | Path) -> bool:
    """Whether ``path`` is a netCDF file of ``monte_carlo`` walkers (its attributes)."""
    try:
        with xr.open_dataset(path) as ds:
            return all(name in ds.attrs for name in WALKERS_ATTRS)
    except Exception:  # noqa: BLE001 — anything unreadable is not ours
        return False


def monte_carlo_by_energy(energies: ArrayLike | str, **kwargs) -> dict[float, xr.Dataset]:
    """``monte_carlo(E, **kwargs)`` at each of ``energies``, keyed by E [J].

    ``energies`` as for ``compute_maps`` ("820,860", "780:900:10" or numbers). Every energy is
    checked before the first walker steps, and every other input by the first energy's
    ``monte_carlo`` before its maps are computed, so bad input costs no computation.
    """
    from .maps import parse_energies

    values = [float(E) for E in parse_energies(energies)]
    check_energy(np.array(values), check_instance(kwargs.get("params"), SLIPParams, "params"))
    return {E: monte_carlo(E, **kwargs) for E in values}


def _check_request(E, gait, delta_alpha, policy, n_steps, seed, starts, rule, grid, params,
                   options) -> _Request:
    """``monte_carlo``'s arguments checked, before any map is computed."""
    key = _gait_key(gait)
    known_policy = same_spelling(policy, POLICIES)
    if known_policy is None:
        raise ValueError(f"`policy` must be one of {', '.join(POLICIES)}, got {policy!r}.")
    _quotas(0, starts)  # refuses an unknown ``starts``
    params = check_instance(params, SLIPParams, "params")
    grid = check_instance(grid, Grid, "grid")
    check_delta_alpha([delta_alpha], grid.alpha_span, grid.delta_alpha_floor)
    return _Request(E=float(check_energy(E, params)), gait=key, delta_alpha=delta_alpha,
                    policy=known_policy,
                    n_steps=_check_count("n_steps", n_steps, high=MAX_STEPS),
                    seed=_check_count("seed", seed, low=0), starts=starts,
                    rule=membership_rule(rule), grid=grid,
                    params=params, options=options)


def _policy(request: _Request, maps: xr.Dataset, regions: xr.Dataset, threads: int | None):
    """The angle chooser ``choose(r, vy, rng) -> alpha [deg]`` of the request's policy (the
    symmetric one scans for gaits on ``threads``)."""
    if request.policy == "interval":
        tables = angle_tables(maps, regions, request.gait, request.delta_alpha, request.rule)
        return lambda r, vy, rng: interval_angles(tables, r, vy, rng)
    from .gaits import symmetric_gaits

    E, params = request.E, request.params
    table = symmetric_gaits(E, request.gait, params, request.options, grid=request.grid,
                            threads=threads)
    if table.empty:
        raise ValueError(f"No symmetric {Gait(request.gait).label} gait exists at E = {E:g} J; "
                         "the symmetric policy needs one (use policy='interval').")
    r_scale = float(np.ptp(r_range(E, params)))
    vy_scale = 2.0 * float(vy_limit(E, params))
    return lambda r, vy, rng: symmetric_angles_for(table, r, vy, request.delta_alpha, r_scale,
                                                   vy_scale, rng)


def _walk(request: _Request, r, vy, choose, rng, threads, progress):
    """Step all walkers together until each fails, changes gait or completes ``n_steps``."""
    E, n_steps, params, options = request.E, request.n_steps, request.params, request.options
    steps = np.zeros(r.size, dtype=np.int64)
    end_code = np.full(r.size, SURVIVED, dtype=np.int64)
    alive = np.ones(r.size, dtype=bool)
    r, vy = r.copy(), vy.copy()
    with progress() as advance:
        for _ in range(n_steps):
            walkers = np.flatnonzero(alive)
            if walkers.size == 0:
                break
            alpha = choose(r[walkers], vy[walkers], rng)
            lost = np.isnan(alpha)
            end_code[walkers[lost]] = NO_ANGLE
            alive[walkers[lost]] = False
            walkers, alpha = walkers[~lost], alpha[~lost]
            codes, r_next, vy_next = step_batch(E, r[walkers], vy[walkers], alpha, params,
                                                options, threads)
            kept = codes == Gait(request.gait).outcome
            steps[walkers[kept]] += 1
            r[walkers], vy[walkers] = r_next, vy_next
            end_code[walkers[~kept]] = codes[~kept]
            alive[walkers[~kept]] = False
            advance(1)
    return steps, end_code


def survival_curves(steps: np.ndarray, classes: np.ndarray,
                    n_steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Fraction of each class's walkers still in the gait after 0..n_steps steps, and the
    number of walkers per class (nan curves for an empty class)."""
    n = np.array([np.sum(classes == index) for index in range(len(START_CLASSES))])
    counts = np.arange(n_steps + 1)
    curves = np.full((len(START_CLASSES), n_steps + 1), np.nan)
    for index in range(len(START_CLASSES)):
        if n[index]:
            curves[index] = np.mean(steps[classes == index, None] >= counts[None, :], axis=0)
    return curves, n


def _result(request: _Request, walkers: _Walkers, regions_one: xr.Dataset) -> xr.Dataset:
    """Wrap walkers, survival curves and the regions they were classified by as a Dataset."""
    gait, n_steps = request.gait, request.n_steps
    r, vy, classes, steps = walkers.r, walkers.vy, walkers.classes, walkers.steps
    curves, n = survival_curves(steps, classes, n_steps)
    walker = ("walker",)
    plane = ("r_index", "vy_index")
    return xr.Dataset(
        {"r_start": (walker, r, {"units": "m", "long_name": "start leg length on S"}),
         "vy_start": (walker, vy, {"units": "m/s", "long_name": "start vertical speed on S"}),
         "walker_class": (walker, classes.astype(np.int8),
                          {"long_name": "start region of the walker, index into start_class",
                           **cf_flags({name: k for k, name in enumerate(START_CLASSES)})}),
         "steps": (walker, steps, {"long_name": f"steps taken in {gait}", "units": "1"}),
         "end_code": (walker, walkers.end_code.astype(np.int8),
                      {"long_name": "0 survived, -1 no angle, else Outcome of the last step",
                       **cf_flags({"survived": SURVIVED, "no_angle": NO_ANGLE}
                                  | {o.name.lower(): int(o) for o in Outcome})}),
         "walkers": ("start_class", n, {"long_name": "walkers starting in the class",
                                        "units": "1"}),
         "survival": (("start_class", "step"), curves,
                      {"long_name": "fraction of walkers still in the gait", "units": "1"}),
         "survival_rate": ("start_class", curves[:, -1],
                           {"long_name": f"fraction surviving {n_steps} steps", "units": "1"}),
         "robust_region": (plane, regions_one[f"robust_{gait}"].values,
                           {"long_name": "ρ of the gait at Δα on the grid"}),
         "viable_region": (plane, regions_one[f"viable_{gait}"].values,
                           {"long_name": "V of the gait at Δα on the grid"})},
        coords={"start_class": ("start_class", list(START_CLASSES),
                                {"long_name": "where the walker started: inside ρ, in V ∖ ρ, "
                                              "outside V"}),
                "step": ("step", np.arange(n_steps + 1),
                         {"long_name": "steps taken", "units": "1"}),
                "r": ("r_index", regions_one["r"].values, dict(regions_one["r"].attrs)),
                "vy": ("vy_index", regions_one["vy"].values, dict(regions_one["vy"].attrs))},
        attrs={"energy": request.E, "gait": gait, "delta_alpha": float(request.delta_alpha),
               "policy": request.policy, "n_steps": n_steps, "seed": int(request.seed),
               "starts": request.starts, "membership_rule": request.rule.value,
               **{f"grid_{k}": v for k, v in vars(request.grid).items()},
               **request.params.as_attrs()})

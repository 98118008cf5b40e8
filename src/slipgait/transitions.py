"""Planned walk↔run transitions between symmetric robust gaits (paper §3.2–3.3).

A transition starts on a symmetric robust gait and ends on a symmetric robust gait of the
other kind, chosen by a strategy. It is planned on the region grid of one energy as a shortest
path through the sets that the paper's two mechanisms allow, and executed on the continuous
state, re-planned at every step, each angle taken inside an admissible interval (≥ Δα) of the
actual state.
"""

from __future__ import annotations

import contextlib
import contextvars
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import shortest_path

from .codes import STRATEGIES, Gait, same_spelling
from .gaits import symmetric_gaits
from .gridsets import MembershipRule, contains, image_cells, in_runs, run_bounds, run_points
from .maps import Grid, compute_maps, select
from .observables import (froude_at_section, height_amplitude, hip_amplitude, hip_excursion_pp,
                          step_duty_factors)
from .outputs import notebook_html
from .params import SLIPParams, SolverOptions, check_instance
from .regions import check_delta_alpha, compute_regions
from .step import simulate, step_angles, step_batch, step_heights
from .trajectory import Trajectory

BEFORE, BRIDGE, AFTER = 0, 1, 2
"""Phases of a transition: on the start gait, on the bridge (mechanism 1), on the target."""
MAX_STEPS = 40
"""Longest transition tried [steps]."""
HOLD_STEPS = 3
"""Steps taken on the target gait after reaching it."""
LEAD_STEPS = 4
"""Steps of the steady start gait simulated before the transition (phase ``lead``), so that
every series shows the gait before it changes (paper fig. DFE: "several steps before and
after each transition")."""
STEP_COLUMNS = {
    "index": ("1", "step number, from 0"),
    "phase": ("text", "lead (steady start gait), before, bridge, after, hold (steady target)"),
    "gait": ("text", "gait of the step"),
    "alpha": ("deg", "angle of attack of the step"),
    "interval_low": ("deg", "lower end of the admissible interval holding alpha"),
    "interval_high": ("deg", "upper end of the admissible interval holding alpha"),
    "r": ("m", "leg length on S at the step's start"),
    "vy": ("m/s", "vertical speed on S at the step's start"),
    "vx": ("m/s", "forward speed on S at the step's start"),
    "froude": ("1", "Froude number ω² r0 / g with ω = v_x / r on S"),
    "hip_excursion_pp": ("m", "peak-to-peak body height over the step"),
    "hip_amplitude": ("m", "hip excursion: half of hip_excursion_pp"),
    "duty_factor": ("1", "mean over both legs of the fraction of the step each is on the ground"),
}
"""Units and meaning of the columns of ``TransitionResult.steps``."""
PAIRS_TRIED = 25
"""Targets tried for each start gait, best first by the strategy, before the next start."""


class NoTransition(ValueError):
    """No admissible transition exists for the request; the message says why."""


@dataclass(frozen=True)
class TransitionResult:
    """A planned and executed transition.

    Attributes
    ----------
    steps : pandas.DataFrame
        One row per step: ``index``, ``phase`` (lead: the steady start gait; before, bridge,
        after: the transition; hold: the steady target gait), ``gait``,
        ``alpha`` [deg], ``interval_low``, ``interval_high`` [deg] (the admissible interval
        holding α), ``r``, ``vy``, ``vx`` (state on S before the step), ``froude``,
        ``hip_amplitude`` and ``hip_excursion_pp`` [m] (half and whole peak-to-peak body height
        over the step), ``duty_factor``.
    trajectory : Trajectory
        The simulated transition.
    start : pandas.Series
        The symmetric gait it starts from (a row of ``symmetric_gaits``).
    target : pandas.Series
        The symmetric gait it ends on.
    mechanism : int
        1 (through non-robust viable walking) or 2 (robust to robust in one step).
    strategy : str
        The strategy used.
    """

    steps: pd.DataFrame
    trajectory: Trajectory
    start: pd.Series
    target: pd.Series
    mechanism: int
    strategy: str

    def __repr__(self) -> str:
        """One line: strategy, gaits with their Froude numbers, length and mechanism."""
        return (f"TransitionResult({self.strategy}: {self.start.gait} (Froude "
                f"{float(self.start.froude):.3f}) → {self.target.gait} (Froude "
                f"{float(self.target.froude):.3f}) in {len(self.transition)} transition steps "
                f"({len(self.steps)} with the steady steps before and after), mechanism "
                f"{self.mechanism})")

    def _repr_html_(self) -> str:
        """In a notebook: the one-line summary above the table of steps."""
        return notebook_html(repr(self), self.steps)

    @property
    def transition(self) -> pd.DataFrame:
        """The steps of the transition proper: neither the steady lead nor the hold steps."""
        return self.steps[~self.steps.phase.isin(("lead", "hold"))]

    def path(self) -> pd.DataFrame:
        """States on S (columns ``r`` [m], ``vy`` [m/s]) of the transition proper: the state
        before each of its steps (the first is the symmetric start gait), then the state its
        last step reaches, within a grid cell of the symmetric target gait."""
        steps = self.transition
        last = self.trajectory.steps.iloc[int(steps["index"].iloc[-1])]
        return pd.DataFrame({"r": [*steps.r, float(last.r_next)],
                             "vy": [*steps.vy, float(last.vy_next)]})


@dataclass(frozen=True)
class _Setting:
    """Everything the planner needs at one energy."""

    E: float
    start: str
    target: str
    alphas: np.ndarray
    r_axis: np.ndarray
    vy_axis: np.ndarray
    sets: dict
    outcome: np.ndarray
    r_next: np.ndarray
    vy_next: np.ndarray
    run_points: int
    params: SLIPParams
    options: SolverOptions | None
    threads: int | None
    steps: dict = field(default_factory=dict, compare=False, repr=False)
    """``_step_every_angle``'s steps, by state."""
    amplitudes: dict = field(default_factory=dict, compare=False, repr=False)
    """``_hip_amplitude_of_step``'s amplitudes, by state and angle index."""


def _moves(setting: _Setting):
    """(phase, gait, destination set, next phase) of every move the mechanisms allow."""
    start, target = setting.start, setting.target
    moves = [(BEFORE, start, "robust_start", BEFORE), (BEFORE, start, "robust_target", AFTER),
             (AFTER, target, "robust_target", AFTER)]
    if start == Gait.WALK:  # mechanism 1 works from walking to running only
        moves += [(BEFORE, start, "bridge", BRIDGE), (BRIDGE, start, "robust_target", AFTER)]
    return moves


def _transition_graph(setting: _Setting):
    """The graph of admissible moves between (phase, i, j) nodes, edges pointing backwards
    (from image to source) so that one search from a target gives every node's distance.

    Edges come from the stored maps: an angle inside an admissible run whose image lies in the
    move's destination set leads to the image's nearest grid point.
    """
    n_r, n_vy = setting.r_axis.size, setting.vy_axis.size
    nodes = n_r * n_vy
    near_i, near_j = image_cells(setting.r_next, setting.vy_next, setting.r_axis,
                                 setting.vy_axis, MembershipRule.NEAREST)
    sources, targets = [], []
    for phase, gait, destination, next_phase in _moves(setting):
        mask = setting.sets[destination]
        lands = contains(mask, setting.r_next, setting.vy_next, setting.r_axis, setting.vy_axis,
                         MembershipRule.CELL)
        good = (setting.outcome == Gait(gait).outcome) & lands
        usable = in_runs(good, setting.run_points) & setting.sets[_phase_set(phase)][..., None]
        a, b, c = np.nonzero(usable)
        sources.append(phase * nodes + a * n_vy + b)
        targets.append(next_phase * nodes + near_i[a, b, c] * n_vy + near_j[a, b, c])
    src, dst = np.concatenate(sources), np.concatenate(targets)
    keys = np.unique(src.astype(np.int64) * 3 * nodes + dst)
    src, dst = keys // (3 * nodes), keys % (3 * nodes)
    return coo_matrix((np.ones(src.size), (dst, src)), shape=(3 * nodes, 3 * nodes)).tocsr()


def _exact_steps(setting: _Setting, graph, target_point: tuple[int, int], n_steps: int,
                 known: np.ndarray | None = None) -> np.ndarray:
    """Which (phase, i, j) nodes reach the target grid point on the target gait in exactly
    k moves, for k = 0 … ``n_steps``: a bool array (n_steps + 1, 3, n_r, n_vy); ``known``, the
    answer for fewer steps, is extended rather than recomputed.

    Walks may revisit nodes (a step inside a robust gait's region, say), so every length from
    the fewest on may be possible; the planner keeps to one with ``plan_transition(n_steps=)``.
    """
    n_r, n_vy = setting.r_axis.size, setting.vy_axis.size
    reach = np.zeros((n_steps + 1, 3 * n_r * n_vy), dtype=bool)
    if known is None:
        reach[0, AFTER * n_r * n_vy + target_point[0] * n_vy + target_point[1]] = True
        known = reach[:1].reshape(1, 3, n_r, n_vy)
    reach[:known.shape[0]] = known.reshape(known.shape[0], -1)
    backwards = graph.T.tocsr()  # graph[dst, src] = 1 for a move src → dst
    for k in range(known.shape[0], n_steps + 1):
        reach[k] = backwards @ reach[k - 1].astype(float) > 0
    return reach.reshape(n_steps + 1, 3, n_r, n_vy)


def _distance_to(setting: _Setting, graph, target_point: tuple[int, int]) -> np.ndarray:
    """Fewest steps from each (phase, i, j) node to the target grid point on the target gait."""
    n_r, n_vy = setting.r_axis.size, setting.vy_axis.size
    goal = AFTER * n_r * n_vy + target_point[0] * n_vy + target_point[1]
    distance = shortest_path(graph, method="D", unweighted=True, indices=goal)
    return distance.reshape(3, n_r, n_vy)


def _phase_set(phase: int) -> str:
    return {BEFORE: "robust_start", BRIDGE: "bridge", AFTER: "robust_target"}[phase]


def _step_every_angle(setting: _Setting, r: float, vy: float):
    """Outcome and image of the step from (r, vy) at every angle of the grid's axis
    (read-only arrays), stepped once per state for every plan made from ``setting``: the
    executions of one preparation's plans come back to the same continuous states (at 840 J
    on the quick grid, 441 distinct states in the 2754 steps of the strategies and the
    transition lengths)."""
    key = (float(r), float(vy))
    if key not in setting.steps:
        stepped = step_angles(setting.E, r, vy, setting.alphas, setting.params,
                              setting.options, threads=setting.threads)
        for array in stepped:
            array.flags.writeable = False
        setting.steps[key] = stepped
    return setting.steps[key]


def _lands_as(setting: _Setting, step, gait: str, destination: str) -> np.ndarray:
    """Which angles of the axis give ``step = (codes, r', v_y')`` (``_step_every_angle``) a
    step of ``gait`` that lands in the set ``destination``."""
    codes, r1, vy1 = step
    return (codes == Gait(gait).outcome) & contains(setting.sets[destination], r1, vy1,
                                             setting.r_axis, setting.vy_axis)


def _nearest_point(setting: _Setting, r: float, vy: float) -> tuple[int, int]:
    return (int(np.argmin(np.abs(setting.r_axis - r))),
            int(np.argmin(np.abs(setting.vy_axis - vy))))


def _choose(setting, distance, phase, r, vy, target_state, hip_target=None, strict=False):
    """Best admissible move from the continuous state (r, vy) in ``phase``.

    Scans every grid angle on the actual state; keeps angles inside runs (≥ Δα) whose steps
    have the move's gait and land in its destination set; takes one whose image is fewest
    planned steps from the target; among those, the one whose step's hip amplitude is nearest
    ``hip_target`` [m] when given (the constant-hip strategy), then the one whose image is
    nearest the target. Returns (alpha, low, high, gait, next_phase, r', vy') or None; with
    ``strict``, None also when no move's image has a finite ``distance``.
    """
    scale = np.array([setting.r_axis[1] - setting.r_axis[0],
                      setting.vy_axis[1] - setting.vy_axis[0]])
    step = _step_every_angle(setting, r, vy)
    _, r1, vy1 = step
    candidates = []  # (planned steps to go, miss, angle index, good angles, gait, next phase)
    for move_phase, gait, destination, next_phase in _moves(setting):
        if move_phase != phase:
            continue
        good = _lands_as(setting, step, gait, destination)
        for a in np.flatnonzero(in_runs(good[None], setting.run_points)[0]):
            i, j = _nearest_point(setting, r1[a], vy1[a])
            miss = np.hypot(*((np.array([r1[a], vy1[a]]) - target_state) / scale))
            candidates.append((distance[next_phase, i, j], miss, a, good, gait, next_phase))
    if not candidates:
        return None
    fewest = min(candidate[0] for candidate in candidates)
    if strict and not np.isfinite(fewest):
        return None
    shortest = [candidate for candidate in candidates if candidate[0] == fewest]

    def key(candidate):
        if hip_target is None:
            return candidate[1]
        return (abs(_hip_amplitude_of_step(setting, r, vy, candidate[2]) - hip_target),
                candidate[1])

    _, _, a, good, gait, next_phase = min(shortest, key=key)
    low, high = run_bounds(good, a, setting.alphas)
    return (float(setting.alphas[a]), low, high, gait, next_phase, float(r1[a]), float(vy1[a]))


def _pairs(gaits: pd.DataFrame, start: str, target: str, strategy: str, ratio,
           start_froude: float | None):
    """Start/target symmetric robust gait pairs in the order they are tried.

    The start gait comes first by a rule shared by all strategies: the fastest symmetric
    robust gait of the start kind in Froude number (or the one nearest ``start_froude``), then
    the next; for each start, the targets best first by the strategy.
    """
    robust = gaits[gaits["robust"] == True]  # noqa: E712
    first, second = robust[robust.gait == start], robust[robust.gait == target]
    if first.empty or second.empty:
        missing = start if first.empty else target
        raise NoTransition(f"There is no symmetric robust {missing} gait at this energy and Δα.")
    rank = -first.froude if start_froude is None else (first.froude - start_froude).abs()
    cost = []
    for order, i in enumerate(rank.sort_values(kind="stable").index):
        a = first.loc[i]
        for j, b in second.iterrows():
            if strategy == "froude":
                value = abs(a.froude - b.froude)
            elif strategy == "hip":
                value = abs(a.hip_amplitude - b.hip_amplitude)
            else:
                value = abs(b.hip_amplitude / a.hip_amplitude - ratio)
            cost.append((order, value, j))
    cost.sort()
    return [(first.loc[rank.sort_values(kind="stable").index[order]], second.loc[j], value)
            for order, value, j in cost]


def _check_request(start, strategy, ratio, start_froude, n_steps=None) -> tuple[Gait, str]:
    """The request's start gait and strategy in their one spelling, once checked."""
    start = Gait.parse(start, (Gait.WALK, Gait.RUN), "start")
    if n_steps is not None and (isinstance(n_steps, bool) or not isinstance(n_steps, int)
                                or not 1 <= n_steps <= MAX_STEPS):
        raise ValueError(f"`n_steps` must be an integer in [1, {MAX_STEPS}] or None, got "
                         f"{n_steps!r}.")
    known = same_spelling(strategy, STRATEGIES)
    if known is None:
        raise ValueError(f"`strategy` must be one of {STRATEGIES}, got {strategy!r}.")
    strategy = known
    if strategy == "hip-ratio" and (ratio is None or not np.isfinite(ratio) or ratio <= 0):
        raise ValueError("The 'hip-ratio' strategy needs a positive `ratio` (target hip "
                         f"excursion / start hip excursion), got {ratio!r}.")
    if start_froude is not None and not (np.isfinite(start_froude) and start_froude > 0):
        raise ValueError(f"`start_froude` must be a positive Froude number, got "
                         f"{start_froude!r}.")
    return start, strategy


def plan_transition(E: float, delta_alpha: float = 1.0, start: str = Gait.WALK,
                    strategy: str = "froude", ratio: float | None = None,
                    params: SLIPParams | None = None, options: SolverOptions | None = None,
                    grid: Grid | None = None, maps: xr.Dataset | None = None,
                    start_froude: float | None = None, *, n_steps: int | None = None,
                    cache_dir: str | Path | None = None, threads: int | None = None,
                    progress: bool | None = None) -> TransitionResult:
    """Plan and execute a transition between symmetric robust gaits at energy E.

    Parameters
    ----------
    E : float
        Total energy [J].
    delta_alpha : float
        Smallest admissible angle interval Δα [deg] of every step.
    start : {"walk", "run"}
        Gait to start from; the target is the other one.
    strategy : {"froude", "hip", "hip-ratio"}
        Choose the target gait by equal Froude number, equal hip excursion (amplitude), or a
        given ratio of hip excursions (target / start, ``ratio``).
    params : SLIPParams, optional
        Model parameters (the paper preset by default).
    options : SolverOptions, optional
        Solver options (the defaults by default).
    grid : Grid, optional
        Grid of the maps and regions (``Grid.paper()`` by default; cached as by
        ``compute_maps``).
    maps : xarray.Dataset, optional
        Return maps holding E (computed when not given).
    start_froude : float, optional
        Start from the symmetric robust gait of the start kind whose Froude number is nearest
        this value; by default the fastest one (highest Froude number), for every strategy, so
        that the strategies' Froude numbers compare with the paper's (which start near the top
        of the robust walking range). Should no admissible path leave it, the next start gait
        in that order is tried.
    n_steps : int, optional
        Make exactly this many transition steps, in [1, ``MAX_STEPS``]; by default as few as
        the plan allows. Transition steps are those of ``TransitionResult.transition``
        (phases ``before``, ``bridge``, ``after``): from the symmetric start gait until the
        target gait is reached. ``TransitionResult.steps`` holds ``LEAD_STEPS`` steady steps
        of the start gait before them and ``HOLD_STEPS`` of the target after them, so it has
        ``LEAD_STEPS + n_steps + HOLD_STEPS`` rows. Each step goes to a grid cell from which
        the target is exactly the remaining number of moves away.
    cache_dir : path, optional
        As for ``compute_maps``: the maps' cache folder.
    threads : int, optional
        Numba threads of the maps and of the planning steps (default: all cores).
    progress : bool, optional
        As for ``compute_maps``: a progress bar while maps are computed.

    Returns
    -------
    TransitionResult
        Its steps begin with ``LEAD_STEPS`` steps of the steady start gait (phase ``lead``)
        and end with ``HOLD_STEPS`` on the target (phase ``hold``), around the transition
        proper (``TransitionResult.transition``).

    Raises
    ------
    NoTransition
        When no symmetric robust gait of a kind exists, or no admissible path (of
        ``n_steps`` moves, when given) joins any pair.
    ValueError
        For bad arguments.

    Examples
    --------
    >>> import slipgait as sg
    >>> plan = sg.plan_transition(840.0, 1.0, "walk", "froude", grid=sg.Grid.quick(),
    ...                           progress=False)
    >>> plan.mechanism, plan.start.gait, plan.target.gait
    (1, 'walk', 'run')
    """
    start, strategy = _check_request(start, strategy, ratio, start_froude, n_steps)
    prepared = _prepare(E, delta_alpha, start, params, options, grid, maps,
                        {"cache_dir": cache_dir, "threads": threads, "progress": progress})
    return _plan(prepared, strategy, ratio, start_froude, n_steps)


def transition_lengths(E: float, delta_alpha: float = 1.0, start: str = Gait.WALK,
                       strategy: str = "froude", ratio: float | None = None,
                       lengths=range(1, 11), params: SLIPParams | None = None,
                       options: SolverOptions | None = None, grid: Grid | None = None,
                       maps: xr.Dataset | None = None, *, cache_dir: str | Path | None = None,
                       threads: int | None = None, progress: bool | None = None
                       ) -> dict[int, TransitionResult | None]:
    """The transitions of exactly each of ``lengths`` steps that ``plan_transition`` can make
    (None where it cannot), sharing one preparation (regions, symmetric gaits, the move graph).

    Arguments as for ``plan_transition``; ``lengths`` are numbers of transition steps. Backs
    the paper's "the number of steps … can be select[ed] in a wide range, at least from 3 to 8".
    """
    lengths = list(lengths)  # checked, then planned: a generator is read once
    for n in lengths:
        start, strategy = _check_request(start, strategy, ratio, None, n)
    prepared = _prepare(E, delta_alpha, start, params, options, grid, maps,
                        {"cache_dir": cache_dir, "threads": threads, "progress": progress})
    made = {}
    for n in lengths:
        try:
            made[int(n)] = _plan(prepared, strategy, ratio, None, int(n))
        except NoTransition:
            made[int(n)] = None
    return made


FEWEST_COLUMNS = {
    "start_r": ("m", "leg length on S of the symmetric robust start gait"),
    "start_alpha": ("deg", "its angle of attack"),
    "start_froude": ("1", "its Froude number"),
    "target_r": ("m", "leg length on S of the symmetric robust target gait"),
    "target_alpha": ("deg", "its angle of attack"),
    "target_froude": ("1", "its Froude number"),
    "steps": ("1", "fewest transition steps from the start gait to the target gait on the "
                   "planner's move graph (nan: no admissible path)"),
    "executed_steps": ("1", "transition steps of the pair's transition executed on the "
                            "continuous state in exactly that many steps: the first pair of "
                            "each length that executes (nan for the others)"),
}
"""Units and meaning of the columns of ``fewest_transition_steps``."""


def fewest_transition_steps(E: float, delta_alpha: float = 1.0, start: str = Gait.WALK,
                            params: SLIPParams | None = None,
                            options: SolverOptions | None = None, grid: Grid | None = None,
                            maps: xr.Dataset | None = None, *,
                            cache_dir: str | Path | None = None, threads: int | None = None,
                            progress: bool | None = None) -> pd.DataFrame:
    """The fewest transition steps between every symmetric robust gait of kind ``start`` and
    every one of the other kind at E: the variety of transitions the model can generate, each
    as short as it can be (a shortest path never idles on the start gait, as a plan of a
    requested length may: ``transition_lengths``).

    Counted as ``plan_transition`` counts ``n_steps``: the moves of the before, bridge and
    after phases on the planner's graph of admissible steps between grid points (Δα, the
    robust regions, mechanism 1's bridge), one row per pair (``FEWEST_COLUMNS``). Arguments
    as for ``plan_transition``.

    Raises
    ------
    NoTransition
        If there is no symmetric robust gait of one of the two kinds.
    """
    start, _ = _check_request(start, "froude", None, None)
    prepared = _prepare(E, delta_alpha, start, params, options, grid, maps,
                        {"cache_dir": cache_dir, "threads": threads, "progress": progress})
    setting = prepared.setting
    robust = prepared.gaits[prepared.gaits["robust"] == True]  # noqa: E712
    first, second = robust[robust.gait == setting.start], robust[robust.gait == setting.target]
    if first.empty or second.empty:
        missing = setting.start if first.empty else setting.target
        raise NoTransition(f"There is no symmetric robust {missing} gait at {E:g} J and Δα = "
                           f"{delta_alpha:g}°.")
    rows, pairs = [], []
    for b in second.itertuples(index=False):
        distance = prepared.distance(_nearest_point(setting, b.r, 0.0))
        for a in first.itertuples(index=False):
            steps = distance[(BEFORE, *_nearest_point(setting, a.r, 0.0))]
            rows.append({"start_r": a.r, "start_alpha": a.alpha, "start_froude": a.froude,
                         "target_r": b.r, "target_alpha": b.alpha, "target_froude": b.froude,
                         "steps": float(steps) if np.isfinite(steps) else np.nan,
                         "executed_steps": np.nan})
            pairs.append((a, b))
    table = pd.DataFrame(rows, columns=list(FEWEST_COLUMNS))
    for length in sorted(table.steps.dropna().unique()):  # each length shown executed once
        for index in table.index[table.steps == length][:PAIRS_TRIED]:
            executed = _executed_in(prepared, *pairs[index], int(length))
            if executed is not None:
                table.loc[index, "executed_steps"] = executed
                break
    return table


def _executed_in(prepared: _Prepared, first, second, n_steps: int) -> int | None:
    """Transition steps of the transition from the gait ``first`` to ``second`` executed in
    exactly ``n_steps`` (``_execute``), or None if the continuous state leaves that plan."""
    setting = prepared.setting
    goal = _nearest_point(setting, second.r, 0.0)
    try:
        result = _execute(setting, prepared.distance(goal), pd.Series(first._asdict()),
                          pd.Series(second._asdict()), "froude", prepared.reach(goal, n_steps))
    except NoTransition:
        return None
    return len(result.transition)


@dataclass(frozen=True)
class _Prepared:
    """What every plan at one energy, Δα and start gait shares, with the searches of the move
    graph done once per target point (``distance``, ``reach``) for all plans made from it."""

    setting: _Setting
    gaits: pd.DataFrame
    graph: object
    delta_alpha: float
    distances: dict = field(default_factory=dict)
    reaches: dict = field(default_factory=dict)
    pair_orders: dict = field(default_factory=dict)

    def pairs(self, strategy: str, ratio, start_froude) -> list:
        """``_pairs`` of the preparation's gaits, ordered once for each strategy, ratio and
        start Froude number (a plan of each length orders the same pairs again: 66 orders,
        43 ms each, of 8 kinds in the transition lengths at 840 J on the finer quick grid).
        The pairs are shared: a plan's result holds copies."""
        key = (strategy, ratio, start_froude)
        if key not in self.pair_orders:
            self.pair_orders[key] = _pairs(self.gaits, self.setting.start, self.setting.target,
                                           strategy, ratio, start_froude)
        return self.pair_orders[key]

    def distance(self, goal: tuple[int, int]) -> np.ndarray:
        """``_distance_to`` the target grid point ``goal``."""
        if goal not in self.distances:
            self.distances[goal] = _distance_to(self.setting, self.graph, goal)
        return self.distances[goal]

    def reach(self, goal: tuple[int, int], n_steps: int) -> np.ndarray:
        """``_exact_steps`` to ``goal`` for k = 0 … ``n_steps``, extending the longest one
        computed so far."""
        known = self.reaches.get(goal)
        if known is None or known.shape[0] <= n_steps:
            self.reaches[goal] = known = _exact_steps(self.setting, self.graph, goal, n_steps,
                                                      known)
        return known[:n_steps + 1]


_SHARED_PREPARATIONS: contextvars.ContextVar[dict | None] = contextvars.ContextVar(
    "shared_preparations", default=None)


@contextlib.contextmanager
def shared_preparations():
    """Within the block, the plans made at one energy, Δα, start gait, model, grid and maps
    object share one preparation (the regions, the symmetric gaits, the move graph, and the
    searches of it: ``_Prepared``) instead of each making its own, as the lengths of one
    ``transition_lengths`` call already do. For callers that plan many transitions from maps
    they hold, unchanged, for the whole block (``comparison.paper_transitions`` and
    ``paper_transition_lengths``: 14 preparations of 2 kinds at 840 J). The plans are the ones
    made without it (every search of the graph is a function of the graph and its target
    alone). Blocks nest: an inner one shares the outer one's."""
    token = _SHARED_PREPARATIONS.set({}) if _SHARED_PREPARATIONS.get() is None else None
    try:
        yield
    finally:
        if token is not None:
            _SHARED_PREPARATIONS.reset(token)


def _prepare(E, delta_alpha, start, params, options, grid, maps, compute) -> _Prepared:
    """The planner's setting, the symmetric gaits and the move graph at E (maps computed with
    ``compute`` = cache_dir, threads, progress when not given): the one made before in a
    ``shared_preparations`` block for the same arguments (the same maps object), if any."""
    shared = _SHARED_PREPARATIONS.get()
    key = (E, delta_alpha, start, params, options, grid, id(maps), compute.get("cache_dir"),
           compute.get("threads"))
    try:
        made = None if shared is None else shared.get(key)
    except TypeError:  # an argument that is no key (an array): not shared, checked anew
        shared = made = None
    if made is not None and made[0] is maps:
        return made[1]
    prepared = _prepared_anew(E, delta_alpha, start, params, options, grid, maps, compute)
    if shared is not None:
        shared[key] = (maps, prepared)  # holding maps keeps its id from being reused
    return prepared


def _prepared_anew(E, delta_alpha, start, params, options, grid, maps, compute) -> _Prepared:
    """``_prepare`` without sharing."""
    params = check_instance(params, SLIPParams, "params")
    grid = check_instance(grid, Grid, "grid")
    check_delta_alpha([delta_alpha], grid.alpha_span, grid.delta_alpha_floor)
    if maps is None:
        maps = compute_maps([E], grid, params, options, **compute)
    one = select(maps, "maps", energy=E)
    all_regions = compute_regions(maps.sel(energy=[E]), delta_alpha)
    regions = all_regions.isel(energy=0, delta_alpha=0)
    target = Gait.RUN if start == Gait.WALK else Gait.WALK
    setting = _Setting(
        E=float(E), start=start, target=target, alphas=one["alpha"].values,
        r_axis=one["r"].values, vy_axis=one["vy"].values,
        sets={"robust_start": regions[f"robust_{start}"].values,
              "robust_target": regions[f"robust_{target}"].values,
              "bridge": regions["mechanism1_bridge"].values},
        outcome=one["outcome"].values, r_next=one["r_next"].values,
        vy_next=one["vy_next"].values,
        run_points=run_points(delta_alpha, float(one.alpha[1] - one.alpha[0])),
        params=params, options=options, threads=compute["threads"])
    gaits = symmetric_gaits(E, "all", params, options, n_r=grid.n_r, grid=grid,
                            regions=all_regions, threads=compute["threads"])
    return _Prepared(setting, gaits, _transition_graph(setting), float(delta_alpha))


def _plan(prepared: _Prepared, strategy, ratio, start_froude, n_steps) -> TransitionResult:
    """The first start/target pair (``_pairs``) with an admissible path (of exactly
    ``n_steps`` moves, when given), executed."""
    setting = prepared.setting
    start, target = setting.start, setting.target
    tried = {}
    for first, second, _ in prepared.pairs(strategy, ratio, start_froude):
        tried[first.r] = tried.get(first.r, 0) + 1
        if tried[first.r] > PAIRS_TRIED:
            continue  # this start's best targets are all unreachable: the next start
        goal = _nearest_point(setting, second.r, 0.0)
        distance = prepared.distance(goal)
        i, j = _nearest_point(setting, first.r, 0.0)
        if n_steps is None and np.isfinite(distance[BEFORE, i, j]):
            return _execute(setting, distance, first, second, strategy)
        if n_steps is not None:
            exact = prepared.reach(goal, n_steps)
            if exact[n_steps, BEFORE, i, j]:
                try:
                    return _execute(setting, distance, first, second, strategy, exact)
                except NoTransition:
                    continue  # the continuous states left the plan: the next pair
    length = "" if n_steps is None else f" of exactly {n_steps} steps"
    raise NoTransition(f"No admissible path{length} at E = {setting.E:g} J and Δα = "
                       f"{prepared.delta_alpha:g}° joins a symmetric robust {start} gait to a "
                       f"symmetric robust {target} gait (tried the {PAIRS_TRIED} best targets "
                       f"by '{strategy}' of each of {len(tried)} start gaits).")


def _execute(setting, distance, first, second, strategy, exact=None) -> TransitionResult:
    """Walk the plan on the continuous state, re-planning at every step: by the fewest steps
    to go (``distance``), or with ``exact`` (``_exact_steps``) in exactly its length."""
    r, vy, phase = float(first.r), 0.0, BEFORE
    target_state = np.array([float(second.r), 0.0])
    tolerance = np.array([setting.r_axis[1] - setting.r_axis[0],
                          setting.vy_axis[1] - setting.vy_axis[0]])
    rows = []
    for index in range(LEAD_STEPS):  # the steady start gait, stepped as simulated
        low, high = _interval_at(setting, r, vy, float(first.alpha))
        rows.append({"index": index, "phase": "lead", "gait": setting.start,
                     "alpha": float(first.alpha), "interval_low": low, "interval_high": high,
                     "r": r, "vy": vy})
        _, r_next, vy_next = step_batch(setting.E, r, vy, float(first.alpha), setting.params,
                                        setting.options, threads=setting.threads)
        r, vy = float(r_next), float(vy_next)
    mechanism, hold, arrived = 2, 0, False
    remaining = None if exact is None else exact.shape[0] - 1
    for _ in range(MAX_STEPS + HOLD_STEPS):
        near = phase == AFTER and bool(np.all(np.abs([r, vy] - target_state) <= tolerance))
        if remaining == 0 and not arrived and not near:
            raise NoTransition(f"The plan of {exact.shape[0] - 1} steps ended away from the "
                               f"target (r = {r:.4f} m, v_y = {vy:+.4f} m/s).")
        arrived = arrived or (near if remaining is None else remaining == 0)
        hold += arrived
        if hold > HOLD_STEPS:
            break
        exactly = remaining is not None and not arrived
        plan = np.where(exact[remaining - 1], 0.0, np.inf) if exactly else distance
        move = _choose(setting, plan, phase, r, vy, target_state,
                       float(first.hip_amplitude) if strategy == "hip" else None, exactly)
        if move is None:
            raise NoTransition(f"Lost the plan at step {len(rows)}: no admissible step from "
                               f"(r = {r:.4f} m, v_y = {vy:+.4f} m/s).")
        if exactly:
            remaining -= 1
        alpha, low, high, gait, next_phase, r_next, vy_next = move
        mechanism = 1 if next_phase == BRIDGE else mechanism
        label = "hold" if arrived else ("before", "bridge", "after")[phase]
        rows.append({"index": len(rows), "phase": label, "gait": gait, "alpha": alpha,
                     "interval_low": low, "interval_high": high, "r": r, "vy": vy})
        r, vy, phase = r_next, vy_next, next_phase
    else:
        raise NoTransition(f"The target was not reached within {MAX_STEPS} steps.")
    table = pd.DataFrame(rows)
    traj = simulate(setting.E, float(first.r), 0.0, list(table["alpha"]), setting.params,
                    setting.options)
    return TransitionResult(_observe(table, traj, setting.params), traj, first.copy(),
                            second.copy(), mechanism, strategy)


def _hip_amplitude_of_step(setting: _Setting, r: float, vy: float, a: int) -> float:
    """Hip amplitude [m] of the step from (r, vy) at the axis' angle ``a``, found once per
    state and angle for every plan made from ``setting`` (the constant-hip strategy weighs
    the same candidate steps again: 578 distinct in 4022 at 840 J on the quick grid)."""
    key = (float(r), float(vy), int(a))
    if key not in setting.amplitudes:
        setting.amplitudes[key] = height_amplitude(step_heights(
            setting.E, r, vy, float(setting.alphas[a]), setting.params, setting.options))
    return setting.amplitudes[key]


def _interval_at(setting, r, vy, alpha) -> tuple[float, float]:
    """The admissible interval [deg] holding ``alpha`` for staying in the robust start gait
    from (r, vy), or (nan, nan) if ``alpha`` lies in none."""
    good = _lands_as(setting, _step_every_angle(setting, r, vy), setting.start, "robust_start")
    a = int(np.argmin(np.abs(setting.alphas - alpha)))
    if not in_runs(good[None], setting.run_points)[0][a]:
        return float("nan"), float("nan")
    return run_bounds(good, a, setting.alphas)


def _observe(table: pd.DataFrame, traj: Trajectory, params: SLIPParams) -> pd.DataFrame:
    """Add v_x, Froude number, hip excursion and duty factor of each step."""
    table = table.copy()
    table["vx"] = traj.steps["vx"].to_numpy()
    table["froude"] = froude_at_section(table["vx"], table["r"], params)
    table["hip_excursion_pp"] = [hip_excursion_pp(traj, step) for step in table["index"]]
    table["hip_amplitude"] = [hip_amplitude(traj, step) for step in table["index"]]
    table["duty_factor"] = step_duty_factors(traj)[table["index"].to_numpy()]
    return table


@dataclass(frozen=True)
class HopCycle:
    """A robust hopping cycle: a walking step W_α then a running step R_β back to the start.

    Attributes
    ----------
    r : float
        Start leg length on S [m] (robust walking that can step into robust running).
    vy : float
        Start vertical speed on S [m/s].
    alpha : float
        Angle of the walking step [deg].
    beta : float
        Angle of the running step [deg].
    alpha_interval : tuple of float
        Admissible interval [deg] holding ``alpha`` on the cycle's own states.
    beta_interval : tuple of float
        Admissible interval [deg] holding ``beta`` on them.
    middle : tuple of float
        State on S after the walking step (robust running that can step back) [m, m/s].
    closure : float
        |H_αβ(x) − x| after solving for the cycle [m or m/s].
    trajectory : Trajectory
        Two cycles (four steps) from the start state.
    """

    r: float
    vy: float
    alpha: float
    beta: float
    alpha_interval: tuple[float, float]
    beta_interval: tuple[float, float]
    middle: tuple[float, float]
    closure: float
    trajectory: Trajectory

    @property
    def steps(self) -> pd.DataFrame:
        """The cycle's two steps, one row each (``HOP_COLUMNS``): gait, start state on S,
        angle and its admissible interval."""
        return pd.DataFrame(
            [(str(Gait.WALK), self.r, self.vy, self.alpha, *self.alpha_interval),
             (str(Gait.RUN), *self.middle, self.beta, *self.beta_interval)],
            columns=list(HOP_COLUMNS))


HOP_COLUMNS = {name: STEP_COLUMNS[name]
               for name in ("gait", "r", "vy", "alpha", "interval_low", "interval_high")}
"""Units and meaning of the columns of ``HopCycle.steps``."""


CLOSURE_TOLERANCE = 1e-9
"""|H(x) − x| [m, m/s] below which a hopping cycle counts as closed."""
HOP_CANDIDATES = 40
"""Grid candidates, best closing first, solved for a cycle before giving up."""
MIN_PHASE_S = 0.02
"""Shortest single stance, double stance or flight phase of a valid hopping cycle [s]: a phase
of a few milliseconds (a running stance of 3 ms was found at β = 89.8°) is a degenerate
grazing of the boundary between two gaits, not a hop."""
CONTACT_EVENTS = ("touchdown", "rear_liftoff", "liftoff", "flight_touchdown")
"""Events that start a new phase (single stance, double stance, flight)."""


def _hop_angles(setting, r, vy, gait, destination):
    """Admissible angles [deg] from (r, vy) whose steps of ``gait`` land in ``destination``,
    with the bounds of their runs, and the images."""
    step = _step_every_angle(setting, r, vy)
    _, r1, vy1 = step
    good = _lands_as(setting, step, gait, destination)
    usable = np.flatnonzero(in_runs(good[None], setting.run_points)[0])
    return usable, good, r1, vy1


def find_hopping(E: float, delta_alpha: float = 1.0, params: SLIPParams | None = None,
                 options: SolverOptions | None = None, grid: Grid | None = None,
                 maps: xr.Dataset | None = None, *, cache_dir: str | Path | None = None,
                 threads: int | None = None, progress: bool | None = None) -> HopCycle:
    """A robust hopping cycle H_αβ = R_β ∘ W_α at energy E (paper §3.4).

    Candidates start in robust walking that can step into robust running
    (``mechanism2_walk_to_run``) and pass through robust running that can step back
    (``mechanism2_run_to_walk``); both angles must lie in admissible intervals. Candidate angle
    pairs are tried in order of how well their grid cycle closes; for each, the state is solved
    so that R_β(W_α(x)) = x, and the first cycle that is valid is returned. Valid: it closes
    (``CLOSURE_TOLERANCE``), both angles are admissible on the cycle's own states with
    intervals that lie inside the angle axis (not cut by its ends), and every single stance,
    double stance and flight phase lasts at least ``MIN_PHASE_S``. ``params``, ``options``,
    ``grid``, ``maps``, ``cache_dir``, ``threads`` and ``progress`` as for ``plan_transition``.

    Raises
    ------
    NoTransition
        When the two transition regions are empty or no cycle closes.
    """
    from scipy.optimize import root

    params = check_instance(params, SLIPParams, "params")
    grid = check_instance(grid, Grid, "grid")
    check_delta_alpha([delta_alpha], grid.alpha_span, grid.delta_alpha_floor)
    if maps is None:
        maps = compute_maps([E], grid, params, options, cache_dir=cache_dir, threads=threads,
                            progress=progress)
    one = select(maps, "maps", energy=E)
    regions = compute_regions(maps.sel(energy=[E]), delta_alpha).isel(energy=0, delta_alpha=0)
    setting = _Setting(
        E=float(E), start=Gait.WALK, target=Gait.RUN, alphas=one["alpha"].values,
        r_axis=one["r"].values, vy_axis=one["vy"].values,
        sets={"walk_to_run": regions["mechanism2_walk_to_run"].values,
              "run_to_walk": regions["mechanism2_run_to_walk"].values},
        outcome=one["outcome"].values, r_next=one["r_next"].values,
        vy_next=one["vy_next"].values,
        run_points=run_points(delta_alpha, float(one.alpha[1] - one.alpha[0])),
        params=params, options=options, threads=threads)
    if not setting.sets["walk_to_run"].any() or not setting.sets["run_to_walk"].any():
        raise NoTransition(f"At E = {E:g} J and Δα = {delta_alpha:g}° there is no one-step "
                           "transition region in both directions, so no robust hopping.")
    candidates = []
    for i, j in zip(*np.nonzero(setting.sets["walk_to_run"])):
        r, vy = setting.r_axis[i], setting.vy_axis[j]
        walk, _, r1, vy1 = _hop_angles(setting, r, vy, Gait.WALK, "run_to_walk")
        for a in walk:
            run, _, r2, vy2 = _hop_angles(setting, r1[a], vy1[a], Gait.RUN, "walk_to_run")
            for b in run:
                candidates.append((float(np.hypot(r2[b] - r, vy2[b] - vy)), r, vy,
                                   setting.alphas[a], setting.alphas[b]))
    if not candidates:
        raise NoTransition(f"No admissible walking step from the walk-to-run region lands where "
                           f"an admissible running step leads back, at E = {E:g} J.")
    for _, r, vy, alpha, beta in sorted(candidates)[:HOP_CANDIDATES]:
        cycle = _closed_cycle(setting, r, vy, alpha, beta, root)
        if cycle is not None:
            return cycle
    raise NoTransition(f"None of the {min(len(candidates), HOP_CANDIDATES)} best hopping "
                       f"candidates at E = {E:g} J gives a valid cycle (closed, both angles' "
                       f"admissible intervals inside the angle axis, every phase at least "
                       f"{1000 * MIN_PHASE_S:g} ms).")


def _closed_cycle(setting, r, vy, alpha, beta, root):
    """Solve R_β(W_α(x)) = x from (r, vy); the cycle if it closes and stays admissible."""
    E, params, options = setting.E, setting.params, setting.options

    def residual(x):
        middle = step_batch(E, x[0], x[1], alpha, params, options, threads=setting.threads)
        back = step_batch(E, middle[1], middle[2], beta, params, options,
                          threads=setting.threads)
        return [float(back[1]) - x[0], float(back[2]) - x[1]]

    try:
        x = root(residual, [r, vy], method="hybr", options={"xtol": 1e-13}).x
        closure = float(np.hypot(*residual(x)))
    except ValueError:  # the solver wandered outside S
        return None
    if not closure < CLOSURE_TOLERANCE:
        return None
    return _hop_cycle(setting, x, alpha, beta, closure)


def _hop_cycle(setting, x, alpha, beta, closure) -> HopCycle | None:
    """Package a closed cycle with its admissible intervals and trajectory; None when an
    angle is not admissible on the cycle's own states."""
    walk, good_walk, r1, vy1 = _hop_angles(setting, x[0], x[1], Gait.WALK, "run_to_walk")
    a = int(np.argmin(np.abs(setting.alphas - alpha)))
    run, good_run, _, _ = _hop_angles(setting, r1[a], vy1[a], Gait.RUN, "walk_to_run")
    b = int(np.argmin(np.abs(setting.alphas - beta)))
    if a not in walk or b not in run:
        return None
    intervals = (run_bounds(good_walk, a, setting.alphas),
                 run_bounds(good_run, b, setting.alphas))
    if not all(setting.alphas[0] < low and high < setting.alphas[-1] for low, high in intervals):
        return None  # an interval cut by an end of the angle axis may be longer than it seems
    traj = simulate(setting.E, float(x[0]), float(x[1]), [alpha, beta, alpha, beta],
                    setting.params, setting.options)
    if shortest_phase(traj) < MIN_PHASE_S:
        return None
    return HopCycle(float(x[0]), float(x[1]), float(alpha), float(beta), *intervals,
                    (float(r1[a]), float(vy1[a])), closure, traj)


def shortest_phase(traj: Trajectory) -> float:
    """Duration [s] of the shortest complete phase (single stance, double stance, flight)
    between two events that change the contacts, in a trajectory."""
    times = traj.events[traj.events.kind.isin(CONTACT_EVENTS)]["t"].to_numpy()
    return float(np.min(np.diff(times))) if times.size > 1 else float("inf")

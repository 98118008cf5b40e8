"""The apex map of running: steps from the apex of one flight to the next, their fixed points,
slopes and basins (Seyfarth, Geyer & Herr 2003; docs/model.md, 'The apex map of running').

Validates input, converts degrees, calls ``kernels.apexmap`` and finds fixed points on its
results. A state of the section is an apex height y [m] at an energy E [J]: v_y = 0, the leg
free, v_x = √(2(E − m·g·y)/m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from .codes import Outcome
from .kernels.apexmap import (DURATION, LANDING_ANGLE, VX_NEXT, Y_NEXT, apex_map,
                              apex_map_batch)
from .kernels.recording import EVENT_COLUMNS, SAMPLE_COLUMNS, Recorder
from .params import SLIPParams, SolverOptions, as_real_array, check_instance
from .step import (EVENT_ROWS_PER_STEP, SAMPLE_ROWS_PER_STEP, _check_batch_memory,
                   _check_finite, _kernel_arguments, alpha_to_radians, announce_compile,
                   numba_threads)

LEGS = ("bipedal", "monopod")
"""The stance of an apex step: the bipedal model's, in which the other leg can touch down
before lift-off (the step is then a walk or a grounded run, with no apex), or the monopod's of
Seyfarth, Geyer & Herr, with one leg."""
APEX_LAWS = ("held", "retract-from-apex", "feedback")
"""The swing-leg laws the apex map takes: the ones that do not count time from S."""
HEIGHT_SAMPLES = 600
"""Apex heights of the default scan of ``apex_heights`` (every ~2 mm at 5 m/s)."""
SLOPE_STEP_M = 1e-6
"""Half-width of the central difference that gives a fixed point's slope [m]: the map's
integration noise (~1e-10 m at rtol 1e-10) then moves the slope by about 1e-4."""
PATH_SAMPLE_INTERVAL_S = 0.002
"""Sampling interval of ``apex_path`` [s]: 1 cm at 5 m/s."""
BASIN_STEPS = 200
"""Steps a start is iterated to decide whether it reaches a fixed point (``apex_basin``)."""
BASIN_TOLERANCE_M = 1e-4
"""How close to the fixed point the last iterate must be to count as converged [m]."""


class ApexStep(NamedTuple):
    """The result of ``apex_step``, arrays of the broadcast shape of its arguments."""

    y_next: np.ndarray
    """The next apex height [m]; nan where the runner does not reach another apex."""
    vx_next: np.ndarray
    """The forward speed at the next apex [m/s]; nan likewise."""
    outcome: np.ndarray
    """``Outcome`` codes (int8): RUN where it does, else the failure."""
    landing_angle: np.ndarray
    """The angle at which the leg landed, from the horizontal [deg]; nan where it did not."""
    duration: np.ndarray
    """Time from apex to apex [s]; when the step failed, the time of the failure."""


@dataclass(frozen=True)
class ApexFixedPoint:
    """A fixed point y* = P(y*) of the apex map at one energy and angle."""

    height: float
    """Its apex height y* [m]."""
    slope: float
    """The map's slope dy_{i+1}/dy_i there (central difference, ``SLOPE_STEP_M``)."""
    landing_angle: float
    """The leg's landing angle in the periodic run [deg] (their α0*)."""

    @property
    def stable(self) -> bool:
        """Whether perturbations of the apex height shrink: |slope| < 1."""
        return abs(self.slope) < 1.0


def apex_energy(speed: float, height: float = 1.0, params: SLIPParams | None = None) -> float:
    """The system energy of a runner at apex height ``height`` [m] moving at ``speed`` [m/s]:
    m·g·y + ½·m·v² [J] (their 'system energy corresponds to v_x = 5 m/s at y_APEX = 1 m')."""
    params = check_instance(params, SLIPParams, "params")
    speed = float(_check_finite("speed", speed, "m/s"))
    height = float(_check_finite("height", height, "m"))
    if speed < 0.0 or height <= 0.0:
        raise ValueError(f"`speed` must be >= 0 m/s and `height` > 0 m, got {speed!r} m/s and "
                         f"{height!r} m.")
    return params.m * params.g * height + 0.5 * params.m * speed * speed


def foot_height(alpha: ArrayLike, params: SLIPParams) -> np.ndarray:
    """Height of the body at which the leg, at rest length and ``alpha`` [deg] from the
    horizontal, reaches the ground: r0·sin α [m]. An apex at or below it has the leg in the
    ground."""
    return params.r0 * np.sin(np.radians(alpha))


def apex_step(E: ArrayLike, y_apex: ArrayLike, alpha: ArrayLike,
              params: SLIPParams | None = None, options: SolverOptions | None = None,
              legs: str = "bipedal", threads: int | None = None) -> ApexStep:
    """Step the apex map: from the apex of a flight at height ``y_apex`` to the next apex.

    Arguments broadcast against each other (numpy rules).

    Parameters
    ----------
    E : array_like
        Total energy [J] (``apex_energy`` gives it from a speed at an apex height).
    y_apex : array_like
        Apex height of the body [m], above the foot's height r0·sin α and below E/(m·g).
    alpha : array_like
        Angle of the swing leg at the apex from the horizontal [deg], in [0.01, 90]: the
        landing angle of a held leg, their retraction angle α_R under
        ``swing_law="retract-from-apex"``.
    params : SLIPParams, optional
        Model parameters (the paper preset by default); a swing-leg law of ``APEX_LAWS``.
    options : SolverOptions, optional
        Solver options.
    legs : {"bipedal", "monopod"}
        The stance (``LEGS``): the bipedal model's (default) or their monopod's.
    threads : int, optional
        Number of numba threads (default: all). Results do not depend on it.

    Returns
    -------
    ApexStep
        The next apex height [m] and its forward speed [m/s], the outcome, the landing angle
        [deg] and the duration [s]; numpy scalars for scalar arguments.

    Raises
    ------
    ValueError
        For non-finite input, an apex at or below the foot's height, an energy at or below the
        apex's potential energy m·g·y, an angle outside [0.01, 90] deg, an unknown ``legs``, a
        swing-leg law that counts time from S (``retract``) or a damped leg.

    Examples
    --------
    >>> E = apex_energy(5.0, 1.0)
    >>> res = apex_step(E, 1.0, 68.0, legs="monopod")
    >>> Outcome(int(res.outcome)), round(float(res.y_next), 4)
    (<Outcome.RUN: 3>, 0.9557)
    """
    params = _check_apex_params(params, legs)
    _check_batch_memory(*map(np.shape, (E, y_apex, alpha)))
    E = _check_finite("E", E, "J")
    y_apex = _check_finite("y_apex", y_apex, "m")
    alpha_rad = alpha_to_radians(alpha)
    E, y_apex, alpha_rad = np.broadcast_arrays(E, y_apex, alpha_rad)
    _check_apexes(E, y_apex, alpha_rad, params)
    outcome, values = _apex_values(E, y_apex, alpha_rad, params, options, legs, threads)
    return ApexStep(values[Y_NEXT], values[VX_NEXT], outcome[()],
                    np.degrees(values[LANDING_ANGLE]), values[DURATION])


def _check_apex_params(params: SLIPParams | None, legs: object) -> SLIPParams:
    """The parameters, if the apex map can take them and ``legs`` is one of ``LEGS``."""
    params = check_instance(params, SLIPParams, "params")
    if legs not in LEGS:
        raise ValueError(f"`legs` must be one of {list(LEGS)}, got {legs!r}.")
    if params.swing_law_name not in APEX_LAWS:
        raise ValueError(
            f"The apex map takes the swing-leg laws {list(APEX_LAWS)}, not "
            f"{params.swing_law_name!r}, whose clock starts on S; for retraction from the apex "
            "use swing_law='retract-from-apex'.")
    if not params.conserves_energy:
        raise ValueError(f"`leg_damping` = {params.leg_damping:g} N s/m loses energy in every "
                         "step, but the apex map takes each apex at one energy E.")
    return params


def _check_apexes(E: np.ndarray, y: np.ndarray, alpha_rad: np.ndarray,
                  params: SLIPParams) -> None:
    """Refuse an apex with the leg in the ground or without forward speed, naming the first."""
    foot = params.r0 * np.sin(alpha_rad)
    potential = params.m * params.g * y
    checks = (
        (y <= foot, lambda i: (
            f"`y_apex` = {y.flat[i]:g} m is at or below the foot's height r0·sin α = "
            f"{foot.flat[i]:.4g} m at α = {math.degrees(alpha_rad.flat[i]):g} deg: the leg "
            "would be in the ground at the apex.")),
        (E <= potential, lambda i: (
            f"`E` = {E.flat[i]:g} J is at or below the potential energy m·g·y = "
            f"{potential.flat[i]:.6g} J of the apex y = {y.flat[i]:g} m: no forward speed is "
            "left.")))
    for bad, message in checks:
        if np.any(bad):
            raise ValueError(message(np.flatnonzero(bad.ravel())[0]))


def _apex_values(E, y, alpha_rad, params, options, legs, threads):
    """The kernel's outcome and values (rows Y_NEXT … DURATION, each of the broadcast shape)
    for checked arrays of energies [J], apex heights [m] and angles [rad]."""
    shape = np.shape(y)
    flat = [np.array(a, dtype=float).ravel() for a in (E, y, alpha_rad)]  # copies (step_batch)
    vx = np.sqrt(2.0 * (flat[0] - params.m * params.g * flat[1]) / params.m)
    model, rule, tol = _kernel_arguments(params, options)
    n = flat[1].size
    outcome, values = np.empty(n, dtype=np.int8), np.empty((4, n))
    announce_compile(apex_map_batch, model)
    with numba_threads(threads):
        apex_map_batch(flat[1], vx, flat[2], model, rule, tol, legs == "bipedal", outcome,
                       values)
    return outcome.reshape(shape), values.reshape((4, *shape))


def apex_heights(E: float, alpha: float, params: SLIPParams | None = None,
                 n: int = HEIGHT_SAMPLES) -> np.ndarray:
    """``n`` apex heights [m] evenly spaced strictly between the foot's height r0·sin α and
    the height E/(m·g) at which no forward speed is left: the apexes the map can start from."""
    params = check_instance(params, SLIPParams, "params")
    low = float(foot_height(alpha, params))
    high = float(E) / (params.m * params.g)
    if high <= low:
        raise ValueError(f"At E = {float(E):g} J no apex lies above the foot's height "
                         f"{low:.4g} m at α = {float(alpha):g} deg (E/(m·g) = {high:.4g} m).")
    return np.linspace(low, high, n + 2)[1:-1]


def _scanned_heights(E, alpha, params, heights) -> np.ndarray:
    """The apex heights of a scan [m], sorted: ``heights``, or ``apex_heights`` if None."""
    if heights is None:
        return apex_heights(E, alpha, params)
    return np.sort(as_real_array("heights", heights, "m").ravel())


def apex_fixed_points(E: float, alpha: float, params: SLIPParams | None = None,
                      options: SolverOptions | None = None, legs: str = "bipedal",
                      heights: ArrayLike | None = None) -> list[ApexFixedPoint]:
    """The fixed points y* = P(y*) of the apex map at energy ``E`` [J] and angle ``alpha``
    [deg], lowest first.

    The map is evaluated on ``heights`` (``apex_heights`` by default); between neighbours that
    both reach an apex and where P(y) − y changes sign, the root is found by Brent's method
    (to 1e-12 m) and its slope by a central difference (``SLOPE_STEP_M``). A fixed point
    between two heights of which one fails is not found, nor one whose bracket holds a band
    of failures (the sign change is then across the band): the scan's spacing bounds what it
    resolves.

    Returns
    -------
    list of ApexFixedPoint

    Examples
    --------
    >>> import slipgait as sg
    >>> E = sg.apex_energy(5.0, 1.0)  # 5 m/s at an apex of 1 m
    >>> [(round(p.height, 3), p.stable) for p in sg.apex_fixed_points(E, 68.0, legs="monopod")]
    [(0.94, True), (1.338, False)]
    """
    params = _check_apex_params(params, legs)
    ys = _scanned_heights(E, alpha, params, heights)
    step = apex_step(E, ys, alpha, params, options, legs)
    gap = step.y_next - ys
    points = []
    for j in np.flatnonzero(np.isfinite(gap[:-1]) & np.isfinite(gap[1:])
                            & (np.sign(gap[:-1]) != np.sign(gap[1:]))):
        point = _fixed_point(E, alpha, ys[j], ys[j + 1], params, options, legs)
        if point is not None:
            points.append(point)
    return points


class _NoApex(Exception):
    """Raised inside a root search when the runner reaches no apex at a trial height."""


def _fixed_point(E, alpha, low, high, params, options, legs) -> ApexFixedPoint | None:
    """The fixed point bracketed by the apex heights ``low`` < ``high`` [m], or None when a
    band of failures lies inside the bracket (the sign change is across it, not a root).

    The bracket lies between checked heights of the scan, so the search calls the kernel
    directly rather than re-validating every trial height through ``apex_step``."""
    alpha_rad = float(alpha_to_radians(alpha))

    def next_apexes(heights):
        heights = np.atleast_1d(np.asarray(heights, dtype=float))
        return _apex_values(np.full(heights.shape, float(E)), heights,
                            np.full(heights.shape, alpha_rad), params, options, legs, None)[1]

    def gap(y):
        value = float(next_apexes(y)[Y_NEXT][0]) - y
        if math.isnan(value):
            raise _NoApex
        return value

    try:
        height = brentq(gap, low, high, xtol=1e-12) if gap(low) != 0.0 else low
    except _NoApex:
        return None
    near = next_apexes([height - SLOPE_STEP_M, height, height + SLOPE_STEP_M])
    slope = (near[Y_NEXT][2] - near[Y_NEXT][0]) / (2.0 * SLOPE_STEP_M)
    return ApexFixedPoint(float(height), float(slope), math.degrees(near[LANDING_ANGLE][1]))


def iterate_apex(E: float, y0: ArrayLike, alpha: float, n_steps: int,
                 params: SLIPParams | None = None, options: SolverOptions | None = None,
                 legs: str = "bipedal") -> np.ndarray:
    """The apex heights of ``n_steps`` steps from each start ``y0`` [m]: an array of shape
    (n_steps + 1, *shape of y0), row 0 the starts; nan from the first step that fails on."""
    params = _check_apex_params(params, legs)
    y = np.asarray(as_real_array("y0", y0, "m"), dtype=float)
    alpha_rad = alpha_to_radians(alpha)
    E = float(E)
    _check_apexes(np.full(y.shape, E), y, np.full(y.shape, float(alpha_rad)), params)
    path = np.full((n_steps + 1, y.size), np.nan)  # a scalar y0 stepped as one start
    path[0] = y.ravel()
    for i in range(n_steps):
        alive = np.isfinite(path[i]) & (path[i] > params.r0 * math.sin(alpha_rad)) & (
            E > params.m * params.g * path[i])
        if not np.any(alive):
            break
        _, values = _apex_values(np.full(int(alive.sum()), E), path[i][alive],
                                 np.full(int(alive.sum()), float(alpha_rad)), params, options,
                                 legs, None)
        path[i + 1][alive] = values[Y_NEXT]
    return path.reshape(n_steps + 1, *y.shape)


class ApexPath(NamedTuple):
    """The centre of mass's path over steps of the apex map (``apex_path``): x = 0 and t = 0
    at the first apex."""

    samples: pd.DataFrame
    """One row per sample: ``step`` (from 0), ``t`` [s], ``x``, ``y`` [m], ``vx``, ``vy``
    [m/s], ``phase`` (``Phase`` code: flight or single stance) and ``foot``, the stance
    foot's x [m] (nan in flight)."""
    events: pd.DataFrame
    """One row per touchdown and lift-off: ``step``, ``t`` [s], ``kind`` (``EventKind``:
    FLIGHT_TOUCHDOWN or LIFTOFF), ``x``, ``y`` [m] of the body and ``landing_angle`` [deg]
    (at a touchdown; nan at a lift-off)."""
    outcomes: list
    """The ``Outcome`` of each step taken: RUN but for a last step that failed."""


def apex_path(E: float, y0: float, alpha: float, n_steps: int,
              params: SLIPParams | None = None, options: SolverOptions | None = None,
              legs: str = "bipedal") -> ApexPath:
    """The path of the centre of mass over ``n_steps`` steps of the apex map from the apex
    height ``y0`` [m] at energy ``E`` [J] and angle ``alpha`` [deg] (their Fig. 2).

    The steps are those of ``apex_step`` (the same kernel, recording every
    ``PATH_SAMPLE_INTERVAL_S`` from its dense output, and each apex); each starts where the
    last ended, and the path ends at the last apex, or where a step fails.

    Returns
    -------
    ApexPath

    Examples
    --------
    >>> path = apex_path(apex_energy(5.0, 1.0), 1.25, 68.0, 3, legs="monopod")
    >>> len(path.outcomes), round(float(path.samples.y.iloc[0]), 2)
    (3, 1.25)
    """
    params = _check_apex_params(params, legs)
    if isinstance(n_steps, bool) or not isinstance(n_steps, (int, np.integer)) or n_steps < 1:
        raise ValueError(f"`n_steps` must be a whole number of steps >= 1, got {n_steps!r}.")
    E, y = (float(_check_finite(name, value, unit)) for name, value, unit in
            (("E", E, "J"), ("y0", y0, "m")))
    alpha_rad = float(alpha_to_radians(alpha))
    _check_apexes(np.array([E]), np.array([y]), np.array([alpha_rad]), params)
    samples, events, outcomes = [], [], []
    x0 = t0 = 0.0
    for i in range(n_steps):
        vx = math.sqrt(2.0 * (E - params.m * params.g * y) / params.m)
        (code, y, _, _, duration), recorder = _recorded_apex_step(y, vx, alpha_rad, params,
                                                                  options, legs)
        rows = recorder.samples[:recorder.counts[0]]
        samples.append(_path_frame(rows, i, x0, t0))
        events.append(_event_frame(recorder.events[:recorder.counts[1]], i, x0, t0))
        outcomes.append(Outcome(code))
        if code != Outcome.RUN:
            break
        x0, t0 = x0 + rows[-1, 1], t0 + duration
    return ApexPath(pd.concat(samples, ignore_index=True), pd.concat(events, ignore_index=True),
                    outcomes)


def _recorded_apex_step(y, vx, alpha_rad, params, options, legs):
    """One recorded apex step, growing the sample buffer until it fits: the kernel's result
    and its recorder."""
    model, rule, tol = _kernel_arguments(params, options)
    rows = SAMPLE_ROWS_PER_STEP
    announce_compile(apex_map, model)
    while True:
        recorder = Recorder(True, np.empty((rows, SAMPLE_COLUMNS)),
                            np.empty((EVENT_ROWS_PER_STEP, EVENT_COLUMNS)),
                            np.zeros(2, dtype=np.int64),
                            np.array([PATH_SAMPLE_INTERVAL_S, 0.0, 0.0]))
        result = apex_map(y, vx, alpha_rad, model, rule, tol, legs == "bipedal", recorder)
        if recorder.counts[0] <= rows:
            return result, recorder
        rows = int(recorder.counts[0]) + 16


def _path_frame(rows: np.ndarray, step: int, x0: float, t0: float) -> pd.DataFrame:
    """A step's recorded samples as rows of ``ApexPath.samples``, moved to start at
    (``t0`` [s], ``x0`` [m])."""
    return pd.DataFrame({"step": step, "t": t0 + rows[:, 0], "x": x0 + rows[:, 1],
                         "y": rows[:, 2], "vx": rows[:, 3], "vy": rows[:, 4],
                         "phase": rows[:, 5].astype(int), "foot": x0 + rows[:, 6]})


def _event_frame(rows: np.ndarray, step: int, x0: float, t0: float) -> pd.DataFrame:
    """A step's recorded events as rows of ``ApexPath.events``, moved likewise."""
    return pd.DataFrame({"step": step, "t": t0 + rows[:, 0], "kind": rows[:, 1].astype(int),
                         "x": x0 + rows[:, 2], "y": rows[:, 3],
                         "landing_angle": np.degrees(rows[:, 6])})


def apex_basin(E: float, alpha: float, fixed_point: ApexFixedPoint,
               params: SLIPParams | None = None, options: SolverOptions | None = None,
               legs: str = "bipedal", heights: ArrayLike | None = None,
               n_steps: int = BASIN_STEPS) -> tuple[float, float]:
    """The smallest and largest apex heights of ``heights`` (``apex_heights`` by default)
    whose iterates reach ``fixed_point``: within ``BASIN_TOLERANCE_M`` of it after ``n_steps``
    steps. (nan, nan) if none does. The answer is as fine as the heights' spacing, and the
    heights between the two need not all converge: a basin can have holes."""
    params = _check_apex_params(params, legs)
    ys = _scanned_heights(E, alpha, params, heights)
    last = iterate_apex(E, ys, alpha, n_steps, params, options, legs)[-1]
    reached = ys[np.abs(last - fixed_point.height) < BASIN_TOLERANCE_M]
    if reached.size == 0:
        return math.nan, math.nan
    return float(reached.min()), float(reached.max())


"""Python API over the step-map kernels: ``step``, ``step_batch`` and ``simulate``.

Validates input, converts degrees to radians (``alpha_to_radians``, the one place that does),
unpacks parameters into floats, calls ``kernels.stepmap`` and wraps the result. No physics here.
"""

from __future__ import annotations

import contextlib
import functools
import math
import os
from collections.abc import Iterator
from dataclasses import dataclass, fields
from pathlib import Path

import numba
import numpy as np
from numpy.typing import ArrayLike

from .kernels.codes import Outcome, TouchdownRule
from .kernels.integrator import Tolerances
from .codes import SwingLaw
from .kernels.model import HeldModel, Model
from .kernels.recording import CLOCK_SIZE, EVENT_COLUMNS, SAMPLE_COLUMNS, Recorder, no_recorder
from .kernels.stepmap import (R_NEXT, VY_NEXT, AngleScan, step_map, step_map_angles_batch,
                              step_map_batch)
from .params import SLIPParams, SolverOptions, as_real_array, check_instance
from .progress import say
from .section import check_energy, is_feasible, total_energy, vx_from_energy
from .trajectory import Trajectory, assemble_trajectory

ALPHA_MIN_DEG = 0.01
"""Smallest angle of attack [deg]. Below it the touchdown height r0·sin α (1.7e-4·r0 here)
comes so close to the ground that touching down and falling (y ≤ 0) cannot be told apart at
the integrator's tolerances: at 1e-15° a flight was placed below the ground and reported as
``LIFTOFF_BEFORE_MIDSTANCE`` instead of ``FALL``."""
MAX_SIMULATED_STEPS = 10_000
"""Most steps of one ``simulate`` call (its recorded time series grows with every step)."""
SAMPLE_INTERVAL_RANGE_S = (1e-5, 1.0)
"""Allowed uniform sampling interval ``dt`` [s] of ``simulate``."""
TRAJECTORY_BYTES_PER_SAMPLE = 4 * 8 * SAMPLE_COLUMNS
"""Memory a recorded sample costs at the peak of ``simulate`` [bytes]: the kernel's row, its
copy in the trajectory, the per-leg forces and the tables built from them (measured with
tracemalloc: 360 bytes, 3.75 rows, over 40 walking steps at dt = 1e-5 s; rounded up)."""
SAMPLE_ROWS_PER_STEP = 4096
"""Initial room for samples of one recorded step; grown on demand."""
EVENT_ROWS_PER_STEP = 8
"""Room for the events of one step (at most five occur)."""
SHARED_PHASE_STEPS = 1024
"""Integration steps of a first stance phase kept for sharing among angles (``step_angles``);
a longer phase (slow states near v_x = 0) is recomputed for each angle instead."""
MAX_SHARED_PHASE_STEPS = 100_000
"""Largest ``capacity`` of ``step_angles``: each thread allocates 336 bytes per kept step for
every state (34 MB at this bound)."""
MAX_STRIDE = 64
"""Largest ``stride`` of ``step_angles``: coarser scans miss ever wider bands."""


def check_stride(value: object, name: str) -> int:
    """An angle stride (``step_angles``' ``stride``, ``Grid.angle_stride``), checked.

    Raises
    ------
    ValueError
        Unless ``value`` is an integer in [1, ``MAX_STRIDE``] (named ``name``).
    """
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= MAX_STRIDE:
        raise ValueError(f"`{name}` must be an integer in [1, {MAX_STRIDE}], got {value!r}.")
    return value


@dataclass(frozen=True)
class StepResult:
    """Outcome of one step of P_alpha and the next state on S.

    Attributes
    ----------
    outcome : Outcome
        Gait of the step, or how it failed.
    r : float
        Next leg length on S [m]; nan when failed.
    vy : float
        Next vertical speed on S [m/s]; nan when failed.
    vx : float
        Next forward speed on S [m/s]; nan when failed.
    duration : float
        Time from S to the next S [s] (up to the failure when failed).
    energy_change : float
        Energy of the next state on S minus the energy the step started at [J]; nan when
        failed. The lossless model keeps it within the integrator's error (below 1e-9 of E,
        tested); a damped leg (``SLIPParams.leg_damping``) loses what its dampers dissipate.
    """

    outcome: Outcome
    r: float
    vy: float
    vx: float
    duration: float
    energy_change: float = float("nan")


def alpha_to_radians(alpha: ArrayLike) -> np.ndarray:
    """Check angles of attack [deg] and convert them to radians.

    Raises
    ------
    ValueError
        If any angle is non-finite or outside [0.01, 90] deg.
    """
    alpha = as_real_array("alpha", alpha, "deg")
    bad = ~np.isfinite(alpha) | (alpha < ALPHA_MIN_DEG) | (alpha > 90.0)
    if np.any(bad):
        value = float(alpha[bad].flat[0] if alpha.ndim else alpha)
        raise ValueError(
            f"`alpha` must lie in [{ALPHA_MIN_DEG:g}, 90] deg (angle of the landing leg from "
            f"the horizontal), got {value!r}."
        )
    return np.radians(alpha)


def _check_finite(name: str, value, unit: str) -> np.ndarray:
    """Return ``value`` as a float array; ``ValueError`` naming it if any element is not finite."""
    array = as_real_array(name, value, unit)
    if not np.all(np.isfinite(array)):
        bad = float(array[~np.isfinite(array)].flat[0])
        raise ValueError(f"`{name}` must be finite [{unit}], got {bad!r}.")
    return array


@functools.lru_cache(maxsize=256)
def kernel_model(params: SLIPParams) -> Model:
    """The model record of the kernels (``kernels.model.Model``) from the parameters: each
    field with a kernel slot (``params.parameter``) as a float in SI units, the swing-leg law
    as its code with its coefficient in radians (deg/s → rad/s, deg per m/s → rad per m/s).
    Kept for each parameter set (both are immutable): building it took a third of a
    ``step``'s time outside the kernel."""
    slots = {spec.metadata["kernel"]: float(getattr(params, spec.name))
             for spec in fields(params) if spec.metadata["kernel"]}
    law, coefficient = SwingLaw.from_spelling(params.swing_law_name), params.swing_coefficient
    record = HeldModel if law == SwingLaw.HELD or coefficient == 0.0 else Model
    return record(**slots, swing_law=int(law), swing_coefficient=math.radians(coefficient))


def _kernel_arguments(params: SLIPParams,
                      options: SolverOptions | None) -> tuple[Model, int, Tolerances]:
    """Parameters and options as the kernels take them: the model record, the touchdown rule's
    code and the tolerance record, all of floats."""
    options = check_instance(options, SolverOptions, "options")
    tol = Tolerances(float(options.rtol), float(options.atol), float(options.max_step_s),
                     float(options.max_time_s))
    return kernel_model(params), int(TouchdownRule.from_spelling(params.touchdown_rule)), tol


def check_conserves_energy(params: SLIPParams) -> None:
    """Refuse a model that does not keep its energy in a step (a damped leg) where the result
    is filed under the energy the step started at: ``step_batch``, ``step_angles`` and what
    is built on them (return maps, regions, gaits, transitions, Monte Carlo), which take the
    next state's forward speed from that energy.

    Raises
    ------
    ValueError
        Saying why, and where such a model can be used.
    """
    if not params.conserves_energy:
        raise ValueError(
            f"`leg_damping` = {params.leg_damping:g} N s/m loses energy in every step, but "
            "return maps, step_batch and what is built on them (regions, gaits, transitions, "
            "Monte Carlo) file each step's image under the energy it started at; a damped leg "
            "can be stepped and simulated (step, simulate), which carry the energy it keeps.")


def check_threads(threads: int | None) -> int | None:
    """``threads`` if it is None or a numba thread count this machine allows, else
    ``ValueError``."""
    limit = numba.config.NUMBA_NUM_THREADS
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int)
                                or not 1 <= threads <= limit):
        raise ValueError(f"`threads` must be an integer in [1, {limit}], got {threads!r}.")
    return threads


@contextlib.contextmanager
def numba_threads(threads: int | None) -> Iterator[None]:
    """Run the enclosed block on ``threads`` numba threads (all configured ones if None)."""
    if check_threads(threads) is None:
        yield
        return
    previous = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        yield
    finally:
        numba.set_num_threads(previous)


def step(E: float, r: float, vy: float, alpha: float, params: SLIPParams | None = None,
         options: SolverOptions | None = None) -> StepResult:
    """Take one step of the map P_alpha from a state on S.

    Parameters
    ----------
    E : float
        Total energy [J].
    r : float
        Leg length (body height) on S [m].
    vy : float
        Vertical speed on S [m/s].
    alpha : float
        Angle of attack of the swing leg, from the horizontal [deg], in [0.01, 90].
    params : SLIPParams, optional
        Model parameters; the paper preset by default.
    options : SolverOptions, optional
        Integrator tolerances and bounds.

    Returns
    -------
    StepResult

    Raises
    ------
    ValueError
        For non-finite input, an energy out of range, a state outside the feasible region of S
        at E, or ``alpha`` outside [0.01, 90] deg.

    Examples
    --------
    >>> res = step(E=820.0, r=0.97, vy=0.0, alpha=69.0)
    >>> res.outcome
    <Outcome.WALK: 1>
    """
    return angle_stepper(E, r, vy, params, options)(alpha)


def angle_stepper(E: float, r: float, vy: float, params: SLIPParams | None = None,
                  options: SolverOptions | None = None):
    """One state's step as a function of the angle alone: ``angle_stepper(E, r, vy, params,
    options)(alpha)`` is ``step(E, r, vy, alpha, params, options)``, with the state checked
    and its v_x found and the kernel's arguments made once. For root searches over α from one
    state (the symmetric gaits' Brent searches call it about ten times per root): a call
    takes 45–48 µs against a ``step``'s 114–132 µs, the kernel's share about 30 µs
    (``timeit``, 2026-12-24).

    Parameters
    ----------
    E, r, vy, params, options
        As for ``step``; checked here (a ``ValueError`` now, not at the first angle).

    Returns
    -------
    callable
        ``stepper(alpha)`` → ``StepResult``, α [deg] checked at each call as by ``step``.
    """
    params = check_instance(params, SLIPParams, "params")
    E, r, vy, vx = _validate_state(E, r, vy, params)
    arguments = _kernel_arguments(params, options)
    quiet = _quiet_recorder()

    def stepper(alpha: float) -> StepResult:
        alpha_rad = float(alpha_to_radians(alpha))
        code, r1, vy1, vx1, duration = _run_kernel(r, vy, vx, alpha_rad, arguments, quiet)
        return StepResult(Outcome(code), r1, vy1, vx1, duration,
                          float(total_energy(r1, vy1, vx1, params)) - E)

    return stepper


def _validate_state(E, r, vy, params: SLIPParams):
    """Check one state on S; return (E, r, vy) as floats and its forward speed v_x [m/s]."""
    for name, value in (("E", E), ("r", r), ("vy", vy)):
        if np.ndim(value) != 0:
            raise TypeError(f"`{name}` must be a scalar for `step`; use `step_batch` for arrays.")
    E = float(check_energy(E, params))
    r = float(_check_finite("r", r, "m"))
    vy = float(_check_finite("vy", vy, "m/s"))
    if not is_feasible(E, r, vy, params):
        raise ValueError(
            f"The state (r={r!r} m, vy={vy!r} m/s) is outside the feasible region of S at "
            f"E={E!r} J (need 0 < r <= r0 and ½k(r0-r)² + ½m·vy² + m·g·r <= E); see "
            "`slipgait.section.feasible_boundary`."
        )
    return E, r, vy, float(vx_from_energy(E, r, vy, params))


COMPILE_NOTE = ("compiling the step kernels once (about a minute on this machine); later runs "
                "start at once")
"""What the first call of a kernel entry point says when numba has no compiled copy on disk:
the first ``simulate`` and the first map each took about a minute, in silence."""
_COMPILE_SAID: set[type] = set()
_COMPILE_CHECKED: set[tuple[int, type]] = set()


def compiles_first(kernel, model) -> bool:
    """Whether the next call of the numba ``kernel`` with a model record like ``model``
    compiles it.

    Each type of model record (``HeldModel``, ``Model``) is a compiled copy of its own, of
    about a minute: True when neither this process nor numba's on-disk cache index holds one
    for ``model``'s type (``_cache._cache_file._load_index``, whose keys open with the
    argument types; an index of older kernel sources reads as empty). A numba without that
    index gives False, which leaves a line out and costs no result.
    """
    model_type = numba.typeof(model)
    if any(model_type in signature for signature in kernel.signatures):
        return False
    try:
        index = kernel._cache._cache_file._load_index()
    except AttributeError:  # another numba: stay silent rather than guess
        return False
    return not any(model_type in key[0] for key in index)


def announce_compile(kernel, model) -> None:
    """Say ``COMPILE_NOTE`` (on stderr, once a process for each type of model record) before
    the first call of the numba ``kernel`` with ``model`` when it is about to compile
    (``compiles_first``, asked once for each kernel and type: 22 µs, 7 % of a ``step``)."""
    checked = (id(kernel), type(model))  # the kernels are module-level: ids stay theirs
    if checked in _COMPILE_CHECKED:
        return
    _COMPILE_CHECKED.add(checked)
    if type(model) not in _COMPILE_SAID and compiles_first(kernel, model):
        compile_announced(model)
        say(COMPILE_NOTE)


def compile_announced(model) -> None:
    """Record that this process has said that the kernels compile for ``model``'s type of
    record (a map's work estimate says it in its line), so that ``COMPILE_NOTE`` is not said
    again for it."""
    _COMPILE_SAID.add(type(model))


def _run_kernel(r, vy, vx, alpha_rad, arguments, recorder):
    """Call the scalar kernel with ``arguments`` (``_kernel_arguments``: model, rule,
    tolerances) and a ``Recorder`` (``_quiet_recorder()`` records nothing)."""
    model, rule, tol = arguments
    announce_compile(step_map, model)
    return step_map(r, vy, vx, alpha_rad, model, rule, tol, recorder)


@functools.cache
def _quiet_recorder():
    """``recording.no_recorder()``, made once: its placeholders are never written, so every
    quiet step may share them (making them is a compiled call that returns four arrays,
    about a third of a step's time outside the kernel)."""
    return no_recorder()


def step_batch(E: ArrayLike, r: ArrayLike, vy: ArrayLike, alpha: ArrayLike,
               params: SLIPParams | None = None,
               options: SolverOptions | None = None,
               threads: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Apply P_alpha to many states and angles at once, in parallel.

    Arguments broadcast against each other (numpy rules). States outside the feasible region
    of S are not computed and get ``Outcome.INFEASIBLE`` with nan results.

    Parameters
    ----------
    E : array_like
        Total energy [J].
    r : array_like
        Leg length on S [m].
    vy : array_like
        Vertical speed on S [m/s].
    alpha : array_like
        Angle of attack from the horizontal [deg], in [0.01, 90].
    params : SLIPParams, optional
        Model parameters (the paper preset by default).
    options : SolverOptions, optional
        Solver options (the defaults by default).
    threads : int, optional
        Number of numba threads (default: all). Results do not depend on it.

    Returns
    -------
    outcome : ndarray of int8
        ``Outcome`` codes, of the broadcast shape.
    r_next : ndarray of float64
        Next leg length on S [m]; nan where the step failed or the start was infeasible.
    vy_next : ndarray of float64
        Next vertical speed on S [m/s], likewise. (The next forward speed follows from the
        energy, ``section.vx_from_energy``; ``step`` also gives the duration.)

    Raises
    ------
    ValueError
        For non-finite input, energies out of range, angles outside [0.01, 90] deg, or more
        steps than fit in half this machine's memory (``check_fits_in_memory``).

    Examples
    --------
    >>> import slipgait as sg
    >>> codes, r_next, vy_next = sg.step_batch(820.0, 0.97, 0.0, [69.0, 60.0])
    >>> [sg.Outcome(int(code)).label for code in codes]
    ['walk', 'liftoff before midstance']
    """
    params = check_instance(params, SLIPParams, "params")
    check_conserves_energy(params)
    _check_batch_memory(*map(np.shape, (E, r, vy, alpha)))
    E = check_energy(E, params)
    r = _check_finite("r", r, "m")
    vy = _check_finite("vy", vy, "m/s")
    alpha_rad = alpha_to_radians(alpha)
    E, r, vy, alpha_rad = np.broadcast_arrays(E, r, vy, alpha_rad)
    shape = r.shape
    # copies: a broadcast view passed to numba is read-only (numpy warns it will refuse it;
    # np.ascontiguousarray keeps a view of one element)
    flat = [np.array(a, dtype=float).ravel() for a in (E, r, vy, alpha_rad)]
    vx = vx_from_energy(flat[0], flat[1], flat[2], params)
    model, rule, tol = _kernel_arguments(params, options)
    n = flat[1].size
    outcome, values = np.empty(n, dtype=np.int8), np.empty((4, n))
    announce_compile(step_map_batch, model)
    with numba_threads(threads):
        step_map_batch(flat[1], flat[2], vx, flat[3], model, rule, tol, outcome, values)
    return (outcome.reshape(shape), values[R_NEXT].reshape(shape),
            values[VY_NEXT].reshape(shape))


def _check_batch_memory(*shapes: tuple[int, ...]) -> None:
    """Refuse a batch whose broadcast shape (of ``shapes``) needs more than half the memory,
    before even its checks allocate (``np.isfinite`` of a broadcast view is a full array)."""
    try:
        size = math.prod(np.broadcast_shapes(*shapes))
    except ValueError as err:
        raise ValueError(f"The states and angles do not broadcast together: {err}.") from None
    check_fits_in_memory(size * BATCH_BYTES_PER_STEP, f"{size:,} steps at once",
                         "give fewer states or angles per call")


def step_angles(E: float, r: ArrayLike, vy: ArrayLike, alpha: ArrayLike,
                params: SLIPParams | None = None,
                options: SolverOptions | None = None, threads: int | None = None,
                capacity: int = SHARED_PHASE_STEPS,
                stride: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Apply P_alpha to many states, each for every angle of an axis: the return-map kernel.

    Gives exactly ``step_batch(E, r[..., None], vy[..., None], alpha)`` (bit for bit),
    1.5–1.7× as fast with many angles (docs/numerics.md, measured on the map kernel side by
    side): the first single stance phase of a step does not depend on
    α until the swing leg touches down, so it is integrated once per state and replayed for each
    angle (``kernels.stepmap.step_map_angles``).

    Parameters
    ----------
    E : float
        Total energy [J].
    r : array_like
        Leg lengths on S [m], broadcast against ``vy``.
    vy : array_like
        Vertical speeds on S [m/s].
    alpha : array_like, 1-D
        Angles of attack [deg], each in [0.01, 90].
    params : SLIPParams, optional
        As for ``step_batch``.
    options : SolverOptions, optional
        As for ``step_batch``.
    threads : int, optional
        As for ``step_batch``.
    capacity : int
        Steps of a shared first phase kept in memory, in [0, MAX_SHARED_PHASE_STEPS]; longer
        phases fall back to one integration per angle (same results).
    stride : int
        1 (default): every angle integrated. k > 1: every k-th angle (and the last)
        integrated first; deep inside a band of falls or roll-backs (two neighbours of that
        scan and one more on each side with the same failure) the angles between get that
        failure (with nan next states) without being integrated, elsewhere every angle is
        integrated (``kernels.stepmap.fill_failure_bands``; at most ``MAX_STRIDE``).

    Returns
    -------
    outcome : ndarray of int8, shape ``broadcast(r, vy).shape + (alpha.size,)``
        ``Outcome`` codes.
    r_next : ndarray of float64, the same shape
        Next leg length on S [m]; nan where the step failed or the start was infeasible.
    vy_next : ndarray of float64, the same shape
        Next vertical speed on S [m/s], likewise.
    """
    params = check_instance(params, SLIPParams, "params")
    check_conserves_energy(params)
    _check_batch_memory(np.shape(r) + (1,), np.shape(vy) + (1,), (np.size(alpha),))
    E = float(check_energy(E, params))
    r, vy = np.broadcast_arrays(_check_finite("r", r, "m"), _check_finite("vy", vy, "m/s"))
    alpha_rad = np.ascontiguousarray(np.atleast_1d(alpha_to_radians(alpha)), dtype=float)
    if alpha_rad.ndim != 1 or alpha_rad.size == 0:
        raise ValueError("`alpha` must be a non-empty 1-D axis of angles [deg].")
    if isinstance(capacity, bool) or not isinstance(capacity, int) \
            or not 0 <= capacity <= MAX_SHARED_PHASE_STEPS:
        raise ValueError(f"`capacity` must be an integer in [0, {MAX_SHARED_PHASE_STEPS}], got "
                         f"{capacity!r}.")
    check_stride(stride, "stride")
    shape = r.shape + alpha_rad.shape
    # copies: a broadcast view passed to numba is read-only (numpy warns it will refuse it)
    r_flat, vy_flat = (np.array(a, dtype=float).ravel() for a in (r, vy))
    vx = vx_from_energy(E, r_flat, vy_flat, params)
    model, rule, tol = _kernel_arguments(params, options)
    n = (r_flat.size, alpha_rad.size)
    outcome, values = np.empty(n, dtype=np.int8), np.empty((n[0], 4, n[1]))
    # One state at a time to whichever thread is free: the states of a block cost from nothing
    # (infeasible) to tens of ms, so equal static halves leave a thread idle (measured ~4 %).
    announce_compile(step_map_angles_batch, model)
    with numba_threads(threads), numba.parallel_chunksize(1):
        step_map_angles_batch(r_flat, vy_flat, vx, alpha_rad, model, rule, tol,
                              AngleScan(capacity, stride), outcome, values)
    return (outcome.reshape(shape), values[:, R_NEXT].reshape(shape),
            values[:, VY_NEXT].reshape(shape))


def simulate(E: float, r: float, vy: float, alphas: ArrayLike, params: SLIPParams | None = None,
             options: SolverOptions | None = None, dt: float | None = None) -> Trajectory:
    """Simulate consecutive steps from a state on S with one angle of attack per step.

    Each step starts where the previous one ended on S (the integrated forward speed is
    carried over, so energy drift is measured honestly). The simulation stops at the first
    failed step, which is recorded up to the failure.

    Parameters
    ----------
    E : float
        Total energy [J].
    r : float
        Start leg length on S [m].
    vy : float
        Start vertical speed on S [m/s].
    alphas : sequence of float
        Angle of attack of each step [deg], each in [0.01, 90]; at most
        ``MAX_SIMULATED_STEPS`` steps.
    params : SLIPParams, optional
        Model parameters (the paper preset by default).
    options : SolverOptions, optional
        Solver options (the defaults by default).
    dt : float, optional
        Sampling interval [s], in [1e-5, 1]: samples at t = 0, dt, 2·dt, … from the
        integrator's dense output (7th order, as accurate as its steps), for a uniform time
        axis. By default samples sit on the integrator's own steps, with three dense-output
        points inside each and one at every event.

    Returns
    -------
    Trajectory
        Time series, per-leg forces, events and the table of steps.

    Examples
    --------
    >>> traj = simulate(820.0, 0.97, 0.0, alphas=[69.0, 69.0])
    >>> list(traj.steps["outcome"])
    ['walk', 'walk']
    """
    params = check_instance(params, SLIPParams, "params")
    E, r, vy, vx = _validate_state(E, r, vy, params)
    alphas_rad = np.atleast_1d(alpha_to_radians(alphas))
    if alphas_rad.ndim != 1 or not 1 <= alphas_rad.size <= MAX_SIMULATED_STEPS:
        raise ValueError(f"`alphas` must be a sequence of 1 to {MAX_SIMULATED_STEPS} angles "
                         f"[deg] (one per step), got {alphas_rad.size}.")
    clock = np.array([_check_sample_interval(dt), 0.0, 0.0])
    arguments = _kernel_arguments(params, options)
    records = []
    for alpha_rad in alphas_rad:
        result, (_, samples, events, counts, clock) = _record_step(r, vy, vx, float(alpha_rad),
                                                                arguments, clock)
        records.append((math.degrees(alpha_rad), result, samples[: counts[0]],
                        events[: counts[1]]))
        if len(records) == 1:
            _check_trajectory_memory(int(counts[0]), alphas_rad.size)
        code, r, vy, vx, duration = result
        clock[2] += duration  # the next step's kernel time 0 on the trajectory's clock
        if not Outcome(code).is_gait:
            break
    return assemble_trajectory(E, records, params)


def step_heights(E: float, r: float, vy: float, alpha: float, params: SLIPParams | None = None,
                 options: SolverOptions | None = None) -> np.ndarray:
    """Body height [m] at the samples ``simulate`` records over one step, without building
    its ``Trajectory``.

    For work that weighs many candidate steps by their hip excursion (the transition
    planner): the trajectory's tables cost about 25 times the step itself. The parameters are
    ``simulate``'s, with the one step's angle of attack ``alpha`` [deg] for ``alphas``.

    Returns
    -------
    ndarray, shape (n,)
        ``simulate(E, r, vy, [alpha], params, options).y`` [m], bit for bit.
    """
    params = check_instance(params, SLIPParams, "params")
    E, r, vy, vx = _validate_state(E, r, vy, params)
    alpha_rad = float(alpha_to_radians(alpha))
    _, (_, samples, _, counts, _) = _record_step(r, vy, vx, alpha_rad,
                                                 _kernel_arguments(params, options),
                                                 np.zeros(CLOCK_SIZE))  # on the nodes
    return samples[: counts[0], 2].copy()  # column y of kernels.recording.SAMPLE_COLUMNS


def physical_memory_bytes() -> int:
    """This machine's physical memory [bytes]."""
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def check_fits_in_memory(needed_bytes: float, what: str, advice: str) -> None:
    """Refuse, before anything is allocated, work whose arrays would need more than half this
    machine's physical memory (numpy's ``ArrayMemoryError`` otherwise, or swapping).

    Parameters
    ----------
    needed_bytes : float
        What the arrays would take [bytes].
    what : str
        What would need it, for the message ("The trajectory (40 steps ...)").
    advice : str
        How to ask for less.

    Raises
    ------
    ValueError
        Saying how much it would need and how much there is.
    """
    available = physical_memory_bytes() // 2
    if needed_bytes > available:
        raise ValueError(f"{what} would need about {needed_bytes / 1e9:.1f} GB, more than half "
                         f"of this machine's {2 * available / 1e9:.1f} GB of memory; {advice}.")


BATCH_BYTES_PER_STEP = 8 * 9 + 1
"""Memory of one step of ``step_batch`` / ``step_angles`` [bytes]: its inputs made contiguous,
the forward speed, four results and the outcome code."""


def _check_trajectory_memory(first_step_samples: int, n_steps: int) -> None:
    """Refuse, after the first step, a simulation whose trajectory would not fit in half this
    machine's memory if every step took as many samples as the first."""
    check_fits_in_memory(first_step_samples * n_steps * TRAJECTORY_BYTES_PER_SAMPLE,
                         f"The trajectory ({n_steps} steps of {first_step_samples:,} samples "
                         "like the first)", "sample less often (a larger `dt`) or simulate "
                         "fewer steps")


def _check_sample_interval(dt) -> float:
    """The sampling interval [s] of ``simulate`` as a float; 0.0 (the integrator's nodes) for
    None."""
    if dt is None:
        return 0.0
    low, high = SAMPLE_INTERVAL_RANGE_S
    value = as_real_array("dt", dt, "s")
    if value.ndim != 0 or not low <= value <= high:
        raise ValueError(f"`dt` must be a sampling interval in [{low:g}, {high:g}] s, "
                         f"got {dt!r}.")
    return float(value)


def _record_step(r, vy, vx, alpha_rad, arguments, clock):
    """Run one recorded step with the kernel ``arguments`` (``_kernel_arguments``), growing the
    sample buffer until it fits. Returns the result and the recorder arrays (the clock moved
    past the step's samples)."""
    rows = SAMPLE_ROWS_PER_STEP
    while True:
        recorder = Recorder(True, np.empty((rows, SAMPLE_COLUMNS)),
                            np.empty((EVENT_ROWS_PER_STEP, EVENT_COLUMNS)),
                            np.zeros(2, dtype=np.int64), clock.copy())
        result = _run_kernel(r, vy, vx, alpha_rad, arguments, recorder)
        if recorder.counts[0] <= rows:
            return result, recorder
        rows = int(recorder.counts[0]) + 16

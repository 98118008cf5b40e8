"""Cost of the pieces of a map step, and of the map kernel on a sample of the paper grid.

Run from the repository root:  python benchmarks/bench_kernel_parts.py [--states 400]

Prints the time of one DOP853 step, one dense output and one error estimate (compiled loops of
2 million calls), and the single-thread time of ``step_angles`` on ``--states`` random states
of ``Grid.paper()`` at 840 J with every angle of the grid (the map kernel: first stance shared
across angles), best of three. Not a test: timings depend on the machine; compare two versions
by running this in each checkout, one after the other.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from numba import njit

import slipgait as sg
from slipgait.kernels.dynamics import STATE_SIZE, rhs
from slipgait.kernels.model import Model
from slipgait.kernels.integrator import (N_STAGES_EXTENDED, WORKSPACE_ROWS, dense_coefficients,
                                         error_norm, rk_step)
from slipgait.kernels.tableau import INTERPOLATOR_POWER
from slipgait.section import is_feasible

CALLS = 2_000_000


@njit
def _rk_steps(n, s, feet, model, work):
    K, f, s_new = work[:N_STAGES_EXTENDED], work[N_STAGES_EXTENDED], work[N_STAGES_EXTENDED + 1]
    rhs(s, feet, 1, model, f)
    total = 0.0
    for i in range(n):
        rk_step(s, f, 1e-2 + i * 1e-12, K, feet, 1, model, s_new)
        total += s_new[0]
    return total


@njit
def _dense_outputs(n, s, feet, model, work):
    K, s_new = work[:N_STAGES_EXTENDED], work[N_STAGES_EXTENDED + 1]
    F = work[N_STAGES_EXTENDED + 2:N_STAGES_EXTENDED + 2 + INTERPOLATOR_POWER]
    stage = work[-1]
    for _ in range(n):
        dense_coefficients(s, s_new, 1e-2, K, feet, 1, model, F, stage)
    return F[0, 0]


@njit
def _error_norms(n, s, work):
    K, s_new = work[:N_STAGES_EXTENDED], work[N_STAGES_EXTENDED + 1]
    total = 0.0
    for _ in range(n):
        total += error_norm(K, 1e-2, s, s_new, 1e-10, 1e-12)
    return total


def _per_call(function, *args) -> float:
    function(10, *args)  # compile
    start = time.perf_counter()
    function(CALLS, *args)
    return (time.perf_counter() - start) / CALLS


def _sample(n_states: int, seed: int = 5):
    grid, params = sg.Grid.paper(), sg.SLIPParams()
    r_axis, vy_axis = grid.axes(840.0, params)
    rng = np.random.default_rng(seed)
    r = r_axis[rng.integers(0, r_axis.size, n_states)]
    vy = vy_axis[rng.integers(0, vy_axis.size, n_states)]
    keep = is_feasible(840.0, r, vy, params)
    return r[keep], vy[keep], grid.alpha


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=400)
    args = parser.parse_args()
    s = np.array([-0.1, 0.95, 1.0, 0.1])
    feet = np.array([0.0, np.nan])
    model = Model(80.0, 20_000.0, 1.0, 9.81)
    work = np.zeros((WORKSPACE_ROWS, STATE_SIZE))
    for name, function, arguments in (
            ("DOP853 step (12 stages, one leg)", _rk_steps, (s, feet, model, work)),
            ("dense output (3 extra stages)", _dense_outputs, (s, feet, model, work)),
            ("error estimate", _error_norms, (s, work))):
        print(f"{name:34s} {_per_call(function, *arguments) * 1e9:6.0f} ns")
    r, vy, alpha = _sample(args.states)
    sg.step_angles(840.0, r[:2], vy[:2], alpha[:3], threads=1)
    best = min(_timed(lambda: sg.step_angles(840.0, r, vy, alpha, threads=1)) for _ in range(3))
    steps = r.size * alpha.size
    print(f"step_angles, {r.size} states x {alpha.size} angles at 840 J, 1 thread: {best:.2f} s, "
          f"{best / steps * 1e6:.1f} us per step")


def _timed(call) -> float:
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


if __name__ == "__main__":
    main()

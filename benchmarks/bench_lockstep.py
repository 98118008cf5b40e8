"""What integrating several angles in lockstep could gain: one DOP853 step of L lanes at once.

Run from the repository root:  python benchmarks/bench_lockstep.py [--lanes 1 2 4 8 16 32]

Issue #40's route to maps 3× 16c5c3e is "several angles of one state in lockstep, so the
latency chains overlap": one step's twelve stages are a chain of square roots and divisions
(``integrator.rk_step``), and the angles of a state, after their shared first stance, are
independent integrations. Before rebuilding the integrator and the phases around lanes, this
measures the most that route can give on the step itself: ``rk_step`` of the package against
a prototype here that advances L independent states (lanes) through the same stages, the
lane index innermost so that LLVM may keep the lanes in SIMD registers. Both use the same
arithmetic in the same order per lane, and the prototype's states are checked bit for bit
against the package's, so a lockstep integrator built this way would leave every map value
as it is.

Prints ns per step and lane for each L, both ways, and their ratio; with the share of a map
step that is RK arithmetic this bounds what the route can give a map (docs/numerics.md,
"Lockstep angles, measured first"). Not a test: timings depend on the machine; run it on an
idle machine.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from numba import njit

from slipgait.kernels.dynamics import STATE_SIZE, rhs
from slipgait.kernels.integrator import N_STAGES, N_STAGES_EXTENDED, WORKSPACE_ROWS, rk_step
from slipgait.kernels.model import Model
from slipgait.kernels.tableau import A

STEPS = 200_000
"""Steps per timed loop (each lane makes this many)."""
STEP_S = 1e-3
"""Step size [s]: small enough that the chain of steps stays a smooth stance motion."""


@njit
def _one_lane(n, states, feet, model, work):
    """``rk_step`` on each state in turn, each continuing from its own last step (a chain, as
    the steps of one integration are), ``n`` times; returns the last states."""
    lanes = states.shape[0]
    K, f, s_new = work[:N_STAGES_EXTENDED], work[N_STAGES_EXTENDED], work[N_STAGES_EXTENDED + 1]
    s = work[N_STAGES_EXTENDED + 2]
    out = states.copy()
    for lane in range(lanes):
        for j in range(STATE_SIZE):
            s[j] = out[lane, j]
        rhs(s, feet, 1, model, f)
        for _ in range(n):
            rk_step(s, f, STEP_S, K, feet, 1, model, s_new)
            for j in range(STATE_SIZE):
                s[j] = s_new[j]
                f[j] = K[N_STAGES, j]
        for j in range(STATE_SIZE):
            out[lane, j] = s[j]
    return out


@njit(inline="always")
def _lane_acceleration(x, y, foot, model):
    """``model.acceleration`` of an undamped leg in single stance, as the package computes it
    (``leg_force``, ``acceleration``): the same operations in the same order."""
    length = math.sqrt((x - foot) ** 2 + y * y)
    scale = model.k * (model.r0 - length) / length
    return (scale * (x - foot)) / model.m, (scale * y) / model.m - model.g


@njit
def _lockstep(n, states, feet, model, K, acc):
    """The prototype: the same DOP853 step on every lane at once, each lane continuing from its
    own last step, ``n`` times; returns the last states.

    ``K`` is (N_STAGES_EXTENDED, STATE_SIZE, lanes) and ``acc`` (STATE_SIZE, lanes), the lane
    innermost so that the loops over lanes may be vectorised; the rows of ``A`` are the
    package's, its zeros skipped and each sum taken in the order of the stages, as there.
    """
    lanes = states.shape[0]
    foot = feet[0]
    S = np.empty((STATE_SIZE, lanes))
    for lane in range(lanes):
        for j in range(STATE_SIZE):
            S[j, lane] = states[lane, j]
        ax, ay = _lane_acceleration(S[0, lane], S[1, lane], foot, model)
        K[N_STAGES, 0, lane], K[N_STAGES, 1, lane] = S[2, lane], S[3, lane]
        K[N_STAGES, 2, lane], K[N_STAGES, 3, lane] = ax, ay
    h = STEP_S
    for _ in range(n):
        for j in range(STATE_SIZE):
            for lane in range(lanes):
                K[0, j, lane] = K[N_STAGES, j, lane]
        for stage in range(1, N_STAGES + 1):
            for j in range(STATE_SIZE):
                for lane in range(lanes):
                    acc[j, lane] = 0.0
            for q in range(stage):
                c = A[stage, q]
                if c != 0.0:
                    for j in range(STATE_SIZE):
                        for lane in range(lanes):
                            acc[j, lane] += c * K[q, j, lane]
            for lane in range(lanes):
                x, y = S[0, lane] + h * acc[0, lane], S[1, lane] + h * acc[1, lane]
                vx, vy = S[2, lane] + h * acc[2, lane], S[3, lane] + h * acc[3, lane]
                ax, ay = _lane_acceleration(x, y, foot, model)
                K[stage, 0, lane], K[stage, 1, lane] = vx, vy
                K[stage, 2, lane], K[stage, 3, lane] = ax, ay
                if stage == N_STAGES:  # row N_STAGES of A holds the weights: the new state
                    S[0, lane], S[1, lane], S[2, lane], S[3, lane] = x, y, vx, vy
    out = np.empty_like(states)
    for lane in range(lanes):
        for j in range(STATE_SIZE):
            out[lane, j] = S[j, lane]
    return out


def _states(lanes: int, seed: int = 3) -> np.ndarray:
    """``lanes`` states of single stance near midstance (x, y, vx, vy) [m, m/s]."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-0.2, 0.2, lanes), rng.uniform(0.9, 0.99, lanes),
                            rng.uniform(0.8, 1.5, lanes), rng.uniform(-0.3, 0.3, lanes)])


def _per_lane_step(function, lanes: int, *args) -> float:
    """Best of three: seconds per lane-step."""
    function(10, *args)  # compile
    best = np.inf
    for _ in range(3):
        start = time.perf_counter()
        function(STEPS, *args)
        best = min(best, time.perf_counter() - start)
    return best / (STEPS * lanes)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lanes", type=int, nargs="+", default=[1, 2, 4, 8, 16, 32])
    args = parser.parse_args()
    feet = np.array([0.0, np.nan])
    model = Model(80.0, 20_000.0, 1.0, 9.81)
    work = np.zeros((WORKSPACE_ROWS, STATE_SIZE))
    print(f"{'lanes':>5s} {'rk_step, one after another':>28s} {'lockstep':>10s} {'ratio':>6s}")
    for lanes in args.lanes:
        states = _states(lanes)
        K = np.zeros((N_STAGES_EXTENDED, STATE_SIZE, lanes))
        acc = np.zeros((STATE_SIZE, lanes))
        expected = _one_lane(100, states, feet, model, work)
        got = _lockstep(100, states, feet, model, K, acc)
        assert np.array_equal(expected, got), "the prototype's step differs from rk_step's"
        sequential = _per_lane_step(_one_lane, lanes, states, feet, model, work)
        together = _per_lane_step(_lockstep, lanes, states, feet, model, K, acc)
        print(f"{lanes:5d} {sequential * 1e9:25.0f} ns {together * 1e9:7.0f} ns "
              f"{together / sequential:6.2f}")


if __name__ == "__main__":
    main()

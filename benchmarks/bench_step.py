"""Throughput of the batch step map against scipy ``solve_ivp`` on the same states.

Run from the repository root:  python benchmarks/bench_step.py [--n 100000] [--n-scipy 300]

Two mixes of steps, each reported: random feasible states (E 780–900 J, α 60–90°: mostly
completed steps) and random (state, angle) pairs of ``Grid.paper()`` (its feasible states at
780–900 J with its angles, 45–90°: mostly failures, as in a map). For each, prints steps per
second per core of ``step_batch`` (1 and 2 threads) at default tolerances, the same for
scipy's RK45 (same method family and tolerances) and DOP853 (rtol 1e-10, 1e-11, 1e-12) on
the first ``--n-scipy`` of them, each with its worst error against DOP853 at 1e-12, and the
ratios. Not a test: timings
depend on the machine.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import slipgait as sg  # noqa: E402
from tests.conftest import random_states  # noqa: E402
from tests.reference.scipy_reference import reference_step  # noqa: E402

SCIPY_SOLVERS = [("RK45", 1e-10, 1e-12), ("DOP853", 1e-10, 1e-12), ("DOP853", 1e-11, 1e-12),
                 ("DOP853", 1e-12, 1e-12)]


def time_batch(states, threads):
    E, r, vy, alpha = map(np.array, zip(*states))
    sg.step_batch(E[:8], r[:8], vy[:8], alpha[:8], threads=threads)  # compile / load cache
    start = time.perf_counter()
    result = sg.step_batch(E, r, vy, alpha, threads=threads)
    return time.perf_counter() - start, result


def time_scipy(states, method, rtol, atol):
    start = time.perf_counter()
    results = [reference_step(*s, sg.SLIPParams(), method=method, rtol=rtol, atol=atol)
               for s in states]
    return time.perf_counter() - start, results


def worst_error(codes, r1, vy1, reference):
    errors = [max(abs(r1[i] - ref[1]), abs(vy1[i] - ref[2]))
              for i, ref in enumerate(reference) if ref[0] == codes[i] and ref[0].is_gait]
    return max(errors), len(errors)


def grid_pairs(n: int, seed: int = 2026) -> list[tuple[float, float, float, float]]:
    """``n`` random (E, r, vy, alpha) of ``Grid.paper()``: a feasible grid state at one of its
    energies 780–900 J and one of its angles."""
    from slipgait.section import is_feasible

    rng, grid, params = np.random.default_rng(seed), sg.Grid.paper(), sg.SLIPParams()
    pairs = []
    while len(pairs) < n:
        E = float(rng.choice(np.arange(780.0, 901.0, 10.0)))
        r_axis, vy_axis = grid.axes(E, params)
        r, vy = float(rng.choice(r_axis)), float(rng.choice(vy_axis))
        if is_feasible(E, r, vy, params):
            pairs.append((E, r, vy, float(rng.choice(grid.alpha))))
    return pairs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=100_000)
    parser.add_argument("--n-scipy", type=int, default=300)
    args = parser.parse_args()
    mixes = {"random feasible states (E 780-900 J, alpha 60-90 deg)":
             random_states(args.n, seed=2026),
             "Grid.paper() (state, angle) pairs (E 780-900 J, alpha 45-90 deg)":
             grid_pairs(args.n)}
    for name, states in mixes.items():
        print(f"\n{args.n} {name}")
        compare(states, args.n_scipy)


def compare(states, n_scipy: int) -> None:
    """Time ``step_batch`` on ``states`` and scipy on the first ``n_scipy``; print both."""
    few = states[:n_scipy]
    _, reference = time_scipy(few, "DOP853", 1e-12, 1e-12)
    completed = sum(ref[0].is_gait for ref in reference)
    print(f"completed steps among the first {len(few)}: {completed}")
    rates = {}
    for threads in (1, 2):
        seconds, (codes, r1, vy1) = time_batch(states, threads)
        rates[threads] = len(states) / seconds
        per_core = rates[threads] / threads
        print(f"step_batch {threads} thread(s): {rates[threads]:10.0f} steps/s "
              f"({per_core:.0f} per core)")
    codes, r1, vy1 = sg.step_batch(*map(np.array, zip(*few)))
    error, compared = worst_error(codes, r1, vy1, reference)
    print(f"slipgait worst |error| vs DOP853 1e-12 on {compared} completed steps: {error:.2e}")
    for method, rtol, atol in SCIPY_SOLVERS:
        seconds, results = time_scipy(few, method, rtol, atol)
        rate = len(few) / seconds
        codes_s = np.array([int(o) for o, _, _ in results])
        r_s = np.array([x for _, x, _ in results])
        vy_s = np.array([v for _, _, v in results])
        err, _ = worst_error(codes_s, r_s, vy_s, reference)
        print(f"scipy {method} rtol={rtol:g}: {rate:8.1f} steps/s, worst |error| {err:.2e}, "
              f"slipgait/scipy per core = {rates[1] / rate:6.0f}x")


if __name__ == "__main__":
    main()

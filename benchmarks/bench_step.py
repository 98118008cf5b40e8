"""Throughput of the batch step map against scipy ``solve_ivp`` on the same states.

Run from the repository root:  python benchmarks/bench_step.py [--n 100000] [--n-scipy 300]

Prints steps per second per core of ``step_batch`` (1 and 2 threads) on random feasible states
at default tolerances, the same for scipy's RK45 (same method family and tolerances) and DOP853
on the first ``--n-scipy`` of them, each with its worst error against DOP853 at 1e-12, and the
ratios. Not a test: timings depend on the machine.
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

SCIPY_SOLVERS = [("RK45", 1e-10, 1e-12), ("DOP853", 1e-10, 1e-12), ("DOP853", 1e-12, 1e-12)]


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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=100_000)
    parser.add_argument("--n-scipy", type=int, default=300)
    args = parser.parse_args()
    states = random_states(args.n, seed=2026)
    few = states[: args.n_scipy]
    _, reference = time_scipy(few, "DOP853", 1e-12, 1e-12)
    print(f"states: {args.n} random feasible (E 780-900 J, alpha 60-90 deg)")
    rates = {}
    for threads in (1, 2):
        seconds, (codes, r1, vy1) = time_batch(states, threads)
        rates[threads] = args.n / seconds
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

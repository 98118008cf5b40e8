"""What a map step costs by its outcome: walking, grounded running, running and each failure.

Run from the repository root:  python benchmarks/bench_outcome_cost.py [--pairs 60000]

Draws ``--pairs`` random (state, angle) pairs of ``Grid.paper()`` (feasible states, grid
angles) at 780 and 880 J, sorts them by the outcome of their step, and times ``step_batch`` on
one thread on each outcome's pairs (best of three; ``step_batch`` integrates every pair from S,
so the shared first stance of the map kernel is not in these numbers). Prints µs per step and
each outcome's share of the pairs and of the time. Not a test: timings depend on the machine.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import slipgait as sg
from slipgait.codes import Outcome
from slipgait.section import is_feasible

ENERGIES = (780.0, 880.0)


def pairs(E: float, n: int, seed: int = 3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``n`` random feasible (r, vy) of the paper grid at E, each with a random grid angle."""
    grid, params = sg.Grid.paper(), sg.SLIPParams()
    r_axis, vy_axis = grid.axes(E, params)
    rng = np.random.default_rng(seed)
    r = r_axis[rng.integers(0, r_axis.size, 3 * n)]
    vy = vy_axis[rng.integers(0, vy_axis.size, 3 * n)]
    keep = np.nonzero(is_feasible(E, r, vy, params))[0][:n]
    return r[keep], vy[keep], grid.alpha[rng.integers(0, grid.alpha.size, keep.size)]


def best_time(E, r, vy, alpha) -> float:
    """Best of three wall times [s] of ``step_batch`` on one thread."""
    times = []
    for _ in range(3):
        start = time.perf_counter()
        sg.step_batch(E, r, vy, alpha, threads=1)
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=60_000)
    n = parser.parse_args().pairs
    sg.step_batch(800.0, 0.97, 0.0, 70.0, threads=1)  # compile
    for E in ENERGIES:
        r, vy, alpha = pairs(E, n)
        outcome, _, _ = sg.step_batch(E, r, vy, alpha, threads=1)
        rows = [(Outcome(code).name.lower(), np.flatnonzero(outcome == code))
                for code in np.unique(outcome)]
        timed = [(name, where.size, best_time(E, r[where], vy[where], alpha[where]))
                 for name, where in rows]
        total = sum(seconds for _, _, seconds in timed)
        print(f"E = {E:g} J, {r.size} pairs, step_batch on 1 thread: "
              f"{total / r.size * 1e6:.1f} µs per step on average")
        for name, count, seconds in sorted(timed, key=lambda row: -row[2]):
            print(f"  {name:26s} {100 * count / r.size:5.1f} % of pairs "
                  f"{seconds / count * 1e6:6.1f} µs/step {100 * seconds / total:5.1f} % of time")


if __name__ == "__main__":
    main()

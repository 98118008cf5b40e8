"""Cost of return maps: one energy on the default grid, and how it grows with each axis.

Run from the repository root:  python benchmarks/bench_maps.py [--full]

Prints steps per second on both cores for one energy (840 J) of ``Grid.paper()``, the time of
a quarter-size grid and of grids with each axis doubled from it (the growth factor per axis),
and with ``--full`` the wall time and peak memory (max RSS) of the full default map,
13 energies 780–900 J. Uses a temporary cache folder, so nothing is reused between runs.
"""

from __future__ import annotations

import argparse
import dataclasses
import resource
import tempfile
import time

import numpy as np

from slipgait.kernels.codes import Outcome
from slipgait.maps import Grid, compute_maps


def timed(energies, grid):
    with tempfile.TemporaryDirectory() as cache:
        start = time.perf_counter()
        ds = compute_maps(energies, grid, cache_dir=cache)
        seconds = time.perf_counter() - start
    steps = int(np.sum(ds["outcome"].values != Outcome.INFEASIBLE))
    return seconds, steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="also time the full 13-energy map")
    args = parser.parse_args()
    compute_maps([840.0], Grid(n_r=3, n_vy=3, alpha_step=5.0), use_cache=False)  # compile
    seconds, steps = timed([840.0], Grid.paper())
    print(f"Grid.paper(), 840 J: {seconds:.1f} s, {steps} feasible steps, "
          f"{steps / seconds:.0f} steps/s on both cores")
    base = Grid(n_r=61, n_vy=61, alpha_step=0.2)
    base_seconds, _ = timed([840.0], base)
    print(f"base grid 61 x 61 x {base.alpha.size}: {base_seconds:.1f} s")
    for field, doubled in (("n_r", 121), ("n_vy", 121), ("alpha_step", 0.1)):
        grid = dataclasses.replace(base, **{field: doubled})
        seconds, _ = timed([840.0], grid)
        print(f"  {field} doubled: {seconds:.1f} s ({seconds / base_seconds:.2f}x)")
    if args.full:
        seconds, steps = timed("780:900:10", Grid.paper())
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        print(f"full default map, 13 energies: {seconds / 60:.1f} min, {steps} steps, "
              f"peak RSS {peak:.0f} MiB")


if __name__ == "__main__":
    main()

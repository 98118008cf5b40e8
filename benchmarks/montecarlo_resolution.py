"""How grid resolution sets the survival of walkers starting inside ρ (Monte Carlo check).

Run from the repository root:  python benchmarks/montecarlo_resolution.py [--energy 800]

For grids from ``Grid.quick()`` to finer than ``Grid.paper()``, runs ``monte_carlo`` (walking,
Δα = 1°, interval policy, 3000 walkers stratified, 100 steps, seed 1) and prints, per grid, the
survival rate of the starts inside ρ and how the others ended. A measurement, not a test: maps
come from the cache (``$SLIPGAIT_CACHE_DIR``), the finer grids take minutes to compute once.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from slipgait.kernels.codes import Outcome
from slipgait.maps import Grid
from slipgait.montecarlo import NO_ANGLE, monte_carlo

GRIDS = [Grid.quick(), Grid(n_r=31, n_vy=31, alpha_step=0.1),
         Grid(n_r=121, n_vy=121, alpha_step=0.5), Grid(n_r=61, n_vy=61, alpha_step=0.2),
         Grid.paper(), Grid(n_r=121, n_vy=121, alpha_step=0.05),
         Grid(n_r=241, n_vy=241, alpha_step=0.1)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--energy", type=float, default=800.0)
    parser.add_argument("--gait", default="walk")
    args = parser.parse_args()
    for grid in GRIDS:
        start = time.perf_counter()
        result = monte_carlo(args.energy, args.gait, 1.0, "interval", 3000, 100, 1, grid,
                             progress=False)
        inside = result["walker_class"].values == 0
        ends = result["end_code"].values[inside]
        codes, counts = np.unique(ends[ends != 0], return_counts=True)
        how = ", ".join(f"{'no angle' if c == NO_ANGLE else Outcome(int(c)).label} {n}"
                        for c, n in zip(codes, counts)) or "—"
        print(f"{grid.n_r} x {grid.n_vy} states, alpha every {grid.alpha_step:g} deg: inside rho "
              f"{100 * float(result['survival_rate'][0]):.1f} % of {int(inside.sum())} survive "
              f"100 steps (ended: {how}); {time.perf_counter() - start:.0f} s", flush=True)


if __name__ == "__main__":
    main()

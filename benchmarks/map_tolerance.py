"""What the map tolerance buys: time, outcomes and regions of paper-grid maps at several rtol.

Run from the repository root:

    python benchmarks/map_tolerance.py [--energies 780,840,900] [--rtols 1e-11,1e-9,1e-8]
                                       [--cache-dir DIR]

Computes the map of ``Grid.paper()`` at each energy with the default ``SolverOptions``
(rtol 1e-10, the reference) and with each other rtol, on both cores, and prints for each
(energy, rtol): the wall time of the map, how many of its (state, angle) outcomes differ from
the reference's and the most frequent changes, the largest |Δr'| and |Δv_y'| where both maps
have the same completed step, and how many cells of each region mask and values of each angle
interval of ``compute_regions`` (the reproduction's Δα values) differ. Times count only with
an empty cache folder (the default: a temporary one; give ``--cache-dir`` to keep the maps for
another look). About 20 minutes with the defaults on a 2-core machine. Not a test.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections import Counter

import numpy as np

from slipgait.codes import Outcome
from slipgait.maps import Grid, compute_maps
from slipgait.params import SLIPParams, SolverOptions
from slipgait.regions import compute_regions
from slipgait.report import DELTAS


def timed_map(E: float, rtol: float, cache_dir: str):
    """The paper-grid map at E and rtol, and the seconds it took."""
    start = time.perf_counter()
    ds = compute_maps([E], Grid.paper(), SLIPParams(), SolverOptions(rtol=rtol),
                      cache_dir=cache_dir)
    return ds, time.perf_counter() - start


def outcome_changes(maps, reference) -> tuple[int, str]:
    """How many outcomes differ, and the three most frequent changes ("BACKWARDS→...")."""
    new, old = maps["outcome"].values, reference["outcome"].values
    changed = new != old
    kinds = Counter(f"{Outcome(int(a)).name}→{Outcome(int(b)).name}"
                    for a, b in zip(old[changed], new[changed]))
    return int(changed.sum()), ", ".join(f"{k} {n}" for k, n in kinds.most_common(3))


def largest_state_change(maps, reference) -> tuple[float, float]:
    """Largest |Δr'| [m] and |Δv_y'| [m/s] where both maps have the same completed step."""
    same = (maps["outcome"].values == reference["outcome"].values) & np.isfinite(
        reference["r_next"].values)
    return tuple(float(np.max(np.abs(maps[name].values - reference[name].values)[same],
                              initial=0.0)) for name in ("r_next", "vy_next"))


def region_changes(regions, reference) -> str:
    """Cells of each region mask and values of each angle interval that differ."""
    changes = []
    for name, variable in reference.data_vars.items():
        new, old = regions[name].values, variable.values
        if variable.dtype == bool and "r_index" in variable.dims:
            count = int((new != old).sum())
        elif name.startswith(("interval", "max_interval")):
            count = int((~((new == old) | (np.isnan(new) & np.isnan(old)))).sum())
        else:
            continue
        if count:
            changes.append(f"{name} {count}")
    return ", ".join(changes) or "none"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--energies", default="780,840,900")
    parser.add_argument("--rtols", default="1e-11,1e-9,1e-8")
    parser.add_argument("--cache-dir", default=None)
    args = parser.parse_args()
    reference_rtol = SolverOptions().rtol
    with tempfile.TemporaryDirectory() as temporary:
        cache_dir = args.cache_dir or temporary
        compute_maps([840.0], Grid(n_r=3, n_vy=3, alpha_step=5.0), use_cache=False)  # compile
        for E in (float(e) for e in args.energies.split(",")):
            reference, seconds = timed_map(E, reference_rtol, cache_dir)
            reference_regions = compute_regions(reference, DELTAS)
            print(f"{E:.0f} J, rtol {reference_rtol:g} (reference): {seconds:.1f} s", flush=True)
            for rtol in (float(x) for x in args.rtols.split(",")):
                maps, seconds = timed_map(E, rtol, cache_dir)
                count, kinds = outcome_changes(maps, reference)
                dr, dvy = largest_state_change(maps, reference)
                regions = region_changes(compute_regions(maps, DELTAS), reference_regions)
                print(f"{E:.0f} J, rtol {rtol:g}: {seconds:.1f} s; {count} of "
                      f"{maps['outcome'].size} outcomes changed ({kinds}); max |Δr'| {dr:.1e} m,"
                      f" |Δv_y'| {dvy:.1e} m/s; regions changed: {regions}", flush=True)


if __name__ == "__main__":
    main()

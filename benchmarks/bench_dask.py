"""Wall time of one sweep on the local executor and on a Dask LocalCluster of this machine.

Run from the repository root:  python benchmarks/bench_dask.py [--values 15000:25000:5000]

Sweeps the stiffness over the given values, 13 energies 780–900 J each, on ``Grid.quick()``,
once with numba threads in this process and once on a LocalCluster (one single-threaded worker
process per core, started before the clock runs), each into an empty cache, and prints both
times and the overhead of Dask. Both runs must give the same Dataset; the script checks it.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import xarray as xr
from distributed import Client, LocalCluster

from slipgait.maps import Grid, compute_maps
from slipgait.sweeps import sweep


def timed_sweep(values: str, **kwargs):
    with tempfile.TemporaryDirectory() as cache:
        start = time.perf_counter()
        result = sweep("k", values, grid=Grid.quick(), cache_dir=cache, **kwargs)
        return time.perf_counter() - start, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--values", default="15000:25000:5000", help="stiffness values [N/m]")
    args = parser.parse_args()
    compute_maps([840.0], Grid(n_r=3, n_vy=3, alpha_step=5.0), use_cache=False)  # compile
    local_s, local = timed_sweep(args.values)
    print(f"local executor: {local_s:.1f} s")
    with LocalCluster(n_workers=os.cpu_count(), threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        client.run(lambda: compute_maps([840.0], Grid(n_r=3, n_vy=3, alpha_step=5.0),
                                        use_cache=False) and None)  # load kernels
        dask_s, remote = timed_sweep(args.values, executor="dask")
    xr.testing.assert_identical(local, remote)
    print(f"Dask LocalCluster ({os.cpu_count()} workers): {dask_s:.1f} s, "
          f"overhead {100 * (dask_s / local_s - 1):+.1f} %; results identical")


if __name__ == "__main__":
    main()

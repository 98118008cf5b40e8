"""The Dask executor of ``compute_maps``: same Dataset as the local one, even when a worker dies,
and a cache that concurrent writers cannot tear."""

import os
import signal
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import pytest
import xarray as xr
from distributed import Client, LocalCluster

from slipgait import maps as maps_module
from slipgait.maps import Grid, compute_maps

GRID = Grid(n_r=24, n_vy=15, alpha_min=50.0, alpha_max=90.0, alpha_step=0.5)
ENERGIES = [790.0, 840.0, 890.0]


@pytest.fixture(scope="module")
def cluster():
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        yield cluster


@pytest.fixture(scope="module")
def local_maps():
    return compute_maps(ENERGIES, GRID, use_cache=False)


def test_dask_executor_equals_local_bit_for_bit(cluster, local_maps, tmp_path):
    ds = compute_maps(ENERGIES, GRID, cache_dir=tmp_path, executor="dask",
                      scheduler=cluster.scheduler_address)
    xr.testing.assert_identical(ds, local_maps)
    cached = compute_maps(ENERGIES, GRID, cache_dir=tmp_path)  # stored by the dask run
    xr.testing.assert_identical(cached, local_maps)


def test_killed_worker_is_retried_and_the_result_is_complete(cluster, local_maps, tmp_path):
    results = {}

    def run():
        results["maps"] = compute_maps(ENERGIES, GRID, cache_dir=tmp_path, executor="dask",
                                       scheduler=cluster.scheduler_address)

    with Client(cluster.scheduler_address) as client:
        client.wait_for_workers(2)
        worker = threading.Thread(target=run)
        worker.start()
        busy = _wait_for_busy_worker(client)
        pid = client.run(os.getpid, workers=[busy])[busy]
        os.kill(pid, signal.SIGKILL)  # mid-run: it holds a block
        assert worker.is_alive()
        worker.join(timeout=300)
        assert not worker.is_alive()
        assert pid not in client.run(os.getpid).values()  # the nanny started a new one
    xr.testing.assert_identical(results["maps"], local_maps)


def _wait_for_busy_worker(client, timeout_s=120.0):
    """Address of a worker processing a slipgait block, as soon as there is one."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        for address, keys in client.processing().items():
            if any(str(key).startswith("slipgait-map-") for key in keys):
                return address
        time.sleep(0.02)
    raise AssertionError("no worker started a block")


def test_scheduler_without_dask_executor_and_unknown_executor_are_refused():
    with pytest.raises(ValueError, match="executor='dask'"):
        compute_maps([800.0], GRID, scheduler="tcp://127.0.0.1:1")
    with pytest.raises(ValueError, match="`executor` must be one of"):
        compute_maps([800.0], GRID, executor="mpi")


def test_unreachable_scheduler_is_a_clear_error(monkeypatch):
    monkeypatch.setattr(maps_module, "SCHEDULER_TIMEOUT_S", 1)
    with pytest.raises(ValueError, match="Cannot reach the Dask scheduler"):
        compute_maps([800.0], GRID, executor="dask", scheduler="tcp://127.0.0.1:9",
                      use_cache=False)


def test_concurrent_writers_of_one_entry_leave_it_whole(local_maps, tmp_path):
    one = local_maps.isel(energy=[0])
    path = tmp_path / "map-same.zarr"
    with ThreadPoolExecutor(4) as pool:
        list(pool.map(lambda _: maps_module._store(one, path), range(8)))
    loaded = maps_module._load_cached(path)
    assert loaded is not None  # the checksum verifies
    xr.testing.assert_identical(loaded.drop_attrs(), one.drop_attrs())
    assert [p.name for p in tmp_path.iterdir()] == ["map-same.zarr"]  # no leftovers


def test_sweep_on_dask_equals_local(cluster, tmp_path):
    from slipgait.sweeps import sweep

    local = sweep("k", [15000.0, 30000.0], "820,860", grid=Grid.quick(), cache_dir=tmp_path)
    remote = sweep("k", [15000.0, 30000.0], "820,860", grid=Grid.quick(),
                   cache_dir=tmp_path / "dask", executor="dask",
                   scheduler=cluster.scheduler_address)
    xr.testing.assert_identical(local, remote)

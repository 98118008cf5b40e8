"""The Dask executor of ``compute_maps``: same Dataset as the local one, even when a worker dies,
and a cache that concurrent writers cannot tear."""

import contextlib
import os
import signal
import socket
import struct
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
    # a scheduler address alone selects the dask executor
    ds = compute_maps(ENERGIES, GRID, cache_dir=tmp_path, scheduler=cluster.scheduler_address)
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


def test_scheduler_with_local_executor_and_unknown_executor_are_refused():
    with pytest.raises(ValueError, match="executor='dask'"):
        compute_maps([800.0], GRID, executor="local", scheduler="tcp://127.0.0.1:1")
    with pytest.raises(ValueError, match="`executor` must be one of"):
        compute_maps([800.0], GRID, executor="mpi")


@pytest.mark.parametrize("executor, scheduler, chosen", [
    (None, None, "local"), (None, "tcp://127.0.0.1:1", "dask"), ("dask", None, "dask"),
    ("local", None, "local")])
def test_the_executor_defaults_to_dask_exactly_when_a_scheduler_is_given(executor, scheduler,
                                                                         chosen):
    assert maps_module.check_executor(executor, scheduler) == chosen


def test_unreachable_scheduler_is_a_clear_error(monkeypatch):
    monkeypatch.setattr(maps_module, "SCHEDULER_TIMEOUT_S", 1)
    with pytest.raises(ValueError, match="Cannot reach the Dask scheduler"):
        compute_maps([800.0], GRID, executor="dask", scheduler="tcp://127.0.0.1:9",
                      use_cache=False)


def test_concurrent_writers_of_one_entry_leave_it_whole(local_maps, tmp_path):
    one = local_maps.isel(energy=[0])
    path = tmp_path / "map-same.zarr"
    inputs = '{"any": "inputs"}'
    with ThreadPoolExecutor(4) as pool:
        list(pool.map(lambda _: maps_module._store(one, path, inputs), range(8)))
    loaded = maps_module._load_cached(path, inputs)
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


@contextlib.contextmanager
def _server(reply: bytes | None):
    """A TCP server on loopback that accepts and then stays silent (``reply=None``) or sends
    ``reply``: not a Dask scheduler. Closed afterwards."""
    listener = socket.create_server(("127.0.0.1", 0))
    stop = threading.Event()

    def serve():
        listener.settimeout(0.1)
        connections = []
        while not stop.is_set():
            try:
                connection, _ = listener.accept()
            except TimeoutError:
                continue
            connections.append(connection)
            if reply is not None:
                connection.sendall(reply)
        for connection in connections:
            connection.close()

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    try:
        yield f"tcp://127.0.0.1:{listener.getsockname()[1]}"
    finally:
        stop.set()
        thread.join()
        listener.close()


@pytest.mark.parametrize("reply, message", [
    (None, "did not complete a Dask handshake within 1 s"),
    (b"HTTP/1.1 400 Bad Request\r\n\r\n", "Dask handshake"),
    (struct.pack("<Q", 100), "did not complete a Dask handshake within 1 s"),  # then nothing
    (struct.pack("<Q", 24) + struct.pack("<Q", 99) + b"junk-bytes-junk!", "Dask handshake"),
])
def test_a_server_that_is_not_dask_is_a_clear_error_within_the_timeout(monkeypatch, reply,
                                                                       message):
    monkeypatch.setattr(maps_module, "SCHEDULER_TIMEOUT_S", 1)
    with _server(reply) as address:
        start = time.monotonic()
        with pytest.raises(ValueError, match=message):
            compute_maps([800.0], GRID, executor="dask", scheduler=address, use_cache=False)
        assert time.monotonic() - start < 5


def test_a_failed_connection_leaves_dask_configured_as_before(monkeypatch):
    """A client that failed to connect inside the bounded thread left dask's global scheduler
    set to 'dask.distributed' with no client: every later xarray/zarr load failed."""
    import dask

    monkeypatch.setattr(maps_module, "SCHEDULER_TIMEOUT_S", 1)
    before = dask.config.get("scheduler", None)
    for reply in (None, struct.pack("<Q", 24) + struct.pack("<Q", 99) + b"junk-bytes-junk!"):
        with _server(reply) as address, pytest.raises(ValueError):
            compute_maps([800.0], GRID, executor="dask", scheduler=address, use_cache=False)
    time.sleep(1.5)  # the abandoned connection ends with the server
    assert dask.config.get("scheduler", None) == before
    xr.Dataset({"a": ("x", [1.0])}).chunk().load()  # runs on the usual scheduler


def test_a_local_cluster_serves_its_dashboard_and_says_where(capsys):
    """The dashboard was turned off; it is on, on a free port, and its link is printed where
    a person watches."""
    import urllib.request

    from slipgait.maps import dask_client

    with dask_client(None, progress=True) as client:
        link = client.dashboard_link
        with urllib.request.urlopen(link, timeout=30) as page:
            assert page.status == 200
    assert f"Dask dashboard: {link}" in capsys.readouterr().err
    with dask_client(None, progress=False):
        pass
    assert "dashboard" not in capsys.readouterr().err

import errno
import os
import shutil
import signal
import socket
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import slipgait as sg
from slipgait import Outcome, SLIPParams
from slipgait import maps as maps_module
from slipgait.maps import Grid, compute_maps, outcome_fractions, parse_energies

TINY = Grid(n_r=9, n_vy=9, alpha_min=60.0, alpha_max=90.0, alpha_step=2.0)


@pytest.fixture
def counted(monkeypatch):
    """Count the energies actually computed (not loaded from the cache)."""
    calls = []
    original = maps_module.compute_block

    def spy(E, rows, *args, **kwargs):
        if rows[0] == 0:
            calls.append(E)
        return original(E, rows, *args, **kwargs)

    monkeypatch.setattr(maps_module, "compute_block", spy)
    return calls


def test_dataset_layout_and_values_equal_step_batch(tmp_path):
    ds = compute_maps([790.0, 850.0], TINY, cache_dir=tmp_path)
    assert dict(ds.sizes) == {"energy": 2, "r_index": 9, "vy_index": 9, "alpha": 16}
    assert ds["outcome"].dtype == np.int8
    assert ds.attrs["param_k"] == 20_000.0 and ds.attrs["grid_alpha_step"] == 2.0
    assert ds.attrs["param_touchdown_rule"] == "loading" and "slipgait_version" in ds.attrs
    assert ds["r"].attrs["units"] == "m" and ds["alpha"].attrs["units"] == "deg"
    meanings = ds["outcome"].attrs["flag_meanings"].split()  # CF flags decode the codes
    assert dict(zip(meanings, ds["outcome"].attrs["flag_values"]))["grounded_run"] == 2
    rng = np.random.default_rng(0)
    for _ in range(25):
        e, i, j, a = (int(rng.integers(n)) for n in (2, 9, 9, 16))
        point = ds.isel(energy=e, r_index=i, vy_index=j, alpha=a)
        code, r1, vy1 = sg.step_batch(float(point.energy), float(point.r), float(point.vy),
                                      float(point.alpha))
        assert int(point.outcome) == int(code)
        np.testing.assert_array_equal([float(point.r_next), float(point.vy_next)], [r1, vy1])


def test_axes_follow_the_feasible_region_of_each_energy(tmp_path):
    ds = compute_maps([780.0, 900.0], TINY, cache_dir=tmp_path)
    r = ds["r"].values
    assert r[0, 0] > r[1, 0] and ds["vy"].values[0, -1] < ds["vy"].values[1, -1]
    corner = ds["outcome"].isel(r_index=0, vy_index=0)
    assert np.all(corner == Outcome.INFEASIBLE)  # corners of the box lie outside S
    centre = ds["outcome"].isel(r_index=4, vy_index=4)
    assert np.all(centre != Outcome.INFEASIBLE)


def test_cache_hit_loads_identical_data(tmp_path, counted):
    first = compute_maps([800.0], TINY, cache_dir=tmp_path)
    second = compute_maps([800.0], TINY, cache_dir=tmp_path)
    assert counted == [800.0]
    xr.testing.assert_identical(first, second)


@pytest.mark.parametrize("change", [
    dict(params=SLIPParams(k=21_000.0)),
    dict(params=SLIPParams(touchdown_rule="falling")),
    dict(options=sg.SolverOptions(rtol=1e-9)),
    dict(grid=Grid(n_r=9, n_vy=9, alpha_min=60.0, alpha_max=90.0, alpha_step=3.0)),
])
def test_any_changed_input_misses_the_cache(tmp_path, counted, change):
    compute_maps([800.0], TINY, cache_dir=tmp_path)
    kwargs = dict(grid=TINY) | change
    ds = compute_maps([800.0], cache_dir=tmp_path, **kwargs)
    assert counted == [800.0, 800.0]
    assert ds.attrs["grid_alpha_step"] == kwargs["grid"].alpha_step


def test_an_edited_kernel_misses_the_cache(tmp_path, counted, monkeypatch):
    """The package version stays the same while a kernel is edited (during development): the
    map of the old kernel must not be served for the new one."""
    compute_maps([800.0], TINY, cache_dir=tmp_path)
    monkeypatch.setattr(maps_module, "CODE_DIGEST", "0" * 64)
    ds = compute_maps([800.0], TINY, cache_dir=tmp_path)
    assert counted == [800.0, 800.0]
    assert ds.attrs["slipgait_code_sha256"] == "0" * 64


def test_the_code_digest_follows_every_kernel_source(tmp_path):
    from slipgait.kernels import SOURCES_DIGEST, sources_digest
    copy = tmp_path / "kernels"
    shutil.copytree(Path(sg.kernels.__file__).parent, copy,
                    ignore=shutil.ignore_patterns("__pycache__"))
    assert sources_digest(copy) == SOURCES_DIGEST
    integrator = copy / "integrator.py"
    integrator.write_text(integrator.read_text().replace("COINCIDENCE_S = 1e-9",
                                                         "COINCIDENCE_S = 2e-9"))
    assert sources_digest(copy) != SOURCES_DIGEST


def test_environment_variable_sets_the_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("SLIPGAIT_CACHE_DIR", str(tmp_path / "env"))
    compute_maps([800.0], TINY)
    assert list((tmp_path / "env").glob("map-*.zarr"))


def test_interrupted_run_resumes_from_finished_energies(tmp_path, monkeypatch):
    original = maps_module.compute_block
    computed = []

    def interrupt_within_second(E, rows, *args, **kwargs):
        if E == 810.0 and rows[0] > 0:  # half-way through the second energy
            raise KeyboardInterrupt
        return original(E, rows, *args, **kwargs)

    monkeypatch.setattr(maps_module, "compute_block", interrupt_within_second)
    with pytest.raises(KeyboardInterrupt):
        compute_maps([800.0, 810.0], TINY, cache_dir=tmp_path)
    assert len(list(Path(tmp_path).glob("map-*.zarr"))) == 1
    monkeypatch.setattr(maps_module, "compute_block",
                        lambda E, rows, *a, **k: computed.append(E) or original(E, rows, *a, **k))
    ds = compute_maps([800.0, 810.0], TINY, cache_dir=tmp_path)
    assert set(computed) == {810.0}
    assert list(ds.energy.values) == [800.0, 810.0]


def test_damaged_entry_is_recomputed_with_a_warning(tmp_path, counted):
    clean = compute_maps([800.0], TINY, cache_dir=tmp_path)
    store = next(Path(tmp_path).glob("map-*.zarr"))
    chunk = next(p for p in (store / "r_next").iterdir() if not p.name.startswith("."))
    chunk.write_bytes(os.urandom(chunk.stat().st_size))
    with pytest.warns(RuntimeWarning, match="Damaged cache entry"):
        again = compute_maps([800.0], TINY, cache_dir=tmp_path)
    assert counted == [800.0, 800.0]
    xr.testing.assert_identical(clean, again)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        compute_maps([800.0], TINY, cache_dir=tmp_path)  # repaired: no warning now


def test_stored_maps_open_with_plain_xarray(tmp_path):
    ds = compute_maps([800.0], TINY, cache_dir=tmp_path / "cache")
    ds.to_zarr(tmp_path / "maps.zarr", mode="w", zarr_format=2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        reopened = xr.open_dataset(tmp_path / "maps.zarr", engine="zarr")
    xr.testing.assert_identical(ds, reopened.load())


def test_outcome_fractions_sum_to_one(tmp_path):
    table = outcome_fractions(compute_maps([800.0], TINY, cache_dir=tmp_path))
    gait_columns = [c for c in table.columns if c not in ("energy", "feasible_points")]
    assert table[gait_columns].sum(axis=1).iloc[0] == pytest.approx(1.0)


def test_presets_and_validation():
    assert (Grid.paper().n_r, Grid.paper().alpha.size) == (121, 451)
    assert (Grid.quick().n_r, Grid.quick().alpha.size) == (31, 91)
    with pytest.raises(ValueError, match="`n_r` must be an integer"):
        Grid(n_r=1)
    with pytest.raises(ValueError, match="`alpha_max`"):
        Grid(alpha_min=80.0, alpha_max=70.0)
    np.testing.assert_array_equal(parse_energies("780:800:10"), [780.0, 790.0, 800.0])
    np.testing.assert_array_equal(parse_energies("780, 800"), [780.0, 800.0])
    with pytest.raises(ValueError, match="`energies` must be"):
        parse_energies("780:x")
    with pytest.raises(ValueError, match="`E` must be a finite energy"):
        compute_maps([500.0], TINY)


def test_an_energy_given_twice_is_refused():
    with pytest.raises(ValueError, match="lists 840 J more than once"):
        compute_maps([840.0, 840.0], TINY)
    with pytest.raises(ValueError, match="more than once"):
        parse_energies("840,850,840")


def test_ranges_too_long_or_with_empty_items_are_refused():
    with pytest.raises(ValueError, match="giving 1 to 10000 values.*120001 values"):
        parse_energies("780:900:1e-3")
    with pytest.raises(ValueError, match="comma-separated numbers"):
        parse_energies("780,,800")
    with pytest.raises(TypeError, match="`energies` must be a real number"):
        compute_maps(["780"], TINY)


def test_an_output_larger_than_memory_is_refused_before_allocating():
    huge = Grid(n_r=2001, n_vy=2001, alpha_step=0.01)
    with pytest.raises(ValueError, match="more than half of this machine's .* memory"):
        compute_maps([800.0], huge)


def test_angle_axis_must_end_on_alpha_max():
    with pytest.raises(ValueError, match="not a whole number of `alpha_step`"):
        Grid(alpha_min=45.0, alpha_max=46.0, alpha_step=0.6)
    assert Grid(alpha_min=45.0, alpha_max=46.2, alpha_step=0.6).alpha[-1] == 46.2


def test_wrong_types_are_named():
    with pytest.raises(TypeError, match="`grid` must be a Grid"):
        compute_maps([800.0], "quick")
    with pytest.raises(TypeError, match="`params` must be a SLIPParams"):
        compute_maps([800.0], TINY, params="paper")


def _swap_in_other_energy(store, tmp_path):
    """Put the entry of another energy under this entry's key."""
    other = compute_maps([810.0], TINY, cache_dir=tmp_path / "other")
    other_store = next((tmp_path / "other").glob("map-*.zarr"))
    shutil.rmtree(store)
    shutil.copytree(other_store, store)
    return other


def _flip_r_bytes(store, tmp_path):
    chunk = store / "r" / "0.0"
    data = bytearray(chunk.read_bytes())
    data[-1] ^= 0xFF
    chunk.write_bytes(bytes(data))


@pytest.mark.parametrize("damage", [
    lambda store, tmp_path: (store / "r" / "0.0").unlink(),
    _flip_r_bytes,
    lambda store, tmp_path: (store / "vy" / "0.0").write_bytes(
        (store / "r" / "0.0").read_bytes()),
    lambda store, tmp_path: (store / ".zmetadata").unlink(),
    _swap_in_other_energy,
], ids=["r chunk deleted", "r bytes flipped", "vy replaced by r", "metadata deleted",
        "another energy's entry"])
def test_every_damage_to_an_entry_is_noticed(tmp_path, damage):
    clean = compute_maps([800.0], TINY, cache_dir=tmp_path / "cache")
    store = next((tmp_path / "cache").glob("map-*.zarr"))
    damage(store, tmp_path)
    with pytest.warns(RuntimeWarning, match="Damaged cache entry"):
        again = compute_maps([800.0], TINY, cache_dir=tmp_path / "cache")
    xr.testing.assert_identical(clean, again)


def test_stale_temporaries_are_removed_and_live_ones_kept(tmp_path):
    host, key = socket.gethostname(), "0123456789abcdef01234567"
    dead = tmp_path / f"map-{key}.zarr.tmp-{host}-{2**22 + 1}-abcd1234"  # above Linux's pids
    live = tmp_path / f"map-{key}.zarr.tmp-{host}-{os.getpid()}-abcd1235"
    foreign_old = tmp_path / f"map-{key}.zarr.tmp-elsewhere-1-abcd1236"
    for folder in (dead, live, foreign_old):
        folder.mkdir()
        (folder / maps_module.TEMPORARY_MARKER).write_text("")
    os.utime(foreign_old, (0, 0))
    compute_maps([800.0], TINY, cache_dir=tmp_path)
    assert not dead.exists() and not foreign_old.exists() and live.exists()


def test_a_users_folder_named_like_a_temporary_is_never_removed(tmp_path):
    """Only this package's temporaries (exact name pattern and marker file) are removed."""
    host, key = socket.gethostname(), "0123456789abcdef01234567"
    kept = [tmp_path / "map-notes.zarr.tmp-backup",
            tmp_path / f"map-{key}.zarr.tmp-{host}-{2**22 + 1}-abcd1234"]  # no marker file
    for folder in kept:
        folder.mkdir()
        (folder / "notes.txt").write_text("mine")
        os.utime(folder, (0, 0))
    compute_maps([800.0], TINY, cache_dir=tmp_path)
    assert all((folder / "notes.txt").read_text() == "mine" for folder in kept)


@pytest.mark.parametrize("unwritable", ["read-only folder", "file in place of the folder"])
def test_unwritable_cache_degrades_to_computing_with_one_warning(tmp_path, unwritable):
    cache = tmp_path / "cache"
    if unwritable == "read-only folder":
        if os.geteuid() == 0:
            pytest.skip("root writes into read-only folders")
        cache.mkdir(mode=0o555)
    else:
        cache.write_text("not a folder")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ds = compute_maps([800.0, 810.0], TINY, cache_dir=cache)
    assert sum("Cannot write the map cache" in str(w.message) for w in caught) == 1
    assert ds.sizes["energy"] == 2


def test_a_full_disk_degrades_to_computing_with_one_warning(tmp_path, monkeypatch):
    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(xr.Dataset, "to_zarr", full)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ds = compute_maps([800.0, 810.0], TINY, cache_dir=tmp_path)
    messages = [str(w.message) for w in caught if "Cannot write the map cache" in str(w.message)]
    assert len(messages) == 1 and "No space left on device" in messages[0]
    assert ds.sizes["energy"] == 2 and list(tmp_path.iterdir()) == []


def test_write_maps_never_deletes_what_it_did_not_write(tmp_path):
    ds = compute_maps([800.0], TINY, cache_dir=tmp_path / "cache")
    user = tmp_path / "mine.zarr"
    user.mkdir()
    (user / "notes.txt").write_text("keep me")
    with pytest.raises(ValueError, match="is not a slipgait map store"):
        maps_module.write_maps(ds, user)
    assert (user / "notes.txt").read_text() == "keep me"
    with pytest.raises(ValueError, match="must end in .zarr"):
        maps_module.write_maps(ds, tmp_path / "cache")
    cache_as_store = tmp_path / "cache.zarr"
    shutil.copytree(tmp_path / "cache", cache_as_store)
    with pytest.raises(ValueError, match="is not a slipgait map store"):
        maps_module.write_maps(ds, cache_as_store)
    ours = maps_module.write_maps(ds, tmp_path / "maps.zarr")
    maps_module.write_maps(ds, ours)  # our own store is replaced
    xr.testing.assert_identical(xr.open_zarr(ours).load(), ds)
    (ours / "notes.txt").write_text("added by the user")
    with pytest.raises(ValueError, match="holds other files"):
        maps_module.write_maps(ds, ours)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cache", "cache.zarr", "maps.zarr",
                                                          "mine.zarr"]


KILLED_BETWEEN_RENAMES = """
import os, signal, sys
import xarray as xr
import slipgait.maps as maps

real = os.replace

def replace(source, target):
    if str(source).endswith("new.zarr"):  # the old store is aside, the new one not yet in
        os.kill(os.getpid(), signal.SIGKILL)
    real(source, target)

maps.os.replace = replace
maps.write_maps(xr.open_zarr(sys.argv[1]).load(), sys.argv[1])
"""


def test_a_store_write_killed_between_its_renames_is_recovered(tmp_path):
    """SIGKILL during ``maps --out`` over an earlier store lost that store (1 of 3 runs): the
    next write puts it back from the killed writer's folder, then writes; a user's folder named
    like a temporary is never touched."""
    import subprocess
    import sys

    ds = compute_maps([800.0], TINY, cache_dir=tmp_path / "cache")
    store = maps_module.write_maps(ds, tmp_path / "maps.zarr")
    script = tmp_path / "killed.py"
    script.write_text(KILLED_BETWEEN_RENAMES)
    mine = tmp_path / "maps.zarr.tmp-mine"
    mine.mkdir()
    for _ in range(3):
        killed = subprocess.run([sys.executable, str(script), str(store)], timeout=120)
        assert killed.returncode == -signal.SIGKILL and not store.exists()
        assert maps_module.recover_store(store) == store
        xr.testing.assert_identical(xr.open_zarr(store).load(), ds)
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "cache", "killed.py", "maps.zarr", "maps.zarr.tmp-mine"]
    subprocess.run([sys.executable, str(script), str(store)], timeout=120)
    maps_module.write_maps(ds, store)  # recovers first, then replaces
    xr.testing.assert_identical(xr.open_zarr(store).load(), ds)
    assert mine.is_dir() and len(list(tmp_path.glob("maps.zarr.tmp-*"))) == 1


def test_the_progress_of_a_map_counts_every_row(tmp_path, capsys):
    """Every r row of every energy is counted once, also those of an energy's last block
    (9 rows = blocks of 8 and 1 here; it was left out, so a finished map said "312/403")."""
    compute_maps("800,820", TINY, cache_dir=tmp_path, progress=True)
    assert capsys.readouterr().err.splitlines()[-1].startswith("return maps: 18/18 completed")


def test_a_bad_thread_count_is_refused_when_every_map_is_cached(tmp_path):
    compute_maps([800.0], TINY, cache_dir=tmp_path)
    for threads in (0, 10**6, 1.5):
        with pytest.raises(ValueError, match="`threads` must be an integer"):
            compute_maps([800.0], TINY, cache_dir=tmp_path, threads=threads)


def _older_release_entry(entry: str, folder, version: str):
    """A copy of the cache entry ``entry`` as slipgait ``version`` would have written it: its
    inputs say that version, and its name is their key."""
    import hashlib
    import json

    import zarr

    inputs = json.dumps({**json.loads(zarr.open_group(entry, mode="r").attrs["inputs"]),
                         "version": version}, sort_keys=True)
    old = folder / f"map-{hashlib.sha256(inputs.encode()).hexdigest()[:24]}.zarr"
    shutil.copytree(entry, old)
    zarr.open_group(str(old), mode="r+").attrs["inputs"] = inputs
    zarr.consolidate_metadata(str(old))
    return old


def test_the_cache_lists_its_maps_and_clears_only_what_is_asked(tmp_path):
    from slipgait.maps import cache_entries, clear_cache

    compute_maps([840.0, 850.0], TINY, cache_dir=tmp_path)
    entries = cache_entries(tmp_path)
    assert sorted(entries.energy) == [840.0, 850.0] and entries.current.all()
    assert entries.cache_entry.all() and (entries.note == "").all()
    assert (entries.megabytes > 0).all() and set(entries.grid) == {
        f"{TINY.n_r} × {TINY.n_vy}, α {TINY.alpha_min:g}–{TINY.alpha_max:g}° every "
        f"{TINY.alpha_step:g}°, scanned by {TINY.angle_stride}"}
    old = _older_release_entry(entries.path[0], tmp_path, "0.0.1")
    (tmp_path / "notes.txt").write_text("mine")
    (tmp_path / "map-notes").mkdir()  # not an entry's name
    listed = cache_entries(tmp_path)
    assert len(listed) == 3 and listed.set_index("path").current[str(old)] == False  # noqa: E712
    assert clear_cache(tmp_path, version="0.0.2").removed == [] and old.exists()
    assert clear_cache(tmp_path, version="0.0.1").removed == [old] and not old.exists()
    old = _older_release_entry(entries.path[0], tmp_path, "0.0.1")
    assert clear_cache(tmp_path, stale_only=True).removed == [old] and not old.exists()
    assert clear_cache(tmp_path, older_than_days=1.0).removed == []  # all written just now
    cleared = clear_cache(tmp_path)
    assert len(cleared.removed) == 2 and cleared.left == {} and cache_entries(tmp_path).empty
    assert cleared.megabytes == pytest.approx(entries.megabytes.sum())
    assert (tmp_path / "notes.txt").read_text() == "mine" and (tmp_path / "map-notes").is_dir()
    with pytest.raises(ValueError, match="older_than_days"):
        clear_cache(tmp_path, older_than_days=-1.0)
    assert compute_maps([840.0], TINY, cache_dir=tmp_path).sizes["energy"] == 1  # recomputed


def test_cache_clear_removes_only_what_the_cache_wrote(tmp_path):
    """``cache clear`` deleted a user's ``map-notes.zarr`` and a store written into the cache
    folder with ``maps --out``; an entry whose attributes were edited crashed the listing."""
    import json

    from slipgait.maps import cache_entries, clear_cache, write_maps

    ds = compute_maps([840.0], TINY, cache_dir=tmp_path)
    entry = Path(cache_entries(tmp_path).path[0])
    notes = tmp_path / "map-notes.zarr"
    notes.mkdir()
    (notes / "mine.txt").write_text("mine")
    write_maps(ds, tmp_path / "map-mine.zarr")  # a user's store beside the entries
    copied = tmp_path / ("map-" + "0" * 24 + ".zarr")  # an entry under another key
    shutil.copytree(entry, copied)
    edited = tmp_path / ("map-" + "1" * 24 + ".zarr")  # attributes a hand edited
    shutil.copytree(entry, edited)
    attrs = json.loads((edited / ".zattrs").read_text())
    (edited / ".zattrs").write_text(json.dumps({**attrs, "inputs": ["a", "list"]}))
    other_format = tmp_path / ("map-" + "2" * 24 + ".zarr")  # zarr format 3: no .zattrs
    stored = xr.open_zarr(entry).load()
    for variable in stored.variables.values():
        variable.encoding = {}  # format 2's compressors do not go into format 3
    stored.to_zarr(other_format, zarr_format=3, consolidated=False)
    listed = cache_entries(tmp_path).set_index("path")
    assert len(listed) == 6 and listed.cache_entry.sum() == 1  # listed, never a crash
    assert "unreadable" in listed.note[str(other_format)]
    assert "do not match its name" in listed.note[str(copied)]
    assert "no stored inputs" in listed.note[str(edited)]
    cleared = clear_cache(tmp_path)
    assert cleared.removed == [entry] and not entry.exists()
    assert set(cleared.left) == {notes, tmp_path / "map-mine.zarr", copied, edited,
                                 other_format}
    assert (notes / "mine.txt").read_text() == "mine" and copied.is_dir() and edited.is_dir()
    assert xr.open_zarr(tmp_path / "map-mine.zarr").sizes["energy"] == 1


def test_cache_clear_in_a_read_only_folder_removes_nothing_and_says_so(tmp_path, monkeypatch):
    """``cache clear --yes`` on a read-only cache folder said 'removed 1 map(s)', exit 0 (and
    emptied the entry, whose own folder was writable). Root writes into a read-only folder, so
    there the kernel's refusal to rename is stood in for."""
    from typer.testing import CliRunner

    from slipgait.cli import app
    from slipgait.maps import cache_entries

    compute_maps([840.0], TINY, cache_dir=tmp_path)
    entry = Path(cache_entries(tmp_path).path[0])
    files = sorted(p.relative_to(entry) for p in entry.rglob("*"))
    if os.geteuid() == 0:
        def refuse(source, target):
            raise PermissionError(errno.EACCES, "Permission denied", str(source))
        monkeypatch.setattr(maps_module.os, "rename", refuse)
    tmp_path.chmod(0o555)
    try:
        result = CliRunner().invoke(app, ["cache", "clear", "--yes", "--cache-dir", str(tmp_path)])
    finally:
        tmp_path.chmod(0o755)
    assert result.exit_code == 1, result.output
    assert "removed 0 map(s)" in result.output and "could not be removed" in result.output
    assert sorted(p.relative_to(entry) for p in entry.rglob("*")) == files  # untouched
    assert "Traceback" not in result.output


def test_a_finer_grid_has_factor_times_the_intervals_on_every_axis():
    finer = Grid.paper().finer(1.5)
    assert (finer.n_r, finer.n_vy) == (181, 181)
    assert finer.alpha.size == 676 and finer.alpha[0] == 45.0 and finer.alpha[-1] == 90.0
    assert finer.delta_alpha_floor < 0.25  # it resolves every Δα of the paper
    quick = Grid.quick().finer(2)
    assert (quick.n_r, quick.alpha_step) == (61, 0.25)
    with pytest.raises(ValueError, match="factor"):
        Grid.paper().finer(1.0)

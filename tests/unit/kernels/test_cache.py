"""The kernels' numba cache is dropped when any kernel source changes."""

import shutil

from slipgait import kernels


def _copy_kernels(tmp_path):
    folder = tmp_path / "kernels"
    shutil.copytree(kernels._HERE, folder, ignore=shutil.ignore_patterns("__pycache__"))
    (folder / "__pycache__").mkdir()
    return folder


def test_cache_files_survive_while_sources_are_unchanged(tmp_path):
    folder = _copy_kernels(tmp_path)
    kernels._drop_stale_cache(folder)  # first import: stamp written
    cached = folder / "__pycache__" / "stepmap.step_map-1.py311.nbi"
    cached.write_bytes(b"x")
    assert kernels._drop_stale_cache(folder) is False
    assert cached.exists()


def test_editing_one_kernel_drops_every_cached_function(tmp_path):
    folder = _copy_kernels(tmp_path)
    kernels._drop_stale_cache(folder)
    cached = [folder / "__pycache__" / name
              for name in ("stepmap.step_map-1.py311.nbi", "stepmap.step_map-1.py311.1.nbc")]
    for path in cached:
        path.write_bytes(b"x")
    keep = folder / "__pycache__" / "stepmap.cpython-311.pyc"
    keep.write_bytes(b"x")
    integrator = folder / "integrator.py"
    integrator.write_text(integrator.read_text() + "\n# edited\n")
    assert kernels._drop_stale_cache(folder) is True
    assert not any(path.exists() for path in cached)
    assert keep.exists()

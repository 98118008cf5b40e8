"""Compiled (numba) kernels: equations of motion, integrator, event location, step map.

Plain functions of floats and float64 arrays in SI units and radians; no xarray, files or
exceptions for physics. Set ``NUMBA_DISABLE_JIT=1`` to run them as plain Python for debugging.

numba's on-disk cache checks only the file that defines a function, so a function of
``stepmap.py`` cached before an edit of ``integrator.py`` would keep running the old
integrator. Importing this package therefore drops the cached machine code in its
``__pycache__`` whenever any kernel source differs from the one it was compiled from
(``_drop_stale_cache``). A cache placed elsewhere with ``NUMBA_CACHE_DIR`` is not checked.
"""

import hashlib
from pathlib import Path

_HERE = Path(__file__).resolve().parent
_STAMP = "kernel-sources.sha256"


def sources_digest(folder: Path = _HERE) -> str:
    """SHA-256 (hex) of the names and bytes of the kernel sources ``folder/*.py``.

    It changes with any edit of a kernel: numba's cache is dropped on it here, and the map
    cache keys every map with it (``maps.map_key``), so that a map computed by an edited kernel
    is never served as one of the current kernel.
    """
    digest = hashlib.sha256()
    for source in sorted(folder.glob("*.py")):
        digest.update(source.name.encode() + b"\0" + source.read_bytes())
    return digest.hexdigest()


def _drop_stale_cache(folder: Path = _HERE, digest: str | None = None) -> bool:
    """Remove numba's cache files in ``folder/__pycache__`` if the kernel sources changed
    (``digest``: their ``sources_digest``, when already computed).

    Returns whether files were removed. An unwritable cache folder is left as it is (numba then
    does not cache either).
    """
    digest = digest or sources_digest(folder)
    cache = folder / "__pycache__"
    stamp = cache / _STAMP
    try:
        if stamp.read_text() == digest:
            return False
    except OSError:
        pass
    try:
        cache.mkdir(exist_ok=True)
        stale = [*cache.glob("*.nbi"), *cache.glob("*.nbc")]
        for path in stale:
            path.unlink()
        stamp.write_text(digest)
    except OSError:
        return False
    return bool(stale)


SOURCES_DIGEST = sources_digest()
"""``sources_digest()`` of the kernels as imported."""

_drop_stale_cache(digest=SOURCES_DIGEST)

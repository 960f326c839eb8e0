"""numba's on-disk cache for the project's kernels, independent of where the checkout lies.

numba files the cache of a ``@njit(cache=True)`` function under a directory named by a
hash of the source file's absolute directory, so a clone of the repository elsewhere
(another path, another user's checkout, a CI work directory) misses a cache that holds
exactly its kernels and compiles them again (Model II 19-23 s CPU, Model I 10-19 s, the
2D kernels 9-12 s).  ``register()`` puts a locator first in numba's list that, for the
source files of this package only, names the directory by the file's path inside the
package and a hash of its contents instead: ``<cache root>/nlsph/ch2/schemes.py-<sha256[:16]>``.

The cache root is numba's own: ``NUMBA_CACHE_DIR`` when it is set, else the
``__pycache__`` beside the source file.  Two checkouts that share ``NUMBA_CACHE_DIR`` and
hold the same file share its compiled kernels; a different version of the file gets a
directory of its own, so checkouts at different commits do not overwrite each other's
cache.  numba still keys each entry on the function, its signature, the CPU name and
features and numba's version, and checks the source stamp (the same content hash) on
load: what is loaded is what this source compiles to on this CPU (tests/test_numbacache.py).

Each kernel module calls ``register()`` before its first ``@njit(cache=True)``: numba
chooses the locator when the decorator runs.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

PACKAGE_ROOT = Path(__file__).resolve().parents[2]      # src/nlsph


def _relative(py_file) -> str | None:
    """The path of ``py_file`` inside the package (``ch2/schemes.py``), or None outside it."""
    try:
        return Path(py_file).resolve().relative_to(PACKAGE_ROOT).as_posix()
    except (ValueError, OSError):
        return None


def _content_hash(py_file) -> str:
    with open(py_file, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:16]


_REGISTERED = False


def register() -> None:
    """Put the checkout-independent locator first in numba's list (once per process)."""
    global _REGISTERED
    if _REGISTERED:
        return
    from numba.core import caching, config

    class RepoRelativeCacheLocator(caching._SourceFileBackedLocatorMixin, caching._CacheLocator):
        """Cache directory from the file's path inside ``nlsph`` and its content hash."""

        def __init__(self, py_func, py_file):
            self._py_file = py_file
            self._lineno = py_func.__code__.co_firstlineno
            rel = _relative(py_file)
            sub = os.path.join("nlsph", *f"{rel}-{_content_hash(py_file)}".split("/"))
            root = config.CACHE_DIR or os.path.join(os.path.dirname(py_file), "__pycache__")
            self._cache_path = os.path.join(root, sub) if config.CACHE_DIR else os.path.join(
                root, "nlsph-" + os.path.basename(sub))

        def get_cache_path(self):
            return self._cache_path

        @classmethod
        def from_function(cls, py_func, py_file):
            if _relative(py_file) is None or not os.path.exists(py_file):
                return None
            return super().from_function(py_func, py_file)

    caching.CacheImpl._locator_classes.insert(0, RepoRelativeCacheLocator)
    _REGISTERED = True

"""One compile at a time of the same numba kernels, across the jobs of a run.

With an empty numba cache (a fresh clone, a new ``NUMBA_CACHE_DIR``) every job that
reaches a kernel compiles it, and jobs that start while another is still compiling the
same kernels compile them again side by side: in the quick run, ``model2_ac`` started
0.3 s before ``model2_fixed`` had written the Model II kernels to the cache and compiled
them a second time (2.9 s), and ``work_precision_ch4_2d`` compiled the 2D kernels
(4 s) while ``stress_boundary`` was compiling them.  A job that warms up a group of
kernels does it under this lock: the first compiles and writes the cache, the others
wait for it and then load the cache (0.2 s).  With a warm cache the lock is taken and
released at once.

The lock is an ``flock`` on ``<name>.lock`` in numba's cache directory (the package's
``__pycache__`` when ``NUMBA_CACHE_DIR`` is not set).  Where the file cannot be created
or the filesystem has no locks, the warm-up runs unlocked, as before: the lock only
saves time, the compiled code is the same either way.  ``warm_once`` runs a group's
warm-up under its lock once per process.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
from pathlib import Path

_WARMED: set[str] = set()      # the kernel groups this process has warmed up


def lock_path(name: str) -> Path:
    """The lock file of kernel group ``name``, beside numba's cache."""
    import numba

    root = numba.config.CACHE_DIR or Path(__file__).parent / "__pycache__"
    return Path(root) / f"{name}.lock"


@contextlib.contextmanager
def compile_lock(name: str):
    """Hold the exclusive lock of kernel group ``name`` for the body (a warm-up that
    compiles the group's kernels or loads them from the cache)."""
    path = lock_path(name)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError:
        fd = None
    if fd is not None:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
        except OSError:                    # e.g. ENOLCK: no locks on this filesystem
            pass
    try:
        yield
    finally:
        if fd is not None:
            os.close(fd)                   # releases the lock


def warm_once(name: str, warm_up) -> None:
    """Call ``warm_up()`` under the lock of kernel group ``name``, once per process.

    The group counts as warmed from the start of the call, so a warm-up that reaches
    its own caller again (the 2D one builds a ``Discretization``) does not recurse; a
    warm-up that fails is not retried (what it did not compile, the job compiles
    unlocked on first use)."""
    if name in _WARMED:
        return
    _WARMED.add(name)
    with compile_lock(name):
        warm_up()

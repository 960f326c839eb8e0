"""Wall-clock timing of a computation, for the work-precision experiments."""

from __future__ import annotations

import time
from typing import Any, Callable


def median_time(fn: Callable[[], Any], repeats: int = 3) -> tuple[float, float, Any]:
    """Median wall time of ``fn()`` over ``repeats`` calls.

    Parameters
    ----------
    fn : callable
        Called with no arguments; what it returns is passed through (from the last call).
    repeats : int
        Number of timed calls (at least 1; 3 or more for a median).

    Returns
    -------
    median_s : float
        Median of the wall times (``time.perf_counter``), seconds.
    spread_s : float
        max - min of the wall times, seconds (0 for one call).
    result
        The value of the last call.

    Notes
    -----
    Times include everything ``fn`` does; JIT compilation and caches are the caller's
    to warm up (call ``fn`` once before timing when the first call is special).

    Examples
    --------
    >>> t, spread, value = median_time(lambda: sum(range(1000)), repeats=3)
    >>> value
    499500
    """
    if int(repeats) != repeats or repeats < 1:
        raise ValueError(f"repeats must be a positive integer, got {repeats!r}")
    times = []
    result = None
    for _ in range(int(repeats)):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    times.sort()
    n = len(times)
    med = times[n // 2] if n % 2 else 0.5 * (times[n // 2 - 1] + times[n // 2])
    return med, times[-1] - times[0], result

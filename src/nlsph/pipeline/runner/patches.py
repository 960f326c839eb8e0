"""A workaround for Snakemake's scheduler re-evaluating itself ever more often during a run.

Snakemake 9.27.1's job scheduler ends every pass of its loop, when a job rate limiter
is set (always: ``--max-jobs-per-timespan`` defaults to 100/1s), by starting a timer
that wakes the loop again after the limiter's timespan (``_schedule_reevalutation``).
A pass woken by that timer starts the next timer, and so does every pass woken by a
job that finished. So each finished job leaves one more timer chain behind, and by the
end of a run of ~130 jobs the loop runs ~100 times a second, each time ranking the
ready jobs and stat-ing their inputs (upstream: snakemake/snakemake pull request 3744,
open). On the whole DAG that cost the Snakemake process 15 s of CPU with the greedy
scheduler, taken from the jobs on 2 cores (docs/notes/speed.md, section 10).

:func:`limit_reevaluation_timers` keeps at most one such timer pending. The limiter's
own logic is untouched: a pass that wants a re-evaluation while one is pending gets it
from the pending timer, which fires within the same timespan and re-checks the window.
The timer is a daemon thread, so that Snakemake's exit does not wait for it.
"""

from __future__ import annotations

import sys
import threading

#: the Snakemake whose private ``JobScheduler._schedule_reevalutation`` this patch was
#: written and measured against (pyproject.toml pins it; tests/test_jobserver.py checks it)
TESTED_SNAKEMAKE = "9.27.1"


def snakemake_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("snakemake")
    except PackageNotFoundError:
        return "unknown"


def limit_reevaluation_timers(scheduler_cls=None, installed: str | None = None) -> bool:
    """Replace ``scheduler_cls._schedule_reevalutation`` by one that keeps at most one
    timer pending per scheduler; False (nothing changed, with a warning) on a Snakemake
    other than :data:`TESTED_SNAKEMAKE` (``installed``: its version, default the
    installed one), whose private method may do something else, or where the class has
    no such method."""
    installed = snakemake_version() if installed is None else installed
    if installed != TESTED_SNAKEMAKE:
        print(f"nlsph: warning: Snakemake {installed} is not the tested {TESTED_SNAKEMAKE}: the "
              "scheduler patch (nlsph.pipeline.runner.patches) is skipped; runs are correct, "
              "the scheduler may only cost more CPU", file=sys.stderr, flush=True)
        return False
    if scheduler_cls is None:
        from snakemake.scheduling.job_scheduler import JobScheduler as scheduler_cls
    if not hasattr(scheduler_cls, "_schedule_reevalutation"):
        return False
    if getattr(scheduler_cls._schedule_reevalutation, "_nlsph_single_timer", False):
        return True

    def _schedule_reevalutation(self, delay) -> None:
        lock = self.__dict__.setdefault("_nlsph_reevaluation_pending", threading.Lock())
        if not lock.acquire(blocking=False):
            return                      # a re-evaluation is already due within the timespan

        def fire():
            lock.release()
            self._open_jobs.release()

        timer = threading.Timer(delay, fire)
        timer.daemon = True
        timer.start()

    _schedule_reevalutation._nlsph_single_timer = True
    scheduler_cls._schedule_reevalutation = _schedule_reevalutation
    return True


class _MissingMetadata:
    """A logging filter for Snakemake's messages about its run records (.snakemake/metadata),
    which an archive on a fresh clone does not have (see quiet_missing_metadata)."""

    PREFIX = "Missing metadata for file"
    DRY_RUN = "jobs have missing provenance/metadata"

    def __init__(self):
        self.dropped = 0

    def filter(self, record) -> bool:
        msg = str(record.getMessage())
        if self.DRY_RUN in msg:
            n = msg.split(" ", 1)[0]
            record.msg = (f"{n} jobs have no Snakemake run records (.snakemake/metadata); this pipeline "
                          "decides freshness from its stamps (results/stamps), so none are needed.")
            record.args = ()
            return True
        if not msg.startswith(self.PREFIX):
            return True
        self.dropped += 1
        if self.dropped == 1:
            record.msg = ("The report shows no job run times: Snakemake's run records "
                          "(.snakemake/metadata) are not part of the archive.")
            record.args = ()
            return True
        return False


def quiet_missing_metadata():
    """Replace Snakemake's messages about missing run records by one line each: the
    report's "Missing metadata for file ..." warning (one per output file of an archive
    whose run records stayed on another machine) and a dry run's list of ~140 rules "with
    missing metadata", which this pipeline does not use (freshness comes from the stamps).
    Returns the filter."""
    import logging

    f = _MissingMetadata()
    logging.getLogger("snakemake.logging").addFilter(f)
    return f

"""nlsph.pipeline.runner.patches: at most one pending re-evaluation timer in Snakemake's scheduler."""

import threading
import time

from nlsph.pipeline.runner.patches import limit_reevaluation_timers


def _scheduler_class():
    """A stand-in with Snakemake 9.27.1's method body: one new timer per call."""

    class Scheduler:
        def __init__(self):
            self._open_jobs = threading.Semaphore(0)

        def _schedule_reevalutation(self, delay):
            threading.Timer(delay, lambda: self._open_jobs.release()).start()

    return Scheduler


def _wakeups(s, wait=0.3):
    time.sleep(wait)
    n = 0
    while s._open_jobs.acquire(blocking=False):
        n += 1
    return n


def test_unpatched_scheduler_wakes_once_per_request():
    s = _scheduler_class()()
    for _ in range(5):
        s._schedule_reevalutation(0.05)
    assert _wakeups(s) == 5          # what the workaround removes: timers pile up


def test_patched_scheduler_keeps_one_timer_and_still_wakes():
    cls = _scheduler_class()
    assert limit_reevaluation_timers(cls)
    assert limit_reevaluation_timers(cls)        # idempotent
    s = cls()
    for _ in range(5):
        s._schedule_reevalutation(0.05)
    assert _wakeups(s) == 1
    s._schedule_reevalutation(0.05)              # after it fired, a new request gets a timer
    assert _wakeups(s) == 1
    t = cls()                                    # per scheduler, not per class
    s._schedule_reevalutation(0.05)
    t._schedule_reevalutation(0.05)
    assert _wakeups(s) == 1 and _wakeups(t, 0.0) == 1


def test_patched_timers_do_not_hold_up_exit():
    cls = _scheduler_class()
    limit_reevaluation_timers(cls)
    s = cls()
    before = set(threading.enumerate())
    s._schedule_reevalutation(60)
    pending = [t for t in set(threading.enumerate()) - before if isinstance(t, threading.Timer)]
    assert len(pending) == 1 and pending[0].daemon
    for t in pending:
        t.cancel()


def test_pinned_snakemake_has_the_method_and_others_are_left_alone():
    from snakemake.scheduling.job_scheduler import JobScheduler

    assert hasattr(JobScheduler, "_schedule_reevalutation")     # the pinned 9.27.1
    assert not limit_reevaluation_timers(type("Other", (), {}))

"""The one entry point behind every pipeline job: ``python -m nlsph.pipeline.jobs '<job spec JSON>'``.

The spec (built by :func:`nlsph.pipeline.registry.plan`) names the role and what to call:

``run``     ``module.run(cfg[, inputs])`` -> Dataset -> ``results/<dir>/<name>.nc``
``level``   ``module.run_level(level_cfg)`` -> one level's Dataset
``merge``   ``module.merge(cfg, level datasets)`` -> the experiment's Dataset
``table``   ``function(*datasets)`` -> DataFrame -> CSV and Markdown
``figure``  ``function(*datasets)`` -> Figure -> PDF and PNG
``summary`` ``function(input paths, output path, **cfg)`` (``cfg``: the summary's own config entry, if any)

Results are written atomically with provenance (:mod:`nlsph.pipeline.io`); last, the job
writes its stamp file (its stamp and the SHA-256 of each output), which is how a
later parse knows the outputs are what this code and config produce
(:mod:`nlsph.pipeline.freshness`).  Results and stamps hold nothing that differs between
two runs of the same code; what does is the job's timing file (``timing_file``,
``results/benchmarks/<rule>[/<level>].json`` beside Snakemake's benchmark file; its log is
in ``results/benchmarks/logs/``): ``created`` (the date of the run), the result's
``wall_time_s``, and where the job's time went (``timing``: ``startup_s`` from the
process' start to the first line of work, i.e. interpreter, imports and the job's own
module; ``inputs_s``; ``jit_s``, the module's ``warm_up(cfg)`` if it has one, which loads
its compiled kernels from numba's cache or compiles them; ``compute_s``; ``write_s``, and
the process' ``cpu_s`` and ``max_rss_mb``), which is how the per-job overhead is measured
(docs/performance.md, job times).  The result's ``wall_time_s`` is the computation alone:
``run``/``run_level`` after the warm-up, so that a job that compiled (an empty cache, or a
kernel edited since the cache was written) reports the same computation time as one that
loaded; a merge's is the sum of its levels' (read from their timing files).
"""

from __future__ import annotations

import importlib
import sys
import time

from nlsph.pipeline.runner.client import delegate, process_age

# json, logging and nlsph.pipeline.freshness are imported where they are used: a served job's
# process runs only main() up to the hand-over (nlsph.pipeline.runner.client), and only that counts


#: seconds between two progress lines of a running job (:class:`_Heartbeat`)
HEARTBEAT_S = 10.0


class _Clock:
    """Phases of a job: each :meth:`lap` books the time since the previous one;
    ``current`` names the phase under way (for :class:`_Heartbeat`)."""

    def __init__(self, startup_offset: float = 0.0):
        self.t = time.perf_counter()
        self.t0 = self.t
        self.phases = {"startup_s": startup_offset + process_age()}
        self.current = "start-up"

    def resources(self) -> dict:
        """CPU seconds and peak resident memory of this process (the job's own)."""
        import resource

        return {"cpu_s": time.process_time(),
                "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}

    def lap(self, phase: str, next_phase: str | None = None) -> None:
        now = time.perf_counter()
        self.phases[phase] = self.phases.get(phase, 0.0) + now - self.t
        self.t = now
        if next_phase is not None:
            self.current = next_phase


class _Heartbeat:
    """A daemon thread that logs, every ``period`` s, which phase a job is in and for
    how long, so that a long job's log shows it is alive (and where it is)."""

    def __init__(self, clock: _Clock, name: str, log, period: float = HEARTBEAT_S):
        import threading

        self.clock, self.name, self.log, self.period = clock, name, log, period
        self.done = threading.Event()
        self.thread = threading.Thread(target=self._run, name="nlsph-heartbeat", daemon=True)

    def _run(self) -> None:
        while not self.done.wait(self.period):
            c = self.clock
            self.log.info("job %s: %s, %.0f s in this phase, %.0f s since the job started",
                          self.name, c.current, time.perf_counter() - c.t, time.perf_counter() - c.t0)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.done.set()


def _seed_global_rngs(seed: int = 0) -> None:
    """Seed NumPy's and Python's global generators, identically for every job.

    The project's own randomness is seeded explicitly (``default_rng(seed)``), but
    library estimators draw from the global generator: scipy's ``onenormest`` (the 1D
    particle condition estimates) and pyamg's spectral-radius estimate (the 2D particle
    preconditioner). Unseeded, two runs of the same job differed (1D condition numbers
    by up to 25 %, 2D errors by 1e-10); seeded, a rerun is bit-identical.
    """
    import random

    import numpy as np

    random.seed(seed)
    np.random.seed(seed)


def _datasets(paths):
    return [importlib.import_module("nlsph.pipeline.io").open_result(p) for p in paths]


def resolve(function: str):
    """The callable named by ``"module:function"``."""
    mod, _, fn = function.partition(":")
    return getattr(importlib.import_module(mod), fn)


def execute(spec: dict, startup_offset: float = 0.0) -> None:
    """Run one job described by ``spec`` (see the module docstring); ``startup_offset``
    is start-up time spent before this process existed (a job server's client)."""
    import logging
    import os

    clock = _Clock(startup_offset)
    _seed_global_rngs()
    log = logging.getLogger("nlsph.pipeline.jobs")
    name = spec["rule"] + (f" [{spec['level']}]" if spec.get("level") else "")
    log.info("job %s (%s) start", name, spec["role"])
    period = float(os.environ.get("NLSPH_HEARTBEAT_S", HEARTBEAT_S))
    with _Heartbeat(clock, name, log, period):
        _execute(spec, clock, log)


def _execute(spec: dict, clock: _Clock, log) -> None:
    from nlsph.pipeline.freshness import write_stamp

    role, outs = spec["role"], spec["outputs"]
    io = importlib.import_module("nlsph.pipeline.io")
    created, wall = io.now_utc(), None
    if role in ("run", "level", "merge"):
        write_netcdf = io.write_netcdf
        health = importlib.import_module("nlsph.pipeline.health")
        mod = importlib.import_module(spec["module"])
        cfg = spec["cfg"]
        clock.lap("startup_s", "reading inputs")
        parts = _datasets(spec["inputs"]) if role == "merge" else None
        clock.lap("inputs_s", "loading or compiling kernels")
        warm_up = getattr(mod, "warm_up", None)
        if warm_up is not None and role != "merge":
            warm_up(cfg)                        # compiled kernels: loaded from numba's cache, or compiled
        clock.lap("jit_s", "computing")
        t0 = time.perf_counter()
        if role == "run":
            ds = mod.run(cfg, *([list(spec["inputs"])] if spec["inputs"] else []))
        elif role == "level":
            ds = mod.run_level(cfg)
        else:
            ds = mod.merge(cfg, parts)
        wall = time.perf_counter() - t0
        if role == "merge":                     # the experiment's time is that of its levels
            wall = sum(io.wall_time(p) for p in spec["inputs"])
        ds = health.check_finite(ds)
        clock.lap("compute_s", "writing")
        if ds.attrs.get("health_status", "ok") != "ok":
            log.warning("%s: %s", spec["rule"], ds.attrs["health_status"])
        ds.attrs["code_hash"] = spec["code"]
        ds.attrs["job_stamp"] = spec["stamp"]
        name = spec["experiment"] + (f"[{spec['level']}]" if role == "level" else "")
        write_netcdf(ds, outs["nc"], experiment=name, cfg=cfg)
    elif role == "table":
        write_table = importlib.import_module("nlsph.analysis.rates").write_table
        write_html = importlib.import_module("nlsph.publish.report").write_html
        function = resolve(spec["function"])
        clock.lap("startup_s", "reading inputs")
        inputs = _datasets(spec["inputs"])
        clock.lap("inputs_s", "computing")
        df = function(*inputs)
        clock.lap("compute_s", "writing")
        write_table(df, outs["csv"], outs["md"], title=spec["title"])
        write_html(df, outs["html"], spec["title"])
    elif role == "figure":
        plotting = importlib.import_module("nlsph.analysis.plotting")
        plotting.use_style()
        function = resolve(spec["function"])
        clock.lap("startup_s", "reading inputs")
        inputs = _datasets(spec["inputs"])
        clock.lap("inputs_s", "drawing")
        fig = function(*inputs)
        plotting.save(fig, outs["pdf"], outs["png"])     # drawing is the figure's work
        clock.lap("compute_s")
    elif role == "summary":
        function = resolve(spec["function"])
        clock.lap("startup_s", "computing")
        function(list(spec["inputs"]), outs["out"], **spec.get("cfg", {}))
        clock.lap("compute_s")
    else:
        raise ValueError(f"unknown job role {role!r}")
    clock.lap("write_s")
    timing = {k: round(v, 4) for k, v in (clock.phases | clock.resources()).items()}
    write_stamp(spec["stamp_file"], spec["stamp"], list(outs.values()))
    record = {"created": created, "timing": timing} | ({} if wall is None else {"wall_time_s": wall})
    io.write_timing(spec.get("timing_file") or _timing_file(spec), record)
    log.info("wrote %s", ", ".join(outs.values()))
    log.info("timing %s", " ".join(f"{k}={v:.3f}" for k, v in timing.items()))


def _timing_file(spec: dict) -> str:
    """The timing file of a spec without one: beside its stamp file, ``.timing.json``."""
    return spec["stamp_file"].removesuffix(".json") + ".timing.json"


def main(argv=None, startup_offset: float = 0.0) -> None:
    """Run the job ``argv[0]``: in a local run's job server if there is one
    (:mod:`nlsph.pipeline.runner.server`, same result, no start-up cost), else in this process."""
    if argv is None:
        argv = sys.argv[1:]
        code = delegate(sys.argv)
        if code is not None:
            sys.exit(code)
    import json
    import logging

    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(levelname)s %(message)s")
    execute(json.loads(argv[0]), startup_offset=startup_offset)


if __name__ == "__main__":
    try:
        main()
    except KeyboardInterrupt:           # Ctrl-C: one line in the job's log, no traceback
        print("nlsph.pipeline.jobs: interrupted", file=sys.stderr, flush=True)
        sys.exit(130)

"""The one entry point behind every pipeline job: ``python -m nlsph.jobs '<job spec JSON>'``.

The spec (built by :func:`nlsph.registry.plan`) names the role and what to call:

``run``     ``module.run(cfg[, inputs])`` -> Dataset -> ``results/<dir>/<name>.nc``
``level``   ``module.run_level(level_cfg)`` -> one level's Dataset
``merge``   ``module.merge(cfg, level datasets)`` -> the experiment's Dataset
``table``   ``function(*datasets)`` -> DataFrame -> CSV and Markdown
``figure``  ``function(*datasets)`` -> Figure -> PDF and PNG
``summary`` ``function(input paths, output path)``

Results are written atomically with provenance (:mod:`nlsph.io`); last, the job
writes its stamp file (its stamp and the SHA-256 of each output), which is how a
later parse knows the outputs are what this code and config produce
(:mod:`nlsph.freshness`).
"""

from __future__ import annotations

import importlib
import json
import logging
import sys
import time

from .freshness import write_stamp

# What each role imports besides the job's own module (by name, so that the code hash
# of a job covers exactly these: nlsph.registry adds them to every job of the role).
WRITERS = {"run": ["nlsph.io", "nlsph.health"], "level": ["nlsph.io", "nlsph.health"],
           "merge": ["nlsph.io", "nlsph.health"],
           "table": ["nlsph.io", "nlsph.rates", "nlsph.reporting"], "figure": ["nlsph.io", "nlsph.plotting"],
           "summary": []}


def _datasets(paths):
    return [importlib.import_module("nlsph.io").open_result(p) for p in paths]


def resolve(function: str):
    """The callable named by ``"module:function"``."""
    mod, _, fn = function.partition(":")
    return getattr(importlib.import_module(mod), fn)


def execute(spec: dict) -> None:
    """Run one job described by ``spec`` (see the module docstring)."""
    role, outs = spec["role"], spec["outputs"]
    log = logging.getLogger("nlsph.jobs")
    log.info("job %s (%s) start", spec["rule"] + (f" [{spec['level']}]" if spec.get("level") else ""), role)
    if role in ("run", "level", "merge"):
        write_netcdf = importlib.import_module("nlsph.io").write_netcdf
        mod = importlib.import_module(spec["module"])
        cfg = spec["cfg"]
        t0 = time.perf_counter()
        if role == "run":
            ds = mod.run(cfg, *([list(spec["inputs"])] if spec["inputs"] else []))
        elif role == "level":
            ds = mod.run_level(cfg)
        else:
            ds = mod.merge(cfg, _datasets(spec["inputs"]))
        wall = time.perf_counter() - t0
        if role == "merge":                     # the experiment's time is that of its levels
            wall = sum(float(p.attrs.get("wall_time_s", 0.0)) for p in _datasets(spec["inputs"]))
        ds = importlib.import_module("nlsph.health").check_finite(ds)
        if ds.attrs.get("health_status", "ok") != "ok":
            log.warning("%s: %s", spec["rule"], ds.attrs["health_status"])
        ds.attrs["code_hash"] = spec["code"]
        ds.attrs["job_stamp"] = spec["stamp"]
        name = spec["experiment"] + (f"[{spec['level']}]" if role == "level" else "")
        write_netcdf(ds, outs["nc"], experiment=name, cfg=cfg, wall_time=wall)
    elif role == "table":
        write_table = importlib.import_module("nlsph.rates").write_table
        df = resolve(spec["function"])(*_datasets(spec["inputs"]))
        write_table(df, outs["csv"], outs["md"], title=spec["title"])
        importlib.import_module("nlsph.reporting").write_html(df, outs["html"], spec["title"])
    elif role == "figure":
        plotting = importlib.import_module("nlsph.plotting")
        plotting.use_style()
        fig = resolve(spec["function"])(*_datasets(spec["inputs"]))
        plotting.save(fig, outs["pdf"], outs["png"])
    elif role == "summary":
        resolve(spec["function"])(list(spec["inputs"]), outs["out"])
    else:
        raise ValueError(f"unknown job role {role!r}")
    write_stamp(spec["stamp_file"], spec["stamp"], list(outs.values()))
    log.info("wrote %s", ", ".join(outs.values()))


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(levelname)s %(message)s")
    execute(json.loads(argv[0]))


if __name__ == "__main__":
    main()

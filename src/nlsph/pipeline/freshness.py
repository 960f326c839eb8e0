"""Content-based freshness: a job is up to date when its outputs are what its code and
config produce, whatever the files' modification times say.

Snakemake decides by modification times (and by metadata in ``.snakemake/``, which a
fresh clone does not have); git sets modification times in checkout order.  So at
parse time :func:`reconcile` compares, for each job, the stamp it expects (a hash of
its config, code hash and producers' stamps) with the stamp file the job wrote when
it ran (``results/stamps/<rule>[/<level>].json``: the stamp and the SHA-256 of each
output):

* they agree and every output's content matches: the outputs are set newer than all
  inputs, so Snakemake plans nothing for the job;
* otherwise (a changed config or code, a missing, truncated or foreign output, a job
  killed before its stamp): the outputs are dated to the epoch, older than any input,
  so Snakemake reruns the job and whatever reads its outputs.

Only modification times change; contents are never touched.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

from nlsph.pipeline.io import sha256


def write_stamp(stamp_file, stamp: str, outputs, timing: dict | None = None) -> None:
    """Record ``stamp`` and the outputs' SHA-256 (atomically, after the outputs), and
    the job's ``timing`` phases if given (informative: freshness never reads them)."""
    body = {"stamp": stamp, "outputs": {o: sha256(o) for o in outputs}}
    if timing is not None:
        body["timing"] = timing
    from nlsph.pipeline.io import atomic_write

    with atomic_write(stamp_file) as tmp:
        Path(tmp).write_text(json.dumps(body, indent=1, sort_keys=True) + "\n")


def is_fresh(job) -> bool:
    """Whether ``job``'s stamp file records its expected stamp and its outputs' contents."""
    try:
        rec = json.loads(Path(job.stamp_file).read_text())
    except (OSError, ValueError):
        return False
    if rec.get("stamp") != job.stamp:
        return False
    recorded = rec.get("outputs", {})
    for out in job.outputs.values():
        if out not in recorded or not os.path.isfile(out) or sha256(out) != recorded[out]:
            return False
    return True


def reconcile(jobs) -> dict[str, list[str]]:
    """Date each job's outputs by its freshness (see the module docstring).

    Returns {"fresh": [rules], "stale": [rules]} (level jobs as ``rule[level]``).
    """
    now = time.time()
    report = {"fresh": [], "stale": []}
    for depth, job in enumerate(jobs):               # producers come first
        files = [*job.outputs.values(), job.stamp_file]
        name = job.rule + (f"[{job.level}]" if job.level else "")
        if is_fresh(job):
            t = now + 1e-3 * depth                   # newer than every input and producer
            # Snakemake dates a job by its oldest product, log and benchmark files included
            for f in [*files, job.log, job.benchmark]:
                if os.path.exists(f):
                    os.utime(f, (t, t))
            report["fresh"].append(name)
        else:
            for f in files:
                if os.path.exists(f):
                    os.utime(f, (1, 1))   # 1 s, not 0: Snakemake skips its check for mtime 0
            report["stale"].append(name)
    return report

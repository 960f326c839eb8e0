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

Only modification times change, and only where their order is wrong; contents are
never touched.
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


def reconcile(jobs, warn=None) -> dict[str, list[str]]:
    """Date each job's outputs by its freshness (see the module docstring).

    Only files whose modification time is in the wrong order are re-dated: a fresh
    job's products (outputs, stamp, log, benchmark) when one is not newer than every
    input and source, a stale job's outputs when one is not already at the epoch. So
    on an up-to-date tree nothing is touched, and a parse (``snakemake -n`` too)
    changes no file.  A file whose date cannot be changed (a read-only tree) is named
    in a warning (``warn``, default: stderr) and left as it is.

    Returns {"fresh": [rules], "stale": [rules], "redated": [files], "unwritable":
    [files]} (level jobs as ``rule[level]``).
    """
    import sys

    if warn is None:
        def warn(msg):
            print(f"nlsph: warning: {msg}", file=sys.stderr, flush=True)
    now = time.time()
    report = {"fresh": [], "stale": [], "redated": [], "unwritable": []}
    mtimes: dict[str, float | None] = {}

    def mtime(f):
        if f not in mtimes:
            try:
                mtimes[f] = os.stat(f).st_mtime
            except OSError:
                mtimes[f] = None
        return mtimes[f]

    def redate(f, t):
        try:
            os.utime(f, (t, t))
            mtimes[f] = t
            report["redated"].append(f)
        except OSError as exc:
            report["unwritable"].append(f)
            warn(f"cannot set the modification time of {f} ({exc.strerror or exc}); "
                 "Snakemake may misjudge whether it is up to date")

    for depth, job in enumerate(jobs):               # producers come first
        files = [*job.outputs.values(), job.stamp_file]
        name = job.rule + (f"[{job.level}]" if job.level else "")
        if is_fresh(job):
            # Snakemake dates a job by its oldest product, log and benchmark files included
            products = [f for f in [*files, job.log, job.benchmark] if mtime(f) is not None]
            newest_in = max([m for m in map(mtime, [*job.inputs, *job.sources]) if m is not None],
                            default=0.0)
            if products and min(mtime(f) for f in products) <= newest_in:
                t = max(now, newest_in) + 1e-3 * (depth + 1)   # newer than every input and producer
                for f in products:
                    redate(f, t)
            report["fresh"].append(name)
        else:
            for f in files:
                m = mtime(f)
                if m is not None and m != 1:
                    redate(f, 1)   # 1 s, not 0: Snakemake skips its check for mtime 0
            report["stale"].append(name)
    return report

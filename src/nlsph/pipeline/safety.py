"""Interrupt safety: a killed or failed job never leaves the archive with fewer files.

Snakemake deletes a job's outputs before it runs the job, and again when the job fails
or is killed ("Removing output files of failed job"), so a Ctrl-C during a forced rerun
used to delete archived results that were perfectly good.  Every parse of a real run
(not a dry run) therefore, before freshness is decided (:mod:`nlsph.pipeline.freshness`):

1. :func:`restore`: a planned job whose outputs or stamp are missing gets back the set
   of files it had when last backed up (outputs, stamp, log, benchmark), provided the
   backup holds all outputs and the stamp.  Freshness then decides as for any file: a
   restored result that its code and config still produce is fresh and nothing reruns;
   one that they no longer produce is stale and reruns.  Snakemake's "incomplete" marks
   of the restored outputs are dropped (the stamp, written last by the job, is what
   says a set is complete).
2. :func:`back_up`: every job whose outputs and stamp all exist has them linked (hard
   links: no copy, no space) into ``.snakemake/nlsph-backup/<same path>``.  Results,
   figures and stamps are written to new files (:func:`nlsph.pipeline.io.atomic_write`),
   so a rerun never changes a linked backup; what may be written in place is copied
   (logs: a shell redirection; tables and summaries, which are small).  The backup is refreshed again when the run ends.

A ``snakemake -n`` restores nothing and writes nothing; it says how many files a real
run would restore.

Snakemake's own lock is the other thing a killed run leaves behind: after SIGKILL the
next run refuses to start ("Directory cannot be locked").  :func:`register_run` records
each real run (pid and process start time) in ``.snakemake/nlsph-runs/``; when locks
exist, every run that registered is dead and at least one did register,
:func:`clear_stale_locks` deletes the locks with a warning.  Locks of a run that is
still alive, or of a run this module never saw, are left to Snakemake.
"""

from __future__ import annotations

import os
import shutil
import sys
from base64 import urlsafe_b64decode, urlsafe_b64encode
from pathlib import Path

BACKUP = Path(".snakemake/nlsph-backup")
RUNS = Path(".snakemake/nlsph-runs")
LOCKS = Path(".snakemake/locks")
INCOMPLETE = Path(".snakemake/incomplete")


def warn(msg: str) -> None:
    print(f"nlsph: warning: {msg}", file=sys.stderr, flush=True)


def _required(job) -> list[str]:
    return [*job.outputs.values(), job.stamp_file]


def _companions(job) -> list[str]:
    return [job.log, job.benchmark]


#: roles whose outputs are written in place (tables, summaries: pandas and plain text
#: writes), so a hard link would share the rewrite: their files are copied (they are small)
COPIED_ROLES = ("table", "summary")


def _copied(job, f) -> bool:
    return f in _companions(job) or job.role in COPIED_ROLES


def _same(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def _link_or_copy(src: Path, dst: Path, copy: bool = False) -> None:
    """Make ``dst`` a hard link to (or, if ``copy`` or links fail, a copy of) ``src``,
    atomically (a temporary name, then a rename)."""
    dst.parent.mkdir(parents=True, exist_ok=True)
    tmp = dst.with_name(f"{dst.name}.{os.getpid()}.bak-tmp")
    tmp.unlink(missing_ok=True)
    try:
        if copy:
            shutil.copy2(src, tmp)
        else:
            try:
                os.link(src, tmp)
            except OSError:
                shutil.copy2(src, tmp)
        os.replace(tmp, dst)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def missing_with_backup(jobs, backup: Path = BACKUP) -> list:
    """The jobs whose outputs or stamp are missing and whose backup holds them all."""
    out = []
    for job in jobs:
        files = _required(job)
        if all(os.path.isfile(f) for f in files):
            continue
        if all((backup / f).is_file() for f in files):
            out.append(job)
    return out


def _unmark_incomplete(path: str) -> None:
    key = urlsafe_b64encode(str(path).encode()).decode()
    if len(key) < 250:                   # longer keys are split into folders by Snakemake
        (INCOMPLETE / key).unlink(missing_ok=True)


def restore(jobs, backup: Path = BACKUP) -> list[str]:
    """Give each job whose outputs or stamp are missing its backed-up set of files.

    Returns the files restored.  A file that cannot be restored is named in a warning.
    """
    restored = []
    for job in missing_with_backup(jobs, backup):
        for f in [*_required(job), *_companions(job)]:
            src = backup / f
            if not src.is_file():
                continue
            try:
                if os.path.lexists(f):
                    os.unlink(f)
                _link_or_copy(src, Path(f), copy=_copied(job, f))
                _unmark_incomplete(f)
                restored.append(f)
            except OSError as exc:
                warn(f"could not restore {f} from {src}: {exc}")
    if restored:
        warn(f"restored {len(restored)} archived file(s) that an interrupted or failed job had "
             f"removed (from {backup}/); freshness decides whether they rerun: "
             + ", ".join(restored[:6]) + (" ..." if len(restored) > 6 else ""))
    return restored


def unmark_fresh(jobs, fresh_names, incomplete: Path = INCOMPLETE) -> list[str]:
    """Drop Snakemake's "incomplete" marks of the outputs of fresh jobs.

    A job killed with its Snakemake (SIGKILL) may still finish, served or not; its
    outputs then stay marked incomplete and Snakemake would rerun it.  A fresh job's
    stamp, written last and recording each output's SHA-256, says the set is complete.
    """
    if not incomplete.is_dir():
        return []
    marked = {}
    for m in incomplete.iterdir():
        try:
            marked[urlsafe_b64decode(m.name.encode()).decode()] = m
        except (ValueError, UnicodeDecodeError):
            continue
    fresh = set(fresh_names)
    dropped = []
    for job in jobs:
        if job.rule + (f"[{job.level}]" if job.level else "") not in fresh:
            continue
        for f in _required(job):
            if f in marked:
                marked[f].unlink(missing_ok=True)
                dropped.append(f)
    return dropped


def back_up(jobs, backup: Path = BACKUP) -> int:
    """Link (outputs, stamp) or copy (log, benchmark) the files of every job whose
    outputs and stamp all exist into ``backup``; returns how many files changed."""
    changed = 0
    for job in jobs:
        files = _required(job)
        if not all(os.path.isfile(f) for f in files):
            continue
        for f in [*files, *_companions(job)]:
            dst = backup / f
            if not os.path.isfile(f):
                continue
            companion = _copied(job, f)
            try:
                if companion:
                    st, bt = os.stat(f), dst.stat() if dst.exists() else None
                    if (bt is not None and (st.st_ino, st.st_dev) != (bt.st_ino, bt.st_dev)
                            and (st.st_size, st.st_mtime_ns) == (bt.st_size, bt.st_mtime_ns)):
                        continue
                elif _same(Path(f), dst):
                    continue
                _link_or_copy(Path(f), dst, copy=companion)
                changed += 1
            except OSError as exc:
                warn(f"could not back up {f} to {dst}: {exc}")
    return changed


# ----------------------------------------------------------------------------- runs and locks
def _start_time(pid: int) -> str | None:
    """The process' start time (clock ticks since boot), or None if there is no such process."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rpartition(")")[2].split()[19]
    except (OSError, IndexError):
        try:
            os.kill(pid, 0)
            return "?"
        except ProcessLookupError:
            return None
        except PermissionError:
            return "?"


def register_run(pid: int | None = None, runs: Path = RUNS) -> Path | None:
    """Record this Snakemake run (pid, start time); the file, or None if it cannot be written."""
    pid = os.getpid() if pid is None else pid
    try:
        runs.mkdir(parents=True, exist_ok=True)
        path = runs / str(pid)
        path.write_text(f"{pid} {_start_time(pid)}\n")
        return path
    except OSError as exc:
        warn(f"could not record the run in {runs}: {exc}")
        return None


def unregister_run(pid: int | None = None, runs: Path = RUNS) -> None:
    (runs / str(os.getpid() if pid is None else pid)).unlink(missing_ok=True)


def _alive(entry: Path) -> bool:
    try:
        pid, start = entry.read_text().split()
        now = _start_time(int(pid))
    except (OSError, ValueError):
        return False
    return now is not None and (now == start or "?" in (now, start))


def clear_stale_locks(runs: Path = RUNS, locks: Path = LOCKS) -> list[Path]:
    """Delete Snakemake's locks when every run that registered is dead (see the module
    docstring); the lock files deleted."""
    held = sorted(locks.glob("*.lock")) if locks.is_dir() else []
    entries = sorted(runs.glob("[0-9]*")) if runs.is_dir() else []
    if not held:
        for e in entries:                 # runs that ended without saying so, no lock left
            if not _alive(e):
                e.unlink(missing_ok=True)
        return []
    if not entries or any(_alive(e) for e in entries):
        return []
    removed = []
    for f in held:
        try:
            f.unlink()
            removed.append(f)
        except OSError as exc:
            warn(f"could not remove the stale lock {f}: {exc}")
    for e in entries:
        e.unlink(missing_ok=True)
    if removed:
        pids = ", ".join(e.name for e in entries)
        warn(f"removed {len(removed)} lock file(s) of a killed Snakemake run (pid {pids}) from {locks}/")
    return removed


# ----------------------------------------------------------------------------- what kind of run
#: Snakemake options that run no job (and so must change no file, or need no restore)
NON_RUN = frozenset({
    "-n", "--dry-run", "--dryrun", "-l", "--list-rules", "--list", "--lt", "--list-target-rules",
    "--unlock", "--lint", "--report", "--dag", "--rulegraph", "--filegraph", "--d3dag",
    "-S", "--summary", "-D", "--detailed-summary", "-t", "--touch", "--lc", "--list-changes",
    "--li", "--list-input-changes", "--lp", "--list-params-changes", "--list-code-changes",
    "--cm", "--cleanup-metadata", "--delete-all-output", "--delete-temp-output", "--archive",
    "--export-cwl", "--containerize", "--generate-unit-tests", "--print-compilation",
    "--cleanup-shadow", "--conda-create-envs-only", "--create-envs-only", "--lu",
    "--list-untracked", "--compile", "--version", "-v", "-h", "--help"})


def runs_jobs(argv) -> bool:
    """Whether a Snakemake command line (``sys.argv``) may run jobs: no option of
    :data:`NON_RUN`, also not inside a cluster of short flags (``-np``)."""
    for a in argv[1:]:
        name = a.split("=", 1)[0]
        if name in NON_RUN:
            return False
        if len(a) > 2 and a[0] == "-" and a[1] != "-" and a[1:].isalpha() and set(a[1:]) & {"n", "l", "S", "D", "t"}:
            return False
    return True

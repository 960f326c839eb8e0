"""Result files: provenance attributes and atomic netCDF writes.

Every experiment writes exactly one netCDF file.  The file is first written to a
temporary name in the target directory and renamed at the end, so a failed job
never leaves a partial result behind (a killed one may leave the temporary file:
:func:`remove_stale_tmp` deletes those).  Files are self-describing: CF-1.8 and
ACDD-1.3 global attributes next to this project's provenance attributes, and a
``long_name`` and ``units`` on every variable (:mod:`nlsph.pipeline.metadata`).

A result file holds only what the code and configuration determine, so two runs of the
same code on the same machine write byte-identical files: no wall time, no date of the
run, no path of the machine.  What differs between runs (wall times, start-up, CPU,
memory, the date) is recorded beside it under ``results/benchmarks/``
(:func:`timing_path`, :func:`write_timing`, :func:`wall_time`).
"""

from __future__ import annotations

import datetime as _dt
import errno
import importlib.metadata as _md
import json
import os
import platform
import re
import socket
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from functools import lru_cache
from pathlib import Path

import numpy as np

# The dirty flag is about the code and config that produce the numbers, not about the
# archived outputs (results/, figures/) that a regeneration rewrites.
CODE_PATHS = ("src", "workflow", "Snakefile", "config", "pyproject.toml")
_REPO = Path(__file__).resolve().parents[3]

THESIS = "H. Lee, Some Applications of Nonlocal Models to SPH-like Methods, Columbia 2021"
REFERENCES = ("H. Lee, Some Applications of Nonlocal Models to Smoothed Particle "
              "Hydrodynamics-like Methods, PhD thesis, Columbia University, 2021")
CONVENTIONS = "CF-1.8, ACDD-1.3"
LICENSE = "MIT"
# Temporary names: <target>.<host>-<pid>.<random>.tmp, so that a live writer's file is
# told apart from one a killed job left behind.
_TMP_RE = re.compile(r"\.(?P<host>[^.]+)-(?P<pid>\d+)\.[^.]+\.tmp$")


def git_state(repo: Path = _REPO) -> tuple[str, bool]:
    """Return (commit, dirty) of the repository holding this package; dirty means
    uncommitted changes to tracked files under CODE_PATHS."""
    commit, _, dirty = _git_state(repo)
    return commit, dirty


def _git_state(repo: Path = _REPO) -> tuple[str, str, bool]:
    """(commit, its committer date in ISO 8601, dirty); ("unknown", "", True) without git."""
    try:
        commit, date = subprocess.run(["git", "log", "-1", "--format=%H %cI"], cwd=repo,
                                      capture_output=True, text=True, check=True).stdout.split()
        status = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--",
                                 *CODE_PATHS], cwd=repo, capture_output=True, text=True,
                                check=True).stdout
        return commit, date, bool(status.strip())
    except (OSError, ValueError, subprocess.CalledProcessError):
        return "unknown", "", True


def _dist_fingerprint() -> str:
    """The installed distributions: their ``*.dist-info`` names (which carry the
    versions) and modification times (a reinstall in place rewrites the directory)."""
    import hashlib

    names = []
    for entry in sys.path:
        try:
            with os.scandir(entry or ".") as it:
                names += [f"{entry}/{e.name} {e.stat().st_mtime_ns}" for e in it
                          if e.name.endswith((".dist-info", ".egg-info"))]
        except OSError:
            continue
    return hashlib.sha256("\n".join(sorted(names)).encode()).hexdigest()[:16]


@lru_cache(maxsize=1)
def _distributions() -> tuple[dict[str, list[str]], dict[str, str | None]]:
    """``importlib.metadata.packages_distributions()`` and the version of each of those
    distributions (``importlib.metadata.version``; None if it has none), cached on disk
    per environment.

    Reading every distribution's RECORD costs about 0.3 s, and the versions of the ~25
    distributions a job has imported (each one's METADATA parsed as an e-mail) another
    17 ms, which every job would pay to write its provenance.  The cache
    (``$NLSPH_CACHE_DIR``, default ``.snakemake/nlsph-cache`` in the working directory)
    is keyed by :func:`_dist_fingerprint`, so installing, upgrading or reinstalling a
    distribution recomputes it.
    """
    cache = Path(os.environ.get("NLSPH_CACHE_DIR", ".snakemake/nlsph-cache"))
    path = cache / f"distributions-v2-{_dist_fingerprint()}.json"
    try:
        got = json.loads(path.read_text())
        return got["packages"], got["versions"]
    except (OSError, ValueError, KeyError, TypeError):
        pass
    dists = _md.packages_distributions()
    versions = {}
    for dist in sorted({d for ds in dists.values() for d in ds}):
        try:
            versions[dist] = _md.version(dist)
        except _md.PackageNotFoundError:
            versions[dist] = None
    try:
        cache.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
        tmp.write_text(json.dumps({"packages": dists, "versions": versions}, sort_keys=True))
        os.replace(tmp, path)
    except OSError:                      # a read-only working directory: no cache
        pass
    return dists, versions


def package_versions(modules=None) -> dict[str, str]:
    """Versions of every installed distribution the running process has imported.

    Parameters
    ----------
    modules : iterable of str, optional
        Module names (``sys.modules`` by default); their top-level names are mapped
        to distributions with ``importlib.metadata.packages_distributions()``.

    Returns
    -------
    dict
        distribution name -> version, plus ``"python"``; the standard library and
        modules of no installed distribution are left out.

    Examples
    --------
    >>> import numpy
    >>> "numpy" in package_versions()
    True
    """
    names = sys.modules if modules is None else modules
    top = {str(m).partition(".")[0] for m in list(names)}
    dists, versions = _distributions()
    out = {"python": platform.python_version()}
    for name in sorted(top):
        for dist in dists.get(name, ()):
            if dist not in out and versions.get(dist) is not None:
                out[dist] = versions[dist]
    return out


def provenance(experiment: str, cfg: dict, thesis: str = "", command: str | None = None) -> dict:
    """Global attributes recorded in every result file.

    The provenance names (``experiment``, ``thesis``, ``thesis_reproduces``,
    ``git_commit``, ``git_dirty``, ``config_json``, ``package_versions``, ``host_cpus``,
    ``host_cpu``) are read by the tables and the reviews and do not change; the CF/ACDD
    attributes (``Conventions``, ``title``, ``summary``, ``history``, ``source``,
    ``references``, ``date_created``, ``license``) describe the file to generic tools.

    Nothing here depends on when or where in the file system the job ran:
    ``date_created`` is the committer date of ``git_commit`` (``SOURCE_DATE_EPOCH``, if
    set, wins), i.e. the date of the code that made the file; ``history`` is ``command``
    (default: the job's entry point and the experiment, no path) and the commit.  The
    run's own date and times are in ``results/benchmarks/`` (:func:`write_timing`).
    """
    commit, date, dirty = _git_state()
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch:
        date = _dt.datetime.fromtimestamp(int(epoch), _dt.timezone.utc).isoformat(timespec="seconds")
    command = f"python -m nlsph.pipeline.jobs {experiment}" if command is None else command
    what = f" ({thesis})" if thesis else ""
    changes = " with local changes" if dirty else ""
    return {
        "Conventions": CONVENTIONS,
        "title": f"nlsph replication of H. Lee (2021): experiment {experiment}{what}",
        "summary": (f"Results of the experiment '{experiment}' of the nlsph pipeline, which "
                    f"reproduces {thesis or 'results'} of the thesis {REFERENCES}. The "
                    "configuration is in config_json; every variable has long_name and units."),
        "history": f"{command} (nlsph at git {commit}{changes})",
        "source": f"nlsph {_nlsph_version()} (python {platform.python_version()}), git {commit}",
        "references": REFERENCES,
        "date_created": date,
        "license": LICENSE,
        "experiment": experiment,
        "thesis": THESIS,
        "thesis_reproduces": thesis,
        "git_commit": commit,
        "git_dirty": int(dirty),
        "config_json": json.dumps(cfg, sort_keys=True, default=_jsonable),
        "package_versions": json.dumps(package_versions(), sort_keys=True),
        "host_cpus": os.cpu_count() or 0,
        "host_cpu": cpu_model(),
    }


def timing_path(result) -> Path:
    """Where the run-dependent record of result file ``result`` is kept.

    ``<results>/<chapter>/<name>.nc`` -> ``<results>/benchmarks/<name>.json`` and a level
    ``<results>/<chapter>/levels/<name>/<level>.nc`` ->
    ``<results>/benchmarks/<name>/<level>.json``: beside the job's Snakemake benchmark
    file (``<name>.tsv``), which is where :mod:`nlsph.pipeline.jobs` writes it.
    """
    p = Path(result)
    if p.parent.parent.name == "levels":
        return p.parents[3] / "benchmarks" / p.parent.name / f"{p.stem}.json"
    return p.parents[1] / "benchmarks" / f"{p.stem}.json"


def write_timing(path, record: dict) -> Path:
    """Write a job's run-dependent record (``created``, ``wall_time_s``, ``timing``) as
    JSON, atomically."""
    path = Path(path)
    with atomic_write(path) as tmp:
        Path(tmp).write_text(json.dumps(record, indent=1, sort_keys=True) + "\n")
    return path


def read_timing(result) -> dict:
    """The record :func:`write_timing` kept for result file ``result`` ({} if none)."""
    try:
        return json.loads(timing_path(result).read_text())
    except (OSError, ValueError):
        return {}


def wall_time(result) -> float:
    """Wall time (s) of the computation that wrote result file ``result``: its
    ``wall_time_s`` in ``results/benchmarks/``; for a file written before result format 2
    (nlsph.pipeline.codehash.RESULT_FORMAT), which carried it as an attribute, that
    attribute; NaN if neither."""
    try:
        return float(read_timing(result)["wall_time_s"])
    except (KeyError, TypeError, ValueError):
        pass
    try:
        import netCDF4

        with netCDF4.Dataset(result, "r") as nc:
            return float(nc.getncattr("wall_time_s"))
    except (OSError, RuntimeError, AttributeError, ValueError):
        return float("nan")


@lru_cache(maxsize=1)
def cpu_model() -> str:
    """The processor the numbers were computed on: its model name and widest vector
    extension, e.g. ``"AMD EPYC (avx2)"``.

    The timings depend on it, and so do the last bits of some results: NumPy's and
    OpenBLAS's kernels, and numba's code, are chosen for the host's vector width (the
    archive's chapter-2 stress results moved by up to 5e-14 relative between a Xeon
    with AVX-512 and an EPYC with AVX2, for the same code).  Linux ``/proc/cpuinfo``;
    elsewhere ``platform.processor()``.
    """
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        text = ""
    return describe_cpu(text) or platform.processor() or platform.machine() or "unknown"


def describe_cpu(cpuinfo: str) -> str:
    """``"<model name> (<widest vector extension>)"`` from the text of /proc/cpuinfo
    (x86 ``model name``/``flags``, Arm ``Model``/``Features``); "" if it names no model."""
    name, flags = "", set()
    for line in cpuinfo.splitlines():
        key, _, value = line.partition(":")
        key = key.strip()
        if key in ("model name", "Model", "cpu model") and not name:
            name = value.strip()
        elif key in ("flags", "Features") and not flags:
            flags = set(value.split())
    simd = next((f for f in ("avx512f", "avx2", "avx", "sse4_2", "sve", "asimd") if f in flags), "")
    return f"{name} ({simd})" if name and simd else name


def _nlsph_version() -> str:
    try:
        return _md.version("nlsph")
    except _md.PackageNotFoundError:
        return "unknown"


def _umask() -> int:
    """The process umask, without changing it where /proc tells it."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_stale_tmp(root, *, min_age_s: float = 600.0) -> list[Path]:
    """Delete the ``*.tmp`` files that killed writes left under ``root``.

    Parameters
    ----------
    root : path
        A results directory, searched recursively.
    min_age_s : float, optional
        A temporary file written by a process on this host is deleted as soon as
        that process is gone; one from another host (a cluster node) or without the
        writer in its name is deleted once it is older than this (seconds), so a
        write still under way elsewhere is not broken.

    Returns
    -------
    list of Path
        The files deleted.

    Examples
    --------
    >>> remove_stale_tmp("results")  # doctest: +SKIP
    [PosixPath('results/ch2/model1_fixed.nc.host-4242.k3j9x.tmp')]
    """
    root = Path(root)
    if not root.is_dir():
        return []
    host, now, removed = _host(), time.time(), []
    for path in sorted(root.rglob("*.tmp")):
        if not path.is_file():
            continue
        m = _TMP_RE.search(path.name)
        try:
            if m and m["host"] == host:
                stale = not _pid_alive(int(m["pid"]))
            else:
                stale = now - path.stat().st_mtime > min_age_s
            if stale:
                path.unlink()
                removed.append(path)
        except FileNotFoundError:
            continue
        except OSError as exc:           # a read-only tree: named, and left as it is
            print(f"nlsph: warning: cannot remove the stale temporary file {path} "
                  f"({exc.strerror or exc})", file=sys.stderr, flush=True)
    return removed


@contextmanager
def atomic_write(path):
    """Yield a temporary name beside ``path``; on success it becomes ``path`` (with the
    user's umask), on any failure it is deleted, so a failed write leaves nothing.

    The name carries the writer's host and pid, so :func:`remove_stale_tmp` knows when
    a temporary file was abandoned by a killed process.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f"{path.name}.{_host()}-{os.getpid()}.", suffix=".tmp",
                               dir=path.parent)
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException as exc:
        full = isinstance(exc, Exception) and _disk_full(exc, path.parent)
        Path(tmp).unlink(missing_ok=True)
        if full:      # netCDF/HDF5 says only "NetCDF: HDF error"
            raise OSError(errno.ENOSPC, f"no space left on device while writing {path}", str(path)) from exc
        raise


def _disk_full(exc: BaseException, folder: Path) -> bool:
    """Whether a failed write failed for want of space: ENOSPC, or (libraries that hide
    the errno, such as HDF5) less than 1 MiB left where it wrote."""
    if getattr(exc, "errno", None) == errno.ENOSPC:
        return True
    try:
        st = os.statvfs(folder)
    except OSError:
        return False
    return st.f_bavail * st.f_frsize < (1 << 20)


def _host() -> str:
    return re.sub(r"[^A-Za-z0-9_]", "_", socket.gethostname().split(".")[0]) or "host"


def _jsonable(obj):
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def write_netcdf(ds, path, *, experiment: str, cfg: dict, command: str | None = None,
                 code_hash: str | None = None) -> Path:
    """Write ``ds`` with provenance to ``path`` atomically (temporary name, then rename).

    Parameters
    ----------
    ds : xarray.Dataset
        The experiment's result. ``ds.attrs['thesis_reproduces']`` is kept, and so
        are a ``title`` or ``summary`` the experiment set.
    path : path
        Target file; its directory is created.
    experiment, cfg, command
        Recorded as provenance (:func:`provenance`).
    code_hash : str, optional
        Hash of the code that produced the numbers, recorded as the attribute
        ``code_hash`` (read by :mod:`nlsph.pipeline.manifest` to find stale files).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ValueError
        When a variable or coordinate has no long_name or units and
        :data:`nlsph.pipeline.metadata.DEFAULTS` has none for its name.

    Notes
    -----
    Every variable and coordinate gets ``long_name`` and ``units``
    (:func:`nlsph.pipeline.metadata.describe`). Floating variables are zlib-compressed. The
    file is created with the permissions of the user's umask (``mkstemp`` would
    leave 0600).
    """
    import netCDF4  # noqa: F401  (the writer's backend, imported before the package list)

    from nlsph.pipeline.metadata import describe

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    ds = describe(ds)
    own = {k: ds.attrs.pop(k) for k in ("title", "summary") if k in ds.attrs}
    thesis = ds.attrs.pop("thesis_reproduces", "")
    ds.attrs.update(provenance(experiment, cfg, thesis, command))
    ds.attrs.update(own)
    if code_hash is not None:
        ds.attrs["code_hash"] = str(code_hash)
    encoding = {v: {"zlib": True, "complevel": 4} for v in ds.data_vars
                if np.issubdtype(ds[v].dtype, np.number)}
    with atomic_write(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
    return path


def now_utc() -> str:
    """The current time, UTC, ISO 8601 to the second (for results/benchmarks/)."""
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def open_result(path):
    """Open a result file fully into memory (figures and tables never keep files open)."""
    import xarray as xr

    # units "s" must stay plain floats, not timedelta64
    with xr.open_dataset(path, engine="netcdf4", decode_timedelta=False) as ds:
        return ds.load()


#: Folders of a results tree that hold no experiment's result (tables, timings, logs).
NON_RESULT_DIRS = frozenset({"tables", "benchmarks", "logs", "stamps"})


def result_files(results) -> list[Path]:
    """The result files ``<chapter>/<name>.nc`` under ``results``, sorted."""
    root = Path(results)
    return [p for p in sorted(root.glob("*/*.nc")) if p.parent.name not in NON_RESULT_DIRS]


def sha256(path) -> str:
    """SHA-256 of the file at ``path`` (hex)."""
    import hashlib

    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()

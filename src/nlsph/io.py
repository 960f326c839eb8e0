"""Result files: provenance attributes and atomic netCDF writes.

Every experiment writes exactly one netCDF file.  The file is first written to a
temporary name in the target directory and renamed at the end, so a failed job
never leaves a partial result behind.
"""

from __future__ import annotations

import datetime as _dt
import importlib
import importlib.metadata as _md
import json
import os
import platform
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

# The dirty flag is about the code and config that produce the numbers, not about the
# archived outputs (results/, figures/) that a regeneration rewrites.
CODE_PATHS = ("src", "workflow", "Snakefile", "config", "pyproject.toml")
PACKAGES = ("numpy", "scipy", "xarray", "netCDF4", "pandas", "matplotlib", "numba", "snakemake")
_REPO = Path(__file__).resolve().parents[2]


def git_state(repo: Path = _REPO) -> tuple[str, bool]:
    """Return (commit, dirty) of the repository holding this package; dirty means
    uncommitted changes to tracked files under CODE_PATHS."""
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=repo, capture_output=True,
                                text=True, check=True).stdout.strip()
        status = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--",
                                 *CODE_PATHS], cwd=repo, capture_output=True, text=True,
                                check=True).stdout
        return commit, bool(status.strip())
    except (OSError, subprocess.CalledProcessError):
        return "unknown", True


def package_versions() -> dict[str, str]:
    """Versions of the packages the numbers depend on."""
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = _md.version(name)
        except _md.PackageNotFoundError:
            out[name] = "absent"
    return out


def provenance(experiment: str, cfg: dict, wall_time: float, thesis: str = "") -> dict:
    """Global attributes recorded in every result file."""
    commit, dirty = git_state()
    return {
        "experiment": experiment,
        "thesis": "H. Lee, Some Applications of Nonlocal Models to SPH-like Methods, Columbia 2021",
        "thesis_reproduces": thesis,
        "git_commit": commit,
        "git_dirty": int(dirty),
        "config_json": json.dumps(cfg, sort_keys=True, default=_jsonable),
        "package_versions": json.dumps(package_versions(), sort_keys=True),
        "wall_time_s": float(wall_time),
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "host_cpus": os.cpu_count() or 0,
    }


def _jsonable(obj):
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def write_netcdf(ds, path, *, experiment: str, cfg: dict, wall_time: float) -> Path:
    """Write ``ds`` with provenance to ``path`` atomically (temporary name, then rename).

    ``ds.attrs['thesis_reproduces']``, when set by the experiment, is kept.
    Floating variables are zlib-compressed.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    ds = ds.copy()
    thesis = ds.attrs.pop("thesis_reproduces", "")
    ds.attrs.update(provenance(experiment, cfg, wall_time, thesis))
    encoding = {v: {"zlib": True, "complevel": 4} for v in ds.data_vars
                if np.issubdtype(ds[v].dtype, np.number)}
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def run_experiment(module: str, cfg: dict, output, *, experiment: str, inputs=()) -> Path:
    """Import ``module``, call ``run(cfg[, inputs])`` and write the Dataset atomically.

    This is the single entry point behind every experiment rule.
    """
    mod = importlib.import_module(module)
    t0 = time.perf_counter()
    ds = mod.run(cfg, *([list(inputs)] if inputs else []))
    wall = time.perf_counter() - t0
    return write_netcdf(ds, output, experiment=experiment, cfg=cfg, wall_time=wall)


def open_result(path):
    """Open a result file fully into memory (figures and tables never keep files open)."""
    import xarray as xr

    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()

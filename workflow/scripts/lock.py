"""The locked environment: requirements.lock, requirements-slurm.lock and workflow/envs/nlsph.yaml.

``make lock`` (``python workflow/scripts/lock.py --uv UV``) resolves the whole environment
anew with uv and rewrites the three files:

* ``requirements.lock``: every package of the project's dependencies and of the ``dev``
  extra (``make lint``), with its exact version and the SHA-256 of every file PyPI has
  for it (``uv pip compile --generate-hashes --universal``, inputs ``pyproject.toml``
  and ``requirements.in``); ``make env`` installs it with ``pip --require-hashes``;
* ``requirements-slurm.lock``: the same plus the ``slurm`` extra (``make test-slurm``);
* ``workflow/envs/nlsph.yaml``: the conda environment for
  ``snakemake --software-deployment-method conda``: Python from conda-forge and every
  package of ``requirements.lock`` at its locked version, installed by pip from PyPI:
  the same wheels as ``make env``, so the jobs run the same binaries (conda-forge's
  builds of NumPy, SciPy and numba are other binaries, linked to another BLAS).

``python workflow/scripts/lock.py --check`` only checks that nlsph.yaml is what the lock
gives (also a test: tests/test_env.py).
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
LOCK = REPO / "requirements.lock"
SLURM_LOCK = REPO / "requirements-slurm.lock"
CONDA_ENV = REPO / "workflow" / "envs" / "nlsph.yaml"
#: the interpreter the archive was computed with (its files' package_versions["python"])
PYTHON = "3.11.7"
_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s;\\]+)\s*(?:;\s*([^\\]+?))?\s*\\?$")


def normalize(name: str) -> str:
    """PEP 503 name: lower case, runs of ``-_.`` as one ``-``."""
    return re.sub(r"[-_.]+", "-", name).lower()


def read_lock(path=LOCK, environment: dict | None = None) -> dict[str, str]:
    """normalized name -> version of every pin of a pip-style lock that applies here.

    A universal lock may pin a package twice under exclusive markers (``contourpy``
    for Python < 3.12 and >= 3.12); the pin whose marker holds for ``environment``
    (default: this interpreter) is taken, and pins for other platforms are left out.
    """
    from packaging.markers import Marker

    out = {}
    for line in Path(path).read_text().splitlines():
        m = _PIN.match(line.strip())
        if not m:
            continue
        name, version, marker = m.groups()
        if marker and not Marker(marker).evaluate(environment):
            continue
        out[normalize(name)] = version
    return out


def conda_yaml(pins: dict[str, str]) -> str:
    """The text of workflow/envs/nlsph.yaml for the lock's ``pins``."""
    lines = [
        "# The conda environment of every job under `snakemake --software-deployment-method conda`.",
        "# Generated from requirements.lock by `make lock` (workflow/scripts/lock.py): do not edit.",
        "# Python comes from conda-forge; every Python package is installed by pip from PyPI at",
        "# the version requirements.lock pins: the same wheels as `make env`, so the jobs run the",
        "# same binaries (conda-forge's NumPy, SciPy and numba are other builds, with another",
        "# BLAS). The lock's hashes are not repeated here: `make env` checks them.",
        "channels:",
        "  - conda-forge",
        "  - nodefaults",
        "dependencies:",
        f"  - python={PYTHON}",
        "  - pip",
        "  - pip:",
    ]
    lines += [f"      - {name}=={version}" for name, version in sorted(pins.items())]
    return "\n".join(lines) + "\n"


def read_conda_yaml(path=CONDA_ENV) -> tuple[str, dict[str, str]]:
    """(python version, normalized name -> version of the pip section) of a conda file."""
    import yaml

    doc = yaml.safe_load(Path(path).read_text())
    python, pins = None, {}
    for dep in doc["dependencies"]:
        if isinstance(dep, dict):
            for line in dep.get("pip", []):
                name, _, version = line.partition("==")
                pins[normalize(name)] = version
        elif str(dep).startswith("python="):
            python = str(dep).split("=", 1)[1]
    return python, pins


def compile_lock(uv: str, output: Path, extras: list[str]) -> None:
    cmd = [uv, "pip", "compile", "pyproject.toml", "requirements.in", "--generate-hashes",
           "--universal", "--python-version", "3.11", "--custom-compile-command", "make lock",
           "--quiet", "-o", str(output.relative_to(REPO))]
    for extra in extras:
        cmd += ["--extra", extra]
    subprocess.run(cmd, cwd=REPO, check=True)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python workflow/scripts/lock.py",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--uv", default="uv", help="the uv executable (default: uv on PATH)")
    parser.add_argument("--check", action="store_true",
                        help="only check that workflow/envs/nlsph.yaml matches requirements.lock")
    args = parser.parse_args(argv)
    if not args.check:
        compile_lock(args.uv, LOCK, ["dev"])
        compile_lock(args.uv, SLURM_LOCK, ["dev", "slurm"])
    # every package of the lock on Linux with Python PYTHON, the conda environment's platform
    env = {"python_version": PYTHON.rsplit(".", 1)[0], "python_full_version": PYTHON,
           "sys_platform": "linux", "platform_system": "Linux", "platform_machine": "x86_64",
           "os_name": "posix", "implementation_name": "cpython",
           "platform_python_implementation": "CPython"}
    text = conda_yaml(read_lock(LOCK, env))
    if args.check:
        if not CONDA_ENV.is_file() or CONDA_ENV.read_text() != text:
            print(f"{CONDA_ENV.relative_to(REPO)} is not what requirements.lock gives: run `make lock`",
                  file=sys.stderr)
            return 1
        return 0
    CONDA_ENV.parent.mkdir(parents=True, exist_ok=True)
    CONDA_ENV.write_text(text)
    print(f"wrote {LOCK.name}, {SLURM_LOCK.name}, {CONDA_ENV.relative_to(REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

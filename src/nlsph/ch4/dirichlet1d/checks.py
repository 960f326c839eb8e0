"""Registry of the chapter-4 1D experiments and their config checks.

``check(name, cfg)`` raises ValueError for what the JSON schema cannot express
(called by ``nlsph.pipeline.config.validate_chapter`` before any job starts).
"""

from __future__ import annotations

from .kernels import KERNELS
from .operators import METHODS, grid_size

EXPERIMENTS = {  # name -> implementing module (entry points: nlsph.ch4.experiments.<name>)
    "dirichlet_1d": "nlsph.ch4.dirichlet1d.convergence",
    "dirichlet_1d_hypotheses": "nlsph.ch4.dirichlet1d.hypotheses",
    "dirichlet_1d_truncation": "nlsph.ch4.dirichlet1d.truncation",
}


def check(name: str, cfg: dict) -> None:
    """Constraints beyond the schema: 0 < delta < 1/2, and grids h = delta/m with m/delta integer."""
    if name not in EXPERIMENTS:
        raise ValueError(f"unknown experiment {name!r}; expected one of {sorted(EXPERIMENTS)}")
    for k in cfg.get("kernels", []):
        if k not in KERNELS:
            raise ValueError(f"kernels: {k!r} is not a registered kernel {sorted(KERNELS)}")
    for meth in cfg.get("methods", []):
        if meth not in METHODS:
            raise ValueError(f"methods: {meth!r} is not one of {list(METHODS)}")
    ms = cfg.get("m", [])
    ms = ms if isinstance(ms, list) else [ms]
    for delta in cfg.get("deltas", []):
        for m in ms or [4]:
            grid_size(float(delta), m)
    if name == "dirichlet_1d":
        if "constant" not in cfg.get("kernels", []):
            raise ValueError("kernels must contain 'constant' (error(method, delta) is reported for it)")
        if any(b % a for a, b in zip(ms, ms[1:])) or sorted(ms) != ms or len(set(ms)) != len(ms):
            raise ValueError(f"m={ms} must increase, each level a multiple of the previous one "
                             "(nested grids for the refinement at fixed delta)")


def estimate(cfg: dict) -> dict:
    """Memory (MB) and run time (minutes) for the parse-time guard: banded systems of
    n = m/delta nodes and bandwidth ~2m; the hypotheses check forms dense matrices of
    at most ``dense_max`` nodes."""
    ms = cfg.get("m", [4])
    ms = ms if isinstance(ms, list) else [ms]
    n_m = [(1.0 / float(d)) * m for d in cfg.get("deltas", [0.1]) for m in ms]
    mem = max((n * (4 * m + 40) * 8 for n, m in zip(n_m, ms * len(cfg.get("deltas", [0.1])))),
              default=0.0)
    dense = float(cfg.get("dense_max", 0)) ** 2 * 8 * 4
    return {"mem_mb": 300 + (mem + dense) / 1e6, "runtime": 1 + sum(n_m) * 1e-5}

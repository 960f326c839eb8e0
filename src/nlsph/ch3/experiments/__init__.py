"""Chapter-3 experiments: one module per rule, each with ``run(cfg) -> xarray.Dataset``
and ``check(name, cfg)`` (the constraints the JSON schema cannot express, shared here).

Tables live in ``nlsph.ch3.tables`` and figures in ``nlsph.ch3.figures``; the wiring
(experiments, tables, figures) is listed in ``nlsph.ch3.registry``.
"""

from __future__ import annotations

import numpy as np

from ..kernels import REGISTRY

def check(name: str, cfg: dict) -> None:
    """Raise ValueError for constraints beyond the schema (named in the message)."""
    for kname in ([cfg["kernel"]] if "kernel" in cfg else []) + list(cfg.get("kernels", [])):
        if kname not in REGISTRY and not (name == "lemma15_kernel" and kname == "sine"):
            raise ValueError(f"kernel {kname!r} is not registered (known: {sorted(REGISTRY)})")
    deltas = cfg.get("delta")
    if isinstance(deltas, list):
        if len(deltas) < 2 and name != "symbol_bounds":
            raise ValueError("delta needs at least two values to fit an order")
        if any(d >= 2 * np.pi for d in deltas):
            raise ValueError(f"delta={max(deltas)} must be smaller than the cell length 2*pi")
    lames = np.atleast_1d(cfg.get("lame_lambda", []))   # a list, or one value (stress_coercivity)
    mu = cfg.get("mu", 1.0)
    for lam in lames:
        if lam + 2 * mu <= 0:
            raise ValueError(f"lame_lambda={lam} violates lame_lambda + 2 mu > 0 (mu={mu})")
    if name == "spectral_modes":
        if max(cfg["N"]) >= cfg["N_ref"]:
            raise ValueError(f"N_ref={cfg['N_ref']} must exceed every N (max {max(cfg['N'])})")
        path_top = cfg["path_N0"] * 2 ** (cfg["path_levels"] - 1)
        if path_top > cfg["N_ref"]:
            raise ValueError(f"path_N0 * 2^(path_levels-1) = {path_top} exceeds N_ref={cfg['N_ref']}")


def estimate(cfg: dict) -> dict:
    """Memory (MB) and run time (minutes) for the parse-time guard: the per-mode solves
    hold a few dozen complex arrays over the N x N (or N_ref, 2K+1) Fourier lattice."""
    sizes = [cfg.get(k) for k in ("N", "N_ref", "path_N0")]
    sizes += [2 * cfg[k] + 1 for k in ("K", "map_K") if k in cfg]
    flat = [int(v) for s in sizes if s is not None for v in (s if isinstance(s, list) else [s])]
    n = max(flat, default=64) ** 2
    if "path_levels" in cfg:
        n = max(n, (cfg["path_N0"] * 2 ** (cfg["path_levels"] - 1)) ** 2)
    per_mode = 1280 + 32 * cfg.get("n_count", 1)        # ~40 complex 2-vectors, symbol samples
    return {"mem_mb": 300 + n * per_mode / 1e6, "runtime": 1 + n * 1e-5}

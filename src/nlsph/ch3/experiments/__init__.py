"""Chapter-3 experiments: one module per rule, each with ``run(cfg) -> xarray.Dataset``.

``check(name, cfg)`` holds the constraints the JSON schema cannot express.
"""

from __future__ import annotations

import numpy as np

from ..kernels import REGISTRY

EXPERIMENTS = ("symbol_bounds", "stokes_steady", "stokes_unsteady", "helmholtz", "navier_steady",
               "navier_dynamic", "lemma15_kernel", "spectral_modes")
ORDER_WINDOW = (0.8, 1.25)     # least-squares order in delta accepted as "order 1"


def order_rows(series: dict, x, err, expected: float, window=ORDER_WINDOW, x_name: str = "delta"):
    """Rate-table rows fitted over all levels (``fit='all'``) and, with four or more
    levels, again over the three finest (``fit='finest3'``, the asymptotic range)."""
    from nlsph.rates import series_rows

    x, err = np.asarray(x, float), np.asarray(err, float)
    rows = series_rows({**series, "fit": "all"}, x, err, expected, window, x_name)
    if x.size >= 4:
        rows += series_rows({**series, "fit": "finest3"}, x[-3:], err[-3:], expected, window, x_name)
    return rows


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
    lames = cfg.get("lame_lambda", [])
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

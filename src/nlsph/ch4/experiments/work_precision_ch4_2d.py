"""Work-precision of the 2D Dirichlet methods around the hole (§4.2.1): error against time.

Per (method, delta) on h = delta/(2 h_ratio): assembly + preconditioner + GMRES,
median of ``repeats`` calls (``dirichlet2d.work``); baseline: the same sparse matrix
solved by a sparse direct solver, up to ``baseline_max_unknowns`` unknowns.
"""

from __future__ import annotations

from nlsph.analysis.workprecision import dataset

from ..dirichlet2d.experiments import check as _check
from ..dirichlet2d.experiments import warm_up  # noqa: F401


def check(name: str, cfg: dict) -> None:
    _check("dirichlet_2d", {"deltas": cfg["deltas"], "h_ratio": cfg["h_ratio"], "methods": cfg["methods"]})


def estimate(cfg: dict) -> dict:
    n = [(8 * cfg["h_ratio"] / d) ** 2 for d in cfg["deltas"]]
    return {"mem_mb": 300 + 2e-3 * max(n), "runtime": 1 + sum(n) * 4e-5 * cfg.get("repeats", 3) / 60}


def run(cfg: dict):
    from ..dirichlet2d.work import work_precision      # the solver (numba): here, not at the parse

    reps = int(cfg.get("repeats", 3))
    rows = work_precision(cfg["deltas"], h_ratio=cfg["h_ratio"], methods=cfg["methods"], repeats=reps,
                          baseline_max_unknowns=int(cfg.get("baseline_max_unknowns", 25000)),
                          baseline_repeats=int(cfg.get("baseline_repeats", reps)))
    for r in rows:
        r["size"] = r["delta"]
        r["time_spread_s"] = r["spread_s"]
    ds = dataset(rows, "delta", "chapter 4, 2D Dirichlet methods (§4.2.1)", "scipy.sparse direct solve (SuperLU, MMD_ATA ordering)", reps)
    ds.attrs["thesis_reproduces"] = "cost of (4.10), (4.6), (4.5) in 2D (§4.2.1)"
    return ds

"""2D solves around the hole (§4.2.1): proposed, Morris, constant; one job per (method, delta)."""

from ..dirichlet2d.experiments import check, estimate, levels, merge, run, run_level, warm_up  # noqa: F401

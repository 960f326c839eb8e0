"""The 2D Dirichlet closures around the hole of §4.2.1 as particle schemes (beyond the thesis)."""

from ..particles.experiments import check, estimate_dim, levels_dim, merge_dim, run_level_dim  # noqa: F401


def estimate(cfg):
    return estimate_dim(2, cfg)


def levels(cfg):
    return levels_dim(2, cfg)


def run_level(lv):
    return run_level_dim(2, lv)


def merge(cfg, parts):
    return merge_dim(2, cfg, parts)


def run(cfg):
    """All levels in one process (tests, small configs)."""
    return merge(cfg, [run_level(lv) for lv in levels(cfg).values()])

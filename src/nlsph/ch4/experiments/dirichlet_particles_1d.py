"""The 1D Dirichlet closures as particle schemes (beyond the thesis): uniform and perturbed particles."""

from ..particles.experiments import check, estimate_dim, levels_dim, merge_dim, run_level_dim  # noqa: F401


def estimate(cfg):
    return estimate_dim(1, cfg)


def run(cfg):
    """All levels in one job (each level is well below a second)."""
    return merge_dim(1, cfg, [run_level_dim(1, lv) for lv in levels_dim(1, cfg).values()])

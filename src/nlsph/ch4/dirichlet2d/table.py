"""Experiment ``dirichlet_2d_table`` (entry point for run_experiment.py)."""

from .experiments import check, run_table as run, table  # noqa: F401

"""The truncation-error bracket of §4.2.1 against the printed table."""

from ..dirichlet2d.experiments import check, run_table as run  # noqa: F401

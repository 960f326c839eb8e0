"""Modeling error ||u_delta - u||_inf of the four 1D boundary treatments (Props 9-11)."""

from ..dirichlet1d.checks import check, estimate  # noqa: F401
from ..dirichlet1d.convergence import run  # noqa: F401

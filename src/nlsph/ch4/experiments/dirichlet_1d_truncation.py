"""Truncation error of the 1D operators (Lemma 20), bulk and boundary layer."""

from ..dirichlet1d.checks import check, estimate  # noqa: F401
from ..dirichlet1d.truncation import run  # noqa: F401

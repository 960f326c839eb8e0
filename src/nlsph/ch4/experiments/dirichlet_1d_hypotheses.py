"""Hypotheses (A2), (A3), (A2s), the comparison principle and Prop 8 on the 1D discrete operators."""

from ..dirichlet1d.checks import check, estimate  # noqa: F401
from ..dirichlet1d.hypotheses import run  # noqa: F401

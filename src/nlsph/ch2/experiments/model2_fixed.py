"""Model II, schemes (2.21)/(2.23), fixed horizon delta_bar: error against the nonlocal solution (Figure 2.3)."""

from ..runs import check, estimate, run, warm_up  # noqa: F401

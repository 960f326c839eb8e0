"""Model II on the AC paths: error against the local solution (Figure 2.4)."""

from ..runs import check, estimate, run, warm_up  # noqa: F401

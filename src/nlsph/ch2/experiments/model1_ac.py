"""Model I on the AC paths delta = 4h, sqrt(h), h^2: error against the local solution (Figure 2.2)."""

from ..runs import check, estimate, run, warm_up  # noqa: F401

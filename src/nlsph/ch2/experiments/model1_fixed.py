"""Model I, schemes (2.10)/(2.12), fixed horizon delta: error against the nonlocal solution (Figure 2.1)."""

from ..runs import check, estimate, run, warm_up  # noqa: F401

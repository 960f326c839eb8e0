"""Model I (one-sided B-spline) against Model II on the AC paths (Figure 2.5).

Reads ``results/ch2/model2_ac.nc`` for Model II when its config matches (else recomputes).
"""

from ..runs import check, estimate, run, warm_up  # noqa: F401

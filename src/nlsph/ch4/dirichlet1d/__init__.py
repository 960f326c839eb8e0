"""Chapter 4 in 1D: second-order nonlocal Dirichlet conditions (thesis sections 4.1-4.2).

Modules: ``kernels`` (kernels as data, (A1)), ``operators`` (continuum coefficients and
the exact-on-quadratics discretization of the four boundary treatments), ``solve``
(banded direct solves), the experiments ``convergence`` (dirichlet_1d), ``hypotheses``
(dirichlet_1d_hypotheses) and ``truncation`` (dirichlet_1d_truncation), and
``tables``/``figures`` which only read results.
"""

from .checks import check  # noqa: F401

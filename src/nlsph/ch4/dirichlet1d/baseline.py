"""Baseline a user would write for the 1D Dirichlet problems: scipy.sparse matrix, sparse direct solve.

Same discretization as ``solve.solve`` (the row band of ``operators.assemble``),
stored as a CSR matrix and solved by ``scipy.sparse.linalg.spsolve`` (SuperLU)
instead of the banded LU of LAPACK.
"""

from __future__ import annotations

import numpy as np

from .kernels import Kernel
from .operators import BETA_MAX, assemble, band_to_sparse, boundary_source
from .problems import Problem


def solve_sparse(method: str, kernel: Kernel, delta: float, m: int, problem: Problem,
                 route: str | None = None, beta_max: float = BETA_MAX):
    """Nodal solution of one method on h = delta/m by a sparse direct solve.

    Parameters
    ----------
    method, kernel, delta, m, problem, route, beta_max
        As in :func:`nlsph.ch4.dirichlet1d.solve.solve`.

    Returns
    -------
    x, u_h : ndarray, shape (N+1,)
        Equal to ``solve.solve`` to rounding (both are direct solves of one matrix).

    Examples
    --------
    >>> from nlsph.ch4.dirichlet1d.kernels import get_kernel
    >>> from nlsph.ch4.dirichlet1d.problems import HOMOGENEOUS
    >>> x, u = solve_sparse("proposed", get_kernel("constant"), 0.1, 16, HOMOGENEOUS)
    """
    import scipy.sparse.linalg as spla      # here, not at the parse (work_precision_ch4_1d)

    x, B = assemble(method, kernel, delta, m, beta_max)
    A = band_to_sparse(B).tocsc()
    rhs = problem.f(x)
    shift = 0.0
    if route is None:
        if not (problem.left == 0 and problem.right == 0):
            raise ValueError("inhomogeneous data need route='lifting' or 'modified_gradient'")
        if method == "morris":
            rhs[[0, -1]] = 0.0
    elif method != "proposed":
        raise ValueError(f"route={route!r} is defined for method 'proposed' only, got {method!r}")
    elif route == "lifting":
        shift = problem.left + (problem.right - problem.left) * x     # u = phi + v, phi'' = 0
    elif route == "modified_gradient":
        rhs = rhs + boundary_source(x, delta, kernel, problem.left, problem.right)
    else:
        raise ValueError(f"route must be 'lifting' or 'modified_gradient', got {route!r}")
    return x, shift + np.asarray(spla.spsolve(A, rhs))

"""Direct banded solves of the discrete nonlocal Dirichlet problems."""

from __future__ import annotations


from .kernels import Kernel
from .operators import BETA_MAX, assemble, boundary_source, solve_band
from .problems import Problem

ROUTES = ("lifting", "modified_gradient")


def solve(method: str, kernel: Kernel, delta: float, m: int, problem: Problem,
          route: str | None = None, beta_max: float = BETA_MAX):
    """Nodal solution u_h of one method on the grid h = delta/m.

    Parameters
    ----------
    method, kernel, delta, m
        See :func:`operators.assemble`.
    problem : Problem
        Homogeneous data (left = right = 0) for every method; inhomogeneous data only
        for ``proposed`` with ``route``:

        * ``"lifting"``: u = phi + v with phi the linear interpolant of the data and
          N v = f + phi'' = f (section 4.1; phi'' = 0);
        * ``"modified_gradient"``: G_delta built from u - a and b - u (end of section 4.1),
          i.e. N u = f + u_bc b_delta (d + delta) in the layers.

    Returns
    -------
    x, u_h : ndarray, shape (N+1,)
    """
    x, B = assemble(method, kernel, delta, m, beta_max)
    rhs = problem.f(x)
    homogeneous = problem.left == 0 and problem.right == 0
    if route is None:
        if not homogeneous:
            raise ValueError("inhomogeneous data need route='lifting' or 'modified_gradient'")
        if method == "morris":
            rhs[[0, -1]] = 0.0
        return x, solve_band(B, rhs)
    if method != "proposed":
        raise ValueError(f"route={route!r} is defined for method 'proposed' only, got {method!r}")
    if route == "lifting":
        phi = problem.left + (problem.right - problem.left) * x
        return x, phi + solve_band(B, rhs)
    if route == "modified_gradient":
        rhs = rhs + boundary_source(x, delta, kernel, problem.left, problem.right)
        return x, solve_band(B, rhs)
    raise ValueError(f"route must be one of {ROUTES}, got {route!r}")

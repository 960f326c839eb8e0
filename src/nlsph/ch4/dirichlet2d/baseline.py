"""Baseline a user would write for §4.2.1: the whole system as one scipy.sparse matrix, direct solve.

The matrix is the project's discretization (same bulk stencil, same near-hole rows);
only the way of applying and inverting it differs: every bulk row is stored
explicitly (about pi (delta/h + 1)^2 entries per row) and the system is factorised
by SuperLU instead of being applied by FFT and solved by preconditioned GMRES.
Memory grows with the fill-in of the factorisation, so this is meant for the coarse
levels (delta >= 0.1 at h = delta/4, delta/8).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .solver import Discretization

#: SuperLU's column ordering. Of scipy's four, the minimum-degree ordering of A^T A was the
#: fastest on these matrices (delta = 0.4, N = 80, 5143 unknowns, 1.2 M entries, two
#: sessions' measurements): 2.5-3.9 s per method against 4.6-6.2 s for the default COLAMD,
#: 5.2/3.5 s for MMD_AT_PLUS_A and 2.9-4.6 s for NATURAL, with solutions equal to 2e-14.
#: The baseline is meant to be the best a user gets from scipy.sparse's direct solver, so
#: that the speed-up reported against it is not flattered by a default.
PERMC_SPEC = "MMD_ATA"


def sparse_matrix(D: Discretization) -> sp.csr_matrix:
    """The operator of ``D`` as a CSR matrix (n_unknowns, n_unknowns).

    Bulk rows: d_bulk on the diagonal minus the bulk stencil at the periodic
    neighbours; rows of ``D.near``: the sparse near-hole rows ``D.S``.
    """
    N, idx, pos = D.N, D.idx, D.pos
    n = idx.size
    bulk = np.ones(n, bool)
    bulk[D.near] = False
    rows_b = np.flatnonzero(bulk)
    gi, gj = np.divmod(idx[rows_b], N)
    cols = pos[((gi[:, None] + D.I_bulk[None, :, 0]) % N) * N + (gj[:, None] + D.I_bulk[None, :, 1]) % N]
    if np.any(cols < 0):
        raise RuntimeError("a bulk stencil reaches a node of U")
    B = sp.csr_matrix((np.broadcast_to(-D.W_bulk, cols.shape).ravel(),
                       (np.repeat(rows_b, D.I_bulk.shape[0]), cols.ravel())), shape=(n, n))
    B = B + sp.csr_matrix((np.full(rows_b.size, D.d_bulk), (rows_b, rows_b)), shape=(n, n))
    Sn = D.S.tocoo()
    near = sp.csr_matrix((Sn.data, (D.near[Sn.row], Sn.col)), shape=(n, n))
    return (B + near).tocsr()


def solve_direct(method: str, delta: float, N: int, f=None):
    """Assemble one (method, delta, N) case as a sparse matrix and solve it by SuperLU
    (ordering :data:`PERMC_SPEC`).

    Parameters
    ----------
    method : {"proposed", "morris", "constant"}
    delta : float
        Horizon.
    N : int
        Grid nodes per side of the periodic square (h = 4/N).
    f : callable (x1, x2) -> ndarray, optional
        Source; the manufactured source of ``manufactured.py`` by default.

    Returns
    -------
    u : ndarray, shape (n_unknowns,)
        Nodal solution on the nodes of Ω, in the order of ``Discretization(...).idx``.
    D : Discretization
        The assembled discretization (nodes ``D.x``).

    Notes
    -----
    Same linear system as :meth:`Discretization.solve`, which agrees with this to its
    GMRES tolerance (rtol 1e-10 on the residual).

    Examples
    --------
    >>> u, D = solve_direct("proposed", 0.2, 80)   # doctest: +SKIP
    """
    from . import manufactured as mf

    D = Discretization(method, delta, N)
    f = mf.source if f is None else f
    b = f(D.x[:, 0], D.x[:, 1])
    A = sparse_matrix(D).tocsc()
    u = spla.splu(A, permc_spec=PERMC_SPEC).solve(b)
    return u, D

"""Particle schemes of the chapter-4 Dirichlet closures (beyond the thesis): exactness, ghosts, cap, orders."""

import numpy as np
import pytest

from nlsph.ch4.experiments import dirichlet_particles_1d as p1
from nlsph.ch4.experiments import dirichlet_particles_2d as p2
from nlsph.ch4.particles import layouts as lo
from nlsph.ch4.particles import schemes as sc


def _set_1d(N, delta, amplitude=0.0, seed=0, kernel="linear"):
    x, V = lo.particles_1d(N, amplitude, np.random.default_rng(seed))
    xg, VY = lo.ghosts_1d(N, delta)
    k = lo.get_kernel(1, kernel)
    return x[:, None], V, xg[:, None], VY, k, lo.lattice_normalization(k, delta, 1.0 / N)


@pytest.mark.parametrize("kernel", ["constant", "linear"])
def test_uniform_bulk_exact_on_quadratics_1d(kernel):
    # lattice-normalised particle sums give -u'' of a quadratic exactly, as the grid collocation
    X, V, _, _, k, c = _set_1d(80, 0.1, kernel=kernel)
    B, _ = sc.bulk_matrix(X, V, 0.1, k, c, sc.Wall1D())
    u = 3 * X[:, 0] ** 2 - X[:, 0]
    bulk = (X[:, 0] > 0.1 + 1e-12) & (X[:, 0] < 0.9 - 1e-12)
    assert np.abs(B @ u - (-6.0))[bulk].max() < 1e-9


def test_uniform_bulk_exact_on_quadratics_2d():
    N, delta = 40, 0.4
    X, V = lo.particles_2d(N, 0.0, None)
    k = lo.get_kernel(2, "linear")
    c = lo.lattice_normalization(k, delta, lo.L_BOX / N)
    B, _ = sc.bulk_matrix(X, V, delta, k, c, sc.Hole2D())
    u = X[:, 0] ** 2 + 2 * X[:, 1] ** 2 + X[:, 0] * X[:, 1]
    r = np.hypot(X[:, 0], X[:, 1])
    inner = (r > 1 + delta) & (np.abs(X).max(axis=1) < 2 - delta)   # no hole, no periodic wrap
    assert np.abs(B @ u - (-6.0))[inner].max() < 1e-9


def test_morris_exact_on_linear_functions_uniform_1d():
    # ghost values -(d_g/d_i) u_i continue u = x exactly on the lattice: N u = -u'' = 0
    X, V, Y, VY, k, c = _set_1d(40, 0.1)
    A = sc.assemble("morris", X, V, Y, VY, 0.1, k, c, sc.Wall1D()).A
    left = X[:, 0] < 0.3
    assert np.abs(A @ X[:, 0])[left].max() < 1e-9
    Ac = sc.assemble("morris_capped", X, V, Y, VY, 0.1, k, c, sc.Wall1D()).A
    assert np.abs(Ac @ X[:, 0])[left].max() > 1.0          # the cap breaks it


def test_ghost_distances():
    g = sc.Hole2D()
    X = np.array([[1.5, 0.0], [1.5, 0.0]])
    Y = np.array([[0.8, 0.3], [0.8, 0.3]])
    assert np.allclose(g.ghost_distance(X, Y, "tangent"), 0.2)
    assert np.allclose(g.ghost_distance(X, Y, "radial"), 1.0 - np.hypot(0.8, 0.3))
    assert np.allclose(g.fluid_distance(X), 0.5)
    w = sc.Wall1D()
    assert np.allclose(w.ghost_distance(np.array([[0.1], [0.9]]), np.array([[-0.05], [1.07]]), "tangent"),
                       [0.05, 0.07])
    assert np.allclose(w.fluid_distance(np.array([[0.1], [0.9]])), [0.1, 0.1])
    Yg, _ = lo.ghosts_2d(40, 0.3)
    r = np.hypot(Yg[:, 0], Yg[:, 1])
    assert (r <= 1).all() and (r > 1 - 0.3 - 0.1).all()
    xg, _ = lo.ghosts_1d(40, 0.1)
    assert np.isclose(xg[xg < 0].min(), -0.1125) and (xg[xg > 0] > 1).all()


def test_morris_capped_beta_at_most_1_5():
    X, V, Y, VY, k, c = _set_1d(100, 0.1, amplitude=0.3, seed=3)
    geom = sc.Wall1D()
    bulk = sc.bulk_matrix(X, V, 0.1, k, c, geom)
    ghost = {m: (sc.assemble(m, X, V, Y, VY, 0.1, k, c, geom, bulk).A - bulk[0]).diagonal()
             for m in ("constant", "morris", "morris_capped")}
    assert (ghost["morris_capped"] <= 1.5 * ghost["constant"] * (1 + 1e-12)).all()
    assert (ghost["morris"] > 1.5 * ghost["constant"] * (1 + 1e-6)).any()
    assert (ghost["morris_capped"] >= ghost["constant"] * (1 - 1e-12)).all()


def test_check_rejects_non_integer_grids():
    cfg = {"methods": ["morris"], "layouts": ["uniform"], "seeds": [0],
           "fixed": [{"ratio": 3, "deltas": [0.07]}]}
    with pytest.raises(ValueError, match="not an integer"):
        p1.check("dirichlet_particles_1d", cfg)
    with pytest.raises(ValueError, match="morris_radial"):
        p1.check("dirichlet_particles_1d", {**cfg, "methods": ["morris_radial"],
                                            "fixed": [{"ratio": 4, "deltas": [0.1]}]})


# fitted orders on uniform particles, delta/h = 4, delta = 0.1, 0.05, 0.025 (continuum orders:
# Morris 2, capped Morris and constant 1; proposed at least 2 once the far-arc cells are
# weighted: its layer truncation error decreases on particles, measured 2.3 on these levels)
WINDOWS = {"morris": (1.7, 2.3), "proposed_volfrac": (1.8, 3.0), "constant": (0.8, 1.2),
           "morris_capped": (0.8, 1.2)}


def test_fitted_orders_uniform_1d():
    cfg = {"kernel": "linear", "methods": list(WINDOWS), "layouts": ["uniform"], "seeds": [0],
           "fixed": [{"ratio": 4, "deltas": [0.1, 0.05, 0.025]}], "continuum_m": 16}
    ds = p1.run(cfg)
    for m, (lo_, hi) in WINDOWS.items():
        e = ds.error.sel({"method": m, "layout": "uniform", "ratio": "4"}).values
        order = np.polyfit(np.log(ds.delta.values), np.log(e), 1)[0]
        assert lo_ <= order <= hi, (m, order)
    # the particle solution of Morris matches the continuum solution to a few % of its error
    assert float(ds.discretization_share.sel({"method": "morris", "layout": "uniform", "ratio": "4"}).max()) < 0.1


def test_2d_level_symmetry_and_variants():
    cfg = {"kernel": "linear", "methods": ["proposed", "morris", "morris_radial", "morris_capped"],
           "layouts": ["uniform"], "seeds": [0], "fixed": [{"ratio": 2, "deltas": [0.4]}]}
    p2.check("dirichlet_particles_2d", cfg)
    ds = p2.run_level(list(p2.levels(cfg).values())[0])
    asym = ds.asymmetry.sel({"layout": "uniform"})
    assert float(asym.sel({"method": "morris"})) < 1e-12 and float(asym.sel({"method": "proposed"})) > 1e-3
    e = ds.error.sel({"layout": "uniform"})
    assert np.isfinite(e.values).all()
    assert float(e.sel({"method": "morris_radial"})) != float(e.sel({"method": "morris"}))
    assert float(ds.max_ratio.sel({"layout": "uniform", "method": "morris"})) > 1.0


def test_shared_pieces_give_the_same_matrices_and_count_in_the_boundary_time():
    # a particle set computes the ghost search and the proposed geometry once for all methods;
    # the matrices are those assemble builds alone, and their time is booked to each method
    N, delta = 40, 0.4
    X, V = lo.particles_2d(N, 0.2, np.random.default_rng(1))
    Y, VY = lo.ghosts_2d(N, delta)
    k = lo.get_kernel(2, "linear")
    c = lo.lattice_normalization(k, delta, lo.L_BOX / N)
    geom = sc.Hole2D()
    bulk = sc.bulk_matrix(X, V, delta, k, c, geom)
    ghosts = sc.ghost_pairs(X, Y, VY, delta, k, c, geom)
    prop = sc.proposed_geometry(X, delta, geom, bulk)
    for m in sc.METHODS_2D:
        alone = sc.assemble(m, X, V, Y, VY, delta, k, c, geom, bulk)
        shared = sc.assemble(m, X, V, Y, VY, delta, k, c, geom, bulk, ghosts, prop)
        assert (alone.A != shared.A).nnz == 0, m
        piece = prop.time if m.startswith("proposed") else ghosts.time
        assert shared.time_boundary >= piece > 0, m
        if m.startswith("proposed"):
            assert shared.time_distances == prop.time


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_rowdot_is_numpy_row_sum_bit_for_bit(dim):
    rng = np.random.default_rng(dim)
    a, b = rng.standard_normal((5000, dim)), rng.standard_normal((5000, dim))
    for x, y in ((a, b), (a, a), (a[::2], b[1::2])):
        assert (sc.rowdot(x, y).view(np.int64) == np.sum(x * y, axis=1).view(np.int64)).all()


def test_skew_norm_is_the_sparse_product_formula_bit_for_bit():
    # skew_norm scales A's entries instead of forming diag(V) A by a sparse product; the
    # norm must be the textbook one's to the last bit (the archive's asymmetry values)
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    def reference(A, V):
        M = sp.diags(V) @ A
        return float(spla.norm(M - M.T))

    X, V = lo.particles_2d(40, 0.3, np.random.default_rng(3))
    Y, VY = lo.ghosts_2d(40, 0.4)
    k = lo.get_kernel(2, "linear")
    c = lo.lattice_normalization(k, 0.4, lo.L_BOX / 40)
    geom = sc.Hole2D()
    bulk = sc.bulk_matrix(X, V, 0.4, k, c, geom)
    for m in sc.METHODS_2D:
        A = sc.assemble(m, X, V, Y, VY, 0.4, k, c, geom, bulk).A
        assert sc.skew_norm(A, V) == reference(A, V), m
    x, V1, xg, VY1, k1, c1 = _set_1d(50, 0.1, 0.3)
    A1 = sc.assemble("proposed", x, V1, xg, VY1, 0.1, k1, c1, sc.Wall1D()).A
    assert sc.skew_norm(A1, V1) == reference(A1, V1) > 0
    # unsorted columns: the same value as the product formula
    rng = np.random.default_rng(0)
    i, j = rng.integers(0, 30, 400), rng.integers(0, 30, 400)
    R = sp.csr_matrix((rng.standard_normal(400), (i, j)), shape=(30, 30))
    R.has_canonical_format = False
    R.indices, R.data = R.indices.copy(), R.data.copy()
    for r in range(30):                     # reverse each row's columns: unsorted, canonical no more
        a, b = R.indptr[r], R.indptr[r + 1]
        R.indices[a:b], R.data[a:b] = R.indices[a:b][::-1], R.data[a:b][::-1]
    R.has_sorted_indices = False
    Vr = rng.uniform(0.5, 2.0, 30)
    before = R.indices.copy()
    assert sc.skew_norm(R, Vr) == reference(R, Vr)
    assert (R.indices == before).all()      # the caller's matrix is left as it was


@pytest.mark.parametrize(("N", "coarse"), [(120, 500), (30, None)])
def test_v_cycle_is_pyamg_preconditioner_bit_for_bit(N, coarse):
    # the preconditioner skips only the residual norms pyamg's solve computes around the
    # cycle: its output is the same array of doubles, on a multilevel and a one-level hierarchy
    import pyamg

    delta = 8.0 / N                 # delta/h = 2: N = 120 gives three levels with max_coarse=500
    X, V = lo.particles_2d(N, 0.3, np.random.default_rng(2))
    Y, VY = lo.ghosts_2d(N, delta)
    k = lo.get_kernel(2, "linear")
    c = lo.lattice_normalization(k, delta, lo.L_BOX / N)
    A = sc.assemble("morris", X, V, Y, VY, delta, k, c, sc.Hole2D()).A
    np.random.seed(0)                # pyamg's spectral-radius estimate draws from it
    ml = pyamg.smoothed_aggregation_solver(A, **(sc.AMG_OPTIONS | {"max_coarse": coarse or A.shape[0]}))
    assert len(ml.levels) >= 3 if coarse else len(ml.levels) == 1
    b = np.random.default_rng(3).standard_normal(A.shape[0])
    ref = ml.aspreconditioner(cycle="V").matvec(b)
    assert np.array_equal(sc.v_cycle(ml, b), ref)
    if coarse:                       # amg_preconditioner builds the same hierarchy
        np.random.seed(0)
        M = sc.amg_preconditioner(A)
        assert np.array_equal(M.matvec(b), ref)
        u, it = sc.solve_gmres(A, np.ones(A.shape[0]), M, rtol=1e-8)
        assert np.linalg.norm(A @ u - 1.0) <= 1e-8 * np.sqrt(A.shape[0]) and it > 0


def test_dense_levels_use_jacobi_and_agree_with_the_amg_route(monkeypatch):
    # at delta/h = 8 (about 200 neighbours per row) the level is preconditioned by diagonal
    # scaling, not AMG; its errors are those of the AMG-preconditioned solve of the same
    # systems at a tighter tolerance (what the level computed before the switch)
    from nlsph.ch4.dirichlet2d import manufactured as mf

    cfg = {"kernel": "linear", "methods": ["proposed", "constant", "morris"], "layouts": ["perturbed_0.3"],
           "seeds": [0], "fixed": [{"ratio": 8, "deltas": [0.5]}]}
    p2.check("dirichlet_particles_2d", cfg)
    lv = list(p2.levels(cfg).values())[0]
    X, V = lo.particles_2d(lv["N"], 0.3, np.random.default_rng(0))
    Y, VY = lo.ghosts_2d(lv["N"], 0.5)
    k = lo.get_kernel(2, "linear")
    c = lo.lattice_normalization(k, 0.5, lo.L_BOX / lv["N"])
    f, u_ex = mf.source(X[:, 0], X[:, 1]), mf.exact(X[:, 0], X[:, 1])
    mats = {m: sc.assemble(m, X, V, Y, VY, 0.5, k, c, sc.Hole2D()).A for m in cfg["methods"]}
    M = sc.amg_preconditioner(mats["constant"])
    ref = {m: np.abs(sc.solve_gmres(A, f, M, rtol=1e-12)[0] - u_ex).max() for m, A in mats.items()}
    used = []
    monkeypatch.setattr(sc, "amg_preconditioner", lambda A: used.append("amg"))
    jac = sc.jacobi_preconditioner
    monkeypatch.setattr(sc, "jacobi_preconditioner", lambda A: used.append("jacobi") or jac(A))
    ds = p2.run_level(lv)
    assert used == ["jacobi"] * 3
    for m in cfg["methods"]:
        sel = {"method": m, "layout": "perturbed_0.3"}
        assert float(ds.error.sel(sel)) == pytest.approx(ref[m], rel=1e-6), m
        assert float(ds.iterations.sel(sel)) > 20, m     # diagonal scaling, not a V-cycle


def test_jacobi_threshold_keeps_amg_below_ratio_8(monkeypatch):
    cfg = {"kernel": "linear", "methods": ["constant"], "layouts": ["uniform"], "seeds": [0],
           "fixed": [{"ratio": 4, "deltas": [0.5]}]}
    monkeypatch.setattr(sc, "jacobi_preconditioner", lambda A: pytest.fail("Jacobi below delta/h = 8"))
    ds = p2.run_level(list(p2.levels(cfg).values())[0])
    assert np.isfinite(float(ds.error.squeeze()))

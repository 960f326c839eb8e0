"""Fast solvers and baselines of chapter 4 agree with tight direct solves of the same systems."""
import numpy as np
import pytest

from nlsph.ch4.dirichlet1d.baseline import solve_sparse
from nlsph.ch4.dirichlet1d.kernels import get_kernel
from nlsph.ch4.dirichlet1d.problems import HOMOGENEOUS, INHOMOGENEOUS
from nlsph.ch4.dirichlet1d.solve import solve
from nlsph.ch4.dirichlet2d import manufactured as mf
from nlsph.ch4.dirichlet2d.baseline import solve_direct, sparse_matrix
from nlsph.ch4.dirichlet2d.solver import Discretization


@pytest.mark.parametrize("method", ["proposed", "constant", "morris", "morris_capped"])
@pytest.mark.parametrize("kernel", ["constant", "linear"])
def test_1d_sparse_baseline_equals_banded_solve(method, kernel):
    k = get_kernel(kernel)
    x, u = solve(method, k, 0.05, 16, HOMOGENEOUS)
    xb, ub = solve_sparse(method, k, 0.05, 16, HOMOGENEOUS)
    assert np.array_equal(x, xb)
    assert np.abs(u - ub).max() < 1e-10 * np.abs(u).max()     # two LU orderings: rounding x condition


@pytest.mark.parametrize("route", ["lifting", "modified_gradient"])
def test_1d_sparse_baseline_inhomogeneous_routes(route):
    k = get_kernel("constant")
    _, u = solve("proposed", k, 0.1, 16, INHOMOGENEOUS, route)
    _, ub = solve_sparse("proposed", k, 0.1, 16, INHOMOGENEOUS, route)
    assert np.abs(u - ub).max() < 1e-12 * np.abs(u).max()


@pytest.mark.parametrize("method", ["proposed", "morris", "constant"])
def test_2d_sparse_matrix_is_the_operator(method):
    D = Discretization(method, 0.2, 80)
    A = sparse_matrix(D)
    v = np.random.default_rng(1).standard_normal(D.idx.size)
    assert np.abs(A @ v - D.matvec(v)).max() < 1e-12 * np.abs(A @ v).max()


@pytest.mark.parametrize("method", ["proposed", "morris", "constant"])
def test_2d_preconditioned_gmres_equals_direct_solve(method):
    ub, D0 = solve_direct(method, 0.2, 80)
    D = Discretization(method, 0.2, 80)
    u = D.solve(mf.source(D.x[:, 0], D.x[:, 1]))
    assert np.abs(u - ub).max() < 1e-8 * np.abs(ub).max()
    assert D.info["iterations"] < 40
    for key in ("assemble_s", "precond_setup_s", "operator_apply_s", "solve_s", "n_unknowns"):
        assert key in D.info


def test_2d_amg_option_agrees():
    D = Discretization("proposed", 0.2, 80)
    f = mf.source(D.x[:, 0], D.x[:, 1])
    u = D.solve(f)
    ua = D.solve(f, precond="amg")
    assert np.abs(u - ua).max() < 1e-8 * np.abs(u).max()
    with pytest.raises(ValueError, match="kind"):
        D.preconditioner("jacobi")


@pytest.mark.parametrize("method", ["proposed", "morris", "constant"])
def test_2d_image_preconditioner_equals_direct_solve_to_gmres_tolerance(method):
    """The default (Kelvin image) preconditioner's solution is the direct one to what rtol allows.

    ||u - u_direct|| <= ||A^-1|| ||f - A u|| <= ||A^-1|| rtol ||f|| (2-norms); ||A^-1|| by
    inverse iteration with the LU (a lower bound, hence the factor 2).
    """
    import scipy.sparse.linalg as spla

    rtol = 1e-10
    D = Discretization(method, 0.4, 40)
    f = mf.source(D.x[:, 0], D.x[:, 1])
    u = D.solve(f, rtol=rtol)
    assert D.info["precond"] == "image"
    A = sparse_matrix(D).tocsc()
    lu = spla.splu(A)
    ub = lu.solve(f)
    assert np.linalg.norm(f - A @ u) <= rtol * np.linalg.norm(f)
    v = np.random.default_rng(0).standard_normal(f.size)
    for _ in range(30):                      # ||A^-1||_2^2: power iteration on (A^T A)^-1
        v = lu.solve(lu.solve(v / np.linalg.norm(v)), trans="T")
    inv_norm = np.sqrt(np.linalg.norm(v))
    assert np.linalg.norm(u - ub) <= 2.0 * inv_norm * rtol * np.linalg.norm(f)


@pytest.mark.parametrize("method", ["proposed", "morris", "constant"])
def test_2d_image_preconditioner_iterations_do_not_grow_with_the_mesh(method):
    """Halving delta and h (h = delta/4): at most one more iteration with the Kelvin image
    preconditioner, and at most 10 at delta = 0.1 (the zero extension, "fft", needs 10-11
    at delta = 0.2 and 13-14 at delta = 0.1 on these grids)."""
    its = {}
    for delta, N in ((0.2, 80), (0.1, 160)):
        D = Discretization(method, delta, N)
        D.solve(mf.source(D.x[:, 0], D.x[:, 1]))
        its[delta] = D.info["iterations"]
    assert its[0.1] <= its[0.2] + 1, its
    assert its[0.1] <= 10, its


def test_1d_benchmark_times_its_experiments_and_skips_the_block_s_others(tmp_path):
    """``make benchmark`` runs it on the whole ch4_1d block, which also holds experiments
    it does not time (stress tests, work-precision, particles): it must skip those."""
    import pandas as pd
    import yaml

    from nlsph.ch4.dirichlet1d import benchmark
    from conftest import load_config

    block = load_config("quick.yaml")["ch4_1d"]
    assert {"stress_boundary", "dirichlet_1d_truncation"} <= set(block)
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"ch4_1d": {k: block[k] for k in ("stress_boundary",
                                                                    "dirichlet_1d_truncation")}}))
    benchmark.main(cfg, tmp_path / "b.csv")
    df = pd.read_csv(tmp_path / "b.csv")
    assert list(df.job) == ["dirichlet_1d_truncation", "total"]
    assert (df.wall_s > 0).all() and (df.cpu_s > 0).all()


def test_2d_work_precision_rows_carry_the_baselines_error():
    from nlsph.ch4.dirichlet2d.work import work_precision
    from nlsph.analysis.workprecision import dataset

    rows = work_precision([0.4], h_ratio=2, methods=["proposed", "morris"], repeats=1,
                          baseline_max_unknowns=10**6)
    for r in rows:
        assert r["baseline_difference"] < 1e-8                  # the same system, GMRES rtol 1e-10
        assert abs(r["baseline_error"] - r["error"]) <= r["baseline_difference"] + 1e-15
    ds = dataset([dict(r, size=r["delta"], time_spread_s=r["spread_s"]) for r in rows], "delta", "2D",
                 "scipy.sparse direct solve", 1)
    assert np.isfinite(ds.baseline_error.values).all() and np.isfinite(ds.speedup_over_baseline.values).all()


@pytest.mark.parametrize("method", ["proposed", "morris", "constant", "morris_capped", "morris_radial"])
def test_2d_near_rows_in_blocks_are_the_all_at_once_matrix(method):
    # the blocked assembly (bounded temporaries) must give the same matrix, bit for bit:
    # block sizes that leave some blocks without a node of the delta-layer
    whole = Discretization(method, 0.2, 80, chunk=None)
    for chunk in (97, 1000):
        parts = Discretization(method, 0.2, 80, chunk=chunk)
        assert parts.near.size > 2 * 97
        for a in ("indptr", "indices", "data"):
            assert np.array_equal(getattr(whole.S, a), getattr(parts.S, a)), a
        for k in ("near_moment_residual", "near_min_weight_ratio", "strip_moment_residual"):
            assert whole.info.get(k) == parts.info.get(k), k

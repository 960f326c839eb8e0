"""The claims ledger: every numbered result of thesis chapters 2-4, what tests it, and its outcome.

Claims are data (like kernels): :data:`LEDGER` lists one :class:`Claim` per numbered
result of chapters 2-4 (Theorems 1-12, Propositions 1-12, Lemmas 1-21, Remarks 1-5,
Figures 2.1-2.5, the table of §4.2.1 and its Morris claim, the assumptions (A2), (A2s),
(A3)) and one per question this project asks beyond the thesis (capped Morris, the
radial ghost distance, particle layouts, stress tests, work-precision, ...).  Each
entry says what the result states, in this project's words, and which results test it:

* :class:`Series` -- fitted series of a rate table ``results/tables/<table>.csv``,
  chosen by a filter over the series label (``"method=morris, layout!=uniform"``,
  the labels of ``results/summary.csv``), with the order the claim predicts and a
  window;
* :class:`Check` -- a condition on the rows of any table (``"(a2_ok).all()"``), for
  bounds, identities and assumptions that are not convergence orders.

:func:`evaluate` reads the tables (never the tables' own verdicts) and gives every
claim an outcome (:data:`OUTCOMES`); :func:`write_claims` writes ``results/claims.csv``,
``results/claims.md`` and ``results/claims_series.csv`` (one row per fitted series:
the claim it belongs to, its orders and its status).  The README block ``claims`` and
the first page of the HTML report render the same table (:func:`claims_markdown`).

The rule for pre-asymptotic levels
----------------------------------
A series is judged on its finest levels: the least-squares order over the finest
three levels (all levels when there are three or fewer) must lie in the window, and
the last level-to-level order must be at least half the predicted order (the stall
check: errors that stop falling, e.g. observed orders 1.80, 0.44, 0.06, do not pass
whatever the fit over the finest levels gives).  The fit over all levels is kept
beside it in every output, so a pre-asymptotic transient (dynamic Navier at
lambda_L = 100: 1.27-1.56 over seven levels, 1.01-1.11 over the finest three) stays
visible.  Orders <= 0 (truncation errors that are O(1) or O(1/delta) in the layer)
have no stall check.

Outcomes
--------
Thesis claims: ``holds`` (every series in its window, every check true);
``holds, sharper than stated`` (an upper bound beaten: every series faster than the
stated order, or a check's sharper form true, e.g. |lambda| <= |xi| where
2 sqrt(2)|xi| is stated); ``refuted`` (a series below its window or stalled, a check
false, or -- for a claim that an order is *lost* (``exact``) -- a series faster than
the stated order; the measured value and the reason are given); ``not measurable``
(existence statements and remarks about proofs; the reason is given);
``not yet measured`` (nothing in the archive tests it yet).
Questions beyond the thesis are compared with the prediction the project states
for them and are reported as findings, never counted against the thesis:
``as predicted``, ``faster than predicted``, ``partly as predicted``, ``not as
predicted``, ``finding`` (no numerical prediction: the verdicts are listed).

Connecting a new experiment
---------------------------
A claim waiting for an experiment lists it in ``pending`` (e.g. ``pending=("stationary",)``)
and reads ``not yet measured`` while no test names an existing table.  When the
experiment and its rate table ``results/tables/<name>.csv`` exist, add a
``Series("<name>", "<filter>", expected=...)`` (or a :class:`Check`) to the claim's
``tests`` and drop the name from ``pending``; ``tests/test_claims.py`` then requires
every fitted series of the new table to belong to exactly one claim, and every test
to name an existing table and match at least one series or row.

Where the outcomes appear
-------------------------
``results/claims.{csv,md,html}``, the README block ``claims``, the first page of the
HTML report (block ``claims-rst`` of ``workflow/report/workflow.rst``) and, in the
report, every table and figure caption (the claims its tables test, with their
outcomes: :func:`nlsph.publish.report.claims_summary`).  The netCDF results do not
carry outcomes: they are written before the claims are evaluated, and a ledger edit
must not rerun an experiment; each keeps the thesis result it reproduces in its
``thesis_reproduces`` attribute.

``python -m nlsph.publish.claims [RESULTS]`` writes the three files into RESULTS.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from nlsph.ch4.particles.experiments import EXPECTED_ORDER_1D, EXPECTED_ORDER_2D

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["OUTCOMES", "Series", "Check", "Claim", "LEDGER", "claims", "get", "matches", "assess",
           "table_series", "evaluate", "fitted_series", "ownership", "problems", "outcome_counts", "claims_markdown", "readme_block", "rst_block",
           "write_claims", "job", "main"]

THESIS_OUTCOMES = ("holds", "holds, sharper than stated", "refuted", "not measurable",
                   "not yet measured")
QUESTION_OUTCOMES = ("as predicted", "faster than predicted", "partly as predicted",
                     "not as predicted", "finding", "not yet measured")
OUTCOMES = THESIS_OUTCOMES + QUESTION_OUTCOMES[:-1]
KINDS = ("rate", "convergence", "bound", "identity", "well-posedness", "qualitative", "assumption")
FINEST = 3                      # levels of the finest-level fit


@dataclass(frozen=True)
class Series:
    """Fitted series of ``results/tables/<table>.csv`` that test a claim.

    ``where``: comma-separated ``key=value`` / ``key!=value`` parts over the series label
    ("" = every series). ``expected``: the predicted order, or ``{column: {value: order}}``,
    or None for the table's ``expected_order``. ``window``: absolute bounds of the order,
    or None for the table's window moved to ``expected``. ``owns``: False for a claim
    (a thesis figure) that cites series another claim owns.
    """

    table: str
    where: str = ""
    expected: float | dict | None = None
    window: tuple | None = None
    note: str = ""
    owns: bool = True


@dataclass(frozen=True)
class Check:
    """A condition on rows of ``results/tables/<table>.csv``.

    ``query``: pandas query selecting the rows ("" = all). ``holds``: an expression over
    the selected columns (pandas Series) that must be True, e.g. ``"(a2_ok).all()"``;
    None for a question without a numerical prediction (the table's verdicts are
    listed). ``sharper``: optional expression that, when True, says an upper bound is
    beaten (``sharper_says``: that in words). ``says``: the check in words.
    """

    table: str
    says: str
    holds: str | None = None
    query: str = ""
    sharper: str = ""
    sharper_says: str = ""


@dataclass(frozen=True)
class Claim:
    """One numbered thesis result (``question=False``) or one question beyond the thesis."""

    id: str
    section: str
    kind: str
    statement: str
    tests: tuple = ()
    how: str = ""
    reason: str = ""            # not measurable: why; refuted: why the thesis' argument fails
    pending: tuple = ()         # experiments still to be added (the claim reads "not yet measured")
    exact: bool = False         # the claim says an order is lost: faster also refutes it
    question: bool = False
    prediction: str = ""        # for a question: what the project predicts
    figures: tuple = ()

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"claim {self.id}: kind must be one of {KINDS}, got {self.kind!r}")


# ----------------------------------------------------------------------------- the ledger
_NM_EXIST = "an existence and uniqueness statement: the Fourier solution exists mode by mode by construction"
_P2D = "the continuum order measured by dirichlet_2d (proposed 2, constant 1, morris 2, capped 1, radial 2)"

LEDGER: tuple[Claim, ...] = (
    # ---------------------------------------------------------------- chapter 2
    Claim("Remark 1", "2.1.2", "qualitative",
          "With the particle spacing fixed and delta below the nearest spacing, scheme (2.5) is the "
          "local upwind scheme.",
          (Check("stress_horizon", "delta = h^2/10 along the path: order 1 in h against the local solution",
                 "verdict.str.contains('as expected').all()", "case.str.contains('h2_10')"),),
          how="the horizon stress test at delta = h^2/10 (first order against the local solution)",
          figures=("fig_stress_horizon",)),
    Claim("Remark 2", "2.1.2", "identity",
          "The Model I weights are non-negative and sum_k (x_j - x_{j-k}) W_{k,j} = 1.",
          how="exact to rounding in the test suite (tests/test_ch2_weights.py); no archived result",
          pending=("weights_ch2",)),
    Claim("Lemma 1", "2.1.3", "bound",
          "The discrete Model I operator is O(h) from the continuum nonlocal one, uniformly in delta.",
          (Series("truncation", "quantity=lemma1", 1.0, (0.8, np.inf)),),
          how="truncation error of the scheme's operator against L^delta at the exact solution, "
              "stationary uniform, graded and jittered particles, every path (an upper bound: "
              "order >= 0.8 passes)", figures=("fig_truncation",)),
    Claim("Lemma 2", "2.1.3", "bound",
          "Model I is L-infinity stable, ||u^{n+1}|| <= (1 + dt||c'||)||u^n||, under dt||c||/h_min <= 1.",
          (Check("stress_cfl", "stable at every dt up to the CFL bound (Model I)",
                 "verdict.str.startswith('stable at dt/dt_bound <= 1').all()", "case.str.startswith('Model I,')"),),
          how="the CFL stress test: runs at multiples of the bound; the thresholds it reports "
              "are checked in the test suite against the closed form of one neighbour per particle "
              "(plain upwinding: dt_crit = h/c, tests/test_ch2_stationary.py)",
          figures=("fig_stress_cfl",)),
    Claim("Lemma 3", "2.1.3", "bound",
          "The discrete Model I operator is O(max(h, delta)) from the local (cu)_x.",
          (Series("truncation", "quantity=lemma3", 1.0, (0.8, np.inf)),), figures=("fig_truncation",)),
    Claim("Theorem 1", "2.1.3", "rate",
          "Scheme (2.5) on stationary particles: O(h + dt) to the nonlocal solution at fixed delta, "
          "and O(max(h, delta) + dt) to the local one.",
          (Series("stationary", "model=I", 1.0),),
          how="stationary uniform, graded and jittered particles (results/ch2/stationary.nc), time-"
              "extrapolated error so that the spatial order is fitted", figures=("fig_stationary",)),
    Claim("Theorem 2", "2.1.4", "rate",
          "Model I on moving particles, scheme (2.10): first order in h at fixed horizon and in "
          "max(h, delta) on the asymptotically compatible paths.",
          (Series("model1_fixed", "scheme=1", 1.0), Series("model1_ac", "scheme=1", 1.0)),
          figures=("fig2_1", "fig2_2")),
    Claim("Theorem 3", "2.1.4", "rate",
          "As Theorem 2 for scheme (2.12) (the Lagrangian form).",
          (Series("model1_fixed", "scheme=2", 1.0), Series("model1_ac", "scheme=2", 1.0)),
          figures=("fig2_1", "fig2_2")),
    Claim("Lemma 4", "2.2.2", "bound",
          "The Model II normalisation satisfies 0 <= N_{j,delta} - 1 <= C h/delta, with the moment "
          "identities (2.16).",
          how="checked in the test suite (tests/test_ch2_weights.py); no archived result",
          pending=("weights_ch2",)),
    Claim("Lemma 5", "2.2.3", "bound",
          "Model II consistency to the nonlocal operators: O(h) + O(h^2/delta) for A and "
          "O(h) + O(h^3/delta^2) for D.",
          (Series("truncation", "quantity=lemma5_A", 1.0, (0.8, np.inf)),
           Series("truncation", "quantity=lemma5_D", 1.0, (0.8, np.inf))), figures=("fig_truncation",)),
    Claim("Lemma 6", "2.2.3", "bound",
          "Model II is L-infinity stable under 2 dt mu/h_min <= 1.",
          (Check("stress_cfl", "stable at every dt up to the CFL bound (Model II)",
                 "verdict.str.startswith('stable at dt/dt_bound <= 1').all()", "case.str.startswith('Model II,')"),),
          how="the CFL stress test; its thresholds are checked in the test suite against the closed "
              "form of one neighbour per particle (tests/test_ch2_stationary.py)",
          figures=("fig_stress_cfl",)),
    Claim("Lemma 7", "2.2.3", "bound",
          "Model II consistency to the local operator: O(max(h, delta)).",
          (Series("truncation", "quantity=lemma7_A", 1.0, (0.8, np.inf)),
           Series("truncation", "quantity=lemma7_V", 1.0, (0.8, np.inf))), figures=("fig_truncation",)),
    Claim("Theorem 4", "2.2.3", "rate",
          "Scheme (2.18) on stationary particles: O(h + h^2/delta + h^3/delta^2 + dt) to the "
          "nonlocal solution, O(max(h, delta) + dt) to the local one.",
          (Series("stationary", "model=II", 1.0),), figures=("fig_stationary",)),
    Claim("Theorem 5", "2.2.4", "rate",
          "Model II on moving particles, scheme (2.21): first order in h at fixed horizon and in "
          "max(h, delta_bar) on the asymptotically compatible paths.",
          (Series("model2_fixed", "scheme=1", 1.0), Series("model2_ac", "scheme=1", 1.0)),
          figures=("fig2_3", "fig2_4")),
    Claim("Theorem 6", "2.2.4", "rate",
          "As Theorem 5 for scheme (2.23).",
          (Series("model2_fixed", "scheme=2", 1.0), Series("model2_ac", "scheme=2", 1.0)),
          figures=("fig2_3", "fig2_4")),
    Claim("Figure 2.1", "2.3.1", "qualitative",
          "Model I at fixed horizon delta = 0.2 converges at first order in h (both schemes).",
          (Series("model1_fixed", "", 1.0, owns=False),), figures=("fig2_1",)),
    Claim("Figure 2.2", "2.3.1", "qualitative",
          "Model I converges at first order along delta = 4h, sqrt(h), h^2.",
          (Series("model1_ac", "", 1.0, owns=False),), figures=("fig2_2",)),
    Claim("Figure 2.3", "2.3.2", "qualitative",
          "Model II (B-spline kernel) at fixed horizon converges at first order in h.",
          (Series("model2_fixed", "", 1.0, owns=False),), figures=("fig2_3",)),
    Claim("Figure 2.4", "2.3.2", "qualitative",
          "Model II converges at first order along delta_bar = 4h, sqrt(h), h^2.",
          (Series("model2_ac", "", 1.0, owns=False),), figures=("fig2_4",)),
    Claim("Figure 2.5", "2.3.3", "qualitative",
          "Model II is more accurate than Model I except on delta = sqrt(h) for the fully "
          "nonlocal schemes (2.12)/(2.23); both converge at first order.",
          (Check("model_comparison_accuracy", "Model II has the smaller error exactly off (sqrt(h), scheme 2)",
                 "(model_II_more_accurate.astype(str).str.lower().isin(['true', 'yes']) "
                 "== ~((path == 'sqrt_h') & (scheme == 2))).all()"),
           Series("model_comparison", "", 1.0)),
          figures=("fig2_5",)),
    # ---------------------------------------------------------------- chapter 3
    Claim("Lemma 8", "3.1.1", "identity",
          "The half-space gradient G^n reproduces the gradient of every affine function exactly.",
          how="exact on affine data in the test suite; no archived result", pending=("affine_ch3",)),
    Claim("Lemma 9", "3.1.3", "identity",
          "G^n, D^n and L^n are Fourier multipliers with symbols lambda, -conj(lambda), -|lambda|^2 "
          "given by the half-disk integrals.",
          (Check("symbol_bounds", "the symbol integrals by independent 2D quadrature agree with the "
                 "closed forms to 1e-10", "(quadrature_check < 1e-10).all()"),),
          figures=("fig3_symbol_map",)),
    Claim("Lemma 10", "3.1.3", "identity",
          "Im lambda = Lambda_delta(|xi|) xi/|xi|: isotropic and independent of n.",
          (Check("symbol_bounds", "the imaginary part is isotropic to 1e-10", "(im_anisotropy < 1e-10).all()"),),
          figures=("fig3_symbol_map",)),
    Claim("Theorem 7", "3.1.4", "bound",
          "C <= |lambda_delta^n(xi)| <= 2 sqrt(2)|xi| on Z^2 minus 0, with C independent of n, xi, delta.",
          (Check("symbol_bounds", "min |lambda| > 0 uniformly in delta, n and kernel; |lambda|/|xi| <= 2 sqrt 2",
                 "(min_abs > 0).all() and min_abs.min() >= 0.5 * min_abs.max() and upper_bound_ok.all()",
                 "op == 'half'", sharper="(max_ratio <= 1 + 1e-9).all()",
                 sharper_says="|lambda| <= |xi| for every mode, delta and kernel: 2 sqrt(2) is not needed"),),
          how="half-disk symbols of every registered kernel over the lattice modes and a grid of n",
          figures=("fig3_symbol_bounds", "fig_stress_coercivity")),
    Claim("Lemma 11", "3.2.1", "identity",
          "The Fourier system (3.11) of nonlocal Stokes has the unique solution (3.12).",
          how="the steady Stokes solver applies (3.12); its residual is checked by the test suite",
          pending=("stokes_residual",)),
    Claim("Proposition 1", "3.2.1", "bound",
          "Steady nonlocal Stokes: ||u_delta - u|| + ||p_delta - p|| + ||div u_delta|| <= C delta ||f||.",
          (Series("stokes_steady", "", 1.0,
                  note="xi parallel to n: the u error is O(delta^2) (the first-order symbol error vanishes)"),),
          figures=("fig3_stokes",)),
    Claim("Proposition 2", "3.2.1", "well-posedness",
          "Unsteady nonlocal Stokes (3.15) has a unique solution in the stated spaces.",
          reason=_NM_EXIST),
    Claim("Proposition 3", "3.2.1", "convergence",
          "Unsteady nonlocal Stokes converges to local Stokes in L2(0,T;L2) as delta -> 0 (no rate stated).",
          (Series("stokes_unsteady", "", 1.0),),
          how="convergence stated; the rate is measured against the project's O(delta) prediction",
          figures=("fig3_stokes",)),
    Claim("Theorem 8", "3.2.2", "identity",
          "Nonlocal Helmholtz decomposition in 2D: u = G^n p + J G^{-n} q with unique potentials, "
          "D^n(J G^{-n} q) = 0, ||p|| + ||q|| <= C||u||.",
          (Check("helmholtz", "reconstruction and rotational divergence to 1e-12 of ||u||; "
                 "potential norms bounded uniformly in delta",
                 "(reconstruction_error < 1e-12).all() and (rotational_divergence < 1e-12).all() "
                 "and potential_bound.max() <= 2 * potential_bound.min()"),)),
    Claim("Theorem 9", "3.2.2", "identity",
          "Nonlocal Helmholtz decomposition in 3D with a vector potential under the nonlocal gauge.",
          (Check("helmholtz_3d", "reconstruction, gauge, C G = 0 and D C = 0 to 1e-12 of ||u||; "
                 "potential norms bounded uniformly in delta",
                 "(reconstruction_error < 1e-12).all() and (gauge_residual < 1e-12).all() "
                 "and (curl_of_gradient < 1e-12).all() and (div_of_curl < 1e-12).all() "
                 "and potential_bound.max() <= 2 * potential_bound.min()"),
           Series("helmholtz_3d", "", 1.0,
                  note="the nonlocal parts and potentials against the local ones: O(delta)")),
          how="3D half-ball symbols on the Fourier lattice of (-pi, pi)^3 (results/ch3/helmholtz_3d.nc)",
          figures=("fig3_3d",)),
    Claim("Theorem 10", "3.2.2", "well-posedness",
          "The nonlocal div-curl system (3.17) in 3D has a unique zero-mean solution with an "
          "L2 estimate.",
          (Check("divcurl_3d", "the solve's residual to 1e-12 and the estimate (3.18) with a constant "
                 "bounded uniformly in delta (max <= 1.05 min)",
                 "(residual < 1e-12).all() and estimate_constant.max() <= 1.05 * estimate_constant.min()"),
           Series("divcurl_3d", "", 1.0,
                  note="the nonlocal solution against the local one: O(delta)")),
          how="3D Fourier solve (results/ch3/divcurl_3d.nc); the best constant of (3.18) over the "
              "lattice is measured at every delta (readings 28-29)", figures=("fig3_3d",)),
    Claim("Lemma 12", "3.2.3", "bound",
          "Nonlocal Korn inequality: E_delta(u) >= C ||G u||^2 with C independent of n and delta.",
          pending=("navier_symbols",)),
    Claim("Lemma 13", "3.2.3", "bound",
          "E_delta(u) >= C||u||^2 uniformly in n and delta; the steady nonlocal Navier problem is well posed.",
          (Check("stress_coercivity", "the half-disk Navier symbol stays coercive for every kernel and N",
                 "verdict.str.startswith('stable (coercive').all()", "case.str.startswith('half_disk')"),),
          figures=("fig_stress_coercivity",)),
    Claim("Lemma 14", "3.2.3", "bound",
          "||u||_{V_delta} <= C ||u||_{V_0} uniformly in delta and n.", pending=("navier_symbols",)),
    Claim("Proposition 4", "3.2.3", "bound",
          "Steady nonlocal Navier: ||u_delta - u|| <= C delta ||f||.",
          (Series("navier_steady", "", 1.0,
                  note="lambda_L = -1 (lambda_L + mu = 0): O(delta^2), the first-order term vanishes"),),
          figures=("fig3_navier",)),
    Claim("Proposition 5", "3.2.3", "well-posedness",
          "The dynamic nonlocal Navier problem (3.23) has a unique solution.", reason=_NM_EXIST),
    Claim("Proposition 6", "3.2.3", "convergence",
          "Dynamic nonlocal Navier converges to the local wave solution in L2(0,T;V) and H1(0,T;L2) "
          "(no rate stated).",
          (Series("navier_dynamic", "", 1.0),),
          how="convergence stated; the rate is measured against the project's O(delta) prediction. "
              "At lambda_L = 100 the coarse levels fall faster than O(delta) and the finest three at "
              "order 1: a pre-asymptotic transient (counted next), not a sharper rate",
          figures=("fig3_navier",)),
    Claim("Lemma 15", "3.3", "identity",
          "In 1D, E^+ = E^- = a bond-based energy with the radial kernel rho_delta of (3.25).",
          (Check("lemma15_kernel", "E+, E- and the bond energy agree to 1e-6",
                 "(rel_diff_bond < 1e-6).all() and (rel_diff_pm < 1e-12).all()"),),
          figures=("fig3_rho",)),
    Claim("Lemma 16", "3.3", "identity",
          "For non-increasing w the same identity holds with rho_delta of (3.26)-(3.28), and rho >= 0.",
          (Check("lemma15_kernel", "rho >= 0 for the non-increasing kernels; the identity to 1e-6",
                 "(rho_min >= 0).all() and (rel_diff_bond < 1e-6).all()",
                 "nonincreasing.astype(str).str.lower().isin(['true', 'yes'])"),),
          figures=("fig3_rho",)),
    # ---------------------------------------------------------------- chapter 4
    Claim("(A2)", "4.1", "assumption",
          "Row condition a_delta(x) >= int w~_delta(x, y) dy (diagonal dominance).",
          (Check("dirichlet_1d_hypotheses", "holds on the discrete operator for the constant and linear "
                 "kernels at every delta", "a2_ok.astype(bool).all()", "method == 'proposed'"),),
          figures=("fig4_stability",)),
    Claim("Proposition 7", "4.1", "well-posedness",
          "Under (A1), (A2) the comparison operator P~_delta is invertible with a bounded inverse.",
          (Check("dirichlet_1d_hypotheses", "||P~^-1|| bounded uniformly in delta (max <= 2 min)",
                 "norm_inf_comparison_inverse.max() <= 2 * norm_inf_comparison_inverse.min()",
                 "method == 'proposed'"),),
          figures=("fig4_stability",)),
    Claim("Remark 3", "4.1", "assumption",
          "(A2) holds for every smaller delta once it holds for one; the constant and linear kernels satisfy it.",
          (Check("dirichlet_1d_hypotheses", "(A2) at every delta for both kernels",
                 "a2_ok.astype(bool).all() and kernel.nunique() == 2", "method == 'proposed'"),)),
    Claim("Lemma 17", "4.1", "qualitative",
          "Comparison principle: P~_delta phi >= 0 implies phi >= 0.",
          (Check("dirichlet_1d_hypotheses", "the discrete comparison inverse is entrywise non-negative",
                 "comparison_ok.astype(bool).all()", "method == 'proposed'"),)),
    Claim("Theorem 11", "4.1", "well-posedness",
          "Under (A1), (A2) the proposed problem (4.3) is well posed with the conclusions of Proposition 7.",
          (Check("dirichlet_1d_hypotheses", "the discrete proposed operator is invertible and "
                 "dominated by the comparison operator", "theorem11_ok.astype(bool).all()",
                 "method == 'proposed'"),),
          figures=("fig4_stability",)),
    Claim("Lemma 18", "4.2", "well-posedness",
          "Under (A1) there is a radial, monotone kernel rho below the symmetrised kernel with a "
          "finite positive second moment.",
          (Check("dirichlet_1d_hypotheses", "the proof's rho lies below the symmetrised kernel on a grid of "
                 "pairs, and its second moment is the closed form (5/2 - 3 ln 2 constant, 16/81 linear)",
                 "lemma18_ok.astype(bool).all() and (lemma18_margin >= 0).all()", "method == 'proposed'"),),
          how="the construction of the proof, evaluated (an existence statement: the example is checked)"),
    Claim("(A2s)", "4.2", "assumption",
          "The set where w_delta - b_delta chi >= 0 is at least as large as where it is <= 0.",
          (Check("dirichlet_1d_hypotheses", "holds in the continuum and on the discrete operator",
                 "a2s_ok.astype(bool).all()", "method == 'proposed'"),)),
    Claim("Lemma 19", "4.2", "bound",
          "Under (A1), (A2s): a_delta - int w~_delta >= C delta b_delta with C > 0.",
          (Check("dirichlet_1d_hypotheses", "the constant C is positive for both kernels",
                 "(lemma19_constant > 0).all()", "method == 'proposed'"),)),
    Claim("(A3)", "4.2", "assumption",
          "Column condition a_delta(x) >= int w~_delta(y, x) dy.",
          (Check("dirichlet_1d_hypotheses", "holds on the discrete operator for both kernels",
                 "a3_ok.astype(bool).all()", "method == 'proposed'"),)),
    Claim("Proposition 8", "4.2", "bound",
          "Under (A1), (A2s), (A3): ||N~_delta^{-1}||_2 <= C uniformly in delta.",
          (Check("dirichlet_1d_hypotheses", "||N~^-1||_2 bounded uniformly in delta (max <= 2 min)",
                 "norm2_inverse.max() <= 2 * norm2_inverse.min()", "method == 'proposed'"),),
          figures=("fig4_stability",)),
    Claim("Remark 4", "4.2", "assumption",
          "(A3) is column diagonal dominance, checked on the 2 delta layer; the constant and linear "
          "kernels satisfy it.",
          (Check("dirichlet_1d_hypotheses", "(A3) on the 2 delta layer for both kernels",
                 "(a3_column_margin_layer >= 0).all() and kernel.nunique() == 2", "method == 'proposed'"),)),
    Claim("Lemma 20", "4.2", "bound",
          "Truncation error of the proposed operator: O(delta^2) in the bulk, O(1) in the delta layer.",
          (Series("dirichlet_1d_truncation", "method=proposed, region!=l2", {"region": {"bulk": 2.0, "layer": 0.0}}),),
          figures=("fig4_truncation",)),
    Claim("Theorem 12", "4.2", "convergence",
          "Under the assumptions of Proposition 8, u_delta -> u_0 in L2.",
          (Series("dirichlet_1d", "method=proposed, norm=l2", 2.0),
           Series("dirichlet_1d_truncation", "method=proposed, region=l2", 0.5,
                  note="the proof's crude bound ||T_delta u||_2 = O(delta^1/2)")),
          how="L2 errors of the proposed method (trapezoid rule on the grid, its own error estimated); "
              "no rate is stated, the L-infinity order 2 of Proposition 9 bounds it (reading 30)",
          figures=("fig4_error",)),
    Claim("Proposition 9", "4.2", "rate",
          "The proposed condition is second order: ||u_delta - u||_inf <= C delta^2.",
          (Series("dirichlet_1d", "method=proposed, norm=inf", 2.0),), figures=("fig4_error", "fig4_profile")),
    Claim("Remark 5", "4.2", "qualitative",
          "Proposition 9 drops (A2s) of Theorem 12 at the price of more regularity of f.",
          reason="a remark about the hypotheses of two proofs"),
    Claim("Proposition 10", "4.2", "rate",
          "Constant extension is first order: ||u_delta - u||_inf <= C delta.",
          (Series("dirichlet_1d", "method=constant", 1.0),), figures=("fig4_error",)),
    Claim("Lemma 21", "4.2", "well-posedness",
          "Morris' problem (4.7) is well posed over a weighted L2 space that strictly contains H^1_0.",
          reason="a well-posedness statement in a weighted space; the discrete solves exist but do not test it"),
    Claim("Proposition 11", "4.2", "rate",
          "Morris' ghost values (4.6)-(4.7) are second order: ||u_delta - u||_inf <= C delta^2.",
          (Series("dirichlet_1d", "method=morris", 2.0),), figures=("fig4_error",)),
    Claim("Proposition 12", "4.2.1", "rate",
          "In 2D around the hole, (4.10) is well posed and second order in L-infinity.",
          (Series("dirichlet_2d", "method=proposed", 2.0),), figures=("fig4_2d_error", "fig4_2d_maps")),
    Claim("Table 4.2.1", "4.2.1", "identity",
          "The bracket of the Morris truncation error at x* = (1 + delta/3, 0) is 2.9749e-4, 3.7654e-5, "
          "4.7393e-6, 5.9457e-7 for delta = 0.1, 0.05, 0.025, 0.0125.",
          (Check("dirichlet_2d_table", "closed form and quadrature agree to 1e-9; the printed values "
                 "to 0.5 %", "(method_difference < 1e-9).all() and (relative_difference.abs() < 5e-3).all()"),),
          how="closed form (a lens area) and independent chord-wise quadrature; the printed values "
              "are slightly larger, by a relative amount that scales like delta^2 "
              "(relative_difference_over_delta2 in the table)",
          figures=("fig4_2d_table",)),
    Claim("Morris in 2D (4.2.1)", "4.2.1", "rate",
          "Morris' method loses second order in 2D: O(1/delta) truncation at x*, only O(delta) error.",
          (Series("dirichlet_2d", "method=morris, norm=inf", 1.0),
           Check("dirichlet_2d_table", "the exact truncation error at x* stays O(1) while the thesis' "
                 "leading term grows like 1/delta",
                 "morris_truncation.abs().max() <= 2 * morris_truncation.abs().min() "
                 "and thesis_leading_term.abs().iloc[-1] > 4 * thesis_leading_term.abs().iloc[0]")),
          exact=True,
          reason="the bracket omits the term u(x*) int_{B minus Omega} w dy that L_delta contributes; with it "
                 "the first-order part of the truncation error at x* vanishes identically and the "
                 "curvature term left is O(1) in the layer, which the barrier argument turns into "
                 "O(delta^2)",
          figures=("fig4_2d_error", "fig4_2d_table")),
    # ---------------------------------------------------------------- questions beyond the thesis
    Claim("Capped Morris", "4.2 / 4.2.1", "rate",
          "Morris with the SPH cap beta = min(1.5, 1 + d_ghost/d_fluid), continuum 1D and 2D.",
          (Series("dirichlet_1d", "method=morris_capped", 1.0, (0.9, 1.2)),
           Series("dirichlet_1d_truncation", "method=morris_capped",
                  {"region": {"bulk": 2.0, "layer": -1.0, "l2": -0.5}}, None),
           Series("dirichlet_2d", "method=morris_capped", 1.0)),
          question=True, prediction="first order: the cap leaves an O(1/delta) layer truncation error",
          figures=("fig4_error", "fig4_truncation", "fig4_2d_error")),
    Claim("Morris in 2D, L2", "4.2.1", "rate",
          "Morris' ghost values around the 2D hole, error in L2 (the thesis argues its loss of order "
          "in the uniform norm only).",
          (Series("dirichlet_2d", "method=morris, norm=l2", 2.0),),
          question=True, prediction="second order, the continuum order of Morris in the uniform norm "
          "(dirichlet_2d)", figures=("fig4_2d_error",)),
    Claim("Radial ghost distance", "4.2.1", "rate",
          "Morris in 2D with the ghost distance to the circle instead of the tangent line.",
          (Series("dirichlet_2d", "method=morris_radial", 2.0),),
          question=True, prediction="second order, as tangent-line Morris", figures=("fig4_2d_error",)),
    Claim("Constant extension in 2D", "4.2.1", "rate",
          "Constant extension (u = 0 in the hole) around the 2D hole.",
          (Series("dirichlet_2d", "method=constant", 1.0),),
          question=True, prediction="first order, as Proposition 10 in 1D", figures=("fig4_2d_error",)),
    Claim("Truncation of the other closures", "4.2", "bound",
          "Truncation errors of constant extension and Morris in 1D, bulk and layer.",
          (Series("dirichlet_1d_truncation", "method=constant",
                  {"region": {"bulk": 2.0, "layer": -1.0, "l2": -0.5}}),
           Series("dirichlet_1d_truncation", "method=morris", {"region": {"bulk": 2.0, "layer": 0.0, "l2": 0.5}})),
          question=True, prediction="bulk O(delta^2); layer O(1/delta) for constant, O(1) for Morris",
          figures=("fig4_truncation",)),
    Claim("Particles 1D, uniform", "4.2", "rate",
          "The 1D closures as SPH-like particle schemes on uniform particles (delta/h = 2, 4, 8 and h = delta^2).",
          (Series("dirichlet_particles_1d", "layout=uniform", {"method": EXPECTED_ORDER_1D}),),
          question=True, prediction="the continuum order of each method (dirichlet_1d)",
          figures=("fig4_particles_1d",)),
    Claim("Particles 1D, disordered", "4.2", "rate",
          "The 1D particle schemes on particles perturbed by 0.1 h and 0.3 h.",
          (Series("dirichlet_particles_1d", "layout!=uniform", {"method": EXPECTED_ORDER_1D}),),
          question=True, prediction="the continuum order of each method (dirichlet_1d)",
          figures=("fig4_particles_1d",)),
    Claim("Particles 2D, uniform", "4.2.1", "rate",
          "The 2D closures around the hole as particle schemes on a uniform lattice.",
          (Series("dirichlet_particles_2d", "layout=uniform", {"method": EXPECTED_ORDER_2D}),),
          question=True, prediction=_P2D, figures=("fig4_particles_2d",)),
    Claim("Particles 2D, disordered", "4.2.1", "rate",
          "The 2D particle schemes on lattices perturbed by 0.1 h and 0.3 h.",
          (Series("dirichlet_particles_2d", "layout!=uniform", {"method": EXPECTED_ORDER_2D}),),
          question=True, prediction=_P2D, figures=("fig4_particles_2d",)),
    Claim("Helmholtz potentials", "3.2.2", "rate",
          "The potentials of Theorem 8 converge to the local Helmholtz potentials.",
          (Series("helmholtz", "", 1.0),), question=True, prediction="O(delta), as Proposition 1"),
    Claim("Fourier discretisation", "3.2", "rate",
          "The truncated Fourier solution of chapter 3 along the joint path N -> infinity, delta -> 0.",
          (Series("spectral_modes", "", 1.0),), question=True,
          prediction="O(delta): the truncation in N is negligible", figures=("fig3_spectral",)),
    Claim("Stress: long time", "2.1.3 / 2.2.3", "qualitative",
          "The chapter-2 schemes run far beyond T = 1 at the CFL limit.",
          (Check("stress_long_time", "verdicts"),), question=True, figures=("fig_stress_long_time",)),
    Claim("Stress: disordered particles", "2.3", "qualitative",
          "The chapter-2 schemes from randomly perturbed initial particles.",
          (Check("stress_disorder", "verdicts"),), question=True, figures=("fig_stress_disorder",)),
    Claim("Stress: horizon extremes", "2.3", "qualitative",
          "The chapter-2 schemes at delta = 1 and at delta far below h.",
          (Check("stress_horizon", "verdicts"),), question=True, figures=("fig_stress_horizon",)),
    Claim("Stress: viscosity", "2.2", "qualitative",
          "Model II with the viscosity mu below ||c - b||, and the maximum principle.",
          (Check("stress_viscosity", "verdicts"),), question=True, figures=("fig_stress_viscosity",)),
    Claim("Stress: full-disk coercivity", "3.1.4", "qualitative",
          "The symmetric full-disk gradient's Navier symbol, against the half disk of Theorem 7.",
          (Check("stress_coercivity", "verdicts", None, "case.str.startswith('full_disk')"),),
          question=True, figures=("fig_stress_coercivity",)),
    Claim("Stress: boundary distance", "4.2", "qualitative",
          "The chapter-4 closures as the first node approaches the boundary (eps -> 0).",
          (Check("stress_boundary", "verdicts"),), question=True, figures=("fig_stress_boundary",)),
    Claim("Work-precision", "2-4", "qualitative",
          "Error against wall time of every method, and the time to reach a target error.",
          (Check("work_precision", "levels timed (method, level)"),
           Check("time_to_error", "target errors, each with its cheapest method")),
          question=True,
          figures=("work_precision_ch2", "work_precision_ch3", "work_precision_ch4_1d", "work_precision_ch4_2d")),
)


def claims() -> tuple[Claim, ...]:
    """The ledger (:data:`LEDGER`), validated: unique ids, known kinds."""
    ids = [c.id for c in LEDGER]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        raise ValueError(f"claims ledger: duplicate ids {dup}")
    return LEDGER


def get(claim_id: str) -> Claim:
    """The claim named ``claim_id`` ("Theorem 7", "Capped Morris", ...)."""
    for c in claims():
        if c.id == claim_id:
            return c
    raise ValueError(f"no claim {claim_id!r} in the ledger")


# ----------------------------------------------------------------------------- series
def _parts(where: str) -> list[tuple[str, bool]]:
    return [(p.replace("!=", "="), "!=" in p) for p in (q.strip() for q in where.split(",")) if p]


def matches(label: str, where: str) -> bool:
    """Whether a series label ``key=value, ...`` satisfies the filter ``where``."""
    have = [q.strip() for q in label.split(",")]
    return all((want in have) != negate for want, negate in _parts(where))


def table_series(table: pd.DataFrame) -> list[dict]:
    """The fitted series of a rate table: label, key, x, error (by level), table expectation."""
    from nlsph.publish.review import series_columns, series_label

    if "lsq_order" not in table.columns:
        return []
    df = table[table["lsq_order"].notna()].reset_index(drop=True)
    keys = series_columns(df)
    x, err = df["x"].to_numpy(float), df["error"].to_numpy(float)
    level = df["level"].to_numpy() if "level" in df.columns else np.arange(len(df))
    nan = np.full(len(df), np.nan)
    te = df["expected_order"].to_numpy(float) if "expected_order" in df.columns else nan
    lo = df["window_low"].to_numpy(float) if "window_low" in df.columns else nan
    hi = df["window_high"].to_numpy(float) if "window_high" in df.columns else nan
    groups = (df.groupby(keys, sort=False, dropna=False).indices if keys
              else {(): np.arange(len(df))})
    out = []
    for key, idx in groups.items():
        key = key if isinstance(key, tuple) else (key,)
        idx = idx[np.argsort(level[idx], kind="stable")]
        kd = dict(zip(keys, key, strict=True))
        out.append({"label": series_label(kd), "key": {k: str(v) for k, v in kd.items()},
                    "x": x[idx], "error": err[idx], "table_expected": float(te[idx[0]]),
                    "table_window": (float(lo[idx[0]]), float(hi[idx[0]]))})
    return out


def assess(x, err, expected: float, window: tuple[float, float]) -> dict:
    """One series against a predicted order: the rule for pre-asymptotic levels.

    Parameters
    ----------
    x, err : array_like, shape (n,)
        Refinement variable and error per level, coarse to fine.
    expected : float
        The predicted order.
    window : (float, float)
        Bounds of the order that count as agreement.

    Returns
    -------
    dict
        ``order_all`` (least squares over all levels), ``order_finest`` (over the finest
        :data:`FINEST` levels), ``last_order`` (between the two finest levels), ``status``
        ("in window", "faster", "slower", "stalled", "invalid") and ``reason``.

    Notes
    -----
    The status is decided by ``order_finest`` against ``window``; a series whose last
    order is below ``expected / 2`` (``expected > 0``) is "stalled" whatever its fit.
    """
    from nlsph.analysis.rates import lsq_order, observed_orders

    x, err = np.asarray(x, float), np.asarray(err, float)
    out = {"order_all": np.nan, "order_finest": np.nan, "last_order": np.nan, "status": "invalid",
           "reason": ""}
    if x.size < 2 or not np.all(np.isfinite(err) & (err > 0)):
        out["reason"] = "fewer than two levels, or a non-finite or non-positive error"
        return out
    out["order_all"] = lsq_order(x, err)
    out["order_finest"] = lsq_order(x[-FINEST:], err[-FINEST:])
    out["last_order"] = float(observed_orders(x, err)[-1])
    lo, hi = window
    fin = out["order_finest"]
    if expected > 0 and out["last_order"] < expected / 2:
        out["status"], out["reason"] = "stalled", (f"last order {out['last_order']:.2f} < {expected / 2:g} "
                                                   "(half the predicted order)")
    elif fin < lo:
        out["status"], out["reason"] = "slower", f"finest-level order {fin:.2f} below [{lo:g}, {hi:g}]"
    elif fin > hi:
        out["status"], out["reason"] = "faster", f"finest-level order {fin:.2f} above [{lo:g}, {hi:g}]"
    else:
        out["status"] = "in window"
    return out


def _expected_for(test: Series, s: dict) -> float:
    e = test.expected
    if e is None:
        return s["table_expected"]
    if isinstance(e, dict):
        (col, values), = e.items()
        return float(values[s["key"][col]])
    return float(e)


def _window_for(test: Series, s: dict, p: float) -> tuple[float, float]:
    if test.window is not None:
        return tuple(map(float, test.window))
    lo, hi = s["table_window"]
    te = s["table_expected"]
    if np.isfinite(lo) and np.isfinite(hi) and np.isfinite(te):
        return (p + lo - te, p + hi - te)
    return (p - 0.15 if p <= 0 else p - 0.2, p + 0.15 if p <= 0 else p + 0.25)


# ----------------------------------------------------------------------------- evaluation
_TABLES: dict = {}                 # (path, mtime, size) -> (table, its fitted series)


def _read(results: Path, table: str):
    """(table, its fitted series) of ``results/tables/<table>.csv``, or None; read once per file version."""
    import pandas as pd

    path = results / "tables" / f"{table}.csv"
    if not path.exists():
        return None
    st = path.stat()
    key = (str(path.resolve()), st.st_mtime_ns, st.st_size)
    if key not in _TABLES:
        df = pd.read_csv(path)
        _TABLES[key] = (df, table_series(df))
    return _TABLES[key]


_SAFE = {"str": str, "bool": bool, "float": float, "int": int, "len": len, "abs": abs, "min": min, "max": max}


def _eval(expr: str, df):
    """``expr`` over the columns of ``df`` (pandas Series) and a few builtins."""
    try:
        return eval(expr, {"__builtins__": {}, **_SAFE}, {c: df[c] for c in df.columns})  # noqa: S307
    except Exception as exc:  # noqa: BLE001 -- reported with the expression
        raise ValueError(f"claims ledger expression {expr!r}: {type(exc).__name__}: {exc}") from exc


def _eval_check(check: Check, df) -> tuple[str, str]:
    """(status, text) of a check: status "true", "sharper", "false" or "finding"."""
    rows = df[_eval(check.query, df).astype(bool)] if check.query else df
    if rows.empty:
        raise LookupError(f"check on {check.table}: no row matches {check.query!r}")
    if check.holds is None:
        if "verdict" in rows:
            words = rows["verdict"].astype(str).str.replace(r"\s*(\(| at | by ).*$", "", regex=True).str.strip()
            counts = words.value_counts()
            return "finding", ", ".join(f"{n} {w}" for w, n in counts.items()) + f" (of {len(rows)})"
        return "finding", f"{len(rows)} {check.says}"
    ok = bool(_eval(check.holds, rows))
    if not ok:
        return "false", f"{check.says}: not satisfied ({len(rows)} rows)"
    if check.sharper and bool(_eval(check.sharper, rows)):
        return "sharper", f"{check.says}; sharper: {check.sharper_says or check.sharper}"
    return "true", f"{check.says} ({len(rows)} rows)"


def _range(v, spec=".2f") -> str:
    v = np.asarray([a for a in v if np.isfinite(a)], float)
    if v.size == 0:
        return "-"
    lo, hi = format(v.min(), spec), format(v.max(), spec)
    return lo if lo == hi else f"{lo} to {hi}"


def evaluate(results="results", ledger=None, strict: bool = False) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Every claim's outcome, and every fitted series' claim and status, from ``results``.

    Parameters
    ----------
    results : path
        A results directory with ``tables/<name>.csv``.

    Returns
    -------
    claims : pandas.DataFrame
        One row per claim, in ledger order: ``outcome``, ``id``, ``section``, ``kind``,
        ``beyond_thesis``, ``statement``, ``measured`` (orders or checks, in words),
        ``reason``, ``tested_by`` (tables), ``how``, ``figures``, ``n_series``.
    series : pandas.DataFrame
        One row per (claim test, fitted series): ``claim``, ``owner`` (the test owns the
        series), ``table``, ``series``, ``expected``, ``window_low``/``window_high``,
        ``order_all``, ``order_finest``, ``last_order``, ``n_levels``, ``status``, ``reason``.

    ledger : sequence of Claim, optional
        The claims to evaluate (default: :func:`claims`).
    strict : bool, optional
        Raise when a test of an existing table matches no series or row; otherwise
        (a configuration that runs fewer methods, say) the test counts as not run.

    Raises
    ------
    ValueError
        With ``strict``, when a test of an existing table matches no series or row.
    """
    import pandas as pd

    results = Path(results)
    if not (results / "tables").is_dir():
        raise ValueError(f"results directory {results} has no tables/")
    cache: dict[str, object] = {}

    def table(name):
        if name not in cache:
            cache[name] = _read(results, name)
        return cache[name]

    crow, srow = [], []
    for c in (claims() if ledger is None else ledger):
        statuses, checks, measured, tables, failed = [], [], [], [], []
        missing = [t.table for t in c.tests if table(t.table) is None]
        for t in c.tests:
            got = table(t.table)
            if got is None:
                continue
            df, all_series = got
            tables.append(t.table)
            if isinstance(t, Check):
                try:
                    st, text = _eval_check(t, df)
                except LookupError as exc:
                    if strict:
                        raise ValueError(f"claim {c.id}: {exc}") from None
                    missing.append(f"{t.table} ({t.query})")
                    continue
                checks.append(st)
                measured.append(text)
                if st == "false":
                    failed.append(text)
                continue
            chosen = [s for s in all_series if matches(s["label"], t.where)]
            if not chosen:
                if strict:
                    raise ValueError(f"claim {c.id}: no series of {t.table} matches {t.where!r}")
                missing.append(f"{t.table} ({t.where})")
                continue
            fin, allf = [], []
            for s in chosen:
                p = _expected_for(t, s)
                w = _window_for(t, s, p)
                a = assess(s["x"], s["error"], p, w)
                statuses.append(a["status"])
                fin.append(a["order_finest"])
                allf.append(a["order_all"])
                srow.append({"claim": c.id, "owner": t.owns, "table": t.table, "series": s["label"],
                             "expected": p, "window_low": w[0], "window_high": w[1],
                             "order_all": a["order_all"], "order_finest": a["order_finest"],
                             "last_order": a["last_order"], "n_levels": len(s["x"]),
                             "status": a["status"], "reason": a["reason"]})
            n_in = sum(1 for r in srow[-len(chosen):] if r["status"] == "in window")
            measured.append(f"{t.table}{' (' + t.where + ')' if t.where else ''}: finest-level order "
                            f"{_range(fin)} (all levels {_range(allf)}), {n_in} of {len(chosen)} in window")
        if missing and (statuses or checks):
            measured.append(f"not in these results: {', '.join(missing)}")
        outcome, reason = _outcome(c, statuses, checks, missing, srow)
        if outcome in ("refuted", "not as predicted") and failed:
            reason = "; ".join(failed) + (f"; {reason}" if reason and reason != "a check is false" else "")
        crow.append({"outcome": outcome, "id": c.id, "section": c.section, "kind": c.kind,
                     "beyond_thesis": c.question, "statement": c.statement,
                     "prediction": c.prediction, "measured": "; ".join(measured) or "-",
                     "reason": reason, "tested_by": " ".join(dict.fromkeys(tables)),
                     "pending": " ".join(c.pending), "how": c.how,
                     "figures": " ".join(c.figures), "n_series": len(statuses)})
    return pd.DataFrame(crow), pd.DataFrame(srow)


def _outcome(c: Claim, statuses, checks, missing, srow) -> tuple[str, str]:
    """The claim's outcome from its series' statuses and checks (see the module docstring)."""
    if not statuses and not checks:
        if c.reason and not c.pending and not c.tests:
            return "not measurable", c.reason
        why = ("its experiment" + ("s " if len(c.pending) > 1 else " ") + ", ".join(c.pending)
               + " not yet in the archive") if c.pending else ""
        if missing:
            why = f"not in these results: {', '.join(missing)}"
        return "not yet measured", why
    n = len(statuses)
    bad = [s for s in statuses if s in ("slower", "stalled", "invalid")]
    fast = [s for s in statuses if s == "faster"]
    inw = n - len(bad) - len(fast)
    mine = [r for r in srow if r["claim"] == c.id]
    if c.question:
        if checks and all(s == "finding" for s in checks) and not statuses:
            return "finding", ""
        if "false" in checks:
            return "not as predicted", ""
        if not bad and not fast:
            return "as predicted", ""
        if not bad:
            return ("faster than predicted" if not inw else "partly as predicted"), \
                f"{len(fast)} of {n} series faster than predicted"
        if inw + len(fast) == 0:
            return "not as predicted", _worst(mine)
        return "partly as predicted", (f"{inw} of {n} series as predicted, {len(fast)} faster, {len(bad)} "
                                       f"below; {_worst(mine)}")
    # a thesis claim
    if "false" in checks:
        return "refuted", c.reason or "a check is false"
    outcome, why = _thesis_outcome(c, statuses, checks, mine, n, bad, fast)
    pre = [r for r in mine if r["status"] == "in window"
           and not r["window_low"] <= r["order_all"] <= r["window_high"]]
    if pre and outcome.startswith("holds"):
        why += ("; " if why else "") + (
            f"{len(pre)} series pre-asymptotic: all-level order {_range([r['order_all'] for r in pre])}, "
            f"finest-level {_range([r['order_finest'] for r in pre])}")
    return outcome, why


def _thesis_outcome(c: Claim, statuses, checks, mine, n, bad, fast) -> tuple[str, str]:
    if c.kind == "convergence":
        conv = [r for r in mine if r["status"] == "invalid" or not r["order_finest"] > 0
                or r["last_order"] <= 0]
        if conv:
            return "refuted", f"{len(conv)} of {n} series do not converge: {_worst(conv)}"
        return "holds", (f"convergence; measured order {_range([r['order_finest'] for r in mine])} "
                         f"on the finest levels (all levels {_range([r['order_all'] for r in mine])})"
                         + (f"; {c.how}" if c.how else ""))
    if bad:
        return "refuted", (c.reason + "; " if c.reason else "") + _worst(mine)
    if fast and c.exact:
        r = [r for r in mine if r["status"] == "faster"]
        return "refuted", (f"measured order {_range([x['order_finest'] for x in r])} where "
                           f"{r[0]['expected']:g} is claimed; " + c.reason)
    if (statuses and len(fast) == n) or (not statuses and checks and all(s == "sharper" for s in checks)):
        return "holds, sharper than stated", "an upper bound beaten" + (
            f": measured order {_range([r['order_finest'] for r in mine])}" if mine else "")
    if fast:
        return "holds", f"{len(fast)} of {n} series faster (special cases): " + "; ".join(
            sorted({t.note for t in c.tests if isinstance(t, Series) and t.note}))
    if "sharper" in checks:
        return "holds, sharper than stated", "an upper bound beaten"
    return "holds", ""


def _worst(rows) -> str:
    bad = [r for r in rows if r["status"] in ("slower", "stalled", "invalid")]
    if not bad:
        return ""
    r = min(bad, key=lambda r: (r["order_finest"] if np.isfinite(r["order_finest"]) else -np.inf))
    return (f"worst {r['table']} {r['series']}: finest-level order {r['order_finest']:.2f}, "
            f"last order {r['last_order']:.2f}, expected {r['expected']:g} ({r['status']})")


def fitted_series(results) -> list[tuple[str, str]]:
    """(table, series label) of every fitted series under ``results/tables``."""

    out = []
    for csv in sorted((Path(results) / "tables").glob("*.csv")):
        out += [(csv.stem, s["label"]) for s in _read(csv.parents[1], csv.stem)[1]]
    return out


def ownership(results="results", ledger=None) -> dict[str, list]:
    """Fitted series that no claim owns (``unowned``) or several claims own (``multiple``)."""
    from collections import Counter

    _, series = evaluate(results, ledger)
    owned = Counter(zip(series.loc[series["owner"].astype(bool), "table"],
                        series.loc[series["owner"].astype(bool), "series"])) if len(series) else Counter()
    every = fitted_series(results)
    return {"unowned": [k for k in every if owned[k] == 0],
            "multiple": sorted(k for k, n in owned.items() if n > 1)}


def problems(results="results", ledger=None) -> list[str]:
    """What in the ledger names nothing: a test of a table that neither exists under
    ``results/tables`` nor is a registered table, a test that matches no series or row,
    a figure no registry has, a pending experiment whose table already exists (connect
    it), an unknown outcome."""
    from nlsph.pipeline.registry import chapters, global_tables

    results = Path(results)
    tables, figures = {t.name for t in global_tables()}, set()
    for ch in chapters().values():
        for e in ch.experiments:
            tables |= {t.name for t in e.tables}
            figures |= {f.name for f in e.figures}
    out = []
    ledger = claims() if ledger is None else ledger
    for c in ledger:
        for t in c.tests:
            if t.table not in tables:
                out.append(f"{c.id}: table {t.table!r} is no registered table")
            elif not (results / "tables" / f"{t.table}.csv").exists():
                out.append(f"{c.id}: table {t.table!r} is not in {results}/tables")
        out += [f"{c.id}: figure {f!r} is no registered figure" for f in c.figures if f not in figures]
        out += [f"{c.id}: pending {p!r} has a table in {results}: connect it" for p in c.pending
                if (results / "tables" / f"{p}.csv").exists()]
        try:
            df, _ = evaluate(results, [c], strict=True)
        except ValueError as exc:
            out.append(str(exc))
            continue
        if df["outcome"].iloc[0] not in OUTCOMES + ("not yet measured",):
            out.append(f"{c.id}: unknown outcome {df['outcome'].iloc[0]!r}")
    return out


# ----------------------------------------------------------------------------- rendering
def _cell(v) -> str:
    return str(v).replace("|", "\\|").replace("\n", " ")


def outcome_counts(df: pd.DataFrame) -> str:
    """``"31 holds, 2 refuted, ..."`` over thesis claims, then over questions."""
    parts = []
    for beyond, label in ((False, "thesis results"), (True, "questions beyond the thesis")):
        g = df[df["beyond_thesis"] == beyond]
        counts = g["outcome"].value_counts()
        order = [o for o in (QUESTION_OUTCOMES if beyond else THESIS_OUTCOMES) if o in counts]
        parts.append(f"{len(g)} {label}: " + ", ".join(f"{counts[o]} {o}" for o in order))
    return "; ".join(parts)


def _links(row, prefix: str) -> str:
    links = [f"[{f}]({prefix}figures/{f}.png)" for f in str(row["figures"]).split() if f]
    links += [f"[{t}]({prefix}results/tables/{t}.md)" for t in str(row["tested_by"]).split() if t]
    return ", ".join(links)


def claims_markdown(df: pd.DataFrame, prefix: str = "", title: bool = True) -> str:
    """The claims table in Markdown, outcome first; links relative to the repository root
    behind ``prefix`` (``"../"`` from ``results/``)."""
    lines = []
    if title:
        lines += ["# Claims of thesis chapters 2-4 and their outcomes (generated from results/tables)", "",
                  outcome_counts(df) + ".", "",
                  "Rule for pre-asymptotic levels: a series is judged by its least-squares order over "
                  "the finest three levels and must not stall (last level-to-level order at least half "
                  "the predicted order); the fit over all levels is listed beside it. Questions beyond "
                  "the thesis are compared with the project's prediction and never count against the "
                  "thesis.", ""]
    lines += ["| outcome | result | section | kind | statement | measured | why | evidence |",
              "|---|---|---|---|---|---|---|---|"]
    for _, r in df.iterrows():
        result = f"{r['id']} (beyond the thesis)" if r["beyond_thesis"] else r["id"]
        statement = r["statement"] + (f" Prediction: {r['prediction']}." if r["prediction"] else "")
        lines.append("| " + " | ".join(_cell(v) for v in (
            f"**{r['outcome']}**", result, r["section"], r["kind"], statement, r["measured"],
            r["reason"] or "", _links(r, prefix))) + " |")
    return "\n".join(lines) + "\n"


def readme_block(results) -> str:
    """The README block ``claims``: counts, then one short row per claim (outcome first):
    the orders its series reach on the finest levels, or what its checks found, and its
    first figure.  The statements, measurements and reasons are in ``results/claims.md``."""
    import pandas as pd

    results = Path(results)
    df = _load(results)
    path = results / "claims_series.csv"
    series = pd.read_csv(path, keep_default_na=False) if path.exists() else None
    lines = [outcome_counts(df) + ". Statements, measurements and reasons: "
             "[`results/claims.md`](results/claims.md); a question beyond the thesis is marked †.", "",
             "| outcome | result | measured (finest levels) | figure |", "|---|---|---|---|"]
    for _, r in df.iterrows():
        result = f"{r['id']} ({r['section']})" + (" †" if r["beyond_thesis"] else "")
        figs = [f for f in str(r["figures"]).split() if f]
        fig = f"[{figs[0].removeprefix('fig_')}](figures/{figs[0]}.png)" if figs else "-"
        lines.append("| " + " | ".join(_cell(v) for v in (
            f"**{r['outcome']}**", result, _short_measure(r, series), fig)) + " |")
    return "\n".join(lines) + "\n"


def _short_measure(r, series) -> str:
    """Order range (finest-level fit) of a claim's own series, or what its checks found."""
    import pandas as pd

    parts = []
    if series is not None:
        own = series[(series["claim"] == r["id"]) & series["owner"].astype(str).isin(["True", "true", "1"])]
        fin = pd.to_numeric(own["order_finest"], errors="coerce").dropna()
        if len(fin):
            lo, hi = fin.min(), fin.max()
            parts.append(f"order {lo:.2f}" if abs(hi - lo) < 5e-3 else f"order {lo:.2f} to {hi:.2f}")
    if not parts:
        m = str(r["measured"])
        if r["outcome"] in ("not measurable", "not yet measured") or m in ("", "-"):
            return "-"
        parts.append("checks: " + ("hold" if r["outcome"] in ("holds", "holds, sharper than stated",
                                                               "as predicted") else str(r["outcome"])))
    return "; ".join(parts)


def _measured(r) -> str:
    """What was measured, then why the outcome is what it is."""
    m, why = str(r["measured"]), str(r["reason"])
    if m in ("", "-"):
        return why or "-"
    return f"{m}. {why}" if why else m


def _load(results: Path) -> pd.DataFrame:
    import pandas as pd

    path = results / "claims.csv"
    if path.exists():
        df = pd.read_csv(path, keep_default_na=False)
        df["beyond_thesis"] = df["beyond_thesis"].astype(str).isin(["True", "true", "1"])
        return df
    return evaluate(results)[0]


def rst_block(results) -> str:
    """The claims table in reStructuredText for the first page of the HTML report: outcome
    first, each row linking to its figures and tables (report items, opened in place)."""
    from nlsph.publish.report import rst_text

    df = _load(Path(results))

    def link(label, path):
        return f"`{rst_text(label)} <javascript:app.showResultInfo('{path}')>`__"

    lines = [rst_text(outcome_counts(df)) + ".", "", ".. list-table::", "   :header-rows: 1",
             "   :widths: 12 14 40 26 8", ""]
    head = ("outcome", "result", "statement", "measured", "evidence")
    lines.append("   * - " + head[0])
    lines += [f"     - {h}" for h in head[1:]]
    for _, r in df.iterrows():
        result = f"{r['id']} ({r['section']})" + (", beyond the thesis" if r["beyond_thesis"] else "")
        measured = _measured(r)
        links = [link(f, f"figures/{f}.png") for f in str(r["figures"]).split()]
        links += [link(t, f"results/tables/{t}.html") for t in str(r["tested_by"]).split()]
        cells = [f"**{r['outcome']}**", rst_text(result), rst_text(r["statement"]),
                 rst_text(measured), ", ".join(links) or "-"]
        lines.append("   * - " + cells[0])
        lines += [f"     - {c}" for c in cells[1:]]
    return "\n".join(lines) + "\n"


def write_claims(results="results", csv=None, md=None, series_csv=None) -> tuple[Path, Path, Path]:
    """Write ``claims.csv``, ``claims.md`` and ``claims_series.csv`` (default: in ``results``)."""
    results = Path(results)
    df, series = evaluate(results)
    csv = Path(csv) if csv is not None else results / "claims.csv"
    md = Path(md) if md is not None else results / "claims.md"
    series_csv = Path(series_csv) if series_csv is not None else csv.with_name("claims_series.csv")
    csv.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(csv, index=False)
    series.to_csv(series_csv, index=False, float_format="%.6g")
    md.write_text(claims_markdown(df, prefix="../"))
    return csv, md, series_csv


def job(inputs, output) -> None:
    """Pipeline entry (role ``summary``): claims.csv/.md/.html and claims_series.csv beside
    ``output`` from the results directory that holds it."""
    import html

    csv = Path(output)
    csv, md, _ = write_claims(csv.parent, csv, csv.with_suffix(".md"))
    import pandas as pd

    df = pd.read_csv(csv, keep_default_na=False)
    rows = []
    for _, r in df.iterrows():
        links = " ".join(f"<a href='../figures/{f}.png'>{html.escape(f)}</a>" for f in r["figures"].split())
        links += " " + " ".join(f"<a href='tables/{t}.html'>{html.escape(t)}</a>" for t in r["tested_by"].split())
        rows.append("<tr>" + "".join(f"<td>{html.escape(str(v))}</td>" for v in (
            r["outcome"], r["id"] + (" (beyond the thesis)" if str(r["beyond_thesis"]) == "True" else ""),
            r["section"], r["statement"], r["measured"], r["reason"])) + f"<td>{links}</td></tr>")
    df["beyond_thesis"] = df["beyond_thesis"].astype(str) == "True"
    page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>Claims</title><style>"
            "body{font-family:sans-serif;font-size:13px;margin:1em}table{border-collapse:collapse}"
            "td,th{padding:2px 6px;border-bottom:1px solid #ddd;vertical-align:top}th{background:#f4f4f4}"
            "</style></head><body><h3>Claims of thesis chapters 2-4 and their outcomes</h3>"
            f"<p>{html.escape(outcome_counts(df))}.</p><table><tr><th>outcome</th><th>result</th>"
            "<th>section</th><th>statement</th><th>measured</th><th>why</th><th>evidence</th></tr>"
            + "".join(rows) + "</table></body></html>\n")
    csv.with_suffix(".html").write_text(page)


def main(argv=None) -> int:
    """Command line: write RESULTS/claims.csv, claims.md and claims_series.csv."""
    parser = argparse.ArgumentParser(prog="python -m nlsph.publish.claims",
                                     description="The claims ledger and its outcomes.")
    parser.add_argument("results", nargs="?", default="results", type=Path)
    parser.add_argument("--out", type=Path, default=None, help="directory for the files (default RESULTS)")
    args = parser.parse_args(argv)
    out = args.out or args.results
    for path in write_claims(args.results, out / "claims.csv", out / "claims.md"):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())

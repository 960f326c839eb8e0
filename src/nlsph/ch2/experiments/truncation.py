"""Lemmas 1, 3, 5, 7: truncation errors of schemes (2.5) and (2.18) on stationary particles.

Each scheme's spatial operator applied to the exact u = cos x (t = 0) at the
particles, minus the operator it approximates, sup over the particles, against
h_bar (Lemmas 1, 5: consistency with the nonlocal operator) or max(h_bar, delta)
(Lemmas 3, 7: with the local one), on the layouts of ``nlsph.ch2.stationary``
(c = cos(2x)/3, b = 0) and the horizons fixed (delta = 0.2), 4h, sqrt(h), h^2:

- ``lemma1``: sum_k (c_j u_j - c_{j-k} u_{j-k}) W^L_{k,j} - L^delta(u)(x_j), Model I
  (singular kernel), the one-sided operator (2.3) on the side the scheme upwinds to;
- ``lemma3``: the same sum - (c u)_x(x_j);
- ``lemma5_A``: A^h(u)(x_j) - A_delta(u)(x_j), Model II (cubic B-spline);
- ``lemma5_D``: D^h(u)(x_j) - D_delta(u)(x_j);
- ``lemma7_A``: A^h(u)(x_j) - (c u)_x(x_j);
- ``lemma7_V``: max{delta_bar, x_j - x_{j-l_j}, x_{j+r_j} - x_j} D^h(u)(x_j).

The discrete operators are the compiled kernels' (one Euler step with dt = 1 and no
source, ``stationary.apply_operator``): A^h with mu = 0, max{...} D^h with c = 0,
mu = 1 (D^h then by division).  The continuum operators are closed forms on
trigonometric polynomials (``kernels`` transforms by Gauss-Legendre per polynomial
piece, exact to rounding).  On the jittered layout each level is the maximum over
``seeds`` realisations (one realisation's sup depends on its most extreme local
configuration; the maximum over several is steadier from level to level).

Findings (paper config, N = 320 ... 10240).  The Model I lemmas and Lemma 7's
viscosity term are first order on every layout and path (least squares 0.93-1.06).
Model II's A^h and D^h are first order against the nonlocal operators on the fixed
horizon and delta_bar = 4h of the non-uniform layouts, but faster where the
symmetric sums cancel the O(h_bar) term: order 2 on the uniform layout with
delta_bar = 4h (neighbours exactly at the horizon, no tail cell) and about 1.5 with
delta_bar = sqrt(h) (the h_bar^2/delta term of Lemma 5, h^1.5).  A^h - (c u)_x is order
2 in delta for delta >> h_bar (the antisymmetric kernel's second moment vanishes,
the thesis' own explanation of Model II's accuracy in section 2.3.3) and order 2 on
delta_bar = h^2 except on the jittered layout (order 0.95): Lemma 7's O(max(h_bar,
delta)) for A^h is an upper bound, and Model II's first order in Theorem 4.2 comes
from the viscosity term.  The lemmas are bounds: the table passes a series when its
order is at least the stated one minus 0.2 (``tables.bound_rows``).

Which series carry a claim is in ``nlsph.ch2.tables.TRUNCATION_CLAIMS``; the others
(the local lemmas on the fixed horizon, where the error tends to the O(delta)
difference of the nonlocal and local operators, and Lemma 5 on delta = h^2, whose
bound h_bar^2/delta does not vanish) are stored as measured.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from .. import stationary as st
from ..runs import warm_up as _warm_up

if TYPE_CHECKING:  # imported in run(): the parse imports this module for check()
    import xarray as xr

THESIS = "Lemmas 1, 3 (Model I) and 5, 7 (Model II): consistency of schemes (2.5), (2.18) on stationary particles"
QUANTITIES = ("lemma1", "lemma3", "lemma5_A", "lemma5_D", "lemma7_A", "lemma7_V")
DESCRIPTION = {
    "lemma1": "Model I: L_h^delta u - L^delta u (eq. 2.3)",
    "lemma3": "Model I: L_h^delta u - (c u)_x",
    "lemma5_A": "Model II: A^h u - A_delta u",
    "lemma5_D": "Model II: D^h u - D_delta u",
    "lemma7_A": "Model II: A^h u - (c u)_x",
    "lemma7_V": "Model II: max{delta_bar, x_j - x_{j-l}, x_{j+r} - x_j} D^h u",
}


def warm_up(cfg: dict) -> None:
    """Both models' compiled entry points (booked as JIT time)."""
    _warm_up({"models": ["I", "II"]})


def check(name: str, cfg: dict) -> None:
    """Constraints the schema cannot express; ValueError naming the key."""
    if cfg.get("delta", 0.2) >= math.pi:
        raise ValueError(f"delta={cfg['delta']} must be smaller than pi (half the period)")
    if sorted(cfg["N"]) != list(cfg["N"]) or len(set(cfg["N"])) != len(cfg["N"]):
        raise ValueError(f"N={cfg['N']} must be strictly increasing")


def estimate(cfg: dict) -> dict:
    """One operator application per (model, layout, seed, path, N): milliseconds each."""
    return {"mem_mb": 300, "runtime": 1}


def _evaluator(x: np.ndarray, K: int = 4):
    """Real value at t = 0 of a trigonometric polynomial (``sources`` dict) at x, with
    exp(i k x), |k| <= K, computed once per layout (``sources.evaluate`` at t = 0)."""
    E = np.exp(1j * np.outer(np.arange(-K, K + 1), x))

    def value(p: dict) -> np.ndarray:
        out = np.zeros(x.size, complex)
        for (kx, _), v in p.items():
            out += v * E[kx + K]
        return out.real
    return value


def _sup_errors(x: np.ndarray, R: float, value) -> dict:
    u = np.cos(x)
    left = st.upwind_left(x)
    Lh = st.apply_operator("I", x, u, R)
    Lnl = np.where(left, value(st.model1_flux(R, +1)), value(st.model1_flux(R, -1)))
    local = value(st.local_flux())
    Ah = st.apply_operator("II", x, u, R, mu=0.0)
    Vh = -st.apply_operator("II", x, u, R, mu=1.0, fields=np.zeros(3))      # max{...} D^h u
    Dh = Vh / st.viscosity_reach(x, R)
    A = value(st.model2_advection(R))
    D = value(st.model2_diffusion(R))
    diffs = {"lemma1": Lh - Lnl, "lemma3": Lh - local, "lemma5_A": Ah - A, "lemma5_D": Dh - D,
             "lemma7_A": Ah - local, "lemma7_V": Vh}
    return {k: float(np.max(np.abs(v))) for k, v in diffs.items()}


def run(cfg: dict) -> xr.Dataset:
    """error(quantity, layout, path, N), the spacings and the support radii."""
    import xarray as xr

    layouts, paths = list(cfg["layouts"]), list(cfg["paths"])
    Ns = np.asarray(cfg["N"], int)
    delta, seeds = cfg.get("delta", 0.2), [int(s) for s in cfg.get("seeds", [0])]
    h = 2 * np.pi / Ns
    err = np.zeros((len(QUANTITIES), len(layouts), len(paths), len(Ns)))
    hbar = np.zeros((len(layouts), len(Ns)))
    hlow = np.full_like(hbar, np.inf)
    R = np.array([[st.support(p, hh, delta) for hh in h] for p in paths])
    for b, lay in enumerate(layouts):
        for n, N in enumerate(Ns):
            for seed in (seeds if lay == "jittered" else seeds[:1]):
                x = st.layout(lay, int(N), seed)
                hb, hl = st.spacings(x)
                hbar[b, n], hlow[b, n] = max(hbar[b, n], hb), min(hlow[b, n], hl)
                value = _evaluator(x)
                for p in range(len(paths)):
                    e = _sup_errors(x, float(R[p, n]), value)
                    for q, name in enumerate(QUANTITIES):
                        err[q, b, p, n] = max(err[q, b, p, n], e[name])
    ds = xr.Dataset(
        {
            "error": (("quantity", "layout", "path", "N"), err, {
                "long_name": "sup_j |discrete operator - operator approximated| at u = cos x (lemma7_V: "
                             "sup_j of the viscosity term itself)", "units": "1"}),
            "h_bar": (("layout", "N"), hbar, {"long_name": "largest spacing h_bar (jittered: over the seeds)",
                                              "units": "1"}),
            "h_low": (("layout", "N"), hlow, {"long_name": "smallest spacing (jittered: over the seeds)",
                                              "units": "1"}),
            "delta": (("path", "N"), R, {"long_name": "support radius: delta (Model I) or delta_bar (Model II)",
                                         "units": "1"}),
            "h": ("N", h, {"long_name": "mean spacing 2 pi / N", "units": "1"}),
            "description": ("quantity", [DESCRIPTION[q] for q in QUANTITIES],
                            {"long_name": "what is measured", "units": "1"}),
        },
        coords={"quantity": list(QUANTITIES), "layout": layouts, "path": paths, "N": Ns})
    ds.quantity.attrs.update(long_name="truncation quantity (lemma and operator)", units="1")
    ds.layout.attrs.update(long_name="particle layout (uniform offset by h/2, graded, jittered)", units="1")
    ds.path.attrs.update(long_name="horizon: fixed delta, or the path delta(h)", units="1")
    ds.attrs.update(thesis_reproduces=THESIS, seeds=str(seeds), velocity="c(x) = cos(2x)/3, b = 0",
                    u="cos x (t = 0)", grading=st.GRADING, jitter=st.JITTER)
    return ds

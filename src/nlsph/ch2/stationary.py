"""Stationary non-uniform particles (thesis sections 2.1.2-2.1.3 and 2.2.2-2.2.3).

Theorems 1 and 4 and Lemmas 1-7 are stated for a general stationary, non-uniform
set of particles {x_j}, with h_bar = sup (x_{j+1} - x_j) and h_low = inf (x_{j+1} - x_j);
the moving-particle results (Theorems 2, 3, 5, 6) are built on them (section 2.1.4).
Here the particles stay where they start (b = 0), on the periodic cell [0, 2 pi):

- layouts (:func:`layout`): ``uniform`` x_j = (j + 1/2) h (offset by half a
  spacing: with x_j = j h and 8 | N a particle sits at each zero pi/4 + k pi/2 of c,
  where the upwind side of Model I is decided by the rounding of c_j = 1e-17, and
  the scheme and the measured one-sided operator can disagree there by O(delta)); ``graded`` x_j = g(j h) with the
  smooth periodic map g(s) = s + a sin s (spacing from (1 - a) h to (1 + a) h);
  ``jittered`` x_j = (j + theta xi_j) h with seeded xi_j uniform in (-1, 1);
- velocity c(x) = cos(2x)/3 of section 2.3 (it changes sign, so Model I upwinds to
  the left or the right particle by particle), u = cos(x - t), u0 = cos x;
- Model I: scheme (2.5) with the singular kernel 1/(delta z); Model II: scheme
  (2.18) with the cubic B-spline, support radius delta_bar, mu = ||c||_inf = 1/3.

With b = 0 the moving-particle kernels of ``schemes.simulate`` are these schemes
exactly: (2.10) and (2.12) both reduce to (2.5) (b' = 0, b_{j-k} = 0), (2.21) and
(2.23) both to (2.18) (b' = 0, B = 0), so one scheme per model is run.  The
sources are built from the kernel transforms of ``kernels`` as in ``sources`` (exact
to rounding): f = u_t + L^delta[c u] (Model I), f = u_t + A[c; u] - delta_bar mu D[u]
(Model II) on the fixed horizon (error against the nonlocal solution, which is
cos(x - t) itself), f = u_t + (c u)_x on the delta -> 0 paths (error against the
local solution).

The discrete operators themselves (for the truncation errors of Lemmas 1, 3, 5, 7)
come from one forward-Euler step of the same kernels with dt = 1 and no source:
L_h u = u - U^1 (:func:`apply_operator`).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from . import sources
from .kernels import get_kernel, upwind_symbol, viscosity_symbol
from .labels import PATHS

# The parse imports this module (for the experiments' check()): the compiled schemes
# (numba) are imported by the functions that run them, as in nlsph.ch2.runs.

TWO_PI = 2.0 * math.pi
LAYOUTS = ("uniform", "graded", "jittered")
KERNEL = {"I": "singular", "II": "bspline"}
C_STAT = {(2, 0): 1 / 6, (-2, 0): 1 / 6}          # c = cos(2x)/3 (section 2.3), b = 0
FIELDS = np.array([0.0, 1.0 / 3.0, 0.0])           # (c0, c2, b1): c = cos(2x)/3, b = 0
C_NORM = 1.0 / 3.0                                 # ||c||_inf
MU = C_NORM                                        # Model II: mu >= ||c||_inf (section 2.2.1)
GRADING = 0.5                                      # graded: spacing from h/2 to 3h/2
JITTER = 0.3                                       # jittered: |x_j - j h| <= 0.3 h
NO_HISTORY = np.empty(0)


def layout(name: str, N: int, seed: int = 0) -> np.ndarray:
    """Particle positions of one layout, increasing in [0, 2 pi) (see the module docstring).

    Parameters
    ----------
    name : "uniform", "graded" or "jittered"
    N : number of particles, h = 2 pi / N
    seed : seed of the jittered layout (the generator is seeded with (seed, N))
    """
    h = TWO_PI / N
    s = h * np.arange(N)
    if name == "uniform":
        return s + 0.5 * h
    if name == "graded":
        return s + GRADING * np.sin(s)
    if name == "jittered":
        xi = np.random.default_rng([seed, N]).uniform(-1.0, 1.0, N)
        x = (np.arange(N) + JITTER * xi) * h
        return np.sort(np.mod(x, TWO_PI))
    raise ValueError(f"layout={name!r}: must be one of {LAYOUTS}")


def spacings(x: np.ndarray) -> tuple[float, float]:
    """(h_bar, h_low): largest and smallest periodic spacing of increasing positions x."""
    d = np.diff(np.concatenate([x, [x[0] + TWO_PI]]))
    return float(d.max()), float(d.min())


def support(path: str, h: float, delta: float) -> float:
    """Support radius R: ``delta`` on the fixed horizon, else the AC path at h = 2 pi / N."""
    return delta if path == "fixed" else PATHS[path](h)


def dt_bound(model: str, h_low: float, mu: float = MU) -> float:
    """Largest dt of Lemma 2 (dt ||c|| / h_low <= 1) or Lemma 6 (2 dt mu / h_low <= 1)."""
    return h_low / C_NORM if model == "I" else h_low / (2.0 * mu)


# --- exact operators on trigonometric polynomials (the continuum side of the lemmas)

def model1_flux(R: float, side: int) -> dict:
    """L^delta[c u] (eq. 2.3) on upwind side s = +1 (left neighbours, c > 0) or -1, u = cos(x - t)."""
    kernel = get_kernel(KERNEL["I"])
    sym = lambda beta: side * upwind_symbol(kernel, R, side * beta)
    return sources.x_symbol(sources.mul(C_STAT, sources.U), sym)


def model2_advection(R: float) -> dict:
    """A_delta[u] = int c((x+y)/2)(u(x) + u(y)) w(y - x) dy (eq. 2.13), u = cos(x - t)."""
    return sources.model2_A(get_kernel(KERNEL["II"]), R, C_STAT, sources.U)


def model2_diffusion(R: float) -> dict:
    """D_delta[u] = int (u(y) - u(x)) w(y - x)/(y - x) dy (eq. 2.13), u = cos(x - t)."""
    kernel = get_kernel(KERNEL["II"])
    return sources.x_symbol(sources.U, lambda beta: viscosity_symbol(kernel, R, beta))


def local_flux() -> dict:
    """(c u)_x, u = cos(x - t)."""
    return sources.dx(sources.mul(C_STAT, sources.U))


@lru_cache(maxsize=None)
def source(model: str, R: float, local: bool, mu: float = MU) -> np.ndarray:
    """Packed source (``sources.coefficients``) for which cos(x - t) solves the model.

    local: f = u_t + (c u)_x; else Model I f = u_t + L^delta[c u] per upwind side,
    Model II f = u_t + A_delta[u] - R mu D_delta[u] (viscosity R mu, notes item 9)."""
    ut = sources.dt(sources.U)
    if local:
        return sources.coefficients([sources.add(ut, local_flux())])
    if model == "I":
        return sources.coefficients([sources.add(ut, model1_flux(R, +1)),
                                     sources.add(ut, model1_flux(R, -1))])
    return sources.coefficients([sources.add(ut, model2_advection(R),
                                             sources.scale(model2_diffusion(R), -R * mu))])


# --- compiled runs

def _simulate(model, x0, u0, steps, dt, R, mu, coef, fields):
    from .schemes import simulate

    kernel = get_kernel(KERNEL[model])
    return simulate(x0, u0, int(steps), float(dt), 1 if model == "I" else 2, 1, float(R), kernel.code,
                    float(mu), coef, fields, 1e300, NO_HISTORY)


def run(model: str, x0: np.ndarray, R: float, dt: float, T: float, local: bool,
        mu: float = MU) -> tuple[np.ndarray, np.ndarray, int]:
    """Forward Euler from u0 = cos x to T with dt' = T / ceil(T / dt) <= dt on stationary x0.

    Returns (x, U^n, n): positions (x0 up to rounding), the last iterate and n steps."""
    steps = int(math.ceil(T / dt - 1e-12))
    x, u, _, unstable, done = _simulate(model, x0, np.cos(x0), steps, T / steps, R, mu,
                                        source(model, float(R), bool(local), float(mu)), FIELDS)
    if unstable >= 0:                      # cannot happen for finite data and bound 1e300
        raise FloatingPointError(f"Model {model}: non-finite iterate at step {unstable}")
    return x, u, steps


def apply_operator(model: str, x: np.ndarray, u: np.ndarray, R: float, mu: float = 0.0,
                   fields: np.ndarray = FIELDS) -> np.ndarray:
    """The scheme's spatial operator at the particles: Model I sum_k (c_j u_j - c_{j-k} u_{j-k}) W^L_{k,j}
    (eq. 2.5), Model II A^h - mu max{delta_bar, x_j - x_{j-l_j}, x_{j+r_j} - x_j} D^h (eq. 2.18).

    One forward-Euler step with dt = 1 and no source: L_h u = u - U^1."""
    coef = np.zeros((2, 3, 3), complex)
    _, u1, *_ = _simulate(model, x, u, 1, 1.0, R, mu, coef, fields)
    return u - u1


def viscosity_reach(x: np.ndarray, R: float) -> np.ndarray:
    """max{R, x_j - x_{j-l_j}, x_{j+r_j} - x_j} of scheme (2.18), l_j, r_j = max(#{d_k <= R}, 1).

    The neighbour counts use the compiled cutoff R (1 + TIE) of ``schemes``."""
    from .schemes import TIE

    n = x.size
    xe = np.concatenate([x - TWO_PI, x, x + TWO_PI])
    Rc = R * (1.0 + TIE)
    j = np.arange(n) + n
    right = np.searchsorted(xe, xe[j] + Rc, side="right") - 1     # farthest right within R
    left = np.searchsorted(xe, xe[j] - Rc, side="left")           # farthest left within R
    r = np.maximum(right - j, 1)
    lft = np.maximum(j - left, 1)
    return np.maximum(R, np.maximum(xe[j + r] - xe[j], xe[j] - xe[j - lft]))


def upwind_left(x: np.ndarray) -> np.ndarray:
    """True where Model I upwinds to the left (c(x_j) > 0), as the compiled scheme decides.

    Raises if some |c(x_j)| is at rounding level, where that decision is rounding's."""
    c = FIELDS[1] * np.cos(2.0 * x)
    if np.min(np.abs(c)) < 1e-12:
        raise ValueError("a particle sits at a zero of c = cos(2x)/3: its upwind side is not defined")
    return c > 0.0

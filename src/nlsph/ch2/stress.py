"""Chapter-2 stress runs: the section-2.3 problem outside the conditions the thesis proves.

NumPy in, NumPy out.  One :func:`stress_run` = one forward-Euler run of
``schemes.simulate`` with an explicit blow-up bound, optional perturbed initial
positions, a viscosity mu of choice and the max-norm history; the experiments in
``ch2/experiments/stress_*.py`` loop over it and build the Datasets.

A run is *unstable* when max_j |U_j^n| leaves [-GROWTH, GROWTH] (the exact solution
has |u| <= 1 and a stable run stays within (1 + dt ||c'||)^n of it, e^{2T/3} < 2 at
T = 1) or turns non-finite; it stops at that step.
"""

from __future__ import annotations

import math

import numpy as np

from . import sources
from .kernels import get_kernel
from .labels import PATHS
from .runs import cfl_limit, n_steps, source_coefficients

# The parse imports this module (for the stress experiments' check()): the compiled
# schemes (numba) are imported by the functions that run them, as in nlsph.ch2.runs.

GROWTH = 10.0                          # max|U^n| > GROWTH: unstable (exact max|u| = 1)
C_PRIME = 2.0 / 3.0                    # ||c'||_inf for c = cos(2x)/3 (Lemmas 2 and 6)
KERNEL = {"I": "singular", "II": "bspline"}
NO_HISTORY = np.empty(0)               # always passed: numba caches no signature with omitted arguments


def horizon(name: str, h: float, delta: float = 0.2) -> float:
    """Support radius of a horizon name: "fixed" (delta), an AC path, "h2_10" (h^2/10) or "one" (1)."""
    if name == "fixed":
        return delta
    if name == "h2_10":
        return h * h / 10.0
    if name == "one":
        return 1.0
    return PATHS[name](h)



def stress_run(model: str, scheme: int, N: int, R: float, c_dt: float, T: float, local: bool,
               mu: float = sources.MU, jitter=None, growth: float = GROWTH,
               history: bool = False) -> dict:
    """One section-2.3 run that may blow up; never raises on instability.

    Parameters
    ----------
    model : "I" or "II" (kernel: singular for I, B-spline for II)
    scheme : 1 or 2
    N, R, c_dt, T : particles, support radius, dt/h, final time (dt = T / ceil(T/(c_dt h)))
    local : bool
        Local source and error against the local solution (AC) instead of the nonlocal ones.
    mu : float
        Model II viscosity coefficient (source and scheme use the same mu).
    jitter : array (N,), optional
        Initial positions x0_j = (j + jitter_j) h (jitter in (-1/2, 1/2)).
    growth : float
        Blow-up bound on max|U^n|.
    history : bool
        Also return max_j |U_j^n|, n = 0..steps_done.

    Returns
    -------
    dict with error (max error of the last kept iterate at its time), umax, steps,
    unstable_step (-1: reached T), steps_done, dt and optionally history.
    """
    from .schemes import simulate

    kernel = get_kernel(KERNEL[model])
    h = 2.0 * math.pi / N
    steps = n_steps(h, c_dt, T)
    dt = T / steps
    x0 = h * (np.arange(N) + (0.0 if jitter is None else np.asarray(jitter, float)))
    coef = source_coefficients(model, KERNEL[model], int(scheme), float(R), bool(local), float(mu))
    hist = np.full(steps + 1, np.nan) if history else NO_HISTORY
    x, u, _, unstable, done = simulate(x0, np.cos(x0), steps, dt, 1 if model == "I" else 2,
                                       int(scheme), float(R), kernel.code, float(mu), coef,
                                       sources.FIELDS, float(growth), hist)
    out = {"error": float(np.max(np.abs(u - np.cos(x - done * dt)))), "umax": float(np.max(np.abs(u))),
           "steps": steps, "unstable_step": int(unstable), "steps_done": int(done), "dt": dt}
    if history:
        out["history"] = hist
    return out


def first_unstable_ratio(model: str, scheme: int, N: int, R_of_h, T: float, local: bool,
                         ratios=(0.5, 1, 2, 4, 8, 16), r_max: float = 1024.0, n_bisect: int = 6):
    """Smallest dt / dt_bound (Lemma 2 or 6 bound) at which the run blows up, by doubling then bisection.

    Returns (last stable ratio, first unstable ratio or inf, list of (ratio, run dict))
    for the doubling ratios (``ratios``, then x2 up to ``r_max``)."""
    h = 2.0 * math.pi / N
    R = R_of_h(h)
    base = cfl_limit(model, T)
    tried = []
    seq = list(ratios)
    while seq[-1] < r_max:
        seq.append(seq[-1] * 2)
    lo, hi = 0.0, math.inf
    for r in seq:
        run = stress_run(model, scheme, N, R, r * base, T, local, history=True)
        tried.append((r, run))
        if run["unstable_step"] >= 0:
            hi = r
            break
        lo = r
        if r >= ratios[-1] and n_steps(h, r * base, T) == 1:
            break                          # one step: nothing left to blow up
    if math.isfinite(hi) and lo > 0:
        for _ in range(n_bisect):
            mid = math.sqrt(lo * hi)
            if stress_run(model, scheme, N, R, mid * base, T, local)["unstable_step"] >= 0:
                hi = mid
            else:
                lo = mid
    return lo, hi, tried


def growth_bound(dt: float, n: int) -> float:
    """(1 + dt ||c'||_inf)^n, the amplification bound of Lemmas 2 and 6."""
    return (1.0 + dt * C_PRIME) ** n


def jitter(N: int, amplitude: float, seed: int) -> np.ndarray:
    """Seeded uniform perturbation of amplitude ``amplitude`` (in units of h) of the initial positions."""
    return amplitude * np.random.default_rng(seed).uniform(-1.0, 1.0, N)


def maximum_principle(model: int, scheme: int, mu: float, c: float = 0.7, n: int = 128,
                      steps: int = 200, seed: int = 5, R: float = 0.3, c_dt: float = 0.9):
    """Constant c, stationary particles (b = 0), no source, discontinuous data: overshoot past [min u0, max u0].

    dt = c_dt times the Lemma-2/6 bound on the minimum spacing (Model II's bound with
    mu = |c|).  Returns (max overshoot over the steps, unstable_step)."""
    from .schemes import simulate

    rng = np.random.default_rng(seed)
    h = 2 * math.pi / n
    x0 = np.sort((np.arange(n) + 0.4 * rng.uniform(-1, 1, n)) * h)
    hmin = np.min(np.diff(np.concatenate([x0, [x0[0] + 2 * math.pi]])))
    dt = c_dt * (hmin / c if model == 1 else hmin / (2 * c))
    u0 = np.cos(x0) + 0.5 * np.sign(np.sin(3 * x0))
    coef = np.zeros((2, 3, 3), complex)
    fields = np.array([c, 0.0, 0.0])
    over = 0.0
    unstable = -1
    u = u0
    for chunk in range(steps // 10):
        _, u, _, unstable, _ = simulate(x0, u, 10, dt, model, scheme, R, 2 if model == 2 else 0, mu,
                                        coef, fields, 1e6 * GROWTH, NO_HISTORY)
        over = max(over, float(u.max() - u0.max()), float(u0.min() - u.min()))
        if unstable >= 0:
            unstable += 10 * chunk
            break
    return over, unstable


def step_operator(model: str, scheme: int, N: int, R: float, t: float,
                  mu: float = sources.MU, fields: np.ndarray = sources.FIELDS) -> np.ndarray:
    """The N x N matrix L of one forward-Euler step U^{n+1} = (I - dt L) U^n + dt f at time t.

    Positions frozen at x(t) (exact trajectories from the uniform grid); column i is
    e_i - U^1 of one step with dt = 1, no source, from U^0 = e_i.  ``fields`` =
    (c0, c2, b1) as in ``schemes.simulate`` (default: section 2.3); b1 = 0 keeps the
    particles on the uniform grid (the closed-form CFL cases of the tests)."""
    kernel = get_kernel(KERNEL[model])
    h = 2.0 * math.pi / N
    s0, c0 = np.sin(0.5 * h * np.arange(N)), np.cos(0.5 * h * np.arange(N))
    from .schemes import positions, simulate
    fields = np.asarray(fields, float)
    x = np.empty(N)
    positions(s0, c0, t, x, float(fields[2]))
    coef = np.zeros((2, 3, 3), complex)
    L = np.empty((N, N))
    e = np.zeros(N)
    for i in range(N):
        e[i] = 1.0
        _, u, *_ = simulate(x, e, 1, 1.0, 1 if model == "I" else 2, int(scheme), float(R),
                            kernel.code, float(mu), coef, fields, 1e300, NO_HISTORY)
        L[:, i] = e - u
        e[i] = 0.0
    return L


def critical_dt(eigenvalues, growth_rate: float | None = None) -> float:
    """Largest dt with max |1 - dt lam| <= 1 + dt g over the eigenvalues lam of L.

    g defaults to 2 max(g_L, ||c'||), g_L = max(0, -min Re lam) the growth rate of the
    semi-discrete system u' = -L u itself (the factor 2 leaves room so that the
    threshold measures forward Euler, not the ODE).  |1 - dt lam|^2 <= (1 + dt g)^2
    <=> dt (|lam|^2 - g^2) <= 2 (Re lam + g)."""
    lam = np.asarray(eigenvalues)
    g = growth_rate if growth_rate is not None else 2.0 * max(-lam.real.min(), C_PRIME, 0.0)
    big = np.abs(lam) ** 2 > g * g
    if not np.any(big):
        return math.inf
    return float(np.min(2.0 * (lam.real[big] + g) / (np.abs(lam[big]) ** 2 - g * g)))


def semidiscrete_growth(eigenvalues) -> float:
    """g_L = max(0, -min Re lam): growth rate of u' = -L u (positions frozen)."""
    return float(max(0.0, -np.asarray(eigenvalues).real.min()))


def positivity_dt(L: np.ndarray) -> float:
    """Largest dt with a nonnegative diagonal of I - dt L: dt <= 1 / max_j L_jj.

    This is the coefficient-of-u_j condition of Lemmas 2 and 6 evaluated with the
    actual weights at the frozen positions (the off-diagonal signs do not depend on
    dt; for Model I they are not all nonnegative where c_hat changes sign)."""
    return float(1.0 / np.max(np.diag(L)))

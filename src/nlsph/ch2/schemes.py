"""Compiled particle schemes of chapter 2 on the periodic cell [0, 2 pi).

A run is "positions at t_n, weights for these positions, one forward-Euler
update": the weights W^L_{k,j} (eq. 2.5) and W_{j,j+k}, N_{j,delta} (section 2.2.2)
are recomputed every step from exact cell integrals, because the particles move.

Particles are ordered and stay ordered (exact trajectories of dx/dt = sin x), so
the neighbours of particle j are j +- k, with distances unwrapped across 2 pi.

Velocity fields: c(x) = c0 + c2 cos(2x) and b(x) = b1 sin(x), given as
``fields = (c0, c2, b1)``; section 2.3 uses (0, 1/3, 1).  b1 = 0 gives stationary
particles (used by the maximum-principle test with constant c).
The source is f(x, t) = Re sum_k C_k(t) exp(i k x) with
C_k(t) = sum_m coef[side, k + K, m] exp(i (m - 1) t), built by ``sources.py``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from nlsph.pipeline.runner import numbacache

numbacache.register()   # before the cache=True kernels: a cache that does not depend on the checkout's path

TWO_PI = 2.0 * math.pi

# fastmath for the neighbour sums, without "contract" and "reassoc": whether LLVM fuses
# a multiply and an add into one FMA, and how it splits a reassociated sum across vector
# lanes, depend on where a function is inlined, so with them the same source compiled
# fresh and loaded from numba's cache gave answers 2e-14 apart (a result depended on the
# state of the cache a job started from; test_results_do_not_depend_on_numba_cache_state).
# The sums are therefore added in the code's order.  Model I forms its terms in an
# elementwise loop (which vectorises) and adds them in eight fixed lanes (``_lane_sum``):
# 0.94 -> 1.2 ns per interaction.  Model II vectorises across particles instead
# (``_model2_update``): rank by rank, each particle's sums still one term at a time.
# "arcp" (a / R as a * (1/R) for the loop-invariant R) is kept: another 1.8x.
FAST = {"nnan", "ninf", "nsz", "arcp", "afn"}      # a set: numba rejects a frozenset

# A neighbour at distance d counts as inside the horizon R when d <= R (1 + TIE).  On the
# uniform start of the delta = 4h path the fourth neighbour sits exactly at R, and with
# a bare d <= R the last bit of each computed position decided, particle by particle,
# whether it was in: errors moved by 4e-5 and a CFL threshold by 5 % between two
# equally valid roundings.  1e-12 R is far above the rounding of a distance (1e-15)
# and far below any spacing.  The kernels themselves (P, F) still end at R.
TIE = 1e-12

# The small helpers below are ordinary compiled functions, which LLVM inlines when it
# links a kernel. With numba's inline="always" each call site was copied into the
# caller's IR and typed and lowered again: an empty cache compiled Model I in 9.5 s
# instead of 7.5 s, and Model II in 10.4 s instead of 9.7 s. Without it the results
# are bit-identical and the kernels as fast (24 runs, both models, every path).
# error_model="numpy" keeps the division semantics they had inside the kernels (inf,
# no ZeroDivisionError check). Only ``_simulate`` is inlined by numba: with ``model`` a
# constant there, numba drops the other model's branches before typing them.


@numba.njit(cache=True, error_model="numpy")
def cutoff(R):
    """The largest distance counted as a neighbour of horizon R: R (1 + TIE)."""
    return R * (1.0 + TIE)


@numba.njit(cache=True, error_model="numpy")
def _lane_sum(buf, n):
    """sum of buf[:n] in eight lanes (lane q: q, q + 8, ...; the rest in lane 0), added
    in a fixed order: the order is the code's, and the lanes vectorise."""
    a0 = a1 = a2 = a3 = a4 = a5 = a6 = a7 = 0.0
    k = 0
    while k + 8 <= n:
        a0 += buf[np.uint64(k)]
        a1 += buf[np.uint64(k + 1)]
        a2 += buf[np.uint64(k + 2)]
        a3 += buf[np.uint64(k + 3)]
        a4 += buf[np.uint64(k + 4)]
        a5 += buf[np.uint64(k + 5)]
        a6 += buf[np.uint64(k + 6)]
        a7 += buf[np.uint64(k + 7)]
        k += 8
    while k < n:
        a0 += buf[np.uint64(k)]
        k += 1
    return ((a0 + a1) + (a2 + a3)) + ((a4 + a5) + (a6 + a7))


@numba.njit(cache=True, error_model="numpy")
def _rho(s):
    if s <= 1.0:
        return (2.0 / 3.0) * (1.0 - 1.5 * s * s + 0.75 * s * s * s)
    if s <= 2.0:
        t = 2.0 - s
        return t * t * t / 6.0
    return 0.0


@numba.njit(cache=True, error_model="numpy")
def _rho_int(s):
    # int_0^s rho
    if s <= 1.0:
        return (2.0 / 3.0) * (s - 0.5 * s**3 + 0.1875 * s**4)
    if s <= 2.0:
        t = 2.0 - s
        return 0.6875 * (2.0 / 3.0) + (1.0 - t**4) / 24.0
    return 0.5


@numba.njit(cache=True, error_model="numpy")
def moment_cdf(a, R, code):
    """P(a) = int_0^min(a,R) r eta(r) dr of the Model I kernels (P(R) = 1)."""
    a = min(a, R)
    if code == 0:                      # eta = 1/(R r): r eta = 1/R  (reading 6)
        return a / R
    d = 0.5 * R                        # -2 d/dr(rho(r/d)/d): by parts
    s = a / d
    return -2.0 * s * _rho(s) + 2.0 * _rho_int(s)


@numba.njit(cache=True, error_model="numpy")
def antisym_cdf(a, R):
    """F(a) = int_0^min(a,R) w(z) dz of the Model II B-spline kernel (reading 4)."""
    d = 0.5 * R
    return (2.0 / 3.0 - _rho(min(a, R) / d)) / d


@numba.njit(cache=True, error_model="numpy")
def _atan(x):
    """arctan x as Cephes' atan.c (S. L. Moshier): |x| reduced to [0, 0.66] by x,
    (x - 1)/(x + 1) or -1/x, then x + x^3 P(x^2)/Q(x^2).  Branch-free, so a loop of it
    vectorises where the libm call does not (4 ns against 12-16 ns per particle)."""
    a = abs(x)
    big = a > 2.41421356237309504880            # tan(3 pi / 8)
    mid = a > 0.66
    t = -1.0 / a if big else ((a - 1.0) / (a + 1.0) if mid else a)
    y0 = 0.5 * math.pi if big else (0.25 * math.pi if mid else 0.0)
    lo = 6.123233995736765886130e-17 if big else (3.061616997868382943065e-17 if mid else 0.0)
    z = t * t
    p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z
          - 7.500855792314704667340e1) * z - 1.228866684490136173410e2) * z - 6.485021904942025371773e1
    q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z
          + 4.328810604912902668951e2) * z + 4.853903996359136964868e2) * z + 1.945506571482613964425e2
    r = y0 + ((t * (z * p / q) + lo) + t)
    return r if x >= 0.0 else -r


@numba.njit(cache=True, error_model="numpy")
def atan2(y, x):
    """atan2 from ``_atan``: within 2 ulp of libm's (1 ulp on the trajectories; tested).
    x = 0 gives +-pi/2 for y != 0 (never reached here: cos(x0/2) is not 0 in floating point)."""
    r = _atan(y / x)
    if x < 0.0:
        r += math.pi if y >= 0.0 else -math.pi
    return r


@numba.njit(cache=True, error_model="numpy")
def _absmax(a):
    """np.max(np.abs(a)) (NaN if any entry is NaN) as a loop: numba's np.max is an
    nditer reduction that costs about 0.4 s of each model's cold compile."""
    m = abs(a[0])
    for j in range(a.size):
        v = abs(a[j])
        if math.isnan(v):
            return v
        if v > m:
            m = v
    return m


@numba.njit(cache=True, error_model="numpy")
def _all_finite(a):
    """np.all(np.isfinite(a)) as a loop (cheaper to compile)."""
    for j in range(a.size):
        if not math.isfinite(a[j]):
            return False
    return True


@numba.njit(cache=True, error_model="numpy")
def positions(s0, c0, t, x, b1=1.0):
    """Exact trajectories of dx/dt = b1 sin x: x(t) = 2 atan2(sin(x0/2) e^{b1 t}, cos(x0/2)) (notes 1)."""
    et = math.exp(b1 * t)
    for j in range(s0.size):
        x[j] = 2.0 * atan2(s0[j] * et, c0[j])


@numba.njit(cache=True)
def _source3(cosx, sinx, C0, C1, side, out):
    # _source for K = 3 in one pass: the same operations per particle in the same order,
    # the k loop unrolled so that the particle loop is innermost and vectorises
    a0, a1 = C0[3].real, C1[3].real
    r10, i10, r11, i11 = C0[4].real, C0[4].imag, C1[4].real, C1[4].imag
    q10, p10, q11, p11 = C0[2].real, C0[2].imag, C1[2].real, C1[2].imag
    r20, i20, r21, i21 = C0[5].real, C0[5].imag, C1[5].real, C1[5].imag
    q20, p20, q21, p21 = C0[1].real, C0[1].imag, C1[1].real, C1[1].imag
    r30, i30, r31, i31 = C0[6].real, C0[6].imag, C1[6].real, C1[6].imag
    q30, p30, q31, p31 = C0[0].real, C0[0].imag, C1[0].real, C1[0].imag
    for j in range(out.size):
        c, d = cosx[j], sinx[j]
        first = side[j] == 0
        acc = a0 if first else a1
        a, b = 1.0, 0.0
        pr = a * c - b * d                # k = 1
        pi = a * d + b * c
        ar, ai, br, bi = (r10, i10, q10, p10) if first else (r11, i11, q11, p11)
        acc += (ar * pr - ai * pi) + (br * pr - bi * (-pi))
        a, b = pr, pi                     # k = 2
        pr = a * c - b * d
        pi = a * d + b * c
        ar, ai, br, bi = (r20, i20, q20, p20) if first else (r21, i21, q21, p21)
        acc += (ar * pr - ai * pi) + (br * pr - bi * (-pi))
        a, b = pr, pi                     # k = 3
        pr = a * c - b * d
        pi = a * d + b * c
        ar, ai, br, bi = (r30, i30, q30, p30) if first else (r31, i31, q31, p31)
        acc += (ar * pr - ai * pi) + (br * pr - bi * (-pi))
        out[j] = acc


@numba.njit(cache=True)
def _source(cosx, sinx, t, coef, side, out):
    # f_j = Re sum_k C_k(t) z_j^k with z_j = exp(i x_j); coef[s, k+K, m] multiplies exp(i(m-1)t)
    K = (coef.shape[1] - 1) // 2
    et = np.array([complex(math.cos(t), -math.sin(t)), 1.0 + 0.0j,
                   complex(math.cos(t), math.sin(t))])
    C = np.zeros((coef.shape[0], coef.shape[1]), dtype=np.complex128)
    for s in range(coef.shape[0]):
        for k in range(coef.shape[1]):
            for m in range(3):
                C[s, k] += coef[s, k, m] * et[m]
    # Real arithmetic, k outer and particles inner so that the particle loop vectorises.
    # The operations are those of the complex form, in the same order (bit-identical):
    # zk *= z is (zr zr' - zi zi', zr zi' + zi zr'); Re(C zk) = C.re zk.re - C.im zk.im;
    # Re(C' conj(zk)) = C'.re zk.re - C'.im (-zk.im); acc += Re(C zk) + Re(C' conj(zk)).
    n = out.size
    s1 = coef.shape[0] - 1                # Model II and local sources: side 0 only
    if K == 3:                            # every source of section 2.3: one pass
        _source3(cosx, sinx, C[0], C[s1], side, out)
        return
    zr = np.ones(n)
    zi = np.zeros(n)
    for j in range(n):
        out[j] = C[0, K].real if side[j] == 0 else C[s1, K].real
    for k in range(1, K + 1):
        ar0, ai0, ar1, ai1 = C[0, K + k].real, C[0, K + k].imag, C[s1, K + k].real, C[s1, K + k].imag
        br0, bi0, br1, bi1 = C[0, K - k].real, C[0, K - k].imag, C[s1, K - k].real, C[s1, K - k].imag
        for j in range(n):
            c, d = cosx[j], sinx[j]
            a, b = zr[j], zi[j]
            pr = a * c - b * d
            pi = a * d + b * c
            zr[j] = pr
            zi[j] = pi
            first = side[j] == 0
            ar, ai = (ar0, ai0) if first else (ar1, ai1)
            br, bi = (br0, bi0) if first else (br1, bi1)
            out[j] += (ar * pr - ai * pi) + (br * pr - bi * (-pi))


@numba.njit(cache=True, error_model="numpy")
def model1_weights(xe, m, s, R, code, W):
    """Model I weights W^L_{k,j} (thesis eq. 2.5) of the particle at xe[m], upwind side s.

    s = +1 uses the left neighbours xe[m - k] (c_hat > 0), s = -1 the right ones.
    Writes W[k-1] for k = 1..L(j) and returns L(j) = max(max{l: d_l <= R (1 + TIE)}, 1).
    W_k d_k = P(d_k) - P(d_{k-1}) with P the first-moment cdf, and P(R) = 1 for k = L,
    so sum_k d_k W_k = 1 (Remark 2) and W_1 = 1/d_1 when d_1 > R (Remark 1)."""
    n = W.size
    xj = xe[m]
    prev = 0.0
    Rc = cutoff(R)
    d = s * (xj - xe[m - s])
    k = 1
    while True:
        dn = s * (xj - xe[m - s * (k + 1)]) if k < n - 1 else np.inf
        last = not (d <= Rc and dn <= Rc)
        P = 1.0 if last else moment_cdf(d, R, code)
        W[k - 1] = (P - prev) / d
        prev = P
        if last:
            return k
        d = dn
        k += 1


@numba.njit(cache=True, error_model="numpy")
def model2_weights(xe, m, s, R, W):
    """Model II weights W_{j,j+sk} (section 2.2.2) on side s = +1 (right) or -1 (left).

    Writes the signed weights W[k-1], k = 1..r_j (or l_j), and returns r_j (l_j).
    W_{j,j+k} = F(d_k) - F(d_{k-1}) (+ the tail to delta_bar for the last k) with F
    the cdf of w, negated on the left by antisymmetry."""
    n = W.size
    xj = xe[m]
    FR = antisym_cdf(R, R)
    prev = 0.0
    Rc = cutoff(R)
    d = s * (xe[m + s] - xj)
    k = 1
    while True:
        dn = s * (xe[m + s * (k + 1)] - xj) if k < n - 1 else np.inf
        last = not (d <= Rc and dn <= Rc)
        F = FR if last else antisym_cdf(d, R)
        W[k - 1] = s * (F - prev)
        prev = F
        if last:
            return k
        d = dn
        k += 1


@numba.njit(cache=True)
def _window(xe, m, n, xj, R, lo, hi):
    """Move the neighbour window of particle m (entry m of xe) on from the previous one.

    lo: smallest index with xj - xe[lo] <= R (1 + TIE), hi: largest with -(xj - xe[hi]) <= R (1 + TIE),
    each at most n - 1 entries from m (the cap k < n - 1 of ``model1_weights``).  The
    particles are ordered, so both only move up from particle to particle.  (Unsigned
    loads: no wrap-around test; 5 % of a Model I step at sqrt(h).)"""
    Rc = cutoff(R)
    lo = max(lo, m - (n - 1))
    while lo < m and not xj - xe[np.uint64(lo)] <= Rc:
        lo += 1
    while lo > m - (n - 1) and xj - xe[np.uint64(lo - 1)] <= Rc:
        lo -= 1
    hi = max(hi, m)
    while hi < m + (n - 1) and -(xj - xe[np.uint64(hi + 1)]) <= Rc:
        hi += 1
    return lo, hi


@numba.njit(cache=True)
def _no_second_neighbour(xe, n, R):
    """True if no particle has a second neighbour within R on either side (delta = h^2):
    then every window of ``_window`` is the particle and its two next ones (L = r = l = 1),
    and the updates are three-point stencils, done in one loop over the particles that
    vectorises.  The tests are those of ``_window``."""
    if n < 3:
        return False
    Rc = cutoff(R)
    far = True
    for j in range(n):
        # unsigned indices (no wrap-around test) and `&` (no branch), so that the loop
        # vectorises: 1.7 -> 0.2 ns per particle, a sixth of Model I's step at delta = h^2
        m = np.uint64(n + j)
        xj = xe[m]
        far &= (not xj - xe[m - np.uint64(2)] <= Rc) & (not -(xj - xe[m + np.uint64(2)]) <= Rc)
    return far


@numba.njit(cache=True, fastmath=FAST, error_model="numpy")
def _model1_inner(xe, ue, be, che, lo, hi, s, xj, uj, bj, chj, R, code, scheme, buf):
    # sum over the neighbours i in [lo, hi) but the farthest: W = (P(d) - P(d_prev)) / d with
    # d_prev the distance of the next closer one, i + s (P(0) = 0).  The terms first, into
    # buf (an elementwise loop: it vectorises without reassociation), then their sum in
    # eight lanes (lane q: terms q, q + 8, ...; the rest in lane 0) added in a fixed order,
    # so every addition is in the code's order (see FAST).
    # unsigned indices: no wrap-around test for negative ones, which would turn the loads into gathers
    n = hi - lo
    for k in range(lo, hi):
        i, ip = np.uint64(k), np.uint64(k + s)
        d = s * (xj - xe[i])
        Wk = (moment_cdf(d, R, code) - moment_cdf(s * (xj - xe[ip]), R, code)) / d
        if scheme == 1:
            buf[np.uint64(k - lo)] = (chj * uj - che[i] * ue[i]) * Wk
        else:
            buf[np.uint64(k - lo)] = ((bj - be[i]) * uj + chj * uj - che[i] * ue[i]) * Wk
    return _lane_sum(buf, n)


@numba.njit(cache=True, fastmath=FAST, error_model="numpy")
def _model1_update(xe, ue, cx, be, che, R, code, scheme, dt, f, side, un):
    """One step of (2.10) (scheme 1) or (2.12) (scheme 2); returns interactions used.

    xe, ue, be, che: positions (unwrapped), u, b = sin x and c_hat over three periods
    (entry n + j is particle j); cx: cos x at the particles.  The weights W^L_{k,j} of
    ``model1_weights`` are formed where they are used: the neighbours are the index
    window found by ``_window``, L = max(#{d_k <= R}, 1), W_k d_k = P(d_k) - P(d_{k-1})
    for k < L and 1 - P(d_{L-1}) for k = L (the same operations as ``model1_weights``;
    only the order of the sum differs)."""
    n = cx.size
    if _no_second_neighbour(xe, n, R):
        # L = 1 for every particle: the expressions below with L = 1, P(d_0) = 0, in one
        # loop; both neighbours are loaded and one selected (no gather)
        for j in range(n):
            m = n + j
            s = 1 if side[j] == 0 else -1
            uj, bj, chj, xj = ue[m], be[m], che[m], xe[m]
            left = s == 1
            ml, mr = np.uint64(m - 1), np.uint64(m + 1)
            xl, xr, ul, ur, cl, cr = xe[ml], xe[mr], ue[ml], ue[mr], che[ml], che[mr]
            xi = xl if left else xr
            ui = ul if left else ur
            chi = cl if left else cr
            d = s * (xj - xi)
            Wk = (1.0 - 0.0) / d
            if scheme == 1:
                acc = (chj * uj - chi * ui) * Wk
            else:
                bl, br = be[ml], be[mr]
                bi = bl if left else br
                acc = ((bj - bi) * uj + chj * uj - chi * ui) * Wk
            acc *= s
            if scheme == 1:
                acc += cx[j] * uj
            un[j] = uj - dt * acc + dt * f[j]
        return n
    count = 0
    lo, hi = n, n
    buf = np.empty(n)                          # the terms of one particle's sum
    for j in range(n):
        m = n + j
        s = 1 if side[j] == 0 else -1          # side 0: c_hat > 0, upwind neighbours on the left
        mu_ = np.uint64(m)                     # unsigned loads, as in _window
        uj, bj, chj, xj = ue[mu_], be[mu_], che[mu_], xe[mu_]
        lo, hi = _window(xe, m, n, xj, R, lo, hi)
        L = max(m - lo if s == 1 else hi - m, 1)
        a, b = (m - L + 1, m) if s == 1 else (m + 1, m + L)
        # the constants select one specialised loop each
        if b <= a:
            acc = 0.0
        elif code == 0:
            if scheme == 1:
                acc = _model1_inner(xe, ue, be, che, a, b, s, xj, uj, bj, chj, R, 0, 1, buf)
            else:
                acc = _model1_inner(xe, ue, be, che, a, b, s, xj, uj, bj, chj, R, 0, 2, buf)
        else:
            if scheme == 1:
                acc = _model1_inner(xe, ue, be, che, a, b, s, xj, uj, bj, chj, R, 1, 1, buf)
            else:
                acc = _model1_inner(xe, ue, be, che, a, b, s, xj, uj, bj, chj, R, 1, 2, buf)
        i = np.uint64(m - s * L)               # the farthest: P(d_L) := P(R) = 1
        d = s * (xj - xe[i])
        ip = np.uint64(m - s * (L - 1))        # the next closer one (i + s)
        Pp = moment_cdf(s * (xj - xe[ip]), R, code) if L > 1 else 0.0      # P(d_0) = 0
        Wk = (1.0 - Pp) / d
        if scheme == 1:
            acc += (chj * uj - che[i] * ue[i]) * Wk
        else:
            acc += ((bj - be[i]) * uj + chj * uj - che[i] * ue[i]) * Wk
        count += L
        acc *= s
        if scheme == 1:
            acc += cx[j] * uj                  # b'(x_j) u_j  (cx holds b')
        un[j] = uj - dt * acc + dt * f[j]
    return count


M2_BLOCK = 64     # particles per block of the rank-by-rank Model II sums (_model2_update)


@numba.njit(cache=True, fastmath=FAST, error_model="numpy")
def _model2_pairs(xe, ue, che, she, r, lo, hi, valid_lo, valid_hi, R, c0, c2, b1, PF, PD, PA, PB, PQ):
    # What the terms of the pair (p, p + r) share between its two particles, for p in
    # [lo, hi): d = x_{p+r} - x_p, F(|d|), c_hat_m (u_p + u_{p+r}), b_m and the divided
    # difference (u_{p+r} - u_p)/d.  Particle p sees p + r as its right neighbour of rank
    # r, and p + r sees p as its left one: every factor is the same number for both
    # (a b + c d = c d + a b, -(a - b) = b - a exactly).  Entries outside
    # [valid_lo, valid_hi - r] (an end beyond what the windows reach, which simulate()
    # does not fill) are set to 0: only masked lanes of ``_model2_ranks`` read them, and
    # under nnan/ninf the compiler may assume no lane holds a NaN or infinity.  (The
    # compiled selects keep such lanes out of the sums anyway: the test that fills those
    # entries with NaN passes without the zeros too.)
    # Whole arrays with unsigned indices, no views: 13 views and 10 slice assignments per
    # call cost about 250 ns (their reference counts), and a step makes two calls per
    # pass; the loop is as contiguous (unsigned: no wrap-around test) and vectorises.
    v0, v1 = max(lo, valid_lo), max(min(hi, valid_hi - r + 1), max(lo, valid_lo))
    ur = np.uint64(r)
    for q in range(np.uint64(v0), np.uint64(v1)):
        p = q + ur
        dx = xe[p] - xe[q]
        sm = she[q] * che[p] + che[q] * she[p]          # sin of the midpoint
        bm = b1 * sm
        chm = c0 + c2 * (1.0 - 2.0 * sm * sm) - bm
        PF[q] = antisym_cdf(abs(dx), R)
        PD[q] = dx
        PA[q] = chm * (ue[q] + ue[p])
        PB[q] = bm
        PQ[q] = (ue[p] - ue[q]) / dx
    for k in range(lo, v0):
        PF[k] = PD[k] = PA[k] = PB[k] = PQ[k] = 0.0
    for k in range(v1, hi):
        PF[k] = PD[k] = PA[k] = PB[k] = PQ[k] = 0.0


@numba.njit(cache=True, error_model="numpy")
def _add_terms(act, W, ta, tq, td, a, d, e):
    # the sums A, D, N plus one neighbour's terms with weight W, if it counts (act).  The
    # weight is selected, not each product: with `ta * W if act else 0.0` LLVM sank the
    # loads of ta, tq, td into the selects and made them masked loads (vmaskmovpd), and
    # the rank loop took 162 instructions per four particles instead of 102 (2.34 -> 1.88 ns
    # per interaction).  The same sums: a + ta * 0.0 = a for every value that a sum
    # started at +0 can take (never -0), with ta finite (the pair terms beyond the windows
    # are zeros).
    w = W if act else 0.0
    return a + ta * w, d + tq * w, e + td * w


@numba.njit(cache=True, fastmath=FAST, error_model="numpy")
def _model2_ranks(r, FR, with_b, j0, cnt, a, u, Kr, Kl, PF_, PF0, PD0, PA0, PB0, PQ0,
                  PF1, PD1, PA1, PB1, PQ1, A, B, D, Nn):
    # Add the terms of the neighbours of ranks r and r + 1, right then left for each rank,
    # of the cnt particles j = j0, j0 + 1, ... that have them (rank <= r_j, l_j):
    # W = s (F(d_k) - F(d_{k-1})), with F(d_k) := F(R) for the farthest (k = r_j or l_j).
    # A loop over the particles with unit-stride loads and selects for the masks: it
    # vectorises, and each particle's sums are still added one term at a time in a fixed
    # order (see FAST), just across particles at once.  The pair terms of (j, j + k) are
    # at a + t (PF0, PD0, ... for k = r; PF1, ... for r + 1), those of (j - k, j) at
    # u + t - (k - r), and F of the pairs of rank r - 1 in PF_ (t = j - j0).  Whole
    # arrays with unsigned indices: views of them cost their reference counts at every
    # call, and signed indices a wrap-around test that keeps LLVM from proving the loads
    # contiguous (2x slower).  The loop is bound by its loads and stores: two ranks per
    # pass halve the accumulators' traffic (four per pass were slower: 16 ymm registers),
    # and F(d_{k-1}) is the previous rank's pair F.
    s = r + 1
    one = np.uint64(1)
    for t in range(cnt):
        q = np.uint64(j0 + t)
        ra = np.uint64(a + t)
        la = np.uint64(u + t)
        lb = la - one
        kr = Kr[q]
        kl = Kl[q]
        W = (FR if r == kr else PF0[ra]) - PF_[ra]              # rank r, right
        V = -((FR if r == kl else PF0[la]) - PF_[la + one])     # rank r, left
        W2 = (FR if s == kr else PF1[ra]) - PF0[ra]             # rank r + 1
        V2 = -((FR if s == kl else PF1[lb]) - PF0[la])
        x, d, e = _add_terms(r <= kr, W, PA0[ra], PQ0[ra], PD0[ra], A[q], D[q], Nn[q])
        # x_{j-k} - x_j = -(x_j - x_{j-k})
        x, d, e = _add_terms(r <= kl, V, PA0[la], PQ0[la], -PD0[la], x, d, e)
        x, d, e = _add_terms(s <= kr, W2, PA1[ra], PQ1[ra], PD1[ra], x, d, e)
        A[q], D[q], Nn[q] = _add_terms(s <= kl, V2, PA1[lb], PQ1[lb], -PD1[lb], x, d, e)
        if with_b:
            b = B[q] + PB0[ra] * (W if r <= kr else 0.0)
            b += PB0[la] * (V if r <= kl else 0.0)
            b += PB1[ra] * (W2 if s <= kr else 0.0)
            B[q] = b + PB1[lb] * (V2 if s <= kl else 0.0)


@numba.njit(cache=True, fastmath=FAST, error_model="numpy")
def _model2_update(xe, ue, che, she, cx, R, mu, scheme, dt, f, un, fields):
    """One step of (2.21) (scheme 1) or (2.23) (scheme 2); returns interactions used.

    xe, ue, che, she: positions (unwrapped), u and cos, sin of HALF the unwrapped
    positions over three periods (entry n + j is particle j); cx: cos x.  b and c_hat
    at the midpoint (x_j + x_i)/2 follow exactly from the half angles:
    sin(mid) = sin(x_j/2) cos(x_i/2) + cos(x_j/2) sin(x_i/2), cos(2 mid) = 1 - 2 sin^2(mid).
    The weights W_{j,j+sk} of ``model2_weights`` are formed where they are used, on the
    index window of ``_window``: r_j (l_j) = max(#{d_k <= R}, 1) on the right (left),
    W = s (F(d_k) - F(d_{k-1})) and s (F(R) - F(d_{K-1})) for the farthest (the same
    operations as ``model2_weights``).

    The sums run rank by rank (``_model2_ranks``, two ranks per pass): for k = 1, 2, ...,
    the right and then the left neighbour of rank k of every particle, in blocks of
    M2_BLOCK particles that each go up to their own largest rank, so that the loop over
    the particles vectorises.  Each term is computed as in the neighbour-by-neighbour
    form, and once per pair (``_model2_pairs``: particle p's right neighbour of rank k
    has p as its left one).  Only the order of each particle's additions differs from
    that form (there: the inner right neighbours near to far, the inner left ones far to
    near, then the two farthest; results moved by about 1e-13 relative, the particle
    errors by up to 2.5e-13): at delta = 0.2, N = 1280, T = 1,
    3.3 -> 1.9 ns per interaction per step (docs/notes/speed.md section 9), 1.7-1.8 ns since
    the loops take whole arrays and plain loads (section 19).  The entries of
    xe, ue, che, she the windows reach are read; the others (periodic copies simulate()
    does not fill) never enter a sum (tested with NaN there).
    """
    c0, c2, b1 = fields[0], fields[1], fields[2]
    n = un.size
    FR = antisym_cdf(R, R)
    if _no_second_neighbour(xe, n, R):
        # r_j = l_j = 1 for every particle: the expressions below with K = 1, F(d_0) = 0,
        # in one loop
        for j in range(n):
            m = n + j
            xj, uj, cj, sj = xe[m], ue[m], che[m], she[m]
            A = 0.0
            B = 0.0
            D = 0.0
            Nj = 0.0
            reach = 0.0
            for s in (1, -1):
                i = m + s
                dx = xe[i] - xj
                Wk = s * (FR - 0.0)
                sm = sj * che[i] + cj * she[i]
                bm = b1 * sm
                chm = c0 + c2 * (1.0 - 2.0 * sm * sm) - bm
                A += chm * (uj + ue[i]) * Wk
                B += bm * Wk
                D += (ue[i] - uj) / dx * Wk
                Nj += dx * Wk
                reach = max(reach, s * dx)
            visc = mu * max(R, reach)
            if scheme == 1:
                op = b1 * cx[j] * uj + (A - visc * D) / Nj
            else:
                op = 2.0 * B / Nj * uj + (A - visc * D) / Nj
            un[j] = uj - dt * op + dt * f[j]
        return 2 * n
    Kr = np.empty(n, dtype=np.int64)                # r_j, l_j
    Kl = np.empty(n, dtype=np.int64)
    # ranks up to the largest r_j, l_j of each block of M2_BLOCK particles (bk): where the
    # particles crowd (dx/dt = sin x), r_j varies from 14 to 110 at T = 1 (delta = 0.2,
    # N = 1280); one bound for all would add 77 % masked lanes, per block it is 7 %
    nb = (n + M2_BLOCK - 1) // M2_BLOCK
    bk = np.zeros(nb, dtype=np.int64)
    count = 0
    lo, hi = n, n
    valid_lo, valid_hi = n, 2 * n - 1              # the entries the windows reach
    kmax = 0
    for j in range(n):
        m = n + j
        lo, hi = _window(xe, m, n, xe[m], R, lo, hi)
        Kr[j] = max(hi - m, 1)
        Kl[j] = max(m - lo, 1)
        bk[j // M2_BLOCK] = max(bk[j // M2_BLOCK], max(Kr[j], Kl[j]))
        kmax = max(kmax, bk[j // M2_BLOCK])        # bk.max(), without numba's np.max
        valid_lo = min(valid_lo, m - Kl[j])
        valid_hi = max(valid_hi, m + Kr[j])
        count += Kr[j] + Kl[j]
    # pair terms of (p, p + k), p in [n - k, 2n), for the two ranks k = r (x0) and
    # r + 1 (x1) of a pass, and F of the pairs of rank r - 1 (PF_, F(d_0) = 0)
    PF0, PD0, PA0, PB0, PQ0 = np.empty(2 * n), np.empty(2 * n), np.empty(2 * n), np.empty(2 * n), np.empty(2 * n)
    PF1, PD1, PA1, PB1, PQ1 = np.empty(2 * n), np.empty(2 * n), np.empty(2 * n), np.empty(2 * n), np.empty(2 * n)
    PF_ = np.zeros(2 * n)
    A = np.zeros(n)
    B = np.zeros(n)
    D = np.zeros(n)
    Nn = np.zeros(n)
    with_b = scheme == 2
    for r in range(1, kmax + 1, 2):
        b = 0
        while b < nb:                               # each run of blocks that reach rank r
            if bk[b] < r:
                b += 1
                continue
            e = b
            while e < nb and bk[e] >= r:
                e += 1
            j0, j1 = b * M2_BLOCK, min(n, e * M2_BLOCK)
            lo = n + j0 - r - 1
            _model2_pairs(xe, ue, che, she, r, lo, n + j1, valid_lo, valid_hi, R, c0, c2, b1,
                          PF0, PD0, PA0, PB0, PQ0)
            _model2_pairs(xe, ue, che, she, r + 1, lo, n + j1, valid_lo, valid_hi, R, c0, c2, b1,
                          PF1, PD1, PA1, PB1, PQ1)
            a = n + j0                              # pairs (j, j + k) from a, (j - k, j) from a - k
            # with_b as a literal: one loop each (numba specialises on a literal bool), so
            # that scheme 1's loop carries no masked B terms (1.88 -> 1.71 ns)
            if with_b:
                _model2_ranks(r, FR, True, j0, j1 - j0, a, a - r, Kr, Kl, PF_,
                              PF0, PD0, PA0, PB0, PQ0, PF1, PD1, PA1, PB1, PQ1, A, B, D, Nn)
            else:
                _model2_ranks(r, FR, False, j0, j1 - j0, a, a - r, Kr, Kl, PF_,
                              PF0, PD0, PA0, PB0, PQ0, PF1, PD1, PA1, PB1, PQ1, A, B, D, Nn)
            b = e
        PF_, PF1 = PF1, PF_                         # rank r + 1's F: the next pass's F(d_{k-1})
    for j in range(n):
        m = np.uint64(n + j)
        uj = ue[m]
        reach = max(xe[m + np.uint64(Kr[j])] - xe[m], xe[m] - xe[m - np.uint64(Kl[j])])
        visc = mu * max(R, max(0.0, reach))         # mu max{delta_bar, x_j - x_{j-l}, x_{j+r} - x_j}
        if scheme == 1:
            op = b1 * cx[j] * uj + (A[j] - visc * D[j]) / Nn[j]
        else:
            op = 2.0 * B[j] / Nn[j] * uj + (A[j] - visc * D[j]) / Nn[j]
        un[j] = uj - dt * op + dt * f[j]
    return count


def simulate(x0, u0, n_steps, dt, model, scheme, R, code, mu, coef, fields,
             bound=1e300, history=None):
    """Run n_steps of forward Euler from U^0 = u0 at x0.

    Returns ``(x, U, interactions, unstable_step, steps_done)``: U = U^{steps_done}
    at the positions x = x(steps_done dt).  A run stops cleanly at the first step k
    whose max_j |U_j^k| is not finite or exceeds ``bound``; then unstable_step = k
    and U is U^k if finite, else the last finite iterate U^{k-1}.  Otherwise
    unstable_step = -1 and steps_done = n_steps.  ``history`` (length >= n_steps + 1,
    optional) receives max_j |U_j^n| for n = 0..steps_done.  The check only reads
    U, so the numbers of a run that does not blow up do not depend on ``bound``.

    model: 1 or 2; scheme: 1 or 2 of that model's subsection; coef: source
    coefficients, shape (2, 2K+1, 3), side 0 for c_hat > 0 and side 1 otherwise
    (Model II and local sources use side 0 only); fields = (c0, c2, b1).

    Each model has its own compiled entry point (``_simulate_model1``, ``_simulate_model2``),
    so that a job compiles only the kernels of its model: with one entry point taking
    ``model`` at run time, every chapter-2 job with an empty numba cache compiled both
    models' kernels (12.6 s), and the first two jobs of a run, one per model, compiled
    the same code side by side.  Every argument is passed on, so each entry point has
    one signature per argument types (an omitted default would be a second one).  The
    first call of a model in a process compiles its signature (or loads it from the
    cache) under the model's compile lock (``nlsph.pipeline.runner.compilelock``), so that a job does
    not compile what another job is compiling; the run itself is outside the lock."""
    if model not in (1, 2):
        raise ValueError(f"model={model!r}: must be 1 or 2")
    run = _simulate_model1 if model == 1 else _simulate_model2
    args = (x0, u0, n_steps, dt, scheme, R, code, mu, coef, fields, bound,
            np.empty(0) if history is None else history)
    from nlsph.pipeline.runner.compilelock import warm_once

    warm_once(f"ch2-model{model}", lambda: run.compile(tuple(numba.typeof(a) for a in args)))
    return run(*args)


@numba.njit(cache=True, error_model="numpy")
def _simulate_model1(x0, u0, n_steps, dt, scheme, R, code, mu, coef, fields, bound, history):
    return _simulate(x0, u0, n_steps, dt, 1, scheme, R, code, mu, coef, fields, bound, history)


@numba.njit(cache=True, error_model="numpy")
def _simulate_model2(x0, u0, n_steps, dt, scheme, R, code, mu, coef, fields, bound, history):
    return _simulate(x0, u0, n_steps, dt, 2, scheme, R, code, mu, coef, fields, bound, history)


# inlined into the two entry points above with model a constant: numba prunes the other
# model's branches before typing them, so their kernels are not compiled
@numba.njit(cache=True, inline="always", error_model="numpy")    # no ZeroDivisionError branch: loops vectorise
def _simulate(x0, u0, n_steps, dt, model, scheme, R, code, mu, coef, fields, bound, history):
    c0, c2, b1 = fields[0], fields[1], fields[2]
    n = x0.size
    s0 = np.sin(0.5 * x0)
    h0 = np.cos(0.5 * x0)
    x = x0.copy()
    xe = np.empty(3 * n)
    u = u0.copy()
    un = np.empty(n)
    f = np.empty(n)
    ue = np.empty(3 * n)
    cx = np.empty(n)
    cxs = np.empty(n)
    sxs = np.empty(n)
    be = np.empty(3 * n)
    che = np.empty(3 * n)
    hce = np.empty(3 * n)
    hse = np.empty(3 * n)
    side = np.zeros(n, dtype=np.int64)
    count = 0
    unstable = -1
    done = n_steps
    record = history.size > n_steps
    if record:
        history[0] = _absmax(u)
    for step in range(n_steps):
        t = step * dt
        eb = math.exp(b1 * t)
        for j in range(n):
            x[j] = 2.0 * atan2(s0[j] * eb, h0[j])            # positions(), inlined
        # everything else per particle in a second loop without calls, which vectorises
        for j in range(n):
            # half angle of x = 2 atan2(s0 e^{b1 t}, h0) without trigonometry
            hs, hc = s0[j] * eb, h0[j]
            rinv = 1.0 / math.sqrt(hs * hs + hc * hc)
            hs *= rinv
            hc *= rinv
            c, sn = hc * hc - hs * hs, 2.0 * hs * hc
            chat = c0 + c2 * (2.0 * c * c - 1.0) - b1 * sn     # c_hat = c - b
            side[j] = 0 if (model == 2 or chat > 0.0) else 1
            cx[j] = b1 * c                                     # b'(x_j)
            cxs[j] = c
            sxs[j] = sn
            mj = np.uint64(n + j)                              # unsigned: no wrap-around test
            xe[mj] = x[j] + 0.0
            ue[mj] = u[j]
            if model == 1:
                be[mj] = b1 * sn
                che[mj] = chat
            else:
                hce[mj] = hc
                hse[mj] = hs
        # periodic copies x -+ 2 pi only as far as a neighbour search can reach: the
        # particles within R of the other end, plus the two the search reads beyond
        gl = 0
        while gl < n and x[n - 1 - gl] - TWO_PI >= x[0] - R:
            gl += 1
        gr = 0
        while gr < n and x[gr] + TWO_PI <= x[n - 1] + R:
            gr += 1
        gl = min(n, gl + 2)
        gr = min(n, gr + 2)
        for q in range(gl + gr):
            j, p = (n - 1 - q, 0) if q < gl else (q - gl, 2)
            a, b = p * n + j, n + j
            xe[a] = x[j] + (p - 1) * TWO_PI
            ue[a] = ue[b]
            if model == 1:
                be[a] = be[b]
                che[a] = che[b]
            else:
                hce[a] = -hce[b]                              # half angle of x -+ 2 pi
                hse[a] = -hse[b]
        _source(cxs, sxs, t, coef, side, f)
        if model == 1:
            count += _model1_update(xe, ue, cx, be, che, R, code, scheme, dt, f, side, un)
        else:
            count += _model2_update(xe, ue, hce, hse, cx, R, mu, scheme, dt, f, un, fields)
        blown = False
        for j in range(n):                      # no early exit, so that it vectorises
            blown |= not abs(un[j]) <= bound    # NaN fails every comparison
        if blown:
            unstable = step + 1
            if _all_finite(un):                 # U^k is finite: keep it
                u, un = un, u
                done = step + 1
            else:                               # keep the last finite iterate U^{k-1}
                done = step
            if record:
                history[done] = _absmax(u)
            break
        if record:
            history[step + 1] = _absmax(un)
        u, un = un, u
    positions(s0, h0, done * dt, x, b1)
    return x, u, count, unstable, done

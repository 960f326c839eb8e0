"""The L2 norms of the chapter-4 errors (nlsph.ch4.norms) against closed-form integrals."""

import numpy as np
import pytest
from scipy.special import j1

from nlsph.analysis.rates import lsq_order
from nlsph.ch4.norms import l2_cells_2d, l2_trapezoid, square_disk_area, trapezoid_weights


def test_trapezoid_against_closed_form():
    """int_0^1 e^(2x) dx = (e^2 - 1)/2: second order in h, and Richardson's estimate is the
    actual relative error of the squared norm to within 2% on N = 64 (its leading term)."""
    exact = (np.e**2 - 1) / 2
    errs, hs = [], []
    for N in (16, 32, 64):
        x = np.linspace(0, 1, N + 1)
        norm, rel = l2_trapezoid(np.exp(x))
        actual = abs(norm**2 - exact) / exact
        errs.append(actual)
        hs.append(1 / N)
        assert rel == pytest.approx(actual, rel=0.02 if N == 64 else 0.1)
    assert 1.95 <= lsq_order(hs, errs) <= 2.05
    assert l2_trapezoid(np.exp(np.linspace(0, 1, 8)))[1] != l2_trapezoid(np.exp(np.linspace(0, 1, 8)))[1]  # odd N
    assert trapezoid_weights(5).sum() == pytest.approx(1.0)


def test_trapezoid_kink_at_a_node():
    """|x - 1/4| has a kink at a node: int_0^1 (x - 1/4)^2 = 7/48, still O(h^2) (exact here: the
    rule's error on a quadratic is -h^2/12 of its second derivative's integral)."""
    N = 40
    x = np.linspace(0, 1, N + 1)
    norm, _ = l2_trapezoid(np.abs(x - 0.25))
    assert norm**2 == pytest.approx(7 / 48 + (1 / N) ** 2 / 6, rel=1e-12)


def _grid(N):
    h = 4.0 / N
    xs = -2 + h * np.arange(N)
    X1, X2 = np.meshgrid(xs, xs, indexing="ij")
    idx = np.flatnonzero((np.hypot(X1, X2) > 1 + 1e-12).ravel())
    return X1.ravel()[idx], X2.ravel()[idx], idx, h


def test_square_disk_area():
    assert square_disk_area(-1, 1, -1, 1) == pytest.approx(np.pi, rel=1e-14)
    assert square_disk_area(0, 2, -2, 2) == pytest.approx(np.pi / 2, rel=1e-14)
    assert square_disk_area(0, 1, 0, 1) == pytest.approx(np.pi / 4, rel=1e-14)
    assert square_disk_area(0.1, 0.3, -0.2, 0.4) == pytest.approx(0.2 * 0.6, rel=1e-14)
    assert square_disk_area(1.1, 1.3, -0.2, 0.4) == 0.0
    # the strip 0.6 < x1 < 1 of the disk: the circular segment of half-angle acos(0.6)
    t = np.arccos(0.6)
    assert square_disk_area(0.6, 1, -1, 1) == pytest.approx(t - np.sin(t) * np.cos(t), rel=1e-13)


def test_cut_cell_rule_against_closed_form():
    """int over [-2, 2]^2 minus the unit disk of cos^2(pi x1/2) = 8 - pi/2 - J1(pi)
    (int_disk cos(pi x1) = 2 J1(pi)): exact area, second order in h, and the reported
    estimate (difference to the plain cell rule) above the actual error."""
    N0 = 40
    _, _, idx, h = _grid(N0)
    area, _ = l2_cells_2d(np.ones(idx.size), idx, N0, h)
    assert area**2 == pytest.approx(16 - np.pi, rel=1e-13)
    exact = np.sqrt(8 - np.pi / 2 - j1(np.pi))
    hs, errs = [], []
    for N in (40, 80, 160, 320):
        x1, _, idx, h = _grid(N)
        norm, est = l2_cells_2d(np.cos(np.pi * x1 / 2), idx, N, h)
        rel = abs(norm - exact) / exact
        assert rel < est
        hs.append(h)
        errs.append(rel)
    assert 1.8 <= lsq_order(hs, errs) <= 2.5


def test_cut_cell_rule_boundary_layer():
    """A function concentrated at the circle, e = exp(-(r - 1)/s), s = 0.05:
    int_Omega e^2 = 2 pi int_1^inf exp(-2(r - 1)/s) r dr (up to exp(-2/s) from the square's
    corners) = 2 pi (s/2 + s^2/4): the cut cells resolve the layer, the error (0.27% at
    h = s/4) falls at order about 2, and the reported estimate stays above it."""
    s = 0.05
    exact = np.sqrt(2 * np.pi * (s / 2 + s * s / 4))
    hs, errs = [], []
    for N in (160, 320, 640):
        x1, x2, idx, h = _grid(N)
        norm, est = l2_cells_2d(np.exp(-(np.hypot(x1, x2) - 1) / s), idx, N, h)
        rel = abs(norm - exact) / exact
        assert rel < est
        hs.append(h)
        errs.append(rel)
    assert errs[1] < 3e-3
    assert 1.6 <= lsq_order(hs, errs) <= 2.5

"""Particle layouts, volumes, ghost particles and kernels of the particle experiments.

1D: Ω = (0, 1), particles x_j = (j - 1/2) h (uniform) or x_j + a h xi_j with xi_j
uniform in [-1, 1] (perturbed, a < 1/2 keeps the order), Voronoi volumes
V_j = (x_{j+1} - x_{j-1})/2 with the cells of the end particles closed at 0 and 1 (so
sum_j V_j g(x_j) is the trapezoid rule on the particles).  Ghost particles continue
the uniform lattice into (-delta, 0) and (1, 1 + delta).

2D: Ω = [-2, 2]^2 \\ U (periodic square, unit hole, §4.2.1), particles on the cell-centred
lattice -2 + (i + 1/2) h with |x| > 1, perturbed by a h xi (xi uniform in [-1, 1]^2;
a particle that would enter U keeps its lattice position), volumes h^2 (lattice cell
volumes).  Ghost particles are the lattice nodes of U within delta + h of the circle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

L_BOX = 4.0


@dataclass(frozen=True)
class RadialKernel:
    """w_delta(s) = coeffs-polynomial in z = |s|/delta on z < 1, over delta^(dim+2).

    Normalised by (A1): int_{R^dim} w_delta |s|^2 ds = 2 dim (1D: 2, 2D: 4).
    """

    name: str
    dim: int
    coeffs: tuple

    def __call__(self, s, delta):
        z = np.asarray(s, float) / delta
        return np.where(z < 1.0 - 1e-10, np.polynomial.polynomial.polyval(z, np.asarray(self.coeffs)), 0.0) \
            / delta ** (self.dim + 2)


KERNELS = {
    (1, "constant"): RadialKernel("constant", 1, (3.0,)),          # reading 20
    (1, "linear"): RadialKernel("linear", 1, (12.0, -12.0)),       # dirichlet1d.kernels
    (2, "constant"): RadialKernel("constant", 2, (8.0 / np.pi,)),  # reading 23
    (2, "linear"): RadialKernel("linear", 2, (40.0 / np.pi, -40.0 / np.pi)),  # 2 pi c/20 = 4
}


def get_kernel(dim: int, name: str) -> RadialKernel:
    """Kernel from the registry; ValueError naming the choices otherwise."""
    try:
        return KERNELS[dim, name]
    except KeyError:
        names = sorted(k for d, k in KERNELS if d == dim)
        raise ValueError(f"kernel must be one of {names}, got {name!r}") from None


def lattice_normalization(kernel: RadialKernel, delta: float, h: float) -> float:
    """c with c sum_{lattice z != 0} h^dim w_delta(|z|) |z|^2 = 2 dim (the discrete (A1) on the lattice).

    The particle sums then reproduce -u'' (-Delta u) of quadratics exactly on the uniform
    lattice, as the grid collocation does; c - 1 is the raw second-moment error of the
    particle-volume quadrature.
    """
    n = int(np.ceil(delta / h)) + 1
    k = np.arange(-n, n + 1) * h
    if kernel.dim == 1:
        s2 = k**2
    else:
        s2 = (k[:, None] ** 2 + k[None, :] ** 2).ravel()
    s = np.sqrt(s2)
    return float(2 * kernel.dim / np.sum(h**kernel.dim * kernel(s, delta) * s2))


def layout_amplitude(layout: str) -> float:
    """Perturbation amplitude a/h of a layout name ``uniform`` or ``perturbed_<a>``."""
    if layout == "uniform":
        return 0.0
    if layout.startswith("perturbed_"):
        return float(layout.split("_", 1)[1])
    raise ValueError(f"layout must be 'uniform' or 'perturbed_<a/h>', got {layout!r}")


def particles_1d(N: int, amplitude: float, rng: np.random.Generator | None):
    """Particles in (0, 1), h = 1/N, their Voronoi volumes and the ghost particles.

    Returns x (N,), V (N,), xg (2K,), Vg (2K,), K = number of ghost layers per side.
    """
    h = 1.0 / N
    x = (np.arange(N) + 0.5) * h
    if amplitude > 0:
        x = x + amplitude * h * rng.uniform(-1.0, 1.0, N)
    edges = np.concatenate([[0.0], 0.5 * (x[1:] + x[:-1]), [1.0]])
    V = np.diff(edges)
    return x, V


def ghosts_1d(N: int, delta: float):
    """Ghost lattice -(k - 1/2) h and 1 + (k - 1/2) h, k = 1..K with (K - 1/2) h < delta."""
    h = 1.0 / N
    K = int(np.ceil(delta / h + 0.5))
    off = (np.arange(K) + 0.5) * h
    xg = np.concatenate([-off, 1.0 + off])
    return xg, np.full(xg.size, h)


def particles_2d(N: int, amplitude: float, rng: np.random.Generator | None):
    """Particles of Ω on the cell-centred lattice of the periodic square, h = 4/N; volumes h^2."""
    h = L_BOX / N
    c = -2.0 + (np.arange(N) + 0.5) * h
    X = np.stack(np.meshgrid(c, c, indexing="ij"), -1).reshape(-1, 2)
    X = X[np.hypot(X[:, 0], X[:, 1]) > 1.0]
    if amplitude > 0:
        P = X + amplitude * h * rng.uniform(-1.0, 1.0, X.shape)
        ok = np.hypot(P[:, 0], P[:, 1]) > 1.0
        X = np.where(ok[:, None], P, X)
        X = (X + 2.0) % L_BOX - 2.0
    return X, np.full(len(X), h * h)


def ghosts_2d(N: int, delta: float):
    """Lattice nodes of U within delta + h of the circle (the ghost particles), volumes h^2."""
    h = L_BOX / N
    c = -2.0 + (np.arange(N) + 0.5) * h
    Y = np.stack(np.meshgrid(c, c, indexing="ij"), -1).reshape(-1, 2)
    r = np.hypot(Y[:, 0], Y[:, 1])
    Y = Y[(r <= 1.0) & (r > 1.0 - delta - h)]
    return Y, np.full(len(Y), h * h)

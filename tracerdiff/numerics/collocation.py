"""Spectral collocation on a mapped speed grid: Gauss–Legendre nodes, barycentric Lagrange
interpolation and the collocation derivative.

A function of the speed c ∈ (0, c_max) is represented by its values at N Gauss–Legendre
nodes x_j of (0, x_max) under the map c = L x/(1 − x), which reaches an exponential tail with
few nodes; it is interpolated in x by the barycentric formula and differentiated by the
collocation matrix (Berrut & Trefethen, SIAM Rev. 46, 501 (2004)).  Also the Gauss rules the
exact solver's kernel integrals use: Gauss–Legendre, half-range Gauss–Hermite (weight e^{-y²} on
(0, ∞)) and Gauss–Laguerre.
"""
from dataclasses import dataclass
from functools import lru_cache

import numpy as np


@lru_cache(maxsize=64)
def _unit(n):
    t, w = np.polynomial.legendre.leggauss(n)
    lam = (-1.0) ** np.arange(n) * np.sqrt((1 - t * t) * w)
    out = (0.5 * (t + 1), 0.5 * w, lam)
    for a in out:
        a.flags.writeable = False          # shared by every caller of the cache
    return out


def gauss_legendre(n, top=1.0):
    """Gauss–Legendre nodes and weights on (0, top), and the barycentric weights of the nodes
    ((−1)^j √((1 − t_j²) w_j) for the Gauss–Legendre points t_j of (−1, 1)).  Cached on (0, 1)
    only: top (the end of a mapped speed range) differs between points in its last bits."""
    x, w, lam = _unit(n)
    return x * top, w * top, lam


@lru_cache(maxsize=16)
def gauss_laguerre(n):
    """Nodes and weights of the n-point Gauss–Laguerre rule, ∫_0^∞ e^{-r} g(r) dr (NumPy's)."""
    out = np.polynomial.laguerre.laggauss(n)
    for a in out:
        a.flags.writeable = False
    return out


@lru_cache(maxsize=16)
def half_range_hermite(n):
    """Nodes y_k and weights ω_k of the n-point Gauss rule for the weight e^{-y²} on (0, ∞)
    (half-range Gauss–Hermite): Σ ω_k g(y_k) = ∫_0^∞ e^{-y²} g(y) dy for g a polynomial of degree
    ≤ 2n − 1.  The three-term recurrence of the orthonormal polynomials by the discretized
    Stieltjes procedure (Gautschi, Orthogonal Polynomials (2004), §2.2.3) on 8 panels of 48
    Gauss–Legendre points over (0, 13) (e^{-169}: the rest of the half line is below rounding;
    panels, since NumPy's leggauss loses digits at several hundred points), then Golub–Welsch."""
    t, w = np.polynomial.legendre.leggauss(48)
    x = (np.arange(8)[:, None] + 0.5 * (t + 1)).ravel() * (13 / 8)
    wt = np.tile(w, 8) * (13 / 16) * np.exp(-x * x)
    alpha, beta = np.zeros(n), np.zeros(n)
    beta[0] = wt.sum()
    p_prev, p = np.zeros_like(x), np.full_like(x, 1 / np.sqrt(beta[0]))
    for k in range(n):
        alpha[k] = np.sum(wt * x * p * p)
        r = (x - alpha[k]) * p - (np.sqrt(beta[k]) * p_prev if k else 0.0)
        if k + 1 < n:
            beta[k + 1] = np.sum(wt * r * r)
            p_prev, p = p, r / np.sqrt(beta[k + 1])
    off = np.sqrt(beta[1:])
    y, V = np.linalg.eigh(np.diag(alpha) + np.diag(off, 1) + np.diag(off, -1))
    out = (y, beta[0] * V[0] ** 2)
    for a in out:
        a.flags.writeable = False
    return out


def interpolation_matrix(xs, x, lam):
    """Rows: barycentric Lagrange interpolation from the nodes x (weights lam) to the points xs;
    a point on a node takes that node's value."""
    with np.errstate(divide="ignore", invalid="ignore"):
        r = lam / (xs[..., None] - x)
        r /= r.sum(-1, keepdims=True)
    bad = ~np.isfinite(r).all(-1)
    if bad.any():
        r[bad] = (xs[bad][:, None] == x).astype(float)
    return r


def barycentric(values, xs, x, lam):
    """values at the nodes x (barycentric weights lam) interpolated to the points xs, by the
    barycentric formula Σ_j (λ_j f_j/(xs − x_j)) / Σ_j (λ_j/(xs − x_j)) as two products with one
    matrix of 1/(xs − x_j) (the same interpolant as `interpolation_matrix`, without normalizing
    its rows); points on a node (or a 1/(xs − x_j) that overflows) by `interpolation_matrix`."""
    xs = np.asarray(xs, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        R = np.subtract.outer(xs, x)
        np.reciprocal(R, out=R)
        out = (R @ (lam * values)) / (R @ lam)
    bad = ~np.isfinite(out)
    if bad.any():
        out[bad] = interpolation_matrix(xs[bad], x, lam) @ values
    return out


@lru_cache(maxsize=64)
def _diff_unit(n):
    x, _, lam = _unit(n)
    d = x[:, None] - x
    np.fill_diagonal(d, 1.0)
    D = (lam[None, :] / lam[:, None]) / d
    np.fill_diagonal(D, 0.0)
    np.fill_diagonal(D, -D.sum(1))
    D.flags.writeable = False
    return D


def differentiation_matrix(n, top=1.0):
    """The collocation derivative d/dx at the n Gauss–Legendre nodes of (0, top)."""
    return _diff_unit(n) / top


@dataclass
class Grid:
    """A mapped speed grid: collocation speeds c_j = c(x_j) at the Gauss–Legendre nodes x_j of
    (0, x_max) under a smooth increasing map c(x) (`RationalMap` or `SinhMap`)."""
    c: np.ndarray          # collocation speeds
    weight: np.ndarray     # quadrature weights in c (∫ g dc ≈ Σ weight g(c))
    L: float               # the map's length scale (rational map: c = Lx/(1 − x))
    ddc: np.ndarray        # collocation d/dc
    x: np.ndarray          # nodes in x, on (0, x_max)
    lam: np.ndarray        # their barycentric weights
    x_max: float
    map: object = None     # c(x), dc/dx, d²c/dx², x(c)

    def interpolate(self, values, c):
        """values (at the nodes) interpolated to the speeds c (`barycentric`)."""
        return barycentric(values, self.map.to_x(np.asarray(c, dtype=float)), self.x, self.lam)


@dataclass(frozen=True)
class RationalMap:
    """c = L x/(1 − x), x ∈ [0, 1): reaches an exponential tail with few nodes."""
    L: float

    def to_c(self, x):
        with np.errstate(divide="ignore"):
            return self.L * x / (1 - x)

    def to_x(self, c):
        return c / (self.L + c)

    def dcdx(self, x):
        with np.errstate(divide="ignore"):
            return self.L / (1 - x) ** 2

    def d2cdx2(self, x):
        with np.errstate(divide="ignore"):
            return 2 * self.L / (1 - x) ** 3


@dataclass(frozen=True)
class SinhMap:
    """c = c0 + w sinh(κ x + β), x ∈ [0, 1], from c(0) = c_lo to c(1) = c_hi: nodes dense within
    a few w of c0 and spreading logarithmically away from it, for a function with an interior
    layer of width ~w at c0 (Tee & Trefethen, SIAM J. Sci. Comput. 28, 1798 (2006))."""
    c0: float
    w: float
    c_lo: float
    c_hi: float

    @property
    def beta(self):
        return float(np.arcsinh((self.c_lo - self.c0) / self.w))

    @property
    def kappa(self):
        return float(np.arcsinh((self.c_hi - self.c0) / self.w)) - self.beta

    def to_c(self, x):
        c = self.c0 + self.w * np.sinh(self.kappa * x + self.beta)
        return np.maximum(c, self.c_lo)       # c(0) = c_lo exactly (rounding of sinh∘arcsinh)

    def to_x(self, c):
        return (np.arcsinh((c - self.c0) / self.w) - self.beta) / self.kappa

    def dcdx(self, x):
        return self.w * self.kappa * np.cosh(self.kappa * x + self.beta)

    def d2cdx2(self, x):
        return self.w * self.kappa**2 * np.sinh(self.kappa * x + self.beta)


def _grid(n, cmap, x_max):
    x, w, lam = gauss_legendre(n, x_max)
    c = cmap.to_c(x)
    dcdx = cmap.dcdx(x)
    L = cmap.L if isinstance(cmap, RationalMap) else cmap.w
    return Grid(c, w * dcdx, L, differentiation_matrix(n, x_max) / dcdx[:, None], x, lam, x_max, cmap)


def mapped_grid(n, L, c_max):
    """N Gauss–Legendre nodes on x ∈ (0, x_max), c = L x/(1 − x), c_max = L x_max/(1 − x_max):
    for a function analytic in c on [0, c_max] (the speed range ending where it has decayed by
    hundreds of e-folds), the representation converges spectrally."""
    cmap = RationalMap(float(L))
    return _grid(n, cmap, float(cmap.to_x(c_max)))


def sinh_grid(n, c0, w, c_lo, c_hi):
    """N Gauss–Legendre nodes of x ∈ (0, 1) under the `SinhMap` (c0, w) from c_lo to c_hi: a
    function concentrated in a shell of width ~w around the speed c0."""
    return _grid(n, SinhMap(float(c0), float(w), float(c_lo), float(c_hi)), 1.0)


_CONTRACT_BLOCK = 1 << 17     # `contract_interpolation`: values of 1/(xp − x) per block of rows (1 MB)


def contract_interpolation(v, xp, x, lam, ok):
    """G[:, l, j] = Σ_m v[:, l, m] P[:, m, j] with P the barycentric interpolation from the nodes
    x to the points xp (`interpolation_matrix`), without forming P: P[i, m, j] =
    (λ_j/(xp_im − x_j))/S_im, so G[i, l, j] = λ_j Σ_m (v_ilm/S_im)/(xp_im − x_j).  Points with
    ok False contribute nothing; a point on a node takes that node's value.  Returns the
    slices G[:, l] as a tuple over l."""
    v = np.where(ok[:, None, :], v, 0.0)
    n, k = xp.shape
    G = np.empty((n, v.shape[1], x.size))
    # by blocks of rows i, R = 1/(xp − x) in one reused buffer of ~_CONTRACT_BLOCK values: the whole
    # (n, 2m, n) array is 52 MB on the largest heavy grid, and its fresh pages cost more than the
    # arithmetic (each row's values and products are the same either way)
    rows = max(1, _CONTRACT_BLOCK // max(1, k * x.size))
    buf = np.empty((min(rows, n), k, x.size))
    for b0 in range(0, n, rows):
        blk = slice(b0, min(b0 + rows, n))
        R = buf[:blk.stop - b0]
        with np.errstate(divide="ignore", invalid="ignore"):
            np.subtract(xp[blk, :, None], x, out=R)                                # (rows, 2m, n)
            np.reciprocal(R, out=R)
            S = R @ lam
        hit = ~np.isfinite(S)
        w = v[blk] / S[:, None, :]
        if hit.any():
            R[hit] = 0.0
            w[np.broadcast_to(hit[:, None, :], w.shape)] = 0.0
        G[blk] = w @ R
        G[blk] *= lam
        for i, m in zip(*np.nonzero(hit)):
            G[b0 + i, :, int(np.argmax(xp[b0 + i, m] == x))] += v[b0 + i, :, m]
    return tuple(G[:, l] for l in range(G.shape[1]))

"""Spectral collocation on a mapped speed grid: Gauss–Legendre nodes, barycentric Lagrange
interpolation and the collocation derivative.

A function of the speed c ∈ (0, c_max) is represented by its values at N Gauss–Legendre
nodes x_j of (0, x_max) under the map c = L x/(1 − x), which reaches an exponential tail with
few nodes; it is interpolated in x by the barycentric formula and differentiated by the
collocation matrix (Berrut & Trefethen, SIAM Rev. 46, 501 (2004)).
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
    """A mapped speed grid: collocation speeds c_j = L x_j/(1 − x_j)."""
    c: np.ndarray          # collocation speeds
    weight: np.ndarray     # quadrature weights in c (∫ g dc ≈ Σ weight g(c))
    L: float               # map length
    ddc: np.ndarray        # collocation d/dc
    x: np.ndarray          # nodes in x = c/(L + c), on (0, x_max)
    lam: np.ndarray        # their barycentric weights
    x_max: float

    def interpolate(self, values, c):
        """values (at the nodes) interpolated to the speeds c."""
        c = np.asarray(c, dtype=float)
        return interpolation_matrix(c / (self.L + c), self.x, self.lam) @ values


def mapped_grid(n, L, c_max):
    """N Gauss–Legendre nodes on x ∈ (0, x_max), c = L x/(1 − x), c_max = L x_max/(1 − x_max):
    for a function analytic in c on [0, c_max] (the speed range ending where it has decayed by
    hundreds of e-folds), the representation converges spectrally."""
    x_max = c_max / (L + c_max)
    x, w, lam = gauss_legendre(n, x_max)
    c = L * x / (1 - x)
    dcdx = L / (1 - x) ** 2
    return Grid(c, w * dcdx, L, differentiation_matrix(n, x_max) / dcdx[:, None], x, lam, x_max)


def contract_interpolation(v, xp, x, lam, ok):
    """G[:, l, j] = Σ_m v[:, l, m] P[:, m, j] with P the barycentric interpolation from the nodes
    x to the points xp (`interpolation_matrix`), without forming P: P[i, m, j] =
    (λ_j/(xp_im − x_j))/S_im, so G[i, l, j] = λ_j Σ_m (v_ilm/S_im)/(xp_im − x_j).  Points with
    ok False contribute nothing; a point on a node takes that node's value.  Returns the
    slices G[:, l] as a tuple over l."""
    with np.errstate(divide="ignore", invalid="ignore"):
        R = xp[..., None] - x                                                       # (n, 2m, n)
        np.reciprocal(R, out=R)
        S = R @ lam
    v = np.where(ok[:, None, :], v, 0.0)
    hit = ~np.isfinite(S)
    w = v / S[:, None, :]
    if hit.any():
        R[hit] = 0.0
        w[np.broadcast_to(hit[:, None, :], w.shape)] = 0.0
    G = (w @ R) * lam
    for i, m in zip(*np.nonzero(hit)):
        G[i, :, int(np.argmax(xp[i, m] == x))] += v[i, :, m]
    return tuple(G[:, l] for l in range(G.shape[1]))

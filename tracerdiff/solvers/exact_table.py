"""The exact solver's answer as a checked table: γ, D* and τ_v of `order="exact"` by lookup.

Spheres, α22 = α12 = α, φ = 0, the tail-resolved gas (the solver's default background).  The
impurity problem depends on the point through α, s = (σ12/σ2)² = ((1 + ω)/2)² and μ (grid.py); the
table is piecewise Chebyshev in the coordinates

    u = −ln(1 − α),   σ = ln s,   y = ln μ − t_c(α, σ),

y measured from the Santos–Dufty crossover: t_c = ln(μ_FP + SHIFT), μ_FP + 1 = (1 + α)/a_c the
Fokker–Planck transition, where H(0) of the zero-flux form (Q) of solvers/brownian.py changes sign:
H_F(0)/a + H_R(0) − ζ*/(s a²) = 0 (H_F, H_R of the gas at c = 0; exact μ_c lies 0.9 … 1.6 above
μ_FP over the μ_c table, hence SHIFT), so that the crossover, smoothed over ~μ_c^{-1/2} in ln μ,
lies near y = 0 everywhere instead of cutting obliquely through the boxes; u, because towards the
elastic limit the point depends on α chiefly through ζ* ∝ 1 − α² (and μ_c ∝ 1/(1 − α)).  H_F(0), H_R(0) and ζ*
are Chebyshev series in α (ALIGN).

The boxes come from adaptive bisection (derive/exact_table.py, a separate build step): each leaf a
tensor Chebyshev interpolant of ln D*, ln γ, ln τ_v at its degree, checked at random points
inside it against the solver.  The stated error at a point (relative, of γ and D*) is the leaf's
bound on the table against the solver (`INTERP_ERROR`: the larger of 3 × the largest checked
difference and the r.m.s. size of its last Chebyshev order) plus the solver's own `.error` at the
2 × 2 × 2 nodes around the point (`node_error_near`: the checks say the table follows the
solver there, so what remains is the solver's own estimate, and where that varies across a leaf —
deep in the ordered phase at small ω one corner of a leaf has 0.2, the rest 1e-5 — its largest
node's does not stand for all of it).  The leaves are found by descending the bisection tree
(vectorized over points).
"""
import math
from pathlib import Path

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import chebyshev as C

from ..numerics.chebyshev import nodes as chebyshev_nodes   # first kind, descending

SHIFT = 1.2
ALPHA_LO, ALPHA_HI = 0.05, 0.99
OMEGA_LO, OMEGA_HI = 0.1, 20.0
SIGMA_LO, SIGMA_HI = 2.0 * math.log((1.0 + OMEGA_LO) / 2.0), 2.0 * math.log((1.0 + OMEGA_HI) / 2.0)
MU_LO, MU_HI = 1e-3, 1e4
Y_LO, Y_HI = -17.5, 9.0
U_LO, U_HI = -math.log(1.0 - ALPHA_LO), -math.log(1.0 - ALPHA_HI)


def alpha_coordinate(alpha):
    return 2.0 * (np.asarray(alpha, dtype=float) - ALPHA_LO) / (ALPHA_HI - ALPHA_LO) - 1.0


def center(alpha, sigma, align):
    """t_c(α, σ) = ln(μ_FP + SHIFT) of the module docstring; align = the Chebyshev coefficients in
    α of (H_F(0), H_R(0), ζ*)."""
    t = alpha_coordinate(alpha)
    hf, hr, zeta = (C.chebval(t, c) for c in np.asarray(align, dtype=float))
    q = zeta / np.exp(sigma)
    # a_c, the positive root of H_R a² + H_F a − q = 0, in the form without cancellation
    a_c = 2.0 * q / (hf + np.sqrt(hf * hf + 4.0 * hr * q))
    return np.log(np.maximum((1.0 + np.asarray(alpha, dtype=float)) / a_c - 1.0 + SHIFT, 0.05))


def coordinates(alpha, mu, omega, align):
    """(u, σ, y) of the points (arrays, stacked on the last axis)."""
    alpha = np.asarray(alpha, dtype=float)
    sigma = 2.0 * np.log((1.0 + np.asarray(omega, dtype=float)) / 2.0)
    y = np.log(np.asarray(mu, dtype=float)) - center(alpha, sigma, align)
    return np.stack(np.broadcast_arrays(-np.log1p(-alpha), sigma, y), axis=-1)


def point(u, sigma, y, align):
    """(α, μ, ω) of table coordinates (the inverse of `coordinates`)."""
    alpha = -np.expm1(-np.asarray(u, dtype=float))
    mu = np.exp(y + center(alpha, sigma, align))
    return alpha, mu, 2.0 * np.exp(0.5 * sigma) - 1.0


def tensor_coefficients(values):
    """Coefficients c[i, j, k] of Σ c T_i T_j T_k through the values at the tensor Chebyshev nodes
    (values[..., i, j, k] at `chebyshev_nodes` of each axis; leading axes are kept)."""
    c = np.asarray(values, dtype=float)
    for ax in range(-3, 0):
        n = c.shape[ax]
        inv = np.linalg.inv(C.chebvander(chebyshev_nodes(n - 1), n - 1))
        c = np.moveaxis(np.tensordot(inv, np.moveaxis(c, ax, 0), axes=1), 0, ax)
    return c


def box_local(x, lo, hi):
    """Coordinates x (…, 3) mapped to [−1, 1]³ of the boxes [lo, hi]."""
    return 2.0 * (x - lo) / (hi - lo) - 1.0


def tensor_evaluate(coef, t):
    """Σ c[p, …, i, j, k] T_i(t0) T_j(t1) T_k(t2) per point p: coef (P, F, I, J, K), t (P, 3) → (P, F)."""
    va = C.chebvander(t[:, 0], coef.shape[2] - 1)
    vs = C.chebvander(t[:, 1], coef.shape[3] - 1)
    vy = C.chebvander(t[:, 2], coef.shape[4] - 1)
    # contracted axis by axis, the last first (one batched matrix product each; einsum's path
    # search alone cost ~0.3 ms a call)
    r = np.matmul(coef, vy[:, None, None, :, None])[..., 0]          # (P, F, I, J)
    r = np.matmul(r, vs[:, None, :, None])[..., 0]                    # (P, F, I)
    return np.matmul(r, va[:, :, None])[..., 0]                       # (P, F)


@dataclass(frozen=True)
class Table:
    """The table as `lookup` reads it (`load`): the tree (per node its axis, middle, children and
    leaf), the leaves' boxes, constant terms, coefficients, bounds and node errors, the alignment."""
    module: object
    coef: np.ndarray
    axis: np.ndarray
    middle: np.ndarray
    left: np.ndarray
    right: np.ndarray
    leaf: np.ndarray
    roots: np.ndarray
    edges: tuple
    lo: np.ndarray
    hi: np.ndarray
    const: np.ndarray
    interp: np.ndarray
    tau_error: np.ndarray
    align: np.ndarray
    node_error: np.ndarray


_TABLE = None


def _table():
    """The emitted table (generated/_exact_table.py and its .npy files), loaded on first use: a
    `Table`, or None where it has not been built."""
    global _TABLE
    if _TABLE is None:
        try:
            # on first use, not at import: its module and coefficients are megabytes that only
            # order="auto" reads
            from generated import _exact_table as t
        except ImportError:
            _TABLE = False
        else:
            f = Path(t.__file__)
            _TABLE = load(t, np.load(f.with_suffix(".npy")), np.load(f.with_name(f.stem + "_errors.npy")))
    return _TABLE or None


def load(t, coef, node_error):
    """The `Table` from its module t (or any namespace with its names), the coefficient array and
    the solver's errors at the nodes."""
    tree = np.array(t.NODES, dtype=float)
    ints = tree[:, [0, 2, 3, 4]].astype(np.intp)
    return Table(t, coef, ints[:, 0], tree[:, 1], ints[:, 1], ints[:, 2], ints[:, 3], np.asarray(t.ROOTS, dtype=np.intp),
                 tuple(np.asarray(e, dtype=float) for e in (t.INITIAL_U, t.INITIAL_SIGMA, t.INITIAL_Y)),
                 np.array(t.LO), np.array(t.HI), np.array(t.CONST), np.array(t.INTERP_ERROR), np.array(t.TAU_ERROR),
                 np.array(t.ALIGN, dtype=float), np.asarray(node_error, dtype=float))


def node_error_near(node_error, t):
    """The largest of the solver's errors at the 2 × 2 × 2 nodes around each point (local coordinates
    t (P, 3) in its leaf; node_error (P, I, J, K) the leaf's, nodes descending as `chebyshev_nodes`;
    beyond the outermost node along an axis its two outermost)."""
    P = t.shape[0]
    idx = []
    for ax in range(3):
        n = node_error.shape[ax + 1]
        asc = chebyshev_nodes(n - 1)[::-1]
        k = np.clip(np.searchsorted(asc, t[:, ax]), 1, n - 1)
        idx.append((n - 1 - (k - 1), n - 1 - k))          # the bracketing pair, as descending indices
    p = np.arange(P)
    out = np.zeros(P)
    for i in idx[0]:
        for j in idx[1]:
            for k in idx[2]:
                out = np.maximum(out, node_error[p, i, j, k])
    return out


def available():
    """Whether the table has been built (`python -m derive.exact_table`)."""
    return _table() is not None


def leaves(x):
    """The leaf index of each point x (P, 3) of table coordinates, −1 outside every leaf."""
    t = _table()
    inside = np.ones(x.shape[0], dtype=bool)
    idx = []
    for ax, e in enumerate(t.edges):
        k = np.searchsorted(e, x[:, ax], side="right") - 1
        inside &= (x[:, ax] >= e[0]) & (x[:, ax] <= e[-1])
        idx.append(np.clip(k, 0, e.size - 2))
    node = t.roots[np.ravel_multi_index(idx, tuple(e.size - 1 for e in t.edges))]
    for _ in range(64):
        a = t.axis[node]
        live = a >= 0
        if not live.any():
            break
        n = node[live]
        node[live] = np.where(x[live, a[live]] < t.middle[n], t.left[n], t.right[n])
    return np.where(inside & (t.axis[node] == -1), t.leaf[node], -1)


CHUNK = 2048        # points per evaluation block (P × 3 × 441 coefficients gathered)


def lookup(alpha, mu, omega):
    """(D*, γ, τ_v, error, ln τ_v error) at the points (flat arrays; α22 = α12, φ = 0, spheres, the
    tail-resolved gas): NaN values and inf errors outside the table's domain (α ∈ [ALPHA_LO,
    ALPHA_HI], ω ∈ [OMEGA_LO, OMEGA_HI], μ ∈ [MU_LO, MU_HI]) or where its leaf has no answer."""
    t = _table()
    alpha, mu, omega = (np.asarray(v, dtype=float).ravel() for v in (alpha, mu, omega))
    P = alpha.size
    out = np.full((P, 3), np.nan)
    err, terr = np.full(P, np.inf), np.full(P, np.inf)
    dom = ((alpha >= ALPHA_LO) & (alpha <= ALPHA_HI) & (omega >= OMEGA_LO) & (omega <= OMEGA_HI)
           & (mu >= MU_LO) & (mu <= MU_HI))
    i = np.nonzero(dom)[0]
    if i.size:
        x = coordinates(alpha[i], mu[i], omega[i], t.align)
        leaf = leaves(x)
        ok = leaf >= 0
        ok[ok] = np.isfinite(t.interp[leaf[ok]])
        i, x, leaf = i[ok], x[ok], leaf[ok]
        for s in range(0, i.size, CHUNK):
            sl = slice(s, s + CHUNK)
            f = leaf[sl]
            local = box_local(x[sl], t.lo[f], t.hi[f])
            out[i[sl]] = tensor_evaluate(t.coef[f].astype(float), local) + t.const[f]
            err[i[sl]] = t.interp[f] + node_error_near(t.node_error[f], local)
        terr[i] = t.tau_error[leaf]
    with np.errstate(over="ignore"):
        vals = np.exp(out)
    return vals[:, 0], vals[:, 1], vals[:, 2], err, terr

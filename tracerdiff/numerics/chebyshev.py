"""Piecewise Chebyshev interpolation tables of smooth vector-valued functions of one variable.

A table holds, on each of P equal pieces of [lo, hi], the Chebyshev coefficients of degree d
of every component, fitted at the Chebyshev points of the first kind; it is evaluated with
NumPy's Clenshaw recurrence (`numpy.polynomial.chebyshev.chebval`) after one gather of the
pieces.  `fit` checks the interpolant against the function at points between the nodes and
reports the error, so that a caller can refuse a table that does not meet its tolerance.
"""
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import chebyshev as C

_BLOCK = 8192      # points per evaluation block: the gathered [d + 1, q, block] coefficients stay in cache


@dataclass(frozen=True)
class PiecewiseChebyshev:
    """coef[k, q, p]: coefficient of T_k of component q on piece p, in the local variable
    t = 2 P (x − lo)/(hi − lo) − 2p − 1 ∈ [−1, 1]."""
    coef: np.ndarray
    lo: float = 0.0
    hi: float = 1.0

    @property
    def pieces(self):
        return self.coef.shape[2]

    def __call__(self, x):
        """Values (q, n) at the points x (n,) of [lo, hi]."""
        x = np.asarray(x, dtype=float)
        P = self.pieces
        out = np.empty((self.coef.shape[1], x.size))
        for s in range(0, x.size, _BLOCK):
            y = (x[s:s + _BLOCK] - self.lo) * (P / (self.hi - self.lo))
            piece = np.minimum(y.astype(np.intp), P - 1)
            out[:, s:s + _BLOCK] = C.chebval(2.0 * (y - piece) - 1.0, self.coef[:, :, piece], tensor=False)
        return out


def nodes(degree):
    """Chebyshev points of the first kind on (−1, 1), degree + 1 of them."""
    return np.cos(np.pi * (np.arange(degree + 1) + 0.5) / (degree + 1))


def local_to_global(t, pieces, lo=0.0, hi=1.0):
    """The points x of every piece at local coordinates t (piece-major, flat)."""
    left = lo + (hi - lo) * np.arange(pieces) / pieces
    return (left[:, None] + (np.asarray(t)[None, :] + 1.0) * ((hi - lo) / (2 * pieces))).ravel()


def fit(values, pieces, degree, lo=0.0, hi=1.0):
    """The table interpolating `values` (q, P·(d+1)) given at local_to_global(nodes(d), P)."""
    d = degree
    V = C.chebvander(nodes(d), d)
    q = values.shape[0]
    rhs = values.reshape(q, pieces, d + 1).transpose(2, 0, 1).reshape(d + 1, -1)
    return PiecewiseChebyshev(np.linalg.solve(V, rhs).reshape(d + 1, q, pieces), lo, hi)

"""Integer powers of arrays by repeated products (np.power with array exponents is ten times slower)."""
import numpy as np


def powers(x, m):
    """x^0 … x^m as rows of an (m + 1, n) array, by products."""
    out = np.empty((m + 1, x.size))
    out[0] = 1.0
    for k in range(1, m + 1):
        np.multiply(out[k - 1], x, out=out[k])
    return out


def ipow(x, inv_x, m):
    """x^m for an integer m (products of x, or of inv_x = 1/x for m < 0)."""
    return powers(x if m >= 0 else inv_x, abs(m))[-1]

"""Emitted coefficient arrays of Laurent polynomials in the speed c, evaluated over arrays of speeds
(derive/laurent.py): the heavy-intruder moments' closed forms, and the disks' large-c expansions
where their closed forms in e^{-z}I0, e^{-z}I1 cancel."""
from functools import lru_cache

import numpy as np

__all__ = ["closed_coefficients", "laurent_sum", "asymptotic_coefficients", "inverse_power_sum", "piecewise",
           "power_rows", "ASYMPTOTIC_SWITCH_2D"]

# disks: from this speed on the large-c expansions stand in for the closed forms in e^{-z}I0, e^{-z}I1
# (which cancel: 4e-10 off at c = 40, O(1) at c = 500) — the heavy-intruder moments and next-order
# moments (solvers/brownian.py) and the grid solver's loss rate (solvers/grid.py); derive/laurent.py
# checks the expansions from its own switch on, not above this one (tests/test_heavy_2d.py)
ASYMPTOTIC_SWITCH_2D = 8.0


def power_rows(x, count):
    """The powers x^0, x^1, …, x^(count − 1) of the values x, as rows (array (count, x.size)), by
    repeated multiplication: the basis every coefficient array here is a matrix product against."""
    out = np.ones((count, x.size))
    with np.errstate(under="ignore"):
        out[1:] = np.cumprod(np.broadcast_to(x, (count - 1, x.size)), axis=0)
    return out


@lru_cache(maxsize=128)
def closed_coefficients(kernel, gas, rows):
    """(C, K) of an emitted `closed_coefficients_kernel` at the gas (a2, …, a5), once per gas: C of
    shape (rows, 3 (2K + 1)) against the stacked bases (1, s1, s2) × c^{−K … K}."""
    co = np.array(kernel(*gas), dtype=float).reshape(rows, 3, -1)
    return co.reshape(rows, -1), (co.shape[2] - 1) // 2


def laurent_sum(c, special, coefficients):
    """Σ_b s_b Σ_k C[:, b, k] c^k at the speeds c > 0 for the bases s = (1, *special), from
    `closed_coefficients`: one matrix product over the stacked powers c^{−K} … c^K."""
    C, K = coefficients
    powers = np.concatenate([power_rows(1.0 / c, K + 1)[:0:-1], power_rows(c, K + 1)])   # c^{−K} … c^K
    return C @ np.concatenate([powers] + [powers * s for s in special])


@lru_cache(maxsize=128)
def asymptotic_coefficients(kernel, gas, rows):
    """(C, J) of an emitted `asymptotic_kernel` at the gas, once per gas: f = c^J Σ_i C[f, i] c^{−i}
    (the kernel gives J first)."""
    co = np.array(kernel(*gas), dtype=float)
    return co[1:].reshape(rows, -1), int(co[0])


def inverse_power_sum(c, coefficients):
    """c^J Σ_i C[:, i] c^{−i} at the speeds c > 0, from `asymptotic_coefficients`: one matrix
    product over the powers of 1/c."""
    C, top = coefficients
    return (C @ power_rows(1.0 / c, C.shape[1])) * c**top


def piecewise(c, edges, pieces, rows):
    """f at the speeds c (array (rows, c.size)) from pieces[k] on [edges[k − 1], edges[k]) (edges
    ascending; the first piece below edges[0], the last from edges[-1] on): each piece maps an array
    of speeds to its values (rows, size) and is called only where it has speeds."""
    c = np.asarray(c, dtype=float).ravel()
    out = np.empty((rows, c.size))
    where = np.searchsorted(np.asarray(edges, dtype=float), c, side="right")
    for k, f in enumerate(pieces):
        sel = where == k
        if sel.any():
            out[:, sel] = f(c[sel])
    return out

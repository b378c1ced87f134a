"""The gas HCS without Sonine truncation: a2 … a5 and ζ* of the tail-resolved gas distribution.

Why.  The Sonine moment hierarchy of the gas HCS (hcs_sonine.py) is asymptotic at
strong dissipation: the scaled distribution has an exponential tail, Φ2 ~ e^{−A c} with
A = 2π/ζ* (van Noije & Ernst, Granular Matter 1, 57 (1998); Esipov & Pöschel, J. Stat.
Phys. 86, 1385 (1997)), and the truncated moment equations at K = 3, 4, 5 give a2 = 0.0450,
0.0490, 0.0467 at α = 0.5 (DSMC: 0.0478 ± 0.0002), the spread of a series that does not
converge (Brilliantov & Pöschel, PRE 61, 5573 (2000); Santos & Montanero, Granular Matter
11, 157 (2009)).

How.  A gas particle is an impurity with μ = 1, ω = 1, α12 = α22: its Boltzmann–Lorentz
operator in the background f2 is the Boltzmann operator J[f2, f2], so the gas HCS is the
fixed point Φ2 = Φ1[Φ2] of the impurity problem (H) of grid.py, whose solution on the
speed grid keeps the tail.  The free-gas kernel of derive/freegas.py takes the background
through its Sonine coefficients (f2 = f_M[1 + a2 S2 + … + a5 S5]); the fixed point is sought
in (a2, …, a5, ζ*):

    b_k[Φ1(a, ζ*)] = a_k (k = 2 … 5),     γ[Φ1(a, ζ*)] = 1,

b_k = ⟨S_k(x)⟩/⟨S_k²⟩_M the Sonine moments of the tail-resolved Φ1 (`ExactHCS.sonine_moments`) (x = c² at γ = 1), γ the
temperature ratio (2/3)⟨c²⟩ (the cooling rate of the self-impurity equals ζ*: with γ = 1 it is
the gas's own cooling rate).  The distribution Φ2 is resolved; only its image in the kernel
is truncated after S5, the order of the Sonine HCS (hcs_sonine.py) and of the moments that
feed back.  At α = 0.98, where the Sonine hierarchy converges, a2, a3 and ζ* agree with its
limit to 0.04 %, 0.4 % and 2e-6; at α = 0.5, where it does not, a2 = 0.04766 and
a3 = −0.01360 against DSMC 0.0475 ± 0.0002 and −0.0138 ± 0.0001 (Sonine K = 5: 0.0467,
−0.0152; docs/data/validation, pooled, tests/test_exact_gas.py).  Solved by a chord–Newton iteration from the Sonine-order-5 gas (Jacobian by
differences once), on the finer GRID: at α ≥ 0.9 the default impurity grid resolves γ to 1e-6
but the higher Sonine moments only to per cent (they are differences of nearly equal numbers
there).  One solve per α22, cached.

The runtime takes the spheres' gas from a table of these solves (`gas_tabulated`:
generated/_gas_table.py, `python -m derive.gas_table`, Chebyshev in α22 with its interpolation
error against held-out solves stated there, ~2e-8 … 8e-8 in a2 … a4, 2.1e-7 in a5, 3.3e-7 relative in ζ*:
the size of gas_exact's own convergence noise at TOL): a lookup instead of ~30 ms of solves per new
α22.  gas_exact stays the reference the table is built from and tested against (and the disks' solve).
"""
from functools import lru_cache
import math

import numpy as np
from numpy.polynomial import chebyshev as C

from generated import _gas_table as table

from ..status import HCS_NOT_CONVERGED, OK
from ..numerics.collocation import mapped_grid
from .grid import CUT, DEFAULT_GRID, GAS_K, hcs_on, sonine_background
from .maxwellian import zeta_star_gaussian

GRID = dict(n=56, m=32, q=24)     # the coefficients converged to 1e-7 under refinement (n = 80, 110)
TOL = 1e-7                        # on every a_k and on γ − 1: above the float noise of ⟨x⁵⟩ (~1e-8)
# disks: the higher moments need the finer grid (b5 at α = 0.9: −0.00108 at n = 56, −0.000585 at
# n = 80, −0.000587 at n = 110), and are resolved to ~1e-6 there, so the tolerance is 1e-6
GRID_2D = dict(n=80, m=48, q=24)
TOL_2D = 1e-6
MAXITER = 30
# the relative error of ζ* the disks' background carries into the exact solver's `.error`
# (exact.py): the fixed point's tolerance (spheres: `zeta_error_tabulated`)
ZETA_ERROR_2D = TOL_2D
K = GAS_K                         # the unknowns: a2 … a5 (the kernel's background) and ζ*


# the fixed point is sought on one fixed grid at a time (a residual whose grid moves with x is
# not smooth, and a difference Jacobian across such a move sends the chord iteration away —
# disks at α22 = 0.3449985274: the ζ* column of J taken on a grid 20 % longer, the next iterate
# unresolved, and the order-5 Sonine gas, 30 % off in a2, was used silently: D* 3.9 % off with
# status OK); where it fails on a grid, the whole solve is repeated on a 1.4× finer one
REFINE_GAS = 2


def _residual(alpha22, x, dim, g):
    # a gas particle as an impurity: μ = ω = 1, α12 = α22, collision scale χ12 (σ12/σ2)^{d−1} = 1;
    # the speed grid in the gas thermal speed v0 itself (γ = 1 at the root), not the Gaussian-HCS
    # one of the iterate's ζ*: that root jumps (disks, α22 = 0.345: 0.82 → 1.006 for δζ*/ζ* = 1e-6)
    grid = mapped_grid(g["n"], DEFAULT_GRID["scale"], CUT)
    res = hcs_on(alpha22, 1.0, 1.0, tuple(x[:-1]), x[-1], grid, g["m"], g["q"], 1.0, dim)
    if res.status != OK:
        return None, res.status
    b = res.sonine_moments()
    return np.array([*(bk - ak for bk, ak in zip(b, x[:-1])), res.gamma - 1.0]), OK


@lru_cache(maxsize=256)
def gas_exact(alpha22, dim=3):
    """(a2, a3, a4, a5, dilute ζ*, status) of the tail-resolved gas HCS at restitution α22
    (module doc; dim = 2: hard disks, a_k of L_k^(0), the same fixed point on the disks' kernel).  Elastic α22 = 1: the Maxwellian, zeros and OK exactly.  Where a solve on
    the grid is not resolved or the iteration does not converge, the solve on up to REFINE_GAS
    1.4× finer grids; then NaN with the solver's status (EXACT_UNRESOLVED) or HCS_NOT_CONVERGED."""
    alpha22 = float(alpha22)
    if alpha22 == 1.0:
        return (0.0,) * K + (OK,)
    g = dict(GRID if dim == 3 else GRID_2D)
    for _ in range(REFINE_GAS + 1):
        out = _fixed_point(alpha22, dim, g)
        if out[-1] == OK:
            return out
        g = {k: int(1.4 * v) for k, v in g.items()}
    return out


def _fixed_point(alpha22, dim, g):
    """The chord–Newton iteration of gas_exact on the grid g (n, m, q)."""
    fail = lambda code: (math.nan,) * K + (code,)
    x = np.array(sonine_background(alpha22, dim), dtype=float)
    F, code = _residual(alpha22, x, dim, g)
    if F is None:
        return fail(code)
    # Jacobian by one-sided differences, once (chord method): the start is within a few per
    # cent of the root in the a_k and 1e-3 in ζ*, where the map is nearly linear
    J = np.empty((K, K))
    for j in range(K):
        xh = x.copy()
        xh[j] += 1e-5 if j < K - 1 else 1e-6 * max(x[-1], 1e-3)
        Fh, code = _residual(alpha22, xh, dim, g)
        if Fh is None:
            return fail(code)
        J[:, j] = (Fh - F) / (xh[j] - x[j])
    for _ in range(MAXITER):
        if np.max(np.abs(F)) < (TOL if dim == 3 else TOL_2D):
            return (*(float(v) for v in x), OK)
        x = x - np.linalg.solve(J, F)
        F, code = _residual(alpha22, x, dim, g)
        if F is None:
            return fail(code)
    return fail(HCS_NOT_CONVERGED)


_TABLE = np.array([table.A2, table.A3, table.A4, table.A5, table.GAS_G]).T       # (degree + 1, K)


def zeta_error_tabulated(alpha22):
    """The relative error of the table's ζ* at α22: the smaller of its two stated bounds, ERROR_G
    (relative, reached near α22 → 1 where ζ* → 0) and ERROR_ZETA/ζ* (absolute): 6e-8 at α22 = 0.7,
    ERROR_G = 3.3e-7 above α22 ≈ 0.94."""
    zeta = float(gas_tabulated(alpha22)[K - 1])
    return min(table.ERROR_G, table.ERROR_ZETA / zeta) if zeta > 0 else table.ERROR_G


def gas_tabulated(alpha22):
    """(a2, a3, a4, a5, dilute ζ*, status) of the spheres' tail-resolved gas HCS from its table
    (generated/_gas_table.py, module doc), arrays of α22 in (0, 1]: a2 … a5 as arrays of shape α22.
    Elastic α22 = 1: zeros exactly, as gas_exact.  Outside the table's range: NaN with
    HCS_NOT_CONVERGED (the callers' Sonine-gas fallback applies there, as for gas_exact)."""
    a = np.asarray(alpha22, dtype=float)
    inside = (a >= table.ALPHA_LO) & (a <= table.ALPHA_HI)
    t = 2.0 * (np.clip(a, table.ALPHA_LO, table.ALPHA_HI) - table.ALPHA_LO) / (table.ALPHA_HI - table.ALPHA_LO) - 1.0
    v = C.chebval(t, _TABLE)                       # (K, *shape)
    v[K - 1] *= zeta_star_gaussian(a)             # g is ζ* in units of the Maxwellian gas's
    v = np.where(a == 1.0, 0.0, v)
    v = np.where(inside, v, np.nan)
    return (*v, np.where(inside, OK, HCS_NOT_CONVERGED).astype(np.int8))

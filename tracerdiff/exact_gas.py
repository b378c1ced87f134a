"""The gas HCS without Sonine truncation: a2, a3 and ζ* of the tail-resolved gas distribution.

Why.  The Sonine moment hierarchy of the gas HCS (hcs_sonine.py, issue 11) is asymptotic at
strong dissipation: the scaled distribution has an exponential tail, Φ2 ~ e^{−A c} with
A = 2π/ζ* (van Noije & Ernst, Granular Matter 1, 57 (1998); Esipov & Pöschel, J. Stat.
Phys. 86, 1385 (1997)), and the truncated moment equations at K = 3, 4, 5 give a2 = 0.0450,
0.0490, 0.0467 at α = 0.5 (DSMC: 0.0478 ± 0.0002), the spread of a series that does not
converge (Brilliantov & Pöschel, PRE 61, 5573 (2000); Santos & Montanero, Granular Matter
11, 157 (2009)).

How.  A gas particle is an impurity with μ = 1, ω = 1, α12 = α22: its Boltzmann–Lorentz
operator in the background f2 is the Boltzmann operator J[f2, f2], so the gas HCS is the
fixed point Φ2 = Φ1[Φ2] of the impurity problem (H) of exact.py, whose solution on the
speed grid keeps the tail.  The free-gas kernel of derive/freegas.py takes the background
through its Sonine coefficients a2, a3 (f2 = f_M[1 + a2 S2 + a3 S3]); the fixed point is
sought in (a2, a3, ζ*):

    b_k[Φ1(a2, a3, ζ*)] = a_k (k = 2, 3),     γ[Φ1(a2, a3, ζ*)] = 1,

b_k = ⟨S_k(x)⟩/⟨S_k²⟩_M the Sonine moments of the tail-resolved Φ1 (x = c² at γ = 1), γ the
temperature ratio (2/3)⟨c²⟩ (the cooling rate of the self-impurity equals ζ*: with γ = 1 it is
the gas's own cooling rate).  The distribution Φ2 is resolved; only its image in the kernel
is truncated after S3, so the a4, a5 … of the background enter the collision integrals only
through their effect on a2, a3 and ζ*.  That truncation is this method's model error: at
α = 0.98, where the Sonine hierarchy converges, a2, a3 and ζ* differ from its limit by 0.3 %,
2 % and 1e-4 (relative; a4/a3 ≈ 0.27 there); at α = 0.5, where the hierarchy does not converge,
a2 = 0.04791 against DSMC 0.0478 ± 0.0001 (Sonine K = 5: 0.0467) and a3 = −0.0134 against
−0.0140 ± 0.0001 (K = 5: −0.0152) (docs/data/validation, tests/test_exact_gas.py).  Emitting
the kernel with a4, a5 (derive/freegas.py) would remove it.  Solved by a chord–Newton
iteration from the Sonine-order-5 gas (Jacobian by differences once), on the finer GRID: at
α ≥ 0.9 the default impurity grid resolves γ to 1e-6 but a3 only to 3 % (the Sonine moments
are differences of nearly equal numbers there).  One solve per α22, cached.
"""
from functools import lru_cache
import math

import numpy as np

from .status import HCS_NOT_CONVERGED, OK

GRID = dict(n=56, m=32, q=24)     # a2, a3 converged to 1e-7 under refinement (n = 80, 110)
TOL = 1e-10                       # on a2, a3 and γ − 1
MAXITER = 30
_N2 = 15 / 8                      # ⟨S2²⟩_M
_N3 = 105 / 48                    # ⟨S3²⟩_M


def sonine_moments(res):
    """(γ, b2, b3) of a tail-resolved `ExactHCS` Φ1: b_k = ⟨S_k(θc²)⟩/⟨S_k²⟩_M with θ fixing
    ⟨θc²⟩ = 3/2 (the Sonine coefficients of Φ1 in its own temperature, as in hcs_sonine)."""
    c, w = res.grid.c, res.grid.weight
    nrm = 4 * np.pi * w * c**2 * res.phi1
    m0, m2, m4, m6 = (float(nrm @ c**p) for p in (0, 2, 4, 6))
    th = 1.5 * m0 / m2
    x2, x3 = th**2 * m4 / m0, th**3 * m6 / m0
    b2 = (x2 / 2 - 15 / 4 + 15 / 8) / _N2                          # S2 = x²/2 − 5x/2 + 15/8, ⟨x⟩ = 3/2
    b3 = (-x3 / 6 + 7 * x2 / 4 - 35 / 8 * 1.5 + 35 / 16) / _N3     # S3 = −x³/6 + 7x²/4 − 35x/8 + 35/16
    return res.gamma, b2, b3


def _residual(alpha22, x):
    from .exact import solve_hcs
    a2, a3, zeta = x
    res = solve_hcs(alpha22, 1.0, 1.0, alpha22=alpha22, gas=(a2, a3), zeta=zeta, **GRID)
    if res.status != OK:
        return None, res.status
    g, b2, b3 = sonine_moments(res)
    return np.array([b2 - a2, b3 - a3, g - 1.0]), OK


@lru_cache(maxsize=256)
def gas_exact(alpha22):
    """(a2, a3, dilute ζ*, status) of the tail-resolved gas HCS at restitution α22 (module doc).

    Elastic α22 = 1: the Maxwellian, (0, 0, 0, OK) exactly.  Where a solve on the grid is not
    resolved or the iteration does not converge: NaN with EXACT_UNRESOLVED / HCS_NOT_CONVERGED."""
    from .exact import _sonine_gas
    alpha22 = float(alpha22)
    if alpha22 == 1.0:
        return 0.0, 0.0, 0.0, OK
    x = np.array(_sonine_gas(alpha22), dtype=float)
    F, code = _residual(alpha22, x)
    if F is None:
        return math.nan, math.nan, math.nan, code
    # Jacobian by one-sided differences, once (chord method): the start is within a few per
    # cent of the root in a2, a3 and 1e-3 in ζ*, where the map is nearly linear
    J = np.empty((3, 3))
    for j, h in enumerate((1e-5, 1e-5, 1e-6 * max(x[2], 1e-3))):
        xh = x.copy()
        xh[j] += h
        Fh, code = _residual(alpha22, xh)
        if Fh is None:
            return math.nan, math.nan, math.nan, code
        J[:, j] = (Fh - F) / h
    for _ in range(MAXITER):
        if np.max(np.abs(F)) < TOL:
            return float(x[0]), float(x[1]), float(x[2]), OK
        x = x - np.linalg.solve(J, F)
        F, code = _residual(alpha22, x)
        if F is None:
            return math.nan, math.nan, math.nan, code
    return math.nan, math.nan, math.nan, HCS_NOT_CONVERGED

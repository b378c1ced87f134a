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
through its Sonine coefficients (f2 = f_M[1 + a2 S2 + … + a5 S5]); the fixed point is sought
in (a2, …, a5, ζ*):

    b_k[Φ1(a, ζ*)] = a_k (k = 2 … 5),     γ[Φ1(a, ζ*)] = 1,

b_k = ⟨S_k(x)⟩/⟨S_k²⟩_M the Sonine moments of the tail-resolved Φ1 (x = c² at γ = 1), γ the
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
"""
from functools import lru_cache
import math

import numpy as np

from generated import _hcs_tables as _H

from .status import HCS_NOT_CONVERGED, OK

GRID = dict(n=56, m=32, q=24)     # the coefficients converged to 1e-7 under refinement (n = 80, 110)
TOL = 1e-7                        # on every a_k and on γ − 1: above the float noise of ⟨x⁵⟩ (~1e-8)
MAXITER = 30
K = _H.HCS_MAX                    # a2 … a5: the Sonine HCS's order and the kernel's background (exact.GAS_K)
# S_k(x) = Σ_p s_kp x^p and ⟨S_k²⟩_M = Σ_p s_kp ⟨x^p S_k⟩_M, from the emitted Sonine tables
_S = [np.array(_H.SPEED_SONINE[k]) for k in range(K + 1)]
_NORM = [float(sum(c * _H.MOMENT[p][k] for p, c in enumerate(_S[k]))) for k in range(K + 1)]


def sonine_moments(res):
    """(γ, (b2, …, b5)) of a tail-resolved `ExactHCS` Φ1: b_k = ⟨S_k(θc²)⟩/⟨S_k²⟩_M with θ
    fixing ⟨θc²⟩ = 3/2 (the Sonine coefficients of Φ1 in its own temperature, as in
    hcs_sonine)."""
    c, w = res.grid.c, res.grid.weight
    nrm = 4 * np.pi * w * c**2 * res.phi1
    m = [float(nrm @ c ** (2 * p)) for p in range(K + 1)]
    th = 1.5 * m[0] / m[1]
    x = [th**p * m[p] / m[0] for p in range(K + 1)]          # ⟨x^p⟩, x = θc²
    b = [float(_S[k] @ np.array(x[:k + 1])) / _NORM[k] for k in range(2, K + 1)]
    return res.gamma, tuple(b)


def _residual(alpha22, x):
    from .exact import solve_hcs
    res = solve_hcs(alpha22, 1.0, 1.0, alpha22=alpha22, gas=tuple(x[:-1]), zeta=x[-1], **GRID)
    if res.status != OK:
        return None, res.status
    g, b = sonine_moments(res)
    return np.array([*(bk - ak for bk, ak in zip(b, x[:-1])), g - 1.0]), OK


@lru_cache(maxsize=256)
def gas_exact(alpha22):
    """(a2, a3, a4, a5, dilute ζ*, status) of the tail-resolved gas HCS at restitution α22
    (module doc).  Elastic α22 = 1: the Maxwellian, zeros and OK exactly.  Where a solve on
    the grid is not resolved or the iteration does not converge: NaN with the solver's status
    (EXACT_UNRESOLVED) or HCS_NOT_CONVERGED."""
    from .exact import _sonine_gas
    alpha22 = float(alpha22)
    fail = lambda code: (math.nan,) * K + (code,)
    if alpha22 == 1.0:
        return (0.0,) * K + (OK,)
    x = np.array(_sonine_gas(alpha22), dtype=float)
    F, code = _residual(alpha22, x)
    if F is None:
        return fail(code)
    # Jacobian by one-sided differences, once (chord method): the start is within a few per
    # cent of the root in the a_k and 1e-3 in ζ*, where the map is nearly linear
    J = np.empty((K, K))
    for j in range(K):
        xh = x.copy()
        xh[j] += 1e-5 if j < K - 1 else 1e-6 * max(x[-1], 1e-3)
        Fh, code = _residual(alpha22, xh)
        if Fh is None:
            return fail(code)
        J[:, j] = (Fh - F) / (xh[j] - x[j])
    for _ in range(MAXITER):
        if np.max(np.abs(F)) < TOL:
            return (*(float(v) for v in x), OK)
        x = x - np.linalg.solve(J, F)
        F, code = _residual(alpha22, x)
        if F is None:
            return fail(code)
    return fail(HCS_NOT_CONVERGED)


def reference_state(alpha, mu, omega, alpha22, phi, grid=None):
    """The tail-resolved HCS reference state at flat arrays of points: dict of γ, status, ζ*,
    gas a_k and impurity b_k (k = 0 … K, a_0 = b_0 = 1, a_1 = b_1 = 0; b_k the Sonine moments
    of the exact Φ1 in its own temperature, `sonine_moments`; c1 = 2 b2 of (c5), c2 = 2 a2).
    The hook of temperature_ratio / c1 (hcs_order="exact"); NaN rows where a solve fails."""
    from .exact import DEFAULT_GRID, _hcs_point
    from generated import _kernels as kernels
    g = dict(DEFAULT_GRID, **(grid or {}))
    n = np.size(alpha)
    out = dict(gamma=np.full(n, np.nan), status=np.zeros(n, dtype=np.int8), zeta=np.full(n, np.nan),
               a=np.full((n, K + 1), np.nan), b=np.full((n, K + 1), np.nan))
    for i, args in enumerate(zip(*(np.ravel(x).astype(float) for x in (alpha, mu, omega, alpha22, phi)))):
        *a, z, gcode = gas_exact(args[3])
        h = _hcs_point(*args, None, None, g["n"], g["m"], g["q"], g["scale"], g["cut"])
        out["status"][i] = h.status
        if gcode == OK:
            out["a"][i] = (1.0, 0.0, *a)
            out["zeta"][i] = float(kernels.chi22(args[4])) * z
        if h.status == OK:
            out["gamma"][i] = h.gamma
            out["b"][i] = (1.0, 0.0, *sonine_moments(h)[1])
    return out

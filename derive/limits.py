"""Step 5 — limits derived symbolically: elastic, Mason's ratio (3.23), D0[1] (3.22) against
Chapman–Cowling, the reduced ratio (3.28c), and self-diffusion (μ = ω = 1)."""
from functools import lru_cache

import sympy as sp

from . import symbols as S
from .diffusion import sonine_system, zeta_star, NU_SYMBOLS, x1, nu0, v0
from .zero_test import zero_residual
from .gas_hcs import gas_hcs
from .impurity_hcs import impurity_hcs
from .results import canonical

NA, NB, NC, ND = NU_SYMBOLS


def _in_nu(expr, nu):
    return expr.xreplace(dict(zip(NU_SYMBOLS, [nu[k] for k in ("nu_a", "nu_b", "nu_c", "nu_d")])))


def elastic_point(mu=S.mu):
    """α12 = α22 = 1 with the HCS that follows: c2 = 0 (from (2.15)), γ = 1, θ = μ, c1 = 0."""
    return {S.alpha: 1, S.alpha22: 1, S.c1: 0, S.c2: 0, zeta_star: 0, S.gamma: 1, S.theta: mu,
            S.mu21: 1 / (1 + mu), S.mu12: mu / (1 + mu), S.chi12: 1, S.chi22: 1}


def lambda_elastic(dim=3):
    """Mason's ratio D0[2]/D0[1] (3.23), derived: Λ of the 2×2 system at the elastic point
    (in d = dim dimensions)."""
    son = sonine_system(dim)
    nu = {k: v.xreplace({S.a: S.mu21 * (1 + S.alpha)}) for k, v in son.nu.items()}
    return sp.factor(_in_nu(son.Lambda, nu).xreplace(elastic_point()))


@lru_cache(maxsize=None)
def limits():
    son = sonine_system()
    nu = {k: v.xreplace({S.a: S.mu21 * (1 + S.alpha)}) for k, v in son.nu.items()}
    gas, imp = gas_hcs(), impurity_hcs()
    out = {}
    # (3.20) in physical units: D = −(n1 T1/m1) a1, a1 = a1*/(x1 ν0).
    out["D1_physical"] = sp.factor(son.D_from_a1 * son.a1_first / (x1 * nu0))
    # The elastic HCS: c2(1) = 0 and ζ*(α22 = 1) = 0 follow from step 2; γ = 1, c1 = 0 solve
    # the impurity HCS at α12 = 1 (checked here, not assumed).
    el = elastic_point()
    out["elastic_c2"] = zero_residual(gas.c2.subs(S.alpha22, 1))
    out["elastic_zeta"] = zero_residual(gas.zeta_star.subs(S.alpha22, 1))
    c1_el = canonical(imp.c1).subs({S.alpha: 1, S.c2: 0, S.theta: S.mu})
    out["elastic_c1"] = zero_residual(c1_el.subs(S.mu21, 1 / (1 + S.mu)))
    cond = canonical(imp.cooling_condition).subs({S.alpha: 1, S.alpha22: 1, S.c2: 0, S.c1: 0})
    out["elastic_cooling_at_gamma1"] = zero_residual(cond.subs({S.theta: S.mu}).subs(S.mu21, 1 / (1 + S.mu)))
    # Mason's ratio (3.23).
    out["Lambda_elastic"] = lambda_elastic()
    # D0[1]: the elastic limit of D[1], in physical units, with μ = m1/m2, σ12 = s12 σ2.
    Dstar0 = _in_nu(son.Dstar_first, nu).xreplace(el)
    D0 = S.n2 * v0**2 * Dstar0 / nu0
    D0 = D0.xreplace({S.mu: S.m1 / S.m2, S.s12: S.sigma12 / S.sigma2})
    out["D01_physical"] = sp.factor(D0.xreplace({S.sigma12: S.s12 * S.sigma2}))
    sigma12 = S.s12 * S.sigma2
    # Chapman & Cowling, rigid elastic spheres, first approximation: n [D12]_1 =
    # (3/(8 σ12²)) (kT (m1+m2)/(2π m1 m2))^{1/2}; D of (3.12) is n2 [D12] in the tracer limit.
    out["chapman_cowling"] = sp.Rational(3, 8) / sigma12**2 * sp.sqrt(S.T * (S.m1 + S.m2) / (2 * sp.pi * S.m1 * S.m2))
    # (3.28c): D/D0[1] per unit D*, with D = n2 v0² D*/ν0 (3.26) and D0[1] derived; at the
    # same T, with μ = m1/m2 eliminated for μ21.
    ratio = (S.n2 * v0**2 / nu0) / out["D01_physical"]
    ratio = ratio.xreplace({S.m1: S.mu * S.m2})
    out["D_over_D01_factor"] = sp.cancel(ratio.xreplace({S.mu: (1 - S.mu21) / S.mu21}))
    # Self-diffusion: μ = ω = 1 and α12 = α22 = α.  γ = 1 (θ = 1) with c1 = c2(α) solves
    # both HCS conditions.
    self_pt = {S.theta: 1, S.mu21: sp.Rational(1, 2), S.s12: 1, S.alpha22: S.alpha}
    c2a = gas.c2.subs(S.alpha22, S.alpha)
    c1_self = canonical(imp.c1).xreplace(self_pt).subs(S.c2, c2a)
    out["self_c1_minus_c2"] = zero_residual(c1_self - c2a)
    out["self_cooling_at_gamma1"] = zero_residual(
        canonical(imp.cooling_condition).xreplace(self_pt).subs({S.c1: c2a, S.c2: c2a}))
    return out

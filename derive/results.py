"""The derived quantities in canonical variables, for the paper check, the limits and codegen.

Canonical variables are the paper's: θ, μ21 (with μ12 = 1 − μ21), α12, α22, c1, c2 and
σ12/σ2; γ = μ/θ = μ12/(μ21 θ).  The dilute gas has χ12 = 1.
"""
from functools import lru_cache

import sympy as sp

from . import symbols as S
from .diffusion import sonine_system, zeta_star, NU_SYMBOLS
from .gas_hcs import gas_hcs
from .impurity_hcs import impurity_hcs

GAMMA_OF_THETA = S.mu12 / (S.mu21 * S.theta)


def canonical(expr, dilute=True):
    """Substitute a = μ21(1+α12), γ = μ12/(μ21θ), μ12 = 1 − μ21, β = μ12 − μ21θ (χ12 = 1)."""
    expr = sp.sympify(expr)
    sub = {S.a: S.mu21 * (1 + S.alpha), S.gamma: GAMMA_OF_THETA}
    if dilute:
        sub[S.chi12] = 1
        sub[S.chi22] = 1
    expr = expr.xreplace(sub)
    return expr.xreplace({S.mu12: 1 - S.mu21})


@lru_cache(maxsize=None)
def derived():
    """Every derived closed form, keyed by the paper's equation label and piece name."""
    gas = gas_hcs()
    imp = impurity_hcs()
    son = sonine_system()
    out = {
        ("zeta_star", "2.15bis"): gas.zeta_star,
        ("c2", "2.15"): gas.c2,
        ("lambda10", "c2"): imp.lam[0],
        ("lambda11", "c3"): imp.lam[1],
        ("lambda12", "c4"): imp.lam[2],
        ("Omega10", "c7"): imp.Omega[0],
        ("Omega11", "c8"): imp.Omega[1],
        ("Omega12", "c9"): imp.Omega[2],
        ("c6 left side", "c6"): imp.c6_lhs,
        ("c1", "c10"): imp.c1,
    }
    for name, sym in zip(("nu_a", "nu_b", "nu_c", "nu_d"), NU_SYMBOLS):
        out[(name, {"nu_a": "b1", "nu_b": "b12", "nu_c": "b2", "nu_d": "b3"}[name])] = son.nu[name]
    return {k: canonical(v) for k, v in out.items()}

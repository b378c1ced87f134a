"""Step 2 — the gas in its homogeneous cooling state: ζ2* and c2(α22), Sec. II A.

The gas–gas moments come from the same engine as the impurity ones, with both particles
distributed by (2.14) and the collision rule of equal masses, a = μ22(1+α22) = (1+α22)/2.
Only terms linear in c2 are kept, as in (2.15) and (2.15bis).
"""
from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from . import symbols as S
from .collision import collision_moment
from .zero_test import zero_residual
from .sonine import vsq, phi2, truncate, divergence_term, solve_linear

A22 = (1 + S.alpha22) / 2


def gas_gas_moment(psi, dim=3):
    """χ22 π^{-d} I[ψ] for J22[f2, f2] (χ22 = 1: dilute): ∫ψ(v) J22 dv = n2² σ2^{d−1} v0^{1+deg ψ}
    × this (per (b7), in d = dim dimensions; ψ a polynomial in the velocity of that dimension)."""
    v, w, _ = S.velocities(dim)
    return S.chi22 * collision_moment(psi, phi2(v), phi2(w), a=A22, v=v, w=w, truncate=([S.c2], 1)) / sp.pi**dim


@dataclass(frozen=True)
class GasHCS:
    zeta_star: sp.Expr         # ζ2/ν0 as a function of α22 and c2, (2.15bis)/(3.21)
    c2: sp.Expr                # c2(α22), (2.15)
    v4_equation: sp.Expr       # the v⁴ moment of (2.13), linear in c2 (= 0)
    v2_identity: sp.Expr       # the v² moment of (2.13) with ζ2 of (2.12bis): must vanish


def gas_hcs(dim=3) -> GasHCS:
    """`_gas_hcs` for d = dim (2 or 3), cached once per dimension however it is called."""
    return _gas_hcs(dim)


@lru_cache(maxsize=None)
def _gas_hcs(dim) -> GasHCS:
    """Derive ζ2* and c2 from the v² and v⁴ moments of (2.13) with (2.12), (2.14).

    (2.12bis): ζ2 = −(1/(3 n2 T)) ∫ m2 v² J22 dv; with m2 v0² = 2T and ν0 = n2 σ2² v0 this is
    ζ2* = −(2/3) π^{-3} I[v²].  The v⁴ moment of (2.13) in reduced units reads
    ζ2* · ∫ v⁴ ½∂·(vΦ2) π^{-3/2} = π^{-3} I[v⁴];  keeping it linear in c2 gives c2.
    In d = dim dimensions the same with (d/2) n2 T = ∫(m2/2)v² f2, ν0 = n2 σ2^{d−1} v0:
    ζ2* = −(2/d) π^{-d} I[v²] and the normalization π^{-d/2}.
    """
    W_ = S.velocities(dim)[1]
    x = vsq(S.velocities(dim)[0])
    zeta_star = sp.factor(-sp.Rational(2, dim) * gas_gas_moment(x, dim))
    lhs_v4 = truncate(zeta_star * divergence_term(vsq(W_)**2, phi2(W_), W_) / sp.pi**sp.Rational(dim, 2), [S.c2])
    rhs_v4 = gas_gas_moment(x**2, dim)
    v4_eq = sp.expand(lhs_v4 - rhs_v4)
    c2_expr = sp.factor(solve_linear(v4_eq, S.c2))
    # The v² moment with ζ2 from its definition must hold identically (a consistency check).
    lhs_v2 = zeta_star * divergence_term(vsq(W_), phi2(W_), W_) / sp.pi**sp.Rational(dim, 2)
    v2_id = zero_residual(truncate(lhs_v2, [S.c2]) - gas_gas_moment(x, dim))
    return GasHCS(zeta_star=zeta_star, c2=c2_expr, v4_equation=v4_eq, v2_identity=v2_id)

"""Step 3 — the impurities in the HCS: ζ1 (c1)-(c4), c1 (c6)-(c10), and the condition (c11).

Reduced units: rates in units of n2 σ12² v0 (the paper's λ's and Ω's carry that factor),
velocities in units of v0.  With f1 = n1 π^{-3/2} v0^{-3} Φ1 and f2 = n2 π^{-3/2} v0^{-3} Φ2,
(b7) gives ∫ψ(v)J12 dv = n1 n2 σ12² v0^{1+deg ψ} π^{-3} I[ψ].  Everything is kept linear in
c1 and c2, the paper's order.
"""
from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from . import symbols as S
from .collision import collision_moment
from .gas_hcs import gas_hcs
from .sonine import vsq, phi1, phi2, truncate, divergence_term, solve_linear

LINEAR = [S.c1, S.c2]


def impurity_gas_moment(psi, f1=None, dim=3):
    """χ12 π^{-d} I[ψ] for J12[f1, f2] with (b8), a = μ21(1+α12); linear in c1, c2 (χ12 = 1: dilute)."""
    v, w, _ = S.velocities(dim)
    f1 = phi1(v) if f1 is None else f1
    return S.chi12 * collision_moment(psi, f1, phi2(w), a=S.a, v=v, w=w, truncate=(LINEAR, 1)) / sp.pi**dim


def split_linear(expr):
    """expr = e0 + e1 c1 + e2 c2 -> (e0, e1, e2)."""
    e = sp.expand(expr)
    return tuple(e.coeff(S.c1, 0).coeff(S.c2, 0) if k == 0 else e.coeff(p, 1)
                 for k, p in enumerate([None, S.c1, S.c2]))


@dataclass(frozen=True)
class ImpurityHCS:
    lam: tuple          # (λ10, λ11, λ12) / (n2 σ12² v0), (c1)-(c4)
    Omega: tuple        # (Ω10, Ω11, Ω12) / (n2 σ12² v0), defined by (c6)
    c6_lhs: sp.Expr     # derived left side of (c6), per n2 σ12² v0
    c1: sp.Expr         # c1 from the linearized v⁴ moment, (c10)
    cooling_condition: sp.Expr   # ζ1* − ζ2*, in units of ν0, whose root fixes γ (c11)


def impurity_hcs(dim=3) -> ImpurityHCS:
    """`_impurity_hcs` for d = dim (2 or 3), cached once per dimension however it is called."""
    return _impurity_hcs(dim)


@lru_cache(maxsize=None)
def _impurity_hcs(dim) -> ImpurityHCS:
    """Derive the impurity HCS from the v² and v⁴ moments of (2.16).

    (2.16.1bis): ζ1 = −(1/(3 n1 T1)) ∫ m1 v² J12 dv; since m1 v0²/T1 = 2θ,
    ζ1/(n2 σ12² v0) = −(2θ/3) π^{-3} I[v²].
    The v⁴ moment of (2.16): ζ1 ∫v⁴ ½∂·(vΦ1) π^{-3/2} = n2σ12²v0 π^{-3} I[v⁴].  The paper's
    (c6) is this equation multiplied by μ12² (its Ω's carry that factor), which is what
    defines the Ω's here; the derived left side is compared with the printed one.
    In d = dim dimensions: ζ1/(n2 σ12^{d−1} v0) = −(2θ/d) π^{-d} I[v²], normalization π^{-d/2},
    and the rates in units of ν0 = n2 σ2^{d−1} v0 carry (σ12/σ2)^{d−1}.
    """
    V_ = S.velocities(dim)[0]
    x = vsq(V_)
    zeta1 = sp.expand(-sp.Rational(2, dim) * S.theta * impurity_gas_moment(x, dim=dim))
    lam = tuple(sp.factor(t) for t in split_linear(zeta1))
    zeta1_sym = S.zeta1
    m4 = divergence_term(x**2, phi1(V_), V_) / sp.pi**sp.Rational(dim, 2)   # ∫v⁴ ½∂·(vΦ1) π^{-d/2}
    c6_lhs = sp.factor(S.mu12**2 * zeta1_sym * m4)
    rhs = S.mu12**2 * impurity_gas_moment(x**2, dim=dim)
    Omega = tuple(sp.factor(t) for t in split_linear(rhs))
    # Linear order: ζ1 (1 + c1/2) is expanded with ζ1 = λ10 + λ11 c1 + λ12 c2, c1·c2 dropped.
    equation = truncate(c6_lhs.subs(zeta1_sym, zeta1) - rhs, LINEAR)
    c1_expr = solve_linear(equation, S.c1)
    # (c11): ζ1 = ζ2 with c1 inserted (not re-linearized), in units of ν0 = n2 σ2² v0.
    zeta2 = gas_hcs(dim).zeta_star
    cond = S.s12**(dim - 1) * (lam[0] + lam[1] * S.c1 + lam[2] * S.c2) - zeta2
    return ImpurityHCS(lam=lam, Omega=Omega, c6_lhs=c6_lhs, c1=c1_expr, cooling_condition=cond)

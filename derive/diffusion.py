"""Step 4 — the Sonine system for the diffusion coefficient, Sec. III and Appendices A–B.

The integral equation (3.11),  −ζ T∂_T 𝒜 − J12[𝒜, f2] = −(∂f1^{(0)}/∂x1) v,  is projected on
the test functions m1 v and S1(v) of (3.16) with 𝒜 = f_{1,M}[a1 v + a2 S1] (3.14).  The
−ζT∂_T term is produced by differentiating 𝒜 with respect to T at fixed v, with the
T-dependence that dimensional analysis fixes, a1 = a1*/(x1 ν0), a2 = a2*/(x1 T ν0) (a11);
the collision integrals ν_a..ν_d (a3), (a4), (a9), (a10) come from the collision engine.
The entries of (a11) are therefore results of the derivation, not inputs.
"""
from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from . import symbols as S
from .collision import collision_moment
from .moments import velocity_average
from .sonine import V, W, vsq, phi1, phi2

# Physical velocity (not reduced) for the single-velocity projections.
U = S.U
A1, A2 = S.a1_star, S.a2_star                 # a1*, a2* of (a11)
zeta_star = S.zeta_star                       # ζ* = ζ/ν0, (3.21); kept as a symbol here
s12, chi12 = S.s12, S.chi12

# Dimensional bookkeeping: T1 = γT, m1 = μ m2 with μ = θγ (θ = μ/γ).
v0 = sp.sqrt(2 * S.T / S.m2)
nu0 = S.n2 * S.sigma2**2 * v0
M1 = S.theta * S.gamma * S.m2
TT1 = S.gamma * S.T
x1 = S.n1 / S.n2


def collision_frequency(dim=3):
    """ν0 = n2 σ2^{d−1} v0 (the unit of every rate; σ2² for spheres)."""
    return nu0 if dim == 3 else S.n2 * S.sigma2 ** (dim - 1) * v0


def maxwellian(vec):
    """f_{1,M} of (3.15), in physical velocity (d = len(vec) dimensions)."""
    return S.n1 * (M1 / (2 * sp.pi * TT1)) ** sp.Rational(len(vec), 2) * sp.exp(-M1 * vsq(vec) / (2 * TT1))


def sonine_S1(vec):
    """S1(v) = (m1 v²/2 − 5T1/2) v, (3.16); (m1 v²/2 − (d+2)T1/2) v in d = len(vec) dimensions."""
    return (M1 * vsq(vec) / 2 - sp.Rational(len(vec) + 2, 2) * TT1) * vec


BASIS = {"v": lambda vec: vec, "S1": sonine_S1}
TESTS = {"m1v": lambda vec: M1 * vec, "S1": sonine_S1}


def reduced(expr):
    """Express in the reduced variables: the dimensional symbols must cancel."""
    out = sp.factor(sp.powsimp(sp.expand_power_base(sp.sympify(expr), force=True), force=True))
    leftover = out.free_symbols & {S.T, S.m2, S.n1, S.n2, S.sigma2}
    if leftover:
        raise RuntimeError(f"dimensional symbols {leftover} did not cancel in {out}")
    return out


@lru_cache(maxsize=None)
def collision_projection(test, basis, dim=3):
    """∫ ψ_test(v) · J12[f_{1,M} φ_basis, f2] dv, exact, in physical units.

    With v = v0 v*, f_{1,M}(v) = n1 π^{-3/2} v0^{-3} θ^{3/2} e^{-θ v*²} and (b7):
    ∫ψ·J12 dv = χ12 σ12² v0 n1 n2 π^{-3} I[ψ(v0 ·), θ^{3/2} e^{-θv*²} φ(v0 ·), Φ2]
    (in d dimensions π^{-d/2}, v0^{-d}, θ^{d/2}, σ12^{d−1}, π^{-d}).
    """
    V_, W_, _ = S.velocities(dim)
    psi = TESTS[test](v0 * V_)
    f1 = S.theta ** sp.Rational(dim, 2) * sp.exp(-S.theta * vsq(V_)) * BASIS[basis](v0 * V_)
    I = collision_moment(psi, f1, phi2(W_), a=S.a, v=V_, w=W_)
    return chi12 * (s12 * S.sigma2) ** (dim - 1) * v0 * S.n1 * S.n2 * I / sp.pi**dim


def _row_factors(dim):
    """The normalizations of the ν's: −1/(d n1 T1) for the m1 v row, −(2/(d(d+2))) m1/(n1 T1³)
    for the S1 row (∫ f_{1,M} S1·S1 = n1 T1³ d(d+2)/(2 m1))."""
    return -1 / (dim * S.n1 * TT1), -sp.Rational(2, dim * (dim + 2)) * M1 / (S.n1 * TT1**3)


def collision_frequencies(dim=3):
    """ν_a*, ν_b*, ν_c*, ν_d* from their definitions (a3), (a4), (a9), (a10) and the
    reductions below (a11): ν_a* = ν_a/ν0, ν_b* = ν_b/(Tν0), ν_c* = Tν_c/ν0, ν_d* = ν_d/ν0
    (d = dim dimensions: the row factors of `_row_factors`, ν0 = n2 σ2^{d−1} v0)."""
    return _collision_frequencies(dim)


@lru_cache(maxsize=None)
def _collision_frequencies(dim):
    # −(m1/(3n1T1)) ∫ v·J (m1 is in ψ) and −(2/15)(m1/(n1T1³)) ∫ S1·J for d = 3.
    row1, row2 = _row_factors(dim)
    nu0_ = collision_frequency(dim)
    return {
        "nu_a": reduced(row1 * collision_projection("m1v", "v", dim) / nu0_),
        "nu_b": reduced(row1 * collision_projection("m1v", "S1", dim) / (S.T * nu0_)),
        "nu_c": reduced(row2 * collision_projection("S1", "v", dim) * S.T / nu0_),
        "nu_d": reduced(row2 * collision_projection("S1", "S1", dim) / nu0_),
    }


def _time_derivative_projection(test, amplitude, U_=U):
    """∫ ψ_test · (−ζ T ∂_T 𝒜) dv for 𝒜 = f_{1,M} · amplitude, ζ = ζ* ν0 (not differentiated)."""
    A = maxwellian(U_) * amplitude
    dA = sp.Matrix([S.T * sp.diff(comp, S.T) for comp in A])
    integrand = (TESTS[test](U_).T * dA)[0, 0]
    return -zeta_star * collision_frequency(len(U_)) * velocity_average(integrand, U_)


@dataclass(frozen=True)
class SonineSystem:
    matrix: sp.Matrix            # (a11) left side, derived, in the ν symbols + ζ parts
    rhs: sp.Matrix               # (a11) right side, derived
    zeta_parts: sp.Matrix        # matrix − [[ν_a*, ν_b*], [ν_c*, ν_d*]]
    nu: dict                     # derived ν*'s
    D_from_a1: sp.Expr           # D/a1 from (3.13) (physical units): the second equality of (3.17)
    a1_first: sp.Expr            # a1*[1]
    a1_second: sp.Expr           # a1*[2]
    Dstar_first: sp.Expr         # D*[1] of (3.26), in ν symbols
    Dstar_second: sp.Expr        # D*[2]
    Lambda: sp.Expr              # Λ = D[2]/D[1], (3.19), in ν symbols


NU_SYMBOLS = S.NU_SYMBOLS


def sonine_system(dim=3) -> SonineSystem:
    """Project (3.11) on m1 v and S1 (Appendix A) and solve the 2×2 system (a11); in d = dim
    dimensions (ν0 = n2 σ2^{d−1} v0, D = −(1/d)∫v·𝒜, D* = ν0 D/(n2 v0²) as in (3.26))."""
    return _sonine_system(dim)


@lru_cache(maxsize=None)
def _sonine_system(dim) -> SonineSystem:
    U = S.velocities(dim)[2]
    nu0 = collision_frequency(dim)
    a1 = A1 / (x1 * nu0)
    a2 = A2 / (x1 * S.T * nu0)
    amplitude = a1 * U + a2 * sonine_S1(U)
    nu = collision_frequencies(dim)
    row1, row2 = _row_factors(dim)
    norms = {"m1v": -x1 * row1, "S1": -x1 * S.T * row2}
    nu_sym = dict(zip(["nu_a", "nu_b", "nu_c", "nu_d"], NU_SYMBOLS))
    names = {("m1v", "v"): "nu_a", ("m1v", "S1"): "nu_b", ("S1", "v"): "nu_c", ("S1", "S1"): "nu_d"}
    # ∂f1^(0)/∂x1 = f1^(0)/x1 with f1^(0) = n1 π^{-3/2} v0^{-3} Φ1(v/v0), n1 = x1 n2 (2.17).
    df1_dx1 = S.n2 * sp.pi ** sp.Rational(-dim, 2) * v0 ** -dim * phi1(U / v0)
    rows, rhs, zeta_rows = [], [], []
    for test in ("m1v", "S1"):
        time_part = reduced(norms[test] * _time_derivative_projection(test, amplitude, U))
        # Collision part: −Σ_k a_k ∫ψ·J[f_M φ_k]; by the definitions of the ν's this is
        # a_k × ν_k × (its scale), written with the ν symbols so the structure stays visible.
        row = []
        zrow = []
        for k, (basis, amp) in enumerate((("v", a1), ("S1", a2))):
            coef_time = sp.diff(time_part, (A1, A2)[k])
            name = names[(test, basis)]
            # norm × (−∫ψ·J) × a_k, with −∫ψ·J = ν_k × scale / (row factor of its definition)
            coll = reduced(norms[test] * (-collision_projection(test, basis, dim)) * sp.diff(amp, (A1, A2)[k]))
            assert sp.cancel(coll / nu[name]) == 1, name   # the ν's as defined in (a3)-(a10)
            row.append(nu_sym[name] + coef_time)
            zrow.append(coef_time)
        rows.append(row)
        zeta_rows.append(zrow)
        rhs.append(reduced(norms[test] * -velocity_average((TESTS[test](U).T * U)[0, 0] * df1_dx1, U)))
    Mx = sp.Matrix(rows)
    b = sp.Matrix(rhs)
    # D = −(1/3) ∫ v·𝒜 dv (3.13), and D* = ν0 D/(n2 v0²) (3.26) (1/d in d dimensions).
    D = -velocity_average((U.T * (maxwellian(U) * amplitude))[0, 0], U) / dim
    Dstar_of_a = reduced(nu0 * D / (S.n2 * v0**2))
    a1_first = sp.cancel(b[0] / Mx[0, 0])
    a1_second = sp.cancel((b[0] * Mx[1, 1] - Mx[0, 1] * b[1]) / Mx.det())
    Dstar_first = sp.cancel(Dstar_of_a.subs({A1: a1_first, A2: 0}))
    Dstar_second = sp.cancel(Dstar_of_a.subs({A1: a1_second}))
    return SonineSystem(matrix=Mx, rhs=b, zeta_parts=sp.Matrix(zeta_rows), nu=nu,
                        D_from_a1=sp.cancel(D.subs(A2, 0) / a1),
                        a1_first=a1_first, a1_second=a1_second,
                        Dstar_first=Dstar_first, Dstar_second=Dstar_second,
                        Lambda=sp.cancel(Dstar_second / Dstar_first))

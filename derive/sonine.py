"""The Sonine forms of the distributions, in reduced velocities v* = v/v0, v0 = sqrt(2T/m2).

Normalization: f_i = n_i π^{-3/2} v0^{-3} Φ_i(v*).  The paper's (2.12) and (2.17) print
v0^{-3/2}; a three-dimensional density needs v0^{-3} (∫d³v f_i = n_i), which is what is
used here (checked in `normalization_checks`).
"""
from functools import lru_cache

import math

import sympy as sp
from sympy.polys.domains import QQ

from . import symbols as S
from .zero_test import zero_residual
from .gaussian import GaussianPolynomial, gaussian_form
from .moments import velocity_average

V, W = S.V, S.W


def vsq(vec):
    return (vec.T * vec)[0, 0]


def sonine_coefficients(k, order=QQ(3, 2)):
    """Coefficients c_l of the Sonine (generalized Laguerre) polynomial L_k^{(order)}(x) = Σ_l c_l x^l,
    exact rationals: L_k^{(α)}(x) = Σ_l (−1)^l binom(k+α, k−l) x^l / l!.  The one definition
    every derivation step uses (the forms (2.14), (2.18), (3.14) and their higher orders)."""
    out = []
    for l in range(k + 1):
        num = QQ(1)
        for m in range(k - l):          # binom(k+α, k−l) = Π_{m<k−l} (α + l + 1 + m)/(m+1)
            num *= (order + l + 1 + m) / QQ(m + 1)
        out.append((-1) ** l * num / QQ(math.factorial(l)))
    return out


@lru_cache(maxsize=None)
def integer_sonine(k, order=QQ(3, 2)):
    """(d_k, d_k × coefficients of L_k^{(order)}): d_k = 2^k k! clears every denominator of the
    half-integer orders used here, so the fast engines expand over ZZ."""
    d = 2**k * math.factorial(k)
    cs = [c * d for c in sonine_coefficients(k, order)]
    assert all(c.denominator == 1 for c in cs)
    return d, [int(c.numerator) for c in cs]


def horner(coeffs, arg):
    """Σ_l c_l arg^l by Horner's rule, in whatever ring arg lives in."""
    out = 0
    for c in reversed(coeffs):
        out = out * arg + c
    return out


def poly_mul(p, q):
    """Product of two polynomials given as coefficient lists (lowest power first)."""
    out = [0 * p[0]] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] += a * b
    return out


def sonine_poly(k, x, order=sp.Rational(3, 2)):
    """L_k^{(order)}(x) as a SymPy polynomial expression in x."""
    q = QQ(int(sp.Rational(order).p), int(sp.Rational(order).q))
    return sp.Add(*[sp.Rational(int(c.numerator), int(c.denominator)) * x**l
                    for l, c in enumerate(sonine_coefficients(k, q))])


def phi2(vec=W, c2=S.c2):
    """Gas distribution in the first Sonine approximation, (2.14); in d = len(vec) dimensions
    c2/4 (x² − (d+2)x + d(d+2)/4) = (c2/2) L_2^{(d/2−1)}(x), normalized by π^{-d/2} v0^{-d}."""
    x = vsq(vec)
    d = len(vec)
    return (1 + c2 / 4 * (x**2 - (d + 2) * x + sp.Rational(d * (d + 2), 4))) * sp.exp(-x)


def phi1(vec=V, theta=S.theta, c1=S.c1):
    """Impurity distribution in the first Sonine approximation, (2.18) (d = len(vec))."""
    x = vsq(vec)
    d = len(vec)
    return theta**sp.Rational(d, 2) * (
        1 + c1 / 4 * (theta**2 * x**2 - (d + 2) * theta * x + sp.Rational(d * (d + 2), 4))) * sp.exp(-theta * x)


def maxwellian1(vec=V, theta=S.theta):
    """Reduced impurity Maxwellian at T1, (3.15): f_{1,M} = n1 π^{-d/2} v0^{-d} θ^{d/2} e^{-θv*²}."""
    return theta**sp.Rational(len(vec), 2) * sp.exp(-theta * vsq(vec))


def density(phi_expr, vec):
    """∫ d^d v* π^{-d/2} Φ(v*): must be 1 for a distribution normalized to n_i."""
    return sp.cancel(velocity_average(phi_expr, vec) / sp.pi**sp.Rational(len(vec), 2))


@lru_cache(maxsize=None)
def normalization_checks():
    """Moments of (2.14) and (2.18) that fix their meaning: density, temperature, c_i.

    Returns a dict of expressions that must vanish, keyed by what they check.
    """
    x1 = vsq(V)
    x2 = vsq(W)
    p32 = sp.pi ** sp.Rational(3, 2)
    return {
        "n2 (2.12)": density(phi2(), W) - 1,
        "n1 (2.17)": density(phi1(), V) - 1,
        # (2.6): (3/2) n2 T = ∫ (m2/2) v² f2  ->  ⟨v*²⟩ = 3/2 since m2 v0²/2 = T.
        "T (2.6)": zero_residual(velocity_average(x2 * phi2(), W) / p32 - sp.Rational(3, 2)),
        # (2.6) for the impurity: m1 v0²/(2T1) = θ, so ⟨v*²⟩ = 3/(2θ).
        "T1 (2.6)": zero_residual(velocity_average(x1 * phi1(), V) / p32 - sp.Rational(3, 2) / S.theta),
        # (c5): c1 = (8/15)(m1²/(4 n1 T1²) ∫ v⁴ f1 − 15/4), m1² v0⁴/(4T1²) = θ².
        "c1 (c5)": zero_residual(sp.Rational(8, 15) * (S.theta**2 * velocity_average(x1**2 * phi1(), V) / p32
                                                     - sp.Rational(15, 4)) - S.c1),
        # The same definition for the gas (a2 = c2/2 in the usual normalization).
        "c2 (2.14)": zero_residual(sp.Rational(8, 15) * (velocity_average(x2**2 * phi2(), W) / p32
                                                       - sp.Rational(15, 4)) - S.c2),
    }


def truncate(expr, params, degree=1):
    """Keep the terms of total degree ≤ `degree` in `params` (the paper's linear order)."""
    poly = sp.Poly(sp.expand(expr), *params)
    out = sp.Integer(0)
    for monom, coeff in poly.terms():
        if sum(monom) <= degree:
            term = coeff
            for p, k in zip(params, monom):
                term *= p**k
            out += term
    return out


def divergence_term(psi, phi_expr, vec):
    """∫ d^d v ψ(v) (1/2) ∂_v·(v Φ(v)): the −ζT∂T side of (2.13) and (2.16), per unit ζ."""
    form = gaussian_form(phi_expr, vec)
    P, beta = form.poly, form.width
    d = len(vec)
    # ∂·(v P e^{-βv²}) = e^{-βv²} [dP + v·∇P − 2β v² P]
    div = d * P + sum(vec[i] * sp.diff(P, vec[i]) for i in range(d)) - 2 * beta * vsq(vec) * P
    return velocity_average(GaussianPolynomial(sp.expand(psi * div / 2), beta, vec), vec)


def solve_linear(equation, unknown):
    """Root of an equation linear in `unknown` (raises if it is not), without `solve`'s
    simplification passes: unknown = −e(0)/e'(0)."""
    slope = sp.diff(equation, unknown)
    if sp.cancel(sp.diff(slope, unknown)) != 0:
        raise ValueError(f"equation is not linear in {unknown}")
    e0 = equation.subs(unknown, 0)
    s0 = slope.subs(unknown, 0)
    return sp.cancel(-e0 / s0)

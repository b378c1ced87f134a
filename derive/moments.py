"""The moment table: every Gaussian and Γ-function moment of the derivation, in one place.

Every integral of the derivation ends here, as products of
    ∫_{-∞}^{∞} t^n e^{-βt²} dt = Γ((n+1)/2) β^{-(n+1)/2}   (n even, 0 for n odd)
    ∫_0^{∞}   t^n e^{-βt²} dt = Γ((n+1)/2) β^{-(n+1)/2} / 2,
    ⟨x^n⟩_s = ∫_0^∞ x^{n+s} e^{-x} dx / Γ(s+1) = Γ(n+s+1)/Γ(s+1)   (the Sonine weights),
which is how the Gaussian integrals of the Sonine forms (2.14), (2.18), (3.15) are done by
structure rather than by asking `integrate` to discover them.  The exact values are kept in
QQ (SymPy's rational domain, what the polynomial rings of the engines use) with the factor
√π counted apart; `line_moment`, `half_line_moment` and `velocity_average` give SymPy
expressions.  Users: the general engine (collision.py), the axial reduction (axial.py) of the
Sonine systems (galerkin.py) and the HCS hierarchy (hcs_sonine.py), the free-gas kernel
(freegas.py) and the single-velocity averages below.
"""
from functools import lru_cache
import math

import sympy as sp
from sympy.polys.domains import QQ

from .gaussian import gaussian_form


@lru_cache(maxsize=None)
def gamma_half(n):
    """Γ((n+1)/2) for an integer n ≥ 0, as (r, has_root_pi): Γ((n+1)/2) = r · √π^has_root_pi,
    r in QQ."""
    if n % 2 == 1:
        return QQ(math.factorial((n - 1) // 2)), False
    k = n // 2        # Γ(k + 1/2) = (2k−1)!! 2^{-k} √π
    return QQ(math.prod(range(1, 2 * k, 2)), 2**k), True


@lru_cache(maxsize=None)
def gamma_ratio(n, s):
    """Γ(n + s + 1)/Γ(s + 1) in QQ for an integer n ≥ 0 and a rational s ≥ 0: the moment ⟨x^n⟩
    of the weight x^s e^{-x}/Γ(s+1) (s = 3/2: the velocity Sonine basis (3.14), s = 1/2: the
    speed distribution, s = 0: a two-dimensional transverse Gaussian, n!)."""
    s = QQ(s)
    return math.prod((s + 1 + l for l in range(n)), start=QQ(1))


def weight_average(coeffs, s):
    """⟨Σ_l c_l x^l⟩ over the weight x^s e^{-x}/Γ(s+1) (coefficients lowest power first)."""
    return sum((c * gamma_ratio(l, s) for l, c in enumerate(coeffs)), QQ(0))


def sphere_area(d):
    """|S^{d−1}| = 2π^{d/2}/Γ(d/2), the area of the unit sphere of ℝ^d (4π for d = 3, 2π for d = 2):
    the ∫dσ̂ of (b7) once rotational invariance has made the integrand independent of σ̂."""
    if d == 3:
        return 4 * sp.pi
    return 2 * sp.pi ** sp.Rational(d, 2) / sp.gamma(sp.Rational(d, 2))


def flux_integral(n, d):
    """∫dσ̂ Θ(σ̂·ĝ)(σ̂·ĝ)^n over the unit sphere S^{d−1}, exactly:
    π^{(d−1)/2} Γ((n+1)/2)/Γ((n+d)/2) (with |g|^n it is the σ̂ integral of (b7) for a flux
    factor (σ̂·g)^n; d = 3, n = 1: π; d = 2, n = 1: 2)."""
    return sp.pi ** sp.Rational(d - 1, 2) * sp.gamma(sp.Rational(n + 1, 2)) / sp.gamma(sp.Rational(n + d, 2))


def _rational(q):
    return sp.Rational(int(q.numerator), int(q.denominator))


def line_moment(n, beta=1):
    """∫_{-∞}^{∞} t^n e^{-β t²} dt."""
    if n % 2:
        return sp.Integer(0)
    r, _ = gamma_half(n)
    return _rational(r) * sp.sqrt(sp.pi) * beta ** sp.Rational(-(n + 1), 2)


def half_line_moment(n):
    """∫_0^∞ t^n e^{-t²} dt = Γ((n+1)/2)/2, as a SymPy number."""
    r, root = gamma_half(n)
    return _rational(r) * sp.sqrt(sp.pi) ** int(root) / 2


def velocity_average(expr, vec):
    """∫ d^d v expr for expr = (polynomial in vec) × exp(−β v²), exactly (d = len(vec)).

    Used for the single-velocity moments: normalizations, the v⁴ moment of the HCS
    equations (2.13), (2.16), the projections of the −ζT∂T term of (3.11) and its
    right-hand side.
    """
    form = gaussian_form(expr, vec)   # accepts an already split GaussianPolynomial too
    if form.is_vector:
        raise ValueError("velocity_average takes a scalar integrand; contract vector indices first")
    poly = sp.Poly(sp.expand(form.poly), *vec)
    total = sp.Integer(0)
    for monom, coeff in poly.terms():
        if any(k % 2 for k in monom):
            continue
        term = coeff
        for k in monom:
            term *= line_moment(k, form.width)
        total += term
    return total

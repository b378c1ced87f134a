"""Gaussian moment tables: one-dimensional moments and single-velocity averages.

Every integral of the derivation ends here, as products of
    ∫_{-∞}^{∞} t^n e^{-βt²} dt = Γ((n+1)/2) β^{-(n+1)/2}   (n even, 0 for n odd)
    ∫_0^{∞}   t^n e^{-βt²} dt = Γ((n+1)/2) β^{-(n+1)/2} / 2,
which is how the Gaussian integrals of the Sonine forms (2.14), (2.18), (3.15) are done by
structure rather than by asking `integrate` to discover them.
"""
import sympy as sp

from .gaussian import gaussian_form


def gamma_half(n):
    """Γ((n+1)/2) for an integer n ≥ 0, as (rational part, whether a factor √π is present)."""
    if n % 2 == 1:
        return sp.factorial((n - 1) // 2), False
    k = n // 2        # Γ(k + 1/2) = (2k−1)!! 2^{-k} √π
    return (sp.factorial2(2 * k - 1) if k else sp.Integer(1)) / sp.Integer(2) ** k, True


def line_moment(n, beta=1):
    """∫_{-∞}^{∞} t^n e^{-β t²} dt."""
    if n % 2:
        return sp.Integer(0)
    r, _ = gamma_half(n)
    return r * sp.sqrt(sp.pi) * beta ** sp.Rational(-(n + 1), 2)


def velocity_average(expr, vec):
    """∫ d³v expr for expr = (polynomial in vec) × exp(−β v²), exactly.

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

"""Distributions of the form polynomial × Gaussian, split and validated.

Every distribution the derivation integrates (Maxwellians with Sonine polynomials, (2.14),
(2.18), (3.15)) is one Gaussian exp(−β v²) times a polynomial in the velocity; `gaussian_form`
splits it into the two, or refuses with `UnsupportedIntegrand` what the exact engines
(collision.py, moments.py) cannot integrate.  Both engines use this one validation.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


class UnsupportedIntegrand(ValueError):
    """The moment asked for is outside what the engine evaluates exactly."""


@dataclass(frozen=True)
class GaussianPolynomial:
    """Φ(v) = poly(v) · exp(−width · v²); poly is a scalar or a d-vector (sympy Matrix)."""

    poly: sp.Expr | sp.Matrix
    width: sp.Expr
    vec: sp.Matrix

    @property
    def is_vector(self) -> bool:
        return isinstance(self.poly, sp.MatrixBase)


def components(expr, dim=3):
    """The components of a scalar or a d-vector (d = `dim`, the dimension of the velocities)."""
    if isinstance(expr, sp.MatrixBase):
        if expr.shape not in ((dim, 1), (1, dim)):
            raise UnsupportedIntegrand(f"vector quantities must be {dim}-vectors, got shape {expr.shape}")
        return list(expr)
    return [sp.sympify(expr)]


def exact_form(expr, what):
    """Column-vector or scalar SymPy form of expr, refusing floating-point coefficients
    (the engine's results are exact; a Float would make them, and the invariance test, inexact)."""
    if isinstance(expr, sp.MatrixBase):
        expr = sp.Matrix(list(expr)) if expr.shape[0] == 1 else expr
        comps = list(expr)
    else:
        expr = sp.sympify(expr)
        comps = [expr]
    if any(c.atoms(sp.Float) for c in comps):
        raise UnsupportedIntegrand(f"{what} has floating-point coefficients; use exact numbers (sympy.Rational)")
    return expr


def check_polynomial(expr, vec, what):
    for comp in components(expr, len(vec)):
        if comp.has(sp.exp) or not comp.is_polynomial(*vec):
            raise UnsupportedIntegrand(
                f"{what} must be a polynomial in the velocity components {tuple(vec)}; got {comp}")


def _merge_exponentials(comp, vec):
    """Bring comp to a form with one exp per term: a product P·exp(·) is kept as it is, a
    sum that `expand` split into exp(-v_x²)exp(-v_y²)... is merged term by term."""
    if comp.is_Mul and sum(1 for f in comp.args if isinstance(f, sp.exp) and f.has(*vec)) == 1:
        return comp
    return sp.powsimp(sp.expand(comp), combine="exp")


def _velocity_exponentials(comps, vec):
    out = set()
    for comp in comps:
        out |= {e for e in comp.atoms(sp.exp) if e.has(*vec)}
    return out


def gaussian_form(expr, vec) -> GaussianPolynomial:
    """Split a distribution Φ(v) = P(v)·exp(−β v²) into P and β, or raise UnsupportedIntegrand.

    `expr` is a scalar expression or a d-vector Matrix (d = len(vec)) whose components share
    one Gaussian.
    """
    if isinstance(expr, GaussianPolynomial):
        return expr
    comps = components(expr, len(vec))
    if len(_velocity_exponentials(comps, vec)) == 1:
        # Usually the Gaussian is already one factor of every term (sums of P·exp and their
        # derivatives): split it off as it stands, without `expand` breaking it into
        # exp(−βv_x²)exp(−βv_y²)... for `powsimp` to merge again — the polynomial that comes
        # out is the same expanded expression either way.
        try:
            return _split(comps, vec, expr)
        except UnsupportedIntegrand:
            pass
    return _split([_merge_exponentials(c, vec) for c in comps], vec, expr)


def _split(comps, vec, expr):
    gaussians = _velocity_exponentials(comps, vec)
    if len(gaussians) != 1:
        raise UnsupportedIntegrand(
            "a distribution must be one Gaussian exp(-β v²) times a polynomial in v; "
            f"found {len(gaussians)} velocity-dependent exponentials in {expr}")
    (gauss,) = gaussians
    q = sum(c**2 for c in vec)
    width = sp.cancel(-gauss.args[0] / q)
    if width.has(*vec) or width.is_positive is False:
        raise UnsupportedIntegrand(f"exponent {gauss.args[0]} is not of the form -β v² with β > 0")
    G = sp.Dummy("G")
    polys = []
    for comp in comps:
        marked = sp.expand(comp.xreplace({gauss: G}))
        p = sp.expand(marked / G)
        if p.has(G) or (p.has(*vec) and (p.has(sp.exp) or not p.is_polynomial(*vec))):
            raise UnsupportedIntegrand(
                f"{comp} is not the Gaussian {gauss} times a polynomial in the velocity")
        polys.append(p)
    poly = sp.Matrix(polys) if isinstance(expr, sp.MatrixBase) else polys[0]
    return GaussianPolynomial(poly, width, vec)

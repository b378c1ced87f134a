"""Canonical variables for the paper check, the limits and codegen; a row of the paper check.

Canonical variables are the paper's: θ, μ21 (with μ12 = 1 − μ21), α12, α22, c1, c2 and
σ12/σ2; γ = μ/θ = μ12/(μ21 θ).  The dilute gas has χ12 = 1.
"""
from dataclasses import dataclass

import sympy as sp

from . import symbols as S


@dataclass
class Entry:
    """One row of the paper check (check.py, slips.py): a derived form against its print."""
    quantity: str
    equation: str
    status: str          # "agrees" | "differs"
    detail: str

    def as_dict(self):
        return {"quantity": self.quantity, "equation": self.equation,
                "status": self.status, "detail": self.detail}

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

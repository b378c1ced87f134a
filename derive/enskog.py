"""The Enskog pair correlations at contact, (5.1)-(5.2): inputs of the model, not derived.

Sec. V extends the dilute theory to moderate densities by multiplying J22 by χ22 and J12 by
χ12 (the Enskog approximation); the paper takes both from the extended Carnahan–Starling
equation of state for a mixture (its (5.1), (5.2)), which the Boltzmann equation does not
determine.  They are typed in here, once, and emitted as the kernels chi22 and chi12.
"""
import sympy as sp

from . import symbols as S


def chi22():
    """χ22(φ) = (1 − φ/2)/(1 − φ)³, (5.1)."""
    return (1 - S.phi / 2) / (1 - S.phi) ** 3


def chi12():
    """χ12(φ, ω) of (5.2) with σ1/σ12 = 2ω/(1+ω)."""
    r = 2 * S.omega / (1 + S.omega)
    return (1 / (1 - S.phi) + sp.Rational(3, 2) * S.phi / (1 - S.phi) ** 2 * r
            + sp.Rational(1, 2) * S.phi**2 / (1 - S.phi) ** 3 * r**2)

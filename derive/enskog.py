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


# Hard disks (d = 2), φ the area fraction n π σ²/4.  Gas: Henderson's χ22 = (1 − 7φ/16)/(1 − φ)²
# (D. Henderson, Mol. Phys. 30, 971 (1975)).  Mixtures: Jenkins & Mancini's form (Phys. Fluids 30,
# 3580 (1987)), χ_ij = 1/(1 − φ) + (9/16) φ/(1 − φ)² σ_i σ_j M1/(σ_ij M2), M_l = Σ_s x_s σ_s^l,
# whose tracer limit x1 → 0 (M1/M2 = 1/σ2) is χ12 = 1/(1 − φ) + (9/16) φ/(1 − φ)² σ1/σ12; at
# ω = 1 it is Henderson's χ22.  Used in Garzó & Vega Reyes (2009) for the disk DSMC.

def chi22_disks():
    """χ22(φ) = (1 − 7φ/16)/(1 − φ)² for hard disks (Henderson), φ the area fraction."""
    return (1 - sp.Rational(7, 16) * S.phi) / (1 - S.phi) ** 2


def chi12_disks():
    """χ12(φ, ω) for a tracer disk: the x1 → 0 limit of Jenkins & Mancini's mixture form,
    σ1/σ12 = 2ω/(1+ω)."""
    r = 2 * S.omega / (1 + S.omega)
    return 1 / (1 - S.phi) + sp.Rational(9, 16) * S.phi / (1 - S.phi) ** 2 * r


CHI = {3: (chi22, chi12), 2: (chi22_disks, chi12_disks)}

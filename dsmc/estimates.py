"""Run-sizing estimates: Maxwellian-level numbers that set how long a run relaxes and measures.

Nothing here is compared with a measurement or printed as theory (those numbers come from the
runtime package, `dsmc.theory`).  They only choose schedules and starting states, so
Maxwellian accuracy (a few %) is all they need: f1, f2 taken Maxwellian (c1 = c2 = 0), the
Enskog factors χ12, χ22 of (5.1)-(5.2) from the emitted kernels.
"""
from __future__ import annotations

import math

from tracerdiff import kernels

chi12, chi22 = kernels.chi12, kernels.chi22

__all__ = ["DILUTE_COLLISION_RATE", "collision_rate_gas", "zeta_star_maxwellian", "gamma_maxwellian",
           "nu_a_star", "relaxation_times"]

#: Collisions per gas particle per unit τ for a dilute Maxwellian gas, π⟨|c − c'|⟩ = 2√(2π)
#: (the HCS value differs by O(a2/16) < 0.5 %; runs count the real collisions).
DILUTE_COLLISION_RATE = 2.0 * math.sqrt(2.0 * math.pi)


def collision_rate_gas(phi: float = 0.0) -> float:
    """Collisions per gas particle per unit τ, χ22 · 2√(2π) (Maxwellian)."""
    return chi22(phi) * DILUTE_COLLISION_RATE


def zeta_star_maxwellian(alpha22: float, phi: float = 0.0) -> float:
    """ζ* = ζ/ν0 of (3.21) with c2 = 0, times χ22: (1 − α22²)/3 per collision per particle."""
    return collision_rate_gas(phi) * (1.0 - alpha22 ** 2) / 3.0


def _lambda10_star(gamma: float, mu: float, omega: float, alpha12: float, phi: float) -> float:
    """ζ1/ν0 with Maxwellian f1, f2: λ10 of (c2) in units ν0 = n2σ2²v0, times χ12."""
    s2 = (0.5 * (1.0 + omega)) ** 2
    mu21 = 1.0 / (1.0 + mu)
    th = mu / gamma
    return chi12(phi, omega) * (8.0 / 3.0) * math.sqrt(math.pi) * s2 * mu21 * math.sqrt((1 + th) / th) * (
        1 + alpha12) * (1 - 0.5 * mu21 * (1 + alpha12) * (1 + th))


def gamma_maxwellian(alpha12: float, mu: float, omega: float, alpha22: float, phi: float = 0.0) -> float:
    """γ = T1/T from ζ1 = ζ2 with Maxwellian f1, f2 ((c11) with c1 = c2 = 0): a starting value.

    λ10 grows monotonically with γ, so bisection in ln γ finds the root.
    """
    z2 = zeta_star_maxwellian(alpha22, phi)
    lo, hi = -12.0, 12.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if _lambda10_star(math.exp(mid), mu, omega, alpha12, phi) > z2:
            hi = mid
        else:
            lo = mid
    return math.exp(0.5 * (lo + hi))


def nu_a_star(gamma: float, mu: float, omega: float, alpha12: float, phi: float = 0.0) -> float:
    """ν_a* of (b1) without its c2 term, times χ12: the impurity momentum relaxation rate."""
    s2 = (0.5 * (1.0 + omega)) ** 2
    mu21 = 1.0 / (1.0 + mu)
    th = mu / gamma
    return chi12(phi, omega) * (4.0 / 3.0) * math.sqrt(math.pi) * mu21 * s2 * (1 + alpha12) * math.sqrt((1 + th) / th)


def relaxation_times(alpha12: float, mu: float, omega: float, alpha22: float, phi: float = 0.0) -> dict:
    """Impurity relaxation times in units of τ (Maxwellian level), used to size runs.

    tau_v: decay time of the scaled velocity autocorrelation, 1/(ν_a* − ζ*/2) — the
        ζ*/2 is the scaled-variable "heating" dc/dτ = (ζ*/2) c between collisions.
        Grows ∝ μ for heavy impurities, shrinks ∝ √μ for light ones.
    tau_E: decay time of a perturbation of ln γ: 1/(dζ1*/d ln γ) from (2.16.1).  ∝ μ for
        heavy impurities, but ∝ 1/√μ for light ones (little energy per collision), so light
        impurities need a relaxation stage long compared with their velocity decorrelation.
    """
    gam = gamma_maxwellian(alpha12, mu, omega, alpha22, phi)
    z = zeta_star_maxwellian(alpha22, phi)
    nua = nu_a_star(gam, mu, omega, alpha12, phi)
    h = 1e-4
    kappa = (_lambda10_star(gam * math.exp(h), mu, omega, alpha12, phi)
             - _lambda10_star(gam * math.exp(-h), mu, omega, alpha12, phi)) / (2 * h)
    return {"gamma": gam, "nu_a": nua, "zeta": z,
            "tau_v": 1.0 / max(nua - 0.5 * z, 1e-12), "tau_E": 1.0 / max(kappa, 1e-12)}

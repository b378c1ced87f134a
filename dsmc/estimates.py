"""Run-sizing estimates: Maxwellian-level numbers that set how long a run relaxes and measures.

Nothing here is compared with a measurement or printed as theory (those numbers come from the
runtime package, `dsmc.theory`).  They only choose schedules and starting states, so
Maxwellian accuracy (a few %) is all they need: f1, f2 taken Maxwellian (c1 = c2 = 0).  Every
formula is the runtime's (tracerdiff/solvers/maxwellian.py: γ of the Gaussian HCS, ζ*, the
collision rates) or an emitted kernel (ν_a* of (b1), λ10 of (c2), the Enskog factors χ12, χ22
of (5.1)-(5.2)); this module only evaluates them at one point.

Dimension d (dim = 3 spheres, 2 disks), with ν0 = n2 σ2^{d−1} v0: the runtime's definitions and
the emitted kernels of each dimension (generated/_kernels_2d.py for disks).  Disks are dilute
only here (phi = 0): the engine's Enskog factors are those of spheres.
"""
from __future__ import annotations

import math

from tracerdiff.solvers.maxwellian import collision_rate, gamma_gaussian, zeta_star_gaussian
from tracerdiff.validate import collision_scale, kernels_of, size_ratio

__all__ = ["DILUTE_COLLISION_RATE", "sphere_flux", "chi12", "chi22", "collision_rate_gas", "collision_rate_impurity", "zeta_star_maxwellian",
           "gamma_maxwellian", "nu_a_star", "relaxation_times"]

#: Collisions per gas particle per unit τ for a dilute Maxwellian gas, π⟨|c − c'|⟩ = 2√(2π)
#: (the HCS value differs by O(a2/16) < 0.5 %; runs count the real collisions).
DILUTE_COLLISION_RATE = float(collision_rate(1.0, 1.0))


def _check_dim(dim) -> int:
    if isinstance(dim, bool) or dim not in (2, 3):
        raise ValueError(f"dim must be 2 (disks) or 3 (spheres), got {dim!r}")
    return int(dim)


def sphere_flux(dim: int = 3) -> float:
    """β_d = ∫ dσ̂ Θ(σ̂·ĝ)(σ̂·ĝ) over the unit sphere S^{d−1} = π^{(d−1)/2}/Γ((d+1)/2): π or 2
    (the engine's collision-rate prefactor)."""
    return math.pi if _check_dim(dim) == 3 else 2.0


def _dilute_disks(phi, dim):
    if _check_dim(dim) == 2 and phi != 0.0:
        raise ValueError(f"phi: dim=2 (disks) is dilute only here (phi = 0), got {phi!r}")


def chi22(phi: float, dim: int = 3) -> float:
    """Gas–gas Enskog factor (5.1) (the emitted kernel); disks: dilute only (1)."""
    _dilute_disks(phi, dim)
    return kernels_of(dim).chi22(phi)


def chi12(phi: float, omega: float, dim: int = 3) -> float:
    """Impurity–gas Enskog factor (5.2) (the emitted kernel); disks: dilute only (1)."""
    _dilute_disks(phi, dim)
    return kernels_of(dim).chi12(phi, omega)


def collision_rate_gas(phi: float = 0.0, dim: int = 3) -> float:
    """Collisions per gas particle per unit τ, χ22 · 2√(2π) (spheres) or √(2π) (disks), Maxwellian."""
    return float(collision_rate(1.0, chi22(phi, dim), dim))


def collision_rate_impurity(gamma: float, mu: float, omega: float, phi: float = 0.0, dim: int = 3) -> float:
    """Collisions per impurity per unit τ with the gas, β_d χ12 (σ12/σ2)^{d−1} ⟨|c1 − c2|⟩ (Maxwellian)."""
    _dilute_disks(phi, dim)
    return float(collision_rate(mu / gamma, collision_scale(omega, phi, dim), dim))


def zeta_star_maxwellian(alpha22: float, phi: float = 0.0, dim: int = 3) -> float:
    """ζ* = ζ/ν0 of (3.21) with c2 = 0, times χ22: (1 − α22²)/d per collision per particle."""
    _dilute_disks(phi, dim)
    return float(zeta_star_gaussian(alpha22, phi, dim))


def gamma_maxwellian(alpha12: float, mu: float, omega: float, alpha22: float, phi: float = 0.0,
                     dim: int = 3) -> float:
    """γ = T1/T from ζ1 = ζ2 with Maxwellian f1, f2 ((c11) with c1 = c2 = 0): a starting value."""
    _dilute_disks(phi, dim)
    return float(gamma_gaussian(alpha12, mu, omega, alpha22, phi, dim))


def _lambda10_star(gamma: float, mu: float, omega: float, alpha12: float, phi: float, dim: int = 3) -> tuple:
    """ζ1/ν0 with Maxwellian f1, f2 (λ10 of (c2) times χ12 (σ12/σ2)^{d−1}, the emitted kernel) and
    its derivative in ln γ."""
    th = mu / gamma
    value, d_theta = kernels_of(dim).zeta1_gaussian(th, mu, alpha12)
    scale = collision_scale(omega, phi, dim)
    return float(scale * value), float(-scale * th * d_theta)       # d/d ln γ = −θ d/dθ


def nu_a_star(gamma: float, mu: float, omega: float, alpha12: float, phi: float = 0.0, dim: int = 3) -> float:
    """ν_a* of (b1) without its c2 term, times χ12: the impurity momentum relaxation rate."""
    return float(chi12(phi, omega, dim) * kernels_of(dim).nu_a_star(mu / gamma, mu, alpha12, 0.0, size_ratio(omega)))


def relaxation_times(alpha12: float, mu: float, omega: float, alpha22: float, phi: float = 0.0,
                     dim: int = 3) -> dict:
    """Impurity relaxation times in units of τ (Maxwellian level), used to size runs.

    tau_v: decay time of the scaled velocity autocorrelation, 1/(ν_a* − ζ*/2) — the
        ζ*/2 is the scaled-variable "heating" dc/dτ = (ζ*/2) c between collisions.
        Grows ∝ μ for heavy impurities, shrinks ∝ √μ for light ones.
    tau_E: decay time of a perturbation of ln γ: 1/(dζ1*/d ln γ) from (2.16.1).  ∝ μ for
        heavy impurities, but ∝ 1/√μ for light ones (little energy per collision), so light
        impurities need a relaxation stage long compared with their velocity decorrelation.
    """
    gam = gamma_maxwellian(alpha12, mu, omega, alpha22, phi, dim)
    z = zeta_star_maxwellian(alpha22, phi, dim)
    nua = nu_a_star(gam, mu, omega, alpha12, phi, dim)
    kappa = _lambda10_star(gam, mu, omega, alpha12, phi, dim)[1]
    return {"gamma": gam, "nu_a": nua, "zeta": z,
            "tau_v": 1.0 / max(nua - 0.5 * z, 1e-12), "tau_E": 1.0 / max(kappa, 1e-12)}

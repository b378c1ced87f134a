"""Run-sizing estimates: Maxwellian-level numbers that set how long a run relaxes and measures.

Nothing here is compared with a measurement or printed as theory (those numbers come from the
runtime package, `dsmc.theory`).  They only choose schedules and starting states, so
Maxwellian accuracy (a few %) is all they need: f1, f2 taken Maxwellian (c1 = c2 = 0), the
Enskog factors χ12, χ22 of (5.1)-(5.2) from the emitted kernels.

Dimension d (dim = 3 spheres, 2 disks), with ν0 = n2 σ2^{d−1} v0.  The d-dimensional rates
differ from the 3-D ones only by their prefactor: every one is an integral over σ̂ ∈ S^{d−1}
times a Gaussian average, and the combination that appears is
K_d = π^{(d−1)/2}/(d Γ(d/2)) (K_3 = 2√π/3, K_2 = √π/2): the collision rate √2 d K_d, ζ* =
√2 K_d (1 − α²) (van Noije–Ernst at a2 = 0), ζ1* with 4K_d and ν_a* with 2K_d in front.  Check at d = 2: ζ1 = ζ2 for a mechanically equivalent impurity (γ = 1), and ν_a*
gives the elastic self-diffusion D*[1] = 1/(2√(2π)) of disks.
"""
from __future__ import annotations

import math

from tracerdiff import kernels

__all__ = ["DILUTE_COLLISION_RATE", "sphere_flux", "chi12", "chi22", "collision_rate_gas", "zeta_star_maxwellian", "gamma_maxwellian",
           "nu_a_star", "relaxation_times"]

#: Collisions per gas particle per unit τ for a dilute Maxwellian gas of spheres, π⟨|c − c'|⟩ =
#: 2√(2π) (the HCS value differs by O(a2/16) < 0.5 %; runs count the real collisions).
DILUTE_COLLISION_RATE = 2.0 * math.sqrt(2.0 * math.pi)
#: The same for disks: β_2⟨|c − c'|⟩ = 2 · √(π/2) = √(2π), i.e. ν = 2nσ√(πT/m) (engine.py doc)
DILUTE_COLLISION_RATE_2D = math.sqrt(2.0 * math.pi)


def _check_dim(dim) -> int:
    if isinstance(dim, bool) or dim not in (2, 3):
        raise ValueError(f"dim must be 2 (disks) or 3 (spheres), got {dim!r}")
    return int(dim)


def sphere_flux(dim: int = 3) -> float:
    """β_d = ∫ dσ̂ Θ(σ̂·ĝ)(σ̂·ĝ) over the unit sphere S^{d−1} = π^{(d−1)/2}/Γ((d+1)/2): π or 2."""
    return math.pi if _check_dim(dim) == 3 else 2.0


def chi22(phi: float, dim: int = 3) -> float:
    """Gas–gas Enskog factor (5.1) for spheres; for disks only the dilute limit (1) exists here."""
    if _check_dim(dim) == 3:
        return kernels.chi22(phi)
    if phi != 0.0:
        raise ValueError(f"phi: dim=2 (disks) is dilute only here (phi = 0), got {phi!r}")
    return 1.0


def chi12(phi: float, omega: float, dim: int = 3) -> float:
    """Impurity–gas Enskog factor (5.2) for spheres; for disks the dilute limit (1), as `chi22`."""
    if _check_dim(dim) == 3:
        return kernels.chi12(phi, omega)
    chi22(phi, dim)
    return 1.0


def collision_rate_gas(phi: float = 0.0, dim: int = 3) -> float:
    """Collisions per gas particle per unit τ, χ22 · 2√(2π) (spheres) or √(2π) (disks), Maxwellian."""
    rate = DILUTE_COLLISION_RATE if _check_dim(dim) == 3 else DILUTE_COLLISION_RATE_2D
    return chi22(phi, dim) * rate


def zeta_star_maxwellian(alpha22: float, phi: float = 0.0, dim: int = 3) -> float:
    """ζ* = ζ/ν0 of (3.21) with c2 = 0, times χ22: (1 − α22²)/d per collision per particle
    (√2 K_d (1 − α²) over the rate √2 d K_d, module doc)."""
    if dim == 3:
        return collision_rate_gas(phi) * (1.0 - alpha22 ** 2) / 3.0
    return collision_rate_gas(phi, dim) * (1.0 - alpha22 ** 2) / float(dim)


def _lambda10_star(gamma: float, mu: float, omega: float, alpha12: float, phi: float,
                   dim: int = 3) -> float:
    """ζ1/ν0 with Maxwellian f1, f2: λ10 of (c2) in units ν0 = n2σ2^{d−1}v0, times χ12.

    In d dimensions the prefactor 8√π/3 = 4K_3 becomes 4K_d, K_d = π^{(d−1)/2}/(dΓ(d/2)):
    2√π for disks (with (σ12/σ2)^{d−1} for (σ12/σ2)²).  Check: at μ = ω = γ = 1 this is
    √2 · 2√π (1 − α²)/4 = √(2π)(1 − α²)/2 = `zeta_star_maxwellian(α, dim=2)`."""
    if dim == 3:
        s2 = (0.5 * (1.0 + omega)) ** 2
        mu21 = 1.0 / (1.0 + mu)
        th = mu / gamma
        return chi12(phi, omega) * (8.0 / 3.0) * math.sqrt(math.pi) * s2 * mu21 * math.sqrt((1 + th) / th) * (
            1 + alpha12) * (1 - 0.5 * mu21 * (1 + alpha12) * (1 + th))
    s = 0.5 * (1.0 + omega)
    mu21 = 1.0 / (1.0 + mu)
    th = mu / gamma
    return chi12(phi, omega, dim) * 2.0 * math.sqrt(math.pi) * s * mu21 * math.sqrt((1 + th) / th) * (
        1 + alpha12) * (1 - 0.5 * mu21 * (1 + alpha12) * (1 + th))


def gamma_maxwellian(alpha12: float, mu: float, omega: float, alpha22: float, phi: float = 0.0,
                     dim: int = 3) -> float:
    """γ = T1/T from ζ1 = ζ2 with Maxwellian f1, f2 ((c11) with c1 = c2 = 0): a starting value.

    λ10 grows monotonically with γ, so bisection in ln γ finds the root.
    """
    z2 = zeta_star_maxwellian(alpha22, phi, dim)
    lo, hi = -12.0, 12.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if _lambda10_star(math.exp(mid), mu, omega, alpha12, phi, dim) > z2:
            hi = mid
        else:
            lo = mid
    return math.exp(0.5 * (lo + hi))


def nu_a_star(gamma: float, mu: float, omega: float, alpha12: float, phi: float = 0.0,
              dim: int = 3) -> float:
    """ν_a* of (b1) without its c2 term, times χ12: the impurity momentum relaxation rate.

    Prefactor 2K_d: 4√π/3 for spheres, √π for disks.  Check at d = 2: μ = ω = α = γ = 1 gives
    ν_a* = √(2π), and D* = ⟨c_x²⟩/ν_a* = (1/2)/√(2π), the disks' D*[1] = 1/(2√(2π))."""
    if dim == 3:
        s2 = (0.5 * (1.0 + omega)) ** 2
        mu21 = 1.0 / (1.0 + mu)
        th = mu / gamma
        return chi12(phi, omega) * (4.0 / 3.0) * math.sqrt(math.pi) * mu21 * s2 * (1 + alpha12) * math.sqrt((1 + th) / th)
    s = 0.5 * (1.0 + omega)
    mu21 = 1.0 / (1.0 + mu)
    th = mu / gamma
    return chi12(phi, omega, dim) * math.sqrt(math.pi) * mu21 * s * (1 + alpha12) * math.sqrt((1 + th) / th)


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
    h = 1e-4
    kappa = (_lambda10_star(gam * math.exp(h), mu, omega, alpha12, phi, dim)
             - _lambda10_star(gam * math.exp(-h), mu, omega, alpha12, phi, dim)) / (2 * h)
    return {"gamma": gam, "nu_a": nua, "zeta": z,
            "tau_v": 1.0 / max(nua - 0.5 * z, 1e-12), "tau_E": 1.0 / max(kappa, 1e-12)}

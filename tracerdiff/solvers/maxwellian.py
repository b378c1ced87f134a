"""Maxwellian-level quantities: the root of the Gaussian cooling condition (γ of the Gaussian
HCS), the Gaussian ζ*, the Maxwellian collision rates and the Maxwellian estimate of the
Santos–Dufty point.

They start, scale or pre-screen the solvers (a Newton start, the length of a speed map, the
band in which the ordered-phase check runs) and size DSMC runs (dsmc/estimates.py); no
returned value of the package's API is one of them.  Each is defined here once.
"""
import math

import numpy as np

from ..validate import collision_scale, kernels_of

WINDOW = 4.0**60         # θ is sought in [μ/WINDOW, μ·WINDOW]: γ of heavy impurities grows like μ³
_SQRT_PI = math.sqrt(math.pi)


# λ10 = −ρ √π a √(1+θ) B/√θ, (c2): ρ = 4/3 for spheres, 1 for disks (derive/impurity_hcs.py).
_LAMBDA10 = {3: 0.75, 2: 1.0}      # 1/ρ


def theta_gaussian(mu, alpha, target, steps=3, dim=3):
    """Starting value: the root θ of the Gaussian cooling condition λ10(θ) = target, (c2) with
    c1 = c2 = 0.  With a = μ21(1+α), B = a(1+θ) − 2 and τ = 3 target/(4√π a), λ10 = target reads
    B²(B + 2) = τ²(B + 2 − a), a cubic that changes sign on (a − 2, 0) (positive at a − 2,
    negative at 0); `steps` safeguarded Newton steps (bisection when a step leaves the
    bracket) from its small-τ root B ≈ −τ √((2 − a)/2) approximate that root, and
    θ = (B + 2 − a)/a.  Only a guess: the solve does not depend on it for its accuracy.
    (τ = 0, the elastic gas: B = 0 and θ = (1 − α + 2μ)/(1 + α), = μ exactly at α = 1.)
    Disks (dim = 2): the same with τ = target/(√π a)."""
    a = (alpha + 1.0) / (mu + 1.0)
    two_a = ((1.0 - alpha) + 2.0 * mu) / (mu + 1.0)           # 2 − a without cancellation
    tau2 = (_LAMBDA10[dim] * target / (_SQRT_PI * a)) ** 2
    lo, hi = -two_a, np.zeros_like(a)
    b = np.maximum(-np.sqrt(tau2 * two_a * 0.5), 0.5 * lo)
    for _ in range(steps):
        p = b * b * (b + 2.0) - tau2 * (b + two_a)
        dp = b * (3.0 * b + 4.0) - tau2
        neg = p < 0                                             # p > 0 left of the root
        hi = np.where(neg, b, hi)
        lo = np.where(neg, lo, b)
        with np.errstate(divide="ignore", invalid="ignore"):
            nb = b - p / dp
        b = np.where((nb > lo) & (nb < hi), nb, 0.5 * (lo + hi))
    theta = (b + two_a) / a
    return np.clip(theta, mu / WINDOW, mu * WINDOW)


#: Newton steps on the emitted λ10 (c2) after `theta_gaussian`'s start (≈ 1e-9 relative there;
#: quadratic convergence: two steps reach rounding, the third is a margin)
GAUSSIAN_POLISH = 3


def zeta_star_gaussian(alpha22, phi=0.0, dim=3):
    """ζ* = ζ/ν0 of (3.21) for a Maxwellian gas (c2 = 0), times χ22 (5.1): (2/3)√(2π) χ22 (1 − α22²)
    for spheres, van Noije–Ernst's (√(2π)/2) χ22 (1 − α22²) at a2 = 0 for disks."""
    kernels = kernels_of(dim)
    return kernels.chi22(phi) * kernels.zeta_star_dilute(alpha22, 0.0)


def gamma_gaussian(alpha, mu, omega, alpha22, phi=0.0, dim=3):
    """γ = T1/T of the Gaussian HCS (Maxwellian f1, f2: (c11) with c1 = c2 = 0), converged:
    μ/θ with θ the root of λ10(θ) = ζ*/(χ12 (σ12/σ2)^{d−1}), by Newton on the emitted λ10 and its
    derivative (`kernels.zeta1_gaussian`) from `theta_gaussian`'s start."""
    kernels = kernels_of(dim)
    target = zeta_star_gaussian(alpha22, phi, dim) / collision_scale(omega, phi, dim)
    mu_, al, tg = (np.asarray(x, dtype=float) for x in np.broadcast_arrays(mu, alpha, target))
    theta = theta_gaussian(mu_, al, tg, dim=dim)
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(GAUSSIAN_POLISH):
            lam, dlam = kernels.zeta1_gaussian(theta, mu_, al)
            step = np.where(lam == tg, 0.0, (lam - tg) / dlam)
            theta = np.where(np.isfinite(step) & (step < theta), theta - step, theta)
    return mu_ / theta


#: collisions per particle per unit τ (ν0 = n2 σ2^{d−1} v0) of a dilute Maxwellian gas with
#: itself, β_d ⟨|c − c'|⟩ (relative-velocity components of variance 1): spheres π · 2√2 · √(2/π)
#: = 2√(2π); disks 2 · √(π/2) = √(2π) (β_d = ∫dσ̂ Θ(σ̂·ĝ) σ̂·ĝ = π, 2; the mean of a d-dimensional
#: Gaussian's modulus 2√(2/π), √(π/2))
_GAS_RATE = {3: 2.0 * math.sqrt(2.0 * math.pi), 2: math.sqrt(2.0 * math.pi)}


def collision_rate(theta, scale, dim=3):
    """Collisions per particle per unit τ with Maxwellian gas particles, β_d scale ⟨|c1 − c2|⟩ in
    ν0 = n2 σ2^{d−1} v0: ⟨|g|⟩ ∝ s for relative-velocity components of variance s² =
    1/2 + 1/(2θ) (c = v/v0, v0 = √(2T/m2); θ = μ/γ), i.e. `_GAS_RATE` scale √((1 + 1/θ)/2).  The
    gas itself: θ = 1, scale = χ22; an impurity: scale = χ12 (σ12/σ2)^{d−1}."""
    return _GAS_RATE[dim] * scale * np.sqrt(0.5 * (1.0 + 1.0 / np.asarray(theta, dtype=float)))


def mu_c_estimate(alpha, alpha22, omega, phi=0.0, dim=3):
    """The Maxwellian estimate of the Santos–Dufty point: ν_a*(θ → ∞) = ζ*/2 with c1 = c2 = 0,
    i.e. μ_c + 1 = χ12 (1+α12)(1+ω)²/(√2 χ22 (1−α22²)) (inf in the elastic gas).  Santos &
    Dufty, PRL 87, 254301 (2001); the exact μ_c lies 1.03–1.92 × above it where charted.
    In d dimensions ν_a*(θ → ∞) = ρ_d √π a χ12 (σ12/σ2)^{d−1} and ζ*/2 = ρ_d √(π/2) (1−α22²) χ22
    /2 (Gaussian, both with the ρ_d of `theta_gaussian`), so μ_c + 1 = 4 χ12 (1+α12)
    (σ12/σ2)^{d−1}/(√2 χ22 (1−α22²)): for disks 2 χ12 (1+α12)(1+ω)/(√2 χ22 (1−α22²))."""
    al, al22, om, ph = (np.asarray(x, dtype=float) for x in (alpha, alpha22, omega, phi))
    kernels = kernels_of(dim)
    with np.errstate(divide="ignore"):
        return 4.0 * collision_scale(om, ph, dim) * (1 + al) / (math.sqrt(2) * kernels.chi22(ph) * (1 - al22**2)) - 1


def santos_dufty_coordinate(alpha12, r, dim=3):
    """E = μ_c + 1 of the Maxwellian estimate (`mu_c_estimate`) for a ratio r = ζ*/(χ12 (σ12/σ2)^{d−1})
    of the gas cooling rate to the collision scale: ν_a*(θ → ∞) = ζ*/2 reads E = (1 + α12) C/r with
    C = 4 ζ*_M/(√2 (1 − α²)), ζ*_M the Gaussian ζ* of (3.21) (the emitted kernel at α = 0):
    (8/3)√π for spheres, 2√π for disks (ζ*_M = (√(2π)/2)(1 − α²))."""
    c = 4.0 * float(kernels_of(dim).zeta_star_dilute(0.0, 0.0)) / math.sqrt(2.0)
    return (1.0 + alpha12) * c / r


def thermal_speed(alpha, mu, scale, zeta, dim=3):
    """The impurity thermal speed √(γ/μ) = θ^{-1/2} (in v0) at the Gaussian-HCS root, for a
    collision scale χ12 (σ12/σ2)^{d−1} and cooling rate ζ*: a length scale for speed grids."""
    th = float(theta_gaussian(np.array([mu]), np.array([alpha]), np.array([zeta / scale]), dim=dim)[0])
    return float(1.0 / np.sqrt(np.float64(th)))      # inf or NaN where extreme input has no root: the grid then fails its checks

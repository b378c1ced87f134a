"""Maxwellian-level quantities: the root of the Gaussian cooling condition and the Maxwellian
estimate of the Santos–Dufty point.

Both are approximations used to start, scale or pre-screen the solvers (a Newton start, the
length of a speed map, the band in which the ordered-phase check runs); no returned value of
the package is one of them.
"""
import math

import numpy as np

from ..validate import kernels_of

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


def mu_c_estimate(alpha, alpha22, omega, phi=0.0, dim=3):
    """The Maxwellian estimate of the Santos–Dufty point: ν_a*(θ → ∞) = ζ*/2 with c1 = c2 = 0,
    i.e. μ_c + 1 = χ12 (1+α12)(1+ω)²/(√2 χ22 (1−α22²)) (inf in the elastic gas).  Santos &
    Dufty, PRL 87, 254301 (2001); the exact μ_c lies 1.03–1.92 × above it where charted.
    In d dimensions ν_a*(θ → ∞) = ρ_d √π a χ12 (σ12/σ2)^{d−1} and ζ*/2 = ρ_d √(π/2) (1−α22²) χ22
    /2 (Gaussian, both with the ρ_d of `theta_gaussian`), so μ_c + 1 = 4 χ12 (1+α12)
    (σ12/σ2)^{d−1}/(√2 χ22 (1−α22²)): for disks 2 χ12 (1+α12)(1+ω)/(√2 χ22 (1−α22²))."""
    al, al22, om, ph = (np.asarray(x, dtype=float) for x in (alpha, alpha22, omega, phi))
    kernels = kernels_of(dim)
    size = (1 + om) ** 2 if dim == 3 else 2.0 * (1 + om)      # 4 (σ12/σ2)^{d−1}
    with np.errstate(divide="ignore"):
        return kernels.chi12(ph, om) * (1 + al) * size / (
            math.sqrt(2) * kernels.chi22(ph) * (1 - al22**2)) - 1


def thermal_speed(alpha, mu, scale, zeta):
    """The impurity thermal speed √(γ/μ) = θ^{-1/2} (in v0) at the Gaussian-HCS root, for a
    collision scale χ12 (σ12/σ2)² and cooling rate ζ*: a length scale for speed grids."""
    th = float(theta_gaussian(np.array([mu]), np.array([alpha]), np.array([zeta / scale]))[0])
    return float(1.0 / np.sqrt(np.float64(th)))      # inf or NaN where extreme input has no root: the grid then fails its checks

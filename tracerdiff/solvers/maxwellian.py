"""Maxwellian-level quantities: the root of the Gaussian cooling condition and the Maxwellian
estimate of the Santos–Dufty point.

Both are approximations used to start, scale or pre-screen the solvers (a Newton start, the
length of a speed map, the band in which the ordered-phase check runs); no returned value of
the package is one of them.
"""
import math

import numpy as np

from generated import _kernels as kernels

WINDOW = 4.0**60         # θ is sought in [μ/WINDOW, μ·WINDOW]: γ of heavy impurities grows like μ³
_SQRT_PI = math.sqrt(math.pi)


def theta_gaussian(mu, alpha, target, steps=3):
    """Starting value: the root θ of the Gaussian cooling condition λ10(θ) = target, (c2) with
    c1 = c2 = 0.  With a = μ21(1+α), B = a(1+θ) − 2 and τ = 3 target/(4√π a), λ10 = target reads
    B²(B + 2) = τ²(B + 2 − a), a cubic that changes sign on (a − 2, 0) (positive at a − 2,
    negative at 0); `steps` safeguarded Newton steps (bisection when a step leaves the
    bracket) from its small-τ root B ≈ −τ √((2 − a)/2) approximate that root, and
    θ = (B + 2 − a)/a.  Only a guess: the solve does not depend on it for its accuracy.
    (τ = 0, the elastic gas: B = 0 and θ = (1 − α + 2μ)/(1 + α), = μ exactly at α = 1.)"""
    a = (alpha + 1.0) / (mu + 1.0)
    two_a = ((1.0 - alpha) + 2.0 * mu) / (mu + 1.0)           # 2 − a without cancellation
    tau2 = (0.75 * target / (_SQRT_PI * a)) ** 2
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


def mu_c_estimate(alpha, alpha22, omega, phi=0.0):
    """The Maxwellian estimate of the Santos–Dufty point: ν_a*(θ → ∞) = ζ*/2 with c1 = c2 = 0,
    i.e. μ_c + 1 = χ12 (1+α12)(1+ω)²/(√2 χ22 (1−α22²)) (inf in the elastic gas).  Santos &
    Dufty, PRL 87, 254301 (2001); the exact μ_c lies 1.03–1.92 × above it where charted."""
    al, al22, om, ph = (np.asarray(x, dtype=float) for x in (alpha, alpha22, omega, phi))
    with np.errstate(divide="ignore"):
        return kernels.chi12(ph, om) * (1 + al) * (1 + om) ** 2 / (
            math.sqrt(2) * kernels.chi22(ph) * (1 - al22**2)) - 1


def thermal_speed(alpha, mu, scale, zeta):
    """The impurity thermal speed √(γ/μ) = θ^{-1/2} (in v0) at the Gaussian-HCS root, for a
    collision scale χ12 (σ12/σ2)² and cooling rate ζ*: a length scale for speed grids."""
    th = float(theta_gaussian(np.array([mu]), np.array([alpha]), np.array([zeta / scale]))[0])
    return float(1.0 / np.sqrt(np.float64(th)))      # inf or NaN where extreme input has no root: the grid then fails its checks

"""Elastic tracer diffusion of hard disks in N Sonine polynomials, by Gauss quadrature.

An independent reference for the 2-D DSMC (tests/test_dsmc_2d.py): no code of tracerdiff or
dsmc is used.  The Boltzmann–Lorentz operator of a disk tracer (mass ratio μ = m1/m2, equal
sizes, elastic, the gas Maxwellian at the tracer's temperature),

    L ψ(c1) = ∫dc2 f2(c2) ∫dσ̂ Θ(σ̂·g)(σ̂·g) [ψ(c1) − ψ(c1 − 2μ21(σ̂·g)σ̂)],   g = c1 − c2,

is projected on ψ_k = c1x L_k^{(1)}(μc1²) (the vector Sonine polynomials of d = 2, orthogonal
with weight c1x² f1); D_N/D_1 = M00 (M_N⁻¹)00 with M_kl = ⟨ψ_k, L ψ_l⟩.  Variables: the centre
of mass G (Gauss–Hermite), |g| (Gauss–Legendre on [0, r_max]), the direction of g and the angle
θ of σ̂ from ĝ (periodic trapezoid, Gauss–Legendre on (−π/2, π/2)); every factor is smooth, so
the quadrature converges exponentially (the printed asymmetry |M − Mᵀ| measures its error).

    python benchmarks/disk_sonine_quadrature.py            # μ = 1 (self-diffusion) and μ → 0

Prints D_N/D_1 for N = 1 … 6.  Measured: μ = 1: 1, 1.0238095 (= 43/42), 1.0264436, 1.0269275,
1.0270438, 1.0270770; μ = 0.01: 1, 1.0992, 1.1308, 1.1453, 1.1533, 1.1583 (slow: the Lorentz
limit 3π/8 = 1.1781 needs many polynomials).
"""
from __future__ import annotations

import math
import sys

import numpy as np


def laguerre(k: int, a: float, x: np.ndarray) -> np.ndarray:
    """Associated Laguerre L_k^{(a)}(x) by the three-term recurrence."""
    l0 = np.ones_like(x)
    if k == 0:
        return l0
    l1 = 1.0 + a - x
    for n in range(1, k):
        l0, l1 = l1, ((2 * n + 1 + a - x) * l1 - (n + a) * l0) / (n + 1)
    return l1


def matrix(mu: float, N: int, nG: int = 12, nr: int = 160, nphi: int = 24, nth: int = 40,
           rmax: float = 14.0) -> np.ndarray:
    """M_kl (up to a common factor) in units with the gas f2 ∝ e^{−c2²}, f1 ∝ e^{−μ c1²}."""
    mu21 = 1.0 / (1.0 + mu)
    a, b = 1.0 + mu, mu / (1.0 + mu)        # μc1² + c2² = a G² + b g²
    xg, wg = np.polynomial.hermite.hermgauss(nG)
    Gx, wG = xg / math.sqrt(a), wg / math.sqrt(a)
    xr, wr = np.polynomial.legendre.leggauss(nr)
    r, wr = 0.5 * rmax * (xr + 1) / math.sqrt(b), 0.5 * rmax * wr / math.sqrt(b)
    phi = 2 * np.pi * (np.arange(nphi) + 0.5) / nphi
    xt, wt = np.polynomial.legendre.leggauss(nth)
    th, wth = 0.5 * np.pi * xt, 0.5 * np.pi * wt
    R, PH, TH = np.meshgrid(r, phi, th, indexing="ij")
    sg = R * np.cos(TH)                                  # σ̂·g ≥ 0
    W0 = (wr * r * np.exp(-b * r * r))[:, None, None] * (2 * np.pi / nphi) * wth[None, None, :] * sg
    gx, gy = R * np.cos(PH), R * np.sin(PH)
    sx, sy = np.cos(PH + TH), np.sin(PH + TH)
    M = np.zeros((N, N))
    for i in range(nG):
        for j in range(nG):
            W = W0 * (wG[i] * wG[j])
            c1x, c1y = Gx[i] + gx / a, Gx[j] + gy / a
            n1x, n1y = c1x - 2 * mu21 * sg * sx, c1y - 2 * mu21 * sg * sy
            p = [c1x * laguerre(k, 1.0, mu * (c1x ** 2 + c1y ** 2)) for k in range(N)]
            q = [n1x * laguerre(k, 1.0, mu * (n1x ** 2 + n1y ** 2)) for k in range(N)]
            for k in range(N):
                for l in range(N):
                    M[k, l] += np.sum(W * p[k] * (p[l] - q[l]))
    return M


def sonine_ratios(M: np.ndarray) -> list[float]:
    """D_N/D_1 for N = 1 … len(M)."""
    e = np.zeros(M.shape[0])
    e[0] = 1.0
    return [float(np.linalg.solve(M[:n, :n], e[:n])[0] * M[0, 0]) for n in range(1, M.shape[0] + 1)]


def main(argv=None) -> int:
    mus = [float(x) for x in (argv if argv else ["1", "0.01"])]
    for mu in mus:
        M = matrix(mu, 6)
        rs = ", ".join(f"{x:.7f}" for x in sonine_ratios(M))
        print(f"mu = {mu:g}: D_N/D_1 = {rs}   (|M − M^T| = {np.max(np.abs(M - M.T)):.1e})")
    print(f"Lorentz limit (mu -> 0): 3 pi/8 = {3 * math.pi / 8:.7f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

"""Binary collision rules of smooth inelastic hard spheres, eq. (2.3), vectorised.

Velocities are reduced, c = v / v0 (any common unit works: the rules are linear).

The direction σ̂ of an accepted collision must be drawn with density ∝ (σ̂·ĝ) on the
hemisphere σ̂·ĝ > 0, the weight in the Boltzmann operator (2.2).  We never build σ̂
explicitly: if n is uniform on the unit sphere, then σ̂ = (ĝ − n)/|ĝ − n| has exactly that
density (for an elastic collision of equal masses n is the outgoing direction of the relative
velocity, which is isotropic for hard spheres), and the vector the rules need is

    (σ̂·g) σ̂ = (g − |g| n) / 2 .

`sigma_hat` exposes σ̂ itself so that the test-suite can check the claimed density.
"""
from __future__ import annotations

import numpy as np

__all__ = [
    "random_unit_vectors",
    "unit_vectors_from_uniforms",
    "sigma_hat",
    "normal_transfer",
    "collide_gas_gas",
    "collide_impurity_gas",
]


def random_unit_vectors(rng: np.random.Generator, m: int) -> np.ndarray:
    """(m, 3) vectors uniform on the unit sphere (Archimedes: z uniform, azimuth uniform)."""
    u = rng.random((2, m))
    return unit_vectors_from_uniforms(u[0], u[1])


def unit_vectors_from_uniforms(u0: np.ndarray, u1: np.ndarray) -> np.ndarray:
    """The unit vectors of `random_unit_vectors` from given uniforms: z = 2u0 − 1, φ = 2πu1.

    The engines draw these uniforms per candidate event, so that a collision's outcome does
    not depend on the order in which an engine processes the events (dsmc/_numba.py).
    """
    m = u0.shape[0]
    z = 2.0 * u0 - 1.0
    phi = (2.0 * np.pi) * u1
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    out = np.empty((m, 3))
    out[:, 0] = r * np.cos(phi)
    out[:, 1] = r * np.sin(phi)
    out[:, 2] = z
    return out


def sigma_hat(g: np.ndarray, n: np.ndarray) -> np.ndarray:
    """σ̂ = (ĝ − n)/|ĝ − n| for n uniform on the sphere: density ∝ (σ̂·ĝ) Θ(σ̂·ĝ), eq. (2.2)."""
    gh = g / np.linalg.norm(g, axis=-1, keepdims=True)
    d = gh - n
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def normal_transfer(g: np.ndarray, gnorm: np.ndarray, n: np.ndarray) -> np.ndarray:
    """(σ̂·g) σ̂ = (g − |g| n)/2, the vector every rule of (2.3) is a multiple of."""
    return 0.5 * (g - gnorm[:, None] * n)


def collide_gas_gas(c1: np.ndarray, c2: np.ndarray, n: np.ndarray, alpha22: float):
    """Post-collision velocities of two gas particles (equal masses, μ = 1/2), eq. (2.3).

    Returns (c1', c2', dE) with dE = |c1'|² + |c2'|² − |c1|² − |c2|² = −(1 − α²)/2 (σ̂·g)²:
    momentum is conserved exactly and the normal relative velocity is reversed and shrunk by α.
    """
    g = c1 - c2
    gn = np.sqrt(np.einsum("ij,ij->i", g, g))
    p = normal_transfer(g, gn, n)
    d = (0.5 * (1.0 + alpha22)) * p
    de = -0.5 * (1.0 - alpha22 * alpha22) * np.einsum("ij,ij->i", p, p)
    return c1 - d, c2 + d, de


def collide_impurity_gas(c1: np.ndarray, c2: np.ndarray, n: np.ndarray, alpha12: float, mu21: float):
    """Impurity velocity after a collision with a gas particle, in the tracer limit (Sec. IV).

    v1'' = v1 − μ21 (1 + α12)(σ̂·g)σ̂, g = v1 − v2, μ21 = m2/(m1 + m2); the gas particle is
    left as it was (its change is O(x1) in the Boltzmann equation for f2).
    """
    g = c1 - c2
    gn = np.sqrt(np.einsum("ij,ij->i", g, g))
    return c1 - (mu21 * (1.0 + alpha12)) * normal_transfer(g, gn, n)

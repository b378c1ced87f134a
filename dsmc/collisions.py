"""Binary collision rules of smooth inelastic hard spheres (d = 3) and disks (d = 2), eq. (2.3).

Velocities are reduced, c = v / v0 (any common unit works: the rules are linear).

The direction σ̂ of an accepted collision must be drawn with density ∝ (σ̂·ĝ) on the
hemisphere σ̂·ĝ > 0, the weight in the Boltzmann operator (2.2).  We never build σ̂
explicitly: if n is uniform on the unit sphere, then σ̂ = (ĝ − n)/|ĝ − n| has exactly that
density (for an elastic collision of equal masses n is the outgoing direction of the relative
velocity, which is isotropic for hard spheres), and the vector the rules need is

    (σ̂·g) σ̂ = (g − |g| n) / 2 .

`sigma_hat` exposes σ̂ itself so that the test-suite can check the claimed density.

Disks (d = 2).  The weight (σ̂·ĝ)Θ(σ̂·ĝ) on the half circle is cos θ dθ for the angle θ between
σ̂ and ĝ, so s = sin θ is uniform on (−1, 1) (hard-disk scattering is *not* isotropic, so the
sphere's trick has no 2-D analogue).  With σ̂ = √(1 − s²) ĝ + s ĝ⊥, ĝ⊥ = (−ĝ_y, ĝ_x),

    (σ̂·g) σ̂ = (1 − s²) g + s √(1 − s²) g⊥ ,   g⊥ = (−g_y, g_x),

which needs neither |g| nor a trigonometric function (`normal_transfer_2d`).
"""
from __future__ import annotations

import numpy as np

__all__ = [
    "random_unit_vectors",
    "unit_vectors_from_uniforms",
    "sigma_hat",
    "normal_transfer",
    "sigma_hat_2d",
    "normal_transfer_2d",
    "transfer_from_uniforms",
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


def sigma_hat_2d(g: np.ndarray, s: np.ndarray) -> np.ndarray:
    """σ̂ = √(1 − s²) ĝ + s ĝ⊥ of a disk collision for s uniform on (−1, 1): density ∝ (σ̂·ĝ)Θ(σ̂·ĝ)."""
    gh = g / np.linalg.norm(g, axis=-1, keepdims=True)
    perp = np.stack([-gh[:, 1], gh[:, 0]], axis=1)
    return np.sqrt(np.maximum(0.0, 1.0 - s * s))[:, None] * gh + s[:, None] * perp


def normal_transfer_2d(g: np.ndarray, s: np.ndarray) -> np.ndarray:
    """(σ̂·g) σ̂ = (1 − s²) g + s √(1 − s²) g⊥ for disks (module doc), s = sin θ uniform on (−1, 1)."""
    cs = 1.0 - s * s
    sq = s * np.sqrt(np.maximum(0.0, cs))
    out = np.empty_like(g)
    out[:, 0] = cs * g[:, 0] - sq * g[:, 1]
    out[:, 1] = cs * g[:, 1] + sq * g[:, 0]
    return out


def transfer_from_uniforms(g: np.ndarray, gnorm: np.ndarray, u0: np.ndarray, u1: np.ndarray) -> np.ndarray:
    """(σ̂·g) σ̂ of accepted collisions from their two direction uniforms, in g's dimension:
    spheres n from (u0, u1) (`unit_vectors_from_uniforms`), disks s = 2 u0 − 1 (u1 unused)."""
    if g.shape[1] == 2:
        return normal_transfer_2d(g, 2.0 * u0 - 1.0)
    return 0.5 * (g - gnorm[:, None] * unit_vectors_from_uniforms(u0, u1))


def collide_gas_gas(c1: np.ndarray, c2: np.ndarray, n: np.ndarray, alpha22: float):
    """Post-collision velocities of two gas particles (equal masses, μ = 1/2), eq. (2.3).

    n: (m, 3) unit vectors (spheres, see the module doc) or, for (m, 2) velocities (disks),
    (m,) values s = sin θ uniform on (−1, 1).

    Returns (c1', c2', dE) with dE = |c1'|² + |c2'|² − |c1|² − |c2|² = −(1 − α²)/2 (σ̂·g)²:
    momentum is conserved exactly and the normal relative velocity is reversed and shrunk by α.
    """
    p = _transfer(c1 - c2, n)
    d = (0.5 * (1.0 + alpha22)) * p
    de = -0.5 * (1.0 - alpha22 * alpha22) * np.einsum("ij,ij->i", p, p)
    return c1 - d, c2 + d, de


def collide_impurity_gas(c1: np.ndarray, c2: np.ndarray, n: np.ndarray, alpha12: float, mu21: float):
    """Impurity velocity after a collision with a gas particle, in the tracer limit (Sec. IV).

    v1'' = v1 − μ21 (1 + α12)(σ̂·g)σ̂, g = v1 − v2, μ21 = m2/(m1 + m2); the gas particle is
    left as it was (its change is O(x1) in the Boltzmann equation for f2).
    """
    return c1 - (mu21 * (1.0 + alpha12)) * _transfer(c1 - c2, n)


def _transfer(g: np.ndarray, n: np.ndarray) -> np.ndarray:
    """(σ̂·g)σ̂ from n: (m, 3) unit vectors for spheres, or (m,) values s = sin θ for disks."""
    if g.shape[1] == 2:
        return normal_transfer_2d(g, n)
    gn = np.sqrt(np.einsum("ij,ij->i", g, g))
    return normal_transfer(g, gn, n)

"""The axial reduction of the collision moment (b7): the one integration step every engine uses.

Rotational invariance lets σ̂ = ẑ (the velocity integral of a contracted integrand does not
depend on σ̂; ∫dσ̂ → 4π).  Then the collision rule (b8), v1'' = v1 − a (σ̂·g) σ̂, and the flux
factor Θ(σ̂·g)(σ̂·g) touch only the z components: the transverse components are independent
Gaussians (products of line moments, or t^k → k! for a two-dimensional transverse average,
`transverse_average`), and what is left is the axial pair z1 = v1_z, x = g_z = v1_z − v2_z with
the weight exp(−β1 z1² − β2 (z1 − x)²) and the flux measure Θ(x) x.  The change of variables
(b11) in one dimension, z1 = u + β2 x/s (s = β1 + β2, b = β1β2/s), separates it:

    ∫_0^∞ dx x ∫dz1 z1^m x^n e^{−β1 z1² − β2 (z1−x)²}
        = Σ_{k even} C(m, k) (β2/s)^{m−k} Γ((k+1)/2) s^{−(k+1)/2} · Γ((q+1)/2)/2 · b^{−(q+1)/2},
    q = n + 1 + m − k                                                            (`axial_terms`)

(Γ from the moment table, moments.py).  The general engine (collision.py) uses the terms with
symbolic widths; the Sonine systems (galerkin.py) and the HCS hierarchy (hcs_sonine.py) have
β1 = θ, β2 = 1 (reduced impurity and gas velocities) and use the θ-polynomial form
(`axial_moment`) scaled to integers (`integer_axial`), optionally with a weight polynomial in
(z1, x) folded in once (`folded_axial`).
"""
from __future__ import annotations

from functools import lru_cache
import math

from sympy.polys.domains import QQ
from sympy.polys.rings import ring

from .moments import gamma_half, gamma_ratio
from .sonine import integer_sonine


@lru_cache(maxsize=None)
def axial_terms(m, n):
    """The terms of the axial moment of z1^m x^n (flux factor x included, module docstring):
    ((k, coefficient in QQ, q), ...) for the nonvanishing k, where a term is
    coefficient · √π^(1 + [q even]) · β2^{m−k} s^{−(m−k)} · s^{−(k+1)/2} · b^{−(q+1)/2}."""
    out = []
    for k in range(0, m + 1, 2):
        q = n + 1 + m - k
        g_k, _ = gamma_half(k)                      # Γ((k+1)/2)/√π (k even)
        g_q, _ = gamma_half(q)
        out.append((k, QQ(math.comb(m, k)) * g_k * g_q / 2, q))
    return tuple(out)


_Rp, _pth, _pa, _pc2 = ring("theta a c2", QQ)


@lru_cache(maxsize=None)
def axial_moment(m, n):
    """The axial moment of z1^m x^n at β1 = θ, β2 = 1, as (class, E1, E2, poly in θ).

    With s = 1+θ, b = θ/(1+θ) the terms of `axial_terms` combine to
    π^{1/2 or 1} (1+θ)^{(n−m+1)/2} θ^{−(n+m+2)/2} · poly(θ),  poly = Σ_k coefficient · θ^{k/2}.
    Class 0 (n+m even): √π, (1+θ)^{1/2 + E1}, θ^{E2};  class 1 (n+m odd): π, (1+θ)^{E1}, θ^{−1/2+E2}.
    poly is an element of QQ[θ, a, c2] (only θ occurs)."""
    cls = (n + m) % 2
    poly = _Rp.zero
    for k, coefficient, _ in axial_terms(m, n):
        poly += coefficient * _pth ** (k // 2)
    if cls == 0:
        E1, E2 = (n - m) // 2, -(n + m + 2) // 2
    else:
        E1, E2 = (n - m + 1) // 2, -(n + m + 1) // 2
    return cls, E1, E2, poly


def times_one_plus_theta(out, d):
    """The integer θ-polynomial `out` (index = power of θ) times (1 + θ)^d."""
    for _ in range(d):
        out = [a + b for a, b in zip(out + [0], [0] + out)]
    return out


def axial_exponent(m, n):
    """The power of 2 that clears the denominators of `axial_moment(m, n)` (Γ at half-integers)."""
    return (m + n) // 2 + 3


@lru_cache(maxsize=None)
def integer_axial(m, n, E, d1=0, d2=0):
    """2^E × the θ-polynomial of `axial_moment(m, n)` × (1+θ)^{d1} θ^{d2}, as a list of Python
    integers (index = power of θ): a moment brought to common powers of 1+θ and θ, so that the
    engines sum moments over ZZ (E ≥ `axial_exponent(m, n)`)."""
    poly = axial_moment(m, n)[3]
    out = [0] * (poly.degree() + 1 if poly else 1)
    for (p, _, _), w in poly.terms():
        v = w * 2**E
        if v.denominator != 1:
            raise ValueError(f"2^{E} does not clear the axial moment ({m}, {n})")
        out[p] = int(v.numerator)
    return [0] * d2 + times_one_plus_theta(out, d1)


@lru_cache(maxsize=None)
def folded_axial(m, n, weight):
    """The axial moment of z1^m x^n times a weight polynomial in (z1, x), summed once:
    weight = ((dz, dx, integer c), ...) even in (z1, x) (so every term keeps the class of (m, n)).
    Folding the weight into the moments lets an engine take one moment per monomial of its
    integrand instead of multiplying the integrand by the weight first.
    Returns (class, E, E1, E2, ints): value = 2^{-E} Σ_p ints[p] θ^p × (1+θ)^{E1} θ^{E2} × the
    class's root and π, as in `axial_moment`."""
    info = [(m + dz, n + dx, c, axial_moment(m + dz, n + dx)) for dz, dx, c in weight]
    classes = {mom[0] for *_, mom in info}
    if len(classes) != 1:
        raise ValueError("the weight polynomial must be even in (z1, x)")
    E1 = min(mom[1] for *_, mom in info)
    E2 = min(mom[2] for *_, mom in info)
    E = max(axial_exponent(mm, nn) for mm, nn, _, _ in info)
    out = []
    for mm, nn, c, mom in info:
        w = integer_axial(mm, nn, E, mom[1] - E1, mom[2] - E2)
        if len(out) < len(w):
            out.extend([0] * (len(w) - len(out)))
        for p, v in enumerate(w):
            out[p] += c * v
    return classes.pop(), E, E1, E2, out


@lru_cache(maxsize=None)
def integer_folded_axial(m, n, weight, E, d1=0, d2=0):
    """`folded_axial(m, n, weight)` scaled to 2^E and brought to (1+θ)^{d1} θ^{d2} more, like
    `integer_axial`."""
    _, Ek, _, _, out = folded_axial(m, n, weight)
    return [0] * d2 + times_one_plus_theta([v << (E - Ek) for v in out], d1)


def transverse_average(p, var):
    """Average of the ring element p over a two-dimensional transverse Gaussian whose squared
    radius is the generator number `var`: var^k → k! = ⟨t^k⟩ of the weight e^{-t}."""
    out = {}
    for mono, c in p.terms():
        key = mono[:var] + (0,) + mono[var + 1:]
        out[key] = out.get(key, 0) + c * int(gamma_ratio(mono[var], 0))
    return p.ring(out)


def line_transverse_average(p, var):
    """Average of the ring element p over a one-dimensional transverse Gaussian (disks): the
    generator number `var` is t = β v_x², weight t^{-1/2} e^{-t}/Γ(1/2), ⟨t^k⟩ = (2k−1)!!/2^k.
    Scaled by 2^K (K the highest power of t) to stay over the integers: returns (average × 2^K, 2^K)."""
    K = max((mono[var] for mono, _ in p.terms()), default=0)
    out = {}
    for mono, c in p.terms():
        k = mono[var]
        key = mono[:var] + (0,) + mono[var + 1:]
        out[key] = out.get(key, 0) + c * math.prod(range(1, 2 * k, 2)) * 2 ** (K - k)
    return p.ring(out), 2**K


@lru_cache(maxsize=None)
def gas_transverse_sonine_disks(k):
    """`gas_transverse_sonine` for disks: S_k = L_k^{(0)}, w² = s + w_z² with one transverse
    component, ⟨s^j⟩ = (2j−1)!!/2^j; returns (d_k 2^k, ((dz, dx, c), ...)) with integer c."""
    d, cs = integer_sonine(k, QQ(0))
    R, z, x = ring("z x", QQ)[0:3]
    wz2 = (z - x) ** 2
    out = R.zero
    for l, c in enumerate(cs):
        out += c * sum((math.comb(l, j) * QQ(math.prod(range(1, 2 * j, 2)) * 2 ** (k - j)) * wz2 ** (l - j)
                        for j in range(l + 1)), R.zero)
    assert all(c.denominator == 1 for _, c in out.terms())
    return d * 2**k, tuple((mz, mx, int(c)) for (mz, mx), c in sorted(out.terms()))


@lru_cache(maxsize=None)
def gas_transverse_sonine(k):
    """(d_k, ((dz, dx, c), ...)): d_k S_k(w²) of the gas averaged over its transverse
    components, S_k = L_k^{(1/2)}, w² = s + w_z², w_z = z1 − x, as a polynomial in (z1, x)
    with integer coefficients (d_k = 2^k k!, `integer_sonine`):
    ⟨(s + w_z²)^l⟩ = Σ_j binom(l, j) j! w_z^{2(l−j)} (s^j → j!)."""
    d, cs = integer_sonine(k, QQ(1, 2))
    R, z, x = ring("z x", QQ)[0:3]
    wz2 = (z - x) ** 2
    out = R.zero
    for l, c in enumerate(cs):
        out += c * sum((math.comb(l, j) * int(gamma_ratio(j, 0)) * wz2 ** (l - j)
                        for j in range(l + 1)), R.zero)
    return d, tuple((mz, mx, int(c)) for (mz, mx), c in sorted(out.terms()))

"""Step 3b — the homogeneous cooling state beyond the first Sonine approximation (order HCS_MAX).

Gas and impurity distributions to Sonine order K and M,

    Φ2(c) = π^{-3/2} e^{-c²} [1 + Σ_{k=2}^{K} a_k S_k(c²)],              c = v/v0,
    Φ1(c) = π^{-3/2} θ^{3/2} e^{-θc²} [1 + Σ_{k=2}^{M} b_k S_k(θ c²)],   θ c² = m1 v²/(2T1),

S_k = L_k^{(1/2)} (the Sonine polynomials of the speed distribution; a_1 = b_1 = 0 by the
definition of the temperatures).  With this normalization the paper's cumulants are
c2 = 2 a2 of (2.14) and c1 = 2 b2 of (2.18): c_i/4 (x² − 5x + 15/4) = (c_i/2) L_2^{(1/2)}(x).

The moment equations.  Multiplying the scaled HCS equations (2.13), (2.16),
(ζ2/2) ∂_v·(v f_i) = J_i, by x^p (x = m_i v²/(2T_i)) and integrating by parts gives

    p ζ* ⟨x^p⟩_2 + π^{-3} I22[x^p] = 0,                 (gas, p = 2 … K; χ22 cancels)
    p ζ*/(χ12 (σ12/σ2)²) ⟨x^p⟩_1 + π^{-3} I12[x^p] = 0, (impurity, p = 2 … M)

with I the collision moment (b7) in reduced velocities, ζ* = −(2/3) π^{-3} I22[x] (2.12bis)
and ζ1/(n2 σ12² v0) = −(2/3) π^{-3} I12[x] (the p = 1 rows; (c1) with ψ = θ v²).  The
impurity equations use the gas cooling rate ζ2, so for a given gas they are linear in the
b_k at fixed θ; the cooling condition ζ1 = ζ2 (c11) then fixes θ.  Nothing is linearized:
both collision moments are bilinear in the coefficients,

    π^{-3} I[x^p] = Σ_{i, j} b_i a_j T_p[i, j](θ, a)      (b_0 = a_0 = 1),

and T_p[i, j] is derived here exactly for every p, i, j; the gas uses the same tables at
θ = 1 (equal masses) and a = (1 + α22)/2.

The engine is specialised the way derive/galerkin.py is: σ̂ = ẑ by rotational invariance,
and then the Gaussians are separable in the transverse components, which enter only through
t1 = θ(v_x² + v_y²) and t2 = w_x² + w_y² (both averaged to factorials: neither the
collision rule nor σ̂·g touches them), leaving polynomials in z1 = v_z and x = g_z with the
weight exp(−θ z1² − (z1 − x)²) on x > 0: the axial reduction of derive/axial.py.  The general engine
derive/collision.py is the reference (tests compare the low entries exactly), and the tables
are compared with an independent product quadrature in tests/test_hcs_sonine.py.
"""
from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
import math
import time

from sympy.polys.domains import QQ, ZZ
from sympy.polys.rings import ring

from .axial import (axial_exponent, axial_moment, gas_transverse_sonine, gas_transverse_sonine_disks, integer_axial,
                    line_transverse_average, transverse_average)
from .galerkin import N_MAX, tau_form
from .moments import gamma_ratio, weight_average
from .sonine import horner, integer_sonine, poly_mul, sonine_coefficients

# Highest Sonine order emitted (gas a_2 … a_K and impurity b_2 … b_M, K, M ≤ HCS_MAX).
HCS_MAX = 5
_SPEED = QQ(1, 2)        # S_k = L_k^{(1/2)}, weight x^{1/2} e^{-x}/Γ(3/2)

# Ring: impurity transverse t1, axial z1, relative x = g_z, θ and a.
_R, _t1, _z, _x, _th, _a = ring("t1 z x theta a", ZZ)
_Rax = ring("z x theta a", ZZ)[0]
_Rza, _ztau, _za = ring("tau a", ZZ)


def speed_order(dim=3):
    """The order d/2 − 1 of the speed Sonine basis in d dimensions (1/2 spheres, 0 disks)."""
    return _SPEED if dim == 3 else QQ(dim - 2, 2)


def speed_sonine(k, dim=3):
    """Coefficients of S_k = L_k^{(1/2)} (L_k^{(d/2−1)} in d dimensions), exact (Σ_l c_l x^l)."""
    return sonine_coefficients(k, order=speed_order(dim))


def _to_axial(p):
    """The averaged polynomial (t1 gone) in the smaller ring of z1, x, θ, a."""
    return _Rax({m[1:]: c for m, c in p.terms()})


@lru_cache(maxsize=None)
def _impurity_part(p, i, dim=3):
    """avg_t1 { d_i S_i(θ v1²) [(θ v1''²)^p − (θ v1²)^p] }, v1'' = v1 − a x ẑ (b8).  Disks
    (dim = 2): one transverse component (`axial.line_transverse_average`); returns (part, scale)."""
    x1 = _t1 + _th * _z**2
    x1pp = _t1 + _th * (_z - _a * _x) ** 2
    if dim == 3:
        return _to_axial(transverse_average(horner(integer_sonine(i, _SPEED)[1], x1) * (x1pp**p - x1**p), 0))
    part, scale = line_transverse_average(horner(integer_sonine(i, speed_order(dim))[1], x1) * (x1pp**p - x1**p), 0)
    return _to_axial(part), scale


@lru_cache(maxsize=None)
def _gas_part(j, dim=3):
    """avg_t2 { d_j S_j(v2²) },  v2_z = z1 − x (`axial.gas_transverse_sonine`; disks: the
    `gas_transverse_sonine_disks` form, returned with its scale)."""
    if dim == 3:
        return _Rax({(mz, mx, 0, 0): c for mz, mx, c in gas_transverse_sonine(j)[1]})
    d, terms = gas_transverse_sonine_disks(j)
    return _Rax({(mz, mx, 0, 0): c for mz, mx, c in terms}), d


# The factor outside the sums of T_p: 4√π for spheres (module docstring), and for disks
# π^{-2} · 2π · (π/θ)^{1/2} θ (impurity transverse, θ^{d/2}) · π^{1/2} (gas) · √π = 2√π θ^{1/2}.
TABLE_PREFACTOR = {3: 4, 2: 2}


@lru_cache(maxsize=None)
def moment_table(p, i, j, dim=3):
    """T_p[i, j] of the module docstring, exact, in τ = θ/(1+θ) and a:

        T_p[i, j] = (4√π) τ^{A + 1/2} (1 − τ)^{B} Σ_{k, l} c[k, l] τ^k a^l.

    Returns (A, B, {(k, l): Fraction}) with the factors τ and 1 − τ divided out of the sum as
    far as they go (so the sum is O(1) on τ ∈ (0, 1): θ spans decades, θ ~ μ/γ).
    Derivation: π^{-3} · 4π (σ̂ integral) · π θ^{1/2} (impurity transverse, θ^{3/2}/θ) · π (gas
    transverse) × the axial moments, √π (1+θ)^{1/2+E1} θ^{E2} poly(θ) each.  Integer
    arithmetic throughout (Sonine polynomials scaled by d_i d_j, moments by 2^E)."""
    if dim == 3:
        integrand = _impurity_part(p, i) * _gas_part(j)
        extra = 1
    else:
        (imp, s1), (gas, s2) = _impurity_part(p, i, dim), _gas_part(j, dim)
        integrand = imp * gas
        # the disks' gas scale d_j 2^j replaces d_j (integer_sonine) below
        extra = s1 * s2 // integer_sonine(j, speed_order(dim))[0]
    groups = {}
    for (m, n, pt, pa), c in integrand.terms():
        d = groups.setdefault((m, n), {})
        d[(pt, pa)] = d.get((pt, pa), 0) + c
    E = max((axial_exponent(m, n) for m, n in groups), default=0)
    scale = integer_sonine(i, _SPEED)[0] * integer_sonine(j, _SPEED)[0] * 2**E * extra
    # Each (m, n) group is num(θ, a) θ^{E2} (1+θ)^{1/2+E1} × poly(θ); in τ, θ^k (1+θ)^l =
    # τ^k (1−τ)^{−k−l}.  Collect Σ c τ^A (1−τ)^B a^l, then bring to the smallest A, B.
    terms = {}
    for (m, n), d in groups.items():
        cls, E1, E2, _ = axial_moment(m, n)
        if cls != 0:
            raise RuntimeError(f"axial moment ({m}, {n}): unexpected class-1 (π) term")
        poly = integer_axial(m, n, E)
        for (pt, pa), c in d.items():
            for qt, w in enumerate(poly):
                if not w:
                    continue
                k = pt + qt + E2
                key = (k, -k - E1, pa)
                terms[key] = terms.get(key, 0) + c * w
    terms = {k: v for k, v in terms.items() if v}
    if not terms:
        return 0, 0, {}
    A0 = min(k[0] for k in terms)
    B0 = min(k[1] for k in terms)
    by_power = {}                      # (1 − τ) power above B0 -> {(τ power, a power): c}
    for (A, B, l), c in terms.items():
        by_power.setdefault(B - B0, {})[(A - A0, l)] = c
    total = _Rza.zero
    for k in sorted(by_power):
        total += _Rza(by_power[k]) * (1 - _ztau) ** k
    # Divide out factors (1 − τ) (the sum vanishes at τ = 1 for every power of a) and τ.
    while total and total.evaluate(_ztau, 1) == 0:
        total = total.quo(1 - _ztau)
        B0 += 1
    while total and all(m[0] > 0 for m in total.monoms()):
        total = total.quo(_ztau)
        A0 += 1
    # θ^{1/2} of the impurity Gaussian with (1+θ)^{1/2} of the axial moment: τ^{1/2} (1−τ)^{-1}.
    return A0, B0 - 1, {m: Fraction(int(c), scale) for m, c in total.terms()}


def gas_table(p, i, j, dim=3):
    """T_p[i, j] at θ = 1 (τ = 1/2), equal masses: 4√(2π) Σ_l g_l a^l; returns {l: g_l}
    (2√(2π) Σ_l g_l a^l for disks)."""
    A, B, tab = moment_table(p, i, j) if dim == 3 else moment_table(p, i, j, dim)
    out = {}
    for (k, l), c in tab.items():
        out[l] = out.get(l, Fraction(0)) + c * Fraction(1, 2) ** (k + A + B + 1)
    # τ^{A+1/2}(1−τ)^B τ^k at τ = 1/2 is 2^{-1/2} 2^{-A-B-k} = √2 · 2^{-A-B-k-1}.
    return {l: c for l, c in out.items() if c}


def weight_moment(p, k, dim=3):
    """⟨x^p S_k(x)⟩ over the Maxwellian speed weight x^{1/2} e^{-x}/Γ(3/2), exact (x^{d/2−1}
    e^{-x}/Γ(d/2) in d dimensions)."""
    order = speed_order(dim)
    return sum((c * gamma_ratio(p + l, order) for l, c in enumerate(speed_sonine(k, dim))), QQ(0))


def derive_all(order=HCS_MAX, dim=3):
    """Every table up to `order` (p = 1 … order, i, j ∈ {0, 2, …, order}); CPU seconds."""
    t = time.process_time()
    idx = [0] + list(range(2, order + 1))
    for p in range(1, order + 1):
        for i in idx:
            for j in idx:
                moment_table(p, i, j) if dim == 3 else moment_table(p, i, j, dim)
    return time.process_time() - t


def impurity_row(p, i, order=HCS_MAX, dim=3):
    """T_p[i, j] for every gas index j ∈ {0, 2, …, order} on a common τ^{A+1/2} (1−τ)^B:
    (A, B, {j: {(k, l): Fraction}}), so that Σ_j a_j T_p[i, j] is one polynomial in τ per
    point (the runtime contracts the gas coefficients and the powers of a first)."""
    tabs = {j: moment_table(p, i, j) if dim == 3 else moment_table(p, i, j, dim)
            for j in [0] + list(range(2, order + 1))}
    tabs = {j: t for j, t in tabs.items() if t[2]}
    A = min(t[0] for t in tabs.values())
    B = min(t[1] for t in tabs.values())
    out = {}
    for j, (Aj, Bj, tab) in tabs.items():
        # τ^{Aj−A} (1−τ)^{Bj−B} × the table, expanded (exact).
        poly = {}
        for (k, l), c in tab.items():
            for r in range(Bj - B + 1):
                key = (k + Aj - A + r, l)
                poly[key] = poly.get(key, Fraction(0)) + c * math.comb(Bj - B, r) * (-1) ** r
        out[j] = {m: c for m, c in poly.items() if c}
    return A, B, out


# --- the Chapman–Enskog system of (3.11) on the improved reference ----------------------------
# The N×N system of derive/galerkin.py sees the HCS through f2 in its collision entries and
# through f1^(0) in its right-hand side.  a2 and b2 enter as c2 = 2 a2, c1 = 2 b2 (the existing
# tables); the higher coefficients add
#   C_ij += Σ_{k≥3} a_k C_ij^(k)   (gas f_M S_k(w²) in place of (2.14); galerkin.tau_form(i, j, k)),
#   r_i  += Σ_{k≥3} b_k R_ik,      R_ik = −⟨S_i^(3/2) S_k^(1/2)⟩ (weight x^{3/2} e^{-x}/Γ(5/2)).
# Every gas coefficient the HCS emits, in every entry of every order N ≤ N_MAX: the order-M
# reference (gas to K = M) enters D completely.  300 entries, ~3 CPU s: the gas factor is
# integrated into the axial moments once per (z1, x) monomial (`axial.folded_axial`) instead of
# multiplying every entry's integrand by it.
GAS_K_D = tuple(range(3, HCS_MAX + 1))   # gas Sonine indices beyond a2 in the collision entries
N_GAS_D = N_MAX                          # ... for the entries i, j < N_GAS_D


def rhs_entry(i, k):
    """R_ik = −⟨S_i^{(3/2)} S_k^{(1/2)}⟩: the right-hand side −∂f1^(0)/∂x1 · v projected on
    v S_i, per unit b_k (f1^(0) = f_{1,M}[1 + Σ b_k S_k(x)]; (2.18) is b2 = c1/2)."""
    return -weight_average(poly_mul(sonine_coefficients(i), speed_sonine(k)), QQ(3, 2))


def derive_d_entries():
    """The extra collision entries C_ij^(k), k in GAS_K_D, i, j < N_GAS_D (CPU seconds)."""
    t = time.process_time()
    for k in GAS_K_D:
        for i in range(N_GAS_D):
            for j in range(N_GAS_D):
                tau_form(i, j, k)
    return time.process_time() - t

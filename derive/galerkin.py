"""Step 4b — the N×N Sonine (Galerkin) system of (3.11), for any order N.

The second Sonine approximation of Appendix A projects (3.11) on two test functions.  Here
the unknown is expanded on the whole Sonine basis (3.14) continued,

    𝒜 = f_{1,M}(v) Σ_{k<N} a_k S_k(x) v,     S_k = L_k^{(3/2)},  x = m1 v²/(2T1) = θ v*²,

and (3.11) is projected on v S_i(x), i < N.  With the dimensional analysis of (a11),
a_k = a_k*/(x1 ν0), the projected equations read  Σ_j M_ij a_j* = r_i  with

    M_ij = −ζ* P_ij − C_ij,
    P_ij = ⟨S_i [(x − 2) S_j − x S_j']⟩          (the −ζT∂_T term, exact, T∂_T x = −x),
    C_ij = ∫ v S_i · J12[f_{1,M} v S_j, f2] dv / (ν0 n1 3T1/m1),
    r_i  = −⟨S_i (1 + c1 σ1(x))⟩                   (−∂f1^{(0)}/∂x1 v, f1^{(0)} of (2.18)),

⟨F⟩ = ∫_0^∞ x^{3/2} e^{−x} F dx / Γ(5/2), and D* = −a_0*/(2θ) (from (3.13) and (3.26)).
D[N] is the N-term truncation; N = 1, 2 reproduce (3.17)-(3.18) and (a11) exactly
(tests/test_galerkin.py), whatever basis normalization, since D only sees a_0.

The collision integrals C_ij are the same (b7) moments as in `collision.py`, with the same
rules (σ̂ = ẑ by rotational invariance, the change of variables (b11), exact Gaussian
moment tables), but specialised to this family so that N = 10 is cheap: once σ̂ = ẑ, the
Gaussians are separable in the transverse components, which enter only through
t = θ(v_x² + v_y²) and s = w_x² + w_y² and integrate to factorials; what is left is a
polynomial in z1 = v_z and x = g_z = σ̂·g with the two-dimensional weight
exp(−θ z1² − (z1 − x)²) on x > 0, the one-dimensional form of (b11): the axial reduction of
derive/axial.py, which the general engine and the HCS hierarchy use too.  The general engine
remains the reference: the entries for i, j ≤ 2 are compared with it exactly in the tests.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from fractions import Fraction
import time

import sympy as sp
from sympy.polys.domains import QQ, ZZ
from sympy.polys.rings import ring

from . import symbols as S
from .axial import (axial_exponent, axial_moment, folded_axial, gas_transverse_sonine, integer_axial,
                    integer_folded_axial, line_transverse_average, transverse_average)
from .moments import weight_average
from .sonine import horner, integer_sonine, poly_mul, sonine_coefficients

# Ring of the reduced problem: transverse t, axial z1, relative x = g_z, and the parameters.
# Over ZZ: the Sonine polynomials are scaled to integer coefficients (`integer_sonine`) and
# the scale divided out when the moments are taken — the expansion, most of the cost, then
# runs on Python integers instead of rationals.
_R, _t, _z, _x, _th, _a, _c2 = ring("t z x theta a c2", ZZ)
_Rp, _pth, _pa, _pc2 = ring("theta a c2", QQ)
_VELOCITY = QQ(3, 2)        # S_k = L_k^{(3/2)}, weight x^{3/2} e^{-x}/Γ(5/2)


def velocity_order(dim=3):
    """The order d/2 of the velocity Sonine basis L_k^{(d/2)} in d dimensions (3/2 for spheres)."""
    return _VELOCITY if dim == 3 else QQ(dim, 2)


@lru_cache(maxsize=None)
def _gain_loss(i, dim=3):
    """d_i θ [(v1''·v1) S_i(θ v1''²) − v1² S_i(θ v1²)] with v1'' = v1 − a x ẑ (b8), in the ring
    (t = θ v1⊥², of the d − 1 transverse components)."""
    cs = integer_sonine(i, velocity_order(dim))[1]
    arg = _t + _th * _z**2
    arg2 = _t + _th * (_z - _a * _x) ** 2
    return (arg - _a * _th * _x * _z) * horner(cs, arg2) - arg * horner(cs, arg)


@lru_cache(maxsize=None)
def _basis(j, dim=3):
    """d_j S_j(θ v1²)."""
    return horner(integer_sonine(j, velocity_order(dim))[1], _t + _th * _z**2)


# Gas factor after its transverse average (s^k → k!): 1 + (c2/4)(w_z⁴ − 3w_z² + 3/4), (2.14),
# times 16 (integer coefficients).
_GAS_SCALE = 16


def _gas_factor():
    wz = _z - _x
    return 16 + 4 * _c2 * (wz**4 - 3 * wz**2) + 3 * _c2


@lru_cache(maxsize=None)
def _collision_core(i, j, dim=3):
    """d_i d_j × the integrand of C_ij before the gas factor, transverse impurity average done:
    shared by the (2.14) entries and every gas Sonine term a_k C_ij^(k).  Disks (dim = 2): the
    transverse part is one component, t = θ v_x² with the weight t^{-1/2} e^{-t}, whose moments
    ⟨t^k⟩ = (2k−1)!!/2^k are scaled by 2^K (K the highest power of t) to stay integers:
    returns (core, 2^K)."""
    if dim == 3:
        return transverse_average(_gain_loss(i) * _basis(j), 0)
    return line_transverse_average(_gain_loss(i, dim) * _basis(j, dim), 0)


@lru_cache(maxsize=None)
def _entry_numerators(i, j, gas_k=None, dim=3):
    """`collision_entry` over the integers: (den, {class: (rows, E1, E2)}) with rows =
    {(power of a, power of c2): [integer coefficients of θ^0, θ^1, ...]} (rows that cancel
    to zero left out) and every coefficient over the common denominator den."""
    core = _collision_core(i, j, dim)
    transverse_scale = 1
    if dim != 3:
        if gas_k is not None:
            raise ValueError("the gas Sonine terms C_ij^(k) are derived for spheres only")
        core, transverse_scale = core
    if gas_k is None:
        # (2.14) averaged over the gas's transverse components: the same polynomial in w_z for
        # every d (⟨(s + w_z²)²⟩ − (d+2)⟨s + w_z²⟩ + d(d+2)/4 = w_z⁴ − 3w_z² + 3/4).
        integrand, gas_scale = core * _gas_factor(), _GAS_SCALE
    else:
        # The gas's S_k term, averaged over its transverse components, is folded into the axial
        # moments once per (z1, x) monomial of the core (`folded_axial`) instead of multiplying
        # every entry's integrand by it (~36 times more monomials at k = 5).
        gas_scale, gas_weight = gas_transverse_sonine(gas_k)
        integrand = core
    scale = integer_sonine(i)[0] * integer_sonine(j)[0] * gas_scale * transverse_scale
    groups = {}
    for mono, c in integrand.terms():
        _, m, n, pt, pa, pc = mono
        groups.setdefault((m, n), []).append((pt, pa, pc, c))
    # The moments' denominators are powers of 2 (Γ of half-integers): scale them by a common
    # 2^E so that the sums, too, run over ZZ; divide by 2^E × scale once at the end.
    if gas_k is None:
        moments = {mn: axial_moment(*mn)[:3] + (axial_exponent(*mn),) for mn in groups}
    else:
        moments = {mn: (g[0], g[2], g[3], g[1]) for mn in groups for g in [folded_axial(*mn, gas_weight)]}

    def weight(m, n, E, d1, d2):
        if gas_k is None:
            return integer_axial(m, n, E, d1, d2)
        return integer_folded_axial(m, n, gas_weight, E, d1, d2)

    E = max(mom[3] for mom in moments.values())
    classes = {}
    for (m, n), (cls, E1, E2, _) in moments.items():
        classes.setdefault(cls, []).append((m, n, E1, E2))
    out = {}
    for cls, mns in classes.items():
        e1 = min(t[2] for t in mns)
        e2 = min(t[3] for t in mns)
        rows = {}
        # Each monomial z1^m x^n θ^pt a^pa c2^pc contributes c θ^pt × (its moment on the
        # common powers (1+θ)^{e1} θ^{e2}): univariate integer convolutions, no ring products.
        for m, n, E1, E2 in mns:
            w = weight(m, n, E, E1 - e1, E2 - e2)
            for pt, pa, pc, c in groups[(m, n)]:
                row = rows.get((pa, pc))
                if row is None:
                    row = rows[(pa, pc)] = []
                end = pt + len(w)
                if len(row) < end:
                    row.extend([0] * (end - len(row)))
                row[pt:end] = [r + c * v for r, v in zip(row[pt:end], w)]
        rows = {key: row for key, row in rows.items() if any(row)}
        if rows:
            out[cls] = (rows, e1, e2)
    return scale * 2**E, out


def collision_entry(i, j, gas_k=None, dim=3):
    """C_ij of the module docstring (units ν0, with the factor χ12 (σ12/σ2)² left out), exact.

    gas_k=k ≥ 2: the same entry with the gas distribution f_M S_k(w²) alone (its coefficient
    a_k; Φ2 = f_M[1 + Σ a_k S_k], derive/hcs_sonine.py) instead of (2.14).
    Returns {class: (numerator in QQ[θ, a, c2], E1, E2)}: value = Σ_class num · (1+θ)^{E1} θ^{E2}
    × √(1+θ) (class 0) or θ^{-1/2} (class 1), times `_prefactor(class)`.
    """
    den, parts = _entry_numerators(i, j, gas_k, dim)
    return {cls: (_Rp({(p, pa, pc): QQ(c, den) for (pa, pc), row in rows.items()
                       for p, c in enumerate(row) if c}), e1, e2)
            for cls, (rows, e1, e2) in parts.items()}


def _prefactor(cls, dim=3):
    """(2θ/3) π^{-3} · 4π θ^{3/2} · (π/θ) · π · θ^{-1} · (√π | π): the π's and θ's outside the sums
    (`PREFACTOR` in d dimensions)."""
    pis = sp.sqrt(sp.pi) if cls == 0 else sp.pi
    return PREFACTOR[dim] * S.theta ** sp.Rational(1, 2) * pis


def collision_entry_expr(i, j, dim=3):
    """C_ij as a SymPy expression in θ, a, c2 (χ12 (σ12/σ2)^{d−1} not included)."""
    th = S.theta
    total = sp.Integer(0)
    for cls, (num, e1, e2) in sorted(collision_entry(i, j, None, dim).items()):
        expr = num.as_expr().subs({sp.Symbol("theta"): th, sp.Symbol("a"): S.a, sp.Symbol("c2"): S.c2},
                                  simultaneous=True)
        root = sp.sqrt(1 + th) if cls == 0 else th ** sp.Rational(-1, 2)
        total += _prefactor(cls, dim) * expr * (1 + th) ** e1 * th ** e2 * root
    return total


# --- the single-velocity parts: −ζT∂_T projection and right-hand side ----------------------

def _average(coeffs, dim=3):
    """⟨F⟩ of the module docstring (weight x^{3/2} e^{-x}/Γ(5/2); x^{d/2} e^{-x}/Γ(d/2+1) in d dimensions)."""
    return weight_average(coeffs, velocity_order(dim))


@lru_cache(maxsize=None)
def time_derivative_entry(i, j, dim=3):
    """P_ij = ⟨S_i [(x − 2) S_j − x S_j']⟩: T∂_T of a_j f_{1,M} v S_j(x) at fixed v, with
    a_j ∝ ν0^{-1} ∝ T^{-1/2}, f_{1,M} ∝ T^{-3/2} e^{-x} and T∂_T x = −x (a11).  In d dimensions
    f_{1,M} ∝ T^{-d/2}: (x − (d+1)/2) S_j − x S_j'."""
    order = velocity_order(dim)
    sj = sonine_coefficients(j, order)
    d = [QQ(0)] + [k * c for k, c in enumerate(sj)][1:]          # x S_j'(x)
    shifted = [QQ(0)] + sj                                      # x S_j
    if dim == 3:
        inner = [a - 2 * b - c for a, b, c in zip(shifted, sj + [QQ(0)], d + [QQ(0)])]
    else:
        h = QQ(dim + 1, 2)
        inner = [a - h * b - c for a, b, c in zip(shifted, sj + [QQ(0)], d + [QQ(0)])]
    return _average(poly_mul(sonine_coefficients(i, order), inner), dim)


# σ1(x) of (2.18): Φ1 ∝ 1 + c1 (x² − 5x + 15/4)/4; in d dimensions (x² − (d+2)x + d(d+2)/4)/4.
_SIGMA1 = [QQ(15, 16), QQ(-5, 4), QQ(1, 4)]


def _sigma1(dim):
    return _SIGMA1 if dim == 3 else [QQ(dim * (dim + 2), 16), QQ(-(dim + 2), 4), QQ(1, 4)]


@lru_cache(maxsize=None)
def rhs_entry(i, dim=3):
    """r_i = −⟨S_i (1 + c1 σ1)⟩ as (constant, coefficient of c1)."""
    s = sonine_coefficients(i, velocity_order(dim))
    return -_average(s, dim), -_average(poly_mul(s, _sigma1(dim)), dim)


zeta_star = S.zeta_star


@dataclass(frozen=True)
class GalerkinSystem:
    """M a* = r of order N (module docstring); M, r in θ, a, c1, c2, ζ*, χ12, s12."""
    N: int
    matrix: sp.Matrix
    rhs: sp.Matrix

    def dstar(self):
        """D*[N] = −a_0*/(2θ), exact (use only for small N: a symbolic solve)."""
        a0 = self.matrix.LUsolve(self.rhs)[0]
        return -a0 / (2 * S.theta)


def galerkin_system(N, dim=3) -> GalerkinSystem:
    """The order-N system, exact; entries C_ij from `collision_entry_expr`."""
    M = sp.zeros(N, N)
    r = sp.zeros(N, 1)
    for i in range(N):
        r0, r1 = rhs_entry(i, dim)
        r[i] = sp.Rational(r0.numerator, r0.denominator) + sp.Rational(r1.numerator, r1.denominator) * S.c1
        for j in range(N):
            P = time_derivative_entry(i, j, dim)
            M[i, j] = (-zeta_star * sp.Rational(P.numerator, P.denominator)
                       - S.chi12 * S.s12 ** (dim - 1) * collision_entry_expr(i, j, dim))
    return GalerkinSystem(N, M, r)


# --- the emitted form: well-scaled variables ------------------------------------------------

N_MAX = 10          # highest order emitted into generated/ (the N×N systems to order ten)


def _fraction(c):
    return Fraction(int(c.numerator), int(c.denominator))


# The π's and θ's outside the sums of C_ij: (2θ/d) π^{-d} |S^{d−1}| θ^{d/2} (π/θ)^{(d−1)/2}
# π^{(d−1)/2} θ^{-1} = (8/3)√θ for spheres, 2√θ for disks (times √π or π by class).
PREFACTOR = {3: sp.Rational(8, 3), 2: sp.Integer(2)}


@lru_cache(maxsize=None)
def tau_form(i, j, gas_k=None, dim=3):
    """C_ij = (8/3)√π τ^{-1/2} (1−τ)^{q} Σ c[p, k, r] τ^p a^k c2^r,  τ = θ/(1+θ) ∈ (0, 1).

    Returns (q, {(p, k, r): Fraction}).  Why τ: θ spans many decades (θ ~ μ/γ), and the
    polynomial in θ of `collision_entry` cancels badly in float64 at small and large θ
    (its θ^{-22} prefactor must be compensated by the numerator).  In τ the powers of θ and
    of 1+θ become powers of τ and 1−τ, which are divided out exactly, leaving a polynomial
    on the unit square whose monomials are all ≤ 1 in size (measured in tests/test_galerkin.py).
    """
    den, parts = _entry_numerators(i, j, gas_k, dim)
    if set(parts) != {0}:
        raise RuntimeError(f"C_{i}{j}: unexpected θ^(-1/2) class in the collision integral")
    rows, e1, e2 = parts[0]
    # Integer numerators over the common denominator den throughout; Fractions at the end.
    D = max(max(p for p, c in enumerate(row) if c) for row in rows.values())
    # θ = τ/(1−τ): num(θ) = (1−τ)^{-D} Σ_p c_p τ^p (1−τ)^{D−p}, accumulated as
    # ((c_0 (1−τ) + c_1 τ)(1−τ) + c_2 τ²)(1−τ) + ... (one multiplication by 1−τ a step).
    form = {}
    for key, cs in rows.items():
        t = [0] * (D + 1)
        for p in range(D + 1):
            for m in range(p, 0, -1):                    # t ← t (1 − τ)
                t[m] -= t[m - 1]
            if p < len(cs):
                t[p] += cs[p]
        form[key] = t
    kmin = min(next(m for m, v in enumerate(t) if v) for t in form.values())
    form = {key: t[kmin:] for key, t in form.items()}
    # √θ (prefactor) θ^{e2} (1+θ)^{e1+1/2} (1−τ)^{-D} with θ = τ/(1−τ), 1+θ = 1/(1−τ):
    p_tau = Fraction(1, 2) + e2 + kmin
    q_om = -D - e1 - e2 - 1
    shift = p_tau + Fraction(1, 2)
    if gas_k is not None and shift.denominator == 1 and shift > 0:
        # The gas's S_k terms start at a higher power of τ: keep the common τ^{-1/2} form.
        form = {key: [0] * int(shift) + t for key, t in form.items()}
    elif p_tau != Fraction(-1, 2):
        raise RuntimeError(f"C_{i}{j}: unexpected power τ^{p_tau}")
    while all(sum(t) == 0 for t in form.values()):      # a factor (1−τ): divide it out
        new = {}
        for key, t in form.items():
            s, acc = [], 0
            for v in t[:-1]:
                acc += v
                s.append(acc)
            new[key] = s
        form = new
        q_om += 1
    table = {}
    for (k, r), t in form.items():
        for p, c in enumerate(t):
            if c:
                table[(p, k, r)] = Fraction(c, den)
    return q_om, table


def time_derivative_matrix(N, dim=3):
    return [[Fraction(time_derivative_entry(i, j, dim).numerator, time_derivative_entry(i, j, dim).denominator)
             for j in range(N)] for i in range(N)]


def rhs_table(N, dim=3):
    return [tuple(_fraction(x) for x in rhs_entry(i, dim)) for i in range(N)]


def derive_all(n_max=N_MAX, dim=3):
    """Every entry up to n_max, order by order; returns CPU seconds spent on each new order."""
    seconds = []
    for N in range(1, n_max + 1):
        t = time.process_time()
        for i in range(N):
            for j in range(N):
                if i == N - 1 or j == N - 1:
                    tau_form(i, j) if dim == 3 else tau_form(i, j, None, dim)
        seconds.append(time.process_time() - t)
    return seconds

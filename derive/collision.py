"""The collision-moment engine: exact moments of the Boltzmann(-Lorentz) collision operator.

For distributions of the Sonine form Gaussian × polynomial — (2.14), (2.18), (3.15)-(3.16) —
and a polynomial test function ψ, evaluates the moment (b7)

    I[ψ] = ∫dv1 ∫dv2 Φ1(v1) Φ2(v2) ∫dσ̂ Θ(σ̂·g)(σ̂·g) [ψ(v1'') − ψ(v1)],

with the collision rule (b8) v1'' = v1 − a (σ̂·g) σ̂ (a = μ21(1+α12) for impurity–gas,
a = (1+α22)/2 for gas–gas), g = v1 − v2, in reduced velocities (units of v0).

Method (no 6-D `integrate`):

1. Rotational invariance.  The integrand, once vector indices are contracted, is invariant
   under a common rotation of v1, v2 and σ̂, so the velocity integral does not depend on σ̂:
   ∫dσ̂ → 4π with σ̂ = ẑ.  The step Θ(σ̂·g) becomes the half-space g_z > 0.
2. Then the collision rule and the flux factor touch only the z components: the transverse
   components of v1 and v2 are independent Gaussians (line moments of the moment table,
   moments.py), and the axial pair (v1_z, g_z) is integrated by the change of variables (b11)
   in one dimension (derive/axial.py, the reduction the Sonine systems and the HCS hierarchy
   use too): x = v1 − v2, y = β1 v1 + β2 v2 (the paper's y = θv1* + v2* for β1 = θ, β2 = 1)
   factorizes the Gaussian, β1 v1² + β2 v2² = b x² + c y², b = β1β2/(β1+β2), c = 1/(β1+β2).
3. The integrand is a polynomial in v1_x, v1_y, v2_x, v2_y, v1_z and g_z times the Gaussian:
   every monomial integrates to a rational function of the widths times √π's and the half-
   integer powers b^{-1/2}, c^{-1/2}, collected by class.

The polynomial bookkeeping runs in a sparse polynomial ring over QQ (SymPy's `ring`), with
every non-polynomial coefficient (√θ, 1/T1, ...) replaced by a numbered placeholder, so the
expansion is fast and its result deterministic.
"""
from __future__ import annotations

from functools import lru_cache, reduce
import operator
import random

import sympy as sp
from sympy.polys.rings import ring
from sympy.polys.domains import QQ

from . import symbols as S
from .axial import axial_terms
from .gaussian import (GaussianPolynomial, UnsupportedIntegrand, check_polynomial, components,  # noqa: F401
                       exact_form, gaussian_form)
from .moments import gamma_half, sphere_area


# --- rotational invariance --------------------------------------------------------------

def _cayley(p, q, r):
    """Exact rational rotation matrix (Cayley transform of a rational skew matrix)."""
    K = sp.Matrix([[0, -r, q], [r, 0, -p], [-q, p, 0]])
    I3 = sp.eye(3)
    return (I3 - K).inv() * (I3 + K)


def _cayley2(r):
    """Exact rational rotation of the plane, (I − K)^{-1}(I + K) with K = [[0, −r], [r, 0]]:
    cos φ = (1 − r²)/(1 + r²) rational, so φ/π is irrational (Niven) for r ∉ {0, ±1}."""
    K = sp.Matrix([[0, -r], [r, 0]])
    I2 = sp.eye(2)
    return (I2 - K).inv() * (I2 + K)


# Two rotations about different axes with angles incommensurate with π generate a dense
# subgroup of SO(3); a polynomial invariant under both is invariant under all rotations.  In
# the plane one rotation by an angle incommensurate with π already generates a dense subgroup.
_ROTATIONS = (_cayley(sp.Rational(1, 2), sp.Rational(1, 3), sp.Rational(1, 5)),
              _cayley(sp.Rational(2, 7), sp.Rational(-1, 3), sp.Rational(3, 4)))
ROTATIONS = {3: _ROTATIONS, 2: (_cayley2(sp.Rational(1, 2)),)}


def _contract(p1, psi_val):
    if isinstance(p1, sp.MatrixBase) != isinstance(psi_val, sp.MatrixBase):
        raise UnsupportedIntegrand(
            "the impurity polynomial and the test function must both be scalars or both be "
            f"{p1.shape[0] if isinstance(p1, sp.MatrixBase) else len(psi_val)}-vectors "
            "(a vector moment is the contraction P1(v1)·ψ)")
    if isinstance(p1, sp.MatrixBase):
        return (sp.Matrix(p1).T * sp.Matrix(psi_val))[0, 0]
    return p1 * psi_val


def _check_invariant(fn_of_vectors, vectors, what, trials=3):
    """Rotational invariance by exact evaluation at random rational points (a polynomial
    identity test: a nonzero polynomial vanishes at a random point with negligible chance)."""
    rng = random.Random(20240611)
    expr = fn_of_vectors(*vectors)
    if not isinstance(expr, sp.Basic):
        expr = sp.sympify(expr)
    comps = [c for v in vectors for c in v]
    dim = len(vectors[0])
    params = sorted(expr.free_symbols - set(comps), key=sp.default_sort_key)
    for _ in range(trials):
        vals = [sp.Rational(rng.randint(-9, 9), rng.randint(1, 7)) for _ in comps]
        # Squares, so that square roots of parameters (θ^{3/2}, ...) stay rational.
        pvals = {p: sp.Rational(rng.randint(1, 9), rng.randint(1, 7)) ** 2 for p in params}
        point = [sp.Matrix(vals[dim * i:dim * i + dim]) for i in range(len(vectors))]
        base = expr.xreplace({**dict(zip(comps, vals)), **pvals})
        for R in ROTATIONS[dim]:
            rotated = [c for v in point for c in (R * v)]
            value = expr.xreplace({**dict(zip(comps, rotated)), **pvals})
            if sp.expand(value - base) != 0:
                raise UnsupportedIntegrand(
                    f"{what} is not rotationally invariant; contract vector indices "
                    "(e.g. use v·ψ(v) summed over components) before asking for the moment")


# --- the transverse moments (unit width; the widths come back as powers) ------------------

@lru_cache(maxsize=None)
def _transverse_moment(*ks):
    """∫ v1x^k1 v1y^k2 v2x^k3 v2y^k4 e^{-v1⊥² - v2⊥²} over ℝ⁴ / π² (QQ), or None when it vanishes
    (in d dimensions: the 2(d − 1) transverse components, over ℝ^{2(d−1)} / π^{d−1})."""
    out = QQ(1)
    for k in ks:
        if k % 2:
            return None
        out *= gamma_half(k)[0]
    return out


# --- the engine --------------------------------------------------------------------------

def collision_moment(psi, f1, f2, *, a, v=S.V, w=S.W, truncate=None):
    """Exact moment (b7) of the collision operator, in reduced velocity units.

    psi: test function ψ(v1), scalar or d-vector polynomial in the components of `v`.
    f1:  first-particle distribution Φ1, Gaussian × polynomial in `v` (vector-valued when ψ
         is, e.g. f_{1,M} v of (a3)); or a GaussianPolynomial.
    f2:  second-particle distribution Φ2, scalar Gaussian × polynomial in `w`.
    a:   collision-rule strength of (b8), v1'' = v1 − a(σ̂·g)σ̂.
    truncate: optional (symbols, degree): drop terms of higher total degree in those symbols
         (the paper keeps c1 and c2 to linear order); done during the expansion, which is
         both the paper's rule and much cheaper than truncating afterwards.

    The dimension d is the length of `v` and `w` (3: the paper's spheres, `S.V`, `S.W`; 2: hard
    disks, `S.V2`, `S.W2`): velocities in ℝ^d, σ̂ on the unit sphere S^{d−1}.

    Returns I = ∫dv1∫dv2 Φ1 Φ2 ∫dσ̂ Θ(σ̂·g)(σ̂·g)[ψ(v1'') − ψ(v1)] as an exact SymPy
    expression: a few terms, each a rational function times powers of π and of the
    Gaussian widths.
    """
    if len(v) != len(w) or len(v) not in ROTATIONS:
        raise UnsupportedIntegrand(f"velocities must both have d = 2 or 3 components, got {len(v)}, {len(w)}")
    psi = exact_form(psi, "the test function ψ")
    if not isinstance(f1, GaussianPolynomial):
        f1 = exact_form(f1, "the first distribution")
    if not isinstance(f2, GaussianPolynomial):
        f2 = exact_form(f2, "the second distribution")
    g1 = gaussian_form(f1, v)
    g2 = gaussian_form(f2, w)
    if g2.is_vector:
        raise UnsupportedIntegrand("the second distribution must be scalar")
    check_polynomial(psi, v, "the test function ψ")
    p1, p2 = g1.poly, g2.poly

    def psi_at(u):
        return psi.subs(dict(zip(v, u)), simultaneous=True)

    def p1_at(u):
        return p1.subs(dict(zip(v, u)), simultaneous=True)

    # Invariance of P1(v)·ψ(u) as a function of two vectors, and of P2(w).
    u = sp.Matrix(sp.symbols("u_x u_y u_z", real=True)[:len(v)])
    _check_invariant(lambda vv, uu: _contract(p1_at(vv), psi_at(uu)), (v, u),
                     "the contraction of the impurity polynomial with ψ")
    _check_invariant(lambda ww: p2.subs(dict(zip(w, ww)), simultaneous=True), (w,),
                     "the second distribution's polynomial")
    return _moment_core(psi, p1, p2, g1.width, g2.width, a, v, w, truncate)


def _is_polynomial_atom(e):
    return e.is_Symbol or e.is_Rational


def _hide_nonpolynomial(expr, table):
    """Replace every non-polynomial piece of expr (θ^{3/2}, 1/T1, √2, π, functions) by a
    placeholder symbol recorded in `table`, so that expr becomes a polynomial over QQ."""
    def visit(e):
        if e.is_Rational or e.is_Symbol:
            return e
        if e.is_Add or e.is_Mul:
            return e.func(*[visit(x) for x in e.args])
        if e.is_Pow and e.exp.is_Integer and e.exp > 0:
            return visit(e.base) ** e.exp
        if e.is_Pow and e.exp.is_Rational and e.exp > 1:
            # θ^{3/2} = θ · θ^{1/2}: only the fractional power is hidden, so the powers of θ
            # can still cancel against the denominators.
            whole = sp.floor(e.exp)
            return visit(e.base) ** whole * visit(e.base ** (e.exp - whole))
        if e not in table:
            table[e] = None
        return table_key(e)

    def table_key(e):
        return sp.Symbol(f"_K[{sp.srepr(e)}]")

    return visit(sp.sympify(expr))


def _moment_core(psi, p1, p2, beta1, beta2, a, v, w, truncate):
    dim = len(v)
    nt = dim - 1                       # transverse components per particle
    ng = 2 * nt + 2                    # velocity generators of the ring
    psi_comps = components(psi, dim)
    p1_comps = components(p1, dim)
    table = {}

    def coeffs_of(expr, vec):
        poly = sp.Poly(expr, *vec)
        return [(m, _hide_nonpolynomial(c, table)) for m, c in poly.terms()]

    psi_terms = [coeffs_of(c, v) for c in psi_comps]
    p1_terms = [coeffs_of(c, v) for c in p1_comps]
    p2_terms = coeffs_of(p2, w)
    hidden = [_hide_nonpolynomial(e, table) for e in (beta1, beta2, a)]

    # Ring generators: v1⊥, v2⊥, z1 = v1_z, x = g_z, then every symbol of the coefficients, in
    # canonical order, so that the result does not depend on hashing.
    params = set()
    for terms in psi_terms + p1_terms + [p2_terms]:
        for _, c in terms:
            params |= c.free_symbols
    for h in hidden:
        params |= h.free_symbols
    params = sorted(params, key=sp.default_sort_key)
    transverse_names = ("x", "y")[:nt]
    names = sp.symbols(" ".join([f"_v1{t}" for t in transverse_names] + [f"_v2{t}" for t in transverse_names]
                                + ["_z1", "_gz"]))
    R, *gens = ring(list(names) + params, QQ)
    v1t, v2t = gens[0:nt], gens[nt:2 * nt]
    z1, gz = gens[2 * nt], gens[2 * nt + 1]
    rB1, rB2, ra = (R.from_expr(h) if h != 0 else R.zero for h in hidden)

    trunc_idx, trunc_deg = (), None
    if truncate is not None:
        syms, trunc_deg = truncate
        trunc_idx = tuple(ng + params.index(p) for p in syms if p in params)

    def cut(elem):
        if not trunc_idx:
            return elem
        return R({m: c for m, c in elem.terms() if sum(m[i] for i in trunc_idx) <= trunc_deg})

    def to_ring(terms, args):
        out = R.zero
        for monom, coeff in terms:
            term = R.from_expr(coeff) if not coeff.is_Rational else R(QQ(coeff.p, coeff.q))
            for g, k in zip(args, monom):
                if k:
                    term = term * g**k
            out += term
        return cut(out)

    # σ̂ = ẑ (the last axis): v2_z = v1_z − g_z, and (b8) changes only the z component,
    # v1''_z = v1_z − a g_z.
    v1 = list(v1t) + [z1]
    v2 = list(v2t) + [z1 - gz]
    v1pp = list(v1t) + [z1 - ra * gz]

    P1 = [to_ring(t, v1) for t in p1_terms]
    gain_minus_loss = [to_ring(t, v1pp) - to_ring(t, v1) for t in psi_terms]
    integrand = cut(reduce(operator.add, (cut(P1[i] * gain_minus_loss[i]) for i in range(len(P1)))))
    integrand = cut(integrand * to_ring(p2_terms, v2))

    # Integrate monomial by monomial.  The transverse components give π^{nt}
    # β1^{-nt/2-(Σk1)/2} β2^{-nt/2-(Σk2)/2} × a rational (nt = d − 1 per particle); the axial
    # pair the terms of `axial_terms`, each √π^(1 + [q even]) β2^{m−k} s^{−(m−k)} s^{−(k+1)/2}
    # b^{−(q+1)/2} (s = β1+β2 = 1/c).  A term is filed by its class (b^{-1/2}, c^{-1/2} present,
    # √π count) under the integer powers of β1, β2 and s that are left once b^{−rb/2}
    # c^{−rc/2} is taken out; the final 1/s³ below is put back into those powers.  For odd nt
    # (disks) the half-integer transverse pair (β1β2)^{-1/2} = b^{-1/2} s^{-1/2} is moved into
    # the b and s powers (for spheres, nt = 2, it is the integer β1^{-1}β2^{-1}).
    half_nt, odd_nt = nt // 2, nt % 2
    classes = {}
    for monom, coeff in integrand.terms():
        ks, m, n = monom[0:2 * nt], monom[2 * nt], monom[2 * nt + 1]
        transverse = _transverse_moment(*ks)
        if transverse is None:
            continue
        rest = (0,) * ng + monom[ng:]
        K1, K2 = sum(ks[:nt]), sum(ks[nt:])
        for k, value, q in axial_terms(m, n):
            Q = q + odd_nt
            rb = 1 - Q % 2
            half_b = (Q + 1) // 2                       # b^{−(Q+1)/2} = b^{−rb/2} b^{−half_b}
            powers = (-half_nt - K1 // 2 - half_b,            # β1
                      -half_nt - K2 // 2 + (m - k) - half_b,  # β2
                      -(m - k) - (k + 2) // 2 + half_b + 3)  # s
            root_pi = 2 * nt + 1 + (1 - q % 2)
            bucket = classes.setdefault((rb, 1 - odd_nt, root_pi), {}).setdefault(powers, {})
            bucket[rest] = bucket.get(rest, QQ(0)) + coeff * transverse * value
    total = sp.Integer(0)
    b = beta1 * beta2 / (beta1 + beta2)
    c = 1 / (beta1 + beta2)
    back = {sp.Symbol(f"_K[{sp.srepr(e)}]"): e for e in table}
    sum_b = rB1 + rB2
    for (rb, rc, root_pi) in sorted(classes):
        parts = classes[(rb, rc, root_pi)]
        low = [min(p[i] for p in parts) for i in range(3)]
        num = R.zero
        for powers, d in sorted(parts.items()):
            e1, e2, es = (p - lo for p, lo in zip(powers, low))
            num += R(d) * rB1**e1 * rB2**e2 * sum_b**es
        # value = num · β1^{low0} β2^{low1} s^{low2} × b^{-rb/2} c^{-rc/2} π^{root_pi/2} / s³
        rational = sp.cancel(num.as_expr() * hidden[0] ** low[0] * hidden[1] ** low[1]
                             * (hidden[0] + hidden[1]) ** low[2])
        rational = sp.factor_terms(rational).xreplace(back)
        total += rational * sp.sqrt(sp.pi) ** root_pi * b ** sp.Rational(-rb, 2) * c ** sp.Rational(-rc, 2)
    # ∫dσ̂ over the sphere S^{d−1} (4π, 2π for disks); 1/s³ as in the (b11) form of the result.
    return sphere_area(dim) * total / (beta1 + beta2) ** 3

"""The heavy-intruder (Brownian) limit for hard disks (d = 2): the jump moments of the collision
rule at Fokker–Planck order, for the disks' Sonine gas.

Step 7d of `python -m derive`; emitted into generated/_brownian_2d.py for the heavy-intruder
solver tracerdiff/solvers/brownian.py with dim=2.  The rule is that of derive/brownian.py and
derive/freegas2d.py: Δ = −a (σ̂·g) σ̂ at the rate Θ(σ̂·g)(σ̂·g) dσ̂ f2(v2) d²v2, σ̂ on the unit
circle, rates per n2 σ12 v0, v0 = √(2T/m2), gas Φ2 = π^{-1} e^{-c²}[1 + Σ_{k=2}^{5} a_k L_k^{(0)}(c²)].

Circle integrals (σ̂ = (cos φ, sin φ) in the frame ĝ = (1, 0), x = cos φ > 0):
∫dσ̂ Θ(x) x^k σ̂ = κ_k ĝ, κ_k = ∫_{−π/2}^{π/2} cos^{k+1}φ dφ, and ∫dσ̂ Θ(x) x^k σ̂σ̂ = α_k 1 + β_k ĝĝ,
α_k = ∫ cos^k φ sin²φ dφ, α_k + β_k = ∫ cos^{k+2} φ dφ (`sigma_integrals`: κ_2 = 4/3, α_3 = 4/15,
β_3 = 4/5).  So, as in 3-D,

    A = M_1 = −a κ_2 ⟨|g| g⟩,   B = M_2 = a² ⟨|g| (α_3 g² 1 + β_3 g g)⟩,   ⟨·⟩ = ∫ d²v2 f2 (·),

and with v = c ẑ: A_z = −a c F(c), B_xx = a² P(c), B_zz = a² (P + c² R).

Gas averages.  In 2-D the shell means of |g| over the circle of gas directions are elliptic
integrals, so the 3-D route (shells, then radii) is not taken.  The averages over the unit
Maxwellian π^{-1} e^{-v2²} are built instead from m(v) = ⟨|g|⟩ (derive/freegas2d.py:
(√π/2)[(1 + c²) i0e + c² i1e], i0e, i1e = e^{-z}I0(z), e^{-z}I1(z) at z = c²/2) by the
convolution identity

    ⟨g_i h(g)⟩ = ½ (∂_i + 2 v_i) ⟨h(g)⟩,                                                (G)

(∂_i of ∫ h(g) π^{-1} e^{-(v−g)²} d²g), so ⟨|g| g_i⟩ and ⟨|g| g_i g_j⟩ are (G) applied once and
twice to m: the derivatives of i0e, i1e stay in i0e, i1e (d i0e/dc = c (i1e − i0e),
d i1e/dc = c (i0e − i1e) − 2 i1e/c), so every function is a Laurent polynomial in c linear in
i0e, i1e.  The Sonine terms are temperature derivatives (the Laguerre generating function, as
in freegas2d.loss_rate): a component homogeneous of degree p in g is λ^{−p/2} T_M(√λ c) over the
Maxwellian at λ = 1/(1 − t), and at λ = 1 the λ-derivatives are ∂_λ^n = Π_{j<n}(ϑ − j) with
ϑ = λ∂_λ = −p/2 + ½ c d/dc, so the coefficient of t^k (the a_k term) is
Σ_{n=1}^{k} C(k−1, n−1)/n! ∂_λ^n T (λ − 1 = t/(1 − t)).

Hand checks (`checks`), elastic Maxwellian gas at c → 0: ⟨|g| g⟩ → (3/2)⟨|v2|⟩ v = (3√π/4) v, so
F(0) = κ_2 · 3√π/4 = √π per unit a (the 2-D friction of a heavy disk, 2√π n σ v0 m2/m1 with a →
2 m2/m1 and v0 = √(2T/m2)); B(0) = a² ⟨|v2|³⟩(α_3 + β_3/2) 1 = a² (3√π/4)(2/3), P(0) = √π/2 =
F(0)/2: the fluctuation–dissipation relation at the gas temperature (stationary FP at α = 1:
Φ ∝ exp(−F c²/(a P)) = exp(−μ c²) for a = 2/(1+μ) → 2/μ).  At large c, F → κ_2 c = 4c/3 (the
ballistic drag −a κ_2 |v| v).

Near c = 0 the closed forms cancel (inverse powers of c), so Taylor polynomials in c are emitted
as well (`brownian.SERIES_ORDER` terms; the runtime switches at brownian.SERIES_SWITCH).  The
radial operators and the zero-flux form (Q) are those of derive/brownian.py with dim=2.

Next order.  The third and fourth jump moments (`km_moments`: the five functions T1, T2, N1, U2,
U3 of derive/brownian.py, from the rank-3, 4 circle integrals and ⟨|g| g_x^i g_z^j⟩, i + j ≤ 4, by
(G)) and the radial forms of ∂³·(M_3 f), ∂⁴·(M_4 f) in d = 2 (brownian.km_radial_operators with
dim=2); checked: the circle traces and T1(0) = (α4·5/2 + β4·5/8)⟨|v2|³⟩ by hand.  The runtime adds
them as the first-order perturbation of the 3-D method.
"""
from functools import lru_cache
from math import comb, factorial

import sympy as sp

from . import symbols as S
from .brownian import (KM_NAMES, MOMENT_NAMES, SERIES_ORDER, even_coefficients, km_operators, radial_operators,
                       series_coefficients_kernel, zero_flux_kernel)
from .emit import Kernel
from .laurent import asymptotic_kernel, asymptotic_residuals, closed_coefficients_kernel
from .freegas import GAS
from .zero_test import zero_residual


c = S.c_speed
J0, J1 = S.i0e_z, S.i1e_z
_X, _Z, _R = sp.symbols("x_c z_c r_c", real=True)


@lru_cache(maxsize=None)
def sigma_integrals(k):
    """(κ_k, α_k, β_k) over the half circle x = cos φ > 0 (module docstring)."""
    ph = sp.Symbol("phi", real=True)
    lim = (ph, -sp.pi / 2, sp.pi / 2)
    vec = sp.integrate(sp.cos(ph)**(k + 1), lim)
    perp = sp.integrate(sp.cos(ph)**k * sp.sin(ph)**2, lim)
    par = sp.integrate(sp.cos(ph)**(k + 2), lim)
    return sp.nsimplify(vec), sp.nsimplify(perp), sp.nsimplify(par - perp)


def _d_speed(e, x):
    """d/dx of a Laurent polynomial in x linear in i0e, i1e of z = x²/2 (module docstring)."""
    e = sp.expand(e)
    return sp.expand(sp.diff(e, x) + sp.diff(e, J0) * x * (J1 - J0)
                     + sp.diff(e, J1) * (x * (J0 - J1) - 2 * J1 / x))


def _d_cart(e, xi):
    """∂_i in the plane (x_c, z_c) of an expression in x_c, z_c and radial functions of r_c
    (r_c, i0e, i1e at z = r_c²/2): ∂_i r = x_i/r."""
    return sp.expand(sp.diff(e, xi) + xi / _R * _d_speed(e, _R))


def _conv(e, xi):
    """(G): ⟨g_i h⟩ = ½(∂_i + 2 v_i)⟨h⟩ over the unit Maxwellian."""
    return sp.expand((_d_cart(e, xi) + 2 * xi * e) / 2)


def mean_distance():
    """m = ⟨|g|⟩ over π^{-1} e^{-v2²} at speed r_c (derive/freegas2d.py, in i0e, i1e)."""
    return sp.sqrt(sp.pi) / 2 * ((1 + _R**2) * J0 + _R**2 * J1)


def _axis(e):
    """An expression of (x_c, z_c, r_c) at v = c ẑ."""
    return sp.expand(e.subs({_X: 0}).subs({_Z: c, _R: c}))


@lru_cache(maxsize=None)
def maxwellian_tensors():
    """⟨|g| g_z⟩, ⟨|g| g_x²⟩, ⟨|g| g_z²⟩ at v = c ẑ over the unit Maxwellian (by (G))."""
    m = mean_distance()
    gz = _conv(m, _Z)
    gx = _conv(m, _X)
    return _axis(gz), _axis(_conv(gx, _X)), _axis(_conv(gz, _Z))


def _sonine(component, degree):
    """The Sonine-gas average of a component homogeneous of degree `degree` in g, from its
    unit-Maxwellian value (module docstring: the a_k term is the t^k coefficient)."""
    p = sp.Rational(-degree, 2)
    derivs = [sp.expand(component)]            # ∂_λ^n T at λ = 1
    cur = [sp.expand(component)]               # Π_{j<n}(ϑ − j) T, built one factor at a time
    for n in range(1, len(GAS) + 2):
        prev = cur[-1]
        nxt = sp.expand(p * prev + c * _d_speed(prev, c) / 2 - (n - 1) * prev)
        cur.append(nxt)
        derivs.append(nxt)
    total = sp.expand(component)
    for k, ak in enumerate(GAS, start=2):
        coef = sum(sp.Rational(comb(k - 1, n - 1), factorial(n)) * derivs[n] for n in range(1, k + 1))
        total += ak * sp.expand(coef)
    return sp.expand(total)


@lru_cache(maxsize=None)
def maxwellian_moment(i, j):
    """⟨|g| g_x^i g_z^j⟩ at v = c ẑ over the unit Maxwellian: (G) applied i times along x and j
    times along z to m (the operators commute)."""
    e = mean_distance()
    for _ in range(i):
        e = _conv(e, _X)
    for _ in range(j):
        e = _conv(e, _Z)
    return _axis(e)


@lru_cache(maxsize=None)
def moments():
    """(F, P, R) for the disks' Sonine gas: Laurent polynomials in c linear in i0e, i1e."""
    kap = sigma_integrals(2)[0]
    _, al, be = sigma_integrals(3)
    tz, txx, tzz = maxwellian_tensors()
    Az = -kap * _sonine(tz, 2)                     # per unit a
    Sxx, Szz = _sonine(txx, 3), _sonine(tzz, 3)
    Bxx = al * (Sxx + Szz) + be * Sxx
    Bzz = al * (Sxx + Szz) + be * Szz
    F = sp.expand(-Az / c)
    P = sp.expand(Bxx)
    R = sp.expand((Bzz - Bxx) / c**2)
    return F, P, R


@lru_cache(maxsize=None)
def _bessel_series(n_terms):
    """Power series in c of i0e, i1e at z = c²/2, to c^(2 n_terms) (exact rationals, Poly
    arithmetic: expanding the products as expressions costs seconds): e^{-z} = Σ (−c²/2)^k/k!,
    I0(z) = Σ (c²/4)^{2k}/(k!)², I1(z) = Σ (c²/4)^{2k+1}/(k!(k+1)!)."""
    x2 = sp.Symbol("c2_series")
    N = n_terms
    ez = sp.Poly([sp.Rational((-1)**k, 2**k * sp.factorial(k)) for k in reversed(range(N + 1))], x2)
    i0 = sp.Poly.from_dict({(2 * k,): sp.Rational(1, 16**k * sp.factorial(k)**2)
                            for k in range(N // 2 + 1)}, x2)
    i1 = sp.Poly.from_dict({(2 * k + 1,): sp.Rational(1, 4**(2 * k + 1) * sp.factorial(k) * sp.factorial(k + 1))
                            for k in range(N // 2 + 1)}, x2)

    def in_c(p):
        return sp.Poly.from_dict({(2 * k,): co for (k,), co in (p * ez).terms() if k <= N}, c)
    return in_c(i0), in_c(i1)


def series(expr, order=SERIES_ORDER):
    """Taylor coefficients c^0 … c^(2 order − 2) of a Laurent polynomial in c linear in i0e, i1e
    (even in c: checked), exact rationals times powers of √π; the inverse powers must cancel."""
    e = sp.expand(expr)
    low = min(sp.Poly(e * c**40, c, J0, J1).monoms(), key=lambda m: m[0])[0] - 40
    shift = max(0, -low)
    parts = sp.Poly(sp.expand(e * c**shift), J0, J1)
    s0, s1 = _bessel_series(order + shift // 2 + 2)
    total = sp.Poly(0, c, domain=s0.domain)
    for (i, j), co in parts.terms():
        term = sp.Poly(co, c)
        if i:
            term = term * s0
        if j:
            term = term * s1
        total = total + term
    return even_coefficients(total, shift, order, "2-D series")


def _derived_series(co):
    """(f, f', f'') of an even Taylor polynomial f = Σ co_j c^{2j}, each as (coefficients in
    t = c², odd): f' = c Σ 2j co_j t^{j−1}, f'' = Σ 2j(2j − 1) co_j t^{j−1} (no expression
    differentiation: the polynomials have 34 terms with gas-dependent coefficients)."""
    d1 = [2 * j * co[j] for j in range(1, len(co))]
    d2 = [2 * j * (2 * j - 1) * co[j] for j in range(1, len(co))]
    return (co, False), (d1, True), (d2, False)


def _series_expr(co, odd):
    """Σ co_j c^{2j} (× c where odd) as an expression, term by term (no expand)."""
    return sp.Add(*[k * c**(2 * j + odd) for j, k in enumerate(co)])


@lru_cache(maxsize=None)
def moment_forms():
    """The eight functions of brownian.MOMENT_NAMES as closed forms (c, i0e, i1e, gas) and as
    Taylor polynomials in c ((coefficients in t = c², odd) pairs), the series differentiated
    term by term."""
    F, P, R = moments()
    closed = (F, _d_speed(F, c), P, _d_speed(P, c), _d_speed(_d_speed(P, c), c),
              R, _d_speed(R, c), _d_speed(_d_speed(R, c), c))
    fs, ps, rs = (_derived_series(series(e)) for e in (F, P, R))
    ser = (fs[0], fs[1], ps[0], ps[1], ps[2], rs[0], rs[1], rs[2])
    return closed, ser


@lru_cache(maxsize=None)
def checks():
    """Identities (each must be 0): the circle integrals by their traces, F(0) = √π and
    P(0) = F(0)/2 of the elastic Maxwellian gas (module docstring, by hand), F → 4c/3 at large
    c, m(c) = ⟨|g|⟩ against ⟨g⟩·(G) consistency (⟨g⟩ = v: (G) on 1), and the series against
    the closed forms at c = 1/2 and c = 3/2 (60 digits, with Sonine coefficients)."""
    import mpmath as mp
    kap2, _, _ = sigma_integrals(2)
    kap3, al3, be3 = sigma_integrals(3)
    F, P, R = moments()
    zero_gas = {ak: 0 for ak in GAS}
    Fm, Pm, Rm = (e.subs(zero_gas) for e in (F, P, R))
    out = {
        # trace: 2 α_3 + β_3 = ∫ cos³φ dφ = κ_2; zz: α_3 + β_3 = ∫ cos⁵ φ dφ = κ_4
        "circle trace": zero_residual(2 * al3 + be3 - kap2),
        "circle zz": zero_residual(al3 + be3 - sigma_integrals(4)[0]),
        "kappa_2 = 4/3": zero_residual(kap2 - sp.Rational(4, 3)),
        "F(0) = sqrt(pi)": zero_residual(series(Fm, 2)[0] - sp.sqrt(sp.pi)),
        "P(0) = F(0)/2": zero_residual(series(Pm, 2)[0] - sp.sqrt(sp.pi) / 2),
        "(G) on 1: <g> = v": zero_residual(_axis(_conv(sp.Integer(1), _Z)) - c),
    }
    # traces of the rank-3 and rank-4 circle integrals (d = 2): 4α4 + β4 = ∫cos⁵ = κ_4,
    # double trace 8γ5 + 8δ5 + ε5 = ∫cos⁵ = κ_4
    al4, be4, ga5, de5, ep5 = sigma_integrals_high()
    out["circle rank-3 trace"] = zero_residual(4 * al4 + be4 - sigma_integrals(4)[0])
    out["circle rank-4 trace"] = zero_residual(8 * ga5 + 8 * de5 + ep5 - sigma_integrals(4)[0])
    # T1(0) by hand (module docstring of the next order): α4·(5/2)⟨|v|³⟩ + β4·(5/8)⟨|v|³⟩
    T1m = km_moments()[0].subs(zero_gas)
    out["T1(0) by hand"] = zero_residual(series(T1m, 2)[0] - (al4 * sp.Rational(5, 2) + be4 * sp.Rational(5, 8))
                                         * 3 * sp.sqrt(sp.pi) / 4)
    # i_n e(z) ~ (2πz)^{-1/2} (1 − (4n² − 1)/(8z) + (4n² − 1)(4n² − 9)/(2 (8z)²)), z = c²/2
    zz = c**2 / 2
    big = {J: (1 - (4 * n * n - 1) / (8 * zz) + (4 * n * n - 1) * (4 * n * n - 9) / (2 * (8 * zz)**2))
           / sp.sqrt(sp.pi * c**2) for n, J in ((0, J0), (1, J1))}
    y = sp.Symbol("y_inv", positive=True)
    lead = sp.expand((Fm.subs(big) / c).subs(c, 1 / y))          # F/c, a polynomial in y = 1/c
    out["F ~ 4c/3"] = zero_residual(lead.subs(y, 0) - kap2)
    closed, ser = moment_forms()
    kc, ks = km_forms()
    args = (c, *GAS)
    pairs = list(zip(MOMENT_NAMES, closed, ser)) + [(n, e, (co, False)) for n, e, co in zip(KM_NAMES, kc, ks)]
    with mp.workdps(60):
        gas_pt = [mp.mpf(1) / (10 * (k + 3)) for k in range(len(GAS))]
        for name, e1, (co, odd) in pairs:
            for x in (mp.mpf(1) / 2, mp.mpf(3) / 2):
                z = x * x / 2
                vals = dict(zip(args, (x, *gas_pt)))
                v1 = _mp_value(e1, {**vals, J0: mp.exp(-z) * mp.besseli(0, z), J1: mp.exp(-z) * mp.besseli(1, z)})
                v2 = _mp_value(_series_expr(co, odd), vals)
                # the truncation c^(2 SERIES_ORDER)/SERIES_ORDER! is ≈ 1e-26 at c = 3/2
                tol = mp.mpf(10) ** (-30 if x < 1 else -22)
                out[f"series {name} at {x}"] = 0 if abs(v1 - v2) < tol * max(1, abs(v1)) else v1 - v2
    # the large-c expansions against the closed forms at the switch and beyond: within 1e-17
    out.update(asymptotic_residuals(list(zip(MOMENT_NAMES, closed)) + list(zip(KM_NAMES, kc)),
                                    {g: sp.Rational(1, 10 * (k + 3)) for k, g in enumerate(GAS)}))
    return out


# --- the next Kramers–Moyal order in 2-D: the third and fourth jump moments -----------------
#
# As in derive/brownian.py: M_3 = −a³ C_3, M_4 = a⁴ C_4 with
#   C_3 = ⟨α4 |g|³ (δ g)_sym + β4 |g| g g g⟩ = T1 (δ x)_sym + T2 x x x,
#   C_4 = ⟨γ5 |g|⁵ (δδ)_sym + δ5 |g|³ (δ g g)_sym + ε5 |g| g g g g⟩ = N1 (δδ)_sym + U2 (δ x x)_sym + U3 x⁴,
# the circle integrals ∫dσ̂ Θ(x) x⁴ σ̂σ̂σ̂ = α4 (1 ĝ)_sym + β4 ĝĝĝ and ∫dσ̂ Θ(x) x⁵ σ̂σ̂σ̂σ̂ =
# γ5 (1 1)_sym + δ5 (1 ĝĝ)_sym + ε5 ĝĝĝĝ; on the axis v = c ẑ of the plane (x the other axis):
# zxx = T1 c, zzz = 3 T1 c + T2 c³, xxxx = 3 N1, xxzz = N1 + U2 c², zzzz = 3 N1 + 6 U2 c² + U3 c⁴.


@lru_cache(maxsize=None)
def sigma_integrals_high():
    """(α4, β4, γ5, δ5, ε5) from the components in the frame ĝ = ẑ, σ̂ = (sin φ, cos φ), x = cos φ:
    zxx = α4, zzz = 3α4 + β4, xxxx = 3γ5, xxzz = γ5 + δ5, zzzz = 3γ5 + 6δ5 + ε5."""
    ph = sp.Symbol("phi", real=True)
    lim = (ph, -sp.pi / 2, sp.pi / 2)
    sx, sz = sp.sin(ph), sp.cos(ph)

    def half(e):
        return sp.integrate(sp.expand(e), lim)
    al4 = half(sz**4 * sz * sx**2)
    be4 = half(sz**4 * sz**3) - 3 * al4
    ga5 = half(sz**5 * sx**4) / 3
    de5 = half(sz**5 * sx**2 * sz**2) - ga5
    ep5 = half(sz**5 * sz**4) - 3 * ga5 - 6 * de5
    return tuple(sp.nsimplify(v) for v in (al4, be4, ga5, de5, ep5))


def _mx(poly_xz, degree):
    """The Sonine-gas average of |g| × a polynomial in g_x, g_z (homogeneous of `degree` − 1)."""
    gx, gz = sp.symbols("g_x g_z")
    p = sp.Poly(sp.expand(poly_xz), gx, gz)
    tot = sp.Integer(0)
    for (i, j), co in p.terms():
        tot += co * maxwellian_moment(i, j)
    return _sonine(sp.expand(tot), degree)


@lru_cache(maxsize=None)
def km_moments():
    """(T1, T2, N1, U2, U3) of C_3, C_4 (above) for the disks' Sonine gas, Laurent polynomials in
    c linear in i0e, i1e."""
    al4, be4, ga5, de5, ep5 = sigma_integrals_high()
    gx, gz = sp.symbols("g_x g_z")
    g2 = gx**2 + gz**2
    zxx = _mx(al4 * g2 * gz + be4 * gz * gx**2, 4)
    zzz = _mx(3 * al4 * g2 * gz + be4 * gz**3, 4)
    xxxx = _mx(3 * ga5 * g2**2 + 6 * de5 * g2 * gx**2 + ep5 * gx**4, 5)
    xxzz = _mx(ga5 * g2**2 + de5 * g2 * (gx**2 + gz**2) + ep5 * gx**2 * gz**2, 5)
    zzzz = _mx(3 * ga5 * g2**2 + 6 * de5 * g2 * gz**2 + ep5 * gz**4, 5)
    T1 = sp.expand(zxx / c)
    T2 = sp.expand((zzz - 3 * zxx) / c**3)
    N1 = sp.expand(xxxx / 3)
    U2 = sp.expand((xxzz - N1) / c**2)
    U3 = sp.expand((zzzz - 3 * N1 - 6 * U2 * c**2) / c**4)
    return T1, T2, N1, U2, U3


@lru_cache(maxsize=None)
def km_forms():
    """(closed, series) of the five functions of brownian.KM_NAMES: closed forms and Taylor
    coefficients in t = c² (all five are even in c)."""
    closed = km_moments()
    return closed, tuple(series(e) for e in closed)


def _mp_value(expr, values):
    """An expanded sum of monomials (numbers, √π, symbols to integer powers) in mpmath at the
    working precision: a term-by-term fold (lambdify prints each expression first, seconds)."""
    import mpmath as mp

    def val(e):
        if e.is_Symbol:
            return values[e]
        if e.is_Rational:
            return mp.mpf(e.p) / e.q
        if e == sp.pi:
            return mp.pi
        if e.is_Pow:
            return val(e.base) ** (mp.mpf(e.exp.p) / e.exp.q if e.exp.is_Rational else val(e.exp))
        if e.is_Mul:
            return mp.fprod(val(f) for f in e.args)
        if e.is_Add:
            return mp.fsum(val(f) for f in e.args)
        raise TypeError(f"_mp_value: {e!r}")
    return val(sp.expand(expr))


def kernels():
    """The emitted kernels of generated/_brownian_2d.py, after `checks` (refused if one fails):
    the moments as closed forms and Taylor polynomials, the radial Fokker–Planck operators and
    the zero-flux form (Q) in d = 2."""
    bad = {k: v for k, v in checks().items() if v != 0}
    if bad:
        raise AssertionError(f"2-D Brownian-limit identities fail: {bad}")
    closed, ser = moment_forms()
    kc, ks = km_forms()
    return [
        # the jump moments for disks, A_z = −a c F, B_xx = a² P, B_zz = a² (P + c² R), over the
        # bases i0e, i1e = e^{-z} I0(z), e^{-z} I1(z) at z = c²/2
        closed_coefficients_kernel("moments_closed_coefficients", closed, MOMENT_NAMES, (J0, J1)),
        asymptotic_kernel("moments_asymptotic_coefficients", closed, MOMENT_NAMES),
        series_coefficients_kernel("moments_series_coefficients",
                                   [([], co) if odd else (co, []) for co, odd in ser], MOMENT_NAMES),
        # the third and fourth jump moments for disks, M_3 = −a³ [T1 (δ x)_sym + T2 xxx],
        # M_4 = a⁴ [N1 (δδ)_sym + U2 (δ xx)_sym + U3 xxxx]
        closed_coefficients_kernel("km_closed_coefficients", kc, KM_NAMES, (J0, J1)),
        asymptotic_kernel("km_asymptotic_coefficients", kc, KM_NAMES),
        series_coefficients_kernel("km_series_coefficients", [(co, []) for co in ks], KM_NAMES),
        operators_kernel(2),
        km_operators(2),
        zero_flux_kernel(2),
    ]


def operators_kernel(dim):
    """brownian.operators for `dim`: the radial Fokker–Planck operators (k2, k1, k0) for l = 0, 1."""
    syms = [sp.Symbol(n) for n in ("F0", "F1", "P0", "P1", "P2", "R0", "R1", "R2")]
    exprs = []
    for l in (0, 1):
        for part in radial_operators(dim)[l]:
            exprs.extend(part)
    return Kernel("fp_operators", (c, *syms), tuple(e * (1 + 0 * c) for e in exprs),
                  f"(l = 0 drift k2, k1, k0, l = 0 diffusion k2, k1, k0, then the same for l = 1) in d = {dim}:\n"
                  "the radial Fokker–Planck operator k2 Y'' + k1 Y' + k0 Y per unit a (drift) and a²\n"
                  "(diffusion), from the moment values (F, F', P, P', P'', R, R', R'').")

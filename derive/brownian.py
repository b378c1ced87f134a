"""The heavy-intruder (Brownian) limit of the tracer collision operator: the Kramers–Moyal
expansion of the Boltzmann–Lorentz operator, Fokker–Planck order and the next one (the O(1/μ)
correction: the third and fourth jump moments), from the collision rule.

Step 7b of `python -m derive`; emitted into generated/_brownian.py for the heavy-intruder
solver tracerdiff/solvers/brownian.py.

Collision rule (b8), reduced velocities (units v0 = √(2T/m2)): an impurity of velocity v
meeting a gas particle v2 jumps by

    Δ = −a (σ̂·g) σ̂,   g = v − v2,   a = μ21 (1 + α12) = (1 + α12)/(1 + μ),
    at the rate Θ(σ̂·g)(σ̂·g) dσ̂ f2(v2) dv2   (per n2 σ12² v0, as in derive/freegas.py).

A heavy impurity (a → 0) changes its velocity by O(a) per collision, while its thermal speed
is O(μ^{-1/2}) = O(a^{1/2}): the Kramers–Moyal series J[f] = Σ_n (−1)^n/n! ∂^n·(M_n f) in the
jump moments M_n(v) = ∫ rate Δ^{⊗n} ∝ aⁿ is ordered in a^{1/2}, and its first two terms are
the Fokker–Planck operator (Santos & Dufty, Phys. Rev. Lett. 86, 4823 (2001) and PRL 87,
254301 (2001); Brey, Ruiz-Montero & Cubero, Phys. Rev. E 60, 3150 (1999): the Brownian intruder
in a granular gas)

    J_FP[f] = −∂_i (A_i f) + ½ ∂_i ∂_j (B_ij f),   A = M_1,  B = M_2,                     (FP)

with the full speed dependence of A and B kept (the ordered phase puts the intruder at speeds
of the order of the gas thermal speed, where A is far from linear in v).  Here the σ̂
integrals of the rule, ∫dσ̂ Θ(x) x^k σ̂ = 2π/(k+2) ĝ and ∫dσ̂ Θ(x) x^k σ̂σ̂ = α_k 1 + β_k ĝĝ
(x = σ̂·ĝ), give

    A = −a (π/2) ∫ f2 |g| g dv2,   B = a² ∫ f2 |g| (α_3 g² 1 + β_3 g g) dv2,

and with v = c ẑ, the radial (zz) and transverse (xx) parts are shell means over the gas
velocity directions (t = v̂·v̂2; polynomials in t and |g|, integrated in s = |g|) followed by the
Gaussian radial integrals of the Sonine gas split at v2 = c (as for the loss rate in
freegas.py).  The emitted functions are regular at c = 0:

    A_z = −a c F(c),   B_xx = a² P(c),   B_zz = a² (P(c) + c² R(c)),

F the friction rate, P the transverse and P + c²R the longitudinal velocity diffusion.  At
c → 0 (a Maxwellian gas) F(0) = 8√π/3, P(0) = 4√π/3 (... the elastic fluctuation–dissipation
relation P(0) = F(0)/2 at the gas temperature, ½ in the units v0² = 2T/m2), the textbook
friction of a heavy hard sphere (`checks`).

The radial forms of (FP) on f = Φ(c) (l = 0) and on f = Ψ(c) ĉ_z (l = 1) are derived from the
Cartesian operator (`radial_operators`): J_FP = k2 Φ'' + k1 Φ' + k0 Φ with k's in F, P, R and
their derivatives.  Near c = 0 the closed forms (erf, e^{-c²}, inverse powers of c) cancel, so
a Taylor series in c is emitted as well (`SERIES_ORDER` terms), and the runtime switches at
`SERIES_SWITCH`.

Next order.  The third and fourth jump moments (`km_moments`, five functions of c) and the
radial forms of ∂³·(M_3 f), ∂⁴·(M_4 f) (`km_radial_operators`) give the O(1/μ) correction,
applied by the runtime as a first-order perturbation of the Fokker–Planck solution.
"""
from functools import lru_cache

import sympy as sp

from . import symbols as S
from .emit import Kernel
from .laurent import closed_coefficients_kernel
from .freegas import GAS, gas_density, gaussian_split_moment
from .moments import half_line_moment
from .zero_test import zero_residual

c, v, E = S.c_speed, S.v_gas, S.erf_c
SERIES_ORDER = 34            # Taylor terms in c (even powers up to c^(2·SERIES_ORDER − 2)): c^66/33! < 1e-16 at c = 2
SERIES_SWITCH = 2.0          # the runtime uses the series for c < this (documented in the solver)


@lru_cache(maxsize=None)
def sigma_integrals(k):
    """(2π/(k+2), α_k, β_k): ∫dσ̂ Θ(x) x^k σ̂ = 2π/(k+2) ĝ, ∫dσ̂ Θ(x) x^k σ̂σ̂ = α_k 1 + β_k ĝĝ,
    by integration over the hemisphere x = σ̂·ĝ > 0 (azimuth φ: ⟨σ̂_⊥²⟩ = (1 − x²)/2)."""
    x = sp.Symbol("x", positive=True)
    vec = 2 * sp.pi * sp.integrate(x**k * x, (x, 0, 1))
    par = 2 * sp.pi * sp.integrate(x**k * x**2, (x, 0, 1))           # ĝĝ component
    perp = 2 * sp.pi * sp.integrate(x**k * (1 - x**2) / 2, (x, 0, 1))  # ⊥⊥ component
    return sp.nsimplify(vec), sp.nsimplify(perp), sp.nsimplify(par - perp)


def _shell_mean(poly_ts):
    """(1/2)∫_{-1}^{1} P(t, |g|) dt for the gas velocity v2 = v (…, t) on a shell of radius v,
    |g|² = c² + v² − 2cvt: in s = |g| (t = (c² + v² − s²)/(2cv), dt = −s ds/(cv)), for v < c
    ("in", s from c − v to c + v) and v > c ("out", from v − c)."""
    s = sp.Symbol("s_g", positive=True)
    t = sp.Symbol("t_angle", real=True)
    integrand = sp.expand(poly_ts.subs(t, (c**2 + v**2 - s**2) / (2 * c * v)) * s / (c * v))
    prim = sp.integrate(integrand, s)
    out = {}
    for name, lo in (("in", c - v), ("out", v - c)):
        out[name] = sp.expand(sp.cancel((prim.subs(s, c + v) - prim.subs(s, lo)) / 2))
    return out, (s, t)


@lru_cache(maxsize=None)
def _parts():
    """The shell-mean integrands of A_z, B_xx, B_zz per unit a (A) or a² (B), as polynomials in
    t = v̂·ẑ and s = |g| (odd powers of s only: |g| g_z, |g|³, |g| g_z², |g| g_x²)."""
    s = sp.Symbol("s_g", positive=True)
    t = sp.Symbol("t_angle", real=True)
    vec, al, be = sigma_integrals(2)[0], *sigma_integrals(3)[1:]
    gz = c - v * t
    gx2 = v**2 * (1 - t**2) / 2                  # azimuthal mean of g_x² = v2_x²
    return {"A": -vec * s * gz,
            "Bxx": al * s**3 + be * s * gx2,
            "Bzz": al * s**3 + be * s * gz**2}, (s, t)


def _gas_average(poly_ts):
    """∫ d³v2 f2(v2) P(t, |g|) as a function of c (erf(c) → E), f2 the Sonine gas."""
    s = sp.Symbol("s_g", positive=True)
    t = sp.Symbol("t_angle", real=True)
    shell, _ = _shell_mean(poly_ts)
    radial = sp.expand(4 * sp.pi * v**2 * gas_density(v**2) * sp.exp(v**2))   # × e^{-v²}
    return sp.expand(gaussian_split_moment(radial * shell["in"], True) + gaussian_split_moment(radial * shell["out"], False))


@lru_cache(maxsize=None)
def moments():
    """(F, P, R): A_z = −a c F, B_xx = a² P, B_zz = a² (P + c² R), closed forms in c, E =
    erf(c), e^{-c²} and the gas coefficients."""
    parts, _ = _parts()
    Az = _gas_average(parts["A"])
    Bxx = _gas_average(parts["Bxx"])
    Bzz = _gas_average(parts["Bzz"])
    F = sp.expand(-Az / c)
    P = Bxx
    R = sp.expand((Bzz - Bxx) / c**2)
    return F, P, R


def _series(expr, order=SERIES_ORDER):
    """Taylor series in c of a closed form in c, E = erf(c), e^{-c²}: coefficients of c^0 …
    c^(2 order − 2) (the functions are even in c), exact rationals times powers of √π."""
    N = 2 * order + 14                      # inverse powers of c up to c^-13 cancel
    X = sp.Symbol("X_exp")
    # expr = A(c) + B(c) E + C(c) e^{-c²}, A, B, C Laurent polynomials in c: the series as products
    # of polynomials (Poly arithmetic, not expand) after multiplying by c^14
    e = sp.expand(expr.subs(sp.exp(-c**2), X) * c**14)
    parts = sp.Poly(e, E, X)
    gens = (c,)
    erf_s = sp.Poly(sum(sp.Rational((-1)**k, sp.factorial(k) * (2 * k + 1)) * c**(2 * k + 1)
                        for k in range(N // 2 + 2)), c) * (2 / sp.sqrt(sp.pi))
    exp_s = sp.Poly(sum(sp.Rational((-1)**k, sp.factorial(k)) * c**(2 * k) for k in range(N // 2 + 2)), c)
    total = sp.Poly(0, *gens, domain=erf_s.domain)
    for (i, j), co in parts.terms():
        term = sp.Poly(co, *gens)
        if i:
            term = term * erf_s
        if j:
            term = term * exp_s
        total = total + term
    return even_coefficients(total, 14, order, "series")


def even_coefficients(total, shift, order, what):
    """The coefficients of c^0, c^2, … c^(2 order − 2) of the polynomial `total` = c^shift × an even
    Laurent series: the inverse powers must cancel and the odd ones vanish (both checked)."""
    coeffs = {}
    for (p,), co in total.terms():
        k = p - shift
        if k < 0:
            if sp.simplify(co) != 0:
                raise AssertionError(f"{what}: c^{k} does not cancel")
            continue
        if k <= 2 * order - 2:
            coeffs[k] = sp.expand(co)
    odd = [k for k, co in coeffs.items() if k % 2 and co != 0]
    if odd:
        raise AssertionError(f"{what}: odd powers {odd}")
    return [coeffs.get(2 * j, sp.Integer(0)) for j in range(order)]


def _cartesian(dim):
    """The Cartesian coordinates (the last one the axis z > 0), r and the functions of r."""
    xs = sp.symbols("x y", real=True)[:dim - 1]
    z = sp.Symbol("z", positive=True)
    X = (*xs, z)
    r = sp.sqrt(sum(xi**2 for xi in X))
    return X, r, tuple(sp.Function(n) for n in ("Ff", "Pf", "Rf", "Yf"))


def _on_axis(e, X, fns):
    """A Cartesian expression at x = y = 0, z = c, the functions of r and their derivatives as
    the symbols F0, F1, …, Y3."""
    e = e.subs({xi: 0 for xi in X[:-1]}).doit().subs(X[-1], c)
    e = sp.expand(e)
    rep = {}
    for fn, base in zip(fns, ("F", "P", "R", "Y")):
        for k in (3, 2, 1):
            rep[sp.Derivative(fn(c), (c, k))] = sp.Symbol(f"{base}{k}")
        rep[fn(c)] = sp.Symbol(f"{base}0")
    return sp.expand(e.subs(rep))


@lru_cache(maxsize=None)
def radial_operators(dim=3):
    """((k2, k1, k0) for l = 0, (k2, k1, k0) for l = 1): the Fokker–Planck operator (FP) with
    A_i = −a c F(c) ĉ_i, B_ij = a² [P δ_ij + c² R ĉ_i ĉ_j], applied to Φ(c) and to Ψ(c) ĉ_z,
    per unit a (the drift) and a² (the diffusion) separately: J_FP = a·drift + a²·diffusion,
    each a (k2, k1, k0) in F, F', P, P', P'', R, R', R'' (symbols F0, F1, P0, P1, P2, R0, R1,
    R2), from the Cartesian derivatives on the z axis, in `dim` dimensions (2: disks, ĉ_z =
    cos φ, the l = 1 harmonic of the plane)."""
    X, r, (Ff, Pf, Rf, Yf) = _cartesian(dim)
    z = X[-1]
    out = []
    for l in (0, 1):
        f = Yf(r) * (z / r if l else 1)
        drift = -sum(sp.diff(-Ff(r) * X[i] * f, X[i]) for i in range(dim))
        diff = sum(sp.diff(((Pf(r) if i == j else 0) + Rf(r) * X[i] * X[j]) * f, X[i], X[j])
                   for i in range(dim) for j in range(dim)) / 2
        res = []
        for e in (drift, diff):
            e = _on_axis(e, X, (Ff, Pf, Rf, Yf))
            Y = [sp.Symbol(f"Y{k}") for k in range(4)]
            ks = tuple(sp.factor(e.coeff(Y[k])) for k in (2, 1, 0))
            assert sp.expand(e - sum(k * Yk for k, Yk in zip(ks, (Y[2], Y[1], Y[0])))) == 0
            res.append(ks)
        out.append(tuple(res))
    return tuple(out)


_SHIFT = (("F0", "F1"), ("P0", "P1"), ("P1", "P2"), ("R0", "R1"), ("R1", "R2"))


def _d_values(e):
    """d/dc of an expression in c and the moment values (F0 → F1, P0 → P1, …), which must not
    need a derivative beyond those of MOMENT_NAMES."""
    for name in ("F1", "P2", "R2"):
        if e.has(sp.Symbol(name)):
            raise AssertionError(f"d/dc needs the derivative of {name}")
    return sp.expand(sp.diff(e, c) + sum(sp.diff(e, sp.Symbol(a)) * sp.Symbol(b) for a, b in _SHIFT))


@lru_cache(maxsize=None)
def zero_flux_form(dim=3):
    """(B, B', B'', HF, HF', HR, HR'): the HCS equation (ζ*/2)∇·(cΦ) = s J_FP[Φ] (l = 0) in
    `dim` dimensions has zero radial flux, s [A_z Φ − ½ ∂_j(B_zj Φ)] + (ζ*/2) c Φ = 0 on the z
    axis, i.e. (B Φ)' = −c H Φ with H = HF/a + HR − ζ*/(s a²) (the quadrature (Q) of the
    runtime), from the Cartesian flux; checked: its divergence is the l = 0 operator of
    `radial_operators` (J_FP = −c^{1−d} (c^{d−1} flux)')."""
    X, r, (Ff, Pf, Rf, Yf) = _cartesian(dim)
    z = X[-1]
    f = Yf(r)
    drift = -Ff(r) * z * f                                     # A_z Φ per unit a
    diff = -sum(sp.diff(((Pf(r) if j == dim - 1 else 0) + Rf(r) * z * X[j]) * f, X[j])
                for j in range(dim)) / 2                       # −½ ∂_j (B_zj Φ) per unit a²
    d0 = _on_axis(drift, X, (Ff, Pf, Rf, Yf))
    dd = _on_axis(diff, X, (Ff, Pf, Rf, Yf))
    Y0, Y1 = sp.Symbol("Y0"), sp.Symbol("Y1")
    e1, e0 = dd.coeff(Y1), dd.coeff(Y0)
    f0 = d0.coeff(Y0)
    assert sp.expand(dd - e1 * Y1 - e0 * Y0) == 0 and sp.expand(d0 - f0 * Y0) == 0
    B = sp.expand(-2 * e1)
    dB = _d_values(B)
    HF = sp.expand(-2 * f0 / c)
    HR = sp.expand(-(2 * e0 + dB) / c)
    # the divergence of the flux (drift per a, diffusion per a²) against the l = 0 operator
    for flux, (k2, k1, k0) in (((f0, 0), radial_operators(dim)[0][0]), ((e0, e1), radial_operators(dim)[0][1])):
        a0, a1 = flux
        Y2 = sp.Symbol("Y2")
        jfp = k2 * Y2 + k1 * Y1 + k0 * Y0
        flux_e = a0 * Y0 + a1 * Y1
        div = sp.expand(_d_values(flux_e) + sp.diff(flux_e, Y0) * Y1 + sp.diff(flux_e, Y1) * Y2
                        + (dim - 1) * flux_e / c)
        assert sp.expand(jfp + div) == 0, f"zero-flux form: divergence is not the l = 0 operator (d = {dim})"
    return B, dB, _d_values(dB), HF, _d_values(HF), HR, _d_values(HR)


def _with_derivatives(F, P, R):
    """(F, F', P, P', P'', R, R', R'') from closed forms in E = erf(c): dE/dc = 2 e^{-c²}/√π."""
    def d(e):
        return sp.expand(sp.diff(e.subs(E, sp.erf(c)), c).subs(sp.erf(c), E))
    return (F, d(F), P, d(P), d(d(P)), R, d(R), d(d(R)))


MOMENT_NAMES = ("F", "dF", "P", "dP", "d2P", "R", "dR", "d2R")


@lru_cache(maxsize=None)
def moment_forms():
    """The eight functions of MOMENT_NAMES as closed forms (c, E, gas) and as Taylor
    polynomials in c (exact coefficients), the series differentiated term by term."""
    F, P, R = moments()
    closed = _with_derivatives(F, P, R)
    series = []
    for e in (F, P, R):
        co = _series(e)
        poly = sum(k * c**(2 * j) for j, k in enumerate(co))
        series.append(poly)
    Fs, Ps, Rs = series
    ser = (Fs, sp.diff(Fs, c), Ps, sp.diff(Ps, c), sp.diff(Ps, c, 2), Rs, sp.diff(Rs, c), sp.diff(Rs, c, 2))
    return closed, tuple(sp.expand(e) for e in ser)


@lru_cache(maxsize=None)
def checks():
    """Identities (each must be 0): the σ̂ integrals by their traces, the Maxwellian-gas
    small-speed limits F(0) = 8√π/3 · ½ per unit a (the heavy hard-sphere friction
    (8/3)√(π) n σ² v0 m2/m1 with a → 2 m2/m1), the elastic fluctuation–dissipation relation
    P(0) = F(0)/2, the large-c
    limits F → π c/2 (a fast intruder: −a (π/2)|v| v, the ballistic drag), the series against
    the closed forms at c = 1/2 (60 digits) and the l = 0 radial operator as the divergence
    form c^{-2}(c³ F Φ)'."""
    vec, al, be = sigma_integrals(3)[0], *sigma_integrals(3)[1:]
    F, P, R = moments()
    closed, ser = moment_forms()
    zero_gas = {ak: 0 for ak in GAS}
    Fm, Pm, Rm = (e.subs(zero_gas) for e in (F, P, R))
    al4, be4, ga5, de5, ep5 = sigma_integrals_high()
    out = {
        # traces of the rank-3 and rank-4 σ̂ integrals: ∫Θ x⁴ σ̂ (σ̂·σ̂) = 2π/6 ĝ, ∫Θ x⁵ (σ̂·σ̂)² = 2π/6
        "sigma3 trace": zero_residual(5 * al4 + be4 - 2 * sp.pi / 6),
        "sigma4 trace": zero_residual(15 * ga5 + 10 * de5 + ep5 - 2 * sp.pi / 6),
        "sigma trace": zero_residual(3 * al + be - 2 * sp.pi / 4),
        "sigma zz": zero_residual(al + be - 2 * sp.pi / 6),
        "F(0) = 4 sqrt(pi)/3": zero_residual(_series(Fm, 2)[0] - 4 * sp.sqrt(sp.pi) / 3),
        "P(0) = F(0)/2": zero_residual(_series(Pm, 2)[0] - 2 * sp.sqrt(sp.pi) / 3),
    }
    big = sp.limit((Fm.subs(E, 1) - sp.pi * c / 2) / c, c, sp.oo)
    out["F ~ pi c/2"] = zero_residual(big)
    Y = sp.Function("Y")
    k2, k1, k0 = radial_operators()[0][0]
    FF = sp.Function("FF")
    form = {sp.Symbol("F0"): FF(c), sp.Symbol("F1"): sp.diff(FF(c), c)}
    lhs = (k2 * sp.diff(Y(c), c, 2) + k1 * sp.diff(Y(c), c) + k0 * Y(c)).subs(form)
    out["l=0 drift divergence form"] = zero_residual(sp.simplify(lhs - sp.diff(c**3 * FF(c) * Y(c), c) / c**2))
    import mpmath as mp
    with mp.workdps(60):
        pt = {c: sp.Rational(1, 2), **{ak: sp.Rational(1, 10 * (k + 3)) for k, ak in enumerate(GAS)}}
        kc, ks = km_forms()
        pairs = list(zip(MOMENT_NAMES, closed, ser)) + list(zip(KM_NAMES, kc, ks))
        args = (c, *GAS)
        x = [mp.mpf(1) / 2] + [mp.mpf(1) / (10 * (k + 3)) for k in range(len(GAS))]
        for name, e1, e2 in pairs:
            v1 = sp.lambdify(args, e1.subs(E, sp.erf(c)), modules="mpmath")(*x)
            v2 = sp.lambdify(args, e2, modules="mpmath")(*x)
            out[f"series {name}"] = 0 if abs(v1 - v2) < 1e-30 * max(1, abs(v1)) else v1 - v2
    return out


def kernels():
    """The emitted kernels of generated/_brownian.py: the eight moment functions as closed forms
    (for c ≥ SERIES_SWITCH) and as Taylor polynomials (for c below), after `checks`."""
    bad = {k: v for k, v in checks().items() if v != 0}
    if bad:
        raise AssertionError(f"Brownian-limit identities fail: {bad}")
    closed, ser = moment_forms()
    kc, ks = km_forms()
    # the third and fourth jump moments M_3 = −a³ [T1 (δ x)_sym + T2 xxx], M_4 = a⁴ [N1 (δδ)_sym +
    # U2 (δ xx)_sym + U3 xxxx]; the moments A_z = −a c F, B_xx = a² P, B_zz = a² (P + c² R)
    specials = (E, X_GAUSS)
    return [
        closed_coefficients_kernel("km_closed_coefficients", _gaussian_symbol(kc), KM_NAMES, specials),
        series_coefficients_kernel("km_series_coefficients", [_parities(e) for e in ks], KM_NAMES),
        closed_coefficients_kernel("moments_closed_coefficients", _gaussian_symbol(closed), MOMENT_NAMES, specials),
        series_coefficients_kernel("moments_series_coefficients", [_parities(e) for e in ser], MOMENT_NAMES),
    ]


X_GAUSS = sp.Symbol("gauss_c")       # e^{-c²} as a basis of the closed forms (`closed_coefficients_kernel`)


def _gaussian_symbol(exprs):
    """The closed forms with e^{-c²} as the symbol X_GAUSS (refused if another function of c is left)."""
    out = tuple(sp.expand(e).subs(sp.exp(-c**2), X_GAUSS) for e in exprs)
    for e in out:
        if e.has(sp.exp) or any(f.has(c) for f in e.atoms(sp.Function)):
            raise ValueError(f"a closed form has a function of c besides erf(c), e^(-c²): {e}")
    return out


@lru_cache(maxsize=None)
def km_forms():
    """(closed, series) of the five functions of KM_NAMES."""
    closed = km_moments()
    series = tuple(sp.expand(sum(k * c**(2 * j) for j, k in enumerate(_series(e)))) for e in closed)
    return closed, series


def _parities(e):
    """(even, odd): a polynomial in c as E(t) + c O(t), t = c², the coefficient lists of E and O."""
    p = sp.Poly(e, c)
    deg = p.degree()
    even = [sp.Integer(0)] * (deg // 2 + 1)
    odd = [sp.Integer(0)] * (deg // 2 + 1)
    for (k,), v in p.terms():
        (odd if k % 2 else even)[k // 2] += v
    return even, odd


def series_coefficients_kernel(name, parts, names):
    """A kernel of the gas coefficients alone returning the Taylor coefficients of the functions
    `names` below SERIES_SWITCH, each given as (even, odd) coefficient lists in t = c² (f = E(t) +
    c O(t)), flat in the order (function, parity, power), zero-padded to one length K: the runtime
    evaluates all of them in one Horner pass over an array (`solvers/brownian.py`), computing the
    coefficients once per gas (one call per point, not one per speed array: the shell and its
    range take ~16 evaluations of a point's moments)."""
    K = max(len(co) for pair in parts for co in pair)
    flat = []
    for pair in parts:
        for co in pair:
            flat += list(co) + [sp.Integer(0)] * (K - len(co))
    doc = (f"Taylor coefficients of ({', '.join(names)}) for c < SERIES_SWITCH: f = E(t) + c O(t),\n"
           f"t = c²; flat in the order (function, E then O, power t^0 … t^{K - 1}), {len(parts)} × 2 × {K}.")
    return Kernel(name, tuple(GAS), tuple(flat), doc, reference=tuple(flat))


KM_OPERATOR_SLOTS = (("p", 4), ("q", 4), ("u", 5), ("v", 5), ("w", 5))


def km_operators(dim=3):
    """The radial forms of ∂³·(C_3 f) and ∂⁴·(C_4 f) for l = 0, 1 (`km_radial_operators`), as a
    kernel of c: for each l, the coefficients of p0 … p3, q0 … q3, u0 … u4, v0 … v4, w0 … w4
    (the k-th derivative of p = T1 Y, q = T2 Y, u = N1 Y, v = U2 Y, w = U3 Y); in `dim`
    dimensions."""
    ops = km_radial_operators(dim)
    exprs = []
    for l in (0, 1):
        three, four = ops[l]
        both = {**three, **four}
        for name, nk in KM_OPERATOR_SLOTS:
            exprs.extend(both.get((name, k), sp.Integer(0)) * (1 + 0 * c) for k in range(nk))
    return Kernel("km_operators", (c,), tuple(exprs),
                  "For l = 0 then l = 1: the coefficients of p0…p3, q0…q3, u0…u4, v0…v4, w0…w4 in the\n"
                  "radial forms of ∂³·(C_3 f) and ∂⁴·(C_4 f) (derive/brownian.py), 23 per l"
                  + ("." if dim == 3 else f", d = {dim}."))


def operators():
    """The radial Fokker–Planck operators, per unit a (drift) and a² (diffusion): for l = 0, 1
    the coefficients (k2, k1, k0) of Y'', Y', Y, as a kernel of the eight moment values."""
    syms = [sp.Symbol(n) for n in ("F0", "F1", "P0", "P1", "P2", "R0", "R1", "R2")]
    ops = radial_operators()
    exprs = []
    for l in (0, 1):
        for part in ops[l]:
            exprs.extend(part)
    return Kernel("fp_operators", (c, *syms), tuple(exprs),
                  "(l = 0 drift k2, k1, k0, l = 0 diffusion k2, k1, k0, then the same for l = 1): the\n"
                  "radial Fokker–Planck operator k2 Y'' + k1 Y' + k0 Y per unit a (drift) and a²\n"
                  "(diffusion), from the moment values (F, F', P, P', P'', R, R', R'').")


def zero_flux_kernel(dim):
    """The zero-flux form (Q) in `dim` dimensions (brownian.zero_flux_form)."""
    syms = [sp.Symbol(n) for n in ("F0", "F1", "P0", "P1", "P2", "R0", "R1", "R2")]
    return Kernel("zero_flux", (c, *syms), tuple(e * (1 + 0 * c) for e in zero_flux_form(dim)),
                  f"(B, B', B'', HF, HF', HR, HR') in d = {dim}: the HCS's zero radial flux (Q),\n"
                  "(B Φ)' = −c H Φ with H = HF/a + HR − ζ*/(s a²), B the radial velocity diffusion per a²,\n"
                  "from the moment values (F, F', P, P', P'', R, R', R'').")


# --- the next Kramers–Moyal order: the third and fourth jump moments -------------------------
#
# J_3 + J_4 = −(1/3!) ∂³·(M_3 f) + (1/4!) ∂⁴·(M_4 f), M_n = (−a)ⁿ ∫ f2 |g|^{n+1} ∫dσ̂ Θ(x) x^{n+1} σ̂^{⊗n},
# both O(a) relative to the Fokker–Planck terms for an impurity distribution of width
# O(μ^{-1/2}) (the O(1/μ) correction; the next ones, n = 5, 6, are O(1/μ²)).  Axial symmetry
# about v = c ẑ leaves, per a³ and a⁴,
#   C_3 = T1 (δ x)_sym + T2 x x x,              M_3 = −a³ C_3,   (δ x)_sym: 3 terms,
#   C_4 = N1 (δ δ)_sym + U2 (δ x x)_sym + U3 x x x x,  M_4 = a⁴ C_4,  3 and 6 terms,
# x the impurity velocity (|x| = c), five functions of c regular at 0 (`km_moments`).

KM_NAMES = ("T1", "T2", "N1", "U2", "U3")


@lru_cache(maxsize=None)
def sigma_integrals_high():
    """(α4, β4) of ∫dσ̂ Θ(x) x⁴ σ̂σ̂σ̂ = α4 (1 ĝ)_sym + β4 ĝĝĝ and (γ5, δ5, ε5) of
    ∫dσ̂ Θ(x) x⁵ σ̂σ̂σ̂σ̂ = γ5 (1 1)_sym + δ5 (1 ĝĝ)_sym + ε5 ĝĝĝĝ, from components in the frame
    ĝ = ẑ (σ̂ = (√(1−x²) cos φ, √(1−x²) sin φ, x))."""
    x, ph = sp.Symbol("x", positive=True), sp.Symbol("phi", real=True)
    sx, sy, sz = sp.sqrt(1 - x**2) * sp.cos(ph), sp.sqrt(1 - x**2) * sp.sin(ph), x

    def hemi(e):
        return sp.integrate(sp.integrate(sp.expand(e), (ph, 0, 2 * sp.pi)), (x, 0, 1))
    zzz, zxx = hemi(x**4 * sz**3), hemi(x**4 * sz * sx**2)
    al4 = zxx
    be4 = zzz - 3 * al4
    xxyy, xxzz, zzzz = hemi(x**5 * sx**2 * sy**2), hemi(x**5 * sx**2 * sz**2), hemi(x**5 * sz**4)
    ga5 = xxyy
    de5 = xxzz - ga5
    ep5 = zzzz - 3 * ga5 - 6 * de5
    # the isotropic forms are consistent: the xxxx component is 3 γ5
    assert sp.simplify(hemi(x**5 * sx**4) - 3 * ga5) == 0
    return tuple(sp.nsimplify(v) for v in (al4, be4, ga5, de5, ep5))


@lru_cache(maxsize=None)
def km_moments():
    """(T1, T2, N1, U2, U3) of C_3, C_4 (above) as closed forms in c, E = erf(c), e^{-c²} and the
    gas coefficients: components at v = c ẑ (g = v − v2, azimuthal means over v2 of g_x² =
    p²/2, g_x² g_y² = p⁴/8, p² = v²(1 − t²)), then the shell and radial means."""
    s = sp.Symbol("s_g", positive=True)
    t = sp.Symbol("t_angle", real=True)
    al4, be4, ga5, de5, ep5 = sigma_integrals_high()
    gz = c - v * t
    p2 = v**2 * (1 - t**2)
    gx2, gx2gy2 = p2 / 2, p2**2 / 8
    zxx = _gas_average(al4 * s**3 * gz + be4 * s * gz * gx2)
    zzz = _gas_average(3 * al4 * s**3 * gz + be4 * s * gz**3)
    xxyy = _gas_average(ga5 * s**5 + de5 * s**3 * 2 * gx2 + ep5 * s * gx2gy2)
    xxzz = _gas_average(ga5 * s**5 + de5 * s**3 * (gz**2 + gx2) + ep5 * s * gx2 * gz**2)
    zzzz = _gas_average(3 * ga5 * s**5 + 6 * de5 * s**3 * gz**2 + ep5 * s * gz**4)
    T1 = sp.expand(zxx / c)
    T2 = sp.expand((zzz - 3 * zxx) / c**3)
    N1 = xxyy
    U2 = sp.expand((xxzz - xxyy) / c**2)
    U3 = sp.expand((zzzz - 3 * xxyy - 6 * (xxzz - xxyy)) / c**4)
    return T1, T2, N1, U2, U3


@lru_cache(maxsize=None)
def km_radial_operators(dim=3):
    """For l = 0, 1: the radial forms of ∂³·(C_3 f) and ∂⁴·(C_4 f), f = Y(c) (l = 0) or Y(c) ĉ_z
    (l = 1), as linear forms in p = T1 Y, q = T2 Y (third order) and u = N1 Y, v = U2 Y,
    w = U3 Y (fourth order) and their derivatives: dicts {(name, k): coefficient in c}.

    The operator is homogeneous under x → λx, so the coefficient of the k-th derivative of a
    function multiplying a tensor of degree m in x is a_k c^{k+m−n} (n the order): the a_k
    follow from the Cartesian operator applied to that function = r^j (l = 0, j even) or
    r^j ĉ_z (l = 1, j odd), polynomials in x, y, z, on the z axis, where it gives
    c^{j+m−n} Σ_k a_k j(j−1)…(j−k+1)."""
    import itertools
    x, y, z = sp.symbols("x y z", real=True)
    X = (x, y, z) if dim == 3 else (x, z)
    rho = sum(xi**2 for xi in X)

    def d(i, j):
        return 1 if i == j else 0

    def tensors(order):
        """The tensors of C_3 (order 3) or C_4 (order 4): (name, degree in x, components)."""
        if order == 3:
            return (("p", 1, lambda i, j, k: d(i, j) * X[k] + d(i, k) * X[j] + d(j, k) * X[i]),
                    ("q", 3, lambda i, j, k: X[i] * X[j] * X[k]))
        return (("u", 0, lambda i, j, k, l: d(i, j) * d(k, l) + d(i, k) * d(j, l) + d(i, l) * d(j, k)),
                ("v", 2, lambda i, j, k, l: (d(i, j) * X[k] * X[l] + d(i, k) * X[j] * X[l] + d(i, l) * X[j] * X[k]
                                            + d(j, k) * X[i] * X[l] + d(j, l) * X[i] * X[k] + d(k, l) * X[i] * X[j])),
                ("w", 4, lambda i, j, k, l: X[i] * X[j] * X[k] * X[l]))

    def apply(order, comp, fn):
        tot = sp.Poly(0, *X)
        # symmetric tensor, commuting derivatives: each index multiset once, times its count
        for idx in itertools.combinations_with_replacement(range(dim), order):
            mult = sp.factorial(order) / sp.Mul(*[sp.factorial(idx.count(i)) for i in range(dim)])
            e = comp(*idx) * fn
            if e != 0:
                tot += sp.Poly(e, *X).diff(*[(X[i], idx.count(i)) for i in range(dim) if idx.count(i)]) * mult
        # on the z axis: the terms free of x and y
        return sp.Add(*(co * z**m[-1] for m, co in tot.terms() if not any(m[:-1])))

    out = []
    for l in (0, 1):
        per_l = []
        for order in (3, 4):
            coeffs = {}
            for name, m, comp in tensors(order):
                js = [2 * t + l for t in range(order + 1)]        # even (l = 0) or odd (l = 1) powers
                a = sp.symbols(f"a0:{order + 1}")
                eqs = []
                for j in js:
                    fn = rho**((j - l) // 2) * (z if l else 1)     # r^j (l = 0) or r^{j−1} z = r^j ĉ_z
                    val = sp.expand(apply(order, comp, fn).subs(z, c) / c**(j + m - order))
                    ff = [sp.ff(j, k) for k in range(order + 1)]
                    eqs.append(sp.Eq(sum(ak * fk for ak, fk in zip(a, ff)), val))
                sol = sp.solve(eqs, a, dict=True)[0]
                for k in range(order + 1):
                    if sol[a[k]] != 0:
                        coeffs[(name, k)] = sp.nsimplify(sol[a[k]]) * c**(k + m - order)
            per_l.append(coeffs)
        out.append(tuple(per_l))
    return tuple(out)
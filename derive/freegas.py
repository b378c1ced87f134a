"""The tracer collision operator as a speed kernel: the free-gas scattering kernel.

Step 7 of `python -m derive`; emitted into generated/_freegas.py for the tail-resolving
solver tracerdiff/exact.py (the speed kernel of the Boltzmann–Lorentz operator without Sonine
truncation of the impurity).

Collision rule (b8), reduced velocities (units v0 = √(2T/m2)): an impurity of velocity v'
meeting a gas particle v2 leaves with

    v = v' − a (σ̂·g') σ̂,   g' = v' − v2,   a = μ21 (1 + α12),   rate Θ(σ̂·g')(σ̂·g') dσ̂ dv2 f2(v2),

per unit n2 σ12² (the Boltzmann–Lorentz operator J12 of (2.16), (3.1) with the restituting
Jacobian α12^{-2} absorbed: this is the transition-rate, i.e. gain-from-v', form).  The rule
depends on μ and α12 only through a, and a = 2/(1 + μ_eff) is the elastic rule (α12 = 1) of
an impurity of mass ratio μ_eff = 2(1+μ)/(1+α12) − 1: the effective-mass identity.  The
kernel is the hard-sphere free-gas kernel of neutron thermalization (Wigner & Wilkins 1944)
for that mass, over a gas that need not be Maxwellian.

Transition rate.  With q = v' − v = a (σ̂·g') σ̂ (so σ̂ = q̂, |q| = u = a σ̂·g'), the gas
component along q̂ is fixed, q̂·v2 = q̂·v' − u/a; with s = σ̂·g' = q̂·v' − q̂·v2 and
d³q = u² du dq̂, du = a ds:  dv2 dσ̂ Θ(s) s f2 → d³q (1/(a u²)) (u/a) F∥(q̂·v' − u/a), i.e.

    K(v' → v) = F∥(w) / (a² u),    w = q̂·v' − u/a,                                      (K)

F∥ the one-dimensional marginal of the gas distribution along q̂ (derived below).  The loss
is the collision frequency ν(c) = ∫dv2 f2 ∫dσ̂ Θ(σ̂·g)(σ̂·g) = π ∫dv2 f2 |v − v2|.

Angular reduction (Funk–Hecke).  For isotropic K, ∫dv' K(v'→v) Ψ(c') P_l(ĉ'·ẑ) =
P_l(ĉ·ẑ) ∫dc' K_l(c, c') Ψ(c') with K_l = 2π c'² ∫dμ K P_l(μ), μ = ĉ·ĉ'.  In u
(u² = c² + c'² − 2cc'μ, dμ = −u du/(cc')) the 1/u of (K) cancels:

    K_l(c, c') = (2π c'/(a² c)) ∫_{|c−c'|}^{c+c'} F∥(w(u)) P_l(μ(u)) du,
    w(u) = (c'² − c²)/(2u) + u (a − 2)/(2a),   μ(u) = (c² + c'² − u²)/(2cc').

The runtime integrates the (smooth) u-integrand by Gauss–Legendre on the interval where
|w| < its cut; the integrands and ν(c) are emitted here.
"""
from functools import lru_cache

import sympy as sp

from . import symbols as S
from .emit import Kernel
from .hcs_sonine import HCS_MAX
from .moments import half_line_moment
from .zero_test import zero_residual
from .sonine import sonine_poly, phi2 as paper_phi2, vsq

a2, a3 = S.a2_gas, S.a3_gas
# the gas Sonine coefficients the kernel takes: a_2 … a_HCS_MAX, to the order of the Sonine HCS,
# so that the tail-resolved gas (tracerdiff/solvers/gas_fixed_point.py) can feed back every
# coefficient it has (the runtime reads the count from generated/_hcs_tables.HCS_MAX)
GAS = (S.a2_gas, S.a3_gas, S.a4_gas, S.a5_gas)[:HCS_MAX - 1]
if len(GAS) != HCS_MAX - 1:
    raise ImportError(f"derive/symbols.py defines gas Sonine symbols a2 … a5 only, HCS_MAX = {HCS_MAX}")
c, cp, u, w, r, v, E = S.c_speed, S.cp_speed, S.u_transfer, S.w_parallel, S.r_perp, S.v_gas, S.erf_c
A = S.a
P32 = sp.pi ** sp.Rational(3, 2)


def gas_density(x):
    """f2/(n2 v0^{-3}) at reduced speed² x: π^{-3/2} e^{-x} [1 + Σ_{k=2}^{5} a_k S_k(x)],
    S_k = L_k^{(1/2)} the scalar Sonine polynomials (normalized to 1; ⟨c²⟩ = 3/2 needs no
    S1 term)."""
    return _sonine_sum(x, sp.Rational(1, 2)) * sp.exp(-x) / P32


def _sonine_sum(x, index):
    """1 + Σ_k a_k L_k^{(index)}(x) over the kernel's gas coefficients GAS."""
    return 1 + sum(ak * sonine_poly(k, x, index) for k, ak in enumerate(GAS, start=2))


def _poly_gauss_radial(poly_in_r2, power):
    """∫_0^∞ r^power · poly(r²) e^{-r²} dr for odd power, term by term (Γ integrals)."""
    p = sp.Poly(sp.expand(poly_in_r2), r)
    out = sp.Integer(0)
    for (k,), coeff in p.terms():
        out += coeff * half_line_moment(k + power)       # ∫ r^n e^{-r²} dr = Γ((n+1)/2)/2
    return sp.expand(out)


@lru_cache(maxsize=None)
def marginal():
    """F∥(w) = ∫ d²v⊥ f2(w q̂ + v⊥) = ∫_0^∞ 2π r f2(w² + r²) dr, in the form e^{-w²} · poly(w²)."""
    poly = sp.expand(gas_density(w**2 + r**2) * sp.exp(w**2 + r**2))
    return sp.expand(2 * sp.pi * _poly_gauss_radial(poly, 1)) * sp.exp(-w**2)


@lru_cache(maxsize=None)
def geometry():
    """w(u) and μ(u) from the vectors: v' = c' ê', v = c ê, ê·ê' = μ, q = v' − v, |q| = u."""
    mu_ = sp.Symbol("mu_angle", real=True)
    u2 = c**2 + cp**2 - 2 * c * cp * mu_              # |v' − v|²
    mu_of_u = sp.solve(sp.Eq(u2, u**2), mu_)[0]
    qv = (cp**2 - c * cp * mu_) / u                    # q̂·v' = (v' − v)·v'/u
    w_of_u = sp.factor(sp.expand(qv.subs(mu_, mu_of_u) - u / A))
    dmu_du = sp.diff(mu_of_u, u)                       # = −u/(c c')
    return w_of_u, sp.factor(mu_of_u), sp.factor(dmu_du)


@lru_cache(maxsize=None)
def _gain_prefactor():
    """2π c'² |dμ/du| / (a² u) of the gain integrands."""
    dmu = geometry()[2]
    return sp.cancel(2 * sp.pi * cp**2 * (-dmu) / (A**2 * u))


@lru_cache(maxsize=None)
def gain_integrands():
    """(g0, g1): K_l(c, c') = ∫ g_l du over u ∈ [|c − c'|, c + c'], l = 0, 1 (see the module
    docstring): g_l = 2π c'² |dμ/du| F∥(w(u)) P_l(μ(u)) / (a² u)."""
    w_u, mu_u, dmu = geometry()
    F = marginal().subs(w, w_u)
    base = _gain_prefactor()
    return base * F, base * F * mu_u


def _gain_emitted():
    """The gain integrands with w(u) as an intermediate value (emitted first): the same
    expressions (checked), F∥ evaluated once per node."""
    w_u, mu_u, dmu = geometry()
    base = _gain_prefactor()
    t = sp.Symbol("t")                               # t = w², F∥ = e^{-t} · (Horner polynomial in t)
    poly = sp.Poly(sp.expand(marginal() * sp.exp(w**2)).subs(w**2, t), t)
    horner = sp.horner(poly.as_expr(), wrt=t)
    F = horner * sp.exp(-t)
    g0 = base * F
    exprs = (g0, g0 * mu_u)
    # the same expressions as gain_integrands() (the same base and P_l(μ(u))): F∥(w) =
    # e^{-w²} poly(w²) and its Horner form are one polynomial, checked on the polynomials
    # (simplify on the assembled integrands costs seconds per Sonine order of the gas)
    assert sp.expand(horner - poly.as_expr()) == 0
    assert sp.expand(poly.as_expr().subs(t, w**2) * sp.exp(-w**2) - marginal()) == 0
    w_split = (cp**2 - c**2) / (2 * u) + u * (A - 2) / (2 * A)      # the same w, two terms
    assert zero_residual(w_split - w_u) == 0
    return exprs, ((w, w_split), (t, w**2))


@lru_cache(maxsize=None)
def gain_factored():
    """The gain integrands factored for a u rule that evaluates the gas marginal once per node
    for both l: g_l = F(w(u)) (f_l + h_l u²), F(w) = π F∥(w)/a² = e^{-w²} Σ_k p_k w^{2k}
    (F∥ = e^{-w²} × a polynomial in w², `marginal`), f_0 = 2c'/c, h_0 = 0 and, since P_1(μ(u))
    is linear in u², f_1 = (c² + c'²)/c², h_1 = −1/c².  Returns ((p_0, …), (f_0, f_1, h_1)),
    checked: F (f_l + h_l u²) is `gain_integrands` before w → w(u)."""
    t = sp.Symbol("t")
    poly = sp.Poly(sp.expand(marginal() * sp.exp(w**2)).subs(w**2, t), t)
    p = tuple(sp.factor(sp.pi * poly.coeff_monomial(t**k) / A**2) for k in range(poly.degree() + 1))
    w_u, mu_u, _ = geometry()
    base = sp.cancel(_gain_prefactor() * A**2 / sp.pi)             # 2c'/c
    leg = sp.Poly(sp.expand(base * mu_u), u)
    if leg.degree() != 2 or leg.coeff_monomial(u) != 0:
        raise AssertionError(f"P_1(μ(u)) factor not of the form f + h u²: {leg}")
    factors = (base, sp.factor(leg.coeff_monomial(1)), sp.factor(leg.coeff_monomial(u**2)))
    F = sp.exp(-w**2) * sum(pk * w**(2 * k) for k, pk in enumerate(p))
    for out, (f, h) in zip((base, base * mu_u), ((factors[0], 0), factors[1:])):
        g = _gain_prefactor() * marginal() * out / base             # gain_integrands before w → w(u)
        bad = zero_residual(sp.expand((F * (f + h * u**2) - g) * sp.exp(w**2)))
        if bad != 0:
            raise AssertionError(f"factored gain integrand differs from the derivation: {bad}")
    return p, factors


def _gauss_moment_0c(n):
    """∫_0^c v^n e^{-v²} dv with erf(c) → E: I_0 = (√π/2) E, I_1 = (1 − e^{-c²})/2,
    I_n = ((n−1)/2) I_{n−2} − c^{n−1} e^{-c²}/2 (integration by parts)."""
    if n == 0:
        return sp.sqrt(sp.pi) / 2 * E
    if n == 1:
        return (1 - sp.exp(-c**2)) / 2
    return sp.Rational(n - 1, 2) * _gauss_moment_0c(n - 2) - c**(n - 1) * sp.exp(-c**2) / 2


def gaussian_split_moment(poly_v, lo_c):
    """∫ poly(v) e^{-v²} dv over [0, c] (lo_c=True) or [c, ∞), poly a polynomial in v (with c)."""
    p = sp.Poly(sp.expand(poly_v), v)
    out = sp.Integer(0)
    for (n,), coeff in p.terms():
        inner = _gauss_moment_0c(n)
        out += coeff * (inner if lo_c else half_line_moment(n) - inner)
    return out


def _radial_inf(poly_v):
    """∫_0^∞ poly(v) e^{-v²} dv."""
    p = sp.Poly(sp.expand(poly_v), v)
    return sp.Add(*(coeff * half_line_moment(n) for (n,), coeff in p.terms()))


def _shell_mean():
    """(1/2)∫_{-1}^{1} |c ê − v n̂| dt, t = ê·n̂, for v < c and v > c: the primitive of
    √(c² + v² − 2cvt) is −(c² + v² − 2cvt)^{3/2}/(3cv), and at t = ±1 the root is |c ∓ v|."""
    t = sp.Symbol("t_angle", real=True)
    prim = lambda root3: -root3 / (3 * c * v)
    out = {}
    for name, absdiff in (("in", c - v), ("out", v - c)):
        at1 = prim(absdiff**3)            # t = 1: (c² + v² − 2cv)^{3/2} = |c − v|³
        atm1 = prim((c + v)**3)           # t = −1
        out[name] = sp.expand(sp.cancel((at1 - atm1) / 2))
    # the primitive is what it says: d/dt of −(c²+v²−2cvt)^{3/2}/(3cv) is the integrand
    assert zero_residual(sp.diff(-(c**2 + v**2 - 2 * c * v * t)**sp.Rational(3, 2) / (3 * c * v), t)
                       - sp.sqrt(c**2 + v**2 - 2 * c * v * t)) == 0
    return out


@lru_cache(maxsize=None)
def loss_rate():
    """ν(c) = π ∫ d³v f2(v) |c − v| (units n2 σ12² v0): the angular mean of |c − v| over a shell
    of radius v (`_shell_mean`), then the radial Gaussian integrals on [0, c] and [c, ∞).
    Returned with erf(c) → the symbol erf_c."""
    shell = _shell_mean()
    radial = sp.expand(4 * sp.pi * v**2 * gas_density(v**2) * sp.exp(v**2))   # × e^{-v²}
    nu = sp.pi * (gaussian_split_moment(radial * shell["in"], True) + gaussian_split_moment(radial * shell["out"], False))
    return sp.collect(sp.expand(nu), [E, sp.exp(-c**2)], sp.factor)


@lru_cache(maxsize=None)
def checks():
    """Identities the derivation must satisfy (each must be 0): normalization and temperature
    of the gas form, a2 = c2/2 for (2.14), the marginal's moments and its Laguerre form
    L_k^{(-1/2)}(w²) (the Sonine terms as temperature derivatives of a Maxwellian), dμ/du,
    and ν(c) against its large-c and Maxwellian small-c limits."""
    x = sp.Symbol("x", positive=True)
    half = sp.Rational(1, 2)
    rad = lambda e: _radial_inf(4 * sp.pi * v**2 * e * sp.exp(v**2))
    F = marginal()
    line = lambda e: 2 * _radial_inf(sp.expand(e * sp.exp(w**2)).subs(w, v))  # e even in w
    out = {
        "density": zero_residual(rad(gas_density(v**2)) - 1),
        "temperature <c^2> = 3/2": zero_residual(rad(v**2 * gas_density(v**2)) - sp.Rational(3, 2)),
        "a2 = c2/2 (2.14)": zero_residual(gas_density(x).subs({a2: S.c2 / 2, **{ak: 0 for ak in GAS[1:]}})
                                        - paper_phi2(sp.Matrix([sp.sqrt(x), 0, 0])) / P32),
        "marginal norm": zero_residual(line(F) - 1),
        "marginal <w^2> = 1/2": zero_residual(line(w**2 * F) - half),
        "marginal Laguerre(-1/2)": zero_residual(F - sp.exp(-w**2) / sp.sqrt(sp.pi) * _sonine_sum(w**2, -half)),
        "dmu/du": zero_residual(geometry()[2] + u / (c * cp)),
    }
    nu = loss_rate().subs(E, sp.erf(c))
    # Maxwellian gas: π ⟨|c − v|⟩ = π [(c + 1/(2c)) erf c + e^{-c²}/√π] (textbook hard-sphere result)
    out["nu Maxwellian"] = zero_residual(nu.subs({ak: 0 for ak in GAS})
                                       - sp.pi * ((c + 1 / (2 * c)) * sp.erf(c) + sp.exp(-c**2) / sp.sqrt(sp.pi)))
    # ν(0) = π ⟨v⟩ of the gas form
    erf_series = 2 / sp.sqrt(sp.pi) * (c - c**3 / 3 + c**5 / 10)
    nu0 = sp.expand(sp.series(loss_rate().subs(E, erf_series), c, 0, 1).removeO())
    out["nu(0) = pi <v>"] = zero_residual(nu0 - sp.pi * rad(v * gas_density(v**2)))
    return out


def kernels():
    """The emitted kernels of generated/_freegas.py (rendered by codegen through emit.py's checked
    path): the marginal, the gain integrands (their emitted form with w(u) and t = w² as lets,
    checked against `gain_integrands` at 60 digits) and the loss rate, after the identities of
    `checks` (refused if any fails)."""
    bad = {k: v for k, v in checks().items() if v != 0}
    if bad:
        raise AssertionError(f"free-gas kernel identities fail: {bad}")
    (g0, g1), lets = _gain_emitted()
    p, legendre = gain_factored()
    return [
        Kernel("gas_marginal", (w, *GAS), (marginal(),),
               "F∥(w): the gas distribution's one-dimensional marginal along any direction."),
        Kernel("gain_integrands", (u, c, cp, A, *GAS), (g0, g1),
               "(g0, g1)(u): K_l(c, c') = ∫_{|c−c'|}^{c+c'} g_l du, the l = 0, 1 Legendre parts of the\n"
               "transition kernel K(v' → v) = F∥(w)/(a² u) (from c' to c).",
               lets=lets, reference=gain_integrands()),
        Kernel("gain_profile_coefficients", (A, *GAS), p,
               "(p_0, …, p_K): F(w) = π F∥(w)/a² = e^{-w²} Σ_k p_k w^{2k}, the gas factor of both gain\n"
               "integrands: g_l = F(w(u)) (f_l + h_l u²) (`gain_legendre`; the same g_l as `gain_integrands`)."),
        Kernel("gain_legendre", (c, cp), legendre,
               "(f_0, f_1, h_1): the Legendre factors of the gain integrands, g_0 = F (f_0), g_1 = F (f_1 + h_1 u²)\n"
               "(F of `gain_profile_coefficients`; P_1(μ(u)) is linear in u²)."),
        Kernel("loss_rate", (c, E, *GAS), (loss_rate(),),
               "ν(c) = π ∫ f2(v) |c − v| d³v, the collision frequency of an impurity of speed c\n"
               "(erf_c = erf(c), passed in: NumPy has no erf)."),
    ]

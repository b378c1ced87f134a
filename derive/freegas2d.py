"""The tracer collision operator of hard disks (d = 2) as a speed kernel: the free-gas kernel.

Step 7c of `python -m derive`; emitted into generated/_freegas_2d.py for the tail-resolving
solver (tracerdiff/solvers/grid.py with dim=2).  The same collision rule as derive/freegas.py
(b8), in two dimensions: an impurity of velocity v' meeting a gas disk v2 leaves with

    v = v' − a (σ̂·g') σ̂,   g' = v' − v2,   a = μ21 (1 + α12),   rate Θ(σ̂·g')(σ̂·g') dσ̂ d²v2 f2(v2),

σ̂ on the unit circle, rates per n2 σ12 v0, reduced velocities in v0 = √(2T/m2).  The gas is
f2 = n2 v0^{-2} Φ2, Φ2(c) = π^{-1} e^{-c²}[1 + Σ_{k=2}^{5} a_k L_k^{(0)}(c²)] (⟨c²⟩ = 1: no
k = 1 term), the Sonine form of generated/_hcs_tables_2d.py.

Transition rate (`transition_rate`, d-generic).  With q = v' − v = u q̂, u = a s, s = σ̂·g'
(σ̂ = q̂), the gas component along q̂ is v2∥ = q̂·v' − s, and d^d q = u^{d−1} du dq̂ =
a^d s^{d−1} ds dq̂, |dv2∥/ds| = 1: Θ(s) s dσ̂ dv2 f2 = d^d q dv2⊥ f2 s/(a^d s^{d−1}), i.e.

    K(v' → v) = F∥(w) s^{2−d}/a^d,   w = q̂·v' − u/a,                                    (K_d)

F∥ the one-dimensional marginal of Φ2 along q̂.  d = 3: F∥/(a² u), the (K) of freegas.py;
d = 2: K = F∥(w)/a², no 1/u.

Angular reduction (cos lθ harmonics).  For Ψ(c') cos(lφ'), K depending on θ = φ' − φ through
cos θ only, ∫d²v' K Ψ cos(lφ') = cos(lφ) ∫dc' K_l(c, c') Ψ(c') with

    K_l(c, c') = c' ∫_0^{2π} K cos(lθ) dθ = (2c'/a²) ∫_0^π F∥(w(u(θ))) cos(lθ) dθ,
    u(θ)² = c² + c'² − 2cc' cos θ,  w(u) = (c'² − c²)/(2u) + u (a − 2)/(2a)  (freegas.geometry).

In u the measure is dθ = 2u du/√(((c+c')² − u²)(u² − (c−c')²)): the 1/u does not cancel as in
3-D, it leaves inverse square roots at both ends of [|c − c'|, c + c'].  So the kernel is
emitted per dθ (`gain_integrands`: (2c'/a²) F∥(w(u)) T_l(cos θ), T_0 = 1, T_1 = cos θ = μ(u)),
smooth in θ, and the runtime chooses the variable (tracerdiff/solvers/grid.py: t = arccosh(u/|c − c'|)
below θ = π/2, where the layer at u ≈ |c − c'| needs a logarithmic one, y = cos(θ/2) above).

Loss rate.  ν(c) = ∫d²v2 f2 ∫dσ̂ Θ(σ̂·g)(σ̂·g) = 2 ∫ d²v Φ2(v) |c − v| (∫_{−π/2}^{π/2} cos φ dφ = 2).
The Sonine terms are temperature derivatives of a Maxwellian: Σ_k t^k π^{-1} e^{-x} L_k^{(0)}(x)
= (λ/π) e^{-λx}, λ = 1/(1 − t) (the Laguerre generating function), and for that Maxwellian
ν_λ(c) = 2 λ^{-1/2} m(√λ c), m(c) = ⟨|c − v|⟩ over π^{-1} e^{-v²}:

    m(c) = π^{-1} e^{-c²} ∫_0^∞ g² e^{-g²} ∫_0^{2π} e^{2cg cos φ} dφ dg = e^{-c²} Σ_j Γ(j + 3/2) c^{2j}/(j!)²
         = (√π/2) e^{-c²} M(3/2, 1, c²) = (√π/2) e^{-c²/2} [(1 + c²) I0(c²/2) + c² I1(c²/2)]

(I0(2cg) term by term, then Kummer's transformation; checked against the series).  The k-th
Sonine term is (1/k!) ∂_t^k ν_λ at t = 0; the derivatives of I0, I1 stay in I0, I1, so ν(c) =
√π [P(c²) i0e + Q(c²) i1e] with i0e = e^{-z} I0(z), i1e = e^{-z} I1(z), z = c²/2.  NumPy has
np.i0 only (unscaled: it overflows beyond z ≈ 713, c ≈ 38); the runtime evaluates the scaled
pair by the trapezoidal rule of I_n(z) e^{-z} = π^{-1}∫_0^π e^{z(cos θ − 1)} cos nθ dθ (periodic,
analytic: exponentially convergent, `tracerdiff.numerics.bessel`) and passes them in, as the 3-D
kernel takes erf(c).  The emitted form is then exact, with no 1-D radial quadrature per speed.
"""
from functools import lru_cache
from math import factorial

import sympy as sp

from . import symbols as S
from .emit import Kernel
from .freegas import GAS, geometry
from .laurent import asymptotic_kernel, asymptotic_residuals
from .moments import half_line_moment
from .sonine import phi2 as paper_phi2, sonine_poly
from .zero_test import zero_residual

c, cp, u, w, r, v = S.c_speed, S.cp_speed, S.u_transfer, S.w_parallel, S.r_perp, S.v_gas
A = S.a
I0E, I1E = S.i0e_z, S.i1e_z
a2 = S.a2_gas
T = sp.Symbol("t_gen")              # the generating-function variable of the Sonine terms
LAM = sp.Symbol("lambda_inv_temp", positive=True)


def sonine_sum(x):
    """1 + Σ_k a_k L_k^{(0)}(x) over the kernel's gas coefficients GAS (derive/freegas.py)."""
    return 1 + sum(ak * sonine_poly(k, x, 0) for k, ak in enumerate(GAS, start=2))


def gas_density(x):
    """Φ2 at reduced speed² x: π^{-1} e^{-x} [1 + Σ_{k=2}^{5} a_k L_k^{(0)}(x)]."""
    return sonine_sum(x) * sp.exp(-x) / sp.pi


def transition_rate(d):
    """K(v' → v) of (K_d) in d dimensions, over F∥(w): s^{2−d}/a^d with s = u/a (the Jacobian of
    (s, q̂) → q = a s q̂ over the rate s Θ(s))."""
    s = u / A
    jac = A**d * s**(d - 1)                 # d^d q = a^d s^{d-1} ds dq̂
    return sp.simplify(s / jac)


def _gauss_line(poly_in_r):
    """∫_{−∞}^{∞} poly(r) e^{-r²} dr for a polynomial even in r (Γ integrals)."""
    p = sp.Poly(sp.expand(poly_in_r), r)
    out = sp.Integer(0)
    for (k,), coeff in p.terms():
        if k % 2 == 0:
            out += 2 * coeff * half_line_moment(k)
    return sp.expand(out)


@lru_cache(maxsize=None)
def marginal():
    """F∥(w) = ∫ dr Φ2(w² + r²) over the line perpendicular to q̂, as e^{-w²} · poly(w²)."""
    poly = sp.expand(gas_density(w**2 + r**2) * sp.exp(w**2 + r**2))
    return _gauss_line(poly) * sp.exp(-w**2)


@lru_cache(maxsize=None)
def gain_integrands():
    """(h0, h1): K_l(c, c') = ∫_0^π h_l dθ, h_l = (2c'/a²) F∥(w(u)) T_l(μ(u)) with u = u(θ), μ = cos θ."""
    w_u, mu_u, _ = geometry()
    F = marginal().subs(w, w_u)
    base = 2 * cp * transition_rate(2)
    return base * F, base * F * mu_u


def _gain_emitted():
    """The gain integrands with w(u) and t = w² as lets (F∥ once per node, Horner in t)."""
    w_u, mu_u, _ = geometry()
    t = sp.Symbol("t")
    poly = sp.Poly(sp.expand(marginal() * sp.exp(w**2)).subs(w**2, t), t)
    horner = sp.horner(poly.as_expr(), wrt=t)
    base = 2 * cp * transition_rate(2)
    h0 = base * horner * sp.exp(-t)
    assert sp.expand(horner - poly.as_expr()) == 0
    assert sp.expand(poly.as_expr().subs(t, w**2) * sp.exp(-w**2) - marginal()) == 0
    w_split = (cp**2 - c**2) / (2 * u) + u * (A - 2) / (2 * A)
    assert zero_residual(w_split - w_u) == 0
    return (h0, h0 * mu_u), ((w, w_split), (t, w**2))


@lru_cache(maxsize=None)
def gain_factored():
    """The gain integrands factored for a θ rule that evaluates the gas marginal once per node for
    both l (as derive/freegas.py `gain_factored` in 3-D): h_l = F(w(u)) (f_l + h_l u²), F(w) =
    F∥(w)/a² = e^{-w²} Σ_k p_k w^{2k} (`marginal`), f_0 = 2c', h_0 = 0 and, since T_1 = cos θ =
    μ(u) is linear in u², f_1 = (c² + c'²)/c, h_1 = −1/c.  Returns ((p_0, …), (f_0, f_1, h_1)),
    checked: F (f_l + h_l u²) is `gain_integrands` before w → w(u)."""
    t = sp.Symbol("t")
    poly = sp.Poly(sp.expand(marginal() * sp.exp(w**2)).subs(w**2, t), t)
    p = tuple(sp.factor(poly.coeff_monomial(t**k) / A**2) for k in range(poly.degree() + 1))
    _, mu_u, _ = geometry()
    base = 2 * cp
    leg = sp.Poly(sp.expand(base * mu_u), u)
    if leg.degree() != 2 or leg.coeff_monomial(u) != 0:
        raise AssertionError(f"T_1(μ(u)) factor not of the form f + h u²: {leg}")
    factors = (base, sp.factor(leg.coeff_monomial(1)), sp.factor(leg.coeff_monomial(u**2)))
    F = sp.exp(-w**2) * sum(pk * w**(2 * k) for k, pk in enumerate(p))
    for T_l, (f, h) in zip((1, mu_u), ((factors[0], 0), factors[1:])):
        g = base * transition_rate(2) * marginal() * T_l             # gain_integrands before w → w(u)
        bad = zero_residual(sp.expand((F * (f + h * u**2) - g) * sp.exp(w**2)))
        if bad != 0:
            raise AssertionError(f"factored 2-D gain integrand differs from the derivation: {bad}")
    return p, factors


def maxwellian_mean_distance(x):
    """m(x) = ⟨|x − v|⟩ over π^{-1} e^{-v²} in the closed form (√π/2) e^{-x²/2}[(1 + x²) I0(x²/2)
    + x² I1(x²/2)] (module docstring; `checks` compares it with its series)."""
    z = x**2 / 2
    return sp.sqrt(sp.pi) / 2 * sp.exp(-z) * ((1 + x**2) * sp.besseli(0, z) + x**2 * sp.besseli(1, z))


def _mean_distance_series(order):
    """e^{-c²} Σ_{j<order} Γ(j + 3/2) c^{2j}/(j!)²: ⟨|c − v|⟩ from I0(2cg) integrated term by term."""
    return sp.exp(-c**2) * sum(sp.gamma(j + sp.Rational(3, 2)) * c**(2 * j) / factorial(j)**2
                               for j in range(order))


def _to_i0_i1(expr, z):
    """I_n(z), n ≥ 2 (SymPy's derivatives of I0, I1), by the recurrence I_n = I_{n−2} − (2(n−1)/z)
    I_{n−1}, down to I0 and I1."""
    top = max([int(b.args[0]) for b in expr.atoms(sp.besseli)] + [1])
    for n in range(top, 1, -1):
        expr = expr.subs(sp.besseli(n, z), sp.besseli(n - 2, z) - 2 * (n - 1) / z * sp.besseli(n - 1, z))
    return expr


@lru_cache(maxsize=None)
def loss_rate():
    """ν(c) = 2 ∫ d²v Φ2 |c − v| (units n2 σ12 v0) as √π [P i0e + Q i1e] (module docstring): the
    k-th Sonine term is (1/k!) ∂_t^k of ν_λ = 2 λ^{-1/2} m(√λ c) at t = 0, λ = 1/(1 − t)."""
    nu_lam = 2 / sp.sqrt(LAM) * maxwellian_mean_distance(sp.sqrt(LAM) * c)
    nu_t = nu_lam.subs(LAM, 1 / (1 - T))
    total = nu_t.subs(T, 0)
    deriv = nu_t
    for k in range(1, len(GAS) + 2):
        deriv = sp.diff(deriv, T)
        if k >= 2:
            total += GAS[k - 2] * deriv.subs(T, 0) / factorial(k)
    z = c**2 / 2
    total = _to_i0_i1(total, z)
    total = total.subs({sp.besseli(0, z): sp.exp(z) * I0E, sp.besseli(1, z): sp.exp(z) * I1E})
    total = sp.expand(sp.powsimp(sp.expand(total)))
    if total.has(sp.besseli) or total.has(sp.exp):
        raise AssertionError(f"loss rate not reduced to i0e, i1e: {total}")
    return sp.collect(total, [I0E, I1E], sp.factor)


@lru_cache(maxsize=None)
def checks():
    """Identities the 2-D derivation must satisfy (each 0): the gas form's normalization,
    temperature and a2 = c2/2 of the 2-D (2.14), the marginal's moments and Laguerre(−1/2) form,
    the transition rate's 3-D case, the Laguerre generating function behind the loss rate, the
    closed form of m(c) against its series, and ν(0) = 2⟨v⟩."""
    x = sp.Symbol("x", positive=True)
    half = sp.Rational(1, 2)
    # ∫ 2πv e(v) dv for e = poly × e^{-v²}
    disk = lambda e: sp.expand(2 * sp.pi * sum(coef * half_line_moment(n) for (n,), coef in
                                              sp.Poly(sp.expand(v * e * sp.exp(v**2)), v).terms()))
    F = marginal()
    line = lambda e: _gauss_line(sp.expand(e * sp.exp(w**2)).subs(w, r))
    out = {
        "density": zero_residual(disk(gas_density(v**2)) - 1),
        "temperature <c^2> = 1": zero_residual(disk(v**2 * gas_density(v**2)) - 1),
        "a2 = c2/2 (2.14), d = 2": zero_residual(
            gas_density(x).subs({a2: S.c2 / 2, **{ak: 0 for ak in GAS[1:]}})
            - paper_phi2(sp.Matrix([sp.sqrt(x), 0])) / sp.pi),
        "marginal norm": zero_residual(line(F) - 1),
        "marginal <w^2> = 1/2": zero_residual(line(w**2 * F) - half),
        "marginal Laguerre(-1/2)": zero_residual(
            F - sp.exp(-w**2) / sp.sqrt(sp.pi) * (1 + sum(ak * sonine_poly(k, w**2, -half)
                                                         for k, ak in enumerate(GAS, start=2)))),
        "K_3 = 1/(a^2 u)": zero_residual(transition_rate(3) - 1 / (A**2 * u)),
        "K_2 = 1/a^2": zero_residual(transition_rate(2) - 1 / A**2),
    }
    K = len(GAS) + 1
    gen = sp.series((1 / (1 - T)) * sp.exp(-x * T / (1 - T)), T, 0, K + 1).removeO()
    out["Laguerre generating function"] = zero_residual(
        sp.expand(gen - sum(T**k * sonine_poly(k, x, 0) for k in range(K + 1))))
    order = 10
    closed = sp.series(maxwellian_mean_distance(c), c, 0, 2 * order).removeO()
    series = sp.series(_mean_distance_series(order + 1), c, 0, 2 * order).removeO()
    out["m(c): Kummer form = series"] = zero_residual(sp.expand(closed - series))
    nu = loss_rate().subs({I0E: sp.exp(-c**2 / 2) * sp.besseli(0, c**2 / 2),
                           I1E: sp.exp(-c**2 / 2) * sp.besseli(1, c**2 / 2)})
    nu0 = sp.series(nu, c, 0, 1).removeO()
    out["nu(0) = 2 <v>"] = zero_residual(sp.expand(nu0 - 2 * disk(v * gas_density(v**2))))
    # the large-c expansion against the closed form at the switch and beyond (60 digits): ≤ 1e-17
    out.update(asymptotic_residuals([("nu", loss_rate())], {g: sp.Rational(1, 10 * (k + 3)) for k, g in enumerate(GAS)}))
    return out


def kernels():
    """The emitted kernels of generated/_freegas_2d.py (through emit.py's checked path), after the
    identities of `checks` (refused if any fails)."""
    bad = {k: val for k, val in checks().items() if val != 0}
    if bad:
        raise AssertionError(f"2-D free-gas kernel identities fail: {bad}")
    (h0, h1), lets = _gain_emitted()
    p, legendre = gain_factored()
    return [
        Kernel("gas_marginal", (w, *GAS), (marginal(),),
               "F∥(w): the 2-D gas distribution's one-dimensional marginal along any direction."),
        Kernel("gain_integrands", (u, c, cp, A, *GAS), (h0, h1),
               "(h0, h1): K_l(c, c') = ∫_0^π h_l dθ, the l = 0, 1 cos(lθ) parts of the transition\n"
               "kernel K(v' → v) = F∥(w)/a² (from c' to c) per dθ, at u = |v' − v| = u(θ).",
               lets=lets, reference=gain_integrands()),
        Kernel("gain_profile_coefficients", (A, *GAS), p,
               "(p_0, …, p_K): F(w) = F∥(w)/a² = e^{-w²} Σ_k p_k w^{2k}, the gas factor of both gain\n"
               "integrands: h_l = F(w(u)) (f_l + h_l u²) (`gain_legendre`; the same h_l as `gain_integrands`)."),
        Kernel("gain_legendre", (c, cp), legendre,
               "(f_0, f_1, h_1): the cos(lθ) factors of the gain integrands, h_0 = F f_0, h_1 = F (f_1 + h_1 u²)\n"
               "(F of `gain_profile_coefficients`; cos θ is linear in u²)."),
        Kernel("loss_rate", (c, I0E, I1E, *GAS), (loss_rate(),),
               "ν(c) = 2 ∫ Φ2(v) |c − v| d²v, the collision frequency of an impurity of speed c\n"
               "(i0e, i1e = e^{-z} I0(z), e^{-z} I1(z) at z = c²/2, passed in: NumPy has no I1)."),
        # ν(c) for c ≥ ASYMPTOTIC_SWITCH, where the closed form cancels (derive/laurent.py)
        asymptotic_kernel("loss_rate_asymptotic_coefficients", (loss_rate(),), ("nu",)),
    ]

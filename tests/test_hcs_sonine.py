"""The HCS beyond the first Sonine approximation: derive/hcs_sonine.py tables,
the runtime tracerdiff/solvers/hcs_sonine.py, and the hcs_order keyword.

Independent numbers: a product quadrature of the defining integral (b7)
(derive/reference/quadrature.py, no σ̂ = ẑ reduction), the general exact engine
derive/collision.py, the van Noije–Ernst closed form of the linear a2 (the paper's (2.15) is
2·a2), an mpmath solution of the moment equations at 30 digits from the exact rational tables
(with a continuation in α from the elastic point for the root's identity), and the elastic and
self-diffusion limits (exact by symmetry).
"""
from fractions import Fraction
import math

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

import tracerdiff as td
from derive import hcs_sonine as H
from derive.reference import collision_moment_quadrature
from tracerdiff.solvers import hcs_sonine as HS
from tracerdiff.solvers.galerkin import d_collision_extra

IDX = lambda order: [0] + list(range(2, order + 1))


def table_value(p, i, j, theta, a):
    """T_p[i, j] from the exact table, in mpmath."""
    A, B, tab = H.moment_table(p, i, j)
    tau = mp.mpf(theta) / (1 + mp.mpf(theta))
    s = sum(mp.mpf(c.numerator) / c.denominator * tau**k * mp.mpf(a) ** l for (k, l), c in tab.items())
    return 4 * mp.sqrt(mp.pi) * tau ** (A + mp.mpf(1) / 2) * (1 - tau) ** B * s


def sonine_np(k, x):
    return sum(float(c) * x**l for l, c in enumerate(H.speed_sonine(k)))


@pytest.mark.parametrize("p, i, j, theta, a", [(1, 0, 0, 0.7, 0.8), (2, 0, 2, 1.0, 0.9), (2, 2, 0, 0.3, 1.1),
                                               (3, 2, 3, 2.5, 0.6), (2, 3, 2, 0.2, 1.4)])
def test_tables_against_product_quadrature(p, i, j, theta, a):
    """T_p[i, j] = π^{-3} θ^{3/2} I with I the quadrature of (b7), P1 = S_i(θv²), P2 = S_j(w²)."""
    sq = lambda v: np.sum(v * v, axis=-1)
    I = collision_moment_quadrature(lambda v: (theta * sq(v)) ** p, lambda v: sonine_np(i, theta * sq(v)),
                                    lambda w: sonine_np(j, sq(w)), theta=theta, a=a, n=2 * (p + i + j))
    ref = I * theta**1.5 / math.pi**3
    assert float(table_value(p, i, j, theta, a)) == pytest.approx(ref, rel=1e-9, abs=1e-12)


def test_tables_against_general_engine():
    """Low entries equal the general engine (b7)/(b11) of derive/collision.py, exactly."""
    from derive.collision import collision_moment
    from derive.sonine import V, W, vsq
    th, a = sp.Rational(3, 4), sp.Rational(7, 5)
    for p, i, j in [(1, 0, 2), (2, 2, 0)]:
        Si = sum(sp.Rational(c.numerator, c.denominator) * (th * vsq(V)) ** l for l, c in enumerate(H.speed_sonine(i)))
        Sj = sum(sp.Rational(c.numerator, c.denominator) * vsq(W) ** l for l, c in enumerate(H.speed_sonine(j)))
        exact = collision_moment((th * vsq(V)) ** p, th ** sp.Rational(3, 2) * Si * sp.exp(-th * vsq(V)),
                                 Sj * sp.exp(-vsq(W)), a=a) / sp.pi**3
        with mp.workdps(40):
            assert abs(table_value(p, i, j, th, a) - mp.mpf(sp.N(exact, 50))) < mp.mpf(10) ** -35


# --- the gas: mpmath at 30 digits from the exact tables ---------------------------------------

def gas_system(alpha, K):
    a = (1 + mp.mpf(alpha)) / 2
    G = {(p, i, j): 4 * mp.sqrt(2 * mp.pi) * sum(mp.mpf(c.numerator) / c.denominator * a**l
                                                 for l, c in H.gas_table(p, i, j).items())
         for p in range(1, K + 1) for i in IDX(K) for j in IDX(K)}
    mom = {(p, k): mp.mpf(H.weight_moment(p, k).numerator) / H.weight_moment(p, k).denominator
           for p in range(K + 1) for k in IDX(K)}

    def parts(x):
        c = dict(zip(IDX(K), [mp.mpf(1)] + list(x)))
        Q = lambda p: sum(c[i] * c[j] * G[(p, i, j)] for i in IDX(K) for j in IDX(K))
        z = -mp.mpf(2) / 3 * Q(1)
        return [p * z * sum(c[k] * mom[(p, k)] for k in IDX(K)) + Q(p) for p in range(2, K + 1)], z
    return parts


def gas_mp(alpha, K, steps=6):
    """The gas root by continuation from the elastic point a_k = 0 (α = 1) in `steps` steps."""
    x = [mp.mpf(0)] * (K - 1)
    with mp.workdps(30):
        for s in range(1, steps + 1):
            al = 1 - (1 - mp.mpf(alpha)) * s / steps
            f = gas_system(al, K)
            x = mp.findroot(lambda *y: f(y)[0], x)
            x = [x[r] for r in range(K - 1)] if isinstance(x, mp.matrix) else [x]
        return [float(v) for v in x], float(gas_system(alpha, K)(x)[1])


@pytest.mark.parametrize("K", [2, 3, 4, 5])
def test_gas_against_mpmath_continuation(K):
    alphas = np.array([0.9, 0.5, 0.2])
    coef, zeta, status = HS.gas(alphas, K)
    assert np.all(status == td.OK)
    for n, al in enumerate(alphas):
        x, z = gas_mp(al, K)
        np.testing.assert_allclose(coef[n, 1:], x, rtol=1e-10, atol=1e-13)
        assert zeta[n] == pytest.approx(z, rel=1e-12)


def test_gas_linear_a2_is_van_noije_ernst_and_paper():
    """Linearizing the K = 2 system (a2² and a2·ζ terms dropped) gives the van Noije–Ernst a2
    = 16(1−α)(1−2α²)/(81 − 17α + 30α²(1−α)), i.e. the paper's c2 of (2.15) over 2, exactly."""
    from derive.gas_hcs import gas_hcs
    for al in [Fraction(1, 2), Fraction(4, 5), Fraction(1, 10)]:
        a = (1 + al) / 2
        G = lambda p, i, j: sum(c * a**l for l, c in H.gas_table(p, i, j).items())
        m = lambda p, k: Fraction(H.weight_moment(p, k).numerator, H.weight_moment(p, k).denominator)
        z0, z1 = -Fraction(2, 3) * G(1, 0, 0), -Fraction(2, 3) * (G(1, 0, 2) + G(1, 2, 0))
        # 2 ζ(a2) ⟨x²⟩(a2) + Q_2(a2) = 0, linear part: R0 + R1 a2.
        R0 = 2 * z0 * m(2, 0) + G(2, 0, 0)
        R1 = 2 * (z1 * m(2, 0) + z0 * m(2, 2)) + G(2, 0, 2) + G(2, 2, 0)
        a2 = -R0 / R1
        assert a2 == 16 * (1 - al) * (1 - 2 * al**2) / (81 - 17 * al + 30 * al**2 * (1 - al))
        c2 = gas_hcs().c2.subs(sp.Symbol("alpha22", positive=True), sp.Rational(al.numerator, al.denominator))
        assert sp.Rational(2 * a2.numerator, a2.denominator) == sp.nsimplify(c2)


def test_gas_zeta_linear_part_is_the_paper_zeta():
    """ζ* of the tables, to linear order in a2, is the derived (2.15bis)/(3.21) with c2 = 2 a2."""
    from generated import _kernels as kernels
    for al in [0.3, 0.7, 0.95]:
        a = (1 + al) / 2
        G = lambda p, i, j: 4 * math.sqrt(2 * math.pi) * sum(float(c) * a**l for l, c in H.gas_table(p, i, j).items())
        z0, z1 = -2 / 3 * G(1, 0, 0), -2 / 3 * (G(1, 0, 2) + G(1, 2, 0))
        assert z0 == pytest.approx(kernels.zeta_star_dilute(al, 0.0), rel=1e-14)
        assert z0 + z1 * 0.05 == pytest.approx(kernels.zeta_star_dilute(al, 0.1), rel=1e-14)


# --- the impurity: mpmath cooling condition from the exact tables -----------------------------

def impurity_mp(alpha, mu, omega, M, theta0):
    """θ and b from the exact tables at 30 digits (gas from the continuation), dilute."""
    with mp.workdps(30):
        x, z = gas_mp(alpha, M)
        ac = dict(zip(IDX(M), [mp.mpf(1)] + [mp.mpf(v) for v in x]))
        a = (1 + mp.mpf(alpha)) / (1 + mp.mpf(mu))
        target = mp.mpf(z) / ((1 + mp.mpf(omega)) / 2) ** 2
        mom = lambda p, k: mp.mpf(H.weight_moment(p, k).numerator) / H.weight_moment(p, k).denominator

        def solve_b(th):
            W = {(p, i): sum(ac[j] * table_value(p, i, j, th, a) for j in IDX(M))
                 for p in range(1, M + 1) for i in IDX(M)}
            A = mp.matrix([[p * target * mom(p, k) + W[(p, k)] for k in IDX(M)[1:]] for p in range(2, M + 1)])
            r = mp.matrix([-(p * target * mom(p, 0) + W[(p, 0)]) for p in range(2, M + 1)])
            b = mp.lu_solve(A, r)
            zeta1 = -mp.mpf(2) / 3 * (W[(1, 0)] + sum(W[(1, k)] * b[n] for n, k in enumerate(IDX(M)[1:])))
            return b, zeta1 - target
        th = mp.findroot(lambda t: solve_b(t)[1], mp.mpf(theta0))
        return float(th), [float(v) for v in solve_b(th)[0]]


@pytest.mark.parametrize("pt", [(0.5, 0.125, 0.5), (0.7, 4.0, 1.0), (0.9, 2.0, 2.0)])
def test_impurity_against_mpmath(pt):
    alpha, mu, omega = pt
    for M in (2, 4):
        r = td.temperature_ratio(alpha, mu, omega, hcs_order=M, full_output=True)
        assert r.status == td.OK
        th, b = impurity_mp(alpha, mu, omega, M, mu / r.gamma)
        assert mu / r.gamma == pytest.approx(th, rel=1e-11)
        np.testing.assert_allclose(r.reference.impurity_sonine[2:M + 1], b, rtol=1e-8, atol=1e-12)
        assert r.c1 == pytest.approx(2 * b[0], rel=1e-8)


# --- limits -----------------------------------------------------------------------------------

def test_elastic_limit_exact():
    """α12 = α22 = 1: the Maxwellians are the exact HCS; every coefficient 0 and γ = 1 exactly."""
    mu = np.array([1e-3, 0.125, 1.0, 7.0, 50.0])
    for M in (2, 3, 4, 5, "auto"):
        r = td.temperature_ratio(1.0, mu, 0.7, hcs_order=M, full_output=True)
        assert np.all(r.status == td.OK)
        assert np.all(r.value == 1.0)
        assert np.all(r.reference.gas_sonine[:, 1:] == 0) and np.all(r.reference.impurity_sonine[:, 1:] == 0)


@pytest.mark.parametrize("M", [2, 3, 4, 5])
def test_self_diffusion_b_equals_a(M):
    """μ = ω = 1, α12 = α22: the impurity is a gas particle, b_k = a_k at every order, γ = 1."""
    al = np.array([0.95, 0.8, 0.6, 0.4, 0.2])
    r = td.temperature_ratio(al, 1.0, 1.0, hcs_order=M, full_output=True)
    assert np.all(r.status == td.OK)
    np.testing.assert_allclose(r.value, 1.0, rtol=1e-13)
    # Two float paths (the gas tables at θ = 1, the impurity tables in τ): rounding-level absolute
    # differences (the coefficients are corrections to 1).
    np.testing.assert_allclose(r.reference.impurity_sonine, r.reference.gas_sonine, rtol=1e-9, atol=1e-11)


def test_order_one_is_todays_path_bit_for_bit():
    rng = np.random.default_rng(7)
    al, mu, om = rng.uniform(0.2, 1, 200), 10 ** rng.uniform(-2, 1.5, 200), rng.uniform(0.3, 3, 200)
    for f in (td.temperature_ratio, td.c1):
        assert np.array_equal(f(al, mu, om), f(al, mu, om, hcs_order=1), equal_nan=True)
    assert np.array_equal(td.c2(al), td.c2(al, hcs_order=1))
    assert np.array_equal(td.zeta_star(al), td.zeta_star(al, hcs_order=1))
    from generated import _kernels as kernels
    assert np.array_equal(td.c2(al, hcs_order=1), kernels.c2_hcs(al))
    for order in (1, 2, 4):
        assert np.array_equal(td.diffusion(al, mu, om, order=order),
                              td.diffusion(al, mu, om, order=order, hcs_order=1), equal_nan=True)


def test_bad_orders():
    with pytest.raises(ValueError, match="1 … 5"):
        td.temperature_ratio(0.5, 1, 1, hcs_order=H.HCS_MAX + 1)
    for bad in (0, "best", True, 2.0):
        with pytest.raises(ValueError, match="hcs_order"):
            td.temperature_ratio(0.5, 1, 1, hcs_order=bad)
    with pytest.raises(ValueError, match="hcs_order"):
        td.temperature_ratio(0.5, 1, 1, hcs_order=3, sonine_corrections=False)


def test_auto_converges_or_says_why():
    """Weak dissipation: auto converges to rtol; strong dissipation with a heavy impurity (the
    γ changes grow with M: asymptotic expansion): the exact reference state, here beyond μ_c."""
    r = td.temperature_ratio(0.95, 2.0, 1.0, hcs_order="auto", hcs_rtol=1e-5, full_output=True)
    assert r.status == td.OK
    g = [td.temperature_ratio(0.95, 2.0, 1.0, hcs_order=M) for M in range(2, H.HCS_MAX + 1)]
    M = int(r.reference.order)
    assert r.value == pytest.approx(g[M - 2], rel=1e-13) and abs(g[M - 2] - g[M - 3]) <= 1e-5 * g[M - 2]
    # the series alone diverges here; the exact reference state stands in, and it is beyond the
    # Santos–Dufty point (μ_c = 6.70 at α = 0.5, ω = 1), where it is valid too: γ > μ (ordered phase)
    r = td.temperature_ratio(0.5, 8.0, 1.0, hcs_order="auto", hcs_rtol=1e-6, full_output=True)
    assert r.status == td.OK and r.method == "exact" and r.order == 0 and r.value > 8.0
    assert bool(r.reference.ordered) and "exact solver" in str(td.REASONS[td.EXACT_UNRESOLVED])


# --- D on the improved reference: the extra entries and right-hand side ------------------------

def tau_form_value(i, j, k, theta, a):
    from derive import galerkin as G
    q, table = G.tau_form(i, j, k)
    tau = theta / (1 + theta)
    s = sum(float(c) * tau**p * a**l for (p, l, r), c in table.items())
    return 8 / 3 * math.sqrt(math.pi) / math.sqrt(tau) * (1 - tau) ** q * s


@pytest.mark.parametrize("i, j, k, theta, a", [(0, 0, 3, 0.7, 1.3), (2, 1, 3, 2.5, 0.6), (1, 3, 3, 0.2, 1.8),
                                                (0, 6, 5, 0.8, 1.2), (1, 6, 4, 1.7, 0.7)])
def test_d_gas_sonine_entries_against_product_quadrature(i, j, k, theta, a, report):
    """C^(k)_ij: the galerkin entry with the gas f_M S_k(w²), against the product quadrature of
    (b7) (derive/reference/quadrature.py: no σ̂ = ẑ, no moment tables), exact for the degree
    2i + 2j + 2k + 2 of the integrand.  Entries beyond the old a3, i, j < 6 set: k = 4, 5 with
    j ≥ 6 (measured 4e-13, 9e-14; quadrature rounding)."""
    from derive.reference import laguerre as eval_genlaguerre
    S_k = lambda n, v: eval_genlaguerre(n, 1.5, theta * np.sum(v * v, axis=-1))
    psi = lambda v: v * S_k(i, v)[..., None]
    P1 = lambda v: v * S_k(j, v)[..., None]
    P2 = lambda w: eval_genlaguerre(k, 0.5, np.sum(w * w, axis=-1))
    I = collision_moment_quadrature(psi, P1, P2, theta=theta, a=a, n=2 * i + 2 * j + 2 * k + 2, n_psi=2 * i + 1)
    ref = 2 * theta / 3 * theta**1.5 * I / math.pi**3
    got = tau_form_value(i, j, k, theta, a)
    report[f"C^({k})_{i}{j} against the product quadrature"] = f"{abs(got / ref - 1):.1e}"
    assert got == pytest.approx(ref, rel=1e-9)


def test_d_gas_k2_is_the_c2_part_and_rhs_is_the_c1_part():
    """gas_k = 2 is twice the c2 coefficient of the existing entries (c2 = 2 a2), and R_D's
    b2 column twice R1 (c1 = 2 b2), b0 column R0: exact rationals.  The two sides take different
    paths: the (2.14) entry multiplies the integrand by the gas polynomial, the gas_k entry sums
    the gas factor into the axial moments (`axial.folded_axial`), up to the highest entries."""
    from derive import galerkin as G
    for i, j in [(0, 0), (1, 2), (3, 1), (9, 9), (6, 2), (0, 8)]:
        q, t = G.tau_form(i, j)
        q2, t2 = G.tau_form(i, j, 2)
        assert q2 == q and t2 == {(p, l, 0): 2 * c for (p, l, r), c in t.items() if r == 1}
    for i in range(6):
        r0, r1 = G.rhs_entry(i)
        assert H.rhs_entry(i, 0) == r0 and H.rhs_entry(i, 2) == 2 * r1


def test_d_entries_cover_every_gas_coefficient_and_order():
    """The emitted extra entries: every gas a_3 … a_HCS_MAX in every entry i, j < N_MAX."""
    from derive import galerkin as G
    from generated import _hcs_d_tables as T
    assert T.GAS_K_D == tuple(range(3, H.HCS_MAX + 1)) and T.N_GAS_D == G.N_MAX
    assert set(T.GAS_COLLISION_D["entries"]) == {(k, i, j) for k in T.GAS_K_D for i in range(G.N_MAX)
                                                 for j in range(G.N_MAX)}


def _exact_extra(i, j, gas, tau, om, a):
    """Σ_k a_k C^(k)_ij from the exact tables in rationals at the float inputs (mpmath for the
    one square root)."""
    from derive import galerkin as G
    F = Fraction
    s = F(0)
    for k in H.GAS_K_D:
        if gas[k]:
            q, table = G.tau_form(i, j, k)
            s += F(gas[k]) * F(om) ** q * sum(c * F(tau) ** p * F(a) ** l for (p, l, r), c in table.items())
    with mp.workdps(30):
        return float(8 * mp.sqrt(mp.pi) / (3 * mp.sqrt(mp.mpf(tau))) * mp.mpf(s.numerator) / s.denominator)


def test_d_extra_runtime_equals_exact_table(report):
    """The runtime's extra entries (one BLAS product over every monomial) against the exact
    rational tables: within their rounding bound at every point and entry, θ = 1e-3 … 1e3,
    every (i, j) < N_MAX, all of a3 … a5 and a3 alone (hcs_order = 3: the a4, a5 rows skipped)."""
    rng = np.random.default_rng(11)
    th = np.array([1e-3, 0.05, 0.3, 1.0, 4.0, 60.0, 1e3])
    tau, om = th / (1 + th), 1 / (1 + th)
    a = np.array([0.02, 1.9, 0.7, 1.1, 0.4, 1.5, 0.95])
    gas = np.zeros((th.size, H.HCS_MAX + 1))
    gas[:, 0] = 1.0
    gas[:, 2:] = rng.normal(0, 0.02, (th.size, H.HCS_MAX - 1))
    gas3 = gas.copy()
    gas3[:, 4:] = 0.0
    pairs = [(i, j) for i in range(10) for j in range(10)] + [(10, 0)]
    worst, sizes = 0.0, []
    for g, every in ((gas, 1), (gas3, 7)):
        v, b = d_collision_extra(pairs, tau, om, a, g)
        assert np.all(v[:, -1] == 0) and np.all(b[:, -1] == 0)       # beyond N_GAS_D: nothing
        for n in range(th.size):
            for m, (i, j) in list(enumerate(pairs[:-1]))[::every]:
                ref = _exact_extra(i, j, g[n], tau[n], om[n], a[n])
                err = abs(v[n, m] - ref)
                assert err <= b[n, m], (i, j, n, err, b[n, m])
                worst = max(worst, err / b[n, m])
                sizes.append(b[n, m] / abs(ref))
    # ... and the bound is a rounding bound, not a vacuous one
    assert np.median(sizes) < 1e-10
    report["extra D entries: max actual error / rounding bound"] = f"{worst:.2f} (median bound {np.median(sizes):.1e} relative)"
    # a subset of pairs gives the same entries (to rounding: a different BLAS block)
    sub = [(9, 9), (0, 6), (3, 2)]
    vs, _ = d_collision_extra(sub, tau, om, a, gas)
    v, b = d_collision_extra(pairs, tau, om, a, gas)
    for m, pr in enumerate(sub):
        np.testing.assert_allclose(vs[:, m], v[:, pairs.index(pr)], rtol=0, atol=0 + 4 * b[:, pairs.index(pr)].max())


def test_d_elastic_independent_of_hcs_order():
    """α = 1: the HCS is exactly Maxwellian at every order, so D is today's D (to rounding:
    orders 1, 2 come from the N×N system instead of the closed forms when hcs_order > 1)."""
    mu = np.array([0.1, 1.0, 5.0])
    for N in (1, 2, 4):
        ref = td.diffusion(1.0, mu, 1.0, order=N, check_accuracy=False)
        for M in (2, 5):
            np.testing.assert_allclose(td.diffusion(1.0, mu, 1.0, order=N, hcs_order=M), ref, rtol=1e-12)


def test_light_impurity_gamma_against_committed_dsmc():
    """The first-Sonine γ of light impurities is 0.4–0.9 % low against DSMC (docs/data); at
    hcs_order = 5 it is within max(2σ, 0.25 %) and at least halves the error, at every committed
    dilute point with μ ≤ 1/4, 0.5 ≤ α ≤ 0.9."""
    import glob
    import json
    from pathlib import Path
    root = Path(__file__).resolve().parent.parent
    n = 0
    for f in sorted(glob.glob(str(root / "docs/data/dsmc_*.json"))):
        d = json.load(open(f))
        if d.get("phi", 0.0) or d["mu"] > 0.25 or not 0.5 <= d["alpha"] <= 0.9:
            continue
        g1 = td.temperature_ratio(d["alpha"], d["mu"], d["omega"])
        g5 = td.temperature_ratio(d["alpha"], d["mu"], d["omega"], hcs_order=5)
        e1, e5 = abs(g1 / d["gamma"] - 1), abs(g5 / d["gamma"] - 1)
        assert e5 <= max(2 * d["gamma_err"] / d["gamma"], 2.5e-3) and e5 < e1 / 2, f
        n += 1
    assert n >= 10


# --- three printed slips in the text (derive/slips.py), settled independently ----------------

def test_slip_j12_sign_settled_by_dsmc_sign_of_d():
    """(3.9)'s +J12 would flip ν_a in (a5)/(a6): D[1] = 1/(2θ(−ν_a − ζ/2)) < 0 at every committed
    DSMC point, whose D* > 0; (3.11)'s −J12 gives D[1] > 0 within 10 % of DSMC."""
    import glob
    import json
    from pathlib import Path
    from generated import _kernels as kernels
    root = Path(__file__).resolve().parent.parent
    for f in sorted(glob.glob(str(root / "docs/data/dsmc_*.json")))[:12]:
        d = json.load(open(f))
        if d.get("phi", 0.0):
            continue
        r = td.temperature_ratio(d["alpha"], d["mu"], d["omega"], full_output=True)
        th = d["mu"] / r.gamma
        na = float(td.nu_star(d["alpha"], d["mu"], d["omega"])["nu_a"])
        right = kernels.dstar_first(na, r.zeta_star, th)
        flipped = kernels.dstar_first(-na, r.zeta_star, th)
        assert d["D_star"] > 0 and right == pytest.approx(d["D_star"], rel=0.1) and flipped < 0


def test_slip_mean_free_path_settled_numerically():
    """λ n σ² = 1/(√2 π) from a Monte Carlo mean relative speed (⟨|g|⟩ = √2 ⟨|v|⟩ for a Maxwellian,
    ν = n σ² π ⟨|g|⟩); the printed (√2 π n σ)^{-1} is not a length (it does not scale as σ^{-2})."""
    from derive.slips import mean_free_path
    rng = np.random.default_rng(3)
    v1, v2 = rng.normal(size=(2, 400000, 3)) / np.sqrt(2)     # reduced Maxwellians e^{-v²}
    mean_v = np.mean(np.linalg.norm(v1, axis=1))
    mean_g = np.mean(np.linalg.norm(v1 - v2, axis=1))
    lam_mc = mean_v / (np.pi * mean_g)
    assert lam_mc == pytest.approx(1 / (np.sqrt(2) * np.pi), rel=5e-3)
    assert float(mean_free_path()) == pytest.approx(1 / (np.sqrt(2) * np.pi), rel=1e-15)


def test_slip_a7_multiplied_equation():
    """(a2) has no velocity dependence; its S1-moment vanishes by parity (quadrature), so (a7)
    cannot come from it: the derived second row of (a11) is the S1-moment of (a1) (checked
    against (a11) in the paper check)."""
    x, w = np.polynomial.hermite.hermgauss(20)
    assert abs(np.sum(w * x * (x**2 - 2.5))) < 1e-14          # ∫ v_x (v² − 5/2) e^{-v²}: S1 is odd
    rows = {r.equation: r for r in __import__("derive.slips", fromlist=["x"]).text_slips()}
    assert rows["a7"].status == "differs" and "(a1)" in rows["a7"].detail
    assert rows["3.9"].status == "differs" and rows["3.28b"].status == "differs"


def test_heavy_impurity_beyond_santos_dufty_is_flagged():
    """Far beyond the Santos–Dufty estimate μ_c + 1 = (1+α)(1+ω)²/(√2(1−α²)) (8.4 at α = 0.7,
    27 at α = 0.9, ω = 1) the impurity HCS is not near a Maxwellian at rest (DSMC:
    strongly negative kurtosis): the truncated Sonine form turns negative in the thermal range
    and every order says so; near the estimate (α = 0.7, μ = 10) it is still a distribution."""
    for M in (2, 3, 4, 5):
        r = td.temperature_ratio([0.7, 0.9], [15.0, 40.0], 1.0, hcs_order=M, full_output=True)
        assert np.all(r.status == td.HCS_NOT_A_DISTRIBUTION) and np.all(np.isnan(r.value))
    assert td.temperature_ratio(0.7, 10.0, 1.0, hcs_order=4, full_output=True).status == td.OK


@pytest.mark.parametrize("K", range(2, HS.HCS_MAX + 1))
def test_gas_table_is_the_elastic_start_root(K):
    """The interpolated gas (`_gas_table`) is the root of the Newton iteration from the elastic
    point (the physical branch) on a dense α22 grid over [0, 1], to that iteration's own
    convergence level (steps of 64 eps on the a_k; ζ* absolutely, see the next test)."""
    assert HS.gas_table(K) is not None
    al = np.linspace(0.0, 1.0, 2001)
    coef, zeta, status = HS.gas(al, K)
    ref, zref, sref = HS.gas_newton(al, K)
    inner = (al < 1.0) & (sref == td.OK)     # α22 = 1 is set exactly (no cooling) by gas()
    assert np.all(status == td.OK) and inner.sum() > 1990
    assert np.abs(coef[inner] - ref.T[inner]).max() < 3e-13
    assert np.abs(zeta[inner] - zref[inner]).max() < 1e-13


@pytest.mark.parametrize("K", [2, 4])
def test_gas_zeta_near_elastic_keeps_relative_accuracy(K):
    """ζ* → 0 at α22 → 1 like 1 − α22²: the table holds ζ*/(1 − α22²), so the interpolated ζ*
    keeps its relative accuracy there (mpmath continuation at 30 digits)."""
    for al in (0.999, 0.99999):
        coef, zeta, status = HS.gas(np.array([al]), K)
        x, z = gas_mp(al, K, steps=2)
        assert zeta[0] == pytest.approx(z, rel=1e-13)
        np.testing.assert_allclose(coef[0, 1:], x, rtol=1e-9, atol=3e-14)     # corrections to 1

"""Hard disks (dim=2): the d-dimensional derivation and the runtime keyword, against independent
values — direct quadrature of the σ̂ and collision integrals, van Noije–Ernst's a2(d) and ζ*(d),
the hand-derived elastic self-diffusion of disks, equipartition, Henderson's χ."""
import math

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

import tracerdiff as td
from derive import symbols as S
from derive.collision import collision_moment
from derive.enskog import chi12_disks, chi22_disks
from derive.gas_hcs import gas_hcs
from derive.moments import flux_integral, sphere_area


# --- the σ̂ integrals over S^{d−1} -------------------------------------------------------------

@pytest.mark.parametrize("n", [0, 1, 2, 3, 5])
def test_flux_integral_disks_against_quadrature(n):
    # ∫dσ̂ Θ(σ̂·ĝ)(σ̂·ĝ)^n on the unit circle: σ̂ = (cos φ, sin φ), ĝ = x̂.
    ref = mp.quad(lambda p: mp.cos(p) ** n, [-mp.pi / 2, mp.pi / 2])
    assert abs(float(flux_integral(n, 2)) - float(ref)) < 1e-14 * max(1.0, float(ref))


@pytest.mark.parametrize("n", [0, 1, 2, 4])
def test_flux_integral_spheres_against_quadrature(n):
    ref = mp.quad(lambda t: 2 * mp.pi * mp.sin(t) * mp.cos(t) ** n, [0, mp.pi / 2])
    assert abs(float(flux_integral(n, 3)) - float(ref)) < 1e-14 * max(1.0, float(ref))


def test_sphere_areas():
    assert sphere_area(3) == 4 * sp.pi
    assert sphere_area(2) == 2 * sp.pi
    assert sp.simplify(2 * flux_integral(0, 2) - sphere_area(2)) == 0


# --- the 2-D collision engine against a direct quadrature of (b7) ---------------------------

def _quadrature_2d(psi, p1, p2, theta, beta2, a, n=20, n_r=60, n_phi=16, n_chi=20):
    """∫dv1∫dv2 p1(v1)e^{-θv1²} p2(v2)e^{-β2 v2²} ∫dσ̂ Θ(σ̂·g)(σ̂·g)[ψ(v1'') − ψ(v1)] in the plane,
    in centre-of-mass and relative velocities (θv1² + β2v2² = sG² + bg², s = θ+β2, b = θβ2/s):
    Gauss–Hermite in G, g in polar coordinates (Gauss–Legendre in |g| ≤ 9/√b, the trapezoidal
    rule in its angle, periodic), Gauss–Legendre over the half circle σ̂·ĝ > 0.  Every factor of
    the integrand is analytic in these variables, so each rule converges exponentially."""
    s, b = theta + beta2, theta * beta2 / (theta + beta2)
    x, w = np.polynomial.hermite.hermgauss(n)
    tr, wr = np.polynomial.legendre.leggauss(n_r)
    R = 9 / math.sqrt(b)
    r, wr = (tr + 1) * R / 2, wr * R / 2
    ph = 2 * np.pi * np.arange(n_phi) / n_phi
    tc, wc = np.polynomial.legendre.leggauss(n_chi)
    chi, wc = tc * np.pi / 2, wc * np.pi / 2
    GX, GY, RR, PH = np.meshgrid(x / math.sqrt(s), x / math.sqrt(s), r, ph, indexing="ij")
    W = (np.einsum("i,j,k->ijk", w, w, wr * r * np.exp(-b * r * r))[..., None] / s
         * (2 * np.pi / n_phi) * np.exp(b * 0))
    G = np.stack([GX, GY], -1)
    g = np.stack([RR * np.cos(PH), RR * np.sin(PH)], -1)
    v1 = G + (beta2 / s) * g
    v2 = G - (theta / s) * g
    total = np.zeros(GX.shape)
    for ck, wk in zip(chi, wc):
        sig = np.stack([np.cos(PH + ck), np.sin(PH + ck)], -1)
        sg = RR * np.cos(ck)
        v1pp = v1 - a * sg[..., None] * sig
        total += wk * sg * (psi(v1pp) - psi(v1))
    return float(np.sum(W * total * p1(v1) * p2(v2)))


def test_engine_2d_against_quadrature():
    V, W = S.V2, S.W2
    x1 = (V.T * V)[0, 0]
    x2 = (W.T * W)[0, 0]
    th, a_val = sp.Rational(7, 5), sp.Rational(6, 5)
    c1v, c2v = sp.Rational(1, 5), sp.Rational(-1, 4)
    psi = x1**2 - 3 * x1
    f1 = (1 + c1v * (x1**2 - 2 * x1)) * sp.exp(-th * x1)
    f2 = (1 + c2v * x2) * sp.exp(-x2)
    eng = float(collision_moment(psi, f1, f2, a=S.a, v=V, w=W).xreplace({S.a: a_val}).evalf(30))
    q = _quadrature_2d(lambda u: np.sum(u * u, -1) ** 2 - 3 * np.sum(u * u, -1),
                       lambda u: 1 + float(c1v) * (np.sum(u * u, -1) ** 2 - 2 * np.sum(u * u, -1)),
                       lambda u: 1 + float(c2v) * np.sum(u * u, -1), float(th), 1.0, float(a_val))
    assert abs(eng - q) < 1e-10 * abs(q), (eng, q)


def test_engine_2d_vector_moment_against_quadrature():
    # The ν_a-type moment: ψ = v, Φ1 = v e^{-θv²} (contracted), Gaussian gas.
    V, W = S.V2, S.W2
    x1 = (V.T * V)[0, 0]
    th, a_val = sp.Rational(3, 4), sp.Rational(4, 5)
    eng = float(collision_moment(V, V * sp.exp(-th * x1), sp.exp(-(W.T * W)[0, 0]), a=S.a, v=V, w=W)
                .xreplace({S.a: a_val}).evalf(30))
    # Contracted: Σ_i v1_i [ψ_i(v1'') − ψ_i(v1)] = v1·(v1'' − v1).
    q = _quadrature_2d(lambda u: u[..., 0], lambda u: u[..., 0], lambda u: np.ones(u.shape[:-1]),
                       float(th), 1.0, float(a_val))
    q += _quadrature_2d(lambda u: u[..., 1], lambda u: u[..., 1], lambda u: np.ones(u.shape[:-1]),
                        float(th), 1.0, float(a_val))
    assert abs(eng - q) < 1e-10 * abs(q), (eng, q)


# --- the gas HCS against van Noije & Ernst (d = 2 and 3) --------------------------------------

@pytest.mark.parametrize("d", [2, 3])
def test_gas_hcs_van_noije_ernst(d):
    al = S.alpha22
    a2 = 16 * (1 - al) * (1 - 2 * al**2) / (9 + 24 * d - al * (41 - 8 * d) + 30 * al**2 * (1 - al))
    zeta = (sp.sqrt(2) * sp.pi ** sp.Rational(d - 1, 2) / (d * sp.gamma(sp.Rational(d, 2)))
            * (1 - al**2) * (1 + sp.Rational(3, 16) * a2))
    g = gas_hcs(d)
    assert sp.cancel(g.c2 - 2 * a2) == 0
    assert sp.simplify(g.zeta_star.xreplace({S.chi22: 1, S.c2: 2 * a2}) - zeta) == 0
    assert g.v2_identity == 0


@pytest.mark.parametrize("alpha", [0.3, 0.6, 0.8, 0.95])
def test_runtime_gas_disks_van_noije_ernst(alpha):
    d = 2
    a2 = 16 * (1 - alpha) * (1 - 2 * alpha**2) / (9 + 24 * d - alpha * (41 - 8 * d) + 30 * alpha**2 * (1 - alpha))
    zeta = math.sqrt(2) * math.pi ** 0.5 / (2 * math.gamma(1.0)) * (1 - alpha**2) * (1 + 3 * a2 / 16)
    assert td.c2(alpha, dim=2) == pytest.approx(2 * a2, rel=1e-13)
    assert td.zeta_star(alpha, dim=2) == pytest.approx(zeta, rel=1e-13)


# --- elastic limits and equipartition for disks ------------------------------------------------

def test_elastic_self_diffusion_disks():
    # D = (1/(2nσ))√(T/(πm)) by hand (first Chapman–Enskog approximation for disks), i.e.
    # D* = n σ D/v0 = 1/(2√(2π)) with v0 = √(2T/m).
    ref = 1 / (2 * math.sqrt(2 * math.pi))
    assert td.diffusion(1.0, 1.0, 1.0, order=1, dim=2) == pytest.approx(ref, rel=1e-14)
    assert td.D0_1(1.0, 1.0, dim=2) == pytest.approx(ref, rel=1e-14)


def test_elastic_tracer_disks_first_approximation():
    # Elastic Lorentz-type first approximation for disks: the tracer's ν_a* = √π (σ12/σ2) μ21 · 2
    # √(1+θ)/√θ at θ = μ, so D*[1] = 1/(2θ ν_a*) = √(1+μ)/(4√(πμ) σ12/σ2) (ζ* = 0).
    for mu, om in [(0.1, 0.5), (1.0, 1.0), (10.0, 2.0)]:
        s12 = (1 + om) / 2
        ref = math.sqrt(1 + mu) / (4 * math.sqrt(math.pi * mu) * s12)
        assert td.D0_1(mu, om, dim=2) == pytest.approx(ref, rel=1e-13)


@pytest.mark.parametrize("alpha", [0.5, 0.8, 0.95])
def test_equipartition_mechanically_equivalent_disks(alpha):
    assert td.temperature_ratio(alpha, 1.0, 1.0, dim=2) == pytest.approx(1.0, abs=1e-13)
    assert td.c1(alpha, 1.0, 1.0, dim=2) == pytest.approx(td.c2(alpha, dim=2), rel=1e-10)


def test_elastic_gamma_one_disks():
    assert np.allclose(td.temperature_ratio(1.0, [0.1, 3.0, 30.0], [0.5, 1.0, 2.0], dim=2), 1.0, atol=1e-13)


# --- Enskog factors for disks ------------------------------------------------------------------

def test_henderson_chi():
    p = sp.Rational(3, 10)
    assert chi22_disks().xreplace({S.phi: p}) == (1 - sp.Rational(7, 16) * p) / (1 - p) ** 2
    # the tracer mixture form reduces to Henderson's for ω = 1
    assert sp.cancel(chi12_disks().xreplace({S.omega: 1}) - chi22_disks()) == 0
    for phi in (0.1, 0.3):
        assert td.zeta_star(0.9, phi=phi, dim=2) == pytest.approx(
            (1 - 7 * phi / 16) / (1 - phi) ** 2 * td.zeta_star(0.9, dim=2), rel=1e-14)


# --- the keyword itself ------------------------------------------------------------------------

def test_dim3_explicit_is_the_default():
    args = (0.7, [0.2, 1.0, 5.0], [0.5, 1.0, 2.0])
    assert np.array_equal(td.diffusion(*args, dim=3), td.diffusion(*args))
    assert np.array_equal(td.temperature_ratio(*args, dim=3), td.temperature_ratio(*args))


@pytest.mark.parametrize("kw", [dict(hcs_order=2),
                                dict(order=4, hcs_order=3), dict(order="sonine", hcs_order="auto"),
                                dict(hcs_order="exact")])
def test_not_available_in_2d_names_dim(kw):
    # order="exact" and "auto" are available for disks (tests/test_exact_2d.py, test_auto_2d.py);
    # D on an improved or the exact HCS is not (a Sonine order on the exact HCS is a ValueError in
    # 3-D; here the 2-D refusal comes first)
    with pytest.raises(NotImplementedError, match="dim=2"):
        td.diffusion(0.8, 1.0, 1.0, dim=2, **kw)


def test_hcs_orders_not_available_in_2d():
    with pytest.raises(NotImplementedError, match="dim=2"):
        td.temperature_ratio(0.8, 1.0, 1.0, hcs_order="auto", dim=2)
    with pytest.raises(NotImplementedError, match="dim=2"):
        td.reference_state(0.8, 1.0, 1.0, hcs_order="auto", dim=2)
    with pytest.raises(NotImplementedError, match="dim=2"):
        td.c2(0.8, hcs_order="exact", dim=2)


@pytest.mark.parametrize("bad, err", [(4, ValueError), (1, ValueError), (2.0, TypeError), ("2", TypeError),
                                      (True, TypeError)])
def test_bad_dim(bad, err):
    with pytest.raises(err, match="dim"):
        td.diffusion(0.8, 1.0, 1.0, dim=bad)
    with pytest.raises(err, match="dim"):
        td.D0_1(1.0, 1.0, dim=bad)


def test_heavy_disk_beyond_the_estimate_is_nan():
    r = td.diffusion(0.5, 100.0, 1.0, dim=2, full_output=True)
    # beyond the Maxwellian μ_c estimate for disks (≈ 4.7 here): ordered, NaN; D's own failure code
    # (here the 2×2 determinant) keeps precedence where both apply, as in 3-D
    assert np.isnan(r.value) and r.status in (td.ORDERED_PHASE, td.DET_NONPOSITIVE)
    assert bool(r.reference.ordered)


# --- the N×N Sonine system for disks (derive/galerkin.py, generated/_sonine_tables_2d.py) -----

def test_galerkin_disks_reproduces_the_2x2_system():
    from derive import galerkin as G
    from derive.diffusion import sonine_system
    ss = sonine_system(2)
    nu = {S.nu_a: ss.nu["nu_a"], S.nu_b: ss.nu["nu_b"], S.nu_c: ss.nu["nu_c"], S.nu_d: ss.nu["nu_d"]}
    pt = {S.theta: sp.Rational(7, 3), S.a: sp.Rational(5, 4), S.c2: sp.Rational(-1, 10), S.c1: sp.Rational(1, 7),
          S.zeta_star: sp.Rational(1, 3), S.chi12: 1, S.s12: sp.Rational(3, 2), S.gamma: sp.Rational(2, 5)}
    for N, ref in ((1, ss.Dstar_first), (2, ss.Dstar_second)):
        got = G.galerkin_system(N, 2).dstar().xreplace(pt)
        want = ref.xreplace(nu).xreplace(pt)
        assert abs(sp.N(got - want, 30)) < 1e-25 * abs(sp.N(want, 30))


def _lorentz_ratio(N, mu=mp.mpf("1e-7")):
    """D[N]/D[1] for an elastic tracer with μ → 0 from the emitted 2-D tables (60 digits)."""
    from generated import _sonine_tables_2d as T
    with mp.workdps(60):
        tau = mu / (1 + mu)
        a = 2 / (1 + mu)

        table = T.COLLISION                  # layout of derive.tables: terms (c2 power, a power, τ coefficients)
        assert table["prefactor"] == (2, 1, 1) and table["tau_half"] == -1     # 2√π τ^(A − 1/2): disks

        def C(i, j):
            A, B, terms = table["entries"][(i, j)]
            s = mp.mpf(0)
            for r, k, cs in terms:
                if r == 0:
                    s += sum(mp.mpf(c) * tau**p for p, c in enumerate(cs)) * a**k
            return 2 * mp.sqrt(mp.pi) * tau ** (A - mp.mpf(1) / 2) * (1 - tau) ** B * s

        def d(n):
            M = mp.matrix([[-C(i, j) for j in range(n)] for i in range(n)])
            x = mp.lu_solve(M, mp.matrix([mp.mpf(T.R0[i]) for i in range(n)]))
            return -x[0] / (2 * mu)

        return float(d(N) / d(1))


def test_galerkin_disks_lorentz_limit():
    # The 2-D Lorentz gas (μ → 0, elastic): D_exact/D[1] = 3π/8 (the 3-D value is 32/(9π)); the
    # Sonine series approaches it from below, monotonically.
    ratios = [_lorentz_ratio(N) for N in (2, 4, 6, 8, 10)]
    assert all(b > a for a, b in zip(ratios, ratios[1:]))
    assert ratios[-1] < 3 * math.pi / 8
    assert abs(ratios[-1] - 3 * math.pi / 8) < 0.01 * 3 * math.pi / 8


# --- the HCS Sonine hierarchy for disks (derive/hcs_sonine.py, generated/_hcs_tables_2d.py) -----

@pytest.mark.parametrize("alpha", [0.3, 0.7, 0.9])
def test_hcs_tables_disks_linear_order_is_van_noije_ernst(alpha):
    # The p = 1, 2 moment equations of the gas, linear in a2, are van Noije & Ernst's a2 at d = 2.
    from generated import _hcs_tables_2d as T
    a = (1 + alpha) / 2
    pref = 2 * math.sqrt(2 * math.pi)

    assert T.GAS["prefactor"] == (2, 1, 2) and T.GAS["tau_half"] == 0      # 2√(2π), no τ at θ = 1

    def t(p, i, j):
        terms = T.GAS["entries"][(p, i, j)][2]          # layout of derive.tables: one term, powers of a
        return pref * sum(g * a**l for (cs,) in terms for l, g in enumerate(cs))

    z0, z1 = -t(1, 0, 0), -(t(1, 2, 0) + t(1, 0, 2))          # ζ* = −π^-2 I22[x] = z0 + a2 z1
    m0, m1 = T.MOMENT[2][0], T.MOMENT[2][2]
    e0 = 2 * z0 * m0 + t(2, 0, 0)
    e1 = 2 * (z0 * m1 + z1 * m0) + t(2, 2, 0) + t(2, 0, 2)
    d = 2
    vne = 16 * (1 - alpha) * (1 - 2 * alpha**2) / (9 + 24 * d - alpha * (41 - 8 * d) + 30 * alpha**2 * (1 - alpha))
    assert -e0 / e1 == pytest.approx(vne, rel=1e-12)


@pytest.mark.parametrize("p, i, j", [(2, 2, 0), (3, 2, 3)])
def test_hcs_tables_disks_against_the_engine(p, i, j):
    from derive import hcs_sonine as H
    from derive.sonine import sonine_poly
    V, W = S.V2, S.W2
    xv, xw = (V.T * V)[0, 0], (W.T * W)[0, 0]
    th, av = sp.Rational(7, 3), sp.Rational(5, 4)
    f1 = th * sonine_poly(i, th * xv, 0) * sp.exp(-th * xv)
    f2 = sonine_poly(j, xw, 0) * sp.exp(-xw)
    ref = collision_moment((th * xv) ** p, f1, f2, a=S.a, v=V, w=W).xreplace({S.a: av}) / sp.pi**2
    A, B, tab = H.moment_table(p, i, j, 2)
    tau = th / (1 + th)
    got = 2 * sp.sqrt(sp.pi) * tau ** (A + sp.Rational(1, 2)) * (1 - tau) ** B * sum(
        sp.Rational(c.numerator, c.denominator) * tau**k * av**l for (k, l), c in tab.items())
    assert sp.simplify(got - ref) == 0


# --- the runtime's N×N system and Sonine HCS for disks (solvers/galerkin.py, hcs_sonine.py) ----

@pytest.mark.parametrize("alpha, mu, omega", [(0.8, 2.0, 1.2), (0.5, 0.3, 0.7), (0.95, 5.0, 2.0), (1.0, 1.0, 1.0)])
def test_galerkin_runtime_disks_orders_1_2_are_the_closed_forms(alpha, mu, omega):
    # Orders 1 and 2 of the N×N path against D[1], D[2] of generated/_kernels_2d.py (the
    # closed forms, derived without the N×N tables), on the same first-Sonine reference state.
    from tracerdiff.solvers import galerkin
    from tracerdiff.validate import points
    st = td.reference_state(alpha, mu, omega, dim=2)
    pts = points(alpha, mu, omega, dim=2)
    for N in (1, 2):
        got = galerkin.solve(N, np.atleast_1d(st.theta), pts.a, np.atleast_1d(st.c1), np.atleast_1d(st.c2),
                             np.atleast_1d(st.zeta_star), pts.scale, dim=2)[0][0]
        assert got == pytest.approx(td.diffusion(alpha, mu, omega, order=N, dim=2, check_accuracy=False), rel=1e-12)


def test_galerkin_runtime_disks_lorentz_limit():
    # μ → 0, elastic: D[N]/D[1] rises monotonically towards 3π/8 (the 2-D Lorentz gas), now at runtime
    # (the truncated values: the default check flags D[1], D[2] there, 15 % and 7 % off).
    mu = 1e-8
    d1 = td.diffusion(1.0, mu, 1.0, order=1, dim=2, check_accuracy=False)
    ratios = [td.diffusion(1.0, mu, 1.0, order=N, dim=2, check_accuracy=False) / d1 for N in range(1, 11)]
    assert ratios[1] == pytest.approx(1.1, rel=1e-6)           # D[2]/D[1] → 11/10 by hand at μ → 0
    assert all(b > a for a, b in zip(ratios, ratios[1:]))
    assert ratios[-1] < 3 * math.pi / 8
    assert abs(ratios[-1] - 3 * math.pi / 8) < 0.01 * 3 * math.pi / 8
    # and the runtime agrees with the 60-digit evaluation of the same tables within its own
    # rounding estimate (float64 D[10] loses ~1e-8 to cancellation; the estimate is ~4e-7)
    for N in (4, 10):
        r = td.diffusion(1.0, mu, 1.0, order=N, dim=2, full_output=True)
        err = abs(r.value / d1 / _lorentz_ratio(N, mp.mpf(mu)) - 1)
        assert r.status == td.OK and err <= r.diagnostics["rounding"] < 1e-6


def test_galerkin_runtime_disks_elastic_self_diffusion():
    # Elastic self-diffusion D[N]/D[1], N = 1 … 6: 1, 43/42 and the independent Gauss quadrature of
    # the Boltzmann–Lorentz operator in benchmarks/disk_sonine_quadrature.py (its printed digits).
    ref = [1.0, 43 / 42, 1.0264436, 1.0269275, 1.0270438, 1.0270770]
    d1 = td.diffusion(1.0, 1.0, 1.0, order=1, dim=2)
    got = [td.diffusion(1.0, 1.0, 1.0, order=N, dim=2) / d1 for N in range(1, 7)]
    assert got[1] == pytest.approx(43 / 42, rel=1e-13)
    assert np.allclose(got, ref, rtol=0, atol=1e-7)
    r = td.diffusion(1.0, 1.0, 1.0, order="sonine", rtol=1e-5, dim=2, full_output=True)
    assert r.status == td.OK and r.value / d1 == pytest.approx(1.02709, abs=1e-5)


def _van_noije_ernst_2d(alpha):
    a2 = 16 * (1 - alpha) * (1 - 2 * alpha**2) / (57 - 25 * alpha + 30 * alpha**2 * (1 - alpha))
    return a2, math.sqrt(2 * math.pi) / 2 * (1 - alpha**2) * (1 + 3 * a2 / 16)


def test_hcs_sonine_disks_order_2_is_van_noije_ernst_at_linear_order():
    # M = 2: a2 = van Noije–Ernst's a2 up to O((1 − α)²) (relative error O(1 − α)); ζ* with that
    # a2 up to O(a2²) (relative O((1 − α)²)).
    for alpha in (0.9, 0.99, 0.999):
        a2, zeta = _van_noije_ernst_2d(alpha)
        e = 1 - alpha
        assert abs(td.c2(alpha, hcs_order=2, dim=2) / (2 * a2) - 1) < 1.5 * e
        assert abs(td.zeta_star(alpha, hcs_order=2, dim=2) / zeta - 1) < 2 * e**2


@pytest.mark.parametrize("alpha", [0.8, 0.9])
def test_hcs_sonine_disks_converges_in_M(alpha):
    c2 = [td.c2(alpha, hcs_order=M, dim=2) for M in range(2, 6)]
    zeta = [td.zeta_star(alpha, hcs_order=M, dim=2) for M in range(2, 6)]
    gamma = [td.temperature_ratio(alpha, 3.0, 1.5, hcs_order=M, dim=2) for M in range(2, 6)]
    for seq in (c2, zeta, gamma):
        steps = np.abs(np.diff(seq))
        assert np.all(steps[1:] < 0.5 * steps[:-1]), seq


@pytest.mark.parametrize("M", [2, 3, 4, 5])
@pytest.mark.parametrize("alpha", [0.3, 0.6, 0.8])
def test_hcs_sonine_disks_equipartition_mechanically_equivalent(M, alpha):
    # A disk of the gas's mass and size: γ = 1 and b_k = a_k exactly at any order.
    r = td.temperature_ratio(alpha, 1.0, 1.0, hcs_order=M, dim=2, full_output=True)
    assert r.status == td.OK and r.value == pytest.approx(1.0, abs=1e-12)
    assert td.c1(alpha, 1.0, 1.0, hcs_order=M, dim=2) == pytest.approx(td.c2(alpha, hcs_order=M, dim=2),
                                                                         abs=1e-11)
    st = td.reference_state(alpha, 1.0, 1.0, hcs_order=M, dim=2)
    assert np.allclose(st.impurity_sonine, st.gas_sonine, rtol=0, atol=1e-11)


def test_hcs_sonine_disks_elastic_is_maxwellian():
    assert np.allclose(td.temperature_ratio(1.0, [0.1, 3.0], [0.5, 2.0], hcs_order=4, dim=2), 1.0, atol=1e-13)
    assert td.c2(1.0, hcs_order=5, dim=2) == 0.0

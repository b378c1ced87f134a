"""The N×N Sonine system of (3.11) — derivation, emitted tables, batched solve.

Independent references used here:
* the closed forms of the second Sonine approximation (derive/diffusion.py, itself checked
  against the paper's (3.17)-(3.19), (a11));
* the general collision engine (derive/collision.py) for the entries with i, j ≤ 2;
* the brute-force product quadrature of derive/reference/quadrature.py (no σ̂ = ẑ, no moment
  tables) for higher entries;
* the exact Lorentz-gas Sonine sequence, derived below from ν(v) = π n2 σ12² v;
* mpmath at 100 digits of the exact θ-form entries (not the emitted τ tables);
* the committed DSMC value of elastic self-diffusion with its error bar.
"""
import json
import math
import random
from fractions import Fraction
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

import tracerdiff as td
from tracerdiff.solvers import galerkin as GA
from tracerdiff.validate import collision_scale, size_ratio
from derive import galerkin as G
from derive import symbols as S
from derive.reference import lorentz_sequence, mp_sonine

ROOT = Path(__file__).resolve().parent.parent


def _rational_point(rng):
    return {S.theta: sp.Rational(rng.randint(1, 30), 7) ** 2, S.a: sp.Rational(rng.randint(1, 19), 10),
            S.c2: sp.Rational(rng.randint(-9, 9), 50), S.c1: sp.Rational(rng.randint(-9, 9), 50),
            G.zeta_star: sp.Rational(rng.randint(1, 9), 10), S.chi12: sp.Rational(rng.randint(5, 19), 10),
            S.s12: sp.Rational(rng.randint(5, 19), 10), S.gamma: sp.Rational(rng.randint(5, 19), 10)}


# --- derivation -------------------------------------------------------------------------

@pytest.mark.parametrize("N", [1, 2])
def test_orders_one_two_equal_closed_forms_exactly(N):
    """D*[N] of the Galerkin system = D*[1], D*[2] of (3.20), (3.19)/(a11), exactly."""
    from derive.diffusion import sonine_system, NU_SYMBOLS, zeta_star
    ss = sonine_system()
    old = (ss.Dstar_first, ss.Dstar_second)[N - 1]
    old = old.subs(dict(zip(NU_SYMBOLS, [ss.nu[k] for k in ("nu_a", "nu_b", "nu_c", "nu_d")])))
    old = old.subs(zeta_star, G.zeta_star)
    new = G.galerkin_system(N).dstar()
    rng = random.Random(7 + N)
    for _ in range(4):
        pt = _rational_point(rng)
        assert sp.nsimplify(old.subs(pt) - new.subs(pt)) == 0


@pytest.mark.parametrize("i,j", [(0, 2), (2, 0), (2, 1), (2, 2)])
def test_entries_match_general_engine(i, j):
    """C_ij from the reduced engine = the same (b7) moment from collision.py, exactly."""
    from derive.collision import collision_moment
    from derive.sonine import sonine_poly, phi2, vsq, V, W
    th = S.theta
    x = th * vsq(V)
    psi = V * sonine_poly(i, x)
    f1 = th ** sp.Rational(3, 2) * sp.exp(-th * vsq(V)) * V * sonine_poly(j, x)
    general = sp.Rational(2, 3) * th * collision_moment(psi, f1, phi2(W), a=S.a) / sp.pi ** 3
    reduced = G.collision_entry_expr(i, j)
    rng = random.Random(11)
    for _ in range(3):
        pt = {th: sp.Rational(rng.randint(1, 30), 7) ** 2, S.a: sp.Rational(rng.randint(1, 19), 10),
              S.c2: sp.Rational(rng.randint(-9, 9), 50)}
        # θ and 1+θ squares of rationals? only θ is; compare numerically at 40 digits.
        d = sp.N(general.subs(pt) - reduced.subs(pt), 40)
        assert abs(d) <= 1e-30 * abs(sp.N(general.subs(pt), 40))


@pytest.mark.parametrize("i,j,theta,a,c2", [(3, 3, 0.7, 1.3, 0.05), (4, 2, 2.5, 0.6, -0.03),
                                            (1, 4, 0.2, 1.8, 0.0)])
def test_entries_match_product_quadrature(i, j, theta, a, c2):
    """Higher entries against derive/reference/quadrature.py (shares no code or trick)."""
    from derive.reference import collision_moment_quadrature, laguerre
    def S_k(k, v):
        return laguerre(k, 1.5, theta * np.sum(v * v, axis=-1))

    psi = lambda v: v * S_k(i, v)[..., None]
    P1 = lambda v: v * S_k(j, v)[..., None]

    def P2(w):
        x = np.sum(w * w, axis=-1)
        return 1 + c2 / 4 * (x * x - 5 * x + 3.75)
    n = (2 * i + 1) + (2 * j + 1) + 4
    I = collision_moment_quadrature(psi, P1, P2, theta=theta, a=a, n=n, n_psi=2 * i + 1)
    ref = 2 * theta / 3 * theta ** 1.5 * I / math.pi ** 3
    e = G.collision_entry_expr(i, j)
    val = float(e.subs({S.theta: sp.Float(theta, 30), S.a: sp.Float(a, 30), S.c2: sp.Float(c2, 30)}))
    assert val == pytest.approx(ref, rel=1e-9)


def test_time_derivative_and_rhs_are_the_sonine_relations():
    """P_ij and r_i from their definitions agree with the Laguerre identities:
    P is lower bidiagonal (x S_j couples j, j+1 only downwards after projection) and
    r_i = −δ_i0 − c1 ⟨S_i σ1⟩ with σ1 = (x² − 5x + 15/4)/4 = L_2^{(1/2)}(x)/2."""
    N = 6
    P = G.time_derivative_matrix(N)
    for i in range(N):
        for j in range(N):
            if j > i or j < i - 1:
                assert P[i][j] == 0
    assert P[0][0] == Fraction(1, 2)
    r = G.rhs_table(N)
    assert [x[0] for x in r] == [-1] + [0] * (N - 1)
    # σ1 = (1/2)(L_2^{(3/2)} − L_1^{(3/2)}) since L_n^{(α)} = L_n^{(α+1)} − L_{n−1}^{(α+1)};
    # ⟨S_k²⟩ = Γ(k+5/2)/(k! Γ(5/2)).
    norm = lambda k: math.prod(Fraction(2 * l + 5, 2) for l in range(k)) / math.factorial(k)
    assert r[1][1] == Fraction(1, 2) * norm(1)
    assert r[2][1] == -Fraction(1, 2) * norm(2)
    assert all(x[1] == 0 for x in r[3:])


def test_emitted_tables_are_the_derived_entries():
    """The float tables in generated/_sonine_tables.py are the exact τ-form coefficients,
    each rounded once."""
    from generated import _sonine_tables as T
    entries = T.COLLISION["entries"]
    for (i, j) in [(0, 0), (3, 5), (9, 9), (9, 0)]:
        q, table = G.tau_form(i, j)
        assert entries[(i, j)][:2] == (0, q)
        emitted = {}
        for r, k, coeffs in entries[(i, j)][2]:
            for p, c in enumerate(coeffs):
                if c:
                    emitted[(p, k, r)] = c
        assert emitted == {key: float(c) for key, c in table.items()}


# --- numerics: closed forms, mpmath, physics limits --------------------------------------

def _random_points(n, seed):
    rng = np.random.default_rng(seed)
    mu = 10 ** rng.uniform(-3, 3, n)
    om = 10 ** rng.uniform(-1, 1, n)
    al = rng.uniform(0.05, 1, n)
    al22 = rng.uniform(0.05, 1, n)
    return al, mu, om, al22


def test_orders_one_two_match_closed_form_kernels(report):
    """galerkin.solve at N = 1, 2 vs the closed-form kernels at 1000 points: ≤ 1e-13 where the
    problem is well conditioned (rounding estimate ≤ 1e-14), within the estimate elsewhere
    (near a sign change of the determinant both forms lose digits; the closed form more,
    checked against mpmath in test_closed_form_loses_more_where_ill_conditioned)."""
    al, mu, om, al22 = _random_points(1000, 5)
    for N in (1, 2):
        res = td.diffusion(al, mu, om, alpha22=al22, order=N, full_output=True)
        ok = res.status == td.OK
        th = mu / res.gamma
        d, _, _, est = GA.solve(N, th[ok], ((1 + al) / (1 + mu))[ok], res.c1[ok], res.c2[ok],
                                res.zeta_star[ok], size_ratio(om)[ok] ** 2)
        rel = np.abs(d / res.value[ok] - 1)
        well = est <= 1e-14
        report[f"N={N} vs closed form, max rel (well conditioned: {well.mean():.0%})"] = (
            f"{rel[well].max():.1e}; elsewhere {rel[~well].max() if (~well).any() else 0:.1e}")
        assert rel[well].max() <= 1e-13
        assert np.all(rel <= 1e-13 + 2 * est)


def _mp_dstar(N, th, a, c1, c2, zeta, pack):
    return mp_sonine(100).dstar(N, th, a, c1, c2, zeta, pack)


def test_high_orders_against_mpmath_and_rounding_estimate(report):
    """D[N], N = 3 … 10, from the float64 tables vs 100-digit mpmath of the exact entries at
    random physical points; the API's rounding estimate must bound the actual error."""
    al, mu, om, al22 = _random_points(25, 9)
    res = td.temperature_ratio(al, mu, om, alpha22=al22, full_output=True)
    ok = np.nonzero(res.status == td.OK)[0]
    worst = {}
    for k in ok:
        th = mu[k] / res.gamma[k]
        a = (1 + al[k]) / (1 + mu[k])
        pack = ((1 + om[k]) / 2) ** 2
        args = [np.array([x]) for x in (th, a, res.c1[k], res.c2[k], res.zeta_star[k], pack)]
        for N in (3, 6, 10):
            d, _, _, est = GA.solve(N, *args)
            ref = float(_mp_dstar(N, th, a, res.c1[k], res.c2[k], res.zeta_star[k], pack))
            err = abs(d[0] / ref - 1)
            w = worst.setdefault(N, [0.0, 0.0])
            w[0], w[1] = max(w[0], err), max(w[1], est[0])
            assert err <= max(est[0], 4e-16), (N, mu[k], al[k], err, est[0])
    report["D[N] float64 vs mpmath (max rel err, max estimate)"] = {
        N: f"{e:.1e} / {b:.1e}" for N, (e, b) in worst.items()}
    assert worst[3][0] <= 1e-13


def test_closed_form_loses_more_where_ill_conditioned():
    """Where the two disagree most in the scan above (μ ≈ 12.7, α12 ≈ 0.667, α22 ≈ 0.119:
    a strongly cooling gas, the (a11) system ill conditioned), the N×N path is the accurate
    one against mpmath."""
    al, mu, om, al22 = 0.6665952401780251, 12.74181438656319, 1.223547823674994, 0.11870445050619413
    # the first-Sonine (c11) root and the closed form (3.19) itself, from its kernel: the API
    # reports ORDERED_PHASE here (beyond the Santos–Dufty point), but the float accuracy of the
    # two forms of the truncated system is the question (check_ordered=False)
    res = td.temperature_ratio(al, mu, om, alpha22=al22, full_output=True, check_ordered=False)
    th = mu / res.gamma
    nu = td.nu_star(al, mu, om, alpha22=al22, check_ordered=False)
    closed = td.kernels.dstar_second(nu["nu_a"], nu["nu_b"], nu["nu_c"], nu["nu_d"], res.zeta_star, th,
                                     res.gamma, res.c1)
    a = (1 + al) / (1 + mu)
    pack = size_ratio(om) ** 2
    ref = float(_mp_dstar(2, th, a, res.c1, res.c2, res.zeta_star, pack))
    d, _, _, est = GA.solve(2, *(np.array([x]) for x in (th, a, res.c1, res.c2, res.zeta_star, pack)))
    assert abs(d[0] / ref - 1) <= est[0]
    assert abs(d[0] / ref - 1) <= abs(closed / ref - 1) + 1e-15


def test_lorentz_gas_sequence(report):
    """α = 1, μ → 0: D[N]/D[1] follows 1, 13/12, 425/384, … → 32/(9π) (exact Lorentz gas)."""
    seq = [lorentz_sequence(N) for N in range(1, G.N_MAX + 1)]
    assert seq[1] == sp.Rational(13, 12)
    assert float(seq[-1]) < 32 / (9 * math.pi) and float(seq[-1]) > float(seq[-2])
    mu = 1e-7
    # float_rtol applies to the N×N systems only: D[1], D[2] are closed forms
    d = [td.diffusion(1.0, mu, 1.0, order=N, check_accuracy=False, **({"float_rtol": 1e-6} if N >= 3 else {}))
         for N in range(1, G.N_MAX + 1)]
    dev = [abs(d[N] / d[0] / float(seq[N]) - 1) for N in range(G.N_MAX)]
    report["Lorentz mu=1e-7: max |D[N]/D[1] / exact - 1|"] = f"{max(dev):.1e}"
    assert max(dev) <= 1e-6           # the O(μ) corrections of a finite mass


def test_elastic_self_diffusion_converges_to_dsmc(report):
    """α = 1, μ = ω = 1: the orders converge (Cauchy) and D[10]/D0[1] agrees with the
    committed DSMC value within 3σ."""
    d = np.array([td.diffusion_ratio(1.0, 1.0, 1.0, order=N) for N in range(1, G.N_MAX + 1)])
    assert abs(d[-1] / d[-2] - 1) < 1e-6
    data = json.loads((ROOT / "docs/data/dsmc_fig4_mu1_om1_a1.json").read_text())
    val, err = data["D_over_D01"], data["D_over_D01_err"]
    report["elastic self-diffusion D[10]/D0[1] vs DSMC"] = f"{d[-1]:.5f} vs {val:.4f}±{err:.4f}"
    assert abs(d[-1] - val) <= 3 * err
    assert d[1] == pytest.approx(59 / 58, rel=1e-13)      # (3.23) at μ = 1


def test_heavy_tracer_elastic_orders_collapse():
    """α = 1, μ → ∞ (Brownian limit): Sonine corrections vanish like 1/(30μ²) (3.23)."""
    for mu in (30.0, 300.0):
        d1 = td.diffusion(1.0, mu, 1.0, order=1)
        d2 = td.diffusion(1.0, mu, 1.0, order=2)
        d10 = td.diffusion(1.0, mu, 1.0, order=10)
        assert d2 / d1 == pytest.approx((30 * mu**2 + 16 * mu + 13) / (30 * mu**2 + 16 * mu + 12), rel=1e-13)
        assert abs(d10 / d1 - 1) <= 2 / (30 * mu**2)


# --- the API: order validation, the converged order ('sonine'), and the failure regimes -----------------------------

@pytest.mark.parametrize("bad", [0, 11, 2.5, True, "3", "best", None])
def test_order_validation(bad):
    with pytest.raises(ValueError, match="order"):
        td.diffusion(0.9, 1.0, 1.0, order=bad)


def test_sonine_order_self_diffusion():
    """Self-diffusion at α = 0.9: converges at a low order; the value is within rtol of the
    next order by construction, and within a few rtol of D[10]."""
    res = td.diffusion(0.9, 1.0, 1.0, order="sonine", rtol=1e-6, full_output=True)
    assert res.status == td.OK and 2 <= res.order <= 6
    n = int(res.order)
    nxt = td.diffusion(0.9, 1.0, 1.0, order=n + 1)
    assert abs(nxt / res.value - 1) <= 1e-6
    assert abs(td.diffusion(0.9, 1.0, 1.0, order=10) / res.value - 1) <= 1e-5
    loose = td.diffusion(0.9, 1.0, 1.0, order="sonine", rtol=1e-2, full_output=True)
    assert loose.order < res.order


def test_pinned_series_not_converged():
    """μ = 8, ω = 2, α = 0.5: the series oscillates at the 1e-4 level up to N = 10 —
    'sonine' at rtol 1e-6 says so instead of returning a number."""
    res = td.diffusion(0.5, 8.0, 2.0, order="sonine", rtol=1e-6, full_output=True)
    assert res.status == td.SERIES_NOT_CONVERGED and np.isnan(res.value)
    d = [td.diffusion(0.5, 8.0, 2.0, order=N) for N in (8, 9, 10)]
    assert abs(d[1] / d[2] - 1) > 1e-6 and abs(d[0] / d[1] - 1) > 1e-6


def test_pinned_float_loss():
    """μ = 1/8, ω = 1/2 at N = 10: the rounding estimate exceeds float_rtol = 1e-8, so the
    element is NaN with FLOAT_LOSS; the default float_rtol (1e-6) returns the value, which
    then agrees with mpmath within the estimate."""
    res = td.diffusion(1.0, 0.125, 0.5, order=10, float_rtol=1e-8, full_output=True)
    assert res.status == td.FLOAT_LOSS and np.isnan(res.value) and res.diagnostics.get("rounding") > 1e-8
    loose = td.diffusion(1.0, 0.125, 0.5, order=10, full_output=True)
    assert loose.status == td.OK
    mu = 0.125
    ref = float(_mp_dstar(10, mu, 2 / (1 + mu), 0.0, 0.0, 0.0, 0.75**2))
    assert abs(loose.value / ref - 1) <= loose.diagnostics.get("rounding")


def test_pinned_no_ce_solution_at_high_order():
    """Equipartition, α = 0.3, μ = 5: ν_a* − ζ*/2 ≤ 0 (the heavy-impurity divergence);
    the N×N path flags it (M_00 is ν_a* − ζ*/2) like the closed form does."""
    for order in (1, 5):
        res = td.diffusion(0.3, 5.0, 1.0, order=order, equipartition=True, full_output=True)
        assert res.status == td.NO_CE_SOLUTION and np.isnan(res.value)


def test_pinned_det_nonpositive_at_high_order():
    """Heavy impurities at strong dissipation: the order-N determinant changes sign —
    DET_NONPOSITIVE, never a number."""
    mus = np.geomspace(5, 1000, 60)
    res = td.diffusion(0.2, mus, 1.0, order=4, full_output=True)
    flagged = res.status == td.DET_NONPOSITIVE
    assert flagged.any()
    assert np.all(np.isnan(res.value[flagged]))
    # The flag is right: the exact (mpmath) determinant is ≤ 0 there.
    k = int(np.argmax(flagged))
    # the truncated system's own reference state (beyond μ_c the API's γ is ORDERED_PHASE)
    r = td.temperature_ratio(0.2, mus[k], 1.0, full_output=True, check_ordered=False)
    th = mus[k] / r.gamma
    ref = mp_sonine(60)
    C, _, _ = ref.entries(th, 1.2 / (1 + mus[k]), r.c2)
    with mp.workdps(60):
        M, _ = ref.system(4, mp.mpf(th), 0, mp.mpf(r.zeta_star), 1, C)
        assert mp.det(M) <= 0


def test_elastic_reference_at_high_order():
    """diffusion_ratio(reference='elastic') at order N divides by the elastic D[N]: = 1 at α = 1."""
    v = td.diffusion_ratio(1.0, np.array([0.5, 2.0]), 1.0, reference="elastic", order=5)
    assert np.allclose(v, 1.0, rtol=1e-12, atol=0)
    # the converged order divides by the elastic D at the order it used: = 1 at α = 1 too
    v = td.diffusion_ratio(1.0, np.array([0.5, 2.0]), 1.0, reference="elastic", order="sonine", rtol=1e-4)
    assert np.allclose(v, 1.0, rtol=1e-12, atol=0)


@pytest.mark.parametrize("opts", [dict(phi=0.2), dict(phi=0.4, alpha22=0.6), dict(sonine_corrections=False),
                                  dict(equipartition=True)])
def test_options_reach_the_nxn_path(opts):
    """phi > 0 (χ12, χ22), the Gaussian and the equipartition variants: the N×N path at
    N = 2 reproduces the closed form under the same options (same γ, c1, c2, ζ*, χ12)."""
    from generated import _kernels as K
    al = np.array([0.5, 0.8, 0.95]); mu = np.array([0.3, 1.0, 4.0]); om = np.array([0.5, 1.0, 2.0])
    res = td.diffusion(al, mu, om, order=2, full_output=True, **opts)
    phi = opts.get("phi", 0.0)
    pack = collision_scale(om, phi)
    d = GA.solve(2, mu / res.gamma, (1 + al) / (1 + mu), res.c1, res.c2, res.zeta_star, pack)[0]
    ok = res.status == td.OK
    assert ok.any()
    assert np.allclose(d[ok], res.value[ok], rtol=1e-12, atol=0)
    d5 = td.diffusion(al, mu, om, order=5, full_output=True, **opts)
    assert np.all(d5.status[ok] == td.OK) and np.all(d5.value[ok] > 0)


def test_pinned_series_diverging_confirmed_by_mpmath():
    """μ = 2, ω = 1, α = 0.5: the corrections shrink to N ≈ 6 and grow again (an asymptotic
    series at strong dissipation).  The exact (mpmath) sequence shows it; the API flags
    D[9], D[10] as SERIES_DIVERGING and keeps D[6]."""
    al, mu, om = 0.5, 2.0, 1.0
    x = td.temperature_ratio(al, mu, om, full_output=True)
    th, a = mu / x.gamma, (1 + al) / (1 + mu)
    seq = [float(_mp_dstar(N, th, a, x.c1, x.c2, x.zeta_star, 1.0)) for N in range(1, 11)]
    steps = [abs(seq[k] - seq[k - 1]) / abs(seq[k]) for k in range(1, 10)]      # Δ2 … Δ10
    assert steps[-1] > 2 * min(steps[:-1]) and steps[-1] > steps[-2] > steps[-3]
    for N, want in ((6, td.OK), (9, td.SERIES_DIVERGING), (10, td.SERIES_DIVERGING)):
        r = td.diffusion(al, mu, om, order=N, check_accuracy=False, full_output=True)
        assert r.status == want, N
    r6 = td.diffusion(al, mu, om, order=6, check_accuracy=False)
    assert r6 == pytest.approx(seq[5], rel=1e-12)
    conv = td.diffusion(al, mu, om, order="sonine", rtol=1e-6, full_output=True)
    assert conv.status == td.SERIES_DIVERGING and np.isnan(conv.value)


def test_pinned_d2_off_by_more_than_one_percent():
    """Light impurities near elastic (μ = 1/8, ω = 1/2, α = 1): D[2] is 2.5 % below D[10]
    (a Lorentz-like slow series); order='sonine' at rtol = 1e-2 does not stop at order 2, and
    the committed DSMC value sides with the higher orders."""
    d2 = td.diffusion_ratio(1.0, 0.125, 0.5, order=2)
    d10 = td.diffusion_ratio(1.0, 0.125, 0.5, order=10, float_rtol=1e-6)
    assert d10 / d2 - 1 > 0.01
    conv = td.diffusion(1.0, 0.125, 0.5, order="sonine", rtol=1e-2, full_output=True)
    assert conv.status == td.OK and conv.order > 2
    data = json.loads((ROOT / "docs/data/dsmc_fig8_mu0.125_om0.5_a1.json").read_text())
    assert abs(d10 - data["D_over_D01"]) <= 2 * data["D_over_D01_err"] < abs(d2 - data["D_over_D01"])


def test_gamma_solve_failure_reaches_the_nxn_path():
    """A γ-solve failure (NO_ROOT, far beyond the physical domain) propagates to order N."""
    r = td.diffusion(0.5, 1e30, 1.0, order=6, full_output=True)
    t = td.temperature_ratio(0.5, 1e30, 1.0, full_output=True)
    assert t.status != td.OK and r.status == t.status and np.isnan(r.value)


def test_lower_order_failure_flags_order_n():
    """μ = 1000, α = 0.7 (heavy impurity, strong dissipation): orders 2-6 have det ≤ 0 and
    orders 7-10 'recover' with values 10-50 % apart; D[10] is flagged, not returned."""
    r = td.diffusion(0.7, 1000.0, 1.0, order=10, full_output=True)
    assert r.status == td.DET_NONPOSITIVE and np.isnan(r.value)
    # the first-Sonine γ beyond μ_c (an input of the raw systems here, not a value of γ)
    x = td.temperature_ratio(0.7, 1000.0, 1.0, full_output=True, check_ordered=False)
    th, a = 1000.0 / x.gamma, 1.7 / 1001.0
    seq = [GA.solve(N, *(np.array([v]) for v in (th, a, x.c1, x.c2, x.zeta_star, 1.0))) for N in range(1, 11)]
    assert any(s[2][0] <= 0 for s in seq[1:6])           # det sign of orders 2..6
    assert abs(seq[8][0][0] / seq[9][0][0] - 1) > 0.05    # and the 'recovered' orders jump


def test_growing_oscillation_is_diverging():
    """Self-diffusion at α = 0.5: the even/odd corrections both grow from N ≈ 8 (mpmath
    agrees, test above for μ = 2): D[10] is SERIES_DIVERGING, D[6] is not."""
    assert td.diffusion(0.5, 1.0, 1.0, order=10, full_output=True).status == td.SERIES_DIVERGING
    assert td.diffusion(0.5, 1.0, 1.0, order=6, full_output=True).status == td.OK


def test_correction_reports_the_last_step():
    """diagnostics["correction"] = |D[N] − D[N−1]|/|D[N]| for order N (the size a fixed order does not
    hide), and for 'sonine' the step that met rtol."""
    r = td.diffusion(0.7, 2.0, 1.0, order=10, full_output=True)
    d9 = td.diffusion(0.7, 2.0, 1.0, order=9)
    assert r.diagnostics["correction"] == pytest.approx(abs(r.value - d9) / r.value, rel=1e-12)
    a = td.diffusion(0.9, 1.0, 1.0, order="sonine", rtol=1e-6, full_output=True)
    nxt = td.diffusion(0.9, 1.0, 1.0, order=int(a.order) + 1)
    assert a.diagnostics["correction"] == pytest.approx(abs(nxt - a.value) / nxt, rel=1e-9)
    assert a.diagnostics["correction"] <= 1e-6

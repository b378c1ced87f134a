"""Heavy intruders: the Fokker–Planck limit (solvers/brownian.py, derive/brownian.py) and the
exact solver's heavy grids against independent numbers: the jump moments by direct quadrature
of the collision rule, the Brownian-limit closed forms (an inelastic heavy intruder in an
elastic gas: T1/T → (1+α12)/2, D* → 3/(16√π s)), the elastic heavy tracer's converged Sonine
series, and DSMC."""
import math

import numpy as np
import pytest

import tracerdiff as td
from tracerdiff.solvers import brownian, exact, grid
from tracerdiff.validate import collision_scale
from tracerdiff.status import ABOVE_RTOL, EXACT_UNRESOLVED, NO_CE_SOLUTION, OK, SLOW_RELAXATION, worst

_GL = np.polynomial.legendre.leggauss(160)


def _hemisphere(k):
    """∫dσ̂ Θ(x) x^k σ̂σ̂ = α 1 + β ĝĝ and ∫dσ̂ Θ(x) x^k σ̂ = ν ĝ by Gauss–Legendre in x = σ̂·ĝ."""
    t, w = _GL
    x, wx = 0.5 * (t + 1), 0.5 * w
    par = 2 * np.pi * np.sum(wx * x**k * x**2)
    perp = 2 * np.pi * np.sum(wx * x**k * (1 - x**2) / 2)
    vec = 2 * np.pi * np.sum(wx * x**k * x)
    return vec, perp, par - perp


def _moments_quadrature(c):
    """(F, P, R) at speed c in a Maxwellian gas, from the jump moments of the collision rule
    Δ = −a (σ̂·g) σ̂ at the rate Θ(σ̂·g)(σ̂·g): A = −a ν2 ∫ f |g| g, B = a² ∫ f |g| (α3 g² 1 + β3 g g),
    by Gauss–Legendre over the gas speed v ∈ (0, 7) and t = cos θ (split at v = c)."""
    nu2 = _hemisphere(2)[0]
    _, al3, be3 = _hemisphere(3)
    t, w = _GL
    tt, wt = t, w                                           # t ∈ (−1, 1)
    out = np.zeros(3)
    for lo, hi in ((0.0, c), (c, 7.0)):
        v = lo + (hi - lo) * 0.5 * (t + 1)
        wv = (hi - lo) * 0.5 * w
        V, T = np.meshgrid(v, tt, indexing="ij")
        W = np.outer(wv, wt) * 2 * np.pi * V**2 * np.exp(-V**2) / np.pi**1.5
        g2 = c * c + V * V - 2 * c * V * T
        g = np.sqrt(g2)
        gz = c - V * T
        gx2 = V * V * (1 - T * T) / 2
        Az = -nu2 * np.sum(W * g * gz)
        Bxx = np.sum(W * g * (al3 * g2 + be3 * gx2))
        Bzz = np.sum(W * g * (al3 * g2 + be3 * gz * gz))
        out += (-Az / c, Bxx, (Bzz - Bxx) / c**2)
    return out


@pytest.mark.parametrize("c", [0.05, 0.7, 1.9, 2.1, 3.5])
def test_jump_moments_match_quadrature_of_the_rule(c):
    F, _, P, _, _, R, _, _ = brownian.moments(np.array([c]), (0.0,) * 4)[:, 0]
    np.testing.assert_allclose([F, P, R], _moments_quadrature(c), rtol=1e-9)


def test_jump_moment_derivatives_are_derivatives():
    c = np.array([0.4, 1.5, 2.6])
    gas = (0.02, -0.01, 0.003, 0.0)
    h = 1e-5
    m = brownian.moments(c, gas)
    dp, dm = brownian.moments(c + h, gas), brownian.moments(c - h, gas)
    for k, dk in ((0, 1), (2, 3), (3, 4), (5, 6), (6, 7)):
        np.testing.assert_allclose(m[dk], (dp[k] - dm[k]) / (2 * h), rtol=1e-7, atol=1e-9)


def test_small_speed_limits_textbook_friction():
    """F(0) = 4√π/3 per unit a: the heavy hard sphere's friction (8/3)√π n σ² v0 m2/m1 at
    a = 2 m2/m1; P(0) = F(0)/2 (elastic fluctuation–dissipation, v0² = 2T/m2)."""
    F, _, P, _, _, _, _, _ = brownian.moments(np.array([1e-8]), (0.0,) * 4)[:, 0]
    assert F == pytest.approx(4 * math.sqrt(math.pi) / 3, rel=1e-12)
    assert P == pytest.approx(2 * math.sqrt(math.pi) / 3, rel=1e-12)


@pytest.mark.parametrize("alpha,omega", [(0.5, 1.0), (0.8, 3.0)])
def test_brownian_closed_forms_elastic_gas(alpha, omega):
    """An inelastic heavy intruder in an elastic gas (α22 = 1, ζ* = 0): at Fokker–Planck order
    the intruder is Maxwellian at T1/T = μ a P(0)/F(0) = (1+α12) μ/(2(1+μ)) and
    D* = γ/(2μ s a F(0)) (the l = 1 equation with linear friction), s = ((1+ω)/2)²; the
    corrections are O(1/μ)."""
    mu = 1e4
    s = ((1 + omega) / 2) ** 2
    a = (1 + alpha) / (1 + mu)
    gamma0 = (1 + alpha) * mu / (2 * (1 + mu))
    d0 = gamma0 / (2 * mu * s * a * 4 * math.sqrt(math.pi) / 3)
    r = brownian.solve(alpha, mu, s, (0.0,) * 4, 0.0)
    assert r.gamma == pytest.approx(gamma0, rel=5e-4)
    assert r.dstar == pytest.approx(d0, rel=5e-4)
    ex = exact.diffusion(alpha, mu, omega, alpha22=1.0, gas="sonine", full_output=True, rtol=1e-5)
    assert float(ex["gamma"]) == pytest.approx(gamma0, rel=5e-4)
    assert float(ex["dstar"]) == pytest.approx(d0, rel=5e-4)


@pytest.mark.parametrize("mu", [1000.0, 10000.0])
def test_elastic_heavy_tracer_against_sonine(mu):
    """α = 1: the Sonine series converges fast for a heavy tracer; the exact solver on its
    heavy grids agrees with D[10] to 1e-6 and γ = 1."""
    d10 = float(td.diffusion(1.0, mu, 1.0, order=10))
    r = exact.diffusion(1.0, mu, 1.0, full_output=True, rtol=1e-7)
    assert int(r["status"]) in (OK, SLOW_RELAXATION)
    assert float(r["dstar"]) == pytest.approx(d10, rel=1e-6)
    assert float(r["gamma"]) == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("point", [(0.9, 1000.0, 10.0), (0.9, 100.0, 1.0)])
def test_big_intruders_answer_with_error(point):
    """Points where the standard grids do not resolve Φ1 (a shell at large μ): finite γ and D*
    with a two-grid error, or an explicit status — never a silent NaN."""
    r = exact.diffusion(*point, gas="sonine", full_output=True)
    st = int(r["status"])
    assert st != EXACT_UNRESOLVED
    if st in (OK, SLOW_RELAXATION):
        assert np.isfinite(r["dstar"]) and np.isfinite(r["gamma"])
        assert float(r["error"]) < 1e-5
    else:
        assert st == NO_CE_SOLUTION


# deep in the ordered phase (γ ≈ 2·10⁷): the heavy grids of the solver do not resolve the shell
# at c ≈ 170, the heavy-intruder method's stated error 30/μ² = 2.3e-5 is above the default rtol
DEEP = (0.6966011246, 1132.824705, 1.07387655)


def test_above_rtol_keeps_the_value_with_its_error():
    """Where no method meets rtol the best answer is kept with its estimate (ABOVE_RTOL), not
    NaN; a looser rtol that the estimate meets returns it as OK; γ agrees with an independent,
    much finer Fokker–Planck-placed grid (n = 300) within the stated error."""
    r = td.diffusion(*DEEP, order="exact", full_output=True)
    assert int(r.status) == ABOVE_RTOL
    # its error: the heavy-intruder method's, plus the gas table's ζ* error carried through (bounded)
    km = grid.KM_ERROR / DEEP[1] ** 2
    assert np.isfinite(r.value) and km < r.error <= km + grid.ZETA_SENS * exact.zeta_error(DEEP[0], None, None, 3)
    loose = td.diffusion(*DEEP, order="exact", rtol=1e-4, full_output=True)
    assert int(loose.status) in (OK, SLOW_RELAXATION) and loose.value == r.value
    # γ alone to hcs_rtol: ABOVE_RTOL at 1e-6, as D; OK at its default 1e-4, the same value (its
    # estimate there takes the ζ* term as the bound, not measured: larger, still within 1e-4)
    g = td.temperature_ratio(*DEEP, hcs_order="exact", hcs_rtol=1e-6, full_output=True)
    assert int(g.status) == ABOVE_RTOL and np.isfinite(g.error) and g.error > 1e-6
    g4 = td.temperature_ratio(*DEEP, hcs_order="exact", full_output=True)
    assert int(g4.status) == OK and g4.value == g.value and g.error <= g4.error <= 1e-4
    coef, z = exact.background(DEEP[0], 0.0)
    s = float(collision_scale(DEEP[2]))
    fp = brownian.solve(DEEP[0], DEEP[1], s, coef, z)
    fine = grid.heavy_hcs(DEEP[0], DEEP[1], s, coef, z, 300, 160, 72, (fp.shell, fp.width, fp.c_lo, fp.c_hi))
    assert fine.status == OK
    assert float(g.value) == pytest.approx(fine.gamma, rel=g.error)


def test_worst_keeps_values_and_ranks_above_rtol_first():
    """A composed quantity keeps its value where every part does, and says the strongest
    warning: ABOVE_RTOL over SLOW_RELAXATION over OK; any failing code wins."""
    got = worst([OK, SLOW_RELAXATION, ABOVE_RTOL, OK, ABOVE_RTOL],
                [SLOW_RELAXATION, ABOVE_RTOL, SLOW_RELAXATION, EXACT_UNRESOLVED, NO_CE_SOLUTION])
    assert got.tolist() == [SLOW_RELAXATION, ABOVE_RTOL, ABOVE_RTOL, EXACT_UNRESOLVED, NO_CE_SOLUTION]


def test_fokker_planck_converges_to_the_shell():
    """In the ordered phase the Fokker–Planck Φ is a shell at the root of H (module docstring),
    and γ = (2μ/3)⟨c²⟩ → (2μ/3) c_s² as its width (∝ μ^{-1/2}) shrinks."""
    coef, z = exact.background(0.8, 0.0, "sonine")
    s = ((1 + 10.0) / 2) ** 2
    r = brownian.solve(0.8, 1000.0, s, coef, z)
    assert r.ordered and r.shell > 1
    assert r.gamma == pytest.approx(2 * 1000.0 / 3 * r.shell**2, rel=5 * (r.width / r.shell) ** 2 + 1e-3)


def test_heavy_dsmc_point():
    """DSMC (campaign, docs/data/validation/heavy_mu125_om5_a0.95.json, 8 replicas):
    γ = 1.28805 ± 0.00082, D* = 0.020695 ± 0.00011; within max(0.5 %, 3σ) and max(2 %, 3σ)."""
    r = exact.diffusion(0.95, 125.0, 5.0, full_output=True, rtol=1e-5)
    assert float(r["gamma"]) == pytest.approx(1.28805, abs=max(0.005 * 1.28805, 3 * 0.00082))
    assert float(r["dstar"]) == pytest.approx(0.020695, abs=max(0.02 * 0.020695, 3 * 0.00011))


def _hemisphere_tensor(k, comps):
    """∫dσ̂ Θ(x) x^k Π σ̂_i over the components `comps` (0, 1, 2 = x, y, z; ĝ = ẑ), by
    Gauss–Legendre in x = σ̂_z and the trapezoid rule in the azimuth (exact for these
    trigonometric polynomials)."""
    t, w = _GL
    x, wx = 0.5 * (t + 1), 0.5 * w
    ph = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    X, P = np.meshgrid(x, ph, indexing="ij")
    s = np.sqrt(1 - X**2)
    sig = (s * np.cos(P), s * np.sin(P), X)
    f = X**k * np.prod([sig[i] for i in comps], axis=0)
    return float(np.sum(wx[:, None] * f) * 2 * np.pi / ph.size)


def _km_quadrature(c):
    """(T1, T2, N1, U2, U3) in a Maxwellian gas from the third and fourth jump moments of the
    rule, M_n = (−a)ⁿ ∫ f2 |g|^{n+1} ∫dσ̂ Θ x^{n+1} σ̂^{⊗n}, by quadrature over the gas velocity
    in the frame v = c ẑ (the σ̂ tensors rotated to ĝ by their isotropic forms)."""
    Z, X, Y = 2, 0, 1
    al4 = _hemisphere_tensor(4, (Z, X, X))
    be4 = _hemisphere_tensor(4, (Z, Z, Z)) - 3 * al4
    ga5 = _hemisphere_tensor(5, (X, X, Y, Y))
    de5 = _hemisphere_tensor(5, (X, X, Z, Z)) - ga5
    ep5 = _hemisphere_tensor(5, (Z, Z, Z, Z)) - 3 * ga5 - 6 * de5
    t, w = _GL
    comp = dict(zxx=0.0, zzz=0.0, xxyy=0.0, xxzz=0.0, zzzz=0.0)
    ph = np.linspace(0, 2 * np.pi, 48, endpoint=False)
    for lo, hi in ((0.0, c), (c, 7.0)):
        v = lo + (hi - lo) * 0.5 * (t + 1)
        wv = (hi - lo) * 0.5 * w
        V, T, PH = np.meshgrid(v, t, ph, indexing="ij")
        W = (wv[:, None, None] * w[None, :, None] / ph.size) * 2 * np.pi * V**2 * np.exp(-V**2) / np.pi**1.5
        gx = -V * np.sqrt(1 - T**2) * np.cos(PH)
        gy = -V * np.sqrt(1 - T**2) * np.sin(PH)
        gz = c - V * T
        g = np.sqrt(gx**2 + gy**2 + gz**2)
        comp["zxx"] += np.sum(W * (al4 * g**3 * gz + be4 * g * gz * gx**2))
        comp["zzz"] += np.sum(W * (3 * al4 * g**3 * gz + be4 * g * gz**3))
        comp["xxyy"] += np.sum(W * (ga5 * g**5 + de5 * g**3 * (gx**2 + gy**2) + ep5 * g * gx**2 * gy**2))
        comp["xxzz"] += np.sum(W * (ga5 * g**5 + de5 * g**3 * (gx**2 + gz**2) + ep5 * g * gx**2 * gz**2))
        comp["zzzz"] += np.sum(W * (3 * ga5 * g**5 + 6 * de5 * g**3 * gz**2 + ep5 * g * gz**4))
    n1 = comp["xxyy"]
    n2 = comp["xxzz"] - n1
    return np.array([comp["zxx"] / c, (comp["zzz"] - 3 * comp["zxx"]) / c**3, n1, n2 / c**2,
                     (comp["zzzz"] - 3 * n1 - 6 * n2) / c**4])


@pytest.mark.parametrize("c", [0.6, 2.5])
def test_third_fourth_jump_moments_match_quadrature(c):
    np.testing.assert_allclose(brownian.km_functions(np.array([c]), (0.0,) * 4)[:, 0], _km_quadrature(c),
                               rtol=1e-8)


@pytest.mark.parametrize("mu", [100.0, 300.0, 1000.0, 10000.0])
def test_elastic_heavy_method_against_sonine(mu):
    """The heavy-intruder method (Fokker–Planck plus the next Kramers–Moyal order) for the
    elastic heavy tracer, against the converged Sonine D[10]: 1e-6 (γ = 1)."""
    d10 = float(td.diffusion(1.0, mu, 1.0, order=10))
    coef, z = exact.background(1.0, 0.0)
    r = brownian.solve(1.0, mu, 1.0, coef, z)
    assert r.dstar == pytest.approx(d10, rel=1e-6)
    assert r.gamma == pytest.approx(1.0, abs=1e-6)
    # the Fokker–Planck order alone is O(1/μ²) off here (elastic: the O(1/μ) terms cancel)
    assert abs(r.dstar_fp / d10 - 1) > 10 * abs(r.dstar / d10 - 1)


def _heavy(alpha, mu, omega, n=None):
    coef, z = exact.background(alpha, 0.0)
    return brownian.solve(alpha, mu, float(collision_scale(omega, 0.0, 3)), coef, z, n=n)


@pytest.mark.parametrize("point", [(0.9, 100.0, 1.0), (0.5, 300.0, 5.0), (0.3, 300.0, 10.0)])
def test_resummed_next_order_beyond_the_transition(point):
    """Beyond the Santos–Dufty point the next order's linear form D*_FP(1 + ε) is off by ≈ −ε²
    (μ²(D*_KM/D* − 1) ≈ −2 … −7.5), its resummation D*_FP/(1 − ε) (`dstar_resummed`) within
    KM_ERROR/μ² — against the grid solver converged to 1e-6 (an independent discretization)."""
    alpha, mu, omega = point
    ref = exact.diffusion(alpha, mu, omega, rtol=1e-6, full_output=True)
    assert ref["status"] in (OK, SLOW_RELAXATION) and ref["error"] * mu**2 < 0.1      # the grids', not the heavy method's
    f = _heavy(alpha, mu, omega)
    assert f.ordered and abs(f.correction) < grid.KM_NEAR
    linear, resummed = abs(f.dstar / ref["dstar"] - 1), abs(f.dstar_resummed / ref["dstar"] - 1)
    assert mu**2 * linear > 1.5                                   # the −ε² the linear form misses
    assert resummed < grid.KM_ERROR / mu**2 and resummed < linear / 5
    gamma, dstar, err = grid.heavy_alone(f, mu)
    assert dstar == f.dstar_resummed and max(resummed, abs(gamma / ref["gamma"] - 1)) <= err


def test_heavy_error_takes_the_collocation_tail():
    """A point of the seed-1904 sample where the next order on 48 nodes is off by 2.9/μ² (above
    KM_ERROR/μ²): the change to 64 nodes (`checked_spread`) puts the estimate above the actual
    error, against the grid solver."""
    alpha, mu, omega = 0.623347, 83.2511, 3.56793
    ref = exact.diffusion(alpha, mu, omega, rtol=1e-6, full_output=True)
    assert ref["error"] * mu**2 < 0.1
    f = _heavy(alpha, mu, omega)
    _, dstar, err = grid.heavy_alone(f, mu)
    actual = abs(dstar / ref["dstar"] - 1)
    assert actual > grid.KM_ERROR / mu**2            # the tail this test is about
    assert actual <= err


def test_heavy_error_of_a_large_correction_is_not_small():
    """Where the next order is a large correction (|ε| ≥ KM_NEAR: here μ = 21.7, beyond μ_c) neither
    form is accurate: the estimate grows with |ε| and stays above the actual error."""
    alpha, mu, omega = 0.495, 21.7, 1.20
    ref = exact.diffusion(alpha, mu, omega, rtol=1e-6, full_output=True)
    assert ref["error"] * mu**2 < 0.1
    f = _heavy(alpha, mu, omega)
    assert abs(f.correction) >= grid.KM_NEAR
    _, dstar, err = grid.heavy_alone(f, mu)
    assert abs(dstar / ref["dstar"] - 1) <= err and err >= grid.KM_NEAR_FACTOR * grid.KM_NEAR


def test_singular_node_set_is_stepped_over():
    """At α = 0.815, μ = 25.8, ω = 5.84 the next order's collocation matrix on 64 nodes is
    singular: the solve moves to 72 nodes and agrees with 56 and 80."""
    alpha, mu, omega = 0.814879190397, 25.8341701767, 5.83732926958
    r64, r56, r80 = (_heavy(alpha, mu, omega, n) for n in (64, 56, 80))
    assert r64.status == OK
    for r in (r56, r80):
        assert abs(r64.dstar / r.dstar - 1) < 1e-8 and abs(r64.gamma / r.gamma - 1) < 1e-8


def test_below_grid_skip_the_heavy_path_answers_the_hcs_converged():
    """a < GRID_SKIP_A: the exact HCS comes from the heavy path (the regular grids fail first there,
    or resolve on a grid that is not converged: at (0.5644, 134.8, 7.147) the first resolved regular
    grid, n = 78, gave γ 5.5e-5 off).  Reference: the regular rational-map grid at n = 141, another
    discretization, converged (n = 109 and 141 agree to 5e-9)."""
    from tracerdiff.solvers import grid as G
    from tracerdiff.validate import collision_scale
    alpha, mu, omega = 0.5644, 134.8, 7.147
    assert (1 + alpha) / (1 + mu) < G.GRID_SKIP_A
    coef, z = exact.background(alpha, 0.0)
    s = float(collision_scale(omega, 0.0, 3))
    ref = G.hcs_grid(alpha, mu, s, coef, z, 141, 84, 24, G.DEFAULT_GRID["scale"], G.CUT)
    assert ref.status == OK
    gamma = td.temperature_ratio(alpha, mu, omega, hcs_order="exact")
    assert gamma == pytest.approx(ref.gamma, rel=1e-8)


@pytest.mark.parametrize("point", [(0.841, 22.7, 1.91, 3), (0.722, 20.1, 1.44, 2), (0.9, 1000.0, 10.0, 3),
                                   (0.95, 300.0, 0.5, 3)])
def test_ln_g_at_the_nodes_against_a_fine_quadrature(point):
    """ln G of (Q) at the collocation nodes (`brownian._ln_g`, the intervals between nodes summed
    outward from the peak) against the defining integral by a composite rule (400 pieces × 16
    Gauss–Legendre points from the peak to each node).  The earlier one rule of 24 points per node
    over [c_peak, c_j] was up to 3e-5 off at the first two (a tail over ~2000 widths)."""
    from tracerdiff.numerics.collocation import gauss_legendre, sinh_grid
    al, mu, om, dim = point
    coef, z = exact.background(al, 0.0, dim=dim)
    s = float(collision_scale(om, 0.0, dim))
    a = (1 + al) / (1 + mu)
    c_peak, width, c_lo, c_hi = brownian.shell(al, mu, s, coef, z, dim)
    grid_ = sinh_grid(48, c_peak, width, c_lo, c_hi) if c_peak > 0 else sinh_grid(48, 0.0, c_hi / 2, 0.0, c_hi)
    got = brownian._ln_g(grid_.c, c_peak, a, s, z, coef, dim)
    t, w, _ = gauss_legendre(16)
    for cj, g in zip(grid_.c, got):
        e = np.linspace(c_peak, cj, 401)
        pts = e[:-1, None] + np.diff(e)[:, None] * t
        ref = float(((brownian._h(pts.ravel(), a, s, z, coef, dim)[0].reshape(pts.shape) @ w) * np.diff(e)).sum())
        assert abs(g - ref) <= 1e-12 * max(1.0, abs(ref)), (cj, g, ref)


def test_taylor_polynomials_against_mpmath():
    """The moments' Taylor polynomials (`brownian._taylor`, one matrix product over the powers of
    c²) against the same coefficients summed in mpmath at 40 digits, below SERIES_SWITCH."""
    import mpmath as mp
    coef, _ = exact.background(0.5, 0.0)
    C, odd, S = brownian._taylor_coefficients("moments_series_coefficients", tuple(coef), 3, 8)
    c = np.linspace(0.01, brownian.SERIES_SWITCH * (1 - 1e-9), 41)
    got = brownian._taylor(c, (C, odd, S))
    with mp.workdps(40):
        ref = np.array([[float(sum(S[i, r] * sum(mp.mpf(C[r, k]) * mp.mpf(x) ** (2 * k) for k in range(C.shape[1]))
                                   * (mp.mpf(x) if odd[r] else 1) for r in range(C.shape[0])))
                         for x in c] for i in range(S.shape[0])])
    scale = np.max(np.abs(ref), axis=1, keepdims=True)
    assert np.max(np.abs(got - ref) / scale) < 1e-14


def test_deep_ordered_grid_starts_up_its_ladder_without_skipping_an_answer():
    """`grid.start_steps`: deep beyond μ_c (c_s/w of the Fokker–Planck peak above START_RATIO[1])
    the first regular grid is n = 109; the three it skips (n = 40, 56, 78) do not resolve Φ1 there,
    and the answer is bit for bit the one of the whole ladder (the grid given, so not predicted)."""
    alpha, mu, omega = 0.386, 32.04, 0.348
    coef, z = exact.background(alpha, 0.0)
    s = float(collision_scale(omega, 0.0, 3))
    a = (1 + alpha) / (1 + mu)
    assert grid.GRID_SKIP_A <= a < grid.HEAVY_A
    assert grid.start_steps(alpha, mu, s, coef, z) == 3
    n, m, q = grid.DEFAULT_GRID["n"], grid.DEFAULT_GRID["m"], grid.default_q(a, 3)
    for _ in range(3):
        assert grid.hcs_grid(alpha, mu, s, coef, z, n, m, q, grid.DEFAULT_GRID["scale"], grid.CUT).status \
            == EXACT_UNRESOLVED
        n, m, q = int(1.4 * n), int(1.4 * m), grid._finer_q(q, 1.4, a, 3)
    for rtol in (1e-3, 1e-6):
        jumped = exact.diffusion(alpha, mu, omega, rtol=rtol, full_output=True)
        walked = exact.diffusion(alpha, mu, omega, rtol=rtol, full_output=True, n=40, m=24)
        assert all(jumped[k] == walked[k] for k in ("dstar", "gamma", "status", "error"))
    # the disordered phase (no shell) starts where it did
    assert grid.start_steps(0.9, 10.0, s, coef, z) == 0


def test_heavy_ladder_skips_a_last_grid_without_partner(monkeypatch):
    """`heavy_diffusion`: an answer needs two successive resolved heavy grids, so after an
    unresolved one the last (costliest) grid is not solved.  At (0.404, 972, 0.755), deep in the
    ordered phase, none of the first three resolves Φ1 (checked here); the answer is the heavy-intruder
    method's alone, with its stated error — what the whole ladder gave (no pair resolves)."""
    alpha, mu, omega = 0.404, 972.1, 0.755
    coef, z = exact.background(alpha, 0.0)
    s = float(collision_scale(omega, 0.0, 3))
    fp = brownian.solve(alpha, mu, s, coef, z)
    where = (fp.shell, fp.width, fp.c_lo, fp.c_hi)
    for n, m, q in grid.HEAVY_GRIDS[:-1]:
        assert grid.heavy_hcs(alpha, mu, s, coef, z, n, m, q, where).status == EXACT_UNRESOLVED
    asked = []
    solve = grid.heavy_hcs
    monkeypatch.setattr(grid, "heavy_hcs", lambda *a, **k: asked.append(a[5:8]) or solve(*a, **k))
    r = grid.heavy_diffusion(alpha, mu, s, coef, z, 1e-6, fp=fp)
    assert asked == [tuple(g) for g in grid.HEAVY_GRIDS[:-1]]
    gamma, dstar, err = grid.heavy_alone(fp, mu)
    assert (r.gamma, r.dstar, r.error) == (gamma, dstar, err) and err > 1e-6

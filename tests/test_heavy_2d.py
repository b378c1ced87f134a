"""Heavy intruders in 2-D (hard disks): the Fokker–Planck limit (derive/brownian2d.py,
solvers/brownian.py with dim=2) and the 2-D exact solver's heavy path, against independent
numbers: the jump moments by direct quadrature of the collision rule over the gas and the unit
circle, the elastic Maxwellian friction by hand, the elastic heavy disk's converged Sonine
series D[10], the 2-D grid solver where it resolves, and points of the 2-D random sample that
had no answer before (results/auto2d_sample_210.csv: EXACT_UNRESOLVED)."""
import math

import numpy as np
import pytest

import tracerdiff as td
from tracerdiff.solvers import brownian, exact, grid
from tracerdiff.status import ABOVE_RTOL, EXACT_UNRESOLVED, OK, SLOW_RELAXATION
from tracerdiff.validate import collision_scale, points

_GL = np.polynomial.legendre.leggauss(48)


def _moments_quadrature(c, gas):
    """(F, P, R) at speed c from the collision rule itself: A = ∫d²v2 f2 ∫dσ̂ Θ(σ̂·g)(σ̂·g) Δ,
    B = ∫ … Δ Δ with Δ = −(σ̂·g) σ̂ per unit a (a² for B), f2 = π^{-1} e^{-v2²}[1 + Σ a_k
    L_k(v2²)] (NumPy's Laguerre series).  In the relative velocity g = v − v2 (polar g, φ about
    v = c ẑ, smooth in both: no kink), σ̂ at angle β from ĝ, β ∈ (−π/2, π/2): Gauss–Legendre in
    g ∈ (0, c + 9), φ by the periodic trapezoidal rule, β by Gauss–Legendre."""
    t, w = _GL
    gl = (c + 9.0) * 0.5 * (t + 1)
    wg = (c + 9.0) * 0.5 * w
    nphi = 64
    phi = 2 * np.pi * np.arange(nphi) / nphi
    beta, wb = 0.5 * np.pi * t, 0.5 * np.pi * w
    G, PH, BE = np.meshgrid(gl, phi, beta, indexing="ij")
    W = np.einsum("i,j,k->ijk", wg * gl, np.full(nphi, 2 * np.pi / nphi), wb)
    gz, gx = G * np.cos(PH), G * np.sin(PH)
    v2z, v2x = c - gz, -gx
    x2 = v2z**2 + v2x**2
    f2 = np.exp(-x2) / np.pi * np.polynomial.laguerre.lagval(x2, [1.0, 0.0, *gas])
    sz, sx = np.cos(PH + BE), np.sin(PH + BE)          # σ̂ at angle β from ĝ
    sg = G * np.cos(BE)                                 # σ̂·g > 0
    rate = W * f2 * sg
    dz, dx = -sg * sz, -sg * sx
    Az = np.sum(rate * dz)
    Bxx, Bzz = np.sum(rate * dx * dx), np.sum(rate * dz * dz)
    # third and fourth moments: M_3 = −a³ C_3, M_4 = a⁴ C_4 (components on the axis v = c ẑ)
    zxx, zzz = -np.sum(rate * dz * dx * dx), -np.sum(rate * dz**3)
    xxxx, xxzz, zzzz = np.sum(rate * dx**4), np.sum(rate * dx * dx * dz * dz), np.sum(rate * dz**4)
    T1, T2 = zxx / c, (zzz - 3 * zxx) / c**3
    N1 = xxxx / 3
    U2 = (xxzz - N1) / c**2
    U3 = (zzzz - 3 * N1 - 6 * U2 * c**2) / c**4
    return np.array([-Az / c, Bxx, (Bzz - Bxx) / c**2]), np.array([T1, T2, N1, U2, U3])


@pytest.mark.parametrize("c", [0.3, 1.2, 1.99, 2.01, 3.5])
@pytest.mark.parametrize("gas", [(0.0,) * 4, (0.04, -0.012, 0.005, -0.002)])
def test_jump_moments_match_quadrature_of_the_rule(c, gas):
    F, _, P, _, _, R, _, _ = brownian.moments(np.array([c]), gas, dim=2)[:, 0]
    fpr, km = _moments_quadrature(c, gas)
    np.testing.assert_allclose([F, P, R], fpr, rtol=1e-10)
    # the next order's five functions (T1, T2: third moment; N1, U2, U3: fourth), whose
    # decomposition divides by up to c⁴ (cancellation at small c: an absolute floor)
    np.testing.assert_allclose(brownian.km_functions(np.array([c]), gas, dim=2)[:, 0], km,
                               rtol=1e-9, atol=1e-12 / c**4)


def test_jump_moment_derivatives_are_derivatives():
    c = np.array([0.4, 1.5, 1.999, 2.001, 2.6, 4.0])
    gas = (0.02, -0.01, 0.003, 0.001)
    h = 1e-5
    m = brownian.moments(c, gas, dim=2)
    dp, dm = brownian.moments(c + h, gas, dim=2), brownian.moments(c - h, gas, dim=2)
    for k, dk in ((0, 1), (2, 3), (3, 4), (5, 6), (6, 7)):
        np.testing.assert_allclose(m[dk], (dp[k] - dm[k]) / (2 * h), rtol=1e-7, atol=1e-9)


def test_small_speed_limits_friction_by_hand():
    """Elastic Maxwellian gas, c → 0: ⟨|g| g⟩ → (3/2)⟨|v2|⟩ v with ⟨|v2|⟩ = √π/2 and the circle
    integral ∫_{−π/2}^{π/2} cos³ = 4/3, so F(0) = √π per unit a; B(0) = ⟨|v2|³⟩(α3 + β3/2) with
    ⟨|v2|³⟩ = 3√π/4, α3 = ∫cos³ sin² = 4/15, β3 = ∫cos⁵ − α3 = 4/5: P(0) = (3√π/4)(2/3) = √π/2 =
    F(0)/2 (fluctuation–dissipation at the gas temperature, v0² = 2T/m2)."""
    F, _, P, _, _, R, _, _ = brownian.moments(np.array([1e-8]), (0.0,) * 4, dim=2)[:, 0]
    assert F == pytest.approx(math.sqrt(math.pi), rel=1e-12)
    assert P == pytest.approx(math.sqrt(math.pi) / 2, rel=1e-12)


def test_large_speed_ballistic_drag():
    """A fast intruder meets gas disks at rest: A → −a (4/3) |v| v, F/c → 4/3."""
    c = np.array([30.0, 60.0])
    F = brownian.moments(c, (0.0,) * 4, dim=2)[0]
    np.testing.assert_allclose(F / c, 4 / 3, rtol=2e-3)


def _fp(alpha, mu, omega):
    coef, z = exact.background(alpha, 0.0, dim=2)
    return brownian.solve(alpha, mu, float(collision_scale(omega, 0.0, 2)), coef, z, dim=2)


@pytest.mark.parametrize("mu", [30.0, 100.0, 300.0, 1000.0])
def test_elastic_heavy_disk_against_sonine_series(mu):
    """α = 1: D* of the heavy-intruder method against the 2-D Sonine D[10] (converged there):
    the Fokker–Planck order within 3/μ² (its elastic difference is −2.0/μ²: benchmarks/
    bench_heavy.py (2b)), with the next Kramers–Moyal order within the stated error
    grid.km_error (KM_ERROR_2D/μ²) and in fact within 3/μ⁴ (observed 1.2–1.9/μ⁴; floor 1e-11
    for D[10] and rounding); γ = 1 likewise."""
    d10 = float(td.diffusion(1.0, mu, 1.0, dim=2, order=10))
    r = _fp(1.0, mu, 1.0)
    assert r.status in (OK, SLOW_RELAXATION)
    assert abs(r.dstar_fp / d10 - 1) < 3 / mu**2
    assert abs(r.gamma_fp - 1) < 3 / mu**2
    assert abs(r.dstar / d10 - 1) < min(grid.km_error(mu, 2), 3 / mu**4 + 1e-11)
    assert abs(r.gamma - 1) < 3 / mu**4 + 1e-11


@pytest.mark.parametrize("alpha,mu,omega", [(0.9, 30.0, 1.0), (0.7, 100.0, 1.0), (0.5, 50.0, 3.0),
                                            (0.7, 30.0, 1.0), (0.9, 50.0, 3.0)])
def test_overlap_with_the_2d_grid_solver(alpha, mu, omega):
    """Where the 2-D grid solver resolves (its error ≤ 1e-6), the heavy-intruder method alone
    (`grid.heavy_alone`: the next order, or the Fokker–Planck order where the next order is not
    resolved, as at α = 0.7, μ = 30) agrees with it within its stated error, γ and D*; and the
    Fokker–Planck order within FP_ERROR_2D/μ."""
    # the grid's own error on the same background (given explicitly: the fixed point's ζ* error,
    # which the default background adds to .error, is common to both methods)
    coef, z = exact.background(alpha, 0.0, dim=2)
    r = exact.diffusion_points(points(alpha, mu, omega, None, 0.0, 2), rtol=1e-6, gas=tuple(coef), zeta=z)
    assert int(r["status"][0]) in (OK, SLOW_RELAXATION)
    assert not (r["distribution"][0].ops or {}).get("kramers_moyal", False)
    g, d = float(r["gamma"][0]), float(r["dstar"][0])
    f = _fp(alpha, mu, omega)
    gamma, dstar, err = grid.heavy_alone(f, mu, 2)
    assert err < 0.3
    assert abs(gamma / g - 1) < err and abs(dstar / d - 1) < err
    assert abs(f.gamma_fp / g - 1) < grid.FP_ERROR_2D / mu and abs(f.dstar_fp / d - 1) < grid.FP_ERROR_2D / mu


# points of the 2-D random sample (benchmarks/auto2d_sample.py, seed 210) that were EXACT_UNRESOLVED
_UNRESOLVED = [(0.6995525498, 480.9559156, 1.520931301), (0.3544955498, 150.5841723, 1.120345973),
               (0.2763711745, 45.07679324, 0.1069987397), (0.8726611811, 85.85282974, 0.3082856011)]


@pytest.mark.parametrize("alpha,mu,omega", _UNRESOLVED)
def test_unresolved_sample_points_now_answer(alpha, mu, omega):
    """The heavy path answers: a finite D* and γ with a finite `.error`, the status OK or
    SLOW_RELAXATION where that error meets the default tolerance and ABOVE_RTOL where it does not
    (the Fokker–Planck value alone, error KM_ERROR_2D/μ) — never an unflagged number."""
    r = td.diffusion(alpha, mu, omega, order="exact", dim=2, full_output=True)
    st, err, val = int(r.status), float(r.error), float(r.value)
    assert st != EXACT_UNRESOLVED
    assert np.isfinite(val) and val > 0 and np.isfinite(err)
    if st == ABOVE_RTOL:
        assert err > 1e-6
    else:
        assert st in (OK, SLOW_RELAXATION) and err <= 1e-3


def test_dim_must_be_2_or_3():
    with pytest.raises(ValueError, match="dim"):
        brownian.moments(np.array([1.0]), (0.0,) * 4, dim=4)


@pytest.mark.parametrize("point", [(0.773205021843, 126.678128675, 7.2807525878),
                                   (0.821491410024, 160.969557521, 0.901191839823)])
def test_resummed_next_order_disks(point):
    """Disks beyond the transition: the next order's linear D* is ≈ 4.5/μ² off the converged disk
    grids, the resummed D*_FP/(1 − ε) within 0.1/μ², inside KM_ERROR_2D/μ² (the background given
    as the Sonine gas, so the grids' `.error` is theirs alone)."""
    alpha, mu, omega = point
    ref = exact.diffusion(alpha, mu, omega, rtol=1e-6, full_output=True, dim=2, gas="sonine")
    assert ref["status"] in (OK, SLOW_RELAXATION) and ref["error"] * mu**2 < 0.01
    coef, z = exact.background(alpha, 0.0, gas="sonine", dim=2)
    f = brownian.solve(alpha, mu, float(collision_scale(omega, 0.0, 2)), coef, z, dim=2)
    assert f.ordered
    assert mu**2 * abs(f.dstar / ref["dstar"] - 1) > 3
    assert mu**2 * abs(f.dstar_resummed / ref["dstar"] - 1) < 0.1
    gamma, dstar, err = grid.heavy_alone(f, mu, 2)
    assert dstar == f.dstar_resummed
    assert max(abs(dstar / ref["dstar"] - 1), abs(gamma / ref["gamma"] - 1)) <= err


def _mp_closed(e, x, gas):
    """A closed form of derive/ (in c, e^{-z}I0, e^{-z}I1, the gas) at 60 digits (mpmath Bessel)."""
    import mpmath as mp
    import sympy as sp
    from derive import symbols as S
    from derive.freegas import GAS
    with mp.workdps(60):
        z = mp.mpf(x) ** 2 / 2
        f = sp.lambdify((S.c_speed, S.i0e_z, S.i1e_z, *GAS), e, modules="mpmath")
        return float(f(mp.mpf(x), mp.exp(-z) * mp.besseli(0, z), mp.exp(-z) * mp.besseli(1, z),
                       *(mp.mpf(g) for g in gas)))


@pytest.mark.parametrize("c", [5.0, 7.99, 8.0, 40.0, 150.0, 600.0, 2500.0])
def test_jump_moments_at_large_speeds_against_mpmath(c):
    """The closed forms in e^{-z}I0, e^{-z}I1 cancel at large c (in float64 1e-10 off at c = 40,
    O(1) at c = 500, where the ordered shell of a heavy disk lies): from c = 8 the runtime takes
    their large-c expansion.  Against the derived closed forms at 60 digits (below the switch the
    float64 closed forms are within 2e-14 there, a small derivative of 7.99 the worst)."""
    from derive import brownian2d as d2
    gas = (0.04, -0.012, 0.005, -0.002)
    closed, _ = d2.moment_forms()
    kc, _ = d2.km_forms()
    rtol = 1e-14 if c >= brownian.ASYMPTOTIC_SWITCH_2D else 5e-14
    want = np.array([_mp_closed(e, c, gas) for e in closed])
    np.testing.assert_allclose(brownian.moments(np.array([c]), gas, dim=2)[:, 0], want, rtol=rtol)
    want = np.array([_mp_closed(e, c, gas) for e in kc])
    np.testing.assert_allclose(brownian.km_functions(np.array([c]), gas, dim=2)[:, 0], want, rtol=rtol)


@pytest.mark.parametrize("c", [5.0, 8.0, 100.0, 1000.0])
def test_disk_loss_rate_at_large_speeds_against_mpmath(c):
    """The grid solver's ν(c) for disks (the same cancellation: 6e-11 at c = 100, 6e-5 at c = 1000
    in the closed form), against the derived closed form at 60 digits."""
    from derive import freegas2d as f2
    gas = (0.04, -0.012, 0.005, -0.002)
    assert grid.loss_rate(np.array([c]), gas, dim=2)[0] == pytest.approx(_mp_closed(f2.loss_rate(), c, gas), rel=1e-14)


def test_runtime_switches_to_the_expansions_where_derive_checked_them():
    """derive/laurent.py checks the large-c expansions from ASYMPTOTIC_SWITCH on; the runtime's
    switch must not lie below it."""
    from derive import laurent
    assert brownian.ASYMPTOTIC_SWITCH_2D >= laurent.ASYMPTOTIC_SWITCH


def test_a_deep_ordered_heavy_disk_answers():
    """(0.217, 4113, 0.462): the shell at c ≈ 10³.  With the closed forms there (O(1) off in float64)
    ln Φ never fell by DROP and the range's march ran to c ≈ 1e154, where the Bessel quadrature
    asked for an array beyond memory: a ValueError from `diffusion` for valid input.  Now a value
    with its error, consistent with the Fokker–Planck order within that order's own FP_ERROR_2D/μ."""
    alpha, mu, omega = 0.21707677816593718, 4112.740837658943, 0.46205805254413473
    r = td.diffusion(alpha, mu, omega, order="exact", rtol=1e-3, dim=2, full_output=True)
    assert r.status in (OK, SLOW_RELAXATION) and np.isfinite(r.value) and r.error <= 1e-3
    fp = _fp(alpha, mu, omega)
    assert abs(r.value / fp.dstar_fp - 1) <= grid.FP_ERROR_2D / mu
    assert abs(r.reference.gamma / fp.gamma_fp - 1) <= grid.FP_ERROR_2D / mu

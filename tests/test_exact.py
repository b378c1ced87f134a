"""The tail-resolving solver (tracerdiff/solvers/exact.py) against independent numbers:
a Monte Carlo of the collision rule for the emitted kernel, exact limits (elastic γ = 1,
the Lorentz gas 32/(9π), Chapman–Cowling self-diffusion), the converged Sonine series where
it converges, and grid refinement."""
import math

import numpy as np
import pytest

import tracerdiff as td
from generated import _freegas as fg
from tracerdiff.numerics import collocation
from tracerdiff.solvers import exact as E
from tracerdiff.solvers import hcs_sonine
from tracerdiff.solvers.maxwellian import theta_gaussian
from tracerdiff.validate import points
from tracerdiff.solvers.grid import SLOW_TAU
from tracerdiff.api.auto import EXACT_FLOOR


# --- the kernel against a Monte Carlo of the collision rule -------------------------------

def _laguerre_half(k, x):
    """L_k^{(1/2)}(x) = Σ_j (−1)^j Γ(k + 3/2)/(Γ(j + 3/2) (k − j)! j!) x^j (the textbook sum)."""
    return sum((-1) ** j * math.gamma(k + 1.5) / (math.gamma(j + 1.5) * math.factorial(k - j)
               * math.factorial(j)) * x**j for j in range(k + 1))


def _sample_gas(rng, n, gas):
    """Gas velocities from the Maxwellian with importance weights 1 + Σ a_k S_k, gas = (a2, …,
    a5) (S_k = L_k^{(1/2)}(v²); signed: a truncated Sonine form is not positive everywhere)."""
    v = rng.normal(scale=math.sqrt(0.5), size=(n, 3))
    x = (v * v).sum(1)
    return v, 1 + sum(ak * _laguerre_half(k, x) for k, ak in enumerate(gas, start=2))


_GL = np.polynomial.legendre.leggauss(200)


def _kernel_l(c, cp, a, gas, l):
    """K_l(c, c') by plain Gauss–Legendre of the emitted integrand over u ∈ [|c − c'|, c + c']
    (c: an array of speeds)."""
    t, w = _GL
    lo, hi = np.abs(c - cp), c + cp
    u = lo[:, None] + (hi - lo)[:, None] * (t + 1) / 2
    g = fg.gain_integrands(u, c[:, None], cp, a, *gas)[l]
    return (hi - lo) / 2 * (g @ w)


@pytest.mark.parametrize("mu, alpha, gas", [(2.0, 0.6, (0.04, 0.01, 0.02, -0.015)),
                                            (0.25, 0.8, (-0.03, 0.0, 0.0, 0.0))])
def test_kernel_against_collision_rule_monte_carlo(mu, alpha, gas):
    """Sample collisions with the inelastic rule (b8) at (μ, α12); compare the rate ν(c'), the
    speed density of the outgoing impurity and its mean cosine with the emitted kernel evaluated
    at the elastic effective mass μ_eff = 2(1+μ)/(1+α) − 1 (a = 2/(1+μ_eff)): the
    effective-mass identity and the kernel derivation in one check."""
    rng = np.random.default_rng(12)
    n = 300_000
    cp = 1.3
    v1 = np.array([0.0, 0.0, cp])
    v2, gas_weight = _sample_gas(rng, n, gas)
    sig = rng.normal(size=(n, 3))
    sig /= np.linalg.norm(sig, axis=1)[:, None]
    sg = ((v1 - v2) * sig).sum(1)
    weight = 4 * np.pi * np.where(sg > 0, sg, 0.0) * gas_weight   # ∫dσ̂ Θ(σ̂·g)(σ̂·g) as 4π ⟨…⟩
    v_after = v1 - (1.0 / (1.0 + mu)) * (1 + alpha) * sg[:, None] * sig
    c_after = np.linalg.norm(v_after, axis=1)
    cos = v_after[:, 2] / c_after
    # the effective elastic mass: the kernel sees only a
    mu_eff = 2 * (1 + mu) / (1 + alpha) - 1
    a_eff = 2.0 / (1.0 + mu_eff)
    assert a_eff == pytest.approx((1 + alpha) / (1 + mu), rel=1e-14)
    # total rate
    rate = weight.mean()
    err = weight.std() / math.sqrt(n)
    assert abs(rate - fg.loss_rate(cp, math.erf(cp), *gas)) < 4 * err
    # outgoing speed density R(c|c') = (c²/c'²) K_0(c, c') and its first Legendre moment
    edges = np.linspace(0.05, 3.0, 9)
    gl_t, gl_w = np.polynomial.legendre.leggauss(40)
    for lo, hi in zip(edges[:-1], edges[1:]):
        inside = (c_after >= lo) & (c_after < hi)
        for l, f in ((0, np.ones(n)), (1, cos)):
            sample = weight * inside * f
            mc, mc_err = sample.mean(), sample.std() / math.sqrt(n)
            cs = lo + (hi - lo) * (gl_t + 1) / 2
            kern = float(gl_w @ (cs * cs / cp**2 * _kernel_l(cs, cp, a_eff, gas, l))) * (hi - lo) / 2
            # floor: three sampled collisions' worth (a bin the sample barely reaches has mc_err ≈ 0)
            assert abs(kern - mc) < 4.5 * mc_err + 3 * rate / n, (lo, hi, l, kern, mc, mc_err)


def test_loss_rate_against_quadrature():
    """ν(c) = π ∫ f2 |c − v| d³v by mpmath quadrature (the speed integral split at v = c, the
    angular mean of |c − v| over a shell done exactly), a2 … a5 ≠ 0 (mpmath's Laguerre)."""
    import mpmath as mp
    gas = ("0.07", "-0.02", "0.03", "-0.01")

    def integrand(v, c):
        x = v * v
        form = 1 + sum(mp.mpf(ak) * mp.laguerre(k, 0.5, x) for k, ak in enumerate(gas, start=2))
        shell = ((c + v) ** 3 - abs(c - v) ** 3) / (6 * c * v)
        return mp.e ** (-x) / mp.pi**1.5 * form * 4 * mp.pi * v * v * shell

    with mp.workdps(30):
        for c in (0.01, 0.4, 1.0, 2.5, 6.0):
            c = mp.mpf(c)
            ref = float(mp.pi * mp.quad(lambda v: integrand(v, c), [0, c, mp.inf]))
            got = fg.loss_rate(float(c), math.erf(float(c)), *(float(g) for g in gas))
            assert got == pytest.approx(ref, rel=1e-14)


# --- exact limits ---------------------------------------------------------------------------

@pytest.mark.parametrize("mu, omega", [(0.1, 0.5), (1.0, 1.0), (10.0, 2.0)])
def test_elastic_gamma_is_one(mu, omega):
    """α12 = α22 = 1: the impurity Maxwellian at the gas temperature is the HCS (γ = 1)."""
    h = E.solve_hcs(1.0, mu, omega)
    assert h.status == td.OK
    assert h.gamma == pytest.approx(1.0, abs=1e-7)
    theta = mu
    maxwell = (theta / np.pi) ** 1.5 * np.exp(-theta * h.c**2)
    assert np.abs(h.phi1 - maxwell).max() < 1e-7 * maxwell.max()


def test_elastic_self_diffusion_chapman_cowling():
    """μ = ω = 1, α = 1: D/D0[1] = 1.018954 (converged Chapman–Enskog value for rigid spheres,
    Chapman & Cowling ch. 10; D0[1] the first approximation)."""
    assert E.diffusion(1.0, 1.0, 1.0) / td.D0_1(1.0, 1.0) == pytest.approx(1.018954, abs=2e-6)


def test_lorentz_gas_limit():
    """μ → 0 elastic: D/D[1] → 32/(9π) (the exact hard-sphere Lorentz gas over its first
    Sonine approximation), with a correction linear in μ."""
    lorentz = 32 / (9 * np.pi)
    dev = [E.diffusion(1.0, mu, 1.0) / td.diffusion(1.0, mu, 1.0, order=1, check_accuracy=False) - lorentz
           for mu in (1e-2, 1e-3)]
    assert abs(dev[1]) < 5e-4 * lorentz
    assert dev[0] / dev[1] == pytest.approx(10.0, rel=0.15)


@pytest.mark.parametrize("mu, omega", [(1.0, 1.0), (4.0, 1.5), (30.0, 1.0)])
def test_elastic_equals_converged_sonine(mu, omega):
    """Elastic: the Sonine series converges (Mason, Chapman–Cowling); D[10] to its own
    last correction."""
    res = td.diffusion(1.0, mu, omega, order=10, full_output=True)
    tol = max(5 * float(res.diagnostics.get("correction")), 2e-7)
    assert E.diffusion(1.0, mu, omega) == pytest.approx(float(res.value), rel=tol)


def test_heavy_elastic_relaxation_time_is_first_sonine_rate():
    """Heavy elastic impurity (Rayleigh gas): the velocity relaxes as a single exponential at
    the first-Sonine rate ν_a* − ζ*/2 (here ζ* = 0), up to O(1/μ)."""
    r = E.diffusion(1.0, 30.0, 1.0, full_output=True)
    nu_a = float(td.nu_star(1.0, 30.0, 1.0)["nu_a"])
    assert r["tau_v"] == pytest.approx(1.0 / nu_a, rel=2e-4)


# --- inelastic: against the Sonine results where they hold -----------------------------------

def test_near_elastic_close_to_sonine():
    """α = 0.95 (ω = μ = 1): D within 1e-3 of D[10] and γ within 1e-3 of the first-Sonine γ —
    close, not equal: the exact HCS is not the first-Sonine one."""
    r = E.diffusion(0.95, 1.0, 1.0, full_output=True)
    assert r["dstar"] == pytest.approx(td.diffusion(0.95, 1.0, 1.0, order=10), rel=1e-3)
    assert r["gamma"] == pytest.approx(1.0, rel=1e-3)


def test_light_impurity_gamma_above_first_sonine():
    """Light impurities: DSMC finds the first-Sonine γ 0.6-0.9 % low (docs/data/validation); the exact
    HCS on the same gas is higher by that much."""
    g_exact = td.temperature_ratio(0.5, 0.125, 0.5, hcs_order="exact")
    g_sonine = td.temperature_ratio(0.5, 0.125, 0.5)
    assert 0.004 < g_exact / g_sonine - 1 < 0.012


def test_heavy_ordered_phase():
    """α = 0.7, ω = 1 (Maxwellian μ_c ≈ 8.4): at μ = 15 the maximum of Φ1 has left c = 0,
    γ is 10-15 % above the first-Sonine value (the transition DSMC set) and τ_v is tens of collision
    times; at μ = 4 the maximum is still at 0."""
    hot = E.solve_hcs(0.7, 15.0, 1.0)
    cold = E.solve_hcs(0.7, 4.0, 1.0)
    assert hot.curvature0() > 0 and hot.peak_speed() > 0.3
    assert cold.curvature0() < 0 and cold.peak_speed() == 0
    # against the first-Sonine number there (the opt-out: by default that γ is NaN, ORDERED_PHASE)
    first = td.temperature_ratio(0.7, 15.0, 1.0, check_ordered=False)
    assert 1.10 < hot.gamma / first < 1.16
    assert td.temperature_ratio(0.7, 15.0, 1.0, full_output=True).status == td.ORDERED_PHASE


# --- the numerics ---------------------------------------------------------------------------

@pytest.mark.parametrize("args", [(0.5, 1.0, 1.0), (0.7, 0.125, 0.5), (0.9, 8.0, 1.0)])
def test_grid_refinement(args):
    """γ and D at the default grid agree with a 1.5× finer grid to 1e-6."""
    coarse = E.diffusion(*args, full_output=True)
    fine = E.diffusion(*args, full_output=True, n=60, m=36, q=24)
    assert coarse["gamma"] == pytest.approx(fine["gamma"], rel=1e-6)
    assert coarse["dstar"] == pytest.approx(fine["dstar"], rel=1e-6)


@pytest.mark.parametrize("args", [(0.1650054947, 0.001641116497, 2.960449211),
                                  (0.1244504547, 0.04840962624, 3.215159436)])
def test_a_refinement_that_does_not_resolve_is_stepped_over(args):
    """Light impurities at strong dissipation (two of the 10⁴ random points of
    benchmarks/honesty_sample.py): the first 1.3× finer grid (n = 52) has negative values of Φ1
    while n = 40, 67, 87 agree; the rtol check steps over it instead of giving up.  The answer is
    OK at rtol 1e-6 and agrees with the much finer grid n = 110 within its error."""
    r = td.diffusion(*args, order="exact", full_output=True)
    assert int(r.status) == td.OK and r.error <= 1e-6
    ref = E.diffusion(*args, full_output=True, n=110, m=66, q=24, refine=0)
    assert float(r.value) == pytest.approx(float(ref["dstar"]), rel=max(r.error, 1e-9))


# Heavy impurities at large ω (α = 0.7; the second point from a scan of μ ∈ [50, 500] × ω ∈ [4, 10]):
# the default n = 40 grid's L1 has growing complex collocation modes (λ ≈ 0.60 ± 4.64i at the first),
# which read as "no normal solution"; grids n = 56 … 140 agree on one with τ_v ≈ 39 and 54.
HEAVY_WIDE = [(0.7, 215.0, 8.7), (0.7, 281.1706625951745, 10.0)]
CHECK = dict(n=100, m=60, q=32, refine=0)        # the convergence check: a much finer grid
CHECK_COARSER = dict(n=80, m=48, q=32, refine=0)  # its own error: the change from this one


@pytest.mark.parametrize("args", HEAVY_WIDE)
def test_heavy_large_omega_is_no_ce_solution_only_if_confirmed(args):
    """order="exact" and "auto" (rtol 1e-2 … 1e-6): a finite D* within the reported error (at least
    the solver's float64 floor EXACT_FLOOR) plus the check grid's own error of the n = 100 solve,
    or EXACT_UNRESOLVED; never NO_CE_SOLUTION where the finer grid has a normal solution."""
    fine = E.diffusion(*args, full_output=True, **CHECK)
    assert fine["status"] == td.OK and 0 < fine["tau_v"] < SLOW_TAU
    fine_err = abs(fine["dstar"] / E.diffusion(*args, **CHECK_COARSER) - 1)
    assert fine_err < 1e-7
    for kw in (dict(order="exact"), dict(order="auto", rtol=1e-2), dict(order="auto", rtol=1e-6)):
        r = td.diffusion(*args, full_output=True, **kw)
        assert r.status != td.NO_CE_SOLUTION, kw
        if np.isfinite(r.value):
            # a value (ABOVE_RTOL at rtol 1e-6: the gas table's ζ* error, carried into .error)
            assert r.status in td.KEEPS_VALUE, kw
            assert abs(r.value / fine["dstar"] - 1) <= max(r.error, EXACT_FLOOR) + fine_err, kw
            # τ_v: the grids' to 1e-4; where the heavy-intruder expansion answers (its stated error
            # within rtol: at rtol 1e-2 here) its slowest mode is the Fokker–Planck one, O(1/μ)
            assert r.tau_v == pytest.approx(fine["tau_v"], rel=1e-4 + 1.0 / args[1]), kw
        else:
            assert r.status == td.EXACT_UNRESOLVED, kw


def test_unconfirmed_growing_mode_is_unresolved():
    """One grid alone (refine=0) cannot tell a growing l = 1 mode of the physics from a spurious one:
    the n = 40 grid at both heavy points (where L1 has Re λ > 0) says EXACT_UNRESOLVED, not
    NO_CE_SOLUTION; the default refinement resolves them."""
    for args in HEAVY_WIDE:
        r = E.diffusion(*args, n=40, m=24, q=24, refine=0, full_output=True)
        assert r["status"] == td.EXACT_UNRESOLVED and np.isnan(r["dstar"]), args
        assert E.diffusion(*args, full_output=True)["status"] == td.OK, args


def test_number_conservation_of_the_discrete_operator():
    """1 is a left null vector of J* (number conservation): the quadrature of the discrete
    collision term of a smooth distribution vanishes to the grid accuracy."""
    h = E.solve_hcs(0.6, 2.0, 1.0)
    g = h.grid
    w = 4 * np.pi * g.weight * g.c**2
    f = np.exp(-0.8 * g.c**2) * (1 + 0.3 * g.c**2)
    coll = (h.ops["L0"] + 0.5 * h.ops["zeta"] * (3 * np.eye(g.c.size) + g.c[:, None] * g.ddc)) @ f
    assert abs(w @ coll) < 1e-6 * (w @ (h.ops["s"] * h.ops["nu"] * f))


def test_bad_input():
    with pytest.raises(ValueError, match="alpha"):
        E.diffusion(1.5, 1.0, 1.0)
    with pytest.raises(TypeError, match="mu"):
        E.solve_hcs(0.9, "1", 1.0)


# --- runtime integration ---------------------------------------------------------------------

def test_order_exact_in_diffusion():
    """diffusion(order="exact") is the solver; its c1 is the (c5) cumulant of the exact Φ1."""
    res = td.diffusion([0.9, 0.7], 1.0, 1.0, order="exact", full_output=True)
    ref = E.diffusion([0.9, 0.7], 1.0, 1.0)
    assert res.value == pytest.approx(ref, rel=1e-6)         # the 1.3× finer grid of the error estimate
    assert np.all(res.method == "exact") and np.all(res.status == td.OK)
    # mechanically equivalent particles: the first-Sonine c1 equals c2 (= 2 a2 of the gas) and
    # the exact impurity cumulant is close to it (the gas is the Sonine one, not the exact HCS)
    assert res.c1[0] == pytest.approx(td.c2(0.9), abs=3e-3)
    with pytest.raises(ValueError, match="order"):
        td.diffusion(0.9, 1.0, 1.0, order="exactly")


def test_sonine_orders_beyond_santos_dufty_point_are_nan():
    """α = 0.7, ω = 1, μ = 15 (beyond μ_c ≈ 10.9): every Sonine order gives NaN with
    ORDERED_PHASE (before: finite numbers 25.6 … 918 with status OK); exact answers."""
    for order in (1, 2, 6, 10):
        res = td.diffusion(0.7, 15.0, 1.0, order=order, full_output=True)
        assert np.isnan(res.value) and res.status == td.ORDERED_PHASE
        assert "mu_c" in str(res.reasons) and "exact" in str(res.reasons)
    assert np.isfinite(td.diffusion(0.7, 15.0, 1.0, order="exact"))
    # below the point the ordered-phase check keeps the Sonine values (the default accuracy check
    # flags D[2] there: its estimate 0.18 > 0.15, actual error 5 %)
    assert td.diffusion(0.7, 8.0, 1.0, order=2, check_accuracy=False, full_output=True).status == td.OK


@pytest.mark.usefixtures("no_exact_table")
def test_auto_picks_cheapest_honest_model():
    """order="auto" behind its exact table (tests/test_exact_table.py): elastic heavy impurity → D[1]
    at rtol 1e-2, D[2] at 1e-4 (error estimates checked against the exact solver, covers the actual
    error); strongly inelastic light impurity at rtol 1e-4 → the exact solver; beyond μ_c → exact
    (no Sonine order applies)."""
    pts = ([1.0, 0.5, 0.7], [10.0, 0.125, 15.0], [1.0, 0.5, 1.0])
    r = td.diffusion(*pts, order="auto", rtol=1e-4, full_output=True)
    assert list(r.method) == ["D[2]", "exact", "exact"]
    loose = td.diffusion(1.0, 10.0, 1.0, order="auto", rtol=1e-2, full_output=True)
    assert loose.method == "D[1]"
    exact = E.diffusion(*pts, n=80, m=48, q=32, refine=0)
    assert np.all(np.abs(r.value / exact - 1) <= r.error)
    assert abs(loose.value / exact[0] - 1) <= loose.error <= 1e-2


def test_temperature_ratio_hcs_order_exact_against_dsmc():
    """temperature_ratio(..., hcs_order="exact"): γ of the light impurity (μ = 1/8, ω = 1/2,
    α = 0.9) against the committed DSMC validation point (within max(2σ, 0.1 %)), three times
    closer than the first-Sonine γ; elastic γ = 1; a misspelt order is a ValueError."""
    import json
    from pathlib import Path
    d = json.loads((Path(__file__).resolve().parent.parent / "docs" / "data" / "validation"
                    / "light_mu0.125_om0.5_a0.9.json").read_text())
    g = td.temperature_ratio(0.9, 0.125, 0.5, hcs_order="exact")
    assert abs(g / d["gamma"] - 1) <= max(2 * d["gamma_err"] / d["gamma"], 1e-3)
    first = td.temperature_ratio(0.9, 0.125, 0.5)
    assert abs(g / d["gamma"] - 1) < abs(first / d["gamma"] - 1) / 3
    assert np.allclose(td.temperature_ratio(1.0, [0.5, 2.0], 1.0, hcs_order="exact"), 1.0, rtol=1e-6, atol=0)
    with pytest.raises(ValueError, match="hcs_order"):
        td.temperature_ratio(0.9, 1.0, 1.0, hcs_order="exakt")


def test_gain_contraction_is_barycentric_interpolation():
    """`_contract` (G = v·P without forming P) against the explicit barycentric matrix of
    `_interp_matrix` and against exact interpolation of a polynomial of degree < n, with
    target points on nodes (that node's value) among them."""
    n = 12
    x, _, lam = collocation.gauss_legendre(n, 0.9)
    rng = np.random.default_rng(3)
    xp = rng.uniform(0.0, 0.9, (n, 7))
    xp[2, 3], xp[5, 0] = x[4], x[11]                     # on nodes
    v = rng.normal(size=(n, 2, 7))
    ok = np.ones(xp.shape, dtype=bool)
    ok[7, 6] = False                                     # a dropped point contributes nothing
    G0, G1 = collocation.contract_interpolation(v, xp, x, lam, ok)
    P = collocation.interpolation_matrix(xp, x, lam) * ok[..., None]
    assert np.allclose(G0, np.einsum("im,imj->ij", v[:, 0], P), rtol=1e-13, atol=1e-13)
    assert np.allclose(G1, np.einsum("im,imj->ij", v[:, 1], P), rtol=1e-13, atol=1e-13)
    poly = lambda t: 1 - 3 * t + 2 * t**5 - t**(n - 1)
    exact = np.einsum("im,im->i", v[:, 0] * ok, poly(xp))
    assert np.allclose(G0 @ poly(x), exact, rtol=1e-11, atol=1e-11)


def test_across_the_transition_against_long_dsmc_runs():
    """Both sides of the Santos–Dufty point (α = 0.7, μ = 10, 15; α = 0.9, μ = 20, 30, 40): γ/μ
    and the impurity's kurtosis excess (3 b2 = 3 c1/2) of the exact Φ1 against the long DSMC runs
    of docs/data/validation (2 replicas each: their errors are rough, hence 4σ plus 0.1 % /
    0.005).  D* only where the MSD slope has stopped rising (the others still grow at 1500 τ)
    and the DSMC estimators agree: at α = 0.7, μ = 10 the long run's slope, 6.13 ± 0.03, is 5 %
    below its own short run's (6.47 ± 0.03, lag 362 τ), so that DSMC D* is not a reference
    (the exact value, 6.61, is above both; reported, not tested)."""
    import glob
    import json
    from pathlib import Path
    files = sorted(glob.glob(str(Path(__file__).resolve().parent.parent / "docs" / "data" / "validation"
                                 / "transition_long_*.json")))
    assert len(files) >= 5
    for f in files:
        d = json.loads(Path(f).read_text())
        r = td.diffusion(d["alpha"], d["mu"], d["omega"], order="exact", full_output=True)
        assert r.status in td.KEEPS_VALUE and r.error < 1e-4, d["name"]
        g = r.gamma / d["mu"]
        assert abs(g - d["gamma_over_mu"]) < 4 * d["gamma_over_mu_err"] + 1e-3 * g, d["name"]
        assert abs(1.5 * r.c1 - d["kurtosis_excess_imp"]) < 4 * d["kurtosis_excess_imp_err"] + 5e-3, d["name"]
        if not d["msd_slope_still_rising"] and d["alpha"] == 0.9:
            assert abs(r.value / d["msd_slope_longest_lag"] - 1) < 4 * d["msd_slope_longest_lag_err"] / r.value + 5e-3


def test_hcs_order_auto_falls_back_to_the_exact_state():
    """hcs_order="auto" where the Sonine HCS series does not converge (a light impurity, α = 0.5,
    μ = 0.01, ω = 0.5; strong dissipation, α = 0.3): the exact reference state, not NaN — γ equal to
    the exact state's, order 0, with its estimate; where the series converges (α = 0.8, μ = 5, ω = 2) the Sonine γ."""
    a, mu, om = np.array([0.5, 0.3, 0.8]), np.array([0.01, 0.5, 5.0]), np.array([0.5, 1.0, 2.0])
    # the Sonine series alone (no fallback): the sequence of γ over M does not settle at the first two
    th0 = theta_gaussian(mu, a, td.zeta_star(a) / ((1 + om) / 2) ** 2)
    status = hcs_sonine.solve(points(a, mu, om, None, 0.0), th0, "auto", 1e-4)[4]
    assert status[0] != td.OK and status[1] != td.OK and status[2] == td.OK
    r = td.temperature_ratio(a, mu, om, hcs_order="auto", full_output=True)
    assert np.all(r.status == td.OK)
    assert list(r.order[:2]) == [0, 0] and r.order[2] > 1
    ex = td.temperature_ratio(a[:2], mu[:2], om[:2], hcs_order="exact", full_output=True)
    for i in range(2):
        # the exact state at the same hcs_rtol (its γ on the checking grid), and the first grid's
        # γ within its estimate
        assert r.value[i] == pytest.approx(ex.value[i], rel=1e-12) and r.error[i] == ex.error[i]
        assert abs(r.value[i] / E.solve_hcs(a[i], mu[i], om[i]).gamma - 1) <= r.error[i] <= 1e-4


@pytest.mark.parametrize("dim", [3, 2])
def test_the_zeta_sensitivity_on_the_same_matrices_is_a_full_resolve(dim):
    """grid.zeta_perturbed (ζ* scaled in the drift of the solved HCS's matrices) against the HCS
    and l = 1 problem assembled and solved afresh at ζ*(1 + δ) on the same grid."""
    from tracerdiff.solvers import grid as G
    from tracerdiff.validate import collision_scale
    delta = 1e-4
    # (0.336, 0.041, 12.9): a light point where the solve's normalization row is not Φ1's maximum
    pts = ((0.69, 1.9, 0.29), (0.54, 13.5, 1.76), (0.9, 1.0, 1.0)) + (((0.336, 0.041, 12.9),) if dim == 3 else ())
    for al, mu, om in pts:
        coef, z = E.background(al, 0.0, dim=dim)
        s = float(collision_scale(om, 0.0, dim))
        r = G.diffusion_grid(al, mu, s, coef, z, E.grid_options(refine=0), dim)
        assert r.status in td.KEEPS_VALUE
        p = G.zeta_perturbed(r.hcs, delta)
        h = G.hcs_on(al, mu, s, coef, z * (1 + delta), r.hcs.grid, r.hcs.ops["m"], r.hcs.ops["q"],
                     r.hcs.c[r.hcs.ops["k"]], dim)
        full, _ = G.l1_solve(h, False)
        assert p.gamma == pytest.approx(h.gamma, rel=1e-12) and p.dstar == pytest.approx(full.dstar, rel=1e-11)
        assert p.gamma != r.gamma and p.dstar != r.dstar          # a real change, not a copy


def test_the_error_covers_the_gas_tables_zeta_error():
    """The default background's ζ* moved by its stated error changes D* and γ by no more than the
    exact answer's `.error` (heavier impurities, where the change is largest)."""
    from tracerdiff.solvers.gas_fixed_point import zeta_error_tabulated
    for al, mu, om in ((0.54, 13.5, 1.76), (0.77, 12.0, 0.72), (0.32, 121.0, 8.79), (0.336, 0.041, 12.9)):
        r = E.diffusion(al, mu, om, rtol=1e-6, full_output=True)
        coef, z = E.background(al, 0.0)
        d = zeta_error_tabulated(al)
        for sign in (1, -1):
            q = E.diffusion(al, mu, om, gas=tuple(coef), zeta=z * (1 + sign * d), rtol=1e-6, full_output=True)
            change = max(abs(q["dstar"] / r["dstar"] - 1), abs(q["gamma"] / r["gamma"] - 1))
            assert change <= r["error"], (al, mu, om, change, r["error"])


@pytest.mark.parametrize("point", [(0.9, 1.0, 1.0), (0.7, 0.125, 0.5), (0.3315, 1.7174, 0.2342),
                                   (0.0890, 11.017, 0.10829), (0.1085, 9.2407, 0.16364)])
def test_a_loose_tolerance_answer_is_within_it_of_the_converged_one(point):
    """rtol 1e-3: light impurities start on the coarse grid (grid.first_grid, its relaxed resolution
    check), heavier ones on the default ladder with the strict check — at (0.089, 11.0, 0.108), deep
    in the ordered phase, a relaxed check on the finer grids accepted a pair whose difference
    (2.9e-4) understated the error (6.2e-4).  Reference: the same point converged to rtol 1e-7
    (within 1e-5: the gas table's ζ* error counts there)."""
    loose = td.diffusion(*point, order="exact", rtol=1e-3, full_output=True)
    fine = td.diffusion(*point, order="exact", rtol=1e-7, full_output=True)
    assert fine.status in td.KEEPS_VALUE and fine.error < 1e-5
    err = max(abs(loose.value / fine.value - 1), abs(loose.reference.gamma / fine.reference.gamma - 1))
    assert err <= 1e-3
    if (1 + point[0]) / (1 + point[1]) < 0.2:            # the default ladder: its two-grid estimate holds
        assert err <= loose.error


def test_the_coarse_first_grid_only_where_no_grid_is_asked_for():
    from tracerdiff.solvers import grid as G
    light, heavy = 0.95, 0.05
    assert G.first_grid({}, 1e-3, light)["n"] < G.DEFAULT_GRID["n"]
    assert G.first_grid({}, 1e-6, light)["n"] == G.DEFAULT_GRID["n"]     # tight tolerances: as before
    assert G.first_grid({}, 1e-3, heavy)["n"] == G.DEFAULT_GRID["n"]
    assert G.first_grid({"n": 40}, 1e-3, light)["n"] == 40
    assert G.first_grid({"n": 64, "m": None}, 1e-3, light)["m"] == G.DEFAULT_GRID["m"]

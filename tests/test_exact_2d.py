"""The exact (tail-resolving) solver for hard disks (dim=2) against independent numbers: the
emitted 2-D kernel against a Monte Carlo of the collision rule, direct quadrature of ν(c),
number conservation and the closed-form Gaussian cooling rate of the 2-D Sonine kernels; the
elastic limits (γ = 1, the 2-D Lorentz gas 3π/8, the converged Sonine series D[10]); the 2-D
DSMC set of docs/data/validation_2d."""
import json
import math
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest

import tracerdiff as td
from generated import _freegas_2d as fg2
from generated import _kernels_2d as k2
from tracerdiff.numerics.bessel import i01e
from tracerdiff.solvers import exact as E
from tracerdiff.solvers import grid
from tracerdiff.solvers.gas_fixed_point import gas_exact
from tracerdiff.solvers.grid import loss_rate
from tracerdiff.status import OK

ROOT = Path(__file__).resolve().parent.parent
GAS = (0.05, -0.02, 0.01, -0.005)          # a2 … a5 of a non-Maxwellian 2-D gas


def _laguerre0(k, x):
    """L_k^{(0)}(x) = Σ_j (−1)^j C(k, j) x^j / j! (the textbook sum)."""
    return sum((-1) ** j * math.comb(k, j) * x**j / math.factorial(j) for j in range(k + 1))


def _gl(n, lo, hi):
    x, w = np.polynomial.legendre.leggauss(n)
    return lo + (hi - lo) * (x + 1) / 2, w * (hi - lo) / 2


def _kernel_l(c, cp, a, gas, nth=24):
    """K_0, K_1 (c, c') = ∫_0^π h_l dθ of the emitted per-dθ integrand, Gauss–Legendre in θ on
    geometrically graded pieces (the layer of width ~|c − c'|/c at θ = 0)."""
    ends = [0.0, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 1.0, np.pi]
    pieces = [_gl(nth, lo, hi) for lo, hi in zip(ends[:-1], ends[1:])]
    th, wt = np.concatenate([p[0] for p in pieces]), np.concatenate([p[1] for p in pieces])
    c, cp = np.asarray(c, float)[..., None], np.asarray(cp, float)[..., None]
    u = np.sqrt(np.maximum(c * c + cp * cp - 2 * c * cp * np.cos(th), 1e-300))
    h0, h1 = fg2.gain_integrands(u, c, cp, a, *gas)
    return h0 @ wt, h1 @ wt


def test_scaled_bessel_against_mpmath():
    z = np.array([0.0, 1e-3, 0.4, 3.0, 40.0, 700.0, 5e4])
    i0, i1 = i01e(z)
    for zi, a, b in zip(z, i0, i1):
        ref0, ref1 = (float(mp.besseli(n, zi) * mp.exp(-zi)) for n in (0, 1))
        assert a == pytest.approx(ref0, rel=1e-13)
        assert b == pytest.approx(ref1, rel=1e-9, abs=1e-15)      # I1(0) = 0 to roundoff


@pytest.mark.parametrize("c", [0.05, 0.9, 3.0])
def test_loss_rate_against_quadrature(c):
    """ν(c) = 2 ∫ d²v Φ2(v) |c − v| (σ̂ on the unit circle: ∫Θ(σ̂·g)σ̂·g dσ̂ = 2|g|), in mpmath: the
    angle by ∫_0^{2π} |c ê − v n̂| dφ = 4 (c + v) E(4cv/(c + v)²), E the complete elliptic integral."""
    mp.mp.dps = 20

    def phi2(x):
        return mp.exp(-x) / mp.pi * (1 + sum(ak * _laguerre0(k, x) for k, ak in enumerate(GAS, start=2)))

    ring = lambda v: 4 * (c + v) * mp.ellipe(min(4 * c * v / (c + v) ** 2, mp.mpf(1)))
    ref = 2 * mp.quad(lambda v: v * phi2(v * v) * ring(v), [0, c, c + 3, 12])
    assert float(loss_rate(np.array([c]), GAS, dim=2)[0]) == pytest.approx(float(ref), rel=1e-12)


@pytest.mark.parametrize("cp", [0.4, 1.7])
def test_number_conservation_of_the_kernel(cp):
    """∫ d²v K(v' → v) = ν(v'): ∫_0^∞ c K_0(c, c') dc = c' ν(c') (gain from the collision rule's
    marginal, loss from the Bessel closed form: two derivations)."""
    a = 1.7 / 1.5
    c1, w1 = _gl(80, 0.0, cp)
    c2, w2 = _gl(160, cp, cp + 16.0)
    c, w = np.concatenate([c1, c2]), np.concatenate([w1, w2])
    k0, _ = _kernel_l(c, np.full_like(c, cp), a, GAS)
    nu = float(loss_rate(np.array([cp]), GAS, dim=2)[0])
    assert (c * k0) @ w == pytest.approx(cp * nu, rel=1e-9)


def test_energy_balance_is_the_gaussian_cooling_rate():
    """A Maxwellian impurity (θ) in a Maxwellian gas: −d⟨c²⟩/dτ / ⟨c²⟩ of the kernel equals λ10 of
    generated/_kernels_2d.zeta1_gaussian (the d-dimensional σ̂ integrals of derive/collision.py)."""
    mu, alpha, theta = 2.0, 0.7, 1.6
    a = (1 + alpha) / (1 + mu)
    gas = (0.0,) * 4
    cps, wps = _gl(80, 0.0, 9 / math.sqrt(theta))
    phi = theta / math.pi * np.exp(-theta * cps**2)
    gain = np.empty_like(cps)
    for j, cp in enumerate(cps):
        c1, w1 = _gl(60, 0.0, cp)
        c2, w2 = _gl(60, cp, cp + 14.0)
        c, w = np.concatenate([c1, c2]), np.concatenate([w1, w2])
        gain[j] = (c**3 * _kernel_l(c, np.full_like(c, cp), a, gas, 12)[0]) @ w / cp
    shell = 2 * math.pi * cps * phi * wps
    rate = shell @ (gain - cps**2 * loss_rate(cps, gas, dim=2))
    assert -rate / (shell @ cps**2) == pytest.approx(float(k2.zeta1_gaussian(theta, mu, alpha)[0]), rel=1e-5)


def test_kernel_against_collision_rule_monte_carlo():
    """The collision rule sampled at v' = c' x̂: gas disks from f2 (Maxwellian with importance
    weights 1 + Σ a_k L_k^{(0)}), σ̂ uniform on the circle, rate weight 2π Θ(s) s; the weighted
    mean of 1[c ∈ bin] cos(lθ) is ∫_bin c K_l(c, c')/c' dc."""
    rng = np.random.default_rng(7)
    n, cp, a = 2_000_000, 1.1, 0.8
    v2 = rng.normal(scale=math.sqrt(0.5), size=(n, 2))
    iw = 1 + sum(ak * _laguerre0(k, (v2 * v2).sum(1)) for k, ak in enumerate(GAS, start=2))
    ang = rng.uniform(0, 2 * math.pi, n)
    sig = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    g = np.array([cp, 0.0]) - v2
    s = (sig * g).sum(1)
    wgt = 2 * math.pi * np.maximum(s, 0.0) * iw
    v = np.array([cp, 0.0]) - a * s[:, None] * sig
    c = np.hypot(v[:, 0], v[:, 1])
    cos = v[:, 0] / c
    lo, hi = 0.8, 1.3
    cb, wb = _gl(40, lo, hi)
    k0, k1 = _kernel_l(cb, np.full_like(cb, cp), a, GAS)
    for l, kl in ((0, k0), (1, k1)):
        sample = np.where((c > lo) & (c < hi), wgt * cos**l, 0.0)
        est, err = sample.mean(), sample.std() / math.sqrt(n)
        assert abs(est - (cb * kl) @ wb / cp) < 4 * err, l
    assert wgt.mean() == pytest.approx(float(loss_rate(np.array([cp]), GAS, dim=2)[0]), rel=3e-3)


@pytest.mark.parametrize("alpha, mu", [(0.6, 0.06), (0.9, 0.2), (0.8, 0.0589), (0.7, 0.001)])
def test_light_q_rule_against_q64(alpha, mu):
    """The light side's q = Q_WIDE (3/2 < a ≤ LIGHT_A_2D) at the rule's two edges (a = 1.509,
    1.583, 1.700, 1.698): γ and D* within 1e-9 of a converged θ rule (q = 64) on the same grid."""
    a = (1 + alpha) / (1 + mu)
    assert grid.MID_A[1] < a <= grid.LIGHT_A_2D and grid.default_q(a, 2) == grid.Q_WIDE
    for omega in (0.1, 10.0):
        r, ref = (E.diffusion(alpha, mu, omega, dim=2, gas="sonine", full_output=True, q=q) for q in (None, 64))
        assert r["status"] == ref["status"] == OK
        for k in ("gamma", "dstar"):
            assert float(r[k]) == pytest.approx(float(ref[k]), rel=1e-9, abs=0), k
    assert grid.default_q(grid.LIGHT_A_2D + 0.01, 2) == grid.Q_ORDERED


# --- elastic limits -------------------------------------------------------------------------------

@pytest.mark.parametrize("mu, omega", [(0.2, 0.5), (1.0, 1.0), (10.0, 2.0)])
def test_elastic_gamma_is_one(mu, omega):
    """α12 = α22 = 1: the Maxwellian at the gas temperature, (θ/π) e^{-θc²} with θ = μ, is the HCS."""
    h = E.solve_hcs(1.0, mu, omega, dim=2)
    assert h.status == td.OK
    assert h.gamma == pytest.approx(1.0, abs=1e-7)
    maxwell = mu / np.pi * np.exp(-mu * h.c**2)
    assert np.abs(h.phi1 - maxwell).max() < 1e-7 * maxwell.max()


@pytest.mark.parametrize("mu, omega", [(1.0, 1.0), (3.0, 0.7), (20.0, 1.0)])
def test_elastic_equals_converged_sonine(mu, omega):
    """Elastic disks: the Sonine series of the 2-D N×N system converges; D[10] to its own last
    correction (μ = ω = 1: the self-diffusion of elastic disks, 1.0271 D*[1] = 1/(2√(2π)))."""
    res = td.diffusion(1.0, mu, omega, order=10, full_output=True, dim=2)
    tol = max(5 * float(res.diagnostics.get("correction")), 2e-7)
    assert E.diffusion(1.0, mu, omega, dim=2) == pytest.approx(float(res.value), rel=tol)


def test_lorentz_gas_limit_disks():
    """μ → 0 elastic: D/D[1] → 3π/8 (the hard-disk Lorentz gas over its first Sonine
    approximation, derived by hand), with a correction linear in μ."""
    lorentz = 3 * np.pi / 8
    d1 = {mu: td.diffusion(1.0, mu, 1.0, order=1, dim=2, check_accuracy=False) for mu in (1e-2, 1e-3)}
    dev = [E.diffusion(1.0, mu, 1.0, dim=2) / d1[mu] - lorentz
           for mu in (1e-2, 1e-3)]
    assert abs(dev[1]) < 5e-4 * lorentz
    assert dev[0] / dev[1] == pytest.approx(10.0, rel=0.15)


# --- the API and the DSMC set ---------------------------------------------------------------------

def test_order_exact_dim2_result():
    r = td.diffusion(0.8, 1.0, 1.0, dim=2, order="exact", full_output=True)
    assert r.status == td.OK and r.method == "exact" and r.order == 0
    assert r.reference.points.dim == 2 and r.error < 1e-6
    # μ = ω = 1, α12 = α22: the impurity is a gas disk, so on the tail-resolved gas γ = 1 and the
    # impurity's b2 is the gas's a2
    assert r.gamma == pytest.approx(1.0, abs=1e-6)
    assert r.c1 == pytest.approx(r.c2, abs=1e-5)
    t = td.temperature_ratio(0.8, 1.0, 1.0, dim=2, hcs_order="exact", full_output=True)
    assert t.status == td.OK and t.method == "exact" and t.value == pytest.approx(1.0, abs=1e-6)


def test_heavy_disks_answer_with_their_error():
    """Where the disk grids do not resolve Φ1 (α = 0.9, μ = 1000) the heavy-intruder path answers
    (tests/test_heavy_2d.py checks its values): a finite D* whose error is the method's
    KM_ERROR_2D/μ² = 8e-6 plus the background's ζ* error carried through (bounded) — ABOVE_RTOL
    at the default tolerance (1e-6), an answer at 1e-3."""
    r = td.diffusion(0.9, 1000.0, 1.0, dim=2, order="exact", full_output=True)
    assert r.status == td.ABOVE_RTOL and np.isfinite(r.value) and r.value > 0
    km = grid.km_error(1000.0, 2)
    assert km < r.error <= km + grid.ZETA_SENS * E.zeta_error(0.9, None, None, 2)
    r = td.diffusion(0.9, 1000.0, 1.0, dim=2, order="exact", full_output=True, rtol=1e-3)
    assert r.status in (td.OK, td.SLOW_RELAXATION) and r.error <= 1e-3


def _dsmc_2d():
    out = []
    for f in sorted((ROOT / "docs" / "data" / "validation_2d").glob("*.json")):
        d = json.loads(f.read_text())
        if d["kind"] == "normal":
            out.append(d)
    return out


def test_against_the_2d_dsmc_set():
    """Every normal point of docs/data/validation_2d: γ within max(0.1 %, 2σ), D* within
    max(0.15 %, 2σ) of the MSD-plateau estimator (D_star_raw, (3.28b))."""
    pts = _dsmc_2d()
    assert len(pts) >= 10
    for d in pts:
        r = td.diffusion(d["alpha"], d["mu"], d["omega"], dim=2, order="exact", full_output=True)
        # a value with its error (ABOVE_RTOL at the default 1e-6 where the gas fixed point's ζ*
        # tolerance, carried into .error, exceeds it)
        assert r.status in td.KEEPS_VALUE and r.error < 1e-4, d["name"]
        assert abs(r.gamma - d["gamma"]) <= max(1e-3 * d["gamma"], 2 * d["gamma_err"]), d["name"]
        assert abs(r.value - d["D_star_raw"]) <= max(1.5e-3 * d["D_star_raw"], 2 * d["D_star_raw_err"]), d["name"]


def test_done_when_point_against_dsmc():
    """α = 0.8, μ = ω = 1 (the issue's point): `python -m dsmc --dim 2 --alpha 0.8 --mu 1 --omega 1
    --gas 20000 --impurities 20000 --replicas 8`, benchmarks/results/dsmc_2d_equal_mu1_om1_a0.8.json."""
    d = json.loads((ROOT / "benchmarks" / "results" / "dsmc_2d_equal_mu1_om1_a0.8.json").read_text())
    r = td.diffusion(0.8, 1.0, 1.0, dim=2, order="exact", full_output=True)
    assert abs(r.value - d["D_star"]) < 2 * d["D_star_err"]
    assert abs(r.gamma - d["gamma"]) < 2 * d["gamma_err"]
    assert abs(r.zeta_star - d["zeta_star"]) < 2 * d["zeta_star_err"]


def test_across_the_2d_transition_against_dsmc():
    """The 2-D transition points (2 replicas each: rough errors, hence 4σ plus 0.1 % / 0.005, as
    for the 3-D long runs): γ/μ and the impurity's kurtosis excess 3 b2 of the exact Φ1."""
    files = sorted((ROOT / "docs" / "data" / "validation_2d").glob("transition_*.json"))
    assert len(files) >= 4
    for f in files:
        d = json.loads(f.read_text())
        r = td.diffusion(d["alpha"], d["mu"], d["omega"], dim=2, order="exact", full_output=True)
        assert r.status in td.KEEPS_VALUE and r.error < 1e-4, d["name"]
        g = r.gamma / d["mu"]
        assert abs(g - d["gamma_over_mu"]) < 4 * d["gamma_over_mu_err"] + 1e-3 * g, d["name"]
        assert abs(1.5 * r.c1 - d["kurtosis_excess_imp"]) < 4 * d["kurtosis_excess_imp_err"] + 5e-3, d["name"]


def test_gas_fixed_point_and_d_are_continuous_in_alpha():
    """Disks, α = 0.3449985274 (a point of the 2-D auto sample rounded to 10 digits): the
    gas fixed point failed there (the grid of an iterate moved with its ζ*) and the order-5
    Sonine gas was used silently, D* 3.9 % off with status OK.  Continuity is the independent
    check: the gas and D* at inputs 2e-11 apart agree within the solvers' tolerance."""
    a, b = 0.3449985274, 0.3449985273798563
    ga, gb = gas_exact(a, 2), gas_exact(b, 2)
    assert ga[-1] == OK and gb[-1] == OK
    assert np.allclose(ga[:-1], gb[:-1], rtol=0, atol=2e-6)
    p = (4.54668602895006, 0.6912529011165388)
    ra = td.diffusion(a, *p, order="exact", dim=2, full_output=True)
    rb = td.diffusion(b, *p, order="exact", dim=2, full_output=True)
    assert int(ra.status) in td.KEEPS_VALUE and int(rb.status) in td.KEEPS_VALUE
    assert max(ra.error, rb.error) < 1e-5
    assert float(ra.value) == pytest.approx(float(rb.value), rel=1e-5)


def test_no_exact_answer_on_a_silently_substituted_gas(monkeypatch):
    """Where the tail-resolved gas has no solution (forced here: the solve reports
    EXACT_UNRESOLVED), the exact D and γ on the default background are EXACT_UNRESOLVED, not an
    answer on the order-5 Sonine gas with the grid's error only; gas="sonine" asks for that gas
    and answers."""
    def failed(alpha22, dim):
        return (float("nan"),) * E.GAS_K + (td.EXACT_UNRESOLVED,)
    monkeypatch.setattr(E, "_gas_exact", failed)
    r = td.diffusion(0.5, 1.0, 1.0, order="exact", dim=2, full_output=True)
    assert int(r.status) == td.EXACT_UNRESOLVED and np.isnan(r.value)
    g = td.temperature_ratio(0.5, 1.0, 1.0, hcs_order="exact", dim=2, full_output=True)
    assert int(g.status) == td.EXACT_UNRESOLVED and np.isnan(g.value)
    s = E.diffusion(0.5, 1.0, 1.0, dim=2, gas="sonine", full_output=True)
    assert int(s["status"]) == OK and np.isfinite(s["dstar"])

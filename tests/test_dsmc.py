"""Tests of the DSMC tool (dsmc/).  CI-sized: the whole file runs in a few minutes on 2 cores.

Statistical tolerances are |x − expected| < 4 σ + a stated systematic allowance, σ being the
run's own standard error over replicas: a correct code fails such a test about once in 10⁴.
"""
from __future__ import annotations

import concurrent.futures as cf
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import dsmc
import tracerdiff as td
from dsmc import estimates
from dsmc.collisions import collide_gas_gas, collide_impurity_gas, random_unit_vectors, sigma_hat
from dsmc.engine import run_replica

ROOT = Path(__file__).resolve().parents[1]

#: Converged Chapman–Enskog elastic hard-sphere self-diffusion, D/D0[1] (μ = ω = 1, α = 1), from
#: the literature; the paper's second Sonine approximation (3.23) gives 59/58 = 1.01724.
ELASTIC_SELF_DIFFUSION = 1.0195


def chi22(phi):
    """(5.1), typed here as the independent closed form the kernels are compared with."""
    return (1.0 - 0.5 * phi) / (1.0 - phi) ** 3


def zeta_star_321(alpha, phi=0.0):
    """(3.21) with c2 of (2.15), times χ22: the closed forms of the paper."""
    c2 = 32 * (1 - alpha) * (1 - 2 * alpha ** 2) / (81 - 17 * alpha + 30 * alpha ** 2 * (1 - alpha))
    return chi22(phi) * (2 / 3) * math.sqrt(2 * math.pi) * (1 - alpha ** 2) * (1 + 3 / 32 * c2)


# ----------------------------------------------------------------------------- collision rules
def test_gas_gas_collision_conserves_momentum_and_loses_the_right_energy():
    rng = np.random.default_rng(0)
    m = 10_000
    c1, c2 = rng.normal(size=(m, 3)), rng.normal(size=(m, 3))
    n = random_unit_vectors(rng, m)
    for alpha in (1.0, 0.9, 0.5, 0.1):
        d1, d2, de = collide_gas_gas(c1, c2, n, alpha)
        np.testing.assert_allclose(d1 + d2, c1 + c2, atol=1e-13)
        s = sigma_hat(c1 - c2, n)
        gs = np.einsum("ij,ij->i", s, c1 - c2)
        assert np.all(gs >= 0)                                     # Θ(σ̂·g): approaching pairs
        e_before = (c1 ** 2).sum(1) + (c2 ** 2).sum(1)
        e_after = (d1 ** 2).sum(1) + (d2 ** 2).sum(1)
        # unit masses: Δ(v1² + v2²) = −(1 − α²)(σ̂·g)²/2 exactly
        np.testing.assert_allclose(e_after - e_before, -0.5 * (1 - alpha ** 2) * gs ** 2, atol=1e-12)
        np.testing.assert_allclose(de, e_after - e_before, atol=1e-12)
        # normal relative velocity reversed and shrunk by α, tangential part untouched
        gp = d1 - d2
        np.testing.assert_allclose(np.einsum("ij,ij->i", s, gp), -alpha * gs, atol=1e-12)
        tang = lambda g: g - np.einsum("ij,ij->i", s, g)[:, None] * s
        np.testing.assert_allclose(tang(gp), tang(c1 - c2), atol=1e-12)


def test_impurity_rule_is_the_tracer_limit_rule():
    rng = np.random.default_rng(1)
    m = 1000
    c1, c2 = rng.normal(size=(m, 3)), rng.normal(size=(m, 3))
    n = random_unit_vectors(rng, m)
    mu, alpha = 2.0, 0.7
    mu21 = 1 / (1 + mu)
    new = collide_impurity_gas(c1, c2, n, alpha, mu21)
    s = sigma_hat(c1 - c2, n)
    gs = np.einsum("ij,ij->i", s, c1 - c2)
    np.testing.assert_allclose(new, c1 - mu21 * (1 + alpha) * gs[:, None] * s, atol=1e-12)
    # with the gas partner's recoil μ12(1+α)(σ̂·g)σ̂ the pair would conserve momentum and
    # its normal relative velocity would be −α(σ̂·g): the rule is (2.3) with the recoil dropped
    v2 = c2 + (mu / (1 + mu)) * (1 + alpha) * gs[:, None] * s
    np.testing.assert_allclose(mu * new + v2, mu * c1 + c2, atol=1e-12)
    np.testing.assert_allclose(np.einsum("ij,ij->i", s, new - v2), -alpha * gs, atol=1e-12)


def test_sigma_hat_has_density_proportional_to_cos_on_the_hemisphere():
    """σ̂ must be drawn ∝ (σ̂·ĝ)Θ(σ̂·ĝ) (eq. 2.2): cos χ = √U, i.e. P(cos χ ≤ x) = x²."""
    rng = np.random.default_rng(2)
    m = 400_000
    g = rng.normal(size=(m, 3))
    s = sigma_hat(g, random_unit_vectors(rng, m))
    cos = np.einsum("ij,ij->i", s, g / np.linalg.norm(g, axis=1, keepdims=True))
    assert cos.min() >= -1e-12
    for x in (0.2, 0.4, 0.6, 0.8, 0.95):
        p = x * x
        assert abs(np.mean(cos <= x) - p) < 4 * math.sqrt(p * (1 - p) / m)
    # ⟨cos²χ⟩ = 1/2 (the collision-averaged energy loss (1−α²)g²/8 per pair rests on it)
    assert abs(np.mean(cos ** 2) - 0.5) < 4 * math.sqrt(1 / 12 / m)
    # azimuthal isotropy about ĝ: the transverse part averages to zero
    gh = g / np.linalg.norm(g, axis=1, keepdims=True)
    tr = s - cos[:, None] * gh
    e1 = np.cross(gh, [0.0, 0.0, 1.0])
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    assert abs(np.mean(np.einsum("ij,ij->i", tr, e1))) < 4 * math.sqrt(0.25 / m)


def test_d_ratio_relation():
    """D/D0[1] = D*/D0*[1] with the runtime's D0_1 equals the closed form (16√π/3)(σ12/σ2)²√μ12 D*
    derived from (3.20) at α = 1 (the paper's (3.28c) prints μ12/√μ21 instead: equal at μ = 1)."""
    for mu, om in ((1, 1), (2, 1), (0.25, 0.5), (8, 2), (1 / 8, 0.5)):
        s = 0.5 * (1 + om)
        expect = 16 * math.sqrt(math.pi) / 3 * s * s * math.sqrt(mu / (1 + mu))
        assert dsmc.d_ratio_from_dstar(1.0, mu, om) == pytest.approx(expect, rel=1e-12)
    assert dsmc.d_ratio_from_dstar(1.0, 1.0, 1.0) == pytest.approx(16 * math.sqrt(math.pi) / 3 * 0.5 / math.sqrt(0.5))


def test_theory_beside_a_run_comes_from_the_runtime_and_meets_exact_limits():
    # mechanically equivalent particles: γ = 1 and b2 = a2 exactly; elastic: (3.23) D0[2]/D0[1] = 59/58
    th = dsmc.theory_values(0.7, 1.0, 1.0)
    assert th["source"] == "tracerdiff"
    assert th["gamma"] == pytest.approx(1.0, abs=1e-12)
    assert th["a2_imp"] == pytest.approx(th["a2_gas"], abs=1e-12)
    assert th["zeta_star"] == pytest.approx(zeta_star_321(0.7), rel=1e-12)
    assert dsmc.theory_values(1.0, 1.0, 1.0)["D_over_D01"] == pytest.approx(59 / 58, rel=1e-12)


# ----------------------------------------------------------------------------- input checking
@pytest.mark.parametrize("kw,name", [
    ({"alpha": 0.0}, "alpha"), ({"alpha": 1.1}, "alpha"), ({"alpha": math.nan}, "alpha"),
    ({"alpha22": -0.5}, "alpha22"), ({"mu": 0.0}, "mu"), ({"mu": -1.0}, "mu"),
    ({"omega": 0.0}, "omega"), ({"omega": math.inf}, "omega"), ({"gas": 0}, "gas"),
    ({"impurities": 0}, "impurities"), ({"replicas": 0}, "replicas"), ({"phi": 0.5}, "phi"),
    ({"phi": -0.1}, "phi"), ({"mu": math.nan}, "mu"), ({"workers": 0}, "workers"),
    ({"measure": 1.0}, "measure"),
])
def test_bad_input_raises_value_error_naming_the_argument(kw, name, tmp_path):
    args = {"mu": 1.0, "omega": 1.0, "alpha": 0.9, "gas": 100, "impurities": 50, "replicas": 1,
            "dir": tmp_path}
    args.update(kw)
    with pytest.raises(ValueError, match=rf"\b{name}\b"):
        dsmc.run(args.pop("alpha"), args.pop("mu"), args.pop("omega"), **args)


def test_cli_bad_input_exits_2(tmp_path):
    for argv, name in ((["--alpha", "1.5"], "alpha"), (["--alpha", "nan"], "alpha"),
                       (["--alpha", "0.9", "--phi", "0.6"], "phi"), (["--alpha", "0.9", "--gas", "-3"], "gas")):
        p = subprocess.run([sys.executable, "-m", "dsmc", "--mu", "1", "--omega", "1", *argv,
                            "--dir", str(tmp_path)], capture_output=True, text=True, cwd=ROOT)
        assert p.returncode == 2, p.stderr
        assert name in p.stderr


# ----------------------------------------------------------------------------- physics
SMALL = dict(workers=1)


@pytest.mark.long_run
def test_elastic_self_diffusion(tmp_path):
    """μ = ω = α = 1: D/D0[1] against the converged elastic Chapman–Enskog value 1.0195.

    The converged value is the right target: DSMC solves the Boltzmann equation, not its
    Sonine truncation.  The 0.003 allowance covers the uncertainty of that literature value
    at the 0.1 % level and the 0.2 % gap to the second Sonine 59/58 = 1.01724 of (3.23),
    which this run is not meant to resolve; 4σ covers the statistics.
    """
    r = dsmc.run(1, 1, 1, gas=10_000, impurities=30_000, replicas=4, measure=100, seed=11,
                 dir=tmp_path, **SMALL)
    assert r.D_reason is None
    assert abs(r.D_over_D01 - ELASTIC_SELF_DIFFUSION) < 4 * r.D_over_D01_err + 0.003
    # Green–Kubo agrees with Einstein (same trajectories, different estimator)
    fac = dsmc.d_ratio_from_dstar(1.0, 1, 1)
    assert abs(r.D_star_gk - r.D_star) < 4 * math.hypot(r.D_star_gk_err, r.D_star_err) + 0.002 * r.D_star
    assert abs(r.gamma - 1) < 4 * r.gamma_err + 1e-3
    assert r.stats["majorant_violations"] == 0
    print(f"\nelastic D/D0[1] = {r.D_over_D01:.4f} ± {r.D_over_D01_err:.4f}  (GK {fac * r.D_star_gk:.4f})")


def test_gamma_is_one_for_mechanically_equivalent_particles(tmp_path):
    r = dsmc.run(0.6, 1, 1, gas=6_000, impurities=8_000, replicas=4, measure=50, seed=5,
                 dir=tmp_path, **SMALL)
    assert abs(r.gamma - 1) < 4 * r.gamma_err + 2e-3
    # equivalent particles: the impurities' a2 is the gas's
    assert abs(r.a2_imp - r.a2_gas) < 4 * math.hypot(r.a2_imp_err, r.a2_gas_err) + 2e-3


A2_TABLE = {}


@pytest.mark.parametrize("alpha", [0.5, 0.7, 0.9])
def test_gas_a2_against_sonine(alpha, tmp_path):
    """|a2 − c2/2| < 0.01 for 0.5 ≤ α ≤ 0.9, c2 from (2.15) (the first Sonine estimate, whose
    own error is of this order at α = 0.5); also ζ* against (3.21) within 1 %."""
    r = dsmc.run(alpha, 1, 1, gas=16_000, impurities=64, replicas=2, relax=40, measure=90, seed=3,
                 dir=tmp_path, **SMALL)
    th = 0.5 * td.c2(alpha)          # a2 = c2/2 in our normalisation (engine.sonine_a2)
    A2_TABLE[alpha] = (r.a2_gas, r.a2_gas_err, th)
    print(f"\nalpha={alpha}: a2 = {r.a2_gas:.4f} ± {r.a2_gas_err:.4f}   c2/2 = {th:.4f}   "
          f"zeta* = {r.zeta_star:.4f} ± {r.zeta_star_err:.4f} (3.21: {zeta_star_321(alpha):.4f})")
    assert abs(r.a2_gas - th) < 0.01
    assert abs(r.a2_gas - th) < 0.01 + 4 * r.a2_gas_err
    assert abs(r.zeta_star / zeta_star_321(alpha) - 1) < 0.01 + 4 * r.zeta_star_err / r.zeta_star


@pytest.mark.long_run
def test_long_run_stays_in_the_hcs():
    """≥ 200 τ (over 1000 collisions per particle): γ, a2 and ζ* do not drift (halves agree to 4σ)."""
    cfg = dsmc.Settings(mu=2, omega=1, alpha=0.7, gas=5000, impurities=2000, replicas=1,
                        relax=50, measure=1150, dt=0.5).resolved()
    rep = run_replica(cfg, np.random.SeedSequence(7))
    assert rep["tau_total"] - rep["tau_relax"] > 200
    zeta = rep["sweep_lnE"] / rep["sweep_dtau"]
    for name, x in (("gamma", rep["m_gamma"]), ("a2_gas", rep["m_a2_gas"]), ("a2_imp", rep["m_a2_imp"]),
                    ("zeta", zeta)):
        blocks = np.array([b.mean() for b in np.array_split(x, 16)])     # blocks ≫ correlation time
        h1, h2 = blocks[:8], blocks[8:]
        se = math.hypot(h1.std(ddof=1) / math.sqrt(8), h2.std(ddof=1) / math.sqrt(8))
        assert abs(h1.mean() - h2.mean()) < 4 * se + 1e-4, name
    assert abs(zeta.mean() / zeta_star_321(0.7) - 1) < 0.02
    assert rep["majorant_violations"] == 0


@pytest.mark.long_run
def test_halving_the_sweep_length_changes_nothing(tmp_path):
    """The scheme has no time step; Δτ (dt) only sets the recording/unit-reset interval."""
    kw = dict(gas=6_000, impurities=12_000, replicas=2, measure=80, seed=21, dir=tmp_path, **SMALL)
    a = dsmc.run(0.8, 2, 1, dt=0.1, **kw)
    b = dsmc.run(0.8, 2, 1, dt=0.05, **kw)
    for key in ("gamma", "D_star", "a2_gas", "zeta_star"):
        x, ex = getattr(a, key), getattr(a, key + "_err")
        y, ey = getattr(b, key), getattr(b, key + "_err")
        assert abs(x - y) < 4 * math.hypot(ex, ey) + 1e-4, key


def test_no_plateau_gives_nan_and_a_reason(tmp_path):
    """Light impurities (μ = 0.01) started 100× too cold and relaxed only over the gas's own
    transient (the shortest relaxation allowed, ≈ 1 τ): their temperature relaxes on
    τ_E ≈ 1 ≫ τ_v ≈ 0.02, D drifts across the window and the result says so."""
    r = dsmc.run(1, 0.01, 1, gas=2000, impurities=2000, replicas=2, relax=dsmc.runner.RELAX_MIN, init_gamma=0.01,
                 seed=2, dir=tmp_path, **SMALL)
    assert math.isnan(r.D_star) and math.isnan(r.D_over_D01)
    assert r.D_reason and "plateau" in r.D_reason


# ----------------------------------------------------------------------------- machinery
FAST = dict(gas=2000, impurities=1000, measure=40, relax=10)


def test_same_seed_same_numbers(tmp_path):
    a = dsmc.run(0.9, 2, 1, replicas=2, seed=4, dir=tmp_path / "a", **FAST)
    b = dsmc.run(0.9, 2, 1, replicas=2, seed=4, dir=tmp_path / "b", workers=2, **FAST)
    c = dsmc.run(0.9, 2, 1, replicas=2, seed=5, dir=tmp_path / "c", **FAST)
    for key in ("gamma", "a2_gas", "D_star", "D_star_gk", "zeta_star"):
        np.testing.assert_equal(getattr(a, key), getattr(b, key))
    assert a.stats["D_star_raw"] == b.stats["D_star_raw"]
    assert a.gamma != c.gamma


def test_resume_after_lost_or_skipped_replicas(tmp_path):
    full = dsmc.run(0.9, 2, 1, replicas=3, seed=8, dir=tmp_path, **FAST)
    assert full.stats["replicas_run"] == 3
    run_dir = Path(full.run_dir)
    # a rerun loads everything
    again = dsmc.run(0.9, 2, 1, replicas=3, seed=8, dir=tmp_path, **FAST)
    assert again.stats["replicas_run"] == 0
    np.testing.assert_equal(again.D_star, full.D_star)
    # lose one replica (as if the run was killed before it finished): the rerun computes it only
    os.remove(run_dir / "replica_001.npz")
    resumed = dsmc.run(0.9, 2, 1, replicas=3, seed=8, dir=tmp_path, **FAST)
    assert resumed.stats["replicas_loaded"] == 2 and resumed.stats["replicas_run"] == 1
    for key in ("gamma", "a2_gas", "D_star", "D_star_gk"):
        np.testing.assert_equal(getattr(resumed, key), getattr(full, key))
    # an interrupted run (only one new replica finished) then completed gives the same answer
    other = tmp_path / "other"
    part = dsmc.run(0.9, 2, 1, replicas=3, seed=8, dir=other, max_new=1, **FAST)
    assert part.stats["replicas_used"] == 1
    done = dsmc.run(0.9, 2, 1, replicas=3, seed=8, dir=other, workers=2, **FAST)
    assert done.stats["replicas_loaded"] == 1
    np.testing.assert_equal(done.D_star_gk, full.D_star_gk)


def test_executor_argument_and_json(tmp_path):
    with cf.ThreadPoolExecutor(2) as ex:
        a = dsmc.run(0.8, 1, 1, replicas=2, seed=9, dir=tmp_path / "a", executor=ex, **FAST)
    b = dsmc.run(0.8, 1, 1, replicas=2, seed=9, dir=tmp_path / "b", **FAST)
    np.testing.assert_equal(a.D_star_gk, b.D_star_gk)
    out = tmp_path / "r.json"
    a.write_json(out)
    import json
    d = json.loads(out.read_text())
    for key in ("gamma", "gamma_err", "a2_gas", "a2_gas_err", "D_star", "D_star_err", "D_over_D01",
                "D_over_D01_err", "gas", "impurities", "seed", "version", "relax", "measure", "dt", "scheme"):
        assert key in d
    a.write_series(tmp_path / "s.csv")
    assert (tmp_path / "s.csv").read_text().startswith("tau,D_star")


def test_cli_runs_and_writes(tmp_path):
    p = subprocess.run([sys.executable, "-m", "dsmc", "--mu", "2", "--omega", "1", "--alpha", "0.9",
                        "--gas", "2000", "--impurities", "1000", "--replicas", "2", "--relax", "10",
                        "--measure", "40", "--dir", str(tmp_path), "--json", str(tmp_path / "o.json"),
                        "--series", str(tmp_path / "o.csv")], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    assert "D/D0[1]" in p.stdout and "gamma" in p.stdout
    assert (tmp_path / "o.json").exists() and (tmp_path / "o.csv").exists()


def test_enskog_rates_scale_with_chi(tmp_path):
    """φ > 0: collision frequency and cooling rate carry χ22 of (5.1) (Sec. V)."""
    phi = 0.2
    cfg = dsmc.Settings(mu=1, omega=0.5, alpha=0.8, phi=phi, gas=10_000, impurities=1000, replicas=1,
                        relax=20, measure=60).resolved()
    rep = run_replica(cfg, np.random.SeedSequence(3))
    rate = rep["coll_total"] / rep["tau_total"]
    # Maxwellian rate χ22·2√(2π); the HCS value is lower by ≈ a2/16 (< 0.2 % here)
    assert abs(rate / (chi22(phi) * 2 * math.sqrt(2 * math.pi)) - 1) < 0.005
    zeta = rep["sweep_lnE"].sum() / rep["sweep_dtau"].sum()
    assert abs(zeta / zeta_star_321(0.8, phi) - 1) < 0.01
    # the impurity rate carries χ12(φ, ω)(σ12/σ2)²: collisions per impurity per τ against the
    # Maxwellian π χ12 (σ12/σ2)² ⟨|c1 − c2|⟩, ⟨|g|⟩ = 2 s √(2/π), s² = 1/2 + γ/(2μ) (μ = 1);
    # 2 % covers the non-Maxwellian (a2) corrections
    g = rep["m_gamma"].mean()
    mean_g = 2 * math.sqrt(0.5 + g / 2) * math.sqrt(2 / math.pi)
    expect = math.pi * td.kernels.chi12(phi, 0.5) * 0.75 ** 2 * mean_g
    got = rep["n_ig"] / cfg["n_imp"] / rep["tau_total"]
    assert abs(got / expect - 1) < 0.02


def test_no_bulk_flow_grows_over_hundreds_of_collision_times():
    """The unit change multiplies any gas momentum by e^{ζ*Δτ/2} per sweep; without removing
    it, rounding noise becomes a bulk flow after ~35/ζ* (τ ≈ 28 at α = 0.5) and the gas speed
    distribution collapses (a2 → −0.4).  Run far past that point."""
    from dsmc.engine import HCSSimulation
    cfg = dict(n_gas=600, n_imp=200, mu=20.0, omega=1.0, alpha12=0.5, alpha22=0.5, phi=0.0, init_gamma=1.0)
    sim = HCSSimulation(cfg, np.random.default_rng(0))
    a2 = []
    while sim.tau < 120:
        o = sim.observe()
        if sim.tau > 20:
            a2.append(o["a2_gas"])
        sim.sweep(1.0)
    u = sim.c[:600].mean(axis=0)
    assert np.all(np.abs(u) < 1e-12)
    assert -0.05 < np.mean(a2) < 0.15          # HCS value ≈ 0.05; a bulk flow would give −0.4

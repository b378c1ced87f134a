"""The DSMC of hard disks (dim=2) against hand-derived 2-D results; and dim=3 left as it was.

Statistical tolerances as in tests/test_dsmc.py: |x − expected| < 4 σ + a stated systematic
allowance, σ the run's own standard error.  Units: n2 σ2 = 1, v0 = √(2T/m2) = 1, so ν0 = n2σ2v0
and τ = ∫ν0 dt; ⟨|Δℓ|²⟩ → 4 D* τ, D* = n2 σ2 D / v0.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import subprocess
import sys
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest

import dsmc
from dsmc import _numba, validation
from dsmc.collisions import collide_gas_gas, collide_impurity_gas, normal_transfer_2d, sigma_hat_2d
from dsmc.engine import run_replica, sonine_a2, sonine_a3

ROOT = Path(__file__).resolve().parents[1]
needs_numba = pytest.mark.skipif(not _numba.available(), reason="numba not installed (extra [fast])")

#: Elastic self-diffusion of disks, D/D[1] with D*[1] = 1/(2√(2π)): the Sonine sequence of the
#: Boltzmann–Lorentz equation for N = 1 … 6 polynomials is 1, 43/42 = 1.02381, 1.02644, 1.02693,
#: 1.02704, 1.02708 (Gauss quadrature of the matrix elements, benchmarks/disk_sonine_quadrature.py;
#: the 3-D analogue of 43/42 is the paper's 59/58).  Converged: 1.0271 ± 0.0001.
DISK_SELF_DIFFUSION = 1.0271


def d_star_1_disks(mu: float) -> float:
    """Elastic first-Sonine D* of a disk tracer (ω = 1, γ = 1), derived by hand.

    D*[1] = ⟨c1x²⟩/ν_a*, ⟨c1x²⟩ = 1/(2μ).  With c1' = c1 − 2μ21(σ̂·g)σ̂ and
    ∫dσ̂ Θ(σ̂·ĝ)(σ̂·ĝ)²σ̂ = ĝ ∫cos³θ dθ = (4/3)ĝ on the half circle,
    ⟨c1x L c1x⟩ = 2μ21 (4/3) ⟨|g| g·c1⟩/2 = (4/3)μ21 ⟨|g|³⟩/(1 + μ) (c1 = G + g/(1 + μ), G ⊥ g);
    g is 2-D Gaussian with variance v² = (1 + 1/μ)/2 per component, ⟨|g|³⟩ = 3v³√(π/2).  Hence
    ν_a* = 2√π/√(μ(1 + μ)) and D*[1] = √(1+μ)/(4√(πμ)); at μ = 1: 1/(2√(2π))."""
    return math.sqrt(1 + mu) / (4 * math.sqrt(math.pi * mu))


def zeta_star_vne(alpha: float, d: int = 2) -> tuple[float, float]:
    """van Noije–Ernst: a2(d) and ζ* = (√2 π^{(d−1)/2}/(d Γ(d/2)))(1 − α²)(1 + 3a2/16)."""
    a2 = 16 * (1 - alpha) * (1 - 2 * alpha ** 2) / (9 + 24 * d - alpha * (41 - 8 * d) + 30 * alpha ** 2 * (1 - alpha))
    z = math.sqrt(2) * math.pi ** ((d - 1) / 2) / (d * math.gamma(d / 2)) * (1 - alpha ** 2) * (1 + 3 * a2 / 16)
    return a2, z


# ----------------------------------------------------------------------------- collision rules
def test_disk_collision_rules_conserve_momentum_and_reverse_the_normal_velocity():
    rng = np.random.default_rng(0)
    m = 20_000
    c1, c2 = rng.normal(size=(m, 2)), rng.normal(size=(m, 2))
    s = rng.uniform(-1, 1, m)
    sig = sigma_hat_2d(c1 - c2, s)
    np.testing.assert_allclose(np.linalg.norm(sig, axis=1), 1.0, atol=1e-13)
    gs = np.einsum("ij,ij->i", sig, c1 - c2)
    assert np.all(gs >= 0)                                       # approaching pairs only
    np.testing.assert_allclose(normal_transfer_2d(c1 - c2, s), gs[:, None] * sig, atol=1e-12)
    for alpha in (1.0, 0.8, 0.3):
        d1, d2, de = collide_gas_gas(c1, c2, s, alpha)
        np.testing.assert_allclose(d1 + d2, c1 + c2, atol=1e-13)
        e0 = (c1 ** 2).sum(1) + (c2 ** 2).sum(1)
        np.testing.assert_allclose((d1 ** 2).sum(1) + (d2 ** 2).sum(1) - e0, -0.5 * (1 - alpha ** 2) * gs ** 2,
                                   atol=1e-12)
        np.testing.assert_allclose(de, -0.5 * (1 - alpha ** 2) * gs ** 2, atol=1e-12)
        np.testing.assert_allclose(np.einsum("ij,ij->i", sig, d1 - d2), -alpha * gs, atol=1e-12)
        # impurity of mass ratio μ = 3: momentum m1 v1 + m2 v2 conserved with the gas partner's
        # change −(m1/m2)Δv1, normal relative velocity reversed and shrunk by α
        mu = 3.0
        new = collide_impurity_gas(c1, c2, s, alpha, 1 / (1 + mu))
        v2 = c2 - mu * (new - c1)
        np.testing.assert_allclose(np.einsum("ij,ij->i", sig, new - v2), -alpha * gs, atol=1e-12)


def test_disk_sigma_hat_has_density_proportional_to_cos_on_the_half_circle():
    """(σ̂·ĝ)Θ(σ̂·ĝ) on the unit circle is cos θ dθ on (−π/2, π/2): P(cos θ ≤ x) = 1 − √(1 − x²),
    ⟨cos²θ⟩ = 2/3 (not 1/2 as for spheres), and the two sides of ĝ equally likely."""
    rng = np.random.default_rng(2)
    m = 400_000
    g = rng.normal(size=(m, 2))
    sig = sigma_hat_2d(g, rng.uniform(-1, 1, m))
    gh = g / np.linalg.norm(g, axis=1, keepdims=True)
    cos = np.einsum("ij,ij->i", sig, gh)
    for x in (0.2, 0.5, 0.8, 0.95):
        p = 1 - math.sqrt(1 - x * x)
        assert abs(np.mean(cos <= x) - p) < 4 * math.sqrt(p * (1 - p) / m)
    assert abs(np.mean(cos ** 2) - 2 / 3) < 4 * math.sqrt(0.09 / m)
    side = gh[:, 0] * sig[:, 1] - gh[:, 1] * sig[:, 0]
    assert abs(np.mean(side > 0) - 0.5) < 4 * math.sqrt(0.25 / m)


@pytest.mark.parametrize("a2,a3", [(0.0, 0.0), (0.04, -0.02)])
def test_disk_sonine_estimators_recover_the_coefficients_of_a_known_distribution(a2, a3):
    """f ∝ e^{−x}[1 + a2 L2^{(0)}(x) + a3 L3^{(0)}(x)] (d = 2: weight x^{d/2−1} = 1), by mpmath."""
    def moment(n, scale):
        f = lambda x: mp.e ** (-x) * (1 + a2 * mp.laguerre(2, 0, x) + a3 * mp.laguerre(3, 0, x)) * (scale * x) ** n
        return mp.quad(f, [0, mp.inf])

    m2, m4, m6 = (float(moment(n, 0.61)) for n in (1, 2, 3))
    assert sonine_a2(m2, m4, 2) == pytest.approx(a2, abs=1e-12)
    assert sonine_a3(m2, m4, m6, 2) == pytest.approx(a3, abs=1e-12)


# ----------------------------------------------------------------------------- elastic rates
def test_disk_elastic_collision_rate_is_the_hand_formula():
    """Collisions per disk per unit time in an elastic Maxwellian gas, derived by hand:
    ν = n ∫dv' f_M(v') |g| ∫dσ̂ Θ(σ̂·ĝ)(σ̂·ĝ) σ = n σ · 2 · ⟨|g|⟩ (∫cos θ dθ over (−π/2, π/2) = 2,
    the diameter swept), and g = v − v' is a 2-D Gaussian of variance 2T/m per component, so |g|
    is Rayleigh with mean √(2T/m)·√(π/2) = √(πT/m): ν = 2nσ√(πT/m).  In units ν0 = nσv0,
    v0 = √(2T/m): ν/ν0 = 2√(π/2) = √(2π) (spheres: 2√(2π)).  Counting: τ_total per replica,
    n_gg gas–gas collisions, each involving two particles."""
    cfg = dsmc.Settings(alpha=1.0, mu=1.0, omega=1.0, gas=8000, impurities=50, replicas=1, relax=5,
                        measure=60, dim=2).resolved()
    rep = run_replica({**cfg, "init_gamma": 1.0}, np.random.SeedSequence(4))
    rate = 2 * rep["n_gg"] / cfg["n_gas"] / rep["tau_total"]
    # Poisson count error, and the fluctuation of ⟨|g|⟩ in a gas of 8000 (relative ≲ 1/√N2 per
    # sweep, averaged over hundreds of sweeps): 4σ with σ = 1/√n_gg, plus 0.1 %
    assert abs(rate / math.sqrt(2 * math.pi) - 1) < 4 / math.sqrt(rep["n_gg"]) + 1e-3
    assert rep["majorant_violations"] == 0


@pytest.mark.long_run
def test_disk_elastic_self_diffusion(tmp_path, report):
    """μ = ω = α = 1: D* against the converged elastic Boltzmann–Lorentz value for disks,
    DISK_SELF_DIFFUSION · 1/(2√(2π)); 0.003 allows for its last digit and the estimators' bias."""
    r = dsmc.run(1, 1, 1, dim=2, gas=8000, impurities=24_000, replicas=4, measure=80, seed=11,
                 init_gamma=1.0, dir=tmp_path)
    d1 = 1 / (2 * math.sqrt(2 * math.pi))
    assert d_star_1_disks(1.0) == pytest.approx(d1, rel=1e-14)
    assert r.D_reason is None
    for D, De in ((r.D_star, r.D_star_err), (r.D_star_gk, r.D_star_gk_err)):
        assert abs(D / d1 - DISK_SELF_DIFFUSION) < 4 * De / d1 + 0.003
    # and clearly above the first Sonine approximation
    assert r.D_star_gk / d1 - 1 > 4 * r.D_star_gk_err / d1
    assert abs(r.gamma - 1) < 4 * r.gamma_err + 1e-3
    report["disks, elastic D*/D*[1] (GK)"] = f"{r.D_star_gk / d1:.4f} ± {r.D_star_gk_err / d1:.4f} (converged {DISK_SELF_DIFFUSION})"


@pytest.mark.long_run
def test_disk_lorentz_limit(tmp_path, report):
    """μ → 0 (a light disk among heavy ones: fixed scatterers, speed conserved at each collision):
    D = (1/2)⟨v²/ν_tr(v)⟩ with the transport rate ν_tr(v) = nσv ∫cos θ · 2cos²θ dθ = (8/3)nσv, so
    D_exact = 3⟨v⟩/(16nσ); the first Sonine D[1] = ⟨v_x²⟩²/⟨v_x L v_x⟩ = 3⟨v²⟩²/(16nσ⟨v³⟩); with
    the 2-D Maxwell (Rayleigh) moments ⟨v⟩⟨v³⟩/⟨v²⟩² = 3π/8.  At μ = 10⁻⁴ the finite mass shifts
    it by O(μ); 0.005 covers that and the estimator's bias."""
    mu = 1e-4
    r = dsmc.run(1, mu, 1, dim=2, gas=2000, impurities=4000, replicas=4, relax=5, measure=25,
                 init_gamma=1.0, seed=9, dir=tmp_path)
    ratio, err = r.D_star_gk / d_star_1_disks(mu), r.D_star_gk_err / d_star_1_disks(mu)
    assert abs(ratio - 3 * math.pi / 8) < 4 * err + 0.005
    report["disks, Lorentz limit D/D[1] at mu = 1e-4 (GK)"] = f"{ratio:.4f} ± {err:.4f} (3π/8 = {3 * math.pi / 8:.4f})"


# ----------------------------------------------------------------------------- the HCS of disks
@pytest.mark.parametrize("alpha", [0.5, 0.7, 0.9])
def test_disk_hcs_cooling_rate_and_a2_against_van_noije_ernst(alpha, tmp_path, report):
    """ζ* and a2 of the gas of disks against van Noije–Ernst at d = 2 (their first Sonine
    a2(d), ζ* with the (1 + 3a2/16) factor).  Allowances for the Sonine truncation: 0.5 % on
    ζ* (the a2 factor itself is < 0.2 % here); on a2, 0.006 for α ≥ 0.7 and 0.015 at α = 0.5,
    where the first Sonine a2 of disks overshoots: 0.0829 against 0.0716 ± 0.0005 in the
    long runs of docs/data/validation_2d (in 3-D the same gap is 0.005)."""
    r = dsmc.run(alpha, 1, 1, dim=2, gas=16_000, impurities=64, replicas=2, relax=40, measure=90, seed=3,
                 dir=tmp_path)
    a2, z = zeta_star_vne(alpha)
    report[f"disks alpha={alpha}: zeta*/vNE, a2 - vNE"] = (f"{r.zeta_star / z:.4f} ± {r.zeta_star_err / z:.4f}, "
                                                           f"{r.a2_gas - a2:+.4f} ± {r.a2_gas_err:.4f}")
    assert abs(r.zeta_star / z - 1) < 0.005 + 4 * r.zeta_star_err / z
    assert abs(r.a2_gas - a2) < (0.006 if alpha >= 0.7 else 0.015) + 4 * r.a2_gas_err


def test_disk_equipartition_for_a_mechanically_equivalent_impurity(tmp_path):
    r = dsmc.run(0.6, 1, 1, dim=2, gas=6000, impurities=8000, replicas=4, measure=50, seed=5, dir=tmp_path)
    assert abs(r.gamma - 1) < 4 * r.gamma_err + 2e-3
    assert abs(r.a2_imp - r.a2_gas) < 4 * math.hypot(r.a2_imp_err, r.a2_gas_err) + 2e-3


# ----------------------------------------------------------------------------- engines, hash, CLI
@needs_numba
def test_disk_numba_and_numpy_give_the_same_replica_for_the_same_seed():
    cfg = dsmc.Settings(alpha=0.8, mu=2.0, omega=0.5, gas=3000, impurities=1500, replicas=1, relax=10,
                        measure=30, dim=2).resolved()
    a = run_replica({**cfg, "engine": "numpy"}, np.random.SeedSequence(3))
    b = run_replica({**cfg, "engine": "numba"}, np.random.SeedSequence(3))
    for k in ("n_gg", "n_ig", "n_candidates", "majorant_violations", "relax_sweeps"):
        assert a[k] == b[k], k
    for k, x in a.items():
        if isinstance(x, np.ndarray) and x.dtype.kind == "f" and x.size:
            scale = np.max(np.abs(x))
            assert np.max(np.abs(x - b[k])) <= 1e-11 * (scale or 1.0), k


def test_dim_enters_the_settings_hash_only_when_it_is_2():
    s3 = dsmc.Settings(alpha=0.9, mu=2.0, omega=1.0)
    s2 = dsmc.Settings(alpha=0.9, mu=2.0, omega=1.0, dim=2)
    assert s2.key() != s3.key()
    # the 3-D hash is the one computed before dim existed: the same recipe without the field
    d = dataclasses.asdict(s3)
    for k in ("replicas", "lag", "dim"):
        d.pop(k)
    d["engine_version"] = dsmc.runner.ENGINE_VERSION
    old = hashlib.sha256(json.dumps(d, sort_keys=True, default=repr).encode()).hexdigest()[:16]
    assert s3.key() == old
    assert s2.resolved()["dim"] == 2 and s3.resolved()["dim"] == 3


@pytest.mark.parametrize("kw,name", [({"dim": 4}, "dim"), ({"dim": 1}, "dim"), ({"dim": True}, "dim"), ({"dim": 2.0}, "dim"),
                                     ({"dim": 2, "phi": 0.1}, "phi")])
def test_bad_dim_raises_value_error_naming_the_argument(kw, name, tmp_path):
    with pytest.raises(ValueError, match=rf"\b{name}\b"):
        dsmc.run(0.9, 1.0, 1.0, gas=100, impurities=50, replicas=1, dir=tmp_path, **kw)


def test_theory_for_disks_is_never_the_3d_number():
    """Beside a 2-D run: the runtime's dim=2 numbers when it has them, else None with a note."""
    import tracerdiff as td
    th = dsmc.theory_values(0.8, 1.0, 1.0, dim=2)
    th3 = dsmc.theory_values(0.8, 1.0, 1.0)
    try:
        td.zeta_star(0.8, dim=2)
    except TypeError:
        assert all(th[k] is None for k in ("gamma", "D_star", "zeta_star", "a2_gas"))
        assert "dim=2" in th["notes"][0]
        assert math.isnan(dsmc.d_ratio_from_dstar(1.0, 1.0, 1.0, dim=2))
    else:
        assert th["zeta_star"] == pytest.approx(zeta_star_vne(0.8)[1], rel=1e-10)
    assert th3["zeta_star"] != th["zeta_star"]


def test_cli_runs_disks(tmp_path):
    out = tmp_path / "r.json"
    p = subprocess.run([sys.executable, "-m", "dsmc", "--dim", "2", "--alpha", "0.8", "--mu", "1", "--omega", "1",
                        "--gas", "1500", "--impurities", "800", "--replicas", "2", "--relax", "10",
                        "--measure", "30", "--workers", "1", "--quiet", "--dir", str(tmp_path), "--json", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    assert "hard disks" in p.stdout
    d = json.loads(out.read_text())
    assert d["dim"] == 2 and abs(d["gamma"] - 1) < 0.02
    p = subprocess.run([sys.executable, "-m", "dsmc", "--dim", "5", "--alpha", "0.8", "--mu", "1", "--omega", "1"],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 2 and "dim" in p.stderr


def test_the_2d_validation_set_covers_what_is_asked():
    normal = [p for p in validation.POINTS_2D if p.kind == "normal"]
    assert len(normal) >= 10 and all(p.dim == 2 for p in validation.POINTS_2D)
    assert {m for m in (p.mu for p in normal) if m < 1} and 1.0 in {p.mu for p in normal}
    assert {m for m in (p.mu for p in normal) if m > 1}
    assert min(p.alpha for p in normal) == 0.5 and max(p.alpha for p in normal) == 0.9
    assert {0.5, 1.0, 2.0} <= {p.omega for p in normal}
    assert any(p.kind == "transition" for p in validation.POINTS_2D)
    assert len({p.seed for p in validation.POINTS_2D}) == len(validation.POINTS_2D)
    assert all(p.run_kwargs()["dim"] == 2 for p in validation.POINTS_2D)
    assert validation.main(["--dim", "2", "--plan"]) == 0

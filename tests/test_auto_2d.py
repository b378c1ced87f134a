"""order="auto" for hard disks (dim=2): the ladder D[1] → D[2] → D[N] → exact with the disks'
error model (api/models.py ERROR_MODELS[2]).

Expected values from independent sources: the elastic disk limits derived by hand (D*[1] =
1/(2√(2π)) self-diffusion and its converged Sonine value 1.0271 D*[1] from the quadrature of
benchmarks/disk_sonine_quadrature.py; the Lorentz-gas ratio D/D[1] → 3π/8), and the 2-D exact
solver (tail-resolving grid, no Sonine truncation: another method than the Sonine rungs).
"""
import numpy as np
import pytest

import tracerdiff as td
from tracerdiff.api import models
from tracerdiff.solvers import phase
from tracerdiff.solvers.maxwellian import mu_c_estimate

D1_SELF = 1.0 / (2.0 * np.sqrt(2.0 * np.pi))


def _auto(alpha, mu, omega, rtol):
    return td.diffusion(alpha, mu, omega, order="auto", rtol=rtol, dim=2, full_output=True)


def test_elastic_self_diffusion_of_disks():
    """α = 1, μ = ω = 1: D* = 1.0271 × 1/(2√(2π)) (4 digits: ±5e-5 relative); auto's error
    covers the actual one, and at rtol 1e-3 it takes a Sonine rung (the first-Sonine state is
    exact there), not the solver."""
    for rtol in (1e-2, 1e-3):
        r = _auto(1.0, 1.0, 1.0, rtol)
        assert r.status == td.OK and r.method in ("D[1]", "D[2]", "D[N]")
        assert float(r.error) <= rtol
        assert abs(float(r.value) / (1.0271 * D1_SELF) - 1) <= float(r.error) + 5e-5


def test_lorentz_gas_limit():
    """α = 1, μ = 10⁻³: D/D[1] = 3π/8 up to the correction linear in μ (≤ 5e-4 relative there,
    tests/test_exact_2d.py), D[1] the closed form D0_1 at α = 1."""
    r = _auto(1.0, 1e-3, 1.0, 1e-2)
    assert r.status == td.OK and np.isfinite(r.value)
    ratio = float(r.value) / float(td.D0_1(1e-3, 1.0, dim=2))
    assert abs(ratio / (3 * np.pi / 8) - 1) <= float(r.error) + 5e-4


@pytest.mark.parametrize("alpha, mu, omega, rtol, rung", [
    (0.99, 1.0, 1.0, 1e-2, "D[2]"),
    (0.95, 3.0, 2.0, 1e-2, "D[2]"),
    (0.999, 0.3, 0.5, 1e-3, "D[N]"),
    (0.998, 2.0, 1.0, 1e-3, "D[N]"),
    (0.8, 1.0, 1.0, 1e-3, "exact"),
])
def test_auto_against_the_exact_solver(alpha, mu, omega, rtol, rung):
    """Inelastic disks: auto's value within its `.error` of the 2-D exact solver (the exact
    value's own error ≤ 1e-6 is far below rtol)."""
    r = _auto(alpha, mu, omega, rtol)
    ex = td.diffusion(alpha, mu, omega, order="exact", dim=2)
    assert r.status == td.OK and float(r.error) <= rtol
    assert r.method == rung
    assert abs(float(r.value) / float(ex) - 1) <= float(r.error)
    assert r.reference.points.dim == 2


def test_auto_beyond_the_disks_mu_c_is_the_solver():
    """Above the disks' located μ_c (phase.ordered_phase for dim=2, its table 1.1–1.7 × above the
    Maxwellian estimate in μ_c + 1) no Sonine rung is used: the exact solver answers, or NaN with
    its status."""
    a = np.array([0.5])
    mu_c = float(phase.mu_c_table(a, phase.table_coordinates(a, a, np.array([1.0]), np.array([0.0]), dim=2), dim=2)[0])
    assert mu_c > 1.2 * float(mu_c_estimate(0.5, 0.5, 1.0, 0.0, dim=2))
    r = _auto(0.5, 1.5 * mu_c, 1.0, 1e-2)
    assert r.method == "exact"
    assert np.isfinite(r.value) == (int(r.status) in td.KEEPS_VALUE)


def test_dim2_error_model_is_its_own():
    """The disks' constants are measured (benchmarks/auto2d_calibrate.py), not the spheres'."""
    assert models.ERROR_MODELS[2] != models.ERROR_MODELS[3]
    assert models.flag_threshold(1, 2) == models.ERROR_MODELS[2].flag_d1
    assert models.flag_threshold(2, 3) == models.FLAG_DN


def test_default_check_flags_the_light_disk_d1():
    """Elastic light disks: D[1] is 15 % below the exact value (3π/8 = 1.178); the default check
    makes it SONINE_INACCURATE, check_accuracy=False returns it."""
    r = td.diffusion(1.0, 1e-3, 1.0, order=1, dim=2, full_output=True)
    assert r.status == td.SONINE_INACCURATE and np.isnan(r.value)
    assert np.isfinite(td.diffusion(1.0, 1e-3, 1.0, order=1, dim=2, check_accuracy=False))


def test_auto_keywords_in_2d():
    """auto chooses its reference state itself, as in 3-D: hcs_order with it is a ValueError (what
    stays 3-D only, D on an improved reference state, is test_dim2.test_not_available_in_2d_names_dim)."""
    with pytest.raises(ValueError, match="hcs_order"):
        td.diffusion(0.8, 1.0, 1.0, dim=2, order="auto", hcs_order=1)

"""The exact reference state's γ with its estimated error (hcs_order="exact", and the exact points
of hcs_order="auto"): `grid.hcs_checked`, the two-grid estimate of `diffusion_point` for γ alone.

References: the regular rational-map grid at n = 141 (another, much finer discretization, itself
checked converged against n = 109 in each test), or for heavy impurities the finest heavy grid."""
import numpy as np
import pytest

import tracerdiff as td
from tracerdiff import ABOVE_RTOL, OK
from tracerdiff.solvers import exact
from tracerdiff.solvers import grid as G
from tracerdiff.validate import collision_scale


def _converged_gamma(alpha, mu, omega):
    """γ on the n = 141 regular grid, where it agrees with n = 109 to 1e-8 (else the test is void)."""
    coef, z = exact.background(alpha, 0.0)
    s = float(collision_scale(omega, 0.0, 3))
    fine = G.hcs_grid(alpha, mu, s, coef, z, 141, 84, 24, G.DEFAULT_GRID["scale"], G.CUT)
    other = G.hcs_grid(alpha, mu, s, coef, z, 109, 64, 24, G.DEFAULT_GRID["scale"], G.CUT)
    assert fine.status == OK and other.status == OK
    assert abs(fine.gamma / other.gamma - 1) < 1e-8, "the reference grid is not converged"
    return fine.gamma


@pytest.mark.parametrize("rtol", [1e-3, 1e-6])
@pytest.mark.parametrize("point", [(0.9, 0.01, 0.3), (0.8, 8.0, 1.5), (0.7, 0.125, 0.5), (0.5, 30.0, 1.0)])
def test_exact_gamma_error_covers_the_converged_answer(point, rtol):
    """Light, moderate and ordered-phase impurities (the last beyond μ_c on ORDERED_GRID): a finite
    estimate within rtol that covers the actual difference from the converged γ."""
    ref = _converged_gamma(*point)
    r = td.temperature_ratio(*point, hcs_order="exact", hcs_rtol=rtol, full_output=True)
    assert r.status == OK and np.isfinite(r.error) and 0 < r.error <= rtol, (r.status, r.error)
    assert abs(r.value / ref - 1) <= r.error, (abs(r.value / ref - 1), r.error)


def test_exact_gamma_error_of_a_heavy_intruder():
    """Below GRID_SKIP_A the heavy path's estimate (the agreeing heavy grids' difference, or the
    method alone's): against the finest heavy grid, and against the regular n = 141 grid."""
    alpha, mu, omega = 0.7259, 192.0, 12.5
    coef, z = exact.background(alpha, 0.0)
    s = float(collision_scale(omega, 0.0, 3))
    n, m, q = G.HEAVY_GRIDS[-1]
    heavy = G.heavy_hcs(alpha, mu, s, coef, z, n, m, q)
    regular = G.hcs_grid(alpha, mu, s, coef, z, 141, 84, 24, G.DEFAULT_GRID["scale"], G.CUT)
    assert heavy.status == OK and regular.status == OK
    r = td.temperature_ratio(alpha, mu, omega, hcs_order="exact", hcs_rtol=1e-6, full_output=True)
    assert r.status == OK and 0 < r.error <= 1e-6
    for ref in (heavy.gamma, regular.gamma):
        assert abs(r.value / ref - 1) <= r.error, (abs(r.value / ref - 1), r.error)


def test_exact_gamma_above_rtol_keeps_value_and_estimate():
    """A tolerance below what the grids and the background's ζ* give: ABOVE_RTOL with the value
    and its (larger) estimate, the value the same as at a tolerance it meets."""
    point = (0.9, 1.0, 1.0)
    loose = td.temperature_ratio(*point, hcs_order="exact", hcs_rtol=1e-4, full_output=True)
    tight = td.temperature_ratio(*point, hcs_order="exact", hcs_rtol=1e-13, full_output=True)
    assert loose.status == OK
    assert tight.status == ABOVE_RTOL and np.isfinite(tight.value) and tight.error > 1e-13
    assert abs(tight.value / loose.value - 1) <= loose.error + tight.error


def test_auto_reference_state_carries_the_exact_error():
    """hcs_order="auto": its exact points (order 0) carry the exact state's estimate at hcs_rtol;
    its Sonine points none (NaN: the Sonine series' own criterion is the change between orders)."""
    al, mu, om = np.array([0.9, 0.5]), np.array([2.0, 8.0]), np.array([1.0, 1.0])
    r = td.temperature_ratio(al, mu, om, hcs_order="auto", hcs_rtol=1e-4, full_output=True)
    ex = td.temperature_ratio(al, mu, om, hcs_order="exact", hcs_rtol=1e-4, full_output=True)
    assert r.order[0] >= 3 and np.isnan(r.error[0])
    assert r.order[1] == 0 and r.error[1] == ex.error[1] and 0 < r.error[1] <= 1e-4


def test_hcs_rtol_refused_for_a_sonine_order():
    """hcs_rtol has a meaning for "auto" and "exact" only: a fixed Sonine order refuses it by name."""
    with pytest.raises(ValueError, match="hcs_rtol"):
        td.temperature_ratio(0.9, 1.0, 1.0, hcs_order=3, hcs_rtol=1e-4)

"""order="auto" (the cheapest of D[1], D[2], D[N], exact whose estimated error
meets rtol) against the exact solver, and ORDERED_PHASE of the HCS quantities beyond the
Santos–Dufty point.

The reference is the tail-resolving solver (tracerdiff/exact.py, an independent method from the
Sonine series) on a fixed fine grid (n = 80 nodes, no refinement: 1e-9 … 1e-13 from n = 56 in the
refinement table of benchmarks/bench_exact.py), computed here; at the elastic point the
Chapman–Cowling value of self-diffusion.
"""
import math

import numpy as np
import pytest

import tracerdiff as td
from tracerdiff.solvers import exact as E

FINE = dict(n=80, m=48, q=32, refine=0)
# the ladder behind the exact table (tests/test_exact_table.py tests that rung)
pytestmark = pytest.mark.usefixtures("no_exact_table")


def _exact(alpha, mu, omega):
    return E.diffusion(alpha, mu, omega, **FINE)


def test_auto_finite_where_the_sonine_order_is_nan():
    """The issue's example μ = ω = 1, α = 0.5, rtol = 1e-3: the converged-Sonine order says
    SERIES_DIVERGING (NaN; the even and odd orders tend to two limits 0.2 % apart); auto returns
    a finite D whose actual error against the exact solver is within its estimate ≤ rtol."""
    old = td.diffusion(0.5, 1.0, 1.0, order="sonine", rtol=1e-3, full_output=True)
    assert np.isnan(old.value) and old.status == td.SERIES_DIVERGING
    r = td.diffusion(0.5, 1.0, 1.0, order="auto", rtol=1e-3, full_output=True)
    assert r.status == td.OK and np.isfinite(r.value)
    assert r.method in ("D[1]", "D[2]", "D[N]", "exact")
    assert abs(r.value / _exact(0.5, 1.0, 1.0) - 1) <= r.error <= 1e-3


@pytest.mark.parametrize("rtol", [1e-2, 1e-4])
def test_auto_error_covers_the_actual_error(rtol):
    """Light, equal, heavy, strongly inelastic, near and beyond μ_c (α = 0.7: μ_c ≈ 11):
    |auto/exact − 1| ≤ .error ≤ rtol at every point, and the Sonine models where they apply."""
    al = np.array([1.0, 0.9, 0.5, 0.9, 0.7, 0.7, 0.3, 0.95])
    mu = np.array([0.125, 1.0, 0.125, 4.0, 8.0, 15.0, 1.0, 0.01])
    om = np.array([0.5, 1.0, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0])
    r = td.diffusion(al, mu, om, order="auto", rtol=rtol, full_output=True)
    ref = _exact(al, mu, om)
    assert np.all(np.isfinite(r.value)) and np.all(np.isin(r.status, (td.OK, td.SLOW_RELAXATION)))
    assert np.all(np.abs(r.value / ref - 1) <= r.error), (r.method, np.abs(r.value / ref - 1), r.error)
    assert np.all(r.error <= rtol)
    assert r.method[5] == "exact" and r.order[5] == 0          # beyond μ_c: no Sonine model
    if rtol >= 1e-2:                                           # the cheap models do get picked
        assert set(r.method) & {"D[1]", "D[2]", "D[N]"}


def test_auto_elastic_self_diffusion_is_chapman_cowling():
    """Elastic self-diffusion D/D0[1] = 1.018954 (Chapman & Cowling's converged value, to
    6 decimals): within auto's estimate (+ the quote's rounding) at rtol 1e-6, and
    the cheap first model at rtol 5e-2 (D[1] = D0[1]: its error 1.9 % is estimated as ≥ that)."""
    cc = 1.018954
    r = td.diffusion_ratio(1.0, 1.0, 1.0, order="auto", rtol=1e-6, full_output=True)
    assert abs(r.value / cc - 1) <= r.error + 5e-7 / cc and r.error <= 1e-6
    loose = td.diffusion_ratio(1.0, 1.0, 1.0, order="auto", rtol=5e-2, full_output=True)
    assert loose.method == "D[1]" and loose.value == pytest.approx(1.0, rel=1e-12)
    assert abs(loose.value / cc - 1) <= loose.error <= 5e-2


def test_auto_ratio_elastic_reference():
    """diffusion_ratio(..., reference="elastic", order="auto"): D(α)/D(1) against the ratio of two
    exact solves, within the sum of the two estimated errors (the full output's .error)."""
    r = td.diffusion_ratio(0.6, 0.125, 0.5, order="auto", reference="elastic", rtol=1e-3, full_output=True)
    want = _exact(0.6, 0.125, 0.5) / _exact(1.0, 0.125, 0.5)
    assert abs(r.value / want - 1) <= r.error <= 2e-3


def test_auto_rejects_what_it_chooses_itself():
    for kw in (dict(hcs_order=2), dict(hcs_order=1), dict(sonine_corrections=False), dict(equipartition=True)):
        with pytest.raises(ValueError, match="order='auto'"):
            td.diffusion(0.9, 1.0, 1.0, order="auto", **kw)
    with pytest.raises(ValueError, match="rtol"):
        td.diffusion(0.9, 1.0, 1.0, order="auto", rtol=-1.0)


def test_hcs_quantities_beyond_santos_dufty_point():
    """α = 0.9, ω = 1, μ = 35 (beyond μ_c ≈ 30): γ and c1 of every Sonine hcs_order are NaN with a
    failure status (ORDERED_PHASE where the Sonine HCS itself had one), the reason pointing to
    hcs_order="exact"; the exact γ is finite and above μ (γ/μ > 1 in the ordered phase), and
    hcs_order="auto" falls back to it there (never NaN where the exact solver answers)."""
    for M in (1, 2, 3, 4, 5):
        r = td.temperature_ratio(0.9, 35.0, 1.0, hcs_order=M, full_output=True)
        assert np.isnan(r.value) and np.isnan(r.gamma) and np.isnan(r.c1) and r.status != td.OK, M
        assert np.all(np.isnan(r.reference.impurity_sonine[2:])), M
        assert np.isnan(td.c1(0.9, 35.0, 1.0, hcs_order=M)), M
    r = td.temperature_ratio(0.9, 35.0, 1.0, full_output=True)
    assert r.status == td.ORDERED_PHASE and "hcs_order='exact'" in str(r.reasons) and "mu_c" in str(r.reasons)
    g = td.temperature_ratio(0.9, 35.0, 1.0, hcs_order="exact")
    assert np.isfinite(g) and g / 35.0 > 1
    r = td.temperature_ratio(0.9, 35.0, 1.0, hcs_order="auto", full_output=True)
    assert r.status == td.OK and r.method == "exact" and r.order == 0 and r.value == g
    # the opt-out gives the truncated expansion's number back (the paper's first-Sonine curve)
    keep = td.temperature_ratio(0.9, 35.0, 1.0, full_output=True, check_ordered=False)
    assert keep.status == td.OK and np.isfinite(keep.value)
    with pytest.raises(TypeError, match="check_ordered"):
        td.temperature_ratio(0.9, 35.0, 1.0, check_ordered="no")


def test_hcs_quantities_below_the_point_unchanged():
    """Below μ_c (μ = 4, 20 at α = 0.9; μ_c ≈ 30), including points above the Maxwellian estimate
    (27) where one exact solve decides: bit for bit the values without the check, status OK."""
    mu = np.array([4.0, 20.0, 28.0])
    r = td.temperature_ratio(0.9, mu, 1.0, full_output=True)
    keep = td.temperature_ratio(0.9, mu, 1.0, full_output=True, check_ordered=False)
    assert np.all(r.status == td.OK)
    assert np.array_equal(r.value, keep.value) and np.array_equal(r.c1, keep.c1)
    # the first-Sonine γ obeys its cooling condition there: ζ1 = ζ2 of (c11) (closed form of c1 aside)
    assert np.all(np.isfinite(r.value)) and np.all(r.value > 1)
    assert math.isfinite(td.c1(0.9, 4.0, 1.0))


def test_nu_star_beyond_santos_dufty_point():
    """ν_a* … ν_d* are moments of the first-Sonine HCS around a Maxwellian at rest: beyond μ_c
    (α = 0.9, ω = 1, μ = 60; μ_c ≈ 30.2, where the exact Φ1 has Φ1''(0) > 0) NaN with ORDERED_PHASE
    and its reason, as γ and c1 are; the opt-out returns the truncated expansion's numbers."""
    assert E.solve_hcs(0.9, 60.0, 1.0).curvature0() > 0          # the exact solver: ordered
    r = td.nu_star(0.9, 60.0, 1.0, full_output=True)
    for k in ("nu_a", "nu_b", "nu_c", "nu_d"):
        assert np.isnan(r.value[k]), k
    assert r.status == td.ORDERED_PHASE and r.reasons == td.REASONS[td.ORDERED_PHASE]
    assert np.isnan(td.nu_star(0.9, 60.0, 1.0)["nu_a"])
    keep = td.nu_star(0.9, 60.0, 1.0, check_ordered=False)
    assert all(np.isfinite(keep[k]) for k in ("nu_a", "nu_b", "nu_c", "nu_d"))
    with pytest.raises(TypeError, match="check_ordered"):
        td.nu_star(0.9, 60.0, 1.0, check_ordered=1)


def test_nu_star_below_the_point_unchanged():
    """Well below μ_c (μ = 2) and between the Maxwellian estimate (27) and μ_c ≈ 30.2 (μ = 28,
    decided by one exact solve: Φ1''(0) < 0): status OK, bit for bit the unchecked values, in one
    vectorized call with a point beyond (μ = 60) that alone is NaN."""
    assert E.solve_hcs(0.9, 28.0, 1.0).curvature0() < 0
    mu = np.array([2.0, 28.0, 60.0])
    r = td.nu_star(0.9, mu, 1.0, full_output=True)
    keep = td.nu_star(0.9, mu, 1.0, check_ordered=False)
    assert r.status.tolist() == [td.OK, td.OK, td.ORDERED_PHASE]
    for k in ("nu_a", "nu_b", "nu_c", "nu_d"):
        assert np.array_equal(r.value[k][:2], keep[k][:2]) and np.all(np.isfinite(r.value[k][:2])), k
        assert np.isnan(r.value[k][2]), k


def test_auto_improved_reference_rung():
    """Moderately heavy impurities at α = 0.8, 0.9, rtol 1e-3: no first-Sonine rung meets it (their
    reference state's error is estimated above 1e-3), D[N] on the order-M Sonine HCS does (M = 4,
    5; the cheapest M whose estimate meets rtol): picked before the exact solver, and its error
    covers the actual one against the fine-grid exact solver."""
    al, mu, om = np.array([0.8, 0.9, 0.8]), np.array([2.0, 5.0, 4.0]), np.array([1.0, 1.0, 2.0])
    r = td.diffusion(al, mu, om, order="auto", rtol=1e-3, full_output=True)
    assert all(m.startswith("D[N] hcs_order=") for m in r.method), r.method
    M = np.array([int(m.rsplit("=", 1)[1]) for m in r.method])
    assert np.all(M >= 4) and np.array_equal(r.diagnostics["hcs_order"], M)
    assert np.array_equal(r.reference.order, M) and np.all(r.order >= 2)
    ref = _exact(al, mu, om)
    assert np.all(r.status == td.OK)
    assert np.all(np.abs(r.value / ref - 1) <= r.error) and np.all(r.error <= 1e-3), (np.abs(r.value / ref - 1), r.error)
    # the improved reference state is what makes the difference: the first-Sonine D[N] is ~1e-3 off
    first = td.diffusion(al, mu, om, order="sonine", rtol=1e-4)
    assert np.all(np.abs(r.value / ref - 1) < 0.5 * np.abs(first / ref - 1)), (r.value / ref - 1, first / ref - 1)


def test_hcs_auto_cheapest_state_then_exact():
    """hcs_order="auto": the Sonine HCS where its γ series meets hcs_rtol (order ≥ 3), the exact
    reference state where it does not or beyond μ_c — never NaN where the exact HCS answers; the
    exact γ itself is the independent reference (hcs_order="exact")."""
    al, mu, om = np.array([0.9, 0.5, 0.9]), np.array([2.0, 8.0, 35.0]), np.array([1.0, 1.0, 1.0])
    r = td.temperature_ratio(al, mu, om, hcs_order="auto", hcs_rtol=1e-4, full_output=True)
    ex = td.temperature_ratio(al, mu, om, hcs_order="exact")
    assert np.all(r.status == td.OK) and np.all(np.isfinite(r.value))
    assert r.order[0] >= 3 and abs(r.value[0] / ex[0] - 1) < 1e-3
    assert np.array_equal(r.order[1:], [0, 0]) and np.array_equal(r.value[1:], ex[1:])

"""Every failure is a status or a named error: the inputs at which the runtime used to raise a
raw OverflowError, LinAlgError or FloatingPointError, return NaN with status OK, or a wrong
number with status OK, and what it does now.  (The property-based sweep over the whole input
space is tests/test_input_space.py; these are its findings and the issue's reports, pinned.)

Expected outcomes are the contract (NaN with a non-OK status, or ValueError/TypeError naming
the argument) or independent closed forms (γ = 1 in the elastic limit, Λ_el of (3.23)).
"""
from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

import tracerdiff as td
from tracerdiff.solvers import exact, grid


def _strict(fn, *args, **kw):
    """fn under np.errstate(all="raise") with warnings as errors: what a careful caller sets."""
    with np.errstate(all="raise"), warnings.catch_warnings():
        warnings.simplefilter("error")
        return fn(*args, **kw)


def _no_answer(r):
    assert np.all(np.isnan(r.value)) and np.all(np.asarray(r.status) != td.OK), (r.value, r.status)


# ----------------------------------------------------------------------------- extreme input
@pytest.mark.parametrize("order", [2, 5, "sonine", "auto", "exact"])
def test_a_huge_size_ratio_is_a_status_not_an_overflow(order):
    """ω = 1e300: order="auto" raised OverflowError from chi12 (Python float arithmetic), the
    Sonine orders FloatingPointError under errstate raise; now NaN with a status everywhere."""
    _no_answer(_strict(td.diffusion, 0.9, 2.0, 1e300, order=order, full_output=True))


def test_a_massless_elastic_impurity_is_a_status_not_a_zero_division():
    """α = 1, μ = 1e-16: the mass-ratio parameter a = 2(1 + μ)^{-1} rounds to 2, where the kernel's
    layer bound divided by b = (2 − a)/(2a) = 0 (ZeroDivisionError, found by the Hypothesis sweep);
    the exact solver answers or says why not, and Lambda is NaN or finite without an exception."""
    r = _strict(td.diffusion, 1.0, 1e-16, 0.1, alpha22=0.5, phi=0.4999, order="exact", full_output=True)
    assert np.isfinite(r.value) == (r.status in td.KEEPS_VALUE), (r.value, r.status)
    v = td.Lambda(1.0, 1e-16, 0.1, alpha22=0.5, phi=0.4999, full_output=True)
    assert np.isfinite(v.value) == (v.status == td.OK)


@pytest.mark.parametrize("fn", [td.temperature_ratio, td.c1, td.Lambda, td.diffusion, td.nu_star])
@pytest.mark.parametrize("mu,omega", [(1e-300, 1e-300), (1e300, 1e-30), (1.0, 1e300), (1.7976931348623157e308, 1.0)])
def test_extreme_points_raise_no_floating_point_error(fn, mu, omega):
    r = _strict(fn, 0.9, mu, omega, full_output=True)
    values = r.value.values() if isinstance(r.value, dict) else [r.value]
    for v in values:
        assert np.isfinite(v) == (r.status in td.KEEPS_VALUE), (v, r.status)


def test_the_errstate_of_the_caller_is_left_as_it_was():
    with np.errstate(all="raise"):
        td.diffusion(0.9, 1e300, 1.0)
        assert np.geterr()["over"] == "raise"
    assert np.geterr()["over"] == "warn"


def test_elastic_second_sonine_at_a_huge_mass_ratio():
    """D0[2] = D0[1] (30μ²+16μ+13)/(30μ²+16μ+12) (3.23): at μ = 1e300 the factor is 1 to
    float precision; it was inf/inf = NaN (D0_2 has no status to carry it)."""
    assert _strict(td.D0_2, 1e300, 1.0) == td.D0_1(1e300, 1.0) > 0
    mu = 1e8
    assert td.D0_2(mu, 1.0) == pytest.approx(td.D0_1(mu, 1.0) * (1 + 1 / (30 * mu**2 + 16 * mu + 12)), rel=1e-15)


# ----------------------------------------------------------------------------- composite quantities
@pytest.mark.parametrize("order", ["exact", "auto"])
def test_a_ratio_to_an_unresolved_elastic_reference_is_not_ok(order):
    """The elastic reference of a light impurity (μ = 1e-12) is EXACT_UNRESOLVED: the ratio
    carries that status (on main already), never NaN with OK."""
    r = td.diffusion_ratio(0.9, 1e-12, 1.0, reference="elastic", order=order, rtol=1e-3, full_output=True)
    assert np.isnan(r.value) and r.status == td.EXACT_UNRESOLVED


@pytest.mark.parametrize("reference", ["D0[1]", "elastic"])
def test_a_ratio_is_flagged_where_its_d_is(reference):
    """diffusion_ratio carries diffusion's default SONINE_INACCURATE flag (a ratio is no more
    trusted than its numerator); check_accuracy=False gives the truncated ratio, D/D0[1] with
    D0[1] the closed form D0_1."""
    al, mu, om = np.array([0.5, 0.9, 0.5]), np.array([1.0, 1.0, 8.0]), np.array([1.0, 1.0, 2.0])
    for order in (1, 2):
        d = td.diffusion(al, mu, om, order=order, full_output=True)
        r = td.diffusion_ratio(al, mu, om, order=order, reference=reference, full_output=True)
        flagged = d.status == td.SONINE_INACCURATE
        assert np.array_equal(r.status == td.SONINE_INACCURATE, flagged) and np.all(np.isnan(r.value[flagged]))
    assert (td.diffusion(0.5, 1.0, 1.0, order=1, full_output=True).status == td.SONINE_INACCURATE)
    raw = td.diffusion_ratio(0.5, 1.0, 1.0, order=1, check_accuracy=False)
    assert raw == pytest.approx(td.diffusion(0.5, 1.0, 1.0, order=1, check_accuracy=False) / td.D0_1(1.0, 1.0),
                                rel=1e-14)


def test_the_reference_state_of_an_unresolved_exact_d_keeps_its_temperature():
    """At α = 1 the HCS is elastic, γ = 1 exactly.  The exact D there (μ = 1e-3, default rtol)
    was not resolved to rtol (since: kept with its estimate, or resolved by the third
    refinement); its HCS is.  The reference state said status OK with γ = NaN."""
    r = td.diffusion(1.0, 1e-3, 1.0, order="exact", full_output=True)
    assert r.status in td.KEEPS_VALUE and np.isfinite(r.value) and r.error < 1e-2
    assert r.reference.status == td.OK
    assert float(r.reference.gamma) == pytest.approx(1.0, abs=1e-6)


# ----------------------------------------------------------------------------- shapes
@pytest.mark.parametrize("call,names", [
    (lambda: td.D0_1([1.0, 2.0], [1.0, 2.0, 3.0]), ("mu (2,)", "omega (3,)")),
    (lambda: td.D0_2([1.0, 2.0], [1.0, 2.0, 3.0]), ("mu (2,)", "omega (3,)")),
    (lambda: td.zeta_star([0.9, 0.8], phi=[0.1, 0.2, 0.3]), ("alpha22 (2,)", "phi (3,)")),
    (lambda: td.diffusion([0.9, 0.8], [1.0, 2.0, 3.0], 1.0), ("alpha (2,)", "mu (3,)")),
])
def test_shape_mismatches_name_the_arguments(call, names):
    with pytest.raises(ValueError) as err:
        call()
    msg = str(err.value)
    assert all(n in msg for n in names) and "arg 0" not in msg, msg
    assert "alpha22" not in msg or "alpha22" in names[0], msg      # an argument not given is not named


# ----------------------------------------------------------------------------- the solver module
@pytest.mark.parametrize("call,exc,name", [
    (lambda: exact.diffusion(0.9, 1.0, 1.0, zeta=-1.0), ValueError, "zeta"),       # held on main
    (lambda: exact.background(2.0, 0.0), ValueError, "alpha22"),                   # was used as given
    (lambda: exact.background(float("nan"), 0.0), ValueError, "alpha22"),
    (lambda: exact.background(0.9, 0.7), ValueError, "phi"),
    (lambda: exact.background("x", 0.0), TypeError, "alpha22"),
    (lambda: exact.background(0.9, 0.0, gas=5), TypeError, "gas"),
    (lambda: exact.solve_hcs(0.9, 1.0, 1.0, scale=1e-300), ValueError, "scale"),   # LinAlgError
    (lambda: exact.solve_hcs(0.9, 1.0, 1.0, scale=1e300), ValueError, "scale"),    # OverflowError
    (lambda: exact.solve_hcs(0.9, 1.0, 1.0, cut=1e300), ValueError, "cut"),        # γ < 0 with OK
    (lambda: exact.solve_hcs(0.9, 1.0, 1.0, n=10**6), ValueError, "n"),            # MemoryError
    (lambda: exact.diffusion(0.9, 1.0, 1.0, q=10**9), ValueError, "q"),
    (lambda: exact.diffusion(0.9, 1.0, 1.0, refine=100), ValueError, "refine"),
])
def test_the_solver_module_validates_like_the_public_functions(call, exc, name):
    with pytest.raises(exc, match=rf"^{re.escape(name)}\b"):
        call()


def test_a_degenerate_grid_is_unresolved_not_a_linalg_error():
    """Below the solver module's checks: a singular collocation matrix is EXACT_UNRESOLVED."""
    with np.errstate(all="ignore"):
        h = grid.hcs_point(0.9, 1.0, 1.0, (0.0, 0.0, 0.0, 0.0), 0.3, 40, 24, 12, 1e-300, refine=0)
    assert h.status == td.EXACT_UNRESOLVED and np.isnan(h.gamma)


def test_the_solver_module_at_extreme_points_gives_statuses():
    """No answer at μ = 1e±300, ω = 1e300; the point-impurity limit ω = 1e-300 has one."""
    for mu, omega in ((1e-300, 1.0), (1e300, 1.0), (1.0, 1e300)):
        r = _strict(exact.diffusion, 0.9, mu, omega, full_output=True)
        assert np.isnan(r["dstar"]) and r["status"] != td.OK, (mu, omega, r)
    # ω enters only through σ12/σ2 = (1 + ω)/2: ω = 1e-300 is the point impurity, as ω = 1e-9 to 1e-8
    r = _strict(exact.diffusion, 0.9, 1.0, 1e-300, full_output=True)
    assert r["status"] == td.OK and r["dstar"] == pytest.approx(exact.diffusion(0.9, 1.0, 1e-9), rel=1e-8)

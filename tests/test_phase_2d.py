"""The ordered-phase check for hard disks (dim = 2): the located μ_c table (generated/_phase_table_2d.py)
against fresh root searches and direct exact 2-D solves between its nodes, and the lookup's
decision on either side of its band; the spheres' table file is what the dimension-parametrised
build renders.

Expected values: santos_dufty's root search and the exact 2-D HCS (grid.py, dim = 2) at points that
are not nodes of the table, on the table's grid and on a finer one (another discretisation than
the one the table was built on); the shape of Φ1 itself (its maximum at c = 0 or not).
"""
import math
import re

import numpy as np
import pytest

from derive import phase_table as build
from generated import _phase_table as T3
from generated import _phase_table_2d as T2
from tracerdiff.solvers import exact, phase
from tracerdiff.solvers.maxwellian import mu_c_estimate
from tracerdiff.solvers.santos_dufty import CHECK_GRIDS, curvature, mu_c_root

FINE = (110, 100, 48)         # finer than both grids the table was built on


def _located(alpha, omega):
    a = np.array([alpha])
    E = phase.table_coordinates(a, a, np.array([omega]), np.array([0.0]), dim=2)
    assert phase.in_table(a, a, E, dim=2)[0]
    return float(phase.mu_c_table(a, E, dim=2)[0]), float(phase.band(a, dim=2)[0])


def _r(alpha, omega):
    gas, zeta = exact.background(alpha, 0.0, dim=2)
    return gas, zeta / ((1 + omega) / 2)          # s = χ12 σ12/σ2 of disks at φ = 0


def test_table_2d_states_its_range_and_error():
    assert 0 < T2.ERROR < 1e-3
    assert (T2.ALPHA_LO, T2.ALPHA_HI) == (0.05, 0.97)
    assert np.all(phase.band(np.linspace(T2.ALPHA_LO, T2.ALPHA_HI, 50), dim=2) < 1e-3)
    assert "ERROR" in T2.__doc__ and "disk" in T2.__doc__


@pytest.mark.parametrize("alpha, omega", [(0.137, 0.23), (0.4431, 3.7), (0.861, 0.61), (0.9552, 0.8)])
def test_table_2d_off_node_against_the_root_search(alpha, omega):
    """Between the nodes: the root search on the table's grid within the stated ERROR in ln(μ_c + 1),
    and Φ1''(0) on a finer grid < 0 just below and > 0 just above (± the band)."""
    mc, b = _located(alpha, omega)
    gas, r = _r(alpha, omega)
    root = mu_c_root(alpha, gas, r, CHECK_GRIDS[1], dim=2)
    assert abs(math.log((root + 1) / (mc + 1))) <= T2.ERROR
    assert curvature(alpha, math.exp(math.log(mc + 1) - b) - 1, gas, r, FINE, dim=2) < 0
    assert curvature(alpha, math.exp(math.log(mc + 1) + b) - 1, gas, r, FINE, dim=2) > 0


@pytest.mark.parametrize("alpha, omega", [(0.3, 1.0), (0.7, 0.4)])
def test_located_mu_c_is_where_the_maximum_leaves_zero(alpha, omega):
    """The exact 2-D Φ1 (the public solver, a finer grid, no refinement): its maximum at c = 0 at
    μ + 1 = 0.99 (μ_c + 1), off 0 at 1.01 (μ_c + 1); both above the disks' Maxwellian estimate."""
    mc, _ = _located(alpha, omega)
    assert mc > float(mu_c_estimate(alpha, alpha, omega, 0.0, dim=2))
    lo, hi = (exact.solve_hcs(alpha, f * (mc + 1) - 1, omega, dim=2, n=110, m=100, q=48, refine=0) for f in (0.99, 1.01))
    assert lo.status == 0 and hi.status == 0
    assert lo.peak_speed(20001) == 0.0 and hi.peak_speed(20001) > 0.1
    assert not phase.is_ordered(lo) and phase.is_ordered(hi)


@pytest.mark.parametrize("alpha, omega", [(0.25, 0.5), (0.81, 2.3)])
def test_lookup_decides_as_a_direct_solve_near_the_band(alpha, omega):
    """ordered_phase(dim=2) at ln(μ+1) − ln(μ_c+1) = ±0.5 band (decided by one solve) and ±3 bands
    (decided by the table, no solve) agrees with the sign of Φ1''(0) of a direct solve on a finer grid."""
    mc, b = _located(alpha, omega)
    gas, r = _r(alpha, omega)
    for k in (-3.0, -0.5, 0.5, 3.0):
        mu = math.exp(math.log(mc + 1) + k * b) - 1
        direct = curvature(alpha, mu, gas, r, FINE, dim=2) > 0
        assert direct == (k > 0)
        got = bool(phase.ordered_phase(alpha, mu, omega, alpha, 0.0, dim=2))
        assert got == direct, k


def test_lookup_solves_only_within_the_band(monkeypatch):
    """A scan across μ_c at one (α, ω): only the points within the band cost an exact solve."""
    alpha, omega = 0.6, 1.3
    mc, b = _located(alpha, omega)
    n = []
    orig = phase._in_band
    monkeypatch.setattr(phase, "_in_band", lambda *a: n.append(a) or orig(*a))
    k = np.array([-20.0, -2.0, -0.9, -0.3, 0.3, 0.9, 2.0, 20.0])
    mu = np.exp(math.log(mc + 1) + k * b) - 1
    out = phase.ordered_phase(np.full(k.size, alpha), mu, omega, alpha, 0.0, dim=2)
    assert list(out) == list(k > 0)
    assert len(n) == 4


def test_between_the_estimate_and_mu_c_disks_are_not_ordered():
    """The Maxwellian estimate is 1.1–1.7 × below the located μ_c + 1 of disks: a point between the
    two is not ordered now (it was, by the estimate alone, before the table)."""
    alpha, omega = 0.3, 1.0
    est = float(mu_c_estimate(alpha, alpha, omega, 0.0, dim=2))
    mc, _ = _located(alpha, omega)
    assert (mc + 1) / (est + 1) > 1.3
    mu = math.sqrt((est + 1) * (mc + 1)) - 1
    assert not phase.ordered_phase(alpha, mu, omega, alpha, 0.0, dim=2)
    assert phase.ordered_phase(alpha, 1.1 * (mc + 1), omega, alpha, 0.0, dim=2)


def test_spheres_table_is_what_the_build_renders():
    """d = 3 unchanged: the build's renderer (one code path for both dimensions) writes the committed
    generated/_phase_table.py byte for byte from the numbers it holds."""
    text = build.OUT.read_text(encoding="utf-8")
    num = lambda pat: float(re.search(pat, text).group(1))
    t = dict(coef=np.array(T3.MU_C), a_nodes=np.array(T3.ALPHA_NODES[::-1]), row_err=np.array(T3.GRID_ERROR[::-1]),
             gcoef=np.array(T3.GAS_G), grid_err=num(r"nodes up to ([0-9.]+e[+-][0-9]+)"),
             off_err=num(r"off-node points ([0-9.]+e[+-][0-9]+)"), g_err=num(r"error of g\n([0-9.]+e[+-][0-9]+)"),
             error=T3.ERROR, lnr_min=T3.LNR_MIN, lnr_max=num(r"T ranges over \[[0-9.-]+, ([0-9.-]+)\]"),
             wall=num(r"Built in ([0-9]+) s"))
    assert build.render(t, build.TABLES[3]) == text
    assert build.TABLES[3].out.name == "_phase_table.py" and build.TABLES[2].out.name == "_phase_table_2d.py"


def test_off_table_disks_scan_and_single_points():
    """α22 ≠ α12 (outside the table): a scan in μ (one root search) and single points (one exact
    2-D solve each) agree with the shape of the exact Φ1 at 0.98 and 1.02 × (μ_c + 1)."""
    a12, a22, omega = 0.5, 0.7, 1.0
    mc = phase.mu_c_point(a12, a22, omega, 0.0, dim=2)
    assert math.isfinite(mc) and mc > float(mu_c_estimate(a12, a22, omega, 0.0, dim=2))
    lo, hi = (0.98 * (mc + 1) - 1, 1.02 * (mc + 1) - 1)
    h_lo, h_hi = (exact.solve_hcs(a12, m, omega, alpha22=a22, dim=2, n=110, m=100, q=48, refine=0) for m in (lo, hi))
    assert h_lo.peak_speed(20001) == 0.0 and h_hi.peak_speed(20001) > 0.1
    scan = np.linspace(lo, hi, phase.SCAN)
    assert list(phase.ordered_phase(a12, scan, omega, a22, 0.0, dim=2)) == list(scan > mc)
    assert list(phase.ordered_phase(a12, np.array([lo, hi]), omega, a22, 0.0, dim=2)) == [False, True]

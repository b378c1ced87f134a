"""The ordered-phase check: the μ_c table against fresh solves between its nodes, the points the
old grid-sign check let through, and the light-impurity maximum off c = 0 against an independent
Monte Carlo."""
import math
from pathlib import Path

import numpy as np
import pytest

import tracerdiff as td
from generated import _phase_table as T
from tracerdiff.solvers import exact, grid, phase
from tracerdiff.solvers.santos_dufty import curvature
from tracerdiff.status import ORDERED_PHASE

ROOT = Path(__file__).resolve().parents[1]
FINE = (110, 100, 48)         # finer than both grids the table was built on


@pytest.mark.parametrize("alpha, omega", [(0.62, 0.83), (0.35, 0.27), (0.93, 1.1)])
def test_table_brackets_mu_c_between_nodes(alpha, omega):
    """At off-node (α, ω), α22 = α: on a finer grid than the table's, Φ1''(0) < 0 just below the
    tabulated μ_c and > 0 just above (± the band at α, twice the stated error, in ln(μ_c + 1))."""
    E = phase.table_coordinates(np.array([alpha]), np.array([alpha]), np.array([omega]), np.array([0.0]))
    assert phase.in_table(np.array([alpha]), np.array([alpha]), E)[0]
    mc = float(phase.mu_c_table(np.array([alpha]), E)[0])
    gas, zeta = exact.background(alpha, 0.0)
    r = zeta / ((1 + omega) / 2) ** 2
    b = float(phase.band(np.array([alpha]))[0])
    below = math.exp(math.log(mc + 1) - b) - 1
    above = math.exp(math.log(mc + 1) + b) - 1
    assert curvature(alpha, below, gas, r, FINE) < 0
    assert curvature(alpha, above, gas, r, FINE) > 0


def test_table_states_an_error_small_enough_for_a_lookup():
    assert 0 < T.ERROR < 1e-3
    assert np.all(phase.band(np.linspace(T.ALPHA_LO, T.ALPHA_HI, 50)) < 1e-3)
    assert T.LNR_MIN > 0          # μ_c above the Maxwellian estimate everywhere on the table


# (α, μ, ω) where the sign of Φ1''(0) on the old check grid said "disordered" while the exact Φ1 is a
# shell (the first: Φ1(peak)/Φ1(0) ≈ 1.6e7, D[2] = 14284 against the exact 521.3; the second, of a
# random sample: D[1] = 105.2 with status OK against the exact 598.8)
KNOWN_BAD = [(0.3054, 7.4089, 0.3844), (0.82264, 17.6808, 0.37248)]


@pytest.mark.parametrize("alpha, mu, omega", KNOWN_BAD)
def test_known_bad_points_are_flagged(alpha, mu, omega):
    h = exact.solve_hcs(alpha, mu, omega, n=110, m=64, q=40, refine=0)
    assert h.status == 0 and h.peak_speed() > 1.0          # the exact Φ1: a shell, far from c = 0
    for order in (1, 2, 10, "sonine"):
        # NaN with ORDERED_PHASE, or with D's own failure code where it has one (DET_NONPOSITIVE …)
        r = td.diffusion(alpha, mu, omega, order=order, full_output=True)
        assert r.status != td.OK and math.isnan(r.value) and bool(r.reference.ordered), order
    r = td.temperature_ratio(alpha, mu, omega, full_output=True)
    assert r.status == ORDERED_PHASE and math.isnan(r.value)
    assert math.isfinite(td.diffusion(alpha, mu, omega, order=1, check_ordered=False))   # the opt-out
    with pytest.raises(ValueError, match="check_accuracy"):
        td.diffusion(alpha, mu, omega, order="exact", check_accuracy=True)


# points of a random sample (benchmarks/bench_phase.py) where D[1] and D[2] had status OK and were
# 18–64 % off the exact solver: strong dissipation at small ω, light and heavy
INACCURATE_POINTS = [(0.187525, 0.419264, 0.262631), (0.474069, 1.84689, 0.318651), (0.1525, 0.00578533, 0.154835),
                     (0.144018, 0.00278264, 0.399398)]


@pytest.mark.parametrize("alpha, mu, omega", INACCURATE_POINTS)
def test_inaccurate_sonine_orders_are_flagged(alpha, mu, omega):
    """The truncated D[1], D[2] (check_accuracy=False) are more than 10 % from the exact solver
    here; by default, and with the stricter check_accuracy=True, they are NaN with SONINE_INACCURATE."""
    d_exact = float(exact.diffusion(alpha, mu, omega))
    for order in (1, 2):
        raw = float(td.diffusion(alpha, mu, omega, order=order, check_accuracy=False))
        assert abs(raw / d_exact - 1) > 0.1
        for acc in (None, True):
            r = td.diffusion(alpha, mu, omega, order=order, check_accuracy=acc, full_output=True)
            assert r.status == td.SONINE_INACCURATE and math.isnan(r.value), (order, acc)
            assert "estimated relative error" in str(r.reasons)


def test_light_impurity_maximum_off_zero_is_physical():
    """α = 0.9126, μ = 0.004736, ω = 0.1115 (a light impurity, Maxwellian gas): the Monte Carlo of
    benchmarks/light_impurity_mc.py (independent tracers, the collision rule itself) has the speed
    density at c < 0.75 below that at 2.25 < c < 3 by many σ, and the grid solver's Φ1 on the same
    gas gives every histogram bin within 4σ (the snapshots are correlated: σ is a lower bound)."""
    rows = np.loadtxt(ROOT / "benchmarks" / "results" / "light_impurity_mc.csv", delimiter=",", skiprows=2)
    lo, hi, frac, sig = rows.T
    vol = 4 * np.pi / 3 * (hi**3 - lo**3)
    dens, dsig = frac / vol, sig / vol
    assert dens[3] - dens[0] > 5 * math.hypot(dsig[0], dsig[3])
    al, mu, om = 0.9126, 0.004736, 0.1115
    zeta = float(td.zeta_star(al, sonine_corrections=False))
    with np.errstate(under="ignore"):
        h = grid.hcs_grid(al, mu, ((1 + om) / 2) ** 2, (0.0, 0.0, 0.0, 0.0), zeta, 80, 48, 24, 2.5, 10.0)
    for a, b, f, s in rows:
        c = np.linspace(a, b, 401)
        w = h.evaluate(c) * 4 * np.pi * c**2
        pred = float(np.sum((w[1:] + w[:-1]) * np.diff(c)) / 2)
        assert abs(pred - f) < 4 * s, (a, b)
    assert phase.is_ordered(h)


def test_default_check_flags_the_documented_wrong_numbers():
    """The issue-19 example (α, μ, ω) = (0.3054, 7.4089, 0.3844): D[2] without checks is 14 284
    where the exact solver gives 521.3 (issue 19): by default no Sonine order returns it with OK."""
    raw = float(td.diffusion(0.3054, 7.4089, 0.3844, order=2, check_ordered=False))
    assert raw > 10 * 521.3
    for order in (1, 2, 10, "sonine"):
        r = td.diffusion(0.3054, 7.4089, 0.3844, order=order, full_output=True)
        assert r.status != td.OK and math.isnan(r.value), order


def test_default_check_light_elastic_impurity():
    """α = 1, μ = 1e-3, ω = 1 (the Lorentz-gas limit, closed forms): D/D[1] → 32/(9π) = 1.132
    and D[2]/D[1] → 13/12 (Mason's Λ at μ → 0), so D[1] is 12 % off and D[2] 4 %: the default
    check flags D[1] (SONINE_INACCURATE, NaN) and keeps D[2]; check_accuracy=False keeps both."""
    d1 = float(td.diffusion(1.0, 1e-3, 1.0, order=1, check_accuracy=False))
    d2 = float(td.diffusion(1.0, 1e-3, 1.0, order=2, full_output=True).value)
    assert abs(d2 / d1 - 13 / 12) < 2e-3 and abs(32 / (9 * math.pi) / (d2 / d1) - 1) > 0.03
    r = td.diffusion(1.0, 1e-3, 1.0, order=1, full_output=True)
    assert r.status == td.SONINE_INACCURATE and math.isnan(r.value)
    assert td.diffusion(1.0, 1e-3, 1.0, order=2, full_output=True).status == td.OK
    with pytest.raises(TypeError, match="check_accuracy"):
        td.diffusion(1.0, 1.0, 1.0, check_accuracy="yes")

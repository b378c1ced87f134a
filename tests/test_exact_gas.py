"""The tail-resolved gas HCS (tracerdiff/solvers/gas_fixed_point.py) against independent references:
the elastic Maxwellian, the Sonine moment hierarchy where it converges (α → 1), the
exponential tail of van Noije & Ernst (1998), and the committed DSMC validation set."""
import glob
import json
import math
from pathlib import Path

import numpy as np
import pytest

import tracerdiff as td
from tracerdiff.solvers import exact as E
from tracerdiff.solvers import gas_fixed_point as G
from tracerdiff.solvers import hcs_sonine
from generated import _gas_table as GAS_TABLE
from tracerdiff.solvers.gas_fixed_point import GRID, gas_exact
from tracerdiff.status import OK

DATA = Path(__file__).resolve().parent.parent / "docs" / "data" / "validation"


def test_elastic_gas_is_maxwellian():
    assert gas_exact(1.0) == (0.0, 0.0, 0.0, 0.0, 0.0, OK)


def test_weak_dissipation_matches_the_converged_sonine_hierarchy():
    # at α22 = 0.98 the Sonine moment equations converge (K = 4 → 5 changes a2 by 0.1 %, a3 by
    # 1 %): an independent method (moments of the Boltzmann equation, exact bilinear tables)
    coef4, _, _ = hcs_sonine.gas(np.array([0.98]), 4)
    coef5, z5, st = hcs_sonine.gas(np.array([0.98]), 5)
    assert st[0] == OK and abs(coef5[0, 1] / coef4[0, 1] - 1) < 2e-3
    a2, a3, a4, a5, z, code = gas_exact(0.98)
    assert code == OK
    assert a2 == pytest.approx(coef5[0, 1], rel=1e-3)
    assert a3 == pytest.approx(coef5[0, 2], rel=1e-2)
    assert z == pytest.approx(z5[0], rel=1e-5)


@pytest.mark.parametrize("alpha", [0.1, 0.3])
def test_exponential_tail(alpha):
    # f(c) ~ exp(−A c), A = 2π/ζ*: the loss rate of a fast particle π c (cross-section
    # π σ² times its speed, units n σ² v0) against the drift (ζ*/2) c dΦ/dc
    *a, z, code = gas_exact(alpha)
    assert code == OK
    r = E.solve_hcs(alpha, 1.0, 1.0, alpha22=alpha, gas=a, zeta=z, n=80, m=48, q=32)
    c = np.array([6.0, 6.5, 7.0, 7.5])
    slope = np.diff(np.log(r.evaluate(c))) / np.diff(c)
    assert np.all(np.abs(-slope / (2 * math.pi / z) - 1) < 0.03)


def test_grid_refinement():
    ref = gas_exact.__wrapped__  # uncached, on a finer grid below
    *a, z, _ = gas_exact(0.6)
    saved = dict(G.GRID)
    try:
        G.GRID.update(n=80, m=48, q=32)
        *f, fz, code = ref(0.6)
    finally:
        G.GRID.clear()
        G.GRID.update(saved)
    assert code == OK
    assert np.max(np.abs(np.subtract(a, f))) < 1e-6 and abs(z / fz - 1) < 1e-7


def test_self_impurity_has_the_gas_temperature():
    # an impurity identical to the gas particles (μ = ω = 1, α12 = α22) is a gas particle:
    # γ = 1, on the solver's default grid and with its default gas
    for alpha in (0.3, 0.7):
        h = E.solve_hcs(alpha, 1.0, 1.0)
        assert h.status == OK and abs(h.gamma - 1) < 1e-6


def _dsmc_pooled(alpha):
    """Inverse-variance mean of the gas a2, a3, ζ* over the validation points at this α (the
    gas does not see the tracers), its error inflated by the Birge ratio √(χ²/dof) where the
    points scatter more than their errors say (a2 at α = 0.5: 2.5)."""
    rows = []
    for f in glob.glob(str(DATA / "*.json")):
        d = json.loads(Path(f).read_text())
        if d.get("kind", "normal") == "normal" and "a2_gas" in d and d["alpha"] == alpha:
            rows.append(d)
    out = {}
    for k in ("a2_gas", "a3_gas", "zeta_star"):
        w = np.array([1 / r[k + "_err"] ** 2 for r in rows])
        v = np.array([r[k] for r in rows])
        mean = float(w @ v / w.sum())
        chi2 = float(w @ (v - mean) ** 2)
        birge = max(1.0, math.sqrt(chi2 / (len(v) - 1))) if len(v) > 1 else 1.0
        out[k] = (mean, birge * float(w.sum() ** -0.5))
    return out, len(rows)


@pytest.mark.parametrize("alpha", [0.5, 0.7, 0.9])
def test_against_dsmc(alpha):
    ref, n = _dsmc_pooled(alpha)
    assert n >= 4
    *a, z, code = gas_exact(alpha)
    assert code == OK
    # the public API gives the same gas: its table (generated/_gas_table.py), within the stated error
    assert abs(td.c2(alpha, hcs_order="exact") - 2 * a[0]) <= 2 * 2 * GAS_TABLE.ERROR_A[0]
    assert abs(td.zeta_star(alpha, hcs_order="exact") / z - 1) <= 2 * GAS_TABLE.ERROR_G
    for value, key in ((a[0], "a2_gas"), (a[1], "a3_gas"), (z, "zeta_star")):
        mean, err = ref[key]
        assert abs(value - mean) < 3 * err, (key, value, mean, err)


def _normal_points():
    out = []
    for f in sorted(glob.glob(str(DATA / "*.json"))):
        d = json.loads(Path(f).read_text())
        if d.get("kind", "normal") == "normal" and "b2_imp" in d:
            out.append(d)
    return out


def test_impurity_sonine_moments_against_dsmc():
    # b2, b3 of the tail-resolved Φ1 (temperature_ratio(..., hcs_order="exact")) at every normal
    # validation point: 28 comparisons, so 3.5σ (a 3σ excursion is expected once in ~14 sets)
    pts = _normal_points()
    assert len(pts) >= 12
    for d in pts:
        r = td.temperature_ratio(d["alpha"], d["mu"], d["omega"], hcs_order="exact", full_output=True)
        assert r.status == OK
        assert r.c1 == pytest.approx(2 * r.reference.impurity_sonine[2], rel=1e-12)
        for k, key in ((2, "b2_imp"), (3, "b3_imp")):
            assert abs(r.reference.impurity_sonine[k] - d[key]) < 3.5 * d[key + "_err"], (d["name"], key)

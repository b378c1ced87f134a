"""docs/paper_numbers.json: reproducible from tracerdiff + committed DSMC data (a diff), and its
numbers checked against independent values — closed forms derived by hand, the exact Lorentz
sequence, the mpmath Sonine reference, the printed numbers of the paper, and DSMC with its
error — never against the rows' own text or `holds` flags."""
import json
import math
from fractions import Fraction
from pathlib import Path

import pytest

import tracerdiff as td
from derive.reference import lorentz_sequence, mp_sonine
from paper import campaign
from paper import paper_numbers as pn

ROOT = Path(__file__).resolve().parent.parent
COMMITTED = json.loads((ROOT / "docs" / "paper_numbers.json").read_text())


@pytest.fixture(scope="module")
def rows():
    return {r["claim"]: r for r in pn.rows()}


def test_committed_table_is_reproducible(rows):
    assert [r["claim"] for r in COMMITTED] == list(rows)
    for r in COMMITTED:
        assert rows[r["claim"]] == r, r["claim"]
    md = (ROOT / "docs" / "paper_numbers.md").read_text()
    assert all(r["claim"].split(":")[0] in md for r in COMMITTED)


@pytest.mark.parametrize("mu,omega,printed,digits", [(Fraction(1, 8), 0.5, 1.069, 3), (Fraction(8), 2.0, 1.00049, 5)])
def test_elastic_lambda_against_3_23_and_the_print(mu, omega, printed, digits):
    """Λ(α = 1) = (30μ² + 16μ + 13)/(30μ² + 16μ + 12), (3.23), in exact rationals."""
    exact = (30 * mu**2 + 16 * mu + 13) / (30 * mu**2 + 16 * mu + 12)
    lam = td.Lambda(1.0, float(mu), omega)
    assert lam == pytest.approx(float(exact), rel=1e-13)
    assert round(lam, digits) == printed


def test_lambda_crosses_one_below_045_in_mpmath():
    """'D[2] > D[1] iff μ ≲ 0.45' (α = 0.7, ω = 1): the sign of D[2] − D[1] from the 30-digit
    Sonine reference (exact entries, its own γ solve) at μ = 0.40 and 0.45."""
    ref = mp_sonine(30, 2)
    signs = []
    for mu in (0.40, 0.45):
        th0 = mu / td.temperature_ratio(0.7, mu, 1.0)
        D = ref.point(0.7, mu, 1.0, th0)["D"]
        signs.append(D[1] > D[0])
    assert signs == [True, False]


def test_lorentz_rows_against_the_exact_sequence(rows):
    """D_exact/D[1] = 32/(9π) and D[2]/D[1] = 13/12 (lorentz_sequence, derived independently):
    D[1] is 13.18 % below D_exact — the printed 13 % holds — and D[2] 4.47 % — not the printed 5 %."""
    exact = 32 / (9 * math.pi)
    assert float(lorentz_sequence(2)) == pytest.approx(13 / 12, rel=1e-15)
    r1 = _get(rows, "elastic Lorentz gas (μ → 0): D[1]")["ours"]
    r2 = _get(rows, "elastic Lorentz gas (μ → 0): D[2]")["ours"]
    assert _first_percent(r1) == pytest.approx(100 * (exact - 1), abs=0.005)
    assert _first_percent(r2) == pytest.approx(100 * (exact / (13 / 12) - 1), abs=0.005)
    assert round(100 * (exact - 1)) == 13 and round(100 * (exact / (13 / 12) - 1)) != 5


def test_gamma_of_sec_v_against_dsmc():
    """Sec. V prints γ ≈ 2.35 for μ = 8, ω = 2, α = 0.8; our DSMC gives 1.244, and so does (c11)."""
    d = campaign.load(8, 2, 0.8)
    gamma = td.temperature_ratio(0.8, 8.0, 2.0)
    assert abs(gamma - d["gamma"]) <= 3 * d["gamma_err"] + 0.003 * gamma
    assert abs(d["gamma"] - 2.35) > 100 * d["gamma_err"]


def test_fig1_gamma_agrees_with_dsmc_to_one_percent():
    """'excellent agreement' of Fig. 1, as a bound on the committed DSMC points."""
    pts = campaign.figure_points()["fig1"]
    assert len(pts) >= 10
    for p in pts:
        d = campaign.load(*p[:3])
        assert abs(td.temperature_ratio(p[2], p[0], p[1]) / d["gamma"] - 1) < 0.01, p


def _get(rows, start):
    hits = [r for c, r in rows.items() if c.startswith(start)]
    assert len(hits) == 1, start
    return hits[0]


def _first_percent(text):
    return float(text.split("%")[0].split()[-1])

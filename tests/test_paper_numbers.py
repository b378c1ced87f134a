"""docs/paper_numbers.json is reproducible from `generated` + committed DSMC data, and says what it says."""
import json
import math
from pathlib import Path

import pytest

from paper import paper_numbers as pn

ROOT = Path(__file__).resolve().parent.parent
COMMITTED = json.loads((ROOT / "docs" / "paper_numbers.json").read_text())


@pytest.fixture(scope="module")
def rows():
    return {r["claim"]: r for r in pn.rows()}


def test_keys_and_reproducible(rows):
    assert all(set(r) == {"claim", "paper", "ours", "holds", "note"} for r in COMMITTED)
    assert all(isinstance(r["holds"], bool) for r in COMMITTED)
    assert [r["claim"] for r in COMMITTED] == list(rows)
    for r in COMMITTED:
        assert rows[r["claim"]] == r, r["claim"]
    md = (ROOT / "docs" / "paper_numbers.md").read_text()
    assert all(r["claim"].split(":")[0] in md for r in COMMITTED)


def _get(rows, start):
    hits = [r for c, r in rows.items() if c.startswith(start)]
    assert len(hits) == 1, start
    return hits[0]


def test_lambda_elastic_values_hold(rows):
    assert _get(rows, "Λ = D[2]/D[1] at α = 1, μ = 0.125")["holds"]
    assert _get(rows, "Λ = D[2]/D[1] at α = 1, μ = 8")["holds"]


def test_mu_crossing_holds(rows):
    r = _get(rows, "D[2] > D[1] iff μ")
    assert r["holds"]
    assert 0.40 < float(r["ours"].split("=")[1]) < 0.50


def test_lorentz_first_sonine_holds():
    lr = pn.lorentz_ratios(3)
    assert math.isclose(1 / lr[1], 32 / (9 * math.pi), rel_tol=1e-12)      # D_exact/D[1]
    assert math.isclose(lr[2] / lr[1], 13 / 12, rel_tol=1e-12)             # = Λ(α=1, μ→0) of (3.23)
    assert lr[1] < lr[2] < lr[3] < 1


def test_lorentz_rows(rows):
    assert _get(rows, "elastic Lorentz gas (μ → 0): D[1]")["holds"]
    r2 = _get(rows, "elastic Lorentz gas (μ → 0): D[2]")
    assert not r2["holds"] and r2["ours"].startswith("4.4")               # 4.47 %, printed 5 %


def test_gamma_235_does_not_hold_and_says_where(rows):
    r = _get(rows, "γ = T1/T for μ = 8")
    assert not r["holds"]
    assert abs(float(r["ours"]) - 1.2467) < 1e-3
    assert "only at α = 0.4" in r["note"]          # γ = 2.35 is reached just below α = 0.5
    assert "off by -1.10" in r["note"]


def test_dsmc_claims_that_hold(rows):
    for start in ("Fig. 1:", "Fig. 7: D[1] and D[2] practically", "Fig. 5:", "Fig. 2:", "Fig. 8:",
                  "Fig. 4: D[2] agrees better"):
        assert _get(rows, start)["holds"], start

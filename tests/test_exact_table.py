"""The exact table (solvers/exact_table.py, generated/_exact_table.py) against the exact solver at
points it was not built on, and as the first rung of order="auto".

The reference is the tail-resolving solver at rtol 1e-7 at random points of a seed the build did
not use (the build's nodes and checks are Chebyshev points and points seeded by box name): the
table's answer must lie within its stated error plus the solver's own estimate.
"""
import math

import numpy as np
import pytest

import tracerdiff as td
from tracerdiff.solvers import exact_table as T

pytestmark = pytest.mark.skipif(not T.available(), reason="the exact table is not built (python -m derive.exact_table)")


def _sample(n, seed):
    rng = np.random.default_rng(seed)
    return (rng.uniform(T.ALPHA_LO, T.ALPHA_HI, n), 10 ** rng.uniform(-3, 4, n),
            10 ** rng.uniform(-1, math.log10(20), n))


def test_coordinates_invert():
    """`point` inverts `coordinates` (the campaign places its nodes with one, the runtime finds
    them with the other)."""
    a, mu, om = _sample(50, 1)
    align = pytest.importorskip("generated._exact_table").ALIGN
    x = T.coordinates(a, mu, om, align)
    a2, mu2, om2 = T.point(x[:, 0], x[:, 1], x[:, 2], align)
    assert np.allclose(a2, a, rtol=1e-13) and np.allclose(mu2, mu, rtol=1e-12) and np.allclose(om2, om, rtol=1e-13)


def test_the_table_is_within_its_stated_error_of_the_solver(report):
    """30 held-out random points of the issue-19 domain (α ∈ [0.05, 0.99], μ ∈ [1e-3, 1e4], ω ∈
    [0.1, 20]): where the table answers within 1e-3, |table/solver − 1| ≤ its error + the
    solver's, for γ and D*; τ_v within its stated error of ln τ_v."""
    a, mu, om = _sample(30, 20261225)
    d, g, tau, err, terr = T.lookup(a, mu, om)
    use = err <= 1e-3
    assert use.sum() >= 20
    worst = 0.0
    for i in np.nonzero(use)[0]:
        r = td.diffusion(a[i], mu[i], om[i], order="exact", rtol=1e-7, full_output=True)
        actual = max(abs(d[i] / r.value - 1), abs(g[i] / r.reference.gamma - 1))
        assert actual <= err[i] + r.error, (a[i], mu[i], om[i], actual, err[i], r.error)
        assert abs(math.log(tau[i] / r.diagnostics["tau_v"])) <= terr[i] + 1e-6
        worst = max(worst, actual / (err[i] + r.error))
    report["largest actual/stated error at 30 held-out points"] = f"{worst:.2f}"


def test_outside_the_domain_there_is_no_answer():
    """α above ALPHA_HI (the elastic end), μ, ω outside the table's ranges: NaN with an infinite error."""
    d, g, tau, err, terr = T.lookup([0.995, 0.5, 0.5, 0.5, 0.5], [1.0, 1e-4, 2e4, 1.0, 1.0], [1.0, 1.0, 1.0, 0.05, 25.0])
    assert np.all(np.isnan(d)) and np.all(np.isnan(g)) and np.all(np.isinf(err))


def test_auto_takes_the_table_where_it_meets_rtol():
    """order="auto" at rtol 1e-3: the table's answer (method "exact table", its stated error, status
    OK or SLOW_RELAXATION from τ_v) where it meets rtol; the ladder behind it where not (α12 ≠ α22,
    φ > 0, α = 1, or rtol below the leaf's error)."""
    a, mu, om = _sample(40, 7)
    d, g, tau, err, _ = T.lookup(a, mu, om)
    r = td.diffusion(a, mu, om, order="auto", rtol=1e-3, full_output=True)
    took = r.method == "exact table"
    assert took.sum() >= 25
    assert np.all(err[took] <= 1e-3) and np.array_equal(r.value[took], d[took]) and np.array_equal(r.error[took], err[took])
    assert np.array_equal(r.reference.gamma[took], g[took])
    assert np.all(np.where(tau[took] > 100, r.status[took] == td.SLOW_RELAXATION, r.status[took] == td.OK))
    # rtol below the leaf's error: the ladder answers
    k = int(np.argmax(took))
    tight = td.diffusion(a[k], mu[k], om[k], order="auto", rtol=err[k] / 2, full_output=True)
    assert tight.method != "exact table"
    for kw in (dict(alpha22=min(a[k] + 0.01, 1.0)), dict(phi=0.1)):
        other = td.diffusion(a[k], mu[k], om[k], order="auto", rtol=1e-3, full_output=True, **kw)
        assert other.method != "exact table"
    elastic = td.diffusion(1.0, 1.0, 1.0, order="auto", rtol=1e-3, full_output=True)
    assert elastic.method != "exact table"


def test_the_table_state_carries_the_gas():
    """The reference state of a table answer: γ and θ = μ/γ, ζ* and a_k of the tail-resolved gas
    (as the exact solver's state at the same point), no b_k (the table holds no Φ1)."""
    r = td.diffusion(0.7, 2.0, 1.0, order="auto", rtol=1e-3, full_output=True)
    assert r.method == "exact table"
    ex = td.diffusion(0.7, 2.0, 1.0, order="exact", rtol=1e-6, full_output=True)
    st, es = r.reference, ex.reference
    assert st.theta == pytest.approx(2.0 / st.gamma, rel=1e-14)
    assert st.zeta_star == pytest.approx(es.zeta_star, rel=1e-12)
    assert np.allclose(st.gas_sonine[:5], es.gas_sonine[:5], rtol=1e-10, atol=1e-14)
    assert np.all(np.isnan(st.impurity_sonine))

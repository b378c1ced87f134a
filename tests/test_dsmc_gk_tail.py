"""analysis.gk_tail: the Green–Kubo integral to a cutoff plus the fitted exponential tail.

Synthetic blocks with a known autocorrelation C(t) = A e^{−t/τ}: then (1/3)∫0^∞ C = A τ/3
exactly, I(t) = (A τ/3)(1 − e^{−t/τ}), and the method must return that limit whatever the
cutoff; the jackknife error must match the scatter of the blocks it was built from.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from dsmc import analysis


def _blocks(A, tau, lag, n_blocks=12, n_rep=4, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    C = A * np.exp(-lag / tau)
    I = A * tau / 3.0 * (1.0 - np.exp(-lag / tau))
    g = n_blocks // n_rep
    reps = []
    for r in range(n_rep):
        n = np.full(lag.size, 5.0)                 # 5 time origins per lag: stored as sums
        eps = noise * rng.standard_normal((g, 1))  # one amplitude error per block
        reps.append({"gk_n": n, "gk_C": (C * (1 + eps)) * n, "gk_I": (I * (1 + eps)) * n,
                     "group_size": np.full(g, 100.0), "gk_tau": lag * n})
    return analysis.gk_blocks(reps)


def test_exact_exponential_gives_the_closed_form_limit_at_any_cutoff():
    A, tau = 1.5, 40.0
    lag = np.linspace(0.0, 60.0, 121)
    b = _blocks(A, tau, lag)
    for t_cut in (20.0, 40.0, None):
        r = analysis.gk_tail(b, t_cut=t_cut)
        assert r["D"] == pytest.approx(A * tau / 3.0, rel=1e-12)
        assert r["tau_c"] == pytest.approx(tau, rel=1e-12)
        assert r["A_over_C0"] == pytest.approx(1.0, rel=1e-12)
        tc = r["t_cut"]
        assert r["I_cut"] == pytest.approx(A * tau / 3.0 * (1 - math.exp(-tc / tau)), rel=1e-12)
        assert r["tail_share"] == pytest.approx(math.exp(-tc / tau), rel=1e-10)
        # both halves of the fit window see the same exponential
        assert r["D_early"] == pytest.approx(A * tau / 3.0, rel=1e-12)
        assert r["D_late"] == pytest.approx(A * tau / 3.0, rel=1e-12)
    assert r["blocks"] == 12 and r["replicas"] == 4


def test_jackknife_error_matches_the_block_scatter():
    """A common relative amplitude error ε_b per block scales D of the block mean by the
    weighted mean of (1 + ε_b): the s.e. of D is then D·sd(ε)/√n_blocks (equal weights)."""
    A, tau = 1.0, 10.0
    lag = np.linspace(0.0, 30.0, 61)
    b = _blocks(A, tau, lag, n_blocks=40, n_rep=4, noise=0.05, seed=3)
    r = analysis.gk_tail(b)
    eps = b["C"][:, 0] / A - 1.0
    expected_D = A * tau / 3.0 * (1 + eps.mean())
    expected_se = A * tau / 3.0 * eps.std(ddof=1) / math.sqrt(eps.size)
    assert r["D"] == pytest.approx(expected_D, rel=1e-10)
    assert r["D_err"] == pytest.approx(expected_se, rel=1e-8)
    assert math.isfinite(r["D_err_replicas"])


def test_no_decay_or_too_few_lags_is_reported_not_a_number():
    lag = np.linspace(0.0, 10.0, 21)
    flat = {"lag": lag, "C": np.ones((4, lag.size)), "I": np.tile(lag / 3.0, (4, 1)),
            "w": np.ones(4), "replica": np.arange(4)}
    assert math.isnan(analysis.gk_tail(flat)["D"])        # C never decays: no tail to fit
    with pytest.raises(ValueError, match="t_cut"):
        analysis.gk_tail(flat, t_cut=0.5)
    with pytest.raises(ValueError, match="fit_from"):
        analysis.gk_tail(flat, fit_from=1.0)


def test_heavy_point_record_flags_a_tail_that_is_not_exponential():
    """The validation record of a big-intruder point (`validation._tail`): the t → ∞ coefficient
    A τ/3 of an exponential, consistent; two exponentials (a slow one entering late) inconsistent."""
    from dsmc import validation
    lag = np.linspace(0.0, 60.0, 121)
    rec = validation._tail(analysis.gk_tail(_blocks(1.5, 40.0, lag, noise=1e-3)))
    assert rec["D_star_tail"] == pytest.approx(1.5 * 40.0 / 3.0, rel=1e-2)
    assert rec["tau_c"] == pytest.approx(40.0, rel=1e-2)
    assert rec["D_star_tail_consistent"] is True
    b = _blocks(1.5, 5.0, lag, noise=1e-4)
    slow = 0.2 * np.exp(-lag / 400.0)                      # a second, much slower decay
    b["C"] = b["C"] + slow
    b["I"] = b["I"] + 0.2 * 400.0 / 3.0 * (1 - np.exp(-lag / 400.0))
    rec = validation._tail(analysis.gk_tail(b, fit_from=0.1))
    assert rec["D_star_tail_consistent"] is False

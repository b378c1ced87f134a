"""The compiled (numba) and NumPy engines, the Sonine-coefficient estimators, progress, and the
validation command.  Both engines implement one scheme with one random stream, so for one seed
they must give the same numbers to rounding; each is also checked against independent physics
in tests/test_dsmc.py (which runs whichever engine `auto` picks)."""
from __future__ import annotations

import json
import math

import mpmath as mp
import numpy as np
import pytest

import dsmc
from dsmc import _numba, engine, progress, validation
from dsmc.engine import HCSSimulation, run_replica, sonine_a2, sonine_a3

needs_numba = pytest.mark.skipif(not _numba.available(), reason="numba not installed (extra [fast])")

CFG = dsmc.Settings(alpha=0.8, mu=2.0, omega=1.0, gas=3000, impurities=1500, replicas=1,
                    relax=10, measure=30).resolved()


@needs_numba
def test_numba_and_numpy_give_the_same_replica_for_the_same_seed(report):
    a = run_replica({**CFG, "engine": "numpy"}, np.random.SeedSequence(3))
    b = run_replica({**CFG, "engine": "numba"}, np.random.SeedSequence(3))
    assert (a["engine"], b["engine"]) == ("numpy", "numba")
    # the same events: counts exactly equal
    for k in ("n_gg", "n_ig", "n_candidates", "majorant_violations", "relax_sweeps"):
        assert a[k] == b[k], k
    # the same trajectory up to rounding (sums taken in another order), which is what the
    # README says: every recorded array within 1e-11 of its own scale (measured ~5e-13)
    worst = 0.0
    for k, x in a.items():
        if isinstance(x, np.ndarray) and x.dtype.kind == "f" and x.size:
            scale = np.max(np.abs(x))
            dev = np.max(np.abs(x - b[k])) / scale if scale else np.max(np.abs(b[k]))
            assert dev <= 1e-11, k
            worst = max(worst, dev)
    report["numba vs numpy, worst deviation / scale of a recorded array"] = f"{worst:.2e}"
    np.testing.assert_array_equal(a["speed_hist"], b["speed_hist"])


@needs_numba
def test_numba_and_numpy_runs_give_the_same_results_to_rounding(tmp_path, report):
    kw = dict(gas=2000, impurities=1000, replicas=2, relax=10, measure=40, seed=6)
    a = dsmc.run(0.9, 2, 1, engine="numpy", dir=tmp_path / "a", **kw)
    b = dsmc.run(0.9, 2, 1, engine="numba", dir=tmp_path / "b", **kw)
    assert a.stats["collisions"] == b.stats["collisions"]
    worst = 0.0
    for key in ("gamma", "a2_gas", "a2_imp", "zeta_star", "D_star", "D_star_gk"):
        x, y = getattr(a, key), getattr(b, key)
        worst = max(worst, abs(x - y) / abs(x))
        assert abs(x - y) <= 1e-11 * abs(x), key
    report["numba vs numpy, worst relative deviation of a run's results"] = f"{worst:.2e}"


@needs_numba
def test_candidate_stream_is_the_one_the_compiled_loop_uses():
    """Step by step on a small state: after one sweep both paths hold the same velocities."""
    cfg = dict(n_gas=400, n_imp=300, mu=0.5, omega=2.0, alpha12=0.6, alpha22=0.7, phi=0.1,
               init_gamma=0.8)
    sims = [HCSSimulation({**cfg, "engine": e}, np.random.default_rng(9)) for e in ("numpy", "numba")]
    for s in sims:
        for _ in range(5):
            s.observe()
            s.sweep(0.3)
    np.testing.assert_allclose(sims[0].c, sims[1].c, rtol=0, atol=1e-12)
    np.testing.assert_allclose(sims[0].ell, sims[1].ell, rtol=0, atol=1e-12)
    assert sims[0].tau == pytest.approx(sims[1].tau, rel=1e-13)


@pytest.mark.parametrize("rows", [10, 20_000, 150_000])
def test_particle_rows_are_zeroed_writable_and_huge_page_aligned(rows):
    """The (rows, 4) particle arrays: zero, writable, C-contiguous; from 512 KiB up in memory
    that starts on a 2 MiB boundary where Linux offers transparent huge pages."""
    import mmap
    a = engine.particle_array(rows)
    assert a.shape == (rows, 4) and a.dtype == np.float64 and a.flags.c_contiguous
    assert not a.any()
    a[-1] = 1.0
    assert a.sum() == 4.0
    if rows * 32 >= (2 << 20) // 4 and hasattr(mmap, "MADV_HUGEPAGE"):
        assert a.__array_interface__["data"][0] % (2 << 20) == 0


def test_candidate_uniforms_are_uniform_and_independent():
    u = engine.candidate_uniforms(12345, 7, 200_000)
    m = u.size
    assert u.min() >= 0 and u.max() < 1
    assert abs(u.mean() - 0.5) < 4 * math.sqrt(1 / 12 / m)
    # neighbouring slots and neighbouring candidates uncorrelated
    for x, y in ((u[:, 0], u[:, 1]), (u[:-1, 3], u[1:, 3])):
        assert abs(np.corrcoef(x, y)[0, 1]) < 4 / math.sqrt(x.size)
    # a block starting at j0 continues the same sequence
    np.testing.assert_array_equal(engine.candidate_uniforms(12345, 10, 5), u[3:8])


def test_engine_choice_and_the_message_without_numba(monkeypatch):
    monkeypatch.setattr(_numba, "available", lambda: False)
    monkeypatch.setattr(engine, "_WARNED", [])
    with pytest.warns(RuntimeWarning, match=r"numba is not installed.*\[fast\]"):
        assert engine.resolve_engine("auto") == "numpy"
    with pytest.raises(ValueError, match=r"numba.*\[fast\]"):
        engine.resolve_engine("numba")
    with pytest.raises(ValueError, match="engine"):
        engine.resolve_engine("fortran")
    with pytest.raises(ValueError, match="numba"):
        dsmc.run(0.9, 1, 1, gas=100, impurities=50, replicas=1, engine="numba")


@pytest.mark.parametrize("a2,a3", [(0.0, 0.0), (0.05, -0.02), (-0.03, 0.04)])
def test_sonine_estimators_recover_the_coefficients_of_a_known_distribution(a2, a3):
    """Moments of f ∝ x^{1/2} e^{−x}[1 + a2 L2(x) + a3 L3(x)], x = c²/v_th², by quadrature at
    an arbitrary temperature scale; the estimators must return a2 and a3 (linear, exact)."""
    def L(k, x):
        return mp.laguerre(k, mp.mpf(1) / 2, x)

    def moment(n, scale):
        f = lambda x: x ** mp.mpf(0.5) * mp.e ** (-x) * (1 + a2 * L(2, x) + a3 * L(3, x)) * (scale * x) ** n
        return mp.quad(f, [0, mp.inf]) / mp.quad(lambda x: x ** mp.mpf(0.5) * mp.e ** (-x), [0, mp.inf])

    scale = 0.37                      # the estimators use only ratios of moments
    m2, m4, m6 = (float(moment(n, scale)) for n in (1, 2, 3))
    assert sonine_a2(m2, m4) == pytest.approx(a2, abs=1e-12)
    assert sonine_a3(m2, m4, m6) == pytest.approx(a3, abs=1e-12)


def test_progress_falls_back_to_plain_lines_without_tqdm(monkeypatch, capsys):
    import sys
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    b = progress.bar(3, desc="replicas")
    b.update(3)
    b.close()
    err = capsys.readouterr().err
    assert "replicas: 3/3" in err and "tqdm" in err
    assert isinstance(progress.bar(3, enabled=False), progress._Null)


def test_validation_point_writes_its_record_and_resumes(tmp_path, monkeypatch):
    p = validation.Point("tiny", 0.9, 2.0, 1.0, 5, gas=1500, impurities=800, replicas=2, tau_total=12)
    monkeypatch.setattr(validation, "POINTS", [p])
    recs = validation.run_points([p], out=tmp_path / "out", runs=tmp_path / "runs", progress=False)
    d = json.loads((tmp_path / "out" / "tiny.json").read_text())
    assert d["complete"] and d["replicas_done"] == 2 and len(d["per_replica"]) == 2
    for k in ("gamma", "gamma_err", "zeta_star", "a2_gas", "a3_gas", "b2_imp", "b3_imp", "D_star_raw",
              "settings", "seeds", "schedule", "normalisation", "theory_first_sonine"):
        assert k in d, k
    # the mean is the mean of the stored per-replica values
    assert d["gamma"] == pytest.approx(np.mean([r["gamma"] for r in d["per_replica"]]), rel=1e-12)
    assert d["c1_paper"] == pytest.approx(2 * d["b2_imp"])
    again = validation.run_points([p], out=tmp_path / "out", runs=tmp_path / "runs", progress=False)
    assert again[0]["gamma"] == recs[0]["gamma"]
    assert "tiny" in (tmp_path / "out" / "TABLE.md").read_text()
    # --refresh rebuilds the record from the stored replicas alone
    (tmp_path / "out" / "tiny.json").unlink()
    validation.refresh([p], out=tmp_path / "out", runs=tmp_path / "runs")
    assert json.loads((tmp_path / "out" / "tiny.json").read_text())["gamma"] == d["gamma"]
    with pytest.raises(ValueError, match="only"):
        validation.select("no-such-point")


def test_validation_set_covers_what_issue_13_asks(capsys):
    normal = [p for p in validation.POINTS if p.kind == "normal"]
    assert len(normal) >= 12
    mus = {p.mu for p in normal}
    assert {0.125, 0.25, 1.0, 4.0, 8.0, 15.0} <= mus
    assert min(p.alpha for p in normal) == 0.5 and max(p.alpha for p in normal) == 0.9
    assert {0.5, 2.0} <= {p.omega for p in normal}
    tr = {(p.alpha, p.mu) for p in validation.POINTS if p.kind == "transition"}
    assert {(0.9, m) for m in (20, 25, 30, 35, 40)} | {(0.7, m) for m in (6, 8, 10, 12, 15)} <= tr
    assert len({p.seed for p in validation.POINTS}) == len(validation.POINTS)     # one seed each
    assert validation.main(["--plan"]) == 0
    assert "core-hours" in capsys.readouterr().out

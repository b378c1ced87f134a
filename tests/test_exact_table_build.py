"""The build step of the exact table (derive/exact_table.py) on a known function: its adaptive
bisection, its tree, the emitted text and the runtime lookup together reproduce the function to
the error they state.  The solver is replaced by closed forms in (α, μ, ω) with a crossover in
y = ln μ − t_c (where the alignment puts the solver's), so no solve runs."""
import math
import types

import numpy as np
import pytest

import derive.exact_table as DX
from tracerdiff.solvers import exact_table as T


ALIGN = [[1.0] + [0.0] * 3, [0.5] + [0.0] * 3, [0.3] + [0.0] * 3]     # constant H_F, H_R, ζ*


def _fake(p):
    """(ln D*, ln γ, ln τ_v, status, error, seconds): smooth in α and ω, a tanh step of width 0.3 in y."""
    alpha, mu, omega = p
    lm = math.log(mu)
    step = math.tanh(float(T.coordinates(alpha, mu, omega, ALIGN)[2]) / 0.3)
    return (math.sin(2 * alpha) + 0.5 * lm + 0.3 * step + 0.1 * math.log(omega), lm - 0.2 * step * alpha,
            -1.0 + 0.2 * lm, 0, 1e-9, 0.0)


class _Serial:
    map = staticmethod(lambda f, xs, chunksize=1: map(f, xs))


@pytest.fixture
def built(tmp_path, monkeypatch):
    monkeypatch.setattr(DX, "solve", _fake)
    monkeypatch.setattr(DX, "INITIAL_Y", (T.Y_LO, 0.0, T.Y_HI))
    monkeypatch.setattr(DX, "TARGET", 1e-6)
    leaves, _ = DX.campaign(_Serial(), ALIGN, tmp_path / "cache", hours=1.0, max_boxes=400)
    t = DX.build(tmp_path / "cache", ALIGN, 0.0)
    ns = types.SimpleNamespace()
    exec(compile(DX.render(t), "_exact_table", "exec"), ns.__dict__)
    return leaves, t, T.load(ns, t["coef"], t["node_error"])


def test_the_built_table_reproduces_the_function_to_its_stated_error(built, monkeypatch):
    leaves, t, table = built
    monkeypatch.setattr(T, "_TABLE", table)
    rng = np.random.default_rng(3)
    a, mu, om = rng.uniform(0.05, 0.99, 400), 10 ** rng.uniform(-3, 4, 400), 10 ** rng.uniform(-1, math.log10(20), 400)
    d, g, tau, err, terr = T.lookup(a, mu, om)
    exact = np.array([_fake(p) for p in zip(a, mu, om)])
    assert np.all(np.isfinite(err))                         # every point of the strip has a leaf
    actual = np.maximum(np.abs(np.log(d) - exact[:, 0]), np.abs(np.log(g) - exact[:, 1]))
    assert np.all(actual <= err), (actual.max(), err[np.argmax(actual / err)])
    assert np.all(np.abs(np.log(tau) - exact[:, 2]) <= terr)
    # the halving went where the function is sharp: the leaves at the crossover are the small ones
    span = np.array([b["hi"][2] - b["lo"][2] for b in leaves])
    lo = np.array([b["lo"][2] for b in leaves])
    assert span.min() < 0.25 * span.max() and np.all(span[(lo > 5) | (lo < -10)] > span.min())


def test_a_partial_cache_gives_a_table_of_its_solved_boxes(built, tmp_path):
    """Boxes of an unfinished round are left out: their parents stay leaves (the campaign stopped
    there), and the tree still covers the strip."""
    leaves, t, _ = built
    names = sorted(p.name for p in (tmp_path / "cache").glob("b*.pkl"))
    deepest = max(names, key=lambda n: n.count("."))
    (tmp_path / "cache" / deepest).unlink()
    t2 = DX.build(tmp_path / "cache", ALIGN, 0.0)
    assert t2["leaves"] < t["leaves"] and t2["boxes"] == t["boxes"] - 1

"""The emitted tables: one layout (derive/tables.py, stated in every file) and one runtime decoder
and evaluator (tracerdiff/numerics/tables.py) that the solvers read their coefficients and
prefactors from.

Expected values are independent of the emitted form: the collision entries C_ij and C^(k)_ij
in their θ form (derive.galerkin.collision_entry, before the τ rewrite and the rounding), and
the HCS moment tables T_p[i, j] on their own τ^(A+1/2) (1−τ)^B (derive.hcs_sonine.moment_table,
before the per-row rebasing and the θ = 1 reduction), all evaluated in 40-digit mpmath."""
import dataclasses
import math

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

from derive import galerkin as G
from derive import hcs_sonine as H
from derive import symbols as S
from derive.tables import TableSpec, render_table
from generated import _hcs_d_tables, _hcs_tables, _sonine_tables
from tracerdiff.numerics.tables import Table
from tracerdiff.solvers import galerkin, hcs_sonine

TABLES = [(_sonine_tables, "COLLISION"), (_hcs_tables, "GAS"), (_hcs_tables, "IMPURITY"),
          (_hcs_d_tables, "GAS_COLLISION_D")]
# the prefactors as the derivation states them (derive/galerkin.py, derive/hcs_sonine.py)
PREFACTORS = {"COLLISION": lambda: 8 * mp.sqrt(mp.pi) / 3, "GAS_COLLISION_D": lambda: 8 * mp.sqrt(mp.pi) / 3,
              "GAS": lambda: 4 * mp.sqrt(2 * mp.pi), "IMPURITY": lambda: 4 * mp.sqrt(mp.pi)}
THETAS = (1e-3, 0.3, 1.0, 7.0, 1e3)
EPS = np.finfo(float).eps


def _size(t, tau, om, rows, **v):
    """Σ|terms| of the entries: the scale of their float64 rounding (the sums cancel, by orders
    of magnitude for high orders at the ends of the θ range)."""
    absolute = dataclasses.replace(t, coef=np.abs(t.coef))
    return np.abs(absolute(tau, om, rows=rows, **{k: np.abs(x) for k, x in v.items()}))


@pytest.mark.parametrize("module, name", TABLES, ids=[t[1] for t in TABLES])
def test_every_table_states_its_layout(module, name):
    """The dict literal carries form, prefactor, half power, key and variable names; the decoded
    prefactor is the exact one to the last bit of its nearest double."""
    spec = getattr(module, name)
    assert set(spec) == {"form", "prefactor", "tau_half", "keys", "powers", "entries"}
    t = Table.load(module, name)
    n, d, k = spec["prefactor"]
    assert spec["form"].startswith(f"{name}[")
    with mp.workdps(40):
        exact = PREFACTORS[name]()
        assert abs(t.prefactor - exact) <= 2.3e-16 * exact
        assert abs(mp.mpf(n) / d * mp.sqrt(k * mp.pi) - exact) < mp.mpf(10) ** -35
    assert t.coef.ndim == 1 + len(spec["powers"]) and len(t.keys) == len(spec["entries"])


def _theta_form(i, j, gas_k, th, a, c2):
    """C_ij (gas_k None) or C^(k)_ij from the θ form of derive.galerkin.collision_entry: the
    polynomial parts exactly (rational θ, a, c2), the roots and π in mpmath."""
    total = mp.mpf(0)
    x = {sp.Symbol("theta"): th, sp.Symbol("a"): a, sp.Symbol("c2"): c2}
    t = mp.mpf(th.p) / th.q
    for cls, (num, e1, e2) in G.collision_entry(i, j, gas_k).items():
        v = sp.Rational(num.as_expr().subs(x))
        root = mp.sqrt(1 + t) if cls == 0 else 1 / mp.sqrt(t)
        pis = mp.sqrt(mp.pi) if cls == 0 else mp.pi
        total += mp.mpf(8) / 3 * mp.sqrt(t) * pis * (mp.mpf(v.p) / v.q) * (1 + t) ** e1 * t ** e2 * root
    return total


@pytest.mark.parametrize("name, key", [("COLLISION", (0, 0)), ("COLLISION", (3, 5)), ("COLLISION", (9, 2)),
                                       ("GAS_COLLISION_D", (3, 1, 4)), ("GAS_COLLISION_D", (5, 7, 7))])
def test_collision_tables_evaluate_to_the_theta_form(name, key):
    module = _sonine_tables if name == "COLLISION" else _hcs_d_tables
    t = Table.load(module, name)
    gas_k, (i, j) = (None, key) if name == "COLLISION" else (key[0], key[1:])
    a, c2 = 0.8125, -0.0625            # exact binary fractions: the same number in both evaluations
    th = np.array(THETAS)
    tau, om = th / (1 + th), 1 / (1 + th)
    v = dict(a=np.full(th.size, a), c2=np.full(th.size, c2))
    got = t(tau, om, rows=[t.index[key]], **v)[:, 0]
    size = _size(t, tau, om, [t.index[key]], **v)[:, 0]
    with mp.workdps(40):
        for x, g, sz in zip(THETAS, got, size):
            ref = _theta_form(i, j, gas_k, sp.Rational(x), sp.Rational(a), sp.Rational(c2))
            # the emitted doubles are the rationals rounded once, τ = θ/(1+θ) is rounded, and the
            # sum is formed in float64: a few tens of ulps of Σ|terms| (and 1e-12 of |C| at most)
            assert abs(g - ref) <= 64 * EPS * sz, (key, x, g, ref, sz)


@pytest.mark.parametrize("p, i, j", [(1, 0, 0), (2, 2, 3), (4, 3, 5), (5, 5, 0)])
def test_hcs_tables_evaluate_to_the_moment_tables(p, i, j):
    """IMPURITY against moment_table(p, i, j) on its own powers; GAS against the same at θ = 1."""
    imp, gas = Table.load(_hcs_tables, "IMPURITY"), Table.load(_hcs_tables, "GAS")
    A, B, tab = H.moment_table(p, i, j)
    a = 0.71875
    th = np.array(THETAS)
    tau, om = th / (1 + th), 1 / (1 + th)
    got = imp(tau, om, rows=[imp.index[(p, i, j)]], a=np.full(th.size, a))[:, 0]
    size = _size(imp, tau, om, [imp.index[(p, i, j)]], a=np.full(th.size, a))[:, 0]
    with mp.workdps(40):
        def ref(t):
            s = sum(mp.mpf(c.numerator) / c.denominator * t ** k * mp.mpf(a) ** l for (k, l), c in tab.items())
            return 4 * mp.sqrt(mp.pi) * t ** (A + mp.mpf(1) / 2) * (1 - t) ** B * s
        for x, g, sz in zip(THETAS, got, size):
            r = ref(mp.mpf(x) / (1 + mp.mpf(x)))
            assert abs(g - r) <= 64 * EPS * sz, (x, g, r, sz)
        ag = 0.84375                                 # a = (1 + α22)/2 of the gas, θ = 1 (τ = 1/2)
        gv = gas(np.array([0.5]), np.array([0.5]), rows=[gas.index[(p, i, j)]], a=np.array([ag]))[0, 0]
        A, B, tab = H.moment_table(p, i, j)
        s = sum(mp.mpf(c.numerator) / c.denominator * mp.mpf(0.5) ** k * mp.mpf(ag) ** l for (k, l), c in tab.items())
        r = 4 * mp.sqrt(mp.pi) * mp.mpf(0.5) ** (A + mp.mpf(1) / 2) * mp.mpf(0.5) ** B * s
        assert abs(gv - r) <= 1e-13 * max(abs(r), 1e-30), (gv, r)


def test_the_solvers_fast_paths_are_the_table():
    """galerkin's BLAS path and hcs_sonine's Horner path evaluate the same decoded tables."""
    rng = np.random.default_rng(3)
    n = 50
    th = 10 ** rng.uniform(-3, 3, n)
    tau, om = th / (1 + th), 1 / (1 + th)
    a, c2 = rng.uniform(0.05, 2, n), rng.uniform(-0.3, 0.3, n)
    t = Table.load(_sonine_tables, "COLLISION")
    pairs = [(0, 0), (2, 7), (9, 9), (6, 1)]
    val, bound = galerkin.collision_entries(pairs, tau, om, a, c2)
    ref = t(tau, om, rows=[t.index[p] for p in pairs], a=a, c2=c2)
    assert np.all(np.abs(val - ref) <= 4 * bound + 1e-300)
    # the impurity rows of order 3 contracted with unit gas coefficients: W_p[i] = Σ_j T_p[i, j]
    order = 3
    idx = [0, 2, 3]
    coef = np.ones((n, order))
    P = hcs_sonine._impurity_polys(a, coef, order)
    W, _ = hcs_sonine._evaluate(P, order, tau, om)
    imp = Table.load(_hcs_tables, "IMPURITY")
    for pp in range(1, order + 1):
        for ii, i in enumerate(idx):
            ref = sum(imp(tau, om, rows=[imp.index[(pp, i, j)]], a=a)[:, 0] for j in idx)
            assert np.allclose(W[pp - 1, ii], ref, rtol=1e-11, atol=1e-14 * np.abs(ref).max())


def test_render_and_decode_round_trip():
    """A table written by derive.tables.render_table reads back through Table: the layout has
    one writer and one reader."""
    from fractions import Fraction
    spec = TableSpec("DEMO", ("i",), ("x", "tau"), (3, 2, 2), 1, "a test table")
    text = render_table(spec, [((0,), 2, 1, [((1,), {0: Fraction(1, 3), 2: Fraction(-5, 7)})]),
                               ((1,), 0, 0, [((0,), {1: Fraction(2)}), ((2,), {0: Fraction(0)})])])
    ns = {}
    exec(compile(text, "<demo>", "exec"), ns)
    t = Table.from_literal("DEMO", ns["DEMO"])
    assert t.prefactor == 3 / 2 * math.sqrt(2 * math.pi)
    assert t.terms[1] == ((0, (0.0, 2.0)),)                   # the all-zero term is not written
    tau = np.array([0.25])
    v = t(tau, 1 - tau, x=np.array([3.0]))
    pref = 1.5 * math.sqrt(2 * math.pi) * math.sqrt(0.25)
    assert v[0, 0] == pytest.approx(pref * 0.25**2 * 0.75 * 3.0 * (1 / 3 - 5 / 7 * 0.25**2), rel=1e-15)
    assert v[0, 1] == pytest.approx(pref * 2.0 * 0.25, rel=1e-15)

"""The exact solver's u rule: half-range Gauss–Hermite pieces (grid._gauss_pieces) against
quadrature of the emitted gain integrands, the rule's nodes against the Gaussian moments, the
two-grid error estimate against a finer grid, and the first grid without its slowest mode."""
import math

import mpmath as mp
import numpy as np
import pytest

from generated import _freegas as fg
from tracerdiff.numerics.collocation import barycentric, half_range_hermite, mapped_grid
from tracerdiff.solvers import exact, grid
from tracerdiff.solvers.exact import background
from tracerdiff.validate import collision_scale

GAS = background(0.7, 0.0)[0]          # the tail-resolved gas at α22 = 0.7 (a2 … a5 all nonzero)


def test_factored_gain_integrands():
    """F(w(u)) (f_l + h_l u²) of gain_profile_coefficients and gain_legendre equals the emitted
    gain_integrands (two emitted forms of derive.freegas: factored, and with w and t as lets)."""
    rng = np.random.default_rng(3)
    u, c, cp = rng.uniform(0.05, 4.0, (3, 200))
    for a in (0.07, 0.95, 1.9):
        g0, g1 = fg.gain_integrands(u, c, cp, a, *GAS)
        w = (cp * cp - c * c) / (2 * u) + u * (a - 2) / (2 * a)
        F = np.polynomial.polynomial.polyval(w * w, fg.gain_profile_coefficients(a, *GAS)) * np.exp(-w * w)
        f0, f1, h1 = fg.gain_legendre(c, cp)
        np.testing.assert_allclose(F * f0, g0, rtol=1e-12, atol=1e-300)
        np.testing.assert_allclose(F * (f1 + h1 * u * u), g1, rtol=1e-10, atol=1e-13 * np.abs(F * f1).max())


@pytest.mark.parametrize("n", [6, 12, 20])
def test_half_range_hermite_moments(n):
    """Σ ω_k y_k^j = ∫_0^∞ y^j e^{-y²} dy = Γ((j+1)/2)/2 for j ≤ 2n − 1 (Gauss exactness)."""
    y, w = half_range_hermite(n)
    assert np.all(y > 0) and np.all(w > 0)
    for j in range(2 * n):
        assert math.isclose(float(np.sum(w * y**j)), math.gamma((j + 1) / 2) / 2, rel_tol=1e-13)


def _pieces(c, cp, a):
    """The two u pieces of the pair (c, c') as gain_matrices defines them (module docstring of
    grid.py): u ∈ [|c − c'|, c + c'] ∩ {|w| ≤ W}, split at u_c = √(|A|/b); with the Gauss–Hermite
    data (Y: |y| at the far end, y_near: |y| at the near end, 0 where u_c is inside)."""
    W = grid.W_CUT
    A = 0.5 * (cp - c) * (cp + c)
    b = (2 - a) / (2 * a)
    root = math.sqrt(W**2 + 4 * b * A)
    u_lo = max(abs(c - cp), 2 * abs(A) / (W + root))
    u_hi = min(c + cp, (W + root) / (2 * b))
    u_c0 = math.sqrt(abs(A) / b)
    u_c = min(max(u_c0, u_lo), u_hi)
    y = lambda u: abs(A / u - math.copysign(1.0, A) * b * u)
    near = 0.0 if u_lo < u_c0 < u_hi else y(u_c)
    return A, b, 4 * b * abs(A), ((u_lo, u_c, y(u_lo), near), (u_c, u_hi, y(u_hi), near))


def _quad(c, cp, a, lo, hi, l):
    """∫_lo^hi g_l du of the emitted integrand (double precision values, tanh-sinh in mpmath)."""
    f = lambda u: float(fg.gain_integrands(np.float64(u), c, cp, a, *GAS)[l])
    pts = [lo] + [lo * (hi / lo) ** (k / 8) for k in range(1, 8)] + [hi]
    return float(mp.quad(f, pts))


# (c, c', a): A > 0 and A < 0; C = 4|A|b small (the split form, near c' = c) and large (direct);
# far ends at the |w| = W cut and at a kinematic end inside the Gaussian (the subtracted tail);
# the peak u_c just outside the range (the subtracted near part)
PAIRS = [(1.0, 1.5, 0.2), (1.5, 1.0, 0.2), (5.0, 5.01, 0.95), (5.0, 4.99, 0.95), (4.0, 6.0, 1.0),
         (4.5, 4.52, 1.0), (1.814, 2.906, 0.375), (7.0, 9.0, 1.8)]


@pytest.mark.parametrize("c, cp, a", PAIRS)
def test_gauss_pieces_against_quadrature(c, cp, a):
    A, b, C, pieces = _pieces(c, cp, a)
    p = fg.gain_profile_coefficients(a, *GAS)
    used = 0
    for k, (lo, hi, Y, y0) in enumerate(pieces):
        if not (hi > lo and Y >= grid.Y_GAUSS and Y > y0 and (y0 == 0 or (y0 <= grid.Y_NEAR and y0 * y0 <= C))):
            continue                # not a piece for the rule (gain_matrices keeps it on Gauss–Legendre)
        used += 1
        mark = [np.zeros((1, 1), bool), np.zeros((1, 1), bool)]
        mark[k][0, 0] = True
        arr = lambda v: np.full((1, 1), v)
        seg, s0, s1 = grid._gauss_pieces(mark, (arr(y0),) * 2, (arr(Y),) * 2, arr(A), arr(C), b,
                                         np.array([[c]]), arr(cp), p)
        assert list(seg) == [0]
        for l, s in ((0, s0[0]), (1, s1[0])):
            ref = _quad(c, cp, a, lo, hi, l)
            assert abs(s - ref) <= 1e-11 * abs(_quad(c, cp, a, pieces[0][0], pieces[1][1], 0)), (k, l, s, ref)
    assert used >= 1


@pytest.mark.parametrize("alpha, mu, omega", [(0.7, 0.125, 0.5), (0.9, 0.001, 0.3), (0.8, 8.0, 1.5), (0.5, 20.0, 1.0)])
def test_gain_matrices_converged_rule(alpha, mu, omega):
    """The kernel matrices with the default u rule outside MID_A (Gauss–Hermite pieces, q = Q_WIDE)
    against Gauss–Legendre in ln u alone with 160 nodes (the rule before the Gauss–Hermite
    pieces, converged), row sums relative to the loss rate."""
    coef, z = background(alpha, 0.0)
    s = float(collision_scale(omega, 0.0))
    a = (1 + alpha) / (1 + mu)
    th = grid.thermal_speed(alpha, mu, s, z)
    g = mapped_grid(40, 2.5 * th, 10 * th)
    assert not grid.MID_A[0] <= a <= grid.MID_A[1]
    new = grid.gain_matrices(g, a, coef, 24, grid.Q_WIDE)
    mid = grid.MID_A
    try:
        grid.MID_A = (0.0, math.inf)            # the Gauss–Legendre rule everywhere
        ref = grid.gain_matrices(g, a, coef, 24, 160)
    finally:
        grid.MID_A = mid
    nu = grid.loss_rate(g.c, coef)
    for G, R in zip(new, ref):
        assert np.max(np.abs(G - R).sum(axis=1) / nu) < 1e-8


@pytest.mark.parametrize("alpha, mu, omega", [(0.9, 1.0, 1.0), (0.7, 0.125, 0.5), (0.8, 8.0, 1.5)])
def test_error_estimate_against_finer_grid(alpha, mu, omega):
    """The two-grid estimate bounds the distance to a much finer grid (n = 80, m = 48, q = 32)."""
    r = exact.diffusion(alpha, mu, omega, rtol=1e-6, full_output=True)
    f = exact.diffusion(alpha, mu, omega, n=80, m=48, q=32, refine=0, full_output=True)
    assert r["status"] == 0 and f["status"] == 0
    dev = max(abs(r["dstar"] / f["dstar"] - 1), abs(r["gamma"] / f["gamma"] - 1))
    assert dev <= max(r["error"], 1e-10) and r["error"] <= 1e-6


def test_first_grid_without_slowest_mode():
    """rtol given: the first grid's slowest mode is skipped; the answer (the finer grid's, its
    τ_v and the two-grid error) is the one of the path that computes it on both grids."""
    coef, z = background(0.9, 0.0)
    s = float(collision_scale(1.0, 0.0))
    g = exact.grid_options()
    lazy = grid.diffusion_point(0.9, 1.0, s, coef, z, g, rtol=1e-6)
    eager = grid.diffusion_point(0.9, 1.0, s, coef, z, g, rtol=1e-6, lazy=False)
    for k in ("dstar", "gamma", "tau_v", "error", "status"):
        assert getattr(lazy, k) == getattr(eager, k)
    assert np.isfinite(lazy.tau_v) and lazy.tau_v > 0


def test_barycentric_interpolates():
    """The two-product barycentric formula is exact for a polynomial in x of degree < n (x = c/(L + c),
    the grid's variable), and takes a node's value on a node."""
    g = mapped_grid(40, 1.0, 12.0)
    f = lambda c: (lambda x: 1 - 3 * x**2 + 5 * x**17 - 2 * x**39)(c / (1.0 + c))
    c = np.concatenate([np.linspace(0.0, 12.0, 501), g.c[[0, 7, 39]]])
    assert np.max(np.abs(g.interpolate(f(g.c), c) - f(c))) < 1e-12
    v = barycentric(f(g.c), g.x[[3, 9]], g.x, g.lam)
    assert np.array_equal(v, f(g.c)[[3, 9]])


def test_one_thread_sets_and_restores():
    """blas.one_thread: one OpenBLAS thread inside (nested too), the previous count after; where
    no OpenBLAS control is found it does nothing (and the solver answers the same)."""
    from tracerdiff.numerics import blas
    ctl = blas.controls()
    if ctl is None:
        pytest.skip("no OpenBLAS thread control in this NumPy")
    get, put = ctl
    before = get()
    put(2)
    try:
        with blas.one_thread():
            assert get() == 1
            with blas.one_thread():
                assert get() == 1
            assert get() == 1
        assert get() == 2
    finally:
        put(before)

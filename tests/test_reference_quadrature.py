"""Validation of derive/reference/quadrature.py against hand-derived closed forms.

Notation: s = theta + beta2, b = theta*beta2/s, and the change of variables
(paper eq. b11, generalised to beta2 != 1)

    x = v1 - v2,   y = theta v1 + beta2 v2,   d^3v1 d^3v2 = s^-3 d^3x d^3y,
    theta v1^2 + beta2 v2^2 = b x^2 + y^2/s,
    v1 = (y + beta2 x)/s,   v2 = (y - theta x)/s.

Elementary integrals used below (all by hand):

 (G1) int d^3y exp(-y^2/s) = (pi s)^{3/2};  <y_i y_j> = (s/2) delta_ij,
      odd moments of y vanish.
 (G2) int d^3x |x|^m exp(-b x^2) = 4 pi int_0^inf r^{m+2} e^{-b r^2} dr
                                  = 2 pi Gamma((m+3)/2) b^{-(m+3)/2};
      m = 1: 2 pi b^-2,  m = 3: 4 pi b^-3,  m = 5: 12 pi b^-4.
 (H1) hemisphere, c = sigma.ghat, dsigma = dc dphi:
      int dsigma Theta(c) c^k = 2 pi int_0^1 c^k dc = 2 pi/(k+1).
 (H2) int dsigma Theta(c) c^2 sigma = ghat * 2 pi int_0^1 c^3 dc = (pi/2) ghat
      (the transverse part averages to zero over the azimuth).
"""

import math
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from derive.reference.quadrature import (  # noqa: E402
    collision_moment_montecarlo,
    collision_moment_quadrature,
    halfrange_gauss_rule,
    quadrature_node_counts,
)

PI = math.pi


def dot(u, w):
    return np.einsum("...k,...k->...", u, w)


def one(v):
    return np.ones(v.shape[:-1])


def sq(v):
    return dot(v, v)


def ident(v):
    return v


def relerr(q, c):
    return abs(q - c) / abs(c)


# ---------------------------------------------------------------------------
# building blocks
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("N", [1, 2, 5, 8, 12, 20])
def test_halfrange_rule_exact_on_all_powers(N):
    # int_0^inf rho^(m+2) exp(-rho^2) d rho = Gamma((m+3)/2)/2, odd m included.
    x, w = halfrange_gauss_rule(N)
    assert np.all(x > 0) and np.all(w > 0)
    for m in range(2 * N):
        exact = math.gamma((m + 3) / 2) / 2
        assert abs(np.sum(w * x**m) - exact) <= 1e-13 * exact, m
    # and it is a genuine N-point Gauss rule: not exact at degree 2N
    if N <= 8:
        m = 2 * N
        exact = math.gamma((m + 3) / 2) / 2
        assert abs(np.sum(w * x**m) - exact) > 1e-10 * exact


def test_node_counts():
    d = quadrature_node_counts()  # default degree 14
    assert d["nh"] == 8 and d["nr"] == 8 and d["nt"] == 8 and d["nphis"] == 15
    assert d["psi_evaluations"] < 7e7


# ---------------------------------------------------------------------------
# 1. psi = 1  ->  I = 0
# ---------------------------------------------------------------------------
def test_psi_constant_gives_zero():
    P1 = lambda v: 1 + v[..., 0] ** 2 * v[..., 1]  # noqa: E731
    P2 = lambda v: 2 - v[..., 2] + sq(v)  # noqa: E731
    psi = lambda v: 3.0 * np.ones(v.shape[:-1])  # noqa: E731
    q = collision_moment_quadrature(psi, P1, P2, theta=0.7, a=1.3, beta2=1.4, n=6)
    # natural scale: the loss term alone, pi * int int e |g| * 3 (P1=P2=1),
    # = 3 * 2 pi^{7/2} s^{-3/2} b^{-2} by (G1),(G2) -- just an order of magnitude
    s, b = 2.1, 0.7 * 1.4 / 2.1
    scale = 3 * 2 * PI**3.5 * s**-1.5 * b**-2
    assert abs(q) < 1e-13 * scale
    m, e = collision_moment_montecarlo(psi, P1, P2, theta=0.7, a=1.3, beta2=1.4,
                                       samples=10**4)
    assert m == 0.0 and e == 0.0


# ---------------------------------------------------------------------------
# 2. psi = v^2, P1 = P2 = 1  (energy moment)
# ---------------------------------------------------------------------------
# v1''^2 - v1^2 = -2a (sigma.g)(sigma.v1) + a^2 (sigma.g)^2, so with (H1),(H2)
#   int dsigma Theta (sigma.g)[...] = -2a g^2 (pi/2) ghat.v1 + a^2 g^3 (2pi/4)
#                                   = -a pi g (g.v1) + (pi/2) a^2 g^3.
# Gaussian integrals, with g.v1 = (x.y + beta2 x^2)/s (x.y drops by parity):
#   J1 = int int e |g|(g.v1) = s^-3 (pi s)^{3/2} (beta2/s) 4 pi b^-3
#      = 4 pi^{5/2} beta2 s^{-5/2} b^-3,
#   J2 = int int e |g|^3     = 4 pi^{5/2} s^{-3/2} b^-3.
#   I = -a pi J1 + (pi/2) a^2 J2 = 2 pi^{7/2} a (a - 2 beta2/s) s^{3/2}/(theta beta2)^3.
# (Vanishes at a = 2 beta2/s = 2 mu21: elastic, equal temperatures.)
def energy_closed_form(theta, a, beta2=1.0):
    s = theta + beta2
    return 2 * PI**3.5 * a * (a - 2 * beta2 / s) * s**1.5 / (theta * beta2) ** 3


@pytest.mark.parametrize("theta", [0.05, 1.0, 20.0])
@pytest.mark.parametrize("a", [0.3, 1.7])
@pytest.mark.parametrize("beta2", [1.0, 0.4])
def test_energy_moment_closed_form(theta, a, beta2):
    q = collision_moment_quadrature(sq, one, one, theta=theta, a=a, beta2=beta2, n=2)
    assert relerr(q, energy_closed_form(theta, a, beta2)) < 1e-13
    # default (degree-14) rule gives the same
    if beta2 == 1.0 and a == 0.3 and theta == 1.0:
        q14 = collision_moment_quadrature(sq, one, one, theta=theta, a=a)
        assert relerr(q14, energy_closed_form(theta, a)) < 1e-13


# ---------------------------------------------------------------------------
# 5. momentum transfer: psi = v, P1 = v (vectors), P2 = 1
# ---------------------------------------------------------------------------
# P1.[psi(v1'') - psi(v1)] = -a (sigma.g)(sigma.v1); with (H2)
#   I = -a (pi/2) int int e |g| (g.v1) = -a (pi/2) J1
#     = -2 a pi^{7/2} beta2 s^{-5/2} b^-3 = -2 a pi^{7/2} beta2 s^{1/2}/(theta beta2)^3.
def momentum_closed_form(theta, a, beta2=1.0):
    s = theta + beta2
    return -2 * a * PI**3.5 * beta2 * s**0.5 / (theta * beta2) ** 3


@pytest.mark.parametrize("theta", [0.05, 1.0, 20.0])
@pytest.mark.parametrize("a", [0.3, 1.7])
@pytest.mark.parametrize("beta2", [1.0, 2.5])
def test_momentum_transfer_closed_form(theta, a, beta2):
    q = collision_moment_quadrature(ident, ident, one, theta=theta, a=a, beta2=beta2, n=2)
    assert relerr(q, momentum_closed_form(theta, a, beta2)) < 1e-13


# ---------------------------------------------------------------------------
# nu_b integral of the paper, eqs. (b9)-(b12): psi = v, P1 = v (theta v^2 - 5/2),
# P2 = 1 + (c2/4)(v^4 - 5 v^2 + 15/4), beta2 = 1.  As above
#   I = -a (pi/2) K,  K = int int e |g| (theta v1^2 - 5/2)(g.v1) P2(v2).
# c2 = 0 part by hand (beta2 = 1, s = 1+theta, b = theta/s): averaging over y,
#   (theta v1^2 - 5/2)(g.v1) -> theta/s^3 [x^2 <y^2> + 2<(x.y)^2> + x^4] - 5x^2/(2s)
#                             = -(5/2) x^2/s^2 + theta x^4/s^3,
#   K0 = pi^{3/2} s^{-3/2} [-(5/2)(4 pi b^-3)/s^2 + theta 12 pi b^-4/s^3]
#      = pi^{5/2} s^{-3/2} (s/theta^3)(-10 + 12) = 2 pi^{5/2} theta^-3 (1+theta)^{-1/2}.
# The c2 factor [1 + (3/16) c2 (theta/(1+theta))^2] is the published result (b12)
# (nu_b* = theta^{3/2} K mu12 (1+alpha)(sigma12/sigma2)^2 / (3 pi^2)).
@pytest.mark.parametrize("theta,c2,a", [(0.7, 0.0, 1.1), (0.7, 0.3, 1.1), (2.5, -0.4, 0.6)])
def test_paper_nu_b_integral(theta, c2, a):
    P1 = lambda v: v * (theta * sq(v) - 2.5)[..., None]  # noqa: E731
    P2 = lambda v: 1 + c2 / 4 * (sq(v) ** 2 - 5 * sq(v) + 15 / 4)  # noqa: E731
    q = collision_moment_quadrature(ident, P1, P2, theta=theta, a=a, n=8, n_psi=1)
    K = 2 * PI**2.5 * theta**-3 * (1 + theta) ** -0.5
    K *= 1 + 3 / 16 * c2 * (theta / (1 + theta)) ** 2
    assert relerr(q, -a * PI / 2 * K) < 1e-13


# ---------------------------------------------------------------------------
# elastic equilibrium: for ANY psi, I = 0 when P1 = P2 = 1 and a = 2 beta2/s.
# Reason: exp(-theta v^2), exp(-beta2 v^2) are Maxwellians of masses m1, m2 at
# one temperature (theta = m1/2T, beta2 = m2/2T), a = 2 mu21 = 2 m2/(m1+m2) is
# an elastic collision, J12[f1,f2] = 0, and I is its weak form (b7).
# Degree-12 psi, all components mixed, odd and even parts.
# ---------------------------------------------------------------------------
def psi12(v):
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    r2 = x * x + y * y + z * z
    r4 = r2 * r2
    x2, y2, z2 = x * x, y * y, z * z
    return (0.3 * x2 * x2 * x * y2 * y * z2 * z2
            + r4 * r4 * r4
            - 2 * x * y2 * z2 * z * r4 * r2
            + z2 * z2 * z2 * z2 * z2 * z * x
            + 1.5 * x2 - y + 0.7)


@pytest.mark.parametrize("theta,beta2", [(1.0, 1.0), (0.3, 2.0), (5.0, 0.5)])
def test_elastic_equilibrium_zero_degree12(theta, beta2):
    a_el = 2 * beta2 / (theta + beta2)
    q = collision_moment_quadrature(psi12, one, one, theta=theta, beta2=beta2, a=a_el, n=12)
    scale = abs(collision_moment_quadrature(psi12, one, one, theta=theta, beta2=beta2,
                                            a=0.5 * a_el, n=12))
    assert scale > 0
    assert abs(q) < 1e-12 * scale


# ---------------------------------------------------------------------------
# 3. Monte Carlo vs quadrature, degree-8 vector case
# ---------------------------------------------------------------------------
def test_montecarlo_agrees():
    P1 = lambda v: v * (1 + v[..., 0] * v[..., 1])[..., None]  # noqa: E731  deg 3
    psi = lambda v: v * sq(v)[..., None] + np.array([0.0, 1.0, 0.0]) * v[..., 2:3] ** 2  # noqa: E731  deg 3
    P2 = lambda v: 1 + v[..., 2] ** 2 - 0.5 * v[..., 0]  # noqa: E731  deg 2
    kw = dict(theta=1.3, beta2=0.8, a=0.9)
    q = collision_moment_quadrature(psi, P1, P2, n=8, **kw)
    m, e = collision_moment_montecarlo(psi, P1, P2, samples=10**6, seed=0, **kw)
    assert 0 < e < 0.05 * abs(q)
    assert abs(m - q) < 4 * e
    # and the MC reproduces a closed form too (energy moment)
    m, e = collision_moment_montecarlo(sq, one, one, theta=1.0, a=1.7, samples=4 * 10**5, seed=1)
    assert abs(m - energy_closed_form(1.0, 1.7)) < 4 * e


# ---------------------------------------------------------------------------
# 4. exactness: increasing n does not change a degree-12 result
# ---------------------------------------------------------------------------
def test_degree12_exactness_in_n():
    def P1(v):  # vector, degree 4
        x, y, z = v[..., 0], v[..., 1], v[..., 2]
        return np.stack([x * y * z + 1, z * z * x - y, y * y * y + x * z * z * z], axis=-1)

    def P2(v):  # degree 3
        x, y, z = v[..., 0], v[..., 1], v[..., 2]
        return 1 + x * y * z - 0.5 * z + y * y

    def psi(v):  # vector, degree 5
        x, y, z = v[..., 0], v[..., 1], v[..., 2]
        r2 = x * x + y * y + z * z
        return np.stack([x * r2 * r2, y * z * x * x * z + 0.2, z * z * z - x * y * r2 * z], axis=-1)

    kw = dict(theta=0.8, beta2=1.3, a=1.2)
    ref = collision_moment_quadrature(psi, P1, P2, n=12, **kw)
    for n, n_psi in [(12, 5), (14, 7), (16, 5)]:
        q = collision_moment_quadrature(psi, P1, P2, n=n, n_psi=n_psi, **kw)
        assert relerr(q, ref) < 1e-12, (n, n_psi)
    # the test is sensitive: an under-resolved rule is visibly off
    q_low = collision_moment_quadrature(psi, P1, P2, n=8, n_psi=3, **kw)
    assert relerr(q_low, ref) > 1e-6

"""Independent numerical reference for the collision moments of Garzo & Montanero.

This module evaluates, by brute-force product quadrature (and by plain Monte
Carlo), the defining integral of Appendix B, eqs. (b7)-(b8) of the paper:

    I = int d^3v1 int d^3v2  P1(v1) exp(-theta v1^2) P2(v2) exp(-beta2 v2^2)
          int dsigma  Theta(sigma.g) (sigma.g) [psi(v1'') - psi(v1)],

    g = v1 - v2,     v1'' = v1 - a (sigma.g) sigma,

with the sigma integral over the full unit sphere (solid angle, no pi
normalisation).  In the physics a = mu21 (1 + alpha12); here a is any real.

It deliberately shares NO code and NO reduction trick with the symbolic engine
(no rotation to sigma = z, no 1-D moment tables): every one of the eight
integration dimensions is done numerically with rules that are exact for the
polynomial x Gaussian integrands that occur.

Only NumPy (its Gauss-Hermite and Gauss-Legendre rules) and the standard library (``decimal`` for one
high-precision recurrence) are used.

Quadrature layout (``n`` = total polynomial degree deg P1 + deg P2 + deg psi
for which the result is exact up to rounding):

* change of variables (eq. b11 generalised) x = v1 - v2, y = theta v1 + beta2 v2,
  s = theta + beta2, d^3v1 d^3v2 = s^-3 d^3x d^3y and
  theta v1^2 + beta2 v2^2 = b x^2 + y^2 / s  with b = theta beta2 / s;
  v1 = (y + beta2 x)/s, v2 = (y - theta x)/s.
* y: tensor-product Gauss-Hermite, y = sqrt(s) u, ceil((n+1)/2) nodes per axis
  (integrand is a polynomial of degree <= n in y).
* x = r xhat: radial rule for weight rho^2 exp(-rho^2) on [0, inf) (rho =
  sqrt(b) r), built by Golub-Welsch from exact moments Gamma((k+3)/2)/2 via the
  Chebyshev algorithm in 100-digit decimal arithmetic.  It is a genuine Gauss
  rule in rho, exact for rho^m, 0 <= m <= 2N-1, odd m included (odd powers of
  |x| do occur after the sigma integral).  N = ceil((n+2)/2) since the degree
  in r is <= n+1.
* xhat on the sphere: Gauss-Legendre in cos(theta_x) x uniform azimuth,
  exact for spherical polynomials of degree <= n+1.
* sigma on the hemisphere sigma.xhat > 0, in an orthonormal frame
  (xhat, e_theta, e_phi) around each xhat: sigma = c xhat + sqrt(1-c^2)
  (cos phi e_theta + sin phi e_phi), dsigma = dc dphi.  Uniform azimuth with
  n+1 nodes (trigonometric degree <= deg psi).  After the azimuthal average the
  c-integrand is c * P(c^2) with deg P <= deg psi (the factor c is sigma.xhat),
  so we put t = c^2 and use Gauss-Legendre in t on (0, 1) with ceil((n+1)/2)
  nodes: int_0^1 dc c P(c^2) = (1/2) int_0^1 P(t) dt.
"""

from __future__ import annotations

import math
from decimal import Decimal, localcontext
from functools import lru_cache

import numpy as np
from numpy.polynomial.hermite import hermgauss as roots_hermite
from numpy.polynomial.legendre import leggauss as roots_legendre

__all__ = [
    "collision_moment_quadrature",
    "laguerre",
    "collision_moment_montecarlo",
    "halfrange_gauss_rule",
    "quadrature_node_counts",
    "DEFAULT_DEGREE",
]

DEFAULT_DEGREE = 14

# pi to 110 significant digits (for the decimal moment computation).
_PI_STR = (
    "3.14159265358979323846264338327950288419716939937510"
    "58209749445923078164062862089986280348253421170679821480865"
)

# Max number of points at which psi(v1'') is evaluated in one NumPy call.
_CHUNK = 1 << 20


def laguerre(k: int, alpha: float, x):
    """L_k^{(alpha)}(x) by the three-term recurrence (the Sonine polynomials of the test
    functions, evaluated here without the engine's coefficient tables)."""
    x = np.asarray(x, dtype=float)
    prev, cur = np.zeros_like(x), np.ones_like(x)
    for n in range(k):
        prev, cur = cur, ((2 * n + 1 + alpha - x) * cur - (n + alpha) * prev) / (n + 1)
    return cur


# ----------------------------------------------------------------------------
# 1-D rules
# ----------------------------------------------------------------------------
@lru_cache(maxsize=None)
def halfrange_gauss_rule(N: int):
    """Gauss rule for int_0^inf rho^2 exp(-rho^2) f(rho) d rho, N nodes.

    Exact for f = rho^m, m = 0..2N-1.  Recurrence coefficients from the exact
    moments mu_k = Gamma((k+3)/2)/2 by the (ordinary) Chebyshev algorithm in
    100-digit decimal arithmetic (the Hankel problem is ill-conditioned, the
    extra digits absorb that), then Golub-Welsch in float64 (well conditioned).
    Returns (nodes, weights) as float arrays.
    """
    if N < 1:
        raise ValueError("N >= 1 required")
    with localcontext() as ctx:
        ctx.prec = 100 + 4 * N
        pi = Decimal(_PI_STR)
        mom = [None] * (2 * N)
        mom[0] = pi.sqrt() / 4  # Gamma(3/2)/2
        if 2 * N > 1:
            mom[1] = Decimal(1) / 2  # Gamma(2)/2
        for k in range(2, 2 * N):
            mom[k] = mom[k - 2] * Decimal(k + 1) / 2  # Gamma(z+1) = z Gamma(z)
        alpha = [Decimal(0)] * N
        beta = [Decimal(0)] * N
        sig_prev = [Decimal(0)] * (2 * N)  # sigma_{-1,l}
        sig = list(mom)  # sigma_{0,l}
        alpha[0] = mom[1] / mom[0]
        beta[0] = mom[0]
        for k in range(1, N):
            new = [Decimal(0)] * (2 * N)
            for l in range(k, 2 * N - k):
                new[l] = sig[l + 1] - alpha[k - 1] * sig[l] - beta[k - 1] * sig_prev[l]
            alpha[k] = new[k + 1] / new[k] - sig[k] / sig[k - 1]
            beta[k] = new[k] / sig[k - 1]
            sig_prev, sig = sig, new
        a = np.array([float(v) for v in alpha])
        bsq = np.array([float(v.sqrt()) for v in beta[1:]])
        b0 = float(beta[0])
    J = np.diag(a) + np.diag(bsq, 1) + np.diag(bsq, -1)
    nodes, vecs = np.linalg.eigh(J)
    weights = b0 * vecs[0, :] ** 2
    return nodes, weights


@lru_cache(maxsize=None)
def _sphere_rule(nc: int, nphi: int):
    """Product rule on S^2: Gauss-Legendre in cos(theta) x uniform azimuth.

    Returns (xhat, e_theta, e_phi, weights); exact for polynomials of degree
    <= min(2 nc - 1, nphi - 1) in the Cartesian components of xhat.
    """
    z, wz = roots_legendre(nc)
    phi = (np.arange(nphi) + 0.5) * (2.0 * np.pi / nphi)
    ct = np.repeat(z, nphi)
    st = np.sqrt(1.0 - ct**2)
    ph = np.tile(phi, nc)
    cp, sp = np.cos(ph), np.sin(ph)
    xhat = np.stack([st * cp, st * sp, ct], axis=-1)
    e_th = np.stack([ct * cp, ct * sp, -st], axis=-1)
    e_ph = np.stack([-sp, cp, np.zeros_like(sp)], axis=-1)
    w = np.repeat(wz, nphi) * (2.0 * np.pi / nphi)
    return xhat, e_th, e_ph, w


@lru_cache(maxsize=None)
def _hemisphere_local_rule(nt: int, nphi: int):
    """Hemisphere {c > 0} in local coordinates (c, cos phi, sin phi, weight).

    dsigma = dc dphi.  Nodes c_k = sqrt(t_k) with t_k Gauss-Legendre on (0,1);
    weight for dc is w_k / (2 c_k).  Exact for c * P(c^2), deg P <= 2 nt - 1
    (after an exact azimuthal average, trig degree <= nphi - 1).
    """
    t, wt = roots_legendre(nt)
    t = 0.5 * (t + 1.0)
    wt = 0.5 * wt
    c = np.sqrt(t)
    wc = wt / (2.0 * c)
    phi = np.arange(nphi) * (2.0 * np.pi / nphi)
    C = np.repeat(c, nphi)
    W = np.repeat(wc, nphi) * (2.0 * np.pi / nphi)
    P = np.tile(phi, nt)
    return C, np.cos(P), np.sin(P), W


@lru_cache(maxsize=None)
def _hermite3(nh: int):
    u, w = roots_hermite(nh)
    U = np.stack(np.meshgrid(u, u, u, indexing="ij"), axis=-1).reshape(-1, 3)
    W = (w[:, None, None] * w[None, :, None] * w[None, None, :]).reshape(-1)
    return U, W


# ----------------------------------------------------------------------------
# helpers
# ----------------------------------------------------------------------------
def _evaluate(f, pts):
    """Evaluate callable f on pts of shape (*lead, 3).

    Returns (values, is_vector) with values of shape lead (scalar) or
    (*lead, 3) (vector); constant returns () / (3,) are broadcast.
    """
    lead = pts.shape[:-1]
    out = np.asarray(f(pts), dtype=float)
    if out.shape == lead + (3,):
        return out, True
    if out.shape == lead:
        return out, False
    if out.ndim == 0:
        return np.broadcast_to(out, lead), False
    if out.shape == (3,):
        return np.broadcast_to(out, lead + (3,)), True
    raise ValueError(f"callable returned shape {out.shape} for input {pts.shape}")


def _degree_counts(n: int, n_psi: int | None = None):
    n = int(n)
    n_psi = n if n_psi is None else int(n_psi)
    if n < 0 or n_psi < 0:
        raise ValueError("n, n_psi must be >= 0")
    return dict(
        nh=(n + 2) // 2,  # Gauss-Hermite per axis: 2nh-1 >= n
        nr=(n + 3) // 2,  # radial: 2nr-1 >= n+1
        ncx=(n + 3) // 2,  # xhat polar: 2ncx-1 >= n+1
        nphix=n + 2,  # xhat azimuth: trig degree n+1
        nt=(n_psi + 2) // 2,  # sigma polar in t=c^2: 2nt-1 >= deg psi
        nphis=n_psi + 1,  # sigma azimuth: trig degree deg psi
    )


def quadrature_node_counts(n: int | None = None, n_psi: int | None = None):
    """Node counts used by collision_moment_quadrature for exactness degree n."""
    d = _degree_counts(DEFAULT_DEGREE if n is None else n, n_psi)
    d["outer_points"] = d["nh"] ** 3 * d["nr"] * d["ncx"] * d["nphix"]
    d["sigma_points"] = d["nt"] * d["nphis"]
    d["psi_evaluations"] = d["outer_points"] * d["sigma_points"]
    return d


# ----------------------------------------------------------------------------
# main quadrature
# ----------------------------------------------------------------------------
def collision_moment_quadrature(
    psi, P1, P2, *, theta, a, beta2=1.0, n=None, n_psi=None
) -> float:
    """Product-quadrature value of the collision moment I (see module doc).

    psi, P1, P2: callables on arrays (..., 3) returning (...) scalars or
    (..., 3) vectors.  P1 and psi must both be scalar or both be vector valued
    (then the integrand is the dot product); P2 must be scalar.

    n:     total polynomial degree deg P1 + deg P2 + deg psi for which the
           result is exact up to rounding (default DEFAULT_DEGREE = 14).
    n_psi: optional, degree of psi alone (<= n); only sizes the sigma rule,
           which is the dominant cost.  Default: n (always safe).
    """
    theta = float(theta)
    beta2 = float(beta2)
    a = float(a)
    if theta <= 0 or beta2 <= 0:
        raise ValueError("theta and beta2 must be positive")
    cnt = _degree_counts(DEFAULT_DEGREE if n is None else n, n_psi)

    s = theta + beta2
    b = theta * beta2 / s

    # --- y: Gauss-Hermite, y = sqrt(s) u
    U, WU = _hermite3(cnt["nh"])
    Y = np.sqrt(s) * U  # (Ny, 3)
    WY = WU * s**1.5
    # --- r: half-range Gauss rule in rho = sqrt(b) r
    rho, wrho = halfrange_gauss_rule(cnt["nr"])
    R = rho / np.sqrt(b)
    WR = wrho * b**-1.5
    # --- xhat on the sphere, with a local orthonormal frame
    XH, ETH, EPH, WX = _sphere_rule(cnt["ncx"], cnt["nphix"])
    # --- sigma on the hemisphere about xhat, local coordinates
    SC, SCP, SSP, WS = _hemisphere_local_rule(cnt["nt"], cnt["nphis"])
    SS = np.sqrt(1.0 - SC**2)
    Ny, Nr, Nx, Ns = Y.shape[0], R.shape[0], XH.shape[0], SC.shape[0]

    # outer grid, axis order (xhat, r, y)
    Xvec = XH[:, None, :] * R[None, :, None]  # (Nx, Nr, 3)
    V1 = (Y[None, None, :, :] + beta2 * Xvec[:, :, None, :]) / s  # (Nx,Nr,Ny,3)
    V2 = (Y[None, None, :, :] - theta * Xvec[:, :, None, :]) / s
    Wout = (WX[:, None, None] * WR[None, :, None] * WY[None, None, :]) / s**3

    p1, vec1 = _evaluate(P1, V1)
    p2, vec2 = _evaluate(P2, V2)
    if vec2:
        raise ValueError("P2 must be scalar-valued")
    psi1, vecpsi = _evaluate(psi, V1)
    if vec1 != vecpsi:
        raise ValueError("P1 and psi must both be scalar or both be vector valued")
    pref = Wout * p2  # (Nx, Nr, Ny)

    # sigma vectors per xhat: (Nx, Ns, 3);  sigma.g = r c  (Nr, Ns)
    SIG = (
        SC[None, :, None] * XH[:, None, :]
        + (SS * SCP)[None, :, None] * ETH[:, None, :]
        + (SS * SSP)[None, :, None] * EPH[:, None, :]
    )
    SG = R[:, None] * SC[None, :]
    WSG = SG * WS[None, :]  # weight * (sigma.g), (Nr, Ns)
    # shift v1 - v1'' = a (sigma.g) sigma, independent of y.  Component-major
    # layouts (3, ...) so that the big broadcast subtraction has long inner
    # loops; psi then receives a (..., 3) view (moveaxis, no copy).
    SHIFT_T = np.ascontiguousarray(
        np.moveaxis(a * SG[None, :, :, None] * SIG[:, None, :, :], -1, 0)
    )  # (3, Nx, Nr, Ns)
    V1_T = np.ascontiguousarray(np.moveaxis(V1, -1, 0))  # (3, Nx, Nr, Ny)
    # exact (by the rule) sum_sigma w (sigma.g) = pi r
    sum_wsg = WSG.sum(axis=1)  # (Nr,)

    # chunking: blocks of xhat (and of y if one xhat is already too big)
    per_x = Nr * Ny * Ns
    if per_x <= _CHUNK:
        xstep, ystep = max(1, _CHUNK // per_x), Ny
    else:
        xstep, ystep = 1, max(1, _CHUNK // (Nr * Ns))

    total = 0.0
    for x0 in range(0, Nx, xstep):
        xs = slice(x0, min(Nx, x0 + xstep))
        for y0 in range(0, Ny, ystep):
            ys = slice(y0, min(Ny, y0 + ystep))
            vpp_T = V1_T[:, xs, :, ys, None] - SHIFT_T[:, xs, :, None, :]
            vpp = np.moveaxis(vpp_T, 0, -1)  # (mx, Nr, my, Ns, 3) view
            q, _ = _evaluate(psi, vpp)
            if vec1:
                acc = np.einsum("xrysk,rs->xryk", q, WSG)
                acc -= sum_wsg[None, :, None, None] * psi1[xs, :, ys]
                inner = np.einsum("xryk,xryk->xry", p1[xs, :, ys], acc)
            else:
                acc = np.einsum("xrys,rs->xry", q, WSG)
                acc -= sum_wsg[None, :, None] * psi1[xs, :, ys]
                inner = p1[xs, :, ys] * acc
            total += float(np.sum(pref[xs, :, ys] * inner))
    return total


# ----------------------------------------------------------------------------
# Monte Carlo
# ----------------------------------------------------------------------------
def collision_moment_montecarlo(
    psi, P1, P2, *, theta, a, beta2=1.0, samples=10**6, seed=0
):
    """Plain Monte Carlo estimate of I.  Returns (mean, standard_error).

    v1 ~ density (theta/pi)^{3/2} exp(-theta v^2) (normal, variance 1/(2 theta)
    per component), v2 likewise with beta2, sigma uniform on S^2; the estimator
    is (pi/theta)^{3/2} (pi/beta2)^{3/2} 4 pi * P1 P2 Theta(sigma.g)(sigma.g)
    [psi(v1'') - psi(v1)].
    """
    theta = float(theta)
    beta2 = float(beta2)
    a = float(a)
    rng = np.random.default_rng(seed)
    norm = (np.pi / theta) ** 1.5 * (np.pi / beta2) ** 1.5 * 4.0 * np.pi
    chunk = 1 << 18
    s1 = 0.0
    s2 = 0.0
    done = 0
    while done < samples:
        m = min(chunk, samples - done)
        v1 = rng.normal(scale=np.sqrt(0.5 / theta), size=(m, 3))
        v2 = rng.normal(scale=np.sqrt(0.5 / beta2), size=(m, 3))
        sig = rng.normal(size=(m, 3))
        sig /= np.linalg.norm(sig, axis=1, keepdims=True)
        g = v1 - v2
        sg = np.einsum("mk,mk->m", sig, g)
        hit = np.where(sg > 0.0, sg, 0.0)
        vpp = v1 - (a * sg)[:, None] * sig
        p1, vec1 = _evaluate(P1, v1)
        p2, vec2 = _evaluate(P2, v2)
        if vec2:
            raise ValueError("P2 must be scalar-valued")
        d1, vq = _evaluate(psi, vpp)
        d0, _ = _evaluate(psi, v1)
        if vec1 != vq:
            raise ValueError("P1 and psi must both be scalar or both be vector valued")
        diff = d1 - d0
        if vec1:
            core = np.einsum("mk,mk->m", p1, diff)
        else:
            core = p1 * diff
        est = norm * p2 * hit * core
        s1 += float(np.sum(est))
        s2 += float(np.sum(est * est))
        done += m
    mean = s1 / samples
    var = max(s2 / samples - mean * mean, 0.0) * samples / max(samples - 1, 1)
    return mean, math.sqrt(var / samples)

"""The homogeneous cooling state: γ = T1/T from the cooling condition ζ1 = ζ2, (c11).

First Sonine approximation of the paper: c2 of (2.15) for the gas, c1 of (c10) for the
impurity, ζ1 of (c1)-(c4) with both linear; the kernels are emitted by `python -m derive`
into generated/_kernels.py.  The θ = μ/γ root is found by a vectorized safeguarded Newton
iteration with per-point status (NO_ROOT, POLE, NOT_CONVERGED).
"""
import numpy as np

from generated import _kernels as kernels

from ._inputs import _inputs, _out, _packing, _restitution
from .status import NO_ROOT, NOT_CONVERGED, OK, POLE, Result

_EPS = np.finfo(float).eps
_SQRT_PI = np.sqrt(np.pi)


def _gas(alpha22, phi, sonine):
    c2 = kernels.c2_hcs(alpha22) if sonine else np.zeros_like(alpha22)
    zeta = kernels.chi22(phi) * kernels.zeta_star_dilute(alpha22, c2)
    return c2, zeta


def _zeta1(theta, mu, alpha, c2, sonine):
    if sonine:
        return kernels.zeta1_hcs(theta, mu, alpha, c2)
    return kernels.zeta1_gaussian(theta, mu, alpha)


_WINDOW = 4.0**60         # θ is sought in [μ/_WINDOW, μ·_WINDOW]: γ of heavy impurities grows like μ³
_TOL = 4 * _EPS           # relative step (or bracket width) at which θ is converged


def _theta_guess(mu, alpha, target, steps=3):
    """Starting value: the root θ of the Gaussian cooling condition λ10(θ) = target, (c2) with
    c1 = c2 = 0.  With a = μ21(1+α), B = a(1+θ) − 2 and τ = 3 target/(4√π a), λ10 = target reads
    B²(B + 2) = τ²(B + 2 − a), a cubic that changes sign on (a − 2, 0) (positive at a − 2,
    negative at 0); `steps` safeguarded Newton steps (bisection when a step leaves the
    bracket) from its small-τ root B ≈ −τ √((2 − a)/2) approximate that root, and
    θ = (B + 2 − a)/a.  Only a guess: the solve does not depend on it for its accuracy.
    (τ = 0, the elastic gas: B = 0 and θ = (1 − α + 2μ)/(1 + α), = μ exactly at α = 1.)"""
    a = (alpha + 1.0) / (mu + 1.0)
    two_a = ((1.0 - alpha) + 2.0 * mu) / (mu + 1.0)           # 2 − a without cancellation
    tau2 = (0.75 * target / (_SQRT_PI * a)) ** 2
    lo, hi = -two_a, np.zeros_like(a)
    b = np.maximum(-np.sqrt(tau2 * two_a * 0.5), 0.5 * lo)
    for _ in range(steps):
        p = b * b * (b + 2.0) - tau2 * (b + two_a)
        dp = b * (3.0 * b + 4.0) - tau2
        neg = p < 0                                             # p > 0 left of the root
        hi = np.where(neg, b, hi)
        lo = np.where(neg, lo, b)
        with np.errstate(divide="ignore", invalid="ignore"):
            nb = b - p / dp
        b = np.where((nb > lo) & (nb < hi), nb, 0.5 * (lo + hi))
    theta = (b + two_a) / a
    return np.clip(theta, mu / _WINDOW, mu * _WINDOW)


def _solve_theta(mu, alpha, c2, target, sonine, maxiter=200):
    """Root θ of ζ1(θ)/(n2σ12²v0) = target, the cooling condition (c11); vectorized.

    Safeguarded Newton from the root of the Gaussian condition (`_theta_guess`; the exact root
    in the elastic limit), on the points still active only (the state arrays are compacted as
    points converge).  Every evaluation also narrows a bracket lo < θ* < hi (ζ1 − target > 0
    to the left of the root, < 0 to the right; lo = 0, hi = inf while unknown).  A Newton step
    is taken when ζ1' < 0, it stays inside the bracket and changes θ by less than 75 %;
    otherwise (rare after the first step, handled on that subset only) θ moves by a factor 4
    towards the root while one side of the bracket is unknown (this is the bracket search),
    and to the geometric mean of the bracket once both sides are known (bisection).
    Converged: the Newton step is ≤ 4 eps θ (or its predicted successor is, from the quadratic
    rate of the last two steps), or the bracket is that narrow, or the residual is exactly 0.
    Status per point: NO_ROOT when the search leaves [μ 4^-60, μ 4^60] without a sign change,
    POLE when the bracket closed on a sign change of c1's denominator (a pole, not a root),
    NOT_CONVERGED after maxiter steps.
    """
    n = mu.size
    theta = np.full(n, np.nan)
    status = np.full(n, NOT_CONVERGED, dtype=np.int8)
    idx = np.arange(n)
    th = _theta_guess(mu, alpha, target)
    m, al, cc, tg = mu, alpha, c2, target
    lo, hi = np.zeros(n), np.full(n, np.inf)
    last = np.zeros(n)                        # previous Newton step / θ (0: not a Newton step)
    pole_lo, pole_hi, pole_idx = [], [], []
    for _ in range(maxiter):
        if idx.size == 0:
            break
        f, df = _zeta1(th, m, al, cc, sonine)
        f -= tg
        pos = f > 0
        lo = np.where(pos, th, lo)
        hi = np.where(pos, hi, th)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            new = th - f / df
            step = np.abs(new - th) / th
            # Inside the bracket, the factor-4 limit and the window [μ 4^-60, μ 4^60].
            inside = (df < 0) & (new > np.maximum(lo, np.maximum(0.25 * th, m * (1 / _WINDOW)))) \
                & (new < np.minimum(hi, np.minimum(4.0 * th, m * _WINDOW)))
            # Quadratic convergence: the next step would be about step^3/last^2.
            done = inside & ((step <= _TOL) | ((step <= 1e-6) & (step * step * step <= _TOL * last * last)))
        zero = f == 0
        done |= zero
        result = np.where(zero, th, new)
        code = np.zeros(idx.size, dtype=np.int8)          # OK
        rare = np.nonzero(~(inside | zero))[0]
        if rare.size:
            t, l, h = th[rare], lo[rare], hi[rare]
            tmin, tmax = m[rare] / _WINDOW, m[rare] * _WINDOW
            known = (l > 0) & (h < np.inf)
            with np.errstate(invalid="ignore", over="ignore"):
                nr = np.where(known, np.sqrt(l * h), np.where(pos[rare], 4.0 * t, 0.25 * t))
            # Out of the window without a sign change: NO_ROOT once θ already sits on its edge.
            no_root = ~known & ((nr < tmin) | (nr > tmax)) & ((t <= tmin) | (t >= tmax))
            closed = known & (h - l <= _TOL * t)
            new[rare] = np.clip(nr, tmin, tmax)
            result[rare] = np.where(pos[rare], h, l)
            code[rare] = np.where(no_root, NO_ROOT, OK)
            done[rare] = no_root | closed
            if sonine and closed.any():
                pole_idx.append(idx[rare[closed]])
                pole_lo.append(l[closed])
                pole_hi.append(h[closed])
        last = np.where(inside, step, 0.0)
        if done.any():
            theta[idx[done]] = result[done]
            status[idx[done]] = code[done]
            keep = ~done
            idx, th, m, al, cc, tg = idx[keep], new[keep], m[keep], al[keep], cc[keep], tg[keep]
            lo, hi, last = lo[keep], hi[keep], last[keep]
        else:
            th = new
    if sonine and pole_idx:
        # A bracket that closed on a sign change of c1's denominator is a pole, not a root.
        i = np.concatenate(pole_idx)
        l, h = np.concatenate(pole_lo), np.concatenate(pole_hi)
        d_lo = kernels.c1_denominator(l, mu[i], alpha[i])
        d_hi = kernels.c1_denominator(h, mu[i], alpha[i])
        status[i[np.sign(d_lo) != np.sign(d_hi)]] = POLE
    theta[status != OK] = np.nan
    return theta, status


def _hcs(al, mu_, om, al22, ph, sonine, equipartition):
    """γ, θ, c1, c2, ζ* (with χ22) and the flags of the impurity HCS."""
    shape = al.shape
    al, mu_, om, al22, ph = (np.ravel(x) for x in (al, mu_, om, al22, ph))
    s12 = (1.0 + om) / 2.0
    c2, zeta = _gas(al22, ph, sonine)
    chi12 = kernels.chi12(ph, om)
    if equipartition:
        theta = mu_.copy()
        status = np.zeros(mu_.size, dtype=np.int8)
    else:
        target = zeta / (chi12 * s12**2)
        theta, status = _solve_theta(mu_, al, c2, target, sonine)
    c1 = kernels.c1_hcs(theta, mu_, al, c2) if sonine else np.zeros_like(theta)
    gamma = mu_ / theta
    pack = dict(mu=mu_, s12=s12, alpha=al, chi12=chi12)
    return shape, gamma, theta, c1, c2, zeta, status, pack


def temperature_ratio(alpha, mu, omega, *, alpha22=None, phi=0.0, sonine_corrections=True,
                      full_output=False):
    """γ = T1/T from ζ1 = ζ2 (c11) with c1 of (c10) and c2 of (2.15).

    NaN with status NO_ROOT / POLE / NOT_CONVERGED where no physical root exists.
    """
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    shape, gamma, theta, c1, c2, zeta, status, _ = _hcs(al, mu_, om, al22, ph, sonine_corrections, False)
    if not full_output:
        return _out(gamma.reshape(shape), scalar)
    return _result(shape, scalar, gamma, status, gamma, c1, c2, zeta)


def _result(shape, scalar, value, status, gamma, c1, c2, zeta):
    r = lambda x: _out(np.reshape(x, shape), scalar)
    return Result(r(value), r(status), r(gamma), r(c1), r(c2), r(zeta))



def c2(alpha22):
    """c2(α22) of (2.15)."""
    return kernels.c2_hcs(_restitution("alpha22", alpha22))[()]


def zeta_star(alpha22, *, phi=0.0, sonine_corrections=True):
    """ζ* = ζ/ν0 of (3.21), times χ22 of (5.1) for phi > 0."""
    a = _restitution("alpha22", alpha22)
    c2_, z = _gas(np.asarray(a, dtype=float), _packing(phi), sonine_corrections)
    return z[()]


def c1(alpha, mu, omega, *, alpha22=None, phi=0.0):
    """c1 of (c10) at the HCS temperature ratio."""
    return temperature_ratio(alpha, mu, omega, alpha22=alpha22, phi=phi, full_output=True).c1


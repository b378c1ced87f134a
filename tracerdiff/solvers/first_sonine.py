"""The paper's first Sonine approximation: the gas c2, ζ* (2.15), (3.21); γ from the cooling
condition (c11) with c1 of (c10); D[1], D[2] in closed form (3.20), (3.19); ν_a* … ν_d*
(b1)-(b5), (b12).  The kernels are emitted by `python -m derive` into generated/_kernels.py
(hard disks, dim = 2: generated/_kernels_2d.py, the same names).

θ = μ/γ is the root of ζ1(θ) = ζ2, found by a vectorized safeguarded Newton iteration with
per-point status (NO_ROOT, POLE, NOT_CONVERGED).
"""
import numpy as np

from ..validate import kernels_of
from ..status import D_NONPOSITIVE, DET_NONPOSITIVE, NO_CE_SOLUTION, NO_ROOT, NOT_CONVERGED, OK, POLE
from .maxwellian import WINDOW, theta_gaussian

_EPS = np.finfo(float).eps
_TOL = 4 * _EPS           # relative step (or bracket width) at which θ is converged


def gas(alpha22, phi, sonine=True, dim=3):
    """(c2, ζ*) of the gas HCS: c2 of (2.15) (0 for the Gaussian HCS), ζ* of (3.21) times χ22 (5.1)
    (in dim dimensions)."""
    kernels = kernels_of(dim)
    c2 = kernels.c2_hcs(alpha22) if sonine else np.zeros_like(alpha22)
    zeta = kernels.chi22(phi) * kernels.zeta_star_dilute(alpha22, c2)
    return c2, zeta


def _zeta1(theta, mu, alpha, c2, sonine, kernels):
    if sonine:
        return kernels.zeta1_hcs(theta, mu, alpha, c2)
    return kernels.zeta1_gaussian(theta, mu, alpha)


def impurity_c1(theta, mu, alpha, c2, sonine=True, dim=3):
    """c1 of (c10) at θ (0 for the Gaussian HCS)."""
    return kernels_of(dim).c1_hcs(theta, mu, alpha, c2) if sonine else np.zeros_like(theta)


def solve_theta(mu, alpha, c2, target, sonine, maxiter=200, dim=3):
    """Root θ of ζ1(θ)/(n2σ12²v0) = target, the cooling condition (c11); vectorized.

    Safeguarded Newton from the root of the Gaussian condition (`theta_gaussian`; the exact root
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
    NOT_CONVERGED after maxiter steps.  dim: the kernels of spheres (3) or disks (2).
    """
    kernels = kernels_of(dim)
    n = mu.size
    theta = np.full(n, np.nan)
    status = np.full(n, NOT_CONVERGED, dtype=np.int8)
    idx = np.arange(n)
    th = theta_gaussian(mu, alpha, target, dim=dim)
    m, al, cc, tg = mu, alpha, c2, target
    lo, hi = np.zeros(n), np.full(n, np.inf)
    last = np.zeros(n)                        # previous Newton step / θ (0: not a Newton step)
    pole_lo, pole_hi, pole_idx = [], [], []
    for _ in range(maxiter):
        if idx.size == 0:
            break
        f, df = _zeta1(th, m, al, cc, sonine, kernels)
        f -= tg
        pos = f > 0
        lo = np.where(pos, th, lo)
        hi = np.where(pos, hi, th)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            new = th - f / df
            step = np.abs(new - th) / th
            # Inside the bracket, the factor-4 limit and the window [μ 4^-60, μ 4^60].
            inside = (df < 0) & (new > np.maximum(lo, np.maximum(0.25 * th, m * (1 / WINDOW)))) \
                & (new < np.minimum(hi, np.minimum(4.0 * th, m * WINDOW)))
            # Quadratic convergence: the next step would be about step^3/last^2.
            done = inside & ((step <= _TOL) | ((step <= 1e-6) & (step * step * step <= _TOL * last * last)))
        zero = f == 0
        done |= zero
        result = np.where(zero, th, new)
        code = np.zeros(idx.size, dtype=np.int8)          # OK
        rare = np.nonzero(~(inside | zero))[0]
        if rare.size:
            t, l, h = th[rare], lo[rare], hi[rare]
            tmin, tmax = m[rare] / WINDOW, m[rare] * WINDOW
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


def dstar(order, gamma, theta, c1, c2, zeta, status, pts, sonine=True):
    """D*[1] of (3.20) or D*[2] of (3.19) at the reference state, with per-point status
    (NO_CE_SOLUTION: ν_a* − ζ*/2 ≤ 0; DET_NONPOSITIVE: det of (a11) ≤ 0; D_NONPOSITIVE)."""
    th, mu_, al, s12, chi12 = theta, pts.mu, pts.alpha, pts.s12, pts.chi12
    kernels = pts.kernels
    status = status.copy()
    good = status == OK
    if order == 1:
        na = chi12 * kernels.nu_a_star(th, mu_, al, c2, s12)
        ce = na - zeta / 2
        status[good & ~(ce > 0)] = NO_CE_SOLUTION
        d = kernels.dstar_first(na, zeta, th)
    elif order == 2:
        na, nb, nc, nd = nu_star(th, c2, pts, sonine)
        ce = na - zeta / 2
        status[good & ~(ce > 0)] = NO_CE_SOLUTION
        det = kernels.sonine_determinant(na, nb, nc, nd, zeta, gamma)
        status[(status == OK) & ~(det > 0)] = DET_NONPOSITIVE
        d = kernels.dstar_second(na, nb, nc, nd, zeta, th, gamma, c1)
    else:
        raise ValueError(f"order: the closed forms are D[1] and D[2], got {order!r}")
    status[(status == OK) & ~(d > 0)] = D_NONPOSITIVE
    d = np.where(status == OK, d, np.nan)
    return d, status


def nu_star(theta, c2, pts, sonine=True):
    """ν_a*, ν_b*, ν_c*, ν_d* of (b1)-(b5), (b12) at θ, with χ12 (tuple of arrays)."""
    if sonine:
        nus = pts.kernels.nu_star(theta, pts.mu, pts.alpha, c2, pts.s12)
    else:
        nus = pts.kernels.nu_star_gaussian(theta, pts.mu, pts.alpha, pts.s12)
    return tuple(pts.chi12 * v for v in nus)

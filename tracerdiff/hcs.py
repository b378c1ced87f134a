"""The homogeneous cooling state: γ = T1/T from the cooling condition ζ1 = ζ2, (c11).

First Sonine approximation of the paper: c2 of (2.15) for the gas, c1 of (c10) for the
impurity, ζ1 of (c1)-(c4) with both linear; the kernels are emitted by `python -m derive`
into generated/_kernels.py.  The θ = μ/γ root is found by a vectorized safeguarded Newton
iteration with per-point status (NO_ROOT, POLE, NOT_CONVERGED).
"""
import numpy as np

from generated import _kernels as kernels

from ._inputs import _inputs, _out, _packing, _positive, _restitution
from .status import NO_ROOT, NOT_CONVERGED, OK, ORDERED_PHASE, POLE, Result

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


def _hcs(al, mu_, om, al22, ph, sonine, equipartition, hcs_order=1, hcs_rtol=1e-4):
    """γ, θ, c1, c2, ζ* (with χ22) and the flags of the impurity HCS.

    hcs_order=1: the paper's first Sonine approximation (this path, unchanged).  hcs_order=M
    or "auto": the Sonine order-M HCS of tracerdiff/hcs_sonine.py, started from the Gaussian root;
    c1 = 2 b2 and c2 = 2 a2 then, and pack["hcs"] holds every coefficient."""
    shape = al.shape
    al, mu_, om, al22, ph = (np.ravel(x) for x in (al, mu_, om, al22, ph))
    s12 = (1.0 + om) / 2.0
    c2, zeta = _gas(al22, ph, sonine)
    chi12 = kernels.chi12(ph, om)
    pack = dict(mu=mu_, s12=s12, alpha=al, chi12=chi12)
    if hcs_order != 1:
        if equipartition:
            raise ValueError("hcs_order: equipartition=True imposes gamma = 1; use hcs_order=1 with it")
        # The order-M Newton starts from the Gaussian root: from the first-Sonine root it
        # needs 3 % fewer evaluations, and that root costs more than they do.
        start = _theta_guess(mu_, al, zeta / (chi12 * s12**2))
        theta, c1, c2, zeta, status, pack["hcs"] = _hcs_higher(al, mu_, al22, ph, chi12, s12, start,
                                                               hcs_order, hcs_rtol)
    elif equipartition:
        theta = mu_.copy()
        status = np.zeros(mu_.size, dtype=np.int8)
        c1 = kernels.c1_hcs(theta, mu_, al, c2) if sonine else np.zeros_like(theta)
    else:
        theta, status = _solve_theta(mu_, al, c2, zeta / (chi12 * s12**2), sonine)
        c1 = kernels.c1_hcs(theta, mu_, al, c2) if sonine else np.zeros_like(theta)
    gamma = mu_ / theta
    return shape, gamma, theta, c1, c2, zeta, status, pack


def _hcs_higher(al, mu_, al22, ph, chi12, s12, start, order, rtol):
    """The Sonine order-M HCS (tracerdiff/hcs_sonine.py), Newton from `start` (θ)."""
    from . import hcs_sonine
    chi22 = kernels.chi22(ph)

    def target_of(zeta_dilute, k):
        z = chi22[k] * zeta_dilute
        return z / (chi12[k] * s12[k] ** 2), z
    theta, zeta, a, b, status, used = hcs_sonine.solve(al, mu_, al22, target_of, start, order, rtol)
    return theta, 2.0 * b[:, 2], 2.0 * a[:, 2], zeta, status, dict(a=a, b=b, order=used)


def _hcs_order(hcs_order, sonine):
    """Validate hcs_order: 1, 2 … HCS_MAX or "auto" (ValueError naming the maximum)."""
    from .hcs_sonine import HCS_MAX
    msg = (f"hcs_order must be 1 … {HCS_MAX} (the highest Sonine order emitted), 'auto' or 'exact' "
           f"(temperature_ratio), got {hcs_order!r}")
    if isinstance(hcs_order, str):
        if hcs_order != "auto":
            raise ValueError(msg)
    elif isinstance(hcs_order, (bool, np.bool_)) or not isinstance(hcs_order, (int, np.integer)) \
            or not 1 <= hcs_order <= HCS_MAX:
        raise ValueError(msg)
    if hcs_order != 1 and not sonine:
        raise ValueError("hcs_order: sonine_corrections=False sets c1 = c2 = 0 (Gaussian HCS); "
                         "use hcs_order=1 with it")
    return hcs_order if isinstance(hcs_order, str) else int(hcs_order)


def temperature_ratio(alpha, mu, omega, *, alpha22=None, phi=0.0, sonine_corrections=True,
                      full_output=False, hcs_order=1, hcs_rtol=1e-4, check_ordered=True):
    """γ = T1/T from ζ1 = ζ2 (c11) with c1 of (c10) and c2 of (2.15) (hcs_order=1), or from the
    Sonine order-M HCS (hcs_order=M ≤ HCS_MAX, tracerdiff/hcs_sonine.py), or the smallest M whose
    γ changes by ≤ hcs_rtol from M − 1 (hcs_order="auto").

    NaN with status NO_ROOT / POLE / NOT_CONVERGED (and HCS_* for hcs_order > 1) where no
    physical root exists, and ORDERED_PHASE (γ and c1 NaN) for a heavy impurity beyond the
    Santos–Dufty point μ_c, where Φ1's maximum has left c = 0 and no Sonine order around a
    Maxwellian at rest applies (issue 12; the check is `tracerdiff.exact.ordered_phase`, one
    exact HCS solve per point above the Maxwellian estimate of μ_c): use hcs_order="exact" there.
    check_ordered=False skips that check and returns the Sonine-order numbers beyond μ_c with
    status OK: they are not an approximation of γ there (the opt-out is for inspecting the
    truncated expansion itself, e.g. the raw Sonine systems of the tests and benchmarks).  full_output: a Result with .gas_sonine (a_k) and
    .impurity_sonine (b_k), index k = 0 … HCS_MAX (a_0 = 1, a_1 = 0), and .hcs_order.
    hcs_order="exact": γ from the tail-resolving solver (tracerdiff/exact.py, no Sonine
    truncation) on the tail-resolved gas (tracerdiff/exact_gas.py), valid on both sides of μ_c;
    the full output carries c1, c2, ζ* and the Sonine moments a_k, b_k of those distributions;
    NaN with EXACT_UNRESOLVED where the speed grid does not resolve Φ1.
    """
    if isinstance(hcs_order, str) and hcs_order == "exact":
        return _temperature_ratio_exact(alpha, mu, omega, alpha22, phi, sonine_corrections, full_output)
    hcs_order = _hcs_order(hcs_order, sonine_corrections)
    hcs_rtol = _positive("hcs_rtol", hcs_rtol)[()]
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    shape, gamma, theta, c1, c2, zeta, status, pack = _hcs(al, mu_, om, al22, ph, sonine_corrections, False,
                                                          hcs_order, hcs_rtol)
    _check_ordered_flag(check_ordered)
    ordered = None
    if check_ordered:
        status, gamma, c1, ordered = _mark_ordered(status, al, mu_, om, al22, ph, gamma, c1)
    if not full_output:
        return _out(gamma.reshape(shape), scalar)
    res = _result(shape, scalar, gamma, status, gamma, c1, c2, zeta)
    _attach_sonine(res, shape, scalar, pack, c1, c2, ordered)
    return res


def _check_ordered_flag(check_ordered):
    if not isinstance(check_ordered, (bool, np.bool_)):
        raise TypeError(f"check_ordered must be True or False, got {check_ordered!r}")


def _mark_ordered(status, al, mu_, om, al22, ph, *values):
    """Beyond the Santos–Dufty point μ_c (tracerdiff.exact.ordered_phase: the maximum of the exact
    Φ1 has left c = 0) no Sonine order around a Maxwellian at rest applies (issue 12, item 3):
    status OK becomes ORDERED_PHASE and `values` NaN there; other failure codes keep precedence.
    Returns (status, *values, mask)."""
    from .exact import ordered_phase
    op = ordered_phase(al, mu_, om, al22, ph).ravel() & (status == OK)
    status = np.where(op, ORDERED_PHASE, status).astype(np.int8)
    return (status,) + tuple(np.where(op, np.nan, v) for v in values) + (op,)


def _result(shape, scalar, value, status, gamma, c1, c2, zeta):
    r = lambda x: _out(np.reshape(x, shape), scalar)
    return Result(r(value), r(status), r(gamma), r(c1), r(c2), r(zeta))


def _attach_sonine(res, shape, scalar, pack, c1, c2, ordered=None):
    """Every HCS Sonine coefficient on the Result: a_k, b_k (k = 0 … HCS_MAX) and the order;
    the impurity's b_k are NaN where `ordered` (ORDERED_PHASE: no Sonine Φ1 applies)."""
    from .hcs_sonine import HCS_MAX
    if "hcs" in pack:
        a, b, used = pack["hcs"]["a"], pack["hcs"]["b"], pack["hcs"]["order"]
    else:                                   # first Sonine: a2 = c2/2, b2 = c1/2 (linear)
        n = np.size(c1)
        a, b = np.zeros((n, HCS_MAX + 1)), np.zeros((n, HCS_MAX + 1))
        a[:, 0] = b[:, 0] = 1.0
        a[:, 2], b[:, 2] = np.ravel(c2) / 2.0, np.ravel(c1) / 2.0
        used = np.ones(n, dtype=np.int16)
    if ordered is not None and ordered.any():
        b = b.copy()
        b[ordered, 2:] = np.nan             # b_0 = 1, b_1 = 0 by definition
    res.gas_sonine = a.reshape(tuple(shape) + (HCS_MAX + 1,))
    res.impurity_sonine = b.reshape(tuple(shape) + (HCS_MAX + 1,))
    res.hcs_order = _out(used.reshape(shape), scalar)


def _temperature_ratio_exact(alpha, mu, omega, alpha22, phi, sonine, full_output):
    """hcs_order="exact": γ, c1 = 2 b2, c2 = 2 a2, ζ* and every a_k, b_k (k ≤ 5) of the
    tail-resolved reference state (tracerdiff/exact_gas.py `reference_state`)."""
    if not sonine:
        raise ValueError("hcs_order: sonine_corrections=False sets c1 = c2 = 0 (Gaussian HCS); "
                         "the exact solver has no such mode")
    from .exact_gas import reference_state
    from .hcs_sonine import HCS_MAX
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    shape = al.shape
    st = reference_state(al, mu_, om, al22, ph)
    gam = st["gamma"]
    if not full_output:
        return _out(gam.reshape(shape), scalar)
    a, b = st["a"], st["b"]                  # k = 0 … HCS_MAX (exact_gas.K is HCS_MAX)
    res = _result(shape, scalar, gam, st["status"], gam, 2.0 * b[:, 2], 2.0 * a[:, 2], st["zeta"])
    res.gas_sonine = a.reshape(tuple(shape) + (HCS_MAX + 1,))
    res.impurity_sonine = b.reshape(tuple(shape) + (HCS_MAX + 1,))
    res.method = "exact"
    return res


def _gas_order(alpha22, hcs_order):
    """(c2 = 2 a2, ζ* dilute) of the Sonine order-M gas HCS; NaN where it has no solution."""
    from . import hcs_sonine
    a = np.asarray(alpha22, dtype=float)
    if hcs_order == "auto":
        raise ValueError("hcs_order: the gas alone has no 'auto' order here (it needs gamma's "
                         "convergence); use temperature_ratio(..., hcs_order='auto', full_output=True)")
    coef, zd, status = hcs_sonine.gas(a, hcs_order)
    return (2.0 * coef[:, 1]).reshape(a.shape), zd.reshape(a.shape)


def _gas_exact(alpha22):
    """(c2 = 2 a2, ζ* dilute) of the tail-resolved gas HCS (exact_gas.gas_exact), per element."""
    from .exact_gas import gas_exact
    a = np.asarray(alpha22, dtype=float)
    sol = [gas_exact(float(x)) for x in a.ravel()]
    return (np.array([2.0 * s[0] for s in sol]).reshape(a.shape),
            np.array([s[-2] for s in sol]).reshape(a.shape))


def c2(alpha22, *, hcs_order=1):
    """c2(α22) of (2.15) (hcs_order=1), 2 a2 of the Sonine order-M gas HCS (hcs_order=M), or
    of the tail-resolved gas (hcs_order="exact", tracerdiff/exact_gas.py)."""
    a = _restitution("alpha22", alpha22)
    if isinstance(hcs_order, str) and hcs_order == "exact":
        return _gas_exact(a)[0][()]
    hcs_order = _hcs_order(hcs_order, True)
    if hcs_order == 1:
        return kernels.c2_hcs(a)[()]
    return _gas_order(a, hcs_order)[0][()]


def zeta_star(alpha22, *, phi=0.0, sonine_corrections=True, hcs_order=1):
    """ζ* = ζ/ν0 of (3.21), times χ22 of (5.1) for phi > 0; hcs_order=M: with the order-M gas;
    "exact": of the tail-resolved gas."""
    a = _restitution("alpha22", alpha22)
    ph = _packing(phi)
    if isinstance(hcs_order, str) and hcs_order == "exact":
        if not sonine_corrections:
            raise ValueError("hcs_order: sonine_corrections=False sets c2 = 0 (Gaussian HCS); "
                             "the exact solver has no such mode")
        a, ph = np.broadcast_arrays(a, ph)
        return (kernels.chi22(ph) * _gas_exact(a)[1])[()]
    hcs_order = _hcs_order(hcs_order, sonine_corrections)
    if hcs_order == 1:
        c2_, z = _gas(np.asarray(a, dtype=float), ph, sonine_corrections)
        return z[()]
    a, ph = np.broadcast_arrays(a, ph)
    return (kernels.chi22(ph) * _gas_order(a, hcs_order)[1])[()]


def c1(alpha, mu, omega, *, alpha22=None, phi=0.0, hcs_order=1, hcs_rtol=1e-4, check_ordered=True):
    """c1 of (c10) at the HCS temperature ratio (hcs_order=1), or 2 b2 at Sonine order M; NaN
    beyond the Santos–Dufty point unless check_ordered=False (`temperature_ratio`)."""
    return temperature_ratio(alpha, mu, omega, alpha22=alpha22, phi=phi, full_output=True,
                             hcs_order=hcs_order, hcs_rtol=hcs_rtol, check_ordered=check_ordered).c1

"""tracerdiff.generated — NumPy kernels for tracer diffusion in a granular gas (HCS).

Garzó & Montanero, "Diffusion of impurities in a granular gas".  NumPy only.  Arguments
broadcast like ufuncs; scalars in give scalars out.

    temperature_ratio(alpha, mu, omega, *, alpha22=None, phi=0.0)       γ = T1/T, (c10)-(c11)
    diffusion(alpha, mu, omega, *, order=2, alpha22=None, phi=0.0,
              sonine_corrections=True, equipartition=False)            D* of (3.26)
              order = 1, 2 (closed forms), 3 … N_MAX (the N×N Sonine system), or "auto"
    diffusion_ratio(alpha, mu, omega, *, reference="D0[1]", **same)      D/D0[1] or D(α)/D(1)

alpha is α12, mu = m1/m2, omega = σ1/σ2, alpha22 the gas–gas restitution (default alpha),
phi the solid volume fraction: phi > 0 multiplies J22 by χ22 (5.1) and J12 by χ12 (5.2).
Pieces: c2, zeta_star, c1, nu_star, Lambda, D0_1, D0_2, and `kernels` (the emitted forms).

Failure is explicit.  Out-of-domain input raises ValueError naming the argument, input that
is not a real number (strings, even numeric ones, bools, complex, None) TypeError.  Where
the method has no answer the element is NaN; `full_output=True` returns a `Result` whose
`status` array holds one of the codes below for every element and `reasons` the text.
"""
from dataclasses import dataclass

import numpy as np

from . import _kernels as kernels
from . import galerkin
from .galerkin import N_MAX

OK = 0
NO_ROOT = 1            # no root of ζ1 − ζ2 over θ ∈ [μ·4^-60, μ·4^60]: no physical γ
NOT_CONVERGED = 2      # the safeguarded Newton iteration did not reach full precision
POLE = 3               # the sign change of ζ1 − ζ2 is a pole of c1 (denominator of (c10)), not a root
NO_CE_SOLUTION = 4     # ν_a* − ζ*/2 ≤ 0: no Chapman–Enskog solution (heavy-impurity divergence)
DET_NONPOSITIVE = 5    # determinant of (a11) ≤ 0 (order N: of the k×k system at some k ≤ N): no physical solution
D_NONPOSITIVE = 6      # the Sonine approximation gives D ≤ 0
FLOAT_LOSS = 7         # estimated float64 rounding of D[N] above float_rtol (high orders cancel)
SERIES_NOT_CONVERGED = 8   # order="auto": D[N] still changes by more than rtol at N_MAX
SERIES_DIVERGING = 9   # the Sonine corrections grow again with N: D[N] no longer approximates D
DIVERGENCE_FACTOR = 2.0    # "grow again": last correction > this × the smallest one before it
REASONS = {
    OK: "ok",
    NO_ROOT: "no physical root gamma > 0 of the cooling condition (c11)",
    NOT_CONVERGED: "gamma iteration did not converge",
    POLE: "the sign change of zeta1 - zeta2 is a pole of c1 (c10), not a root: no physical gamma",
    NO_CE_SOLUTION: "nu_a* - zeta*/2 <= 0: no Chapman-Enskog solution (D diverges; heavy-impurity regime)",
    DET_NONPOSITIVE: "determinant of the Sonine system ((a11) for order 2; for order N at some order <= N) "
                     "<= 0: no physical solution",
    D_NONPOSITIVE: "Sonine approximation gives D <= 0 (order N: at some order <= N)",
    FLOAT_LOSS: "estimated float64 rounding error of D[N] exceeds float_rtol (cancellation at high order)",
    SERIES_NOT_CONVERGED: "Sonine series not converged to rtol by N_MAX (order='auto')",
    SERIES_DIVERGING: "Sonine corrections grow again with the order (asymptotic series, strong "
                      "dissipation): D[N] is not an approximation of D at this order",
}
_EPS = np.finfo(float).eps
_SQRT_PI = np.sqrt(np.pi)


@dataclass
class Result:
    """value: the requested quantity (NaN where status != OK); status: codes above.

    For the N×N path (order ≥ 3 or "auto"): `order` is the order used per element and
    `rounding` the estimated relative float64 rounding error of D, `correction` the size of
    the last Sonine correction |D[N] − D[N−1]|/|D[N]| (for "auto" |D[N+1] − D[N]|/|D[N+1]|):
    a fixed order N does not promise convergence — "auto" does (None otherwise)."""
    value: np.ndarray
    status: np.ndarray
    gamma: np.ndarray
    c1: np.ndarray
    c2: np.ndarray
    zeta_star: np.ndarray
    order: object = None
    rounding: object = None
    correction: object = None

    @property
    def reasons(self):
        return np.vectorize(REASONS.get, otypes=[object])(self.status)


# --- input ---------------------------------------------------------------------------------

def _type_error(name, x):
    return TypeError(f"{name} must be a real number or an array of real numbers (not a string, "
                     f"bool, complex or None), got {x!r}")


def _array(name, x):
    """x as a float array; TypeError naming the argument for strings, bools, complex, None,
    objects (a numeric string such as "0.5" is not silently converted), ValueError for NaN/inf."""
    if isinstance(x, (str, bytes, bool, np.bool_)) or x is None:
        raise _type_error(name, x)
    if isinstance(x, (list, tuple)):
        try:
            items = np.asarray(x, dtype=object).ravel()
        except ValueError:                     # ragged nesting
            raise _type_error(name, x) from None
        if any(isinstance(v, (str, bytes, bool, np.bool_)) or v is None for v in items):
            raise _type_error(name, x)
    try:
        a0 = np.asarray(x)
    except (TypeError, ValueError):
        raise _type_error(name, x) from None
    if a0.dtype.kind not in "iuf":
        raise _type_error(name, x)
    a = a0.astype(float, copy=False)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite (got NaN or inf)")
    return a


def _restitution(name, x):
    a = _array(name, x)
    if np.any((a <= 0) | (a > 1)):
        raise ValueError(f"{name} must lie in (0, 1], got {a[(a <= 0) | (a > 1)].ravel()[:3]}")
    return a


def _positive(name, x):
    a = _array(name, x)
    if np.any(a <= 0):
        raise ValueError(f"{name} must be > 0, got {a[a <= 0].ravel()[:3]}")
    return a


def _packing(phi):
    a = _array("phi", phi)
    if np.any((a < 0) | (a >= 0.5)):
        raise ValueError(f"phi (solid volume fraction) must lie in [0, 0.5), got {a.ravel()[:3]}")
    return a


def _inputs(alpha, mu, omega, alpha22, phi):
    al = _restitution("alpha", alpha)
    mu_ = _positive("mu", mu)
    om = _positive("omega", omega)
    al22 = al if alpha22 is None else _restitution("alpha22", alpha22)
    ph = _packing(phi)
    scalar = all(np.ndim(v) == 0 for v in (al, mu_, om, al22, ph))
    al, mu_, om, al22, ph = np.broadcast_arrays(al, mu_, om, al22, ph)
    return al, mu_, om, al22, ph, scalar


def _out(x, scalar):
    return x[()] if scalar else x


# --- the gas and the impurity HCS --------------------------------------------------------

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


# --- diffusion ------------------------------------------------------------------------------

def _dstar(order, gamma, theta, c1, c2, zeta, status, pack, sonine):
    th, mu_, al, s12, chi12 = theta, pack["mu"], pack["alpha"], pack["s12"], pack["chi12"]
    status = status.copy()
    good = status == OK
    if order == 1:
        na = chi12 * kernels.nu_a_star(th, mu_, al, c2, s12)
        ce = na - zeta / 2
        status[good & ~(ce > 0)] = NO_CE_SOLUTION
        d = kernels.dstar_first(na, zeta, th)
    elif order == 2:
        if sonine:
            nus = kernels.nu_star(th, mu_, al, c2, s12)
        else:
            nus = kernels.nu_star_gaussian(th, mu_, al, s12)
        na, nb, nc, nd = (chi12 * x for x in nus)
        ce = na - zeta / 2
        status[good & ~(ce > 0)] = NO_CE_SOLUTION
        det = kernels.sonine_determinant(na, nb, nc, nd, zeta, gamma)
        status[(status == OK) & ~(det > 0)] = DET_NONPOSITIVE
        d = kernels.dstar_second(na, nb, nc, nd, zeta, th, gamma, c1)
    else:
        raise ValueError(f"order must be 1 … {N_MAX} or 'auto', got {order!r}")
    status[(status == OK) & ~(d > 0)] = D_NONPOSITIVE
    d = np.where(status == OK, d, np.nan)
    return d, status


def _order(order):
    if isinstance(order, str):
        if order != "auto":
            raise ValueError(f"order must be 1 … {N_MAX} or 'auto', got {order!r}")
        return order
    if isinstance(order, (bool, np.bool_)) or not isinstance(order, (int, np.integer)) \
            or not 1 <= order <= N_MAX:
        raise ValueError(f"order must be 1 … {N_MAX} or 'auto', got {order!r}")
    return int(order)


def _galerkin_codes(d, m00, sign, err, float_rtol):
    """Status of one order of the N×N system per point (float_rtol=None: structure only)."""
    code = np.full(d.shape, OK, dtype=np.int8)
    code[~(m00 > 0)] = NO_CE_SOLUTION
    code[(code == OK) & ~(sign > 0)] = DET_NONPOSITIVE
    code[(code == OK) & ~(d > 0)] = D_NONPOSITIVE
    if float_rtol is not None:
        code[(code == OK) & ~(err <= float_rtol)] = FLOAT_LOSS
    return code


def _dstar_galerkin(order, theta, c1, c2, zeta, status, pack, rtol, float_rtol):
    """D*[N] from the N×N system (generated/galerkin.py), or the auto order.

    Both walk N = 1, 2, … (one new row and column per order), so every lower order is
    checked too: D[N] counts only if every D[k], k ≤ N, is a physical solution (heavy
    impurities at strong dissipation have det ≤ 0 up to some order and then 'recover' with
    values that jump by tens of per cent — not an approximation of D).  The corrections
    |D[k] − D[k−1]| are known as well.  At strong dissipation the sequence is asymptotic,
    not convergent (its corrections shrink, then grow again — checked against mpmath in
    tests/test_galerkin.py): SERIES_DIVERGING where, above rounding, the last correction
    exceeds DIVERGENCE_FACTOR × the smallest earlier one, or the corrections of both
    parities grow (|Δ_N| > |Δ_{N−2}| and |Δ_{N−1}| > |Δ_{N−3}|: a growing even/odd oscillation).
    """
    status = status.copy()
    n = theta.size
    a = (1.0 + pack["alpha"]) / (1.0 + pack["mu"])
    scale = pack["chi12"] * pack["s12"] ** 2
    good = np.nonzero(status == OK)[0]
    th = np.where(status == OK, theta, 1.0)
    used = np.zeros(n, dtype=np.int16)
    rounding = np.full(n, np.nan)
    correction = np.full(n, np.nan)
    d = np.full(n, np.nan)
    auto = order == "auto"
    if auto:
        # A convergence test at rtol needs rounding well below rtol, not below float_rtol.
        float_rtol = max(float_rtol, rtol / 10)
    inc = galerkin.Incremental(th, a, c1, c2, zeta, scale)
    if not auto and good.size:
        inc.fill(order, good)                # a fixed order needs every entry: one evaluation
    prev = np.full(n, np.nan)
    prev_err = np.full(n, np.nan)
    smallest = np.full(n, np.inf)          # smallest significant relative correction so far
    hist = np.full((n, 3), np.nan)         # the last three corrections Δ_{N−1}, Δ_{N−2}, Δ_{N−3}
    lower = np.full(n, OK, dtype=np.int8)  # first structural failure at an order below N
    active = good
    last = N_MAX if auto else order
    for N in range(1, last + 1):
        if not active.size:
            break
        dN, m00, sign, err = inc.order(N, active)
        if N > 1:
            step = np.abs(dN - prev[active]) / np.abs(dN)
            significant = step > 2 * (err + prev_err[active]) + 64 * _EPS
        else:
            step = np.full(active.size, np.inf)
            significant = np.zeros(active.size, dtype=bool)
        h = hist[active]
        with np.errstate(invalid="ignore"):
            oscillating = (step > h[:, 1]) & (h[:, 0] > h[:, 2])
        diverging = significant & ((step > DIVERGENCE_FACTOR * smallest[active]) | oscillating)
        if auto or N == last:
            code = _galerkin_codes(dN, m00, sign, err, float_rtol)
            code[(code == OK) & (lower[active] != OK)] = lower[active][(code == OK) & (lower[active] != OK)]
            code[(code == OK) & diverging] = SERIES_DIVERGING
            status[active] = code
        else:
            code = _galerkin_codes(dN, m00, sign, err, None)
            first = (lower[active] == OK) & (code != OK)
            lower[active[first]] = code[first]
            code = np.full(active.size, OK, dtype=np.int8)
        alive = code == OK
        conv = np.zeros(active.size, dtype=bool)
        if auto and N > 1:
            conv = alive & (step <= rtol)
            done = active[conv]
            d[done], rounding[done], used[done] = prev[done], prev_err[done], N - 1
            correction[done] = step[conv]
        if auto or N == last:
            used[active[~alive]] = N
        if N == last and not auto:
            d[active], rounding[active], used[active] = dN, err, N
            correction[active] = step if N > 1 else np.nan
        if N > 1:
            smallest[active] = np.minimum(smallest[active], np.where(significant, step, np.inf))
            hist[active] = np.column_stack([np.where(significant, step, np.nan), h[:, 0], h[:, 1]])
        prev[active], prev_err[active] = dN, err
        active = active[alive & ~conv]
    if auto:
        status[active] = SERIES_NOT_CONVERGED
        used[active] = N_MAX
    d = np.where(status == OK, d, np.nan)
    return d, status, used, rounding, correction


def diffusion(alpha, mu, omega, *, order=2, alpha22=None, phi=0.0, sonine_corrections=True,
              equipartition=False, full_output=False, rtol=1e-6, float_rtol=1e-6):
    """Reduced diffusion coefficient D* = ν0 D/(n2 v0²) of (3.26) from the HCS γ of (c11).

    order=1, 2: the closed forms (3.20), (3.19).  order=3 … N_MAX: the N×N Sonine system of
    (3.11) (generated/galerkin.py).  order="auto": the smallest N whose next order changes
    D by less than rtol (relative); SERIES_NOT_CONVERGED where N_MAX is reached first.
    For N ≥ 3 and "auto", SERIES_DIVERGING where the corrections grow again (|D[N] − D[N−1]|
    > 2 × the smallest earlier correction): at strong dissipation the series is asymptotic.
    The "auto" test uses the last correction as the error; where corrections shrink slowly
    (light impurities) the true truncation error is several times rtol.
    On the N×N path every order k ≤ N must have a physical solution (else DET_NONPOSITIVE,
    NO_CE_SOLUTION or D_NONPOSITIVE), and FLOAT_LOSS marks elements whose estimated float64
    rounding (a bound, typically 50-100× the actual error) exceeds float_rtol (for "auto":
    max(float_rtol, rtol/10)); `full_output=True` gives the order used,
    the estimate and the last correction (a fixed order N does not promise convergence).
    sonine_corrections=False sets c1 = c2 = 0 throughout (the dotted line of Fig. 4);
    equipartition=True imposes γ = 1 (the dotted line of Fig. 7) and skips the γ solve.
    """
    order = _order(order)
    rtol = _positive("rtol", rtol)[()]
    float_rtol = _positive("float_rtol", float_rtol)[()]
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    shape, gamma, theta, c1, c2, zeta, status, pack = _hcs(al, mu_, om, al22, ph,
                                                          sonine_corrections, equipartition)
    used = rounding = None
    if order in (1, 2):
        d, status = _dstar(order, gamma, theta, c1, c2, zeta, status, pack, sonine_corrections)
    else:
        d, status, used, rounding, correction = _dstar_galerkin(order, theta, c1, c2, zeta, status,
                                                                pack, rtol, float_rtol)
    if not full_output:
        return _out(d.reshape(shape), scalar)
    res = _result(shape, scalar, d, status, gamma, c1, c2, zeta)
    if used is not None:
        res.order = _out(used.reshape(shape), scalar)
        res.rounding = _out(rounding.reshape(shape), scalar)
        res.correction = _out(correction.reshape(shape), scalar)
    return res


def D0_1(mu, omega):
    """Elastic first Sonine D*0[1] (reduced, dilute): the derived elastic limit of (3.20)."""
    mu_ = _positive("mu", mu)
    om = _positive("omega", omega)
    return kernels.dstar0_first(mu_, (1.0 + om) / 2.0)[()]


def D0_2(mu, omega):
    """Elastic second Sonine D*0[2] = D*0[1] (30μ²+16μ+13)/(30μ²+16μ+12), (3.23)."""
    mu_ = _positive("mu", mu)
    return (D0_1(mu, omega) * kernels.lambda_elastic(mu_))[()]


def _elastic_galerkin(mu, omega, phi, res, order, options):
    """Elastic D[N] (α12 = α22 = 1, γ = 1, c1 = c2 = 0 exactly) at the order(s) of res."""
    shape = np.shape(res.value)
    mu_, om, ph = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (mu, omega, phi)))
    mu_, om, ph = (np.broadcast_to(x, shape).ravel() for x in (mu_, om, ph))
    orders = np.broadcast_to(np.asarray(res.order), shape).ravel()
    mu21 = 1.0 / (1.0 + mu_)
    pack = kernels.chi12(ph, om) * ((1.0 + om) / 2.0) ** 2
    zero = np.zeros_like(mu_)
    ref = np.full(mu_.size, np.nan)
    for N in np.unique(orders):
        k = np.nonzero(orders == N)[0]
        ref[k] = galerkin.solve(int(N), mu_[k], 2.0 * mu21[k], zero[k], zero[k], zero[k], pack[k])[0]
    return ref.reshape(shape)[()] if shape else ref[0]


def diffusion_ratio(alpha, mu, omega, *, reference="D0[1]", order=2, alpha22=None, phi=0.0,
                    sonine_corrections=True, equipartition=False, full_output=False, **options):
    """D/D0[1] (Figs. 4-6; reference="D0[1]", the dilute elastic first Sonine value derived
    from (3.20), i.e. (3.28c) with the derived prefactor (16√π/3)(σ12/σ2)² √μ12) or
    D(α)/D(1) (Figs. 7-9; reference="elastic": the elastic value at the same φ in the same
    approximation, D0[1]/χ12 or D0[2]/χ12; for order ≥ 3 the N×N system at α12 = α22 = 1,
    and for "auto" the elastic D at the order the inelastic element used)."""
    res = diffusion(alpha, mu, omega, order=order, alpha22=alpha22, phi=phi,
                    sonine_corrections=sonine_corrections, equipartition=equipartition,
                    full_output=True, **options)
    if reference == "D0[1]":
        ref = D0_1(mu, omega)
    elif reference == "elastic":
        ref = D0_1(mu, omega) / kernels.chi12(_packing(phi), _positive("omega", omega))
        if order == 2:
            ref = ref * kernels.lambda_elastic(_positive("mu", mu))
        elif order not in (1, 2):
            ref = _elastic_galerkin(mu, omega, phi, res, order, options)
    else:
        raise ValueError(f"reference must be 'D0[1]' or 'elastic', got {reference!r}")
    value = res.value / ref
    if not full_output:
        return value
    res.value = value
    return res


# --- pieces ---------------------------------------------------------------------------------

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


def nu_star(alpha, mu, omega, *, alpha22=None, phi=0.0, sonine_corrections=True):
    """dict of ν_a*, ν_b*, ν_c*, ν_d* (b1)-(b5), (b12) at the HCS (with χ12 for phi > 0)."""
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    shape, gamma, theta, c1_, c2_, zeta, status, pack = _hcs(al, mu_, om, al22, ph,
                                                            sonine_corrections, False)
    if sonine_corrections:
        nus = kernels.nu_star(theta, pack["mu"], pack["alpha"], c2_, pack["s12"])
    else:
        nus = kernels.nu_star_gaussian(theta, pack["mu"], pack["alpha"], pack["s12"])
    return {k: _out(np.reshape(pack["chi12"] * v, shape), scalar)
            for k, v in zip(("nu_a", "nu_b", "nu_c", "nu_d"), nus)}


def Lambda(alpha, mu, omega, *, order=2, **options):
    """Λ = D[2]/D[1] of (3.19): the second Sonine approximation over the first.

    order names the numerator's approximation and can only be 2 (Λ is defined as D[2]/D[1];
    order=1 would be D[1]/D[1]): any other value raises ValueError.  options: those of
    `diffusion` (alpha22, phi, sonine_corrections, equipartition)."""
    if _order(order) != 2:
        raise ValueError(f"order: Lambda = D[2]/D[1] of (3.19) is defined for order=2 only, got {order!r}")
    if "full_output" in options:
        raise TypeError("Lambda takes no full_output argument: use diffusion(..., full_output=True)")
    return (diffusion(alpha, mu, omega, order=2, **options)
            / diffusion(alpha, mu, omega, order=1, **options))

"""The transport quantities: D* of (3.26) at any order, its ratios (Figs. 4–9), the collision
frequencies ν* of (b1)–(b5) and Λ of (3.19)."""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .. import reference
from ..solvers import first_sonine, galerkin
from ..status import INACCURATE, KEEPS_VALUE, OK, Result, floats_quiet, worst
from ..validate import broadcast_shape, dimension, flag, kernels_of, points, positive, size_ratio, tolerance
from .auto import auto_d
from .models import exact_d, flag_threshold, mark_inaccurate, mark_ordered, sonine_d
from .options import DEFAULT_FLOAT_RTOL, DEFAULT_RTOL, ArrayLike, Value, order_of, reference_options, result

__all__ = ["diffusion", "diffusion_ratio", "nu_star", "Lambda", "D0_1", "D0_2"]


def _check(order, hcs_order, hcs_rtol, rtol, float_rtol, check_ordered, sonine_corrections, equipartition,
           dim=3):
    """The validated keywords of a D computation: (order, hcs, hcs_rtol, rtol, float_rtol, sonine,
    check, equipartition); a keyword that the chosen method would ignore is a ValueError.  For
    hard disks (dim = 2) the Sonine orders 1 … N_MAX and "sonine" on the first Sonine HCS and the
    exact solver, and order="auto" (D[1] → D[2] → D[N] → exact) are available: any other hcs_order is
    a NotImplementedError naming dim."""
    order = order_of(order)
    if dim != 3 and order not in ("exact", "auto") and hcs_order not in (None, 1):
        raise NotImplementedError(f"dim={dim}: for hard disks D is available at the Sonine orders (1 … N_MAX, "
                                  f"'sonine') on the first Sonine HCS (hcs_order=1), order='auto' and "
                                  f"order='exact' only, got order={order!r}, hcs_order={hcs_order!r} (D on an "
                                  f"improved reference state is 3-D only)")
    if order == "auto":
        for bad, why in ((hcs_order is not None, f"hcs_order={hcs_order!r}"),
                         (hcs_rtol is not None, "hcs_rtol"),
                         (sonine_corrections is not True, f"sonine_corrections={sonine_corrections!r}"),
                         (equipartition is not False, f"equipartition={equipartition!r}"),
                         (check_ordered is not True, f"check_ordered={check_ordered!r}")):
            if bad:
                raise ValueError(f"order='auto' chooses its model and reference state itself (first-Sonine "
                                 f"HCS for D[1], D[2], D[N], the exact HCS for the solver): {why} does not "
                                 f"apply; use a fixed order or order='sonine' with it")
        hcs, h_rtol, sonine, check, equi = 1, None, True, True, False
    elif order == "exact":
        if hcs_order not in (None, "exact"):
            raise ValueError(f"hcs_order={hcs_order!r} does not apply with order='exact': the exact solver "
                             f"stands on the exact HCS")
        if hcs_rtol is not None:
            raise ValueError("hcs_rtol does not apply with order='exact'")
        if flag("equipartition", equipartition):
            raise ValueError("equipartition=True imposes gamma = 1; order='exact' solves for the HCS")
        if not flag("check_ordered", check_ordered):
            raise ValueError("check_ordered=False does not apply with order='exact': the exact solver is valid "
                             "on both sides of the Santos-Dufty point")
        hcs, h_rtol, sonine, check, equi = "exact", None, flag("sonine_corrections", sonine_corrections), True, False
    else:
        hcs, h_rtol, sonine, check, equi = reference_options(hcs_order, hcs_rtol, sonine_corrections, check_ordered,
                                                             equipartition)
        if hcs == "exact":
            raise ValueError(f"hcs_order='exact' with order={order!r}: a Sonine order of D on the exact HCS is "
                             f"not provided; use order='exact'")
    closed = order in (1, 2) and hcs == 1
    if rtol is not None and order not in ("sonine", "auto", "exact"):
        raise ValueError(f"rtol applies to order='sonine', 'auto' and 'exact', not order={order!r}")
    if float_rtol is not None and (closed or order == "exact"):
        raise ValueError(f"float_rtol applies to the N×N Sonine system (order >= 3, 'sonine', 'auto', or an "
                         f"hcs_order > 1), not order={order!r} with hcs_order={hcs!r}")
    rtol = DEFAULT_RTOL if rtol is None else tolerance("rtol", rtol)
    float_rtol = DEFAULT_FLOAT_RTOL if float_rtol is None else tolerance("float_rtol", float_rtol)
    return order, hcs, h_rtol, rtol, float_rtol, sonine, check, equi


def _flat(pts, order, hcs, hcs_rtol, rtol, float_rtol, sonine, check, equi, accuracy=None):
    """The model's answer at flat points (a `models.Flat`); accuracy: None, or the threshold of
    the SONINE_INACCURATE flag (`diffusion(check_accuracy=...)`)."""
    if order == "auto":
        return auto_d(pts, rtol, float_rtol)
    if order == "exact":
        return exact_d(pts, rtol, sonine)
    state = reference.build(pts, hcs, hcs_rtol, sonine, equi, check, mark=False)
    f = mark_ordered(sonine_d(pts, order, state, rtol, float_rtol))
    return f if accuracy is None else mark_inaccurate(pts, order, f, rtol, float_rtol, accuracy)


def _accuracy(check_accuracy, order, dim, check):
    """The threshold of diffusion's SONINE_INACCURATE flag, or None (no check): check_accuracy
    None (default) → `models.flag_threshold` of the dimension for a Sonine order with check_ordered
    (the opt-out returns the truncated expansion's numbers unchecked); True → INACCURATE (10 %),
    raising where it cannot apply; False → None."""
    if check_accuracy is None:
        return flag_threshold(order, dim) if (order not in ("auto", "exact") and check) else None
    if not flag("check_accuracy", check_accuracy):
        return None
    if order in ("auto", "exact"):
        raise ValueError(f"check_accuracy applies to the Sonine orders, not order={order!r} (which estimates "
                         f"its own error)")
    return INACCURATE


def _result(pts, f):
    return result(pts, f.value, f.status, f.method, f.error, f.order, f.state, **f.diagnostics)


@floats_quiet
def diffusion(alpha: ArrayLike, mu: ArrayLike, omega: ArrayLike, *, order: int | str = 2,
              alpha22: ArrayLike | None = None, phi: ArrayLike = 0.0, hcs_order: int | str | None = None,
              hcs_rtol: float | None = None, rtol: float | None = None, float_rtol: float | None = None,
              check_ordered: bool = True, sonine_corrections: bool = True, equipartition: bool = False,
              check_accuracy: bool | None = None, full_output: bool = False, dim: int = 3) -> Value | Result:
    """Reduced tracer diffusion coefficient D* = ν0 D/(n2 v0²) of (3.26) in the HCS.

    Parameters
    ----------
    alpha, mu, omega : array_like
        α12 (impurity–gas restitution) in (0, 1], μ = m1/m2 > 0, ω = σ1/σ2 > 0; broadcast together.
    order : {1, 2, ..., N_MAX, "sonine", "auto", "exact"}, optional
        1, 2: the closed forms (3.20), (3.19) (default 2).  3 … N_MAX: the N×N Sonine system of
        (3.11); with hcs_order > 1 every order uses it (it also takes a_3 … a_M, b_3 … b_M).
        "sonine": the smallest N whose next order changes D by ≤ rtol (SERIES_NOT_CONVERGED at
        N_MAX, SERIES_DIVERGING where the corrections grow again: at strong dissipation the series
        is asymptotic).  "auto": the exact table (the exact solver's answer interpolated, spheres
        with alpha22 = alpha and phi = 0, where its stated error is ≤ rtol; method "exact table"),
        else the cheapest of D[1], D[2], D[N], D[N] on the order-M Sonine HCS
        (M = 4, 5; spheres only) and the exact solver whose estimated relative error is ≤ rtol
        (`tracerdiff.api.auto`).  "exact": the tail-resolving
        solver (no Sonine truncation of the HCS or of (3.11)), grid error ≤ rtol.
    alpha22 : array_like, optional
        Gas–gas restitution α22 (default: alpha).
    phi : array_like, optional
        Solid volume fraction in [0, 0.5): J22 times χ22 (5.1), J12 times χ12 (5.2).
    hcs_order : {None, 1, ..., HCS_MAX, "auto"}, optional
        The reference state of the Sonine orders (`reference_state`); None: the first Sonine one.
    hcs_rtol : float, optional
        Tolerance of hcs_order="auto".
    rtol : float, optional
        Relative tolerance of order "sonine", "auto" and "exact" (default 1e-6).
    float_rtol : float, optional
        The N×N system: estimated float64 rounding of D allowed (FLOAT_LOSS above; default 1e-6).
    check_ordered : bool, optional
        Sonine orders: NaN with ORDERED_PHASE beyond the Santos–Dufty point (default True).
    sonine_corrections : bool, optional
        False: c1 = c2 = 0 throughout (the Gaussian HCS, the dotted line of Fig. 4).
    equipartition : bool, optional
        True: γ = 1 imposed (the dotted line of Fig. 7).
    check_accuracy : bool or None, optional
        Sonine orders on the first-Sonine reference state: NaN with SONINE_INACCURATE where a cheap
        estimate of the error (`tracerdiff.api.models.sonine_error`: the truncation from the
        neighbouring order or the last correction, plus the reference state's error) says the
        value is no approximation.  None (default, with check_ordered): flag where that estimate
        exceeds 0.12 (D[1]) or 0.15 (other orders) — on the random samples of
        benchmarks/bench_phase.py and bench_honesty.py no OK value is then more than 10 % off the
        exact solver; for disks (dim=2) the disks' estimate and thresholds 0.12, 0.28
        (`models.ERROR_MODELS`, benchmarks/bench_auto2d.py); True: the stricter 10 % (it also
        flags points of the paper's figures within a few per cent); False: no check.
    full_output : bool, optional
        Return a `Result`.
    dim : {3, 2}, optional
        Spatial dimension: 3 hard spheres (default), 2 hard disks (`reference_state`); for disks
        the Sonine orders 1 … N_MAX and "sonine" on the first Sonine HCS, "exact" (the
        tail-resolving solver on the disks' kernel; for heavy disks the heavy-intruder path
        with the next Kramers–Moyal order, error KM_ERROR_2D/μ² where it answers alone) and
        "auto" (the
        ladder D[1], D[2], D[N], exact with the disks' error model); improved reference states
        are NotImplementedError.

    Returns
    -------
    ndarray or float, or Result
        D*; NaN where the method has no answer.  Result: method per element ("D[1]", "D[2]",
        "D[N]", "exact"), error (order "sonine": the last correction; "auto": the estimated error;
        "exact": the two-grid estimate), order (the Sonine order used; 0 for exact), reference
        (the HCS state), diagnostics: "rounding" and "correction" (the N×N system), "tau_v"
        (the exact solver: the slowest l = 1 relaxation time, units 1/ν0), "hcs_order" ("auto":
        M of the reference state per point, 1 first-Sonine, 0 exact).

    Examples
    --------
    >>> import tracerdiff as td

    The elastic self-diffusion limit, D* = (3/(16√π)) √2 · 2 for μ = ω = 1 ((3.28c) at α = 1):

    >>> print(f"{td.diffusion(1.0, 1.0, 1.0, order=1):.6f}")
    0.149603
    """
    full = flag("full_output", full_output)
    pts = points(alpha, mu, omega, alpha22, phi, dim)
    opts = _check(order, hcs_order, hcs_rtol, rtol, float_rtol, check_ordered, sonine_corrections, equipartition,
                  pts.dim)
    f = _flat(pts, *opts, accuracy=_accuracy(check_accuracy, opts[0], pts.dim, opts[6]))
    return _result(pts, f) if full else pts.out(f.value)


def _elastic_d(pts, opts, f):
    """The elastic D (α12 = α22 = 1) in the same approximation as the answer f, and its status."""
    order, hcs, hcs_rtol, rtol, float_rtol, sonine, check, equi = opts
    el = points(1.0, pts.mu, pts.omega, 1.0, pts.phi, pts.dim)
    if order in ("auto", "exact"):
        return _flat(el, *opts)
    n = pts.size
    ok = np.zeros(n, dtype=np.int8)
    d0 = pts.kernels.dstar0_first(pts.mu, pts.s12) / pts.chi12
    if order == 1:
        return replace(f, value=d0, status=ok)
    if order == 2 and hcs == 1:
        return replace(f, value=d0 * pts.kernels.lambda_elastic(pts.mu), status=ok)
    # The N×N system at the order(s) the inelastic element used: the elastic HCS is Maxwellian
    # exactly (γ = 1, c1 = c2 = 0 at every Sonine order).
    zero = np.zeros(n)
    value = np.full(n, np.nan)
    for N in np.unique(f.order):
        if N < 1:
            continue
        k = np.nonzero(f.order == N)[0]
        value[k] = galerkin.solve(int(N), pts.mu[k], 2.0 / (1.0 + pts.mu[k]), zero[k], zero[k], zero[k],
                                  el.scale[k], dim=pts.dim)[0]
    return replace(f, value=value, status=ok)


@floats_quiet
def diffusion_ratio(alpha: ArrayLike, mu: ArrayLike, omega: ArrayLike, *, reference: str = "D0[1]",
                    order: int | str = 2, alpha22: ArrayLike | None = None, phi: ArrayLike = 0.0,
                    hcs_order: int | str | None = None, hcs_rtol: float | None = None,
                    rtol: float | None = None, float_rtol: float | None = None, check_ordered: bool = True,
                    sonine_corrections: bool = True, equipartition: bool = False,
                    check_accuracy: bool | None = None, full_output: bool = False, dim: int = 3) -> Value | Result:
    """D/D0[1] (Figs. 4–6) or D(α)/D(1) (Figs. 7–9).

    Parameters
    ----------
    alpha, mu, omega : array_like
        As for `diffusion`.
    reference : {"D0[1]", "elastic"}, optional
        "D0[1]": the dilute elastic first Sonine value derived from (3.20), (3.28c) with the
        derived prefactor (16√π/3)(σ12/σ2)² √μ12.  "elastic": the elastic value at the same φ in
        the same approximation (D0[1]/χ12, D0[2]/χ12; for order ≥ 3 and "sonine" the N×N system at
        α12 = α22 = 1 at the order the inelastic element used; for "exact" and "auto" the same
        method at α12 = α22 = 1, "auto" then adding the two estimated errors).
    order, alpha22, phi, hcs_order, hcs_rtol, rtol, float_rtol, check_ordered, sonine_corrections, equipartition, dim
        As for `diffusion` (D0[1] of disks for dim=2).
    check_accuracy : bool or None, optional
        As for `diffusion`: the inelastic D's SONINE_INACCURATE flag, so that a ratio is no more
        trusted than its numerator (the paper's figures, which plot the truncated expansions at
        every α, pass False).
    full_output : bool, optional
        Return a `Result` (status: the worse of the two Ds').

    Returns
    -------
    ndarray or float, or Result

    Examples
    --------
    >>> import tracerdiff as td
    >>> print(f"{td.diffusion_ratio(1.0, 1.0, 1.0, order=1):.12f}")
    1.000000000000
    """
    if not (isinstance(reference, str) and reference in ("D0[1]", "elastic")):
        raise ValueError(f"reference must be 'D0[1]' or 'elastic', got {reference!r}")
    full = flag("full_output", full_output)
    pts = points(alpha, mu, omega, alpha22, phi, dim)
    opts = _check(order, hcs_order, hcs_rtol, rtol, float_rtol, check_ordered, sonine_corrections, equipartition,
                  pts.dim)
    f = _flat(pts, *opts, accuracy=_accuracy(check_accuracy, opts[0], pts.dim, opts[6]))
    if reference == "D0[1]":
        ref = pts.kernels.dstar0_first(pts.mu, pts.s12)
        status, error = f.status, f.error
    else:
        el = _elastic_d(pts, opts, f)
        ref = el.value
        status = worst(f.status, el.status)
        error = f.error + el.error if opts[0] == "auto" else f.error
    value = np.where(np.isin(status, KEEPS_VALUE), f.value / ref, np.nan) if reference == "elastic" else f.value / ref
    if not full:
        return pts.out(value)
    return result(pts, value, status, f.method, error, f.order, f.state, **f.diagnostics)


@floats_quiet
def nu_star(alpha: ArrayLike, mu: ArrayLike, omega: ArrayLike, *, alpha22: ArrayLike | None = None,
            phi: ArrayLike = 0.0, check_ordered: bool = True, sonine_corrections: bool = True,
            full_output: bool = False, dim: int = 3) -> dict[str, Value] | Result:
    """The collision frequencies ν_a*, ν_b*, ν_c*, ν_d* of (b1)–(b5), (b12) at the HCS (with χ12).

    They are moments of the first-Sonine HCS (γ of (c11), c2 of (2.15)) around a Maxwellian at
    rest, so they are NaN beyond the Santos–Dufty point (ORDERED_PHASE) unless
    check_ordered=False, and where the HCS has no γ (NO_ROOT, POLE, NOT_CONVERGED).

    Parameters
    ----------
    alpha, mu, omega, alpha22, phi, check_ordered, sonine_corrections, dim
        As for `diffusion`.
    full_output : bool, optional
        Return a `Result` whose value is the dict.

    Returns
    -------
    dict or Result
        {"nu_a", "nu_b", "nu_c", "nu_d"}: arrays of the broadcast shape.

    Examples
    --------
    >>> import tracerdiff as td

    Elastic, μ = ω = 1: ν_a* = (8√π/3)(σ12/σ2)² μ12/√μ21 = 4√π/(3√2):

    >>> print(f"{td.nu_star(1.0, 1.0, 1.0)['nu_a']:.6f}")
    3.342171
    """
    full = flag("full_output", full_output)
    pts = points(alpha, mu, omega, alpha22, phi, dim)
    _, _, sonine, check, _ = reference_options(None, None, sonine_corrections, check_ordered)
    state = reference.build(pts, 1, None, sonine, False, check)
    nus = first_sonine.nu_star(np.where(state.status == OK, state.theta, 1.0), state.c2, pts, sonine)
    value = {k: pts.out(np.where(state.status == OK, v, np.nan))
             for k, v in zip(("nu_a", "nu_b", "nu_c", "nu_d"), nus)}
    if not full:
        return value
    out = pts.out
    return Result(value, out(state.status), state.method, out(np.full(pts.size, np.nan)),
                  out(np.ones(pts.size, dtype=np.int16)), state.reshaped(), {})


@floats_quiet
def Lambda(alpha: ArrayLike, mu: ArrayLike, omega: ArrayLike, *, alpha22: ArrayLike | None = None,
           phi: ArrayLike = 0.0, hcs_order: int | str | None = None, hcs_rtol: float | None = None,
           check_ordered: bool = True, sonine_corrections: bool = True, equipartition: bool = False,
           full_output: bool = False, dim: int = 3) -> Value | Result:
    """Λ = D[2]/D[1] of (3.19): the second Sonine approximation over the first.

    Parameters
    ----------
    alpha, mu, omega, alpha22, phi, hcs_order, hcs_rtol, check_ordered, sonine_corrections, equipartition, dim
        As for `diffusion`.
    full_output : bool, optional
        Return a `Result` (status: the worse of D[2]'s and D[1]'s).

    Returns
    -------
    ndarray or float, or Result

    Examples
    --------
    >>> import tracerdiff as td

    Elastic, μ = 1: Λ = (30μ² + 16μ + 13)/(30μ² + 16μ + 12) = 59/58 (3.23):

    >>> print(f"{td.Lambda(1.0, 1.0, 1.0):.12f}")
    1.017241379310
    """
    full = flag("full_output", full_output)
    pts = points(alpha, mu, omega, alpha22, phi, dim)
    f = []
    for order in (2, 1):
        opts = _check(order, hcs_order, hcs_rtol, None, None, check_ordered, sonine_corrections, equipartition,
                      pts.dim)
        f.append(_flat(pts, *opts))
    status = worst(f[0].status, f[1].status)
    value = np.where(status == OK, f[0].value / f[1].value, np.nan)
    if not full:
        return pts.out(value)
    return result(pts, value, status, "D[2]/D[1]", np.nan, 2, f[0].state)


@floats_quiet
def D0_1(mu: ArrayLike, omega: ArrayLike, *, dim: int = 3) -> Value:
    """Elastic first Sonine D*0[1] (dilute): the derived elastic limit of (3.20), (3.28c).

    Parameters
    ----------
    mu, omega : array_like
        μ = m1/m2 > 0, ω = σ1/σ2 > 0.
    dim : {3, 2}, optional
        3 spheres (default); 2 disks, D*0[1] = √(1+μ)/(4√(πμ) σ12/σ2) (1/(2√(2π)) for self-diffusion).

    Returns
    -------
    ndarray or float

    Examples
    --------
    >>> import tracerdiff as td
    >>> print(f"{td.D0_1(1.0, 1.0):.6f}")     # 3√2/(8√π)
    0.149603
    """
    dim = dimension(dim)
    mu_ = positive("mu", mu)
    om = positive("omega", omega)
    broadcast_shape(mu=mu_, omega=om)
    return kernels_of(dim).dstar0_first(mu_, size_ratio(om))[()]


@floats_quiet
def D0_2(mu: ArrayLike, omega: ArrayLike, *, dim: int = 3) -> Value:
    """Elastic second Sonine D*0[2] = D*0[1] (30μ²+16μ+13)/(30μ²+16μ+12), (3.23).

    Parameters
    ----------
    mu, omega : array_like
        μ = m1/m2 > 0, ω = σ1/σ2 > 0.
    dim : {3, 2}, optional
        3 spheres (default); 2 disks, Λ0 = (24μ²+8μ+11)/(24μ²+8μ+10), derived the same way.

    Returns
    -------
    ndarray or float

    Examples
    --------
    >>> import tracerdiff as td
    >>> print(f"{td.D0_2(1.0, 1.0):.6f}")     # (59/58) 3√2/(8√π)
    0.152183
    """
    dim = dimension(dim)
    d0 = D0_1(mu, omega, dim=dim)
    # Λ_el = 1 + 1/(30μ² + 16μ + 12) is 1 in float64 beyond μ ~ 1e8; capping μ keeps the ratio
    # of the two quadratics from becoming inf/inf at μ ≳ 1e154
    return (d0 * kernels_of(dim).lambda_elastic(np.minimum(positive("mu", mu), 1e100)))[()]

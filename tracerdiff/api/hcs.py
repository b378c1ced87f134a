"""The HCS quantities: γ = T1/T, c1, and the gas's c2 and ζ*; the reference state itself."""
from __future__ import annotations

import numpy as np

from .. import reference
from ..reference import ReferenceState
from ..solvers import first_sonine, hcs_sonine
from ..solvers.gas_fixed_point import gas_tabulated
from ..status import OK, Result, floats_quiet
from ..validate import broadcast_shape, dimension, flag, kernels_of, packing, points, restitution
from .options import ArrayLike, Value, hcs_order_of, reference_options, result

__all__ = ["temperature_ratio", "c1", "c2", "zeta_star", "reference_state"]


def _state(alpha, mu, omega, alpha22, phi, hcs_order, hcs_rtol, sonine_corrections, check_ordered,
           equipartition=False, dim=3):
    pts = points(alpha, mu, omega, alpha22, phi, dim)
    hcs, rtol, sonine, check, equi = reference_options(hcs_order, hcs_rtol, sonine_corrections, check_ordered,
                                                       equipartition)
    if hcs == "exact" and not sonine:
        raise ValueError("sonine_corrections=False sets c1 = c2 = 0 (the Gaussian HCS); the exact "
                         "solver has no such mode")
    return pts, reference.build(pts, hcs, rtol, sonine, equi, check)


@floats_quiet
def reference_state(alpha: ArrayLike, mu: ArrayLike, omega: ArrayLike, *, alpha22: ArrayLike | None = None,
                    phi: ArrayLike = 0.0, hcs_order: int | str | None = None, hcs_rtol: float | None = None,
                    check_ordered: bool = True, sonine_corrections: bool = True, equipartition: bool = False,
                    dim: int = 3) -> ReferenceState:
    """The HCS reference state at the points: γ, θ, ζ*, the gas a_k and impurity b_k.

    Parameters
    ----------
    alpha, mu, omega : array_like
        α12 (impurity–gas restitution), μ = m1/m2, ω = σ1/σ2; broadcast together.
    alpha22 : array_like, optional
        Gas–gas restitution α22 (default: alpha).
    phi : array_like, optional
        Solid volume fraction (χ22 (5.1), χ12 (5.2)); default 0, the dilute gas.
    hcs_order : {None, 1, 2, ..., HCS_MAX, "auto", "exact"}, optional
        None or 1: the paper's first Sonine approximation ((2.15), (c10), (c11)); M: the Sonine
        HCS to order M; "auto": the smallest M whose γ changes by ≤ hcs_rtol from M − 1, and the
        exact state where the series does not get there or beyond the Santos–Dufty point (NaN
        only where the exact solver has no answer either); "exact": the tail-resolving solution
        (no Sonine truncation).
    hcs_rtol : float, optional
        Tolerance of hcs_order="auto" (the change of γ between Sonine orders) and of the exact
        reference state ("exact", and the exact points of "auto": γ checked on a 1.3× finer grid,
        `error` its estimated relative error, ABOVE_RTOL above it); default 1e-4.
    check_ordered : bool, optional
        For the Sonine orders: mark points beyond the Santos–Dufty point ORDERED_PHASE (NaN γ and
        b_k there: no Sonine order around a Maxwellian at rest applies). Default True.
    sonine_corrections : bool, optional
        False: the Gaussian HCS (c1 = c2 = 0; hcs_order 1 only).
    equipartition : bool, optional
        True: impose γ = 1 (hcs_order 1 only; no ordered-phase check).
    dim : {3, 2}, optional
        Spatial dimension: 3 hard spheres (the paper, default), 2 hard disks (φ the area fraction,
        Henderson's χ22 and the tracer limit of Jenkins–Mancini's χ12; ν0 = n2 σ2^{d−1} v0).  For
        disks the Sonine HCS orders 1 … HCS_MAX and "exact" are available (the tail-resolving solver
        on the disks' kernel; for the gas alone, c2 and zeta_star, the Sonine orders only), and
        NotImplementedError otherwise.

    Returns
    -------
    ReferenceState
        Arrays of the broadcast shape (scalars for scalar input); see `tracerdiff.ReferenceState`.

    Examples
    --------
    >>> import tracerdiff as td

    An impurity mechanically identical to the grains has γ = 1 and c1 = c2:

    >>> s = td.reference_state(0.9, 1.0, 1.0)
    >>> print(f"{float(s.gamma):.6f} {float(s.c1):.6f} {float(s.c2):.6f} {s.method}")
    1.000000 -0.029121 -0.029121 first_sonine
    """
    return _state(alpha, mu, omega, alpha22, phi, hcs_order, hcs_rtol, sonine_corrections, check_ordered,
                  equipartition, dim)[1].reshaped()


@floats_quiet
def temperature_ratio(alpha: ArrayLike, mu: ArrayLike, omega: ArrayLike, *, alpha22: ArrayLike | None = None,
                      phi: ArrayLike = 0.0, hcs_order: int | str | None = None,
                      hcs_rtol: float | None = None, check_ordered: bool = True,
                      sonine_corrections: bool = True, full_output: bool = False, dim: int = 3) -> Value | Result:
    """γ = T1/T, the impurity-to-gas temperature ratio of the homogeneous cooling state.

    γ follows from the cooling condition ζ1 = ζ2, (c11): with c1 of (c10) and c2 of (2.15) in the
    first Sonine approximation (hcs_order 1, the paper), the Sonine HCS to order M, or the
    tail-resolving solution (hcs_order="exact", valid on both sides of the Santos–Dufty point).

    Parameters
    ----------
    alpha, mu, omega : array_like
        α12, μ = m1/m2, ω = σ1/σ2 (broadcast together).
    alpha22, phi, hcs_order, hcs_rtol, check_ordered, sonine_corrections, dim
        As for `reference_state`.
    full_output : bool, optional
        Return a `Result` (value γ, status, method, error, order, reference) instead of γ.

    Returns
    -------
    ndarray or float, or Result
        γ; NaN where the method has no answer (status NO_ROOT, POLE, NOT_CONVERGED, HCS_*,
        EXACT_UNRESOLVED, or ORDERED_PHASE beyond the Santos–Dufty point for a Sonine order).

    Raises
    ------
    ValueError
        Out-of-domain arguments (named), or keywords that do not apply together.
    TypeError
        Non-numeric arguments, non-boolean flags, unknown keywords.

    Examples
    --------
    >>> import tracerdiff as td

    An impurity mechanically identical to the grains, and the elastic limit (equipartition):

    >>> print(f"{td.temperature_ratio(0.9, 1, 1):.10f} {td.temperature_ratio(1.0, 5, 2):.10f}")
    1.0000000000 1.0000000000
    """
    full = flag("full_output", full_output)
    pts, st = _state(alpha, mu, omega, alpha22, phi, hcs_order, hcs_rtol, sonine_corrections, check_ordered,
                     dim=dim)
    if not full:
        return pts.out(st.gamma)
    return result(pts, st.gamma, st.status, st.method, st.error, st.order, st)


@floats_quiet
def c1(alpha: ArrayLike, mu: ArrayLike, omega: ArrayLike, *, alpha22: ArrayLike | None = None,
       phi: ArrayLike = 0.0, hcs_order: int | str | None = None, hcs_rtol: float | None = None,
       check_ordered: bool = True, full_output: bool = False, dim: int = 3) -> Value | Result:
    """c1 = 2 b2, the impurity's fourth cumulant (2.18): (c10) at the HCS γ (hcs_order 1), or of the
    order-M or exact distribution.

    Statuses as for `temperature_ratio` (NaN beyond the Santos–Dufty point for the Sonine orders
    unless check_ordered=False).

    Parameters
    ----------
    alpha, mu, omega, alpha22, phi, hcs_order, hcs_rtol, check_ordered, dim
        As for `temperature_ratio`.
    full_output : bool, optional
        Return a `Result` (value c1, the reference state, status and reasons).

    Returns
    -------
    ndarray or float, or Result

    Examples
    --------
    >>> import tracerdiff as td

    An impurity mechanically identical to the grains has c1 = c2 of (2.15):

    >>> print(f"{td.c1(0.9, 1, 1):.6f}")
    -0.029121
    """
    full = flag("full_output", full_output)
    pts, st = _state(alpha, mu, omega, alpha22, phi, hcs_order, hcs_rtol, True, check_ordered, dim=dim)
    value = np.where(st.status == OK, st.c1, np.nan)
    if not full:
        return pts.out(value)
    return result(pts, value, st.status, st.method, st.error, st.order, st)


def _gas_sonine(alpha22, hcs_order, dim=3):
    """(c2 = 2 a2, dilute ζ*) of the order-M or tail-resolved gas HCS, per element."""
    a = np.ravel(alpha22)
    if hcs_order == "exact":
        # the table of the tail-resolved gas (gas_fixed_point.gas_tabulated): the background the exact solver uses
        *v, _ = gas_tabulated(a)
        return 2.0 * v[0], v[-1]
    coef, zd, _ = hcs_sonine.gas(a, hcs_order, dim)
    return 2.0 * coef[:, 1], zd


def _gas_order(hcs_order, dim=3):
    hcs = hcs_order_of(hcs_order)
    if hcs == "auto":
        raise ValueError("hcs_order: the gas alone has no 'auto' order (it needs gamma's convergence); use "
                         "temperature_ratio(..., hcs_order='auto', full_output=True).reference")
    hcs = 1 if hcs is None else hcs
    if dim != 3 and hcs == "exact":
        raise NotImplementedError(f"dim={dim}: for hard disks the gas HCS is available at the Sonine orders "
                                  f"(hcs_order 1 … HCS_MAX) only, got hcs_order={hcs!r}")
    return hcs


@floats_quiet
def c2(alpha22: ArrayLike, *, hcs_order: int | str | None = None, dim: int = 3) -> Value:
    """c2 = 2 a2 of the gas HCS (2.14): (2.15) for hcs_order 1, the order-M or tail-resolved gas.

    A property of the gas alone, so it takes the gas–gas restitution α22 only.

    Parameters
    ----------
    alpha22 : array_like
        Gas–gas restitution, in (0, 1].
    hcs_order : {None, 1, ..., HCS_MAX, "exact"}, optional
    dim : {3, 2}, optional
        As for `temperature_ratio`.

    Returns
    -------
    ndarray or float
        NaN where the gas HCS at that order has no solution.

    Examples
    --------
    >>> import tracerdiff as td

    (2.15): c2 = 32(1 − α)(1 − 2α²)/[81 − 17α + 30α²(1 − α)] = −1.984/68.13 at α = 0.9:

    >>> print(f"{td.c2(0.9):.6f}")
    -0.029121
    """
    dim = dimension(dim)
    a = restitution("alpha22", alpha22)
    hcs = _gas_order(hcs_order, dim)
    if hcs == 1:
        return kernels_of(dim).c2_hcs(a)[()]
    return _gas_sonine(a, hcs, dim)[0].reshape(a.shape)[()]


@floats_quiet
def zeta_star(alpha22: ArrayLike, *, phi: ArrayLike = 0.0, hcs_order: int | str | None = None,
              sonine_corrections: bool = True, dim: int = 3) -> Value:
    """ζ* = ζ/ν0, the gas cooling rate (3.21), times χ22 (5.1) for phi > 0.

    Parameters
    ----------
    alpha22 : array_like
        Gas–gas restitution, in (0, 1].
    phi : array_like, optional
        Solid volume fraction.
    hcs_order : {None, 1, ..., HCS_MAX, "exact"}, optional
        The gas HCS used for c2 (and the higher a_k).
    sonine_corrections : bool, optional
        False: the Gaussian gas (c2 = 0; hcs_order 1 only).
    dim : {3, 2}, optional
        As for `temperature_ratio`.

    Returns
    -------
    ndarray or float

    Examples
    --------
    >>> import tracerdiff as td

    (3.21): ζ* = (2/3)√(2π)(1 − α²)(1 + 3c2/32) at α = 0.9:

    >>> print(f"{td.zeta_star(0.9):.6f}")
    0.316639
    """
    dim = dimension(dim)
    a = restitution("alpha22", alpha22)
    ph = packing(phi)
    sonine = flag("sonine_corrections", sonine_corrections)
    hcs = _gas_order(hcs_order, dim)
    if hcs != 1 and not sonine:
        raise ValueError(f"sonine_corrections=False sets c2 = 0 (the Gaussian HCS); it does not apply with "
                         f"hcs_order={hcs!r}")
    broadcast_shape(alpha22=a, phi=ph)
    a, ph = np.broadcast_arrays(a, ph)
    if hcs == 1:
        return first_sonine.gas(a, ph, sonine, dim)[1][()]
    return (kernels_of(dim).chi22(ph) * _gas_sonine(a, hcs, dim)[1].reshape(a.shape))[()]

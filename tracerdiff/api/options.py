"""The keywords of the public functions, checked the same way everywhere, and Result assembly.

Flags take real booleans only; orders and tolerances are validated before any work starts, and
a keyword that the chosen method would ignore is a ValueError naming it.
"""
from numbers import Integral
from typing import Union

import numpy as np
from numpy.typing import ArrayLike

from ..reference import HCS_ORDERS
from ..solvers.galerkin import N_MAX
from ..solvers.hcs_sonine import HCS_MAX
from ..status import Result
from ..validate import flag, tolerance

# what the public functions return: a float for scalar input, an array of the broadcast shape else
Value = Union[float, np.ndarray]

DEFAULT_RTOL = 1e-6          # order="sonine", "auto", "exact": relative tolerance of D*
DEFAULT_FLOAT_RTOL = 1e-6    # the N×N Sonine system: estimated float64 rounding of D* allowed
DEFAULT_HCS_RTOL = 1e-4      # hcs_order="auto": change of γ between Sonine orders allowed
ORDERS = tuple(range(1, N_MAX + 1)) + ("sonine", "auto", "exact")


def order_of(order):
    """order: 1 … N_MAX, "sonine", "auto" or "exact" (ValueError naming the choices)."""
    msg = f"order must be 1 … {N_MAX}, 'sonine', 'auto' or 'exact', got {order!r}"
    if isinstance(order, str):
        if order not in ("sonine", "auto", "exact"):
            raise ValueError(msg)
        return order
    if isinstance(order, (bool, np.bool_)) or not isinstance(order, Integral) or not 1 <= order <= N_MAX:
        raise ValueError(msg)
    return int(order)


def hcs_order_of(hcs_order):
    """hcs_order: None (the method's default), 1 … HCS_MAX, "auto" or "exact"."""
    if hcs_order is None:
        return None
    msg = f"hcs_order must be 1 … {HCS_MAX}, 'auto' or 'exact', got {hcs_order!r}"
    if isinstance(hcs_order, str):
        if hcs_order not in ("auto", "exact"):
            raise ValueError(msg)
        return hcs_order
    if isinstance(hcs_order, (bool, np.bool_)) or not isinstance(hcs_order, Integral) \
            or not 1 <= hcs_order <= HCS_MAX:
        raise ValueError(msg)
    return int(hcs_order)


def reference_options(hcs_order, hcs_rtol, sonine_corrections, check_ordered, equipartition=False):
    """The checked keywords of the reference state: (hcs_order, hcs_rtol, sonine, check, equipartition)."""
    hcs_order = hcs_order_of(hcs_order)
    hcs = 1 if hcs_order is None else hcs_order
    sonine = flag("sonine_corrections", sonine_corrections)
    check = flag("check_ordered", check_ordered)
    equi = flag("equipartition", equipartition)
    if hcs_rtol is not None and hcs not in ("auto", "exact"):
        raise ValueError(f"hcs_rtol applies to hcs_order='auto' and 'exact' only (got hcs_order={hcs!r})")
    rtol = DEFAULT_HCS_RTOL if hcs_rtol is None else tolerance("hcs_rtol", hcs_rtol)
    if hcs != 1 and not sonine:
        raise ValueError(f"sonine_corrections=False sets c1 = c2 = 0 (the Gaussian HCS of the first Sonine "
                         f"approximation); it does not apply with hcs_order={hcs!r}")
    if hcs != 1 and equi:
        raise ValueError(f"equipartition=True imposes gamma = 1 on the first Sonine HCS; it does not apply "
                         f"with hcs_order={hcs!r}")
    if hcs == "exact" and not check:
        raise ValueError("check_ordered=False does not apply with hcs_order='exact': the exact HCS is valid on "
                         "both sides of the Santos-Dufty point")
    return hcs, rtol, sonine, check, equi


def result(pts, value, status, method, error, order, state, **diagnostics):
    """A Result in the call's shape from flat arrays (method: a string or a per-point array)."""
    n = pts.size
    if isinstance(method, str):
        method = np.full(n, method, dtype=object)
    out = pts.out
    return Result(out(value), out(np.asarray(status, dtype=np.int8)), out(method),
                  out(np.broadcast_to(np.asarray(error, dtype=float), (n,))),
                  out(np.broadcast_to(np.asarray(order, dtype=np.int16), (n,))),
                  state.reshaped(), {k: out(v) for k, v in diagnostics.items()})


__all__ = ["order_of", "hcs_order_of", "reference_options", "result", "flag", "tolerance", "ORDERS",
           "HCS_ORDERS", "DEFAULT_RTOL", "DEFAULT_FLOAT_RTOL", "DEFAULT_HCS_RTOL"]

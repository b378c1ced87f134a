"""The diffusion models on flat points: what `diffusion`, `diffusion_ratio` and order="auto" share.

Each returns flat arrays and the reference state it stood on; the public functions (transport.py)
choose, validate and shape.  A Sonine order is computed on the unmarked reference state and the
ordered points are marked afterwards, so that D's own failure codes (NO_CE_SOLUTION, …) keep
precedence over ORDERED_PHASE where both apply.
"""
from dataclasses import dataclass, field

import numpy as np

from .. import reference
from ..solvers import exact, first_sonine, galerkin
from ..status import OK, ORDERED_PHASE

__all__ = ["Flat", "sonine_d", "exact_d", "mark_ordered"]


@dataclass
class Flat:
    """A model's answer at flat points: D*, status, method, error, order, reference state and
    the method's diagnostics (arrays of the points' length)."""
    value: np.ndarray
    status: np.ndarray
    method: object
    error: np.ndarray
    order: np.ndarray
    state: reference.ReferenceState
    diagnostics: dict = field(default_factory=dict)


def sonine_d(pts, order, state, rtol, float_rtol):
    """D*[N] of a Sonine order (1 … N_MAX or "sonine") on `state` (unmarked).

    The closed forms (3.20), (3.19) where the state is the first Sonine one and order ≤ 2, the N×N
    system of (3.11) otherwise (it also takes a_3 … a_M, b_3 … b_M of an improved state)."""
    n = pts.size
    nan = np.full(n, np.nan)
    if order in (1, 2) and state.sonine_hcs is None:
        d, status = first_sonine.dstar(order, state.gamma, state.theta, state.c1, state.c2, state.zeta_star,
                                       state.status, pts, state.method == "first_sonine")
        return Flat(d, status, f"D[{order}]", nan, np.full(n, order, dtype=np.int16), state)
    d, status, used, rounding, correction = galerkin.dstar(order, state.theta, state.c1, state.c2, state.zeta_star,
                                                           state.status, pts, rtol, float_rtol,
                                                           hcs=state.sonine_hcs)
    method = "D[N]" if order == "sonine" else f"D[{order}]"
    error = correction if order == "sonine" else nan
    return Flat(d, status, method, np.where(status == OK, error, np.nan), used, state,
                {"rounding": rounding, "correction": correction})


def mark_ordered(flat):
    """Mark the ordered points of a Sonine model's answer: ORDERED_PHASE where its status is OK
    (and the reference state marked everywhere it is ordered)."""
    o = flat.state.ordered & (flat.status == OK)
    status = np.where(o, ORDERED_PHASE, flat.status).astype(np.int8)
    return Flat(np.where(o, np.nan, flat.value), status, flat.method, np.where(o, np.nan, flat.error),
                flat.order, flat.state.marked(), flat.diagnostics)


def exact_d(pts, rtol, sonine_corrections=True):
    """D* of the exact solver (tail-resolving, (3.11) without Sonine truncation) at every point,
    its two-grid error estimate ≤ rtol (EXACT_UNRESOLVED otherwise); sonine_corrections=False: on
    the Maxwellian gas.  diagnostics: tau_v, the slowest l = 1 relaxation time (units 1/ν0)."""
    r = exact.diffusion_points(pts, rtol=rtol, gas=None if sonine_corrections else "gaussian")
    state = reference.exact_state(pts, r)
    n = pts.size
    return Flat(r["dstar"], r["status"], "exact", r["error"], np.zeros(n, dtype=np.int16), state,
                {"tau_v": r["tau_v"]})

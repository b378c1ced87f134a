"""order="auto": the cheapest diffusion model whose estimated relative error meets rtol.

The ladder is D[1], D[2], the converged D[N] (all on the first-Sonine reference state), then the
exact solver.  Estimated relative error of a Sonine model = its truncation in the Chapman–Enskog
series + the error of its reference state (the first-Sonine HCS γ, c1 and the linear c2):

  truncation  D[1]: 2|D[2] − D[1]|/D[2];  D[2]: 3|D[3] − D[2]|/D[3] (2× is not enough for light
              impurities);  D[N] (the converged order at rtol/10): 10 × its last correction
              (where the corrections shrink slowly, light impurities, the true truncation error is
              several times the last correction: 5× measured at μ = 10⁻³, α = 1);
  reference   HCS_C1 |c1| + HCS_C2 |c2| + HCS_MU_C (μ/μ_c)⁴, μ_c the Maxwellian estimate of the
              Santos–Dufty point: the first-Sonine reference state is exact in the elastic limit
              and its error grows with the Sonine coefficients and near μ_c;
  gas         |c2 − c2_M| (HCS_GAS_LIGHT + HCS_GAS_HEAVY μ/(1+μ)), c2_M = 2 a2 of the gas HCS at
              Sonine order HCS_MAX (the exact solver's gas): the linear c2 of (2.15) misses the
              nonlinear a2 and a3 (at α = 0.7, c2 = 0.0026 but 2 a2 = −0.0012), which moves D by
              up to 1.2 |Δc2| for heavy impurities and ~0.1 |Δc2| for light ones (the exact solver
              on both gases, α = 0.05 … 0.9, ω = 0.1 … 10, μ = 10⁻³ … μ_c/2).

The constants are envelopes of |D[N]/D_exact − 1| at converged N over the stability maps of
benchmarks/bench_sonine.py (not a derivation; that benchmark measures how often the estimate is
honest).  The exact solver's error is its two-grid estimate, but at least EXACT_FLOOR: where both
grids sit at the float64 floor of the collocation solve their difference is no error estimate (on
the stability maps the default grids scatter by 1e-11 … 2e-9 about the n = 80 reference while
differing from each other by less).  Where no model meets rtol the value is NaN with the exact
solver's status (EXACT_UNRESOLVED, NO_CE_SOLUTION); rtol < EXACT_FLOOR leaves only D[N].
"""
import numpy as np

from .. import reference
from ..status import EXACT_UNRESOLVED, OK
from .models import (HCS_C1, HCS_C2, HCS_GAS_HEAVY, HCS_GAS_LIGHT, HCS_MU_C, Flat, exact_d, reference_error,
                     sonine_d)

__all__ = ["auto_d", "AUTO_METHODS", "HCS_C1", "HCS_C2", "HCS_MU_C", "HCS_GAS_LIGHT", "HCS_GAS_HEAVY",
           "EXACT_FLOOR"]

EXACT_FLOOR = 1e-8
AUTO_METHODS = ("D[1]", "D[2]", "D[N]", "exact")


def sonine_candidates(pts, rtol, float_rtol):
    """The Sonine rungs on the first-Sonine state (unmarked): [(Flat, estimated error)] for D[1],
    D[2], D[N], and the state."""
    state = reference.build(pts, 1, check_ordered=True, mark=False)
    d1 = sonine_d(pts, 1, state, rtol, float_rtol)
    d2 = sonine_d(pts, 2, state, rtol, float_rtol)
    d3 = sonine_d(pts, 3, state, rtol, float_rtol)
    dn = sonine_d(pts, "sonine", state, rtol / 10, float_rtol)
    hcs_err = reference_error(pts, state)
    corr = dn.diagnostics["correction"]
    with np.errstate(invalid="ignore", divide="ignore"):
        d2.status = np.where(d3.status == OK, d2.status, d3.status)
        cand = [(d1, 2 * np.abs(d2.value - d1.value) / np.abs(d2.value) + hcs_err),
                (d2, 3 * np.abs(d3.value - d2.value) / np.abs(d3.value) + hcs_err),
                (dn, 10 * np.where(np.isfinite(corr), corr, np.inf) + hcs_err)]
    return cand, state


def auto_d(pts, rtol, float_rtol):
    """order="auto" at flat points: a `Flat` with per-point method ("D[1]", "D[2]", "D[N]" or
    "exact"), the estimated error, the Sonine order (0 for exact), the reference state of the
    model used (the first-Sonine one, or the exact one where the solver answered) and tau_v (exact
    solver only, NaN elsewhere).  Beyond the Santos–Dufty point only the solver answers."""
    n = pts.size
    cand, state = sonine_candidates(pts, rtol, float_rtol)
    value, error, tau_v = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    method = np.full(n, "exact", dtype=object)
    order = np.zeros(n, dtype=np.int16)
    status = np.zeros(n, dtype=np.int8)
    todo = np.ones(n, dtype=bool)
    for k, (flat, e) in enumerate(cand):
        pick = todo & ~state.ordered & (flat.status == OK) & (e <= rtol)
        value[pick], error[pick], method[pick], order[pick] = flat.value[pick], e[pick], AUTO_METHODS[k], \
            flat.order[pick]
        todo &= ~pick
    i = np.nonzero(todo)[0]
    if i.size:                  # the exact solver, to the requested rtol (its two-grid estimate)
        ex = exact_d(pts.take(i), rtol)
        err = np.fmax(ex.error, EXACT_FLOOR)
        ok = np.isfinite(ex.value) & (err <= rtol)
        status[i] = np.where(ok | ~np.isfinite(ex.value), ex.status, EXACT_UNRESOLVED)
        value[i], error[i], tau_v[i] = np.where(ok, ex.value, np.nan), np.where(ok, err, np.nan), ex.diagnostics["tau_v"]
        state = _splice(state, i, ex.state)
    return Flat(value, status, method, error, order, state, {"tau_v": tau_v})


def _splice(state, idx, other):
    """`state` with the points idx replaced by those of `other` (method "auto" when mixed)."""
    kw = {}
    for name in ("gamma", "theta", "zeta_star", "gas_sonine", "impurity_sonine", "status", "order", "error",
                 "ordered"):
        a = np.array(getattr(state, name), copy=True)
        b = getattr(other, name)
        if name in ("gas_sonine", "impurity_sonine") and b.shape[1] < a.shape[1]:
            pad = np.zeros((b.shape[0], a.shape[1] - b.shape[1]))
            b = np.concatenate([b, np.where(np.isnan(b[:, :1]), np.nan, pad)], axis=1)
        a[idx] = b
        kw[name] = a
    method = other.method if idx.size == state.points.size else "mixed"
    dist = np.empty(state.points.size, dtype=object)
    dist[idx] = other.distribution
    return reference.ReferenceState(method=method, equipartition=False, points=state.points, distribution=dist, **kw)

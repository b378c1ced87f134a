"""order="auto": the cheapest diffusion model whose estimated relative error meets rtol.

First the exact table (solvers/exact_table.py: the exact solver's γ, D*, τ_v interpolated, ~10 µs
per point batched; spheres, α22 = α12, φ = 0 inside its domain) where its stated error meets rtol
and τ_v is clear of SLOW_TAU by its own error: cheaper than deciding any Sonine rung (whose
estimate needs D[2], D[3], the reference state and the ordered-phase check) and as accurate as
it says.  Then, at the other points, the ladder by cost per point: D[1], D[2], the converged D[N] (all on the first-Sonine reference
state; ~1 µs, ~1 µs, ~0.1 ms), D[N] on the order-M Sonine reference state (M = 4, 5, the
cheapest M that meets rtol; ~0.4 ms per point batched), then the exact solver (at rtol 1e-3 median
8 ms, mean 14 ms per point over the issue-19 domain, benchmarks/results/bench_exact_speed_1e-3.txt;
at its default 1e-6 median 14 ms, mean 46 ms, bench_exact_speed_session.txt).  Per call the ladder
itself costs ~10–20 ms on one point (its Sonine systems, a few dozen array operations per order):
batch points into one call.  Estimated relative error of a first-Sonine model = its
truncation in the Chapman–Enskog series + the error of its reference state (the first-Sonine
HCS γ, c1 and the linear c2):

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
honest).

The improved rung (`improved_rung`): D_M = D[N] (rtol/10) on the order-M Sonine HCS, estimated
error 10 × its last correction + HCS_STEP |D_M − D_{M−1}|/D_M (the change with the HCS order; M
starts at 4: D_2 against the first-Sonine D_1 is no estimate, the two agree by coincidence — on
the 2000 points of bench_phase.py's seed 20, |D_2/D_exact − 1| is up to 1500× |D_2 − D_1|/D_2 —
and D_3 against D_2 covered the actual error at only 90–93 % of the points it accepted).
HCS_STEP = 5 measured there (α ∈ [0.05, 1], μ ∈ [1e-3, 1e3], ω ∈ [0.1, 10]): at rtol 1e-3 the
estimate covers the actual error at 97 % (M = 4) and 99 % (M = 5) of the points it accepts, and
on the held-out seed 21 alike (HCS_STEP = 3: 96–98 %); the misses are strong dissipation
(α ≈ 0.3) where the HCS series is asymptotic.  On the seed-1904 random sample (benchmarks/bench_honesty.py,
results/bench_honesty.txt, 4379 points): 99.2 % (M = 4) and 100 % (M = 5).  Beyond the Santos–Dufty point (the check on the first-Sonine state) no Sonine
rung is used.

The exact solver answers where its two-grid estimate (at least EXACT_FLOOR: where both grids sit
at the float64 floor of the collocation solve their difference is no error estimate) is ≤ rtol,
and its reported error is rtol itself: the two-grid difference is no bound — at rtol 1e-3 on the
seed-20 sample the actual difference from the default (rtol 1e-6) solve was up to 3.6·10³ × the
two-grid estimate (and 24× at the 95th percentile), yet below 0.42 rtol at every point.  Where no
model meets rtol: the exact solver's best answer with its own estimate as `.error` and status
ABOVE_RTOL (heavy impurities, whose heavy-intruder error (grid.heavy_alone) and finest grids stay above rtol),
or NaN with its status (EXACT_UNRESOLVED, NO_CE_SOLUTION); rtol < EXACT_FLOOR leaves only D[N].

Hard disks (dim = 2): the ladder D[1] → D[2] → D[N] → exact (the N×N system on an improved
reference state is 3-D only), the same truncation estimates (at α = 1, where the first-Sonine state
is exact, they cover the 2-D actual error with room: actual/estimate ≤ 0.83, 0.78, 0.52 for D[1],
D[2], D[N] at rtol 1e-3; benchmarks/auto2d_calibrate.py) and the reference-state terms with the
disks' constants (models.ERROR_MODELS[2], measured on the 2-D exact solver); beyond the disks'
located μ_c (phase.ordered_phase) every point goes to the exact solver.
"""
import numpy as np

from .. import reference
from ..solvers.hcs_sonine import HCS_MAX
from ..status import ABOVE_RTOL, OK
from .models import (HCS_C1, HCS_C2, HCS_GAS_HEAVY, HCS_GAS_LIGHT, HCS_MU_C, Flat, exact_d, reference_error,
                     sonine_d, table_d)

__all__ = ["auto_d", "AUTO_METHODS", "HCS_C1", "HCS_C2", "HCS_MU_C", "HCS_GAS_LIGHT", "HCS_GAS_HEAVY",
           "EXACT_FLOOR", "HCS_STEP", "IMPROVED_ORDERS"]

EXACT_FLOOR = 1e-8
AUTO_METHODS = ("exact table", "D[1]", "D[2]", "D[N]", "D[N] hcs_order=M", "exact")
IMPROVED_ORDERS = tuple(range(4, HCS_MAX + 1))      # the M tried on the improved rung, cheapest first
HCS_STEP = 5.0      # the improved rung's reference-state error: HCS_STEP × |D_M − D_{M−1}|/D_M (see module doc)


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


def improved_rung(pts, idx, rtol, float_rtol):
    """The rung D[N] on the order-M Sonine reference state at the points idx (not ordered):
    for M = 4, 5 in turn (D_3 computed first for the difference), the converged D_M = D[N] (rtol/10)
    on the order-M HCS, its estimated
    error 10 × its last correction + HCS_STEP |D_M − D_{M−1}|/D_M, taken at the first M where that
    is ≤ rtol.  Returns (positions into idx picked, value, error, Sonine order N, M, the
    order-M states by M with the positions they hold)."""
    picked, value, error, n_used, m_used, states = [], [], [], [], [], []
    live = np.arange(idx.size)                      # positions into idx still open
    prev = None
    for M in (IMPROVED_ORDERS[0] - 1,) + IMPROVED_ORDERS:
        if not live.size:
            break
        sub = pts.take(idx[live])
        st = reference.build(sub, M, check_ordered=False, mark=False)
        f = sonine_d(sub, "sonine", st, rtol / 10, float_rtol)
        d = np.where(f.status == OK, f.value, np.nan)
        if prev is not None:
            with np.errstate(invalid="ignore", divide="ignore"):
                e = 10 * f.diagnostics["correction"] + HCS_STEP * np.abs(d - prev) / np.abs(d)
            pick = np.isfinite(e) & (e <= rtol)
            k = np.nonzero(pick)[0]
            if k.size:
                picked.append(live[k]), value.append(d[k]), error.append(e[k]), n_used.append(f.order[k])
                m_used.append(np.full(k.size, M, dtype=np.int16)), states.append((live[k], st.take(k)))
            keep = ~pick & np.isfinite(d)          # where D_M has no value, the higher M is not tried
            live, d = live[keep], d[keep]
        prev = d
    cat = (lambda xs, dt: np.concatenate(xs).astype(dt) if xs else np.zeros(0, dtype=dt))
    return (cat(picked, np.intp), cat(value, float), cat(error, float), cat(n_used, np.int16),
            cat(m_used, np.int16), states)


def auto_d(pts, rtol, float_rtol):
    """order="auto" at flat points: a `Flat` with per-point method ("exact table", "D[1]", "D[2]",
    "D[N]", "D[N] hcs_order=M" or "exact"), the estimated error, the Sonine order (0 for exact and
    the table), the reference state of the model used (the table's, the first-Sonine one, the
    order-M one, or the exact one where the solver answered) and the diagnostics tau_v (exact
    solver and table, NaN elsewhere) and hcs_order (M of the improved rung, 1 for the
    first-Sonine rungs, 0 for exact and the table).  The exact table first, where it answers within
    rtol (a lookup, ~10 µs per point: cheaper than deciding any Sonine rung, whose error estimate
    needs D[2], D[3] and the ordered-phase check); the Sonine ladder and the solver at the rest.
    Beyond the Santos–Dufty point only the table and the solver answer."""
    tab = table_d(pts, rtol)
    took = np.isfinite(tab.value)
    if not took.any():
        return _ladder(pts, rtol, float_rtol)
    n = pts.size
    value, error, status = tab.value.copy(), tab.error.copy(), tab.status.copy()
    method = np.full(n, AUTO_METHODS[0], dtype=object)
    order = np.zeros(n, dtype=np.int16)
    hcs = np.zeros(n, dtype=np.int16)
    tau_v = tab.diagnostics["tau_v"].copy()
    state = tab.state
    i = np.nonzero(~took)[0]
    if i.size:
        r = _ladder(pts.take(i), rtol, float_rtol)
        value[i], error[i], status[i], method[i], order[i] = r.value, r.error, r.status, r.method, r.order
        hcs[i], tau_v[i] = r.diagnostics["hcs_order"], r.diagnostics["tau_v"]
        state = _splice(state, i, r.state)
    return Flat(value, status, method, error, order, state, {"tau_v": tau_v, "hcs_order": hcs})


def _ladder(pts, rtol, float_rtol):
    """`auto_d` without the table: the Sonine rungs, then the exact solver."""
    n = pts.size
    cand, state = sonine_candidates(pts, rtol, float_rtol)
    value, error, tau_v = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    method = np.full(n, "exact", dtype=object)
    order = np.zeros(n, dtype=np.int16)
    hcs = np.zeros(n, dtype=np.int16)
    status = np.zeros(n, dtype=np.int8)
    todo = np.ones(n, dtype=bool)
    for k, (flat, e) in enumerate(cand):
        pick = todo & ~state.ordered & (flat.status == OK) & (e <= rtol)
        value[pick], error[pick], method[pick], order[pick] = flat.value[pick], e[pick], AUTO_METHODS[k + 1], \
            flat.order[pick]
        hcs[pick] = 1
        todo &= ~pick
    i = np.nonzero(todo & ~state.ordered & (state.status == OK))[0]
    if i.size and pts.dim == 3:     # D[N] on the order-M Sonine HCS (the N×N system on it: spheres only)
        k, v, e, nn, mm, states = improved_rung(pts, i, rtol, float_rtol)
        j = i[k]
        value[j], error[j], order[j], hcs[j] = v, e, nn, mm
        method[j] = [f"D[N] hcs_order={m}" for m in mm]
        todo[j] = False
        for pos, st in states:
            state = _splice(state, i[pos], st)
    i = np.nonzero(todo)[0]
    if i.size:                  # the exact solver, to the requested rtol (its two-grid estimate)
        ex = exact_d(pts.take(i), rtol)
        err = np.fmax(ex.error, EXACT_FLOOR)
        have = np.isfinite(ex.value)
        ok = have & (err <= rtol)
        status[i] = np.where(ok | ~have, ex.status, ABOVE_RTOL)
        # reported: rtol itself, not the two-grid difference (module doc: it underestimates);
        # above rtol the solver's own estimate, with ABOVE_RTOL
        value[i], error[i], tau_v[i] = ex.value, np.where(ok, rtol, err), ex.diagnostics["tau_v"]
        state = _splice(state, i, ex.state)
    return Flat(value, status, method, error, order, state, {"tau_v": tau_v, "hcs_order": hcs})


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

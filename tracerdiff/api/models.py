"""The diffusion models on flat points: what `diffusion`, `diffusion_ratio` and order="auto" share.

Each returns flat arrays and the reference state it stood on; the public functions (transport.py)
choose, validate and shape.  A Sonine order is computed on the unmarked reference state and the
ordered points are marked afterwards, so that D's own failure codes (NO_CE_SOLUTION, …) keep
precedence over ORDERED_PHASE where both apply.
"""
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .. import reference
from ..solvers import exact, exact_table, first_sonine, galerkin, hcs_sonine
from ..solvers.grid import SLOW_TAU
from ..solvers.maxwellian import mu_c_estimate
from ..status import EXACT_UNRESOLVED, INACCURATE, OK, ORDERED_PHASE, SLOW_RELAXATION, SONINE_INACCURATE

__all__ = ["Flat", "sonine_d", "exact_d", "mark_ordered", "mark_inaccurate", "sonine_error", "reference_error",
           "flag_threshold", "ErrorModel", "ERROR_MODELS", "HCS_C1", "HCS_C2", "HCS_MU_C", "HCS_GAS_LIGHT",
           "HCS_GAS_HEAVY", "FLAG_D1", "FLAG_DN"]

# The error of the first-Sonine reference state in a Sonine D (order="auto"'s estimate, and the
# SONINE_INACCURATE flag): envelopes of |D[N]/D_exact − 1| at converged N over the stability maps of
# benchmarks/bench_sonine.py (api/auto.py says how they were measured).
HCS_C1 = 0.25
HCS_C2 = 0.06
HCS_MU_C = 0.05
HCS_GAS_LIGHT = 0.1
HCS_GAS_HEAVY = 1.3

# diffusion's default accuracy check (check_accuracy=None): a Sonine D on the first-Sonine state is
# SONINE_INACCURATE where `sonine_error` exceeds FLAG_D1 (D[1]) or FLAG_DN (D[2], D[N], "sonine").
# Chosen on the 2×2000 random points of benchmarks/bench_phase.py (seeds 20, 21; α ∈ [0.05, 1],
# μ ∈ [1e-3, 1e3], ω ∈ [0.1, 10]): the smallest estimate at an OK value more than 10 % off the
# exact solver is 0.144 for D[1] (light impurities, where D[1] is 12 % off even elastically),
# 0.19 for D[2], 0.18 for "sonine" (none for D[10]); the thresholds keep a margin of 1.2 below
# them, and flag 3–6× fewer points within 3 % of the exact solver than check_accuracy=True's 10 %.
# Checked on the held-out sample of benchmarks/bench_honesty.py (μ to 1e4, ω to 20).
FLAG_D1 = 0.12
FLAG_DN = 0.15


@dataclass(frozen=True)
class ErrorModel:
    """The constants of `reference_error` and of the default accuracy check in one dimension."""
    c1: float
    c2: float
    mu_c: float
    gas_light: float
    gas_heavy: float
    flag_d1: float
    flag_dn: float


# Hard disks: the same forms, their constants measured, not copied, on the 2-D exact solver at the
# 1000 random points of benchmarks/auto2d_sample.py (seed 210; α ∈ [0.05, 1], μ ∈ [1e-3, 1e3],
# ω ∈ [0.1, 10]; results/auto2d_calibrate.txt) by benchmarks/auto2d_calibrate.py: the envelope
# with the smallest mean log estimate that covers, at every point where the exact solver answers
# and the first-Sonine state is not ordered, what each rung's truncation estimate leaves of its
# actual error (≤ 5 %; 5-fold cross-validation: 99.8 % of left-out points covered).  It needs only
# c1 = 0.21 and the gas term 1.1 |c2 − c2_M|: the |c2|, (μ/μ_c)⁴ and heavy terms fit to zero (every
# disk point above the Maxwellian μ_c estimate was then taken as ordered).  Since the check uses the
# located μ_c (phase.ordered_phase, generated/_phase_table_2d.py: 1.1–1.9 × the estimate in μ_c + 1),
# the points between the two are not ordered, and there D[1], D[2] can be 10–30 % off with small
# truncation estimates: mu_c = 0.11 (μ/μ_c,estimate)⁴ is 1.2 × the least constant that flags every
# OK value > 10 % off at seed 210 and the 300 points near μ_c of benchmarks/bench_phase.py --dim2
# (seed 319; 0.086); the held-out seed 211 needs 0.097, the held-out near sample (seed 320) see
# results/bench_phase_2d.txt.
# Flag thresholds: the smallest estimate at an OK value > 10 % off (D[1] 0.156, D[2] 0.342,
# D[10] 0.362, "sonine" none) / 1.2, as in 3-D.  Checked on the held-out seed 211
# (benchmarks/bench_auto2d.py, results/bench_auto2d.txt): auto's actual error ≤ .error at all 811
# points where the exact solver answers (rtol 1e-2, 1e-3, 1e-6); OK values > 10 % off with the
# default check 0 for orders 1, 2, 10, "sonine" (186, 69, 1, 0 unchecked).
ERROR_MODELS = {3: ErrorModel(HCS_C1, HCS_C2, HCS_MU_C, HCS_GAS_LIGHT, HCS_GAS_HEAVY, FLAG_D1, FLAG_DN),
                2: ErrorModel(c1=0.21, c2=0.0, mu_c=0.11, gas_light=1.1, gas_heavy=0.0, flag_d1=0.12, flag_dn=0.28)}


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


_C2_NODES = 4097           # `reference_error`'s c2_M(α22) sampled on [0, 1], linearly interpolated


@lru_cache(maxsize=2)
def _c2_sonine_gas(dim=3):
    """2 a2 of the gas HCS at Sonine order HCS_MAX on _C2_NODES points of α22 ∈ [0, 1] (the table of
    hcs_sonine.gas; NaN where it has no solution): linear interpolation in it errs by < 1e-7, far
    below what an error estimate needs, at 1/100 of the table's cost per point."""
    x = np.linspace(0.0, 1.0, _C2_NODES)
    coef, _, status = hcs_sonine.gas(x, hcs_sonine.HCS_MAX, dim)
    return x, np.where(status == OK, 2.0 * coef[:, 1], np.nan)


def reference_error(pts, state, model=None):
    """The estimated relative error that the first-Sonine reference state adds to a Sonine D;
    model: the `ErrorModel` (default ERROR_MODELS[pts.dim]); its terms are linear in the constants."""
    m = ERROR_MODELS[pts.dim] if model is None else model
    mu_c = mu_c_estimate(pts.alpha, pts.alpha22, pts.omega, pts.phi, pts.dim)
    x, c2_grid = _c2_sonine_gas(pts.dim)
    c1, c2 = state.c1, state.c2
    c2_m = np.interp(pts.alpha22, x, c2_grid)
    c2_m = np.where(np.isfinite(c2_m), c2_m, c2)     # the exact solver's fallback likewise
    return (m.c1 * np.abs(c1) + m.c2 * np.abs(c2) + m.mu_c * (pts.mu / mu_c) ** 4
            + np.abs(c2 - c2_m) * (m.gas_light + m.gas_heavy * pts.mu / (1.0 + pts.mu)))


def sonine_error(pts, order, flat, rtol, float_rtol, model=None):
    """A cheap estimate of the relative error of a Sonine D on the first-Sonine state (the
    SONINE_INACCURATE flag): the reference state's (`reference_error`) plus the truncation's —
    D[1]: 2|D[2] − D[1]|/D[2]; D[2]: |D[2] − D[1]|/D[2] (the closed forms, no N×N solve); D[N]
    (N ≥ 3, "sonine"): 10 × its last correction.  On 2000 random points (α ∈ [0.05, 1],
    μ ∈ [1e-3, 1e3], ω ∈ [0.1, 10]) every OK value more than 10 % from the exact solver has an
    estimate above 10 % (benchmarks/bench_phase.py); NaN where the auxiliary order has no value."""
    herr = reference_error(pts, flat.state, model)
    with np.errstate(invalid="ignore", divide="ignore"):
        if order in (1, 2):
            other = sonine_d(pts, 3 - order, flat.state, rtol, float_rtol).value
            d1, d2 = (flat.value, other) if order == 1 else (other, flat.value)
            return (3 - order) * np.abs(d2 - d1) / np.abs(d2) + herr
        return 10 * flat.diagnostics["correction"] + herr


def flag_threshold(order, dim=3):
    """The estimated error (`sonine_error`) above which diffusion's default accuracy check makes a
    Sonine D on the first-Sonine state SONINE_INACCURATE: FLAG_D1 for D[1], FLAG_DN otherwise
    (ERROR_MODELS[dim]'s)."""
    m = ERROR_MODELS[dim]
    return m.flag_d1 if order == 1 else m.flag_dn


def mark_inaccurate(pts, order, flat, rtol, float_rtol, threshold=INACCURATE):
    """SONINE_INACCURATE (NaN) where a Sonine D on the first-Sonine state has status OK and an
    estimated error (`sonine_error`) not below `threshold` (INACCURATE: check_accuracy=True's 10 %;
    `flag_threshold`: the default check); other states are returned as given."""
    if flat.state.method != "first_sonine" or flat.state.equipartition:
        return flat
    ok = flat.status == OK
    if not ok.any():
        return flat
    bad = ok & ~(sonine_error(pts, order, flat, rtol, float_rtol) <= threshold)
    return Flat(np.where(bad, np.nan, flat.value), np.where(bad, SONINE_INACCURATE, flat.status).astype(np.int8),
                flat.method, np.where(bad, np.nan, flat.error), flat.order, flat.state, flat.diagnostics)


def mark_ordered(flat):
    """Mark the ordered points of a Sonine model's answer: ORDERED_PHASE where its status is OK
    (and the reference state marked everywhere it is ordered)."""
    o = flat.state.ordered & (flat.status == OK)
    status = np.where(o, ORDERED_PHASE, flat.status).astype(np.int8)
    return Flat(np.where(o, np.nan, flat.value), status, flat.method, np.where(o, np.nan, flat.error),
                flat.order, flat.state.marked(), flat.diagnostics)


def table_d(pts, rtol):
    """D* of the exact table (solvers/exact_table.py) where it answers within rtol: spheres, α22 =
    α12, φ = 0, inside its domain, its leaf's stated error ≤ rtol and τ_v clear of SLOW_TAU by its
    own error (the status is then OK or SLOW_RELAXATION); elsewhere NaN with status
    EXACT_UNRESOLVED (the caller solves those).  error: the leaf's stated error; diagnostics: tau_v."""
    n = pts.size
    nan = np.full(n, np.nan)
    status = np.full(n, EXACT_UNRESOLVED, dtype=np.int8)
    value, gamma, tau, err = nan.copy(), nan.copy(), nan.copy(), np.full(n, np.inf)
    use = np.zeros(n, dtype=bool)
    if pts.dim == 3 and exact_table.available():
        i = np.nonzero((pts.alpha == pts.alpha22) & (pts.phi == 0))[0]
        if i.size:
            d, g, t, e, te = exact_table.lookup(pts.alpha[i], pts.mu[i], pts.omega[i])
            slow = t > SLOW_TAU * np.exp(te)
            fast = t < SLOW_TAU * np.exp(-te)
            ok = (e <= rtol) & (slow | fast) & np.isfinite(d) & np.isfinite(g)
            j = i[ok]
            value[j], gamma[j], tau[j], err[j] = d[ok], g[ok], t[ok], e[ok]
            status[j] = np.where(slow[ok], SLOW_RELAXATION, OK)
            use[j] = True
    state = reference.table_state(pts, np.where(use, gamma, np.nan), np.where(use, err, np.nan))
    return Flat(value, status, "exact table", np.where(use, err, np.nan), np.zeros(n, dtype=np.int16), state,
                {"tau_v": tau})


def exact_d(pts, rtol, sonine_corrections=True):
    """D* of the exact solver (tail-resolving, (3.11) without Sonine truncation) at every point,
    its two-grid error estimate ≤ rtol (EXACT_UNRESOLVED otherwise); sonine_corrections=False: on
    the Maxwellian gas.  diagnostics: tau_v, the slowest l = 1 relaxation time (units 1/ν0)."""
    r = exact.diffusion_points(pts, rtol=rtol, gas=None if sonine_corrections else "gaussian")
    state = reference.exact_state(pts, r)
    n = pts.size
    return Flat(r["dstar"], r["status"], "exact", r["error"], np.zeros(n, dtype=np.int16), state,
                {"tau_v": r["tau_v"]})

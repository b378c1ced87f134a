"""Diffusion: D* of (3.26) in the first and second Sonine approximations (3.20), (3.19)
(closed-form kernels) and at any order N ≤ N_MAX (the N×N system of (3.11), `sonine.py`),
the converged Sonine order (`order="sonine"`), the cheapest model meeting a tolerance
(`order="auto"`, issue 12), the ratios of Figs. 4-9 and the collision frequencies.
"""
import numpy as np

from generated import _kernels as kernels

from . import hcs_sonine, sonine
from ._inputs import _inputs, _out, _packing, _positive
from .hcs import _attach_sonine, _hcs, _hcs_order, _mark_ordered, _result
from .sonine import N_MAX
from .status import (D_NONPOSITIVE, DET_NONPOSITIVE, DIVERGENCE_FACTOR, EXACT_UNRESOLVED, FLOAT_LOSS,
                     NO_CE_SOLUTION, OK, SERIES_DIVERGING, SERIES_NOT_CONVERGED, Result, reasons_of)

_EPS = np.finfo(float).eps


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
        raise ValueError(f"order must be 1 … {N_MAX}, 'sonine', 'auto' or 'exact', got {order!r}")
    status[(status == OK) & ~(d > 0)] = D_NONPOSITIVE
    d = np.where(status == OK, d, np.nan)
    return d, status


def _order(order):
    msg = f"order must be 1 … {N_MAX}, 'sonine', 'auto' or 'exact', got {order!r}"
    if isinstance(order, str):
        if order not in ("sonine", "auto", "exact"):
            raise ValueError(msg)
        return order
    if isinstance(order, (bool, np.bool_)) or not isinstance(order, (int, np.integer)) \
            or not 1 <= order <= N_MAX:
        raise ValueError(msg)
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
    """D*[N] from the N×N system (tracerdiff/sonine.py), or the converged order ("sonine").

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
    converge = order == "sonine"
    if converge:
        # A convergence test at rtol needs rounding well below rtol, not below float_rtol.
        float_rtol = max(float_rtol, rtol / 10)
    hcs = None
    if "hcs" in pack:        # the Sonine-order HCS: its a_{k≥3}, b_{k≥3} terms too (NaN rows are not OK)
        hcs = {k: np.nan_to_num(pack["hcs"][k]) for k in ("a", "b")}
    inc = sonine.Incremental(th, a, c1, c2, zeta, scale, hcs)
    if not converge and good.size:
        inc.fill(order, good)                # a fixed order needs every entry: one evaluation
    prev = np.full(n, np.nan)
    prev_err = np.full(n, np.nan)
    smallest = np.full(n, np.inf)          # smallest significant relative correction so far
    hist = np.full((n, 3), np.nan)         # the last three corrections Δ_{N−1}, Δ_{N−2}, Δ_{N−3}
    lower = np.full(n, OK, dtype=np.int8)  # first structural failure at an order below N
    active = good
    last = N_MAX if converge else order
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
        if converge or N == last:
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
        if converge and N > 1:
            conv = alive & (step <= rtol)
            done = active[conv]
            d[done], rounding[done], used[done] = prev[done], prev_err[done], N - 1
            correction[done] = step[conv]
        if converge or N == last:
            used[active[~alive]] = N
        if N == last and not converge:
            d[active], rounding[active], used[active] = dN, err, N
            correction[active] = step if N > 1 else np.nan
        if N > 1:
            smallest[active] = np.minimum(smallest[active], np.where(significant, step, np.inf))
            hist[active] = np.column_stack([np.where(significant, step, np.nan), h[:, 0], h[:, 1]])
        prev[active], prev_err[active] = dN, err
        active = active[alive & ~conv]
    if converge:
        status[active] = SERIES_NOT_CONVERGED
        used[active] = N_MAX
    d = np.where(status == OK, d, np.nan)
    return d, status, used, rounding, correction


def diffusion(alpha, mu, omega, *, order=2, alpha22=None, phi=0.0, sonine_corrections=True,
              equipartition=False, full_output=False, rtol=1e-6, float_rtol=1e-6, hcs_order=None,
              hcs_rtol=1e-4):
    """Reduced diffusion coefficient D* = ν0 D/(n2 v0²) of (3.26) from the HCS γ of (c11).

    order=1, 2: the closed forms (3.20), (3.19).  order=3 … N_MAX: the N×N Sonine system of
    (3.11) (tracerdiff/sonine.py); with hcs_order > 1 every order uses it (the closed forms
    know only c1, c2; the N×N system also takes a3 … aM and b3 … bM).
    order="sonine": the converged Sonine order, the smallest N whose next order changes D by
    less than rtol (relative); SERIES_NOT_CONVERGED where N_MAX is reached first, and
    SERIES_DIVERGING where the corrections grow again (|D[N] − D[N−1]| > 2 × the smallest
    earlier correction, or both parities grow): at strong dissipation the series is asymptotic.
    Its test uses the last correction as the error; where corrections shrink slowly (light
    impurities) the true truncation error is several times rtol.
    order="auto": the cheapest model whose estimated relative error is ≤ rtol (issue 12, item
    4; `_auto`): D[1], D[2], the converged D[N] or the exact solver; `full_output=True` gives
    `.method` and `.error`.  It chooses its reference state itself (the first-Sonine HCS for the
    Sonine models, the exact HCS for the solver), so hcs_order, sonine_corrections=False and
    equipartition=True are ValueErrors with it.
    order="exact": the tail-resolving solver (tracerdiff/exact.py), grid error ≤ rtol.
    On the N×N path every order k ≤ N must have a physical solution (else DET_NONPOSITIVE,
    NO_CE_SOLUTION or D_NONPOSITIVE), and FLOAT_LOSS marks elements whose estimated float64
    rounding (a bound, typically 50-100× the actual error) exceeds float_rtol (for "sonine":
    max(float_rtol, rtol/10)); `full_output=True` gives the order used,
    the estimate and the last correction (a fixed order N does not promise convergence).
    Every Sonine order (1 … N_MAX, "sonine") is NaN with ORDERED_PHASE beyond the Santos–Dufty
    point μ_c (`tracerdiff.exact.ordered_phase`); "auto" and "exact" answer there.
    sonine_corrections=False sets c1 = c2 = 0 throughout (the dotted line of Fig. 4);
    equipartition=True imposes γ = 1 (the dotted line of Fig. 7) and skips the γ solve.
    hcs_order: the HCS reference state of the Sonine orders (γ, ζ*, c1 = 2 b2, c2 = 2 a2),
    None or 1 (the paper's first Sonine approximation), 2 … HCS_MAX or "auto"
    (`temperature_ratio`); every coefficient on the full output.
    """
    order = _order(order)
    hcs_rtol = _positive("hcs_rtol", hcs_rtol)[()]
    rtol = _positive("rtol", rtol)[()]
    float_rtol = _positive("float_rtol", float_rtol)[()]
    if order == "auto":
        for bad, why in ((hcs_order is not None, f"hcs_order={hcs_order!r}"),
                         (not sonine_corrections, "sonine_corrections=False"),
                         (equipartition, "equipartition=True")):
            if bad:
                raise ValueError(f"order='auto' chooses its model and reference state itself (first-Sonine "
                                 f"HCS for D[1], D[2], D[N], the exact HCS for the solver): {why} does not "
                                 f"apply; use a fixed order or order='sonine' with it")
        res = _auto(alpha, mu, omega, alpha22, phi, rtol, float_rtol)
        return res if full_output else res.value
    hcs_order = _hcs_order(1 if hcs_order is None else hcs_order, sonine_corrections)
    if order == "exact":                       # the tail-resolving solver, tracerdiff/exact.py
        if equipartition:
            raise ValueError("equipartition=True imposes gamma = 1; order='exact' solves for the HCS")
        from .exact import _result as _exact_result
        res = _exact_result(alpha, mu, omega, alpha22, phi, sonine_corrections, {}, rtol=rtol)
        return res if full_output else res.value
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    shape, gamma, theta, c1, c2, zeta, status, pack = _hcs(al, mu_, om, al22, ph,
                                                          sonine_corrections, equipartition,
                                                          hcs_order, hcs_rtol)
    used = rounding = None
    if order in (1, 2) and hcs_order == 1:
        d, status = _dstar(order, gamma, theta, c1, c2, zeta, status, pack, sonine_corrections)
    else:
        d, status, used, rounding, correction = _dstar_galerkin(order, theta, c1, c2, zeta, status,
                                                                pack, rtol, float_rtol)
    ordered = None
    if not equipartition:
        status, d, gamma, c1, ordered = _mark_ordered(status, al, mu_, om, al22, ph, d, gamma, c1)
    if not full_output:
        return _out(d.reshape(shape), scalar)
    res = _result(shape, scalar, d, status, gamma, c1, c2, zeta)
    _attach_sonine(res, shape, scalar, pack, c1, c2, ordered)
    if used is not None:
        res.order = _out(used.reshape(shape), scalar)
        res.rounding = _out(rounding.reshape(shape), scalar)
        res.correction = _out(correction.reshape(shape), scalar)
    return res


# --- order="auto": the cheapest model whose estimated error meets rtol (issue 12, item 4) -----
# Estimated relative error of a Sonine model = its truncation in the Chapman–Enskog series + the
# error of its reference state (the first-Sonine HCS γ, c1 and the linear c2):
#   truncation  D[1]: 2|D[2] − D[1]|/D[2];  D[2]: 3|D[3] − D[2]|/D[3] (2× is not enough for light
#               impurities);  D[N] (the converged order at rtol/10): 10 × its last correction
#               (where the corrections shrink slowly, light impurities, the true truncation error is
#               several times the last correction: 5× measured at μ = 10⁻³, α = 1);
#   reference   HCS_C1 |c1| + HCS_C2 |c2| + HCS_MU_C (μ/μ_c)⁴, μ_c the Maxwellian estimate of the
#               Santos–Dufty point: the first-Sonine reference state is exact in the elastic limit
#               and its error grows with the Sonine coefficients and near μ_c;
#   gas         |c2 − c2_M| (HCS_GAS_LIGHT + HCS_GAS_HEAVY μ/(1+μ)), c2_M = 2 a2 of the gas HCS at
#               Sonine order HCS_MAX (the exact solver's gas): the linear c2 of (2.15) misses the
#               nonlinear a2 and a3 (at α = 0.7, c2 = 0.0026 but 2 a2 = −0.0012), which moves D by
#               up to 1.2 |Δc2| for heavy impurities and ~0.1 |Δc2| for light ones (the exact solver
#               on both gases, α = 0.05 … 0.9, ω = 0.1 … 10, μ = 10⁻³ … μ_c/2).
#               The constants are envelopes of |D[N]/D_exact − 1| at converged N over the stability
#               maps of benchmarks/bench_sonine.py (not a derivation; that benchmark measures how
#               often the estimate is honest).
# The exact solver's error is its two-grid estimate, but at least EXACT_FLOOR: where both grids sit
# at the float64 floor of the collocation solve their difference is no error estimate (on the
# stability maps the default grids scatter by 1e-11 … 2e-9 about the n = 80 reference while
# differing from each other by less).  Where no model meets rtol the value is NaN with the exact
# solver's status (EXACT_UNRESOLVED, NO_CE_SOLUTION); rtol < EXACT_FLOOR leaves only D[N].
HCS_C1 = 0.25
HCS_C2 = 0.06
HCS_MU_C = 0.05
HCS_GAS_LIGHT = 0.1
HCS_GAS_HEAVY = 1.3
EXACT_FLOOR = 1e-8
AUTO_METHODS = ("D[1]", "D[2]", "D[N]", "exact")


def _sonine_models(al, mu_, om, al22, ph, rtol, float_rtol):
    """The Sonine candidates of order="auto" on the first-Sonine HCS: [(D, status, estimated
    error)] for D[1], D[2], D[N], the converged order of D[N], the ORDERED_PHASE mask and the
    HCS (γ, c1, c2, ζ*) they used; flat arrays."""
    from .exact import mu_c_estimate, ordered_phase
    shape, gamma, theta, c1, c2, zeta, status, pack = _hcs(al, mu_, om, al22, ph, True, False)
    d1, s1 = _dstar(1, gamma, theta, c1, c2, zeta, status, pack, True)
    d2, s2 = _dstar(2, gamma, theta, c1, c2, zeta, status, pack, True)
    d3, s3, *_ = _dstar_galerkin(3, theta, c1, c2, zeta, status, pack, rtol, float_rtol)
    dn, sn, used, _, corr = _dstar_galerkin("sonine", theta, c1, c2, zeta, status, pack, rtol / 10, float_rtol)
    ordered = ordered_phase(al, mu_, om, al22, ph).ravel()
    al_, mu_r, om_, al22_, ph_ = (np.ravel(x) for x in (al, mu_, om, al22, ph))
    mu_c = mu_c_estimate(al_, al22_, om_, ph_)
    coef, _, gas_status = hcs_sonine.gas(al22_, hcs_sonine.HCS_MAX)
    c2_m = np.where(gas_status == OK, 2.0 * coef[:, 1], c2)     # the exact solver's fallback likewise
    hcs_err = (HCS_C1 * np.abs(c1) + HCS_C2 * np.abs(c2) + HCS_MU_C * (mu_r / mu_c) ** 4
               + np.abs(c2 - c2_m) * (HCS_GAS_LIGHT + HCS_GAS_HEAVY * mu_r / (1.0 + mu_r)))
    with np.errstate(invalid="ignore", divide="ignore"):
        cand = [
            (d1, s1, 2 * np.abs(d2 - d1) / np.abs(d2) + hcs_err),
            (d2, np.where(s3 == OK, s2, s3), 3 * np.abs(d3 - d2) / np.abs(d3) + hcs_err),
            (dn, sn, 10 * np.where(np.isfinite(corr), corr, np.inf) + hcs_err),
        ]
    return cand, used, ordered, (gamma, c1, c2, zeta)


def _auto(alpha, mu, omega, alpha22, phi, rtol, float_rtol):
    """order="auto" (full output): a `Result` with `.method` (per element "D[1]", "D[2]", "D[N]"
    or "exact"), `.error` (estimated relative error), `.order` (Sonine order; 0 for exact),
    `.tau_v` (exact solver only) and the HCS quantities of the model used."""
    from .exact import _result as _exact_result
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    shape = al.shape
    cand, used, ordered, (gamma, c1, c2, zeta) = _sonine_models(al, mu_, om, al22, ph, rtol, float_rtol)
    al_, mu_r, om_, al22_, ph_ = (np.ravel(x) for x in (al, mu_, om, al22, ph))
    n = al_.size
    value = np.full(n, np.nan)
    error = np.full(n, np.nan)
    tau_v = np.full(n, np.nan)
    method = np.full(n, "exact", dtype=object)
    order = np.zeros(n, dtype=np.int16)
    out_status = np.zeros(n, dtype=np.int8)
    gamma, c1, c2, zeta = gamma.copy(), c1.copy(), c2.copy(), zeta.copy()
    todo = np.ones(n, dtype=bool)
    for k, (d, s, e) in enumerate(cand):
        pick = todo & ~ordered & (s == OK) & (e <= rtol)
        value[pick], error[pick], method[pick] = d[pick], e[pick], AUTO_METHODS[k]
        order[pick] = used[pick] if k == 2 else k + 1
        todo &= ~pick
    i = np.nonzero(todo)[0]
    if i.size:                  # the exact solver, to the requested rtol (its two-grid estimate)
        ex = _exact_result(al_[i], mu_r[i], om_[i], al22_[i], ph_[i], True, {}, rtol=rtol)
        err = np.fmax(ex.error, EXACT_FLOOR)
        ok = np.isfinite(ex.value) & (err <= rtol)
        out_status[i] = np.where(ok | ~np.isfinite(ex.value), ex.status, EXACT_UNRESOLVED)
        value[i], error[i], tau_v[i] = np.where(ok, ex.value, np.nan), np.where(ok, err, np.nan), ex.tau_v
        gamma[i], c1[i], c2[i], zeta[i] = ex.gamma, ex.c1, ex.c2, ex.zeta_star
    rs = lambda x: _out(np.reshape(x, shape), scalar)
    res = Result(rs(value), rs(out_status), rs(gamma), rs(c1), rs(c2), rs(zeta))
    res.method, res.error, res.order, res.tau_v = rs(method), rs(error), rs(order), rs(tau_v)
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
        ref[k] = sonine.solve(int(N), mu_[k], 2.0 * mu21[k], zero[k], zero[k], zero[k], pack[k])[0]
    return ref.reshape(shape)[()] if shape else ref[0]


def diffusion_ratio(alpha, mu, omega, *, reference="D0[1]", order=2, alpha22=None, phi=0.0,
                    sonine_corrections=True, equipartition=False, full_output=False, **options):
    """D/D0[1] (Figs. 4-6; reference="D0[1]", the dilute elastic first Sonine value derived
    from (3.20), i.e. (3.28c) with the derived prefactor (16√π/3)(σ12/σ2)² √μ12) or
    D(α)/D(1) (Figs. 7-9; reference="elastic": the elastic value at the same φ in the same
    approximation, D0[1]/χ12 or D0[2]/χ12; for order ≥ 3 the N×N system at α12 = α22 = 1,
    for "sonine" the elastic D at the order the inelastic element used, for "exact" the exact
    solver at α12 = α22 = 1, and for "auto" the auto value at α12 = α22 = 1 with the same rtol:
    `.error` is then the sum of the two estimated errors)."""
    res = diffusion(alpha, mu, omega, order=order, alpha22=alpha22, phi=phi,
                    sonine_corrections=sonine_corrections, equipartition=equipartition,
                    full_output=True, **options)
    if reference == "D0[1]":
        ref = D0_1(mu, omega)
    elif reference == "elastic":
        if order in ("auto", "exact"):
            el = diffusion(1.0, mu, omega, order=order, alpha22=1.0, phi=phi,
                           sonine_corrections=sonine_corrections, full_output=True, **options)
            ref = el.value
            if order == "auto":
                res.error = res.error + el.error
        else:
            ref = D0_1(mu, omega) / kernels.chi12(_packing(phi), _positive("omega", omega))
            if order == 2:
                ref = ref * kernels.lambda_elastic(_positive("mu", mu))
            elif order != 1:
                ref = _elastic_galerkin(mu, omega, phi, res, order, options)
    else:
        raise ValueError(f"reference must be 'D0[1]' or 'elastic', got {reference!r}")
    value = res.value / ref
    if not full_output:
        return value
    res.value = value
    return res


def nu_star(alpha, mu, omega, *, alpha22=None, phi=0.0, sonine_corrections=True, check_ordered=True,
            full_output=False):
    """dict of ν_a*, ν_b*, ν_c*, ν_d* (b1)-(b5), (b12) at the HCS (with χ12 for phi > 0).

    They are moments of the first-Sonine HCS (γ of (c11), c2 of (2.15)) around a Maxwellian at
    rest, so, like γ and c1 of `temperature_ratio`, they are NaN beyond the Santos–Dufty point
    μ_c (status ORDERED_PHASE; the check is `tracerdiff.exact.ordered_phase`, one exact HCS solve
    per point above the Maxwellian estimate of μ_c), and NaN where the HCS has no γ (NO_ROOT,
    POLE, NOT_CONVERGED).  check_ordered=False skips the ORDERED_PHASE check and returns the
    truncated expansion's numbers beyond μ_c (not collision frequencies of the impurity there).
    full_output=True adds "status" (codes of tracerdiff.status per element) and "reasons"."""
    from .hcs import _check_ordered_flag
    _check_ordered_flag(check_ordered)
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    shape, gamma, theta, c1_, c2_, zeta, status, pack = _hcs(al, mu_, om, al22, ph,
                                                            sonine_corrections, False)
    if sonine_corrections:
        nus = kernels.nu_star(theta, pack["mu"], pack["alpha"], c2_, pack["s12"])
    else:
        nus = kernels.nu_star_gaussian(theta, pack["mu"], pack["alpha"], pack["s12"])
    nus = [np.where(status == OK, pack["chi12"] * v, np.nan) for v in nus]
    if check_ordered:
        status, *nus, _ = _mark_ordered(status, al, mu_, om, al22, ph, *nus)
    out = {k: _out(np.reshape(v, shape), scalar) for k, v in zip(("nu_a", "nu_b", "nu_c", "nu_d"), nus)}
    if full_output:
        out["status"] = _out(np.reshape(status, shape), scalar)
        out["reasons"] = _out(reasons_of(np.reshape(status, shape)), scalar)
    return out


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

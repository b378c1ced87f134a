"""The cheapest model whose estimated error meets rtol (issue 12, item 4): D[1], D[2], the
converged Sonine order D[N], or the exact solver (tracerdiff/exact.py).

Estimated relative error of a Sonine model = its truncation in the Chapman–Enskog series +
the error of its reference state (the first-Sonine HCS γ, c1 and the linear c2):

  truncation   D[1]: 2|D[2] − D[1]|/D[2];  D[2]: 3|D[3] − D[2]|/D[3] (2× is not enough for light impurities);
               D[N] (the Sonine 'auto' order at rtol/10): 10 × its last correction (where the
               corrections shrink slowly, light impurities, the true truncation error is
               several times the last correction: 5× measured at μ = 10⁻³, α = 1);
  reference    HCS_C1 |c1| + HCS_C2 |c2| + HCS_MU_C (μ/μ_c)⁴ (μ_c the Maxwellian estimate of
               the Santos–Dufty point): the first-Sonine reference state is exact in the
               elastic limit, its error grows with the Sonine coefficients and near μ_c; the constants
               are an envelope of |D[N]/D_exact − 1| at converged N over the (μ, α) map of
               benchmarks/bench_exact.py (not a derivation; the benchmark measures how often
               the estimate is honest).
The exact solver's error is its grid error estimate (two grids).  Where no model meets rtol
the value is NaN with the status of the exact solver (EXACT_UNRESOLVED, NO_CE_SOLUTION).
"""
import numpy as np

from ._inputs import _inputs, _out, _positive
from .status import OK, SLOW_RELAXATION, Result

HCS_C1 = 0.25
HCS_C2 = 0.06
HCS_MU_C = 0.05
METHODS = ("D[1]", "D[2]", "D[N]", "exact")


def diffusion_auto(alpha, mu, omega, *, rtol=1e-3, alpha22=None, phi=0.0, full_output=False):
    """D* from the cheapest of D[1], D[2], D[N], exact whose estimated relative error ≤ rtol.

    full_output=True: a `Result` with `.method` (per element: "D[1]", "D[2]", "D[N]", "exact"),
    `.error` (the estimated relative error), `.order` (the Sonine order for D[N]) and the HCS
    quantities of the model used."""
    from .diffusion import _dstar, _dstar_galerkin
    from .exact import _diffusion_point, _impurity_c1, ordered_phase
    from .hcs import _hcs
    rtol = float(_positive("rtol", rtol))
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    shape, gamma, theta, c1, c2, zeta, status, pack = _hcs(al, mu_, om, al22, ph, True, False)
    n = theta.size
    d1, s1 = _dstar(1, gamma, theta, c1, c2, zeta, status, pack, True)
    d2, s2 = _dstar(2, gamma, theta, c1, c2, zeta, status, pack, True)
    d3, s3, *_ = _dstar_galerkin(3, theta, c1, c2, zeta, status, pack, rtol, 1e-6)
    dn, sn, used, _, corr = _dstar_galerkin("auto", theta, c1, c2, zeta, status, pack, rtol / 10, 1e-6)
    ordered = ordered_phase(al, mu_, om, al22, ph).ravel()
    # near the Santos–Dufty point the Sonine expansion around a Maxwellian at rest degrades
    # (1.6 % at α = 0.68, μ = 10 with c1 small): a term steep in μ/μ_c(Maxwellian estimate)
    al_, mu_r, om_, al22_, ph_ = (np.ravel(x) for x in (al, mu_, om, al22, ph))
    with np.errstate(divide="ignore"):
        mu_c = (1 + al_) * (1 + om_) ** 2 / (np.sqrt(2) * (1 - al22_**2)) - 1
    hcs_err = HCS_C1 * np.abs(c1) + HCS_C2 * np.abs(c2) + HCS_MU_C * (mu_r / mu_c) ** 4
    with np.errstate(invalid="ignore", divide="ignore"):
        cand = [
            (d1, s1, 2 * np.abs(d2 - d1) / np.abs(d2) + hcs_err),
            (d2, np.where(s3 == OK, s2, s3), 3 * np.abs(d3 - d2) / np.abs(d3) + hcs_err),
            (dn, sn, 10 * np.where(np.isfinite(corr), corr, np.inf) + hcs_err),
        ]
    value = np.full(n, np.nan)
    error = np.full(n, np.nan)
    method = np.full(n, "", dtype=object)
    order = np.zeros(n, dtype=np.int16)
    out_status = np.zeros(n, dtype=np.int8)
    g_out, c1_out = gamma.copy(), c1.copy()
    todo = np.ones(n, dtype=bool)
    for k, (d, s, e) in enumerate(cand):
        pick = todo & ~ordered & (s == OK) & (e <= rtol)
        value[pick], error[pick], method[pick] = d[pick], e[pick], METHODS[k]
        order[pick] = (1, 2, 0)[k] if k < 2 else 0
        if k == 2:
            order[pick] = used[pick]
        todo &= ~pick
    for i in np.nonzero(todo)[0]:
        r = _diffusion_point(float(al.ravel()[i]), float(mu_.ravel()[i]), float(om.ravel()[i]),
                             float(al22.ravel()[i]), float(ph.ravel()[i]), None, None, {}, rtol=min(rtol, 1e-6))
        out_status[i] = r.status
        method[i] = "exact"
        if r.status in (OK, SLOW_RELAXATION):
            value[i], error[i], g_out[i] = r.dstar, max(r.error, 1e-15), r.gamma
            c1_out[i] = _impurity_c1(r.hcs, float(mu_.ravel()[i]))
    if not full_output:
        return _out(value.reshape(shape), scalar)
    rs = lambda x: _out(np.reshape(x, shape), scalar)
    res = Result(rs(value), rs(out_status), rs(g_out), rs(c1_out), rs(c2), rs(zeta))
    res.method, res.error, res.order = rs(method), rs(error), rs(order)
    return res

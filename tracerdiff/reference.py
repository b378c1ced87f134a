"""Layer 3: the HCS reference state every transport quantity stands on.

A `ReferenceState` holds, per point, γ = T1/T (and θ = μ/γ), the gas cooling rate ζ*, the gas
Sonine coefficients a_k and the impurity's b_k (S_k = L_k^{(1/2)}, k = 0 … HCS_MAX; c2 = 2 a2 of
(2.14), c1 = 2 b2 of (2.18)), how they were obtained (method, Sonine order) and a status.  One
function, `build`, makes it for every hcs_order:

    1        the paper's first Sonine approximation: c2 of (2.15), γ from (c11) with c1 of (c10)
             ("first_sonine"; "gaussian" with sonine_corrections=False: c1 = c2 = 0)
    2 … M    the Sonine HCS to order M, gas and impurity (solvers/hcs_sonine.py; "sonine")
    "auto"   the smallest M whose γ changes by ≤ hcs_rtol from M − 1 ("sonine"); where the Sonine
             HCS does not converge (AUTO_FALLBACK codes) or, with check_ordered, beyond the
             Santos–Dufty point, the exact state ("mixed")
    "exact"  the tail-resolving solution on the tail-resolved gas (solvers/exact.py; "exact")

Beyond the Santos–Dufty point μ_c no Sonine order around a Maxwellian at rest applies: with
check_ordered (solvers/phase.py) such points of a Sonine method get status ORDERED_PHASE and NaN
γ and b_k; the exact method is valid on both sides and records `ordered` from its Φ1.
"""
from dataclasses import dataclass, fields, replace

import numpy as np

from .solvers import exact, first_sonine, hcs_sonine, phase
from .solvers.hcs_sonine import HCS_MAX
from .solvers.maxwellian import theta_gaussian
from .solvers.gas_fixed_point import gas_tabulated
from .solvers.grid import sonine_background
from .status import (ABOVE_RTOL, EXACT_UNRESOLVED, HCS_NO_SOLUTION, HCS_NOT_A_DISTRIBUTION, HCS_NOT_CONVERGED, HCS_SERIES_DIVERGING,
                     HCS_SERIES_NOT_CONVERGED, KEEPS_VALUE, OK, ORDERED_PHASE, reasons_of)
from .validate import Points

__all__ = ["ReferenceState", "build", "marked", "exact_state", "table_state", "HCS_ORDERS"]

HCS_ORDERS = tuple(range(1, HCS_MAX + 1)) + ("auto", "exact")


@dataclass(frozen=True, eq=False)
class ReferenceState:
    """The HCS reference state at the points of a call (arrays of the call's shape; a trailing
    axis k = 0 … HCS_MAX for the Sonine coefficients).

    Attributes
    ----------
    gamma : ndarray
        γ = T1/T (NaN where status is not OK).
    theta : ndarray
        θ = μ/γ = m1 T/(m2 T1), the variable of the emitted kernels.
    zeta_star : ndarray
        ζ* = ζ/ν0 of the gas (3.21), with χ22 (5.1) for φ > 0.
    gas_sonine, impurity_sonine : ndarray
        a_k and b_k, k = 0 … HCS_MAX (a_0 = b_0 = 1, a_1 = b_1 = 0): Φ2 ∝ e^{-c²}[1 + Σ a_k
        S_k(c²)], Φ1 ∝ e^{-θc²}[1 + Σ b_k S_k(θc²)]; for the exact method the Sonine moments of
        the tail-resolved distributions.
    status : ndarray of int8
        tracerdiff.status codes.
    method : str
        "first_sonine", "gaussian", "sonine", "exact" or "exact table" (mixed ones "mixed").
    order : ndarray of int
        The HCS Sonine order used per point (1 for the first Sonine approximation, 0 for exact).
    error : ndarray
        Estimated relative error of γ where the method gives one, else NaN.
    ordered : ndarray of bool
        Beyond the Santos–Dufty point (checked for Sonine methods with check_ordered; from Φ1 for
        the exact method; False where not checked).
    equipartition : bool
        γ = 1 imposed (the paper's Fig. 7 dotted line).
    points : tracerdiff.validate.Points
        The points (flat) and the derived scales χ12, χ22, σ12/σ2.
    distribution : ndarray of object or None
        The exact method's solution per point (`solvers.grid.ExactHCS`: Φ1 on its grid).
    """
    gamma: np.ndarray
    theta: np.ndarray
    zeta_star: np.ndarray
    gas_sonine: np.ndarray
    impurity_sonine: np.ndarray
    status: np.ndarray
    method: str
    order: np.ndarray
    error: np.ndarray
    ordered: np.ndarray
    equipartition: bool
    points: Points
    distribution: object = None

    @property
    def c1(self):
        """c1 = 2 b2: (c10) for the first Sonine approximation, (c5) of the distribution otherwise."""
        return 2.0 * self.impurity_sonine[..., 2]

    @property
    def c2(self):
        """c2 = 2 a2: (2.15) for the first Sonine approximation."""
        return 2.0 * self.gas_sonine[..., 2]

    @property
    def reasons(self):
        return reasons_of(self.status)

    @property
    def sonine_hcs(self):
        """{"a": a_k, "b": b_k} (flat) where the state carries coefficients beyond c1, c2 (the terms
        the N×N Sonine system adds for them), None for the first Sonine approximation."""
        if self.method in ("first_sonine", "gaussian"):
            return None
        return {"a": self.gas_sonine, "b": self.impurity_sonine}

    def reshaped(self):
        """The same state with its arrays in the call's shape (scalars for scalar input)."""
        p = self.points
        kw = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, np.ndarray) and v.shape[:1] == (p.size,):
                kw[f.name] = p.out(v)
        return replace(self, **kw)

    def marked(self):
        """This state with its ordered points marked (`reference.marked`)."""
        return marked(self)

    def take(self, idx):
        """The flat state at the points idx."""
        kw = {f.name: getattr(self, f.name)[idx] for f in fields(self)
              if isinstance(getattr(self, f.name), np.ndarray)}
        return replace(self, points=self.points.take(idx), **kw)


def _coefficients(n, c2, c1):
    a, b = np.zeros((n, HCS_MAX + 1)), np.zeros((n, HCS_MAX + 1))
    a[:, 0] = b[:, 0] = 1.0
    a[:, 2], b[:, 2] = c2 / 2.0, c1 / 2.0
    return a, b


def exact_state(pts, r):
    """The reference state of the exact method from the per-point solves `r` (a dict of flat
    arrays gamma, status, zeta, a, b, distribution: `solvers.exact.hcs_points` or
    `diffusion_points`); `ordered` where the maximum of the exact Φ1 is off c = 0 (`phase.is_ordered`)."""
    n = pts.size
    dist = r["distribution"]
    hcs_status = np.array([d.status if d is not None and d.status in KEEPS_VALUE else r["status"][i]
                           for i, d in enumerate(dist)], dtype=np.int8)
    kept = np.isin(hcs_status, KEEPS_VALUE)
    ordered = np.array([bool(kept[i]) and phase.is_ordered(dist[i]) for i in range(n)], dtype=bool)
    # γ of a resolved HCS even where the D solve on it was not resolved (r["gamma"] is NaN there);
    # its error: the solves' estimate where they made one (with a tolerance: `hcs_points`' of γ,
    # `diffusion_points`' of γ and D* together), else that of a heavy-intruder HCS above the
    # grids' tolerance (ABOVE_RTOL), else not estimated
    gamma = np.array([d.gamma if kept[i] else np.nan for i, d in enumerate(dist)])
    solved = r.get("error", np.full(n, np.nan))
    error = np.array([solved[i] if kept[i] and np.isfinite(solved[i]) else
                      d.ops.get("error", np.nan) if hcs_status[i] == ABOVE_RTOL else np.nan
                      for i, d in enumerate(dist)])
    with np.errstate(divide="ignore", invalid="ignore"):
        theta = pts.mu / gamma
    return ReferenceState(gamma, theta, r["zeta"], r["a"], r["b"], hcs_status, "exact",
                          np.zeros(n, dtype=np.int16), error, ordered, False, pts, dist)


def table_state(pts, gamma, error):
    """The reference state of the exact table (solvers/exact_table.py) at the flat points pts (α22 =
    α12, φ = 0, spheres): its γ and stated error, ζ* and the a_k of the tail-resolved gas (the
    table's background), no b_k (NaN: the table holds no Φ1), `ordered` from the μ_c table
    (`phase.ordered_phase` without solves)."""
    n = pts.size
    *coef, zeta, _ = gas_tabulated(pts.alpha22)           # the exact solver's background (`exact.background`)
    a = np.zeros((n, HCS_MAX + 1))
    a[:, 0] = 1.0
    a[:, 2:2 + len(coef)] = np.stack(coef, axis=1)[:, :HCS_MAX - 1]
    b = np.full((n, HCS_MAX + 1), np.nan)
    gamma = np.asarray(gamma, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        theta = pts.mu / gamma
    status = np.where(np.isfinite(gamma), OK, EXACT_UNRESOLVED).astype(np.int8)
    ordered = phase.ordered_phase(pts.alpha, pts.mu, pts.omega, pts.alpha22, pts.phi, pts.dim, solve=False)
    return ReferenceState(gamma, theta, zeta, a, b, status, "exact table", np.zeros(n, dtype=np.int16),
                          np.asarray(error, dtype=float), ordered, False,
                          pts, np.full(n, None, dtype=object))


def build(pts, hcs_order=1, hcs_rtol=1e-4, sonine_corrections=True, equipartition=False, check_ordered=True,
          mark=True):
    """The reference state at the flat `Points` pts (arguments validated by the caller).

    check_ordered: find the Sonine method's points beyond the Santos–Dufty point (`ordered`);
    mark: and mark them (`marked`).  A transport quantity builds unmarked, computes on the
    truncated state, then marks, so that its own failure codes keep precedence there."""
    n = pts.size
    nan = np.full(n, np.nan)
    if pts.dim != 3 and hcs_order == "auto":
        raise NotImplementedError(f"dim={pts.dim}: for hard disks the reference state is available at the Sonine "
                                  f"orders (hcs_order 1 … HCS_MAX) and 'exact' only, got hcs_order={hcs_order!r}")
    if hcs_order == "exact":
        return exact_state(pts, exact.hcs_points(pts, rtol=hcs_rtol))
    c2, zeta = first_sonine.gas(pts.alpha22, pts.phi, sonine_corrections, pts.dim)
    if hcs_order == 1:
        if equipartition:
            theta = pts.mu.copy()
            status = np.zeros(n, dtype=np.int8)
        else:
            theta, status = first_sonine.solve_theta(pts.mu, pts.alpha, c2, zeta / pts.scale, sonine_corrections,
                                                     dim=pts.dim)
        c1 = first_sonine.impurity_c1(theta, pts.mu, pts.alpha, c2, sonine_corrections, pts.dim)
        a, b = _coefficients(n, c2, c1)
        method = "first_sonine" if sonine_corrections else "gaussian"
        order = np.ones(n, dtype=np.int16)
    else:
        # The order-M Newton starts from the Gaussian root: from the first-Sonine root it
        # needs 3 % fewer evaluations, and that root costs more than they do.
        start = theta_gaussian(pts.mu, pts.alpha, zeta / pts.scale)
        theta, zeta, a, b, status, order = hcs_sonine.solve(pts, start, hcs_order, hcs_rtol)
        method = "sonine"
    ordered = np.zeros(n, dtype=bool)
    if check_ordered and not equipartition:
        ordered = phase.ordered_phase(pts.alpha, pts.mu, pts.omega, pts.alpha22, pts.phi, dim=pts.dim) & (status == OK)
    error = np.full(n, np.nan)
    if hcs_order == "auto":
        method = _exact_fallback(pts, theta, zeta, a, b, status, order, ordered, hcs_rtol, error)
    gamma = pts.mu / theta
    state = ReferenceState(gamma, theta, zeta, a, b, status, method, order, error, ordered, bool(equipartition), pts)
    return state.marked() if mark else state


# hcs_order="auto": the Sonine HCS has no answer at these codes (nor beyond the Santos–Dufty
# point, `ordered`); the exact reference state stands in
AUTO_FALLBACK = (HCS_SERIES_NOT_CONVERGED, HCS_SERIES_DIVERGING, HCS_NOT_CONVERGED, HCS_NO_SOLUTION,
                 HCS_NOT_A_DISTRIBUTION)


def _exact_fallback(pts, theta, zeta, a, b, status, order, ordered, rtol=None, error=None):
    """hcs_order="auto" where the Sonine HCS does not converge to hcs_rtol or the point is beyond
    the Santos–Dufty point (`ordered`, found by the check): the exact reference state in place
    (θ, ζ*, a_k, b_k, status, order 0 and `ordered` of the exact Φ1 written into the arrays
    given), so that "auto" is NaN only where the exact solver has no answer either; its gas a_k
    are the background the exact solver used (the order-5 Sonine gas where the tail-resolved one
    has no solution).  Returns the method: "sonine", or "mixed" where some points are exact."""
    bad = np.nonzero(np.isin(status, AUTO_FALLBACK) | ordered)[0]
    if not bad.size:
        return "sonine"
    sub = pts.take(bad)
    ex = exact_state(sub, exact.hcs_points(sub, rtol=rtol))
    ordered[bad] = ex.ordered
    gas = np.array([[1.0, 0.0, *sonine_background(x)[:-1]] for x in sub.alpha22])
    theta[bad], zeta[bad], status[bad], order[bad] = ex.theta, ex.zeta_star, ex.status, 0
    if error is not None:
        error[bad] = ex.error
    zeta[bad] = np.where(np.isfinite(ex.zeta_star), ex.zeta_star,
                         [sonine_background(x)[-1] * float(k) for x, k in zip(sub.alpha22, sub.chi22)])
    a[bad] = np.where(np.isnan(ex.gas_sonine), gas[:, :a.shape[1]], ex.gas_sonine[:, :a.shape[1]])
    b[bad] = ex.impurity_sonine[:, :b.shape[1]]
    return "mixed" if bad.size < pts.size else "exact"


def marked(state):
    """`state` with its ordered points marked: status ORDERED_PHASE, NaN γ, θ and b_k (k ≥ 2) —
    the points of a Sonine method (order ≥ 1); the exact points (order 0) of hcs_order="auto"
    are valid on both sides of the Santos–Dufty point and keep their values."""
    o = state.ordered & (state.order != 0)
    if not o.any():
        return state
    b = state.impurity_sonine.copy()
    b[o, 2:] = np.nan                   # b_0 = 1, b_1 = 0 by definition
    return replace(state, status=np.where(o, ORDERED_PHASE, state.status).astype(np.int8),
                   gamma=np.where(o, np.nan, state.gamma), theta=np.where(o, np.nan, state.theta),
                   impurity_sonine=b)

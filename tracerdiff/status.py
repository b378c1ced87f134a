"""Status codes of every tracerdiff solve, their reasons, and the `Result` object.

Every element of a vectorized call carries one code: OK, or the reason the method has no
answer there (the value is then NaN).  The codes are ints so that status arrays are compact
and comparable; `Result.reasons` turns them into text.
"""
from dataclasses import dataclass

import numpy as np

OK = 0
NO_ROOT = 1            # no root of ζ1 − ζ2 over θ ∈ [μ·4^-60, μ·4^60]: no physical γ
NOT_CONVERGED = 2      # the safeguarded Newton iteration did not reach full precision
POLE = 3               # the sign change of ζ1 − ζ2 is a pole of c1 (denominator of (c10)), not a root
NO_CE_SOLUTION = 4     # ν_a* − ζ*/2 ≤ 0 (exact: slowest l = 1 mode ≥ 0): no Chapman–Enskog solution
DET_NONPOSITIVE = 5    # determinant of (a11) ≤ 0 (order N: of the k×k system at some k ≤ N): no physical solution
D_NONPOSITIVE = 6      # the Sonine approximation gives D ≤ 0
FLOAT_LOSS = 7         # estimated float64 rounding of D[N] above float_rtol (high orders cancel)
SERIES_NOT_CONVERGED = 8   # order="sonine": D[N] still changes by more than rtol at N_MAX
SERIES_DIVERGING = 9   # the Sonine corrections grow again with N: D[N] no longer approximates D
HCS_NOT_CONVERGED = 10    # hcs_order > 1: the Newton solve of the HCS moment equations did not converge
HCS_NO_SOLUTION = 11      # hcs_order > 1: the HCS moment equations have no physical solution at this order
HCS_SERIES_DIVERGING = 12     # hcs_order="auto": the changes of γ grow with the Sonine order (asymptotic)
HCS_SERIES_NOT_CONVERGED = 13  # hcs_order="auto": γ still changes by more than rtol at HCS_MAX
EXACT_UNRESOLVED = 14  # exact solver (tracerdiff/exact.py): the speed grid does not resolve Φ1 (tail or sign)
ORDERED_PHASE = 15     # Sonine order (D or the HCS γ, c1) beyond the Santos–Dufty point: Φ1's maximum has left c = 0
SLOW_RELAXATION = 16   # exact solver: τ_v above SLOW_TAU collision times (the value is kept)
HCS_NOT_A_DISTRIBUTION = 17   # hcs_order > 1: the Sonine form 1 + Σ b_k S_k(x) is negative in the thermal range
DIVERGENCE_FACTOR = 2.0    # "grow again": last correction > this × the smallest one before it
REASONS = {
    OK: "ok",
    NO_ROOT: "no physical root gamma > 0 of the cooling condition (c11)",
    NOT_CONVERGED: "gamma iteration did not converge",
    POLE: "the sign change of zeta1 - zeta2 is a pole of c1 (c10), not a root: no physical gamma",
    NO_CE_SOLUTION: "nu_a* - zeta*/2 <= 0 (Sonine orders), or the slowest l = 1 mode not decaying on two "
                    "grids that agree (exact solver): no Chapman-Enskog solution (D diverges; heavy-impurity regime)",
    DET_NONPOSITIVE: "determinant of the Sonine system ((a11) for order 2; for order N at some order <= N) "
                     "<= 0: no physical solution",
    D_NONPOSITIVE: "Sonine approximation gives D <= 0 (order N: at some order <= N)",
    FLOAT_LOSS: "estimated float64 rounding error of D[N] exceeds float_rtol (cancellation at high order)",
    SERIES_NOT_CONVERGED: "Sonine series not converged to rtol by N_MAX (order='sonine')",
    SERIES_DIVERGING: "Sonine corrections grow again with the order (asymptotic series, strong "
                      "dissipation): D[N] is not an approximation of D at this order",
    HCS_NOT_CONVERGED: "the Newton solve of the HCS Sonine moment equations (gas or impurity, hcs_order > 1) "
                       "did not converge (impurity: in 16 steps from the Gaussian-HCS root; where seen, "
                       "the truncated cooling condition had no root for gamma in [0.02, 50], only a pole)",
    HCS_NO_SOLUTION: "the HCS Sonine moment equations at this hcs_order have no physical solution "
                     "(singular system, or a Newton step to a non-finite theta)",
    HCS_SERIES_DIVERGING: "hcs_order='auto': the change of gamma grows with the Sonine order (asymptotic "
                          "HCS expansion: strong dissipation, or a heavy impurity beyond the Santos-Dufty "
                          "point mu_c + 1 = (1+alpha12)(1+omega)^2/(sqrt(2)(1-alpha22^2)))",
    HCS_SERIES_NOT_CONVERGED: "hcs_order='auto': gamma still changes by more than rtol at HCS_MAX",
    EXACT_UNRESOLVED: "exact solver: the speed grid does not resolve the impurity distribution "
                      "(tail not decayed at the last node, negative values, the two-grid error "
                      "estimate above rtol, or a growing l = 1 mode that finer grids do not confirm; typical for mu >~ 100, where the net collision term is an "
                      "O(a^2) difference of gain and loss, and deep in the ordered phase)",
    ORDERED_PHASE: "heavy impurity beyond the Santos-Dufty point mu_c (the maximum of the impurity speed "
                   "distribution has left c = 0): no Sonine order around a Maxwellian at rest applies; "
                   "use order='exact' or 'auto' (diffusion) or hcs_order='exact' (temperature_ratio, c1)",
    SLOW_RELAXATION: "exact solver: velocity relaxation time tau_v > 100 collision times; D is the "
                     "normal-solution value (kept, not NaN) but diffusion sets in only after ~tau_v, "
                     "so a hydrodynamic description is doubtful on shorter scales",
    HCS_NOT_A_DISTRIBUTION: "the truncated Sonine HCS distribution (impurity or gas) is negative in the thermal "
                            "range x = m v^2/(2T) <= 8 (99.9 % of the Maxwellian weight): not near a Maxwellian (heavy impurity beyond the "
                            "Santos-Dufty point; see issue 12)",
}


@dataclass
class Result:
    """value: the requested quantity (NaN where status != OK); status: codes above.

    For the N×N path (order ≥ 3 or "sonine"): `order` is the order used per element and
    `rounding` the estimated relative float64 rounding error of D, `correction` the size of
    the last Sonine correction |D[N] − D[N−1]|/|D[N]| (for "sonine" |D[N+1] − D[N]|/|D[N+1]|):
    a fixed order N does not promise convergence — "sonine" does (None otherwise).
    order="auto": `method` and `error` per element, `order` the Sonine order of D[1], D[2],
    D[N] (0 for the exact solver).
    Every HCS coefficient: `gas_sonine`, `impurity_sonine` (S_k = L_k^{(1/2)}), `hcs_order`.
    Status SLOW_RELAXATION (order="exact") is the one code that keeps its value."""
    value: np.ndarray
    status: np.ndarray
    gamma: np.ndarray
    c1: np.ndarray
    c2: np.ndarray
    zeta_star: np.ndarray
    order: object = None
    rounding: object = None
    correction: object = None
    gas_sonine: object = None        # a_k, k = 0 … HCS_MAX (last axis): Φ2 ∝ e^{-c²}[1 + Σ a_k S_k(c²)]
    impurity_sonine: object = None   # b_k likewise (Φ1 in θc²); c2 = 2 a2, c1 = 2 b2
    hcs_order: object = None         # the HCS Sonine order used per element (1: first Sonine)
    tau_v: object = None      # order="exact": slowest l = 1 relaxation time (units 1/ν0)
    method: object = None     # order="exact"/"auto": the model that produced the value
    error: object = None      # order="auto": its estimated relative error; "exact": the grid error

    @property
    def reasons(self):
        return reasons_of(self.status)


def reasons_of(status):
    """The REASONS text of every element of a status array (object array of the same shape)."""
    return np.vectorize(REASONS.get, otypes=[object])(status)


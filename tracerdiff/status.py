"""Status codes of every tracerdiff solve, their reasons, and the `Result` object.

Every element of a vectorized call carries one code: OK, or the reason the method has no
answer there (the value is then NaN), or one of the two codes that keep a value with a warning
(SLOW_RELAXATION, ABOVE_RTOL: KEEPS_VALUE).  The codes are ints so that status arrays are compact
and comparable; `Result.reasons` turns them into text.
"""
import functools
from dataclasses import dataclass, field
from typing import Any, Mapping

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
SONINE_INACCURATE = 18  # a Sonine order of D whose estimated error exceeds its threshold (api.models.flag_threshold)
ABOVE_RTOL = 19        # exact solver: the best answer's estimated error `.error` exceeds rtol (the value is kept)
DIVERGENCE_FACTOR = 2.0    # "grow again": last correction > this × the smallest one before it
INACCURATE = 0.1           # SONINE_INACCURATE with check_accuracy=True: estimated relative error of a Sonine D above this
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
                      "estimate above rtol, or a growing l = 1 mode that finer grids do not confirm; for heavy "
                      "impurities (mu >~ 10) also on the grids the heavy-intruder expansion places, and that "
                      "expansion's own error 30/mu^2 above rtol; hard disks, dim=2, have no heavy-intruder "
                      "method: there the speed grids alone; or the tail-resolved gas background has no solution at this alpha22)",
    ORDERED_PHASE: "heavy impurity beyond the Santos-Dufty point mu_c (the maximum of the impurity speed "
                   "distribution has left c = 0): no Sonine order around a Maxwellian at rest applies; "
                   "use order='exact' or 'auto' (diffusion) or hcs_order='exact' (temperature_ratio, c1)",
    SLOW_RELAXATION: "exact solver: velocity relaxation time tau_v > 100 collision times; D is the "
                     "normal-solution value (kept, not NaN) but diffusion sets in only after ~tau_v, "
                     "so a hydrodynamic description is doubtful on shorter scales",
    HCS_NOT_A_DISTRIBUTION: "the truncated Sonine HCS distribution (impurity or gas) is negative in the thermal "
                            "range x = m v^2/(2T) <= 8 (99.9 % of the Maxwellian weight): not near a Maxwellian (heavy impurity beyond the "
                            "Santos-Dufty point)",
    SONINE_INACCURATE: "the estimated relative error of this Sonine order of D (its truncation plus the error "
                       "of the first-Sonine reference state) exceeds 0.12 (D[1]) or 0.15 (default check; disks "
                       "0.12, 0.28) or 10 % "
                       "(check_accuracy=True): not an approximation of D here (strong dissipation, light "
                       "impurities for D[1], heavy ones near mu_c); use order='exact' or 'auto' "
                       "(check_accuracy=False returns the truncated value)",
    ABOVE_RTOL: "exact solver: the best answer available (the finest speed grids, and for heavy impurities the "
                "heavy-intruder expansion with its error 30/mu^2) has an estimated relative error `.error` above "
                "the requested rtol: the value is kept with that error (tau_v in the diagnostics); a looser rtol "
                "that the error meets returns it as OK",
}

KEEPS_VALUE = (OK, SLOW_RELAXATION, ABOVE_RTOL)     # the codes whose element carries a value (the rest are NaN)


def worst(*codes):
    """The status of a quantity composed of parts with the status arrays `codes` (broadcast):
    the first failing code in the order given, else ABOVE_RTOL where any part has it, else
    SLOW_RELAXATION where any part has it (both keep their value), else OK.  A ratio, a reference
    and auto's ladder carry it: never NaN with a value-keeping code."""
    arrays = np.broadcast_arrays(*(np.asarray(c, dtype=np.int8) for c in codes))
    out = np.full(arrays[0].shape, OK, dtype=np.int8)
    kept = np.full(arrays[0].shape, OK, dtype=np.int8)
    for c in reversed(arrays):
        out = np.where(~np.isin(c, KEEPS_VALUE), c, out)
        kept = np.where(c == ABOVE_RTOL, ABOVE_RTOL, np.where((c == SLOW_RELAXATION) & (kept == OK), c, kept))
    return np.where(out == OK, kept, out).astype(np.int8)


def floats_quiet(fn):
    """Run `fn` with NumPy's floating-point errors ignored, whatever `np.errstate` the caller set.

    Why: a public function reports the points where it has no answer by status (NaN and a
    code), so overflow, underflow and 0/0 on the way (μ = 1e300, ω = 1e-300 …) must neither
    raise FloatingPointError under a caller's ``np.errstate(all="raise")`` nor print
    RuntimeWarnings; the solvers check finiteness where it matters and set the code."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with np.errstate(all="ignore"):
            return fn(*args, **kwargs)
    return wrapper


def reasons_of(status):
    """The REASONS text of every element of a status array (object array of the same shape)."""
    return np.vectorize(REASONS.get, otypes=[object])(status)


@dataclass(frozen=True, eq=False)
class Result:
    """What every public function returns with full_output=True: the same fields everywhere.

    Attributes
    ----------
    value : ndarray or float
        The quantity asked for (NaN where `status` is neither OK nor SLOW_RELAXATION).
    status : ndarray of int8, or int
        One code of `tracerdiff.status` per element; `reasons` gives the text.
    method : ndarray of str, or str
        The model that produced each element (e.g. "D[2]", "D[N]", "exact", "first_sonine").
    error : ndarray or float
        Its estimated relative error where the method estimates one (order="auto" and "sonine",
        the exact solver's two-grid difference, hcs_order="auto"); NaN where it does not.
    order : ndarray of int, or int
        The truncation order of that model (Sonine order of D, or of the HCS for the reference
        quantities); 0 for the methods without truncation (the exact solver).
    reference : ReferenceState
        The HCS reference state used (γ, ζ*, gas a_k, impurity b_k, c1 = 2 b2, c2 = 2 a2, how
        they were obtained, their status).
    diagnostics : dict
        Method-specific arrays, documented by each function (e.g. "tau_v", the slowest velocity
        relaxation time of the exact solver; "rounding" and "correction" of the Sonine systems).
    """
    value: Any
    status: Any
    method: Any
    error: Any
    order: Any
    reference: Any
    diagnostics: Mapping[str, Any] = field(default_factory=dict)

    @property
    def reasons(self):
        """The text of every element's status."""
        return reasons_of(self.status)

    @property
    def gamma(self):
        """γ = T1/T of the reference state."""
        return self.reference.gamma

    @property
    def c1(self):
        """c1 = 2 b2 of the reference state ((c10) at first Sonine order)."""
        return self.reference.c1

    @property
    def c2(self):
        """c2 = 2 a2 of the reference state ((2.15) at first Sonine order)."""
        return self.reference.c2

    @property
    def zeta_star(self):
        """ζ* of the reference state (3.21), with χ22 for φ > 0."""
        return self.reference.zeta_star

    @property
    def tau_v(self):
        """The slowest l = 1 relaxation time (units 1/ν0) where the method computes it, else NaN."""
        return self.diagnostics.get("tau_v", np.full(np.shape(self.value), np.nan)[()])

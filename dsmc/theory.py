"""Closed-form pieces of the theory the simulation needs, and the bridge to `generated`.

Everything here is either a formula printed in the paper (quoted by equation number) or a
Maxwellian-level estimate used only to *size* a run (relaxation and window lengths).  The
numbers a run is compared against come from the package `generated` when it can be imported
(`theory_values`); nothing in this module stands in for it silently.
"""
from __future__ import annotations

import math

__all__ = [
    "chi22", "chi12", "c2_sonine", "a2_gas_sonine", "zeta_star", "collision_rate_gas",
    "d_ratio_from_dstar", "gamma_maxwellian", "nu_a_star", "relaxation_times",
    "theory_values", "ELASTIC_SELF_DIFFUSION",
]

#: Converged Chapman–Enskog elastic hard-sphere self-diffusion, D/D0[1] (μ = ω = 1, α = 1).
#: The paper's second Sonine approximation (3.23) gives 59/58 = 1.01724.
ELASTIC_SELF_DIFFUSION = 1.0195


def chi22(phi: float) -> float:
    """Gas–gas pair correlation at contact, extended Carnahan–Starling, eq. (5.1)."""
    return (1.0 - 0.5 * phi) / (1.0 - phi) ** 3


def chi12(phi: float, omega: float) -> float:
    """Impurity–gas pair correlation at contact, eq. (5.2); σ1/σ12 = 2ω/(1 + ω)."""
    r = 2.0 * omega / (1.0 + omega)
    return (1.0 / (1.0 - phi) + 1.5 * phi / (1.0 - phi) ** 2 * r
            + 0.5 * phi ** 2 / (1.0 - phi) ** 3 * r ** 2)


def c2_sonine(alpha22: float) -> float:
    """Gas fourth cumulant in the first Sonine approximation, eq. (2.15)."""
    a = alpha22
    return 32.0 * (1 - a) * (1 - 2 * a * a) / (81 - 17 * a + 30 * a * a * (1 - a))


def a2_gas_sonine(alpha22: float) -> float:
    """a2 = (3/5)⟨c⁴⟩/⟨c²⟩² − 1 predicted by (2.14)-(2.15): a2 = c2/2."""
    return 0.5 * c2_sonine(alpha22)


def zeta_star(alpha22: float, phi: float = 0.0) -> float:
    """Reduced cooling rate ζ* = ζ/ν0, eq. (3.21), times χ22 for the Enskog gas (Sec. V)."""
    return chi22(phi) * (2.0 / 3.0) * math.sqrt(2 * math.pi) * (1 - alpha22 ** 2) * (
        1 + 3.0 / 32.0 * c2_sonine(alpha22))


def collision_rate_gas(phi: float = 0.0) -> float:
    """Collisions per gas particle per unit τ for a Maxwellian gas: χ22 π ⟨|c − c'|⟩ = χ22 2√(2π).

    (The HCS value differs by O(a2/16) < 0.5 %; runs count the real collisions.)
    """
    return chi22(phi) * 2.0 * math.sqrt(2.0 * math.pi)


def d_ratio_from_dstar(d_star: float, mu: float, omega: float) -> float:
    """D/D0[1] from the reduced D* of (3.26): D/D0[1] = (16√π/3)(σ12/σ2)² √μ12 · D*.

    Derived, not copied: D0[1] is (3.20) at α = 1 (γ = 1, ζ* = 0, θ = μ) with ν_a* of (b1),
    which gives D0*[1] = 1/(2μ ν_a*) and hence the factor above, with μ12 = m1/(m1+m2) =
    μ/(1+μ) and σ12/σ2 = (1+ω)/2.  The paper prints (3.28c) with μ12/√μ21 in place of √μ12:
    a misprint that follows from a misprinted (3.22); the two agree only at μ = 1.
    """
    s = 0.5 * (1.0 + omega)
    mu12 = mu / (1.0 + mu)
    return 16.0 * math.sqrt(math.pi) / 3.0 * s * s * math.sqrt(mu12) * d_star


def _lambda10_star(gamma: float, mu: float, omega: float, alpha12: float, phi: float) -> float:
    """ζ1/ν0 with Maxwellian f1, f2: λ10 of (c2) in units ν0 = n2σ2²v0, times χ12."""
    s2 = (0.5 * (1.0 + omega)) ** 2
    mu21 = 1.0 / (1.0 + mu)
    th = mu / gamma
    return chi12(phi, omega) * (8.0 / 3.0) * math.sqrt(math.pi) * s2 * mu21 * math.sqrt((1 + th) / th) * (
        1 + alpha12) * (1 - 0.5 * mu21 * (1 + alpha12) * (1 + th))


def gamma_maxwellian(mu: float, omega: float, alpha12: float, alpha22: float, phi: float = 0.0) -> float:
    """γ = T1/T from ζ1 = ζ2, (c11), with c1 = 0 and ζ2 of (3.21): a sizing estimate only.

    λ10 grows monotonically with γ, so bisection in ln γ finds the root.
    """
    z2 = zeta_star(alpha22, phi)
    lo, hi = -12.0, 12.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if _lambda10_star(math.exp(mid), mu, omega, alpha12, phi) > z2:
            hi = mid
        else:
            lo = mid
    return math.exp(0.5 * (lo + hi))


def nu_a_star(gamma: float, mu: float, omega: float, alpha12: float, phi: float = 0.0) -> float:
    """ν_a* of (b1) without its c2 term, times χ12: the impurity momentum relaxation rate."""
    s2 = (0.5 * (1.0 + omega)) ** 2
    mu21 = 1.0 / (1.0 + mu)
    th = mu / gamma
    return chi12(phi, omega) * (4.0 / 3.0) * math.sqrt(math.pi) * mu21 * s2 * (1 + alpha12) * math.sqrt((1 + th) / th)


def relaxation_times(mu: float, omega: float, alpha12: float, alpha22: float, phi: float = 0.0) -> dict:
    """Impurity relaxation times in units of τ (Maxwellian level), used to size runs.

    tau_v: decay time of the scaled velocity autocorrelation, 1/(ν_a* − ζ*/2) — the
        ζ*/2 is the scaled-variable "heating" dc/dτ = (ζ*/2) c between collisions.
        Grows ∝ μ for heavy impurities, shrinks ∝ √μ for light ones.
    tau_E: decay time of a perturbation of ln γ: 1/(dζ1*/d ln γ) from (2.16.1).  ∝ μ for
        heavy impurities, but ∝ 1/√μ for light ones (little energy per collision), so light
        impurities need a relaxation stage long compared with their velocity decorrelation.
    """
    gam = gamma_maxwellian(mu, omega, alpha12, alpha22, phi)
    z = zeta_star(alpha22, phi)
    nua = nu_a_star(gam, mu, omega, alpha12, phi)
    h = 1e-4
    kappa = (_lambda10_star(gam * math.exp(h), mu, omega, alpha12, phi)
             - _lambda10_star(gam * math.exp(-h), mu, omega, alpha12, phi)) / (2 * h)
    return {"gamma": gam, "nu_a": nua, "zeta": z,
            "tau_v": 1.0 / max(nua - 0.5 * z, 1e-12), "tau_E": 1.0 / max(kappa, 1e-12)}


def _call(fn, args, kwargs, neutral):
    """fn(*args, **kwargs); if fn rejects a keyword, retry without the ones whose value is
    neutral (phi = 0, alpha22 = alpha) — never drop a keyword that changes the answer."""
    try:
        return fn(*args, **kwargs)
    except TypeError:
        if not neutral:
            raise
    return fn(*args, **{k: v for k, v in kwargs.items() if k not in neutral})


def theory_values(alpha: float, mu: float, omega: float, alpha22: float | None = None,
                  phi: float = 0.0) -> dict:
    """Theory numbers to print beside a run.  Keys with value None are unavailable.

    From `generated` (when importable): gamma, D_star (second Sonine, (3.19)), D_star_1
    (first Sonine, (3.20)), D_over_D01 (generated.diffusion_ratio, else D_star converted
    with `d_ratio_from_dstar`), a2_imp (= c1/2, (c10)).  From the paper's closed forms:
    a2_gas (= c2/2, (2.15)) and zeta_star ((3.21) × χ22).
    """
    a22 = alpha if alpha22 is None else alpha22
    out = {"source": None, "gamma": None, "D_star": None, "D_star_1": None, "D_over_D01": None,
           "a2_imp": None, "a2_gas": a2_gas_sonine(a22), "zeta_star": zeta_star(a22, phi),
           "notes": []}
    try:
        import generated as g  # noqa: F401  (the other half of this project; may not exist yet)
    except Exception as exc:  # ImportError, or a half-written package
        out["notes"].append(f"generated not importable ({type(exc).__name__})")
        return out
    out["source"] = "generated"
    kw = {"alpha22": a22, "phi": phi}
    neutral = {k for k, flag in (("phi", phi == 0.0), ("alpha22", a22 == alpha)) if flag}

    def attempt(key, names, *args, **kwargs):
        for name in names:
            fn = getattr(g, name, None)
            if fn is None:
                continue
            try:
                val = float(_call(fn, args, kwargs, neutral))
                if math.isfinite(val):
                    out[key] = val
                    return
            except Exception as exc:
                out["notes"].append(f"generated.{name} failed: {type(exc).__name__}: {exc}")
        if out.get(key) is None:
            out["notes"].append(f"{key}: no usable function in generated ({', '.join(names)})")

    attempt("gamma", ["temperature_ratio"], alpha, mu, omega, **kw)
    attempt("D_star", ["diffusion"], alpha, mu, omega, order=2, **kw)
    attempt("D_star_1", ["diffusion"], alpha, mu, omega, order=1, **kw)
    attempt("D_over_D01", ["diffusion_ratio"], alpha, mu, omega, order=2, **kw)
    if out["D_over_D01"] is None and out["D_star"] is not None:
        out["D_over_D01"] = d_ratio_from_dstar(out["D_star"], mu, omega)
        out["notes"].append("D_over_D01 from generated.diffusion via d_ratio_from_dstar")
    attempt("a2_imp_c1", ["c1", "impurity_c1", "cumulant_c1"], alpha, mu, omega, **kw)
    if out.get("a2_imp_c1") is not None:
        out["a2_imp"] = 0.5 * out.pop("a2_imp_c1")
    else:
        out.pop("a2_imp_c1", None)
    if all(out[k] is None for k in ("gamma", "D_star", "D_star_1", "D_over_D01", "a2_imp")):
        out["source"] = None      # e.g. an empty namespace package: nothing usable yet
    return out

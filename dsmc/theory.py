"""The theory printed beside a DSMC run: every number from the runtime package `tracerdiff`.

This module types no formula; it only asks `tracerdiff` (the one place the theory lives) and
converts D* into D/D0[1] with its D0_1.  For hard disks (dim=2) it passes dim=2 on; a runtime
without a 2-D theory (its functions refuse the keyword) gives no numbers (None / NaN) and says
so in the values' "notes", never the 3-D numbers.  The numbers that size a run are elsewhere
(`dsmc.estimates`, Maxwellian level, never printed as theory).
"""
from __future__ import annotations

import math

import numpy as np

import tracerdiff as td

__all__ = ["d_ratio_from_dstar", "exact_values", "theory_values"]

#: the notes of a 2-D request to a runtime that has no 2-D theory / no 2-D exact solver
NO_2D = "this tracerdiff has no theory for hard disks (dim=2)"
NO_2D_EXACT = "this tracerdiff has no exact solver for hard disks (dim=2)"


def _dim_kw(dim: int) -> dict:
    """Keyword for the runtime: none at d = 3 (today's calls, unchanged), dim=2 otherwise."""
    return {} if dim == 3 else {"dim": dim}


def _num(x):
    """A float, or None where the runtime reports no solution (NaN)."""
    x = float(x)
    return x if math.isfinite(x) else None


def d_ratio_from_dstar(d_star: float, mu: float, omega: float, dim: int = 3) -> float:
    """D/D0[1] from the reduced D* of (3.26): D* / D0*[1](μ, ω), the elastic first Sonine (3.20);
    NaN for dim=2 when the runtime has no 2-D D0_1."""
    try:
        d01 = float(td.D0_1(mu, omega, **_dim_kw(dim)))
    except TypeError:
        return math.nan
    return d_star / d01


def theory_values(alpha: float, mu: float, omega: float, *, alpha22: float | None = None,
                  phi: float = 0.0, dim: int = 3) -> dict:
    """Theory numbers to print beside a run (first Sonine reference state of the paper).

    gamma (temperature_ratio), D_star (second Sonine, (3.19)), D_star_1 (first, (3.20)),
    D_over_D01 (diffusion_ratio), a2_imp = c1/2 and a2_gas = c2/2 (our Sonine normalisation,
    see engine.sonine_a2), zeta_star (3.21); a value is None when the runtime reports no
    solution there (NaN).
    """
    a22 = alpha if alpha22 is None else alpha22
    kw = {"alpha22": a22, "phi": phi, **_dim_kw(dim)}
    if dim != 3:
        try:
            with _quiet():
                td.zeta_star(a22, phi=phi, dim=dim)
        except TypeError:
            return {"source": "tracerdiff", "gamma": None, "D_star": None, "D_star_1": None,
                    "D_over_D01": None, "a2_imp": None, "a2_gas": None, "zeta_star": None,
                    "notes": [NO_2D]}

    with _quiet():
        out = {
            "source": "tracerdiff",
            "gamma": _num(td.temperature_ratio(alpha, mu, omega, **kw)),
            "D_star": _num(td.diffusion(alpha, mu, omega, order=2, **kw)),
            "D_star_1": _num(td.diffusion(alpha, mu, omega, order=1, **kw)),
            "D_over_D01": _num(td.diffusion_ratio(alpha, mu, omega, order=2, **kw)),
            "a2_imp": _num(0.5 * td.c1(alpha, mu, omega, **kw)),
            "a2_gas": _num(0.5 * td.c2(a22, **_dim_kw(dim))),
            "zeta_star": _num(td.zeta_star(a22, phi=phi, **_dim_kw(dim))),
        }
    return out


def exact_values(alpha: float, mu: float, omega: float, *, alpha22: float | None = None,
                 phi: float = 0.0, dim: int = 3) -> dict:
    """The tail-resolving solver's numbers beside a run (no Sonine truncation, valid on
    both sides of the Santos–Dufty point, on the tail-resolved gas of tracerdiff/solvers/gas_fixed_point.py):
    gamma, gamma_over_mu, D_star (order="exact"), tau_v, a2_gas, a2_imp (the Sonine moments of
    the exact distributions, our normalisation), kurtosis_excess_imp (3 b2), zeta_star; None
    where the solver has no value."""
    a22 = alpha if alpha22 is None else alpha22
    kw = {"alpha22": a22, "phi": phi, **_dim_kw(dim)}

    with _quiet():
        if dim != 3:
            try:
                r = td.diffusion(alpha, mu, omega, order="exact", full_output=True, **kw)
            except (TypeError, ValueError, NotImplementedError):
                return {"source": "tracerdiff exact", "gamma": None, "gamma_over_mu": None,
                        "D_star": None, "tau_v": None, "a2_gas": None, "a2_imp": None,
                        "kurtosis_excess_imp": None, "zeta_star": None, "notes": [NO_2D_EXACT]}
            return _exact_record(r, mu)
        # one solve: the exact D's full output carries γ, c1 = 2 b2, c2 = 2 a2, ζ* and τ_v
        r = td.diffusion(alpha, mu, omega, order="exact", full_output=True, **kw)
        return _exact_record(r, mu)


def _exact_record(r, mu: float) -> dict:
    """The fields of `exact_values` from the exact solver's full output.  The kurtosis excess of
    a Cartesian component is 3 b2 = 1.5 c1 in every dimension: ⟨c_x⁴⟩/⟨c_x²⟩² = 3d/(d+2) ·
    ⟨c⁴⟩/⟨c²⟩² = 3(1 + b2) (engine.sonine_a2)."""
    return {"source": "tracerdiff exact", "gamma": _num(r.gamma), "gamma_over_mu": _num(r.gamma / mu),
            "D_star": _num(r.value), "tau_v": _num(r.tau_v), "a2_gas": _num(r.c2 / 2),
            "a2_imp": _num(r.c1 / 2), "kurtosis_excess_imp": _num(1.5 * r.c1), "zeta_star": _num(r.zeta_star)}


class _quiet:
    """Silence NumPy floating-point warnings of points where the theory has no solution."""

    def __enter__(self):
        self._old = np.seterr(all="ignore")

    def __exit__(self, *exc):
        np.seterr(**self._old)

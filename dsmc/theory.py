"""The theory printed beside a DSMC run: every number from the runtime package `tracerdiff`.

This module types no formula; it only asks `tracerdiff` (the one place the theory lives) and
converts D* into D/D0[1] with its D0_1.  The numbers that size a run are elsewhere
(`dsmc.estimates`, Maxwellian level, never printed as theory).
"""
from __future__ import annotations

import math

import tracerdiff as td

__all__ = ["d_ratio_from_dstar", "exact_values", "theory_values"]


def d_ratio_from_dstar(d_star: float, mu: float, omega: float) -> float:
    """D/D0[1] from the reduced D* of (3.26): D* / D0*[1](μ, ω), the elastic first Sonine (3.20)."""
    return d_star / float(td.D0_1(mu, omega))


def theory_values(alpha: float, mu: float, omega: float, *, alpha22: float | None = None,
                  phi: float = 0.0) -> dict:
    """Theory numbers to print beside a run (first Sonine reference state of the paper).

    gamma (temperature_ratio), D_star (second Sonine, (3.19)), D_star_1 (first, (3.20)),
    D_over_D01 (diffusion_ratio), a2_imp = c1/2 and a2_gas = c2/2 (our Sonine normalisation,
    see engine.sonine_a2), zeta_star (3.21); a value is None when the runtime reports no
    solution there (NaN).
    """
    a22 = alpha if alpha22 is None else alpha22
    kw = {"alpha22": a22, "phi": phi}

    def num(x):
        x = float(x)
        return x if math.isfinite(x) else None

    with _quiet():
        out = {
            "source": "tracerdiff",
            "gamma": num(td.temperature_ratio(alpha, mu, omega, **kw)),
            "D_star": num(td.diffusion(alpha, mu, omega, order=2, **kw)),
            "D_star_1": num(td.diffusion(alpha, mu, omega, order=1, **kw)),
            "D_over_D01": num(td.diffusion_ratio(alpha, mu, omega, order=2, **kw)),
            "a2_imp": num(0.5 * td.c1(alpha, mu, omega, **kw)),
            "a2_gas": num(0.5 * td.c2(a22)),
            "zeta_star": num(td.zeta_star(a22, phi=phi)),
        }
    return out


def exact_values(alpha: float, mu: float, omega: float, *, alpha22: float | None = None,
                 phi: float = 0.0) -> dict:
    """The tail-resolving solver's numbers beside a run (issue 12: no Sonine truncation, valid on
    both sides of the Santos–Dufty point, on the tail-resolved gas of tracerdiff/exact_gas.py):
    gamma, gamma_over_mu, D_star (order="exact"), tau_v, a2_gas, a3_gas, a2_imp, a3_imp (the
    Sonine moments of the exact distributions, our normalisation), kurtosis_excess_imp (3 b2),
    zeta_star; None where the solver has no value."""
    a22 = alpha if alpha22 is None else alpha22
    kw = {"alpha22": a22, "phi": phi}

    def num(x):
        x = float(x)
        return x if math.isfinite(x) else None

    with _quiet():
        h = td.temperature_ratio(alpha, mu, omega, hcs_order="exact", full_output=True, **kw)
        r = td.diffusion(alpha, mu, omega, order="exact", full_output=True, **kw)
        a, b = h.gas_sonine, h.impurity_sonine
        return {"source": "tracerdiff exact", "gamma": num(h.value), "gamma_over_mu": num(h.value / mu),
                "D_star": num(r.value), "tau_v": num(r.tau_v), "a2_gas": num(a[2]), "a3_gas": num(a[3]),
                "a2_imp": num(b[2]), "a3_imp": num(b[3]), "kurtosis_excess_imp": num(3 * b[2]),
                "zeta_star": num(h.zeta_star)}


class _quiet:
    """Silence NumPy floating-point warnings of points where the theory has no solution."""

    def __enter__(self):
        import numpy as np
        self._old = np.seterr(all="ignore")

    def __exit__(self, *exc):
        import numpy as np
        np.seterr(**self._old)

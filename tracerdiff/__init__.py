"""tracerdiff — the runtime API for tracer diffusion in a granular gas (HCS).

Garzó & Montanero, "Diffusion of impurities in a granular gas".  NumPy only.  Arguments
broadcast like ufuncs; scalars in give scalars out.

    temperature_ratio(alpha, mu, omega, *, alpha22=None, phi=0.0)       γ = T1/T, (c10)-(c11)
              hcs_order = 1 (first Sonine, the paper), 2 … HCS_MAX or "auto" (Sonine HCS to order M,
              tracerdiff/hcs_sonine.py; the same keyword on diffusion, diffusion_ratio, c1, c2, zeta_star)
    diffusion(alpha, mu, omega, *, order=2, alpha22=None, phi=0.0,
              sonine_corrections=True, equipartition=False)            D* of (3.26)
              order = 1, 2 (closed forms), 3 … N_MAX (the N×N Sonine system), "sonine" (the
              converged Sonine order), "auto" (the cheapest of D[1], D[2], D[N], exact whose
              estimated error ≤ rtol; .method, .error), or "exact" (the tail-resolving solver,
              tracerdiff/exact.py)
    diffusion_ratio(alpha, mu, omega, *, reference="D0[1]", **same)      D/D0[1] or D(α)/D(1)

alpha is α12, mu = m1/m2, omega = σ1/σ2, alpha22 the gas–gas restitution (default alpha),
phi the solid volume fraction: phi > 0 multiplies J22 by χ22 (5.1) and J12 by χ12 (5.2).
Pieces: c2, zeta_star, c1, nu_star, Lambda, D0_1, D0_2, and `kernels` (the emitted forms,
generated/_kernels.py: `python -m derive` writes them; this package is hand-written).

Failure is explicit.  Out-of-domain input raises ValueError naming the argument, input that
is not a real number (strings, even numeric ones, bools, complex, None) TypeError.  Where
the method has no answer the element is NaN; `full_output=True` returns a `Result` whose
`status` array holds one of the codes of `tracerdiff.status` for every element and `reasons` the text.
"""
from generated import _kernels as kernels

from .diffusion import D0_1, D0_2, Lambda, diffusion, diffusion_ratio, nu_star
from .hcs import c1, c2, temperature_ratio, zeta_star
from .sonine import N_MAX
from .hcs_sonine import HCS_MAX
from .status import (D_NONPOSITIVE, DET_NONPOSITIVE, DIVERGENCE_FACTOR, EXACT_UNRESOLVED, FLOAT_LOSS,
                     HCS_NO_SOLUTION, HCS_NOT_A_DISTRIBUTION, HCS_NOT_CONVERGED, HCS_SERIES_DIVERGING,
                     HCS_SERIES_NOT_CONVERGED, NO_CE_SOLUTION, NO_ROOT, NOT_CONVERGED, OK, ORDERED_PHASE, POLE,
                     REASONS, SERIES_DIVERGING, SERIES_NOT_CONVERGED, SLOW_RELAXATION, Result)
from .exact import diffusion_exact, solve_hcs, temperature_ratio_exact

__all__ = [
    "temperature_ratio", "diffusion", "diffusion_ratio", "c1", "c2", "zeta_star", "nu_star", "Lambda",
    "D0_1", "D0_2", "Result", "REASONS", "N_MAX", "kernels",
    "OK", "NO_ROOT", "NOT_CONVERGED", "POLE", "NO_CE_SOLUTION", "DET_NONPOSITIVE", "D_NONPOSITIVE",
    "FLOAT_LOSS", "SERIES_NOT_CONVERGED", "SERIES_DIVERGING", "DIVERGENCE_FACTOR",
    "HCS_MAX", "HCS_NOT_A_DISTRIBUTION", "HCS_NOT_CONVERGED", "HCS_NO_SOLUTION", "HCS_SERIES_DIVERGING", "HCS_SERIES_NOT_CONVERGED",
    "EXACT_UNRESOLVED", "ORDERED_PHASE", "SLOW_RELAXATION", "diffusion_exact", "solve_hcs",
    "temperature_ratio_exact",
]

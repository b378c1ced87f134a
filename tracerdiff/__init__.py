"""tracerdiff — the runtime API for tracer diffusion in a granular gas (HCS).

Garzó & Montanero, "Diffusion of impurities in a granular gas".  NumPy only.  Arguments
broadcast like ufuncs; scalars in give scalars out.  Every function takes ``alpha, mu, omega``
(α12, μ = m1/m2, ω = σ1/σ2) and then keywords, the same wherever they apply: ``alpha22`` (gas–gas
restitution, default alpha), ``phi`` (solid volume fraction, χ22 (5.1), χ12 (5.2)), ``order`` (of
D: 1 … N_MAX, "sonine", "auto", "exact"), ``hcs_order`` (of the reference state: 1 … HCS_MAX,
"auto", "exact"), ``check_ordered``, ``rtol`` and ``full_output`` (a `Result`).

    temperature_ratio   γ = T1/T of the HCS, (c11)
    reference_state     the whole HCS reference state (γ, ζ*, a_k, b_k): a `ReferenceState`
    diffusion           D* of (3.26)
    diffusion_ratio     D/D0[1] (Figs. 4–6) or D(α)/D(1) (Figs. 7–9)
    c1, c2, zeta_star, nu_star, Lambda, D0_1, D0_2   the pieces

Dimension.  ``dim=3`` (default) is the paper's hard spheres; ``dim=2`` hard disks.  In d
dimensions the units are ν0 = n2 σ2^{d−1} v0, v0 = √(2T/m2), and D* = ν0 D/(n2 v0²) of (3.26) with
the paper's D (its n2 × the tracer diffusivity in m²/s): D* = n2 σ2^{d−1} D_tracer / v0, i.e.
⟨|Δℓ|²⟩ = 2d D* τ with τ = ∫ν0 dt, ℓ = (ν0/v0) r (for d = 3 the paper's convention, for disks
D*[1] = 1/(2√(2π)) in elastic self-diffusion).  c2 = 2 a2, c1 = 2 b2 in L_k^{(d/2−1)} as in 3-D;
φ is the area fraction for disks (Henderson's χ22, Jenkins–Mancini's χ12).  Disks: the Sonine HCS
orders 1 … 5 and D at the Sonine orders 1 … N_MAX and "sonine" on the first Sonine HCS; D on a
higher HCS order, "auto" and "exact" raise NotImplementedError.

Failure is explicit.  Out-of-domain input raises ValueError naming the argument, input that is
not a real number TypeError, a keyword that would be ignored ValueError.  Where the method has
no answer the element is NaN, and `full_output=True` gives its status code (`tracerdiff.status`)
and the reason.  The layers (each imports only those above it):

    validate, status        input checks, status codes, Result
    numerics/               collocation, small batched solves, Chebyshev tables (no physics)
    solvers/                the kinetic equations' solvers on flat points
    reference               the HCS reference state, one builder for every hcs_order
    api/                    the public functions
"""
from importlib.metadata import PackageNotFoundError, version as _version

from generated import _kernels as kernels

from .api.hcs import c1, c2, reference_state, temperature_ratio, zeta_star
from .api.transport import D0_1, D0_2, Lambda, diffusion, diffusion_ratio, nu_star
from .reference import ReferenceState
from .solvers.galerkin import N_MAX
from .solvers.hcs_sonine import HCS_MAX
from .status import (ABOVE_RTOL, D_NONPOSITIVE, DET_NONPOSITIVE, DIVERGENCE_FACTOR, EXACT_UNRESOLVED, FLOAT_LOSS,
                     HCS_NO_SOLUTION, HCS_NOT_A_DISTRIBUTION, HCS_NOT_CONVERGED, HCS_SERIES_DIVERGING,
                     HCS_SERIES_NOT_CONVERGED, NO_CE_SOLUTION, NO_ROOT, NOT_CONVERGED, OK, ORDERED_PHASE, POLE,
                     REASONS, SERIES_DIVERGING, SERIES_NOT_CONVERGED, SLOW_RELAXATION, SONINE_INACCURATE, KEEPS_VALUE, Result)

try:
    __version__ = _version("tracerdiff")
except PackageNotFoundError:        # a source tree that is not installed
    __version__ = "0+unknown"

__all__ = [
    "temperature_ratio", "reference_state", "diffusion", "diffusion_ratio", "c1", "c2", "zeta_star", "nu_star",
    "Lambda", "D0_1", "D0_2", "Result", "ReferenceState", "REASONS", "N_MAX", "HCS_MAX", "kernels",
    "OK", "NO_ROOT", "NOT_CONVERGED", "POLE", "NO_CE_SOLUTION", "DET_NONPOSITIVE", "D_NONPOSITIVE",
    "FLOAT_LOSS", "SERIES_NOT_CONVERGED", "SERIES_DIVERGING", "DIVERGENCE_FACTOR",
    "HCS_NOT_A_DISTRIBUTION", "SONINE_INACCURATE", "HCS_NOT_CONVERGED", "HCS_NO_SOLUTION", "HCS_SERIES_DIVERGING",
    "HCS_SERIES_NOT_CONVERGED", "EXACT_UNRESOLVED", "ORDERED_PHASE", "SLOW_RELAXATION", "ABOVE_RTOL", "KEEPS_VALUE",
    "__version__",
]

"""The Santos–Dufty point μ_c from the exact HCS: the root of a smooth quantity, on fixed grids.

Φ1 depends on the point only through a = (1+α12)/(1+μ), the gas shape (a2 … a5 of α22) and the
ratio r = ζ*/s of the gas cooling rate to the collision scale s = χ12 (σ12/σ2)² (the stationary
equation (H) of grid.py divided by s).  On a fixed grid the normalised curvature
κ(μ) = (γ/μ) Φ1''(0)/Φ1(0) (−2 for a Maxwellian) is a smooth function of μ, and μ_c, where the
maximum of Φ1 leaves c = 0, is its root: found in ln μ by a safeguarded secant (Illinois) step
from a bracket.  Near μ_c, Φ1(0) is of the order of the maximum and κ is well conditioned; deep
in the ordered phase Φ1(0) is 10⁻⁷ of the shell and the sign of κ on one grid is noise (it
flipped with the grid at α = 0.3054, μ = 7.409, ω = 0.3844), so nothing decides by it there.
This module is what the table of generated/_phase_table.py is built from (derive/phase_table.py)
and what the check (phase.py) falls back on outside it.
"""
import math

import numpy as np

from ..status import OK
from .grid import CUT, DEFAULT_GRID, hcs_grid
from .maxwellian import santos_dufty_coordinate

__all__ = ["curvature", "mu_c_root", "lne_range", "CHECK_GRIDS", "MU_FLOOR"]

# the two fixed grids (n, m, q) of the root search: the table's value is the second, the first
# checks it; fixed (no refinement switch) so that κ is a smooth function of μ.  m (c' nodes per side)
# is what strong dissipation at small ω needs: at α = 0.055, ω → 0 the (90, 56, 40) grid puts μ_c 2e-3
# high, (90, 78, 40) agrees with (160, 100, 72) to 3e-7
CHECK_GRIDS = ((72, 64, 32), (90, 84, 40))
MU_FLOOR = 1e-3            # the root search does not go below this μ
_STEP = 0.2                # bracket search step in ln μ


def curvature(alpha12, mu, gas, r, grid=CHECK_GRIDS[1], dim=3):
    """κ = (γ/μ) Φ1''(0)/Φ1(0) of the exact HCS at ζ*/s = r on one fixed grid (n, m, q), NaN where
    that grid does not resolve Φ1: −2 for a Maxwellian, > 0 beyond the Santos–Dufty point; dim = 2:
    hard disks (s = χ12 σ12/σ2)."""
    n, m, q = grid
    with np.errstate(under="ignore"):
        h = hcs_grid(alpha12, mu, 1.0, gas, r, n, m, q, DEFAULT_GRID["scale"], CUT, dim)
        if h.status != OK:
            return math.nan
        return float(h.curvature0()) * h.gamma / mu


def mu_c_root(alpha12, gas, r, grid=CHECK_GRIDS[1], xtol=1e-10, dim=3):
    """μ_c: the root of κ(μ) (`curvature`) on the heavy side, NaN where there is none (κ > 0 down
    to MU_FLOOR, or a grid that does not resolve Φ1 on the bracket).

    The search starts at the Maxwellian estimate μ = E − 1 (E = (1+α12) C/r, at least MU_FLOOR),
    steps up (κ < 0) or down (κ > 0) by e^0.2 to a sign change, then refines ln μ by safeguarded
    secant steps (Illinois) to xtol.  dim = 2: hard disks (r = ζ*/(χ12 σ12/σ2))."""
    E = santos_dufty_coordinate(alpha12, r, dim)
    x = math.log(max(E - 1.0, MU_FLOOR))
    k = curvature(alpha12, math.exp(x), gas, r, grid, dim)
    if not math.isfinite(k):
        return math.nan
    step = _STEP if k < 0 else -_STEP
    for _ in range(200):
        x2 = x + step
        if x2 < math.log(MU_FLOOR):
            return math.nan
        k2 = curvature(alpha12, math.exp(x2), gas, r, grid, dim)
        if not math.isfinite(k2):
            return math.nan
        if (k2 > 0) != (k > 0):
            break
        x, k = x2, k2
    else:
        return math.nan
    (lo, klo), (hi, khi) = sorted(((x, k), (x2, k2)))
    side = 0
    for _ in range(100):
        xm = lo - klo * (hi - lo) / (khi - klo)
        if not lo < xm < hi:
            xm = 0.5 * (lo + hi)
        km = curvature(alpha12, math.exp(xm), gas, r, grid, dim)
        if not math.isfinite(km):
            return math.nan
        if (km > 0) == (klo > 0):
            lo, klo = xm, km
            if side == -1:
                khi *= 0.5
            side = -1
        else:
            hi, khi = xm, km
            if side == 1:
                klo *= 0.5
            side = 1
        if hi - lo < xtol or km == 0:
            break
    return math.exp(0.5 * (lo + hi)) if km != 0 else math.exp(xm)


def lne_range(alpha, g, alpha_lo, alpha_hi, lne_hi0, lne_hi1, dim=3):
    """The ln E range of the μ_c table at α12 = α22 = α (arrays): from ω → 0 at φ = 0, where
    s → 2^{1−d} and E = 4 s/(√2 (1 − α) g(α)) (g = ζ*/ζ*_Maxwellian of the gas): 1/(√2 (1 − α) g)
    for spheres, √2/((1 − α) g) for disks; to ln E_hi rising linearly in α from lne_hi0 at
    alpha_lo to lne_hi1 at alpha_hi (the heaviest μ_c the grids resolve there)."""
    lo = -np.log(_E_LO[dim] * (1.0 - alpha) * g)
    hi = lne_hi0 + (lne_hi1 - lne_hi0) * (alpha - alpha_lo) / (alpha_hi - alpha_lo)
    return lo, hi


_E_LO = {3: math.sqrt(2.0), 2: math.sqrt(0.5)}      # 1/(E (1 − α) g) at ω → 0, φ = 0

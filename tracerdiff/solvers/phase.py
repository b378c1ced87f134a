"""The ordered-phase check: is an impurity beyond the Santos–Dufty point μ_c?

Beyond μ_c the maximum of the impurity's speed distribution Φ1 leaves c = 0 (Santos & Dufty,
PRL 87, 254301 (2001)): no Sonine order around a Maxwellian at rest applies there.

The criterion and the root search are in santos_dufty.py.

The table.  With α22 = α12, μ_c + 1 = E exp(T(α12, ln E)), E = (1 + α12) C/r, C = (8/3)√π (E is
μ_c + 1 of the Maxwellian estimate `maxwellian.mu_c_estimate` when ζ* is the Maxwellian one);
T, and the ratio g(α22) of the tail-resolved gas ζ* to the Maxwellian (2/3)√(2π)(1 − α22²), are
Chebyshev tables in generated/_phase_table.py (built by `python -m derive.phase_table`, with
their measured error).  A point is ordered where ln((μ+1)/(μ_c+1)) exceeds the band (`band`:
twice the table's error at that α12), not where it is below minus the band; only within the
band does one HCS solve decide (the sign of κ, well conditioned there).
Beyond the table's heavy edge every μ above the Maxwellian estimate counts as ordered; elsewhere
outside it (α22 ≠ α12, α12 < ALPHA_LO) one exact HCS solve per point decides by `is_ordered`, or
for a scan in μ one root search per (α12, α22, ω, φ).

Hard disks (dim = 2): the same lookup of their own table, generated/_phase_table_2d.py (`python -m
derive.phase_table --dim 2`: the exact 2-D HCS on the tail-resolved disk gas, with its measured
error), the same band and 2-D solves.  Where that gas has no solution (`gas_fixed_point.gas_exact`
not OK at α22 below exact.ALPHA22_SONINE_2D; the table's build found none at its α) no exact solve
decides: within the band the point counts as ordered, outside the table every point above the
disks' Maxwellian estimate does.
"""
from functools import lru_cache
import math

import numpy as np
from numpy.polynomial import chebyshev as C

from generated import _kernels as kernels
from generated import _phase_table as table
from generated import _phase_table_2d as table_2d

from ..status import KEEPS_VALUE, OK
from ..validate import collision_scale, dimension
from .exact import ALPHA22_SONINE_2D, background
from .gas_fixed_point import gas_exact
from .grid import DEFAULT_GRID, hcs_point
from .maxwellian import mu_c_estimate
from .santos_dufty import curvature, lne_range, mu_c_root

__all__ = ["ordered_phase", "is_ordered", "band", "in_table", "mu_c_table", "mu_c_point", "table_coordinates",
           "BAND", "SCAN"]

# half-width of the band in ln(μ+1) around the tabulated μ_c within which one solve decides:
# twice the table's stated error (interpolation and grid, generated/_phase_table.py, _2d) — its
# bound over the whole table (per dimension), and (`band`) at each α12
_TABLES = {3: table, 2: table_2d}
BANDS = {d: 2.0 * t.ERROR for d, t in _TABLES.items()}
BAND = BANDS[3]
SCAN = 8                   # outside the table: this many points sharing (α12, α22, ω, φ) get one root search
# outside the table, μ + 1 > SURE × E is ordered without a solve: on the tables (μ_c + 1)/E ≤ e^1.024 = 2.78
# (spheres), e^0.659 = 1.93 (disks)
SURE = 3.0


def _ratio_g(alpha22, dim=3):
    """g(α22) = ζ*(tail-resolved gas)/ζ*_Gaussian (spheres (2/3)√(2π)(1 − α22²), disks
    (√(2π)/2)(1 − α22²)), from the table."""
    t = _TABLES[dim]
    x = 2.0 * (alpha22 - t.ALPHA_LO) / (t.ALPHA_HI - t.ALPHA_LO) - 1.0
    return C.chebval(np.clip(x, -1.0, 1.0), np.asarray(t.GAS_G))


def table_coordinates(alpha12, alpha22, omega, phi, dim=3):
    """E = (1 + α12) C/r of every point (r = ζ*/s with the tail-resolved gas ζ* of the table's g):
    inf in the elastic gas."""
    est = mu_c_estimate(alpha12, alpha22, omega, phi, dim=dim)
    return (est + 1.0) / _ratio_g(alpha22, dim)


def band(alpha12, dim=3):
    """The band at α12 (arrays): twice the interpolation error, g's error and the larger two-grid
    difference of the α nodes on either side (the nearest one beyond the outer nodes)."""
    t = _TABLES[dim]
    nodes, rows = np.asarray(t.ALPHA_NODES), np.asarray(t.GRID_ERROR)
    k = np.clip(np.searchsorted(nodes, alpha12), 1, nodes.size - 1)
    return 2.0 * (t.OFF_NODE_ERROR + t.G_ERROR + np.maximum(rows[k - 1], rows[k]))


def _lne_range(alpha12, dim=3):
    t = _TABLES[dim]
    return lne_range(alpha12, _ratio_g(alpha12, dim), t.ALPHA_LO, t.ALPHA_HI, t.LNE_HI0, t.LNE_HI1, dim)


def in_table(alpha12, alpha22, E, dim=3):
    """Where the table applies: α22 = α12 in [ALPHA_LO, ALPHA_HI], ln E in `santos_dufty.lne_range`."""
    t = _TABLES[dim]
    ok = (alpha12 == alpha22) & (alpha12 >= t.ALPHA_LO) & (alpha12 <= t.ALPHA_HI) & np.isfinite(E)
    lo, hi = _lne_range(np.where(ok, alpha12, t.ALPHA_LO), dim)
    with np.errstate(divide="ignore", invalid="ignore"):
        lne = np.log(E)
    return ok & (lne >= lo) & (lne <= hi)


def mu_c_table(alpha12, E, dim=3):
    """μ_c + 1 = E exp(T(α12, ln E)) − 1 from the table (α22 = α12; arrays, where `in_table`)."""
    t = _TABLES[dim]
    lo, hi = _lne_range(alpha12, dim)
    ta = 2.0 * (alpha12 - t.ALPHA_LO) / (t.ALPHA_HI - t.ALPHA_LO) - 1.0
    te = 2.0 * (np.log(E) - lo) / (hi - lo) - 1.0
    coef = np.asarray(t.MU_C)                         # coef[i, j]: T_i(ta) T_j(te)
    va = C.chebvander(ta, coef.shape[0] - 1)
    ve = C.chebvander(te, coef.shape[1] - 1)
    return E * np.exp(np.einsum("pi,ij,pj->p", va, coef, ve)) - 1.0


@np.errstate(under="ignore")
def is_ordered(h):
    """Is the exact HCS h (`grid.ExactHCS`, status OK) beyond the Santos–Dufty point?  Its maximum
    is off c = 0 where Φ1 somewhere exceeds Φ1(0) (robust deep in the ordered phase, where Φ1(0)
    is exponentially small and its curvature noise) or Φ1''(0) > 0 (near the transition, where the
    maximum is still too close to 0 to be seen on the sampled speeds)."""
    f0 = float(h.evaluate(np.array([0.0]))[0])
    c = np.linspace(0.0, float(h.c[np.argmax(h.c ** 2 * h.phi1)]) * 3.0, 2001)
    return bool(np.max(h.evaluate(c)) > f0 * (1 + 1e-6) or h.curvature0() > 0)


@lru_cache(maxsize=1024)
def mu_c_point(alpha12, alpha22, omega, phi, dim=3):
    """μ_c at one (α12, α22, ω, φ) by the root search on the exact solver's background (the
    tail-resolved gas): the check outside the table."""
    gas, zeta = background(alpha22, phi, dim=dim)
    if zeta <= 0:
        return math.inf
    return mu_c_root(alpha12, gas, zeta / float(collision_scale(omega, phi, dim)), dim=dim)


def _point_is_ordered(alpha12, mu, omega, alpha22, phi, dim=3):
    """One exact HCS solve at the point (the default grid and its refinements): `is_ordered`, and
    ordered where the grid does not resolve Φ1 (NaN with a status rather than a doubtful value)."""
    gas, zeta = background(alpha22, phi, dim=dim)
    g = DEFAULT_GRID
    with np.errstate(under="ignore"):
        s = float(collision_scale(omega, phi, dim))
        h = hcs_point(alpha12, mu, s, gas, zeta, g["n"], g["m"], g["q"], g["scale"], g["cut"], dim=dim)
    return h.status not in KEEPS_VALUE or is_ordered(h)


def _in_band(alpha12, mu, alpha22, omega, phi, dim=3):
    """The sign of κ at the point itself on the table's grid (near μ_c, where it is well conditioned)."""
    gas, zeta = background(alpha22, phi, dim=dim)
    # an unresolved grid (NaN) counts as ordered: NaN with a status, never a doubtful Sonine value
    return not curvature(alpha12, mu, gas, zeta / float(collision_scale(omega, phi, dim)), dim=dim) <= 0


@lru_cache(maxsize=256)
def _gas_resolved(alpha22, dim):
    """Whether the exact solver's default background at α22 is the tail-resolved gas (or, disks from
    ALPHA22_SONINE_2D, the Sonine gas by design): spheres always (their gas table)."""
    return dim == 3 or alpha22 >= ALPHA22_SONINE_2D or gas_exact(alpha22, dim)[-1] == OK


def ordered_phase(alpha, mu, omega, alpha22, phi, dim=3, solve=True):
    """Boolean mask: the impurity is beyond the Santos–Dufty point μ_c (Φ1's maximum off c = 0);
    arrays of equal shape.

    With α22 = α12 inside the table's range a lookup (module docstring): ordered where
    ln((μ+1)/(μ_c+1)) > `band`(α12), not where < −band, one HCS solve in between.  Elsewhere μ_c from the
    root search per (α12, α22, ω, φ) shared by SCAN or more points (`mu_c_point`; where it has
    no root, ordered above the Maxwellian estimate μ = E − 1), one exact HCS solve per point
    otherwise (`is_ordered`), ordered without one above μ + 1 = SURE × E; beyond the table's heavy
    edge, ordered above μ = E − 1.  Below μ + 1 = E exp(min(LNR_MIN, 0) − band) (μ_c exceeds it
    everywhere on the table) never ordered.

    Hard disks (dim = 2): the same with the disks' table and 2-D solves; where a solve would be
    needed on a disk gas without a tail-resolved solution (no exact μ_c): ordered within the band,
    ordered above the disks' Maxwellian estimate outside the table.

    solve=False: no solve at all — within the band the sign of the table's value, elsewhere above
    the Maxwellian estimate (the flag of an answer that is valid on both sides: the exact table's,
    solvers/exact_table.py, whose points all lie in the table or beyond its heavy edge)."""
    dim = dimension(dim)
    tab = _TABLES[dim]
    shape = np.broadcast(alpha, mu, omega, alpha22, phi).shape
    al, mu_, om, al22, ph = (np.ravel(np.asarray(x, dtype=float)) for x in
                             np.broadcast_arrays(alpha, mu, omega, alpha22, phi))
    E = table_coordinates(al, al22, om, ph, dim)
    out = np.zeros(al.size, dtype=bool)
    live = np.isfinite(E) & (mu_ + 1.0 > E * math.exp(min(tab.LNR_MIN, 0.0) - BANDS[dim]))
    inside = live & in_table(al, al22, E, dim)
    i = np.nonzero(inside)[0]
    if i.size:
        t = np.log((mu_[i] + 1.0) / (mu_c_table(al[i], E[i], dim) + 1.0))
        b = band(al[i], dim)
        out[i] = t > (b if solve else 0.0)
        for j in (i[np.abs(t) <= b] if solve else ()):
            # no exact solve on a gas that has none (disks): ordered, NaN rather than a doubtful value
            out[j] = not _gas_resolved(float(al22[j]), dim) or _in_band(al[j], mu_[j], al22[j], om[j], ph[j], dim)
    # Beyond the heaviest tabulated μ_c (E above the table's range, or α12 > ALPHA_HI at α22 = α12)
    # the grids do not resolve a root search either: μ_c − (E − 1) is 1.4 … 3.0 at the table's heavy
    # edge (disks 1.1 … 3.1, 4–5 % of μ_c), a few per cent of μ_c, and the whole slab E − 1 < μ counts as
    # ordered (NaN with ORDERED_PHASE where a Sonine value near μ_c would be poor anyway, never a wrong one).
    # Disks further out (E ≳ 120, the finer grid only) have μ_c up to 1e-3 below E − 1 in ln(μ + 1)
    # (α = 0.05, 0.5): that sliver counts as not ordered.
    rest = np.nonzero(live & ~inside)[0]
    heavy = (al[rest] == al22[rest]) & (al[rest] >= tab.ALPHA_LO)
    lo, hi = _lne_range(np.clip(al[rest], tab.ALPHA_LO, tab.ALPHA_HI), dim)
    with np.errstate(divide="ignore"):
        heavy &= (al[rest] > tab.ALPHA_HI) | (np.log(E[rest]) > hi)
    out[rest[heavy]] = True
    sure = mu_[rest] + 1.0 > SURE * E[rest]
    out[rest[sure]] = True
    groups = {}
    for j in rest[~heavy & ~sure]:
        groups.setdefault((float(al[j]), float(al22[j]), float(om[j]), float(ph[j])), []).append(j)
    for key, idx in groups.items():
        if not solve or not _gas_resolved(key[1], dim):   # no exact μ_c: above the Maxwellian estimate
            out[idx] = mu_[idx] > mu_c_estimate(key[0], key[1], key[2], key[3], dim=dim)
        elif len(idx) >= SCAN:            # a scan in μ: one root search for all its points
            m = mu_c_point(*key, dim=dim)
            out[idx] = mu_[idx] > (m if math.isfinite(m) else E[idx[0]] - 1.0)
        else:
            out[idx] = [_point_is_ordered(key[0], float(mu_[j]), key[2], key[1], key[3], dim) for j in idx]
    return out.reshape(shape)


"""The exact method: the tail-resolving grid solver (grid.py) on a chosen gas background.

The background is the gas HCS the impurity sees, f2 = f_M[1 + a2 S2 + … + a5 S5] with its
cooling rate ζ*: by default the tail-resolved gas (gas_fixed_point.py, the Sonine order-5 gas
where that has no solution), or the order-5 Sonine gas (gas="sonine"), or given coefficients.
This module resolves the background, validates the grid options and loops the per-point
solves over arrays of points; the API layer builds results from what it returns.

Hard disks (dim = 2, `Points.dim`): the same with the disks' kernel, a_k of L_k^(0) and
χ's, ζ* of d = 2; the tail-resolved gas where `gas_exact(α22, 2)` converges, the order-5 Sonine
gas of disks above ALPHA22_SONINE_2D and where it does not.
"""
from functools import lru_cache

import numpy as np

from ..numerics.blas import one_thread
from ..status import EXACT_UNRESOLVED, KEEPS_VALUE, OK, floats_quiet
from ..validate import (collision_scale, count, dimension, flag, kernels_of, packing, points, restitution,
                        scalar_real, tolerance)
from .gas_fixed_point import ZETA_ERROR_2D, gas_exact, gas_tabulated, zeta_error_tabulated
from .grid import (CUT, DEFAULT_GRID, GAS_K, REFINE, diffusion_point, first_grid, hcs_checked, hcs_point,
                   sonine_background)
from .maxwellian import zeta_star_gaussian

__all__ = ["background", "zeta_error", "solve_hcs", "diffusion", "hcs_points", "diffusion_points", "GRID_OPTIONS", "GRID_LIMITS"]

GRID_OPTIONS = ("n", "m", "q", "scale", "cut", "refine")
# Disks: above this α22 the tail-resolved gas is not sought (the order-5 Sonine gas stands in):
# near elastic its a4, a5 are below the noise of the fixed point's grid (α22 = 0.95, 0.98: the
# iterates leave the resolved range), while the Sonine gas is already within 2e-6 of it in ζ*
# and a2 at α22 = 0.9 (γ and D* move by ~1e-6)
ALPHA22_SONINE_2D = 0.92
# ... and so the relative ζ* error that stand-in carries into `.error` (grid.diffusion_point)
SONINE_2D_ZETA_ERROR = 2e-6


SONINE_GAS = -1      # _gas_exact's code where the Sonine gas is the background by design (disks, α22 ≥ 0.92)


@lru_cache(maxsize=1024)
def _gas_exact(alpha22, dim):
    """The tail-resolved gas: spheres from its table (`gas_tabulated`), disks by `gas_exact` where it
    is sought (α22 < ALPHA22_SONINE_2D); SONINE_GAS above; elsewhere the solver's failing status.
    Kept per (α22, dim): each point asks three times (its status, its background, its ζ* error)."""
    if dim == 3:
        return tuple(v[()] for v in gas_tabulated(alpha22))
    if alpha22 >= ALPHA22_SONINE_2D and alpha22 != 1.0:
        return (float("nan"),) * GAS_K + (SONINE_GAS,)
    return gas_exact(alpha22, dim)


def zeta_error(alpha22, gas, zeta, dim):
    """The relative error of the background's ζ* (`background`): the spheres' gas table's stated
    error at α22 (`zeta_error_tabulated`), the disks' fixed-point tolerance or their Sonine stand-in's; 0 for a background given
    by the caller (gas, zeta), which is the model as stated."""
    if gas is not None or zeta is not None or alpha22 == 1.0:      # elastic: ζ* = 0, a_k = 0 exactly
        return 0.0
    if dim == 3:
        return zeta_error_tabulated(alpha22)
    return SONINE_2D_ZETA_ERROR if _gas_exact(alpha22, dim)[-1] == SONINE_GAS else ZETA_ERROR_2D


def _gas_unresolved(alpha22, gas, dim):
    """Whether the default background (gas=None) is the Sonine gas only because the tail-resolved
    gas has no solution there: an exact answer on it would carry the Sonine gas's error unstated
    (disks at α22 = 0.345: a2 30 % off, D* 3.9 %), so the point is EXACT_UNRESOLVED instead."""
    return gas is None and _gas_exact(alpha22, dim)[-1] not in (OK, SONINE_GAS)


@floats_quiet
def background(alpha22, phi, gas=None, zeta=None, dim=3):
    """((a2, a3, a4, a5), ζ*) of the background, ζ* with χ22 (5.1); dim = 2: of hard disks.

    gas=None: the tail-resolved gas HCS (spheres: its table `gas_fixed_point.gas_tabulated`, a lookup;
    disks: `gas_exact`; the Sonine order-5 gas
    where that has no solution); gas="sonine": the order-5 Sonine gas (no gas solve: 0.2–1 s per
    new α22 saved); gas=(a2[, a3[, a4[, a5]]]): as given (the rest 0), with ζ* of (3.21) in the
    first-Sonine c2 of (2.15) unless zeta is given.  zeta, when given, is used as it is."""
    alpha22 = float(restitution("alpha22", scalar_real("alpha22", alpha22)))
    phi = float(packing(scalar_real("phi", phi)))
    dim = dimension(dim)
    kernels = kernels_of(dim)
    if gas is None or (isinstance(gas, str) and gas == "sonine"):
        code = None
        if gas is None:
            *coef, z, code = _gas_exact(alpha22, dim)
        if code != OK:
            *coef, z = sonine_background(alpha22, dim)
    elif isinstance(gas, str):
        raise ValueError(f"gas must be None (the tail-resolved gas), 'sonine' (the order-5 Sonine gas) "
                         f"or a tuple (a2[, …, a5]), got {gas!r}")
    elif not isinstance(gas, (tuple, list, np.ndarray)) or np.ndim(gas) != 1:
        raise TypeError(f"gas must be None, 'sonine' or a sequence (a2[, …, a5]), got {gas!r}")
    else:
        if not 1 <= len(gas) <= GAS_K - 1:
            raise ValueError(f"gas: 1 … {GAS_K - 1} Sonine coefficients (a2, …, a{GAS_K}), got {len(gas)}")
        coef = [scalar_real(f"gas[{k}]", g) for k, g in enumerate(gas)]
        z = float(kernels.zeta_star_dilute(alpha22, kernels.c2_hcs(alpha22)))
    coef = tuple(coef) + (0.0,) * (GAS_K - 1 - len(coef))
    if zeta is None:
        zeta = float(kernels.chi22(phi)) * z
    else:
        zeta = scalar_real("zeta", zeta, minimum=0.0)
    return coef, float(zeta)


#: the ranges of the grid options: beyond them a grid is either degenerate (a map length of
#: 1e-300 thermal speeds makes the collocation matrix singular; a speed range of 1e300 puts
#: every node in the empty tail) or larger than memory (each refinement multiplies n, m, q by
#: 1.4, and rtol adds two 1.3× grids: n = 400 with refine = 5 reaches n ≈ 3600, 100 MB matrices)
GRID_LIMITS = dict(n=(4, 400), m=(2, 240), q=(2, 160), scale=(0.1, 100.0), cut=(2.0, 100.0), refine=(0, 5))


def grid_options(n=None, m=None, q=DEFAULT_GRID["q"], scale=DEFAULT_GRID["scale"], cut=DEFAULT_GRID["cut"],
                 refine=REFINE):
    """The grid options, validated (ranges: GRID_LIMITS): n speed nodes, m c' nodes per side (None:
    DEFAULT_GRID's, or with a tolerance from rtol: grid.first_grid), q u nodes per piece (None:
    chosen from the mass ratio), scale (map length over the thermal speed), cut (speed range in
    thermal speeds), refine (retries on finer grids)."""
    L = GRID_LIMITS
    out = dict(n=None if n is None else count("n", n, *L["n"]), m=None if m is None else count("m", m, *L["m"]),
               q=None if q is None else count("q", q, *L["q"]), refine=count("refine", refine, *L["refine"]))
    for name, x in (("scale", scale), ("cut", cut)):
        v = scalar_real(name, x)
        if not L[name][0] <= v <= L[name][1]:
            raise ValueError(f"{name} must lie in [{L[name][0]:g}, {L[name][1]:g}], got {x!r}")
        out[name] = v
    return out


@floats_quiet
@one_thread()
def solve_hcs(alpha, mu, omega, *, alpha22=None, phi=0.0, gas=None, zeta=None, dim=3, **grid):
    """The impurity HCS of (2.16) at one point without Sonine truncation: `grid.ExactHCS` (γ, Φ1
    at the grid speeds, status, `evaluate`, `peak_speed`, `curvature0`, `sonine_moments`).

    gas, zeta: the background (`background`); grid: `grid_options` (n, m, q, scale, cut, refine).
    Scalar arguments only; dim = 2: hard disks."""
    pts = points(alpha, mu, omega, alpha22, phi, dim)
    if not pts.scalar:
        raise ValueError("solve_hcs takes one point (scalar alpha, mu, omega): use diffusion or hcs_points for arrays")
    g = first_grid(grid_options(**grid), None)
    al, mu_, om, al22, ph = pts.point(0)
    coef, z = background(al22, ph, gas, zeta, pts.dim)
    s = float(collision_scale(om, ph, pts.dim))
    return hcs_point(al, mu_, s, coef, z, g["n"], g["m"], g["q"], g["scale"], g["cut"],
                     g["refine"], dim=pts.dim, predict=g["predict"])


@one_thread()           # small dense matrices: BLAS threads only wait (numerics/blas.py)
def hcs_points(pts, gas=None, grid=None, rtol=None):
    """The exact impurity HCS at every point of a flat `Points`: dict of flat arrays gamma,
    status, error (rtol given: γ's estimated relative error, `grid.hcs_checked` — its two-grid
    difference plus the background ζ*'s error, ABOVE_RTOL above rtol; else NaN, one grid), zeta
    (the background's ζ*), a (n, GAS_K + 1: 1, 0, a2 … a5 of the background, NaN where the
    tail-resolved gas has no solution), b (the Sonine moments 1, 0, b2 … b5 of Φ1), and the
    `ExactHCS` objects ("distribution", an object array)."""
    opts = grid_options(**(grid or {}))
    g = first_grid(opts, None)
    n = pts.size
    out = dict(gamma=np.full(n, np.nan), status=np.zeros(n, dtype=np.int8), error=np.full(n, np.nan),
               zeta=np.full(n, np.nan), a=np.full((n, GAS_K + 1), np.nan), b=np.full((n, GAS_K + 1), np.nan),
               distribution=np.empty(n, dtype=object))
    for i in range(n):
        al, mu_, om, al22, ph = pts.point(i)
        if _gas_unresolved(al22, gas, pts.dim):
            out["status"][i] = EXACT_UNRESOLVED
            continue
        coef, z = background(al22, ph, gas, dim=pts.dim)
        s = float(collision_scale(om, ph, pts.dim))
        if rtol is None:
            h = hcs_point(al, mu_, s, coef, z, g["n"], g["m"], g["q"], g["scale"], g["cut"],
                          g["refine"], dim=pts.dim, predict=g["predict"])
        else:
            h = hcs_checked(al, mu_, s, coef, z, opts, rtol, pts.dim, zeta_error(al22, gas, None, pts.dim))
            out["error"][i] = h.ops.get("error", np.nan) if h.ops else np.nan
        out["status"][i], out["distribution"][i] = h.status, h
        if gas is not None or _gas_exact(al22, pts.dim)[-1] in (OK, SONINE_GAS):
            out["a"][i] = (1.0, 0.0, *coef)
            out["zeta"][i] = z
        if h.status in KEEPS_VALUE:
            out["gamma"][i] = h.gamma
            out["b"][i] = (1.0, 0.0, *h.sonine_moments())
    return out


@one_thread()
def diffusion_points(pts, *, rtol=None, gas=None, zeta=None, grid=None):
    """D* of (D) at every point of a flat `Points`, with the HCS it stands on: dict of flat arrays
    dstar, gamma, tau_v, status, error (where rtol is given: the two-grid estimate plus the effect of the background ζ*'s error, `zeta_error`), zeta, a
    (1, 0, a2 … a5 of the background), b (1, 0, b2 … b5 of Φ1), distribution (the `ExactHCS`).  gas="gaussian": the Maxwellian
    background (a_k = 0) with ζ* of (3.21) at c2 = 0."""
    g = grid_options(**(grid or {}))
    n = pts.size
    keys = ("dstar", "gamma", "tau_v", "error", "zeta")
    out = {k: np.full(n, np.nan) for k in keys}
    out["status"] = np.zeros(n, dtype=np.int8)
    out["a"] = np.full((n, GAS_K + 1), np.nan)
    out["b"] = np.full((n, GAS_K + 1), np.nan)
    out["distribution"] = np.empty(n, dtype=object)
    for i in range(n):
        al, mu_, om, al22, ph = pts.point(i)
        if _gas_unresolved(al22, gas, pts.dim):
            out["status"][i] = EXACT_UNRESOLVED
            continue
        if isinstance(gas, str) and gas == "gaussian":
            coef, z = (0.0,) * (GAS_K - 1), float(zeta_star_gaussian(al22, ph, pts.dim))
        else:
            coef, z = background(al22, ph, gas, zeta, pts.dim)
        r = diffusion_point(al, mu_, float(collision_scale(om, ph, pts.dim)), coef, z, g, rtol=rtol, dim=pts.dim,
                            zeta_error=zeta_error(al22, gas, zeta, pts.dim))
        out["status"][i] = r.status
        out["dstar"][i], out["gamma"][i], out["tau_v"][i], out["error"][i] = r.dstar, r.gamma, r.tau_v, r.error
        out["zeta"][i] = z
        out["a"][i] = (1.0, 0.0, *coef)
        out["distribution"][i] = r.hcs
        if r.hcs.status == OK:
            out["b"][i] = (1.0, 0.0, *r.hcs.sonine_moments())
    return out


@floats_quiet
def diffusion(alpha, mu, omega, *, alpha22=None, phi=0.0, gas=None, zeta=None, rtol=None, full_output=False,
              dim=3, **grid):
    """D* of (3.26) from the l = 1 Chapman–Enskog equation (3.11) on the exact HCS, arrays
    broadcast, one solve per point: the solver itself, with its grid options, for convergence
    studies (the API's entry point is `tracerdiff.diffusion(..., order="exact")`).

    full_output=True: dict of arrays dstar, gamma, tau_v (slowest l = 1 relaxation time, units
    1/ν0), status, error (where rtol is given).  gas, zeta: `background`; grid: `grid_options`;
    dim = 2: hard disks."""
    pts = points(alpha, mu, omega, alpha22, phi, dim)
    full = flag("full_output", full_output)
    r = diffusion_points(pts, rtol=None if rtol is None else tolerance("rtol", rtol), gas=gas, zeta=zeta, grid=grid)
    out = {k: pts.out(r[k]) for k in ("dstar", "gamma", "tau_v", "status", "error")}
    return out if full else out["dstar"]

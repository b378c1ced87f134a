"""`python -m derive.phase_table`: the table of the Santos–Dufty point μ_c (generated/_phase_table.py).

A separate build step, not part of `python -m derive` (which stays symbolic, fast and leaves this
file alone: derive.SEPARATE): every node is a root search of the exact HCS solver
(tracerdiff/solvers/santos_dufty.py), minutes in all.  Its output is committed; tests/test_phase.py
recomputes off-node points independently and checks them against the stated error.

Table (α22 = α12 = α): μ_c + 1 = E exp(T(α, ln E)), E = (1 + α) C/r, r = ζ*/s, C = (8/3)√π; T as a
tensor Chebyshev series of degree (DEG_ALPHA, DEG_LNE) on α ∈ [ALPHA_LO, ALPHA_HI] and the mapped ln E ∈ santos_dufty.lne_range, fitted at the Chebyshev points of the first kind; the node values from the
finer of the two CHECK_GRIDS, with the gas shape (a2 … a5) of the tail-resolved gas at α and ζ*/s
set to r.  g(α22) = ζ*/((2/3)√(2π)(1 − α22²)) of the tail-resolved gas, a Chebyshev series of
degree DEG_GAS.  ERROR (in ln(μ_c + 1)): the largest of the two-grid difference at the nodes and
the interpolation error at OFF_NODE random points (recomputed on the finer grid), as measured.
"""
import argparse
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from numpy.polynomial import chebyshev as C

from tracerdiff.numerics import chebyshev
from tracerdiff.solvers import exact
from tracerdiff.solvers.maxwellian import santos_dufty_coordinate, zeta_star_gaussian
from tracerdiff.solvers.santos_dufty import CHECK_GRIDS, lne_range, mu_c_root

from . import refuse_installed_target

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "generated" / "_phase_table.py"

ALPHA_LO, ALPHA_HI = 0.05, 0.99
LNE_HI0, LNE_HI1 = math.log(12.0), math.log(60.0)     # ln E_hi at ALPHA_LO, ALPHA_HI
DEG_ALPHA, DEG_LNE, DEG_GAS = 20, 9, 14
OFF_NODE = 24
SEED = 20261220


def nodes(deg, lo, hi):
    """Chebyshev points of the first kind mapped to (lo, hi)."""
    return lo + (hi - lo) * (chebyshev.nodes(deg) + 1) / 2


def gas_ratio(alpha):
    _, zeta = exact.background(alpha, 0.0)
    return zeta / zeta_star_gaussian(alpha)


def node_value(args):
    """(ln((μ_c+1)/E) on the finer grid, its two-grid difference) at one (α, ln E)."""
    alpha, lne = args
    E = math.exp(lne)
    gas, _ = exact.background(alpha, 0.0)
    r = santos_dufty_coordinate(alpha, 1.0) / E        # E = (1 + α) C/r
    m = [mu_c_root(alpha, gas, r, g) for g in CHECK_GRIDS]
    return math.log((m[1] + 1) / E), abs(math.log((m[1] + 1) / (m[0] + 1)))


def gas_g(gcoef, alpha):
    return C.chebval(2 * (alpha - ALPHA_LO) / (ALPHA_HI - ALPHA_LO) - 1, gcoef)


def lne_of(alpha, t, gcoef):
    lo, hi = lne_range(alpha, gas_g(gcoef, alpha), ALPHA_LO, ALPHA_HI, LNE_HI0, LNE_HI1)
    return lo + (hi - lo) * (t + 1) / 2


def evaluate(coef, gcoef, alpha, lne):
    lo, hi = lne_range(alpha, gas_g(gcoef, alpha), ALPHA_LO, ALPHA_HI, LNE_HI0, LNE_HI1)
    ta = 2 * (alpha - ALPHA_LO) / (ALPHA_HI - ALPHA_LO) - 1
    te = 2 * (lne - lo) / (hi - lo) - 1
    return C.chebval2d(ta, te, coef)


def build(workers=2):
    t0 = time.time()
    a_nodes, t_nodes = nodes(DEG_ALPHA, ALPHA_LO, ALPHA_HI), nodes(DEG_LNE, -1.0, 1.0)
    g_nodes = nodes(DEG_GAS, ALPHA_LO, ALPHA_HI)
    rng = np.random.default_rng(SEED)
    off_a, off_t = rng.uniform(ALPHA_LO, ALPHA_HI, OFF_NODE), rng.uniform(-1, 1, OFF_NODE)
    with ProcessPoolExecutor(workers) as ex:
        g_vals = list(ex.map(gas_ratio, g_nodes))
        # the gas ratio at points between its nodes, for its own error
        g_off = list(ex.map(gas_ratio, off_a))
        Vg = C.chebvander(2 * (g_nodes - ALPHA_LO) / (ALPHA_HI - ALPHA_LO) - 1, DEG_GAS)
        gcoef = np.linalg.solve(Vg, np.array(g_vals))
        grid = [(a, lne_of(a, t, gcoef)) for a in a_nodes for t in t_nodes]
        off = [(a, lne_of(a, t, gcoef)) for a, t in zip(off_a, off_t)]
        vals = list(ex.map(node_value, grid + off, chunksize=2))
    T = np.array([v[0] for v in vals[:len(grid)]]).reshape(len(a_nodes), len(t_nodes))
    grid_err = np.array([v[1] for v in vals])
    if not np.all(np.isfinite(T)):
        bad = [grid[i] for i in np.nonzero(~np.isfinite(T.ravel()))[0]]
        raise SystemExit(f"phase_table: no root at the nodes {bad}")
    Va = C.chebvander(2 * (a_nodes - ALPHA_LO) / (ALPHA_HI - ALPHA_LO) - 1, DEG_ALPHA)
    Ve = C.chebvander(t_nodes, DEG_LNE)
    coef = np.linalg.solve(Va, np.linalg.solve(Ve, T.T).T)
    off_err = [abs(evaluate(coef, gcoef, a, e) - v[0]) for (a, e), v in zip(off, vals[len(grid):])]
    g_err = [abs(C.chebval(2 * (a - ALPHA_LO) / (ALPHA_HI - ALPHA_LO) - 1, gcoef) / g - 1)
             for (a, _), g in zip(off, g_off)]
    if not np.all(np.isfinite(grid_err)):
        raise SystemExit(f"phase_table: the coarser grid does not resolve {int(np.sum(~np.isfinite(grid_err)))} points")
    error = max(max(grid_err), max(off_err)) + max(g_err)
    # the two-grid difference per α node (max over E), for a band that is narrow where the grids agree
    row_err = grid_err[:len(grid)].reshape(T.shape).max(axis=1)
    print(f"  grid errors: {np.array2string(grid_err[:len(grid)].reshape(T.shape), precision=1)}", file=sys.stderr)
    print(f"  off-node errors: {np.array2string(np.array(off_err), precision=1)}", file=sys.stderr)
    return dict(coef=coef, a_nodes=a_nodes, row_err=row_err, node_err=grid_err[:len(grid)].reshape(T.shape), gcoef=gcoef, grid_err=float(max(grid_err)), off_err=float(max(off_err)),
                g_err=float(max(g_err)), error=float(error), lnr_min=float(T.min()), lnr_max=float(T.max()),
                wall=time.time() - t0, off=off, off_vals=[v[0] for v in vals[len(grid):]])


def render(t):
    rows = lambda m: "[\n" + "".join("    [" + ", ".join(repr(float(x)) for x in r) + "],\n" for r in m) + "]"
    return f'''# Generated by `python -m derive.phase_table` (derive/phase_table.py). Do not edit: change derive/ and rebuild.
"""The Santos–Dufty point μ_c of the exact HCS (α22 = α12), as a checked table.

μ_c + 1 = E exp(T(α12, ln E)), E = (1 + α12)(8/3)√π s/ζ*, s = χ12 (σ12/σ2)², ζ* of the
tail-resolved gas: MU_C[i][j] multiplies T_i(t_α) T_j(t_E), t the coordinates mapped to [−1, 1]
from α12 ∈ [ALPHA_LO, ALPHA_HI] and ln E ∈ `santos_dufty.lne_range` (ω → 0 up to E_hi(α)).  μ_c is the root of Φ1''(0) of the exact
HCS on the grid (n, m, q) = {CHECK_GRIDS[1]} (checked on {CHECK_GRIDS[0]}).
GAS_G: g(α22) = ζ*/((2/3)√(2π)(1 − α22²)) of the tail-resolved gas (Chebyshev on [ALPHA_LO, ALPHA_HI]).

Measured errors, in ln(μ_c + 1): two-grid difference at the nodes up to {t["grid_err"]:.2e} (GRID_ERROR per
α node, max over E), interpolation at {OFF_NODE} off-node points {t["off_err"]:.2e}; relative error of g
{t["g_err"]:.2e}.  ERROR = the larger of the first two plus the third (everywhere on the table).
T ranges over [{t["lnr_min"]:.6f}, {t["lnr_max"]:.6f}] (μ_c + 1 ≥ E exp(LNR_MIN)).  Built in {t["wall"]:.0f} s.
"""
ALPHA_LO, ALPHA_HI = {ALPHA_LO!r}, {ALPHA_HI!r}
LNE_HI0, LNE_HI1 = {LNE_HI0!r}, {LNE_HI1!r}
ERROR = {float(f"{t['error']:.3g}")!r}
# the error at α12: OFF_NODE_ERROR + G_ERROR + the larger two-grid difference of the α nodes around it
OFF_NODE_ERROR = {float(f"{t['off_err']:.3g}")!r}
G_ERROR = {float(f"{t['g_err']:.3g}")!r}
ALPHA_NODES = [{", ".join(repr(float(x)) for x in t["a_nodes"][::-1])}]
GRID_ERROR = [{", ".join(repr(float(f"{x:.3g}")) for x in t["row_err"][::-1])}]
LNR_MIN = {t["lnr_min"]!r}
GAS_G = [{", ".join(repr(float(x)) for x in t["gcoef"])}]
MU_C = {rows(t["coef"])}
'''


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--out", type=Path, default=OUT)
    a = p.parse_args(argv)
    refuse_installed_target(p.prog, a.out, OUT)
    t = build(a.workers)
    a.out.write_text(render(t), encoding="utf-8")
    print(f"wrote {a.out}: error {t['error']:.2e} (grid {t['grid_err']:.2e}, off-node {t['off_err']:.2e}, "
          f"gas {t['g_err']:.2e}), {t['wall']:.0f} s", file=sys.stderr)
    for (al, e), v in zip(t["off"], t["off_vals"]):
        print(f"  off-node alpha={al:.4f} E={math.exp(e):.4f}: lnR={v:.8f} table={evaluate(t['coef'], t['gcoef'], al, e):.8f}",
              file=sys.stderr)


if __name__ == "__main__":
    main()

"""`python -m derive.phase_table`: the table of the Santos–Dufty point μ_c (generated/_phase_table.py; with
--dim 2, of hard disks: generated/_phase_table_2d.py).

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

Hard disks (dim = 2, TABLES[2]): the same table with the disks' E = (1 + α) 2√π/r (r = ζ*/(χ12 σ12/σ2),
`maxwellian.santos_dufty_coordinate`), g over the disks' Gaussian (√(2π)/2)(1 − α22²), on the α and
ln E range where both grids resolve the root (ALPHA_LO_2D …: at α = 0.05 the coarser grid fails
beyond E ≈ 40, the finer beyond E ≈ 70; at α = 0.99 both fail at E = 160 while ω → 0 already gives
E = 142).  The
build stops where the tail-resolved disk gas has no solution at an α of the table
(`gas_fixed_point.gas_exact` not OK below exact.ALPHA22_SONINE_2D; above it the Sonine gas is the
exact solver's background by design, and the table's).
"""
import argparse
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.polynomial import chebyshev as C

from tracerdiff.numerics import chebyshev
from tracerdiff.solvers import exact
from tracerdiff.solvers.gas_fixed_point import gas_exact
from tracerdiff.solvers.maxwellian import santos_dufty_coordinate, zeta_star_gaussian
from tracerdiff.solvers.santos_dufty import CHECK_GRIDS, lne_range, mu_c_root
from tracerdiff.status import OK

from . import refuse_installed_target

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "generated" / "_phase_table.py"
OUT_2D = ROOT / "generated" / "_phase_table_2d.py"

ALPHA_LO, ALPHA_HI = 0.05, 0.99
LNE_HI0, LNE_HI1 = math.log(12.0), math.log(60.0)     # ln E_hi at ALPHA_LO, ALPHA_HI
DEG_ALPHA, DEG_LNE, DEG_GAS = 20, 9, 14
OFF_NODE = 24
SEED = 20261220
# disks: the range where both CHECK_GRIDS resolve the root (the coarser fails beyond E = 40, 50, 60,
# 70, 70, 80, 80 at α = 0.05, 0.2, 0.4, 0.6, 0.8, 0.9, 0.97); ω → 0 gives E = 47 at α = 0.97, 142 at 0.99
ALPHA_LO_2D, ALPHA_HI_2D = 0.05, 0.97
LNE_HI0_2D, LNE_HI1_2D = math.log(30.0), math.log(70.0)
DEG_ALPHA_2D, DEG_LNE_2D, DEG_GAS_2D = 20, 9, 14


@dataclass(frozen=True)
class Spec:
    """One table: its dimension, α range, heavy edge ln E_hi(α) (linear from lne_hi0 at alpha_lo to
    lne_hi1 at alpha_hi), Chebyshev degrees, off-node sample and output file."""
    dim: int
    alpha_lo: float
    alpha_hi: float
    lne_hi0: float
    lne_hi1: float
    deg_alpha: int
    deg_lne: int
    deg_gas: int
    off_node: int
    seed: int
    out: Path


TABLES = {3: Spec(3, ALPHA_LO, ALPHA_HI, LNE_HI0, LNE_HI1, DEG_ALPHA, DEG_LNE, DEG_GAS, OFF_NODE, SEED, OUT),
          2: Spec(2, ALPHA_LO_2D, ALPHA_HI_2D, LNE_HI0_2D, LNE_HI1_2D, DEG_ALPHA_2D, DEG_LNE_2D, DEG_GAS_2D, OFF_NODE,
                  SEED, OUT_2D)}


def nodes(deg, lo, hi):
    """Chebyshev points of the first kind mapped to (lo, hi)."""
    return lo + (hi - lo) * (chebyshev.nodes(deg) + 1) / 2


def gas_ratio(alpha, dim=3):
    """g(α) = ζ*/ζ*_Gaussian of the tail-resolved gas; disks: NaN where that gas has no solution
    (exact.background would put the order-5 Sonine gas there: not the exact solver's background)."""
    if dim == 2 and alpha < exact.ALPHA22_SONINE_2D and gas_exact(alpha, 2)[-1] != OK:
        return math.nan
    _, zeta = exact.background(alpha, 0.0, dim=dim)
    return zeta / zeta_star_gaussian(alpha, dim=dim)


def node_value(args):
    """(ln((μ_c+1)/E) on the finer grid, its two-grid difference) at one (α, ln E[, dim])."""
    alpha, lne, *rest = args
    dim = rest[0] if rest else 3
    E = math.exp(lne)
    gas, _ = exact.background(alpha, 0.0, dim=dim)
    r = santos_dufty_coordinate(alpha, 1.0, dim) / E        # E = (1 + α) C/r
    m = [mu_c_root(alpha, gas, r, g, dim=dim) for g in CHECK_GRIDS]
    return math.log((m[1] + 1) / E), abs(math.log((m[1] + 1) / (m[0] + 1)))


def _t_alpha(alpha, spec):
    return 2 * (alpha - spec.alpha_lo) / (spec.alpha_hi - spec.alpha_lo) - 1


def gas_g(gcoef, alpha, spec=TABLES[3]):
    return C.chebval(_t_alpha(alpha, spec), gcoef)


def _range(alpha, gcoef, spec):
    return lne_range(alpha, gas_g(gcoef, alpha, spec), spec.alpha_lo, spec.alpha_hi, spec.lne_hi0, spec.lne_hi1,
                     spec.dim)


def lne_of(alpha, t, gcoef, spec=TABLES[3]):
    lo, hi = _range(alpha, gcoef, spec)
    return lo + (hi - lo) * (t + 1) / 2


def evaluate(coef, gcoef, alpha, lne, spec=TABLES[3]):
    lo, hi = _range(alpha, gcoef, spec)
    te = 2 * (lne - lo) / (hi - lo) - 1
    return C.chebval2d(_t_alpha(alpha, spec), te, coef)


def build(workers=2, spec=TABLES[3]):
    t0 = time.time()
    a_nodes, t_nodes = nodes(spec.deg_alpha, spec.alpha_lo, spec.alpha_hi), nodes(spec.deg_lne, -1.0, 1.0)
    g_nodes = nodes(spec.deg_gas, spec.alpha_lo, spec.alpha_hi)
    rng = np.random.default_rng(spec.seed)
    off_a, off_t = rng.uniform(spec.alpha_lo, spec.alpha_hi, spec.off_node), rng.uniform(-1, 1, spec.off_node)
    dim = spec.dim
    with ProcessPoolExecutor(workers) as ex:
        g_vals = list(ex.map(gas_ratio, g_nodes, [dim] * g_nodes.size))
        # the gas ratio at points between its nodes, for its own error
        g_off = list(ex.map(gas_ratio, off_a, [dim] * off_a.size))
        # every α the table is built at has the tail-resolved gas (disks: gas_ratio NaN where not)
        g_at = list(ex.map(gas_ratio, a_nodes, [dim] * a_nodes.size)) if dim != 3 else []
        unresolved = [float(a) for a, g in zip(np.concatenate([g_nodes, off_a, a_nodes]), g_vals + g_off + g_at)
                      if not math.isfinite(g)]
        if unresolved:
            raise SystemExit(f"phase_table: no tail-resolved gas at alpha = {unresolved}")
        Vg = C.chebvander(_t_alpha(g_nodes, spec), spec.deg_gas)
        gcoef = np.linalg.solve(Vg, np.array(g_vals))
        grid = [(a, lne_of(a, t, gcoef, spec)) for a in a_nodes for t in t_nodes]
        off = [(a, lne_of(a, t, gcoef, spec)) for a, t in zip(off_a, off_t)]
        tag = (lambda p: p) if dim == 3 else (lambda p: (*p, dim))
        vals = list(ex.map(node_value, [tag(p) for p in grid + off], chunksize=2))
    T = np.array([v[0] for v in vals[:len(grid)]]).reshape(len(a_nodes), len(t_nodes))
    grid_err = np.array([v[1] for v in vals])
    if not np.all(np.isfinite(T)):
        bad = [grid[i] for i in np.nonzero(~np.isfinite(T.ravel()))[0]]
        raise SystemExit(f"phase_table: no root at the nodes {bad}")
    Va = C.chebvander(_t_alpha(a_nodes, spec), spec.deg_alpha)
    Ve = C.chebvander(t_nodes, spec.deg_lne)
    coef = np.linalg.solve(Va, np.linalg.solve(Ve, T.T).T)
    off_err = [abs(evaluate(coef, gcoef, a, e, spec) - v[0]) for (a, e), v in zip(off, vals[len(grid):])]
    g_err = [abs(gas_g(gcoef, a, spec) / g - 1) for (a, _), g in zip(off, g_off)]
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


# the text of the generated file that differs between spheres and disks
_TEXT = {
    3: dict(title="(α22 = α12), as a checked table.", C="(8/3)√π", s="χ12 (σ12/σ2)²", gauss="(2/3)√(2π)", extra=""),
    2: dict(title="of hard disks (α22 = α12), as a checked table.", C=" · 2√π", s="χ12 σ12/σ2", gauss="(√(2π)/2)",
            extra="""
Disks (`python -m derive.phase_table --dim 2`): the exact 2-D HCS (grid.py, dim = 2) on the tail-resolved
disk gas, which converged at every α of the table (nodes, off-node points, g's nodes); from
α22 = 0.92 (exact.ALPHA22_SONINE_2D) the order-5 Sonine gas, the exact solver's background there
by design (within 2e-6 of the tail-resolved one in ζ*: a step that the off-node error includes).
"""),
}


def render(t, spec=TABLES[3]):
    rows = lambda m: "[\n" + "".join("    [" + ", ".join(repr(float(x)) for x in r) + "],\n" for r in m) + "]"
    x = _TEXT[spec.dim]
    return f'''# Generated by `python -m derive.phase_table` (derive/phase_table.py). Do not edit: change derive/ and rebuild.
"""The Santos–Dufty point μ_c of the exact HCS {x["title"]}

μ_c + 1 = E exp(T(α12, ln E)), E = (1 + α12){x["C"]} s/ζ*, s = {x["s"]}, ζ* of the
tail-resolved gas: MU_C[i][j] multiplies T_i(t_α) T_j(t_E), t the coordinates mapped to [−1, 1]
from α12 ∈ [ALPHA_LO, ALPHA_HI] and ln E ∈ `santos_dufty.lne_range` (ω → 0 up to E_hi(α)).  μ_c is the root of Φ1''(0) of the exact
HCS on the grid (n, m, q) = {CHECK_GRIDS[1]} (checked on {CHECK_GRIDS[0]}).
GAS_G: g(α22) = ζ*/({x["gauss"]}(1 − α22²)) of the tail-resolved gas (Chebyshev on [ALPHA_LO, ALPHA_HI]).
{x["extra"]}
Measured errors, in ln(μ_c + 1): two-grid difference at the nodes up to {t["grid_err"]:.2e} (GRID_ERROR per
α node, max over E), interpolation at {spec.off_node} off-node points {t["off_err"]:.2e}; relative error of g
{t["g_err"]:.2e}.  ERROR = the larger of the first two plus the third (everywhere on the table).
T ranges over [{t["lnr_min"]:.6f}, {t["lnr_max"]:.6f}] (μ_c + 1 ≥ E exp(LNR_MIN)).  Built in {t["wall"]:.0f} s.
"""
ALPHA_LO, ALPHA_HI = {spec.alpha_lo!r}, {spec.alpha_hi!r}
LNE_HI0, LNE_HI1 = {spec.lne_hi0!r}, {spec.lne_hi1!r}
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
    p.add_argument("--dim", type=int, choices=sorted(TABLES), default=3, help="3: spheres, 2: hard disks")
    p.add_argument("--out", type=Path, default=None, help="default: the dimension's file in generated/")
    a = p.parse_args(argv)
    spec = TABLES[a.dim]
    out = a.out or spec.out
    refuse_installed_target(p.prog, out, spec.out)
    t = build(a.workers, spec)
    out.write_text(render(t, spec), encoding="utf-8")
    print(f"wrote {out}: error {t['error']:.2e} (grid {t['grid_err']:.2e}, off-node {t['off_err']:.2e}, "
          f"gas {t['g_err']:.2e}), {t['wall']:.0f} s", file=sys.stderr)
    for (al, e), v in zip(t["off"], t["off_vals"]):
        print(f"  off-node alpha={al:.4f} E={math.exp(e):.4f}: lnR={v:.8f} table={evaluate(t['coef'], t['gcoef'], al, e, spec):.8f}",
              file=sys.stderr)


if __name__ == "__main__":
    main()

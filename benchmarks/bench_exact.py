"""The tail-resolving solver (tracerdiff/exact.py): grid refinement, cost against grid size,
comparison with D[N] and DSMC, and the Santos–Dufty point μ_c(α, ω) against its Maxwellian
estimate.  Prints figures; `python benchmarks/bench_exact.py [--quick]` from the repo root.
"""
import argparse
import glob
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import tracerdiff as td                                    # noqa: E402
from tracerdiff.solvers import exact as E                  # noqa: E402
from tracerdiff.solvers import phase                       # noqa: E402
from tracerdiff.solvers.grid import diffusion_point        # noqa: E402
from tracerdiff.solvers.maxwellian import mu_c_estimate    # noqa: E402
from tracerdiff.solvers.santos_dufty import CHECK_GRIDS, mu_c_root   # noqa: E402
from tracerdiff.validate import collision_scale            # noqa: E402
from tracerdiff.validate import collision_scale            # noqa: E402

POINTS = [  # (alpha, mu, omega): light, equal, heavy, strong dissipation, both sides of mu_c
    (1.0, 1.0, 1.0), (0.9, 1.0, 1.0), (0.5, 1.0, 1.0), (0.3, 1.0, 1.0),
    (0.9, 0.125, 0.5), (0.5, 0.125, 0.5), (0.5, 0.01, 1.0),
    (0.9, 4.0, 1.0), (0.7, 8.0, 1.0), (0.7, 15.0, 1.0), (0.9, 25.0, 1.0), (0.9, 40.0, 1.0),
]
GRIDS = [dict(n=24, m=16, q=8), dict(n=32, m=20, q=10), dict(n=40, m=24, q=None),
         dict(n=56, m=32, q=24), dict(n=80, m=48, q=32)]


def _point(args, grid):
    """One exact D point (α22 = α, φ = 0) on the tail-resolved gas, on the given grid."""
    al, mu, om = args
    coef, zeta = E.background(al, 0.0)
    return diffusion_point(al, mu, float(collision_scale(om)), coef, zeta, grid)


def per_point(args, grid, repeat=3, clock=time.perf_counter):
    best = np.inf
    for _ in range(repeat):
        t = clock()
        r = _point(args, dict(grid, refine=0))
        best = min(best, clock() - t)
    return r, best


def refinement_table(points):
    print("Grid refinement (relative change against the finest grid, n=80 m=48 q=32):")
    print(f"{'alpha':>5} {'mu':>6} {'omega':>5} | " + " | ".join(
        f"n={g['n']:>2} dgamma   dD    " for g in GRIDS[:-1]) + "| gamma (finest)   D* (finest)    tau_v")
    for p in points:
        ref, _ = per_point(p, GRIDS[-1], repeat=1)
        row = []
        for g in GRIDS[:-1]:
            r, _ = per_point(p, g, repeat=1)
            if r.status in (td.OK, td.SLOW_RELAXATION):
                row.append(f"{abs(r.gamma / ref.gamma - 1):8.1e} {abs(r.dstar / ref.dstar - 1):8.1e}")
            else:
                row.append(f"{'status ' + str(r.status):>17s}")
        print(f"{p[0]:5.2f} {p[1]:6.3f} {p[2]:5.2f} | " + " | ".join(row)
              + f" | {ref.gamma:.9g}  {ref.dstar:.9g}  {ref.tau_v:.4g}")


def default_grid_table(points):
    print("\nDefault grid (order='exact': n=40, m=24, q=12|24, the ordered phase n=56, refinement on "
          "EXACT_UNRESOLVED) against the finest grid, and cost (best of 3, one core, shared machine):")
    worst_g = worst_d = 0.0
    for p in points:
        ref, _ = per_point(p, GRIDS[-1], repeat=1)
        best = np.inf
        for _ in range(3):
            t = time.perf_counter()
            r = _point(p, {})
            best = min(best, time.perf_counter() - t)
        eg, ed = abs(r.gamma / ref.gamma - 1), abs(r.dstar / ref.dstar - 1)
        worst_g, worst_d = max(worst_g, eg), max(worst_d, ed)
        print(f"  alpha={p[0]:.2f} mu={p[1]:6.3f} omega={p[2]:.2f}: dgamma {eg:.1e}  dD {ed:.1e}  "
              f"n={r.hcs.ops['n']}  {best * 1e3:6.1f} ms  status {r.status}")
    print(f"  worst: dgamma {worst_g:.1e}, dD {worst_d:.1e}")


def cost_table():
    print("\nCost per point (gamma, D and tau_v together) against grid size, alpha=0.9 mu=1 omega=1 "
          "and alpha=0.7 mu=8 omega=1, best of 3, wall | CPU time (the CPU time is the cost on one core "
          "with OMP_NUM_THREADS=1, and the steadier figure on a shared machine):")
    for g in GRIDS:
        cells = []
        for p in ((0.9, 1.0, 1.0), (0.7, 8.0, 1.0)):
            _, t = per_point(p, g)
            _, c = per_point(p, g, clock=time.process_time)
            cells.append(f"{t * 1e3:7.1f} | {c * 1e3:5.1f} ms")
        q = g["q"] if g["q"] is not None else "12|24"
        print(f"  n={g['n']:>2} m={g['m']:>2} q={q!s:>5}: " + "  ".join(cells))


def sonine_table():
    print("\nExact against the Sonine series D[N] (default gas of (2.15), zeta* of (3.21)):")
    print(f"{'alpha':>5} {'mu':>6} {'omega':>5} {'D exact':>12} {'D[1]':>10} {'D[2]':>10} {'D[10]':>10} "
          f"{'D[10]/exact-1':>14} {'gamma exact':>12} {'gamma 1st':>10}")
    for p in [(1.0, 1.0, 1.0), (1.0, 0.125, 0.5), (1.0, 8.0, 2.0), (0.95, 1.0, 1.0), (0.9, 1.0, 1.0),
              (0.9, 0.125, 0.5), (0.7, 1.0, 1.0), (0.5, 1.0, 1.0), (0.5, 0.125, 0.5), (0.7, 8.0, 1.0),
              (0.7, 10.0, 1.0), (0.7, 15.0, 1.0), (0.9, 25.0, 1.0), (0.9, 35.0, 1.0)]:
        r = td.diffusion(*p, order="exact", full_output=True)
        d = [td.diffusion(*p, order=k) for k in (1, 2, 10)]
        g1 = td.temperature_ratio(*p, check_ordered=False)      # the truncated number, beyond mu_c too
        print(f"{p[0]:5.2f} {p[1]:6.3f} {p[2]:5.2f} {r.value:12.8f} {d[0]:10.6f} {d[1]:10.6f} {d[2]:10.6f} "
              f"{d[2] / r.value - 1:14.2e} {r.gamma:12.7f} {g1:10.6f}")
    print(f"  elastic self-diffusion D/D0[1] = {td.diffusion(1, 1, 1, order='exact') / td.D0_1(1, 1):.7f} "
          f"(Chapman-Cowling 1.018954)")
    for mu in (1e-2, 1e-3):
        print(f"  Lorentz limit mu={mu:g}: D/D[1] = {td.diffusion(1, mu, 1, order='exact') / td.diffusion(1, mu, 1, order=1):.6f}"
              f" (32/(9 pi) = {32 / (9 * math.pi):.6f})")


def dsmc_table():
    files = sorted(glob.glob(str(Path(__file__).resolve().parents[1] / "docs/data/validation/*.json")))
    files += sorted(glob.glob(str(Path(__file__).resolve().parent.parent / "docs/data/validation/*.json")))
    if not files:
        print("\n(no DSMC validation data found)")
        return
    print("\nExact against DSMC (docs/data/validation of the DSMC branch; gas a2, a3 and zeta* as "
          "measured by DSMC, so the comparison tests the Lorentz solve):")
    seen = set()
    for f in files:
        d = json.load(open(f))
        if d["name"] in seen:
            continue
        seen.add(d["name"])
        p = (d["alpha"], d["mu"], d["omega"])
        r = E.diffusion(*p, full_output=True, gas=(d["a2_gas"], d["a3_gas"]), zeta=d["zeta_star"])
        g, ge = d["gamma"], d["gamma_err"]
        D, De = d["D_star_slope"], d["D_star_slope_err"]
        tol_g = max(2 * ge, 0.0015 * g)
        tol_d = max(2 * De, 0.0015 * D)
        print(f"  {d['name']:28s} ({d['replicas_done']} reps) gamma {r['gamma']:.5f} vs {g:.5f}±{ge:.5f} "
              f"[{'ok' if abs(r['gamma'] - g) <= tol_g else 'OFF'}]   D* {r['dstar']:.5f} vs {D:.5f}±{De:.5f} "
              f"(slope) [{'ok' if abs(r['dstar'] - D) <= tol_d else 'OFF'}]  ({(r['dstar'] / D - 1) * 100:+.2f} %)"
              f"  tau_v {r['tau_v']:.4g}")
        lag = d.get("D_star_slope_lag_tau")
        if lag and lag < 10 * r["tau_v"]:
            # the DSMC slope is (1/3)<c(0)·Δℓ(0, L)>, the Green–Kubo integral cut at the lag L:
            # for a velocity correlation decaying at the slowest l = 1 rate, D (1 − e^{−L/τ_v})
            cut = r["dstar"] * (1 - math.exp(-lag / r["tau_v"]))
            print(f"  {'':28s} lag L = {lag:g} < 10 tau_v: exact D (1 - exp(-L/tau_v)) = {cut:.5f} "
                  f"({(cut / D - 1) * 100:+.2f} % against the DSMC slope)")


MU_C_ALPHAS = (0.5, 0.6, 0.7, 0.8, 0.9, 0.95)
MU_C_OMEGAS = (0.5, 1.0, 2.0)
RESULTS = Path(__file__).resolve().parent / "results"


def mu_c(alpha, omega, grid=dict(n=56, m=32, q=24), gas=None):
    """μ where Φ1''(0) changes sign (bisection in log μ on a bracket around the estimate), on the
    default gas HCS (gas=None: Sonine order HCS_MAX) or the given gas = (a2[, a3])."""
    est = float(mu_c_estimate(alpha, alpha, omega))
    curv = lambda m: E.solve_hcs(alpha, m, omega, gas=gas, **grid).curvature0()
    lo, hi = 0.5 * est, 1.5 * est
    while curv(lo) > 0:
        lo /= 1.5
    while curv(hi) < 0:
        hi *= 1.5
        if hi > 50 * est:
            return est, np.nan
    while hi / lo - 1 > 1e-5:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if curv(mid) < 0 else (lo, mid)
    return est, math.sqrt(lo * hi)


def mu_c_root_at(alpha, omega, dim=3):
    """μ_c by santos_dufty's root search on its finer grid, the exact solver's background (the
    tail-resolved gas), α12 = α22 = α, φ = 0: off the table's nodes, a check of its curves."""
    gas, zeta = E.background(alpha, 0.0, dim=dim)
    return mu_c_root(alpha, gas, zeta / float(collision_scale(omega, 0.0, dim)), dim=dim)


def mu_c_table(alphas=MU_C_ALPHAS, omegas=MU_C_OMEGAS, out=RESULTS):
    """μ_c(α, ω) of spheres and disks from the tables (generated/_phase_table.py, _phase_table_2d.py)
    beside the Maxwellian estimate, with the root search itself at the points (α, ω) (and, spheres,
    the first-Sonine gas: a2 = c2/2 of (2.15), ζ* of (3.21), by bisection); writes results/mu_c.csv
    and results/mu_c.png."""
    print("\nSantos–Dufty point mu_c (maximum of Phi1 leaves c = 0) against the Maxwellian estimate "
          "mu_c + 1 = 4 s (1+alpha)/(sqrt2 (1-alpha^2)), s = chi12 (sigma12/sigma2)^(d-1) (validate.collision_scale), "
          "alpha12 = alpha22; the root search on the tail-resolved gas, the table, and (spheres) the "
          "first-Sonine gas (2.15):")
    rows = []
    t0 = time.perf_counter()
    for dim in (3, 2):
        for om in omegas:
            for al in alphas:
                est = float(mu_c_estimate(al, al, om, 0.0, dim))
                mc = mu_c_root_at(al, om, dim)
                e = phase.table_coordinates(np.array([al]), np.array([al]), np.array([om]), np.array([0.0]), dim)
                tab = (float(phase.mu_c_table(np.array([al]), e, dim)[0])
                       if phase.in_table(np.array([al]), np.array([al]), e, dim)[0] else math.nan)
                mc1 = mu_c(al, om, gas=(float(td.c2(al)) / 2,))[1] if dim == 3 else math.nan
                rows.append(dict(dim=dim, omega=om, alpha=al, estimate=est, mu_c=mc, mu_c_table=tab, ratio=mc / est,
                                 mu_c_first_sonine_gas=mc1))
                print(f"  d={dim} omega={om:<4} alpha={al:<4}: estimate {est:8.3f}   exact {mc:9.4f}   table {tab:9.4f} "
                      f"(ln diff {math.log((tab + 1) / (mc + 1)):+.1e})   ratio {mc / est:.3f}   "
                      f"(first-Sonine gas: {mc1:9.4f})", flush=True)
    wall = time.perf_counter() - t0
    print(f"  ({wall:.0f} s)")
    out.mkdir(parents=True, exist_ok=True)
    cols = ("dim", "omega", "alpha", "estimate", "mu_c", "mu_c_table", "ratio", "mu_c_first_sonine_gas")
    with open(out / "mu_c.csv", "w") as fh:
        fh.write(f"# bench_exact.mu_c_table: mu_c = santos_dufty.mu_c_root (the root of Phi1''(0) in ln mu on the grid "
                 f"{CHECK_GRIDS[1]}, the tail-resolved gas); mu_c_table = phase.mu_c_table (generated/_phase_table*.py); "
                 f"mu_c_first_sonine_gas: bisection on n=56 m=32 q=24 (spheres); {wall:.0f} s\n")
        fh.write(",".join(cols) + "\n")
        for r in rows:
            fh.write(",".join(f"{r[k]:.6g}" for k in cols) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.3))
    for dim, mk, ls in ((3, "o", "-"), (2, "s", ":")):
        t = phase.table_2d if dim == 2 else phase.table
        fine = np.linspace(max(min(alphas), t.ALPHA_LO), min(max(alphas), t.ALPHA_HI), 200)
        name = "spheres" if dim == 3 else "disks"
        for om, c in zip(omegas, ("C0", "C1", "C2")):
            rr = [r for r in rows if r["omega"] == om and r["dim"] == dim]
            o = np.full(fine.size, om)
            est = mu_c_estimate(fine, fine, o, 0.0, dim)
            e = phase.table_coordinates(fine, fine, o, np.zeros(fine.size), dim)
            ok = phase.in_table(fine, fine, e, dim)
            tab = np.full(fine.size, np.nan)
            tab[ok] = phase.mu_c_table(fine[ok], e[ok], dim)
            axes[0].plot(fine, est, "--" if dim == 3 else "-.", color=c, lw=0.8)
            axes[0].plot(fine, tab, ls, color=c, lw=1.4, label=f"{name}, ω = {om:g}: table (— — estimate)")
            axes[0].plot([r["alpha"] for r in rr], [r["mu_c"] for r in rr], mk, color=c, ms=4, mfc="none")
            if dim == 3:
                axes[0].plot([r["alpha"] for r in rr], [r["mu_c_first_sonine_gas"] for r in rr], "x", color=c, ms=5)
            axes[1].plot(fine, tab / est, ls, color=c, lw=1.4, label=f"{name}, ω = {om:g}")
            axes[1].plot([r["alpha"] for r in rr], [r["ratio"] for r in rr], mk, color=c, ms=4, mfc="none")
    axes[0].set(yscale="log", xlabel="α = α12 = α22", ylabel="μ_c",
                title="Santos–Dufty point: lines the tables, markers the root search")
    axes[1].axhline(1, color="0.5", lw=0.8)
    axes[1].set(xlabel="α = α12 = α22", ylabel="μ_c / estimate", title="located μ_c over the Maxwellian estimate")
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(out / "mu_c.png", dpi=120)
    plt.close(fig)
    print(f"  wrote {out / 'mu_c.csv'}, {out / 'mu_c.png'}")
    return rows


def auto_table(n_mu=11, n_al=10):
    """order="auto" on a small (μ, α) map (ω = 1): which model it picks, how often it answers, and
    how often its error estimate is honest (actual error against the exact solver ≤ .error).
    The full measurement on the stability maps: benchmarks/bench_sonine.py --stability."""
    mus = np.logspace(-3, 2, n_mu)
    als = np.linspace(0.05, 1.0, n_al)
    M, A = np.meshgrid(mus, als)
    ref = td.diffusion(A, M, 1.0, order="exact", full_output=True, rtol=1e-7)
    have = np.isfinite(ref.value)
    print(f"\nauto on the map mu = logspace(-3, 2, {n_mu}) x alpha = linspace(0.05, 1, {n_al}), omega = 1 "
          f"({M.size} points; exact reference, grid error <= 1e-7, at {have.sum()}; elsewhere exact "
          f"status {sorted(set(int(v) for v in np.ravel(ref.status[~have])))})")
    for rtol in (1e-1, 1e-2, 1e-3, 1e-4, 1e-6):
        t = time.perf_counter()
        r = td.diffusion(A, M, 1.0, order="auto", rtol=rtol, full_output=True)
        dt = (time.perf_counter() - t) / M.size
        fin = np.isfinite(r.value)
        act = np.abs(r.value / ref.value - 1)
        both = fin & have
        honest = (act[both] <= np.maximum(r.error[both], 2e-7)).mean() if both.any() else np.nan
        counts = {m: int((r.method == m).sum()) for m in ("D[1]", "D[2]", "D[N]", "exact")}
        worst = np.max(act[both] / np.maximum(r.error[both], 1e-300)) if both.any() else np.nan
        print(f"  rtol={rtol:g}: answers {fin.mean() * 100:5.1f} %, honest {honest * 100:5.1f} % "
              f"(worst actual/estimate {worst:.2f}), max actual error {np.nanmax(act[both]):.1e}; "
              f"models {counts}; {dt * 1e3:.1f} ms/point")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("parts", nargs="*", help="refinement, default-grid, cost, sonine, dsmc, mu-c, auto (default all)")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    parts = set(args.parts) or {"refinement", "default-grid", "cost", "sonine", "dsmc", "mu-c", "auto"}
    pts = POINTS[::3] if args.quick else POINTS
    if "refinement" in parts:
        refinement_table(pts)
    if "default-grid" in parts:
        default_grid_table(pts)
    if "cost" in parts:
        cost_table()
    if "sonine" in parts:
        sonine_table()
    if "dsmc" in parts:
        dsmc_table()
    if "mu-c" in parts:
        mu_c_table(*(((0.5, 0.9), (1.0,)) if args.quick else ()))
    if "auto" in parts:
        auto_table(*((6, 5) if args.quick else (11, 10)))


if __name__ == "__main__":
    main()

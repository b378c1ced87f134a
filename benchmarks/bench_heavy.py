"""Heavy intruders: the exact solver against its Fokker–Planck limit, the elastic check, DSMC and
coverage up to μ = 10⁴.

Prints (1) the overlap table: the exact grid solver (its standard grids, then the grids the
heavy-intruder method places) against the heavy-intruder method (solvers/brownian.py: the
Fokker–Planck order, error O(1/μ), and with the next Kramers–Moyal order, error O(1/μ²)) for
μ = 30 … 3000;
(2) the elastic heavy tracer against the Sonine D[10]; (3) the committed DSMC heavy and
transition points (docs/data/validation/ of the campaign branch, when present); (4) coverage:
the status of every point of a (μ, α) map (ω = 1, 10) up to μ = 10⁴; (5) with `--random N`
instead: coverage over N random points; (1b), (2b): the same overlap and elastic check for hard
disks (dim = 2, the same orders, grid.KM_ERROR_2D; `--2d`: these alone); (6) `--unresolved2d`
alone: the EXACT_UNRESOLVED points of the 2-D sample results/auto2d_sample_210.csv, again.
Run: `nice python benchmarks/bench_heavy.py [--quick] [--2d]` (results/bench_heavy.txt).
"""
import json
import pathlib
import sys
import time

import numpy as np

import tracerdiff
from tracerdiff.solvers import brownian, exact
from tracerdiff.solvers.grid import FP_ERROR_2D, KM_ERROR, KM_ERROR_2D, heavy_alone
from tracerdiff.status import REASONS
from tracerdiff.validate import collision_scale, points

QUICK = "--quick" in sys.argv
RTOL_COVERAGE = 1e-2       # coverage: a value with a two-grid (or Fokker–Planck) error up to 1 %
CAMPAIGN = pathlib.Path("/work/wt/campaign/docs/data/validation")


def fp_point(al, mu, om, dim=3, gas=None):
    coef, z = exact.background(al, 0.0, gas=gas, dim=dim)
    return brownian.solve(al, mu, float(collision_scale(om, 0.0, dim)), coef, z, dim=dim)


def grid_point(al, mu, om, rtol=1e-6, dim=3, gas=None):
    """The exact grid solver (standard grids, then the heavy grids) at rtol, and whether the value
    is the grid's (not the heavy-intruder method's own, which the solver returns where no two
    grids agree)."""
    r = exact.diffusion_points(points(al, mu, om, None, 0.0, dim), rtol=rtol, gas=gas)
    ops = r["distribution"][0].ops or {}
    return float(r["gamma"][0]), float(r["dstar"][0]), float(r["error"][0]), int(r["status"][0]), \
        not ops.get("kramers_moyal", False)


def overlap():
    print("(1) overlap: exact grid solver vs the heavy-intruder method (FP: Fokker-Planck order; KM: with the")
    print("    next Kramers-Moyal order, D* linear; res: D* resummed, the method's answer; est: its stated")
    print("    error, grid.heavy_alone); relative differences times mu (FP) and mu^2 (KM, res)")
    print(f"{'alpha':>5} {'mu':>6} {'omega':>5} | {'gamma grid':>14} {'D* grid':>14} {'err':>8} st | "
          f"{'gamma KM':>14} {'D* res':>14} | {'KM dg':>8} {'res dD':>8} {'est':>8} | {'mu*dg FP':>8} {'mu*dD FP':>8} "
          f"{'mu2*dg KM':>9} {'mu2*dD KM':>9} {'mu2*dD res':>10}  s")
    pts = [(0.9, mu, 1.0) for mu in (30, 50, 100, 300, 1000)] + \
          [(0.95, mu, 3.0) for mu in (30, 100, 300, 1000)] + \
          [(0.9, mu, mu ** (1 / 3)) for mu in (30, 125, 300, 1000, 3000)] + \
          [(0.5, mu, 5.0) for mu in (30, 100, 300, 1000)] + [(0.3, 100, 1.0), (0.3, 300, 10.0)]
    if QUICK:
        pts = pts[::3]
    worst = {}
    for al, mu, om in pts:
        t = time.perf_counter()
        g, d, err, st, is_grid = grid_point(al, mu, om)
        f = fp_point(al, mu, om)
        _, d_res, est = heavy_alone(f, mu)
        dt = time.perf_counter() - t
        dg, dd, dr = f.gamma / g - 1, f.dstar / d - 1, d_res / d - 1
        print(f"{al:5.2f} {mu:6.0f} {om:5.2f} | {g:14.8g} {d:14.8g} {err:8.1e} {st:2d} | "
              f"{f.gamma:14.8g} {d_res:14.8g} | {dg:8.1e} {dr:8.1e} {est:8.1e} | {mu * (f.gamma_fp / g - 1):8.3f} "
              f"{mu * (f.dstar_fp / d - 1):8.3f} {mu**2 * dg:9.3f} {mu**2 * dd:9.3f} {mu**2 * dr:10.3f} {dt:5.1f}"
              + ("" if is_grid else "  (grid unresolved: the method's value)")
              + ("" if not is_grid or max(abs(dg), abs(dr)) <= est + err else "  !"), flush=True)
        if is_grid and np.isfinite(dg):
            worst["g"] = max(worst.get("g", 0), abs(mu**2 * dg))
            worst["d"] = max(worst.get("d", 0), abs(mu**2 * dd))
            worst["r"] = max(worst.get("r", 0), abs(mu**2 * dr))
    print(f"max |mu^2 (KM/grid - 1)|: gamma {worst.get('g', np.nan):.2f}, D* linear {worst.get('d', np.nan):.2f}, "
          f"resummed {worst.get('r', np.nan):.2f} (grid.KM_ERROR = {KM_ERROR}); '!': off by more than est + err")


def overlap_2d():
    """Disks: the exact 2-D grid solver (its standard grids, then the heavy grids) against the
    heavy-intruder method (derive/brownian2d.py): Fokker–Planck order (FP, error O(1/μ)) and with
    the next Kramers–Moyal order (KM, error O(1/μ²); D* resummed, the linear form's μ² error
    beside it); the maxima against grid.KM_ERROR_2D.  Both on the order-5 Sonine gas of disks,
    given, so that the grids' `.error` is theirs (the tail-resolved disks' gas carries its
    fixed-point tolerance, 1e-6 in ζ*, into `.error`: no grid value to 1e-6 anywhere)."""
    print("\n(1b) overlap, disks (dim = 2): exact grid solver vs the heavy-intruder method (FP: Fokker-Planck")
    print("     order; KM: with the next Kramers-Moyal order, D* resummed; lin: its linear form); relative")
    print("     differences times mu (FP), mu^2 (KM); both on the disks' order-5 Sonine gas")
    print(f"{'alpha':>5} {'mu':>6} {'omega':>5} | {'gamma grid':>13} {'D* grid':>13} {'err':>8} st | "
          f"{'gamma KM':>13} {'D* KM':>13} | {'KM dg':>9} {'KM dD':>9} | {'mu*dg FP':>8} {'mu*dD FP':>8} "
          f"{'mu2*dg KM':>9} {'mu2*dD KM':>9} {'lin':>8} ph {'grid s':>6} {'KM ms':>6} | {'spread':>8} {'alone err':>9} "
          f"{'alone off':>9}")
    pts = [(al, mu, om) for al, om in ((0.9, 1.0), (0.7, 1.0), (0.5, 3.0), (0.9, 3.0), (0.95, 8.0), (0.3, 1.0))
           for mu in (30, 50, 100, 300)]
    if QUICK:
        pts = pts[::3]
    worst = {}
    for al, mu, om in pts:
        t = time.perf_counter()
        g, d, err, st, is_grid = grid_point(al, mu, om, dim=2, gas="sonine")
        dt = time.perf_counter() - t
        t = time.perf_counter()
        f = fp_point(al, mu, om, dim=2, gas="sonine")
        ft = time.perf_counter() - t
        dg, dd, dl = f.gamma / g - 1, f.dstar_resummed / d - 1, f.dstar / d - 1
        ok = is_grid and err <= 1e-6
        ag, ad, ae = heavy_alone(f, mu, 2)
        off = max(abs(ag / g - 1), abs(ad / d - 1))
        print(f"{al:5.2f} {mu:6.0f} {om:5.2f} | {g:13.8g} {d:13.8g} {err:8.1e} {st:2d} | "
              f"{f.gamma:13.8g} {f.dstar_resummed:13.8g} | {dg:9.2e} {dd:9.2e} | {mu * (f.gamma_fp / g - 1):8.3f} "
              f"{mu * (f.dstar_fp / d - 1):8.3f} {mu**2 * dg:9.3f} {mu**2 * dd:9.3f} {mu**2 * dl:8.3f} "
              f"{'o' if f.ordered else 'd':>2} {dt:6.1f} {ft * 1e3:6.1f} | {f.spread:8.1e} {ae:9.1e} {off:9.1e}"
              + ("" if not ok or off <= ae else " !") + ("" if ok else "  (no grid value to 1e-6)"), flush=True)
        if ok and f.spread > KM_ERROR_2D / mu**2:
            worst["n_spread"] = worst.get("n_spread", 0) + 1     # the next order not resolved: not counted
        elif ok and np.isfinite(dg) and np.isfinite(dd):
            worst["fg"] = max(worst.get("fg", 0), abs(mu * (f.gamma_fp / g - 1)))
            worst["fd"] = max(worst.get("fd", 0), abs(mu * (f.dstar_fp / d - 1)))
            worst["g"] = max(worst.get("g", 0), abs(mu**2 * dg))
            worst["d"] = max(worst.get("d", 0), abs(mu**2 * dd))
    print(f"max |mu (FP/grid - 1)|: gamma {worst.get('fg', np.nan):.2f}, D* {worst.get('fd', np.nan):.2f} "
          f"(grid.FP_ERROR_2D = {FP_ERROR_2D}); max |mu^2 (KM/grid - 1)|: gamma {worst.get('g', np.nan):.2f}, "
          f"D* {worst.get('d', np.nan):.2f} (grid.KM_ERROR_2D = {KM_ERROR_2D}; {worst.get('n_spread', 0)} points "
          f"with the next order's spread above KM_ERROR_2D/mu^2 not counted); '!': the heavy-intruder value "
          f"alone (grid.heavy_alone) off by more than its error")


def elastic_2d():
    print("\n(2b) elastic heavy disk (alpha = 1, omega = 1): FP and KM against the 2-D Sonine D[10]")
    for mu in (30, 100, 300, 1000, 3000):
        d10 = float(tracerdiff.diffusion(1.0, mu, 1.0, order=10, dim=2))
        f = fp_point(1.0, mu, 1.0, dim=2)
        print(f"mu {mu:6d}  D[10] {d10:.12f}  FP/D[10]-1 {f.dstar_fp / d10 - 1:9.1e} (x mu^2: "
              f"{mu**2 * (f.dstar_fp / d10 - 1):7.3f}; gamma-1 {f.gamma_fp - 1:8.1e})  KM/D[10]-1 "
              f"{f.dstar / d10 - 1:9.1e} (gamma-1 {f.gamma - 1:8.1e})", flush=True)


def elastic():
    print("\n(2) elastic heavy tracer (alpha = 1, omega = 1): exact and FP against the Sonine D[10]")
    for mu in (100, 300, 1000, 3000, 10000):
        d10 = float(tracerdiff.diffusion(1.0, mu, 1.0, order=10))
        r = exact.diffusion(1.0, mu, 1.0, full_output=True, rtol=1e-7)
        f = fp_point(1.0, mu, 1.0)
        print(f"mu {mu:6d}  D[10] {d10:.12f}  exact/D[10]-1 {float(r['dstar']) / d10 - 1:9.1e} "
              f"(gamma-1 {float(r['gamma']) - 1:9.1e}, err {float(r['error']):7.1e})  FP/D[10]-1 "
              f"{f.dstar_fp / d10 - 1:9.1e}  KM/D[10]-1 {f.dstar / d10 - 1:9.1e} (gamma-1 {f.gamma - 1:8.1e})",
              flush=True)


def dsmc():
    print("\n(3) DSMC (campaign branch, docs/data/validation): heavy and transition points")
    if not CAMPAIGN.exists():
        print("   no campaign checkout")
        return
    for p in sorted(CAMPAIGN.glob("*.json")):
        d = json.loads(p.read_text())
        if d.get("kind") not in ("heavy",) and not p.name.startswith("transition"):
            continue
        if not d.get("mu", 0) >= 8:
            continue
        r = exact.diffusion(d["alpha"], d["mu"], d["omega"], full_output=True, rtol=1e-5)
        D, De = d.get("D_star"), d.get("D_star_err")
        if D is None:
            D, De = d.get("D_star_gk"), d.get("D_star_gk_err")
        g = float(r["gamma"]); dd = float(r["dstar"])
        line = (f"{p.name:40s} gamma {d['gamma']:.5g}±{d['gamma_err']:.2g} exact {g:.6g} ({(g / d['gamma'] - 1) * 100:+.2f} %)")
        if D is not None:
            line += f"  D* {D:.5g}±{De:.2g} exact {dd:.6g} ({(dd / D - 1) * 100:+.2f} %, {(dd - D) / De:+.1f} sigma)"
        print(line, flush=True)


def coverage():
    print("\n(4) coverage: status per point, mu up to 1e4 (every point must answer or carry an explicit status)")
    mus = np.geomspace(30, 1e4, 4 if QUICK else 7)
    alphas = (0.3, 0.6, 0.9, 1.0) if QUICK else (0.3, 0.5, 0.7, 0.9, 0.95, 1.0)
    counts = {}
    t0 = time.perf_counter()
    for om in (1.0, 10.0):
        for al in alphas:
            row = []
            for mu in mus:
                r = exact.diffusion(al, mu, om, full_output=True, rtol=RTOL_COVERAGE)
                st = int(r["status"])
                finite = np.isfinite(r["dstar"]) and np.isfinite(r["gamma"]) and np.isfinite(r["error"])
                key = REASONS[st][:30] + (" (finite, with error)" if finite else "")
                counts[key] = counts.get(key, 0) + 1
                row.append(f"{st:2d}{'' if finite else '*'}")
            print(f"omega {om:4.1f} alpha {al:4.2f}: " + " ".join(row), flush=True)
    print("statuses:", counts)
    print(f"{sum(counts.values())} points, {time.perf_counter() - t0:.0f} s ('*': no finite value with error)")


def random_sample(n):
    print(f"\n(5) random sample: {n} points, alpha in [0.3, 1], mu in [30, 1e4], omega in [0.1, 20] (log-uniform), "
          f"rtol {RTOL_COVERAGE}")
    rng = np.random.default_rng(19)
    al = rng.uniform(0.3, 1.0, n)
    mu = np.exp(rng.uniform(np.log(30), np.log(1e4), n))
    om = np.exp(rng.uniform(np.log(0.1), np.log(20), n))
    counts, cost = {}, []
    for i in range(n):
        t = time.perf_counter()
        r = exact.diffusion(al[i], mu[i], om[i], full_output=True, rtol=RTOL_COVERAGE)
        cost.append(time.perf_counter() - t)
        st = int(r["status"])
        finite = bool(np.isfinite(r["dstar"]) and np.isfinite(r["gamma"]) and np.isfinite(r["error"]))
        key = REASONS[st][:30] + (" (finite, with error)" if finite else "")
        counts[key] = counts.get(key, 0) + 1
        if not finite:
            print(f"   no value: alpha {al[i]:.3f} mu {mu[i]:.1f} omega {om[i]:.3f}: {REASONS[st]}")
    print("statuses:", counts)
    print(f"cost per point: median {np.median(cost):.2f} s, max {max(cost):.1f} s")


def unresolved_2d(path="benchmarks/results/auto2d_sample_210.csv"):
    """(6) disks: the points of the 2-D random sample (auto2d_sample.py) that were EXACT_UNRESOLVED
    there, solved again as that sample does (order='exact', dim=2, default rtol): statuses, errors."""
    rows = [ln.split(",") for ln in pathlib.Path(path).read_text().splitlines()
            if ln and ln[0] not in "#a" and ln.split(",")[4] == "14"]
    print(f"\n(6) disks: the {len(rows)} EXACT_UNRESOLVED points of {path}, again (default rtol)")
    counts, errs, cost = {}, [], []
    for r in rows:
        al, mu, om = (float(x) for x in r[:3])
        t = time.perf_counter()
        res = tracerdiff.diffusion(al, mu, om, order="exact", dim=2, full_output=True)
        cost.append(time.perf_counter() - t)
        st = int(res.status)
        finite = bool(np.isfinite(res.value) and np.isfinite(res.error))
        key = REASONS[st][:30] + (" (finite, with error)" if finite else "")
        counts[key] = counts.get(key, 0) + 1
        if finite:
            errs.append(float(res.error))
    print("statuses:", counts)
    if errs:
        print(f"errors: median {np.median(errs):.1e}, max {max(errs):.1e}; at most 1e-6: {sum(e <= 1e-6 for e in errs)}, "
              f"1e-3: {sum(e <= 1e-3 for e in errs)}, 1e-2: {sum(e <= 1e-2 for e in errs)} of {len(rows)}")
    print(f"cost per point: median {np.median(cost):.2f} s, max {max(cost):.1f} s")


if __name__ == "__main__":
    if "--unresolved2d" in sys.argv:
        unresolved_2d()
        sys.exit(0)
    if "--random" in sys.argv:
        random_sample(int(sys.argv[sys.argv.index("--random") + 1]))
        sys.exit(0)
    if "--overlap" in sys.argv:
        overlap()
        sys.exit(0)
    if "--2d" in sys.argv:
        overlap_2d()
        elastic_2d()
        sys.exit(0)
    overlap()
    overlap_2d()
    elastic()
    elastic_2d()
    dsmc()
    coverage()

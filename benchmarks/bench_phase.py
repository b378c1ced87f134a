"""The ordered-phase check on the default path: its cost, and whether any Sonine order still
returns a plausible wrong number.

  python benchmarks/bench_phase.py [--size N] [--sample M] [--repeats R]

1. Cost: `temperature_ratio` and `diffusion(order=2)` with check_ordered=True and False, side by
   side, on N random points of two domains (wide: α ∈ [0.05, 1], μ ∈ [1e-3, 1e3], ω ∈ [0.1, 10],
   log-uniform in μ and ω; narrow: μ ∈ [0.2, 5], ω ∈ [0.5, 2], α ∈ [0.5, 0.99]), medians over R
   repeats, with the number of in-band HCS solves the check made.
2. Honesty: on M random points of the wide domain, D* of orders 1, 2, 10 and "sonine" (default
   keywords — since issue 19 with the default accuracy check — and with check_accuracy=True) against the exact solver; the number of points with status OK more
   than 10 % off (target 0) and the distribution of |D[N]/D_exact − 1| over the OK points.  The
   exact values are cached in results/phase_sample*.csv (delete them to recompute).  The first
   sample (seed 20) is the one the SONINE_INACCURATE estimate was checked on while it was chosen;
   the second (seed 21) is held out.
3. Hard disks (--dim2): the cost of the check for dim = 2 (the lookup of generated/_phase_table_2d.py
   against the Maxwellian-estimate cut it replaced and against no check), the fraction of points
   that need an exact 2-D solve, and OK-but-wrong D[1], D[2], D[10] on a sample near the located
   μ_c (μ + 1 within [0.6, 1.15] × (μ_c + 1), α = α22 ∈ [0.05, 0.97], ω ∈ [0.1, 10] log-uniform)
   against the 2-D exact solver (cached in results/phase_sample_2d.csv, seed 319, which chose the disks'
   mu_c constant of api/models.py, and phase_sample_2d_320.csv, held out), and on the 2-D samples
   of benchmarks/auto2d_sample.py (results/auto2d_sample_210.csv, _211.csv).
"""
import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import tracerdiff as td                                   # noqa: E402
from tracerdiff import reference                          # noqa: E402
from tracerdiff.api import models                         # noqa: E402
from tracerdiff.solvers import exact, phase               # noqa: E402
from tracerdiff.solvers.maxwellian import mu_c_estimate   # noqa: E402
from tracerdiff.status import OK                          # noqa: E402
from tracerdiff.validate import points                    # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
SEED = 19


def domain(name, n, rng):
    if name == "wide":
        return rng.uniform(0.05, 1.0, n), 10 ** rng.uniform(-3, 3, n), 10 ** rng.uniform(-1, 1, n)
    return rng.uniform(0.5, 0.99, n), rng.uniform(0.2, 5.0, n), rng.uniform(0.5, 2.0, n)


class CountSolves:
    """Counts the HCS solves of the check while active: in-band (phase._in_band) and, with
    outside=True, one per point outside the table (phase._point_is_ordered) and root searches
    (phase.mu_c_point, as they are cached: only new ones)."""

    def __init__(self, outside=False):
        self.names = ("_in_band", "_point_is_ordered", "mu_c_point") if outside else ("_in_band",)

    def __enter__(self):
        self.n, self._orig = 0, {k: getattr(phase, k) for k in self.names}

        def counting(f):
            def counted(*a, **kw):
                self.n += 1
                return f(*a, **kw)
            return counted
        for k, f in self._orig.items():
            setattr(phase, k, counting(f))
        return self

    def __exit__(self, *exc):
        for k, f in self._orig.items():
            setattr(phase, k, f)


def on_off_cost(f, a, mu, om, kw, repeats):
    """(µs per point with the ordered-phase check, without it): medians of `repeats` alternating
    calls of f over the points, after a warm-up call on ten of them."""
    f(a[:10], mu[:10], om[:10], **kw)            # warm the caches
    t_on, t_off = [], []
    for _ in range(repeats):
        t = time.perf_counter()
        f(a, mu, om, check_ordered=False, **kw)
        t_off.append(time.perf_counter() - t)
        t = time.perf_counter()
        f(a, mu, om, **kw)
        t_on.append(time.perf_counter() - t)
    return np.median(t_on) / a.size * 1e6, np.median(t_off) / a.size * 1e6


def cost(size, repeats):
    print(f"1. default-path cost, {size} random points per domain, median of {repeats} repeats (µs per point)")
    print(f"   {'domain':<7} {'function':<22} {'check on':>9} {'check off':>9} {'ratio':>6} {'band solves':>11}")
    rng = np.random.default_rng(SEED)
    for name in ("wide", "narrow"):
        a, mu, om = domain(name, size, rng)
        for label, f, kw in (("temperature_ratio", td.temperature_ratio, {}),
                             ("diffusion(order=2)", td.diffusion, dict(order=2))):
            with CountSolves() as c:
                on, off = on_off_cost(f, a, mu, om, kw, repeats)
            print(f"   {name:<7} {label:<22} {on:9.2f} {off:9.2f} {on / off:6.2f} {c.n // repeats:11d}")


def _cached_sample(path, m):
    """(α, μ, ω, D*, status) of a sample CSV written earlier with m rows, else None."""
    if not path.exists():
        return None
    d = np.loadtxt(path, delimiter=",", skiprows=2)
    if d.shape[0] != m:
        return None
    return d[:, 0], d[:, 1], d[:, 2], d[:, 3], d[:, 4].astype(int)


def exact_sample(m, seed=SEED + 1):
    path = RESULTS / ("phase_sample.csv" if seed == SEED + 1 else f"phase_sample_{seed}.csv")
    cached = _cached_sample(path, m)
    if cached is not None:
        return cached
    rng = np.random.default_rng(seed)
    a, mu, om = domain("wide", m, rng)
    t = time.perf_counter()
    r = exact.diffusion_points(points(a, mu, om, None, 0.0))
    wall = time.perf_counter() - t
    with open(path, "w") as fh:
        fh.write(f"# bench_phase.exact_sample: {m} points of the wide domain (seed {seed}), the exact solver "
                 f"(default grid and refinements); {wall:.0f} s\n")
        fh.write("alpha,mu,omega,dstar_exact,status\n")
        for row in zip(a, mu, om, r["dstar"], r["status"]):
            fh.write(",".join(f"{x:.10g}" for x in row[:4]) + f",{int(row[4])}\n")
    return a, mu, om, r["dstar"], r["status"].astype(int)


def honesty(m, seed):
    a, mu, om, dex, sex = exact_sample(m, seed)
    ok_ex = np.isin(sex, (OK, td.SLOW_RELAXATION)) & np.isfinite(dex)
    print(f"\n2. OK-but-wrong: {m} random points of the wide domain (seed {seed}); the exact solver answers "
          f"at {ok_ex.sum()}")
    print(f"   {'order':<10} {'OK':>6} {'>10 %':>6} {'>1 %':>6}   |D/D_exact - 1| over OK: median, 90 %, 99 %, max"
          f"   (+acc: check_accuracy=True)")
    worst = {}
    for order, acc in ((1, None), (2, None), (10, None), ("sonine", None),
                       (1, True), (2, True), (10, True), ("sonine", True)):
        r = td.diffusion(a, mu, om, order=order, check_accuracy=acc, full_output=True)
        order = f"{order}{' +acc' if acc else ''}"
        ok = (np.asarray(r.status) == OK) & ok_ex
        err = np.abs(np.asarray(r.value)[ok] / dex[ok] - 1)
        bad = np.nonzero(ok)[0][err > 0.1]
        worst[order] = bad
        q = np.quantile(err, [0.5, 0.9, 0.99]) if err.size else [np.nan] * 3
        print(f"   {order!s:<10} {ok.sum():6d} {int((err > 0.1).sum()):6d} {int((err > 0.01).sum()):6d}   "
              f"{q[0]:.1e}, {q[1]:.1e}, {q[2]:.1e}, {err.max() if err.size else np.nan:.1e}")
    for order, bad in worst.items():
        for i in bad[:5]:
            print(f"     order {order}: OK but off at alpha={a[i]:.4f} mu={mu[i]:.5g} omega={om[i]:.4f}")


def cost_2d(size, repeats):
    """The disks' check: lookup (now) against the Maxwellian-estimate cut (before) and no check."""
    print(f"\n3a. disks (dim=2): check cost, {size} random points of the wide domain, median of {repeats} repeats "
          f"(µs per point)")
    rng = np.random.default_rng(SEED + 200)
    a, mu, om = domain("wide", size, rng)
    z = np.zeros(size)
    with CountSolves(outside=True) as c:
        phase.ordered_phase(a, mu, om, a, z, dim=2)
    print(f"   exact 2-D solves of the check: {c.n} of {size} points ({c.n / size:.2%})")
    t_lookup, t_est = [], []
    for _ in range(repeats):
        t = time.perf_counter()
        phase.ordered_phase(a, mu, om, a, z, dim=2)
        t_lookup.append(time.perf_counter() - t)
        t = time.perf_counter()
        _ = mu > mu_c_estimate(a, a, om, z, dim=2)
        t_est.append(time.perf_counter() - t)
    lk, es = np.median(t_lookup) / size * 1e6, np.median(t_est) / size * 1e6
    print(f"   ordered_phase(dim=2), table lookup {lk:.2f}; the Maxwellian-estimate cut it replaces {es:.3f}")
    print(f"   {'function':<22} {'check on':>9} {'check off':>9} {'ratio':>6}")
    for label, f, kw in (("temperature_ratio", td.temperature_ratio, dict(dim=2)),
                         ("diffusion(order=2)", td.diffusion, dict(order=2, dim=2))):
        on, off = on_off_cost(f, a, mu, om, kw, repeats)
        print(f"   {label:<22} {on:9.2f} {off:9.2f} {on / off:6.2f}")
    # points that need a solve, on a sample concentrated at the boundary
    a2, lo = rng.uniform(0.05, 0.97, size), None
    om2 = 10 ** rng.uniform(-1, 1, size)
    E = phase.table_coordinates(a2, a2, om2, np.zeros(size), dim=2)
    inside = phase.in_table(a2, a2, E, dim=2)
    mc = phase.mu_c_table(a2[inside], E[inside], dim=2)
    mu2 = (mc + 1) * np.exp(rng.uniform(-1e-3, 1e-3, mc.size)) - 1
    with CountSolves(outside=True) as c:
        t = time.perf_counter()
        phase.ordered_phase(a2[inside], mu2, om2[inside], a2[inside], 0.0, dim=2)
        wall = time.perf_counter() - t
    print(f"   {mc.size} points within ±1e-3 of the tabulated ln(mu_c + 1): {c.n} solves ({c.n / mc.size:.1%}), "
          f"{wall / max(c.n, 1) * 1e3:.1f} ms per solve")


def near_sample_2d(m, seed=SEED + 300):
    """m points near the disks' located μ_c with the 2-D exact D* (cached)."""
    path = RESULTS / ("phase_sample_2d.csv" if seed == SEED + 300 else f"phase_sample_2d_{seed}.csv")
    cached = _cached_sample(path, m)
    if cached is not None:
        return cached
    rng = np.random.default_rng(seed)
    a, om = rng.uniform(0.05, 0.97, 4 * m), 10 ** rng.uniform(-1, 1, 4 * m)
    E = phase.table_coordinates(a, a, om, np.zeros(a.size), dim=2)
    keep = np.nonzero(phase.in_table(a, a, E, dim=2))[0][:m]
    a, om, E = a[keep], om[keep], E[keep]
    mu = (phase.mu_c_table(a, E, dim=2) + 1) * np.exp(rng.uniform(np.log(0.6), np.log(1.15), a.size)) - 1
    t = time.perf_counter()
    r = exact.diffusion_points(points(a, mu, om, None, 0.0, 2))
    wall = time.perf_counter() - t
    with open(path, "w") as fh:
        fh.write(f"# bench_phase.near_sample_2d: {a.size} disk points near the located mu_c (seed {seed}), the 2-D "
                 f"exact solver (default grid and refinements); {wall:.0f} s\n")
        fh.write("alpha,mu,omega,dstar_exact,status\n")
        for row in zip(a, mu, om, r["dstar"], r["status"]):
            fh.write(",".join(f"{x:.10g}" for x in row[:4]) + f",{int(row[4])}\n")
    return a, mu, om, r["dstar"], r["status"].astype(int)


def honesty_2d(a, mu, om, dex, sex, label):
    ok_ex = np.isin(sex, (OK, td.SLOW_RELAXATION)) & np.isfinite(dex)
    z = np.zeros(a.size)
    E = phase.table_coordinates(a, a, om, z, dim=2)
    inside = phase.in_table(a, a, E, dim=2)
    mc = np.full(a.size, np.nan)
    mc[inside] = phase.mu_c_table(a[inside], E[inside], dim=2)
    est = mu_c_estimate(a, a, om, z, dim=2)
    slab = (mu > est) & ~phase.ordered_phase(a, mu, om, a, z, dim=2)
    print(f"\n3b. disks: OK-but-wrong, {label}: {a.size} points, the exact solver answers at {ok_ex.sum()}; "
          f"{int(slab.sum())} between the Maxwellian estimate and the located mu_c (newly not ordered)")
    print(f"   {'order':<8} {'OK':>6} {'>10 %':>6} {'>1 %':>6}   OK in that slab, >10 % off there;"
          f"   |D/D_exact - 1| over OK: median, 90 %, max")
    for order in (1, 2, 10):
        r = td.diffusion(a, mu, om, order=order, dim=2, full_output=True)
        ok = (np.asarray(r.status) == OK) & ok_ex
        err = np.abs(np.asarray(r.value)[ok] / dex[ok] - 1)
        e_all = np.full(a.size, np.nan)
        e_all[ok] = err
        q = np.quantile(err, [0.5, 0.9]) if err.size else [np.nan] * 2
        print(f"   {order!s:<8} {ok.sum():6d} {int((err > 0.1).sum()):6d} {int((err > 0.01).sum()):6d}   "
              f"{int((ok & slab).sum()):6d} {int((ok & slab & (e_all > 0.1)).sum()):6d}   "
              f"{q[0]:.1e}, {q[1]:.1e}, {err.max() if err.size else np.nan:.1e}")
        # the least constant C of the disks' (μ/μ_c,estimate)⁴ term (models.ERROR_MODELS[2].mu_c) that
        # flags every OK value > 10 % off here, from the estimate without that term
        pts = points(a, mu, om, None, 0.0, 2)
        st = reference.build(pts, 1, check_ordered=True, mark=False)
        f = models.mark_ordered(models.sonine_d(pts, order, st, 1e-6, 1e-6))
        e0 = models.sonine_error(pts, order, f, 1e-6, 1e-6, replace(models.ERROR_MODELS[2], mu_c=0.0))
        thr = models.flag_threshold(order, 2)
        bad = (f.status == OK) & ok_ex & (np.abs(f.value / dex - 1) > 0.1) & (e0 <= thr)
        x4 = (mu / mu_c_estimate(a, a, om, z, dim=2)) ** 4
        need = float(np.max((thr - e0[bad]) / x4[bad])) if bad.any() else 0.0
        print(f"     least mu_c constant that flags every OK value > 10 % off here: {need:.3f} "
              f"(models: {models.ERROR_MODELS[2].mu_c})")
        for i in np.nonzero(ok & (e_all > 0.1))[0][:4]:
            print(f"     order {order}: OK but {e_all[i]:.0%} off at alpha={a[i]:.4f} mu={mu[i]:.5g} omega={om[i]:.4f} "
                  f"(mu_c {mc[i]:.4g}, estimate {est[i]:.4g})")


def dim2(size, repeats, near):
    t = phase.table_2d
    b = phase.band(np.linspace(t.ALPHA_LO, t.ALPHA_HI, 200), dim=2)
    print(f"\ndisks' mu_c table: alpha in [{t.ALPHA_LO}, {t.ALPHA_HI}], stated error {t.ERROR:.1e} in ln(mu_c + 1); "
          f"band ±{b.min():.1e} … ±{b.max():.1e}")
    cost_2d(size, repeats)
    honesty_2d(*near_sample_2d(near), f"near the located mu_c, seed {SEED + 300} (chose models.ERROR_MODELS[2].mu_c)")
    honesty_2d(*near_sample_2d(near, SEED + 301), f"near the located mu_c, seed {SEED + 301} (held out)")
    for seed in (210, 211):
        d = np.loadtxt(RESULTS / f"auto2d_sample_{seed}.csv", delimiter=",", comments="#", skiprows=2)
        honesty_2d(d[:, 0], d[:, 1], d[:, 2], d[:, 3], d[:, 4].astype(int), f"results/auto2d_sample_{seed}.csv")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=10000)
    ap.add_argument("--sample", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--skip-cost", action="store_true")
    ap.add_argument("--dim2", action="store_true", help="only part 3, hard disks")
    ap.add_argument("--near", type=int, default=300, help="disk points near mu_c (part 3)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[SEED + 1, SEED + 2],
                    help="samples: the first calibrated the SONINE_INACCURATE estimate, the others check it")
    args = ap.parse_args()
    if args.dim2:
        dim2(args.size, args.repeats, args.near)
        return
    b = phase.band(np.linspace(phase.table.ALPHA_LO, phase.table.ALPHA_HI, 200))
    print(f"mu_c table: stated error {phase.table.ERROR:.1e} in ln(mu_c + 1) (bound over the table); "
          f"band at alpha12: ±{b.min():.1e} … ±{b.max():.1e}")
    if not args.skip_cost:
        cost(args.size, args.repeats)
    for seed in args.seeds:
        honesty(args.sample, seed)


if __name__ == "__main__":
    main()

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
"""
import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import tracerdiff as td                                   # noqa: E402
from tracerdiff.solvers import exact, phase               # noqa: E402
from tracerdiff.status import OK                          # noqa: E402
from tracerdiff.validate import points                    # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
SEED = 19


def domain(name, n, rng):
    if name == "wide":
        return rng.uniform(0.05, 1.0, n), 10 ** rng.uniform(-3, 3, n), 10 ** rng.uniform(-1, 1, n)
    return rng.uniform(0.5, 0.99, n), rng.uniform(0.2, 5.0, n), rng.uniform(0.5, 2.0, n)


class CountSolves:
    """Counts the in-band HCS solves of the check (phase._in_band) while active."""

    def __enter__(self):
        self.n, self._orig = 0, phase._in_band

        def counted(*a):
            self.n += 1
            return self._orig(*a)
        phase._in_band = counted
        return self

    def __exit__(self, *exc):
        phase._in_band = self._orig


def cost(size, repeats):
    print(f"1. default-path cost, {size} random points per domain, median of {repeats} repeats (µs per point)")
    print(f"   {'domain':<7} {'function':<22} {'check on':>9} {'check off':>9} {'ratio':>6} {'band solves':>11}")
    rng = np.random.default_rng(SEED)
    for name in ("wide", "narrow"):
        a, mu, om = domain(name, size, rng)
        for label, f, kw in (("temperature_ratio", td.temperature_ratio, {}),
                             ("diffusion(order=2)", td.diffusion, dict(order=2))):
            f(a[:10], mu[:10], om[:10], **kw)            # warm the caches
            t_on, t_off = [], []
            with CountSolves() as c:
                for _ in range(repeats):
                    t = time.perf_counter()
                    f(a, mu, om, check_ordered=False, **kw)
                    t_off.append(time.perf_counter() - t)
                    t = time.perf_counter()
                    f(a, mu, om, **kw)
                    t_on.append(time.perf_counter() - t)
            on, off = np.median(t_on) / size * 1e6, np.median(t_off) / size * 1e6
            print(f"   {name:<7} {label:<22} {on:9.2f} {off:9.2f} {on / off:6.2f} {c.n // repeats:11d}")


def exact_sample(m, seed=SEED + 1):
    path = RESULTS / ("phase_sample.csv" if seed == SEED + 1 else f"phase_sample_{seed}.csv")
    if path.exists():
        d = np.loadtxt(path, delimiter=",", skiprows=2)
        if d.shape[0] == m:
            return d[:, 0], d[:, 1], d[:, 2], d[:, 3], d[:, 4].astype(int)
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


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=10000)
    ap.add_argument("--sample", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--skip-cost", action="store_true")
    ap.add_argument("--seeds", type=int, nargs="+", default=[SEED + 1, SEED + 2],
                    help="samples: the first calibrated the SONINE_INACCURATE estimate, the others check it")
    args = ap.parse_args()
    b = phase.band(np.linspace(phase.table.ALPHA_LO, phase.table.ALPHA_HI, 200))
    print(f"mu_c table: stated error {phase.table.ERROR:.1e} in ln(mu_c + 1) (bound over the table); "
          f"band at alpha12: ±{b.min():.1e} … ±{b.max():.1e}")
    if not args.skip_cost:
        cost(args.size, args.repeats)
    for seed in args.seeds:
        honesty(args.sample, seed)


if __name__ == "__main__":
    main()

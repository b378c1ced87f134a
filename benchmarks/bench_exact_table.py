"""The exact table (solvers/exact_table.py) against the exact solver: cost, coverage, honesty.

    python benchmarks/bench_exact_table.py [--points 10000] [--check 300] [--auto 400] [--seed 1904]

Side by side in one run, on the issue-19 random sample (α ∈ [0.05, 1], μ log-uniform [1e-3, 1e4],
ω log-uniform [0.1, 20], α22 = α12, φ = 0):
  * lookup cost per point, batched (median of 5 repeats), against the exact solver's per point at
    rtol 1e-3 (median over --check points, one core);
  * coverage: the share of points the table answers within rtol = 1e-2 … 3e-5;
  * honesty at --check held-out points: |table/solver − 1| (γ and D*, the solver at rtol 1e-7)
    against the stated error: the share within it, and within it plus the solver's own estimate;
  * order="auto" cost per point (batched, --auto points) and its methods at rtol 1e-3 and 1e-6, with
    the table and without it (the ladder and solver alone).
"""
import argparse
import math
import os
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

import tracerdiff as td
from tracerdiff.solvers import exact_table as T


def sample(n, seed):
    rng = np.random.default_rng(seed)
    return (rng.uniform(0.05, 1.0, n), 10 ** rng.uniform(-3, 4, n), 10 ** rng.uniform(-1, math.log10(20), n))


def timed(f, repeats=5):
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        out = f()
        ts.append(time.perf_counter() - t)
    return float(np.median(ts)), out


def auto_cost(a, mu, om, rtol, table):
    saved = T._TABLE
    # warm: the first call of each rung loads its tables (galerkin's lazy entries: ~0.3 s once), the
    # ladder's with the table off
    T._TABLE = False
    td.diffusion(a[:20], mu[:20], om[:20], order="auto", rtol=rtol)
    T._TABLE = saved
    if not table:
        T._TABLE = False
    try:
        t, r = timed(lambda: td.diffusion(a, mu, om, order="auto", rtol=rtol, full_output=True), repeats=1)
    finally:
        T._TABLE = saved
    m, c = np.unique(r.method.astype(str), return_counts=True)
    return t / a.size * 1e3, dict(zip(m, c.tolist())), r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=10000)
    ap.add_argument("--check", type=int, default=300)
    ap.add_argument("--auto", type=int, default=400)
    ap.add_argument("--seed", type=int, default=1904)
    args = ap.parse_args()
    if not T.available():
        raise SystemExit("the exact table is not built: python -m derive.exact_table")
    tab = __import__("generated._exact_table", fromlist=["ERROR"])
    print(f"# python benchmarks/bench_exact_table.py --points {args.points} --check {args.check} --auto {args.auto} "
          f"--seed {args.seed} ({time.strftime('%d %b %Y')}; one core: OPENBLAS/OMP_NUM_THREADS=1)")
    err = np.array(tab.ERROR)
    print(f"table: {len(err)} leaves, {int(np.isfinite(err).sum())} with an answer; stated error median "
          f"{np.median(err[np.isfinite(err)]):.1e}, 90 % {np.quantile(err[np.isfinite(err)], 0.9):.1e}")
    a, mu, om = sample(args.points, args.seed)
    T.lookup(a[:10], mu[:10], om[:10])                    # loads the table
    for n in (1, 1000, args.points):
        t, _ = timed(lambda: T.lookup(a[:n], mu[:n], om[:n]))
        print(f"lookup, {n:6d} points per call: {t / n * 1e6:8.1f} µs per point")
    d, g, tau, e, te = T.lookup(a, mu, om)
    print("coverage (share of the points answered within rtol):")
    for rtol in (1e-2, 1e-3, 1e-4, 3e-5):
        print(f"  rtol {rtol:6.0e}: {np.mean(e <= rtol) * 100:5.1f} %")
    # honesty and the solver's own cost at held-out points (a seed the build did not use)
    ca, cm, co = sample(args.check, args.seed + 1)
    cd, cg, ct, ce, cte = T.lookup(ca, cm, co)
    actual, solver_err, cost = np.full(args.check, np.nan), np.full(args.check, np.nan), []
    for i in range(args.check):
        t = time.perf_counter()
        td.diffusion(ca[i], cm[i], co[i], order="exact", rtol=1e-3)
        cost.append(time.perf_counter() - t)
        if not np.isfinite(ce[i]):
            continue
        r = td.diffusion(ca[i], cm[i], co[i], order="exact", rtol=1e-7, full_output=True)
        actual[i] = max(abs(cd[i] / r.value - 1), abs(cg[i] / r.reference.gamma - 1))
        solver_err[i] = r.error
    print(f"exact solver, rtol 1e-3, one point per call: median {np.median(cost) * 1e3:.2f} ms, mean "
          f"{np.mean(cost) * 1e3:.2f} ms over {args.check} points")
    have = np.isfinite(actual)
    print(f"honesty at {int(have.sum())} held-out points with an answer (solver at rtol 1e-7):")
    for rtol in (1e-2, 1e-3, 1e-4):
        s = have & (ce <= rtol)
        if s.any():
            print(f"  answered within {rtol:.0e} ({int(s.sum())}): actual ≤ stated at {np.mean(actual[s] <= ce[s]) * 100:.1f} %,"
                  f" ≤ stated + solver's at {np.mean(actual[s] <= ce[s] + solver_err[s]) * 100:.1f} %;"
                  f" actual median {np.median(actual[s]):.1e}, max {np.max(actual[s]):.1e}; "
                  f"max actual/stated {np.max(actual[s] / ce[s]):.2f}")
    # honesty against the cached exact values of the seed-1904 sample (benchmarks/honesty_sample.py, the
    # solver at rtol 1e-6 per point, computed before the table): all of its points, no new solves
    path = Path(__file__).resolve().parent / "results" / "honesty_sample_1904.csv"
    if path.exists():
        h = np.genfromtxt(path, delimiter=",", names=True, skip_header=1)
        ref_ok = np.isin(h["status"], (td.OK, td.SLOW_RELAXATION))
        hd, hg, _, he, _ = T.lookup(h["alpha"], h["mu"], h["omega"])
        with np.errstate(invalid="ignore", divide="ignore"):
            act = np.maximum(np.abs(hd / h["dstar_exact"] - 1), np.abs(hg / h["gamma"] - 1))
        print(f"honesty against {path.name} ({h.size} points, the solver at rtol 1e-6 with status OK or "
              f"SLOW_RELAXATION at {int(ref_ok.sum())}):")
        for rtol in (1e-2, 1e-3, 1e-4):
            s_ = ref_ok & (he <= rtol)
            print(f"  answered within {rtol:.0e} ({int(s_.sum())}): actual ≤ stated + the reference's .error at "
                  f"{np.mean(act[s_] <= he[s_] + h['error'][s_]) * 100:.2f} %, ≤ stated at "
                  f"{np.mean(act[s_] <= he[s_]) * 100:.2f} %; actual median {np.median(act[s_]):.1e}, "
                  f"99 % {np.quantile(act[s_], 0.99):.1e}, max {np.max(act[s_]):.1e}")
    # order="auto"
    aa, am, ao = a[:args.auto], mu[:args.auto], om[:args.auto]
    for rtol in (1e-3, 1e-6):
        for table in (True, False):
            ms, methods, r = auto_cost(aa, am, ao, rtol, table)
            fin = np.isfinite(r.value).mean() * 100
            print(f"order='auto' rtol {rtol:.0e} {'with' if table else 'without'} the table: {ms:7.2f} ms per point "
                  f"({args.auto} points per call), finite {fin:.1f} %; {methods}")


if __name__ == "__main__":
    main()

"""Cost of the hard-disk (dim=2) runtime against the spheres' (dim=3), same points, same run.

    python benchmarks/bench_dim.py [--n 20000] [--repeats 3]

Points: alpha ~ U[0.5, 1], mu log-uniform in [0.1, 10], omega ~ U[0.5, 2] (check_ordered=False,
so that both dimensions do the same work).  Prints the best time of each call per dimension and
the ratio d=2 / d=3 (the target of the d-dimensional kernels: ≤ 1.5).

The exact solver (solvers.exact.diffusion, default grids, on the order-5 Sonine gas so that the
one-off gas fixed point is not timed): the median over --repeats of one pass over 9 points
(α = 0.5, 0.7, 0.9 × μ = 0.25, 1, 4, ω = 1), per dimension, and the ratio.
"""
import argparse
import time

import numpy as np

import tracerdiff as td
from tracerdiff.solvers import exact


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    rng = np.random.default_rng(1)
    al = rng.uniform(0.5, 1.0, args.n)
    mu = 10 ** rng.uniform(-1, 1, args.n)
    om = rng.uniform(0.5, 2, args.n)
    calls = [("temperature_ratio", lambda d: td.temperature_ratio(al, mu, om, dim=d, check_ordered=False)),
             ("diffusion order=1", lambda d: td.diffusion(al, mu, om, order=1, dim=d, check_ordered=False)),
             ("diffusion order=2", lambda d: td.diffusion(al, mu, om, order=2, dim=d, check_ordered=False))]
    print(f"{args.n} points, best of {args.repeats}")
    for name, f in calls:
        best = {}
        for _ in range(args.repeats):
            for d in (3, 2):
                t = time.perf_counter()
                f(d)
                best[d] = min(best.get(d, np.inf), time.perf_counter() - t)
        print(f"{name:20s} d=3 {best[3] * 1e3:8.1f} ms   d=2 {best[2] * 1e3:8.1f} ms   ratio {best[2] / best[3]:.2f}")
    ea, em = np.meshgrid([0.5, 0.7, 0.9], [0.25, 1.0, 4.0])
    times = {3: [], 2: []}
    for _ in range(args.repeats):
        for d in (3, 2):
            t = time.perf_counter()
            exact.diffusion(ea.ravel(), em.ravel(), 1.0, gas="sonine", dim=d)
            times[d].append(time.perf_counter() - t)
    med = {d: float(np.median(v)) for d, v in times.items()}
    print(f"{'exact, 9 points':20s} d=3 {med[3] * 1e3:8.1f} ms   d=2 {med[2] * 1e3:8.1f} ms   ratio "
          f"{med[2] / med[3]:.2f}  (median of {args.repeats})")


if __name__ == "__main__":
    main()

"""Speed of the HCS beyond the first Sonine approximation (issue 11): γ per hcs_order.

Prints µs per point of temperature_ratio(..., hcs_order=M) vectorized over N points
(default 10⁶; random α ∈ [0.3, 1), μ ∈ [0.05, 20] log-uniform, ω ∈ [0.5, 2]), median of
--repeat runs: wall time and CPU time (the process's, all threads: with OMP_NUM_THREADS=1
OPENBLAS_NUM_THREADS=1 the cost on one core, and on a shared machine the steadier figure),
and the share of points with status OK.  Target (issue 11): hcs_order=4 at ≤ 10 µs per
point.

    python benchmarks/bench_hcs.py [--points N] [--repeat R]
"""
import argparse
import time

import numpy as np

import tracerdiff as td


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=10**6)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    rng = np.random.default_rng(2026)
    n = args.points
    al = rng.uniform(0.3, 1.0, n)
    mu = 10 ** rng.uniform(np.log10(0.05), np.log10(20), n)
    om = rng.uniform(0.5, 2.0, n)
    print(f"temperature_ratio over {n} points, median of {args.repeat}")
    print(f"{'hcs_order':>9} {'us/point':>9} {'cpu us/pt':>9} {'OK share':>9}")
    for order in [1, 2, 3, 4, 5, "auto"]:
        times, cpu = [], []
        for _ in range(args.repeat):
            t, c = time.perf_counter(), time.process_time()
            r = td.temperature_ratio(al, mu, om, hcs_order=order, full_output=True)
            times.append(time.perf_counter() - t)
            cpu.append(time.process_time() - c)
        ok = np.mean(r.status == td.OK)
        print(f"{order!s:>9} {1e6 * np.median(times) / n:9.2f} {1e6 * np.median(cpu) / n:9.2f} {ok:9.3f}",
              flush=True)


if __name__ == "__main__":
    main()

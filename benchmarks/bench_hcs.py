"""Speed of the HCS beyond the first Sonine approximation: γ per hcs_order.

Prints µs per point of temperature_ratio(..., hcs_order=M) vectorized over N points
(default 10⁶; random α ∈ [0.3, 1), μ ∈ [0.05, 20] log-uniform, ω ∈ [0.5, 2]), median of
--repeat runs: wall time and CPU time (the process's, all threads: with OMP_NUM_THREADS=1
OPENBLAS_NUM_THREADS=1 the cost on one core, and on a shared machine the steadier figure),
and the share of points with status OK.  Target: hcs_order=4 at ≤ 10 µs per
point.  Columns "solve": the Sonine HCS alone (check_ordered=False); "with check": the
default, which adds the Santos–Dufty check (a lookup of the μ_c table, solvers/phase.py).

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
    print(f"{'hcs_order':>9} {'solve us/pt':>11} {'cpu us/pt':>9} {'OK share':>9}")
    for order in [1, 2, 3, 4, 5, "auto"]:
        times, cpu = [], []
        for _ in range(args.repeat):
            t, c = time.perf_counter(), time.process_time()
            r = td.temperature_ratio(al, mu, om, hcs_order=order, full_output=True, check_ordered=False)
            times.append(time.perf_counter() - t)
            cpu.append(time.process_time() - c)
        ok = np.mean(r.status == td.OK)
        print(f"{order!s:>9} {1e6 * np.median(times) / n:11.2f} {1e6 * np.median(cpu) / n:9.2f} {ok:9.3f}",
              flush=True)
    # the default path: the check is a table lookup (an exact HCS solve only within its band)
    t, c = time.perf_counter(), time.process_time()
    td.temperature_ratio(al, mu, om, hcs_order=4)
    print(f"with the ordered-phase check (hcs_order=4): {1e6 * (time.perf_counter() - t) / n:.2f} us/point wall, "
          f"{1e6 * (time.process_time() - c) / n:.2f} cpu")


if __name__ == "__main__":
    main()

"""The exact reference values of bench_honesty.py's random sample, computed once.

  nice -n 10 python benchmarks/honesty_sample.py [--size N] [--seed S]

N points (default 10⁴) of the issue-19 domain: α ∈ [0.05, 1] uniform, μ ∈ [1e-3, 1e4] and
ω ∈ [0.1, 20] log-uniform, drawn with numpy's default_rng(S).  Per point, in the drawn order,
`td.diffusion(α, μ, ω, order="exact", full_output=True)` (default rtol 1e-6): D*, its status, its
two-grid error estimate, γ of its reference state, τ_v and the wall time of that call.  Rows are
appended as they finish (flushed), so an interrupted run leaves a usable prefix of the sample;
a rerun continues after the last row written.  `--refresh CODE` recomputes, in place, the rows
written with that status (after a solver change that only touches such points, e.g. 14 →
ABOVE_RTOL), rewriting the file once per 100 rows so that an interruption keeps the work done.
"""
import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import tracerdiff as td                                   # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
SEED = 1904
HEADER = "alpha,mu,omega,dstar_exact,status,error,gamma,tau_v,seconds"


def sample(n, seed=SEED):
    """The sample's points (α, μ, ω), the first n of the seed's stream of 10⁴."""
    rng = np.random.default_rng(seed)
    m = max(n, 10_000)
    a = rng.uniform(0.05, 1.0, m)
    mu = 10 ** rng.uniform(-3, 4, m)
    om = 10 ** rng.uniform(-1, np.log10(20), m)
    return a[:n], mu[:n], om[:n]


def path_of(seed):
    return RESULTS / f"honesty_sample_{seed}.csv"


def load(seed=SEED):
    """The rows computed so far: dict of arrays (HEADER's columns)."""
    d = np.atleast_2d(np.loadtxt(path_of(seed), delimiter=",", comments="#", skiprows=2))
    return {k: d[:, j] for j, k in enumerate(HEADER.split(","))}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=10_000)
    ap.add_argument("--seed", type=int, default=SEED)
    ap.add_argument("--refresh", type=int, default=None, metavar="CODE")
    args = ap.parse_args()
    a, mu, om = sample(args.size, args.seed)
    path = path_of(args.seed)
    if args.refresh is not None:
        return refresh(path, args.refresh)
    append_rows(path, f"# honesty_sample.py: the exact solver (td.diffusion order='exact', default rtol) at the "
                      f"issue-19 random sample, seed {args.seed}; alpha U[0.05,1], mu logU[1e-3,1e4], omega "
                      f"logU[0.1,20]; seconds = wall time of that call", (a, mu, om))


def append_rows(path, comment, points, dim=3):
    """The rows of `points` (α, μ, ω arrays) after those already in `path`, appended and flushed
    one by one (a new file starts with the `comment` line and HEADER): an interrupted run leaves a
    usable prefix, a rerun continues after it.  dim = 2: hard disks (benchmarks/auto2d_sample.py)."""
    a, mu, om = points
    done = 0
    if path.exists():
        done = sum(1 for line in open(path) if line and line[0] not in "#a")
    else:
        with open(path, "w") as fh:
            fh.write(f"{comment}\n{HEADER}\n")
    with open(path, "a") as fh:
        for i in range(done, a.size):
            fh.write(row_of(a[i], mu[i], om[i], dim))
            fh.flush()


def row_of(a, mu, om, dim=3):
    """One CSV row: the exact solver at (α, μ, ω) and the wall time of the call."""
    t = time.perf_counter()
    r = td.diffusion(a, mu, om, order="exact", full_output=True, dim=dim)
    dt = time.perf_counter() - t
    row = (a, mu, om, float(r.value), int(r.status), float(r.error), float(r.reference.gamma), float(r.tau_v), dt)
    return ",".join(f"{x:.10g}" for x in row) + "\n"


def refresh(path, code):
    """Recompute the rows of status `code` in place (the points are read back from the file:
    they were written with 10 significant digits, the same the rows keep)."""
    lines = open(path).read().splitlines(keepends=True)
    todo = [k for k, line in enumerate(lines) if line[0] not in "#a" and int(float(line.split(",")[4])) == code]
    for j, k in enumerate(todo):
        a, mu, om = (float(x) for x in lines[k].split(",")[:3])
        lines[k] = row_of(a, mu, om)
        if j % 100 == 99 or j == len(todo) - 1:
            tmp = path.with_suffix(".tmp")
            tmp.write_text("".join(lines))
            tmp.replace(path)


if __name__ == "__main__":
    main()

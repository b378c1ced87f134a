"""The 2-D exact reference values of order="auto"'s calibration for hard disks, computed once.

  nice -n 10 python benchmarks/auto2d_sample.py [--size N] [--seed S]

N points (default 1000) of the wide domain in two dimensions: α ∈ [0.05, 1] uniform, μ ∈ [1e-3, 1e3]
and ω ∈ [0.1, 10] log-uniform, drawn with numpy's default_rng(S).  Per point, in the drawn order,
`td.diffusion(α, μ, ω, order="exact", dim=2, full_output=True)` (default rtol 1e-6): D*, its
status, its two-grid error estimate, γ of its reference state, τ_v and the wall time of that call.
Rows are appended as they finish (flushed), so an interrupted run leaves a usable prefix; a rerun
continues after the last row written.  Seed 210 calibrated the 2-D constants of api/models.py and
api/auto.py; seed 211 is the held-out check (benchmarks/bench_auto2d.py).
"""
import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import honesty_sample                                     # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
CALIBRATION_SEED = 210
HELD_OUT_SEED = 211
HEADER = honesty_sample.HEADER


def sample(n, seed):
    """The sample's points (α, μ, ω): the first n of the seed's stream of 10⁴."""
    rng = np.random.default_rng(seed)
    m = max(n, 10_000)
    a = rng.uniform(0.05, 1.0, m)
    mu = 10 ** rng.uniform(-3, 3, m)
    om = 10 ** rng.uniform(-1, 1, m)
    return a[:n], mu[:n], om[:n]


def path_of(seed):
    return RESULTS / f"auto2d_sample_{seed}.csv"


def load(seed):
    """The rows computed so far: dict of arrays (HEADER's columns), the points (α, μ, ω) at full
    precision from the seed's stream (the file keeps 10 digits; found so: at α = 0.3449985274,
    μ = 4.546686029, ω = 0.6912529011 of seed 211 the 10-digit point gave D* 3.9 % below the drawn
    one, the disks' gas fixed point then failing there — since fixed, tests/test_exact_2d.py)."""
    d = np.atleast_2d(np.loadtxt(path_of(seed), delimiter=",", comments="#", skiprows=2))
    out = {k: d[:, j] for j, k in enumerate(HEADER.split(","))}
    n = d.shape[0]
    for k, x in zip(("alpha", "mu", "omega"), sample(n, seed)):
        if not np.allclose(x, out[k], rtol=1e-9, atol=0):
            raise ValueError(f"{path_of(seed)}: the rows are not the seed's points ({k})")
        out[k] = x
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=CALIBRATION_SEED)
    args = ap.parse_args()
    honesty_sample.append_rows(
        path_of(args.seed), f"# auto2d_sample.py: the 2-D exact solver (td.diffusion order='exact', dim=2, default "
        f"rtol) at a random sample, seed {args.seed}; alpha U[0.05,1], mu logU[1e-3,1e3], omega logU[0.1,10]; "
        f"seconds = wall time of that call", sample(args.size, args.seed), dim=2)


if __name__ == "__main__":
    main()

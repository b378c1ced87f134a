"""The heavy-intruder method's error, measured: random heavy points where the grid solver converges
(its answer at rtol 1e-6 is the reference), against the Fokker–Planck order (FP), the next
Kramers–Moyal order (KM: D*_FP (1 + ε)) and its resummation (D*_FP/(1 − ε), brownian.py
`dstar_resummed`).  The constants of tracerdiff/solvers/grid.py (KM_ERROR, KM_NEAR_FACTOR) are set
from this sample's maxima; `--check` holds them against another seed (held out).  A reference
must have error × μ² ≤ REF_FLOOR, which an answer of the heavy-intruder method itself (error ≥
KM_ERROR/μ²) never has: the reference is always the grid solver's.

    python benchmarks/km_calibrate.py --seed 11 --points 700          # one sample -> results/km_calibration_11.csv
    python benchmarks/km_calibrate.py --report 11 12 [--check 13]     # maxima (and the held-out check)

Only points whose reference error times μ² is below REF_FLOOR count: beyond, the reference's own
error is larger than what is measured (μ ≳ 300 at 1e-6).
"""
import argparse
import csv
import os
import sys
import time

import numpy as np

import tracerdiff  # noqa: F401  (the package under test, first on the path)
from tracerdiff.solvers import brownian, exact, grid
from tracerdiff.validate import collision_scale

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "results")
FIELDS = ("alpha", "mu", "omega", "dstar_ref", "gamma_ref", "error_ref", "status_ref",
          "dstar_fp", "gamma_fp", "dstar_km", "gamma_km", "status_km", "ordered", "tau_v", "seconds")
REF_FLOOR = 0.1
# the background both methods see: spheres the default (tail-resolved) gas; disks the order-5
# Sonine gas, given, so that `.error` is the grids' own (the disks' tail-resolved gas carries
# its fixed-point tolerance, 1e-6 in ζ*, into `.error`, above what is measured here)
GAS = {3: None, 2: "sonine"}
MU_RANGE = (20.0, 3000.0)


def sample(seed, points, dim):
    rng = np.random.default_rng(seed)
    al = rng.uniform(0.05, 1, points)
    mu = 10 ** rng.uniform(*np.log10(MU_RANGE), points)
    om = 10 ** rng.uniform(-1, np.log10(20), points)
    path = os.path.join(OUT, f"km_calibration{'_2d' if dim == 2 else ''}_{seed}.csv")
    with open(path, "w", newline="") as fh:
        fh.write(f"# benchmarks/km_calibrate.py --seed {seed} --points {points} --dim {dim}: alpha U[0.05,1], "
                 f"mu logU{list(MU_RANGE)}, omega logU[0.1,20], heavy points (a < grid.HEAVY_A) only\n")
        w = csv.writer(fh)
        w.writerow(FIELDS)
        for i in range(points):
            a, m, o = float(al[i]), float(mu[i]), float(om[i])
            if (1 + a) / (1 + m) >= grid.HEAVY_A:
                continue
            t = time.perf_counter()
            ref = exact.diffusion(a, m, o, rtol=1e-6, full_output=True, dim=dim, gas=GAS[dim])
            coef, z = exact.background(a, 0.0, gas=GAS[dim], dim=dim)
            f = brownian.solve(a, m, float(collision_scale(o, 0.0, dim)), coef, z, dim=dim)
            w.writerow([f"{x:.12g}" for x in (a, m, o, ref["dstar"], ref["gamma"], ref["error"])]
                       + [int(ref["status"])] + [f"{x:.12g}" for x in (f.dstar_fp, f.gamma_fp, f.dstar, f.gamma)]
                       + [f.status, int(f.ordered), f"{f.tau_v:.6g}", f"{time.perf_counter() - t:.3f}"])
            fh.flush()
            print(f"\r{i + 1}/{points}", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    return path


def load(seeds, dim):
    rows = []
    for s in seeds:
        path = os.path.join(OUT, f"km_calibration{'_2d' if dim == 2 else ''}_{s}.csv")
        with open(path) as fh:
            rows += list(csv.DictReader(line for line in fh if not line.startswith("#")))
    d = {k: np.array([float(r[k]) for r in rows]) for k in FIELDS}
    ok = (np.isin(d["status_ref"], (0, 16)) & np.isin(d["status_km"], (0, 16))
          & (d["error_ref"] * d["mu"] ** 2 <= REF_FLOOR) & np.isfinite(d["dstar_km"]))
    return d, ok


def measures(d):
    """(|μ²(γ_KM/γ − 1)|, |μ²(D*_KM/D* − 1)|, |μ²(D*_res/D* − 1)|, |D*_res/D* − 1|, ε) per point."""
    m2 = d["mu"] ** 2
    eps = d["dstar_km"] / d["dstar_fp"] - 1
    res = d["dstar_fp"] / (1 - eps)
    e_res = np.abs(res / d["dstar_ref"] - 1)
    return (m2 * np.abs(d["gamma_km"] / d["gamma_ref"] - 1), m2 * np.abs(d["dstar_km"] / d["dstar_ref"] - 1),
            m2 * e_res, e_res, eps)


def report(seeds, check, dim=3):
    d, ok = load(seeds, dim)
    g2, k2, r2, er, eps = measures(d)
    near = np.abs(eps) >= grid.KM_NEAR
    print(f"{'disks' if dim == 2 else 'spheres'}, calibration seeds {seeds}: {len(ok)} heavy points, {ok.sum()} with a reference (error × μ² ≤ {REF_FLOOR}), "
          f"{int(np.sum(ok & (d['ordered'] > 0)))} ordered, {int(np.sum(ok & near))} with |ε| ≥ KM_NEAR = {grid.KM_NEAR}")
    far = ok & ~near
    const = (f"KM_ERROR = {grid.KM_ERROR}, KM_NEAR_FACTOR = {grid.KM_NEAR_FACTOR}" if dim == 3 else
             f"KM_ERROR_2D = {grid.KM_ERROR_2D}, KM_NEAR_FACTOR_2D = {grid.KM_NEAR_FACTOR_2D}")
    print(f"  grid.{const}")
    print(f"  max |μ²(γ_KM/γ − 1)|                       {g2[ok].max():8.3f}")
    print(f"  max |μ²(D*_KM/D* − 1)|,  |ε| < KM_NEAR     {k2[far].max():8.3f}   (the linear form)")
    print(f"  max |μ²(D*_res/D* − 1)|, |ε| < KM_NEAR     {r2[far].max():8.3f}")
    print(f"  max |D*_res/D* − 1|/|ε|, |ε| ≥ KM_NEAR     {np.max(er[ok & near] / np.abs(eps[ok & near])):8.3f}")
    for lo, hi in ((20, 50), (50, 150), (150, 500), (500, 3000)):
        s = far & (d["mu"] >= lo) & (d["mu"] < hi)
        if s.any():
            print(f"    μ in [{lo}, {hi}): {s.sum():4d} points, max |μ²(γ_KM/γ − 1)| {g2[s].max():7.3f}, "
                  f"|μ²(D*_KM/D* − 1)| {k2[s].max():7.3f}, |μ²(D*_res/D* − 1)| {r2[s].max():7.3f}")
    if check is None:
        return
    d, ok = load(check, dim)
    actual, est = [], []
    for k in np.flatnonzero(ok):
        a, m, o = d["alpha"][k], d["mu"][k], d["omega"][k]
        coef, z = exact.background(a, 0.0, gas=GAS[dim], dim=dim)
        f = brownian.solve(a, m, float(collision_scale(o, 0.0, dim)), coef, z, dim=dim)
        g, ds, e = grid.heavy_alone(f, m, dim)
        actual.append(max(abs(g / d["gamma_ref"][k] - 1), abs(ds / d["dstar_ref"][k] - 1)))
        est.append(e)
    actual, est = np.array(actual), np.array(est)
    print(f"held out, seeds {check}: {ok.sum()} points with a reference; the method's stated error (grid.heavy_alone, "
          f"as the solver answers) below its actual error at {np.sum(actual > est)}; actual/stated max "
          f"{np.max(actual / est):.3f}, median {np.median(actual / est):.3g}; stated error ≤ 1e-3 at {np.sum(est <= 1e-3)}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seed", type=int)
    ap.add_argument("--points", type=int, default=700)
    ap.add_argument("--dim", type=int, default=3)
    ap.add_argument("--report", type=int, nargs="+")
    ap.add_argument("--check", type=int, nargs="+")
    a = ap.parse_args()
    if a.report:
        report(a.report, a.check, a.dim)
    elif a.seed is not None:
        print(sample(a.seed, a.points, a.dim))
    else:
        ap.error("--seed or --report")


if __name__ == "__main__":
    main()

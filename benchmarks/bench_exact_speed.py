"""Speed of the exact solver, this tree against a reference revision, side by side in one run.

    python benchmarks/bench_exact_speed.py [--ref main] [--points 200] [--repeats 7] [--seed 7]
                                           [--rtol 1e-6] [--mu-max 1e3] [--omega-max 10] [--order exact]
                                           [--dim 3]

The reference revision is exported with `git archive` into a temporary directory; two worker
processes (this tree and the reference, each with its own tree first on sys.path) answer the same
requests, alternating which goes first, so that load on the machine hits both alike.  Each
request is `tracerdiff.diffusion(α, μ, ω, order="exact", rtol=rtol, full_output=True)` (γ and D*
with the error estimate `.error`; rtol 1e-6 by default, the exact solver's own default); --order auto
times `order="auto"` instead (its ladder, the exact solver where it needs it); --dim 2 hard disks.

Printed: the single-point cost (median over repeats) at the profile points; median / mean / max
per point over a random sample (α ∈ [0.05, 1], μ log-uniform [1e-3, 1e3], ω log-uniform
[0.1, 10]; --mu-max, --omega-max widen it, e.g. to the issue-19 sample's 1e4 and 20), for all points and split at a = (1+α)/(1+μ) = 0.2 (the heavy path below) and 0.01 (μ ≳ 100); and the
agreement, max over points of max(|D*_new/D*_ref − 1|, |γ_new/γ_ref − 1|) over the reference's
stated error `.error` (≤ 1: equal within the reference's grid error), with the statuses (−1: the
revision raised there).
Both workers run on one core (OMP_NUM_THREADS = OPENBLAS_NUM_THREADS = 1) unless --blas-threads.
"""
import argparse
import json
import os
import subprocess
import sys
import tarfile
import tempfile
import io

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROFILE_POINTS = ((0.9, 1.0, 1.0), (0.7, 0.125, 0.5), (0.8, 8.0, 1.5), (0.5, 20.0, 1.0), (0.9, 50.0, 1.0))

WORKER = r"""
import json, sys, time, math
import numpy as np
import tracerdiff as td
print(json.dumps({"file": td.__file__}), flush=True)
for line in sys.stdin:
    req = json.loads(line)
    times, cpu = [], []
    try:
        for _ in range(req["repeats"]):
            t0, c0 = time.perf_counter(), time.process_time()
            r = td.diffusion(req["alpha"], req["mu"], req["omega"], order=req["order"], rtol=req["rtol"],
                             dim=req["dim"], full_output=True)
            times.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
    except Exception as exc:       # a revision that raises at a point: no value there, status -1
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        print(json.dumps({"t": times, "cpu": cpu, "d": None, "g": None, "err": None, "status": -1,
                          "raised": repr(exc)[:200]}), flush=True)
        continue
    f = lambda x: float(x) if math.isfinite(float(x)) else None
    print(json.dumps({"t": times, "cpu": cpu, "d": f(r.value), "g": f(r.reference.gamma), "err": f(r.error),
                      "status": int(r.status)}), flush=True)
"""


class Worker:
    def __init__(self, root, one_core=True):
        env = dict(os.environ, PYTHONPATH=root)
        if one_core:                # the cost on one core (BLAS threads on a shared machine only wait)
            env.update(OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
        self.p = subprocess.Popen([sys.executable, "-c", WORKER], cwd=root, env=env, text=True,
                                  stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        self.file = json.loads(self.p.stdout.readline())["file"]

    def ask(self, alpha, mu, omega, repeats=1, rtol=1e-6, order="exact", dim=3):
        self.p.stdin.write(json.dumps(dict(alpha=alpha, mu=mu, omega=omega, repeats=repeats, rtol=rtol,
                                           order=order, dim=dim)) + "\n")
        self.p.stdin.flush()
        return json.loads(self.p.stdout.readline())

    def close(self):
        self.p.stdin.close()
        self.p.wait()


def export(ref, where):
    """The tree of git revision `ref` under `where` (git archive: no worktree, no checkout)."""
    data = subprocess.run(["git", "archive", ref], cwd=ROOT, check=True, capture_output=True).stdout
    with tarfile.open(fileobj=io.BytesIO(data)) as tar:
        tar.extractall(where, filter="data")
    rev = subprocess.run(["git", "rev-parse", "--short", ref], cwd=ROOT, check=True, capture_output=True, text=True)
    return rev.stdout.strip()


def both(new, old, point, repeats, k, rtol, order="exact", dim=3):
    """(new answer, old answer), the order alternating with k."""
    if k % 2:
        o = old.ask(*point, repeats, rtol, order, dim)
        n = new.ask(*point, repeats, rtol, order, dim)
    else:
        n = new.ask(*point, repeats, rtol, order, dim)
        o = old.ask(*point, repeats, rtol, order, dim)
    return n, o


def deviation(n, o):
    """max relative difference of D* and γ (0 where both are NaN; inf where only one is)."""
    out = 0.0
    for key in ("d", "g"):
        if n[key] is None and o[key] is None:
            continue
        if n[key] is None or o[key] is None:
            return np.inf
        out = max(out, abs(n[key] / o[key] - 1))
    return out


def stats(t):
    t = np.asarray(t) * 1e3
    return f"median {np.median(t):8.2f}  mean {t.mean():8.2f}  max {t.max():8.1f} ms" if t.size else "-"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ref", default="main")
    ap.add_argument("--points", type=int, default=200)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--mu-max", type=float, default=1e3)
    ap.add_argument("--omega-max", type=float, default=10.0)
    ap.add_argument("--order", default="exact", choices=("exact", "auto"))
    ap.add_argument("--dim", type=int, default=3, choices=(2, 3))
    ap.add_argument("--blas-threads", action="store_true",
                    help="leave OMP/OPENBLAS_NUM_THREADS as they are (default: 1, the cost on one core)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench_exact_speed_") as tmp:
        rev = export(args.ref, tmp)
        here = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT, capture_output=True,
                               text=True).stdout.strip()
        new, old = Worker(ROOT, not args.blas_threads), Worker(tmp, not args.blas_threads)
        print(f"new: this tree ({here}{' + uncommitted changes' if dirty else ''}), {new.file}")
        print(f"old: {args.ref} ({rev}), exported to {old.file}")
        print(f"diffusion(α, μ, ω, order={args.order!r}, rtol={args.rtol:g}, dim={args.dim}, full_output=True): γ and D* with .error; "
              + ("BLAS threads as in the environment\n" if args.blas_threads else "one core (OMP/OPENBLAS_NUM_THREADS=1)\n"))
        for k, p in enumerate(PROFILE_POINTS):        # warm-up: imports, gas tables, caches
            both(new, old, p, 1, k, args.rtol, args.order, args.dim)
        print(f"single point, median of {args.repeats} (alternating old/new):")
        print(f"  {'(α, μ, ω)':>20} {'a':>6} {'old ms':>9} {'new ms':>9} {'old/new':>8}   {'CPU old':>8} {'CPU new':>8} "
              f"{'old/new':>8} {'|Δ|/err_old':>11} {'err_new':>8}")
        for k, p in enumerate(PROFILE_POINTS):
            reps = args.repeats if (1 + p[0]) / (1 + p[1]) >= 0.2 else max(1, args.repeats // 3)
            n, o = both(new, old, p, reps, k, args.rtol, args.order, args.dim)
            tn, to = np.median(n["t"]) * 1e3, np.median(o["t"]) * 1e3
            cn, co = np.median(n["cpu"]) * 1e3, np.median(o["cpu"]) * 1e3
            dev = deviation(n, o) / o["err"] if o["err"] else np.nan
            print(f"  {str(p):>20} {(1 + p[0]) / (1 + p[1]):6.3f} {to:9.2f} {tn:9.2f} {to / tn:8.2f}   {co:8.2f} {cn:8.2f} "
                  f"{co / cn:8.2f} {dev:11.2e} {n['err'] or np.nan:8.1e}")
        rng = np.random.default_rng(args.seed)
        m = args.points
        al = rng.uniform(0.05, 1, m)
        mu = 10 ** rng.uniform(-3, np.log10(args.mu_max), m)
        om = 10 ** rng.uniform(-1, np.log10(args.omega_max), m)
        a = (1 + al) / (1 + mu)
        tn, to, cn, co, dev, both_bars, mism = np.zeros(m), np.zeros(m), np.zeros(m), np.zeros(m), np.zeros(m), np.zeros(m), []
        for i in range(m):
            n, o = both(new, old, (float(al[i]), float(mu[i]), float(om[i])), 1, i, args.rtol, args.order, args.dim)
            tn[i], to[i], cn[i], co[i] = n["t"][0], o["t"][0], n["cpu"][0], o["cpu"][0]
            d = deviation(n, o)
            dev[i] = d / o["err"] if (o["err"] and np.isfinite(d)) else (0.0 if d == 0 else np.inf)
            bars = (o["err"] or 0.0) + (n["err"] or 0.0)
            both_bars[i] = d / bars if (bars and np.isfinite(d)) else (0.0 if d == 0 else np.inf)
            if n["status"] != o["status"]:
                mism.append((round(float(al[i]), 4), float(f"{mu[i]:.4g}"), float(f"{om[i]:.4g}"), o["status"], n["status"]))
        new.close()
        old.close()
    print(f"\nrandom sample: {m} points (seed {args.seed}; α ∈ [0.05, 1], μ log-uniform [1e-3, {args.mu_max:g}], "
          f"ω log-uniform [0.1, {args.omega_max:g}]), one solve each")
    for label, (t_old, t_new) in (("wall", (to, tn)), ("CPU", (co, cn))):
        print(f" {label} time:")
        for name, sel in (("all", np.ones(m, bool)), ("a >= 0.2", a >= 0.2), ("a < 0.2 (heavy)", a < 0.2),
                          ("0.01 <= a < 0.2", (a >= 0.01) & (a < 0.2)), ("a < 0.01", a < 0.01)):
            if not sel.any():
                continue
            print(f"  {name:>16} ({sel.sum():3d}):  old {stats(t_old[sel])}")
            print(f"  {'':>16}        new {stats(t_new[sel])}   old/new of medians "
                  f"{np.median(t_old[sel]) / np.median(t_new[sel]):.2f}, of means {t_old[sel].mean() / t_new[sel].mean():.2f}")
        print(f"  points over 50 ms: old {int(np.sum(t_old > 0.05))}, new {int(np.sum(t_new > 0.05))}; over 5 ms: "
              f"old {int(np.sum(t_old > 0.005))}, new {int(np.sum(t_new > 0.005))}")
    fin = np.isfinite(dev)
    print(f"\nagreement: max(|D*_new/D*_old − 1|, |γ_new/γ_old − 1|) / .error_old: max {np.max(dev[fin]):.3g}, "
          f"median {np.median(dev[fin]):.2g}, points above 1: {int(np.sum(dev[fin] > 1))}, "
          f"answered by one only: {int(np.sum(~fin))}")
    fb = np.isfinite(both_bars)
    print(f"           / (.error_old + .error_new): max {np.max(both_bars[fb]):.3g}, points above 1: "
          f"{int(np.sum(both_bars[fb] > 1))} (the two answers' error bars do not overlap)")
    print(f"status differs at {len(mism)} points" + (f": (α, μ, ω, old, new) {mism}" if mism else ""))


if __name__ == "__main__":
    main()

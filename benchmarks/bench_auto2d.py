"""order="auto" for hard disks (dim=2) on the held-out 2-D sample: coverage, honesty, methods and
cost side by side at rtol 1e-2, 1e-3, 1e-6, and the default accuracy check's OK-but-wrong counts.

  nice -n 10 python benchmarks/bench_auto2d.py [--seed 211] [--points S]

The sample is benchmarks/auto2d_sample.py's (α ∈ [0.05, 1] uniform, μ ∈ [1e-3, 1e3] and
ω ∈ [0.1, 10] log-uniform; seed 211 held out, seed 210 calibrated the constants of
models.ERROR_MODELS[2]), with the 2-D exact solver's values (default rtol 1e-6) read from
results/auto2d_sample_<seed>.csv.  "The exact solver answers" = a finite D* with status OK or
SLOW_RELAXATION there.

0. The exact solver's statuses on the sample.
1. order="auto", dim=2, on the first S points (all by default) at each rtol, every rtol from cold
   caches (the per-α22 gas solves are cleared between them): mean wall time per point and the
   part spent in the exact solver; the methods chosen; coverage (finite wherever the exact
   solver answers, and with a status that keeps a value); honesty, |D_auto/D_exact − 1| ≤ .error
   (+ the reference's own two-grid error), over the points where both have a value, and per method.
2. OK-but-wrong: orders 1, 2, 10, "sonine" with dim=2 (check_accuracy False / None / True): OK
   count, OK values more than 10 % / 1 % off the exact solver, and OK values within 3 % that the
   check flags (lost), on both seeds.
"""
import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import tracerdiff as td                                   # noqa: E402
import tracerdiff.api.auto as auto_mod                    # noqa: E402
from tracerdiff.solvers import gas_fixed_point, grid      # noqa: E402
from tracerdiff.status import (ABOVE_RTOL, EXACT_UNRESOLVED, KEEPS_VALUE, NO_CE_SOLUTION, OK,  # noqa: E402
                              SLOW_RELAXATION)
import auto2d_sample                                      # noqa: E402
from bench_honesty import ExactTimer                      # noqa: E402

RTOLS = (1e-2, 1e-3, 1e-6)
NAMES = {OK: "OK", SLOW_RELAXATION: "SLOW_RELAXATION", ABOVE_RTOL: "ABOVE_RTOL", NO_CE_SOLUTION: "NO_CE_SOLUTION",
         EXACT_UNRESOLVED: "EXACT_UNRESOLVED"}


def rows(seed, n=0):
    d = auto2d_sample.load(seed)
    if n:
        d = {k: v[:n] for k, v in d.items()}
    d["answers"] = np.isfinite(d["dstar_exact"]) & np.isin(d["status"].astype(int), (OK, SLOW_RELAXATION))
    return d


def coverage(d):
    st = d["status"].astype(int)
    print(f"0. the 2-D exact solver (rtol 1e-6) on {st.size} points: " + ", ".join(
        f"{NAMES.get(c, c)} {int((st == c).sum())}" for c in sorted(set(st))))
    un = st == EXACT_UNRESOLVED
    if un.any():
        print(f"   EXACT_UNRESOLVED at μ ≥ {d['mu'][un].min():.3g} (median {np.median(d['mu'][un]):.3g}): "
              f"disks have no heavy-intruder method")


def run_auto(d, rtol):
    gas_fixed_point.gas_exact.cache_clear()
    grid.sonine_background.cache_clear()
    a, mu, om = d["alpha"], d["mu"], d["omega"]
    t = time.perf_counter()
    with ExactTimer() as ext:
        r = td.diffusion(a, mu, om, order="auto", rtol=rtol, dim=2, full_output=True)
    wall = time.perf_counter() - t
    v, e, meth, st = (np.asarray(x) for x in (r.value, r.error, r.method, r.status))
    ans, dex, xerr = d["answers"], d["dstar_exact"], np.nan_to_num(d["error"])
    fin = np.isfinite(v) & np.isin(st, KEEPS_VALUE)
    both = fin & ans
    err = np.abs(v / dex - 1)
    honest = err <= e + xerr
    out = {"n": v.size, "wall": wall / v.size * 1e3, "exact_ms": ext.seconds / v.size * 1e3, "sent": ext.points,
           "fin": int(fin.sum()), "covered": int(both.sum()), "answers": int(ans.sum()),
           "nan_where_answers": int((ans & ~fin).sum()), "honest": float(honest[both].mean()),
           "dishonest": int((~honest & both).sum()), "methods": {}}
    for m in auto_mod.AUTO_METHODS:
        k = meth == m
        kb = k & both
        out["methods"][m] = (int(k.sum()), float(honest[kb].mean()) if kb.any() else np.nan,
                             float(err[kb].max()) if kb.any() else np.nan,
                             float(np.median(e[kb])) if kb.any() else np.nan)
    bad = np.nonzero(~honest & both)[0]
    out["worst"] = [(a[i], mu[i], om[i], meth[i], err[i], e[i]) for i in bad[np.argsort(-err[bad] / e[bad])][:4]]
    return out


def auto_table(d):
    res = {rt: run_auto(d, rt) for rt in RTOLS}
    col = "".join(f"{f'rtol {rt:g}':>16}" for rt in RTOLS)
    print(f"\n1. order='auto', dim=2, {d['alpha'].size} points (held out)\n   {'':<34}{col}")

    def line(name, fmt):
        print(f"   {name:<34}" + "".join(f"{fmt(res[rt]):>16}" for rt in RTOLS))
    line("mean cost, ms per point", lambda r: f"{r['wall']:.2f}")
    line("  of which the exact solver", lambda r: f"{r['exact_ms']:.2f}")
    line("  points sent to the exact solver", lambda r: f"{r['sent']}")
    line("  the rest (Sonine rungs), ms/pt", lambda r: f"{r['wall'] - r['exact_ms']:.3f}")
    line("coverage: finite / exact answers", lambda r: f"{r['covered']}/{r['answers']}")
    line("  NaN where the exact one answers", lambda r: f"{r['nan_where_answers']}")
    line("honesty: actual ≤ .error", lambda r: f"{r['honest']:.2%}")
    line("  points where it is not", lambda r: f"{r['dishonest']}")
    for m in auto_mod.AUTO_METHODS:
        if any(res[rt]["methods"][m][0] for rt in RTOLS):
            line(f"method {m}: points", lambda r: f"{r['methods'][m][0]}")
            line("  honest", lambda r: f"{r['methods'][m][1]:.2%}" if r["methods"][m][0] else "-")
            line("  actual max / median .error", lambda r: (f"{r['methods'][m][2]:.0e}/{r['methods'][m][3]:.0e}"
                                                           if r["methods"][m][0] else "-"))
    for rt in RTOLS:
        for w in res[rt]["worst"]:
            print(f"   rtol {rt:g} not honest: α={w[0]:.4f} μ={w[1]:.4g} ω={w[2]:.3g} {w[3]} actual {w[4]:.2e} "
                  f".error {w[5]:.2e}")


def ok_but_wrong(label, d):
    a, mu, om, dex, ans = d["alpha"], d["mu"], d["omega"], d["dstar_exact"], d["answers"]
    print(f"\n   {label}: {a.size} points, the exact solver answers at {int(ans.sum())}")
    print(f"   {'order':<8} {'check':<9} {'OK':>5} {'>10 %':>6} {'>1 %':>6} {'lost <3 %':>9}   max |D/D_exact − 1| over OK")
    for order in (1, 2, 10, "sonine"):
        raw = None
        for name, acc in (("none", False), ("default", None), ("strict", True)):
            r = td.diffusion(a, mu, om, order=order, check_accuracy=acc, dim=2, full_output=True)
            ok = (np.asarray(r.status) == OK) & ans
            all_err = np.abs(np.asarray(r.value) / dex - 1)
            err = all_err[ok]
            if raw is None:
                raw = (ok, all_err)
            lost = int((raw[0] & ~ok & (raw[1] < 0.03)).sum())
            print(f"   {order!s:<8} {name:<9} {int(ok.sum()):5d} {int((err > 0.1).sum()):6d} "
                  f"{int((err > 0.01).sum()):6d} {lost:9d}   {err.max() if err.size else np.nan:.1e}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=auto2d_sample.HELD_OUT_SEED)
    ap.add_argument("--points", type=int, default=0)
    args = ap.parse_args()
    d = rows(args.seed, args.points)
    print(f"held-out sample: auto2d_sample_{args.seed}.csv, {d['alpha'].size} points (2-D exact solver per point: "
          f"median {np.median(d['seconds']) * 1e3:.0f} ms, mean {np.mean(d['seconds']) * 1e3:.0f} ms)")
    coverage(d)
    auto_table(d)
    print("\n2. OK-but-wrong Sonine values, dim=2 (check: none = check_accuracy False, default = None, "
          "strict = True)")
    ok_but_wrong(f"seed {args.seed} (held out)", d)
    ok_but_wrong(f"seed {auto2d_sample.CALIBRATION_SEED} (chose the thresholds)",
                 rows(auto2d_sample.CALIBRATION_SEED))


if __name__ == "__main__":
    main()

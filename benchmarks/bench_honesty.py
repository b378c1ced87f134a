"""Honesty and cost of the default path and of order="auto", side by side in one run (issue 19,
items 4 and 6).

  python benchmarks/bench_honesty.py [--size N] [--repeats R] [--auto-points S] [--sample M]

The random sample is that of benchmarks/honesty_sample.py (seed 1904: α ∈ [0.05, 1] uniform,
μ ∈ [1e-3, 1e4] and ω ∈ [0.1, 20] log-uniform), with its exact values read from
results/honesty_sample_1904.csv (computed once, in the background, by that script: the first M
rows present are used; the header line says how many).  "The exact solver answers" = finite D*
with status OK or SLOW_RELAXATION there (default rtol 1e-6); ABOVE_RTOL values (kept with an
error above 1e-6) count for coverage (0.) but are not used as a reference.

0. Coverage of the exact solver on the sample, by status and μ decade (the grey region).

1. Default-path cost: diffusion(order=1, 2) with its checks (ordered phase + the default accuracy
   check), with the ordered-phase check only (check_accuracy=False) and with none
   (check_ordered=False), N random points of three domains, medians of R repeats, µs per point.
2. OK-but-wrong: orders 1, 2, 10, "sonine" on the sample (and on bench_phase.py's two cached
   samples, seed 20 used to choose the thresholds, seed 21 held out): OK count, OK values more
   than 10 % / 1 % off the exact solver, quantiles of |D/D_exact − 1| over the OK values;
   default (check_accuracy=None), before (check_accuracy=False) and the strict check (True).
3. The exact table over the whole sample (one call: cost per point, coverage, honesty), then
   order="auto" at rtol 1e-3 and 1e-6 on the first S points of the sample: mean cost per point
   and the part spent in the exact solver, the methods chosen, coverage (finite where the exact
   solver answers) and honesty (|D/D_exact − 1| ≤ .error + the reference's own two-grid error).
   Then the Sonine rungs alone on the whole sample (the exact solver's points replaced by the
   cached reference: it is not rerun) for their honesty on more points; and
   temperature_ratio(hcs_order="auto") on the S points: never NaN where the exact γ is finite.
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
from tracerdiff.solvers import exact_table                # noqa: E402
from tracerdiff import reference                          # noqa: E402
from tracerdiff.api.models import Flat                    # noqa: E402
from tracerdiff.status import (ABOVE_RTOL, EXACT_UNRESOLVED, KEEPS_VALUE, NO_CE_SOLUTION, OK,  # noqa: E402
                              SLOW_RELAXATION)
import honesty_sample                                     # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"


def domain(name, n, rng):
    if name == "issue19":
        return rng.uniform(0.05, 1.0, n), 10 ** rng.uniform(-3, 4, n), 10 ** rng.uniform(-1, np.log10(20), n)
    if name == "wide":
        return rng.uniform(0.05, 1.0, n), 10 ** rng.uniform(-3, 3, n), 10 ** rng.uniform(-1, 1, n)
    return rng.uniform(0.5, 0.99, n), rng.uniform(0.2, 5.0, n), rng.uniform(0.5, 2.0, n)


def cost(size, repeats):
    print(f"1. default-path cost, {size} random points per domain, median of {repeats} repeats (µs per point)")
    print(f"   {'domain':<8} {'function':<19} {'all checks':>10} {'ordered only':>12} {'none':>7} "
          f"{'ratio all/none':>14} {'ordered/none':>12}")
    rng = np.random.default_rng(19)
    for name in ("wide", "narrow", "issue19"):
        a, mu, om = domain(name, size, rng)
        for order in (2, 1):
            kws = (dict(), dict(check_accuracy=False), dict(check_ordered=False))
            for kw in kws:
                td.diffusion(a[:10], mu[:10], om[:10], order=order, **kw)
            t = {i: [] for i in range(3)}
            for _ in range(repeats):
                for i, kw in enumerate(kws):
                    s = time.perf_counter()
                    td.diffusion(a, mu, om, order=order, **kw)
                    t[i].append(time.perf_counter() - s)
            m = [np.median(t[i]) / size * 1e6 for i in range(3)]
            print(f"   {name:<8} {f'diffusion(order={order})':<19} {m[0]:10.2f} {m[1]:12.2f} {m[2]:7.2f} "
                  f"{m[0] / m[2]:14.2f} {m[1] / m[2]:12.2f}")


def reference_rows(m):
    d = honesty_sample.load()
    n = min(m, d["alpha"].size) if m else d["alpha"].size
    d = {k: v[:n] for k, v in d.items()}
    d["answers"] = np.isfinite(d["dstar_exact"]) & np.isin(d["status"].astype(int), (OK, SLOW_RELAXATION))
    return d


def coverage(d):
    """The exact solver's answers on the sample (default rtol 1e-6), by status, and by μ decade:
    the grey region is what has neither a value nor a confirmed NO_CE_SOLUTION."""
    st = d["status"].astype(int)
    n = st.size
    print(f"0. coverage of the exact solver (order='exact', rtol 1e-6) on {n} sample points")
    for code in (OK, SLOW_RELAXATION, ABOVE_RTOL, NO_CE_SOLUTION, EXACT_UNRESOLVED):
        m = st == code
        extra = ""
        if code == ABOVE_RTOL and m.any():
            e = d["error"][m]
            extra = (f"   .error median {np.median(e):.1e}, 90 % {np.quantile(e, 0.9):.1e}, max {e.max():.1e}; "
                     f"μ > 30 at {int((d['mu'][m] > 30).sum())}")
        print(f"   {code:>3} {_NAME[code]:<17} {int(m.sum()):>6} "
              f"({100 * m.mean():5.1f} %){extra}")
    other = ~np.isin(st, (OK, SLOW_RELAXATION, ABOVE_RTOL, NO_CE_SOLUTION, EXACT_UNRESOLVED))
    if other.any():
        print(f"   other codes: {sorted(set(st[other]))}")
    grey = ~(np.isin(st, KEEPS_VALUE) & np.isfinite(d["dstar_exact"])) & (st != NO_CE_SOLUTION)
    print(f"   grey (no value, no confirmed NO_CE_SOLUTION): {int(grey.sum())} of {n}")
    edges = 10.0 ** np.arange(-3, 5)
    print("   by μ decade, value kept (OK / SLOW / ABOVE_RTOL) of points:",
          ", ".join(f"[{lo:g},{hi:g}) {int((~grey & (d['mu'] >= lo) & (d['mu'] < hi)).sum())}/"
                    f"{int(((d['mu'] >= lo) & (d['mu'] < hi)).sum())}" for lo, hi in zip(edges[:-1], edges[1:])))


_NAME = {OK: "OK", SLOW_RELAXATION: "SLOW_RELAXATION", ABOVE_RTOL: "ABOVE_RTOL", NO_CE_SOLUTION: "NO_CE_SOLUTION",
         EXACT_UNRESOLVED: "EXACT_UNRESOLVED"}


def ok_but_wrong(label, a, mu, om, dex, answers):
    print(f"\n   {label}: {a.size} points, the exact solver answers at {int(answers.sum())}")
    print(f"   {'order':<8} {'check':<9} {'OK':>5} {'>10 %':>6} {'>1 %':>6} {'lost <3 %':>9}   "
          f"|D/D_exact − 1| over OK: 50 %, 90 %, 99 %, max")
    for order in (1, 2, 10, "sonine"):
        raw = None
        for name, acc in (("none", False), ("default", None), ("strict", True)):
            r = td.diffusion(a, mu, om, order=order, check_accuracy=acc, full_output=True)
            ok = (np.asarray(r.status) == OK) & answers
            all_err = np.abs(np.asarray(r.value) / dex - 1)
            err = all_err[ok]
            if raw is None:
                raw = (ok, all_err)
            lost = int((raw[0] & ~ok & (raw[1] < 0.03)).sum())     # OK without the check, < 3 % off, flagged
            q = np.quantile(err, [0.5, 0.9, 0.99]) if err.size else [np.nan] * 3
            mx = err.max() if err.size else np.nan
            print(f"   {order!s:<8} {name:<9} {int(ok.sum()):5d} {int((err > 0.1).sum()):6d} "
                  f"{int((err > 0.01).sum()):6d} {lost:9d}   {q[0]:.1e}, {q[1]:.1e}, {q[2]:.1e}, {mx:.1e}")
            if name == "default":
                for i in np.nonzero(ok)[0][err > 0.1][:5]:
                    print(f"      OK but off: alpha={a[i]:.4f} mu={mu[i]:.5g} omega={om[i]:.4f}")


class ExactTimer:
    """Times auto's calls of the exact solver (auto.exact_d) while active; replace: a function
    (pts, rtol) -> Flat standing in for it."""

    def __init__(self, replace=None):
        self.seconds, self.points, self.replace = 0.0, 0, replace

    def __enter__(self):
        self._orig = auto_mod.exact_d

        def timed(pts, rtol, *a):
            s = time.perf_counter()
            out = (self.replace or self._orig)(pts, rtol, *a)
            self.seconds += time.perf_counter() - s
            self.points += pts.size
            return out
        auto_mod.exact_d = timed
        return self

    def __exit__(self, *exc):
        auto_mod.exact_d = self._orig


def auto_report(d, s, rtol, sonine_only=False):
    n = d["alpha"].size if sonine_only else min(s, d["alpha"].size)
    a, mu, om, dex, ans, dex_err = (d[k][:n] for k in ("alpha", "mu", "omega", "dstar_exact", "answers", "error"))
    replace = None
    if sonine_only:
        lookup = {(x, y, z): i for i, (x, y, z) in enumerate(zip(a, mu, om))}

        def replace(pts, rtol_, *_):
            # the cached reference in place of the exact solver (its state from the exact method's
            # cheap HCS is not needed here: only value, status, error)
            idx = np.array([lookup[(x, y, z)] for x, y, z in zip(pts.alpha, pts.mu, pts.omega)])
            base = reference.build(pts, 1, mark=False)
            st = d["status"][idx].astype(np.int8)
            return Flat(dex[idx], st, "exact", np.nan_to_num(dex_err[idx], nan=np.inf), np.zeros(idx.size, np.int16),
                        base, {"tau_v": d["tau_v"][idx]})
    # warm: the first call of a rung loads its tables (galerkin's lazy entries, ~0.3 s once; the
    # exact table's): the ladder with the table off, then as timed
    saved, exact_table._TABLE = exact_table._table(), False
    td.diffusion(a[:20], mu[:20], om[:20], order="auto", rtol=rtol)
    exact_table._TABLE = saved
    td.diffusion(a[:20], mu[:20], om[:20], order="auto", rtol=rtol)
    t = time.perf_counter()
    with ExactTimer(replace) as ext:
        r = td.diffusion(a, mu, om, order="auto", rtol=rtol, full_output=True)
    wall = time.perf_counter() - t
    v, e, meth = np.asarray(r.value), np.asarray(r.error), np.asarray(r.method)
    fin = np.isfinite(v)
    err = np.abs(v / dex - 1)
    both = fin & ans
    honest = err[both] <= e[both] + np.nan_to_num(dex_err[both])
    tag = "Sonine rungs, exact points from the cache" if sonine_only else "full run"
    print(f"\n   rtol {rtol:g}, {tag}: {n} points")
    son = wall - ext.seconds
    if sonine_only:
        print(f"     cost of the Sonine rungs (all {n} points, batched): {son / n * 1e3:.3f} ms per point")
    else:
        print(f"     cost: {wall / n * 1e3:.2f} ms per point mean; exact solver {ext.seconds / n * 1e3:.2f} ms/pt "
              f"({ext.points} points sent, {ext.seconds / max(ext.points, 1) * 1e3:.0f} ms each), the rest "
              f"{son / n * 1e3:.3f} ms/pt; with the exact solver at 0.3 ms/pt (issue 19 item 3): "
              f"{(son + 0.3e-3 * ext.points) / n * 1e3:.2f} ms/pt")
        print(f"     coverage: finite at {int(fin.sum())}/{n}; where the exact solver answers "
              f"{int(both.sum())}/{int(ans.sum())} ({both.sum() / max(ans.sum(), 1):.1%}); NaN there: "
              f"{int((ans & ~fin).sum())}")
    print(f"     honesty: |D/D_exact − 1| ≤ .error (+ ref error) at {honest.mean():.2%} of {both.sum()} points")
    for m in sorted(set(meth[fin]), key=str):
        k = both & (meth == m)
        if k.any():
            h = err[k] <= e[k] + np.nan_to_num(dex_err[k])
            print(f"       {m:<20} {int(k.sum()):5d} points, honest {h.mean():7.2%}, actual max {err[k].max():.1e}, "
                  f"median .error {np.median(e[k]):.1e}")


def table_report(d):
    """The batched exact answer: the exact table (solvers/exact_table.py, auto's first rung) over the
    whole sample, one call (median of 5), its coverage and its honesty against the cached solver."""
    a, mu, om = d["alpha"], d["mu"], d["omega"]
    exact_table.lookup(a[:10], mu[:10], om[:10])
    ts = []
    for _ in range(5):
        t = time.perf_counter()
        dd, g, _, e, _ = exact_table.lookup(a, mu, om)
        ts.append(time.perf_counter() - t)
    ref = d["answers"]
    err = np.abs(dd / d["dstar_exact"] - 1)
    print(f"\n   the exact table (γ, D*, τ_v with .error), {a.size} points per call: {np.median(ts) / a.size * 1e6:.1f} µs per "
          f"point; within rtol 1e-3 at {np.mean(e <= 1e-3):.1%} of the points, 1e-4 at {np.mean(e <= 1e-4):.1%}, "
          f"1e-6 at {np.mean(e <= 1e-6):.1%}; D* within .error (+ ref error) at "
          f"{np.mean(err[ref & (e <= 1e-3)] <= e[ref & (e <= 1e-3)] + np.nan_to_num(d['error'][ref & (e <= 1e-3)])):.2%} "
          f"of the {int((ref & (e <= 1e-3)).sum())} where the solver answers")


def hcs_auto_report(d, s):
    n = min(s, d["alpha"].size)
    a, mu, om, g = (d[k][:n] for k in ("alpha", "mu", "omega", "gamma"))
    t = time.perf_counter()
    r = td.temperature_ratio(a, mu, om, hcs_order="auto", hcs_rtol=1e-4, full_output=True)
    wall = time.perf_counter() - t
    v = np.asarray(r.value)
    # where auto is NaN: does the exact HCS itself answer? (the sample's γ comes from the D solve,
    # which also has a γ where hcs_order="exact" does not)
    nan = np.nonzero(~np.isfinite(v))[0]
    ex_nan = td.temperature_ratio(a[nan], mu[nan], om[nan], hcs_order="exact") if nan.size else np.zeros(0)
    print(f"\n   temperature_ratio(hcs_order='auto', hcs_rtol=1e-4), {n} points: {wall / n * 1e3:.2f} ms/pt; "
          f"finite at {int(np.isfinite(v).sum())}; NaN at {nan.size}, where hcs_order='exact' is finite at "
          f"{int(np.isfinite(ex_nan).sum())}; exact reference state used at "
          f"{int((np.asarray(r.order) == 0).sum())}; max |γ/γ_exact − 1| at the Sonine points "
          f"{np.nanmax(np.where(np.asarray(r.order) > 0, np.abs(v / g - 1), np.nan)):.1e}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=10000)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--auto-points", type=int, default=400)
    ap.add_argument("--sample", type=int, default=0, help="use the first M rows of the cached sample (0: all)")
    ap.add_argument("--skip-cost", action="store_true")
    ap.add_argument("--skip-auto", action="store_true")
    args = ap.parse_args()
    d = reference_rows(args.sample)
    print(f"sample: honesty_sample_1904.csv, {d['alpha'].size} points with exact values "
          f"(exact solver per point: median {np.median(d['seconds']) * 1e3:.0f} ms, mean "
          f"{np.mean(d['seconds']) * 1e3:.0f} ms, today's per-point solver)")
    coverage(d)
    if not args.skip_cost:
        cost(args.size, args.repeats)
    print("\n2. OK-but-wrong Sonine values (check: default = check_accuracy None, none = False, strict = True)")
    ok_but_wrong("issue-19 sample (seed 1904, held out)", d["alpha"], d["mu"], d["omega"], d["dstar_exact"],
                 d["answers"])
    for seed, f in ((20, "phase_sample.csv"), (21, "phase_sample_21.csv")):
        p = np.loadtxt(RESULTS / f, delimiter=",", skiprows=2)
        ans = np.isfinite(p[:, 3]) & np.isin(p[:, 4].astype(int), (OK, SLOW_RELAXATION))
        ok_but_wrong(f"bench_phase sample seed {seed} ({'chose the thresholds' if seed == 20 else 'held out'})",
                     p[:, 0], p[:, 1], p[:, 2], p[:, 3], ans)
    if not args.skip_auto:
        print("\n3. order='auto'")
        table_report(d)
        for rtol in (1e-3, 1e-6):
            auto_report(d, args.auto_points, rtol)
        for rtol in (1e-3, 1e-6):
            auto_report(d, 0, rtol, sonine_only=True)
        hcs_auto_report(d, args.auto_points)


if __name__ == "__main__":
    main()

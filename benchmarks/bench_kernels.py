"""Throughput of the generated kernels and API against the naive alternatives.

    python benchmarks/bench_kernels.py [--n 1000000] [--repeats 3] [--mp-points 200]

On the same N parameter points (alpha ~ U[0.05, 1], mu log-uniform in [1e-3, 1e3], omega
log-uniform in [0.1, 10], alpha22 = alpha, phi = 0), measured side by side in one run:

  (a) tracerdiff.temperature_ratio                      γ only (safeguarded Newton on (c11))
  (b) tracerdiff.diffusion(order=2)                     γ solve + ν's + D*[2]
  (c) the same two calls with every kernel of generated._kernels replaced by
      sympy.lambdify(k.args, k.ref, modules="numpy", cse=False) of the derived SymPy
      expressions (derive.codegen.kernels(): Kernel.ref, what the tests compare with), i.e. the
      same algorithm without the emitted rearrangement (c1, ζ1 in B = μ21(1+α)(1+θ) − 2) and CSE
  (c') as (c) with the emitted forms instead of the derived ones (Kernel.exprs with the lets
      substituted, lambdified without CSE): what CSE and the emitted code layout alone buy
  (d) the same two calls with the kernels replaced by a direct NumPy transcription of the
      paper's printed closed forms (derive/paper.py, lambdified without CSE): λ10..λ12 (c2)-(c4),
      Ω10..Ω12 (c7)-(c9), c1 of (c10), c2 of (2.15), ζ* of (2.15bis), ν_a..ν_d of (b1), (b12), (b2),
      (b3) with A_c, A_d of (b4), (b5).  dζ1/dθ for the Newton step is the derivative of the printed
      pieces.  The ν-symbol kernels (D*, det) and χ's stay the generated ones (a few flops).
      (b4)/(b5) carry misprints: (d) is a speed baseline only, its D values are not the model's.
  (e) mpmath, point by point at 30 digits, on the first --mp-points points: the kernels' SymPy
      expressions lambdified to mpmath, θ bracketed as in the API ([μ/4, 4μ] widened by 4×) and
      solved by mpmath.findroot (anderson), then ν's and D*[2]; the time per point is
      extrapolated.

Times are wall-clock medians of --repeats rounds, the cases interleaved within each round (so a
change of machine load affects all of them); spread = (max - min)/median; ns/point = time / N.
(e) is timed once on its subset.  Results are printed and
written to benchmarks/results/kernels_speed.csv.
"""
import argparse
import csv
import math
import os
import platform
import statistics
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import tracerdiff as td                      # noqa: E402
from generated import _kernels as K        # noqa: E402
from tracerdiff.validate import size_ratio  # noqa: E402

RESULTS = ROOT / "benchmarks" / "results" / "kernels_speed.csv"


def points(n, seed=12345):
    rng = np.random.default_rng(seed)
    alpha = rng.uniform(0.05, 1.0, n)
    mu = np.exp(rng.uniform(math.log(1e-3), math.log(1e3), n))
    omega = np.exp(rng.uniform(math.log(0.1), math.log(10.0), n))
    return alpha, mu, omega


@contextmanager
def patched(replacements):
    saved = {name: getattr(K, name) for name in replacements}
    try:
        for name, fn in replacements.items():
            setattr(K, name, fn)
        yield
    finally:
        for name, fn in saved.items():
            setattr(K, name, fn)


def _wrap(f, n_out):
    if n_out == 1:
        return f
    return lambda *a: tuple(f(*a))


def lambdified_kernels(emitted=False):
    """(c): every kernel as sympy.lambdify(..., modules="numpy", cse=False) of its derived form;
    (c'), emitted=True: of its emitted form (lets substituted)."""
    import sympy as sp
    from derive.codegen import kernels
    out = {}
    for k in kernels():
        # the derived expressions (no emitted rearrangement), or the emitted ones
        exprs = list(k.substituted() if emitted else k.ref)
        f = sp.lambdify(k.args, exprs[0] if len(exprs) == 1 else exprs, modules="numpy", cse=False)
        out[k.name] = _wrap(f, len(exprs))
    return out


def printed_kernels():
    """(d): the kernels the γ solve and D*[2] use, from the paper's printed forms.

    The printed forms are written in μ12, μ21: each transcribed kernel takes the API's
    arguments (θ, μ, α, ...), forms μ12 = μ/(1+μ), μ21 = 1/(1+μ) once and calls the lambdified
    printed expression of (θ, μ12, μ21, α, ...)."""
    import sympy as sp
    from derive import paper as P
    from derive import symbols as S
    th, m12, m21, al, a22, c1, c2, s12 = S.theta, S.mu12, S.mu21, S.alpha, S.alpha22, S.c1, S.c2, S.s12
    lam = lambda e, args: sp.lambdify(args, sp.sympify(e), modules="numpy", cse=False)
    A3 = (th, m12, m21, al)
    A4 = (th, m12, m21, al, c2)
    l10, l11, l12 = P.lambda10(), P.lambda11(), P.lambda12()
    c1p = P.c1_printed()
    num_c1, den_c1 = sp.fraction(c1p)
    f_l10, f_l11, f_l12 = lam(l10, A3), lam(l11, A3), lam(l12, A3)
    f_dl10, f_dl11, f_dl12 = (lam(sp.diff(x, th), A3) for x in (l10, l11, l12))
    f_c1 = lam(c1p, A4)
    f_dc1 = lam(sp.diff(c1p, th), A4)
    f_den = lam(den_c1, A3)
    f_c2 = lam(P.c2_printed(), (a22,))
    f_z = lam(P.zeta2_printed(), (a22, c2))
    A5 = (th, m12, m21, al, c2, s12)
    f_nu = [lam(x, A5) for x in (P.nu_a(), P.nu_b(), P.nu_c(), P.nu_d())]
    f_nu0 = [lam(x.subs(c2, 0), (th, m12, m21, al, s12)) for x in (P.nu_a(), P.nu_b(), P.nu_c(), P.nu_d())]

    def masses(mu):
        return mu / (1 + mu), 1 / (1 + mu)

    def zeta1_hcs(theta, mu, alpha, c2_):
        x, y = masses(mu)
        c = f_c1(theta, x, y, alpha, c2_)
        dc = f_dc1(theta, x, y, alpha, c2_)
        a, b, d = f_l10(theta, x, y, alpha), f_l11(theta, x, y, alpha), f_l12(theta, x, y, alpha)
        z = a + b * c + d * c2_
        dz = f_dl10(theta, x, y, alpha) + f_dl11(theta, x, y, alpha) * c + b * dc \
            + f_dl12(theta, x, y, alpha) * c2_
        return z, dz

    return {
        "c2_hcs": f_c2,
        "zeta_star_dilute": f_z,
        "c1_hcs": lambda t, m, a, c: f_c1(t, *masses(m), a, c),
        "c1_denominator": lambda t, m, a: f_den(t, *masses(m), a),
        "zeta1_hcs": zeta1_hcs,
        "zeta1_gaussian": lambda t, m, a: (f_l10(t, *masses(m), a), f_dl10(t, *masses(m), a)),
        "nu_star": lambda t, m, a, c, s: tuple(f(t, *masses(m), a, c, s) for f in f_nu),
        "nu_a_star": lambda t, m, a, c, s: f_nu[0](t, *masses(m), a, c, s),
        "nu_star_gaussian": lambda t, m, a, s: tuple(f(t, *masses(m), a, s) for f in f_nu0),
    }


def mpmath_pipeline(dps=30):
    """(e): γ and D*[2] for one point in mpmath, from the kernels' SymPy expressions."""
    import mpmath as mp
    import sympy as sp
    from derive.codegen import kernels
    ks = {k.name: k for k in kernels()}
    F = {n: sp.lambdify(k.args, list(k.ref), modules="mpmath", cse=True) for n, k in ks.items()
         if n in ("c2_hcs", "zeta_star_dilute", "zeta1_hcs", "c1_hcs", "nu_star", "dstar_second", "chi12")}

    def one(alpha, mu, omega):
        with mp.workdps(dps):
            al, m, om = mp.mpf(alpha), mp.mpf(mu), mp.mpf(omega)
            s12 = size_ratio(om)
            c2 = F["c2_hcs"](al)[0]
            z = F["zeta_star_dilute"](al, c2)[0]
            target = z / s12**2
            r = lambda th: F["zeta1_hcs"](th, m, al, c2)[0] - target
            lo, hi = m / 4, m * 4
            for _ in range(20):
                if r(lo) > 0 and r(hi) < 0:
                    break
                lo, hi = lo / 4, hi * 4
            else:
                return mp.nan, mp.nan
            th = mp.findroot(r, (lo, hi), solver="anderson")
            gamma = m / th
            c1 = F["c1_hcs"](th, m, al, c2)[0]
            na, nb, nc, nd = F["nu_star"](th, m, al, c2, s12)
            d = F["dstar_second"](na, nb, nc, nd, z, th, gamma, c1)[0]
            return gamma, d
    return one


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=10**6)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--mp-points", type=int, default=200)
    args = ap.parse_args(argv)
    n = args.n
    alpha, mu, omega = points(n)

    print(f"# {n} points, median of {args.repeats} repeats; numpy {np.__version__}, "
          f"python {platform.python_version()}, {platform.machine()}, {os.cpu_count()} cpus")
    t0 = time.perf_counter()
    lam_c = lambdified_kernels()
    lam_ce = lambdified_kernels(emitted=True)
    t_lam_c = time.perf_counter() - t0
    t0 = time.perf_counter()
    lam_d = printed_kernels()
    t_lam_d = time.perf_counter() - t0
    print(f"# setup: sympy.lambdify of the kernels {t_lam_c:.1f} s (incl. derivation), "
          f"of the printed forms {t_lam_d:.1f} s")

    rows = []
    tr = lambda: td.temperature_ratio(alpha, mu, omega)
    df = lambda: td.diffusion(alpha, mu, omega, order=2)
    cases = [("(a)", "generated", "temperature_ratio", tr, None),
             ("(b)", "generated", "diffusion(order=2)", df, None),
             ("(c)", "sympy.lambdify(cse=False)", "temperature_ratio", tr, lam_c),
             ("(c)", "sympy.lambdify(cse=False)", "diffusion(order=2)", df, lam_c),
             ("(c')", "lambdify(cse=False), emitted forms", "temperature_ratio", tr, lam_ce),
             ("(c')", "lambdify(cse=False), emitted forms", "diffusion(order=2)", df, lam_ce),
             ("(d)", "printed forms (paper.py)", "temperature_ratio", tr, lam_d),
             ("(d)", "printed forms (paper.py)", "diffusion(order=2)", df, lam_d)]
    # Interleaved: every repeat runs all cases in turn, so a change of machine load hits all.
    times = [[] for _ in cases]
    outs = [None] * len(cases)
    load0 = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    for rep in range(args.repeats):
        for c, (label, method, quantity, call, repl) in enumerate(cases):
            with patched(repl or {}):
                t0 = time.perf_counter()
                outs[c] = call()
                times[c].append(time.perf_counter() - t0)
            print(f"#   repeat {rep + 1}: {label} {quantity:<20s} {times[c][-1]:8.2f} s", flush=True)
    load1 = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"# 1-min load average {load0:.2f} at start, {load1:.2f} at the end")
    for c, (label, method, quantity, call, repl) in enumerate(cases):
        t = statistics.median(times[c])
        ok = np.isfinite(outs[c])
        rows.append(dict(method=method, quantity=quantity, label=label, n_points=n, seconds=t,
                         ns_per_point=1e9 * t / n, finite_fraction=float(ok.mean()),
                         spread=(max(times[c]) - min(times[c])) / t))
        print(f"{label:<4s} {method:<36s} {quantity:<22s} {1e9 * t / n:12.0f} ns/point "
              f"(median {t:8.2f} s of {', '.join(f'{x:.1f}' for x in times[c])}; finite {ok.mean():.4f})")
    ga, da, gc, dc, gce, dce, gd, dd = outs

    # Same numbers from (a)/(c): same expressions, different evaluation order.
    both = np.isfinite(ga) & np.isfinite(gc)
    print(f"#   (c) vs (a): max |Δγ/γ| = {np.max(np.abs(gc[both] / ga[both] - 1)):.1e}; "
          f"D: {np.nanmax(np.abs(dc / da - 1)):.1e}")
    both = np.isfinite(ga) & np.isfinite(gce)
    print(f"#   (c') vs (a): max |Δγ/γ| = {np.max(np.abs(gce[both] / ga[both] - 1)):.1e}; "
          f"D: {np.nanmax(np.abs(dce / da - 1)):.1e}")
    both = np.isfinite(gd) & np.isfinite(ga)
    print(f"#   (d) vs (a): max |Δγ/γ| = {np.max(np.abs(gd[both] / ga[both] - 1)):.1e} "
          f"(printed (c10) agrees with the derivation); D differs by up to "
          f"{np.nanmax(np.abs(dd / da - 1)):.1e} (misprints of (b4)/(b5))")

    # (e) mpmath, point by point.
    m = min(args.mp_points, n)
    one = mpmath_pipeline()
    t0 = time.perf_counter()
    res = [one(alpha[i], mu[i], omega[i]) for i in range(m)]
    t = time.perf_counter() - t0
    per = t / m
    gm = np.array([float(x[0]) for x in res])
    ok = np.isfinite(gm) & np.isfinite(ga[:m])
    rows.append(dict(method="mpmath 30 digits, point by point", quantity="diffusion(order=2)", label="(e)",
                     n_points=m, seconds=per * n, ns_per_point=1e9 * per, spread=float("nan"),
                     finite_fraction=float(np.isfinite([float(x[1]) for x in res]).mean())))
    print(f"(e)  {'mpmath 30 digits, point by point':<34s} {'diffusion(order=2)':<22s} {1e9 * per:12.0f} ns/point "
          f"({m} points in {t:.1f} s; {per * n:.0f} s extrapolated to {n}); "
          f"γ vs (a): max dev {np.max(np.abs(gm[ok] / ga[:m][ok] - 1)):.1e}")

    base = {r["quantity"]: r["ns_per_point"] for r in rows if r["label"] in ("(a)", "(b)")}
    print("\n# ratios to the generated API (same quantity)")
    for r in rows:
        r["ratio_to_generated"] = r["ns_per_point"] / base[r["quantity"]]
        print(f"  {r['label']} {r['method']:<34s} {r['quantity']:<22s} x{r['ratio_to_generated']:.2f}")

    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    with open(RESULTS, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["label", "method", "quantity", "n_points", "seconds",
                                           "ns_per_point", "ratio_to_generated", "finite_fraction", "spread"])
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    print(f"# written {RESULTS.relative_to(ROOT)}")


if __name__ == "__main__":
    main()

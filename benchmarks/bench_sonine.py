"""Sonine orders 1 … N_MAX: convergence, speed against accuracy, and where each method fails.

    python -m benchmarks.bench_sonine --all                      (or python benchmarks/bench_sonine.py --all)
    python -m benchmarks.bench_sonine --convergence | --speed-accuracy | --stability
    python -m benchmarks.bench_sonine --all --quick              small smoke run (into /tmp/bench6_quick)

Not a test: it measures, prints the figures and writes CSV + PNG into benchmarks/results/
(sonine_*.csv, sonine_*.png; --out changes the folder).

1. --convergence      D[N]/D[N_MAX], N = 1 … 10, for the paper's (μ, ω) = (1, 1), (1/8, 1/2),
   (125/64, 5/4), (8, 2), (1/4, 1/2) and α = 0.5, 0.7, 0.9, 1.0, from tracerdiff.diffusion(order=N);
   beside it the 50-digit mpmath D[N] and the committed DSMC D* (docs/data/*.json matched on
   the JSON fields mu, omega, alpha with phi = 0).  Values are taken with float_rtol=1e300 so
   that an element flagged FLOAT_LOSS still shows its number; the API's status with the
   default float_rtol is recorded beside it.
2. --speed-accuracy   per parameter point: x = cost of one evaluation, y = relative error
   against (a) the committed DSMC D* (its own 1σ error drawn as a band) and (b) the 50-digit
   mpmath D[N_MAX] (the converged high-order value; the band is its truncation |D[9]/D[10] − 1|).
   Points: D[1] … D[10] and order="sonine" from tracerdiff.diffusion — cost = median over
   --repeats of one vectorized call on --copies copies of the point, divided by the number
   of copies (the orders interleaved within each repeat); the exact solver (order="exact")
   on the refinement grids n = 24 … 80 of bench_exact.py (median of 3 single-point calls; its
   grid error = the change from n = 80) and order="auto" at rtol 1e-2, 1e-4, 1e-6 (likewise);
   the exact table (solvers/exact_table.py, auto's first rung) vectorized over the copies as D[N];
   the mpmath evaluation (γ by
   Newton on (c11), the 10×10 system from the exact entries of derive/galerkin.py,
   mpmath.lu_solve; one point, median of 3 timings, setup excluded); DSMC (dsmc.run, one
   worker, N1 = N2/2, automatic windows, fresh run directory) at several N2 — cost = wall
   seconds of the run, error = its own standard error and its deviation from the reference
   (--reuse-dsmc: the DSMC rows of the committed CSV instead of new runs).
3. --stability        status codes of tracerdiff.diffusion at order 2, order 10 and "sonine"
   (rtol 1e-6, float_rtol 1e-8: the defaults) over (μ, α) at ω = 1 and (μ, ω) at α = 0.7,
   |D[2]/D[10] − 1|, the converged order, and on a sub-grid the actual float64 error of D[10]
   against mpmath next to the API's own estimate Result.diagnostics['rounding']; order="auto" at rtol 1e-2,
   1e-3, 1e-4, 1e-6: the model it picks, its coverage (finite wherever the exact solver has a
   D) and honesty (actual error against the exact reference ≤ .error), the exact reference on
   a fixed fine grid cached in results/exact_reference_*.csv (--recompute-exact; ≈ 0.35 s per
   point), and where that grid does not resolve Φ1 (heavy intruders, the ordered phase) the
   exact solver's own answer at rtol REF_TRUST (refinements, the heavy-intruder method) with its
   .error; the per-point table in results/auto_map_*.csv.  μ from 1e-3 to --mu-max (1e4).

The mpmath reference (derive.reference.MpSonine): θ = m1/(m2 γ) by Newton's iteration in mpmath (started
at the float64 root, iterated to 55 digits) on ζ1(θ) = ζ*/s12² with the derived kernels lambdified to mpmath
(derive.codegen.kernels()); the collision entries C_ij from derive.galerkin.collision_entry
(the exact polynomial in θ, a, c2), −ζ T∂T from time_derivative_entry, the right-hand side from
rhs_entry; M = −ζ* P − s12² C, D*[N] = −a0/(2θ) from mpmath.lu_solve of the leading N×N
block.  Entries are evaluated with guard digits: whenever Σ|terms|/|Σ terms| of an entry
exceeds 10^5 (the θ polynomial cancels for large θ), the point is re-evaluated with that
many more digits, so every entry carries ≥ 50 significant digits.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import platform
import shutil
import statistics
import sys
import tempfile
import textwrap
import time
import zlib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import matplotlib                                # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt                  # noqa: E402
from matplotlib.colors import BoundaryNorm, ListedColormap   # noqa: E402
from matplotlib.patches import Patch             # noqa: E402

import tracerdiff as td                            # noqa: E402
from tracerdiff.solvers import galerkin                  # noqa: E402
from tracerdiff.solvers import exact as E                # noqa: E402
from tracerdiff.solvers.maxwellian import mu_c_estimate  # noqa: E402
from tracerdiff.solvers import phase                     # noqa: E402

OUT = ROOT / "benchmarks" / "results"
DATA = ROOT / "docs" / "data"
N_MAX = td.N_MAX
NO_FLAG = 1e300          # float_rtol that never triggers FLOAT_LOSS (to see the number anyway)

SETS = [("self-diffusion", 1.0, 1.0, "(1, 1)"),
        ("mu1/8_om1/2", 0.125, 0.5, "(1/8, 1/2)"),
        ("mu125/64_om5/4", 125 / 64, 1.25, "(125/64, 5/4)"),
        ("mu8_om2", 8.0, 2.0, "(8, 2)"),
        ("mu1/4_om1/2", 0.25, 0.5, "(1/4, 1/2)")]
ALPHAS = (0.5, 0.7, 0.9, 1.0)
SPEED_POINTS = [(1.0, 1.0, 0.9), (0.125, 0.5, 0.7), (8.0, 2.0, 0.5)]
# the exact solver's refinement grids (benchmarks/bench_exact.py GRIDS) and auto's chart rtols
EXACT_GRIDS = [dict(n=24, m=16, q=8), dict(n=32, m=20, q=10), dict(n=40, m=24, q=None),
               dict(n=56, m=32, q=24), dict(n=80, m=48, q=32)]
SPEED_AUTO_RTOLS = (1e-2, 1e-4, 1e-6)

# Status codes as tracerdiff.status defines them (read from the module: the set may grow).
STATUS_NAMES = {val: name for name, val in vars(td).items()
                if name.isupper() and type(val) is int and val in td.REASONS}
_COLORS = {"OK": "#d9f0d3", "NO_ROOT": "#404040", "NOT_CONVERGED": "#969696", "POLE": "#8c510a",
           "NO_CE_SOLUTION": "#d73027", "DET_NONPOSITIVE": "#fc8d59", "D_NONPOSITIVE": "#fee090",
           "FLOAT_LOSS": "#4575b4", "SERIES_NOT_CONVERGED": "#91bfdb", "SERIES_DIVERGING": "#762a83",
           "ORDERED_PHASE": "#e7298a", "SONINE_INACCURATE": "#fbb4c9", "SLOW_RELAXATION": "#a6d96a",
           "ABOVE_RTOL": "#a63603", "EXACT_UNRESOLVED": "#636363"}
STATUS_COLORS = {c: _COLORS.get(n, "#e7298a") for c, n in STATUS_NAMES.items()}


def raw_dstar(N, alpha, mu, omega):
    """D*[N] and its rounding estimate straight from tracerdiff.solvers.galerkin.solve (no status checks):
    the number behind a flag.  γ, c1, c2, ζ* from tracerdiff.temperature_ratio; φ = 0."""
    al, m, w = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (alpha, mu, omega)))
    shape = al.shape
    r = td.temperature_ratio(al, m, w, full_output=True, check_ordered=False)   # beyond μ_c too
    gam = np.broadcast_to(r.gamma, shape).ravel()
    c1 = np.broadcast_to(r.c1, shape).ravel()
    c2 = np.broadcast_to(r.c2, shape).ravel()
    z = np.broadcast_to(r.zeta_star, shape).ravel()
    al, m, w = al.ravel(), m.ravel(), w.ravel()
    theta = m / gam
    ok = np.isfinite(theta) & np.isfinite(c1)
    d = np.full(al.size, np.nan)
    err = np.full(al.size, np.nan)
    if ok.any():
        a = (1.0 / (1.0 + m) * (1.0 + al))[ok]
        pack = (td.kernels.chi12(np.zeros_like(w), w) * ((1.0 + w) / 2.0) ** 2)[ok]
        d[ok], _, _, err[ok] = galerkin.solve(N, theta[ok], a, c1[ok], c2[ok], z[ok], pack)
    return d.reshape(shape)[()], err.reshape(shape)[()]


def code_version():
    import subprocess
    try:
        head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "generated"],
                               capture_output=True, text=True).stdout.strip()
        return f"{head}{' (generated/ modified)' if dirty else ''}"
    except OSError:
        return "unknown"


def fmt(x, spec=".6g"):
    if x is None:
        return ""
    if isinstance(x, (float, np.floating)):
        return "nan" if not math.isfinite(x) else format(float(x), spec)
    if isinstance(x, (np.integer,)):
        return str(int(x))
    return str(x)


def write_csv(path, rows, header_lines=()):
    path.parent.mkdir(parents=True, exist_ok=True)
    fields = []
    for r in rows:
        for k in r:
            if k not in fields:
                fields.append(k)
    with open(path, "w", newline="") as fh:
        for line in header_lines:
            fh.write(f"# {line}\n")
        w = csv.DictWriter(fh, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: fmt(v, ".10g") for k, v in r.items()})
    print(f"# wrote {path}")


def seed_for(label):
    return zlib.crc32(label.encode()) & 0x7FFFFFFF


# ------------------------------------------------------------------------------ references
def dsmc_reference(mu, omega, alpha):
    """The committed DSMC point (docs/data/*.json, phi = 0, alpha22 = alpha) or None."""
    for path in sorted(DATA.glob("dsmc_*.json")):
        if path.name == "manifest.json":
            continue
        d = json.loads(path.read_text())
        if not all(k in d for k in ("mu", "omega", "alpha")):
            continue
        if (math.isclose(d["mu"], mu, rel_tol=1e-9) and math.isclose(d["omega"], omega, rel_tol=1e-9)
                and math.isclose(d["alpha"], alpha, rel_tol=1e-9) and (d.get("phi") or 0.0) == 0.0
                and math.isclose(d.get("alpha22", alpha), alpha, rel_tol=1e-9) and d.get("D_star")):
            return dict(file=path.name, D_star=d["D_star"], D_star_err=d["D_star_err"], gas=d.get("gas"),
                        impurities=d.get("impurities"), replicas=d.get("replicas"), seed=d.get("seed"))
    return None


_MP = None


def mp_reference():
    global _MP
    if _MP is None:
        print("# mpmath reference: deriving the exact entries (derive.galerkin.collision_entry) and "
              "lambdifying the γ kernels …", flush=True)
        from derive.reference import MpSonine
        _MP = MpSonine(50)
        _MP.F                       # the γ-chain kernels, lambdified before any timing
        print(f"#   setup {_MP.setup_kernels_s:.1f} s (kernels) + {_MP.setup_entries_s:.1f} s (entries, "
              f"{_MP.n_terms} monomials for the 10×10 block); not included in any per-point cost", flush=True)
    return _MP


def float_theta(alpha, mu, omega):
    r = td.temperature_ratio(alpha, mu, omega, full_output=True, check_ordered=False)
    return mu / float(r.value), int(r.status)


# The exact solver's reference on the maps (for the honesty of order="auto"): a fixed fine grid,
# its own error the change from the next coarser grid (benchmarks/bench_exact.py GRIDS[-2:]).
REF_GRID = dict(n=80, m=48, q=32, refine=0)
REF_CHECK_GRID = dict(n=56, m=32, q=24, refine=0)


def exact_reference(name, alpha, mu, omega, out, recompute=False):
    """D*, γ, τ_v and status of the exact solver at every map point on REF_GRID, with the
    reference's own error |D(REF_GRID)/D(REF_CHECK_GRID) − 1| (max with γ's); cached in
    out/exact_reference_<name>.csv (recomputed when the grid differs or recompute=True:
    about 0.3 s per point on one core)."""
    path = out / f"exact_reference_{name}.csv"
    keys = ("alpha", "mu", "omega")
    pts = np.column_stack([np.ravel(x) for x in (alpha, mu, omega)])
    if path.exists() and not recompute:
        with open(path) as fh:
            rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
        got = np.array([[float(r[k]) for k in keys] for r in rows])
        if got.shape == pts.shape and np.allclose(got, pts, rtol=1e-9, atol=0):
            cols = {k: np.array([float(r[k]) for r in rows]).reshape(alpha.shape)
                    for k in ("D_exact", "gamma_exact", "tau_v", "ref_error")}
            cols["status"] = np.array([int(r["status_code"]) for r in rows]).reshape(alpha.shape)
            print(f"#   exact reference from {path}")
            return cols
    t0 = time.perf_counter()
    fine = E.diffusion(alpha, mu, omega, full_output=True, **REF_GRID)
    coarse = E.diffusion(alpha, mu, omega, full_output=True, **REF_CHECK_GRID)
    with np.errstate(invalid="ignore"):
        ref_err = np.fmax(np.abs(fine["dstar"] / coarse["dstar"] - 1), np.abs(fine["gamma"] / coarse["gamma"] - 1))
    cols = dict(D_exact=np.array(fine["dstar"], dtype=float), gamma_exact=np.array(fine["gamma"], dtype=float),
                tau_v=np.array(fine["tau_v"], dtype=float), ref_error=ref_err, status=np.array(fine["status"]))
    source = np.full(alpha.shape, "grid", dtype=object)
    # where the fixed grid does not resolve Φ1 (heavy intruders, the ordered phase) the fixed-grid
    # pair is no reference: the exact solver's own answer there (its refinements and the
    # heavy-intruder method), with its stated .error as the reference error
    miss = ~(np.isin(cols["status"], td.KEEPS_VALUE) & np.isfinite(cols["D_exact"]) & (ref_err <= REF_TRUST))
    if miss.any():
        r = td.diffusion(alpha[miss], mu[miss], omega[miss], order="exact", rtol=REF_TRUST, full_output=True)
        take = np.isin(np.asarray(r.status), td.KEEPS_VALUE) | ~np.isfinite(cols["D_exact"][miss])
        idx = tuple(np.asarray(i)[take] for i in np.nonzero(miss))
        cols["D_exact"][idx] = np.asarray(r.value)[take]
        cols["gamma_exact"][idx] = np.asarray(r.gamma)[take]
        cols["tau_v"][idx] = np.asarray(r.tau_v)[take]
        cols["ref_error"][idx] = np.asarray(r.error)[take]
        cols["status"][idx] = np.asarray(r.status)[take]
        source[idx] = "api"
    wall = time.perf_counter() - t0
    rows = [dict(alpha=alpha[i], mu=mu[i], omega=omega[i], D_exact=cols["D_exact"][i],
                 gamma_exact=cols["gamma_exact"][i], tau_v=cols["tau_v"][i], ref_error=cols["ref_error"][i],
                 status_code=int(cols["status"][i]), status=STATUS_NAMES[int(cols["status"][i])], source=source[i])
            for i in np.ndindex(alpha.shape)]
    write_csv(path, rows, [f"code {code_version()}; source grid: tracerdiff.solvers.exact.diffusion on the fixed grid "
                           f"{REF_GRID} (no refinement), ref_error = max |x/x_check - 1| over D*, gamma against "
                           f"{REF_CHECK_GRID}; source api (where that pair is not resolved to {REF_TRUST:g}): "
                           f"tracerdiff.diffusion(order='exact', rtol={REF_TRUST:g}), ref_error its .error; "
                           f"{wall:.0f} s wall for {alpha.size} points"])
    return cols


AUTO_RTOLS = (1e-2, 1e-3, 1e-4, 1e-6)
REF_TRUST = 1e-6           # a reference point is judged if n = 80 and n = 56 agree to this
AUTO_METHODS = td.api.auto.AUTO_METHODS      # "D[N] hcs_order=M" stands for M = 4, 5


def method_class(method):
    """auto's per-point method with the improved rung's M folded into "D[N] hcs_order=M"."""
    m = np.asarray(method, dtype=object)
    return np.where([str(x).startswith("D[N] hcs_order") for x in m.ravel()], "D[N] hcs_order=M",
                    m.ravel()).reshape(m.shape)


def auto_map(alpha, mu, omega, ref, rtols=AUTO_RTOLS):
    """order="auto" at every map point for each rtol: value, method, error, status, and the two
    promises of order='auto' measured against the exact reference `ref` (exact_reference):
    coverage = share of the points where the reference exists (status OK or SLOW_RELAXATION)
    at which auto is finite; honesty = share of the points where both exist and the reference
    is verified (its own error, the change from the check grid, ≤ REF_TRUST) at which
    |auto/D_exact − 1| ≤ .error + that reference error (the reference's own resolution)."""
    have = np.isin(ref["status"], td.KEEPS_VALUE) & np.isfinite(ref["D_exact"])
    judged = have & (ref["ref_error"] <= REF_TRUST)
    out = {}
    for rtol in rtols:
        t0 = time.perf_counter()
        r = td.diffusion(alpha, mu, omega, order="auto", rtol=rtol, full_output=True)
        wall = time.perf_counter() - t0
        value, err = np.asarray(r.value, dtype=float), np.asarray(r.error, dtype=float)
        method = method_class(r.method)
        fin = np.isfinite(value)
        with np.errstate(invalid="ignore", divide="ignore"):
            act = np.abs(value / ref["D_exact"] - 1)
        both = fin & judged
        honest = both & (act <= err + ref["ref_error"])
        out[rtol] = dict(value=value, method=method, error=err, status=np.asarray(r.status),
                         actual=act, wall=wall, fin=fin, have=have, both=both, honest=honest,
                         coverage=(fin & have).sum() / max(have.sum(), 1),
                         honesty=honest.sum() / max(both.sum(), 1),
                         worst=np.nanmax(np.where(both, act / np.maximum(err, 1e-300), np.nan)) if both.any() else np.nan,
                         counts={m: int(((method == m) & fin).sum()) for m in AUTO_METHODS})
    return out


def auto_rows(alpha, mu, omega, ref, auto):
    rows = []
    for idx in np.ndindex(alpha.shape):
        row = dict(alpha=alpha[idx], mu=mu[idx], omega=omega[idx], D_exact=ref["D_exact"][idx],
                   exact_status=STATUS_NAMES[int(ref["status"][idx])], exact_ref_error=ref["ref_error"][idx],
                   tau_v=ref["tau_v"][idx])
        for rtol, a in auto.items():
            tag = f"{rtol:g}"
            row.update({f"auto_{tag}_method": a["method"][idx] if a["fin"][idx] else "",
                        f"auto_{tag}_status": STATUS_NAMES[int(a["status"][idx])],
                        f"auto_{tag}_D": a["value"][idx], f"auto_{tag}_error": a["error"][idx],
                        f"auto_{tag}_actual": a["actual"][idx]})
        rows.append(row)
    return rows


def print_auto(name, auto, judged_note=""):
    print(f"\n### order='auto' on the {name} map against the exact reference{judged_note}")
    print(f"{'rtol':>6} {'coverage':>9} {'honesty':>8} {'worst act/est':>13} {'max actual':>10} "
          f"{'ms/point':>8}  models (finite)")
    for rtol, a in auto.items():
        n = a["fin"].size
        mx = np.nanmax(np.where(a["both"], a["actual"], np.nan)) if a["both"].any() else np.nan
        print(f"{rtol:>6g} {100 * a['coverage']:>8.1f}% {100 * a['honesty']:>7.1f}% {a['worst']:>13.2f} "
              f"{mx:>10.1e} {1e3 * a['wall'] / n:>8.1f}  {a['counts']}  "
              f"(reference at {int(a['have'].sum())} of {n}; judged at {int(a['both'].sum())})")


# ------------------------------------------------------------------------------ 1. convergence
def pattern(d):
    """Monotone or oscillating approach of D[N] (N = 3 … 10)."""
    diff = np.diff(np.asarray(d[2:], dtype=float))
    s = np.sign(diff[np.abs(diff) > 1e-14 * abs(d[-1])])
    if s.size < 2:
        return "converged"
    changes = int(np.sum(s[1:] != s[:-1]))
    if changes == 0:
        return "monotone " + ("increasing" if s[0] > 0 else "decreasing")
    if changes == s.size - 1:
        return "oscillating (even/odd)"
    return f"mixed ({changes} sign changes)"


def cmd_convergence(a):
    print("\n## 1. Convergence: D[N]/D[10] from tracerdiff.diffusion(order=N)")
    mp = mp_reference()
    alphas = ALPHAS if not a.quick else (0.5, 1.0)
    sets = SETS if not a.quick else SETS[:2]
    rows, summary = [], []
    fig, axes = plt.subplots(2, len(sets), figsize=(4.2 * len(sets), 8.5), squeeze=False)
    colors = dict(zip(ALPHAS, ("#d73027", "#fc8d59", "#4575b4", "#000000")))
    for panel, (name, mu, om, label) in enumerate(sets):
        ax = axes[0, panel]
        axl = axes[1, panel]
        for alpha in alphas:
            vals, st_def, rnd, src = [], [], [], []
            for N in range(1, N_MAX + 1):
                r0 = td.diffusion(alpha, mu, om, order=N, full_output=True)
                raw, raw_err = raw_dstar(N, alpha, mu, om)
                v = float(r0.value)
                src.append("api" if math.isfinite(v) else "galerkin.solve (flagged)")
                vals.append(v if math.isfinite(v) else float(raw))
                st_def.append(int(r0.status))
                rnd.append(float(r0.diagnostics.get("rounding")) if r0.diagnostics.get("rounding") is not None else float(raw_err))
            auto = td.diffusion(alpha, mu, om, order="auto", full_output=True)
            th0, st_g = float_theta(alpha, mu, om)
            ref = mp.point(alpha, mu, om, th0) if st_g == td.OK else None
            dmp = [float(x) for x in ref["D"]] if ref else [math.nan] * N_MAX
            dv = np.array(vals)
            ratio = dv / dv[-1]
            ds = dsmc_reference(mu, om, alpha)
            for N in range(1, N_MAX + 1):
                rows.append(dict(set=name, mu=mu, omega=om, alpha=alpha, N=N, D_N=vals[N - 1],
                                 value_source=src[N - 1],
                                 D_N_over_D10=ratio[N - 1], status_default=STATUS_NAMES[st_def[N - 1]],
                                 rounding_estimate=rnd[N - 1], D_N_mpmath=dmp[N - 1],
                                 float_rel_err_vs_mpmath=abs(vals[N - 1] / dmp[N - 1] - 1),
                                 D_N_mpmath_over_D10_mpmath=dmp[N - 1] / dmp[-1],
                                 auto_order=int(auto.order), auto_status=STATUS_NAMES[int(auto.status)],
                                 dsmc_D_star=ds["D_star"] if ds else math.nan,
                                 dsmc_D_star_err=ds["D_star_err"] if ds else math.nan,
                                 dsmc_file=ds["file"] if ds else ""))
            conv9 = abs(ratio[8] - 1)
            first_1e3 = next((N for N in range(1, N_MAX + 1) if np.all(np.abs(ratio[N - 1:] - 1) < 1e-3)), None)
            rate = abs(dv[9] - dv[8]) / abs(dv[7] - dv[6]) if dv[7] != dv[6] else math.nan
            s = dict(set=label, alpha=alpha, D1=dv[0], D2=dv[1], D10=dv[-1], D9_over_D10_m1=conv9,
                     D2_over_D10_m1=ratio[1] - 1, pattern=pattern(vals), first_N_within_1e3=first_1e3,
                     step_ratio=rate, auto=f"{int(auto.order)}/{STATUS_NAMES[int(auto.status)]}",
                     flagged=[N for N in range(1, N_MAX + 1) if st_def[N - 1] != td.OK],
                     flags=sorted({STATUS_NAMES[x] for x in st_def if x != td.OK}),
                     max_float_err=np.nanmax(np.abs(dv / np.array(dmp) - 1)),
                     rounding10=rnd[-1], dsmc=ds)
            summary.append(s)
            ax.plot(range(1, N_MAX + 1), ratio, "o-", color=colors.get(alpha, "k"), ms=4, label=f"α = {alpha:g}")
            dev = np.abs(ratio[:-1] - 1)
            axl.semilogy(range(1, N_MAX), np.maximum(dev, 1e-16), "o-", color=colors.get(alpha, "k"), ms=4,
                         label=f"α = {alpha:g}")
            if ds:
                axl.errorbar(10.2 + 0.15 * ALPHAS.index(alpha), abs(ds["D_star"] / dv[-1] - 1),
                             yerr=[[0], [ds["D_star_err"] / dv[-1]]], fmt="s", color=colors.get(alpha, "k"),
                             ms=4, capsize=2)
            if ds:
                ax.errorbar(11.2 + 0.15 * ALPHAS.index(alpha), ds["D_star"] / dv[-1], yerr=ds["D_star_err"] / dv[-1],
                            fmt="s", color=colors.get(alpha, "k"), ms=4, capsize=2)
        ax.axhline(1, color="0.6", lw=0.8)
        ax.set_title(f"(μ, ω) = {label}" + (" self-diffusion" if name == "self-diffusion" else ""))
        ax.set_xlabel("Sonine order N")
        ax.set_ylabel("D[N] / D[10]")
        ax.set_xticks(list(range(1, 11)) + [11.4])
        ax.set_xticklabels([str(n) for n in range(1, 11)] + ["DSMC"])
        ax.set_ylim(0.90, 1.10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
        axl.set_xticks(list(range(1, 10)) + [10.4])
        axl.set_xticklabels([str(n) for n in range(1, 10)] + ["DSMC"])
        axl.set_xlabel("Sonine order N")
        axl.set_ylabel("|D[N]/D[10] − 1|")
        axl.set_ylim(1e-9, 0.3)
        axl.grid(alpha=0.3, which="both")
    fig.suptitle("Sonine convergence D[N]/D[N_max], N_max = 10, from tracerdiff.diffusion(order=N)\n(where the API "
                 "flags an order, the number behind the flag from tracerdiff.solvers.galerkin.solve); squares: committed DSMC D* ± 1σ (docs/data) "
                 "/ D[10]", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out / "sonine_convergence.png", dpi=120)
    plt.close(fig)
    print(f"# wrote {a.out / 'sonine_convergence.png'}")
    write_csv(a.out / "sonine_convergence.csv", rows,
              [f"code {code_version()}; D_N: tracerdiff.diffusion(order=N) (defaults), or where that is flagged "
               "(NaN) the number behind the flag from tracerdiff.solvers.galerkin.solve (value_source); status_default: the "
               "API status", "D_N_mpmath: 50-digit evaluation of the same N x N system; dsmc_*: "
               "committed campaign value (docs/data), phi = 0"])
    print(f"\n{'(mu, omega)':<15} {'α':>4} {'D[1]/D10-1':>11} {'D[2]/D10-1':>11} {'|D9/D10-1|':>11} "
          f"{'|ΔD9|/|ΔD7|':>11} {'N<1e-3':>6}  {'pattern':<24} {'auto':<24} {'flags (default float_rtol)':<30} "
          f"{'max fl.err':>9}  DSMC D* ± err: (DSMC − D[10])/σ, (DSMC − D[2])/σ")
    for s in summary:
        ds = s["dsmc"]
        if ds:
            z10 = (ds["D_star"] - s["D10"]) / ds["D_star_err"]
            z2 = (ds["D_star"] - s["D2"]) / ds["D_star_err"]
            dtxt = f"{ds['D_star']:.4f} ± {ds['D_star_err']:.4f}: {z10:+.1f}σ, {z2:+.1f}σ (D[10] {s['D10']:.4f})"
        else:
            dtxt = "no committed DSMC point"
        flags = ", ".join(f"{f}" for f in s["flags"]) + (f" at N={s['flagged']}" if s["flagged"] else "")
        print(f"{s['set']:<15} {s['alpha']:>4g} {s['D1'] / s['D10'] - 1:>+11.2e} {s['D2_over_D10_m1']:>+11.2e} "
              f"{s['D9_over_D10_m1']:>11.2e} {s['step_ratio']:>11.2f} {str(s['first_N_within_1e3']):>6}  "
              f"{s['pattern']:<24} {s['auto']:<24} {flags or '-':<30} {s['max_float_err']:>9.1e}  {dtxt}")
    slow = [s for s in summary if s["D9_over_D10_m1"] > 1e-4]
    print("\n# slow convergence (|D[9]/D[10] − 1| > 1e-4): " +
          ("; ".join(f"{s['set']} α={s['alpha']:g}: {s['D9_over_D10_m1']:.1e} ({s['pattern']})" for s in slow)
           or "none"))
    return summary


# ------------------------------------------------------------------------------ 2. speed / accuracy
def time_api(mu, om, alpha, copies, repeats):
    """Median seconds per evaluation of tracerdiff.diffusion(order=…) on `copies` copies."""
    al = np.full(copies, alpha)
    m = np.full(copies, mu)
    w = np.full(copies, om)
    orders = list(range(1, N_MAX + 1)) + ["sonine"]
    times = {o: [] for o in orders}
    for o in orders:                                  # warm-up (first-call overheads)
        td.diffusion(al[:10], m[:10], w[:10], order=o)
    for _ in range(repeats):
        for o in orders:                               # interleaved within each repeat
            t0 = time.perf_counter()
            td.diffusion(al, m, w, order=o)
            times[o].append(time.perf_counter() - t0)
    return {o: (statistics.median(t) / copies, (max(t) - min(t)) / statistics.median(t)) for o, t in times.items()}


def time_point(f, repeats=3):
    """Median seconds of one call of f() (the exact solver and auto: one point per call, no
    vectorization to amortize), and the last result."""
    ts, r = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        r = f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), r


def committed_dsmc_rows(path, tag):
    """The DSMC rows of a committed sonine_speed_accuracy.csv for one point (--reuse-dsmc)."""
    if not path.exists():
        return []
    with open(path) as fh:
        rows = [r for r in csv.DictReader(line for line in fh if not line.startswith("#"))
                if r["kind"] == "dsmc" and r["point"] == tag]
    out = []
    for r in rows:
        d = {}
        for k, v in r.items():
            try:
                d[k] = float(v) if k not in ("point", "kind", "label", "status", "timing", "dsmc_ref_file") else v
            except ValueError:
                d[k] = v
        for k in ("dsmc_gas", "dsmc_impurities", "dsmc_replicas", "dsmc_seed"):
            if isinstance(d.get(k), float) and math.isfinite(d[k]):
                d[k] = int(d[k])
        d["timing"] = "committed run (--reuse-dsmc): " + str(d.get("timing", ""))
        out.append(d)
    return out


def cmd_speed(a):
    print("\n## 2. Speed against accuracy")
    mp = mp_reference()
    points = SPEED_POINTS if not a.quick else SPEED_POINTS[:1]
    sizes = a.dsmc_sizes
    copies, repeats = (a.copies, a.repeats) if not a.quick else (1000, 2)
    scratch = Path(tempfile.mkdtemp(prefix="bench6_dsmc_", dir="/tmp"))
    rows = []
    t_dsmc_total = 0.0
    try:
        import dsmc
        for mu, om, alpha in points:
            tag = f"mu{mu:g}_om{om:g}_a{alpha:g}"
            ds = dsmc_reference(mu, om, alpha)
            th0, _ = float_theta(alpha, mu, om)
            ref = mp.point(alpha, mu, om, th0)
            mp_times = [ref["seconds"]] + [mp.point(alpha, mu, om, th0)["seconds"] for _ in range(2)]
            dmp = [float(x) for x in ref["D"]]
            d_ref = dmp[-1]
            trunc = abs(dmp[8] / dmp[9] - 1)
            t_api = time_api(mu, om, alpha, copies, repeats)
            base = dict(point=tag, mu=mu, omega=om, alpha=alpha,
                        dsmc_ref_D_star=ds["D_star"] if ds else math.nan,
                        dsmc_ref_D_star_err=ds["D_star_err"] if ds else math.nan,
                        dsmc_ref_file=ds["file"] if ds else "", D10_mpmath=d_ref, truncation_D9_D10=trunc)

            def err_rows(kind, label, value, cost, **extra):
                row = dict(base, kind=kind, label=label, value=value, cost_s=cost,
                           rel_err_vs_dsmc=abs(value / ds["D_star"] - 1) if ds else math.nan,
                           rel_err_vs_D10=abs(value / d_ref - 1))
                row.update(extra)
                rows.append(row)

            for o in list(range(1, N_MAX + 1)) + ["sonine"]:
                r = td.diffusion(alpha, mu, om, order=o, full_output=True)
                val = float(r.value)
                if not math.isfinite(val):           # flagged: show the number behind the flag
                    used = int(r.order) if (o == "sonine" and r.order is not None) else (N_MAX if o == "sonine" else o)
                    val = float(raw_dstar(used, alpha, mu, om)[0])
                cost, spread = t_api[o]
                err_rows("api", f"D[{o}]" if o != "sonine" else "sonine", val, cost,
                         status=STATUS_NAMES[int(r.status)], order_used=int(r.order) if r.order is not None else o,
                         timing=f"median of {repeats} vectorized calls on {copies} copies / {copies}",
                         timing_spread=spread,
                         rounding_estimate=float(r.diagnostics.get("rounding")) if r.diagnostics.get("rounding") is not None else math.nan)
            # the exact solver on the refinement grids of bench_exact (one point per call), its own
            # error the change from the finest grid; then auto at the chart's rtol values
            ex = []
            for g in EXACT_GRIDS:
                cost, res = time_point(lambda: E.diffusion(alpha, mu, om, full_output=True, **g, refine=0),
                                       repeats=1 if a.quick else 3)
                ex.append((g, cost, float(res["dstar"])))
            finest = ex[-1][2]
            for g, cost, val in ex:
                err_rows("exact", f"exact n={g['n']}", val, cost, status="OK" if math.isfinite(val) else "unresolved",
                         grid_error=abs(val / finest - 1) if g is not ex[-1][0] else math.nan, exact_n=g["n"],
                         timing="median of 3 single-point calls (gamma, D, tau_v)")
            for rt in SPEED_AUTO_RTOLS:
                cost, res = time_point(lambda: td.diffusion(alpha, mu, om, order="auto", rtol=rt, full_output=True),
                                       repeats=1 if a.quick else 3)
                err_rows("auto", f"auto rtol={rt:g}", float(res.value), cost, status=STATUS_NAMES[int(res.status)],
                         auto_method=str(res.method), auto_error=float(res.error),
                         timing="median of 3 single-point calls")
            # the exact table (auto's first rung) vectorized over the copies, as the D[N] rows
            from tracerdiff.solvers import exact_table
            if exact_table.available():
                cp = [np.full(copies, x) for x in (alpha, mu, om)]
                exact_table.lookup(*(x[:10] for x in cp))
                ts = []
                for _ in range(repeats):
                    t0 = time.perf_counter()
                    tv, _, _, te, _ = exact_table.lookup(*cp)
                    ts.append((time.perf_counter() - t0) / copies)
                if np.isfinite(tv[0]):
                    err_rows("table", "exact table", float(tv[0]), statistics.median(ts), status="OK",
                             table_error=float(te[0]),
                             timing=f"median of {repeats} vectorized exact_table.lookup calls on {copies} copies / {copies}")
            err_rows("mpmath", "mpmath 50 digits", d_ref, statistics.median(mp_times), status="OK",
                     order_used=N_MAX, timing="one point, median of 3 (γ Newton + 100 entries + lu_solve)",
                     guard_digits=ref["guard"])
            if a.reuse_dsmc:
                for d in committed_dsmc_rows(a.out / "sonine_speed_accuracy.csv", tag) or \
                        committed_dsmc_rows(OUT / "sonine_speed_accuracy.csv", tag):
                    err_rows("dsmc", d["label"], d["value"], d["cost_s"],
                             **{k: v for k, v in d.items() if k.startswith("dsmc_") and not k.startswith("dsmc_ref")
                                or k in ("status", "timing")})
            for n2 in ([] if a.reuse_dsmc else sizes):
                n1 = max(8, n2 // 2)
                seed = seed_for(f"bench_sonine_{tag}_N2_{n2}")
                t0 = time.perf_counter()
                r = dsmc.run(alpha=alpha, mu=mu, omega=om, gas=n2, impurities=n1, replicas=a.dsmc_replicas, seed=seed,
                             workers=1, dir=scratch)
                wall = time.perf_counter() - t0
                t_dsmc_total += wall
                err_rows("dsmc", f"DSMC N2={n2}", r.D_star, wall, status=r.D_reason or "OK",
                         dsmc_D_star_err=r.D_star_err, dsmc_rel_stat_err=r.D_star_err / r.D_star,
                         dsmc_gas=n2, dsmc_impurities=n1, dsmc_replicas=a.dsmc_replicas, dsmc_seed=seed,
                         dsmc_workers=1, dsmc_dt=r.settings["dt"], dsmc_relax_coll=r.schedule["relax"],
                         dsmc_windows=r.schedule["n_windows"], dsmc_window_sweeps=r.schedule["window_sweeps"],
                         dsmc_replica_cpu_s=r.stats["replica_cpu_s"], dsmc_collisions=r.stats["collisions"],
                         timing="wall seconds of dsmc.run (1 worker, fresh run directory)")
                print(f"#   {tag} DSMC N2={n2} N1={n1} R={a.dsmc_replicas} seed={seed}: D* = {r.D_star:.4f} ± "
                      f"{r.D_star_err:.4f} in {wall:.1f} s", flush=True)
            plot_speed(a, tag, mu, om, alpha, [r for r in rows if r["point"] == tag], ds, d_ref, trunc)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    write_csv(a.out / "sonine_speed_accuracy.csv", rows,
              [f"code {code_version()}; api cost: median of {repeats} vectorized tracerdiff.diffusion calls on {copies} copies of the "
               "point, divided by the copy count (orders interleaved); mpmath: one point at 50 digits, median of 3; "
               "dsmc: wall seconds of one dsmc.run on 1 worker",
               "rel_err_vs_D10: against the 50-digit mpmath D[10]; truncation_D9_D10 = |D[9]/D[10] - 1| (mpmath)",
               f"machine: {platform.machine()}, {os.cpu_count()} cpus shared; numpy {np.__version__}"])
    print(f"\n# DSMC wall total in this part: {t_dsmc_total:.0f} s")
    print(f"\n{'point':<22} {'method':<18} {'cost/eval [s]':>13} {'status':<22} {'err vs DSMC':>11} "
          f"{'err vs D10':>10}  notes")
    for r in rows:
        note = ""
        if r["kind"] == "dsmc":
            note = f"own σ/D = {r['dsmc_rel_stat_err']:.2e}, seed {r['dsmc_seed']}"
        elif r["kind"] == "api" and math.isfinite(r.get("rounding_estimate", math.nan)):
            note = f"rounding est. {r['rounding_estimate']:.1e}"
        if r["label"] == "sonine":
            note += f" order {r['order_used']}"
        if r["kind"] == "auto":
            note += f" method {r['auto_method']}, estimated error {r['auto_error']:.1e}"
        if r["kind"] == "table":
            note += f" stated error {r['table_error']:.1e}"
        if r["kind"] == "exact" and math.isfinite(r.get("grid_error", math.nan)):
            note += f" change from n=80: {r['grid_error']:.1e}"
        print(f"{r['point']:<22} {r['label']:<18} {r['cost_s']:>13.3e} {str(r.get('status', '')):<22} "
              f"{r['rel_err_vs_dsmc']:>11.2e} {r['rel_err_vs_D10']:>10.2e}  {note}")
    for mu, om, alpha in points:
        tag = f"mu{mu:g}_om{om:g}_a{alpha:g}"
        b = next(r for r in rows if r["point"] == tag)
        print(f"# {tag}: committed DSMC {b['dsmc_ref_D_star']:.5f} ± {b['dsmc_ref_D_star_err']:.5f} "
              f"(σ/D = {b['dsmc_ref_D_star_err'] / b['dsmc_ref_D_star']:.1e}); mpmath D[10] = {b['D10_mpmath']:.8f}, "
              f"|D[9]/D[10] − 1| = {b['truncation_D9_D10']:.1e}")
    return rows


def plot_speed(a, tag, mu, om, alpha, rows, ds, d_ref, trunc):
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.2))
    for ax, key, title in ((axes[0], "rel_err_vs_dsmc", "against the committed DSMC D*"),
                           (axes[1], "rel_err_vs_D10", "against the 50-digit D[10] (converged high order)")):
        pos = [r[key] for r in rows if math.isfinite(r[key]) and r[key] > 0]
        pos += [r["grid_error"] for r in rows if r["kind"] == "exact" and math.isfinite(r.get("grid_error", math.nan))
                and r["grid_error"] > 0]
        floor = max(1e-17, min(pos) / 3) if pos else 1e-17
        api = [r for r in rows if r["kind"] == "api" and r["label"] != "sonine"]
        xs = [r["cost_s"] for r in api]
        ys = [max(r[key], floor) for r in api]
        ax.plot(xs, ys, "o-", color="#4575b4", ms=5, label="tracerdiff.diffusion D[N]")
        for r, x, y in zip(api, xs, ys):
            ax.annotate(r["label"].replace("D[", "").replace("]", ""), (x, y), textcoords="offset points",
                        xytext=(4, 3), fontsize=7)
            if r["status"] != "OK":
                ax.plot(x, y, "x", color="#d73027", ms=9, mew=1.5)
        for r in [r for r in rows if r["label"] == "sonine"]:
            ax.plot(r["cost_s"], max(r[key], floor), "D", color="#91bfdb", mec="k", ms=7,
                    label=f"order='sonine' (N={r['order_used']}, {r['status']})")
        ex = [r for r in rows if r["kind"] == "exact" and math.isfinite(r["value"])]
        if ex:
            ax.plot([r["cost_s"] for r in ex], [max(r[key], floor) for r in ex], "^-", color="#e08214", ms=6,
                    label="order='exact' grids n = 24 … 80")
            ge = [r for r in ex if math.isfinite(r.get("grid_error", math.nan))]
            ax.plot([r["cost_s"] for r in ge], [max(r["grid_error"], floor) for r in ge], "^:", color="#e08214",
                    mfc="none", ms=6, label="exact: its change from n = 80 (grid error)")
            for r in ex:
                ax.annotate(f"n={r['exact_n']}", (r["cost_s"], max(r[key], floor)), textcoords="offset points",
                            xytext=(4, -10), fontsize=7, color="#e08214")
        for r, mk in zip([r for r in rows if r["kind"] == "auto"], ("P", "X", "p")):
            if math.isfinite(r["value"]):
                ax.plot(r["cost_s"], max(r[key], floor), mk, color="#c51b7d", mec="k", ms=8,
                        label=f"{r['label']} → {r['auto_method']} (est. {r['auto_error']:.0e})")
        for r in [r for r in rows if r["kind"] == "table"]:
            ax.plot(r["cost_s"], max(r[key], floor), "h", color="#e08214", mec="k", ms=9,
                    label=f"exact table, batched (stated error {r['table_error']:.0e})")
        mpr = [r for r in rows if r["kind"] == "mpmath"]
        for r in mpr:
            ax.plot(r["cost_s"], max(r[key], floor), "*", color="#762a83", ms=13, label="mpmath 50 digits")
        dr = [r for r in rows if r["kind"] == "dsmc" and math.isfinite(r["value"])]
        if dr:
            ax.plot([r["cost_s"] for r in dr], [max(r[key], floor) for r in dr], "s-", color="#1a9850", ms=6,
                    label="DSMC run: |deviation|")
            ax.plot([r["cost_s"] for r in dr], [r["dsmc_rel_stat_err"] for r in dr], "s--", color="#1a9850",
                    mfc="none", ms=6, label="DSMC run: own σ/D")
            for r in dr:
                ax.annotate(f"N2={r['dsmc_gas']}", (r["cost_s"], r["dsmc_rel_stat_err"]), textcoords="offset points",
                            xytext=(4, -10), fontsize=7, color="#1a9850")
        if key == "rel_err_vs_dsmc" and ds:
            ax.axhspan(floor, ds["D_star_err"] / ds["D_star"], color="#1a9850", alpha=0.12,
                       label=f"committed DSMC 1σ ({ds['D_star_err'] / ds['D_star']:.1e})")
        if key == "rel_err_vs_D10":
            ax.axhspan(floor, trunc, color="#762a83", alpha=0.10, label=f"|D[9]/D[10] − 1| = {trunc:.1e}")
            ax.axhline(np.finfo(float).eps, color="0.5", ls=":", lw=0.8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("cost per evaluation [s]")
        ax.set_ylabel("relative error")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.set_ylim(bottom=floor / 2)
        ax.legend(fontsize=6, loc="best")
    fig.suptitle(f"μ = {mu:g}, ω = {om:g}, α = {alpha:g}: cost against accuracy "
                 f"(an error of 0 is drawn at the panel floor; × = flagged status)")
    fig.tight_layout()
    path = a.out / f"sonine_speed_accuracy_{tag}.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"# wrote {path}")


# ------------------------------------------------------------------------------ 3. stability
def status_fractions(st):
    vals, counts = np.unique(st, return_counts=True)
    return {STATUS_NAMES[int(v)]: c / st.size for v, c in zip(vals, counts)}


def intervals(xs, mask, f="{:.3g}"):
    """'a–b, c–d' of the runs of True in mask (xs sorted)."""
    out, start = [], None
    for k, m in enumerate(mask):
        if m and start is None:
            start = k
        if (not m or k == len(mask) - 1) and start is not None:
            end = k if m else k - 1
            out.append(f.format(xs[start]) if start == end else f"{f.format(xs[start])}–{f.format(xs[end])}")
            start = None
    return ", ".join(out) if out else "none"


def stability_grid(name, X, Y, alpha, mu, omega, sub, mp):
    """Every grid point: statuses, D[2], D[10], auto order, float error (sub-grid)."""
    shape = alpha.shape
    r2 = td.diffusion(alpha, mu, omega, order=2, full_output=True)
    r10 = td.diffusion(alpha, mu, omega, order=N_MAX, full_output=True)
    r10v = td.diffusion(alpha, mu, omega, order=N_MAX, full_output=True, float_rtol=NO_FLAG)
    ra = td.diffusion(alpha, mu, omega, order="sonine", full_output=True)
    d9 = np.asarray(raw_dstar(N_MAX - 1, alpha, mu, omega)[0])
    d10, err10 = (np.asarray(x) for x in raw_dstar(N_MAX, alpha, mu, omega))
    d2 = np.asarray(r2.value)
    with np.errstate(invalid="ignore"):
        diff = np.abs(d2 / d10 - 1)
        step = np.abs(d9 / d10 - 1)
    gam = td.temperature_ratio(alpha, mu, omega, full_output=True, check_ordered=False)
    err = np.full(shape, np.nan)
    dmp = np.full(shape, np.nan)
    guard = np.full(shape, np.nan)
    t_mp = 0.0
    n_mp = 0
    for idx in zip(*np.nonzero(sub)):
        if gam.status[idx] != td.OK or not np.isfinite(d10[idx]) or not d10[idx] > 0:
            continue
        try:
            ref = mp.point(float(alpha[idx]), float(mu[idx]), float(omega[idx]),
                           float(mu[idx]) / float(gam.value[idx]))
        except (ArithmeticError, ValueError, ZeroDivisionError) as exc:
            print(f"#   mpmath failed at α={alpha[idx]:.3g} μ={mu[idx]:.3g} ω={omega[idx]:.3g}: {exc}")
            continue
        dmp[idx] = float(ref["D"][-1])
        guard[idx] = ref["guard"]
        err[idx] = abs(d10[idx] / dmp[idx] - 1)
        t_mp += ref["seconds"]
        n_mp += 1
    est = np.where(np.isfinite(np.asarray(r10.diagnostics.get("rounding"), dtype=float)), np.asarray(r10.diagnostics.get("rounding"), dtype=float), err10)
    rows = []
    for idx in np.ndindex(shape):
        rows.append(dict(alpha=alpha[idx], mu=mu[idx], omega=omega[idx], gamma=float(gam.value[idx]),
                         status_gamma=STATUS_NAMES[int(gam.status[idx])],
                         status_order2=STATUS_NAMES[int(r2.status[idx])],
                         status_order10=STATUS_NAMES[int(r10.status[idx])],
                         status_order10_unflagged=STATUS_NAMES[int(r10v.status[idx])],
                         status_sonine=STATUS_NAMES[int(ra.status[idx])], sonine_order=int(ra.order[idx]),
                         D2=d2[idx], D9=d9[idx], D10=d10[idx], D2_over_D10_m1_abs=diff[idx],
                         D9_over_D10_m1_abs=step[idx],
                         D2_D10_differ_gt_1pct=bool(diff[idx] > 0.01) if np.isfinite(diff[idx]) else "",
                         rounding_estimate_D10=float(r10.diagnostics.get("rounding")[idx]),
                         rounding_estimate_D10_raw=float(err10[idx]),
                         D10_mpmath=dmp[idx], float_rel_err_D10=err[idx],
                         float_digits_lost=(math.log10(max(err[idx], 1e-300) / np.finfo(float).eps)
                                            if np.isfinite(err[idx]) else math.nan),
                         estimate_bounds_actual=(bool(err[idx] <= est[idx]) if np.isfinite(err[idx]) else ""),
                         mp_guard_digits=guard[idx]))
    res = dict(name=name, X=X, Y=Y, st2=np.asarray(r2.status), st10=np.asarray(r10.status),
               sta=np.asarray(ra.status), order=np.asarray(ra.order), diff=diff, err=err,
               est=est, rows=rows, t_mp=t_mp, n_mp=n_mp, d2=d2, d10=d10,
               st10v=np.asarray(r10v.status), gam_st=np.asarray(gam.status), step=step)
    return res


TITLE_WIDTH = 55


def map_axes(ax, title, xlabel, ylabel, ylog):
    """The common dress of a stability-map panel: log μ, optional log y, labels."""
    ax.set_xscale("log")
    if ylog:
        ax.set_yscale("log")
    # a third of a 17-inch figure holds ~55 characters at 10 pt: longer titles ran into their neighbours
    ax.set_title(textwrap.fill(title, TITLE_WIDTH), fontsize=10)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)


def status_panel(ax, X, Y, st, title, xlabel, ylabel, ylog):
    codes = sorted(STATUS_NAMES)
    cmap = ListedColormap([STATUS_COLORS[c] for c in codes])
    norm = BoundaryNorm(np.arange(-0.5, len(codes) + 0.5), len(codes))
    ax.pcolormesh(X, Y, st, cmap=cmap, norm=norm, shading="nearest")
    map_axes(ax, title, xlabel, ylabel, ylog)
    present = sorted(set(np.unique(st).tolist()))
    ax.legend(handles=[Patch(color=STATUS_COLORS[c], label=STATUS_NAMES[c]) for c in present],
              fontsize=7, loc="lower left", framealpha=0.85)


METHOD_COLORS = {"D[1]": "#c6dbef", "D[2]": "#6baed6", "D[N]": "#2171b5", "D[N] hcs_order=M": "#08306b",
                 "exact": "#fd8d3c",
                 "exact, .error > rtol (ABOVE_RTOL)": "#a63603"}
CHART_RTOLS = (1e-2, 1e-4)


def method_panel(ax, X, Y, auto, title, xlabel, ylabel, ylog):
    """Which model order="auto" returned at each point; where it has no value, its status."""
    labels = list(METHOD_COLORS)
    fails = sorted(set(int(c) for c in np.unique(auto["status"][~auto["fin"]])))
    colors = [METHOD_COLORS[m] for m in labels] + [STATUS_COLORS.get(c, "#e7298a") if c != td.EXACT_UNRESOLVED
                                                   else "#636363" for c in fails]
    code = np.full(X.shape, np.nan)
    above = auto["status"] == td.ABOVE_RTOL
    for k, m in enumerate(labels[:-1]):
        code[auto["fin"] & (auto["method"] == m) & ~above] = k
    code[auto["fin"] & above] = len(labels) - 1
    for k, c in enumerate(fails):
        code[~auto["fin"] & (auto["status"] == c)] = len(labels) + k
    cmap = ListedColormap(colors)
    norm = BoundaryNorm(np.arange(-0.5, len(colors) + 0.5), len(colors))
    ax.pcolormesh(X, Y, code, cmap=cmap, norm=norm, shading="nearest")
    map_axes(ax, title, xlabel, ylabel, ylog)
    present = set(np.unique(code[np.isfinite(code)]).astype(int).tolist())
    names = labels + [f"NaN: {STATUS_NAMES[c]}" for c in fails]
    ax.legend(handles=[Patch(color=colors[k], label=names[k]) for k in sorted(present)],
              fontsize=7, loc="lower left", framealpha=0.85)


def plot_stability(a, res, ylabel, ylog, fixed):
    X, Y = res["X"], res["Y"]
    fig, axes = plt.subplots(3, 3, figsize=(17, 15))
    status_panel(axes[0, 0], X, Y, res["st2"], "status, order 2 (closed form)", "μ = m1/m2", ylabel, ylog)
    status_panel(axes[0, 1], X, Y, res["st10"], "status, order 10 (float_rtol 1e-8)", "μ = m1/m2", ylabel, ylog)
    status_panel(axes[0, 2], X, Y, res["sta"], "status, order 'sonine' (converged order, rtol 1e-6)",
                 "μ = m1/m2", ylabel, ylog)
    ax = axes[1, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        L = np.log10(res["diff"])
    L = np.where(np.isfinite(L), L, np.nan)
    cs = ax.contourf(X, Y, np.clip(L, -8, 0), levels=np.arange(-8, 0.5, 0.5), cmap="viridis", extend="both")
    fig.colorbar(cs, ax=ax, label="log10 |D[2]/D[10] − 1|")
    if np.nanmax(L) > -2:
        ax.contour(X, Y, L, levels=[-2], colors="r", linewidths=1.5)
    map_axes(ax, "|D[2]/D[10] − 1| (red: 1 %); blank: no D[2] or D[10]", "μ = m1/m2", ylabel, ylog)
    ax = axes[1, 1]
    om = np.where(res["sta"] == td.OK, res["order"], np.nan)
    pm = ax.pcolormesh(X, Y, om, cmap="plasma", vmin=1, vmax=10, shading="nearest")
    fig.colorbar(pm, ax=ax, label="converged order used (OK points)")
    map_axes(ax, "order chosen by 'sonine' (white: not OK)", "μ = m1/m2", ylabel, ylog)
    ax = axes[1, 2]
    ok = np.isfinite(res["err"])
    E = np.log10(np.maximum(res["err"], 1e-18))
    sc = ax.scatter(X[ok], Y[ok], c=E[ok], cmap="magma_r", vmin=-17, vmax=-6, s=60, marker="s")
    worse = ok & (res["err"] > res["est"])
    ax.scatter(X[worse], Y[worse], facecolors="none", edgecolors="c", s=110, lw=1.5,
               label="actual > estimate")
    fig.colorbar(sc, ax=ax, label="log10 |D[10]_float64 / D[10]_mpmath − 1| (0 drawn at 1e-18)")
    map_axes(ax, "float64 error of D[10] against 50-digit mpmath (sub-grid)", "μ = m1/m2", ylabel, ylog)
    if worse.any():
        ax.legend(fontsize=7, loc="lower left")
    auto = res.get("auto", {})
    for k, rtol in enumerate(CHART_RTOLS):
        if rtol in auto:
            A = auto[rtol]
            method_panel(axes[2, k], X, Y, A, f"order='auto', rtol {rtol:g}: the model returned "
                         f"(finite at {100 * A['coverage']:.1f} % of the points with an exact D; "
                         f"honest at {100 * A['honesty']:.1f} %)", "μ = m1/m2", ylabel, ylog)
    rtol = CHART_RTOLS[-1]
    ax = axes[2, 2]
    if rtol in auto:
        A = auto[rtol]
        with np.errstate(divide="ignore", invalid="ignore"):
            q = np.log10(np.where(A["both"], np.maximum(A["actual"], 1e-17) / A["error"], np.nan))  # reference error aside
        pm = ax.pcolormesh(X, Y, q, cmap="RdBu_r", vmin=-4, vmax=4, shading="nearest")
        fig.colorbar(pm, ax=ax, label="log10 (actual error / estimated error)")
        bad = A["both"] & ~A["honest"]
        if bad.any():
            ax.scatter(X[bad], Y[bad], facecolors="none", edgecolors="k", s=60, lw=1.2,
                       label=f"actual > estimate ({bad.sum()})")
            ax.legend(fontsize=7, loc="lower left")
        map_axes(ax, f"order='auto', rtol {rtol:g}: actual error against the exact reference over "
                 f".error (red > 0: dishonest); blank: no reference", "μ = m1/m2", ylabel, ylog)
    for ax in axes[2]:
        if "mu_c_est" in res:
            ax.plot(res["mu_c_est"][0], res["mu_c_est"][1], "k--", lw=1, label="Maxwellian μ_c estimate")
        if "mu_c_table" in res:
            ax.plot(res["mu_c_table"][0], res["mu_c_table"][1], "k-", lw=1, label="located μ_c (table)")
        ax.set_xlim(X.min(), X.max())
        ax.set_ylim(Y.min(), Y.max())
    fig.suptitle(f"Where methods fail, and what order='auto' picks: {fixed}")
    fig.tight_layout(rect=(0, 0, 1, 0.975))        # the suptitle above the top row's titles
    path = a.out / f"sonine_stability_{res['name']}.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"# wrote {path}")


def plot_float_error(a, results):
    fig, ax = plt.subplots(figsize=(6.5, 5.5))
    for res, mk in zip(results, ("o", "s")):
        ok = np.isfinite(res["err"])
        ax.scatter(np.maximum(res["est"][ok], 1e-18), np.maximum(res["err"][ok], 1e-18), marker=mk, s=18,
                   alpha=0.7, label=res["name"])
    lo, hi = 1e-18, 1e-4
    ax.plot([lo, hi], [lo, hi], "k-", lw=0.8, label="actual = estimate")
    ax.axvline(1e-8, color="r", ls=":", lw=0.8, label="float_rtol 1e-8 (FLOAT_LOSS)")
    ax.axhline(np.finfo(float).eps, color="0.5", ls=":", lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("Result.diagnostics['rounding'] (API estimate) of D[10]")
    ax.set_ylabel("actual |D[10]_float64 / D[10]_mpmath − 1| (0 at 1e-18)")
    ax.set_title("Does the rounding estimate bound the actual error?", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = a.out / "sonine_float_error.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"# wrote {path}")


def summarize(res, xname, xs, ylab, ys):
    print(f"\n### {res['name']}: {res['st2'].size} grid points ({len(xs)} μ × {len(ys)} {ylab})")
    for key, lab in (("st2", "order 2"), ("st10", "order 10"), ("sta", "sonine")):
        fr = status_fractions(res[key])
        print(f"  {lab:<9}: " + ", ".join(f"{k} {100 * v:.1f} %" for k, v in sorted(fr.items(), key=lambda t: -t[1])))
    # where: per status, the region
    for key, lab in (("st2", "order 2"), ("st10", "order 10"), ("sta", "sonine")):
        st = res[key]
        for code in sorted(set(np.unique(st).tolist()) - {td.OK}):
            m = st == code
            ii, jj = np.nonzero(m)            # rows: y, columns: μ
            print(f"    {lab} {STATUS_NAMES[code]}: μ ∈ [{xs[jj.min()]:.3g}, {xs[jj.max()]:.3g}], "
                  f"{ylab} ∈ [{ys[ii.min()]:.3g}, {ys[ii.max()]:.3g}] ({m.sum()} points)")
    diff = res["diff"]
    big = np.isfinite(diff) & (diff > 0.01)
    fin = np.isfinite(diff)
    print(f"  |D[2]/D[10] − 1| > 1 %: {100 * big.sum() / diff.size:.1f} % of the grid "
          f"({100 * big.sum() / max(fin.sum(), 1):.1f} % of the points where both exist); max {np.nanmax(diff):.3g}")
    print(f"    {ylab} values where > 1 %, per μ:")
    for j in np.unique(np.linspace(0, len(xs) - 1, 7).round().astype(int)):
        print(f"      μ = {xs[j]:<8.3g}: {intervals(ys, big[:, j])}")
    nc = res["sta"] == td.SERIES_NOT_CONVERGED
    print(f"  sonine SERIES_NOT_CONVERGED (|D[10] − D[9]| > 1e-6 D): {100 * nc.mean():.1f} %; {ylab} values per μ:")
    for j in np.unique(np.linspace(0, len(xs) - 1, 7).round().astype(int)):
        print(f"      μ = {xs[j]:<8.3g}: {intervals(ys, nc[:, j])}")
    okm = res["sta"] == td.OK
    if okm.any():
        o = res["order"][okm]
        print(f"  sonine order on OK points: median {np.median(o):.0f}, max {o.max()}, "
              f"histogram {dict(zip(*np.unique(o, return_counts=True)))}")
    err, est = res["err"], res["est"]
    ok = np.isfinite(err)
    if ok.any():
        k = np.nanargmax(np.where(ok, err, np.nan))
        worse = ok & (err > est)
        print(f"  float64 D[10] vs mpmath on {ok.sum()} sub-grid points ({res['t_mp']:.0f} s of mpmath): "
              f"max actual {err[ok].max():.2e} ({math.log10(max(err[ok].max(), 1e-300) / np.finfo(float).eps):.1f} "
              f"digits beyond ε) at μ={xs[np.unravel_index(k, err.shape)[1]]:.3g}, {ylab}={ys[np.unravel_index(k, err.shape)[0]]:.3g}; "
              f"estimate there {est.flat[k]:.2e}; max estimate {np.nanmax(est[ok]):.2e}; "
              f"median actual/estimate {np.median(err[ok] / est[ok]):.2e}; actual > estimate at {worse.sum()} points")
        fl = ok & (res["st10"] == td.FLOAT_LOSS)
        if fl.any():
            print(f"  FLOAT_LOSS points on the sub-grid: {fl.sum()}; their actual error: max {err[fl].max():.2e}, "
                  f"median {np.median(err[fl]):.2e} (flag threshold 1e-8)")
    # OK at order 10 but D[10] far from D[9]? plausible-looking numbers
    return


def located_mu_c(alpha, alpha22, omega):
    """μ_c of the table (generated/_phase_table.py) where it applies, NaN elsewhere."""
    E = phase.table_coordinates(alpha, alpha22, omega, 0.0)
    inside = phase.in_table(alpha, alpha22, E)
    out = np.full(alpha.shape, np.nan)
    if inside.any():
        out[inside] = phase.mu_c_table(alpha[inside], E[inside])
    return out


def cmd_stability(a):
    print("\n## 3. Stability maps")
    mp = mp_reference()
    q = a.quick
    n_mu, n_al, n_om = (13, 9, 9) if q else (a.grid_mu, a.grid_alpha, a.grid_omega)
    mus = np.logspace(-3, math.log10(a.mu_max), n_mu)
    als = np.linspace(0.05, 1.0, n_al)
    oms = np.logspace(-1, 1, n_om)
    step_mu = a.sub_mu if not q else 6
    step_y = a.sub_y if not q else 4

    def submask(ny, nx):
        m = np.zeros((ny, nx), dtype=bool)
        iy = sorted(set(list(range(0, ny, step_y)) + [ny - 1]))
        ix = sorted(set(list(range(0, nx, step_mu)) + [nx - 1]))
        m[np.ix_(iy, ix)] = True
        return m

    t0 = time.perf_counter()
    MU, AL = np.meshgrid(mus, als)
    resA = stability_grid("mu_alpha", MU, AL, AL, MU, np.ones_like(MU), submask(n_al, n_mu), mp)
    print(f"#   (μ, α) grid done in {time.perf_counter() - t0:.0f} s", flush=True)
    t0 = time.perf_counter()
    MU2, OM = np.meshgrid(mus, oms)
    resB = stability_grid("mu_omega", MU2, OM, np.full_like(MU2, 0.7), MU2, OM, submask(n_om, n_mu), mp)
    print(f"#   (μ, ω) grid done in {time.perf_counter() - t0:.0f} s", flush=True)
    t0 = time.perf_counter()
    for res, al_, mu_, om_ in ((resA, AL, MU, np.ones_like(MU)), (resB, np.full_like(MU2, 0.7), MU2, OM)):
        ref = exact_reference(res["name"], al_, mu_, om_, a.out, recompute=a.recompute_exact)
        res["auto"] = auto_map(al_, mu_, om_, ref, AUTO_RTOLS if not q else CHART_RTOLS)
        res["auto_rows"] = auto_rows(al_, mu_, om_, ref, res["auto"])
    fine = np.linspace(0.05, 0.999, 400)
    resA["mu_c_est"] = (mu_c_estimate(fine, fine, 1.0), fine)
    resA["mu_c_table"] = located_mu_c(fine, fine, np.ones_like(fine)), fine
    fo = np.logspace(-1, 1, 200)
    resB["mu_c_est"] = (mu_c_estimate(0.7, 0.7, fo), fo)
    resB["mu_c_table"] = located_mu_c(np.full_like(fo, 0.7), np.full_like(fo, 0.7), fo), fo
    print(f"#   order='auto' on both maps in {time.perf_counter() - t0:.0f} s", flush=True)
    for res, ylab, ys in ((resA, "α", als), (resB, "ω", oms)):
        write_csv(a.out / f"auto_map_{res['name']}.csv", res["auto_rows"],
                  [f"code {code_version()}; order='auto' at rtol {', '.join(f'{r:g}' for r in res['auto'])} on the "
                   f"stability-map grid of sonine_stability_{res['name']}.csv; D_exact, exact_status: the exact "
                   f"reference (exact_reference_{res['name']}.csv); auto_<rtol>_actual = |D/D_exact - 1|"])
    for res, ylab, ys in ((resA, "α", als), (resB, "ω", oms)):
        hdr = [f"grid: mu logspace(1e-3, {a.mu_max:g}, {n_mu}) x " +
               (f"alpha linspace(0.05, 1, {n_al}), omega = 1" if res is resA else
                f"omega logspace(0.1, 10, {n_om}), alpha = 0.7"),
               f"code {code_version()}; statuses of tracerdiff.diffusion with the defaults (rtol 1e-6, float_rtol "
               "1e-8); D9, D10 from tracerdiff.solvers.galerkin.solve (the number behind any flag); rounding_estimate_D10 = "
               "Result.diagnostics['rounding'] of order 10 (the API's estimate), _raw the same from galerkin.solve",
               f"D10_mpmath / float_rel_err_D10 on the sub-grid (every {step_mu}th mu, every {step_y}th "
               f"{'alpha' if res is resA else 'omega'}, plus the last); float_digits_lost = log10(err / eps)"]
        write_csv(a.out / f"sonine_stability_{res['name']}.csv", res["rows"], hdr)
    plot_stability(a, resA, "α = α12 = α22", False, "(μ, α) at ω = 1")
    plot_stability(a, resB, "ω = σ1/σ2", True, "(μ, ω) at α = 0.7")
    plot_float_error(a, (resA, resB))
    summarize(resA, "μ", mus, "α", als)
    summarize(resB, "μ", mus, "ω", oms)
    for res in (resA, resB):
        print_auto(res["name"], res["auto"], " (coverage: finite where the exact D exists; honesty: "
                   f"|auto/exact − 1| ≤ .error + reference error where both exist and the reference is "
                   f"verified to {REF_TRUST:g})")
    # plausible-looking but wrong: OK with a big order-2 error, or OK order 10 where the series moves
    for res, ylab in ((resA, "α"), (resB, "ω")):
        ok2 = (res["st2"] == td.OK) & (res["st10"] == td.OK)
        bad = ok2 & (res["diff"] > 0.05)
        print(f"  [{res['name']}] order 2 OK and order 10 OK but |D[2]/D[10] − 1| > 5 %: {bad.sum()} points"
              + (f" (max {np.nanmax(res['diff'][bad]):.2f})" if bad.any() else ""))
        okd = (res["st10"] == td.OK) & (res["sta"] != td.OK)
        print(f"  [{res['name']}] order 10 returns OK where sonine is not OK: {okd.sum()} points "
              f"({100 * okd.mean():.1f} %): " + ", ".join(
                  f"{STATUS_NAMES[c]} {int(np.sum(okd & (res['sta'] == c)))}" for c in sorted(set(res['sta'][okd].tolist()))))
        for thr in (1e-3, 1e-2, 0.1):
            m = (res["st10"] == td.OK) & (res["step"] > thr)
            print(f"  [{res['name']}] order 10 OK but |D[9]/D[10] − 1| > {thr:g}: {m.sum()} points"
                  + (f"; μ ∈ [{res['X'][m].min():.3g}, {res['X'][m].max():.3g}], {ylab} ∈ "
                     f"[{res['Y'][m].min():.3g}, {res['Y'][m].max():.3g}], max {res['step'][m].max():.3g}" if m.any() else ""))
        st2bad = (res["st2"] != td.OK) & (res["st10"] == td.OK)
        st10bad = (res["st2"] == td.OK) & (res["st10"] != td.OK) & (res["st10v"] != td.OK)
        print(f"  [{res['name']}] order 2 fails but order 10 OK: {st2bad.sum()}; order 2 OK but order 10 fails "
              f"(not just FLOAT_LOSS): {st10bad.sum()}")
    return resA, resB


# ------------------------------------------------------------------------------ main
def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("what", nargs="*", help="parts to run: convergence, speed-accuracy, stability, all "
                   "(same as the flags)")
    p.add_argument("--convergence", action="store_true")
    p.add_argument("--speed-accuracy", action="store_true")
    p.add_argument("--stability", action="store_true")
    p.add_argument("--all", action="store_true")
    p.add_argument("--quick", action="store_true", help="small smoke run; output to /tmp/bench6_quick")
    p.add_argument("--out", type=Path, default=None)
    p.add_argument("--copies", type=int, default=10_000)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--dsmc-sizes", type=lambda s: [int(x) for x in s.split(",")], default=None,
                   help="comma-separated N2 (default 1000,3000,10000; quick: 400,800)")
    p.add_argument("--dsmc-replicas", type=int, default=None, help="default 3 (quick: 1)")
    p.add_argument("--reuse-dsmc", action="store_true", help="speed-accuracy: take the DSMC rows from the "
                   "committed sonine_speed_accuracy.csv instead of running DSMC (the chart then takes minutes)")
    p.add_argument("--recompute-exact", action="store_true", help="stability: recompute the exact reference "
                   "(else read from results/exact_reference_*.csv when its grid matches)")
    p.add_argument("--grid-mu", type=int, default=43, help="μ points (default: six per decade to --mu-max)")
    p.add_argument("--mu-max", type=float, default=1e4)
    p.add_argument("--grid-alpha", type=int, default=39)
    p.add_argument("--grid-omega", type=int, default=33)
    p.add_argument("--sub-mu", type=int, default=3, help="mpmath sub-grid: every k-th μ")
    p.add_argument("--sub-y", type=int, default=4, help="mpmath sub-grid: every k-th α / ω")
    a = p.parse_args(argv)
    parts = set(a.what)
    unknown = parts - {"convergence", "speed-accuracy", "stability", "all"}
    if unknown:
        p.error(f"unknown part(s) {sorted(unknown)}")
    for flag, name in ((a.convergence, "convergence"), (a.speed_accuracy, "speed-accuracy"),
                       (a.stability, "stability"), (a.all, "all")):
        if flag:
            parts.add(name)
    if not parts:
        p.error("say what to run: --convergence, --speed-accuracy, --stability or --all")
    if "all" in parts:
        parts = {"convergence", "speed-accuracy", "stability"}
    if a.out is None:
        a.out = Path("/tmp/bench6_quick") if a.quick else OUT
    a.out.mkdir(parents=True, exist_ok=True)
    if a.dsmc_sizes is None:
        a.dsmc_sizes = [400, 800] if a.quick else [1000, 3000, 10000]
    if a.dsmc_replicas is None:
        a.dsmc_replicas = 1 if a.quick else 3
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"# code {code_version()}; status codes {STATUS_NAMES}")
    print(f"# bench_sonine: parts {sorted(parts)}{' (quick)' if a.quick else ''}; N_MAX = {N_MAX}; numpy "
          f"{np.__version__}, python {platform.python_version()}, {os.cpu_count()} cpus, load {load:.2f}; "
          f"output {a.out}")
    t0 = time.perf_counter()
    if "convergence" in parts:
        cmd_convergence(a)
    if "speed-accuracy" in parts:
        cmd_speed(a)
    if "stability" in parts:
        cmd_stability(a)
    print(f"\n# total wall {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()

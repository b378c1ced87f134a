"""The constants of order="auto"'s error model for hard disks, measured on the 2-D exact solver.

  python benchmarks/auto2d_calibrate.py [--seed 210]

Reads results/auto2d_sample_<seed>.csv (benchmarks/auto2d_sample.py: the 2-D exact solver at
default rtol on random points, α ∈ [0.05, 1], μ ∈ [1e-3, 1e3], ω ∈ [0.1, 10]) and prints:

1. The truncation estimates of auto's Sonine rungs (api/auto.py: D[1] 2|D[2] − D[1]|/D[2],
   D[2] 3|D[3] − D[2]|/D[3], D[N] 10 × its last correction) against the actual error at the elastic
   points of a μ sweep (α = 1: the first-Sonine reference state is exact there, c1 = c2 = 0, so the
   whole error is truncation).
2. The reference-state constants (models.ErrorModel c1, c2, mu_c, gas_light, gas_heavy): at every
   sample point where the exact solver answers (OK, SLOW_RELAXATION) and the first-Sonine state
   is not ordered, the part of each rung's actual error |D/D_exact − 1| that its truncation
   estimate and the exact solver's two-grid error leave, `need` (the rungs D[1], D[2], and the
   converged D[N] at rtol 1e-3, 1e-4, 1e-5, 1e-7 — auto's rtol/10 at rtol 1e-2 … 1e-6); the
   estimate R = Σ C_k f_k (f_k the terms of models.reference_error, linear in the constants) must
   be ≥ need at every point with need ≤ NEED_MAX (the regime where a rung could be picked at
   rtol ≤ 1e-2).  Among such envelopes the one with the smallest mean log R: each constant in turn
   lowered to the least value that keeps the cover given the others, from many random starts
   (seeded), the best kept, then rounded up to two significant figures.  Printed: the constants,
   the points that bind them, and the points with need > NEED_MAX whose R is below 1e-2 (those
   would be picked wrongly; must be none).
3. The default accuracy check's thresholds (models.ErrorModel flag_d1, flag_dn): per order 1, 2,
   10, "sonine" the smallest `sonine_error` (with the constants of 2.) at an OK value more than
   10 % off the exact solver; the thresholds are the smaller of those / 1.2 (3-D's margin), D[1]
   and the rest apart as in 3-D.
"""
import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import tracerdiff as td                                   # noqa: E402
from tracerdiff import reference                          # noqa: E402
from tracerdiff.api import models                         # noqa: E402
from tracerdiff.status import OK, SLOW_RELAXATION         # noqa: E402
from tracerdiff.validate import points                    # noqa: E402
import auto2d_sample                                      # noqa: E402

NEED_MAX = 0.05
MARGINS = (1.0, 1.25, 1.5, 2.0, 3.0)
CV_COVER = 0.995
FLOAT_RTOL = 1e-6
UNIT = np.eye(5)


def truncation_check():
    print("1. truncation estimates at α = 1 (25 μ from 1e-3 to 1e3, ω = 1): max actual / estimate "
          "where the actual error is above 1e-8 (the exact solver's noise)")
    mus = 10 ** np.linspace(-3, 3, 25)
    ex = td.diffusion(1.0, mus, 1.0, order="exact", dim=2)
    D = [np.asarray(td.diffusion(1.0, mus, 1.0, order=N, dim=2)) for N in (1, 2, 3)]
    act1, act2 = np.abs(D[0] / ex - 1), np.abs(D[1] / ex - 1)
    rows = [("D[1]: 2|D2−D1|/D2", act1, 2 * np.abs(D[1] - D[0]) / D[1]),
            ("D[2]: 3|D3−D2|/D3", act2, 3 * np.abs(D[2] - D[1]) / D[2]),
            ("D[2] flag: |D2−D1|/D2", act2, np.abs(D[1] - D[0]) / D[1])]
    for rt in (1e-3, 1e-4, 1e-5, 1e-7):
        r = td.diffusion(1.0, mus, 1.0, order="sonine", rtol=rt, dim=2, full_output=True)
        rows.append((f"D[N] rtol {rt:g}: 10 × corr", np.abs(np.asarray(r.value) / ex - 1), 10 * np.asarray(r.error)))
    for name, act, est in rows:
        k = np.isfinite(act) & np.isfinite(est) & (act > 1e-8)
        q = act[k] / est[k]
        i = np.argmax(q)
        print(f"   {name:<26} max {q[i]:.2f} at μ = {mus[k][i]:.3g} ({int(k.sum())} points)")


def data(seed):
    d = auto2d_sample.load(seed)
    ans = np.isfinite(d["dstar_exact"]) & np.isin(d["status"].astype(int), (OK, SLOW_RELAXATION))
    pts = points(d["alpha"], d["mu"], d["omega"], None, 0.0, 2)
    return d, ans, pts


def needs(d, ans, pts):
    """need per point (max over the rungs, −inf where none applies) and the feature matrix."""
    st = reference.build(pts, 1, check_ordered=True, mark=False)
    dex, xerr = d["dstar_exact"], np.nan_to_num(d["error"])
    d1 = models.sonine_d(pts, 1, st, 1e-6, FLOAT_RTOL)
    d2 = models.sonine_d(pts, 2, st, 1e-6, FLOAT_RTOL)
    d3 = models.sonine_d(pts, 3, st, 1e-6, FLOAT_RTOL)
    ok2 = (d2.status == OK) & (d3.status == OK)
    rungs = [(d1.value, d1.status == OK, 2 * np.abs(d2.value - d1.value) / np.abs(d2.value)),
             (d2.value, ok2, 3 * np.abs(d3.value - d2.value) / np.abs(d3.value))]
    for rt in (1e-3, 1e-4, 1e-5, 1e-7):
        dn = models.sonine_d(pts, "sonine", st, rt, FLOAT_RTOL)
        rungs.append((dn.value, dn.status == OK, 10 * dn.diagnostics["correction"]))
    live = ans & ~st.ordered & (st.status == OK)
    need = np.full(pts.size, -np.inf)
    for v, ok, t in rungs:
        k = live & ok & np.isfinite(t)
        need[k] = np.maximum(need[k], np.abs(v[k] / dex[k] - 1) - t[k] - xerr[k])
    F = np.column_stack([models.reference_error(pts, st, models.ErrorModel(*u, 0.0, 0.0)) for u in UNIT])
    return need, F, live, st


def fit(need, F, live, seed=0, starts=400, margin=1.0):
    k = live & np.isfinite(need) & (need > 0) & (need <= NEED_MAX)
    Fk, nk = F[k], margin * need[k]
    obj_pts = live & np.all(np.isfinite(F), axis=1)
    rng = np.random.default_rng(seed)
    best = None
    for _ in range(starts):
        C = 10 ** rng.uniform(0, 2, 5)           # covering starts, then shrink
        C *= max(1.0, np.max(nk / np.maximum(Fk @ C, 1e-300)))
        for _ in range(6):
            for j in rng.permutation(5):
                rest = Fk @ C - Fk[:, j] * C[j]
                with np.errstate(divide="ignore", invalid="ignore"):
                    lo = np.where(Fk[:, j] > 0, (nk - rest) / Fk[:, j], np.where(nk > rest, np.inf, 0.0))
                C[j] = max(0.0, np.max(lo))
        R = F[obj_pts] @ C
        obj = np.mean(np.log(np.maximum(R, 1e-300)))
        if best is None or obj < best[0]:
            best = (obj, C.copy())
    return best[1], k


def cross_validate(need, F, live, folds=5):
    """The smallest margin (cover margin × need) whose envelope, fitted on 4/5 of the points,
    covers the need at ≥ CV_COVER of the left-out points with need > 0 in every fold's union."""
    k = np.nonzero(live & np.isfinite(need) & (need > 0) & (need <= NEED_MAX))[0]
    fold = np.random.default_rng(1).permutation(k.size) % folds
    print(f"   {folds}-fold cross-validation of the cover margin ({k.size} points with 0 < need ≤ {NEED_MAX}):")
    for margin in MARGINS:
        hit = np.zeros(k.size, dtype=bool)
        small = np.zeros(k.size, dtype=bool)
        for f in range(folds):
            train = np.zeros_like(live)
            train[k[fold != f]] = True
            C, _ = fit(need, F, train, starts=100, margin=margin)
            R = F[k[fold == f]] @ C
            hit[fold == f] = R >= need[k[fold == f]]
            small[fold == f] = R <= 1e-2
        print(f"     margin {margin:g}: left-out points covered {hit.mean():.2%}; among those with R ≤ 1e-2 "
              f"{hit[small].mean() if small.any() else np.nan:.2%} of {int(small.sum())}")
        if hit.mean() >= CV_COVER:
            return margin
    return MARGINS[-1]


def round_up(x):
    """Two significant figures, up; a constant below 1e-6 (the fit's zero: that term is not
    needed to cover the sample) is 0."""
    if x < 1e-6:
        return 0.0
    e = np.floor(np.log10(x)) - 1
    return float(np.ceil(x / 10 ** e) * 10 ** e)


def thresholds(d, ans, pts, model):
    print("\n3. the default check: smallest estimate (sonine_error, constants of 2.) at an OK value "
          "> 10 % off the exact solver")
    dex = d["dstar_exact"]
    st = reference.build(pts, 1, check_ordered=True, mark=False)
    out = {}
    for order in (1, 2, 10, "sonine"):
        f = models.mark_ordered(models.sonine_d(pts, order, st, 1e-6, FLOAT_RTOL))
        e = models.sonine_error(pts, order, f, 1e-6, FLOAT_RTOL, model)
        ok = (f.status == OK) & ans
        err = np.abs(f.value / dex - 1)
        bad = ok & (err > 0.1)
        lo = np.min(e[bad]) if bad.any() else np.inf
        out[order] = lo
        good = ok & (err < 0.03)
        print(f"   {order!s:<7} OK {int(ok.sum()):4d}, > 10 % off {int(bad.sum()):3d}, smallest estimate there "
              f"{lo:.3f}; OK within 3 % with an estimate above 0.12 / 0.15: {int((good & (e > 0.12)).sum())} / "
              f"{int((good & (e > 0.15)).sum())}")
        for i in np.nonzero(bad & (e < 0.3))[0][:4]:
            print(f"      α={pts.alpha[i]:.4f} μ={pts.mu[i]:.4g} ω={pts.omega[i]:.3g} actual {err[i]:.3f} "
                  f"estimate {e[i]:.3f}")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=auto2d_sample.CALIBRATION_SEED)
    args = ap.parse_args()
    truncation_check()
    d, ans, pts = data(args.seed)
    need, F, live, st = needs(d, ans, pts)
    print(f"\n2. reference-state constants on auto2d_sample_{args.seed}.csv: {pts.size} points, the exact solver "
          f"answers at {int(ans.sum())}, not ordered with a first-Sonine state at {int(live.sum())}")
    margin = cross_validate(need, F, live)
    C, used = fit(need, F, live, margin=margin)
    print(f"   margin {margin:g}; the envelope fitted on all the points:")
    Cr = np.array([round_up(c) for c in C])
    names = ("c1", "c2", "mu_c", "gas_light", "gas_heavy")
    print(f"   cover required at {int(used.sum())} points (0 < need ≤ {NEED_MAX})")
    print("   fitted:  " + ", ".join(f"{n} {c:.4g}" for n, c in zip(names, C)))
    print("   rounded: " + ", ".join(f"{n} {c:.2g}" for n, c in zip(names, Cr)))
    R = F @ Cr
    tight = np.nonzero(used & (need >= 0.9 * R))[0]
    for i in tight[:8]:
        print(f"     binding: α={pts.alpha[i]:.4f} μ={pts.mu[i]:.4g} ω={pts.omega[i]:.3g} need {need[i]:.2e} "
              f"R {R[i]:.2e} (|c1| {F[i, 0]:.3g}, |c2| {F[i, 1]:.3g}, (μ/μc)⁴ {F[i, 2]:.2g}, |Δc2| {F[i, 3]:.2g})")
    wrong = live & (need > NEED_MAX) & (R < 1e-2)
    print(f"   need > {NEED_MAX} with R < 1e-2 (would be picked wrongly): {int(wrong.sum())}")
    for i in np.nonzero(wrong)[0][:5]:
        print(f"     α={pts.alpha[i]:.4f} μ={pts.mu[i]:.4g} ω={pts.omega[i]:.3g} need {need[i]:.2e} R {R[i]:.2e}")
    m3 = models.ERROR_MODELS[3]
    R3 = F @ np.array([m3.c1, m3.c2, m3.mu_c, m3.gas_light, m3.gas_heavy])
    k = live & np.isfinite(need) & (need > 0) & (need <= NEED_MAX)
    print(f"   for comparison, the spheres' constants cover {np.mean(R3[k] >= need[k]):.1%} of those points, the "
          f"fitted ones {np.mean(R[k] >= need[k]):.1%}; median R: spheres' {np.median(R3[live]):.2e}, "
          f"fitted {np.median(R[live]):.2e}")
    model = models.ErrorModel(*Cr, 0.0, 0.0)
    lo = thresholds(d, ans, pts, model)
    t1 = lo[1] / 1.2
    tn = min(lo[k] for k in (2, 10, "sonine")) / 1.2
    print(f"   thresholds (/1.2, rounded down to 2 digits): flag_d1 {np.floor(t1 * 100 + 1e-9) / 100:.2f}, "
          f"flag_dn {np.floor(tn * 100 + 1e-9) / 100:.2f}")


if __name__ == "__main__":
    main()

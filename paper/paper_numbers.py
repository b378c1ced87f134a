"""Every number and checkable claim of Secs. IV–V, recomputed: ``python -m paper.paper_numbers``.

Writes ``docs/paper_numbers.json`` (a list of objects with keys claim, paper, ours, holds,
note) and ``docs/paper_numbers.md`` (the same as a table) from `tracerdiff` and the committed
DSMC data in ``docs/data`` (``python -m paper.campaign``).  Nothing is typed in: every "ours"
is computed here, and ``holds`` is decided by the rule stated in the row's note.

The Lorentz-gas row uses the exact sequence of derive.reference, independent of `tracerdiff`: for an elastic light
impurity among fixed hard-sphere scatterers the collision operator acting on the vector
part of the distribution is a pure loss term with rate ν(v) = n2 π σ12² v (isotropic
scattering: the transport cross-section equals the total one), so the Chapman–Enskog
equation ν(v) A(v) = −f_M(v) v is solved exactly by A = −f_M v/ν(v):

    D_exact ∝ ⟨v²/ν(v)⟩/3,       D[k] ∝ bᵀ M⁻¹ b / 3 (Galerkin on v S_k, D[k]/D[1] = lorentz_sequence(k))
    M_ij = ⟨φ_i · ν φ_j⟩,  b_i = ⟨φ_i · v⟩,   ⟨·⟩ over the Maxwellian (m1 = T = 1).

The moments are Gamma functions, so D_exact/D[1] = ⟨v⟩⟨v³⟩/⟨v²⟩² = 32/(9π) exactly.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

from dsmc.estimates import DILUTE_COLLISION_RATE

import tracerdiff as td

from . import campaign, ratio

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
COLL_PER_TAU = DILUTE_COLLISION_RATE   # gas collisions per particle per unit τ (dilute Maxwellian)


# ------------------------------------------------------------------------------ helpers
def plateau_entry(tau, y, err, plateau, plateau_err, k=3.0, smooth=5):
    """First τ from which D(τ) stays within k combined standard errors of the plateau.

    D(τ) and its error are first averaged over `smooth` consecutive points (5 × 0.2 = 1 τ;
    the errors are averaged, not divided by √smooth, since neighbours are correlated); the
    combined error is √(err² + plateau_err²).  k = 3 and the smoothing keep the late-window
    noise excursions (the series is correlated in τ) from deciding instead of the transient.
    Returns the τ of the first raw point of the first qualifying average; None when the
    last average is outside.
    """
    tau, y, err = (np.asarray(v, float) for v in (tau, y, err))
    w = max(1, min(int(smooth), len(tau)))
    ker = np.ones(w) / w
    ys, es = np.convolve(y, ker, mode="valid"), np.convolve(err, ker, mode="valid")
    inside = np.abs(ys - plateau) <= k * np.sqrt(es ** 2 + plateau_err ** 2)
    if not inside[-1]:
        return None
    out = np.nonzero(~inside)[0]
    i = 0 if out.size == 0 else out[-1] + 1
    return float(tau[i])


def root(fv, a, b, tol=1e-12, n=64):
    """Root of the vectorized fv on [a, b] (one sign change required): repeated grid bracketing,
    n points per pass (the kernels are fast on arrays, slow per scalar call)."""
    fa, fb = float(fv(np.array([a]))[0]), float(fv(np.array([b]))[0])
    if not fa * fb <= 0:
        raise ValueError(f"no sign change on [{a}, {b}]: f = {fa}, {fb}")
    while b - a > tol * max(1.0, abs(a)):
        x = np.linspace(a, b, n)
        y = np.asarray(fv(x), float)
        i = np.nonzero(np.sign(y[1:]) != np.sign(y[:-1]))[0]
        if i.size == 0:
            break
        a, b = x[i[0]], x[i[0] + 1]
    return 0.5 * (a + b)


def lorentz_ratios(order_max=3):
    """D[k]/D_exact for the elastic hard-sphere Lorentz gas, k = 1..order_max:
    D[k]/D[1] from the exact sequence of derive.reference, D[1]/D_exact = 9π/32."""
    from derive.reference import lorentz_sequence
    return {K: float(lorentz_sequence(K)) * 9 * math.pi / 32 for K in range(1, order_max + 1)}


def _load(mu, om, a, phi=0.0, data=campaign.DATA):
    return campaign.load(mu, om, a, phi, data)


def _row(claim, paper, ours, holds, note):
    return {"claim": claim, "paper": paper, "ours": ours, "holds": bool(holds), "note": note}


def _missing(claim, paper, files):
    return _row(claim, paper, "DSMC data missing", False, "not computed: missing " + ", ".join(files))


# ------------------------------------------------------------------------------ the rows
def rows(data=campaign.DATA) -> list[dict]:
    data = Path(data)
    R = []

    # --- Λ at α = 1 -----------------------------------------------------------------------
    for mu, om, paper, digits in ((0.125, 0.5, "1.069", 3), (8.0, 2.0, "1.00049", 5)):
        lam = float(td.Lambda(1.0, mu, om))
        R.append(_row(f"Λ = D[2]/D[1] at α = 1, μ = {mu:g}, ω = {om:g}", f"≈ {paper}", f"{lam:.6f}",
                      round(lam, digits) == float(paper),
                      f"tracerdiff.Lambda; holds if it rounds to the printed {digits} decimals "
                      f"(elastic closed form (3.23): (30μ²+16μ+13)/(30μ²+16μ+12))"))

    # --- γ ≈ 2.35 at μ = 8, ω = 2, α = 0.8 --------------------------------------------------
    gam08 = float(td.temperature_ratio(0.8, 8, 2))
    a235 = root(lambda a: td.temperature_ratio(a, 8, 2) - 2.35, 0.2, 0.8)
    sim = ""
    for a in (0.8, 0.5):
        d = _load(8, 2, a, data=data)
        sim += (f"; DSMC at α = {a:g}: γ = {d['gamma']:.4f} ± {d['gamma_err']:.4f} (theory "
                f"{float(td.temperature_ratio(a, 8, 2)):.4f})" if d else f"; DSMC run at α = {a:g} missing")
    R.append(_row("γ = T1/T for μ = 8, ω = 2, α = 0.8 (Sec. V)", "≈ 2.35", f"{gam08:.4f}",
                  abs(gam08 - 2.35) < 0.005,
                  f"off by {gam08 - 2.35:+.3f} ({100 * (gam08 / 2.35 - 1):+.0f}%); our γ reaches 2.35 only at "
                  f"α = {a235:.4f} (root of temperature_ratio − 2.35){sim}"))

    # --- self-diffusion at α = 0.5: D[1], D[2] vs simulation ----------------------------------
    d = _load(1, 1, 0.5, data=data)
    for order, paper in ((1, 4.7), (2, 1.2)):
        claim = f"self-diffusion μ = ω = 1, α = 0.5: D[{order}] differs from simulation by"
        if d is None or d.get("D_star") is None:
            R.append(_missing(claim, f"{paper}%", [campaign.data_file(1, 1, 0.5).name]))
            continue
        th = float(td.diffusion(0.5, 1, 1, order=order, check_accuracy=False))   # the paper's truncated values
        dev = 100 * (th / d["D_star"] - 1)
        err = 100 * th / d["D_star"] * d["D_star_err"] / d["D_star"]
        R.append(_row(claim, f"{paper}%", f"{dev:+.2f}% ± {err:.2f}%", abs(abs(dev) - paper) <= 2 * err + 0.05,
                      f"100·(D[{order}]/D_DSMC − 1), ± 1 s.e. of our DSMC (N2={d['gas']}, N1={d['impurities']}, "
                      f"{d['replicas_used']} replicas); holds if |ours| is within 2 s.e. (+ rounding) of the printed value"))

    # --- D[2] > D[1] iff μ ≲ 0.45 (α = 0.7, ω = 1) ---------------------------------------------
    f = lambda m: td.Lambda(0.7, m, 1.0) - 1.0
    grid = np.geomspace(0.02, 50, 400)
    vals = f(grid)
    ok = np.isfinite(vals)
    mu_max = grid[ok].max()
    gv, vv = grid[ok], vals[ok]
    crossings = np.nonzero(np.sign(vv[1:]) != np.sign(vv[:-1]))[0]
    roots = [root(f, gv[i], gv[i + 1]) for i in crossings]
    in_fig = [r for r in roots if r <= 5.0]
    mu_star = in_fig[0] if in_fig else float("nan")
    rest = [r for r in roots if r > 5.0]
    R.append(_row("D[2] > D[1] iff μ ≲ 0.45 (α = 0.7, ω = 1)", "μ ≲ 0.45", f"μ* = {mu_star:.4f}",
                  len(in_fig) == 1 and vv[0] > 0 and float(f(np.array([5.0]))[0]) < 0 and abs(mu_star - 0.45) <= 0.05,
                  f"root of tracerdiff.Lambda(0.7, μ, 1) − 1 (grid bracketing); one crossing for μ ∈ [0.02, 5] "
                  f"(Fig. 5's range), Λ > 1 below, < 1 above; holds if single there and within 0.05 of 0.45 (≲)"
                  + (f". Beyond Fig. 5: Λ crosses 1 again at μ = {', '.join(f'{r:.3f}' for r in rest)} and grows "
                     f"as the determinant of (a11) heads to 0; no second-Sonine solution above μ ≈ {mu_max:.3g}"
                     if rest else "")))

    # --- Lorentz gas -------------------------------------------------------------------------
    lr = lorentz_ratios(3)
    lam0 = float(td.Lambda(1.0, 1e-9, 1.0))
    s = 1.0                                          # ω = 1: σ12/σ2 = 1
    dstar_exact = (1 / s ** 2) * 2 / (3 * math.pi ** 1.5 * math.sqrt(1e-9))
    k1 = dstar_exact / float(td.D0_1(1e-9, 1.0))     # D_exact/D[1] from the kernels
    for order, paper, ours_ratio in ((1, 13, k1), (2, 5, k1 / lam0)):
        off_son = 100 * (ours_ratio - 1)                 # (D_exact − D[k]) / D[k]
        off_ex = 100 * (1 - 1 / ours_ratio)              # (D_exact − D[k]) / D_exact
        R.append(_row(f"elastic Lorentz gas (μ → 0): D[{order}] differs from the exact D by",
                      f"{paper}%", f"{off_son:.2f}% of D[{order}] ({off_ex:.2f}% of D_exact)",
                      round(off_son) == paper or round(off_ex) == paper,
                      (f"D_exact/D[1] = 32/(9π) = {32 / (9 * math.pi):.6f} (derived here: ⟨v⟩⟨v³⟩/⟨v²⟩²); "
                       f"kernels: D*_exact/D0_1(μ=1e-9) = {k1:.6f}" if order == 1 else
                       f"Λ(α=1, μ→0) = {lam0:.6f} (13/12 = {13 / 12:.6f}); our own Galerkin on the Lorentz "
                       f"operator gives D[2]/D[1] = {lr[2] / lr[1]:.6f}, D[3]/D_exact = {lr[3]:.4f}; "
                       f"{off_son:.2f}% rounds to {round(off_son)}%, not 5%")
                      + "; holds if either convention rounds to the printed integer"))

    # --- Fig. 3: plateau after about five collisions per particle -----------------------------
    ent = []
    miss = []
    for a in (0.7, 0.8, 0.9):
        d = _load(2, 1, a, data=data)
        sf = campaign.series_file(2, 1, a, data)
        if d is None or not sf.exists():
            miss.append(sf.name)
            continue
        rr = list(csv.DictReader(open(sf)))
        t = np.array([float(r["tau"]) for r in rr])
        y = np.array([float(r["D_over_D01"]) for r in rr])
        e = np.array([float(r["D_over_D01_err"]) for r in rr])
        te = plateau_entry(t, y, e, d["D_over_D01"], d["D_over_D01_err"])
        ent.append((a, te, float(np.interp(5.0 / COLL_PER_TAU, t, y)) / d["D_over_D01"]))
    claim = "Fig. 3: D(τ)/D0[1] reaches its plateau after each gas particle has collided about five times"
    if miss:
        R.append(_missing(claim, "≈ 5 collisions", miss))
    else:
        colls = [COLL_PER_TAU * te for _, te, _ in ent if te is not None]
        R.append(_row(claim, "≈ 5 collisions",
                      ", ".join(f"α={a:g}: τ={te:.2f} ({COLL_PER_TAU * te:.1f} coll.)" if te is not None
                                else f"α={a:g}: not reached" for a, te, _ in ent),
                      len(colls) == len(ent) and all(2.5 <= c <= 10 for c in colls),
                      "first τ after which the series (running mean over 1 τ) stays within 3 combined s.e. of the plateau "
                      "average (plateau_entry; the series is correlated in τ, so raw points at 2 s.e. let late noise decide); collisions per gas "
                      "particle = 2√(2π) τ (dilute rate per unit τ of (3.24)); holds if every α gives 2.5–10 "
                      "collisions. After 5 collisions (τ = 1.0) D(τ) is at "
                      + ", ".join(f"{100 * fr:.0f}%" for *_, fr in ent) + " of the plateau"))

    # --- τ "measures the average number of collisions per gas particle" ---------------------
    d = _load(2, 1, 0.9, data=data)
    if d:
        rate = 2.0 * d["collisions_gas_gas"] / (d["gas"] * d["replicas_used"]) / (d["tau_relax"] + d["tau_measure"])
        R.append(_row("τ of (3.24) is the average number of collisions per gas particle",
                      "1 collision per unit τ", f"{rate:.3f} collisions per unit τ (DSMC, μ=2, α=0.9)",
                      abs(rate - 1) < 0.1,
                      f"τ = ∫ν0 dt with ν0 = n2σ2²v0 counts collisions only up to the factor 2√(2π) = "
                      f"{COLL_PER_TAU:.3f} (the dilute rate); the paper's 'five collisions' ≈ τ ≈ 1"))

    # --- Fig. 1: excellent γ agreement --------------------------------------------------------
    devs, miss = [], []
    for mu, om in ((2, 1), (0.25, 0.5)):
        for a in campaign.ALPHAS:
            d = _load(mu, om, a, data=data)
            if d is None:
                miss.append(campaign.data_file(mu, om, a).name)
                continue
            th = float(td.temperature_ratio(a, mu, om))
            devs.append((abs(d["gamma"] / th - 1), abs(d["gamma"] - th) / max(d["gamma_err"], 1e-12), mu, a))
    claim = "Fig. 1: excellent agreement between theory and DSMC for γ"
    if miss:
        R.append(_missing(claim, "excellent agreement", miss))
    else:
        w = max(devs)
        R.append(_row(claim, "excellent agreement", f"max |γ_DSMC/γ − 1| = {100 * w[0]:.2f}% (μ={w[2]:g}, α={w[3]:g})",
                      w[0] < 0.01, f"holds if every point within 1%; largest deviation in s.e. units "
                      f"{max(x[1] for x in devs):.1f}"))

    # --- Fig. 4: D[2] better than D[1] over the whole α range; D[1] good for α ≥ 0.8 ----------
    pts, miss = [], []
    for a in campaign.ALPHAS:
        d = _load(1, 1, a, data=data)
        if d is None or d.get("D_star") is None:
            miss.append(campaign.data_file(1, 1, a).name)
            continue
        pts.append((a, float(td.diffusion(a, 1, 1, order=1, check_accuracy=False)) / d["D_star"] - 1,
                    float(td.diffusion(a, 1, 1, order=2, check_accuracy=False)) / d["D_star"] - 1,
                    d["D_star_err"] / d["D_star"]))
    claim = "Fig. 4: D[2] agrees better with DSMC than D[1] over the whole α range (α < 1)"
    if miss:
        R.append(_missing(claim, "D[2] better for all α", miss))
    else:
        better = [abs(p[2]) <= abs(p[1]) + p[3] for p in pts if p[0] < 1]
        R.append(_row(claim, "D[2] better for all α", "; ".join(
            f"α={a:g}: {100 * e1:+.1f}/{100 * e2:+.1f}%" for a, e1, e2, _ in pts),
            all(better), "D[1]/D_DSMC − 1 / D[2]/D_DSMC − 1; holds if |D[2] dev| ≤ |D[1] dev| + 1 s.e. at every α < 1"))
        good = max(abs(e1) for a, e1, _, _ in pts if a >= 0.8)
        R.append(_row("Fig. 4: D[1] agrees quite well with DSMC for α ≥ 0.8", "quite good", f"max |dev| = {100 * good:.2f}%",
                      good < 0.02, "holds if D[1] is within 2% of DSMC at α = 0.8, 0.9, 1"))
    c0 = float(ratio(0.5, 1, 1, sonine_corrections=False) / ratio(0.5, 1, 1) - 1)
    c9 = float(ratio(0.9, 1, 1, sonine_corrections=False) / ratio(0.9, 1, 1) - 1)
    R.append(_row("Fig. 4: c1 = c2 = 0 changes D[2] negligibly except at strong dissipation",
                  "negligible except large dissipation", f"{100 * c9:+.2f}% at α=0.9, {100 * c0:+.2f}% at α=0.5",
                  abs(c9) < 0.005 and abs(c0) > abs(c9), "holds if < 0.5% at α = 0.9 and larger at α = 0.5"))

    # --- Fig. 5 / 6: D[2] agreement --------------------------------------------------------------
    for fig, claim in (("fig5", "Fig. 5: excellent agreement between D[2] and DSMC over the μ range"),
                       ("fig6", "Fig. 6: D[2] vs DSMC over ω (α = 0.7, μ = 1/4); larger deviations at small ω")):
        devs, miss = [], []
        for p in campaign.figure_points()[fig]:
            d = _load(*p, data=data)
            if d is None or d.get("D_star") is None:
                miss.append(campaign.data_file(*p).name)
                continue
            devs.append((p, float(td.diffusion(p[2], p[0], p[1], order=2, check_accuracy=False)) / d["D_star"] - 1,
                         float(td.diffusion(p[2], p[0], p[1], order=1, check_accuracy=False)) / d["D_star"] - 1))
        if miss:
            R.append(_missing(claim, "excellent agreement", miss))
            continue
        key = 0 if fig == "fig5" else 1
        R.append(_row(claim, "excellent agreement" if fig == "fig5" else "good, slightly worse at small ω",
                      "; ".join(f"{'μ' if key == 0 else 'ω'}={p[key]:g}: {100 * e2:+.1f}% (D[1] {100 * e1:+.1f}%)"
                                for p, e2, e1 in devs),
                      max(abs(e2) for _, e2, _ in devs) < 0.03,
                      "D[2]/D_DSMC − 1; holds if every point is within 3%"))

    # --- Figs. 7-9: D(α)/D(1) ------------------------------------------------------------------
    for fig, mu, om, phi, claim, crit in (
            ("fig7", 8, 2, 0.0, "Fig. 7: D[1] and D[2] in excellent agreement with DSMC (μ = 8, ω = 2)", 0.03),
            ("fig8", 0.125, 0.5, 0.0, "Fig. 8: only D[2] in (qualitative) good agreement with DSMC", None),
            ("fig9", 0.25, 0.5, 0.2, "Fig. 9 (φ = 0.2): D[2] compares very well with DSMC except at α ≈ 0.5", 0.03)):
        ref = _load(mu, om, 1.0, phi, data)
        out, miss = [], []
        for a in campaign.ALPHAS[:-1]:
            d = _load(mu, om, a, phi, data)
            if d is None or ref is None or d.get("D_star") is None or ref.get("D_star") is None:
                miss.append(campaign.data_file(mu, om, a, phi).name)
                continue
            q, qe = campaign.elastic_ratio(d, ref)
            t1 = float(ratio(a, mu, om, order=1, phi=phi, reference="elastic"))
            t2 = float(ratio(a, mu, om, order=2, phi=phi, reference="elastic"))
            out.append((a, q, qe, t1 / q - 1, t2 / q - 1))
        if miss:
            R.append(_missing(claim, "agreement with DSMC", miss))
            continue
        txt = "; ".join(f"α={a:g}: DSMC {q:.3f}±{qe:.3f}, D[1] {100 * e1:+.1f}%, D[2] {100 * e2:+.1f}%"
                        for a, q, qe, e1, e2 in out)
        if fig == "fig7":
            spread = float(np.nanmax(np.abs(td.Lambda(AL_GRID, mu, om) / td.Lambda(1.0, mu, om) - 1)))
            R.append(_row("Fig. 7: D[1] and D[2] practically indistinguishable (μ = 8, ω = 2)",
                          "practically indistinguishable", f"at most {100 * spread:.1f}% apart (α ∈ [0.5, 1])",
                          spread < 0.05, "max |D[2](α)/D[2](1) ÷ D[1](α)/D[1](1) − 1| over α ∈ [0.5, 1]; holds if "
                          "< 5% (the figure spans D(α)/D(1) = 1 … 8)"))
            claim = "Fig. 7: D[1] and D[2] in excellent agreement with DSMC (μ = 8, ω = 2)"
            holds = all(abs(e1) < crit and abs(e2) < crit for *_, e1, e2 in out)
            note = "holds if every |D[1] dev| and |D[2] dev| < 3%"
        elif fig == "fig8":
            holds = all(abs(e2) <= abs(e1) for *_, e1, e2 in out) and max(abs(e2) for *_, e2 in out) < 0.1
            note = "holds if D[2] is closer than D[1] at every α < 1 and within 10%"
        else:
            holds = all(abs(e2) < crit for a, *_, e2 in out if a > 0.5)
            note = "holds if |D[2] dev| < 3% for α ≥ 0.6 (α = 0.5 exempt, as the paper says)"
        paper = {"fig7": "excellent agreement", "fig8": "only D[2] qualitatively good",
                 "fig9": "D[2] very good except α ≈ 0.5"}[fig]
        R.append(_row(claim, paper, txt, holds, note + "; ratios D(α)/D(1), error combines both runs"))

    eq = float(ratio(0.8, 8, 2, order=1, reference="elastic", equipartition=True)
               / ratio(0.8, 8, 2, order=1, reference="elastic"))
    R.append(_row("Fig. 7: neglecting T1 ≠ T makes a significant difference to D[1] (μ = 8, ω = 2)",
                  "significant difference", f"D[1](γ=1)/D[1] = {eq:.3f} at α = 0.8",
                  abs(eq - 1) > 0.1, "holds if more than 10% at α = 0.8"))

    # --- Fig. 2 ---------------------------------------------------------------------------------
    dev = {lab: float(np.max(np.abs(td.Lambda(AL_GRID, mu, om) - 1)))
           for lab, mu, om in (("1/8,1/2", 0.125, 0.5), ("125/64,5/4", 125 / 64, 1.25), ("8,2", 8.0, 2.0))}
    v = list(dev.values())
    R.append(_row("Fig. 2: Λ departs from 1 for light/small impurities; convergence improves with μ, ω",
                  "decreasing |Λ − 1| with μ = ω³", "; ".join(f"μ,ω={k}: max|Λ−1| = {x:.4f}" for k, x in dev.items()),
                  v[0] > v[1] > v[2], "max over α ∈ [0.5, 1]; holds if strictly decreasing"))

    # --- the printed D0[1] -----------------------------------------------------------------------
    mu = 2.0
    printed = (mu / (1 + mu)) / math.sqrt(1 / (1 + mu))
    derived = math.sqrt(mu / (1 + mu))
    R.append(_row("(3.28c): D/D0[1] = (16√π/3)(σ12/σ2)² μ12/√μ21 D*", "μ12/√μ21",
                  f"√μ12 (derived); at μ = 2 the printed factor is {printed / derived:.4f}× ours",
                  False, "misprint (follows from (3.22) with m1 for √(m1m2)); the package and all figures "
                  "use the derived form; equal only at μ = 1 (see generated/paper_check.json)"))
    return R


AL_GRID = np.linspace(0.5, 1.0, 51)


def write(rows_, docs=DOCS):
    docs = Path(docs)
    docs.mkdir(parents=True, exist_ok=True)
    (docs / "paper_numbers.json").write_text(json.dumps(rows_, indent=1, ensure_ascii=False) + "\n")
    lines = ["# Paper numbers: Garzó & Montanero, Secs. IV–V, recomputed",
             "",
             "Generated by `python -m paper.paper_numbers` from `tracerdiff` and the committed DSMC data "
             "(`docs/data`, `python -m paper.campaign`). Do not edit by hand.",
             "",
             "| claim | paper | ours | holds | note |", "|---|---|---|---|---|"]
    for r in rows_:
        cells = [str(r[k]).replace("|", "\\|") for k in ("claim", "paper", "ours")]
        lines.append(f"| {cells[0]} | {cells[1]} | {cells[2]} | {'yes' if r['holds'] else '**no**'} | "
                     f"{r['note'].replace('|', chr(92) + '|')} |")
    (docs / "paper_numbers.md").write_text("\n".join(lines) + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m paper.paper_numbers")
    ap.add_argument("--data", default=str(campaign.DATA))
    ap.add_argument("--docs", default=str(DOCS))
    a = ap.parse_args(argv)
    R = rows(a.data)
    write(R, a.docs)
    for r in R:
        print(f"[{'ok ' if r['holds'] else 'NO '}] {r['claim']}: paper {r['paper']} | ours {r['ours']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

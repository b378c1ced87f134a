"""Speed against accuracy of the HCS reference state: γ, D*, the gas a2 and the
impurity b2 against DSMC per hcs_order (1 … HCS_MAX, and the exact solver on the tail-resolved
gas of tracerdiff/solvers/gas_fixed_point.py), one line per point, with the cost per point.

Points: the normal points of the DSMC validation set (docs/data/validation/, `python -m
dsmc.validation`).  D* is D[6] of the N×N system on the order-M reference state (M = 1 is the
paper's first Sonine path), and the tail-resolving solver's D* for "exact".  Cost: γ per
point, vectorized over `--points` copies (median of `--repeat`), and the exact solver per
point (γ alone, one grid; the gas solve, once per α22, reported apart).  Writes
benchmarks/results/hcs_vs_dsmc.png and .csv.

    python benchmarks/hcs_chart.py [--points 20000] [--repeat 3]
"""
from __future__ import annotations

import argparse
import csv
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
import tracerdiff as td   # noqa: E402
from tracerdiff.solvers.gas_fixed_point import gas_exact   # noqa: E402

DATA = ROOT / "docs" / "data" / "validation"
OUT = ROOT / "benchmarks" / "results" / "hcs_vs_dsmc"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args(argv)
    orders = list(range(1, td.HCS_MAX + 1)) + ["exact"]
    pts = [json.loads(p.read_text()) for p in sorted(DATA.glob("*.json"))]
    pts = [d for d in pts if d.get("kind") == "normal" and d.get("D_star_slope")]
    rows = []
    for d in pts:
        al, mu, om = d["alpha"], d["mu"], d["omega"]
        for M in orders:
            if M == "exact":
                r = td.diffusion(al, mu, om, order="exact", full_output=True)
                g, D, a2, b2 = float(r.gamma), float(r.value), gas_exact(al)[0], float(r.c1) / 2
            else:
                h = td.temperature_ratio(al, mu, om, hcs_order=M, full_output=True)
                g, a2, b2 = float(h.value), float(h.reference.gas_sonine[2]), float(h.reference.impurity_sonine[2])
                D = float(td.diffusion(al, mu, om, order=6, hcs_order=M))
            rows.append(dict(point=d["name"], hcs_order=M, gamma=g, gamma_rel_err=g / d["gamma"] - 1,
                             gamma_dsmc_rel_se=d["gamma_err"] / d["gamma"], D=D,
                             D_rel_err=D / d["D_star_slope"] - 1,
                             D_dsmc_rel_se=d["D_star_slope_err"] / d["D_star_slope"],
                             a2=a2, a2_err=a2 - d["a2_gas"], a2_dsmc_se=d["a2_gas_err"],
                             b2=b2, b2_err=b2 - d["b2_imp"], b2_dsmc_se=d["b2_imp_err"]))
    # cost per point of γ at each order
    rng = np.random.default_rng(1)
    n = a.points
    al = rng.uniform(0.6, 0.95, n)
    mu = np.exp(rng.uniform(np.log(0.1), np.log(4), n))
    om = np.exp(rng.uniform(np.log(0.5), np.log(2), n))
    cost = {}
    for M in orders[:-1]:
        ts = []
        for _ in range(a.repeat):
            t = time.perf_counter()
            td.temperature_ratio(al, mu, om, hcs_order=M)
            ts.append((time.perf_counter() - t) / n)
        cost[M] = statistics.median(ts)
    k = 10
    ts, tg = [], []
    for i in range(k):
        t = time.perf_counter()
        gas_exact(float(al[i]))                # the gas, once per α22 (cached after)
        tg.append(time.perf_counter() - t)
        t = time.perf_counter()
        td.temperature_ratio(al[i], mu[i], om[i], hcs_order="exact")
        ts.append(time.perf_counter() - t)
    cost["exact"] = statistics.median(ts)
    print(f"tail-resolved gas solve: {statistics.median(tg):.2f} s per new alpha22 (median of {k}; cached)")
    for r in rows:
        r["cost_s_per_point"] = cost[r["hcs_order"]]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with open(OUT.with_suffix(".csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("cost of gamma per point (s): " + ", ".join(f"{M}: {c:.2e}" for M, c in cost.items()))
    print(f"{'point':<28s} " + " ".join(f"{str(M):>14s}" for M in orders) + "   (|γ err| %, |D err| %)")
    for d in pts:
        rs = [r for r in rows if r["point"] == d["name"]]
        print(f"{d['name']:<28s} " + " ".join(f"{100 * abs(r['gamma_rel_err']):6.3f}/{100 * abs(r['D_rel_err']):6.3f}"
                                            for r in rs))
    print(f"{'point':<28s} " + " ".join(f"{str(M):>14s}" for M in orders) + "   (a2 − a2_DSMC, b2 − b2_DSMC) × 1e4")
    for d in pts:
        rs = [r for r in rows if r["point"] == d["name"]]
        print(f"{d['name']:<28s} " + " ".join(f"{1e4 * r['a2_err']:+6.1f}/{1e4 * r['b2_err']:+6.1f}" for r in rs)
              + f"   (DSMC s.e. {1e4 * d['a2_gas_err']:.1f}/{1e4 * d['b2_imp_err']:.1f})")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed (extra [plots]): CSV only")
        return 0
    x = np.arange(len(orders))
    fig, ax = plt.subplots(1, 4, figsize=(17, 4.2))
    for d in pts:
        rs = [r for r in rows if r["point"] == d["name"]]
        for j, key in enumerate(("gamma_rel_err", "D_rel_err")):
            ax[j].semilogy(x, [max(abs(r[key]), 1e-6) for r in rs], "o-", ms=3, lw=1, label=d["name"])
        ax[3].semilogy(x, [max(abs(r["a2_err"]), 1e-6) for r in rs], "o-", ms=3, lw=1)
    ax[3].axhline(5e-4, color="C3", ls="--", lw=0.8)
    ax[3].text(0, 5.5e-4, "target 5e-4", fontsize=7, color="C3")
    ax[3].set(xticks=x, xticklabels=[str(M) for M in orders], xlabel="hcs_order", ylabel="|a2 − a2_DSMC|",
              title="gas a2 against DSMC (exact: tail-resolved gas)")
    for j, (key, name) in enumerate((("gamma_dsmc_rel_se", "γ"), ("D_dsmc_rel_se", "D*"))):
        se = np.median([r[key] for r in rows])
        ax[j].axhline(2 * se, color="0.5", ls=":", lw=1)
        ax[j].text(0, 2 * se * 1.1, "2σ DSMC (median)", fontsize=7, color="0.4")
        ax[j].set(xticks=x, xticklabels=[str(M) for M in orders], xlabel="hcs_order",
                  ylabel=f"|{name} / {name}_DSMC − 1|", title=f"{name} against DSMC" +
                  (" (D[6] on that reference)" if name == "D*" else ""))
    ax[0].axhline(1e-3, color="C3", ls="--", lw=0.8)
    ax[0].text(0, 1.1e-3, "target 0.1 %", fontsize=7, color="C3")
    ax[1].axhline(2.5e-3, color="C3", ls="--", lw=0.8)
    ax[1].text(0, 2.7e-3, "target 0.25 %", fontsize=7, color="C3")
    ax[2].semilogy(x, [cost[M] * 1e6 for M in orders], "s-", color="k")
    ax[2].set(xticks=x, xticklabels=[str(M) for M in orders], xlabel="hcs_order", ylabel="µs per point (γ)",
              title="cost (vectorized; exact: one point)")
    ax[0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(OUT.with_suffix(".png"), dpi=110)
    print(f"wrote {OUT.with_suffix('.png').relative_to(ROOT)} and .csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())

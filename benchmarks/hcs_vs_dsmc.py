"""γ, a2, b2 and D* per hcs_order against DSMC (the validation table).

Reads the DSMC validation set (default docs/data/validation/*.json, or --dir)
and the committed docs/data/dsmc_*.json (dilute points), and prints, per point, the DSMC
values with their standard errors and, per hcs_order, γ's relative error (in %), a2 − a2_DSMC,
b2 − b2_DSMC (both in the normalization f = f_M[1 + Σ a_k L_k^(1/2)], c2 = 2 a2, c1 = 2 b2) and
D*[N]'s relative error (%) at N = --order (default 6).

    python benchmarks/hcs_vs_dsmc.py [--dir DIR] [--order N] [--csv FILE]
"""
import argparse
import glob
import json
from pathlib import Path

import numpy as np

import tracerdiff as td

ROOT = Path(__file__).resolve().parent.parent


def load(paths):
    pts = []
    for p in sorted(paths):
        d = json.load(open(p))
        if d.get("phi", 0.0) not in (0, 0.0, None) or d.get("kind", "normal") not in ("normal", "transition"):
            continue
        b2 = d.get("b2_imp", d.get("a2_imp"))
        b2e = d.get("b2_imp_err", d.get("a2_imp_err"))
        pts.append(dict(name=Path(p).stem, alpha=d.get("alpha12", d["alpha"]), alpha22=d.get("alpha22", d["alpha"]),
                        mu=d["mu"], omega=d["omega"], gamma=d["gamma"], gamma_err=d["gamma_err"],
                        a2=d.get("a2_gas"), a2_err=d.get("a2_gas_err"), b2=b2, b2_err=b2e,
                        D=d.get("D_star"), D_err=d.get("D_star_err")))
    return pts


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", default=str(ROOT / "docs" / "data" / "validation"))
    ap.add_argument("--order", type=int, default=6)
    ap.add_argument("--csv", default=None)
    args = ap.parse_args()
    pts = load(glob.glob(f"{args.dir}/*.json")) + load(glob.glob(str(ROOT / "docs/data/dsmc_*.json")))
    orders = [1, 2, 3, 4, 5]
    rows = []
    print(f"D at Sonine order N = {args.order}; errors: gamma, D in % of DSMC; a2, b2 as differences (x1e4)")
    print(f"{'point':<34} {'gamma_DSMC':>16} {'a2_DSMC':>16} {'b2_DSMC':>16} | hcs: " + "  ".join(
        f"{'M=' + str(m):>26}" for m in orders))
    for p in pts:
        line = (f"{p['name']:<34} {p['gamma']:.5f}±{100 * p['gamma_err'] / p['gamma']:.2f}%"
                f" {p['a2'] if p['a2'] is not None else np.nan:+.5f}±{p['a2_err'] or np.nan:.5f}"
                f" {p['b2'] if p['b2'] is not None else np.nan:+.5f}±{p['b2_err'] or np.nan:.5f} |")
        for m in orders:
            r = td.diffusion(p["alpha"], p["mu"], p["omega"], alpha22=p["alpha22"], order=args.order,
                             hcs_order=m, full_output=True)
            eg = 100 * (r.gamma / p["gamma"] - 1)
            ea = 1e4 * (r.reference.gas_sonine[2] - p["a2"]) if p["a2"] is not None else np.nan
            eb = 1e4 * (r.reference.impurity_sonine[2] - p["b2"]) if p["b2"] is not None else np.nan
            ed = 100 * (r.value / p["D"] - 1) if p["D"] else np.nan
            line += f" {eg:+6.2f} {ea:+6.1f} {eb:+6.1f} {ed:+6.2f}"
            rows.append(dict(point=p["name"], hcs_order=m, gamma=float(r.gamma), gamma_dsmc=p["gamma"],
                             gamma_err=p["gamma_err"], a2=float(r.reference.gas_sonine[2]), a2_dsmc=p["a2"],
                             b2=float(r.reference.impurity_sonine[2]), b2_dsmc=p["b2"], D=float(r.value), D_dsmc=p["D"],
                             D_err=p["D_err"], status=int(r.status)))
        print(line)
    print("columns per M: gamma %, a2 x1e4, b2 x1e4, D %")
    if args.csv:
        import csv
        with open(args.csv, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main()

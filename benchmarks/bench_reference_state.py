"""Where the error of D comes from: the HCS reference state or the Chapman–Enskog solution.

The reference-state diagnostic.  For every point of the DSMC validation set
(docs/data/validation/*.json, `python -m dsmc.validation`), D*[N] of the N×N Sonine system
of (3.11) (tracerdiff.solvers.galerkin.solve) is evaluated on three reference states and compared
with the DSMC D* (MSD slope, ± its standard error):

  first-Sonine    γ, c1, c2, ζ* of the paper (hcs_order=1; what tracerdiff.diffusion uses)
  improved        γ, c1 = 2 b2, c2 = 2 a2, ζ* of the HCS to Sonine order M (hcs_order=M)
  DSMC-measured   γ, c1 = 2 b2, c2 = 2 a2, ζ* measured by the same DSMC run

Nothing else changes between the three: if the DSMC-measured reference brings D[N] onto the
DSMC D*, the Chapman–Enskog part is right and the reference state is the error.

    python benchmarks/bench_reference_state.py [--orders 2 6 10] [--hcs-order 4]

Prints the table and writes benchmarks/results/reference_state.csv.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import tracerdiff as td          # noqa: E402
from tracerdiff.solvers import galerkin as sonine    # noqa: E402
from tracerdiff.validate import size_ratio            # noqa: E402

DATA = ROOT / "docs" / "data" / "validation"
OUT = ROOT / "benchmarks" / "results" / "reference_state.csv"


def d_on(N, mu, alpha, omega, gamma, c1, c2, zeta):
    """D*[N] on a given reference state (dilute: χ12 = 1)."""
    th = np.array([mu / gamma])
    a = np.array([(1.0 + alpha) / (1.0 + mu)])
    pack = np.array([size_ratio(omega) ** 2])
    return float(sonine.solve(N, th, a, np.array([c1]), np.array([c2]), np.array([zeta]), pack)[0][0])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--orders", type=int, nargs="+", default=[2, 6, 10])
    ap.add_argument("--hcs-order", type=int, default=4)
    a = ap.parse_args(argv)
    files = sorted(DATA.glob("*.json"))
    rows = []
    for f in files:
        d = json.loads(f.read_text())
        if d.get("kind", "normal") != "normal" or not d.get("D_star"):
            continue
        al, mu, om = d["alpha"], d["mu"], d["omega"]
        dsmc_d, dsmc_e = d["D_star_slope"] if "D_star_slope" in d else d["D_star"], \
            d.get("D_star_slope_err", d["D_star_err"])
        refs = {}
        r1 = td.temperature_ratio(al, mu, om, full_output=True)
        refs["first-Sonine"] = (float(r1.gamma), float(r1.c1), float(r1.c2), float(r1.zeta_star))
        try:
            rm = td.temperature_ratio(al, mu, om, hcs_order=a.hcs_order, full_output=True)
            refs[f"hcs_order={a.hcs_order}"] = (float(rm.gamma), float(rm.c1), float(rm.c2), float(rm.zeta_star))
        except TypeError:                     # a runtime without hcs_order
            pass
        refs["DSMC-measured"] = (d["gamma"], 2 * d["b2_imp"], 2 * d["a2_gas"], d["zeta_star"])
        for name, (g, c1, c2, z) in refs.items():
            row = dict(point=d["name"], mu=mu, omega=om, alpha=al, reference=name, gamma=g, c1=c1, c2=c2,
                       zeta_star=z, dsmc_D=dsmc_d, dsmc_D_err=dsmc_e, dsmc_gamma=d["gamma"],
                       dsmc_gamma_err=d["gamma_err"])
            for N in a.orders:
                D = d_on(N, mu, al, om, g, c1, c2, z) if math.isfinite(g) else math.nan
                row[f"D{N}"] = D
                row[f"D{N}_rel_err"] = D / dsmc_d - 1
            rows.append(row)
    if not rows:
        print(f"no validation data in {DATA}: run `python -m dsmc.validation`")
        return 1
    hdr = f"{'point':<28s} {'reference':<15s} {'γ/γ_DSMC−1':>11s} " + " ".join(f"{'D[%d]/D_DSMC−1' % N:>15s}" for N in a.orders)
    print(hdr + "   (DSMC σ_D/D)")
    for r in rows:
        print(f"{r['point']:<28s} {r['reference']:<15s} {r['gamma'] / r['dsmc_gamma'] - 1:+11.4%} "
              + " ".join(f"{r[f'D{N}_rel_err']:+15.3%}" for N in a.orders)
              + f"   ({r['dsmc_D_err'] / r['dsmc_D']:.3%})")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with OUT.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Big intruders: the exact solver (its heavy-intruder grids and Kramers–Moyal method) beside the
DSMC points of docs/data/validation/heavy/ (python -m dsmc.validation --only heavy).

    python benchmarks/heavy_vs_dsmc.py          # prints the table and writes heavy/TABLE.md

D* of DSMC is the Green–Kubo coefficient with the fitted exponential tail of the velocity
autocorrelation (`D_star_tail`, dsmc/validation.py `_tail`) — beyond the Santos–Dufty point the
MSD slope at reachable lags is far below D* — and the MSD slope where it has a plateau.  The
targets of the big-intruder validation: γ within max(0.5 %, 3σ), D* within max(2 %, 3σ).
"""
from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import tracerdiff as td  # noqa: E402

HEAVY = ROOT / "docs" / "data" / "validation" / "heavy"


def _ok(d, dd, e, rel):
    return abs(dd) <= max(rel * abs(d), 3 * e) if e is not None else abs(dd) <= rel * abs(d)


def main() -> int:
    rows = ["| point | replicas | γ DSMC | γ exact | Δγ/γ | D* DSMC (GK + tail) | D* exact | ΔD*/D* | τ_c DSMC | τ_v exact | within targets |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    for f in sorted(HEAVY.glob("heavy_*.json")):
        d = json.loads(f.read_text())
        al, mu, om = d["alpha"], d["mu"], d["omega"]
        t0 = time.process_time()
        r = td.diffusion(al, mu, om, order="exact", rtol=1e-4, full_output=True)
        cpu = time.process_time() - t0
        g_ex = float(r.reference.gamma)
        D_ex = float(r.value)
        tau_v = r.diagnostics.get("tau_v") if hasattr(r, "diagnostics") and r.diagnostics else None
        g, ge = d["gamma"], d["gamma_err"]
        D, De = d.get("D_star_tail"), d.get("D_star_tail_err")
        if D is None:
            D, De = d.get("D_star"), d.get("D_star_err")
        dg = (g - g_ex) / g_ex if math.isfinite(g_ex) else math.nan
        dD = (D - D_ex) / D_ex if D is not None and math.isfinite(D_ex) else math.nan
        ok_g = _ok(g_ex, g - g_ex, ge, 5e-3) if math.isfinite(g_ex) else False
        ok_D = _ok(D_ex, D - D_ex, De, 2e-2) if D is not None and math.isfinite(D_ex) else False
        tv = f"{float(tau_v):.0f}" if tau_v is not None and math.isfinite(float(tau_v)) else "—"
        Ds = f"{D:.5g} ± {De:.2g}" if D is not None else "—"
        rows.append(f"| {f.stem} | {d['replicas_done']}/{d['replicas']} | {g:.5g} ± {ge:.2g} | {g_ex:.5g} | "
                    f"{dg:+.3%} | {Ds} | {D_ex:.5g} ({r.status_name if hasattr(r, 'status_name') else r.status}) | "
                    f"{dD:+.2%} | {d.get('tau_c') or float('nan'):.0f} | {tv} | "
                    f"{'γ ✓' if ok_g else 'γ ✗'} {'D* ✓' if ok_D else 'D* ✗'} |")
        print(rows[-1], f"  [{cpu:.1f} cpu-s]", flush=True)
    text = ("# Big intruders: DSMC beside the exact solver\n\n"
            "Written by `python benchmarks/heavy_vs_dsmc.py` from the point files here "
            "(`python -m dsmc.validation --only heavy`, seeds and every replica's figures inside).\n"
            "D* DSMC: Green–Kubo with the fitted exponential tail (`D_star_tail`); targets γ within "
            "max(0.5 %, 3σ), D* within max(2 %, 3σ).  The exact solver at rtol 1e-4.\n\n"
            + "\n".join(rows) + "\n")
    (HEAVY / "TABLE.md").write_text(text)
    print(f"wrote {HEAVY / 'TABLE.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

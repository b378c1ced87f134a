"""What the complete Sonine reference changes in D: D[N] on the order-5 HCS
at the DSMC validation points, with every gas a3 … a5 in every collision entry of (3.11) against
the earlier set (a3 alone, entries i, j < 6).

Points: the normal points of docs/data/validation/ (as benchmarks/hcs_chart.py).  Columns per
Sonine order N of D: the relative change D_complete/D_earlier − 1, the part of it from a4, a5
(D_complete/D_a3 − 1, D_a3 = a3 alone in every entry), and the DSMC relative standard error
of D* for scale.  The earlier set is reproduced in this checkout by zeroing, in the runtime's
extra entries, a4, a5 and every entry with i or j ≥ 6 (the only difference from the earlier
code is the order of the float operations); `--against OLD_CHECKOUT` also evaluates the earlier
code itself (a checkout from before the change) and prints how far that reproduction is from it.
`--speed P`: the cost of D[10] on the order-5 reference (and on the first-Sonine one), µs per
point over P random points (α ∈ [0.6, 0.95], μ ∈ [0.1, 4] log-uniform, ω ∈ [0.5, 2], below the
Santos–Dufty band: no exact solves), CPU time on one BLAS thread, median of 5, here and in
OLD_CHECKOUT, alternating.
Writes benchmarks/results/d_reference_change.txt and .csv.

    python benchmarks/d_reference_change.py [--orders 2 4 6 10] [--against OLD_CHECKOUT] [--speed 20000]
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "docs" / "data" / "validation"
OUT = ROOT / "benchmarks" / "results" / "d_reference_change"
HCS_ORDER = 5
EARLIER_K, EARLIER_N = (3,), 6          # the earlier set: a3 alone, entries i, j < 6


def points():
    pts = [json.loads(p.read_text()) for p in sorted(DATA.glob("*.json"))]
    return [d for d in pts if d.get("kind") == "normal" and d.get("D_star_slope")]


def d_values(pts, orders):
    """{point name: [D*[N] for N in orders]} on the order-HCS_ORDER reference (NaN where not OK)."""
    import numpy as np
    import tracerdiff as td
    out = {}
    for d in pts:
        row = []
        for N in orders:
            r = td.diffusion(d["alpha"], d["mu"], d["omega"], order=N, hcs_order=HCS_ORDER, full_output=True)
            row.append(float(r.value) if r.status == td.OK else float("nan"))
        out[d["name"]] = row
    return out


def speed(n, repeat=5):
    """µs of CPU per point of D[10] at hcs_order = 5 and = 1 (median of `repeat`)."""
    import time
    import numpy as np
    import tracerdiff as td
    rng = np.random.default_rng(1)
    al = rng.uniform(0.6, 0.95, n)
    mu = np.exp(rng.uniform(np.log(0.1), np.log(4), n))
    om = np.exp(rng.uniform(np.log(0.5), np.log(2), n))
    out = {}
    for M in (5, 1):
        ts = []
        for _ in range(repeat):
            t = time.process_time()
            td.diffusion(al, mu, om, order=10, hcs_order=M)
            ts.append(time.process_time() - t)
        out[M] = 1e6 * float(np.median(ts)) / n
    return out


@contextmanager
def restricted_entries(ks, n_entries):
    """The runtime's extra entries Σ_k a_k C^(k)_ij restricted to k in ks and i, j < n_entries
    (the rest zero): the earlier set, or a3 alone.  A benchmark-only patch of
    tracerdiff.solvers.galerkin.d_collision_extra (galerkin looks it up per call)."""
    import numpy as np
    from tracerdiff.solvers import galerkin as G
    full = G.d_collision_extra

    def patched(pairs, tau, om, a, gas_coef, chunk=None):
        g = gas_coef.copy()
        g[:, [k for k in range(3, g.shape[1]) if k not in ks]] = 0.0
        val, bound = full(pairs, tau, om, a, g, chunk)
        far = np.array([i >= n_entries or j >= n_entries for i, j in pairs])
        val[:, far], bound[:, far] = 0.0, 0.0
        return val, bound

    G.d_collision_extra = patched
    try:
        yield
    finally:
        G.d_collision_extra = full


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--orders", type=int, nargs="+", default=[2, 4, 6, 10])
    ap.add_argument("--against", type=Path, help="a checkout from before the change (its tracerdiff)")
    ap.add_argument("--against-label", help="how to name OLD_CHECKOUT in the output (default: its path)")
    ap.add_argument("--speed", type=int, default=0, metavar="P", help="also time D[10] over P points")
    ap.add_argument("--emit-json", action="store_true", help=argparse.SUPPRESS)   # the --against child
    ap.add_argument("--emit-speed", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    pts = points()
    if a.emit_json:                     # run inside the other checkout: its tracerdiff, these points
        print(json.dumps(d_values(pts, a.orders)))
        return 0
    if a.emit_speed:
        print(json.dumps(speed(a.speed)))
        return 0
    sys.path.insert(0, str(ROOT))
    import numpy as np
    complete = d_values(pts, a.orders)
    with restricted_entries(EARLIER_K, EARLIER_N):
        earlier = d_values(pts, a.orders)
    with restricted_entries((3,), 10**9):
        a3_only = d_values(pts, a.orders)
    old = None

    def child(flag, where):
        env = dict(os.environ, PYTHONPATH=str(where.resolve()))
        if flag == "--emit-speed":       # one core: CPU time then is the cost, not BLAS threads waiting
            env.update(OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
        cmd = [sys.executable, str(Path(__file__).resolve()), flag, "--orders", *map(str, a.orders),
               "--speed", str(a.speed)]
        return json.loads(subprocess.run(cmd, env=env, cwd=where, check=True, capture_output=True,
                                         text=True).stdout)

    label = a.against_label or str(a.against)
    if a.against is not None:
        old = child("--emit-json", a.against)
    costs = []
    if a.speed:                          # alternate the checkouts: the machine's load drifts
        for _ in range(2):
            costs.append(("this checkout", child("--emit-speed", ROOT)))
            if a.against is not None:
                costs.append((label, child("--emit-speed", a.against)))
    lines = [f"D*[N] on the Sonine order-{HCS_ORDER} reference at the DSMC validation points: complete "
             f"extra entries (a3 … a5, every i, j < N) against the earlier set (a3, i, j < {EARLIER_N})",
             "change = D_complete/D_earlier − 1;  a4,a5 = D_complete/D_a3 − 1 (its part from a4, a5);  "
             "DSMC σ = relative standard error of the DSMC D*", ""]
    head = f"{'point':<28} " + " ".join(f"{'N=' + str(N) + ' change':>13} {'a4,a5':>9}" for N in a.orders) + f" {'DSMC σ':>8}"
    lines.append(head)
    rows = []
    worst_old = 0.0
    for d in pts:
        name = d["name"]
        cells = []
        for m, N in enumerate(a.orders):
            c, e, o = complete[name][m], earlier[name][m], a3_only[name][m]
            ch, k45 = c / e - 1, c / o - 1
            cells.append(f"{ch:13.2e} {k45:9.1e}")
            row = dict(point=name, alpha=d["alpha"], mu=d["mu"], omega=d["omega"], order=N, D_complete=c,
                       D_earlier=e, D_a3_only=o, change=ch, change_from_a4_a5=k45,
                       dsmc_rel_se=d["D_star_slope_err"] / d["D_star_slope"])
            if old is not None:
                row["D_earlier_code"] = old[name][m]
                if np.isfinite(e):
                    worst_old = max(worst_old, abs(e / old[name][m] - 1))
            rows.append(row)
        lines.append(f"{name:<28} " + " ".join(cells) + f" {d['D_star_slope_err'] / d['D_star_slope']:8.1e}")
    ch = np.array([r["change"] for r in rows])
    lines += ["", f"max |change| over points and orders: {np.nanmax(np.abs(ch)):.2e} "
              f"(NaN: no physical D at that order on this reference)"]
    if old is not None:
        lines.append(f"the earlier set reproduced here against the earlier code ({label}): "
                     f"max relative difference {worst_old:.1e}")
    if costs:
        lines += ["", f"cost of D[10], CPU µs per point over {a.speed} points (median of 5; alternating runs):"]
        lines += [f"  {who:<28} hcs_order=5: {c['5']:7.1f}   hcs_order=1: {c['1']:7.1f}" for who, c in costs]
    text = "\n".join(lines) + "\n"
    print(text, end="")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.with_suffix(".txt").write_text(text, encoding="utf-8")
    with open(OUT.with_suffix(".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())

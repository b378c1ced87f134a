"""An independent Monte Carlo of the impurity HCS (2.16) in a Maxwellian gas (nothing shared with
the grid solver): the light-impurity check of tests/test_phase.py.

  PYTHONPATH=. python benchmarks/light_impurity_mc.py [tracers]     (~5 min at 10^5 tracers)

Independent tracers in the scaled velocity c = v/v0: free flight c → c e^{ζ* τ/2} (the gas
cools, τ in 1/ν0), collisions with gas particles c2 ~ π^{-3/2} e^{-c2²} at the rate
s ∫dσ̂ Θ(g·σ̂)(g·σ̂), s = ((1+ω)/2)², g = c − c2, by thinning a majorant; c' = c − a (g·σ̂) σ̂,
a = (1+α)/(1+μ).  Twenty snapshots, 2 τ apart after 40 τ of relaxation, give the speed histogram
written to results/light_impurity_mc.csv.
"""
import sys
import time

import numpy as np


def run(alpha, mu, s, zeta, N=200000, T_relax=40.0, snaps=20, dt_snap=2.0, h=0.1, K=6.0, seed=1):
    rng = np.random.default_rng(seed)
    a = (1 + alpha) / (1 + mu)
    c = rng.normal(size=(N, 3)) * np.sqrt(0.5 * 1.0 / mu)   # start at gamma=1
    clock = np.zeros(N)
    out = []
    targets = [T_relax + k * dt_snap for k in range(snaps)]
    for Tend in targets:
        act = np.nonzero(clock < Tend)[0]
        while act.size:
            ci = c[act]
            sp = np.sqrt((ci**2).sum(1))
            rem = Tend - clock[act]
            hh = np.minimum(h, rem)
            M = s * 4 * np.pi * (sp * np.exp(zeta * hh / 2) + K)
            d = rng.exponential(1.0 / M)
            hit = d < hh
            step = np.where(hit, d, hh)
            ci = ci * np.exp(zeta * step / 2)[:, None]
            clock[act] += step
            # candidate collisions
            idx = np.nonzero(hit)[0]
            c2 = rng.normal(size=(idx.size, 3)) * np.sqrt(0.5)
            sg = rng.normal(size=(idx.size, 3)); sg /= np.sqrt((sg**2).sum(1))[:, None]
            g = ci[idx] - c2
            gs = (g * sg).sum(1)
            acc = rng.random(idx.size) * M[idx] < s * 4 * np.pi * np.maximum(gs, 0)
            j = idx[acc]
            ci[j] -= a * gs[acc][:, None] * sg[acc]
            c[act] = ci
            act = act[clock[act] < Tend - 1e-12]
        out.append(np.sqrt((c**2).sum(1)).copy())
    return np.concatenate(out)
POINT = (0.9126, 0.004736, 0.1115)       # (α, μ, ω): a light impurity with Φ1''(0) > 0
EDGES = (0, 0.75, 1.5, 2.25, 3.0, 3.75, 4.5, 6, 8, 10, 13)


if __name__ == "__main__":
    from pathlib import Path
    from generated import _kernels as K
    from tracerdiff.validate import collision_scale
    al, mu, om = POINT
    z = float(K.zeta_star_dilute(al, 0.0)); s = float(collision_scale(om))
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100000
    t = time.time()
    sp = run(al, mu, s, z, N=n)
    wall = time.time() - t
    edges = np.array(EDGES)
    cnt, _ = np.histogram(sp, edges)
    out = Path(__file__).resolve().parent / "results" / "light_impurity_mc.csv"
    with open(out, "w") as fh:
        fh.write(f"# benchmarks/light_impurity_mc.py: alpha={al} mu={mu} omega={om}, Maxwellian gas, zeta*={z:.10g}, "
                 f"s={s:.10g}; {n} tracers x 20 snapshots (2 tau apart after 40 tau), seed 1; {wall:.0f} s; "
                 f"gamma={2 * mu / 3 * np.mean(sp**2):.6f}\n")
        fh.write("c_lo,c_hi,fraction,sigma\n")
        for e0, e1, c in zip(edges[:-1], edges[1:], cnt):
            fh.write(f"{e0},{e1},{c / sp.size:.6e},{np.sqrt(c) / sp.size:.2e}\n")
    print(out.read_text())

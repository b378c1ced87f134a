# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 6. Beyond Sonine: the HCS with its exponential tail
#
# The paper's reference state is the homogeneous cooling state in the first Sonine
# approximation: f = f_M [1 + a2 S2], a2 linear in 1 − α.  Measured against DSMC that is the
# largest error left in D (light impurities: γ 0.4–0.9 % low).  This notebook follows the two
# ways past it:
#
# 1. more Sonine polynomials, with every nonlinear term (derive/hcs_sonine.py): it converges
#    at weak dissipation and is asymptotic at strong dissipation, because the scaled HCS has an
#    exponential tail e^{−Ac} (van Noije & Ernst 1998; Brilliantov & Pöschel 2000);
# 2. the distribution itself on a speed grid (tracerdiff/exact.py): the tracer collision
#    operator is the free-gas scattering kernel of neutron thermalisation with an effective
#    mass, derived in derive/freegas.py; the gas is the same problem solved self-consistently
#    (tracerdiff/solvers/gas_fixed_point.py).

# %%
import glob
import json
import math
import os
from pathlib import Path

import numpy as np
import sympy as sp

import tracerdiff as td
from generated import _hcs_tables
from tracerdiff.solvers import exact as E
from tracerdiff.solvers import hcs_sonine
from tracerdiff.solvers.gas_fixed_point import gas_exact

ROOT = Path(os.getcwd()).resolve()
ROOT = ROOT if (ROOT / "docs").exists() else ROOT.parent
DATA = ROOT / "docs" / "data" / "validation"
VALID = [json.loads(Path(f).read_text()) for f in sorted(glob.glob(str(DATA / "*.json")))]
VALID = [d for d in VALID if d.get("kind", "normal") == "normal" and "a2_gas" in d]

# %% [markdown]
# ## 1. The gas: the Sonine moment hierarchy to order K
# Orders K = 2 … 5 of the moment equations p ζ* ⟨x^p⟩ + Σ a_i a_j G_p[i, j] = 0 (exact tables,
# nothing linearised).  At α = 0.9 a2 settles; at α = 0.5 and below it alternates — the
# signature of an asymptotic series.

# %%
alphas = np.array([0.9, 0.7, 0.5, 0.3])
print(f"{'alpha':>5} " + " ".join(f"{'a2 (K=' + str(K) + ')':>11}" for K in range(2, 6)))
for al in alphas:
    row = [hcs_sonine.gas(np.array([al]), K)[0][0, 1] for K in range(2, 6)]
    print(f"{al:5.2f} " + " ".join(f"{v:11.5f}" for v in row))

# %% [markdown]
# ## 2. The tracer operator as a free-gas kernel
# An impurity's velocity change v → v − μ21(1+α12)(σ̂·g)σ̂ is the elastic rule of a particle of
# mass ratio μ_eff = 2(1+μ)/(1+α12) − 1, so its collision operator is the hard-sphere free-gas
# kernel K(v' → v) = F∥(w)/(a² u).  The gas enters through F∥, the one-dimensional marginal of
# f2 along the momentum transfer: for f2 = f_M[1 + Σ a_k S_k] the derivation finds
# F∥ = e^{−w²}/√π [1 + Σ a_k L_k^{(−1/2)}(w²)] — each Sonine term is a temperature derivative
# of a Maxwellian, and stays one after the projection.

# %%
from derive import freegas as F
w = sp.Symbol("w", real=True)
marg = F.marginal()
laguerre = sp.exp(-w**2) / sp.sqrt(sp.pi) * F._sonine_sum(w**2, -sp.Rational(1, 2))
print("F_par(w) - exp(-w^2)/sqrt(pi) [1 + sum a_k L_k^(-1/2)(w^2)] =", sp.simplify(marg - laguerre))
print("loss rate of a Maxwellian gas:", sp.simplify(F.loss_rate().subs({ak: 0 for ak in F.GAS})))

# %% [markdown]
# ## 3. The gas without truncation
# A gas particle is an impurity with μ = ω = 1, α12 = α22: the gas HCS is the fixed point
# Φ2 = Φ1[Φ2] of the speed-grid solver, sought in the Sonine coefficients the kernel takes
# (a2 … a5) and ζ*, with γ = 1.  Against the DSMC validation set (all points pooled, errors
# inflated by the Birge ratio where they scatter):

# %%
def pooled(alpha, key):
    rows = [d for d in VALID if d["alpha"] == alpha]
    v = np.array([d[key] for d in rows])
    wt = np.array([d[key + "_err"] ** -2 for d in rows])
    m = wt @ v / wt.sum()
    birge = max(1.0, math.sqrt(wt @ (v - m) ** 2 / max(len(v) - 1, 1)))
    return m, birge * wt.sum() ** -0.5


print(f"{'alpha':>5} {'a2 Sonine K=5':>13} {'a2 exact':>9} {'a2 DSMC':>17} | {'a3 K=5':>8} {'a3 exact':>9} {'a3 DSMC':>17}")
for al in (0.9, 0.7, 0.5):
    s5 = hcs_sonine.gas(np.array([al]), 5)[0][0]
    ex = gas_exact(al)
    (m2, e2), (m3, e3) = pooled(al, "a2_gas"), pooled(al, "a3_gas")
    print(f"{al:5.2f} {s5[1]:13.5f} {ex[0]:9.5f} {m2:9.5f} ± {e2:.5f} | {s5[2]:8.5f} {ex[1]:9.5f} {m3:9.5f} ± {e3:.5f}")

# %% [markdown]
# The tail: the loss rate of a fast particle is π c (cross-section times speed), the drift
# (ζ*/2) c dΦ/dc, so ln Φ2 falls with slope −2π/ζ* at large c.

# %%
import matplotlib.pyplot as plt

fig, ax = plt.subplots(figsize=(6, 4))
c = np.linspace(0.0, 7.0, 300)   # the Sonine form (dashed) goes negative where it leaves the plot
for al in (0.9, 0.5, 0.1):
    *a, z, code = gas_exact(al)
    h = E.solve_hcs(al, 1.0, 1.0, alpha22=al, gas=a, zeta=z, n=80, m=48, q=32)
    phi = h.evaluate(c)
    (line,) = ax.semilogy(c, phi, label=f"α = {al}: tail-resolved")
    if al < 0.9:      # at α = 0.9, A = 2π/ζ* ≈ 20: e^{−Ac} wins over e^{−c²} only beyond c ≈ 10
        cc = np.array([5.0, 7.0])
        ax.semilogy(cc, h.evaluate(cc[:1]) * np.exp(-2 * np.pi / z * (cc - cc[0])), "k:", lw=1)
    s5 = hcs_sonine.gas(np.array([al]), 5)[0][0]
    x = c**2
    form = 1 + sum(s5[k - 1] * np.polyval(np.array(_hcs_tables.SPEED_SONINE[k])[::-1], x) for k in range(2, 6))
    ax.semilogy(c, np.exp(-x) / np.pi**1.5 * form, "--", lw=1, color=line.get_color())
ax.set_ylim(1e-15, 1)  # below, the grid solution is at its rounding floor
ax.set_xlabel("c = v/v0")
ax.set_ylabel("Φ2(c)")
ax.set_title("gas HCS: speed grid (solid), Sonine K = 5 (dashed), slope −2π/ζ* (dotted)")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# ## 4. The impurity: γ per Sonine order and on the grid
# At each validation point, γ against DSMC: the paper's first-Sonine γ (hcs_order=1), the
# order-5 Sonine HCS and the tail-resolving solver (on the tail-resolved gas).

# %%
print(f"{'point':28s} {'DSMC':>9} {'±':>7} | rel. error: {'M=1':>8} {'M=5':>8} {'exact':>8}")
for d in VALID:
    al, mu, om = d["alpha"], d["mu"], d["omega"]
    g = [td.temperature_ratio(al, mu, om, hcs_order=M) for M in (1, 5)]
    g.append(td.temperature_ratio(al, mu, om, hcs_order="exact"))
    print(f"{d['name']:28s} {d['gamma']:9.5f} {d['gamma_err']:7.5f} | {'':11s} "
          + " ".join(f"{100 * (x / d['gamma'] - 1):+7.3f}%" for x in g))

# %% [markdown]
# ## 5. Heavy impurities: the Santos–Dufty transition
# When the friction on an impurity at rest falls below half the cooling rate, the scaled
# impurity distribution stops peaking at zero speed: the heavy particle keeps a speed of its
# own while the gas cools.  The speed distribution 4πc²Φ1 at α = 0.9, ω = 1 on both sides of
# μ_c (the Maxwellian estimate μ_c + 1 = (1+α12)(1+ω)²/(√2(1−α22²)) gives 27.3):

# %%
fig, ax = plt.subplots(figsize=(6, 4))
for mu in (15.0, 25.0, 30.0, 35.0):
    h = E.solve_hcs(0.9, mu, 1.0)
    cs = np.linspace(0.0, h.c[np.argmax(h.c**2 * h.phi1)] * 3, 400)
    ax.plot(cs, 4 * np.pi * cs**2 * h.evaluate(cs), label=f"μ = {mu:g}: γ/μ = {h.gamma / mu:.3f}, Φ1 peak at c = {h.peak_speed():.3f}")
ax.set_xlabel("c = v/v0")
ax.set_ylabel("4π c² Φ1(c)")
ax.legend(fontsize=8)
plt.show()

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
# # 4. Theory vs DSMC
#
# Sec. IV of Garzó & Montanero: the committed DSMC campaign (`python -m paper.campaign`,
# files in `docs/data/`) beside the generated kernels.  Nothing is simulated here; the
# figures themselves are `python -m paper.figures` (docs/figures/).  D0[1] is the derived
# elastic first Sonine value — the printed (3.22)/(3.28c) has m1 where √(m1 m2) belongs —
# so D/D0[1] = (16√π/3)(σ12/σ2)² √μ12 D*.

# %%
import sys
from pathlib import Path
sys.path.insert(0, str(Path.cwd().parent))   # paper/ (the reproduction scripts) lives in the checkout, not installed
import json


import tracerdiff as td
from paper import campaign, ratio   # ratio: diffusion_ratio of the truncated values, no accuracy flag

man = json.loads((campaign.DATA / "manifest.json").read_text())
print("campaign settings:", man["settings"])
print("points on file:", len(man["points"]), " logged wall time: %.0f s" % man["wall_s_total_logged"])

# %% [markdown]
# ## Fig. 1: γ = T1/T
# DSMC γ (± 1 s.e.) against `temperature_ratio`; at μ = 2, α = 0.9 within 3 s.e., and every
# point of the figure within 1 %.

# %%
for mu, om in ((2, 1), (0.25, 0.5)):
    for a in campaign.ALPHAS:
        d = campaign.load(mu, om, a)
        th = float(td.temperature_ratio(a, mu, om))
        print(f"mu={mu:<5g} omega={om:<4g} alpha={a:.1f}  DSMC {d['gamma']:.4f} ± {d['gamma_err']:.4f}   theory {th:.4f}")
        assert abs(d["gamma"] / th - 1) < 0.01
d = campaign.load(2, 1, 0.9)
assert abs(d["gamma"] - float(td.temperature_ratio(0.9, 2, 1))) < 3 * d["gamma_err"]

# %% [markdown]
# ## Figs. 4–6: D/D0[1], DSMC vs the second Sonine approximation D[2]
# Within 3 % everywhere (the paper: "excellent agreement"); D[2] is closer than D[1] at the
# strongest dissipation of Fig. 4.

# %%
pts = (campaign.figure_points()["fig4"] + campaign.figure_points()["fig5"] + campaign.figure_points()["fig6"])
for p in dict.fromkeys(pts):
    mu, om, a, phi = p
    d = campaign.load(*p)
    d1 = float(ratio(a, mu, om, order=1))
    d2 = float(ratio(a, mu, om, order=2))
    print(f"mu={mu:<5g} omega={om:<4g} alpha={a:.1f}  DSMC {d['D_over_D01']:.4f} ± {d['D_over_D01_err']:.4f}"
          f"   D[1] {d1:.4f}   D[2] {d2:.4f}   D[2]/DSMC-1 = {100 * (d2 / d['D_over_D01'] - 1):+.2f}%")
    assert abs(d2 / d["D_over_D01"] - 1) < 0.03
d = campaign.load(1, 1, 0.5)
assert abs(ratio(0.5, 1, 1, order=2) - d["D_over_D01"]) < abs(ratio(0.5, 1, 1, order=1) - d["D_over_D01"])

# %% [markdown]
# ## Figs. 7–9: D(α)/D(1), DSMC reduced by its own α = 1 run
# Error of the ratio: both standard errors combined (independent seeds).  μ = 8, ω = 2
# (heavy impurity, Rayleigh side): D[2] within 3 %.

# %%
for mu, om, phi in ((8, 2, 0.0), (0.125, 0.5, 0.0), (0.25, 0.5, 0.2)):
    ref = campaign.load(mu, om, 1.0, phi)
    for a in campaign.ALPHAS[:-1]:
        d = campaign.load(mu, om, a, phi)
        q, qe = campaign.elastic_ratio(d, ref)
        t1 = float(ratio(a, mu, om, order=1, phi=phi, reference="elastic"))
        t2 = float(ratio(a, mu, om, order=2, phi=phi, reference="elastic"))
        print(f"mu={mu:<5g} omega={om:<4g} phi={phi:<4g} alpha={a:.1f}  DSMC {q:.4f} ± {qe:.4f}   D[1] {t1:.4f}   D[2] {t2:.4f}")
        if mu == 8:
            assert abs(t2 / q - 1) < 0.03

# %% [markdown]
# ## The paper's numbers
# `docs/paper_numbers.md` (from `python -m paper.paper_numbers`): recomputed here, the rows must
# agree with the committed table.

# %%
from paper import paper_numbers as pn
rows = pn.rows()
committed = json.loads((campaign.ROOT / "docs" / "paper_numbers.json").read_text())
for r in rows:
    print(f"[{'holds' if r['holds'] else 'NO   '}] {r['claim']}: paper {r['paper']}; ours {r['ours']}")
assert [(r["claim"], r["holds"]) for r in rows] == [(r["claim"], r["holds"]) for r in committed]

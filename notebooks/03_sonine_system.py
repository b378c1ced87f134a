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
# # 3. The Sonine system, its elastic limit, and Λ = D[2]/D[1]
#
# Sec. III and Appendices A–B.  (3.11) is projected on m1 v and S1(v) with
# 𝒜 = f_{1,M}[a1 v + a2 S1].  The −ζT∂T entries of the matrix (a11) come out of a
# symbolic T-derivative; the collision entries are ν_a*..ν_d* from the engine.

# %%
import numpy as np
import sympy as sp
from IPython.display import Math, display
from derive import symbols as S
from derive.diffusion import sonine_system
from derive.limits import limits

son = sonine_system()
print("matrix of (a11):", son.matrix)
print("right-hand side:", son.rhs.T)
assert son.zeta_parts[0, 0] == -S.zeta_star / 2

# %% [markdown]
# ## The elastic limit
# α12 = α22 = 1 gives c1 = c2 = 0, γ = 1, θ = μ, and Λ reduces exactly to Mason's (3.23):

# %%
lim = limits()
display(Math(r"\Lambda(\alpha=1) = " + sp.latex(sp.factor(lim["Lambda_elastic"]))))
mu = S.mu
assert sp.cancel(lim["Lambda_elastic"] - (30*mu**2 + 16*mu + 13) / (30*mu**2 + 16*mu + 12)) == 0
print("D0[1] =", lim["D01_physical"], "\n   = n2 x Chapman-Cowling:", sp.simplify(lim["D01_physical"] - lim["chapman_cowling"]) == 0)

# %% [markdown]
# ## Fig. 2: Λ vs α for (μ, ω) = (1/8, 1/2), (125/64, 5/4), (8, 2)

# %%
import tracerdiff as td
alpha = np.linspace(0.5, 1.0, 11)
for mu_, om in ((1/8, 1/2), (125/64, 5/4), (8, 2)):
    lam = td.Lambda(alpha, mu_, om)
    print(f"mu={mu_:.4g}, omega={om}:", np.round(lam, 5))
lam1 = td.Lambda(1.0, 1/8, 1/2)
lam8 = td.Lambda(1.0, 8, 2)
print(f"Lambda(1): {lam1:.5f} (paper: 1.069), {lam8:.6f} (paper: 1.00049)")
assert round(lam1, 3) == 1.069 and round(lam8, 5) == 1.00049

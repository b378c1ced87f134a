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
# # 2. The homogeneous cooling state and the temperature ratio
#
# Sec. II and Appendix C.  The gas: the v² and v⁴ moments of (2.13) with the Sonine form
# (2.14), linear in c2, give ζ2* (2.15bis) and c2 (2.15).  The impurity: the v² and v⁴
# moments of (2.16) with (2.18) give ζ1 = λ10 + λ11 c1 + λ12 c2 (c1)–(c4) and c1 (c10);
# ζ1 = ζ2 (c11) fixes γ = T1/T.

# %%
import numpy as np
import sympy as sp
from IPython.display import Math, display
from derive import symbols as S
from derive.gas_hcs import gas_hcs
from derive.impurity_hcs import impurity_hcs
from derive.check import compare
from derive import paper as P

gas = gas_hcs()
display(Math(r"\zeta_2^* = " + sp.latex(gas.zeta_star.subs(S.chi22, 1))))
display(Math(r"c_2 = " + sp.latex(sp.factor(gas.c2))))
assert compare(gas.c2, P.c2_printed())[0]

# %%
imp = impurity_hcs()
for name, lam, printed in zip(("lambda10", "lambda11", "lambda12"), imp.lam,
                              (P.lambda10(), P.lambda11(), P.lambda12())):
    ok, how = compare(lam, printed)
    print(f"{name}: {sp.factor(lam.subs(S.chi12, 1))}   [{'agrees' if ok else 'DIFFERS'}]")
    assert ok

# %% [markdown]
# ## Fig. 1: γ vs α (α12 = α22 = α) for (μ, ω) = (2, 1) and (1/4, 1/2)
# The generated kernels solve (c11) point by point, vectorized.

# %%
import tracerdiff as td
alpha = np.linspace(0.5, 1.0, 11)
import matplotlib.pyplot as plt
fig, ax = plt.subplots(figsize=(5, 3.4))
for mu, om in ((2, 1), (0.25, 0.5)):
    gam = td.temperature_ratio(alpha, mu, om)
    print(f"mu={mu}, omega={om}:", np.round(gam, 4))
    fine = np.linspace(0.5, 1.0, 101)
    ax.plot(fine, td.temperature_ratio(fine, mu, om), label=f"μ = {mu}, ω = {om}")
    assert abs(gam[-1] - 1) < 1e-12                   # elastic: equipartition
    assert (gam[:-1] > 1).all() if mu > 1 else (gam[:-1] < 1).all()
ax.set(xlabel="α", ylabel="γ = T1/T", title="Fig. 1: temperature ratio (first Sonine HCS)")
ax.legend()
plt.show()

# %% [markdown]
# Mechanically equivalent particles stay at γ = 1 with c1 = c2 at every α (self-diffusion):

# %%
r = td.temperature_ratio(alpha, 1, 1, full_output=True)
assert np.allclose(r.gamma, 1, atol=1e-13) and np.allclose(r.c1, r.c2, atol=1e-13)
print("self-diffusion: gamma = 1, c1 = c2 at all alpha")

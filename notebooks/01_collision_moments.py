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
# # 1. The collision-moment engine
#
# Garzó & Montanero, *Diffusion of impurities in a granular gas*, Appendix B.  Every
# collision integral of the paper is a moment (b7) of the collision rule (b8),
#
# $$\int d\mathbf v_1\, h(\mathbf v_1) J_{12}[f_1,f_2] = \sigma_{12}^2 \int d\mathbf v_1 d\mathbf v_2 f_1 f_2
#   \int d\hat\sigma\,\Theta(\hat\sigma\cdot\mathbf g)(\hat\sigma\cdot\mathbf g)[h(\mathbf v_1'')-h(\mathbf v_1)],
#   \quad \mathbf v_1''=\mathbf v_1-\mu_{21}(1+\alpha_{12})(\hat\sigma\cdot\mathbf g)\hat\sigma .$$
#
# For Gaussian × polynomial distributions the engine (`derive.collision`) does it exactly:
# rotational invariance fixes $\hat\sigma=\hat z$; the change of variables (b11)
# $\mathbf x = \mathbf v_1^*-\mathbf v_2^*$, $\mathbf y=\theta\mathbf v_1^*+\mathbf v_2^*$ factorizes the Gaussian;
# what is left are one-dimensional Gaussian moments.

# %%
import sympy as sp
from IPython.display import Math, display
from derive import symbols as S
from derive.collision import collision_moment, UnsupportedIntegrand
from derive.sonine import V, W, vsq, phi1, phi2

theta, a = S.theta, S.a

# %% [markdown]
# The Jacobian of (b11) and the factorized exponent, checked symbolically:

# %%
x, y = sp.symbols("x y")
v1 = (x + y) / (1 + theta)
v2 = (y - theta * x) / (1 + theta)
jac = sp.Matrix([[sp.diff(v1, x), sp.diff(v1, y)], [sp.diff(v2, x), sp.diff(v2, y)]]).det()
exponent = sp.factor(sp.expand(theta * v1**2 + v2**2))
print("Jacobian per component:", sp.factor(jac), "  exponent:", exponent)
assert sp.simplify(jac - 1 / (1 + theta)) == 0                   # (1+θ)^{-3} in 3-D
assert sp.simplify(exponent - (theta * x**2 + y**2) / (1 + theta)) == 0

# %% [markdown]
# ## ν_b: the integral the paper evaluates with (b11)
# (a4): ν_b ∝ ∫ v·J[f_{1,M} S_1, f_2].  In reduced units S_1 ∝ (θv² − 5/2)v.

# %%
fM = theta**sp.Rational(3, 2) * sp.exp(-theta * vsq(V))
S1 = (theta * vsq(V) - sp.Rational(5, 2)) * V
I_b = collision_moment(V, fM * S1, phi2(W), a=a)
display(Math(r"I_b = " + sp.latex(sp.factor(I_b))))

# %% [markdown]
# With the reduction ν_b* = ν_b/(Tν0) = −(2θ/3)(σ12/σ2)²(T1/T)π^{-3} I, this is (b12):

# %%
from derive.diffusion import collision_frequencies
nu_b = collision_frequencies()["nu_b"]
from derive import paper as P
from derive.check import compare
print(compare(nu_b, P.nu_b()))
assert compare(nu_b, P.nu_b())[0]

# %% [markdown]
# ## What the engine refuses
# A moment it cannot do exactly is an error, never a plausible number.

# %%
for bad in [sp.exp(vsq(V)) * V[0], sp.sqrt(vsq(V))]:
    try:
        collision_moment(bad, phi1(V), phi2(W), a=a)
    except UnsupportedIntegrand as e:
        print("refused:", e)
    else:
        raise AssertionError("should have been refused")

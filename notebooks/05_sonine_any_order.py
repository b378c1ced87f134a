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
# # 5. Beyond the paper: the Sonine system of any order N
#
# The paper stops at two Sonine polynomials.  Here (3.11) is projected on the whole basis
# v S_k(x), S_k = L_k^{(3/2)}, x = m1v²/(2T1), k < N, with 𝒜 = f_{1,M} Σ_k a_k S_k v and
# a_k = a_k*/(x1 ν0) as in (a11).  The system is  M a* = r  with
#
#   M_ij = −ζ* P_ij − χ12 (σ12/σ2)² C_ij,   D* = −a_0*/(2θ)   (from (3.13), (3.26)).
#
# derive/galerkin.py computes C_ij with the rules of the general engine (σ̂ = ẑ, the
# change of variables (b11), Gaussian moment tables) specialised to this family: once σ̂ = ẑ
# the transverse velocity components integrate to factorials, and a two-dimensional
# polynomial integral in (v_z, g_z) is left.

# %%
import os
import time
import numpy as np
import sympy as sp
from derive import galerkin as G, symbols as S

print("P (the -zeta T d/dT projections), 4x4:", G.time_derivative_matrix(4))
print("right-hand side r_i = (const, coefficient of c1):", G.rhs_table(4))
C00 = sp.factor(G.collision_entry_expr(0, 0))
print("C_00 =", C00)

# %% [markdown]
# ## Orders 1 and 2 are the paper's D[1], D[2]
# The N = 1, 2 solutions of the Galerkin system equal (3.20) and (a11)/(3.19) exactly;
# here at one rational point (the tests do more).

# %%
from derive.diffusion import sonine_system, NU_SYMBOLS, zeta_star
ss = sonine_system()
old = ss.Dstar_second.subs(dict(zip(NU_SYMBOLS, [ss.nu[k] for k in ("nu_a", "nu_b", "nu_c", "nu_d")])))
old = old.subs(zeta_star, G.zeta_star)
pt = {S.theta: sp.Rational(9, 4), S.a: sp.Rational(3, 5), S.c1: sp.Rational(-1, 20), S.c2: sp.Rational(1, 30),
      G.zeta_star: sp.Rational(1, 3), S.chi12: 1, S.s12: 1, S.gamma: sp.Rational(5, 4)}
new = G.galerkin_system(2).dstar()
print("D*[2] closed form:", sp.N(old.subs(pt), 30), "  Galerkin N = 2:", sp.N(new.subs(pt), 30))
assert sp.nsimplify(old.subs(pt) - new.subs(pt)) == 0

# %% [markdown]
# ## Cost per order
# The entries are polynomials in θ, a = μ21(1+α12) and c2; new entries at order N are the
# last row and column.  For the emitted kernels they are rewritten in τ = θ/(1+θ) ∈ (0,1),
# where the powers of θ and 1+θ divide out exactly (float64 evaluation in θ cancels badly).

# %%
nmax = 6 if os.environ.get("TRACERDIFF_QUICK") else G.N_MAX
t = time.process_time()
secs = G.derive_all(nmax)
print("CPU s per order:", [round(s, 2) for s in secs], " total", round(time.process_time() - t, 1))
q, table = G.tau_form(nmax - 1, nmax - 1)
print(f"C_{nmax-1}{nmax-1}: (1-tau)^{q} x polynomial with {len(table)} terms")

# %% [markdown]
# ## The elastic Lorentz gas: a check with closed-form matrix elements
# For m1 ≪ m2 at α = 1, −J[v h] = π n2 σ12² v · v h, so M_ij ∝ ∫ x² e^{-x} S_i S_j dx and
# D[N]/D[1] = M_00 (M_N⁻¹)_00: 1, 13/12, 425/384, … → 32/(9π).  The package at μ = 1e-7:

# %%
import tracerdiff as td
from derive.reference import lorentz_sequence as lorentz   # the exact sequence (derive/reference)

d1 = td.diffusion(1.0, 1e-7, 1.0, order=1, check_accuracy=False)   # 12 % off D: flagged by default


def tight(N):
    """A tighter float64 rounding bound for the N×N systems (D[1], D[2] are closed forms); the
    truncated values themselves (check_accuracy=False: the default check flags the slowly converging
    light-tracer orders)."""
    return {"float_rtol": 1e-6, "check_accuracy": False} if N >= 3 else {"check_accuracy": False}


for N in range(1, nmax + 1):
    exact = lorentz(N)
    dN = td.diffusion(1.0, 1e-7, 1.0, order=N, **tight(N))
    print(f"N={N}: exact {str(exact):>22s} = {float(exact):.8f}   package {dN / d1:.8f}")
    assert abs(dN / d1 / float(exact) - 1) < 1e-6
print("N -> infinity: 32/(9 pi) =", 32 / (9 * np.pi))

# %% [markdown]
# The light-tracer series converges slowly (D[10] is still 0.25 % below 32/(9π)): this
# is the regime where the paper guessed a third Sonine polynomial might be needed.
# ## Convergence at the paper's parameter sets, α = 0.7

# %%
import matplotlib.pyplot as plt
fig, ax = plt.subplots(figsize=(5, 3.4))
for mu, om in ((1, 1), (1 / 8, 1 / 2), (125 / 64, 5 / 4), (8, 2), (1 / 4, 1 / 2)):
    d = np.array([td.diffusion(0.7, mu, om, order=N, **tight(N)) for N in range(1, nmax + 1)])
    print(f"mu={mu:<7.4g} omega={om:<5}", " ".join(f"{v:.6f}" for v in d / d[-1]))
    ax.semilogy(range(2, nmax + 1), np.abs(np.diff(d)) / d[1:], "o-", ms=3, label=f"μ = {mu:.4g}, ω = {om}")
ax.set(xlabel="Sonine order N", ylabel="|D[N] − D[N−1]| / D[N]", title="α = 0.7: size of the Sonine corrections")
ax.legend(fontsize=7)
plt.show()
conv = td.diffusion(0.7, 1.0, 1.0, order="sonine", rtol=1e-6, full_output=True)
print("self-diffusion, order='sonine' (rtol 1e-6): order", conv.order, "D* =", conv.value)
assert conv.status == td.OK

# %% [markdown]
# At strong dissipation the series is asymptotic: at α = 0.5 the even and odd orders approach two
# limits 0.2 % apart, and `order="sonine"` says SERIES_DIVERGING instead of returning a number.
# `order="auto"` picks the cheapest model whose estimated error meets rtol — the exact table (the
# tail-resolving solver's answer by lookup, with its stated error), D[1], D[2], the converged D[N]
# or the exact solver itself (tracerdiff/solvers/exact.py) — and reports it:

# %%
for rt in (1e-2, 1e-3):
    conv = td.diffusion(0.5, 1.0, 1.0, order="sonine", rtol=rt, full_output=True)
    auto = td.diffusion(0.5, 1.0, 1.0, order="auto", rtol=rt, full_output=True)
    print(f"alpha=0.5, rtol={rt:g}: sonine D* = {conv.value:.6f} ({conv.reasons}); "
          f"auto D* = {auto.value:.6f} by {auto.method}, estimated error {auto.error:.1e}")
    assert np.isfinite(auto.value) and auto.error <= rt

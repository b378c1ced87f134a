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
# # 7. Hard disks: what changes with the dimension d
#
# The derivation is written for d dimensions (`dim=` in `derive` and in the runtime); the
# paper's spheres are d = 3, hard disks d = 2.  Four things carry the dimension:
#
# 1. the σ̂ integral of (b7) runs over the unit sphere $S^{d-1}$;
# 2. the Sonine polynomials of the speed are $L_k^{(d/2-1)}(x)$ (and $L_k^{(d/2)}$ for the
#    vector ones of (3.16));
# 3. the gas HCS: $\zeta^*(d)$ and van Noije–Ernst's $a_2(d)$;
# 4. the unit of rates, $\nu_0 = n_2\sigma_2^{d-1}v_0$, and with it every reduced coefficient.
#
# Below: each derived symbolically for d = 2 and d = 3, the elastic checks, γ and D for disks
# beside spheres, and the 2-D DSMC set (`docs/data/validation_2d/`, `python -m dsmc.validation --dim 2`).

# %%
import json
import math
import sys
from pathlib import Path
sys.path.insert(0, str(Path.cwd().parent))   # docs/ lives in the checkout, not installed

import numpy as np
import sympy as sp
from IPython.display import Math, display

import tracerdiff as td
from derive import symbols as S
from derive.gas_hcs import gas_hcs
from derive.limits import lambda_elastic
from derive.moments import flux_integral, sphere_area
from derive.sonine import sonine_coefficients

alpha = S.alpha22

# %% [markdown]
# ## 1. The σ̂ integral over $S^{d-1}$
# Rotational invariance makes the velocity integral independent of σ̂ (`derive.collision`), so
# $\int d\hat\sigma \to |S^{d-1}| = 2\pi^{d/2}/\Gamma(d/2)$; the flux factor integrates to
# $\int d\hat\sigma\,\Theta(\hat\sigma\cdot\hat g)(\hat\sigma\cdot\hat g)^n = \pi^{(d-1)/2}\Gamma(\frac{n+1}{2})/\Gamma(\frac{n+d}{2})$.
# Checked here against the direct angular integrals (polar angle θ from ĝ).

# %%
th = sp.symbols("theta", positive=True)
for d in (2, 3):
    for n in (1, 2, 3):
        if d == 2:      # σ̂ on the circle: ∫_{-π/2}^{π/2} cos^n θ dθ
            direct = sp.integrate(sp.cos(th)**n, (th, -sp.pi / 2, sp.pi / 2))
        else:           # on the sphere: 2π ∫_0^{π/2} cos^n θ sin θ dθ
            direct = 2 * sp.pi * sp.integrate(sp.cos(th)**n * sp.sin(th), (th, 0, sp.pi / 2))
        assert sp.simplify(direct - flux_integral(n, d)) == 0
    print(f"d = {d}:  |S^(d-1)| = {sphere_area(d)},  flux integral n=1: {flux_integral(1, d)}, "
          f"n=3: {sp.nsimplify(flux_integral(3, d))}")

# %% [markdown]
# ## 2. Laguerre polynomials $L_k^{(d/2-1)}$
# The speed distribution of a Maxwellian in d dimensions has the weight $x^{d/2-1}e^{-x}$,
# $x = c^2$: its orthogonal polynomials are $L_k^{(d/2-1)}$ — $L_k^{(0)}$ for disks, $L_k^{(1/2)}$
# for spheres (the paper's $S_{1/2}$).  `derive.sonine.sonine_coefficients` is the one definition;
# orthogonality is checked by quadrature.

# %%
x = sp.symbols("x", positive=True)
for d in (2, 3):
    order = sp.Rational(d, 2) - 1
    L = [sum(sp.Rational(c.numerator, c.denominator) * x**l
             for l, c in enumerate(sonine_coefficients(k, order))) for k in range(4)]
    display(Math(rf"d={d}:\ " + r",\ ".join(rf"L_{k}^{{({sp.latex(order)})}} = {sp.latex(sp.expand(p))}"
                                               for k, p in enumerate(L[1:], 1))))
    gram = [[sp.integrate(L[i] * L[j] * x**order * sp.exp(-x), (x, 0, sp.oo)) for j in range(4)] for i in range(4)]
    assert all(gram[i][j] == 0 for i in range(4) for j in range(4) if i != j)

# %% [markdown]
# ## 3. The gas HCS: ζ*(d) and a2(d)
# `derive.gas_hcs(dim)`: the v² and v⁴ moments of (2.13), linear in $c_2 = 2a_2$.  The result is
# compared with van Noije & Ernst's closed form (Granular Matter 1, 57 (1998)),
# $a_2 = 16(1-\alpha)(1-2\alpha^2)/[9+24d-\alpha(41-8d)+30\alpha^2(1-\alpha)]$ and
# $\zeta^* = \frac{\sqrt{2}\,\pi^{(d-1)/2}}{d\,\Gamma(d/2)}(1-\alpha^2)(1+\tfrac{3}{16}a_2)$.

# %%
hcs = {}
for d in (2, 3):
    g = gas_hcs(d)
    a2 = sp.factor(g.c2 / 2)
    zeta = sp.factor(g.zeta_star.subs({S.chi22: 1, S.c2: 2 * a2}))
    a2_vne = 16 * (1 - alpha) * (1 - 2 * alpha**2) / (9 + 24 * d - alpha * (41 - 8 * d) + 30 * alpha**2 * (1 - alpha))
    zeta_vne = (sp.sqrt(2) * sp.pi**sp.Rational(d - 1, 2) / (d * sp.gamma(sp.Rational(d, 2)))
                * (1 - alpha**2) * (1 + sp.Rational(3, 16) * a2_vne))
    assert sp.simplify(a2 - a2_vne) == 0 and sp.simplify(zeta - zeta_vne) == 0
    hcs[d] = (a2, zeta)
    display(Math(rf"d={d}:\quad a_2 = {sp.latex(a2)},\qquad \zeta^* = {sp.latex(sp.factor(g.zeta_star.subs(S.chi22, 1)))}"))
for a in (0.5, 0.7, 0.9):
    print(f"alpha = {a}:  a2(d=2) = {float(hcs[2][0].subs(alpha, a)):+.5f}  a2(d=3) = {float(hcs[3][0].subs(alpha, a)):+.5f}"
          f"   zeta*(d=2) = {float(hcs[2][1].subs(alpha, a)):.5f}  zeta*(d=3) = {float(hcs[3][1].subs(alpha, a)):.5f}")
    assert np.isclose(float(hcs[2][1].subs(alpha, a)), float(td.zeta_star(a, dim=2)), rtol=1e-12)

# %% [markdown]
# ## 4. Elastic checks
# **Self-diffusion of disks.**  At α = 1, μ = ω = 1 the first Sonine value is
# $D^*[1] = \frac{d\,\Gamma(d/2)}{8\pi^{(d-1)/2}}\sqrt 2$: $1/(2\sqrt{2\pi})$ for disks,
# $3\sqrt2/(16\sqrt\pi)$ for spheres.
#
# **Lorentz limit** (μ → 0, elastic).  The collision frequency of a light particle is ∝ v in any
# d, so $D_{\rm exact}/D[1] = \langle v\rangle\langle v^3\rangle/\langle v^2\rangle^2$ over the
# d-dimensional Maxwellian: derived here from $\langle v^n\rangle = \Gamma(\frac{d+n}{2})/\Gamma(\frac d2)$
# it is 3π/8 for disks and 32/(9π) for spheres.  The second Sonine approximation gets
# Mason's ratio Λ = D[2]/D[1] (3.23), derived in d dimensions by `derive.limits.lambda_elastic`,
# whose μ → 0 limit is compared with the runtime at μ = 10⁻⁴.

# %%
for d in (2, 3):
    want = d * sp.gamma(sp.Rational(d, 2)) / (8 * sp.pi**sp.Rational(d - 1, 2)) * sp.sqrt(2)
    got = float(td.diffusion(1.0, 1, 1, order=1, dim=d))
    print(f"d = {d}: D*[1](alpha=1, mu=omega=1) = {got:.12f}   closed form {sp.nsimplify(want)} = {float(want):.12f}")
    assert np.isclose(got, float(want), rtol=1e-12)
assert np.isclose(float(td.diffusion(1.0, 1, 1, order=1, dim=2)), 1 / (2 * math.sqrt(2 * math.pi)), rtol=1e-12)

mom = lambda n, d: sp.gamma(sp.Rational(d + n, 2)) / sp.gamma(sp.Rational(d, 2))
for d, closed in ((2, 3 * sp.pi / 8), (3, 32 / (9 * sp.pi))):
    ratio = sp.simplify(mom(1, d) * mom(3, d) / mom(2, d)**2)
    lam0 = sp.limit(lambda_elastic(d), S.mu, 0)
    # the truncated closed forms themselves (3-D: the default accuracy check flags D[1] of a light impurity)
    run = float(td.diffusion(1.0, 1e-4, 1, order=2, dim=d, check_accuracy=False)
                / td.diffusion(1.0, 1e-4, 1, order=1, dim=d, check_accuracy=False))
    print(f"d = {d}: Lorentz D_exact/D[1] = {ratio} = {float(ratio):.5f};  D[2]/D[1] -> Lambda(mu->0) = {lam0}"
          f" = {float(lam0):.5f};  runtime at mu=1e-4: {run:.5f}")
    assert sp.simplify(ratio - closed) == 0 and abs(run - float(lam0)) < 1e-4

# %% [markdown]
# ## 5. γ = T1/T for disks beside spheres
# Fig. 1's two cases ((μ, ω) = (2, 1) and (1/4, 1/2)), first Sonine HCS, and the Fig. 8 case
# (μ = 1/8, ω = 1/2) for D(α)/D(1).  The figures themselves are
# `python -m paper.figures --only fig1_disks --only fig8_disks` (docs/figures/).

# %%
import matplotlib.pyplot as plt

al = np.linspace(0.5, 1.0, 51)
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
for (mu, om), c in (((2, 1), "C0"), ((0.25, 0.5), "C3")):
    ax1.plot(al, td.temperature_ratio(al, mu, om, dim=2), "-", color=c, label=f"disks μ={mu:g}, ω={om:g}")
    ax1.plot(al, td.temperature_ratio(al, mu, om), "--", color=c, lw=1, label=f"spheres μ={mu:g}, ω={om:g}")
    for a in (0.5, 0.7, 0.9):
        g2, g3 = float(td.temperature_ratio(a, mu, om, dim=2)), float(td.temperature_ratio(a, mu, om))
        print(f"mu={mu:<4g} omega={om:<4g} alpha={a}:  gamma disks {g2:.5f}  spheres {g3:.5f}")
# the truncated expansions at every α, as the paper's Fig. 8 (no default accuracy flag)
truncated = dict(reference="elastic", check_accuracy=False)
for dim, c in ((2, "k"), (3, "0.55")):
    for order, ls in ((1, "--"), (2, "-")):
        ax2.plot(al, td.diffusion_ratio(al, 0.125, 0.5, order=order, dim=dim, **truncated), ls, color=c,
                 label=f"{'disks' if dim == 2 else 'spheres'} D[{order}](α)/D[{order}](1)")
for a in (0.5, 0.7, 0.9):
    r = [float(td.diffusion_ratio(a, 0.125, 0.5, order=o, dim=d, **truncated)) for d in (2, 3) for o in (1, 2)]
    print(f"mu=1/8 omega=1/2 alpha={a}:  D(a)/D(1) disks D[1] {r[0]:.5f} D[2] {r[1]:.5f};  spheres D[1] {r[2]:.5f} D[2] {r[3]:.5f}")
ax1.set(xlabel="α", ylabel="γ = T1/T", title="γ, d = 2 (solid) and 3 (dashed)")
ax2.set(xlabel="α", ylabel="D(α)/D(1)", title="μ = 1/8, ω = 1/2")
for ax in (ax1, ax2):
    ax.grid(alpha=0.3), ax.legend(fontsize=7)
fig.tight_layout()
plt.show()

# %% [markdown]
# ## 6. DSMC vs theory for disks
# Every complete point of the 2-D validation set against the runtime (first Sonine γ, second
# Sonine D*), the DSMC D* by the chord of the mean-square displacement, errors = standard error
# over replicas.  Asserted: γ within max(1 %, 3 s.e.) and D*[2] within 8 % (the second Sonine
# approximation's error grows with dissipation and with the mass ratio; the deviations are the
# numbers to read).  μ = 8, ω = 2, α = 0.5 lies above the disks' Maxwellian estimate of the
# Santos–Dufty point (μ = 7.49) but below the located one (μ_c = 9.45, generated/_phase_table_2d.py):
# not ordered, so the Sonine numbers are returned (the 2-D exact solver there: γ 6.0485, D* 3.6721,
# both within the DSMC errors); D*[2], 6 % low, shows the second Sonine approximation tiring near
# μ_c.  Beyond μ_c the runtime returns NaN with status ORDERED_PHASE, not a number (printed —).

# %%
data = Path.cwd().parent / "docs" / "data" / "validation_2d"
pts = [json.loads(f.read_text()) for f in sorted(data.glob("*.json"))]
pts = [p for p in pts if p.get("kind") == "normal" and p.get("complete")]
print(f"{'point':28s} {'gamma DSMC':>18s} {'theory':>8s} {'dev':>7s}   {'D* DSMC':>18s} {'D*[2]':>8s} {'dev':>7s}")
for p in pts:
    a, mu, om = p["alpha"], p["mu"], p["omega"]
    g = float(td.temperature_ratio(a, mu, om, dim=2))
    D = float(td.diffusion(a, mu, om, order=2, dim=2))
    gs = f"{p['gamma']:.5f} ± {p['gamma_err']:.5f}"
    Ds = f"{p['D_star']:.5f} ± {p['D_star_err']:.5f}"
    if math.isfinite(g) and math.isfinite(D):
        print(f"{p['name']:28s} {gs:>18s} {g:8.5f} {100 * (g / p['gamma'] - 1):+6.2f}%   {Ds:>18s} {D:8.5f} {100 * (D / p['D_star'] - 1):+6.2f}%")
        assert abs(g / p["gamma"] - 1) < max(0.01, 3 * p["gamma_err"] / p["gamma"])
        assert abs(D / p["D_star"] - 1) < 0.08
    else:
        st = int(td.temperature_ratio(a, mu, om, dim=2, full_output=True).status)
        print(f"{p['name']:28s} {gs:>18s} {'—':>8s} {'':7s}   {Ds:>18s} {'—':>8s}   NaN, status "
              f"{'ORDERED_PHASE' if st == td.ORDERED_PHASE else st}")

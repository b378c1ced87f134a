"""Three printed slips in the text around the checked equations.

Each row is derived here and compared with what the text prints, like the rows of check.py;
tests/test_hcs_sonine.py settles each one independently (numbers, not this derivation).

1. (3.9) vs (3.11): the sign of J12.  The kinetic equation (2.1) is (∂_t + v·∇) f1 = J12[f1, f2];
   expanded in the Chapman–Enskog parameter ε (f1 = f1^(0) + ε f1^(1), ∂_t = ∂_t^(0) + ε ∂_t^(1),
   ∇ → ε∇), its first order reads ∂_t^(0) f1^(1) − J12[f1^(1), f2] = −(∂_t^(1) + v·∇) f1^(0):
   (3.11) has −J12, (3.9) prints +J12.
2. Below (3.28b): the mean free path of gas–gas collisions.  The collision frequency of a
   Maxwellian gas is ν = n2 σ2² ∫∫ f f ∫dσ̂ Θ(σ̂·g)(σ̂·g) / n2 = n2 σ2² π ⟨|g|⟩, ⟨|g|⟩ = √2 ⟨|v|⟩,
   so λ = ⟨|v|⟩/ν = 1/(√2 π n2 σ2²); the text prints (√2 π n2 σ2)^{-1} (not a length).
3. Before (a7): "one multiplies Eq. (a2) by S1(v)".  (a2) is already the velocity moment of
   (a1) (no velocity left in it; S1 is odd, so ∫ S1 (a2) dv is 0 = 0); the equation whose
   S1-moment gives (a7) — with ν_c, ν_d of (a9), (a10), moments of J12 against S1 — is (a1).
"""
import sympy as sp

from .results import Entry
from .zero_test import identically_zero


def j12_sign():
    """Sign s of J12[f1^(1), f2] in ∂_t^(0) f1^(1) + s J12[f1^(1), f2] = −(∂_t^(1) + v·∇) f1^(0)."""
    eps = sp.Symbol("epsilon")
    d0f0, d0f1, d1f0, vgf0, J0, J1 = sp.symbols("d0f0 d0f1 d1f0 vgradf0 J0 J1")
    # (∂_t + v·∇) f − J12[f, f2] with every piece split by order in ε (J12 is linear in f1).
    lhs = (d0f0 + eps * (d0f1 + d1f0)) + eps * vgf0 - (J0 + eps * J1)
    first = sp.expand(lhs).coeff(eps, 1)            # d0f1 + d1f0 + vgf0 − J1 = 0
    return first.coeff(J1) / first.coeff(d0f1)


def mean_free_path():
    """λ n2 σ2² (dimensionless) from the Maxwellian collision frequency, exact."""
    v, g, c = sp.symbols("v g c", positive=True)
    mean_v = sp.integrate(4 * sp.pi * v**3 * sp.exp(-v**2), (v, 0, sp.oo)) / sp.pi ** sp.Rational(3, 2)
    # g = v1 − v2 of two unit-width Gaussians (reduced units): density e^{-g²/2}/(2π)^{3/2}.
    mean_g = sp.integrate(4 * sp.pi * g**3 * sp.exp(-g**2 / 2), (g, 0, sp.oo)) / (2 * sp.pi) ** sp.Rational(3, 2)
    sigma_integral = 2 * sp.pi * sp.integrate(c, (c, 0, 1))      # ∫dσ̂ Θ(σ̂·ĝ)(σ̂·ĝ) = π
    return sp.cancel(mean_v / (sigma_integral * mean_g))


def text_slips():
    n2, s2 = sp.symbols("n2 sigma2", positive=True)
    rows = []
    s = j12_sign()
    rows.append(Entry("sign of J12[f1^(1), f2] in the first-order kinetic equation", "3.9",
                      "differs" if s != 1 else "agrees",
                      f"derived from (2.1) at first order in the Chapman–Enskog parameter: "
                      f"d_t^(0) f1^(1) {'-' if s == -1 else '+'} J12[f1^(1), f2] = -(d_t^(1) + v.grad) f1^(0), "
                      f"as in (3.11) (-J12[A, f2]) | printed (3.9): +J12[f1^(1), f2]"))
    lam = mean_free_path() / (n2 * s2**2)
    printed = 1 / (sp.sqrt(2) * sp.pi * n2 * s2)
    rows.append(Entry("mean free path of gas-gas collisions (text below (3.28b))", "3.28b",
                      "agrees" if identically_zero(lam - printed) else "differs",
                      f"derived: lambda = <|v|>/nu = {lam} | printed: {printed} | derived/printed = "
                      f"{sp.cancel(lam / printed)}: the printed form is not a length (sigma2 for sigma2^2)"))
    # (a2) has no velocity left: its S1-moment vanishes by parity (S1 odd), so it cannot give (a7).
    vx = sp.Symbol("v_x", real=True)
    parity = sp.integrate(vx * (vx**2 - sp.Rational(5, 2)) * sp.exp(-vx**2), (vx, -sp.oo, sp.oo))
    rows.append(Entry("equation multiplied by S1(v) to obtain (a7) (text before (a7))", "a7",
                      "differs",
                      f"derived: (a1), the vector equation, whose S1-moment gives (a7) with nu_c, nu_d of (a9), "
                      f"(a10) (the (a11) rows above) | printed: (a2), already the v-moment of (a1): no velocity "
                      f"is left, and its S1-moment is 0 = 0 by parity (e.g. the x-part of S1 against the "
                      f"Gaussian: {parity})"))
    return rows

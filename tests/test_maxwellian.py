"""The Maxwellian-level quantities are defined once (tracerdiff/solvers/maxwellian.py, the
emitted kernels, tracerdiff.validate's σ12/σ2) and dsmc, the benchmarks and paper/ call them.

Expected values: the paper's printed λ10 (c2), ν_a* (b1) and ζ* (3.21) (derive/paper.py),
solved and evaluated in 30-digit mpmath; a Monte Carlo of ⟨|c1 − c2|⟩ for the collision rates;
and for "once", the source itself: no module outside the definitions retypes them."""
import math
import re
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

from derive import paper as P
from derive import symbols as S
from dsmc import estimates
from generated import _kernels as K
from tracerdiff.solvers import maxwellian
from tracerdiff.solvers.grid import GAS_K
from tracerdiff.solvers.hcs_sonine import HCS_MAX
from tracerdiff.validate import collision_scale, size_ratio

ROOT = Path(__file__).resolve().parents[1]
POINTS = [(0.9, 2.0, 1.0, 0.9, 0.0), (0.7, 0.125, 0.5, 0.7, 0.0), (0.5, 8.0, 2.0, 0.8, 0.2),
          (0.8, 0.25, 0.5, 0.6, 0.4), (0.95, 100.0, 1.0, 0.95, 0.0), (0.3, 1.0, 3.0, 0.5, 0.1)]


def _mp(expr, *args):
    return sp.lambdify(args, expr, modules="mpmath")


LAMBDA10 = _mp(P.lambda10(), S.theta, S.mu21, S.alpha)
NU_A = _mp(P.nu_a().subs(S.c2, 0), S.theta, S.mu21, S.alpha, S.s12)
ZETA = _mp(P.zeta_star_printed().subs(S.c2, 0), S.alpha22)


def _chi(phi, omega):
    """(5.1), (5.2) typed as printed (Sec. V): χ22 = (1 − φ/2)/(1 − φ)³, χ12 = 1/(1 − φ) +
    3 ω φ/((1 + ω)(1 − φ)²) + 2 ω² φ²/((1 + ω)²(1 − φ)³)."""
    phi, omega = mp.mpf(phi), mp.mpf(omega)
    chi22 = (1 - phi / 2) / (1 - phi) ** 3
    chi12 = 1 / (1 - phi) + 3 * omega * phi / ((1 + omega) * (1 - phi) ** 2) \
        + 2 * omega**2 * phi**2 / ((1 + omega) ** 2 * (1 - phi) ** 3)
    return chi12, chi22


def _gamma_mp(alpha, mu, omega, alpha22, phi):
    """The Gaussian γ from the printed (c2), (3.21): χ12 s12² λ10(θ) = χ22 ζ*(c2 = 0), θ = μ/γ."""
    with mp.workdps(30):
        chi12, chi22 = _chi(phi, omega)
        s12 = (1 + mp.mpf(omega)) / 2
        m21 = 1 / (1 + mp.mpf(mu))
        target = chi22 * ZETA(mp.mpf(alpha22))
        f = lambda lg: chi12 * s12**2 * LAMBDA10(mu / mp.exp(lg), m21, mp.mpf(alpha)) - target
        lo, hi = mp.mpf(-30), mp.mpf(30)
        for _ in range(130):                      # λ10 grows with γ: bisection in ln γ
            mid = (lo + hi) / 2
            lo, hi = (lo, mid) if f(mid) > 0 else (mid, hi)
        return mp.exp((lo + hi) / 2), chi12, s12


@pytest.mark.parametrize("point", POINTS)
def test_gaussian_gamma_nu_a_zeta_against_the_printed_forms(point):
    alpha, mu, omega, alpha22, phi = point
    g, chi12, s12 = _gamma_mp(*point)
    assert estimates.gamma_maxwellian(*point) == pytest.approx(float(g), rel=1e-12)
    assert float(maxwellian.gamma_gaussian(*point)) == pytest.approx(float(g), rel=1e-12)
    with mp.workdps(30):
        nua = chi12 * NU_A(mu / g, 1 / (1 + mp.mpf(mu)), mp.mpf(alpha), s12)
        zeta = _chi(phi, omega)[1] * ZETA(mp.mpf(alpha22))
        # dζ1/d ln γ by a 30-digit central difference of the printed λ10
        h = mp.mpf(10) ** -10
        lam = lambda gg: chi12 * s12**2 * LAMBDA10(mu / gg, 1 / (1 + mp.mpf(mu)), mp.mpf(alpha))
        kappa = (lam(g * mp.exp(h)) - lam(g * mp.exp(-h))) / (2 * h)
    rt = estimates.relaxation_times(alpha, mu, omega, alpha22, phi)
    assert rt["nu_a"] == pytest.approx(float(nua), rel=1e-12)
    assert rt["zeta"] == pytest.approx(float(zeta), rel=1e-13)
    assert rt["tau_v"] == pytest.approx(float(1 / (nua - zeta / 2)), rel=1e-11)
    assert rt["tau_E"] == pytest.approx(float(1 / kappa), rel=1e-11)


def test_gaussian_gamma_beyond_the_old_bisection_window():
    """Heavy impurities at strong dissipation: γ ≈ 3e5 > e^12, where the former bisection in
    ln γ ∈ [−12, 12] returned its edge; the runtime's root is the printed (c2)'s."""
    point = (0.7, 300.0, 1.0, 0.7, 0.0)
    g = float(_gamma_mp(*point)[0])
    assert g > math.exp(12)
    assert estimates.gamma_maxwellian(*point) == pytest.approx(g, rel=1e-9)


def test_collision_rates_against_monte_carlo():
    """π χ (σ12/σ2)² ⟨|c1 − c2|⟩ with Maxwellian velocities, c in v0 = √(2T/m2): gas components
    of variance 1/2, impurity 1/(2θ), θ = μ/γ (10⁶ samples; 4 standard errors)."""
    rng = np.random.default_rng(7)
    n = 1_000_000
    for gamma, mu, omega, phi in ((1.0, 1.0, 1.0, 0.0), (1.3, 0.125, 0.5, 0.2), (0.9, 8.0, 2.0, 0.0)):
        c2 = rng.normal(0.0, math.sqrt(0.5), (n, 3))
        c1 = rng.normal(0.0, math.sqrt(gamma / (2 * mu)), (n, 3))
        g = np.linalg.norm(c1 - c2, axis=1)
        chi12 = float(_chi(phi, omega)[0])
        expect = math.pi * chi12 * ((1 + omega) / 2) ** 2 * g.mean()
        err = math.pi * chi12 * ((1 + omega) / 2) ** 2 * g.std() / math.sqrt(n)
        assert abs(estimates.collision_rate_impurity(gamma, mu, omega, phi) - expect) < 4 * err
    # the gas with itself: 2√(2π) χ22 exactly (⟨|g|⟩ = 2√(2/π) for unit-variance components)
    assert estimates.DILUTE_COLLISION_RATE == 2.0 * math.sqrt(2.0 * math.pi)
    assert estimates.collision_rate_gas(0.3) == pytest.approx(float(_chi(0.3, 1.0)[1]) * 2 * math.sqrt(2 * math.pi),
                                                              rel=1e-15)


def test_size_ratio_and_scale():
    assert size_ratio(0.5) == 0.75 and size_ratio(2.0) == 1.5
    assert float(collision_scale(2.0, 0.2)) == pytest.approx(float(_chi(0.2, 2.0)[0]) * 2.25, rel=1e-15)


def test_mu_c_estimate_against_the_printed_nu_a():
    """ν_a*(θ → ∞) of (b1) with c2 = 0 equals ζ*/2 of (3.21) at the estimate (mpmath)."""
    for alpha, alpha22, omega, phi in ((0.9, 0.9, 1.0, 0.0), (0.7, 0.5, 2.0, 0.2), (0.5, 0.8, 0.5, 0.4)):
        mu_c = float(maxwellian.mu_c_estimate(alpha, alpha22, omega, phi))
        with mp.workdps(30):
            chi12, chi22 = _chi(phi, omega)
            nua_inf = chi12 * NU_A(mp.mpf(10) ** 12, 1 / (1 + mp.mpf(mu_c)), mp.mpf(alpha), (1 + mp.mpf(omega)) / 2)
            assert float(nua_inf / (chi22 * ZETA(mp.mpf(alpha22)) / 2)) == pytest.approx(1.0, rel=1e-10)


def test_sonine_order_limits_are_one_constant_each():
    """The free-gas kernel takes a_2 … a_HCS_MAX (derive/freegas.py reads HCS_MAX), and the
    exact solver's background is as long (GAS_K is HCS_MAX, not a second 5)."""
    import inspect

    from generated import _freegas as fg
    gas_args = {name for f in (getattr(fg, n) for n in dir(fg) if not n.startswith("_"))
                if callable(f) for name in inspect.signature(f).parameters if re.fullmatch(r"a\d+", name)}
    assert gas_args == {f"a{k}" for k in range(2, HCS_MAX + 1)}
    assert GAS_K == HCS_MAX
    src = (ROOT / "tracerdiff" / "solvers" / "grid.py").read_text()
    assert not re.search(r"^GAS_K\s*=\s*\d", src, re.M)


# Formulas that have one definition (the module named), as they were typed elsewhere: (1 + ω)/2 and
# its square, the Maxwellian rates' √π constants, the table prefactors (8/3)√π, 4√π, 4√(2π).
RETYPED = [
    (r"\(\s*1(\.0)?\s*\+\s*om(ega)?\s*\)\s*/\s*2|0\.5\s*\*\s*\(\s*1(\.0)?\s*\+\s*om", "tracerdiff/validate.py: size_ratio"),
    (r"\(\s*1(\.0)?\s*\+\s*om(ega)?\s*\)\s*\*\*\s*2", "tracerdiff/validate.py: collision_scale"),
    (r"sqrt\(\s*(math|np)\.pi\s*\)|sqrt\(\s*2(\.0)?\s*\*\s*(math|np)\.pi\s*\)", "the emitted kernels and tables"),
    (r"8(\.0)?\s*/\s*3(\.0)?\s*\*", "the emitted tables' prefactor"),
]
ALLOWED = {"tracerdiff/validate.py": (0,), "tracerdiff/solvers/maxwellian.py": (2,)}


def test_no_formula_is_typed_twice():
    """tracerdiff/, dsmc/, benchmarks/ and paper/ (tests type their independent closed forms on
    purpose): each pattern only in its one home."""
    bad = []
    for folder in ("tracerdiff", "dsmc", "benchmarks", "paper"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            rel = str(path.relative_to(ROOT))
            text = path.read_text()
            for k, (pattern, home) in enumerate(RETYPED):
                if k in ALLOWED.get(rel, ()):
                    continue
                for m in re.finditer(pattern, text):
                    line = text.count("\n", 0, m.start()) + 1
                    bad.append(f"{rel}:{line}: {m.group(0)!r} (defined in {home})")
    assert not bad, "\n".join(bad)

"""The derivation (derive/) against the paper, the limits, and independent quadrature.

Expected values come from: the paper's closed forms, limits derived by hand (Mason's
ratio, Chapman–Cowling), and `derive.reference.quadrature` (tensor-product Gauss rules sharing no
code with the engine) for the entries where the derivation and the print differ.
"""
import math

import numpy as np
import pytest
import sympy as sp

from derive import symbols as S
from derive import paper as P
from derive.check import paper_check
from derive.diffusion import sonine_system
from derive.gas_hcs import gas_hcs
from derive.impurity_hcs import impurity_hcs
from derive.limits import limits
from derive.results import canonical
from derive.reference.quadrature import collision_moment_quadrature


@pytest.fixture(scope="module")
def table():
    return {(r.equation, r.quantity): r for r in paper_check()}


# Where the print and the derivation part, and the independent evidence for each.
DIFFERS = {
    ("2.12", "normalization of f2 (density prefactor)"),
    ("2.17", "normalization of f1 (density prefactor)"),
    ("b2", "nu_c*"),
    ("b3", "nu_d*"),
    ("b4", "A_c, c2 part (coefficient of c2)"),
    ("b5", "A_d, c2-free part"),
    ("3.22", "D0[1] (elastic limit of D[1])"),
    ("3.28c", "D/D0[1] in terms of D*"),
    # Three slips in the text (derive/slips.py; settled in tests/test_hcs_sonine.py).
    ("3.9", "sign of J12[f1^(1), f2] in the first-order kinetic equation"),
    ("3.28b", "mean free path of gas-gas collisions (text below (3.28b))"),
    ("a7", "equation multiplied by S1(v) to obtain (a7) (text before (a7))"),
}


def test_table_statuses(table):
    differs = {k for k, r in table.items() if r.status == "differs"}
    assert differs == DIFFERS
    assert all(r.status in ("agrees", "differs") for r in table.values())
    # Every printed closed form of Secs. II-III and Appendices A-C has a row.
    labels = {eq for eq, _ in table}
    for eq in ("2.12", "2.15", "2.15bis", "2.17", "3.17", "3.19", "3.20", "3.21", "3.22", "3.23",
               "3.28c", "a6", "a11", "a12", "b1", "b2", "b3", "b4", "b5", "b12",
               "c1", "c2", "c3", "c4", "c5", "c6", "c7", "c8", "c9", "c10", "c11"):
        assert eq in labels, eq


def test_json_table_is_the_committed_one(table):
    import json
    from pathlib import Path
    committed = json.loads((Path(__file__).parent.parent / "generated" / "paper_check.json").read_text())
    assert [(r["equation"], r["quantity"], r["status"]) for r in committed] == \
        [(r.equation, r.quantity, r.status) for r in paper_check()]
    assert set(committed[0]) == {"quantity", "equation", "status", "detail"}


# --- the gas and the impurity HCS against the printed forms (exact) ----------------------

def test_gas_hcs_matches_2_15():
    g = gas_hcs()
    assert sp.simplify(g.c2 - P.c2_printed()) == 0
    assert sp.simplify(g.zeta_star.subs(S.chi22, 1) - P.zeta2_printed()) == 0
    assert g.v2_identity == 0


def test_elastic_gas_has_no_cooling_and_no_c2():
    g = gas_hcs()
    assert g.c2.subs(S.alpha22, 1) == 0
    assert g.zeta_star.subs(S.alpha22, 1) == 0


# --- limits --------------------------------------------------------------------------------

def test_mason_ratio_3_23_exact():
    mu = S.mu
    assert sp.cancel(limits()["Lambda_elastic"] - (30 * mu**2 + 16 * mu + 13) / (30 * mu**2 + 16 * mu + 12)) == 0


def test_elastic_D01_is_chapman_cowling():
    lim = limits()
    # Chapman & Cowling, rigid elastic spheres, first approximation, written by hand here:
    # n [D12]_1 = 3/(8 σ12²) sqrt(kT (m1+m2) / (2π m1 m2)); D of (3.12) = n2 [D12].
    sigma12 = S.s12 * S.sigma2
    cc = sp.Rational(3, 8) / sigma12**2 * sp.sqrt(S.T * (S.m1 + S.m2) / (2 * sp.pi * S.m1 * S.m2))
    assert sp.simplify(lim["D01_physical"] - cc) == 0
    # The print (3.22) differs by sqrt(m1/m2): equal only for equal masses.
    ratio = sp.simplify(lim["D01_physical"] / P.D0_first())
    assert sp.simplify(ratio - sp.sqrt(S.m1 / S.m2)) == 0


def test_elastic_hcs_is_equilibrium():
    lim = limits()
    assert lim["elastic_c1"] == 0 and lim["elastic_cooling_at_gamma1"] == 0


def test_self_diffusion_reduction():
    lim = limits()
    assert lim["self_c1_minus_c2"] == 0          # c1 = c2
    assert lim["self_cooling_at_gamma1"] == 0    # γ = 1 solves (c11) at every α


def test_D_over_D01_prefactor():
    # Derived from (3.26) and D0[1]: D/D0[1] = (16√π/3)(σ12/σ2)² sqrt(μ12) D*; the print
    # (3.28c) has μ12/sqrt(μ21), which follows from the printed (3.22).
    f = limits()["D_over_D01_factor"]
    assert sp.simplify(f - sp.Rational(16, 3) * sp.sqrt(sp.pi) * S.s12**2 * sp.sqrt(1 - S.mu21)) == 0


def test_sonine_matrix_entries_come_from_the_T_derivative():
    son = sonine_system()
    z, g = sp.Symbol("zeta_star"), S.gamma
    assert son.zeta_parts == sp.Matrix([[-z / 2, 0], [-z / g, -sp.Rational(3, 2) * z]])
    assert son.rhs == sp.Matrix([-1, -S.c1 / (2 * g)])


# --- independent numerical settlement of each 'differs' -------------------------------------

def _point():
    # θ ≠ μ (β = μ12 − μ21θ ≠ 0), c2 ≠ 0: where both misprints act.
    return dict(theta=0.7, mu21=0.3, alpha=0.6, c2=0.2, s12=1.0)


def _reduced_nu_quadrature(which, p):
    """ν_c* and ν_d* from the defining integrals (a9), (a10) by quadrature, with the
    reduction worked out by hand: with S1(v0 v*) = T1 (θv*² − 5/2) v0 v* and m1 v0²/T1 = 2θ,
      ν_c* = T ν_c/ν0 = −(4/15)(θ/γ) (σ12/σ2)² π^{-3} I[(θv²−5/2)v ; θ^{3/2}e^{-θv²} v],
      ν_d* = ν_d/ν0   = −(4/15) θ (σ12/σ2)² π^{-3} I[(θv²−5/2)v ; θ^{3/2}e^{-θv²}(θv²−5/2)v],
    with γ = μ12/(μ21 θ)."""
    th, m21, al, c2 = p["theta"], p["mu21"], p["alpha"], p["c2"]
    a = m21 * (1 + al)

    def S1(v):
        return (th * np.sum(v * v, axis=-1) - 2.5)[..., None] * v

    P2 = lambda w: 1 + c2 / 4 * (np.sum(w * w, -1) ** 2 - 5 * np.sum(w * w, -1) + 3.75)
    if which == "nu_c":
        P1 = lambda v: th**1.5 * v
        I = collision_moment_quadrature(S1, P1, P2, theta=th, a=a, n=12)
        gamma = (1 - m21) / (m21 * th)
        return -4 / 15 * th / gamma * I / math.pi**3
    P1 = lambda v: th**1.5 * S1(v)
    I = collision_moment_quadrature(S1, P1, P2, theta=th, a=a, n=14)
    return -4 / 15 * th * I / math.pi**3


def _at(expr, p):
    sub = {S.theta: p["theta"], S.mu21: p["mu21"], S.alpha: p["alpha"], S.c2: p["c2"], S.s12: p["s12"]}
    return float(canonical(expr).xreplace({k: sp.nsimplify(v) for k, v in sub.items()}).evalf(30))


@pytest.mark.parametrize("name, printed", [("nu_c", P.nu_c), ("nu_d", P.nu_d)])
def test_misprinted_nu_settled_by_quadrature(name, printed):
    p = _point()
    reference = _reduced_nu_quadrature(name, p)
    derived = _at(sonine_system().nu[name], p)
    printed_value = _at(printed(), p)
    assert derived == pytest.approx(reference, rel=1e-10)
    assert abs(printed_value / reference - 1) > 1e-3     # the print is measurably off


def test_misprint_A_c_is_in_the_c2_part_only():
    # At c2 = 0 the printed (b2)/(b4) agree with the quadrature; with c2 ≠ 0 they do not.
    p = dict(_point(), c2=0.0)
    assert _at(P.nu_c(), p) == pytest.approx(_reduced_nu_quadrature("nu_c", p), rel=1e-10)


def test_misprint_A_d_vanishes_when_beta_is_zero():
    # The c2-free misprint of (b5) multiplies β = μ12 − μ21θ: at θ = μ (β = 0) the print holds.
    mu21 = 0.3
    p = dict(_point(), theta=(1 - mu21) / mu21, c2=0.0)
    assert _at(P.nu_d(), p) == pytest.approx(_reduced_nu_quadrature("nu_d", p), rel=1e-10)


def test_elastic_nu_a_quadrature_gives_chapman_cowling():
    # D0[1]: D*0[1] = 1/(2μ ν_a*) at θ = μ, α = 1, c2 = 0, with ν_a* from the defining
    # integral (a3): ν_a* = −(2θ/3)(σ12/σ2)² π^{-3} I[v ; θ^{3/2} e^{-θv²} v].
    mu = 0.37
    th, a = mu, 2 / (1 + mu)
    I = collision_moment_quadrature(lambda v: v, lambda v: th**1.5 * v, lambda w: np.ones(w.shape[:-1]),
                                    theta=th, a=a, n=6)
    nu_a = -2 * th / 3 * I / math.pi**3
    dstar0 = 1 / (2 * mu * nu_a)
    # Chapman–Cowling in reduced units: D* = ν0 D/(n2 v0²) with D = 3/(8σ12²) sqrt(T/(2π m_red)),
    # ν0 = n2σ2² v0, v0² = 2T/m2, σ12 = σ2: D* = (3/16) sqrt(m2/(π m_red)) = (3/16) sqrt((1+μ)/(π μ)).
    assert dstar0 == pytest.approx(3 / 16 * math.sqrt((1 + mu) / (math.pi * mu)), rel=1e-12)


def test_normalization_2_12_needs_v0_cubed():
    # ∫ d³v n π^{-3/2} v0^{-k} exp(-v²/v0²) = n v0^{3-k}: a density needs k = 3, not 3/2.
    v0 = 1.7
    r = np.linspace(0, 12 * v0, 200001)
    y = 4 * np.pi * r**2 * np.exp(-(r / v0) ** 2)
    integral = float(np.sum(np.diff(r) * (y[1:] + y[:-1]) / 2)) * np.pi**-1.5     # trapezoid rule
    assert integral * v0**-3 == pytest.approx(1, rel=1e-9)
    assert abs(integral * v0**-1.5 - 1) > 0.1


def test_impurity_hcs_printed_pieces_agree(table):
    for eq in ("c2", "c3", "c4", "c7", "c8", "c9", "c10", "c11", "b1", "b12"):
        rows = [r for (e, _), r in table.items() if e == eq]
        assert rows and all(r.status == "agrees" for r in rows), eq

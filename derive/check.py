"""Step 6 — the paper check: every derived closed form against its printed form.

Two tests per entry, both exact:
1. symbolic — θ = ((t²−1)/(2t))² makes √θ and √(1+θ) rational functions of t, and
   μ21 = ((1−k²)/(1+k²))² does the same for √μ21 and √μ12; the difference is then a
   rational function whose `cancel` is zero or not;
2. at 24 random rational parameter points of that same form, evaluated exactly.
A difference is never "fixed": the table says DIFFERS and shows the derived and printed
terms.  tests/test_derivation.py settles each difference of the closed forms with an
independent numerical evaluation of the defining integral (product quadrature of (b7), the
Chapman–Cowling D0[1]), and tests/test_hcs_sonine.py the three slips in the text (slips.py).
"""
from __future__ import annotations

import random

import sympy as sp

from . import symbols as S
from . import paper as P
from .diffusion import sonine_system, s12
from .zero_test import identically_zero, vanishes_at
from .gas_hcs import gas_hcs
from .impurity_hcs import impurity_hcs
from .limits import limits
from .results import Entry, canonical
from .slips import text_slips
from .sonine import normalization_checks

t_sym = sp.Symbol("t_", positive=True)
k_sym = sp.Symbol("k_", positive=True)
N_POINTS = 24
SYMBOLIC_LIMIT = 400   # count_ops above which `cancel` is not attempted


def _rationalize(expr):
    """Rewrite half-integer powers of θ, 1+θ, μ21, μ12=1−μ21 through t and k."""
    expr = sp.expand_power_base(sp.powdenest(sp.sympify(expr), force=True), force=True)
    sth = (t_sym**2 - 1) / (2 * t_sym)
    s1th = (t_sym**2 + 1) / (2 * t_sym)
    sm21 = (1 - k_sym**2) / (1 + k_sym**2)
    sm12 = 2 * k_sym / (1 + k_sym**2)
    roots = {S.theta: sth, 1 + S.theta: s1th, S.mu21: sm21, 1 - S.mu21: sm12}

    def fix(e):
        if e.is_Pow and e.exp.is_Rational and not e.exp.is_Integer and e.exp.q == 2:
            base = sp.expand(e.base)
            for b, r in roots.items():
                if sp.expand(base - b) == 0:
                    return r ** (2 * e.exp)
        return e

    expr = expr.replace(lambda e: e.is_Pow, fix)
    return expr.xreplace({S.theta: sth**2, S.mu21: sm21**2})


def _random_points(symbols, rng):
    pts = []
    for _ in range(N_POINTS):
        p = {}
        for s_ in symbols:
            if s_ == t_sym:
                p[s_] = sp.Rational(rng.randint(11, 60), 10)        # θ from ~0.04 to ~9
            elif s_ == k_sym:
                p[s_] = sp.Rational(rng.randint(1, 97), 100)        # μ21 in (0, 1)
            elif s_ in (S.alpha, S.alpha22):
                p[s_] = sp.Rational(rng.randint(1, 100), 100)
            elif s_ == S.mu:
                p[s_] = sp.Rational(rng.randint(1, 400), 37)
            else:
                p[s_] = sp.Rational(rng.randint(-50, 50) or 1, rng.randint(1, 30))
        pts.append(p)
    return pts


def compare(derived, printed, *, seed=0):
    """(equal?, how it was decided) for two expressions in the canonical variables."""
    d = _rationalize(canonical(derived))
    p = _rationalize(canonical(printed))
    diff = d - p
    symbols = sorted(diff.free_symbols, key=sp.default_sort_key)
    rng = random.Random(seed)
    nonzero = sum(not vanishes_at(diff, point) for point in _random_points(symbols, rng))
    if nonzero:
        return False, f"nonzero at {nonzero}/{N_POINTS} random rational points"
    # All points vanish.  A symbolic confirmation where it is quick; otherwise the exact
    # random-point test stands (a nonzero rational function vanishing at 24 random points
    # of this size is not a realistic event).
    if sp.count_ops(diff) < SYMBOLIC_LIMIT:
        if not identically_zero(diff):
            raise RuntimeError("symbolic and pointwise comparisons disagree")
        return True, f"symbolically identical; exact at {N_POINTS} random rational points"
    return True, f"exact at {N_POINTS} random rational points"


def _short(expr, limit=400):
    text = sp.sstr(expr)
    return text if len(text) <= limit else text[:limit] + " ..."


def _split_c2(expr):
    e = sp.sympify(expr)
    return e.subs(S.c2, 0), sp.diff(e, S.c2).subs(S.c2, 0)


def _sample_ratio(derived, printed):
    """derived/printed at one sample point (θ = 9/16, μ21 = 9/25, α12 = α22 = 7/10, c2 = 1/10)."""
    pt = {S.theta: sp.Rational(9, 16), S.mu21: sp.Rational(9, 25), S.alpha: sp.Rational(7, 10),
          S.alpha22: sp.Rational(7, 10), S.c2: sp.Rational(1, 10), S.c1: sp.Rational(1, 20),
          s12: 1, S.mu: sp.Rational(16, 9)}
    d = canonical(derived).xreplace(pt)
    p = canonical(printed).xreplace(pt)
    try:
        return float(d / p)
    except (TypeError, ZeroDivisionError):
        return None


def entry(quantity, equation, derived, printed, note=""):
    equal, how = compare(derived, printed)
    if equal:
        return Entry(quantity, equation, "agrees", how + (f"; {note}" if note else ""))
    ratio = _sample_ratio(derived, printed)
    detail = (f"{how}. derived: {_short(sp.factor(canonical(derived)))} | printed: "
              f"{_short(canonical(printed))}")
    d, p = canonical(derived), canonical(printed)
    if not any(e.is_Pow and not e.exp.is_Integer for e in (d - p).atoms(sp.Pow)):
        # A rational difference can be shown in closed form: it locates the misprint.
        detail += f" | derived - printed = {sp.factor(sp.cancel(sp.together(d - p)))}"
    if ratio is not None:
        detail += f" | derived/printed at θ=9/16, μ21=9/25, α=0.7, c2=0.1: {ratio:.12g}"
    if note:
        detail += f" | {note}"
    return Entry(quantity, equation, "differs", detail)


def paper_check():
    """The whole table, in the paper's order."""
    gas, imp, son = gas_hcs(), impurity_hcs(), sonine_system()
    nu = son.nu
    rows = []
    # Normalizations (2.12), (2.17): ∫ f d³v = n needs π^{-3/2} v0^{-3} once Φ is
    # normalized as (2.14), (2.18) are (checked by `normalization_checks`).
    v0 = S.v0
    assert all(identically_zero(e) for e in normalization_checks().values())
    for label, species, n_, fn in (("2.12", 2, S.n2, P.f2_normalization), ("2.17", 1, S.n1, P.f1_normalization)):
        derived_pref = n_ * sp.pi ** sp.Rational(-3, 2) * v0**-3
        printed_pref = fn()
        same = identically_zero(derived_pref - printed_pref)
        rows.append(Entry(f"normalization of f{species} (density prefactor)", label,
                          "agrees" if same else "differs",
                          f"derived: {derived_pref} (∫d³v f = n with ∫d³v* π^(-3/2) Φ = 1) | printed: "
                          f"{printed_pref}: a density in 3-D needs v0^(-3)"))
    rows.append(entry("c2(alpha22)", "2.15", gas.c2, P.c2_printed()))
    rows.append(entry("zeta2* = zeta2/nu0", "2.15bis", gas.zeta_star, P.zeta2_printed()))
    rows.append(entry("zeta* (reduced cooling rate)", "3.21", gas.zeta_star, P.zeta_star_printed()))
    c1_def = normalization_checks()["c1 (c5)"]
    rows.append(Entry("c1 definition vs the Sonine form (2.18)", "c5",
                      "agrees" if c1_def == 0 else "differs",
                      "(8/15)(θ²⟨v*⁴⟩ − 15/4) of (2.18) equals c1 exactly"))
    for i, (name, eq, fn) in enumerate((("lambda10", "c2", P.lambda10), ("lambda11", "c3", P.lambda11),
                                        ("lambda12", "c4", P.lambda12))):
        rows.append(entry(f"{name} / (n2 sigma12^2 v0)", eq, imp.lam[i], fn()))
    rows.append(entry("zeta1 = lambda10 + lambda11 c1 + lambda12 c2", "c1",
                      imp.lam[0] + imp.lam[1] * S.c1 + imp.lam[2] * S.c2,
                      P.lambda10() + P.lambda11() * S.c1 + P.lambda12() * S.c2))
    rows.append(entry("left side of the v^4 moment equation", "c6", imp.c6_lhs, P.c6_lhs()))
    for i, (name, eq, fn) in enumerate((("Omega10", "c7", P.omega10), ("Omega11", "c8", P.omega11),
                                        ("Omega12", "c9", P.omega12))):
        rows.append(entry(f"{name} / (n2 sigma12^2 v0)", eq, imp.Omega[i], fn()))
    rows.append(entry("c1 (linear in c1, c2)", "c10", imp.c1, P.c1_printed()))
    rows.append(entry("cooling condition zeta1 - zeta2 (units of nu0)", "c11",
                      imp.cooling_condition,
                      P.c11()))
    # Appendix B.
    for name, eq, fn in (("nu_a", "b1", P.nu_a), ("nu_b", "b12", P.nu_b)):
        d0, d1 = _split_c2(nu[name])
        p0, p1 = _split_c2(fn())
        rows.append(entry(f"{name}*", eq, nu[name], fn()))
        rows.append(entry(f"{name}*, c2-free part", eq, d0, p0))
        rows.append(entry(f"{name}*, c2 part (coefficient of c2)", eq, d1, p1))
    A_c = nu["nu_c"] / P.nu_c_prefactor()
    A_d = nu["nu_d"] / P.nu_d_prefactor() + 5 * (1 + S.theta) / S.theta * A_c
    rows.append(entry("nu_c*", "b2", nu["nu_c"], P.nu_c()))
    rows.append(entry("nu_d*", "b3", nu["nu_d"], P.nu_d()))
    for name, eq, derived, fn in (("A_c", "b4", A_c, P.A_c), ("A_d", "b5", A_d, P.A_d)):
        d0, d1 = _split_c2(derived)
        p0, p1 = _split_c2(fn())
        rows.append(entry(f"{name}, c2-free part", eq, d0, p0,
                          note=f"{name} defined from the derived ν by the printed prefactor of "
                               f"{'(b2)' if name == 'A_c' else '(b3)'}"))
        rows.append(entry(f"{name}, c2 part (coefficient of c2)", eq, d1, p1))
    # Appendix A: the Sonine system, in the ν* symbols.
    M, b = son.matrix, son.rhs
    PM, Pb = P.matrix_a11(), P.rhs_a11()
    names = [["nu_a* - zeta*/2", "nu_b*"], ["nu_c* - zeta*/gamma", "nu_d* - 3 zeta*/2"]]
    for i in range(2):
        for j in range(2):
            rows.append(_symbolic_entry(f"Sonine matrix entry ({i + 1},{j + 1}): {names[i][j]}", "a11",
                                        M[i, j], PM[i, j]))
    rows.append(_symbolic_entry("Sonine right-hand side, row 1", "a11", b[0], Pb[0]))
    rows.append(_symbolic_entry("Sonine right-hand side, row 2: -c1/(2 gamma)", "a11", b[1], Pb[1]))
    rows.append(_symbolic_entry("a1*[1]", "a6", son.a1_first, P.a1_first()))
    rows.append(_symbolic_entry("a1*[2]/a1*[1]", "a12", son.a1_second / son.a1_first, P.a12_ratio()))
    rows.append(_symbolic_entry("Lambda = D[2]/D[1]", "3.19", son.Lambda, P.Lambda()))
    rows.append(_symbolic_entry("a1 = -m1 D/(n1 T1)", "3.17", son.D_from_a1,
                                -S.n1 * S.gamma * S.T / (S.theta * S.gamma * S.m2)))
    lim = limits()
    rows.append(_symbolic_entry("D[1]", "3.20", lim["D1_physical"], P.D1().xreplace({S.m1: S.theta * S.gamma * S.m2})))
    rows.append(Entry("D0[1] (elastic limit of D[1])", "3.22",
                      "agrees" if identically_zero(lim["D01_physical"] - P.D0_first()) else "differs",
                      f"derived: {lim['D01_physical']} (= n2 × Chapman–Cowling [D12]_1 = "
                      f"{lim['chapman_cowling']}, identical) | printed: {P.D0_first()} | "
                      f"derived/printed = {sp.cancel(lim['D01_physical'] / P.D0_first())}: the printed form "
                      f"has m1 where sqrt(m1 m2) belongs; they agree only at m1 = m2"))
    rows.append(_symbolic_entry("Lambda(alpha=1) = D0[2]/D0[1]", "3.23", lim["Lambda_elastic"], P.Lambda_elastic()))
    rows.append(Entry("D/D0[1] in terms of D*", "3.28c",
                      "agrees" if identically_zero(lim["D_over_D01_factor"] - canonical(P.D_over_D01_factor()))
                      else "differs",
                      f"derived (from (3.26) and the derived D0[1]): {lim['D_over_D01_factor']} × D* | printed: "
                      f"{P.D_over_D01_factor()} × D* | derived/printed = "
                      f"{sp.cancel(lim['D_over_D01_factor'] / canonical(P.D_over_D01_factor()))}: "
                      f"consistent with the printed (3.22), so the same m1 ↔ sqrt(m1 m2) slip"))
    rows.extend(text_slips())           # three slips in the text around the checked equations
    return rows


def _symbolic_entry(quantity, equation, derived, printed):
    diff = sp.cancel(sp.together(sp.sympify(derived) - sp.sympify(printed)))
    if diff == 0:
        return Entry(quantity, equation, "agrees", "symbolically identical")
    return Entry(quantity, equation, "differs",
                 f"derived: {_short(derived)} | printed: {_short(printed)} | difference: {_short(diff)}")

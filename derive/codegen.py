"""Code generation: the derived closed forms become NumPy kernels in generated/.

This module chooses what is emitted (the kernel set, the table files, the index) and
`render_all` returns every file of generated/; the emission itself, with its checks, is the
one path of derive/emit.py.  Every kernel is a plain function of NumPy arrays.  The numeric API on top of the
kernels (input checks, the γ solve, failure flags) is the hand-written package `tracerdiff`,
which imports them; generated/ holds only emitted text and is never edited by hand.

Two expressions per kernel.  `Kernel.ref` is the derived expression in the kernel's arguments
(what the tests evaluate at 50 digits and what the lambdify baseline of the benchmark uses);
`Kernel.exprs` is what is emitted, possibly rearranged in intermediate values (`lets`, written
out as code) for accuracy and speed: c1 (c10) and ζ1 (c1)-(c4) in B = μ21(1+α)(1+θ) − 2
computed from μ, Horner in B and θ.  `check_identity` evaluates both at 60 digits on seeded
points and refuses to emit a rearrangement that is not the derived expression.  The mass
ratio enters every kernel as μ = m1/m2 (μ21 = 1/(1+μ) as an argument would make μ12 = 1 − μ21
cancel for light impurities).
"""
from __future__ import annotations

import json

import sympy as sp

from . import enskog
from . import galerkin as G
from . import hcs_sonine as H
from . import symbols as S
from .diffusion import sonine_system, zeta_star, NU_SYMBOLS
from .emit import BANNER, Kernel, float_literal, render_kernel_module
from .tables import TableSpec, render_table
from .freegas import kernels as freegas_kernels
from .freegas2d import kernels as freegas_kernels_2d
from .brownian import km_operators as brownian_km_operators, kernels as brownian_kernels, operators as brownian_operators
from .brownian import zero_flux_kernel
from .brownian2d import kernels as brownian_kernels_2d
from .gas_hcs import gas_hcs
from .impurity_hcs import impurity_hcs
from .limits import lambda_elastic, limits
from .results import canonical

# Kernel argument symbols (what generated/ users see; their names: emit.ARG_NAMES).
theta, mu21, alpha, alpha22, c1, c2, s12, mu, gamma = (
    S.theta, S.mu21, S.alpha, S.alpha22, S.c1, S.c2, S.s12, S.mu, S.gamma)
nu_a, nu_b, nu_c, nu_d = NU_SYMBOLS
zeta = zeta_star

# Intermediate values of the emitted forms, written out as code (evaluation order as written):
#   a = μ21 (1+α12), the strength of the collision rule (b8);
#   B = a (1+θ) − 2 = ((1+α12) θ − 2μ − (1−α12))/(1+μ): the combination μ21(1+α)(1+θ) − 2 of
#       (c2), (c7)-(c10) without the cancellation of a(1+θ) − 2 (B → 0 at the elastic root
#       θ = μ, and θ → 0 with B → 0 is the light-impurity corner where c1's denominator has
#       a double zero in the expanded variables; in B, θ it is 35B − 104θ + ...);
#   gamma = μ/θ = T1/T.
A_SYM, B_SYM = S.a, S.B
LET_A = (A_SYM, "(alpha + 1)/(mu + 1)")
LET_B = (B_SYM, "((alpha + 1)*theta - 2*mu + (alpha - 1))/(mu + 1)")
LET_GAMMA = (gamma, "mu/theta")


def in_mu(expr):
    """A derived expression in the kernel variables: a = μ21(1+α12), γ = μ/θ, μ12 = μ/(1+μ),
    μ21 = 1/(1+μ) (χ's = 1: the API applies them).  No simplification: the reference."""
    expr = sp.sympify(expr).xreplace({S.a: S.mu21 * (1 + S.alpha), S.gamma: S.mu / S.theta,
                                      S.chi12: 1, S.chi22: 1})
    return expr.xreplace({S.mu12: S.mu / (1 + S.mu), S.mu21: 1 / (1 + S.mu)})


def _poly_in_B(e):
    """A polynomial of a, θ, c2 in which a enters as a(1+θ) only, rewritten in B = a(1+θ) − 2,
    factored, each factor in Horner form (B, then θ)."""
    e = sp.factor(sp.cancel(sp.sympify(e).subs(A_SYM, (B_SYM + 2) / (1 + theta))))
    c, factors = sp.factor_list(e)
    out = sp.Integer(c)
    for f, m in factors:
        gens = [g for g in (B_SYM, theta, c2) if f.has(g)]
        out *= (sp.horner(sp.Poly(f, *gens)) if len(gens) > 0 and sp.Poly(f, *gens).total_degree() > 1 else f) ** m
    return out


def _total_d_dtheta(e):
    """d/dθ of an expression in θ, B, a (dB/dθ = a, da/dθ = 0)."""
    return sp.diff(e, theta) + sp.diff(e, B_SYM) * A_SYM


# ζ1 = P (h10 + h11 c1 + h12 c2) with P = −√π a ρ_d/(√θ (1+θ)^{3/2}): ρ_3 = 1/12 (spheres), and for
# disks every λ of (c1)-(c4) is 3/4 of the sphere's (the ratio of the σ̂ integrals, ζ0(d)), ρ_2 = 1/16.
ZETA1_PREFACTOR = {3: sp.Rational(1, 12), 2: sp.Rational(1, 16)}


def kernels(dim=3):
    """The kernel set: only what the API's uses need, each path as cheap as it can be
    (d = dim dimensions: 3 the paper's spheres, generated/_kernels.py; 2 hard disks,
    generated/_kernels_2d.py, the same names and arguments)."""
    gas, imp, son = gas_hcs(dim), impurity_hcs(dim), sonine_system(dim)
    lambda_el = limits()["Lambda_elastic"] if dim == 3 else lambda_elastic(dim)
    chi22_form, chi12_form = enskog.CHI[dim]
    dil = lambda e: canonical(e)                      # dilute forms, χ applied by the API
    ref = lambda e: in_mu(dil(e))                     # the derived form in the kernel variables
    # c1 of (c10) as derived, and its emitted form in B, θ, c2: c1 = −N/Den (see LET_B).
    c1_expr = sp.factor(dil(imp.c1))
    c1_num, c1_den = sp.fraction(sp.cancel(c1_expr))
    c1_a = sp.cancel(imp.c1.xreplace({S.chi12: 1}))            # in a, θ, c2
    n_a, d_a = sp.fraction(c1_a)
    n_a, d_a = sp.expand(n_a), sp.expand(d_a)
    N_B = sp.Add(*(_poly_in_B(n_a.coeff(c2, k)) * c2**k for k in (0, 1)))
    D_B = sp.horner(sp.Poly(sp.expand(sp.cancel(d_a.subs(A_SYM, (B_SYM + 2) / (1 + theta)))), B_SYM, theta))
    c1_B = N_B / D_B
    # ζ1 = λ10 + λ11 c1 + λ12 c2 (c1)-(c4) = P (h10 + h11 c1 + h12 c2), P = −√π a/(12 √θ (1+θ)^{3/2}).
    rho = ZETA1_PREFACTOR[dim]
    P = (-sp.sqrt(sp.pi) * A_SYM / (12 * sp.sqrt(theta) * (1 + theta) ** sp.Rational(3, 2)) if dim == 3 else
         -sp.sqrt(sp.pi) * A_SYM * rho / (sp.sqrt(theta) * (1 + theta) ** sp.Rational(3, 2)))
    h = [_poly_in_B(sp.cancel(sp.powsimp(l.xreplace({S.chi12: 1}) / P, force=True))) for l in imp.lam]
    # d/dθ: P' = −P (1 + 4θ)/(2θ(1+θ)), so (P H)' = P (H' − H (1 + 4θ)/(2θ(1+θ))).
    dlogP = -(1 + 4 * theta) / (2 * theta * (1 + theta))
    H = (h[0] + h[1] * c1 + h[2] * c2).xreplace({c1: c1_B})
    zeta1_B_c1 = (P * H, P * (_total_d_dtheta(H) + dlogP * H))
    lam0_B = (P * h[0], P * (_total_d_dtheta(h[0]) + dlogP * h[0]))
    lam = [dil(x) for x in imp.lam]
    zeta1_of_c1 = lam[0] + lam[1] * c1 + lam[2] * c2       # (c1), units n2 σ12² v0
    zeta1_full = zeta1_of_c1.subs(c1, c1_expr)
    nu = {k: dil(v) for k, v in son.nu.items()}
    nus = [nu["nu_a"], nu["nu_b"], nu["nu_c"], nu["nu_d"]]
    nus_gauss = [e.subs(c2, 0) for e in nus]
    # Emitted ν forms: the derived ones in a and γ (lets), χ12 applied by the API.
    nu_emit = [son.nu[k].xreplace({S.chi12: 1}) for k in ("nu_a", "nu_b", "nu_c", "nu_d")]
    nu_emit_gauss = [e.subs(c2, 0) for e in nu_emit]
    th_mu_a = (theta, mu, alpha)
    ks = [
        Kernel("c2_hcs", (alpha22,), (gas.c2,),
               "Gas Sonine coefficient c2(α22), eq. (2.15), linear order in c2."),
        Kernel("zeta_star_dilute", (alpha22, c2), (dil(gas.zeta_star),),
               "Reduced gas cooling rate ζ* = ζ2/ν0 of the dilute gas, eqs. (2.15bis), (3.21)."),
        Kernel("c1_hcs", th_mu_a + (c2,), (c1_B,),
               "Impurity Sonine coefficient c1, eq. (c10) (linear in c1, c2), as −N/D with N, D\n"
               "polynomials in θ and B = μ21(1+α)(1+θ) − 2 (computed without cancellation).",
               lets=(LET_B,), reference=(ref(c1_num) / ref(c1_den),)),
        Kernel("c1_denominator", th_mu_a, (D_B,),
               "Denominator of c1 in (c10), in θ and B: its zero is a pole of c1 and of the cooling residual.",
               lets=(LET_B,), reference=(in_mu(d_a),)),
        Kernel("zeta1_hcs", th_mu_a + (c2,), zeta1_B_c1,
               "Impurity cooling rate ζ1/(n2 σ12² v0) = λ10 + λ11 c1 + λ12 c2, eqs. (c1)-(c4) with c1 of\n"
               "(c10) inserted, and its derivative d/dθ (for the Newton step of the (c11) solve).\n"
               "Emitted as −√π a (h10 + h11 c1 + h12 c2)/(12 √θ (1+θ)^{3/2}), h's polynomials in B, θ.",
               lets=(LET_A, LET_B), reference=(ref(zeta1_full), ref(sp.diff(zeta1_full, theta)))),
        Kernel("zeta1_gaussian", th_mu_a, lam0_B,
               "λ10 of (c2), the cooling rate with c1 = c2 = 0, and d/dθ.",
               lets=(LET_A, LET_B), reference=(ref(lam[0]), ref(sp.diff(lam[0], theta)))),
        Kernel("nu_star", th_mu_a + (c2, s12), tuple(nu_emit),
               "Reduced collision frequencies (ν_a*, ν_b*, ν_c*, ν_d*), eqs. (b1), (b12), (b2)-(b5) as\n"
               "derived (the printed (b4), (b5) carry misprints; see generated/paper_check.json).",
               lets=(LET_A, LET_GAMMA), reference=tuple(ref(e) for e in nus)),
        Kernel("nu_a_star", th_mu_a + (c2, s12), (nu_emit[0],),
               "ν_a*, eq. (b1): all that the first Sonine approximation needs.",
               lets=(LET_A,), reference=(ref(nus[0]),)),
        Kernel("nu_star_gaussian", th_mu_a + (s12,), tuple(nu_emit_gauss),
               "(ν_a*, ν_b*, ν_c*, ν_d*) at c2 = 0 (the Gaussian variant of Fig. 4).",
               lets=(LET_A, LET_GAMMA), reference=tuple(ref(e) for e in nus_gauss)),
        Kernel("dstar_first", (nu_a, zeta, theta), (son.Dstar_first,),
               "D*[1] = −a1*[1]/(2θ) of (3.26) with a1*[1] of (a6): D[1] of (3.20) in reduced form."),
        Kernel("dstar_second", (nu_a, nu_b, nu_c, nu_d, zeta, theta, gamma, c1), (son.Dstar_second,),
               "D*[2] from the 2×2 system (a11): D[2] = D[1] Λ of (3.19)."),
        Kernel("sonine_determinant", (nu_a, nu_b, nu_c, nu_d, zeta, gamma), (sp.expand(son.matrix.det()),),
               "Determinant of the matrix of (a11); it must stay positive (its elastic sign)."),
        Kernel("dstar0_first", (mu, s12), (sp.factor(canonical(
            son.Dstar_first.xreplace({nu_a: nu["nu_a"]}).xreplace(
                {S.alpha: 1, S.c2: 0, zeta: 0, theta: mu}).xreplace({mu21: 1 / (1 + mu)}))),),
               "Elastic D*0[1] = D0[1] ν0/(n2 v0²): the elastic limit of (3.20), which is\n"
               "Chapman–Cowling's first approximation (the printed (3.22) has m1 for sqrt(m1 m2))."),
        Kernel("lambda_elastic", (mu,), (lambda_el,),
               "D0[2]/D0[1] = (30μ²+16μ+13)/(30μ²+16μ+12), eq. (3.23), derived."),
        Kernel("chi22", (S.phi,), (chi22_form(),),
               "Enskog pair correlation at contact for gas–gas pairs, eq. (5.1) (an input of the model)."),
        Kernel("chi12", (S.phi, S.omega), (chi12_form(),),
               "Enskog pair correlation at contact for impurity–gas pairs, eq. (5.2) (an input)."),
    ]
    return ks


def render_kernels_disks(ks=None) -> str:
    """generated/_kernels_2d.py: the same kernels for hard disks (d = 2)."""
    ks = kernels(2) if ks is None else ks
    return render_kernel_module(
        "derive/codegen.py (kernels, d = 2)",
        'Emitted NumPy kernels of the tracer-diffusion derivation for hard disks (d = 2, see derive/).\n\n'
        'The same names, arguments and equations as generated/_kernels.py, derived in two dimensions:\n'
        'σ̂ on the unit circle, normalizations π^{-1} v0^{-2}, ν0 = n2 σ2 v0 (λ\'s over n2 σ12 v0),\n'
        'D* = ν0 D/(n2 v0²) with D = −(1/2)∫v·𝒜; the Enskog factors are Henderson\'s χ22 and the\n'
        'tracer limit of Jenkins & Mancini\'s χ12 (φ the area fraction).  theta = μ/γ, mu = m1/m2,\n'
        'alpha = α12, s12 = σ12/σ2 (rates carry (σ12/σ2)^1).\n', ks)


def render_kernels(ks=None) -> str:
    ks = kernels() if ks is None else ks
    return render_kernel_module(
        "derive/codegen.py (kernels)",
        'Emitted NumPy kernels of the tracer-diffusion derivation (see derive/).\n\n'
        'Arguments broadcast like ufuncs.  Reduced units: rates over ν0 = n2 σ2² v0 (λ\'s over\n'
        'n2 σ12² v0), D* of (3.26).  theta = μ/γ, mu = m1/m2, alpha = α12, s12 = σ12/σ2.\n', ks)


def render_index(ks) -> str:
    """generated/__init__.py: the emitted index, `import generated` gives the raw kernels."""
    names = [k.name for k in ks]
    return (BANNER.format(source="derive/codegen.py (render_index)")
            + '"""Emitted NumPy kernels and tables of the tracer-diffusion derivation (NumPy only).\n\n'
            'Only what `python -m derive` writes lives here; the hand-written API over these kernels\n'
            '(γ solve, N×N solve, statuses, input checks) is the package `tracerdiff`.\n"""\n'
            "from . import _hcs_tables, _kernels, _sonine_tables\n"
            "from ._kernels import (\n"
            + "".join(f"    {n},\n" for n in names) + ")\n\n"
            "__all__ = [\n" + "".join(f"    {n!r},\n" for n in names) + "]\n")


def render_all(check_rows, brownian=None, brownian_2d=None) -> dict:
    """File name -> content of everything under generated/ (brownian, brownian_2d: the texts of
    _brownian.py, _brownian_2d.py where they were rendered already, e.g. in other processes)."""
    ks = kernels()
    files = {"_kernels.py": render_kernels(ks), "_sonine_tables.py": render_sonine_tables(),
             "_hcs_tables.py": render_hcs_tables(), "_hcs_d_tables.py": render_hcs_d_tables(),
             "__init__.py": render_index(ks)}
    files["_freegas.py"] = render_freegas()
    files["_freegas_2d.py"] = render_freegas_disks()
    files["_kernels_2d.py"] = render_kernels_disks()
    files["_sonine_tables_2d.py"] = render_sonine_tables(dim=2)
    files["_hcs_tables_2d.py"] = render_hcs_tables(dim=2)
    files["_brownian.py"] = render_brownian() if brownian is None else brownian
    files["_brownian_2d.py"] = render_brownian_disks() if brownian_2d is None else brownian_2d
    files["paper_check.json"] = json.dumps([r.as_dict() for r in check_rows], indent=2, ensure_ascii=False) + "\n"
    files[MANIFEST] = render_manifest(files)
    return files


#: the list of what one `python -m derive` run emitted, written with it: a later run into the
#: same folder deletes only the files named there (never a file it did not write)
MANIFEST = "manifest.json"


def render_manifest(files) -> str:
    """generated/manifest.json: the names of the emitted files (itself included)."""
    names = sorted(set(files) | {MANIFEST})
    return json.dumps({"emitted_by": "python -m derive", "files": names}, indent=1) + "\n"


def manifest_names(text: str) -> set[str]:
    """The file names a manifest lists; plain names only (no folder part), so that a damaged
    or hand-edited manifest can name nothing outside its own folder."""
    try:
        names = json.loads(text).get("files", [])
    except (ValueError, AttributeError):
        return set()
    return {n for n in names if isinstance(n, str) and n and "/" not in n and "\\" not in n
            and n not in (".", "..")}


def render_freegas() -> str:
    """generated/_freegas.py: the free-gas speed kernel of the tail-resolving solver (derive/freegas.py)."""
    return render_kernel_module(
        "derive/freegas.py (render)",
        "The tracer collision operator as a speed kernel (derive/freegas.py): gas f2 =\n"
        "f_M[1 + a2 S2 + … + a5 S5] (a2 = c2/2 of (2.14)), collision rule (b8) with a = μ21(1+α12),\n"
        "rates per n2 σ12² v0 (the runtime multiplies by χ12 (σ12/σ2)²).\n", freegas_kernels())


def render_freegas_disks() -> str:
    """generated/_freegas_2d.py: the free-gas speed kernel of hard disks (derive/freegas2d.py)."""
    return render_kernel_module(
        "derive/freegas2d.py (render)",
        "The tracer collision operator of hard disks (d = 2) as a speed kernel (derive/freegas2d.py):\n"
        "gas Φ2 = π^{-1} e^{-c²}[1 + a2 L2 + … + a5 L5], L_k = L_k^{(0)}, collision rule (b8) with\n"
        "a = μ21(1+α12), rates per n2 σ12 v0 (the runtime multiplies by χ12 σ12/σ2).\n", freegas_kernels_2d())


def render_brownian() -> str:
    """generated/_brownian.py: the Fokker–Planck (heavy-intruder) limit of the tracer collision
    operator (derive/brownian.py)."""
    return render_kernel_module(
        "derive/brownian.py (render)",
        "The heavy-intruder limit of the tracer collision operator (derive/brownian.py): the jump\n"
        "moments of the collision rule (b8) in the gas f2 = f_M[1 + a2 S2 + … + a5 S5], as closed\n"
        "forms and Taylor polynomials in the speed, and the radial Fokker–Planck operators.\n",
        brownian_kernels() + [brownian_operators(), brownian_km_operators(), zero_flux_kernel(3)])


def render_brownian_disks() -> str:
    """generated/_brownian_2d.py: the heavy-intruder limit for hard disks (derive/brownian2d.py)."""
    return render_kernel_module(
        "derive/brownian2d.py (render)",
        "The heavy-intruder limit of the tracer collision operator for hard disks (d = 2,\n"
        "derive/brownian2d.py): the jump moments of the collision rule (b8) in the disks' gas\n"
        "Φ2 = π^{-1} e^{-c²}[1 + a2 L2 + … + a5 L5] at Fokker–Planck order, as closed forms in i0e,\n"
        "i1e and Taylor polynomials in the speed, the radial Fokker–Planck operators and the\n"
        "zero-flux form (Q) in d = 2 (rates per n2 σ12 v0).\n",
        brownian_kernels_2d())


#: The tables of generated/, each one `derive.tables.TableSpec` (its layout is stated in the file).
SONINE_COLLISION = TableSpec(
    "COLLISION", ("i", "j"), ("c2", "a", "tau"), (8, 3, 1), -1,
    "C[i, j] of (3.11) in units ν0, without χ12 (σ12/σ2)², τ = θ/(1+θ), a = μ21(1+α12) (A = 0)")
HCS_GAS = TableSpec(
    "GAS", ("p", "i", "j"), ("a",), (4, 1, 2), 0,
    "T_p[i, j] of the gas at θ = 1, a = (1+α22)/2 (A = B = 0: no τ)")
HCS_IMPURITY = TableSpec(
    "IMPURITY", ("p", "i", "j"), ("a", "tau"), (4, 1, 1), 1,
    "T_p[i, j] of the impurity, τ = θ/(1+θ), a = μ21(1+α12)")
HCS_D_COLLISION = TableSpec(
    "GAS_COLLISION_D", ("k", "i", "j"), ("a", "tau"), (8, 3, 1), -1,
    "C^(k)[i, j]: the gas a_k term of the collision entry C[i, j] of (3.11), units as COLLISION (A = 0)")
#: The same tables for hard disks (d = 2): the σ̂ integral over the circle changes the prefactors.
SONINE_COLLISION_2D = TableSpec(
    "COLLISION", ("i", "j"), ("c2", "a", "tau"), (2, 1, 1), -1,
    "C[i, j] of (3.11) for disks in units ν0, without χ12 σ12/σ2, τ = θ/(1+θ), a = μ21(1+α12) (A = 0)")
HCS_GAS_2D = TableSpec(
    "GAS", ("p", "i", "j"), ("a",), (2, 1, 2), 0,
    "T_p[i, j] of the disks' gas at θ = 1, a = (1+α22)/2 (A = B = 0: no τ)")
HCS_IMPURITY_2D = TableSpec(
    "IMPURITY", ("p", "i", "j"), ("a", "tau"), (2, 1, 1), 1,
    "T_p[i, j] of the impurity disk, τ = θ/(1+θ), a = μ21(1+α12)")


def render_sonine_tables(n_max=None, dim=3) -> str:
    """generated/_sonine_tables.py: the exact order-N Galerkin entries of derive/galerkin.py,
    as coefficient tables (rounded once, from exact rationals, to the nearest double);
    dim=2: generated/_sonine_tables_2d.py, the same layout for hard disks."""
    n_max = G.N_MAX if n_max is None else n_max
    f = float_literal
    if dim == 3:
        title = "Order-N Sonine system of (3.11), exact coefficients (see derive/galerkin.py).\n\n"
        scale = "χ12 (σ12/σ2)²"
    else:
        title = ("Order-N Sonine system of (3.11) for hard disks (d = 2, basis L_k^(1)), exact coefficients\n"
                 "(see derive/galerkin.py).\n\n")
        scale = "χ12 (σ12/σ2)"
    out = [BANNER.format(source="derive/codegen.py (render_sonine_tables) and derive/galerkin.py"),
           '"""' + title +
           "COLLISION: the collision entries C[i, j], layout `derive.tables` (stated below).\n"
           "P[i][j]: the −ζT∂_T projections; R0[i] + c1 R1[i]: the right-hand side.\n"
           f'M = −ζ* P − {scale} C;  M a* = R;  D* = −a0*/(2θ).\n"""\n',
           f"N_MAX = {n_max}\n"]
    P = G.time_derivative_matrix(n_max, dim)
    out.append("P = [\n" + "".join("    [" + ", ".join(f(c) for c in row) + "],\n" for row in P) + "]\n")
    R = G.rhs_table(n_max, dim)
    out.append("R0 = [" + ", ".join(f(r[0]) for r in R) + "]\n")
    out.append("R1 = [" + ", ".join(f(r[1]) for r in R) + "]\n")
    entries = []
    for i in range(n_max):
        for j in range(n_max):
            q, table = G.tau_form(i, j) if dim == 3 else G.tau_form(i, j, None, dim)
            groups = {}
            for (p, k, r), c in table.items():
                groups.setdefault((r, k), {})[p] = c
            entries.append(((i, j), 0, q, [(rk, groups[rk]) for rk in sorted(groups)]))
    out.append(render_table(SONINE_COLLISION if dim == 3 else SONINE_COLLISION_2D, entries))
    return "".join(out)


_HCS_DOC_DISKS = ('"""HCS Sonine moment tables of hard disks (d = 2) to order HCS_MAX, exact coefficients\n'
                  "(see derive/hcs_sonine.py).\n\n"
                  "Φ2 ∝ e^{-c²}[1 + Σ a_k S_k(c²)], Φ1 ∝ e^{-θc²}[1 + Σ b_k S_k(θc²)], S_k = L_k^(0);\n"
                  "π^-2 I[x^p] = Σ_ij b_i a_j T_p[i, j] (x = θc² for the impurity, c² for the gas).\n"
                  "MOMENT[p][k] = <x^p S_k(x)> over the Maxwellian speed weight e^-x.\n"
                  "GAS, IMPURITY: the tables T_p[i, j], layout `derive.tables` (stated below).\n"
                  "Gas: p ζ* <x^p> + π^-2 I22[x^p] = 0 (p = 2..K), ζ* = −π^-2 I22[x];\n"
                  "impurity: p ζ*/(χ12 σ12/σ2) <x^p> + π^-2 I12[x^p] = 0 (p = 2..M), ζ1 = −π^-2 I12[x].\n"
                  '"""\n')


def render_hcs_tables(order=None, dim=3) -> str:
    """generated/_hcs_tables.py: the HCS moment tables of derive/hcs_sonine.py to Sonine
    order HCS_MAX (rounded once, from exact rationals, to the nearest double); dim=2:
    generated/_hcs_tables_2d.py, the same tables for hard disks (without the D system)."""
    order = H.HCS_MAX if order is None else order
    f = float_literal
    idx = [0] + list(range(2, order + 1))
    out = [BANNER.format(source="derive/codegen.py (render_hcs_tables) and derive/hcs_sonine.py"),
           '"""HCS Sonine moment tables to order HCS_MAX, exact coefficients (see derive/hcs_sonine.py).\n\n'
           "Φ2 ∝ e^{-c²}[1 + Σ a_k S_k(c²)], Φ1 ∝ e^{-θc²}[1 + Σ b_k S_k(θc²)], S_k = L_k^(1/2);\n"
           "π^-3 I[x^p] = Σ_ij b_i a_j T_p[i, j] (x = θc² for the impurity, c² for the gas).\n"
           "MOMENT[p][k] = <x^p S_k(x)> over the Maxwellian speed weight x^(1/2) e^-x / Γ(3/2).\n"
           "GAS, IMPURITY: the tables T_p[i, j], layout `derive.tables` (stated below).\n"
           "Gas: p ζ* <x^p> + π^-3 I22[x^p] = 0 (p = 2..K), ζ* = −(2/3) π^-3 I22[x];\n"
           "impurity: p ζ*/(χ12 (σ12/σ2)²) <x^p> + π^-3 I12[x^p] = 0 (p = 2..M), ζ1 = −(2/3) π^-3 I12[x].\n"
           '"""\n' if dim == 3 else _HCS_DOC_DISKS,
           f"HCS_MAX = {order}\n"]
    out.append("# SPEED_SONINE[k] = coefficients of S_k(x) = L_k^(1/2)(x), lowest power first\n" if dim == 3 else
               "# SPEED_SONINE[k] = coefficients of S_k(x) = L_k^(0)(x), lowest power first\n")
    out.append("SPEED_SONINE = [\n" + "".join(
        "    (" + ", ".join(f(c) for c in H.speed_sonine(k, dim)) + ",),\n" for k in range(order + 1)) + "]\n")
    out.append("MOMENT = [\n" + "".join(
        "    [" + ", ".join(f(H.weight_moment(p, k, dim)) for k in range(order + 1)) + "],\n"
        for p in range(order + 1)) + "]\n")
    gas = []
    for p in range(1, order + 1):
        for i in idx:
            for j in idx:
                g = H.gas_table(p, i, j, dim)
                gas.append(((p, i, j), 0, 0, [((), g)] if g else []))
    out.append(render_table(HCS_GAS if dim == 3 else HCS_GAS_2D, gas))
    imp = []
    for p in range(1, order + 1):
        for i in idx:
            A, B, rows = H.impurity_row(p, i, order, dim)
            for j in idx:
                by_l = {}
                for (k, l), c in rows.get(j, {}).items():
                    by_l.setdefault(l, {})[k] = c
                imp.append(((p, i, j), A, B, [((l,), by_l[l]) for l in sorted(by_l)]))
    out.append(render_table(HCS_IMPURITY if dim == 3 else HCS_IMPURITY_2D, imp))
    if dim != 3:
        return "".join(out)
    # The Chapman–Enskog (D) system on the improved reference: the RHS (its collision entries
    # are in _hcs_d_tables.py, `render_hcs_d_tables`).
    out.append("# R_D[i][k] = −<S_i^(3/2) S_k^(1/2)>: the D right-hand side per unit b_k\n")
    out.append("R_D = [\n" + "".join(
        "    [" + ", ".join(f(H.rhs_entry(i, k)) for k in range(order + 1)) + "],\n"
        for i in range(G.N_MAX)) + "]\n")
    return "".join(out)


def render_hcs_d_tables() -> str:
    """generated/_hcs_d_tables.py: the gas Sonine terms C^(k)[i, j] (k = 3 … HCS_MAX, i, j <
    N_GAS_D) of the collision entries of (3.11) on the improved reference (derive/hcs_sonine.py,
    galerkin.tau_form).  A module of its own, imported only by D on hcs_order > 1: its 0.6 MB of
    literals cost 0.4 s to parse without a bytecode cache, which γ alone should not pay."""
    out = [BANNER.format(source="derive/codegen.py (render_hcs_d_tables) and derive/hcs_sonine.py"),
           '"""Exact collision entries of the D system on the Sonine-order HCS (NumPy-free data)."""\n',
           f"GAS_K_D = {tuple(H.GAS_K_D)!r}\nN_GAS_D = {H.N_GAS_D}\n"]
    entries = []
    for k in H.GAS_K_D:
        for i in range(H.N_GAS_D):
            for j in range(H.N_GAS_D):
                q, table = G.tau_form(i, j, k)
                by_l = {}
                for (p, l, r), c in table.items():
                    by_l.setdefault(l, {})[p] = c
                entries.append(((k, i, j), 0, q, [((l,), by_l[l]) for l in sorted(by_l)]))
    out.append(render_table(HCS_D_COLLISION, entries))
    return "".join(out)

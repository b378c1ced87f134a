"""Laurent polynomials in the speed c over special-function bases, and the large-c expansion of
the disks' forms in e^{-z}I0(z), e^{-z}I1(z) (z = c²/2).

The closed forms of the heavy-intruder moments (derive/brownian.py, brownian2d.py) and the disks'
loss rate (derive/freegas2d.py) are sums Σ_b s_b(c) Σ_k C_bk c^k over a few bases s_b (1, erf c,
e^{-c²}; 1, i0e, i1e): `laurent_terms` reads them as such, so that they are emitted as coefficient
arrays that the runtime evaluates by one matrix product over the powers of c.
"""
from functools import lru_cache

import sympy as sp

from . import symbols as S
from .emit import Kernel
from .freegas import GAS

c, J0, J1 = S.c_speed, S.i0e_z, S.i1e_z

# Large speeds: the disks' closed forms in e^{-z}I0, e^{-z}I1 cancel (both ≈ (2πz)^{-1/2}, times
# powers up to c⁷): the moments' relative error is ~1e-14 at c = 8, 4e-10 at c = 40, 5e-6 at
# c = 100, O(1) at c = 500 (the ordered shell of a heavy disk reaches c ~ 10³), the loss rate's
# 6e-11 at c = 100, 6e-5 at c = 1000.  From ASYMPTOTIC_SWITCH on the runtime takes their large-c
# expansion, the Bessel asymptotics to ASYMPTOTIC_TERMS terms with the cancellation done exactly
# here (`asymptotic_kernel`): truncation ≤ 1e-17 from c = 8 (brownian2d.checks, freegas2d.checks).
ASYMPTOTIC_SWITCH = 8
ASYMPTOTIC_TERMS = 22


def laurent_terms(e, specials):
    """e as a Laurent polynomial in c over the bases (1, *specials): {(basis index, power k):
    coefficient (free of c and of the specials)}; refused where a term is not of that form."""
    bases = (sp.Integer(1), *specials)
    rows = {}
    for term in sp.Add.make_args(sp.expand(e)):
        rest, cpart = term.as_independent(c, as_Add=False)
        base, k = (c, sp.Integer(0)) if cpart == 1 else cpart.as_base_exp()
        if not (k.is_Integer and base == c):
            raise ValueError(f"a term {term} is not a power of c over {bases}")
        gas_part, basis = rest.as_independent(*specials, as_Add=False)
        if basis not in bases:
            raise ValueError(f"a term {term} is not linear in one of {bases}")
        key = (bases.index(basis), int(k))
        rows[key] = rows.get(key, 0) + gas_part
    return rows


def closed_coefficients_kernel(name, exprs, names, specials):
    """A kernel of the gas coefficients alone returning the closed forms `exprs` (functions
    `names`, for c ≥ SERIES_SWITCH) as Laurent polynomials in c over the bases 1 and `specials`
    (symbols standing for the special functions of c, e.g. erf(c), e^{-c²}): f = Σ_b s_b(c)
    Σ_k C[f, b, k] c^k, k = −K … K, flat in the order (function, basis 1 then `specials`, power),
    zero-padded to one K.  The runtime evaluates all of them at an array of speeds by one matrix
    product over the powers (`solvers/brownian.py`): ~20 array operations where the expressions
    take ~200, each a pass over the speeds; refused unless the sum rebuilds every expression."""
    bases = (sp.Integer(1), *specials)
    table = [laurent_terms(e, specials) for e in exprs]
    K = max(abs(k) for rows in table for _, k in rows)
    flat = []
    for e, rows in zip(exprs, table):
        rebuilt = sum(co * bases[b] * c**k for (b, k), co in rows.items())
        if sp.expand(rebuilt - e) != 0:
            raise AssertionError(f"{name}: the coefficients do not rebuild {e}")
        for b in range(len(bases)):
            flat += [sp.expand(rows.get((b, k), 0)) for k in range(-K, K + 1)]
    doc = (f"Closed forms of ({', '.join(names)}) for c ≥ SERIES_SWITCH: f = Σ_b s_b Σ_k C[f, b, k] c^k,\n"
           f"bases s_b = (1, {', '.join(str(x) for x in specials)}), k = −{K} … {K}; flat in the order\n"
           f"(function, basis, power), {len(exprs)} × {len(bases)} × {2 * K + 1}.")
    return Kernel(name, tuple(GAS), tuple(flat), doc, reference=tuple(flat))


def _bessel_asymptotic(n, m):
    """(−1)^m a_m(n) of e^{-z}I_n(z) ~ (2πz)^{-1/2} Σ_m (−1)^m a_m(n) z^{-m},
    a_m(n) = Π_{i ≤ m} (4n² − (2i − 1)²)/(m! 8^m) (Abramowitz & Stegun 9.7.1)."""
    a = sp.Integer(1)
    for i in range(1, m + 1):
        a *= 4 * n * n - (2 * i - 1) ** 2
    return (-1) ** m * a / (sp.factorial(m) * 8**m)


@lru_cache(maxsize=None)
def asymptotic_form(e, terms=ASYMPTOTIC_TERMS):
    """{power j: coefficient} of the large-c expansion of a closed form e (Laurent in c over 1,
    J0, J1): e^{-z}I_n(z) → (√π c)^{-1} Σ_{m < terms} (−1)^m a_m(n) (2/c²)^m (z = c²/2), the powers
    summed exactly, kept down to the lowest one all of whose contributions are included."""
    rows = laurent_terms(e, (J0, J1))
    kmax = max(k for (b, k) in rows if b > 0)
    out = {}
    for (b, k), co in rows.items():
        if b == 0:
            out[k] = out.get(k, 0) + co
            continue
        for m in range(terms):
            j = k - 1 - 2 * m
            out[j] = out.get(j, 0) + co * _bessel_asymptotic(b - 1, m) * 2**m / sp.sqrt(sp.pi)
    valid = kmax - 1 - 2 * (terms - 1)
    return {j: sp.expand(v) for j, v in out.items() if j >= valid and sp.expand(v) != 0}


def asymptotic_kernel(name, exprs, names):
    """A kernel of the gas coefficients alone: the large-c expansions (`asymptotic_form`) of the
    closed forms `exprs`, f = c^J Σ_i C[f, i] c^{-i}, i = 0 … I, for c ≥ ASYMPTOTIC_SWITCH: the
    leading power J first, then C flat in the order (function, i) (the runtime: one matrix
    product over the powers of 1/c)."""
    forms = [asymptotic_form(e) for e in exprs]
    top = max(max(f) for f in forms)
    low = min(min(f) for f in forms)
    flat = [sp.Integer(top)]
    for f in forms:
        flat += [f.get(j, sp.Integer(0)) for j in range(top, low - 1, -1)]
    doc = (f"Large-c expansions of ({', '.join(names)}) for c ≥ ASYMPTOTIC_SWITCH = {ASYMPTOTIC_SWITCH}: f = c^J\n"
           f"Σ_i C[f, i] c^(−i), i = 0 … {top - low}; J = {top} first, then C flat in the order (function, i),\n"
           f"{len(exprs)} × {top - low + 1}.")
    return Kernel(name, tuple(GAS), tuple(flat), doc, reference=tuple(flat))


def asymptotic_residuals(named, gas_values, digits=60, tol=1e-17):
    """The large-c expansions (`asymptotic_form`) of the closed forms `named` ((name, expression)
    pairs, Laurent in c over 1, J0, J1) against those closed forms at ASYMPTOTIC_SWITCH and 4× it,
    both summed in mpmath at `digits` with the Bessel functions of mpmath, the gas coefficients at
    gas_values: {"asymptotic <name> at <c>": 0 where they agree within tol, else the difference}."""
    import mpmath as mp
    out = {}
    with mp.workdps(digits):
        def num(co):
            return mp.mpf(str(sp.N(sp.sympify(co).xreplace(gas_values), digits + 5)))
        for name, e in named:
            rows = {key: num(co) for key, co in laurent_terms(e, (J0, J1)).items()}
            big = {j: num(co) for j, co in asymptotic_form(e).items()}
            for x in (mp.mpf(ASYMPTOTIC_SWITCH), mp.mpf(4 * ASYMPTOTIC_SWITCH)):
                z = x * x / 2
                basis = (mp.mpf(1), mp.exp(-z) * mp.besseli(0, z), mp.exp(-z) * mp.besseli(1, z))
                closed = mp.fsum(co * basis[b] * x**k for (b, k), co in rows.items())
                expansion = mp.fsum(co * x**j for j, co in big.items())
                out[f"asymptotic {name} at {x}"] = 0 if abs(expansion - closed) < tol * abs(closed) else expansion - closed
    return out


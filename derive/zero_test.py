"""Exact zero tests for closed forms, without rebuilding SymPy expression trees.

The paper check (step 6) decides whether derived − printed vanishes, at rational points and
identically.  Asking SymPy to do it (`expand(diff.xreplace(point))`, `cancel(together(diff))`)
rebuilds and re-canonicalizes the whole tree at every point; here the tree is folded once,
bottom-up (each distinct subexpression once), in exact arithmetic:

- at a point: values in QQ[√2, √π, 1/√π] with √2² = 2, as {(power of √2 ∈ {0, 1}, power of
  √π): Fraction} — the numbers √2^s π^{k/2} are linearly independent over QQ (π is
  transcendental), so a value is zero exactly when every coefficient is;
- identically: values in the field QQ(x1, …, s2, sπ) of rational functions (SymPy's sparse
  `field`, which cancels gcds as it goes), √2 → s2, √π → sπ; the result vanishes at s2 = √2
  exactly when its numerator does modulo s2² − 2 (an irreducible polynomial).

Anything else in the tree (other radicals, functions, a division by a value with several
irrational parts or by zero) raises `_Unsupported`, and the caller falls back to SymPy: the
answer is always exact, only the speed depends on the expression.
"""
from __future__ import annotations

from fractions import Fraction

import sympy as sp
from sympy.polys.domains import QQ, ZZ
from sympy.polys.fields import field


class _Unsupported(Exception):
    """The tree holds something the folds below do not evaluate exactly."""


def _fold(expr, leaf, add, mul, power, root, opaque=None):
    """Evaluate expr bottom-up: leaf(Rational | Symbol), add(values), mul(values),
    power(value, integer), root(base, numerator of a half-integer exponent) for √2, √π
    (and for other bases when `opaque` is given); opaque: {node: value} for the nodes
    evaluated as a whole (else such a node raises `_Unsupported`)."""
    memo = {}

    def ev(e):
        v = memo.get(e)
        if v is not None:
            return v
        if e.is_Rational or e.is_Symbol:
            v = leaf(e)
        elif e is sp.pi:
            v = root(e, 2)
        elif e.is_Add:
            v = add([ev(a) for a in e.args])
        elif e.is_Mul:
            v = mul([ev(a) for a in e.args])
        elif e.is_Pow and e.exp.is_Integer:
            v = power(ev(e.base), int(e.exp))
        elif e.is_Pow and e.exp.is_Rational and e.exp.q == 2 and (
                e.base is sp.pi or e.base == 2 or opaque is not None):
            v = root(e.base, int(e.exp.p))
        elif opaque is not None and e in opaque:
            v = opaque[e]
        else:
            raise _Unsupported(type(e).__name__)
        memo[e] = v
        return v

    return ev(sp.sympify(expr))


# --- at a rational point: QQ-combinations of √2^s (√π)^k --------------------------------------
# A value is a Fraction when it is rational (most of the tree), else {(s, k): Fraction}.

def _as_dict(v):
    return v if isinstance(v, dict) else ({(0, 0): v} if v else {})


def _point_mul2(a, b):
    if not isinstance(a, dict):
        if not isinstance(b, dict):
            return a * b
        a, b = b, a
    if not isinstance(b, dict):
        return {key: c * b for key, c in a.items()} if b else Fraction(0)
    out = {}
    for (s1, k1), c1 in a.items():
        for (s2, k2), c2 in b.items():
            c = c1 * c2
            s = s1 + s2
            if s == 2:                       # √2 √2 = 2
                s, c = 0, 2 * c
            key = (s, k1 + k2)
            out[key] = out.get(key, 0) + c
    return _normal(out)


def _normal(d):
    d = {key: c for key, c in d.items() if c}
    if not d:
        return Fraction(0)
    if len(d) == 1 and (0, 0) in d:
        return d[(0, 0)]
    return d


def _point_add(values):
    rational = Fraction(0)
    out = None
    for v in values:
        if isinstance(v, dict):
            if out is None:
                out = dict(v)
            else:
                for key, c in v.items():
                    out[key] = out.get(key, 0) + c
        else:
            rational += v
    if out is None:
        return rational
    out[(0, 0)] = out.get((0, 0), 0) + rational
    return _normal(out)


def _point_mul(values):
    out = Fraction(1)
    for v in values:
        out = _point_mul2(out, v)
    return out


def _point_power(v, n):
    if not isinstance(v, dict):
        return v**n
    if n < 0:
        if len(v) != 1:
            raise _Unsupported("inverse of a value with several irrational parts")
        ((s, k), c), = v.items()
        v = {(s, -k): 1 / (c * 2) if s else 1 / c}      # 1/√2 = √2/2
        n = -n
    out = Fraction(1)
    while n:
        if n & 1:
            out = _point_mul2(out, v)
        n >>= 1
        if n:
            v = _point_mul2(v, v)
    return out


def _point_root(base, k):
    if base is sp.pi:                                   # π^{k/2} = (√π)^k
        return _normal({(0, k): Fraction(1)})
    return _normal({(k % 2, 0): Fraction(2) ** (k // 2)})   # 2^{k/2}


def vanishes_at(expr, point):
    """expr at point ({Symbol: Rational}) is exactly 0 (as `expand(expr.xreplace(point)) == 0`)."""
    def leaf(e):
        x = point[e] if e.is_Symbol else e
        return Fraction(int(x.p), int(x.q))
    try:
        value = _fold(expr, leaf, _point_add, _point_mul, _point_power, _point_root)
    except (_Unsupported, KeyError, ZeroDivisionError):
        return sp.expand(sp.sympify(expr).xreplace(point)) == 0
    return not value


# --- identically: rational functions over QQ -------------------------------------------------

def _opaque_atoms(expr):
    """The nodes `_fold` cannot evaluate, outermost only (functions such as exp(...), powers
    other than integer ones and √2, √π), in a canonical order: each becomes one more
    indeterminate of the field below (b^{k/2} the k-th power of one for √b)."""
    found = set()

    def visit(e):
        if e.is_Rational or e.is_Symbol or e is sp.pi:
            return
        if e.is_Add or e.is_Mul:
            for a in e.args:
                visit(a)
        elif e.is_Pow and e.exp.is_Integer:
            visit(e.base)
        elif e.is_Pow and e.exp.is_Rational and e.exp.q == 2:
            if not (e.base is sp.pi or e.base == 2):
                found.add(sp.sqrt(e.base))
        else:
            found.add(e)

    visit(expr)
    return sorted(found, key=sp.default_sort_key)


def _formally_zero(expr):
    """True when expr is 0 as a rational function of its symbols and of its opaque atoms taken
    as independent indeterminates (then it is 0); False when it is not, which proves nothing
    if it has opaque atoms (exp(a)exp(b) = exp(a+b) and the like are not used)."""
    symbols = sorted(expr.free_symbols, key=sp.default_sort_key)
    opaque = _opaque_atoms(expr)
    # Over ZZ (numerators and denominators with integer coefficients): the gcds run on
    # Python integers.
    K, *gens = field([f"_x{i}" for i in range(len(symbols) + len(opaque))] + ["_s2", "_spi"], ZZ)
    by_atom = dict(zip(symbols + opaque, gens))
    s2, spi = gens[-2], gens[-1]

    def leaf(e):
        return by_atom[e] if e.is_Symbol else K(int(e.p)) / int(e.q)

    def add(values):
        out = K.zero
        for v in values:
            out += v
        return out

    def mul(values):
        out = K.one
        for v in values:
            out *= v
        return out

    def root(base, k):
        return (spi if base is sp.pi else s2 if base == 2 else by_atom[sp.sqrt(base)]) ** k

    value = _fold(expr, leaf, add, mul, lambda v, n: v**n, root, opaque=by_atom)
    i2 = len(gens) - 2

    def at_sqrt2(poly):                                # reduced modulo s2² − 2: nonzero?
        out = {}
        for m, c in poly.terms():
            key = m[:i2] + (m[i2] % 2,) + m[i2 + 1:]
            out[key] = out.get(key, 0) + c * 2 ** (m[i2] // 2)
        return any(out.values())

    if not at_sqrt2(value.denom):
        raise _Unsupported("a denominator vanishes at s2 = √2")
    return not at_sqrt2(value.numer)


def identically_zero(expr):
    """expr is identically 0, exactly (the answer of `cancel(together(expr)) == 0`, which
    decides it whenever the formal test of `_formally_zero` does not)."""
    expr = sp.sympify(expr)
    try:
        if _formally_zero(expr):
            return True
    except (_Unsupported, ZeroDivisionError):
        pass
    return sp.cancel(sp.together(expr)) == 0


def zero_residual(expr):
    """What is left of an expression that should vanish (a consistency check), in lowest terms:
    0 at once when it is 0 formally, otherwise `cancel(together(expr))` (0 exactly when the
    expression is a rational function in its atoms that vanishes; anything left is reported
    by the caller as a failed identity, never taken as zero)."""
    expr = sp.sympify(expr)
    try:
        if _formally_zero(expr):
            return sp.Integer(0)
    except (_Unsupported, ZeroDivisionError):
        pass
    return sp.cancel(sp.together(expr))

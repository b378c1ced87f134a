"""mpmath reference of the order-N Sonine system of (3.11), and the exact Lorentz-gas sequence.

`MpSonine` evaluates the exact entries of derive/galerkin.py at high precision: the collision
entries C_ij from `collision_entry` (exact polynomials in θ, a, c2), −ζ T∂T from
`time_derivative_matrix`, the right-hand side from `rhs_table`; M = −ζ* P − pack C (pack =
χ12 (σ12/σ2)²), D*[N] = −a0/(2θ) from mpmath.lu_solve of the leading N×N block.  Entries are
evaluated with guard digits: whenever Σ|terms|/|Σ terms| of an entry exceeds 10^5 (the θ
polynomial cancels for large θ) the point is re-evaluated with that many more digits, so every
entry carries ≥ `dps` significant digits.  It shares the exact entries with the emitted tables
(what it checks is their τ-form emission, float64 evaluation and the batched solve), not
the code: no table, no τ form, no float.

`MpSonine.point` also solves the cooling condition (c11) in mpmath (Newton from a float64
root, with the derived kernels of derive.codegen lambdified to mpmath), for the whole chain
α, μ, ω → γ, c1, c2, ζ* → D*[1 … N_MAX].

`lorentz_sequence(N)` is the exact elastic Lorentz-gas ratio D[N]/D[1], derived here
independently of the collision engine: for μ → 0 the operator is −J[v h] = π n2 σ12² v·v h,
so M_ij ∝ ∫ x² e^{-x} S_i S_j dx and D[N]/D[1] = M_00 (M_N^{-1})_00 → 32/(9π).
"""
from __future__ import annotations

import math
import time
from functools import lru_cache

import mpmath as mp
import sympy as sp

from .. import galerkin as G
from ..codegen import kernels


def lorentz_sequence(N):
    """Exact D[N]/D[1] of the elastic Lorentz gas (a SymPy Rational); x = m1 v²/(2T1)."""
    x = sp.Symbol("x")
    L = [sp.Poly(sp.assoc_laguerre(k, sp.Rational(3, 2), x), x).all_coeffs()[::-1] for k in range(N)]
    M = sp.Matrix(N, N, lambda i, j: sum(ci * cj * sp.factorial(p + q + 2)
                                          for p, ci in enumerate(L[i]) for q, cj in enumerate(L[j])))
    return M.inv()[0, 0] * M[0, 0]


class MpSonine:
    """D*[1 … N_MAX] at `dps` digits from the exact entries (see the module docstring)."""

    def __init__(self, dps=50, n_max=None):
        self.dps = dps
        self.n_max = G.N_MAX if n_max is None else n_max
        t0 = time.perf_counter()
        with mp.workdps(400):             # coefficients stored exactly enough for any guard
            self.C = {}
            for i in range(self.n_max):
                for j in range(self.n_max):
                    parts = []
                    for cls, (num, e1, e2) in sorted(G.collision_entry(i, j).items()):
                        terms = [(mp.mpf(int(c.numerator)) / int(c.denominator), p, k, r)
                                 for (p, k, r), c in num.terms()]
                        parts.append((cls, e1, e2, terms))
                    self.C[(i, j)] = parts
            P = G.time_derivative_matrix(self.n_max)
            self.P = [[mp.mpf(x.numerator) / x.denominator for x in row] for row in P]
            self.R = [tuple(mp.mpf(x.numerator) / x.denominator for x in pair)
                      for pair in G.rhs_table(self.n_max)]
        self.deg_t = max(p for parts in self.C.values() for (_, _, _, ts) in parts for (_, p, _, _) in ts)
        self.deg_a = max(k for parts in self.C.values() for (_, _, _, ts) in parts for (_, _, k, _) in ts)
        self.setup_entries_s = time.perf_counter() - t0
        self.setup_kernels_s = 0.0
        self.n_terms = sum(len(ts) for parts in self.C.values() for (_, _, _, ts) in parts)
        self._F = None

    # --- the HCS chain in mpmath ------------------------------------------------------------
    @property
    def F(self):
        """The derived γ-chain kernels (Kernel.reference, not the emitted rearrangements), in mpmath."""
        if self._F is None:
            t0 = time.perf_counter()
            ks = {k.name: k for k in kernels()}
            self._F = {n: sp.lambdify(ks[n].args, list(ks[n].reference or ks[n].exprs),
                                      modules="mpmath", cse=True)
                       for n in ("c2_hcs", "zeta_star_dilute", "zeta1_hcs", "c1_hcs")}
            self.setup_kernels_s = time.perf_counter() - t0
        return self._F

    def theta(self, al, m, s12, c2, theta0):
        """Root θ of ζ1(θ) = ζ*/s12² (c11) at the working precision, Newton from theta0."""
        F = self.F
        z = F["zeta_star_dilute"](al, c2)[0]
        target = z / s12**2
        th = mp.mpf(theta0)
        for _ in range(60):            # Newton from the float64 root (quadratic: a few steps)
            val, der = F["zeta1_hcs"](th, m, al, c2)
            step = (val - target) / der
            new = th - step
            if not new > 0:
                new = th / 2 if step > 0 else th * 2
            th = new
            if abs(step) <= mp.mpf(10) ** (-mp.mp.dps - 5) * abs(th):
                break
        val, der = F["zeta1_hcs"](th, m, al, c2)
        if not abs(val - target) <= mp.mpf(10) ** (-mp.mp.dps + 10) * (abs(target) + abs(der * th)):
            raise ArithmeticError("mpmath Newton on (c11): residual too large")
        return th, z

    # --- the Sonine system ---------------------------------------------------------------------
    def _entries(self, th, a, c2, guard):
        tp = [mp.mpf(1)]
        for _ in range(self.deg_t):
            tp.append(tp[-1] * th)
        ap = [mp.mpf(1)]
        for _ in range(self.deg_a):
            ap.append(ap[-1] * a)
        cp = (mp.mpf(1), c2)
        pref0 = mp.mpf(8) / 3 * mp.sqrt(th) * mp.sqrt(mp.pi)
        pref1 = mp.mpf(8) / 3 * mp.sqrt(th) * mp.pi
        C, worst = {}, 1.0
        for key, parts in self.C.items():
            total, size = mp.mpf(0), mp.mpf(0)
            for cls, e1, e2, terms in parts:
                s = mp.mpf(0)
                sa = mp.mpf(0)
                for c, p, k, r in terms:
                    t = c * tp[p] * ap[k] * cp[r]
                    s += t
                    sa += abs(t)
                fac = (1 + th) ** e1 * th ** e2 * (mp.sqrt(1 + th) * pref0 if cls == 0 else pref1 / mp.sqrt(th))
                total += s * fac
                size += sa * abs(fac)
            C[key] = total
            if total != 0:
                worst = max(worst, float(size / abs(total)))
            elif size != 0:
                worst = max(worst, 10.0 ** (self.dps + guard))
        return C, worst

    def entries(self, th, a, c2):
        """C_ij with ≥ dps significant digits (guard digits raised until they suffice)."""
        guard = 10
        while True:
            with mp.workdps(self.dps + guard):
                C, worst = self._entries(mp.mpf(th), mp.mpf(a), mp.mpf(c2), guard)
            need = math.ceil(math.log10(worst)) + 10 if worst > 1e5 else 10
            if need <= guard:
                return C, guard, worst
            guard = need

    def system(self, N, th, c1, zeta, pack, C):
        """(M, r) of order N at the working precision from the entries C."""
        M = mp.matrix(N, N)
        r = mp.matrix(N, 1)
        for i in range(N):
            r[i] = self.R[i][0] + c1 * self.R[i][1]
            for j in range(N):
                M[i, j] = -zeta * self.P[i][j] - pack * C[(i, j)]
        return M, r

    def dstar(self, N, th, a, c1, c2, zeta, pack):
        """D*[N] (an mpf) at a given HCS state; floats are taken as exact binary values."""
        C, _, _ = self.entries(th, a, c2)
        with mp.workdps(self.dps):
            th, c1, zeta, pack = (mp.mpf(x) for x in (th, c1, zeta, pack))
            M, r = self.system(N, th, c1, zeta, pack, C)
            return -mp.lu_solve(M, r)[0] / (2 * th)

    def point(self, alpha, mu, omega, theta0):
        """dict: D (list of mpf for N = 1 … n_max), theta, gamma, c1, c2, zeta, guard digits, seconds.

        `seconds` covers the γ solve, the entries and the n_max solve only."""
        self.F                                    # set-up outside the timed part
        t0 = time.perf_counter()
        with mp.workdps(self.dps):
            al, m, om = mp.mpf(alpha), mp.mpf(mu), mp.mpf(omega)
            s12 = (1 + om) / 2
            c2 = self.F["c2_hcs"](al)[0]
            th, z = self.theta(al, m, s12, c2, theta0)
            c1 = self.F["c1_hcs"](th, m, al, c2)[0]
            a = (1 + al) / (1 + m)
        C, guard, worst = self.entries(th, a, c2)
        with mp.workdps(self.dps):
            def solve(N):
                M, r = self.system(N, th, c1, z, s12**2, C)
                return -mp.lu_solve(M, r)[0] / (2 * th)
            D = [None] * self.n_max
            D[-1] = solve(self.n_max)
            seconds = time.perf_counter() - t0
            for N in range(1, self.n_max):
                D[N - 1] = solve(N)
        return dict(D=D, theta=th, gamma=m / th, c1=c1, c2=c2, zeta=z, guard=guard, seconds=seconds,
                    cancellation=worst)


@lru_cache(maxsize=None)
def mp_sonine(dps=50, n_max=None):
    """A shared MpSonine (building the exact entries takes seconds)."""
    return MpSonine(dps, n_max)

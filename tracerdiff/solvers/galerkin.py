"""Order-N Sonine (Galerkin) solution of (3.11): D[N] for N = 1 … N_MAX, vectorized.

The exact entries come from derive/galerkin.py (emitted into generated/_sonine_tables.py, and
the gas Sonine terms a_3 … a_5 of the improved reference state into generated/_hcs_d_tables.py);
this module evaluates them for many points at once and solves the batched N×N systems with
`numpy.linalg.solve`.  Only the block a call needs is evaluated: order N uses the leading
N×N entries, and the converged order ("sonine") adds one row and column per order, only on
the points whose series has not converged yet.

Float64 rounding is estimated, not assumed away: every entry's rounding is bounded by
2ε Σ|terms| (the size of its monomials), and propagated to a0* with the adjoint solution,
δa0 ≈ Σ_ij |y_i| δM_ij |a_j| with Mᵀy = e0.  High orders cancel more (measured in
tests/test_galerkin.py); the caller turns a large estimate into the FLOAT_LOSS status.
"""
import functools
from types import SimpleNamespace

import numpy as np

from generated import _hcs_tables as _H
from generated import _sonine_tables as _T
from generated import _sonine_tables_2d as _T2

from ..numerics.tables import Table
from ..status import (D_NONPOSITIVE, DET_NONPOSITIVE, DIVERGENCE_FACTOR, FLOAT_LOSS, NO_CE_SOLUTION, OK,
                      SERIES_DIVERGING, SERIES_NOT_CONVERGED)

N_MAX = _T.N_MAX
_EPS = np.finfo(float).eps


def _layout(T):
    """The emitted N×N tables of one dimension (generated/_sonine_tables.py for spheres,
    _sonine_tables_2d.py for disks: the same layout, their own prefactor) in evaluation form.

    Every (entry, c2 power r, a power k) row of the tables, as one matrix over the τ powers:
    the τ part of all entries is then a single BLAS product, the a and c2 powers a gather,
    and each entry a contiguous run of rows (summed with reduceat)."""
    C = Table.load(T, "COLLISION")     # C[i, j] = prefactor τ^(-1/2) (1−τ)^B Σ c c2^r a^k τ^p
    rows = {}                          # (i, j) -> (first row, one past the last)
    rk, coef = [], []
    for i in range(T.N_MAX):
        for j in range(T.N_MAX):
            first = len(rk)
            for r, k, c in C.terms[C.index[(i, j)]]:
                rk.append((r, k))
                coef.append(list(c))
            rows[(i, j)] = (first, len(rk))
    deg_t = max(len(c) for c in coef)
    KT = np.zeros((len(coef), deg_t))
    for n, c in enumerate(coef):
        KT[n, :len(c)] = c
    k_of = np.array([x[1] for x in rk])
    return SimpleNamespace(C=C, P=np.array(T.P), R0=np.array(T.R0), R1=np.array(T.R1), ROWS=rows, KT=KT,
                           KT_ABS=np.abs(KT), DEG_T=deg_t, R_OF=np.array([x[0] for x in rk]), K_OF=k_of,
                           DEG_A=int(k_of.max()) + 1)


# The collision scale of the entries is χ12 (σ12/σ2)^(d−1) (validate.collision_scale) in both.
_LAYOUTS = {3: _layout(_T), 2: _layout(_T2)}
if _T2.N_MAX != N_MAX:
    raise RuntimeError("generated/_sonine_tables_2d.py: N_MAX differs from the spheres' tables")


def collision_entries(pairs, tau, om, a, c2, chunk=None, dim=3):
    """C_ij (units ν0, without χ12 (σ12/σ2)^(d−1)) at the points, for the (i, j) in `pairs`;
    dim: 3 spheres, 2 disks (their tables, `_layout`).

    tau = θ/(1+θ) and om = 1/(1+θ) = 1 − τ are passed separately (1 − τ would cancel for
    heavy impurities).  Returns (values, rounding bound), both of shape (points, len(pairs)).
    """
    L = _LAYOUTS[dim]
    pairs = tuple(tuple(p) for p in pairs)
    rows, starts, KT, KA, kr, keys = _entry_layout(pairs, dim)
    n = tau.size
    if chunk is None:        # points per block: keep the (points × rows) work arrays in cache
        chunk = int(np.clip(2**18 // rows.size, 64, 4096))
    val = np.empty((n, len(pairs)))
    bound = np.empty((n, len(pairs)))
    for s in range(0, n, chunk):
        sl = slice(s, min(n, s + chunk))
        t, w, x, c = tau[sl], om[sl], a[sl], c2[sl]
        tp = t[:, None] ** np.arange(L.DEG_T)
        ap = x[:, None] ** np.arange(L.DEG_A)
        # a^k c2^r for every row by one gather from [a^k, a^k c2] (a > 0: only c2 has a sign).
        scale = L.C.factor(t, w, keys)
        y = tp @ KT
        y *= np.concatenate([ap, ap * c[:, None]], axis=1)[:, kr]
        val[sl] = np.add.reduceat(y, starts, axis=1) * scale
        y = tp @ KA
        y *= np.concatenate([ap, ap * np.abs(c)[:, None]], axis=1)[:, kr]
        bound[sl] = np.add.reduceat(y, starts, axis=1) * (2 * _EPS * scale)
    return val, bound


@functools.lru_cache(maxsize=256)
def _entry_layout(pairs, dim):
    """The table rows of the entries `pairs` (a tuple of (i, j)) and what `collision_entries`
    gathers from them: kept per pairs (an order walk asks for the same few dozen sets at every
    point batch, and for one point this index work was half the cost of an entry evaluation)."""
    L = _LAYOUTS[dim]
    rows = np.concatenate([np.arange(*L.ROWS[p]) for p in pairs])
    starts = np.cumsum([0] + [L.ROWS[p][1] - L.ROWS[p][0] for p in pairs])[:-1]
    KT, KA = L.KT[rows].T, L.KT_ABS[rows].T
    kr = L.K_OF[rows] + L.DEG_A * L.R_OF[rows]       # column of a^k c2^r in [a^k, a^k c2]
    keys = [L.C.index[p] for p in pairs]
    return rows, starts, KT, KA, kr, keys


def solve(N, theta, a, c1, c2, zeta, pack, dim=3):
    """D*[N] = −a0*/(2θ) of the order-N system; pack = χ12 (σ12/σ2)^(d−1) (`collision_scale`).

    Returns (D*, M00, det sign, relative rounding estimate), each of shape (points,).
    """
    inc = Incremental(theta, a, c1, c2, zeta, pack, dim=dim)
    every = np.arange(inc.theta.size)
    inc.fill(N, every)
    return inc.order(N, every)


def _finish(M, E, r, theta):
    n, N, _ = M.shape
    d = np.full(n, np.nan)
    err = np.full(n, np.inf)
    sign = np.zeros(n)
    ok = np.all(np.isfinite(M), axis=(1, 2)) & np.all(np.isfinite(r), axis=1)
    if ok.any():
        Mk, Ek, rk = M[ok], E[ok], r[ok]
        sign_k, _ = np.linalg.slogdet(Mk)
        sign[ok] = sign_k
        good = sign_k != 0
        x = np.full((Mk.shape[0], N), np.nan)
        y = np.full((Mk.shape[0], N), np.nan)
        if good.any():
            x[good] = np.linalg.solve(Mk[good], rk[good][..., None])[..., 0]
            e0 = np.zeros((good.sum(), N, 1))
            e0[:, 0] = 1.0
            y[good] = np.linalg.solve(np.swapaxes(Mk[good], 1, 2), e0)[..., 0]
        # Entry rounding plus the solve's own backward error (ε|M|).
        dx0 = np.einsum("ni,nij,nj->n", np.abs(y), Ek + _EPS * np.abs(Mk), np.abs(x))
        with np.errstate(divide="ignore", invalid="ignore"):
            err[ok] = dx0 / np.abs(x[:, 0])
        d[ok] = -x[:, 0] / (2 * theta[ok])
    return d, M[:, 0, 0], sign, err


class Incremental:
    """The order-by-order solve: M grows by one row and column per order, only on the points
    still active (`auto`), or is filled once up to a known order (`fill`, for order=N)."""

    def __init__(self, theta, a, c1, c2, zeta, pack, hcs=None, dim=3):
        # hcs: {"a": gas a_k, "b": impurity b_k} (n, HCS_MAX+1) of the Sonine-order HCS
        # (solvers/hcs_sonine.py): their a_{k≥3} collision and b_{k≥3} right-hand-side terms
        # (spheres only: the disks' tables of those terms are not emitted).
        if hcs is not None and dim != 3:
            raise NotImplementedError(f"dim={dim}: the N×N system on an improved reference state "
                                      f"(hcs_order > 1) is available for spheres only")
        self.hcs = hcs
        self.dim = dim
        self.L = _LAYOUTS[dim]
        self.theta = np.asarray(theta, dtype=float)
        self.tau = self.theta / (1.0 + self.theta)
        self.om = 1.0 / (1.0 + self.theta)
        self.a, self.c1, self.c2, self.zeta, self.pack = a, c1, c2, zeta, pack
        n = self.theta.size
        self.M = np.zeros((n, N_MAX, N_MAX))
        self.E = np.zeros((n, N_MAX, N_MAX))
        self.filled = 0

    def _store(self, pairs, idx):
        v, b = collision_entries(pairs, self.tau[idx], self.om[idx], self.a[idx], self.c2[idx], dim=self.dim)
        if self.hcs is not None:
            ve, be = d_collision_extra(pairs, self.tau[idx], self.om[idx], self.a[idx], self.hcs["a"][idx])
            v, b = v + ve, b + be
        z, pk = self.zeta[idx], self.pack[idx]
        for k, (i, j) in enumerate(pairs):
            self.M[idx, i, j] = -z * self.L.P[i, j] - pk * v[:, k]
            self.E[idx, i, j] = pk * b[:, k] + _EPS * np.abs(z * self.L.P[i, j])

    def fill(self, N, idx):
        """Every entry below order N on the points idx, in one evaluation."""
        self._store([(i, j) for i in range(N) for j in range(N)], idx)
        self.filled = N

    def order(self, N, idx):
        """D*[N] and diagnostics on the points idx; entries of order < N must exist there."""
        if N > self.filled:
            self._store([(i, N - 1) for i in range(N)] + [(N - 1, j) for j in range(N - 1)], idx)
        r = self.L.R0[:N] + self.c1[idx][:, None] * self.L.R1[:N]
        if self.hcs is not None:
            r = r + d_rhs_extra(N, self.hcs["b"][idx])
        return _finish(self.M[idx, :N, :N], self.E[idx, :N, :N], r, self.theta[idx])


# --- the gas a_3 … a_5 and impurity b_3 … b_5 terms of the improved reference state ----------
_R_D = np.array(_H.R_D)                                      # [i, k]


def d_rhs_extra(N, b):
    """Σ_{k≥3} b_k R_ik for i < N (b2 is the c1 term of the existing tables): (n, N)."""
    return b[:, 3:] @ _R_D[:N, 3:].T


# GAS_COLLISION_D as one matrix: rows the monomials τ^p a^l that occur (a few hundred), columns
# (gas index k, entry (i, j)), k-major; an entry is then Σ_k a_k (1−τ)^q (monomials @ column).
# One BLAS product for every entry a call needs, and the elementwise work on the k × entries
# columns, not on the thousands of (entry, k, l) rows (np.polyval per row cost ~3× more at a
# tenth of the entries); the sum over k is one add of contiguous blocks.
# Rounding of an entry: 16ε Σ|terms|, not the 2ε of `collision_entries`' short sums: a column
# is a dot product of up to ~190 monomials, each from two powers, and its actual error reaches
# 2.2 × 2ε Σ|terms| (1e4 entry-points against exact rationals, θ ∈ [1e-3, 1e3]; tested).
_D_ROUND = 16 * _EPS


@functools.lru_cache(maxsize=None)
def _d_layout():
    """The matrix form of generated/_hcs_d_tables.py, built on the first D on hcs_order > 1."""
    # Imported here, not at the top: its 0.5 MB of literals cost 0.4 s to parse, which the
    # first-Sonine paths (and γ alone) never need.
    from generated import _hcs_d_tables as T
    table = Table.load(T, "GAS_COLLISION_D")   # C^(k)[i, j] = (8/3)√π τ^(-1/2) (1−τ)^B Σ c a^l τ^p
    nk, ne = len(T.GAS_K_D), T.N_GAS_D * T.N_GAS_D
    mono = sorted({(p, l) for tab in table.terms for l, cs in tab for p, c in enumerate(cs) if c})
    where = {m: r for r, m in enumerate(mono)}
    C = np.zeros((len(mono), nk * ne))
    q_of = np.zeros(C.shape[1], dtype=int)
    for (k, i, j), q, tab in zip(table.keys, table.B, table.terms):
        col = T.GAS_K_D.index(k) * ne + i * T.N_GAS_D + j
        q_of[col] = q
        for l, cs in tab:
            for p, c in enumerate(cs):
                if c:
                    C[where[(p, l)], col] = c
    # The bound needs a digit, not sixteen: its product in float32 (|C| ≤ 3e10, monomials ≤ 2^19).
    return SimpleNamespace(K=T.GAS_K_D, N=T.N_GAS_D, NK=nk, NE=ne, table=table, P=np.array([m[0] for m in mono]),
                           L=np.array([m[1] for m in mono]), C=C, C_ABS32=np.abs(C).astype(np.float32),
                           Q=q_of, QS=np.unique(q_of))     # QS: the powers of 1 − τ that occur


@functools.lru_cache(maxsize=256)
def _d_entry_layout(pairs, ks):
    """For the entries `pairs` and the gas coefficients ks present: the entries inside the table
    (positions into pairs), the table's columns of them (C and its float32 bound), and each
    column's a_k (1−τ)^q slot — kept per (pairs, ks), as `_entry_layout`."""
    D = _d_layout()
    out = [m for m, (i, j) in enumerate(pairs) if i < D.N and j < D.N]
    if not ks or not out:
        return out, None, None, None
    ents = np.array([pairs[m][0] * D.N + pairs[m][1] for m in out])
    cols = np.concatenate([k * D.NE + ents for k in ks])
    # column -> its a_k (1−τ)^q in the small per-point table [k, q]
    kq = np.repeat(ks, len(out)) * D.QS.size + np.searchsorted(D.QS, D.Q[cols])
    return out, D.C[:, cols], D.C_ABS32[:, cols], kq


def d_collision_extra(pairs, tau, om, a, gas_coef, chunk=None):
    """Σ_{k in GAS_K_D} a_k C^(k)_ij, the gas Sonine terms of the collision entries of (3.11)
    (derive/hcs_sonine.py), for the (i, j) in pairs (zero where i or j ≥ N_GAS_D; a gas
    coefficient that is zero at every point, hcs_order < HCS_MAX, skipped): values and a
    rounding bound (`_D_ROUND` Σ|terms|), (n, len(pairs)); units and scale as galerkin's C_ij."""
    D = _d_layout()
    pairs = tuple(tuple(p) for p in pairs)
    n = tau.size
    val = np.zeros((n, len(pairs)))
    bound = np.zeros((n, len(pairs)))
    ks = tuple(m for m, k in enumerate(D.K) if np.any(gas_coef[:, k]))
    out, C, CA, kq = _d_entry_layout(pairs, ks)
    if not ks or not out or not n:
        return val, bound
    ne = len(out)
    g = gas_coef[:, [D.K[0] + m for m in range(D.NK)]]
    pmax, lmax = D.P.max() + 1, D.L.max() + 1
    if chunk is None:        # points per block: keep the (points × monomials) work arrays in cache
        chunk = int(np.clip(2**18 // max(D.C.shape[0], C.shape[1]), 64, 4096))
    for s in range(0, n, chunk):
        sl = slice(s, min(n, s + chunk))
        t, w, x = tau[sl], om[sl], a[sl]
        mono = (t[:, None] ** np.arange(pmax))[:, D.P] * (x[:, None] ** np.arange(lmax))[:, D.L]
        gq = (g[sl][:, :, None] * w[:, None, None] ** D.QS).reshape(t.size, -1)[:, kq]
        y = mono @ C
        y *= gq
        yb = (mono.astype(np.float32) @ CA).astype(float)
        yb *= np.abs(gq)
        v, b = y[:, :ne], yb[:, :ne]
        for k in range(1, len(ks)):
            v = v + y[:, k * ne:(k + 1) * ne]
            b = b + yb[:, k * ne:(k + 1) * ne]
        rt = D.table.base(t)[:, None]            # (8/3)√π τ^(-1/2); the (1−τ)^B are in gq
        val[sl, out] = v * rt
        bound[sl, out] = b * (_D_ROUND * rt)
    return val, bound



# --- the order walk: D[N] at a fixed order or the converged one -----------------------------


def _galerkin_codes(d, m00, sign, err, float_rtol):
    """Status of one order of the N×N system per point (float_rtol=None: structure only)."""
    code = np.full(d.shape, OK, dtype=np.int8)
    code[~(m00 > 0)] = NO_CE_SOLUTION
    code[(code == OK) & ~(sign > 0)] = DET_NONPOSITIVE
    code[(code == OK) & ~(d > 0)] = D_NONPOSITIVE
    if float_rtol is not None:
        code[(code == OK) & ~(err <= float_rtol)] = FLOAT_LOSS
    return code


def dstar(order, theta, c1, c2, zeta, status, pts, rtol, float_rtol, hcs=None):
    """D*[N] from the N×N system, or the converged order ("sonine"); flat arrays.

    hcs: {"a": gas a_k, "b": impurity b_k} (n, HCS_MAX + 1) of an improved reference state
    (their a_{k≥3} collision and b_{k≥3} right-hand-side terms); None for the first Sonine one.

    Both walk N = 1, 2, … (one new row and column per order), so every lower order is
    checked too: D[N] counts only if every D[k], k ≤ N, is a physical solution (heavy
    impurities at strong dissipation have det ≤ 0 up to some order and then 'recover' with
    values that jump by tens of per cent — not an approximation of D).  The corrections
    |D[k] − D[k−1]| are known as well.  At strong dissipation the sequence is asymptotic,
    not convergent (its corrections shrink, then grow again — checked against mpmath in
    tests/test_galerkin.py): SERIES_DIVERGING where, above rounding, the last correction
    exceeds DIVERGENCE_FACTOR × the smallest earlier one, or the corrections of both
    parities grow (|Δ_N| > |Δ_{N−2}| and |Δ_{N−1}| > |Δ_{N−3}|: a growing even/odd oscillation).
    """
    status = status.copy()
    n = theta.size
    a, scale = pts.a, pts.scale
    good = np.nonzero(status == OK)[0]
    th = np.where(status == OK, theta, 1.0)
    used = np.zeros(n, dtype=np.int16)
    rounding = np.full(n, np.nan)
    correction = np.full(n, np.nan)
    d = np.full(n, np.nan)
    converge = order == "sonine"
    if converge:
        # A convergence test at rtol needs rounding well below rtol, not below float_rtol.
        float_rtol = max(float_rtol, rtol / 10)
    if hcs is not None:      # NaN rows (points without a reference state) are not OK anyway
        hcs = {k: np.nan_to_num(hcs[k]) for k in ("a", "b")}
    inc = Incremental(th, a, c1, c2, zeta, scale, hcs, dim=pts.dim)
    if not converge and good.size:
        inc.fill(order, good)                # a fixed order needs every entry: one evaluation
    prev = np.full(n, np.nan)
    prev_err = np.full(n, np.nan)
    smallest = np.full(n, np.inf)          # smallest significant relative correction so far
    hist = np.full((n, 3), np.nan)         # the last three corrections Δ_{N−1}, Δ_{N−2}, Δ_{N−3}
    lower = np.full(n, OK, dtype=np.int8)  # first structural failure at an order below N
    active = good
    last = N_MAX if converge else order
    for N in range(1, last + 1):
        if not active.size:
            break
        dN, m00, sign, err = inc.order(N, active)
        if N > 1:
            step = np.abs(dN - prev[active]) / np.abs(dN)
            significant = step > 2 * (err + prev_err[active]) + 64 * _EPS
        else:
            step = np.full(active.size, np.inf)
            significant = np.zeros(active.size, dtype=bool)
        h = hist[active]
        with np.errstate(invalid="ignore"):
            oscillating = (step > h[:, 1]) & (h[:, 0] > h[:, 2])
        diverging = significant & ((step > DIVERGENCE_FACTOR * smallest[active]) | oscillating)
        if converge or N == last:
            code = _galerkin_codes(dN, m00, sign, err, float_rtol)
            code[(code == OK) & (lower[active] != OK)] = lower[active][(code == OK) & (lower[active] != OK)]
            code[(code == OK) & diverging] = SERIES_DIVERGING
            status[active] = code
        else:
            code = _galerkin_codes(dN, m00, sign, err, None)
            first = (lower[active] == OK) & (code != OK)
            lower[active[first]] = code[first]
            code = np.full(active.size, OK, dtype=np.int8)
        alive = code == OK
        conv = np.zeros(active.size, dtype=bool)
        if converge and N > 1:
            conv = alive & (step <= rtol)
            done = active[conv]
            d[done], rounding[done], used[done] = prev[done], prev_err[done], N - 1
            correction[done] = step[conv]
        if converge or N == last:
            used[active[~alive]] = N
        if N == last and not converge:
            d[active], rounding[active], used[active] = dN, err, N
            correction[active] = step if N > 1 else np.nan
        if N > 1:
            smallest[active] = np.minimum(smallest[active], np.where(significant, step, np.inf))
            hist[active] = np.column_stack([np.where(significant, step, np.nan), h[:, 0], h[:, 1]])
        prev[active], prev_err[active] = dN, err
        active = active[alive & ~conv]
    if converge:
        status[active] = SERIES_NOT_CONVERGED
        used[active] = N_MAX
    d = np.where(status == OK, d, np.nan)
    return d, status, used, rounding, correction



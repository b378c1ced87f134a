"""The HCS beyond the first Sonine approximation: gas a_2 … a_K, impurity b_2 … b_M, γ.

Φ2 ∝ e^{-c²}[1 + Σ_{k≥2} a_k S_k(c²)], Φ1 ∝ e^{-θc²}[1 + Σ_{k≥2} b_k S_k(θc²)], S_k = L_k^{(1/2)},
c the velocity over v0 = √(2T/m2); the paper's cumulants are c2 = 2 a2 (2.14) and c1 = 2 b2
(2.18).  The moment equations and their exact tables are derived in derive/hcs_sonine.py
(emitted into generated/_hcs_tables.py):

* gas (p = 2 … K):  p ζ*(a) ⟨x^p⟩(a) + Σ_ij a_i a_j G_p[i, j] = 0,  ζ* = −(2/3) Σ_ij a_i a_j G_1[i, j]:
  cubic in the a's, nothing linearized; Newton from the elastic point a = 0 (its first step
  is the linearized solution; the branch is checked against a continuation in α in the
  tests), tabulated once in α22 and interpolated per point (`gas_table`);
* impurity (p = 2 … M): p T ⟨x^p⟩(b) + Σ_ij b_i a_j T_p[i, j](θ) = 0, T = ζ*/(χ12 (σ12/σ2)²):
  linear in the b's at fixed θ; the cooling condition ζ1(θ) = −(2/3) Σ b_i a_j T_1[i, j] = T
  (c11) fixes θ = μ/γ, by Newton from the Gaussian root (derivative from the adjoint).

Order M here means K = M (gas and impurity to the same order; self-diffusion then gives
b_k = a_k exactly).  Everything is vectorized over points in cache-sized blocks; θ stops at a
predicted relative error of THETA_TOL = 1e-13.
"""
from types import SimpleNamespace

import numpy as np

from generated import _hcs_tables as _H
from generated import _hcs_tables_2d as _H2

from ..numerics import chebyshev
from ..numerics.linalg import lu, lu_solve, lu_solve_transposed
from ..numerics.powers import ipow, powers
from ..numerics.tables import Table
from ..status import (DIVERGENCE_FACTOR, HCS_NO_SOLUTION, HCS_NOT_A_DISTRIBUTION, HCS_NOT_CONVERGED,
                      HCS_SERIES_DIVERGING, HCS_SERIES_NOT_CONVERGED, OK)

HCS_MAX = _H.HCS_MAX
_EPS = np.finfo(float).eps
THETA_TOL = 1e-13     # predicted relative error of θ at which the order-M Newton stops
_BLOCK = 8192         # points per block: fewer NumPy calls per point; the [p, i, n] work arrays of 1 MB


def _index(order):
    """Sonine indices {0, 2, …, order} (S_1 is absent: the temperature is defined)."""
    return [0] + list(range(2, order + 1))


def _tables(H, dim):
    """The emitted HCS tables of one dimension (generated/_hcs_tables.py for spheres,
    _hcs_tables_2d.py for disks: one layout, their own prefactors and Sonine polynomials) in
    the arrays this module evaluates: gas G_p[i, j] = prefactor Σ_l g_l a^l as [p−1, i', j', l]
    (i' = position in _index), impurity T_p[i, j] as [row (p, i), j', l, k] with the row's τ^A
    (1−τ)^B, the moments ⟨x^p S_k⟩ [p, k], S_k on the thermal grid, and ZF = 2/d of
    ζ = −(2/d) Σ_ij a_i a_j G_1[i, j] (the temperature's moment of the energy loss)."""
    if H.HCS_MAX != HCS_MAX:
        raise RuntimeError(f"generated: the HCS tables of dim={dim} have HCS_MAX {H.HCS_MAX}, not {HCS_MAX}")
    idx = _index(HCS_MAX)
    gt = Table.load(H, "GAS")
    gdeg = gt.coef.shape[1]
    gas = np.zeros((HCS_MAX, HCS_MAX, HCS_MAX, gdeg))
    for (p, i, j), c in zip(gt.keys, gt.coef):
        gas[p - 1, idx.index(i), idx.index(j)] = c
    it = Table.load(H, "IMPURITY")                  # keys (p, i, j), terms (l, coefficients over τ^k)
    ldeg, ideg = it.coef.shape[1:]
    imp = np.zeros((len(_ROWS), HCS_MAX, ldeg, ideg))
    imp_a = np.zeros(len(_ROWS), dtype=int)
    imp_b = np.zeros(len(_ROWS), dtype=int)
    for (p, i, j), A, B, c in zip(it.keys, it.A, it.B, it.coef):
        r = _ROWS.index((p, i))
        imp_a[r], imp_b[r] = A, B                   # the same for every j of the row
        imp[r, idx.index(j)] = c
    sgrid = np.array([np.polyval(np.asarray(H.SPEED_SONINE[k][::-1]), _XGRID) for k in range(HCS_MAX + 1)])
    return SimpleNamespace(dim=dim, GT=gt, GDEG=gdeg, GAS=gas, MOM=np.array(H.MOMENT), IT=it, IMP=imp,
                           IMP_A=imp_a, IMP_B=imp_b, SGRID_T=np.ascontiguousarray(sgrid.T),
                           ZF=2.0 / dim, contract={}, gas_tables={})


def _moments(order, dim=3):
    """⟨x^p S_k⟩ for p = 0 … order and k in _index(order): [p, k']."""
    return _TABLES[dim].MOM[:order + 1][:, _index(order)]


def gas(alpha22, order, dim=3):
    """Gas HCS to order K = `order`: (coefficients (n, K) with a_0 = 1 in column 0 and a_2 …
    a_K after it, ζ* of the dilute gas (χ22 not applied), status).  The gas depends on α22
    alone: the roots of the moment equations (Newton from the elastic point, `gas_newton`)
    are tabulated once per order on α22 ∈ [0, 1] and interpolated (`gas_table`: checked
    against Newton at points between its nodes to GAS_TABLE_TOL when it is built, else not
    used); without a table every distinct α22 is solved by Newton.  dim: 3 spheres, 2 disks."""
    al = np.ravel(np.asarray(alpha22, dtype=float))
    table = gas_table(order, dim)
    if table is not None and al.size and al.min() >= 0.0 and al.max() <= 1.0:
        coef, zeta = _gas_interpolate(table, al, order)
        status = np.zeros(al.size, dtype=np.int8)
        inverse = slice(None)
    else:
        al, inverse = np.unique(al, return_inverse=True)
        coef, zeta, status = gas_newton(al, order, dim)
    # α22 = 1: the Maxwellian is the exact HCS (no cooling); the tables' rounding would leave
    # coefficients of 1e-17 instead of the exact zeros.
    el = al == 1.0
    coef[:, el], zeta[el], status[el] = 0.0, 0.0, OK
    coef[0, el] = 1.0
    return coef.T[inverse], zeta[inverse], status[inverse]


_GAS_PIECES, _GAS_DEG = 32, 7      # equal pieces of [0, 1] in α22, Chebyshev degree per piece
_GAS_CHECK = (-0.95, -0.6, -0.2, 0.1, 0.45, 0.77, 0.99)     # off-node check points (local t)
GAS_TABLE_TOL = 1e-12              # |interpolant − Newton root| at the check points (a_k and ζ*)


def gas_table(order, dim=3):
    """The piecewise Chebyshev table (numerics.chebyshev) of the gas HCS on α22 ∈ [0, 1], components
    a_2 … a_K, ζ*/(1 − α22²) (ζ* vanishes at the elastic
    point: the ratio keeps its relative accuracy there); None where a node has no solution or the
    check fails (then `gas` solves every point by Newton).

    a_k(α22) and ζ*(α22) are algebraic and smooth on [0, 1] (the root continues from the
    elastic point without a branch point: test_gas_against_mpmath_continuation), so on 32
    pieces of degree 7 the interpolant reproduces the Newton roots at the check points to their
    own convergence level (64 eps absolute steps; measured differences ≤ 8e-14 for K ≤ 5, as
    on 16 pieces of degree 9; 32 of degree 6 is 10× worse).  Cost: 256 + 224 Newton solves
    once per order (≈ 10 ms); per point, a gather and eight Clenshaw steps instead of two
    Newton residuals (about 3 µs per point before)."""
    cache = _TABLES[dim].gas_tables
    if order not in cache:
        d, P = _GAS_DEG, _GAS_PIECES

        def solve(t):
            x = chebyshev.local_to_global(t, P)
            coef, zeta, status = gas_newton(x, order, dim)
            return np.vstack([coef[1:], zeta[None] / (1.0 - x * x)]), status, x   # [q, piece·node]

        vals, status, _ = solve(chebyshev.nodes(d))
        table = None
        if np.all(status == OK):
            table = chebyshev.fit(vals, P, d)
            ref, cstatus, xc = solve(_GAS_CHECK)
            # ζ* absolute, like the a_k: near α22 = 1 the Newton ζ* (a sum that cancels to
            # O(1 − α22²)) carries relative rounding of ~eps/(1 − α22²), the ratio does not.
            err = np.abs(table(xc) - ref)
            err[-1] *= 1.0 - xc * xc
            if not (np.all(cstatus == OK) and err.max() <= GAS_TABLE_TOL):
                table = None
        cache[order] = table
    return cache[order]


def _gas_interpolate(table, al, order):
    """(coefficients (K, n) with a_0 = 1, ζ* (n,)) from `gas_table`."""
    v = table(al)
    coef = np.empty((order, al.size))
    coef[0] = 1.0
    coef[1:] = v[:-1]
    return coef, v[-1] * ((1.0 - al) * (1.0 + al))


def gas_newton(al, K, dim=3):
    """Newton on the moment equations p = 2 … K from the elastic point a = 0 (the physical
    branch); (coefficients (K, n), ζ*, status)."""
    n = al.size
    coef = np.full((K, n), np.nan)
    zeta = np.full(n, np.nan)
    status = np.full(n, HCS_NOT_CONVERGED, dtype=np.int8)
    H = _TABLES[dim]
    mom = _moments(K, dim)[1:]                                   # [p−1, k'], p = 1 … K
    pw = np.arange(2, K + 1, dtype=float)[:, None]          # the p of the rows p = 2 … K
    G = np.ascontiguousarray(H.GAS[:K, :K, :K]).reshape(-1, H.GDEG)
    for s in range(0, n, _BLOCK):
        sl = slice(s, min(n, s + _BLOCK))
        a = (1.0 + al[sl]) / 2.0
        T = (H.GT.prefactor * G @ (a[None, :] ** np.arange(H.GDEG)[:, None])).reshape(K, K, K, a.size)
        S = T + np.swapaxes(T, 1, 2)
        c = np.zeros((K, a.size))
        c[0] = 1.0

        def residual(c):
            # einsum: no [p, i, j, n] temporary (ten times faster than sum over a product)
            Tc = np.einsum("pijn,jn->pin", T, c)            # Σ_j T_pij c_j
            Q = np.einsum("pin,in->pn", Tc, c)
            dQ = np.einsum("pijn,jn->pin", S, c)            # ∂Q_p/∂c_i
            z = -H.ZF * Q[0]
            dz = -H.ZF * dQ[0]
            m = mom @ c                                      # ⟨x^p⟩, p = 1 … K
            R = pw * z * m[1:] + Q[1:]
            J = pw[:, :, None] * (dz[None, :, :] * m[1:, None, :] + z * mom[1:, :, None]) + dQ[1:]
            return R, np.ascontiguousarray(J[:, 1:]), z

        ok = np.zeros(a.size, dtype=bool)
        with np.errstate(all="ignore"):
            # From the elastic point, the first step is the linearized solution (van
            # Noije–Ernst for K = 2).
            for it in range(30):
                R, J, z = residual(c)
                step = lu_solve(lu(J), R)
                c[1:] -= step
                # The a_k are corrections to 1: an absolute step of a few eps is rounding.
                size = np.max(np.abs(step), axis=0)
                ok = size <= 64 * _EPS
                if np.all(ok | ~np.isfinite(size)):
                    break
            R, J, z = residual(c)
        fine = ok & np.all(np.isfinite(c), axis=0) & (z > 0)
        coef[:, sl] = np.where(fine, c, np.nan)
        zeta[sl] = np.where(fine, z, np.nan)
        status[sl] = np.where(fine, OK, HCS_NOT_CONVERGED)
    return coef, zeta, status


# --- the impurity tables: T_p[i, j] = 4√π τ^{A+1/2} (1−τ)^B Σ_{l,k} c τ^k a^l ------------------
_ROWS = [(p, i) for p in range(1, HCS_MAX + 1) for i in _index(HCS_MAX)]


def _rows(order):
    return [r for r, (p, i) in enumerate(_ROWS) if p <= order and i <= order]


def _contraction(order, dim=3):
    """The order's tables as one matrix (cached): (mat, blocks, l's, r, c, A0, B0).

    mat[(k, p ≥ first_k, i), (j', l)]: the τ^k coefficient of row (p, i) per gas coefficient
    a_j and power a^l, only where it can be nonzero (row p has τ degree 2p + 3, and only the
    powers l in `ls` occur: 40 % of the dense [k, row] × [j', l] matrix at order 4); blocks[k]
    = (first row index, offset in mat) of power k; row (p, i) carries τ^{A0 + 1/2}
    (1−τ)^{B0 + r_p + c_i}."""
    H = _TABLES[dim]
    if order not in H.contract:
        rows = _rows(order)
        C = H.IMP[rows][:, :order]                            # [row, j', l, k]
        deg = 1 + max(np.nonzero(np.any(C != 0, axis=(0, 1, 2)))[0])   # this order's τ degree
        ls = np.nonzero(np.any(C != 0, axis=(0, 1, 3)))[0]
        C = C[:, :, ls, :deg]
        A, B = H.IMP_A[rows], H.IMP_B[rows]
        Cp = C.reshape(order, order, order, ls.size, deg)   # [p, i, j', l, k]
        dp = [max(np.nonzero(np.any(Cp[p] != 0, axis=(0, 1, 2)))[0], default=0) for p in range(order)]
        first = [min([p for p in range(order) if dp[p] >= k], default=order) for k in range(deg)]
        parts, blocks, off = [], [], 0
        for k in range(deg):
            part = C[first[k] * order:, :, :, k].reshape(-1, order * ls.size)
            blocks.append((first[k] * order, off))
            parts.append(part)
            off += part.shape[0]
        mat = np.ascontiguousarray(np.vstack(parts))
        # The prefactor powers of the emitted tables: τ^{A0} for every row, and (1−τ)^{B0 + r_p +
        # c_i}, separable in p and i, so that `_evaluate` forms them as one outer product.
        dB = (B - B.min()).reshape(order, order)
        r, c = dB[:, 0] - dB[:, 0].min(), dB[0] - dB[0].min()
        if np.any(A != A[0]) or np.any(dB != r[:, None] + c[None, :]):
            raise RuntimeError("generated/_hcs_tables.py: the impurity rows' τ^A (1−τ)^B prefactors "
                               "are no longer of the form τ^A0 (1−τ)^(B0 + r_p + c_i); see _evaluate")
        H.contract[order] = (mat, blocks, ls, r, c, int(A[0]), int(B.min()))
    return H.contract[order]


def _impurity_polys(a, gas_coef, order, dim=3):
    """Per point, the τ-polynomial coefficients of W_p[i] = Σ_j a_j T_p[i, j] (τ prefactors
    apart) for p = 1 … M, i ∈ _index(M), in the layout of `_contraction` (rows, n)."""
    mat, _, ls, *_ = _contraction(order, dim)
    ap = powers(a, ls[-1])[ls]
    u = (np.ascontiguousarray(gas_coef.T)[:, None, :] * ap[None]).reshape(-1, a.size)
    return mat @ u


def _evaluate(P, order, tau, om, dim=3):
    """W and dW/dθ at τ, [p, i, n] (om = 1 − τ passed separately: it cancels for heavy
    impurities).  Horner in τ; the prefactors τ^{A0+1/2} (1−τ)^{B0 + r_p + c_i} as one outer
    product of two small power tables."""
    _, blocks, _, r, c, A0, B0 = _contraction(order, dim)
    n = tau.size
    R = order * order
    # In place: a fresh [row, n] temporary per operation would cost more than its arithmetic.
    # Rows before blocks[k][0] are zero until step k (their degree is lower): skipped.
    val = np.zeros((R, n))
    der = np.zeros((R, n))
    s, off = blocks[-1]
    val[s:] = P[off:off + R - s]
    for s, off in blocks[-2::-1]:
        der[s:] *= tau
        der[s:] += val[s:]
        val[s:] *= tau
        val[s:] += P[off:off + R - s]
    # τ^{A+1/2} (1−τ)^B = √τ τ^{A0} (1−τ)^{B0} × (1−τ)^{r_p} (1−τ)^{c_i}.
    inv_t, inv_o = 1.0 / tau, 1.0 / om
    op = powers(om, max(r.max(), c.max()))
    rows = op[r]
    rows *= _TABLES[dim].IT.base(tau) * ipow(tau, inv_t, A0) * ipow(om, inv_o, B0)
    pref = (rows[:, None, :] * op[c][None, :, :]).reshape(R, n)
    # d/dθ = (1−τ)² d/dτ of τ^{A+1/2} (1−τ)^B P(τ):  val [(A + ½)/τ − B/(1−τ)] + der, with
    # the bracket g_p + h_i: g_p = (A0 + ½)/τ − (B0 + r_p)/(1−τ), h_i = −c_i/(1−τ).
    g = (A0 + 0.5) * inv_t - (B0 + r)[:, None] * inv_o
    h = -c[:, None] * inv_o
    dval = (g[:, None, :] + h[None, :, :]).reshape(R, n)
    dval *= val
    dval += der
    val *= pref
    pref *= om * om
    pref *= dval
    return val.reshape(order, order, n), pref.reshape(order, order, n)


def _cooling(W, dW, target, mom, pw, zf=2.0 / 3.0):
    """b(θ) from the p = 2 … M rows, ζ1 − target and its θ-derivative (adjoint); [.., n].
    Also the LU factors and r' − A' b, from which `_db` gives db/dθ (needed only where the
    iteration stops).  zf = 2/d (`_tables`)."""
    Amat = pw[:, None, None] * target * mom[2:, 1:, None] + W[1:, 1:]
    rhs = -(pw[:, None] * target * mom[2:, 0, None] + W[1:, 0])
    LU = lu(Amat)
    b = lu_solve(LU, rhs)
    w1 = W[0, 1:]
    y = lu_solve_transposed(LU, w1.copy())
    # dζ1/dθ = −(2/d)[W'_10 + W'_1·b + w1·b'],  A b' = r' − A' b,  w1·b' = y·(r' − A' b).
    dr = -dW[1:, 0] - np.einsum("pin,in->pn", dW[1:, 1:], b)
    zeta1 = -zf * (W[0, 0] + np.einsum("in,in->n", w1, b))
    dzeta1 = -zf * (dW[0, 0] + np.einsum("in,in->n", dW[0, 1:], b) + np.einsum("in,in->n", y, dr))
    return b, zeta1 - target, dzeta1, LU, dr


def _db(LU, dr, sel):
    """db/dθ = A⁻¹(r' − A' b) on the columns sel: moves b with the last Newton step."""
    return lu_solve(LU[..., sel], dr[:, sel])


def impurity(theta0, mu, alpha, gas_coef, target, order, maxiter=16, dim=3):
    """θ = μ/γ and b_2 … b_M from the cooling condition, Newton from theta0 (the root of
    the Gaussian cooling condition, or the previous order's θ in "auto").  Returns (theta, coefficients (n, M) with
    b_0 = 1 in column 0, status).  A first pass of 4 steps per block converges nearly every
    point (quadratic convergence from the Gaussian root, about 1 % off: THETA_TOL is
    reached at the third evaluation, so the first two run without the convergence
    bookkeeping), a second of 4 most of the rest (of 2e5 random points of bench_hcs, every
    point that converges at all does so within 12 steps; the 1 % that do not at order 4,
    strong dissipation and ω ≈ 1/2, have no root of the truncated cooling condition for γ in
    [0.02, 50], only a pole (scanned): maxiter = 16 rather than 40 saves a tenth of the work);
    what is left runs to maxiter together, so that a few slow points do not keep every block
    iterating (each step of a block costs about a hundred NumPy calls whatever its size)."""
    n, M = theta0.size, order
    theta = np.full(n, np.nan)
    coef = np.full((n, M), np.nan)
    status = np.full(n, HCS_NOT_CONVERGED, dtype=np.int8)
    th = theta0.astype(float).copy()
    last = np.full(n, np.nan)                # previous relative step (NaN: none yet)
    todo = np.arange(n)
    for steps, blind in ((4, 2), (4, 0), (maxiter - 8, 0)):
        left = []
        for s in range(0, todo.size, _BLOCK):
            idx = todo[s:s + _BLOCK]
            left.append(_newton_block(idx, th, last, theta, coef, status, mu, alpha, gas_coef,
                                      target, M, steps, blind, dim))
        todo = np.concatenate(left) if left else todo[:0]
        if not todo.size:
            break
    return theta, coef, status


def _newton_block(idx, th, last, theta, coef, status, mu, alpha, gas_coef, target, M, steps, blind=0, dim=3):
    """`steps` Newton steps on the points idx (state arrays updated in place), the first
    `blind` of them without convergence tests (a point at its root stays there: f = 0 keeps
    θ, and rounding-level steps are harmless); returns the indices still unconverged."""
    mom = _moments(M, dim)
    zf = _TABLES[dim].ZF
    pw = np.arange(2, M + 1, dtype=float)
    a = (1.0 + alpha[idx]) / (1.0 + mu[idx])
    P = _impurity_polys(a, gas_coef[idx, :M], M, dim)
    tg = target[idx]
    done = np.zeros(idx.size, dtype=bool)
    live = np.arange(idx.size)               # the columns of P (compacted as points converge)
    with np.errstate(all="ignore"):
        for _ in range(blind):
            t = th[idx]
            W, dW = _evaluate(P, M, t / (1.0 + t), 1.0 / (1.0 + t), dim)
            _, f, df, _, _ = _cooling(W, dW, tg, mom, pw, zf)
            new = np.clip(t - f / df, 0.5 * t, 2.0 * t)
            last[idx] = np.abs(new - t) / t
            th[idx] = np.where(f == 0, t, new)
        for _ in range(steps - blind):
            run = ~done[live]                    # converged columns ride along until compaction:
            if not run.any():                    # gathering P for the active ones costs more
                break
            if run.sum() < live.size // 2:       # compact P: copying it costs about one evaluation
                P, live = P[:, run], live[run]
                run = np.ones(live.size, dtype=bool)
            k = idx[live]
            t = th[k]
            W, dW = _evaluate(P, M, t / (1.0 + t), 1.0 / (1.0 + t), dim)
            b, f, df, LU, dr = _cooling(W, dW, tg[live], mom, pw, zf)
            act, k, t, b, f, df = live[run], k[run], t[run], b[:, run], f[run], df[run]
            new = t - f / df
            # Safeguard: at most a factor 2 per step (θ > 0).
            new = np.clip(new, 0.5 * t, 2.0 * t)
            step = np.abs(new - t) / t
            # Converged: a step at rounding level, or (quadratic convergence) the next one
            # would be ≤ THETA_TOL (far below any order's truncation error, and for most
            # points one evaluation fewer than rounding level), or the steps stopped shrinking
            # at a level the tables' rounding explains (ζ1 is a sum of terms that cancel: its
            # noise is ~1e-14 relative).
            conv = (step <= 8 * _EPS) | ((step <= 1e-6) & (step**3 <= THETA_TOL * last[k]**2)) \
                | ((step <= 1e-11) & (step >= 0.5 * last[k])) | (f == 0)
            last[k] = step
            bad = ~np.isfinite(new)
            th[k] = np.where(f == 0, t, new)
            # The b's at the final θ: b + (db/dθ) Δθ (Δθ ≤ 1e-6 θ here, so the error is O(Δθ²)).
            stop = np.nonzero(conv & ~bad)[0]
            k_stop = k[stop]
            b = b[:, stop] + _db(LU, dr, np.nonzero(run)[0][stop]) * (th[k_stop] - t[stop])
            fin = np.all(np.isfinite(b), axis=0)
            theta[k_stop[fin]] = th[k_stop[fin]]
            status[k_stop[fin]] = OK
            coef[k_stop[fin], 0] = 1.0
            coef[k_stop[fin], 1:] = b[:, fin].T
            status[k[bad]] = HCS_NO_SOLUTION
            done[act[conv | bad]] = True
    return idx[~done]


X_THERMAL = 8.0      # speed weight x^{1/2} e^{-x}: 99.9 % of it lies below x = 8
_XGRID = np.linspace(0.0, X_THERMAL, 81)
_TABLES = {3: _tables(_H, 3), 2: _tables(_H2, 2)}


def thermal_minimum(coef, dim=3):
    """min over x ∈ [0, X_THERMAL] (grid) of Σ_k c_k S_k(x), c_0 = 1: (n,).  Points last and in
    blocks of 1024, so that the (81, block) values stay in cache (2.5× faster than 8192 rows)."""
    out = np.empty(coef.shape[0])
    cT = np.ascontiguousarray(coef.T)
    for s in range(0, coef.shape[0], 1024):
        out[s:s + 1024] = np.min(_TABLES[dim].SGRID_T @ cT[:, s:s + 1024], axis=0)
    return out


def solve(pts, theta0, order, rtol):
    """The HCS at Sonine order `order` (2 … HCS_MAX) or "auto" at the flat `Points` pts.

    The impurity's target cooling rate is ζ*/(χ12 (σ12/σ2)²), ζ* = χ22 ζ*_dilute of the gas;
    theta0: starting θ (the root of the Gaussian cooling condition, `maxwellian.theta_gaussian`); "auto" walks
    M = 2, 3, … and stops where |γ[M] − γ[M−1]| ≤ rtol γ[M], M ≥ 3 (returns γ[M]; γ[2] is not
    compared with the first-Sonine γ[1]: both carry one correction and agree by coincidence); HCS_SERIES_DIVERGING where that change exceeds
    DIVERGENCE_FACTOR × the smallest earlier one (above rounding); HCS_SERIES_NOT_CONVERGED
    at HCS_MAX.  Returns theta, zeta*, a (n, HCS_MAX+1), b (n, HCS_MAX+1), status, order used.
    """
    mu, alpha, alpha22 = pts.mu, pts.alpha, pts.alpha22
    n = mu.size
    a_out = np.zeros((n, HCS_MAX + 1))
    b_out = np.zeros((n, HCS_MAX + 1))
    a_out[:, 0] = b_out[:, 0] = 1.0
    theta = np.full(n, np.nan)
    zeta = np.full(n, np.nan)
    status = np.full(n, HCS_NOT_CONVERGED, dtype=np.int8)
    used = np.zeros(n, dtype=np.int16)
    auto = order == "auto"
    orders = range(2, HCS_MAX + 1) if auto else [order]
    active = np.arange(n)
    th_prev = theta0.copy()
    gamma_prev = np.full(n, np.nan)
    smallest = np.full(n, np.inf)

    def store(k, M, th, z, ga, gb, code):
        theta[k], zeta[k], status[k], used[k] = th, z, code, M
        a_out[k, :] = 0.0
        b_out[k, :] = 0.0
        a_out[k, 0] = b_out[k, 0] = 1.0
        a_out[k, 2:M + 1] = ga[:, 1:]
        b_out[k, 2:M + 1] = gb[:, 1:]

    for M in orders:
        if not active.size:
            break
        k = active
        ga, zd, sg = gas(alpha22[k], M, pts.dim)
        z = pts.chi22[k] * zd
        target = z / pts.scale[k]
        th, gb, si = impurity(th_prev[k], mu[k], alpha[k], np.nan_to_num(ga), target, M, dim=pts.dim)
        code = np.where(sg != OK, sg, si)
        if not auto:
            store(k, M, th, z, ga, gb, code)
            break
        gamma = mu[k] / th
        change = np.abs(gamma - gamma_prev[k]) / gamma if M > 2 else np.full(k.size, np.inf)
        significant = (change > 1e3 * _EPS) & (M > 2)
        fail = code != OK
        diverging = ~fail & significant & (change > DIVERGENCE_FACTOR * smallest[k])
        conv = ~fail & ~diverging & (change <= rtol)
        last = M == HCS_MAX
        stop = fail | diverging | conv | last
        final = np.where(fail, code, np.where(diverging, HCS_SERIES_DIVERGING,
                                               np.where(conv, OK, HCS_SERIES_NOT_CONVERGED)))
        s = np.nonzero(stop)[0]
        store(k[s], M, th[s], z[s], ga[s], gb[s], final[s])
        smallest[k] = np.minimum(smallest[k], np.where(significant, change, np.inf))
        go = ~stop
        th_prev[k[go]] = th[go]
        gamma_prev[k[go]] = gamma[go]
        active = k[go]
    # A truncated Sonine form negative where the Maxwellian has its weight is no distribution:
    # the impurity far beyond the Santos–Dufty point (its HCS is not near a Maxwellian at rest).
    ok = np.nonzero(status == OK)[0]
    if ok.size:
        neg = (thermal_minimum(b_out[ok], pts.dim) < 0) | (thermal_minimum(a_out[ok], pts.dim) < 0)
        status[ok[neg]] = HCS_NOT_A_DISTRIBUTION
    # Elastic collisions (α12 = α22 = 1): Maxwellians at equal temperatures are exact, θ = μ.
    el = (alpha == 1.0) & (alpha22 == 1.0)
    theta[el], status[el], a_out[el, 1:], b_out[el, 1:] = mu[el], OK, 0.0, 0.0
    bad = status != OK
    theta[bad] = np.nan
    a_out[bad, 2:] = np.nan
    b_out[bad, 2:] = np.nan
    return theta, zeta, a_out, b_out, status, used

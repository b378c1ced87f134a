"""The HCS beyond the first Sonine approximation: gas a_2 … a_K, impurity b_2 … b_M, γ (issue 11).

Φ2 ∝ e^{-c²}[1 + Σ_{k≥2} a_k S_k(c²)], Φ1 ∝ e^{-θc²}[1 + Σ_{k≥2} b_k S_k(θc²)], S_k = L_k^{(1/2)},
c the velocity over v0 = √(2T/m2); the paper's cumulants are c2 = 2 a2 (2.14) and c1 = 2 b2
(2.18).  The moment equations and their exact tables are derived in derive/hcs_sonine.py
(emitted into generated/_hcs_tables.py):

* gas (p = 2 … K):  p ζ*(a) ⟨x^p⟩(a) + Σ_ij a_i a_j G_p[i, j] = 0,  ζ* = −(2/3) Σ_ij a_i a_j G_1[i, j]:
  cubic in the a's, nothing linearized; Newton from the linearized solution (the branch
  that continues from the elastic point a = 0, checked against a continuation in α in the
  tests), in practice from an interpolated table of those roots in α22 (`_gas_table`);
* impurity (p = 2 … M): p T ⟨x^p⟩(b) + Σ_ij b_i a_j T_p[i, j](θ) = 0, T = ζ*/(χ12 (σ12/σ2)²):
  linear in the b's at fixed θ; the cooling condition ζ1(θ) = −(2/3) Σ b_i a_j T_1[i, j] = T
  (c11) fixes θ = μ/γ, by Newton from the first-Sonine root (derivative from the adjoint).

Order M here means K = M (gas and impurity to the same order; self-diffusion then gives
b_k = a_k exactly).  Everything is vectorized over points in cache-sized blocks.
"""
import numpy as np

from generated import _hcs_tables as _H

from .status import HCS_NO_SOLUTION, HCS_NOT_A_DISTRIBUTION, HCS_NOT_CONVERGED, OK

HCS_MAX = _H.HCS_MAX
_EPS = np.finfo(float).eps
_G_PREF = 4.0 * np.sqrt(2.0 * np.pi)
_I_PREF = 4.0 * np.sqrt(np.pi)
_BLOCK = 8192         # points per block: fewer NumPy calls per point; the [p, i, n] work arrays of 1 MB


def _index(order):
    """Sonine indices {0, 2, …, order} (S_1 is absent: the temperature is defined)."""
    return [0] + list(range(2, order + 1))


# --- the gas tables: G_p[i, j] = 4√(2π) Σ_l g_l a^l ------------------------------------------
_GDEG = max(len(v) for v in _H.GAS.values())
_GAS = np.zeros((HCS_MAX, HCS_MAX, HCS_MAX, _GDEG))        # [p−1, i', j', l], i' = position in _index
for (_p, _i, _j), _c in _H.GAS.items():
    _pi, _pj = _index(HCS_MAX).index(_i), _index(HCS_MAX).index(_j)
    _GAS[_p - 1, _pi, _pj, :len(_c)] = _c
_MOM = np.array(_H.MOMENT)                                  # ⟨x^p S_k⟩, [p, k]


def _moments(order):
    """⟨x^p S_k⟩ for p = 0 … order and k in _index(order): [p, k']."""
    return _MOM[:order + 1][:, _index(order)]


def _lu(A):
    """In-place LU factors (no pivoting) of a stack of small matrices, points last: A[i, j, n].

    The HCS matrices are dominated by their diagonals (the collision "eigenvalue" of S_k plus
    k ζ* ⟨x^k S_k⟩, upper triangle of the moments zero), which is what makes elimination
    without pivoting safe here; a zero or non-finite pivot gives NaN, turned into a status.
    numpy.linalg.solve on 3×3 stacks costs more per point than the whole of the rest."""
    m = A.shape[0]
    for k in range(m):
        for i in range(k + 1, m):
            A[i, k] /= A[k, k]
            A[i, k + 1:] -= A[i, k] * A[k, k + 1:]
    return A


def _lu_solve(LU, r):
    """Solve with `_lu` factors; r[i, n] (overwritten)."""
    m = LU.shape[0]
    for i in range(1, m):
        r[i] -= np.einsum("jn,jn->n", LU[i, :i], r[:i])
    for i in range(m - 1, -1, -1):
        r[i] = (r[i] - np.einsum("jn,jn->n", LU[i, i + 1:], r[i + 1:])) / LU[i, i]
    return r


def _lu_solve_transposed(LU, r):
    """Solve Aᵀ y = r with the `_lu` factors of A (A = L U: Uᵀ z = r, then Lᵀ y = z)."""
    m = LU.shape[0]
    for i in range(m):
        r[i] = (r[i] - np.einsum("jn,jn->n", LU[:i, i], r[:i])) / LU[i, i]
    for i in range(m - 2, -1, -1):
        r[i] -= np.einsum("jn,jn->n", LU[i + 1:, i], r[i + 1:])
    return r


def gas(alpha22, order):
    """Gas HCS to order K = `order`: (coefficients (n, K) with a_0 = 1 in column 0 and a_2 …
    a_K after it, ζ* of the dilute gas (χ22 not applied), status).  Solved once per distinct
    α22 (the gas does not know the impurity).  Newton from the interpolated solution of
    `_gas_table` (one step and a check instead of about five from the elastic point: the same
    root, the table holds the roots of the elastic-start iteration to ~1e-14); a point that does not converge from there
    is solved again from the elastic point."""
    al_all = np.ravel(np.asarray(alpha22, dtype=float))
    al, inverse = np.unique(al_all, return_inverse=True)
    coef, zeta, status = _gas_newton(al, order, _gas_start(al, order))
    retry = np.nonzero(status != OK)[0]
    if retry.size:
        coef[:, retry], zeta[retry], status[retry] = _gas_newton(al[retry], order, None)
    # α22 = 1: the Maxwellian is the exact HCS (no cooling); the tables' rounding would leave
    # coefficients of 1e-17 instead of the exact zeros.
    el = al == 1.0
    coef[:, el], zeta[el], status[el] = 0.0, 0.0, OK
    coef[0, el] = 1.0
    return coef.T[inverse], zeta[inverse], status[inverse]


_GAS_NODES = 64       # Chebyshev nodes of `_gas_table` on α22 ∈ [0, 1]
_GAS_TABLES = {}


def _gas_table(order):
    """(nodes, barycentric weights, a_2 … a_K at the nodes) of the gas HCS on α22 ∈ [0, 1],
    Chebyshev points of the second kind, solved from the elastic point; None where a node
    has no solution (then every point starts from the elastic point)."""
    if order not in _GAS_TABLES:
        j = np.arange(_GAS_NODES + 1)
        x = 0.5 - 0.5 * np.cos(np.pi * j / _GAS_NODES)
        w = (-1.0) ** j
        w[0] *= 0.5
        w[-1] *= 0.5
        coef, _, status = _gas_newton(x, order, None)
        coef[1:, -1], status[-1] = 0.0, OK          # α22 = 1: the Maxwellian (no cooling, z = 0)
        _GAS_TABLES[order] = (x, w, coef[1:]) if np.all(status == OK) else None
    return _GAS_TABLES[order]


def _gas_start(al, order):
    """Starting a_2 … a_K (K−1, n) by barycentric interpolation in `_gas_table`, or None."""
    table = _gas_table(order)
    if table is None or al.size == 0 or al[0] < 0.0 or al[-1] > 1.0:
        return None
    x, w, c = table
    start = np.empty((order - 1, al.size))
    for s in range(0, al.size, _BLOCK):
        sl = slice(s, s + _BLOCK)
        with np.errstate(divide="ignore", invalid="ignore"):
            r = w / (al[sl, None] - x)
            r /= r.sum(1, keepdims=True)
        on = ~np.isfinite(r).all(1)                   # on a node: that node's value
        r[on] = al[sl][on, None] == x
        start[:, sl] = c @ r.T
    return start


def _gas_newton(al, K, start):
    """Newton on the moment equations p = 2 … K, from `start` (a_2 … a_K) or from the elastic
    point; (coefficients (K, n), ζ*, status)."""
    n = al.size
    coef = np.full((K, n), np.nan)
    zeta = np.full(n, np.nan)
    status = np.full(n, HCS_NOT_CONVERGED, dtype=np.int8)
    mom = _moments(K)[1:]                                   # [p−1, k'], p = 1 … K
    pw = np.arange(2, K + 1, dtype=float)[:, None]          # the p of the rows p = 2 … K
    G = np.ascontiguousarray(_GAS[:K, :K, :K]).reshape(-1, _GDEG)
    for s in range(0, n, _BLOCK):
        sl = slice(s, min(n, s + _BLOCK))
        a = (1.0 + al[sl]) / 2.0
        T = (_G_PREF * G @ (a[None, :] ** np.arange(_GDEG)[:, None])).reshape(K, K, K, a.size)
        S = T + np.swapaxes(T, 1, 2)
        c = np.zeros((K, a.size))
        c[0] = 1.0
        if start is not None:
            c[1:] = start[:, sl]

        def residual(c):
            # einsum: no [p, i, j, n] temporary (ten times faster than sum over a product)
            Tc = np.einsum("pijn,jn->pin", T, c)            # Σ_j T_pij c_j
            Q = np.einsum("pin,in->pn", Tc, c)
            dQ = np.einsum("pijn,jn->pin", S, c)            # ∂Q_p/∂c_i
            z = -2.0 / 3.0 * Q[0]
            dz = -2.0 / 3.0 * dQ[0]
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
                step = _lu_solve(_lu(J), R)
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
_IDEG = max(len(c) for v in _H.IMPURITY.values() for _, _, c in v[2])
_LDEG = 1 + max(l for v in _H.IMPURITY.values() for _, l, _ in v[2])
_IMP = np.zeros((len(_ROWS), HCS_MAX, _LDEG, _IDEG))        # [row, j', l, k]
_IMP_A = np.zeros(len(_ROWS), dtype=int)
_IMP_B = np.zeros(len(_ROWS), dtype=int)
for _r, (_p, _i) in enumerate(_ROWS):
    _A, _B, _entries = _H.IMPURITY[(_p, _i)]
    _IMP_A[_r], _IMP_B[_r] = _A, _B
    for _j, _l, _c in _entries:
        _IMP[_r, _index(HCS_MAX).index(_j), _l, :len(_c)] = _c


def _rows(order):
    return [r for r, (p, i) in enumerate(_ROWS) if p <= order and i <= order]


_CONTRACT = {}


def _contraction(order):
    """(k, (row, j', l)) matrix of the order's tables and the rows' τ, 1−τ powers (cached)."""
    if order not in _CONTRACT:
        rows = _rows(order)
        C = _IMP[rows][:, :order]                            # [row, j', l, k]
        deg = 1 + max(np.nonzero(np.any(C != 0, axis=(0, 1, 2)))[0])   # this order's τ degree
        C = C[..., :deg]
        mat = np.ascontiguousarray(C.transpose(3, 0, 1, 2).reshape(deg * len(rows), -1))
        A, B = _IMP_A[rows], _IMP_B[rows]
        # τ degree of each row p (2p + 3 here), and per power k the first row p of degree ≥ k:
        # the rows above it are still zero at that Horner step (a quarter of the work).
        dp = [max(np.nonzero(np.any(C.reshape(order, order, -1, deg)[p] != 0, axis=(0, 1)))[0],
                  default=0) for p in range(order)]
        first = [min([p for p in range(order) if dp[p] >= k], default=order) for k in range(deg)]
        _CONTRACT[order] = (mat, A - A.min(), B - B.min(), A.min(), B.min(), first)
    return _CONTRACT[order]


def _impurity_polys(a, gas_coef, order):
    """Per point, the τ-polynomial coefficients of W_p[i] = Σ_j a_j T_p[i, j] (τ prefactors
    apart) for p = 1 … M, i ∈ _index(M): [k, p, i, n]."""
    mat, *_ = _contraction(order)
    u = (gas_coef.T[:, None, :] * (a[None, :] ** np.arange(_LDEG)[:, None])[None]).reshape(-1, a.size)
    return (mat @ u).reshape(-1, order, order, a.size)


def _evaluate(P, order, tau, om):
    """W and dW/dθ at τ, [p, i, n] (om = 1 − τ passed separately: it cancels for heavy
    impurities).  Horner in τ; the powers τ^A (1−τ)^B by gathers from small power tables."""
    _, dA, dB, A0, B0, first = _contraction(order)
    # In place: a fresh [p, i, n] temporary per operation would cost more than its arithmetic.
    # Rows p < first[k] have val = der = 0 until step k (their degree is lower): skipped.
    val = P[-1].copy()
    der = np.zeros_like(val)
    for k in range(P.shape[0] - 2, -1, -1):
        f = first[k]
        der[f:] *= tau
        der[f:] += val[f:]
        val[f:] *= tau
        val[f:] += P[k, f:]
    # τ^{A+1/2} (1−τ)^B = √τ τ^{A0} (1−τ)^{B0} × τ^{dA} (1−τ)^{dB}.
    tp = tau[None, :] ** np.arange(dA.max() + 1)[:, None]
    op = om[None, :] ** np.arange(dB.max() + 1)[:, None]
    base = _I_PREF * np.sqrt(tau) * tau**A0 * om**B0
    pref = (tp[dA] * op[dB]).reshape(order, order, -1)
    pref *= base
    Ah = (A0 + dA + 0.5).reshape(order, order, 1)
    Bh = (B0 + dB).reshape(order, order, 1)
    # d/dθ = (1−τ)² d/dτ of τ^{A+1/2} (1−τ)^B P(τ).
    dval = Ah / tau
    dval -= Bh / om
    dval *= val
    dval += der
    val *= pref
    pref *= om * om
    pref *= dval
    return val, pref


def _cooling(W, dW, target, mom, pw):
    """b(θ) from the p = 2 … M rows, ζ1 − target and its θ-derivative (adjoint); [.., n].
    Also the LU factors and r' − A' b, from which `_db` gives db/dθ (needed only where the
    iteration stops)."""
    Amat = pw[:, None, None] * target * mom[2:, 1:, None] + W[1:, 1:]
    rhs = -(pw[:, None] * target * mom[2:, 0, None] + W[1:, 0])
    LU = _lu(Amat)
    b = _lu_solve(LU, rhs)
    w1 = W[0, 1:]
    y = _lu_solve_transposed(LU, w1.copy())
    # dζ1/dθ = −(2/3)[W'_10 + W'_1·b + w1·b'],  A b' = r' − A' b,  w1·b' = y·(r' − A' b).
    dr = -dW[1:, 0] - np.einsum("pin,in->pn", dW[1:, 1:], b)
    zeta1 = -2.0 / 3.0 * (W[0, 0] + np.einsum("in,in->n", w1, b))
    dzeta1 = -2.0 / 3.0 * (dW[0, 0] + np.einsum("in,in->n", dW[0, 1:], b) + np.einsum("in,in->n", y, dr))
    return b, zeta1 - target, dzeta1, LU, dr


def _db(LU, dr, sel):
    """db/dθ = A⁻¹(r' − A' b) on the columns sel: moves b with the last Newton step."""
    return _lu_solve(LU[..., sel], dr[:, sel])


def impurity(theta0, mu, alpha, gas_coef, target, order, maxiter=40):
    """θ = μ/γ and b_2 … b_M from the cooling condition, Newton from theta0 (the first-Sonine
    root, or the Gaussian one where that has none).  Returns (theta, coefficients (n, M) with
    b_0 = 1 in column 0, status).  A first pass of 4 steps per block converges nearly every
    point (quadratic convergence from the first-Sonine root), a second of 4 most of the rest;
    what is left runs to maxiter together, so that a few slow points do not keep every block
    iterating (each step of a block costs about a hundred NumPy calls whatever its size)."""
    n, M = theta0.size, order
    theta = np.full(n, np.nan)
    coef = np.full((n, M), np.nan)
    status = np.full(n, HCS_NOT_CONVERGED, dtype=np.int8)
    th = theta0.astype(float).copy()
    last = np.full(n, np.nan)                # previous relative step (NaN: none yet)
    todo = np.arange(n)
    for steps in (4, 4, maxiter - 8):
        left = []
        for s in range(0, todo.size, _BLOCK):
            idx = todo[s:s + _BLOCK]
            left.append(_newton_block(idx, th, last, theta, coef, status, mu, alpha, gas_coef,
                                      target, M, steps))
        todo = np.concatenate(left) if left else todo[:0]
        if not todo.size:
            break
    return theta, coef, status


def _newton_block(idx, th, last, theta, coef, status, mu, alpha, gas_coef, target, M, steps):
    """`steps` Newton steps on the points idx (state arrays updated in place); returns the
    indices still unconverged."""
    mom = _moments(M)
    pw = np.arange(2, M + 1, dtype=float)
    a = (1.0 + alpha[idx]) / (1.0 + mu[idx])
    P = _impurity_polys(a, gas_coef[idx, :M], M)
    tg = target[idx]
    done = np.zeros(idx.size, dtype=bool)
    live = np.arange(idx.size)               # the columns of P (compacted as points converge)
    with np.errstate(all="ignore"):
        for _ in range(steps):
            run = ~done[live]                    # converged columns ride along until compaction:
            if not run.any():                    # gathering P for the active ones costs more
                break
            if run.sum() < live.size // 2:       # compact P: copying it costs about one evaluation
                P, live = P[..., run], live[run]
                run = np.ones(live.size, dtype=bool)
            k = idx[live]
            t = th[k]
            W, dW = _evaluate(P, M, t / (1.0 + t), 1.0 / (1.0 + t))
            b, f, df, LU, dr = _cooling(W, dW, tg[live], mom, pw)
            act, k, t, b, f, df = live[run], k[run], t[run], b[:, run], f[run], df[run]
            new = t - f / df
            # Safeguard: at most a factor 2 per step (θ > 0).
            new = np.clip(new, 0.5 * t, 2.0 * t)
            step = np.abs(new - t) / t
            # Converged: a step at rounding level, or (quadratic convergence) the next one
            # would be, or the steps stopped shrinking at a level the tables' rounding
            # explains (ζ1 is a sum of terms that cancel: its noise is ~1e-14 relative).
            conv = (step <= 8 * _EPS) | ((step <= 1e-6) & (step**3 <= 8 * _EPS * last[k]**2)) \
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
_SGRID = np.array([np.polyval(np.asarray(_H.SPEED_SONINE[k][::-1]), _XGRID) for k in range(HCS_MAX + 1)])


def _thermal_minimum(coef):
    """min over x ∈ [0, X_THERMAL] (grid) of Σ_k c_k S_k(x), c_0 = 1: (n,)."""
    out = np.empty(coef.shape[0])
    for s in range(0, coef.shape[0], _BLOCK):
        out[s:s + _BLOCK] = np.min(coef[s:s + _BLOCK] @ _SGRID, axis=1)
    return out


def solve(alpha, mu, alpha22, target_of, theta0, order, rtol):
    """The HCS at Sonine order `order` (2 … HCS_MAX) or "auto"; vectorized, flat arrays.

    target_of(zeta_dilute) -> ζ*/(χ12 (σ12/σ2)²) (the impurity's target cooling rate) and ζ*;
    theta0: starting θ (the first-Sonine root, Gaussian where that has none); "auto" walks
    M = 2, 3, … and stops where |γ[M] − γ[M−1]| ≤ rtol γ[M], M ≥ 3 (returns γ[M]; γ[2] is not
    compared with the first-Sonine γ[1]: both carry one correction and agree by coincidence); HCS_SERIES_DIVERGING where that change exceeds
    DIVERGENCE_FACTOR × the smallest earlier one (above rounding); HCS_SERIES_NOT_CONVERGED
    at HCS_MAX.  Returns theta, zeta*, a (n, HCS_MAX+1), b (n, HCS_MAX+1), status, order used.
    """
    from .status import DIVERGENCE_FACTOR, HCS_SERIES_DIVERGING, HCS_SERIES_NOT_CONVERGED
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
        ga, zd, sg = gas(alpha22[k], M)
        target, z = target_of(zd, k)
        th, gb, si = impurity(th_prev[k], mu[k], alpha[k], np.nan_to_num(ga), target, M)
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
        neg = (_thermal_minimum(b_out[ok]) < 0) | (_thermal_minimum(a_out[ok]) < 0)
        status[ok[neg]] = HCS_NOT_A_DISTRIBUTION
    # Elastic collisions (α12 = α22 = 1): Maxwellians at equal temperatures are exact, θ = μ.
    el = (alpha == 1.0) & (alpha22 == 1.0)
    theta[el], status[el], a_out[el, 1:], b_out[el, 1:] = mu[el], OK, 0.0, 0.0
    bad = status != OK
    theta[bad] = np.nan
    a_out[bad, 2:] = np.nan
    b_out[bad, 2:] = np.nan
    return theta, zeta, a_out, b_out, status, used


# --- the D system of (3.11) on the improved reference -----------------------------------------
_PREF_D = 8.0 / 3.0 * np.sqrt(np.pi)
_R_D = np.array(_H.R_D)                                      # [i, k]
N_GAS_D = _H.N_GAS_D


def d_rhs_extra(N, b):
    """Σ_{k≥3} b_k R_ik for i < N (b2 is the c1 term of the existing tables): (n, N)."""
    return b[:, 3:] @ _R_D[:N, 3:].T


# GAS_COLLISION_D as one matrix: rows the monomials τ^p a^l that occur (a few hundred), columns
# (gas index k, entry (i, j)), k-major; an entry is then Σ_k a_k (1−τ)^q (monomials @ column).
# One BLAS product for every entry a call needs, and the elementwise work on the k × entries
# columns, not on the thousands of (entry, k, l) rows (np.polyval per row cost ~3× more at a
# tenth of the entries); the sum over k is one add of contiguous blocks.
_D_NK = len(_H.GAS_K_D)
_D_NE = N_GAS_D * N_GAS_D


def _d_layout():
    mono = sorted({(p, l) for q, tab in _H.GAS_COLLISION_D.values() for l, cs in tab
                   for p, c in enumerate(cs) if c})
    where = {m: r for r, m in enumerate(mono)}
    C = np.zeros((len(mono), _D_NK * _D_NE))
    q_of = np.zeros(C.shape[1], dtype=int)
    for (k, i, j), (q, tab) in _H.GAS_COLLISION_D.items():
        col = _H.GAS_K_D.index(k) * _D_NE + i * N_GAS_D + j
        q_of[col] = q
        for l, cs in tab:
            for p, c in enumerate(cs):
                if c:
                    C[where[(p, l)], col] = c
    return np.array([m[0] for m in mono]), np.array([m[1] for m in mono]), C, q_of


_D_P, _D_L, _D_C, _D_Q = _d_layout()
# The bound needs a digit, not sixteen: its product in float32 (|C| ≤ 3e10, monomials ≤ 2^19).
_D_C_ABS32 = np.abs(_D_C).astype(np.float32)
_D_QS = np.unique(_D_Q)                                      # the powers of 1 − τ that occur
# Rounding of an entry: 16ε Σ|terms|, not the 2ε of tracerdiff/sonine.py's short sums: a column
# is a dot product of up to ~190 monomials, each from two powers, and its actual error reaches
# 2.2 × 2ε Σ|terms| (1e4 entry-points against exact rationals, θ ∈ [1e-3, 1e3]; tested).
_D_ROUND = 16 * _EPS


def d_collision_extra(pairs, tau, om, a, gas_coef, chunk=None):
    """Σ_{k in GAS_K_D} a_k C^(k)_ij, the gas Sonine terms of the collision entries of (3.11)
    (derive/hcs_sonine.py), for the (i, j) in pairs (zero where i or j ≥ N_GAS_D; a gas
    coefficient that is zero at every point, hcs_order < HCS_MAX, skipped): values and a
    rounding bound (`_D_ROUND` Σ|terms|), (n, len(pairs)); units and scale as galerkin's C_ij."""
    pairs = list(pairs)
    n = tau.size
    val = np.zeros((n, len(pairs)))
    bound = np.zeros((n, len(pairs)))
    ks = [m for m, k in enumerate(_H.GAS_K_D) if np.any(gas_coef[:, k])]
    out = [m for m, (i, j) in enumerate(pairs) if i < N_GAS_D and j < N_GAS_D]
    if not ks or not out or not n:
        return val, bound
    ne = len(out)
    ents = np.array([pairs[m][0] * N_GAS_D + pairs[m][1] for m in out])
    cols = np.concatenate([k * _D_NE + ents for k in ks])
    C, CA = _D_C[:, cols], _D_C_ABS32[:, cols]
    # column -> its a_k (1−τ)^q in the small per-point table [k, q]
    kq = np.repeat(ks, ne) * _D_QS.size + np.searchsorted(_D_QS, _D_Q[cols])
    g = gas_coef[:, [_H.GAS_K_D[0] + m for m in range(_D_NK)]]
    pmax, lmax = _D_P.max() + 1, _D_L.max() + 1
    if chunk is None:        # points per block: keep the (points × monomials) work arrays in cache
        chunk = int(np.clip(2**18 // max(_D_C.shape[0], cols.size), 64, 4096))
    for s in range(0, n, chunk):
        sl = slice(s, min(n, s + chunk))
        t, w, x = tau[sl], om[sl], a[sl]
        mono = (t[:, None] ** np.arange(pmax))[:, _D_P] * (x[:, None] ** np.arange(lmax))[:, _D_L]
        gq = (g[sl][:, :, None] * w[:, None, None] ** _D_QS).reshape(t.size, -1)[:, kq]
        y = mono @ C
        y *= gq
        yb = (mono.astype(np.float32) @ CA).astype(float)
        yb *= np.abs(gq)
        v, b = y[:, :ne], yb[:, :ne]
        for k in range(1, len(ks)):
            v = v + y[:, k * ne:(k + 1) * ne]
            b = b + yb[:, k * ne:(k + 1) * ne]
        rt = (_PREF_D / np.sqrt(t))[:, None]
        val[sl, out] = v * rt
        bound[sl, out] = b * (_D_ROUND * rt)
    return val, bound

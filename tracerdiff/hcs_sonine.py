"""The HCS beyond the first Sonine approximation: gas a_2 … a_K, impurity b_2 … b_M, γ (issue 11).

Φ2 ∝ e^{-c²}[1 + Σ_{k≥2} a_k S_k(c²)], Φ1 ∝ e^{-θc²}[1 + Σ_{k≥2} b_k S_k(θc²)], S_k = L_k^{(1/2)},
c the velocity over v0 = √(2T/m2); the paper's cumulants are c2 = 2 a2 (2.14) and c1 = 2 b2
(2.18).  The moment equations and their exact tables are derived in derive/hcs_sonine.py
(emitted into generated/_hcs_tables.py):

* gas (p = 2 … K):  p ζ*(a) ⟨x^p⟩(a) + Σ_ij a_i a_j G_p[i, j] = 0,  ζ* = −(2/3) Σ_ij a_i a_j G_1[i, j]:
  cubic in the a's, nothing linearized; Newton from the linearized solution (the branch
  that continues from the elastic point a = 0, checked against a continuation in α in the
  tests);
* impurity (p = 2 … M): p T ⟨x^p⟩(b) + Σ_ij b_i a_j T_p[i, j](θ) = 0, T = ζ*/(χ12 (σ12/σ2)²):
  linear in the b's at fixed θ; the cooling condition ζ1(θ) = −(2/3) Σ b_i a_j T_1[i, j] = T
  (c11) fixes θ = μ/γ, by Newton from the first-Sonine root (derivative from the adjoint).

Order M here means K = M (gas and impurity to the same order; self-diffusion then gives
b_k = a_k exactly).  Everything is vectorized over points in cache-sized blocks.
"""
import numpy as np

from generated import _hcs_tables as _H

from .status import HCS_NO_SOLUTION, HCS_NOT_CONVERGED, OK

HCS_MAX = _H.HCS_MAX
_EPS = np.finfo(float).eps
_G_PREF = 4.0 * np.sqrt(2.0 * np.pi)
_I_PREF = 4.0 * np.sqrt(np.pi)
_BLOCK = 8192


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


def gas(alpha22, order):
    """Gas HCS to order K = `order`: (coefficients (n, K) with a_0 = 1 in column 0 and a_2 …
    a_K after it, ζ* of the dilute gas (χ22 not applied), status)."""
    al = np.ravel(np.asarray(alpha22, dtype=float))
    n, K = al.size, order
    coef = np.full((n, K), np.nan)
    zeta = np.full(n, np.nan)
    status = np.full(n, HCS_NOT_CONVERGED, dtype=np.int8)
    mom = _moments(K)[1:]                                   # [p−1, k'], p = 1 … K
    pw = np.arange(2, K + 1, dtype=float)                   # the p of the rows p = 2 … K
    G = _GAS[:K, :K, :K]
    for s in range(0, n, _BLOCK):
        sl = slice(s, min(n, s + _BLOCK))
        a = (1.0 + al[sl]) / 2.0
        T = np.einsum("nl,pijl->npij", a[:, None] ** np.arange(_GDEG), G) * _G_PREF
        S = T + np.swapaxes(T, 2, 3)
        c = np.zeros((a.size, K))
        c[:, 0] = 1.0

        def residual(c):
            Q = np.einsum("npij,ni,nj->np", T, c, c)
            dQ = np.einsum("npij,nj->npi", S, c)             # ∂Q_p/∂c_i
            z = -2.0 / 3.0 * Q[:, 0]
            dz = -2.0 / 3.0 * dQ[:, 0]
            m = c @ mom.T                                    # ⟨x^p⟩, p = 1 … K
            R = pw * z[:, None] * m[:, 1:] + Q[:, 1:]
            J = (pw[None, :, None] * (dz[:, None, :] * m[:, 1:, None] + z[:, None, None] * mom[None, 1:, :])
                 + dQ[:, 1:, :])
            return R, J[:, :, 1:], z

        ok = np.zeros(a.size, dtype=bool)
        with np.errstate(all="ignore"):
            # First step from the elastic point: the linearized solution (van Noije–Ernst for K = 2).
            for it in range(30):
                R, J, z = residual(c)
                step = np.linalg.solve(J, R[..., None])[..., 0]
                c[:, 1:] -= step
                # The a_k are corrections to 1: an absolute step of a few eps is rounding.
                size = np.max(np.abs(step), axis=1)
                ok = size <= 64 * _EPS
                if np.all(ok | ~np.isfinite(size)):
                    break
            R, J, z = residual(c)
        fine = ok & np.all(np.isfinite(c), axis=1) & (z > 0)
        coef[sl] = np.where(fine[:, None], c, np.nan)
        zeta[sl] = np.where(fine, z, np.nan)
        status[sl] = np.where(fine, OK, HCS_NOT_CONVERGED)
    # α22 = 1: the Maxwellian is the exact HCS (no cooling); the tables' rounding would leave
    # coefficients of 1e-17 instead of the exact zeros.
    el = al == 1.0
    coef[el], zeta[el], status[el] = 0.0, 0.0, OK
    coef[el, 0] = 1.0
    return coef, zeta, status


# --- the impurity tables: T_p[i, j] = 4√π τ^{A+1/2} (1−τ)^B Σ_{l,k} c τ^k a^l ------------------
_ROWS = [(p, i) for p in range(1, HCS_MAX + 1) for i in _index(HCS_MAX)]
_IDEG = 1 + max(len(c) for v in _H.IMPURITY.values() for _, _, c in v[2])
_LDEG = 1 + max(l for v in _H.IMPURITY.values() for _, l, _ in v[2])
_IMP = np.zeros((len(_ROWS), HCS_MAX, _LDEG, _IDEG))        # [row, j', l, k]
_IMP_A = np.zeros(len(_ROWS))
_IMP_B = np.zeros(len(_ROWS))
for _r, (_p, _i) in enumerate(_ROWS):
    _A, _B, _entries = _H.IMPURITY[(_p, _i)]
    _IMP_A[_r], _IMP_B[_r] = _A + 0.5, _B
    for _j, _l, _c in _entries:
        _IMP[_r, _index(HCS_MAX).index(_j), _l, :len(_c)] = _c


def _rows(order):
    return [r for r, (p, i) in enumerate(_ROWS) if p <= order and i <= order]


def _impurity_polys(a, gas_coef, order):
    """Per point, the τ-polynomial coefficients of W_p[i] = Σ_j a_j T_p[i, j] (τ prefactors
    apart) for p = 1 … M, i ∈ _index(M): (n, M, M, deg)."""
    rows = _rows(order)
    C = _IMP[rows][:, :order]                                # [row, j', l, k]
    u = gas_coef[:, :, None] * (a[:, None] ** np.arange(_LDEG))[:, None, :]     # a_j a^l
    P = u.reshape(a.size, -1) @ C.transpose(1, 2, 0, 3).reshape(order * _LDEG, -1)
    return P.reshape(a.size, order, order, _IDEG), _IMP_A[rows].reshape(order, order), \
        _IMP_B[rows].reshape(order, order)


def _evaluate(P, A, B, tau, om):
    """W and dW/dθ at τ (om = 1 − τ passed separately: it cancels for heavy impurities)."""
    k = np.arange(P.shape[-1])
    tp = tau[:, None] ** k
    val = np.einsum("npik,nk->npi", P, tp)
    der = np.einsum("npik,nk->npi", P[..., 1:] * k[1:], tp[:, :-1])
    pref = _I_PREF * tau[:, None, None] ** A * om[:, None, None] ** B
    # d/dθ = (1−τ)² d/dτ of τ^A' (1−τ)^B P(τ).
    dval = pref * (om[:, None, None] ** 2) * (der + val * (A / tau[:, None, None] - B / om[:, None, None]))
    return pref * val, dval


def _cooling(W, dW, target, mom, pw):
    """b(θ) from the p = 2 … M rows, ζ1 − target and its θ-derivative (adjoint)."""
    Amat = pw[None, :, None] * target[:, None, None] * mom[None, 2:, 1:] + W[:, 1:, 1:]
    rhs = -(pw[None, :] * target[:, None] * mom[None, 2:, 0] + W[:, 1:, 0])
    b = np.linalg.solve(Amat, rhs[..., None])[..., 0]
    w1 = W[:, 0, 1:]
    y = np.linalg.solve(np.swapaxes(Amat, 1, 2), w1[..., None])[..., 0]
    # dζ1/dθ = −(2/3)[W'_10 + W'_1·b + w1·b'],  A b' = r' − A' b,  w1·b' = y·(r' − A' b).
    dr = -dW[:, 1:, 0] - np.einsum("npk,nk->np", dW[:, 1:, 1:], b)
    zeta1 = -2.0 / 3.0 * (W[:, 0, 0] + np.einsum("nk,nk->n", w1, b))
    dzeta1 = -2.0 / 3.0 * (dW[:, 0, 0] + np.einsum("nk,nk->n", dW[:, 0, 1:], b) + np.einsum("nk,nk->n", y, dr))
    return b, zeta1 - target, dzeta1


def impurity(theta0, mu, alpha, gas_coef, target, order, maxiter=40):
    """θ = μ/γ and b_2 … b_M from the cooling condition, Newton from theta0 (the first-Sonine
    root, or the Gaussian one where that has none).  Returns (theta, coefficients (n, M) with
    b_0 = 1 in column 0, status)."""
    n, M = theta0.size, order
    theta = np.full(n, np.nan)
    coef = np.full((n, M), np.nan)
    status = np.full(n, HCS_NOT_CONVERGED, dtype=np.int8)
    mom = _moments(M)
    pw = np.arange(2, M + 1, dtype=float)
    for s in range(0, n, _BLOCK):
        sl = slice(s, min(n, s + _BLOCK))
        idx = np.arange(sl.start, sl.stop)
        a = (1.0 + alpha[sl]) / (1.0 + mu[sl])
        P, A, B = _impurity_polys(a, gas_coef[sl, :M], M)
        th, tg = theta0[sl].copy(), target[sl]
        done = np.zeros(th.size, dtype=bool)
        last = np.full(th.size, np.nan)     # previous relative step (NaN: none yet)
        with np.errstate(all="ignore"):
            for _ in range(maxiter):
                act = np.nonzero(~done)[0]
                if not act.size:
                    break
                t = th[act]
                W, dW = _evaluate(P[act], A, B, t / (1.0 + t), 1.0 / (1.0 + t))
                b, f, df = _cooling(W, dW, tg[act], mom, pw)
                new = t - f / df
                # Safeguard: at most a factor 2 per step (θ > 0).
                new = np.clip(new, 0.5 * t, 2.0 * t)
                step = np.abs(new - t) / t
                # Converged: a step at rounding level, or (quadratic convergence) the next one
                # would be, or the steps stopped shrinking at a level the tables' rounding
                # explains (ζ1 is a sum of terms that cancel: its noise is ~1e-14 relative).
                conv = (step <= 8 * _EPS) | ((step <= 1e-6) & (step**3 <= 8 * _EPS * last[act]**2)) \
                    | ((step <= 1e-11) & (step >= 0.5 * last[act])) | (f == 0)
                last[act] = step
                bad = ~np.isfinite(new)
                th[act] = np.where(f == 0, t, new)
                fin = conv & ~bad & np.all(np.isfinite(b), axis=1)
                theta[idx[act[fin]]] = th[act[fin]]
                status[idx[act[fin]]] = OK
                status[idx[act[bad]]] = HCS_NO_SOLUTION
                done[act[conv | bad]] = True
            # The b's at the final θ (the last Newton step moved θ after they were computed).
            good = np.nonzero(status[idx] == OK)[0]
            if good.size:
                t = theta[idx[good]]
                W, dW = _evaluate(P[good], A, B, t / (1.0 + t), 1.0 / (1.0 + t))
                b = _cooling(W, dW, tg[good], mom, pw)[0]
                coef[idx[good], 0] = 1.0
                coef[idx[good], 1:] = b
    return theta, coef, status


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
    # Elastic collisions (α12 = α22 = 1): Maxwellians at equal temperatures are exact, θ = μ.
    el = (alpha == 1.0) & (alpha22 == 1.0)
    theta[el], status[el], a_out[el, 1:], b_out[el, 1:] = mu[el], OK, 0.0, 0.0
    bad = status != OK
    theta[bad] = np.nan
    a_out[bad, 2:] = np.nan
    b_out[bad, 2:] = np.nan
    return theta, zeta, a_out, b_out, status, used

"""Order-N Sonine (Galerkin) solution of (3.11): D[N] for N = 1 … N_MAX, vectorized.

The exact entries come from derive/galerkin.py (emitted into `_sonine_tables`); this module
evaluates them for many points at once and solves the batched N×N systems with
`numpy.linalg.solve`.  Only the block a call needs is evaluated: order N uses the leading
N×N entries, and `auto` adds one row and column per order, only on the points whose series
has not converged yet.

Float64 rounding is estimated, not assumed away: every entry's rounding is bounded by
2ε Σ|terms| (the size of its monomials), and propagated to a0* with the adjoint solution,
δa0 ≈ Σ_ij |y_i| δM_ij |a_j| with Mᵀy = e0.  High orders cancel more (measured in
tests/test_galerkin.py); the caller turns a large estimate into the FLOAT_LOSS status.
"""
import numpy as np

from generated import _sonine_tables as _T

N_MAX = _T.N_MAX
_EPS = np.finfo(float).eps
_PREF = 8.0 / 3.0 * np.sqrt(np.pi)
_P = np.array(_T.P)
_R0 = np.array(_T.R0)
_R1 = np.array(_T.R1)
_Q = {(i, j): _T.Q[i][j] for i in range(N_MAX) for j in range(N_MAX)}


# Every (entry, c2 power r, a power k) row of the tables, as one matrix over the τ powers:
# the τ part of all entries is then a single BLAS product, the a and c2 powers a gather,
# and each entry a contiguous run of rows (summed with reduceat).
_ROWS = {}          # (i, j) -> (first row, one past the last)
_RK = []
_COEF = []
for _i in range(N_MAX):
    for _j in range(N_MAX):
        _first = len(_RK)
        for _r, _k, _c in _T.COLLISION[(_i, _j)]:
            _RK.append((_r, _k))
            _COEF.append(list(_c))
        _ROWS[(_i, _j)] = (_first, len(_RK))
_DEG_T = max(len(c) for c in _COEF)
_KT = np.zeros((len(_COEF), _DEG_T))
for _n, _c in enumerate(_COEF):
    _KT[_n, :len(_c)] = _c
_KT_ABS = np.abs(_KT)
_R_OF = np.array([rk[0] for rk in _RK])
_K_OF = np.array([rk[1] for rk in _RK])
_DEG_A = int(_K_OF.max()) + 1


def collision_entries(pairs, tau, om, a, c2, chunk=None):
    """C_ij (units ν0, without χ12 (σ12/σ2)²) at the points, for the (i, j) in `pairs`.

    tau = θ/(1+θ) and om = 1/(1+θ) = 1 − τ are passed separately (1 − τ would cancel for
    heavy impurities).  Returns (values, rounding bound), both of shape (points, len(pairs)).
    """
    pairs = list(pairs)
    rows = np.concatenate([np.arange(*_ROWS[p]) for p in pairs])
    starts = np.cumsum([0] + [_ROWS[p][1] - _ROWS[p][0] for p in pairs])[:-1]
    KT, KA = _KT[rows].T, _KT_ABS[rows].T
    kr = _K_OF[rows] + _DEG_A * _R_OF[rows]       # column of a^k c2^r in [a^k, a^k c2]
    q = np.array([_Q[p] for p in pairs])
    n = tau.size
    if chunk is None:        # points per block: keep the (points × rows) work arrays in cache
        chunk = int(np.clip(2**18 // rows.size, 64, 4096))
    val = np.empty((n, len(pairs)))
    bound = np.empty((n, len(pairs)))
    for s in range(0, n, chunk):
        sl = slice(s, min(n, s + chunk))
        t, w, x, c = tau[sl], om[sl], a[sl], c2[sl]
        tp = t[:, None] ** np.arange(_DEG_T)
        ap = x[:, None] ** np.arange(_DEG_A)
        # a^k c2^r for every row by one gather from [a^k, a^k c2] (a > 0: only c2 has a sign).
        scale = _PREF / np.sqrt(t)[:, None] * w[:, None] ** q[None, :]
        y = tp @ KT
        y *= np.concatenate([ap, ap * c[:, None]], axis=1)[:, kr]
        val[sl] = np.add.reduceat(y, starts, axis=1) * scale
        y = tp @ KA
        y *= np.concatenate([ap, ap * np.abs(c)[:, None]], axis=1)[:, kr]
        bound[sl] = np.add.reduceat(y, starts, axis=1) * (2 * _EPS * scale)
    return val, bound


def solve(N, theta, a, c1, c2, zeta, pack):
    """D*[N] = −a0*/(2θ) of the order-N system; pack = χ12 (σ12/σ2)².

    Returns (D*, M00, det sign, relative rounding estimate), each of shape (points,).
    """
    inc = Incremental(theta, a, c1, c2, zeta, pack)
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

    def __init__(self, theta, a, c1, c2, zeta, pack, hcs=None):
        # hcs: {"a": gas a_k, "b": impurity b_k} (n, HCS_MAX+1) of the Sonine-order HCS
        # (tracerdiff/hcs_sonine.py): their a_{k≥3} collision and b_{k≥3} right-hand-side terms.
        self.hcs = hcs
        self.theta = np.asarray(theta, dtype=float)
        self.tau = self.theta / (1.0 + self.theta)
        self.om = 1.0 / (1.0 + self.theta)
        self.a, self.c1, self.c2, self.zeta, self.pack = a, c1, c2, zeta, pack
        n = self.theta.size
        self.M = np.zeros((n, N_MAX, N_MAX))
        self.E = np.zeros((n, N_MAX, N_MAX))
        self.filled = 0

    def _store(self, pairs, idx):
        v, b = collision_entries(pairs, self.tau[idx], self.om[idx], self.a[idx], self.c2[idx])
        if self.hcs is not None:
            from .hcs_sonine import d_collision_extra
            ve, be = d_collision_extra(pairs, self.tau[idx], self.om[idx], self.a[idx], self.hcs["a"][idx])
            v, b = v + ve, b + be
        z, pk = self.zeta[idx], self.pack[idx]
        for k, (i, j) in enumerate(pairs):
            self.M[idx, i, j] = -z * _P[i, j] - pk * v[:, k]
            self.E[idx, i, j] = pk * b[:, k] + _EPS * np.abs(z * _P[i, j])

    def fill(self, N, idx):
        """Every entry below order N on the points idx, in one evaluation."""
        self._store([(i, j) for i in range(N) for j in range(N)], idx)
        self.filled = N

    def order(self, N, idx):
        """D*[N] and diagnostics on the points idx; entries of order < N must exist there."""
        if N > self.filled:
            self._store([(i, N - 1) for i in range(N)] + [(N - 1, j) for j in range(N - 1)], idx)
        r = _R0[:N] + self.c1[idx][:, None] * _R1[:N]
        if self.hcs is not None:
            from .hcs_sonine import d_rhs_extra
            r = r + d_rhs_extra(N, self.hcs["b"][idx])
        return _finish(self.M[idx, :N, :N], self.E[idx, :N, :N], r, self.theta[idx])

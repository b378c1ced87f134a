"""Tail-resolving solution of the tracer problem: γ and D* without Sonine truncation (issue 12).

The scaled impurity distribution f1 = n1 v0^{-3} Φ1(c), c = v/v0, v0 = √(2T/m2), obeys the
stationary Boltzmann–Lorentz equation (2.16) in reduced units (rates over ν0 = n2 σ2² v0):

    (ζ*/2) c^{-2} d(c³ Φ1)/dc = s J*[Φ1],   s = χ12 (σ12/σ2)²,                          (H)

J* the collision operator per n2 σ12² v0 written as the free-gas speed kernel of
derive/freegas.py (gain ∫dc' K_0(c, c') Φ1(c'), loss ν(c) Φ1(c)).  (H) is linear in Φ1 for a
given gas: Φ1 is the null vector of L0 = s(K_0 − ν) − (ζ*/2)(3 + c d/dc), normalized to
∫Φ1 d³c = 1; γ = T1/T = (2μ/3)⟨c²⟩.  Multiplying (H) by c² gives ζ1 = ζ*: the cooling
condition (c11) holds by construction, no root search.

Diffusion.  With f1^(1) = 𝒜·∇x1 of (3.10) and 𝒜 = n2 ν0^{-1} v0^{-2} Ψ(c) ĉ, the l = 1 part of
(3.11) in the same units is, since −ζT∂T acts on v0^{-3}F(v/v0) as (ζ/2)(3 + c d/dc),

    L1 Ψ = c Φ1,   L1 = s(K_1 − ν) − (ζ*/2)(3 + c d/dc),    D* = −(4π/3) ∫ c³ Ψ dc     (D)

((3.13), (3.26)).  τ_v = −1/λ, λ the eigenvalue of L1 closest to 0 (the slowest l = 1 mode,
in units 1/ν0: the scaled velocity correlation decays like e^{λτ}, τ of (3.24)); where
λ ≥ 0 there is no normal solution (Santos & Dufty, PRL 87, 254301 (2001): D diverges).  A grid
that under-resolves L1 can have spurious growing modes too, so NO_CE_SOLUTION needs two successive
grids that agree on λ (`_diffusion_grid`); otherwise EXACT_UNRESOLVED.

Discretization (spectral collocation).  Φ1 and Ψ are represented by their values at N
Gauss–Legendre nodes x_j of (0, 1), c = L x/(1 − x) (the map reaches the exponential tail;
L is the impurity thermal speed √(γ/μ) of the first-Sonine γ times `scale`), Lagrange
interpolation in x (barycentric), d/dc by the collocation derivative.  The kernel K_l(c_i, c')
has a kink at c' = c_i and a support |c' − c_i| ≤ a (c' + W) (|w| ≤ W = 7 of the gas
marginal), so the c' integral at each node is split at c_i and done by Gauss–Legendre (M
nodes per side) on that support, Φ1 interpolated there; the u integral of K_l by Gauss–Legendre
(Q nodes) on the interval where |w(u)| ≤ W.  Everything converges spectrally (see
benchmarks/bench_exact.py for the refinement table).
"""
from dataclasses import dataclass, field
from functools import lru_cache
import math

import numpy as np

from generated import _freegas as fg
from generated import _kernels as kernels

from ._inputs import _inputs, _out
from .status import EXACT_UNRESOLVED, NO_CE_SOLUTION, OK, SLOW_RELAXATION, REASONS

W_CUT = 7.0                # |w| cut of the gas marginal: e^{-49} ≈ 5e-22
SLOW_TAU = 100.0           # τ_v above this many 1/ν0: diffusion sets in only after hundreds of collisions
CUT = 10.0                 # the speed range ends at CUT impurity thermal speeds √(γ/μ)
# n speed nodes, m c' nodes per side, q u nodes per piece (None: 12, or 24 for heavier
# impurities, a < 1/2, whose net collision term is an O(a²) difference of the gain and the
# loss, and for light ones, a > 3/2, whose u range is long), scale = map length L over the thermal speed, cut = speed range in thermal speeds.
DEFAULT_GRID = dict(n=40, m=24, q=None, scale=2.5, cut=CUT)
ORDERED_GRID = dict(n=56, m=32, q=24)   # the default where Φ1''(0) > 0 (ordered phase)
ORDERED_SURE = 3.0         # μ above this × the Maxwellian μ_c estimate: ordered without a solve
REFINE = 3                 # on EXACT_UNRESOLVED (and on no normal solution, to confirm it): up to this many retries on a 1.4× finer grid (n = 40 → 109; the deep ordered phase, α = 0.9, μ = 60, needs n ≈ 110)
_CHUNK = 8192              # integrand values per block in _gain_matrices (temporaries of 64 kB)


def _gl(n, top=1.0):
    """Gauss–Legendre nodes and weights on (0, top), and the barycentric weights of the nodes
    ((−1)^j √((1 − t_j²) w_j) for Gauss–Legendre points t_j of (−1, 1)).  Cached on (0, 1)
    only: top (the end of the mapped speed range) differs between points in its last bits."""
    x, w, lam = _gl_unit(n)
    return x * top, w * top, lam


@lru_cache(maxsize=64)
def _gl_unit(n):
    t, w = np.polynomial.legendre.leggauss(n)
    lam = (-1.0) ** np.arange(n) * np.sqrt((1 - t * t) * w)
    return 0.5 * (t + 1), 0.5 * w, lam


def _gl01(n):
    return _gl_unit(n)


def _interp_matrix(xs, x, lam):
    """Rows: barycentric Lagrange interpolation from the nodes x to the points xs."""
    with np.errstate(divide="ignore", invalid="ignore"):
        r = lam / (xs[..., None] - x)
        r /= r.sum(-1, keepdims=True)
    bad = ~np.isfinite(r).all(-1)
    if bad.any():                              # a point on a node: that node's value
        r[bad] = (xs[bad][:, None] == x).astype(float)
    return r


def _diff_matrix(n, top=1.0):
    return _diff_unit(n) / top


@lru_cache(maxsize=64)
def _diff_unit(n):
    x, _, lam = _gl01(n)
    d = x[:, None] - x
    np.fill_diagonal(d, 1.0)
    D = (lam[None, :] / lam[:, None]) / d
    np.fill_diagonal(D, 0.0)
    np.fill_diagonal(D, -D.sum(1))
    return D


_erf = np.frompyfunc(math.erf, 1, 1)


@dataclass
class Grid:
    c: np.ndarray          # collocation speeds
    weight: np.ndarray     # quadrature weights in c (∫ g dc ≈ Σ weight g(c))
    L: float
    ddc: np.ndarray        # collocation d/dc
    x: np.ndarray          # nodes in x = c/(L + c), on (0, x_max)
    lam: np.ndarray        # their barycentric weights
    x_max: float


def _grid(n, L, c_max):
    """N Gauss–Legendre nodes on x ∈ (0, x_max), c = L x/(1 − x), c_max = L x_max/(1 − x_max):
    the speed range ends where Φ1 has decayed by hundreds of e-folds (an outflow end of the
    drift c d/dc: it needs no boundary condition), so Φ1(c(x)) is analytic on the interval."""
    x_max = c_max / (L + c_max)
    x, w, lam = _gl(n, x_max)
    c = L * x / (1 - x)
    dcdx = L / (1 - x) ** 2
    return Grid(c, w * dcdx, L, _diff_matrix(n, x_max) / dcdx[:, None], x, lam, x_max)


def _gain_matrices(grid, a, gas, m, q):
    """(G0, G1): ∫_0^{c_max} K_l(c_i, c') Φ(c') dc' ≈ Σ_j G_l[i, j] Φ(c_j), l = 0, 1; gas the
    background's Sonine coefficients (a2, …, a5)."""
    n = grid.c.size
    L, c = grid.L, grid.c
    x, lam = grid.x, grid.lam
    tm, wm, _ = _gl01(m)
    tq, wq, _ = _gl01(q)
    # support of K(c_i, ·), two necessary conditions (gas velocities with |w|, |v2| ≤ W):
    # (i) |c − c'| ≤ u = a σ̂·g' ≤ a (c' + W);  (ii) in the gas particle's frame the relative
    # speed goes from |g'| to between |1 − a||g'| and |g'|, so |c − c'| ≤ β (c' + W) + 2W,
    # β = 1 − |1 − a| (β → 0 for light impurities: nearly elastic reflections keep the speed).
    beta = 1.0 - abs(1.0 - a)
    c_lo = np.maximum(0.0, np.maximum((c - W_CUT * a) / (1 + a), (c - (beta + 2) * W_CUT) / (1 + beta)))
    x_lo = c_lo / (L + c_lo)
    with np.errstate(divide="ignore"):
        c_hi = np.minimum((c + W_CUT * a) / (1 - a) if a < 1 else np.inf,
                          (c + (beta + 2) * W_CUT) / (1 - beta) if beta < 1 else np.inf)
    x_hi = np.where(np.isfinite(c_hi), c_hi / (L + np.where(np.isfinite(c_hi), c_hi, 0.0)), 1.0)
    x_cut = grid.x_max
    x_hi = np.minimum(x_hi, x_cut)
    x_mid = np.minimum(x, x_cut)
    x_lo = np.minimum(x_lo, x_mid)
    # c' nodes: M on [x_lo, x_i], M on [x_i, x_hi] (in x, where Φ is smooth)
    x_hi = np.maximum(x_hi, x_mid)
    xp = np.concatenate([x_lo[:, None] + (x_mid - x_lo)[:, None] * tm,
                         x_mid[:, None] + (x_hi - x_mid)[:, None] * tm], axis=1)  # (n, 2m)
    wx = np.concatenate([(x_mid - x_lo)[:, None] * wm, (x_hi - x_mid)[:, None] * wm], axis=1)
    with np.errstate(divide="ignore"):
        cp = L * xp / (1 - xp)
        wcp = wx * L / (1 - xp) ** 2
    ok = xp < 1
    cp = np.where(ok, cp, 0.0)
    wcp = np.where(ok, wcp, 0.0)
    ci = c[:, None]
    # u interval: [|c − c'|, c + c'] ∩ {|w(u)| ≤ W}, w = A/u − b u
    A = 0.5 * (cp - ci) * (cp + ci)
    b = (2 - a) / (2 * a)
    disc = W_CUT**2 + 4 * b * A
    root = np.sqrt(np.maximum(disc, 0.0))
    u_lo = np.maximum(np.abs(ci - cp), 2 * np.abs(A) / (W_CUT + root))
    u_hi = np.minimum(ci + cp, (W_CUT + root) / (2 * b))
    # Gauss–Legendre in ln u on two pieces split at u_c = √(|A|/b), where w = 0 (A > 0: the
    # peak of F∥) or |w| is smallest (A < 0): near c' = c the integrand has a layer of width
    # ~|c − c'| at u_lo (w ≈ A/u there), which the logarithm spreads evenly; the split keeps
    # the Gaussian peak, narrow for heavy impurities (b ≈ 1/a), at a piece's end.
    live = (disc > 0) & (u_hi > u_lo) & ok
    u_lo = np.where(live, np.maximum(u_lo, 1e-14 * u_hi), 1.0)
    u_hi = np.where(live, u_hi, 2.0)
    u_c = np.clip(np.sqrt(np.abs(A) / b), u_lo, u_hi)
    # Only the (c_i, c') pieces with a non-empty u range are integrated (the others contribute
    # exactly 0), in blocks of about _CHUNK integrand values: large temporaries cost more in
    # fresh pages (one fault per 4 kB) and cache misses than their arithmetic.
    segs, los, spans = [], [], []
    for lo, hi in ((u_lo, u_c), (u_c, u_hi)):
        use = np.flatnonzero(live & (hi > lo))
        segs.append(use)
        los.append(lo.ravel()[use])
        spans.append(np.log(hi.ravel()[use] / los[-1]))
    seg, lo, span = np.concatenate(segs), np.concatenate(los), np.concatenate(spans)
    c_seg = np.broadcast_to(ci, cp.shape).ravel()[seg]
    cp_seg = cp.ravel()[seg]
    s0 = np.empty(seg.size)
    s1 = np.empty(seg.size)
    step = max(1, _CHUNK // q)
    for b0 in range(0, seg.size, step):
        sl = slice(b0, b0 + step)
        uu = lo[sl, None] * np.exp(span[sl, None] * tq)                               # (block, q)
        g0, g1 = fg.gain_integrands(uu, c_seg[sl, None], cp_seg[sl, None], a, *gas)
        s0[sl] = ((g0 * uu) @ wq) * span[sl]
        s1[sl] = ((g1 * uu) @ wq) * span[sl]
    size = cp.size
    k0 = np.bincount(seg, s0, size).reshape(cp.shape)
    k1 = np.bincount(seg, s1, size).reshape(cp.shape)
    return _contract(np.stack([k0 * wcp, k1 * wcp], axis=1), xp, x, lam, ok)


def _contract(v, xp, x, lam, ok):
    """G[:, l, j] = Σ_m v[:, l, m] P[:, m, j], P the barycentric interpolation from the nodes x
    to xp (`_interp_matrix`), without forming P: P[i, m, j] = (λ_j/(xp_im − x_j))/S_im, so
    G[i, l, j] = λ_j Σ_m (v_ilm/S_im)/(xp_im − x_j); a point on a node takes that node's value."""
    with np.errstate(divide="ignore", invalid="ignore"):
        R = xp[..., None] - x                                                       # (n, 2m, n)
        np.reciprocal(R, out=R)
        S = R @ lam
    v = np.where(ok[:, None, :], v, 0.0)
    hit = ~np.isfinite(S)
    w = v / S[:, None, :]
    if hit.any():
        R[hit] = 0.0
        w[np.broadcast_to(hit[:, None, :], w.shape)] = 0.0
    G = (w @ R) * lam
    for i, m in zip(*np.nonzero(hit)):
        G[i, :, int(np.argmax(xp[i, m] == x))] += v[i, :, m]
    return G[:, 0], G[:, 1]


def _loss(c, gas):
    return fg.loss_rate(c, _erf(c).astype(float), *gas)


@dataclass
class ExactHCS:
    """γ = T1/T and the scaled impurity distribution Φ1 (∫Φ1 d³c = 1) at the grid speeds."""
    gamma: float
    status: int
    c: np.ndarray
    phi1: np.ndarray
    grid: Grid = field(repr=False)
    ops: dict = field(repr=False, default=None)

    @property
    def reason(self):
        return REASONS[self.status]

    def peak_speed(self, points=2001):
        """Speed of the maximum of Φ1 (0 below the Santos–Dufty transition), on a fine c grid."""
        c = np.linspace(0, self.c[np.argmax(self.c ** 2 * self.phi1)] * 3, points)
        v = self.evaluate(c)
        return c[int(np.argmax(v))]

    @np.errstate(under="ignore")
    def curvature0(self):
        """Φ1''(0)/Φ1(0): negative while the maximum of Φ1 is at c = 0 (the 'disordered' side)."""
        n = self.c.size
        x, lam = self.grid.x, self.grid.lam
        Dx = _diff_matrix(n, self.grid.x_max)
        row = _interp_matrix(np.array([0.0]), x, lam)[0]
        f0 = row @ self.phi1
        fx = row @ (Dx @ self.phi1)
        fxx = row @ (Dx @ (Dx @ self.phi1))
        L = self.grid.L
        # c = Lx/(1−x): c_x = L, c_xx = 2L at x = 0, so Φ_cc = (Φ_xx − 2Φ_x)/L²
        return (fxx - 2 * fx) / L**2 / f0

    def evaluate(self, c):
        """Φ1 at arbitrary speeds (interpolated in x = c/(L + c))."""
        x, lam = self.grid.x, self.grid.lam
        c = np.asarray(c, dtype=float)
        return _interp_matrix(c / (self.grid.L + c), x, lam) @ self.phi1


# The start of the tail-resolved gas (exact_gas.py) and its fallback: the HCS of issue 11 at its
# highest emitted Sonine order (nonlinear in the coefficients).
GAS_ORDER = None


GAS_K = 5                  # the kernel's background f_M[1 + a2 S2 + … + a5 S5] (derive/freegas.py)


@lru_cache(maxsize=256)
def _sonine_gas(alpha22):
    """(a2, …, a5, dilute ζ*) of the gas HCS to order GAS_ORDER (tracerdiff/hcs_sonine.py); the
    first-Sonine (2.15) gas where that solve has no solution."""
    from . import hcs_sonine
    K = GAS_ORDER or hcs_sonine.HCS_MAX
    coef, zeta, status = hcs_sonine.gas(np.array([alpha22]), K)
    if status[0] == OK:
        a = [float(coef[0, k]) for k in range(1, K)] + [0.0] * (GAS_K - K)
        return (*a[:GAS_K - 1], float(zeta[0]))
    c2 = float(kernels.c2_hcs(alpha22))
    return (c2 / 2,) + (0.0,) * (GAS_K - 2) + (float(kernels.zeta_star_dilute(alpha22, c2)),)


def _gas_defaults(alpha22, phi, gas, zeta):
    """((a2, a3, a4, a5), ζ*) of the background.  gas=None: the tail-resolved gas HCS
    (exact_gas.gas_exact; the Sonine gas `_sonine_gas` where that has no solution);
    gas="sonine": the order-5 Sonine gas (no gas solve: 0.2–1 s per new α22 saved);
    gas=(a2[, a3[, a4[, a5]]]): as given (the rest 0), with ζ* of (3.21) in the first-Sonine
    c2 of (2.15) unless zeta is given."""
    if gas is None or (isinstance(gas, str) and gas == "sonine"):
        code = None
        if gas is None:
            from .exact_gas import gas_exact
            *coef, z, code = gas_exact(float(alpha22))
        if code != OK:
            *coef, z = _sonine_gas(float(alpha22))
    elif isinstance(gas, str):
        raise ValueError(f"gas must be None (the tail-resolved gas), 'sonine' (the order-5 Sonine gas) "
                         f"or a tuple (a2[, …, a5]), got {gas!r}")
    else:
        if not 1 <= len(gas) <= GAS_K - 1:
            raise ValueError(f"gas: 1 … {GAS_K - 1} Sonine coefficients (a2, …, a{GAS_K}), got {len(gas)}")
        coef = [float(g) for g in gas]
        z = float(kernels.zeta_star_dilute(alpha22, kernels.c2_hcs(alpha22)))
    coef = tuple(coef) + (0.0,) * (GAS_K - 1 - len(coef))
    if zeta is None:
        zeta = float(kernels.chi22(phi)) * z
    return coef, float(zeta)


def _scale_guess(alpha, mu, s, zeta):
    """Impurity thermal speed √(γ/μ) = θ^{-1/2} (in v0) from the Maxwellian cooling condition
    (hcs._theta_guess): only a length scale of the map, the solve does not depend on it for
    its accuracy."""
    from .hcs import _theta_guess
    th = float(_theta_guess(np.array([mu]), np.array([alpha]), np.array([zeta / s]))[0])
    return 1.0 / math.sqrt(th)


def _hcs_point(alpha, mu, omega, alpha22, phi, gas, zeta, n, m, q, scale, cut=CUT, refine=REFINE):
    """One point; on EXACT_UNRESOLVED the grid is refined (n, m, q × 1.4) up to `refine` times."""
    a = (1.0 + alpha) / (1.0 + mu)
    if q is None:
        q = 12 if 0.5 <= a <= 1.5 else 24
    res = _hcs_grid(alpha, mu, omega, alpha22, phi, gas, zeta, n, m, q, scale, cut)
    if refine and res.status == OK and res.curvature0() > 0 and n < ORDERED_GRID["n"]:
        # beyond the Santos–Dufty point Φ1 is a shell, not a peak at 0: it needs a finer grid
        n, m, q = ORDERED_GRID["n"], max(m, ORDERED_GRID["m"]), max(q, ORDERED_GRID["q"])
        res = _hcs_grid(alpha, mu, omega, alpha22, phi, gas, zeta, n, m, q, scale, cut)
    for _ in range(refine):
        if res.status != EXACT_UNRESOLVED:
            break
        n, m, q = int(1.4 * n), int(1.4 * m), int(1.4 * q)
        res = _hcs_grid(alpha, mu, omega, alpha22, phi, gas, zeta, n, m, q, scale, cut)
    return res


@np.errstate(under="ignore")      # e^{-w²}, e^{-c²} and the tail of Φ1 underflow by design
def _hcs_grid(alpha, mu, omega, alpha22, phi, gas, zeta, n, m, q, scale, cut):
    a = (1.0 + alpha) / (1.0 + mu)
    coef, zeta = _gas_defaults(alpha22, phi, gas, zeta)
    s = float(kernels.chi12(phi, omega)) * ((1.0 + omega) / 2) ** 2
    thermal = _scale_guess(alpha, mu, s, zeta)
    L = scale * thermal
    grid = _grid(n, L, cut * thermal)
    G0, G1 = _gain_matrices(grid, a, coef, m, q)
    nu = _loss(grid.c, coef)
    drift = 0.5 * zeta * (3 * np.eye(n) + grid.c[:, None] * grid.ddc)
    L0 = s * (G0 - np.diag(nu)) - drift
    L1 = s * (G1 - np.diag(nu)) - drift
    norm = 4 * np.pi * grid.weight * grid.c**2
    # null vector: one collocation equation (at the thermal speed) is replaced by ∫Φ1 = 1;
    # it is implied by the others through number conservation (1 is a left null vector).
    k = int(np.argmin(np.abs(grid.c - L / scale)))
    M = L0.copy()
    M[k] = norm
    rhs = np.zeros(n)
    rhs[k] = 1.0
    phi1 = np.linalg.solve(M, rhs)
    gamma = 2 * mu / 3 * float(norm @ (grid.c**2 * phi1))
    status = OK
    peak = np.max(np.abs(phi1))
    # resolution: the tail must have decayed at the last nodes and Φ1 must not go negative
    if not (np.all(np.isfinite(phi1)) and np.abs(phi1[-1]) < 1e-8 * peak
            and phi1.min() > -1e-8 * peak):
        status = EXACT_UNRESOLVED
    res = ExactHCS(gamma if status == OK else np.nan, status, grid.c, phi1, grid,
                   dict(L1=L1, L0=L0, s=s, zeta=zeta, a=a, a2=coef[0], gas=coef, nu=nu, n=n, m=m, q=q))
    return res


def solve_hcs(alpha, mu, omega, *, alpha22=None, phi=0.0, gas=None, zeta=None, **grid):
    """The impurity HCS of (2.16) solved without Sonine truncation: `ExactHCS` (γ, Φ1, status).

    gas = (a2[, …, a5]): the gas Sonine coefficients of f2 = f_M[1 + Σ a_k S_k] as seen by the
    kernel (default: those of the tail-resolved gas HCS, exact_gas.py); zeta: ζ* (default: that
    gas's, or (3.21) in the c2 of (2.15) when gas is given; times χ22 (5.1)).
    grid: n (speed nodes), m (c' nodes per side), q (u nodes), scale (map length over √(γ/μ)).
    Scalar arguments only (one point)."""
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    if not scalar:
        raise ValueError("solve_hcs takes one point (scalar alpha, mu, omega): use diffusion_exact for arrays")
    g = dict(DEFAULT_GRID, **grid)
    return _hcs_point(float(al), float(mu_), float(om), float(al22), float(ph), gas, zeta,
                      g["n"], g["m"], g["q"], g["scale"], g["cut"])


def _slowest(L1):
    """The l = 1 eigenvalue with the largest real part (the slowest mode), from the dense
    eigenvalue solve (≈1 ms at n = 40: inverse iteration is slow where λ1/λ2 is near 1 and
    Rayleigh-quotient iteration can lock onto λ2)."""
    ev = np.linalg.eigvals(L1)
    return float(ev[np.argmax(ev.real)].real)


@dataclass
class ExactDiffusion:
    dstar: float
    gamma: float
    tau_v: float
    status: int
    hcs: ExactHCS = field(repr=False)
    error: float = np.nan          # estimated relative grid error (when asked for)

    @property
    def reason(self):
        return REASONS[self.status]


def _diffusion_point(alpha, mu, omega, alpha22, phi, gas, zeta, grid, rtol=None):
    """One point.  rtol given: a second solve on a 1.3× finer grid; the finer result is returned
    and the difference of the two is its error estimate `.error` (conservative: the method
    converges spectrally, so the finer grid's error is well below the difference); above rtol
    one more refinement, then EXACT_UNRESOLVED (NaN)."""
    g = dict(DEFAULT_GRID, **grid)
    r = _diffusion_grid(alpha, mu, omega, alpha22, phi, gas, zeta, g)
    if rtol is None or r.status not in (OK, SLOW_RELAXATION):
        return r
    for attempt in range(2):
        used = r.hcs.ops
        g = dict(g, n=int(1.3 * used["n"]), m=int(1.3 * used["m"]), q=int(1.3 * used["q"]), refine=0)
        fine = _diffusion_grid(alpha, mu, omega, alpha22, phi, gas, zeta, g)
        if fine.status not in (OK, SLOW_RELAXATION):
            r.error = np.inf
            break
        fine.error = max(abs(fine.dstar / r.dstar - 1), abs(fine.gamma / r.gamma - 1))
        r = fine
        if r.error <= rtol:
            break
    if not r.error <= rtol:
        r.status, r.dstar, r.gamma = EXACT_UNRESOLVED, np.nan, np.nan
    return r


@np.errstate(under="ignore")
def _diffusion_grid(alpha, mu, omega, alpha22, phi, gas, zeta, g):
    """One grid (with the HCS's own refinements), then, where it finds no normal solution, up to
    `refine` 1.4× finer grids: λ ≥ 0 on a grid whose Φ1 passed its checks is also what growing
    spurious collocation modes of L1 look like (complex pairs with Re λ > 0, heavy impurities at
    large ω: at α = 0.7, μ = 215.4, ω = 8.66, a point of the (μ, ω) stability map, the n = 40 and 48
    grids have them, n = 56 … 100 agree on τ_v = 44.84).  NO_CE_SOLUTION only where the last two grids both have no normal solution
    and agree on the slowest eigenvalue; where they disagree, or refine = 0, EXACT_UNRESOLVED."""
    refine = g.get("refine", REFINE)
    n, m, q = g["n"], g["m"], g["q"]
    h = _hcs_point(alpha, mu, omega, alpha22, phi, gas, zeta, n, m, q, g["scale"], g["cut"], refine)
    r, lam = _l1_solve(h)
    prev = None
    for _ in range(refine):
        if r.status != NO_CE_SOLUTION:
            return r
        prev = lam
        used = r.hcs.ops
        n, m, q = int(1.4 * used["n"]), int(1.4 * used["m"]), int(1.4 * used["q"])
        h = _hcs_point(alpha, mu, omega, alpha22, phi, gas, zeta, n, m, q, g["scale"], g["cut"], 0)
        r, lam = _l1_solve(h)
    # without a second grid (refine=0) nothing confirms the growing mode
    if r.status == NO_CE_SOLUTION and (prev is None or
                                       not abs(lam - prev) <= 1e-2 * (abs(lam) + 1e-2 * r.hcs.ops["zeta"])):
        r.status = EXACT_UNRESOLVED
    return r


def _l1_solve(h):
    """(ExactDiffusion, λ) on the grid of the HCS h: D* of (D), the slowest l = 1 eigenvalue λ."""
    if h.status != OK:
        return ExactDiffusion(np.nan, np.nan, np.nan, h.status, h), np.nan
    L1 = h.ops["L1"]
    psi = np.linalg.solve(L1, h.c * h.phi1)
    dstar = -4 * np.pi / 3 * float(h.grid.weight @ (h.c**3 * psi))
    lam = _slowest(L1)
    tau = -1.0 / lam if lam < 0 else np.inf
    status = OK
    if not lam < 0 or not dstar > 0:
        status, dstar = NO_CE_SOLUTION, np.nan
    elif tau > SLOW_TAU:
        status = SLOW_RELAXATION
    return ExactDiffusion(dstar, h.gamma, tau, status, h), lam


def diffusion_exact(alpha, mu, omega, *, alpha22=None, phi=0.0, gas=None, zeta=None,
                    full_output=False, **grid):
    """D* of (3.26) from the l = 1 Chapman–Enskog equation (3.11) on the exact HCS (module
    docstring, (D)); arrays broadcast, one solve per point.

    full_output=True: dict of arrays dstar, gamma, tau_v (slowest l = 1 relaxation time, units
    1/ν0), status.  Status SLOW_RELAXATION keeps its value (τ_v > SLOW_TAU: hydrodynamics only
    after that many collision times); NO_CE_SOLUTION (no normal solution, on two grids) and EXACT_UNRESOLVED
    give NaN.  gas, zeta, grid: as for `solve_hcs` (gas and zeta for one gas only)."""
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    shape = al.shape
    out = {k: np.full(al.size, np.nan) for k in ("dstar", "gamma", "tau_v")}
    out["status"] = np.zeros(al.size, dtype=np.int8)
    for i, args in enumerate(zip(al.ravel(), mu_.ravel(), om.ravel(), al22.ravel(), ph.ravel())):
        r = _diffusion_point(*(float(v) for v in args), gas, zeta, grid)
        out["dstar"][i], out["gamma"][i], out["tau_v"][i], out["status"][i] = r.dstar, r.gamma, r.tau_v, r.status
    out = {k: _out(v.reshape(shape), scalar) for k, v in out.items()}
    return out if full_output else out["dstar"]


def temperature_ratio_exact(alpha, mu, omega, *, alpha22=None, phi=0.0, full_output=False, **options):
    """γ = T1/T from the exact HCS (`solve_hcs`), arrays broadcast: the hook for
    temperature_ratio(..., hcs_order="exact").  full_output: (gamma, status) arrays."""
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    gam = np.full(al.size, np.nan)
    st = np.zeros(al.size, dtype=np.int8)
    g = dict(DEFAULT_GRID, **{k: v for k, v in options.items() if k in DEFAULT_GRID})
    for i, args in enumerate(zip(al.ravel(), mu_.ravel(), om.ravel(), al22.ravel(), ph.ravel())):
        h = _hcs_point(*(float(v) for v in args), options.get("gas"), options.get("zeta"),
                       g["n"], g["m"], g["q"], g["scale"], g["cut"])
        gam[i], st[i] = h.gamma, h.status
    gam, st = _out(gam.reshape(al.shape), scalar), _out(st.reshape(al.shape), scalar)
    return (gam, st) if full_output else gam


def _impurity_c1(h):
    """c1 of the exact Φ1 by the paper's definition (c5), c1 = (8/15)(θ²⟨c⁴⟩ − 15/4) = 2 b2:
    twice its Sonine moment b2 (exact_gas.sonine_moments)."""
    from .exact_gas import sonine_moments
    return 2.0 * sonine_moments(h)[1][0]


def _result(alpha, mu, omega, alpha22, phi, sonine_corrections, grid, rtol=1e-6):
    """diffusion(..., order="exact", full_output=True): a `Result` (value D*, status, γ, the
    exact impurity c1 of (c5), the gas c2 = 2 a2 used, ζ*, τ_v, the estimated grid error;
    method "exact").  EXACT_UNRESOLVED (NaN) where the grid error estimate stays above rtol."""
    from .status import Result
    al, mu_, om, al22, ph, scalar = _inputs(alpha, mu, omega, alpha22, phi)
    shape = al.shape
    keys = ("dstar", "gamma", "c1", "c2", "zeta", "tau_v", "error")
    out = {k: np.full(al.size, np.nan) for k in keys}
    status = np.zeros(al.size, dtype=np.int8)
    for i, args in enumerate(zip(al.ravel(), mu_.ravel(), om.ravel(), al22.ravel(), ph.ravel())):
        args = tuple(float(v) for v in args)
        gas = None if sonine_corrections else (0.0, 0.0)
        zeta = None if sonine_corrections else float(kernels.chi22(args[4]) * kernels.zeta_star_dilute(args[3], 0.0))
        r = _diffusion_point(*args, gas, zeta, grid, rtol=rtol)
        status[i] = r.status
        out["dstar"][i], out["gamma"][i], out["tau_v"][i], out["error"][i] = r.dstar, r.gamma, r.tau_v, r.error
        out["c2"][i], out["zeta"][i] = 2 * r.hcs.ops["a2"], r.hcs.ops["zeta"]
        if r.hcs.status == OK:
            out["c1"][i] = _impurity_c1(r.hcs)
    o = {k: _out(v.reshape(shape), scalar) for k, v in out.items()}
    res = Result(o["dstar"], _out(status.reshape(shape), scalar), o["gamma"], o["c1"], o["c2"], o["zeta"])
    res.tau_v, res.method, res.error = o["tau_v"], "exact", o["error"]
    return res


# The check of `ordered_phase` needs the sign of Φ1''(0), not γ to 1e-6: the default grid
# without its ordered-phase and resolution refinements (those only on an unresolved check).
CHECK_GRID = dict(DEFAULT_GRID)


def _is_ordered(alpha, mu, omega, alpha22, phi):
    g = CHECK_GRID
    with np.errstate(under="ignore"):        # the exponential tail underflows harmlessly
        # the order-5 Sonine gas: this decides the sign of Φ1''(0), which the gas's tail hardly
        # moves, and a tail-resolved gas solve per new α22 would cost more than the check
        h = _hcs_point(alpha, mu, omega, alpha22, phi, "sonine", None, g["n"], g["m"], g["q"], g["scale"],
                       g["cut"], refine=0)
        if h.status != OK:
            h = _hcs_point(alpha, mu, omega, alpha22, phi, "sonine", None, g["n"], g["m"], g["q"], g["scale"],
                           g["cut"])
    return h.status == OK and h.curvature0() > 0


def ordered_phase(alpha, mu, omega, alpha22, phi, margin=1.0):
    """Boolean mask: the impurity is beyond the Santos–Dufty point (Φ1's maximum off c = 0,
    Φ1''(0) > 0 on the exact HCS).  Only points above `margin` × the Maxwellian estimate
    μ_c + 1 = χ12(1+α12)(1+ω)²/(√2 χ22 (1−α22²)) (issue 12) can be ordered: the exact μ_c lies
    between 1.026 and 1.92 × the estimate at every (α, ω) charted in benchmarks/bench_exact.py
    (results/mu_c.csv).
    Above ORDERED_SURE × the estimate (where the estimate is ≥ 1, the heavy-impurity regime it
    is made for) a point is taken as ordered without a solve; in between, one HCS solve decides,
    and points that share (α12, α22, ω, φ) and differ in μ (a scan) are ordered above one μ_c,
    so their boundary is found by bisection over the sorted μ's (log2 of their number of
    solves); arrays of equal shape."""
    al, mu_, om, al22, ph = (np.ravel(np.asarray(x, dtype=float)) for x in
                             np.broadcast_arrays(alpha, mu, omega, alpha22, phi))
    est = mu_c_estimate(al, al22, om, ph)
    sure = (est >= 1) & (mu_ > ORDERED_SURE * est)
    out = sure.copy()
    cand = np.nonzero((mu_ > margin * est) & ~sure)[0]
    groups = {}
    for i in cand:
        groups.setdefault((al[i], al22[i], om[i], ph[i]), []).append(i)
    for (a12, a22, w, p), idx in groups.items():
        idx = sorted(idx, key=lambda i: mu_[i])
        lo, hi = 0, len(idx)                 # first ordered position lies in [lo, hi]
        while lo < hi:
            mid = (lo + hi) // 2
            if _is_ordered(a12, float(mu_[idx[mid]]), w, a22, p):
                hi = mid
            else:
                lo = mid + 1
        out[idx[lo:]] = True
    return out.reshape(np.broadcast(alpha, mu, omega, alpha22, phi).shape)


def mu_c_estimate(alpha, alpha22, omega, phi=0.0):
    """The Maxwellian estimate of the Santos–Dufty point (issue 12): ν_a*(θ → ∞) = ζ*/2 with
    c1 = c2 = 0, i.e. μ_c + 1 = χ12 (1+α12)(1+ω)²/(√2 χ22 (1−α22²)) (inf in the elastic gas)."""
    al, al22, om, ph = (np.asarray(x, dtype=float) for x in (alpha, alpha22, omega, phi))
    with np.errstate(divide="ignore"):
        return kernels.chi12(ph, om) * (1 + al) * (1 + om) ** 2 / (
            math.sqrt(2) * kernels.chi22(ph) * (1 - al22**2)) - 1

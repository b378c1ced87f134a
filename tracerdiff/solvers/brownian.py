"""The heavy-intruder method: the Fokker–Planck (Brownian) limit of the tracer equations.

For a heavy impurity (a = (1 + α12)/(1 + μ) → 0) the Boltzmann–Lorentz operator of (2.16),
(3.11) becomes, at leading order of its Kramers–Moyal expansion, the Fokker–Planck operator
J_FP[f] = −∂·(A f) + ½ ∂∂:(B f) with the jump moments of the collision rule (derive/brownian.py,
emitted into generated/_brownian.py): A = −a c F(c) ĉ, B = a² [P 1 + c² R ĉĉ], full speed
dependence kept (Santos & Dufty, PRL 87, 254301 (2001); Brey, Ruiz-Montero & Cubero, PRE 60,
3150 (1999)).  The next order, −(1/3!)∂³·(M_3 f) + (1/4!)∂⁴·(M_4 f) (the third and fourth jump
moments, O(1/μ) relative), is added as a first-order perturbation (`solve`): relative error
O(1/μ²) (grid.KM_ERROR states the measured constant).

Hard disks (dim = 2): the same method in d = 2 with the disks' jump moments and radial forms
(derive/brownian2d.py, generated/_brownian_2d.py; rates per n2 σ12 v0): ∫Φ d^dc = S_d∫c^{d−1}Φ dc
(S_3 = 4π, S_2 = 2π), γ = (2μ/d)⟨c²⟩, D* = −(1/d)∫cΨ d^dc, the drift (ζ*/2)(d + c d/dc); the
next order is checked on a second grid (`BrownianResult.spread`, grid.heavy_alone).

HCS (l = 0).  (ζ*/2)∇·(cΦ) = s J_FP[Φ] has zero radial flux, a first-order equation solved by
quadrature: with B_zz = a²(P + c²R) and H(c) = 2F/a + (d − 1)R − ζ*/(s a²) (the emitted
zero-flux form, derive/brownian.py `zero_flux_form`),

    Φ ∝ G(c)/(P + c² R),   d ln G/dc = −c H(c)/(P + c² R).                              (Q)

H(0) > 0: Φ peaks at c = 0 (disordered); H(0) < 0: Φ is a shell at the root c_s of H (the
Santos–Dufty ordered phase, width ~ (c_s H'(c_s)/(P + c_s²R))^{-1/2} ~ μ^{-1/2}).
γ = (2μ/d)⟨c²⟩.

Diffusion (l = 1).  L1 Ψ = c Φ with L1 = s J_FP,1 − (ζ*/2)(d + c d/dc), J_FP,1 the l = 1 radial
Fokker–Planck operator; solved for χ = Ψ/Φ (smooth where Φ is a narrow Gaussian or shell) by
collocation on a grid resolving Φ (a `SinhMap` at the shell in the ordered phase), no boundary
rows: the weighted operator maps polynomials to polynomials (Hermite-like), so the decaying
solution is the one represented.  D* = −(4π/3)∫c³ Φ χ dc (disks: −π∫c²Φχ dc); τ_v = −1/λ, λ
the slowest eigenvalue (at Fokker–Planck order, confirmed on coarser grids where λ ≥ 0:
`_confirmed_slowest`).

Next order.  With δJ = J_3 + J_4, Φ = Φ_FP (1 + χ1) and Ψ = Φ_FP (χ + ψ1) to first order:
L0 χ1 = −s δJ[Φ_FP]/Φ_FP with ∫Φ_FP χ1 = 0, and L1 ψ1 = c χ1 − s δJ_1[Φ_FP χ]/Φ_FP (the χ-forms
of the Fokker–Planck operators), δJ by the radial forms of derive/brownian.py with the
derivatives of Φ_FP as Φ^{(k)}/Φ from those of ln Φ_FP (smooth: no dynamic range).
"""
from dataclasses import dataclass, field
from functools import lru_cache
import math

import numpy as np

from generated import _brownian as fp
from generated import _brownian_2d as fp2

from ..numerics.bessel import i01e
from ..numerics.special import erf
from ..numerics.collocation import gauss_legendre, sinh_grid
from ..numerics.laurent import (ASYMPTOTIC_SWITCH_2D, asymptotic_coefficients, closed_coefficients,
                                inverse_power_sum, laurent_sum, piecewise, power_rows)
from ..status import NO_CE_SOLUTION, OK, REASONS, SLOW_RELAXATION

SERIES_SWITCH = 2.0        # derive/brownian.py: Taylor polynomials below this speed, closed forms above
DROP = 80.0                # the speed range: where ln Φ has fallen this many e-folds below its maximum
SLOW_TAU = 100.0           # as the grid solver: τ_v above this many 1/ν0 is SLOW_RELAXATION
DEFAULT_N = 48
SPLIT = 64                 # `shell`: the root bracket narrowed this many-fold by one evaluation ...
MAX_NEWTON = 60            # ... then Newton steps (bisection where a step leaves the bracket) at most
MARCH = 16                 # `shell`: the range's steps per evaluation
BRACKET_BATCH = 8          # `shell`: the bracket's doublings 1, 2, 4, … evaluated this many at once ...
BRACKET_MAX = 40           # ... up to 2^39 (beyond 1e12 no shell)
# disks: the next order on n = DEFAULT_N_2D nodes, checked on n − N_CHECK_2D (`BrownianResult.spread`):
# where Φ_FP is a shell whose inner side reaches c = 0 (α = 0.7, μ = 30, ω = 1) the correction
# converges slowly in n (D*_KM = 27194, 3948, 3085 at n = 48, 64, 80; D*_FP 4156.2 on all), elsewhere
# to 1e-6 by n = 48
DEFAULT_N_2D = 80
N_CHECK_2D = 16
MIN_N = 24            # the coarsest grid of the eigenvalue confirmation (`_confirmed_slowest`)
RETRY_N = 8           # `_solve`: the nodes added where a node set's collocation matrices are singular
N_CHECK = 16          # spheres: the next order checked on n + N_CHECK nodes where it answers (`checked_spread`)


def _kernels(dim):
    """The emitted module of the heavy-intruder limit in `dim` dimensions."""
    if dim == 3:
        return fp
    if dim == 2:
        return fp2
    raise ValueError(f"dim must be 2 or 3, not {dim!r}")


def moments(c, gas, dim=3):
    """(F, F', P, P', P'', R, R', R'') at the speeds c (array (8, c.size)): the Taylor
    polynomials below SERIES_SWITCH, the closed forms above (where they do not cancel); dim = 2:
    hard disks (generated/_brownian_2d.py, closed forms in e^{-z}I0(z), e^{-z}I1(z), z = c²/2)."""
    return _series_or_closed(c, gas, dim, 8, "moments")


@lru_cache(maxsize=64)
def _taylor_coefficients(name, gas, dim, rows):
    """The emitted Taylor coefficients `name` of the gas (a2, …, a5), f = E(t) + c O(t), t = c²
    (derive/brownian.py `series_coefficients_kernel`), once per gas, as (C, odd, S): the nonzero
    parts (E or O of a function) as rows of C, whether each is odd, and the 0/1 matrix S that sums
    them into the functions (each of these functions is even or odd: half the Horner work)."""
    co = np.array(getattr(_kernels(dim), name)(*gas), dtype=float).reshape(rows, 2, -1)
    part = np.argwhere(np.any(co != 0.0, axis=2))                   # (function, parity) pairs
    S = np.zeros((rows, len(part)))
    S[part[:, 0], np.arange(len(part))] = 1.0
    return co[part[:, 0], part[:, 1]], part[:, 1].astype(bool), S


def _taylor(c, coefficients):
    """The polynomials of `_taylor_coefficients` at the speeds c (array (rows, c.size)): one matrix
    product of the coefficients over the powers 1, t, …, t^{K−1} of t = c² (a Horner pass of K
    steps cost ~70 µs of array calls even for one speed, the Newton steps of `shell`; the rounding
    is the same order, Σ|a_k| t^k ε, t < SERIES_SWITCH²)."""
    C, odd, S = coefficients
    acc = C @ power_rows(c * c, C.shape[1])
    acc[odd] *= c
    return S @ acc


# the emitted coefficient kernels per family of functions: (Taylor, closed, disks' large-c)
_FAMILIES = {"moments": ("moments_series_coefficients", "moments_closed_coefficients", "moments_asymptotic_coefficients"),
             "km": ("km_series_coefficients", "km_closed_coefficients", "km_asymptotic_coefficients")}


def _series_or_closed(c, gas, dim, rows, family):
    """The emitted functions of `family` at the speeds c (array (rows, c.size)): the Taylor
    polynomials below SERIES_SWITCH, the closed forms above, which take the special functions of
    their dimension (erf(c), e^{-c²}; disks e^{-z}I0(z), e^{-z}I1(z), z = c²/2), and for disks
    from ASYMPTOTIC_SWITCH_2D on their large-c expansions (where the closed forms cancel)."""
    series, closed, asymptotic = _FAMILIES[family]
    g = tuple(float(x) for x in gas)

    def taylor(x):
        return _taylor(x, _taylor_coefficients(series, g, dim, rows))

    def closed_form(x):
        with np.errstate(under="ignore"):
            special = (erf(x), np.exp(-x * x)) if dim == 3 else i01e(0.5 * x * x)
        return laurent_sum(x, special, closed_coefficients(getattr(_kernels(dim), closed), g, rows))

    if dim == 3:
        return piecewise(c, (SERIES_SWITCH,), (taylor, closed_form), rows)

    def large(x):
        return inverse_power_sum(x, asymptotic_coefficients(getattr(fp2, asymptotic), g, rows))

    return piecewise(c, (SERIES_SWITCH, ASYMPTOTIC_SWITCH_2D), (taylor, closed_form, large), rows)


def zero_flux(c, a, s, zeta, M, dim=3):
    """(B, B', B'', H, H') of (Q) at the speeds c from the moment values M (the emitted
    zero-flux form: H = HF/a + HR − ζ*/(s a²))."""
    B, dB, d2B, HF, dHF, HR, dHR = np.broadcast_arrays(*_kernels(dim).zero_flux(c, *M))
    return B, dB, d2B, HF / a + HR - zeta / (s * a * a), dHF / a + dHR


def km_functions(c, gas, dim=3):
    """(T1, T2, N1, U2, U3) at the speeds c (array (5, c.size)): the third and fourth jump
    moments (derive/brownian.py; dim = 2: derive/brownian2d.py), Taylor polynomials below
    SERIES_SWITCH, closed forms above."""
    return _series_or_closed(c, gas, dim, 5, "km")


_KM_SLOTS = (("p", 4, 0, 3), ("q", 4, 1, 3), ("u", 5, 2, 4), ("v", 5, 3, 4), ("w", 5, 4, 4))


def _km_rows():
    """The emitted operator row of (derivative order k, slot) in one l's 23 rows of `km_operators`
    (23, a zero row, beyond a slot's order)."""
    rows = np.full((5, len(_KM_SLOTS)), 23)
    start = 0
    for slot, (_, nk, _, _) in enumerate(_KM_SLOTS):
        rows[:nk, slot] = start + np.arange(nk)
        start += nk
    return rows


_KM_ROWS = _km_rows()
_KM_FUNCTION = np.array([fi for _, _, fi, _ in _KM_SLOTS])
_KM_THIRD = np.array([order == 3 for _, _, _, order in _KM_SLOTS])


def _km_over_phi(ops, c, D1, T, chi, y, a):
    """(J_3 + J_4)[Φ χ]/Φ at the nodes (per unit s): the radial forms of derive/brownian.py on
    p = T1 Φχ, …, the k-th derivative of (T χ Φ) over Φ by Leibniz from the derivatives of T χ
    (collocation) and y_j = Φ^{(j)}/Φ — all five slots at once; ops the 23 operator rows of l
    (`km_operators` at c, rows 23 l … 23 l + 22)."""
    der = [T[_KM_FUNCTION] * chi]                                     # (slot, node)
    for _ in range(4):
        der.append(der[-1] @ D1.T)
    leibniz = np.zeros((5,) + der[0].shape)                           # (k, slot, node)
    for k in range(5):
        for j in range(k + 1):
            leibniz[k] += math.comb(k, j) * der[k - j] * y[j]
    weights = np.vstack([ops, np.zeros((1, c.size))])[_KM_ROWS]      # (k, slot, node), 0 beyond a slot's order
    pref = np.where(_KM_THIRD, a**3 / 6, a**4 / 24)
    return np.einsum("ksn,ksn,s->n", weights, leibniz, pref)


def _h(c, a, s, zeta, gas, dim=3):
    """d ln G/dc of (Q) and H(c)."""
    B, _, _, H, _ = zero_flux(c, a, s, zeta, moments(c, gas, dim), dim)
    return -c * H / B, H


def _h_newton(c, a, s, zeta, gas, dim=3):
    """(H, H', κ) at the speeds c: H of (Q), its derivative, and κ = −(d ln G/dc)' =
    (H + c H')/B − c H B'/B² (the curvature of ln G, 1/width² at a root of H)."""
    B, dB, _, H, dH = zero_flux(c, a, s, zeta, moments(c, gas, dim), dim)
    return H, dH, (H + c * dH) / B - c * H * dB / (B * B)


@dataclass
class BrownianResult:
    """γ, D*, τ_v and status of the Fokker–Planck limit at one point, with its grid."""
    gamma: float
    dstar: float
    tau_v: float
    status: int
    ordered: bool
    shell: float              # the speed of the maximum of Φ (0 in the disordered phase)
    width: float              # its width (the Gaussian width of ln Φ at the maximum)
    c_lo: float               # the speed range where ln Φ is within DROP of its maximum
    c_hi: float
    c: np.ndarray = field(repr=False, default=None)
    phi1: np.ndarray = field(repr=False, default=None)
    grid: object = field(repr=False, default=None)
    gamma_fp: float = np.nan  # the Fokker–Planck order alone (γ and D* include the next order)
    dstar_fp: float = np.nan
    spread: float = 0.0       # disks: the next order's relative change from n − N_CHECK_2D nodes to n
    inputs: tuple = field(repr=False, default=None)   # spheres: (alpha, mu, scale, gas, zeta, n, where) for `checked_spread`

    @property
    def reason(self):
        return REASONS[self.status]

    def checked_spread(self):
        """Spheres: the relative change of γ and the resummed D* from n to n + N_CHECK nodes, solved
        on first use and kept (the next order's collocation error has a tail: at α = 0.62,
        μ = 83.3, ω = 3.57, μ²(D*/D* − 1) = 2.9 at n = 48, 0.04 at n = 64, 80); disks: `spread`."""
        if self.inputs is not None:
            alpha, mu, scale, gas, zeta, n, where = self.inputs
            self.inputs = None
            other = _solve(alpha, mu, scale, gas, zeta, n + N_CHECK, 3, where, slowest_mode=False)
            with np.errstate(invalid="ignore", divide="ignore"):
                s = max(abs(other.gamma / self.gamma - 1), abs(other.dstar_resummed / self.dstar_resummed - 1))
            self.spread = float(s) if np.isfinite(s) else np.inf
        return self.spread

    @property
    def correction(self):
        """ε = D*/D*_FP − 1: the next order's relative correction of D* (NaN without a D*)."""
        return self.dstar / self.dstar_fp - 1.0 if self.dstar_fp > 0 else np.nan

    @property
    def dstar_resummed(self):
        """D* with the next order resummed, D*_FP/(1 − ε) ([0/1] Padé in ε = `correction`): the
        first-order perturbation D*_FP(1 + ε) is the linear term of 1/(1 − ε).  Beyond the
        Santos–Dufty point D* is carried by the slowest l = 1 mode, D* ∝ 1/|λ|, and the next order
        moves λ: the linear form misses the geometric rest, whose leading term is −ε², ≈ −(2/μ)²
        there (its measured error, μ²(D*_KM/D* − 1) ≈ −2 … −7.5, is that term).  NaN where ε ≥ 1
        (no pole-free resummation)."""
        eps = self.correction
        return self.dstar_fp / (1.0 - eps) if eps < 1.0 else np.nan


def peak(alpha, mu, scale, gas, zeta, dim=3):
    """(c_peak, width) of (Q): the speed of the maximum of Φ (0 in the disordered phase, H(0) > 0;
    else the root of H) and its width (the curvature of ln G there; NaN at the transition, where
    the peak at 0 is quartic) — `shell` without the speed range."""
    a = (1.0 + alpha) / (1.0 + mu)
    s = scale
    H0, _, kappa = (v[0] for v in _h_newton(np.array([0.0]), a, s, zeta, gas, dim))
    c_peak = 0.0
    if H0 < 0:
        # the root of H: H grows with c (the friction rate of a faster impurity is larger).
        # Bracketed by doubling, narrowed SPLIT-fold by one vectorized evaluation, then Newton
        # steps in the bracket (H' emitted with H; a step leaving the bracket bisects): ~4
        # evaluations where bisection in SPLIT-fold rounds took ~9 to the same 4 ulp
        lo, hi = 0.0, None
        for k0 in range(0, BRACKET_MAX, BRACKET_BATCH):      # the doublings, a batch per evaluation
            cand = 2.0 ** np.arange(k0, min(k0 + BRACKET_BATCH, BRACKET_MAX))
            neg = _h(cand, a, s, zeta, gas, dim)[1] < 0
            if not neg.all():
                j = int(np.argmin(neg))                       # the first doubling with H ≥ 0
                lo, hi = (cand[j - 1] if j else lo), cand[j]
                break
            lo = cand[-1]
        if hi is None:
            raise ArithmeticError("no shell speed below 1e12 thermal speeds of the gas")
        cs = np.linspace(lo, hi, SPLIT + 1)[1:-1]
        k = int(np.count_nonzero(_h(cs, a, s, zeta, gas, dim)[1] < 0))   # H increases: negatives first
        lo, hi = (cs[k - 1] if k else lo), (cs[k] if k < cs.size else hi)
        c_peak = 0.5 * (lo + hi)
        for _ in range(MAX_NEWTON):
            H, dH, kappa = (float(v[0]) for v in _h_newton(np.array([c_peak]), a, s, zeta, gas, dim))
            if H < 0:
                lo = c_peak
            else:
                hi = c_peak
            step = H / dH if dH > 0 else math.inf
            if abs(step) <= 4 * np.finfo(float).eps * c_peak or hi - lo <= 4 * np.finfo(float).eps * hi:
                break
            nxt = c_peak - step
            c_peak = nxt if lo < nxt < hi else 0.5 * (lo + hi)
        # width: the curvature of ln G at the peak (κ of the last evaluation, at c_peak)
        width = 1 / math.sqrt(max(kappa, 1e-300))
    else:
        # at c = 0, κ = H(0)/B(0); at the transition (κ → 0) the peak is quartic: the range's scale
        width = 1 / math.sqrt(kappa) if kappa > 1e-8 else np.nan
    return c_peak, width


def shell(alpha, mu, scale, gas, zeta, dim=3):
    """(c_peak, width, c_lo, c_hi): the maximum of Φ of (Q), its width (`peak`) and the speed range
    where ln Φ is within DROP of its maximum, from (Q) on a fine trial grid (positions only); dim = 2:
    hard disks."""
    a = (1.0 + alpha) / (1.0 + mu)
    s = scale
    c_peak, width = peak(alpha, mu, scale, gas, zeta, dim)
    # range: ln G away from the peak in steps of a fraction of the local scale, growing 1.25×,
    # until it has fallen by DROP: MARCH steps at once per evaluation (8 Gauss points each)
    step0 = width if np.isfinite(width) else 0.05
    t, w, _ = gauss_legendre(8)

    def march(direction):
        cc, lg, step = c_peak, 0.0, step0 / 4
        while True:
            steps = step * 1.25 ** np.arange(MARCH)
            ends = cc + direction * np.cumsum(steps)
            starts = np.concatenate(([cc], ends[:-1]))
            if direction < 0 and ends[-1] <= 0:
                keep = ends > 0
                if not keep.any():
                    return 0.0
                ends, starts = ends[keep], starts[keep]
            pts = starts[:, None] + (ends - starts)[:, None] * t
            piece = (_h(pts.ravel(), a, s, zeta, gas, dim)[0].reshape(pts.shape) @ w) * (ends - starts)
            run = lg + np.cumsum(piece)
            below = np.nonzero(run <= -DROP)[0]
            if below.size:
                return float(ends[below[0]])
            if direction < 0 and ends.size < MARCH:
                return 0.0                          # reached c = 0 first
            cc, lg, step = float(ends[-1]), float(run[-1]), step * 1.25 ** MARCH
    c_hi = march(+1)
    c_lo = march(-1) if c_peak > 0 else 0.0
    if not np.isfinite(width):
        width = c_hi / 10
    return c_peak, width, c_lo, c_hi


LN_G_POINTS = 8            # `_ln_g`: Gauss–Legendre points per interval between nodes


def _ln_g(c, c_peak, a, s, zeta, gas, dim):
    """ln G of (Q) at the (ascending) nodes c, 0 at the peak: d ln G/dc integrated outward from the
    peak over the intervals between successive nodes (LN_G_POINTS Gauss–Legendre points each, summed
    in order), one evaluation of the integrand for all of them — a third of the points that one
    rule of 24 per node from the peak took (at n = 48: 384 against 1152; γ, D* the same to ~1e-13)."""
    k = int(np.searchsorted(c, c_peak))          # c[:k] < c_peak <= c[k:]
    right, none = c.size - k, np.zeros(0)
    starts = np.concatenate(([c_peak], c[k:-1]) if right else (none,)), np.concatenate(([c_peak], c[k - 1:0:-1]) if k else (none,))
    starts = np.concatenate(starts)
    ends = np.concatenate((c[k:], c[k - 1::-1] if k else none))
    t, w, _ = gauss_legendre(LN_G_POINTS)
    span = ends - starts
    hv = _h((starts[:, None] + span[:, None] * t).ravel(), a, s, zeta, gas, dim)[0].reshape(span.size, t.size)
    piece = (hv @ w) * span
    lnG = np.empty(c.size)
    lnG[k:] = np.cumsum(piece[:right])
    if k:
        lnG[k - 1::-1] = np.cumsum(piece[right:])
    return lnG


def _fp_order(alpha, mu, scale, gas, zeta, n, dim, where):
    """The Fokker–Planck order on n collocation speeds placed by `where` = `shell`: a dict of the
    grid, Φ_FP, (ln Φ)' and its derivative, the moment values, the radial operators, the l = 1
    χ-operator L, χ, γ and D*."""
    a = (1.0 + alpha) / (1.0 + mu)
    s = scale
    kern = _kernels(dim)
    c_peak, width, c_lo, c_hi = where
    if c_peak > 0:
        grid = sinh_grid(n, c_peak, width, c_lo, c_hi)
    else:
        grid = sinh_grid(n, 0.0, c_hi / 2, 0.0, c_hi)
    c = grid.c
    lnG = _ln_g(c, c_peak, a, s, zeta, gas, dim)
    M = moments(c, gas, dim)
    B, dB, d2B, H, dH = zero_flux(c, a, s, zeta, M, dim)
    phi = np.exp(lnG - lnG.max()) / B
    norm = _SPHERE[dim] * grid.weight * c**(dim - 1)
    phi /= norm @ phi
    gamma = 2 * mu / dim * float(norm @ (c**2 * phi))
    # g = (ln Φ)', g' from (Q)
    h = -c * H / B
    dh = -(H + c * dH) / B + c * H * dB / B**2
    g = h - dB / B
    dg = dh - (d2B / B - (dB / B) ** 2)
    k = np.array(np.broadcast_arrays(*kern.fp_operators(c, *M)))   # (12, n)
    l1 = k[6:]
    # the cooling drift (ζ*/2)(d + c d/dc)
    K2 = s * (a * l1[0] + a * a * l1[3])
    K1 = s * (a * l1[1] + a * a * l1[4]) - 0.5 * zeta * c
    K0 = s * (a * l1[2] + a * a * l1[5]) - 0.5 * dim * zeta
    D1 = grid.ddc
    D2 = D1 @ D1
    L = (K2[:, None] * (D2 + 2 * g[:, None] * D1 + np.diag(dg + g * g))
         + K1[:, None] * (D1 + np.diag(g)) + np.diag(K0))
    chi = np.linalg.solve(L, c)
    dstar = _dstar(grid, phi * chi, dim)
    return dict(grid=grid, c=c, phi=phi, norm=norm, gamma=gamma, g=g, dg=dg, M=M, k=k, L=L, chi=chi,
                dstar=dstar, D1=D1, D2=D2)


_SPHERE = {3: 4 * np.pi, 2: 2 * np.pi}     # ∫ d^dc = S_d ∫ c^{d−1} dc


def _dstar(grid, psi, dim):
    """D* = −(1/d) ∫ c Ψ d^dc of an l = 1 solution Ψ (Φχ) at the grid's speeds."""
    return -_SPHERE[dim] / dim * float(grid.weight @ (grid.c**dim * psi))


def _slowest(L):
    """The largest real part of the eigenvalues of L."""
    ev = np.linalg.eigvals(L)
    return float(ev[np.argmax(ev.real)].real)


def _confirmed_slowest(lam, alpha, mu, scale, gas, zeta, n, dim, where):
    """The slowest l = 1 eigenvalue, confirmed where the first grid has λ ≥ 0.  The χ-operator is
    far from normal in the algebraic tail of Φ_FP (B ~ c³, (ln Φ)' ~ −1/(a c)), and its dense
    eigenvalues there are ill-conditioned: spurious modes with Re λ > 0 that grow fast with n
    (disks at α = 1, μ = 30: λ = 1.7, 17, 55 at n = 48, 56, 64, while n = 32, 40 give −0.1164 and
    D* agrees to 1e-9 on all of them).  So λ ≥ 0 stands only where two successive coarser
    grids (n − 8, n − 16, …, down to MIN_N) agree on it; a negative λ that two successive
    coarser grids agree on replaces it."""
    if lam < 0:
        return lam
    prev = lam
    for m in range(n - 8, MIN_N - 1, -8):
        cur = _slowest(_fp_order(alpha, mu, scale, gas, zeta, m, dim, where)["L"])
        if abs(cur - prev) <= 1e-6 * max(abs(cur), 1e-3):
            return cur
        prev = cur
    return lam


def solve(alpha, mu, scale, gas, zeta, n=None, dim=3):
    """The Fokker–Planck limit at one point: `BrownianResult`.  scale = χ12 (σ12/σ2)^{d−1}, gas =
    (a2, …, a5) and ζ* (with χ22) of the background, n collocation speeds (DEFAULT_N; disks:
    DEFAULT_N_2D, and the next order's `spread` against n − N_CHECK_2D; spheres: against n + N_CHECK
    on demand, `checked_spread`); dim = 2: hard disks
    (generated/_brownian_2d.py)."""
    _kernels(dim)
    where = shell(alpha, mu, scale, gas, zeta, dim)
    if dim == 3:
        n = DEFAULT_N if n is None else n
        out = _solve(alpha, mu, scale, gas, zeta, n, dim, where)
        out.inputs = (alpha, mu, scale, gas, zeta, n, where)
        return out
    n = DEFAULT_N_2D if n is None else n
    fine = _solve(alpha, mu, scale, gas, zeta, n, dim, where)
    coarse = _solve(alpha, mu, scale, gas, zeta, n - N_CHECK_2D, dim, where)
    with np.errstate(invalid="ignore", divide="ignore"):
        fine.spread = float(max(abs(coarse.gamma / fine.gamma - 1),
                                abs(coarse.dstar_resummed / fine.dstar_resummed - 1)))
    if not np.isfinite(fine.spread):
        fine.spread = np.inf
    return fine


def _solve(alpha, mu, scale, gas, zeta, n, dim, where, slowest_mode=True):
    """`solve` on n collocation speeds placed by `where` (`shell`); on n + RETRY_N where the
    collocation matrices of n are singular (an accident of the node set: at α = 0.815, μ = 25.8,
    ω = 5.84 the next order's L0 at n = 64, while n = 56, 72 agree to 1e-10).  slowest_mode=False:
    γ and D* alone (τ_v NaN, the status from D*), for a second grid that checks them."""
    try:
        return _solve_on(alpha, mu, scale, gas, zeta, n, dim, where, slowest_mode)
    except np.linalg.LinAlgError:
        return _solve_on(alpha, mu, scale, gas, zeta, n + RETRY_N, dim, where, slowest_mode)


def _solve_on(alpha, mu, scale, gas, zeta, n, dim, where, slowest_mode=True):
    """`_solve` on exactly n nodes (LinAlgError where a collocation matrix is singular)."""
    a = (1.0 + alpha) / (1.0 + mu)
    s = scale
    c_peak, width, c_lo, c_hi = where
    ordered = c_peak > 0
    o = _fp_order(alpha, mu, scale, gas, zeta, n, dim, where)
    grid, c, phi, norm, gamma, g, dg, M, k, L, chi, dstar, D1, D2 = (
        o[x] for x in ("grid", "c", "phi", "norm", "gamma", "g", "dg", "M", "k", "L", "chi", "dstar", "D1", "D2"))
    if slowest_mode:
        lam = _confirmed_slowest(_slowest(L), alpha, mu, scale, gas, zeta, n, dim, where)
        tau = -1.0 / lam if lam < 0 else np.inf
    else:
        lam, tau = -np.inf, np.nan
    # the next Kramers–Moyal order, as a first-order perturbation: L0 χ1 = −s (J3 + J4)[Φ]/Φ
    # with ∫Φ χ1 = 0, then L1 ψ1 = c χ1 − s (J3 + J4)_{l=1}[Φ χ]/Φ (χ-forms as above)
    g3 = D1 @ dg
    g4 = D1 @ g3
    y = [np.ones_like(c), g, g * g + dg, g**3 + 3 * g * dg + g3,
         g**4 + 6 * g * g * dg + 4 * g * g3 + 3 * dg * dg + g4]
    T = km_functions(c, gas, dim)
    l0 = k[:6]
    K2_0 = s * (a * l0[0] + a * a * l0[3])
    K1_0 = s * (a * l0[1] + a * a * l0[4]) - 0.5 * zeta * c
    K0_0 = s * (a * l0[2] + a * a * l0[5]) - 0.5 * dim * zeta
    L0 = (K2_0[:, None] * (D2 + 2 * g[:, None] * D1 + np.diag(dg + g * g))
          + K1_0[:, None] * (D1 + np.diag(g)) + np.diag(K0_0))
    ops = np.array(np.broadcast_arrays(*_kernels(dim).km_operators(c)))     # both l at once
    rhs0 = -s * _km_over_phi(ops[:23], c, D1, T, np.ones_like(c), y, a)
    kk = int(np.argmax(phi))
    L0[kk] = norm * phi
    rhs0[kk] = 0.0
    chi1 = np.linalg.solve(L0, rhs0)
    gamma1 = 2 * mu / dim * float(norm @ (c**2 * phi * chi1))
    rhs1 = c * chi1 - s * _km_over_phi(ops[23:46], c, D1, T, chi, y, a)
    psi1 = np.linalg.solve(L, rhs1)
    dstar1 = _dstar(grid, phi * psi1, dim)
    return _result(gamma + gamma1, dstar + dstar1, tau, lam, ordered, c_peak, width, c_lo, c_hi,
                   c, phi * (1 + chi1), grid, gamma, dstar)


def _result(gamma, dstar, tau, lam, ordered, c_peak, width, c_lo, c_hi, c, phi, grid, gamma_fp, dstar_fp):
    """The `BrownianResult` with its status from the slowest l = 1 eigenvalue λ (at
    Fokker–Planck order) and D*."""
    status = OK
    if not lam < 0 or not dstar_fp > 0:
        status, dstar, dstar_fp = NO_CE_SOLUTION, np.nan, np.nan
    elif tau > SLOW_TAU:
        status = SLOW_RELAXATION
    return BrownianResult(gamma, dstar, tau, status, ordered, c_peak, width, c_lo, c_hi, c, phi, grid,
                          gamma_fp, dstar_fp)

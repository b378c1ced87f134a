"""The tail-resolving grid solver: the impurity HCS Φ1 and the l = 1 Chapman–Enskog equation on a
mapped speed grid, for a given gas background (no Sonine truncation of the impurity).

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
nodes per side) on that support, Φ1 interpolated there; the u integral of K_l on the interval
where |w(u)| ≤ W, in two pieces split at the peak u_c of the gas Gaussian, by Gauss–Legendre in
ln u (Q nodes), or, outside 1/2 ≤ a ≤ 3/2 and where a piece holds the Gaussian whole, by a
12-point half-range Gauss–Hermite rule in the variable whose Gaussian it is (`_gauss_pieces`:
~100× the accuracy of 12 Legendre nodes there, so Q = 16 instead of 24).  The integrand is
F(w(u)) (f_l + h_l u²) for both l (derive/freegas.py `gain_factored`), F evaluated in place.
Everything converges spectrally (see benchmarks/bench_exact.py for the refinement table;
benchmarks/bench_exact_speed.py for the cost).

Hard disks (dim = 2).  The same solver in d = 2 (f1 = n1 v0^{-2} Φ1, rates over ν0 = n2 σ2 v0,
s = χ12 σ12/σ2): −ζT∂T acts on v0^{-d}F(v/v0) as (ζ/2)(d + c d/dc), so the drift of (H) and (D)
is (ζ*/2)(2 + c d/dc); ∫Φ1 d²c = 2π∫cΦ1 dc = 1; γ = T1/T = m1⟨v²⟩/(2T) = μ⟨c²⟩ (= (2μ/d)⟨c²⟩);
with 𝒜 = n2 ν0^{-1} v0^{-(d−1)} Ψ(c) ĉ the flux ∫v f1^(1) d^dv = −D∇n1 gives D* = n2 σ2^{d−1} D/v0
= −(1/d)∫ c Ψ d^dc, i.e. −(4π/3)∫c³Ψ dc (d = 3, (3.26)) and −π∫c²Ψ dc (d = 2); the l = 1 part is
cos φ (K_1 the cos θ harmonic).  The kernel is generated/_freegas_2d.py (derive/freegas2d.py,
per dθ: `_angular_integrals_2d`, ν(c) in e^{-z}I0, e^{-z}I1), on a disk gas in L_k^(0) (the
tail-resolved one of gas_fixed_point.py, or the order-5 Sonine one, `sonine_background`: exact.py).
The heavy-intruder path below works for disks too (derive/brownian2d.py: the Fokker–Planck order
places the grids; alone, with the next order, its error is KM_ERROR_2D/μ², `heavy_alone`).

Heavy impurities (a < HEAVY_A).  Where these grids do not resolve Φ1 (μ ≳ 100: the net collision
term is an O(a) difference of gain and loss, and beyond the Santos–Dufty point Φ1 is a shell of
width ~μ^{-1/2} at speeds of the gas thermal speed), the heavy-intruder method (brownian.py:
the Kramers–Moyal expansion to the order after Fokker–Planck) places the grid, a sinh map at
its shell (`heavy_hcs`), or answers alone where its O(1/μ²) error is within the tolerance
(`heavy_diffusion`); below GRID_SKIP_A the regular grids are not tried first.  benchmarks/bench_heavy.py prints the overlap between the two.
"""
from dataclasses import dataclass, field
from functools import lru_cache
import math

import numpy as np

from generated import _freegas as fg
from generated import _freegas_2d as fg2
from generated import _hcs_tables as _H
from generated import _hcs_tables_2d as _H2
from generated import _kernels as kernels

from ..numerics.bessel import i01e
from ..numerics.special import erf
from ..numerics.laurent import ASYMPTOTIC_SWITCH_2D, asymptotic_coefficients, inverse_power_sum, piecewise
from ..numerics.collocation import (Grid, contract_interpolation, differentiation_matrix, gauss_legendre,
                                    gauss_laguerre, half_range_hermite, interpolation_matrix, mapped_grid,
                                    sinh_grid)
from ..status import ABOVE_RTOL, EXACT_UNRESOLVED, KEEPS_VALUE, NO_CE_SOLUTION, OK, REASONS, SLOW_RELAXATION
from ..validate import kernels_of
from . import brownian, hcs_sonine
from .hcs_sonine import HCS_MAX
from .maxwellian import thermal_speed

GAS_K = HCS_MAX            # the kernel's background f_M[1 + a2 S2 + … + a_K S_K] (derive/freegas.py)
W_CUT = 7.0                # |w| cut of the gas marginal: e^{-49} ≈ 5e-22
SLOW_TAU = 100.0           # τ_v above this many 1/ν0: diffusion sets in only after hundreds of collisions
CUT = 10.0                 # the speed range ends at CUT impurity thermal speeds √(γ/μ)
# n speed nodes, m c' nodes per side, q u nodes per piece (None: `default_q`: 12, or Q_WIDE for heavier
# impurities, a < 1/2, whose net collision term is an O(a²) difference of the gain and the
# loss, and for light ones, a > 3/2, whose u range is long: there the Gauss–Hermite pieces take
# the narrow Gaussians and 16 Legendre nodes do the rest as well as 24 did alone), scale = map
# length L over the thermal speed, cut = speed range in thermal speeds.
Q_WIDE = 16
Q_WIDE_MAX = 24         # refinements outside 1/2 ≤ a ≤ 3/2 refine q up to this (`_finer_q`)
Q_ORDERED = 24             # q of ORDERED_GRID within 1/2 ≤ a ≤ 3/2 and for disks (else Q_WIDE), of disks outside
# disks, light side: 16 Gauss–Legendre nodes per θ piece do for 3/2 < a ≤ LIGHT_A_2D (errors of γ
# and D* against q = 64 ≤ 4e-10 at n = 40, 52, α = 0.6 … 1, μ ≥ 1e-3, ω = 0.1, 10; 3e-9 at
# a = 1.77, 1e-7 at a = 1.9: beyond, Q_ORDERED); heavier than 1/2, Q_ORDERED (q = 16: ~1e-6)
LIGHT_A_2D = 1.7
DEFAULT_GRID = dict(n=40, m=24, q=None, scale=2.5, cut=CUT)
# Resolution: a grid resolves Φ1 where its tail at the last node and its most negative value are
# below RESOLUTION of the peak.  From rtol COARSE_RTOL on (n, m not given, a ≥ HEAVY_A: heavier
# impurities' coarse grids mostly do not resolve, one grid more) the first grid is COARSE_GRID, and on grids coarser than DEFAULT_GRID the check is RESOLUTION_RTOL × rtol: such a
# grid is judged by the two-grid estimate, not by collocation noise of ~1e-6 of the peak where Φ1
# is ~0, which fails most n = 28 grids at 1e-8 (where it does not resolve, the default grid and its
# refinements follow, as without it).  Not on the finer grids: in the ordered phase a relaxed check
# there accepted pairs whose difference understated the error (α = 0.089, μ = 11.0, ω = 0.108:
# n = 78, 101 differ by 2.9e-4, 6.2e-4 from the converged answer).
RESOLUTION = 1e-8
RESOLUTION_RTOL = 1e-2
COARSE_RTOL = 1e-3
COARSE_GRID = dict(n=28, m=16)
ORDERED_GRID = dict(n=56, m=32, q=Q_ORDERED)   # the default where Φ1''(0) > 0 (ordered phase)
REFINE = 3                 # on EXACT_UNRESOLVED (and on no normal solution, to confirm it): up to this many retries on a 1.4× finer grid (n = 40 → 109; the deep ordered phase, α = 0.9, μ = 60, needs n ≈ 110)
# Heavy impurities (a = (1+α12)/(1+μ) below HEAVY_A, μ ≳ 10) where the grids above do not resolve
# Φ1: grids placed by the Fokker–Planck limit (solvers/brownian.py), a sinh map at its shell
# speed and width (or at c = 0 over its range); two successive grids (n, m, q) of HEAVY_GRIDS
# that agree to HEAVY_RTOL give the answer and its error.
HEAVY_A = 0.2
# ... and below GRID_SKIP_A the regular grids are not tried at all: for μ ≳ 70 they fail (and
# refine to n = 109) before the heavy path answers.  Side by side on random points at rtol 1e-6,
# the same statuses and errors (|ΔD*| ≤ 0.05 of the two error bars): a < 0.01 median 96 → 72 ms,
# 0.01 ≤ a < 0.03 94 → 67 ms, disks ×1.2; from a ≈ 0.03 on the regular grids are the cheaper
# (0.03 … 0.06: 53 → 77 ms if skipped, 0.06 … 0.12: 11 → 63 ms and larger errors)
GRID_SKIP_A = 0.03
# ... and above it, deep in the ordered phase, the first regular grid starts up its refinement
# ladder (`start_steps`) where the Fokker–Planck shell's c_s/w says the grids below do not resolve
# Φ1: over 570 random points with 0.03 ≤ a < 0.2 (μ 3 … 160, ω 0.1 … 20) a grid below n = 78
# resolved up to c_s/w = 5.8, below n = 109 up to 7.7 (and n = 40 up to 4.4); START_RATIO keeps
# ~0.4 above those (139 of the 570 start higher, none above the first grid that resolves): the same
# grids and answers bit for bit, without the unresolved ones (~5–10 ms of a 30–60 ms point)
START_RATIO = (6.2, 8.2)
HEAVY_GRIDS = ((80, 48, 24), (112, 64, 32), (140, 80, 40), (180, 100, 48))
HEAVY_RTOL = 1e-6          # the two heavy grids must agree to this (γ and D*) for an answer
# The heavy-intruder method (solvers/brownian.py: Fokker–Planck plus the next Kramers–Moyal
# order) is O(1/μ²) off the converged grid solution, spheres: γ with the next order, D* with it
# resummed (`BrownianResult.dstar_resummed`), over 519 random points of benchmarks/km_calibrate.py
# (seeds 11, 12: α 0.05 … 1, μ 20 … 3000, ω 0.1 … 20, the grid reference within 0.1/μ²; both
# phases): |μ²(γ_KM/γ − 1)| ≤ 0.17, and |μ²(D*/D* − 1)| ≤ 1.15 where the next order's correction
# |ε| < KM_NEAR — the linear form D*_FP(1 + ε) reached 5.1 there.  Where ε is large (measured at
# μ ≈ 20–50, 2–6 μ_c, γ ≈ 10²–10³: the first order of a slowest mode moved by a fraction of
# itself; at μ ≲ 67 also ε ≈ −2/μ deep beyond μ_c, accurate but counted here) the error reached
# 1.84 |ε| (2.4 |ε| held out, seed 13: the resummation does not help there, nor does the linear
# form).  The error estimate (`heavy_alone`): KM_ERROR/μ² (about twice the measured maxima; 1.17
# held out), or KM_NEAR_FACTOR |ε| where |ε| ≥ KM_NEAR; below KM_MU_MIN (not sampled) the earlier
# constant KM_ERROR_LOW/μ² if larger.  It answers alone where that meets the tolerance, and where
# no two heavy grids agree.
KM_ERROR = 2.5
KM_NEAR = 0.03
KM_NEAR_FACTOR = 5.0
KM_MU_MIN = 20.0
KM_ERROR_LOW = 30.0
# ... and the next order's collocation error on DEFAULT_N nodes has a tail the sample's maxima do
# not show (α = 0.62, μ = 83.3, ω = 3.57 of the seed-1904 sample: μ²(D*/D* − 1) = 2.9 at n = 48,
# 0.04 at n = 64): the change to n + N_CHECK nodes, twice, bounds the error too (it was 0.99 of
# the actual error there)
KM_SPREAD_MARGIN = 2.0
# Disks (derive/brownian2d.py), over 233 random heavy points of benchmarks/km_calibrate.py --dim 2
# (seed 21, on the order-5 Sonine gas, the grids converged to 1e-6 as reference): with the next
# order |μ²(γ_KM/γ − 1)| ≤ 0.64, and D* resummed (as spheres: `BrownianResult.dstar_resummed`)
# |μ²(D*/D* − 1)| ≤ 4.1 where |ε| < KM_NEAR (linear form: 15.7; elastic ≈ 2/μ⁴, (2b) of
# benchmarks/bench_heavy.py), ≤ 2.76 |ε| where |ε| ≥ KM_NEAR; error estimate KM_ERROR_2D/μ², or
# KM_NEAR_FACTOR_2D |ε| where |ε| ≥ KM_NEAR, or the next order's change between two collocation grids
# (brownian.BrownianResult.spread) if larger — held out (seed 22, 180 points) never below the
# actual error (the spread takes the one point beyond 8/μ², 41/μ² at α = 0.16, μ = 21).  At
# Fokker–Planck order alone |μ(γ_FP/γ − 1)| ≤ 0.8, |μ(D*_FP/D* − 1)| ≤ 3.8, error estimate
# FP_ERROR_2D/μ, used where that is the smaller (`heavy_alone`).  All about twice the measured maxima.
KM_ERROR_2D = 8.0
KM_NEAR_FACTOR_2D = 6.0
FP_ERROR_2D = 8.0
# ... but the spread is a two-grid difference of a correction that can converge slowly and not
# monotonically in n (α = 0.7, μ = 30, ω = 1: D*_KM = 27194, 3948, 3085 at n = 48, 64, 80, and on
# a background 2.5e-7 away in a_k a spread of 0.16 where the next order was 21 % off the grid):
# above SPREAD_TRUST_2D the next order is not used at all, the Fokker–Planck order answers
SPREAD_TRUST_2D = 1e-3
# The heavy-intruder path works in float64 with μ², 1/a² and the collision scale in its
# coefficients: beyond these it has no representable answer (EXACT_UNRESOLVED, not an
# OverflowError); the physics asked of it ends far below (μ ≤ 1e4, ω ≤ 20: scale ≤ 110).
HEAVY_MU_MAX = 1e12
HEAVY_SCALE_MAX = 1e12


def _wide(a, dim):
    """Whether the u integral has Gauss–Hermite pieces (spheres outside MID_A: `gain_matrices`)."""
    return dim == 3 and not MID_A[0] <= a <= MID_A[1]


def default_q(a, dim):
    """q of the first grid where none is asked for: 12 within MID_A, else Q_WIDE (spheres: with
    the Gauss–Hermite pieces, `_wide`; disks up to LIGHT_A_2D) or Q_ORDERED (disks)."""
    if MID_A[0] <= a <= MID_A[1]:
        return 12
    return Q_WIDE if dim == 3 or MID_A[1] < a <= LIGHT_A_2D else Q_ORDERED


def _finer_q(q, factor, a, dim):
    """q of the next finer grid: × factor, as n and m, but with the Gauss–Hermite pieces (`_wide`)
    not beyond Q_WIDE_MAX, unless q is already above it (a grid asked for with more)."""
    out = int(factor * q)
    if _wide(a, dim) and q <= Q_WIDE_MAX:
        out = min(out, Q_WIDE_MAX)
    return out


def _finer(n, m, q, factor, a, dim):
    """(n, m, q) of the next finer grid: n and m × factor, q by `_finer_q` (the refinements 1.4×,
    the two-grid checks 1.3×)."""
    return int(factor * n), int(factor * m), _finer_q(q, factor, a, dim)


def resolution(rtol):
    """The resolution check's threshold for the tolerance rtol (None: RESOLUTION)."""
    return RESOLUTION if rtol is None else max(RESOLUTION, RESOLUTION_RTOL * rtol)


def first_grid(grid, rtol, a=None):
    """The grid options of a solve to rtol: DEFAULT_GRID where `grid` gives none (n or m None:
    COARSE_GRID where rtol ≥ COARSE_RTOL, neither is given and the impurity is not heavy, a ≥
    HEAVY_A), with the `resolution` of rtol, and "predict": neither n nor m given, so that the
    regular grids of a heavier impurity may start further up their ladder (`start_steps`)."""
    g = dict(DEFAULT_GRID, **{k: v for k, v in grid.items() if v is not None or k == "q"})
    chosen = grid.get("n") is None and grid.get("m") is None
    if chosen and rtol is not None and rtol >= COARSE_RTOL and a is not None and a >= HEAVY_A:
        g.update(COARSE_GRID)
    g["resolution"] = resolution(rtol)
    g["predict"] = chosen          # the first grid may start further up its ladder (`start_steps`)
    return g


def km_error(mu, dim=3):
    """The smallest relative error estimate the heavy-intruder method alone can have at μ (the
    per-point one is `heavy_alone`'s): KM_ERROR/μ² (spheres; KM_ERROR_LOW/μ² below KM_MU_MIN),
    KM_ERROR_2D/μ² (disks; `heavy_alone` adds the grid spread)."""
    if dim == 3:
        return (KM_ERROR if mu >= KM_MU_MIN else max(KM_ERROR, KM_ERROR_LOW)) / mu**2
    return KM_ERROR_2D / mu**2


def heavy_alone(fp, mu, dim=3, tol=None):
    """(γ, D*, error) of the heavy-intruder method alone from its `BrownianResult` fp.  Spheres: γ
    with the next order, D* with it resummed (`dstar_resummed`), error `km_error`, or
    KM_NEAR_FACTOR |ε| where the next order's correction is large, |ε| ≥ KM_NEAR (moderate μ
    beyond μ_c), and at least the change on a second collocation grid (`checked_spread`, solved only
    where the rest meets tol when tol is given: else the rest alone, already above tol); no estimate
    (inf) where that is 1 or more or there is no resummed D*.  Disks: the same values (error `km_error`, or
    KM_NEAR_FACTOR_2D |ε| where |ε| ≥ KM_NEAR), at least the next order's spread
    between two grids, and where the Fokker–Planck order's FP_ERROR_2D/μ is smaller, or that
    spread is above SPREAD_TRUST_2D (the correction not converged in n), the Fokker–Planck
    order's values."""
    err = km_error(mu, dim)
    if dim == 3:
        d = fp.dstar_resummed
        if fp.status in (OK, SLOW_RELAXATION):
            eps = fp.correction
            if not abs(eps) < KM_NEAR:
                err = max(err, KM_NEAR_FACTOR * abs(eps))
            # the next order's collocation error, where the rest leaves room for the answer
            if not (np.isfinite(d) and err < 1):
                err = np.inf
            elif tol is None or err <= tol:
                err = max(err, KM_SPREAD_MARGIN * fp.checked_spread())
        return fp.gamma, d, err
    if fp.status in (OK, SLOW_RELAXATION) and not abs(fp.correction) < KM_NEAR:
        err = max(err, KM_NEAR_FACTOR_2D * abs(fp.correction))
    err = max(err, fp.spread)
    d = fp.dstar_resummed
    if FP_ERROR_2D / mu < err or not fp.spread <= SPREAD_TRUST_2D or (fp.status in (OK, SLOW_RELAXATION)
                                                                    and not np.isfinite(d)):
        return fp.gamma_fp, fp.dstar_fp, FP_ERROR_2D / mu
    return fp.gamma, d, err


def heavy_in_range(mu, scale):
    """Whether the heavy-intruder path can represent the point (HEAVY_MU_MAX, HEAVY_SCALE_MAX)."""
    return bool(mu <= HEAVY_MU_MAX and 0.0 < scale <= HEAVY_SCALE_MAX)
# u pieces with a whole Gaussian (see gain_matrices) by a GAUSS_Q-point half-range Gauss–Hermite
# rule, directly where C = 4|A|b ≥ GAUSS_C, split into polynomial and root parts below (_gauss_pieces)
GAUSS_Q = 12
MID_A = (0.5, 1.5)
GAUSS_C = 4.0
# ... where the piece's far end (the |w| = W cut or a kinematic end) is at |y| = Y ≥ Y_GAUSS (the
# Gaussian there at most e^{-9} of its peak); the rule's tail beyond Y is subtracted (by the
# GAUSS_Q-point Gauss–Laguerre rule) where Y < W_GAUSS (beyond it e^{-36} ≈ 2e-16 of the peak,
# times the gas polynomial, ≲ 20 there)
Y_GAUSS = 3.0
Y_NEAR = 1.5
W_GAUSS = 6.0
_CHUNK = 16000             # integrand values per block in gain_matrices (temporaries of 125 kB)


def gain_matrices(grid, a, gas, m, q, dim=3):
    """(G0, G1): ∫_0^{c_max} K_l(c_i, c') Φ(c') dc' ≈ Σ_j G_l[i, j] Φ(c_j), l = 0, 1; gas the
    background's Sonine coefficients (a2, …, a5); dim = 2: the disks' kernel (cos lθ parts)."""
    n = grid.c.size
    c, cmap = grid.c, grid.map
    x, lam = grid.x, grid.lam
    tm, wm, _ = gauss_legendre(m)
    tq, wq, _ = gauss_legendre(q)
    # support of K(c_i, ·), two necessary conditions (gas velocities with |w|, |v2| ≤ W):
    # (i) |c − c'| ≤ u = a σ̂·g' ≤ a (c' + W);  (ii) in the gas particle's frame the relative
    # speed goes from |g'| to between |1 − a||g'| and |g'|, so |c − c'| ≤ β (c' + W) + 2W,
    # β = 1 − |1 − a| (β → 0 for light impurities: nearly elastic reflections keep the speed).
    beta = 1.0 - abs(1.0 - a)
    c_lo = np.maximum(0.0, np.maximum((c - W_CUT * a) / (1 + a), (c - (beta + 2) * W_CUT) / (1 + beta)))
    # (iii) from c' < c (A = (c'² − c²)/2 < 0) the gas component is w = A/u − b u ≤ −2√(|A| b),
    # so |w| ≤ W needs c'² ≥ c² − W²/(2b): for a heavy impurity faster than the gas (c ≫ 1)
    # this side of the kernel is a layer of width ~a/(4c) that the looser bound (i) buries in
    # an interval ~a(c + W) wide, where Gauss–Legendre on M nodes does not resolve it
    b_w = (2 - a) / (2 * a)
    # (b_w = 0 at a = 2, a massless elastic impurity: no such layer, the bound is vacuous)
    layer = W_CUT**2 / (2 * b_w) if b_w > 0 else math.inf
    c_lo = np.maximum(c_lo, np.sqrt(np.maximum(c * c - layer, 0.0)))
    x_lo = np.maximum(cmap.to_x(c_lo), 0.0)       # a map may start above c = 0
    with np.errstate(divide="ignore"):
        c_hi = np.minimum((c + W_CUT * a) / (1 - a) if a < 1 else np.inf,
                          (c + (beta + 2) * W_CUT) / (1 - beta) if beta < 1 else np.inf)
    x_hi = np.where(np.isfinite(c_hi), cmap.to_x(np.where(np.isfinite(c_hi), c_hi, 0.0)), np.inf)
    x_cut = grid.x_max
    x_hi = np.minimum(x_hi, x_cut)
    x_mid = np.minimum(x, x_cut)
    x_lo = np.minimum(x_lo, x_mid)
    # c' nodes: M on [x_lo, x_i], M on [x_i, x_hi] (in x, where Φ is smooth)
    x_hi = np.maximum(x_hi, x_mid)
    xp = np.concatenate([x_lo[:, None] + (x_mid - x_lo)[:, None] * tm,
                         x_mid[:, None] + (x_hi - x_mid)[:, None] * tm], axis=1)  # (n, 2m)
    wx = np.concatenate([(x_mid - x_lo)[:, None] * wm, (x_hi - x_mid)[:, None] * wm], axis=1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        cp = cmap.to_c(xp)
        wcp = wx * cmap.dcdx(xp)
    ok = np.isfinite(cp) & np.isfinite(wcp)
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
    if dim == 2:
        k0, k1 = _angular_integrals_2d(ci, cp, u_lo, u_c, u_hi, live, a, gas, q)
        return contract_interpolation(np.stack([k0 * wcp, k1 * wcp], axis=1), xp, x, lam, ok)
    # Only the (c_i, c') pieces with a non-empty u range are integrated (the others contribute
    # exactly 0), in blocks of about _CHUNK integrand values: large temporaries cost more in
    # fresh pages (one fault per 4 kB) and cache misses than their arithmetic.
    # Outside MID_A a piece that holds the gas Gaussian whole goes to the half-range Gauss–Hermite
    # rule (`_gauss_pieces`): the half Gaussian over ~7 widths that GL in ln u resolves only slowly
    # (12 nodes: ~1e-5) is that rule's weight.  In y = A/u − sgn(A) b u (0 at u_c0) a piece runs from |y| = y_near
    # (0 where the peak u_c0 lies inside the u range, else at the kinematic end next to it) to
    # |y| = Y at its far end (the |w| = W cut or a kinematic end).  It goes to the Gauss–Hermite
    # rule where Y ≥ Y_GAUSS (the Gaussian there at most e^{-9} of its peak) and the peak is inside
    # or within y_near ≤ Y_NEAR of an end (and y_near ≤ √C: R has no layer in the part [0, y_near]
    # it subtracts)
    rule = _wide(a, dim)
    near = Y = C = None
    if rule:
        C = 4 * b * np.abs(A)
        u_c0 = np.sqrt(np.abs(A) / b)
        sgn = np.where(A < 0, -1.0, 1.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            y_c = np.abs(A / u_c - sgn * b * u_c)
            Y = tuple(np.abs(A / u - sgn * b * u) for u in (u_lo, u_hi))
        inside = (u_lo < u_c0) & (u_c0 < u_hi)
        near = (np.where(inside, 0.0, y_c),) * 2
        ok_near = live & (inside | ((y_c <= Y_NEAR) & (y_c * y_c <= C)))
        gauss = tuple(ok_near & (hi > lo) & (y >= Y_GAUSS) & (y > y0)
                      for (lo, hi), y, y0 in zip(((u_lo, u_c), (u_c, u_hi)), Y, near))
    else:
        gauss = (np.zeros(A.shape, bool),) * 2
    segs, los, spans = [], [], []
    for (lo, hi), gh in zip(((u_lo, u_c), (u_c, u_hi)), gauss):
        use = np.flatnonzero(live & (hi > lo) & ~gh)
        segs.append(use)
        los.append(lo.ravel()[use])
        spans.append(np.log(hi.ravel()[use] / los[-1]))
    seg, lo, span = np.concatenate(segs), np.concatenate(los), np.concatenate(spans)
    c_seg = np.broadcast_to(ci, cp.shape).ravel()[seg]
    cp_seg = cp.ravel()[seg]
    A_seg = A.ravel()[seg]
    # g_l = F(w(u)) (f_l + h_l u²) (derive/freegas.py `gain_factored`): per piece the two u moments
    # ∫F u^{1,3} d(ln u) of the one gas factor F = e^{-w²} Σ p_k w^{2k}, evaluated in place (Horner
    # in w², one exp) — the same integrand values as `gain_integrands`, half the array passes
    p = fg.gain_profile_coefficients(a, *gas)
    f0, f1, h1 = fg.gain_legendre(c_seg, cp_seg)
    m0 = np.empty(seg.size)
    m2 = np.empty(seg.size)
    step = max(1, _CHUNK // q)
    for b0 in range(0, seg.size, step):
        sl = slice(b0, b0 + step)
        uu = np.exp(span[sl, None] * tq)                                             # (block, q)
        uu *= lo[sl, None]
        t = A_seg[sl, None] / uu
        t -= b * uu                                                                  # w(u)
        t *= t
        F = _horner(t, p)
        np.negative(t, out=t)
        np.exp(t, out=t)
        F *= t
        F *= uu                                                                      # F u (d ln u = du/u)
        m0[sl] = F @ wq
        F *= uu
        F *= uu
        m2[sl] = F @ wq
    m0 *= span
    m2 *= span
    s0 = f0 * m0
    s1 = f1 * m0 + h1 * m2
    if rule:
        seg_g, s0_g, s1_g = _gauss_pieces(gauss, near, Y, A, C, b, ci, cp, p)
        seg, s0, s1 = np.concatenate([seg, seg_g]), np.concatenate([s0, s0_g]), np.concatenate([s1, s1_g])
    size = cp.size
    k0 = np.bincount(seg, s0, size).reshape(cp.shape)
    k1 = np.bincount(seg, s1, size).reshape(cp.shape)
    return contract_interpolation(np.stack([k0 * wcp, k1 * wcp], axis=1), xp, x, lam, ok)


def _horner(t, p):
    """Σ_k p_k t^k for an array t (in place on a new array)."""
    F = np.multiply(t, p[-1])
    F += p[-2]
    for pk in p[-3::-1]:
        F *= t
        F += pk
    return F


def _gauss_pieces(gauss, near, Y, A, C, b, ci, cp, p):
    """(pair index, s0, s1) of the u pieces marked in `gauss` (piece 1: u < u_c, piece 2: u > u_c)
    by the GAUSS_Q-point half-range Gauss–Hermite rule (`half_range_hermite`).  The variable is
    y, 0 at u_c, with e^{-w²} = e^{-y²} e^{-C[A<0]}, C = 4|A|b: y = w = A/u − bu for A > 0,
    y = A/u + bu for A < 0 (w² = y² + C); in both |du/dy| = u/R, R = √(y² + C), and
    u = (R + σ|y|)/(2b), σ = −1 on piece 1, +1 on piece 2 (for σ = −1 as 2|A|/(R + |y|), without
    cancellation).  A piece runs from y = 0 to |y| = ∞ (it ends at the |w| = W cut: the rest is
    below rounding), so with G(y) = Σ p_k w^{2k} e^{-C[A<0]} the two u moments are
        M0 = ∫_0^∞ e^{-y²} G u/R dy,   M2 = ∫_0^∞ e^{-y²} G u³/R dy.
    C ≥ GAUSS_C: the rule on these integrands directly (analytic but for R's branch points
    ±i√C).  C < GAUSS_C (near c' = c, where R has a layer of width √C at y = 0): split into
    polynomial and root parts, u/R = (1 + σ|y|/R)/(2b), u³/R = (4y² + C + σ(3R|y| + |y|³/R))/(8b³),
    and the root parts in R = √C + s (|y| dy = R dR): ∫e^{-y²}G |y|/R dy = ∫_0^∞ e^{-s²}
    e^{-2s√C} G ds and ∫e^{-y²}G (3R|y| + |y|³/R) dy = ∫_0^∞ e^{-s²} e^{-2s√C} G (4y² + 3C) ds,
    y² = s² + 2s√C: smooth integrands for the same rule (both forms are ≤ 1e-13 at 12 nodes
    for the model integrand 1 + σ|y|/R on either side of C = 4, tests/test_exact_urule.py).
    A piece that ends at Y < W_GAUSS (the kinematic end |c − c'| or c + c' inside the Gaussian)
    loses the tail ∫_Y^∞, there in the direct form (R ≥ Y ≥ Y_GAUSS: no layer) by Gauss–Laguerre
    in r, y = Y + r/(2Y): e^{-y²} = e^{-Y²} e^{-r} e^{-r²/(4Y²)} (≤ 1e-14 of the piece at Y ≥ 3)."""
    yk, wk = half_range_hermite(GAUSS_Q)
    rl, wl = gauss_laguerre(GAUSS_Q)
    tq, wq, _ = gauss_legendre(GAUSS_Q)
    y2 = yk * yk
    Af, Cf = A.ravel(), C.ravel()
    c_all, cp_all = np.broadcast_to(ci, cp.shape).ravel(), cp.ravel()
    out_seg, out0, out1 = [], [], []
    step = max(1, _CHUNK // GAUSS_Q)
    for piece, mark in enumerate(gauss):
        sigma = -1.0 if piece == 0 else 1.0
        use = np.flatnonzero(mark)
        for b0 in range(0, use.size, step):
            k = use[b0:b0 + step]
            Ak, Ck = Af[k], Cf[k]
            shift = np.where(Ak < 0, Ck, 0.0)[:, None]                              # w² − y²
            m0, m2 = np.empty(k.size), np.empty(k.size)
            d = Ck >= GAUSS_C
            if d.any():
                Cd = Ck[d][:, None]
                R = np.sqrt(y2 + Cd)
                uu = (R + yk) * (0.5 / b) if sigma > 0 else (2 * np.abs(Ak[d])[:, None]) / (R + yk)
                F = _horner(y2 + shift[d], p)
                F *= uu
                F /= R
                m0[d] = F @ wk
                F *= uu
                F *= uu
                m2[d] = F @ wk
            sm = ~d
            if sm.any():
                Cs = Ck[sm][:, None]
                F = _horner(y2 + shift[sm], p)                                     # polynomial parts
                p0 = F @ wk
                F *= 4 * y2 + Cs
                p2 = F @ wk
                rc = np.sqrt(Cs)
                ys2 = y2 + 2 * yk * rc                                              # y² at R = √C + s
                F = _horner(ys2 + shift[sm], p)
                F *= np.exp(-2 * yk * rc)
                r0 = F @ wk
                F *= 4 * ys2 + 3 * Cs
                r2 = F @ wk
                m0[sm] = (p0 + sigma * r0) * (0.5 / b)
                m2[sm] = (p2 + sigma * r2) * (0.125 / b**3)
            y0 = near[piece].ravel()[k]
            t_ = y0 > 0
            if t_.any():                     # the part [0, y_near] beyond the kinematic end: GL in y
                Y0 = y0[t_][:, None]
                yt = Y0 * tq
                Ct = Ck[t_][:, None]
                R = np.sqrt(yt * yt + Ct)
                uu = (R + yt) * (0.5 / b) if sigma > 0 else (2 * np.abs(Ak[t_])[:, None]) / (R + yt)
                F = _horner(yt * yt + shift[t_], p)
                F *= np.exp(-yt * yt)
                F *= uu
                F /= R
                F *= Y0
                m0[t_] -= F @ wq
                F *= uu
                F *= uu
                m2[t_] -= F @ wq
            Yk = Y[piece].ravel()[k]
            t_ = Yk < W_GAUSS
            if t_.any():
                Yt = Yk[t_][:, None]
                yt = Yt + rl / (2 * Yt)
                Ct = Ck[t_][:, None]
                R = np.sqrt(yt * yt + Ct)
                uu = (R + yt) * (0.5 / b) if sigma > 0 else (2 * np.abs(Ak[t_])[:, None]) / (R + yt)
                F = _horner(yt * yt + shift[t_], p)
                F *= np.exp(-Yt * Yt - rl * rl / (4 * Yt * Yt))
                F *= uu
                F /= R
                F /= 2 * Yt
                m0[t_] -= F @ wl
                F *= uu
                F *= uu
                m2[t_] -= F @ wl
            scale = np.where(Ak < 0, np.exp(-Ck), 1.0)
            m0 *= scale
            m2 *= scale
            f0, f1, h1 = fg.gain_legendre(c_all[k], cp_all[k])
            out_seg.append(k)
            out0.append(f0 * m0)
            out1.append(f1 * m0 + h1 * m2)
    if not out_seg:
        return np.zeros(0, dtype=np.intp), np.zeros(0), np.zeros(0)
    return np.concatenate(out_seg), np.concatenate(out0), np.concatenate(out1)


def _angular_integrals_2d(ci, cp, u_lo, u_c, u_hi, live, a, gas, q):
    """Disks: K_l(c_i, c') = ∫ h_l dθ (derive/freegas2d.py: h_l per dθ, u² = c² + c'² − 2cc' cos θ)
    over the u range [u_lo, u_hi] of the kernel's support, on three pieces split at u_c (the
    peak of F∥, as in 3-D) and u_m (θ = π/2), q Gauss–Legendre nodes each.  Below u_m in
    t = arccosh(u/δ), δ = |c − c'|: u = δ cosh t, sin(θ/2) = δ sinh t/(2√(cc')), dθ/dt =
    u/(√(cc') cos(θ/2)) = 2u/√(S² − u²) — logarithmic in u for u ≫ δ (the layer w ≈ A/u near c' = c, as ln u in
    3-D) and free of the inverse square root that dθ/du has at u = δ; above u_m in
    y = cos(θ/2) = √(S² − u²)/(2√(cc')), S = c + c': u = √(S² − 4cc' y²), dθ/dy = −2/√(1 − y²),
    smooth up to θ = π (y = 0), where dθ/du has the other one (and no sine per node)."""
    tq, wq, _ = gauss_legendre(q)
    cb = np.broadcast_to(ci, cp.shape).ravel()
    cpf = cp.ravel()
    P = cb * cpf
    delta = np.maximum(np.abs(cb - cpf), 1e-14 * (cb + cpf))     # c' = c: a layer of zero width
    u_m = np.sqrt(delta * delta + 2 * P)
    lo_all, c_all, hi_all, live_f = u_lo.ravel(), u_c.ravel(), u_hi.ravel(), live.ravel()
    b1 = np.clip(np.minimum(c_all, u_m), lo_all, hi_all)
    b2 = np.clip(np.maximum(c_all, u_m), lo_all, hi_all)
    # the pieces, flat: (pair index, u ends); each lies wholly below or above u_m
    segs = [(np.flatnonzero(live_f & (hi > lo)), lo, hi) for lo, hi in ((lo_all, b1), (b1, b2), (b2, hi_all))]
    seg = np.concatenate([k for k, _, _ in segs])
    lo_u = np.concatenate([lo[k] for k, lo, _ in segs])
    hi_u = np.concatenate([hi[k] for k, _, hi in segs])
    d_s, rp, s_s = delta[seg], np.sqrt(P[seg]), cb[seg] + cpf[seg]
    low = hi_u <= u_m[seg] * (1 + 1e-12)
    # t = arcsinh(√(u² − δ²)/δ) and y = √(S² − u²)/(2√(cc')) from the differences u ∓ δ, S ∓ u:
    # arccosh(u/δ) would turn a rounding error ε of u near δ into an error √ε of a piece's end
    ends = []
    for x in (lo_u, hi_u):
        t = np.arcsinh(np.sqrt(np.maximum((x - d_s) * (x + d_s), 0.0)) / d_s)
        y = np.sqrt(np.maximum((s_s - x) * (s_s + x), 0.0)) / (2 * rp)
        ends.append(np.where(low, t, y))
    start, span = ends[0], ends[1] - ends[0]          # y decreases with u: span < 0, |dθ/dy| below
    c_seg, cp_seg = cb[seg], cpf[seg]
    # h_l = F(w(u)) (f_l + h_l u²) (derive/freegas2d.py `gain_factored`): per piece the two
    # moments ∫F dθ, ∫F u² dθ of the one gas factor F = e^{-w²} Σ p_k w^{2k}, w = A/u − b u
    # (A = (c'² − c²)/2 per piece), in place on (q, block) nodes — the same integrand values
    # as `gain_integrands`
    p = fg2.gain_profile_coefficients(a, *gas)
    f0, f1, h1 = fg2.gain_legendre(c_seg, cp_seg)
    A_seg = 0.5 * (cp_seg - c_seg) * (cp_seg + c_seg)
    bw = (2 - a) / (2 * a)
    m0, m2 = np.empty(seg.size), np.empty(seg.size)
    # Only u² enters (w² = (A − b u²)²/u², the moments ∫F dθ, ∫F u² dθ).  t pieces: u = (δ/2)(e^t +
    # e^{-t}) from e^{t + ln(δ/2)}, dθ/dt = 2u/√(S² − u²), S² − u² = 4cc' − δ² sinh²t (δ² sinh²t ≤
    # 2cc' below u_m: no cancellation); y pieces: u² = S² − 4cc'y² (≥ S²/2 above u_m: none either),
    # dθ/dy = −2/√(1 − y²); the constant factors ±2 per piece, with the span
    fac = np.where(low, 2.0, -2.0) * span
    shift = np.where(low, np.log(0.5 * d_s), 0.0)
    P_seg = P[seg]
    # nodes as (q, block): the long axis innermost (q is 12 … 48, a block thousands of pieces)
    step = max(1, _CHUNK // q)
    for rows, in_t in ((np.flatnonzero(low), True), (np.flatnonzero(~low), False)):
        for b0 in range(0, rows.size, step):
            r = rows[b0:b0 + step]
            s_ = np.multiply.outer(tq, span[r])
            s_ += start[r] + shift[r]                                               # (q, block)
            if in_t:
                ep = np.exp(s_)                                                     # (δ/2) e^t
                em = np.divide(0.25 * d_s[r] ** 2, ep)                              # (δ/2) e^{-t}
                uu = ep + em
                sq = np.subtract(ep, em, out=s_)                                    # δ sinh t
                sq *= sq
                np.subtract(4 * P_seg[r], sq, out=sq)
                u2 = np.multiply(uu, uu, out=ep)
                tmp = em
            else:
                sq = np.multiply(s_, s_, out=s_)                                    # y²
                u2 = np.multiply(sq, -4 * P_seg[r])
                u2 += s_s[r] ** 2
                np.subtract(1.0, sq, out=sq)
                tmp = np.empty_like(u2)
            np.sqrt(sq, out=sq)
            np.multiply(u2, bw, out=tmp)
            np.subtract(A_seg[r], tmp, out=tmp)                                     # w u = A − b u²
            tmp *= tmp
            t = np.divide(tmp, u2, out=tmp)                                         # w²
            F = _horner(t, p)
            np.exp(t, out=t)
            F /= t                                                                  # |w| ≤ W: e^{w²} ≤ e^{49}
            if in_t:
                F *= uu
            F /= sq
            m0[r] = wq @ F
            F *= u2
            m2[r] = wq @ F
    m0 *= fac
    m2 *= fac
    out0 = f0 * m0
    out1 = f1 * m0 + h1 * m2
    k0 = np.bincount(seg, out0, cp.size).reshape(cp.shape)
    k1 = np.bincount(seg, out1, cp.size).reshape(cp.shape)
    return k0, k1


def loss_rate(c, gas, dim=3):
    """ν(c), the impurity's collision rate at speed c in the gas background (a2, …, a5); dim = 2:
    the disks' ν of derive/freegas2d.py, its Bessel functions e^{-z}I0, e^{-z}I1 (z = c²/2) by
    `numerics.bessel.i01e`."""
    if dim == 2:
        # from ASYMPTOTIC_SWITCH_2D on the large-c expansion: the closed form in e^{-z}I0, e^{-z}I1
        # cancels there (6e-11 at c = 100, 6e-5 at c = 1000; derive/laurent.py)
        c = np.asarray(c, dtype=float)
        g = tuple(float(x) for x in gas)
        closed = lambda x: fg2.loss_rate(x, *i01e(0.5 * x * x), *g)[None]
        large = lambda x: inverse_power_sum(x, asymptotic_coefficients(fg2.loss_rate_asymptotic_coefficients, g, 1))
        return piecewise(c, (ASYMPTOTIC_SWITCH_2D,), (closed, large), 1)[0].reshape(c.shape)
    return fg.loss_rate(c, erf(c), *gas)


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
        """Φ1''(0)/Φ1(0): negative while the maximum of Φ1 is at c = 0 (the 'disordered' side);
        +inf where Φ1(0) is below 1e-8 of the maximum (a shell far from c = 0)."""
        n = self.c.size
        x, lam = self.grid.x, self.grid.lam
        Dx = differentiation_matrix(n, self.grid.x_max)
        row = interpolation_matrix(np.array([0.0]), x, lam)[0]
        f0 = row @ self.phi1
        if not abs(f0) > 1e-8 * np.max(np.abs(self.phi1)):
            # Φ1(0) below the grid's resolution: the maximum is a shell far from c = 0 (on the
            # heavy grids the second derivative there is rounding noise)
            return np.inf
        fx = row @ (Dx @ self.phi1)
        fxx = row @ (Dx @ (Dx @ self.phi1))
        # Φ_x = c_x Φ_c, Φ_xx = c_x² Φ_cc + c_xx Φ_c at x = 0 (c = 0)
        cx, cxx = float(self.grid.map.dcdx(0.0)), float(self.grid.map.d2cdx2(0.0))
        return (fxx - cxx / cx * fx) / cx**2 / f0

    def evaluate(self, c):
        """Φ1 at arbitrary speeds (interpolated in x = c/(L + c))."""
        return self.grid.interpolate(self.phi1, c)

    def sonine_moments(self):
        """(b2, …, b5): the Sonine moments b_k = ⟨S_k(x)⟩/⟨S_k²⟩_M of Φ1 in its own temperature
        (x = θc² with θ fixing ⟨x⟩ = 3/2), the coefficients the Sonine HCS uses; c1 = 2 b2 is
        the paper's (c5).  Disks: S_k = L_k^(0), ⟨x⟩ = 1 (d/2)."""
        c, w = self.grid.c, self.grid.weight
        dim = (self.ops or {}).get("dim", 3)
        nrm = (4 * np.pi * w * c**2 if dim == 3 else 2 * np.pi * w * c) * self.phi1
        m = [float(nrm @ c ** (2 * p)) for p in range(GAS_K + 1)]
        sonine, norm = (_SONINE, _SONINE_NORM) if dim == 3 else (_SONINE_2D, _SONINE_NORM_2D)
        try:
            th = 0.5 * dim * m[0] / m[1]
            x = [th**p * m[p] / m[0] for p in range(GAS_K + 1)]          # ⟨x^p⟩, x = θc²
        except (OverflowError, ZeroDivisionError):      # speeds beyond float range: no moments
            return (math.nan,) * (GAS_K - 1)
        return tuple(float(sonine[k] @ np.array(x[:k + 1])) / norm[k] for k in range(2, GAS_K + 1))


# S_k(x) = Σ_p s_kp x^p and ⟨S_k²⟩_M = Σ_p s_kp ⟨x^p S_k⟩_M, from the emitted Sonine tables
_SONINE = [np.array(_H.SPEED_SONINE[k]) for k in range(GAS_K + 1)]
_SONINE_NORM = [float(sum(c * _H.MOMENT[p][k] for p, c in enumerate(_SONINE[k]))) for k in range(GAS_K + 1)]
# disks: S_k = L_k^(0), x = θc² with ⟨x⟩ = 1 (generated/_hcs_tables_2d.py)
_SONINE_2D = [np.array(_H2.SPEED_SONINE[k]) for k in range(GAS_K + 1)]
_SONINE_NORM_2D = [float(sum(c * _H2.MOMENT[p][k] for p, c in enumerate(_SONINE_2D[k]))) for k in range(GAS_K + 1)]


def hcs_point(alpha, mu, scale, gas, zeta, n, m, q, map_scale, cut=CUT, refine=REFINE, heavy=True, dim=3,
              resolution=RESOLUTION, predict=False):
    """The impurity HCS at one point: `ExactHCS`.  scale = χ12 (σ12/σ2)^{d−1}, gas = (a2, …, a5) and
    ζ* (with χ22) of the background; on EXACT_UNRESOLVED the grid is refined (n, m, q × 1.4) up
    to `refine` times, and where Φ1''(0) > 0 (beyond the Santos–Dufty point) it starts from
    ORDERED_GRID.  dim = 2: hard disks (the heavy-intruder fallback at Fokker–Planck order);
    resolution: the threshold of the regular grids' resolution check (`hcs_grid`; the heavy grids
    keep RESOLUTION); predict: the grid (n, m, q) was not asked for, and may start further up its
    refinement ladder where the grids below would not resolve Φ1 (`start_steps`)."""
    a = (1.0 + alpha) / (1.0 + mu)
    if q is None:
        q = default_q(a, dim)
    heavy = heavy and refine and a < HEAVY_A and heavy_in_range(mu, scale)
    # below GRID_SKIP_A the regular grids would only fail first: the heavy path, the grids only
    # where it has nothing at all
    res = None if heavy and a < GRID_SKIP_A else _regular_hcs(alpha, mu, scale, gas, zeta, n, m, q, map_scale, cut,
                                                               refine, dim, resolution, predict)
    if heavy and (res is None or res.status == EXACT_UNRESOLVED):
        h = _heavy_path_hcs(alpha, mu, scale, gas, zeta, dim)
        if h is not None:
            res = h
        elif res is None:
            res = _regular_hcs(alpha, mu, scale, gas, zeta, n, m, q, map_scale, cut, refine, dim, resolution)
    return res


def _heavy_path_hcs(alpha, mu, scale, gas, zeta, dim):
    """The HCS of the heavy path (`heavy_pair`), ops["error"] its estimated error of γ: the first two
    agreeing heavy grids (the finer, their difference), else the heavy-intruder method alone
    (`heavy_alone`; ABOVE_RTOL where that is above HEAVY_RTOL); None where the method has no γ."""
    fine, coarse, fp = heavy_pair(alpha, mu, scale, gas, zeta, dim)
    if fine is not None:
        fine.ops["error"] = abs(fine.gamma / coarse.gamma - 1)
        return fine
    if not np.isfinite(fp.gamma):
        return None
    gamma, _, err = heavy_alone(fp, mu, dim)
    return ExactHCS(gamma, OK if err <= HEAVY_RTOL else ABOVE_RTOL, fp.c, fp.phi1, fp.grid,
                    dict(heavy=True, kramers_moyal=True, error=err, dim=dim))


def hcs_checked(alpha, mu, scale, gas, zeta, grid, rtol, dim=3, zeta_error=0.0):
    """The impurity HCS at one point with the estimated error of its γ (ops["error"]), to rtol: as
    `diffusion_point` for γ and D*, on the first grid of rtol (`first_grid`) and its HCS refinements
    (`hcs_point`), then up to three 1.3× finer grids (one that does not resolve Φ1 is stepped over):
    the finer answer, its error the change of γ (an estimate, no bound: the method converges
    spectrally); a heavy-intruder answer of `hcs_point` carries its own (the agreeing heavy grids'
    difference, or the method alone's `heavy_alone`); where the regular grids do not meet rtol and
    the impurity is heavy, the heavy path's if smaller; plus the background ζ*'s error
    (`_zeta_bound`).  ABOVE_RTOL (value kept) where the estimate is above rtol, EXACT_UNRESOLVED
    (NaN) where there is none."""
    a = (1.0 + alpha) / (1.0 + mu)
    g = first_grid(grid, rtol, a)
    q = default_q(a, dim) if g["q"] is None else g["q"]
    refine = g.get("refine", REFINE)
    h = hcs_point(alpha, mu, scale, gas, zeta, g["n"], g["m"], q, g["scale"], g["cut"], refine, dim=dim,
                  resolution=g["resolution"], predict=g["predict"])
    if h.status not in KEEPS_VALUE:
        return h
    first = None
    if not h.ops.get("heavy"):
        first, refined = h, False
        n, m, q = h.ops["n"], h.ops["m"], h.ops["q"]
        for _ in range(3):
            n, m, q = _finer(n, m, q, 1.3, a, dim)
            fine = hcs_grid(alpha, mu, scale, gas, zeta, n, m, q, g["scale"], g["cut"], dim, g["resolution"])
            if fine.status != OK:
                continue
            fine.ops["error"] = abs(fine.gamma / h.gamma - 1)
            h, refined = fine, True
            if h.ops["error"] <= rtol:
                break
        if not refined:
            h.ops["error"] = np.inf
        heavy = a < HEAVY_A and refine > 0 and heavy_in_range(mu, scale)
        if not h.ops["error"] <= rtol and heavy:
            other = _heavy_path_hcs(alpha, mu, scale, gas, zeta, dim)
            if other is not None and other.ops["error"] < h.ops["error"]:
                h, first = other, None
    err = h.ops.get("error", np.inf)
    if np.isfinite(err) and zeta_error:
        err += _zeta_bound(err, rtol, alpha, mu, scale, gas, zeta, dim, zeta_error, first, None, with_dstar=False)
    h.ops["error"] = err
    if err <= rtol:
        h.status = OK
    elif np.isfinite(err):
        h.status = ABOVE_RTOL
    else:
        h.status, h.gamma = EXACT_UNRESOLVED, np.nan
    return h


def start_steps(alpha, mu, scale, gas, zeta):
    """How many 1.4× refinements up the first regular grid starts (spheres, GRID_SKIP_A ≤ a < HEAVY_A,
    the grid not asked for): deep beyond the Santos–Dufty point Φ1 is a shell the default grid and
    the first refinements do not resolve, and the Fokker–Planck peak (`brownian.peak`: speed c_s,
    width w, ~0.4 ms) says how deep — 2 steps (n = 78) from c_s/w = START_RATIO[0], 3 (n = 109)
    from START_RATIO[1]; 0 in the disordered phase."""
    try:
        c_s, w = brownian.peak(alpha, mu, scale, gas, zeta)
    except ArithmeticError:
        return 0
    if not (c_s > 0 and w > 0):
        return 0
    r = c_s / w
    return 3 if r >= START_RATIO[1] else 2 if r >= START_RATIO[0] else 0


def _regular_hcs(alpha, mu, scale, gas, zeta, n, m, q, map_scale, cut, refine, dim, resolution, predict=False):
    """`hcs_point` on the regular (rational-map) grids: the first (with predict, `start_steps`
    refinements up: the refinements it skips are taken from the budget), ORDERED_GRID beyond the
    Santos–Dufty point, the default grid after an unresolved coarse one, then the refinements."""
    a = (1.0 + alpha) / (1.0 + mu)
    if predict and refine and dim == 3 and GRID_SKIP_A <= a < HEAVY_A:
        steps = min(start_steps(alpha, mu, scale, gas, zeta), refine)
        for _ in range(steps):
            n, m, q = _finer(n, m, q, 1.4, a, dim)
        refine -= steps
    res = hcs_grid(alpha, mu, scale, gas, zeta, n, m, q, map_scale, cut, dim, resolution)
    if refine and res.status == OK and res.curvature0() > 0 and n < ORDERED_GRID["n"]:
        # beyond the Santos–Dufty point Φ1 is a shell, not a peak at 0: it needs a finer grid
        q_ord = Q_WIDE if _wide(a, dim) else ORDERED_GRID["q"]
        n, m, q = ORDERED_GRID["n"], max(m, ORDERED_GRID["m"]), max(q, q_ord)
        res = hcs_grid(alpha, mu, scale, gas, zeta, n, m, q, map_scale, cut, dim, resolution)
    if refine and res.status == EXACT_UNRESOLVED and n < DEFAULT_GRID["n"]:
        # a coarse first grid (`first_grid`) that does not resolve Φ1: the default grid, then its
        # refinements (from the coarse one, 1.4× steps land on grids that converge more slowly in
        # the ordered phase: at α = 0.9, μ = 50, ω = 1 six grids to rtol 1e-3, where these take four)
        n, m = DEFAULT_GRID["n"], max(m, DEFAULT_GRID["m"])
        res = hcs_grid(alpha, mu, scale, gas, zeta, n, m, q, map_scale, cut, dim, resolution)
    for _ in range(refine):
        if res.status != EXACT_UNRESOLVED:
            break
        n, m, q = _finer(n, m, q, 1.4, a, dim)
        res = hcs_grid(alpha, mu, scale, gas, zeta, n, m, q, map_scale, cut, dim, resolution)
    return res


def heavy_hcs(alpha, mu, scale, gas, zeta, n, m, q, fp=None, dim=3):
    """The impurity HCS on the grid the Fokker–Planck limit places (`brownian.shell`): a sinh map
    at its shell (ordered phase) or from c = 0 over its range (disordered); dim = 2: hard disks."""
    c_peak, width, c_lo, c_hi = brownian.shell(alpha, mu, scale, gas, zeta, dim) if fp is None else fp
    # from c = 0 even where Φ1 is a shell far from it: a grid cut at the shell's inner edge loses
    # the gain below it and grows spurious l = 1 modes there (Re λ > 0, moving with n)
    if c_peak > 0:
        grid = sinh_grid(n, c_peak, width, 0.0, c_hi)
    else:
        grid = sinh_grid(n, 0.0, c_hi / 2, 0.0, c_hi)
    res = hcs_on(alpha, mu, scale, gas, zeta, grid, m, q, c_peak if c_peak > 0 else width, dim)
    res.ops["heavy"] = True
    return res


def heavy_pair(alpha, mu, scale, gas, zeta, dim=3):
    """(finer, coarser, fp): the first two successive HEAVY_GRIDS on which Φ1 is resolved and γ
    agrees to HEAVY_RTOL, and the Fokker–Planck solution; (None, None, fp) where none do."""
    fp = brownian.solve(alpha, mu, scale, gas, zeta, dim=dim)
    if heavy_alone(fp, mu, dim, HEAVY_RTOL)[2] <= HEAVY_RTOL:
        return None, None, fp             # the heavy-intruder method is accurate enough alone
    where = (fp.shell, fp.width, fp.c_lo, fp.c_hi)
    prev = None
    for k, (n, m, q) in enumerate(HEAVY_GRIDS):
        if prev is None and k == len(HEAVY_GRIDS) - 1:
            break                         # the last grid has no resolved partner: it could not answer
        h = heavy_hcs(alpha, mu, scale, gas, zeta, n, m, q, where, dim)
        if h.status == OK and prev is not None and abs(h.gamma / prev.gamma - 1) <= HEAVY_RTOL:
            return h, prev, fp
        prev = h if h.status == OK else None
    return None, None, fp


@lru_cache(maxsize=256)
def _thermal_speed(alpha, mu, scale, zeta, dim):
    """`thermal_speed` per point (each grid of a point and its refinements asks for it)."""
    return thermal_speed(alpha, mu, scale, zeta, dim)


@np.errstate(under="ignore")      # e^{-w²}, e^{-c²} and the tail of Φ1 underflow by design
def hcs_grid(alpha, mu, scale, gas, zeta, n, m, q, map_scale, cut, dim=3, resolution=RESOLUTION):
    """The impurity HCS on one grid (no refinement): Φ1 as the null vector of L0, γ from it."""
    a = (1.0 + alpha) / (1.0 + mu)
    coef, s = tuple(gas), scale
    thermal = _thermal_speed(float(alpha), float(mu), float(s), float(zeta), dim)
    L = map_scale * thermal
    # the relaxed check only on grids coarser than the default (`first_grid`, and its finer partner)
    res = resolution if n < DEFAULT_GRID["n"] else RESOLUTION
    return hcs_on(alpha, mu, scale, gas, zeta, mapped_grid(n, L, cut * thermal), m, q, thermal, dim, res)


@np.errstate(under="ignore")
def hcs_on(alpha, mu, scale, gas, zeta, grid, m, q, c_norm, dim=3, resolution=RESOLUTION):
    """The impurity HCS on a given `Grid`: Φ1 as the null vector of L0 (the normalization row at
    the node nearest the speed c_norm, where Φ1 is large), γ from it; dim = 2: hard disks (the
    drift (ζ*/2)(d + c d/dc), ∫Φ1 d^dc = 1 and γ = (2μ/d)⟨c²⟩ of the module docstring)."""
    a = (1.0 + alpha) / (1.0 + mu)
    coef, s = tuple(gas), scale
    n = grid.c.size
    G0, G1 = gain_matrices(grid, a, coef, m, q, dim)
    nu = loss_rate(grid.c, coef, dim)
    drift = _drift(grid, zeta, dim)
    L0 = s * (G0 - np.diag(nu)) - drift
    L1 = s * (G1 - np.diag(nu)) - drift
    # null vector: one collocation equation (at the thermal speed) is replaced by ∫Φ1 = 1;
    # it is implied by the others through number conservation (1 is a left null vector).
    k = int(np.argmin(np.abs(grid.c - c_norm)))
    phi1, gamma = _null_vector(L0, grid, k, mu, dim)
    status = OK
    peak = np.max(np.abs(phi1))
    # resolution: the tail must have decayed at the last nodes and Φ1 must not go negative beyond
    # `resolution` of the peak (and a temperature must be one)
    if not (np.all(np.isfinite(phi1)) and np.abs(phi1[-1]) < resolution * peak
            and phi1.min() > -resolution * peak and 0 < gamma < np.inf):
        status = EXACT_UNRESOLVED
    res = ExactHCS(gamma if status == OK else np.nan, status, grid.c, phi1, grid,
                   dict(L1=L1, L0=L0, s=s, zeta=zeta, a=a, a2=coef[0], gas=coef, nu=nu, n=n, m=m, q=q, dim=dim,
                        mu=mu, k=k))
    return res


def _drift(grid, zeta, dim):
    """(ζ*/2)(d + c d/dc) on the grid: the HCS scaling term of (2.16), the only place ζ* enters."""
    return 0.5 * zeta * (dim * np.eye(grid.c.size) + grid.c[:, None] * grid.ddc)


def _norm(grid, dim):
    """The weights of ∫ Φ d^dc on the grid."""
    return 4 * np.pi * grid.weight * grid.c**2 if dim == 3 else 2 * np.pi * grid.weight * grid.c


def _null_vector(L0, grid, k, mu, dim):
    """(Φ1, γ): the null vector of L0 with its collocation row k replaced by ∫Φ1 = 1, and
    γ = (2μ/d)⟨c²⟩ from it."""
    norm = _norm(grid, dim)
    M = L0.copy()
    M[k] = norm
    rhs = np.zeros(grid.c.size)
    rhs[k] = 1.0
    try:
        phi1 = np.linalg.solve(M, rhs)
    except np.linalg.LinAlgError:       # a degenerate grid (extreme μ, ω or grid options)
        phi1 = np.full(grid.c.size, np.nan)
    return phi1, 2 * mu / dim * float(norm @ (grid.c**2 * phi1))


def _dstar(grid, psi, dim):
    """D* of (D) from the l = 1 solution Ψ: −(4π/3)∫c³Ψ dc (disks: −(1/2)∫ c Ψ d²c)."""
    if dim == 3:
        return -4 * np.pi / 3 * float(grid.weight @ (grid.c**3 * psi))
    return -np.pi * float(grid.weight @ (grid.c**2 * psi))


@dataclass
class _Perturbed:
    gamma: float
    dstar: float
    status: int


def zeta_perturbed(h, delta):
    """γ and D* with the background's ζ* scaled by (1 + δ) on the grid and matrices of the solved
    HCS h (ζ* enters only the drift: two small solves, no new gain matrices) — the sensitivity
    the exact solver's `.error` takes for the background's ζ* error."""
    o, grid = h.ops, h.grid
    extra = delta * _drift(grid, o["zeta"], o["dim"])
    # the same normalization row as the solve (another row moves Φ1 by the grid's residual, which
    # near the grid's resolution is larger than the ζ* effect itself)
    phi1, gamma = _null_vector(o["L0"] - extra, grid, o["k"], o["mu"], o["dim"])
    try:
        psi = np.linalg.solve(o["L1"] - extra, grid.c * phi1)
    except np.linalg.LinAlgError:
        return _Perturbed(np.nan, np.nan, EXACT_UNRESOLVED)
    dstar = _dstar(grid, psi, o["dim"])
    ok = np.isfinite(gamma) and gamma > 0 and np.isfinite(dstar) and dstar > 0
    return _Perturbed(gamma, dstar, OK if ok else EXACT_UNRESOLVED)


def slowest(L1):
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
    fp: object = field(default=None, repr=False)   # the heavy path's `brownian.BrownianResult` it stands on

    @property
    def reason(self):
        return REASONS[self.status]


# The background's ζ* error enters `.error` (`diffusion_point`): the impurity equations see ζ* only
# as ζ*/s, and |∂ln X/∂ln ζ*| of X = γ, D* reached 8.2 over 285 random points (μ ≤ 1e3, both
# dimensions; the a_k errors of the gas table move γ, D* by ≤ 3e-8, ζ*'s by up to 2.7e-6), 7.0 at
# Fokker–Planck order over α = 0.05 … 0.99, μ = 1e2 … 1e4, ω = 0.5 … 20, and 12.3 at (0.9, 1000, 10).
# The bound ZETA_SENS × (the ζ* error) is added where the answer meets rtol with it; where it
# would not, the sensitivity is measured instead (one more first-grid solve at ζ*(1 + δ)).  Light
# impurities (μ ≤ 1) see ζ* less: 1.45 at most over their 166 points, hence ZETA_SENS_LIGHT (the
# spheres' light points then need no extra solve at rtol 1e-6)
ZETA_SENS = 30.0
ZETA_SENS_LIGHT = 2.0
# the measured change is the first grid's (or the Fokker–Planck order's): the answer's own grid
# moves it by ~1 % (0.6 % at α = 0.54, μ = 13.5, ω = 1.76), so it counts twice
ZETA_MARGIN = 2.0


def diffusion_point(alpha, mu, scale, gas, zeta, grid, rtol=None, dim=3, lazy=True, zeta_error=0.0):
    """One point.  rtol given: a second solve on a 1.3× finer grid; the finer result is returned
    and the difference of the two is its error estimate `.error` (conservative: the method
    converges spectrally, so the finer grid's error is well below the difference — an estimate,
    no bound: from rtol COARSE_RTOL on, light impurities start on COARSE_GRID (`first_grid`), whose
    pair with its 1.3× partner understated the error at 1 of 330 sample points at rtol 1e-3, by
    1.6×, the answer still within rtol/7 of the converged one); above rtol
    up to two more refinements (a grid that does not resolve Φ1 is stepped over), then for a heavy impurity the heavy-intruder path (`heavy_diffusion`),
    and the answer with the smaller error estimate: ABOVE_RTOL (value and `.error` kept) where
    that is still above rtol, EXACT_UNRESOLVED (NaN) where there is no error estimate at all.
    dim = 2: hard disks (the heavy-intruder path with their own error constants).  lazy: with rtol, the first grid's slowest
    l = 1 mode is left to the finer grid (where that fails, the point is solved again without).
    zeta_error: the relative error of the background's ζ* (the gas table's, the fixed point's),
    added to `.error` as its effect on γ and D* (`ZETA_SENS`)."""
    r, first = _diffusion_point(alpha, mu, scale, gas, zeta, grid, rtol, dim, lazy)
    if rtol is None or not zeta_error or r.status not in KEEPS_VALUE or not np.isfinite(r.error):
        return r
    r.error = r.error + _zeta_bound(r.error, rtol, alpha, mu, scale, gas, zeta, dim, zeta_error, first, r.fp,
                                    with_dstar=True)
    return _graded(r, rtol)


def _zeta_bound(error, rtol, alpha, mu, scale, gas, zeta, dim, zeta_error, first, fp, with_dstar):
    """The background ζ*'s error in an estimate (`diffusion_point`, `hcs_checked`): ZETA_SENS (light:
    ZETA_SENS_LIGHT) × zeta_error, or where error plus that exceeds rtol the change measured at
    ζ*(1 + δ) times ZETA_MARGIN — on the first grid's solution `first` (an `ExactDiffusion`, or
    an `ExactHCS` for γ alone), or (an answer of the heavy-intruder path, first None) on the
    Fokker–Planck solution fp it stands on (solved here where None); of γ and, with_dstar, of D*."""
    bound = (ZETA_SENS_LIGHT if mu <= 1.0 else ZETA_SENS) * zeta_error
    if error + bound <= rtol:
        return bound
    if first is not None:
        p = zeta_perturbed(getattr(first, "hcs", first), zeta_error)
    else:
        first = fp if fp is not None else brownian.solve(alpha, mu, scale, gas, zeta, dim=dim)
        p = brownian.solve(alpha, mu, scale, gas, zeta * (1.0 + zeta_error), dim=dim)
    if p.status not in (OK, SLOW_RELAXATION) or first.status not in (OK, SLOW_RELAXATION):
        return bound
    change = abs(p.gamma / first.gamma - 1)
    return ZETA_MARGIN * (max(change, abs(p.dstar / first.dstar - 1)) if with_dstar else change)


def _diffusion_point(alpha, mu, scale, gas, zeta, grid, rtol, dim, lazy):
    """`diffusion_point` on its background as given: (the answer, the first grid's solution where
    the answer stands on grids, else None)."""
    g = first_grid(grid, rtol, (1.0 + alpha) / (1.0 + mu))
    g0 = g
    # with rtol the first grid's slowest mode is not computed: the finer grid's is the answer's
    # (where no finer grid resolves, the first grid is solved again with it)
    lazy = lazy and rtol is not None
    heavy = ((1.0 + alpha) / (1.0 + mu) < HEAVY_A and g.get("refine", REFINE) > 0
             and heavy_in_range(mu, scale))
    fp = None
    if heavy and km_error(mu, dim) <= (HEAVY_RTOL if rtol is None else rtol):
        # the heavy-intruder expansion alone may meet the tolerance: where its error at this point
        # (`heavy_alone`) does, the cheapest answer, without the grids (which beyond μ_c fail and
        # refine up to n = 109 first: 50 ms of a 52 ms point at μ ≥ 173, rtol 1e-3; disks: 42 of
        # 60 ms at (0.9, 1000, 10)); where it does not (a large correction ε; disks: the next order's spread),
        # the grids as for any point, the Fokker–Planck solution kept for the heavy path
        fp = brownian.solve(alpha, mu, scale, gas, zeta, dim=dim)
        tol = HEAVY_RTOL if rtol is None else rtol
        if heavy_alone(fp, mu, dim, tol)[2] <= tol:
            return _graded(heavy_diffusion(alpha, mu, scale, gas, zeta, rtol, dim, fp), rtol), None
    if heavy and (1.0 + alpha) / (1.0 + mu) < GRID_SKIP_A:      # the regular grids would only fail first
        return _graded(heavy_diffusion(alpha, mu, scale, gas, zeta, rtol, dim, fp), rtol), None
    r = diffusion_grid(alpha, mu, scale, gas, zeta, g, dim, slowest_mode=not lazy)
    if heavy and r.status == EXACT_UNRESOLVED:
        return _graded(heavy_diffusion(alpha, mu, scale, gas, zeta, rtol, dim, fp), rtol), None
    if rtol is None or r.status not in (OK, SLOW_RELAXATION):
        return r, None
    first = r
    used = r.hcs.ops
    size, a = (used["n"], used["m"], used["q"]), used["a"]
    refined = False
    # up to three 1.3× finer grids; one on which Φ1 is not resolved is stepped over (a light
    # impurity at α = 0.17, μ = 0.0016, ω = 3: n = 52 has negative values, n = 40, 67, 87 agree)
    for attempt in range(3):
        size = _finer(*size, 1.3, a, dim)
        g = dict(g, n=size[0], m=size[1], q=size[2], refine=0)
        fine = diffusion_grid(alpha, mu, scale, gas, zeta, g, dim)
        if fine.status not in (OK, SLOW_RELAXATION):
            continue
        fine.error = max(abs(fine.dstar / r.dstar - 1), abs(fine.gamma / r.gamma - 1))
        r, refined = fine, True
        if r.error <= rtol:
            break
    if not refined:
        if lazy:
            # no finer grid resolved: the first grid's own slowest mode decides after all (the
            # finer grids, deterministic, are not tried again)
            r = diffusion_grid(alpha, mu, scale, gas, zeta, g0, dim)
            if heavy and r.status == EXACT_UNRESOLVED:
                return _graded(heavy_diffusion(alpha, mu, scale, gas, zeta, rtol, dim, fp), rtol), None
            if r.status not in (OK, SLOW_RELAXATION):
                return r, None
        r.error = np.inf
    if not r.error <= rtol and heavy:
        h = heavy_diffusion(alpha, mu, scale, gas, zeta, rtol, dim, fp)
        if h.error < r.error or not np.isfinite(r.error):
            r, first = h, None
    return _graded(r, rtol), first


def _graded(r, rtol):
    """r with its status for the tolerance asked: ABOVE_RTOL where a kept value's estimated error
    exceeds rtol, EXACT_UNRESOLVED (NaN) where it has no finite estimate; rtol None: r as it is."""
    if rtol is None or r.status not in (OK, SLOW_RELAXATION) or r.error <= rtol:
        return r
    if np.isfinite(r.error):
        r.status = ABOVE_RTOL
    else:
        r.status, r.dstar, r.gamma = EXACT_UNRESOLVED, np.nan, np.nan
    return r


@np.errstate(under="ignore")
def heavy_diffusion(alpha, mu, scale, gas, zeta, rtol=None, dim=3, fp=None):
    """A heavy impurity: the heavy-intruder method (brownian.py; its solution fp where the caller
    has it) where its error (`heavy_alone`) is within rtol (HEAVY_RTOL if None); else the Fokker–Planck-placed grids (`heavy_hcs`), D* and γ
    from the first two successive HEAVY_GRIDS that agree to the tolerance, `.error` their
    difference; where none do, whichever of the heavy-intruder method (with its error) and the
    closest pair of successive grids has the smaller error.  dim = 2: hard disks."""
    tol = HEAVY_RTOL if rtol is None else rtol
    if fp is None:
        fp = brownian.solve(alpha, mu, scale, gas, zeta, dim=dim)
    fp_gamma, fp_dstar, km_err = heavy_alone(fp, mu, dim, tol)
    best = None
    if not km_err <= tol:
        where = (fp.shell, fp.width, fp.c_lo, fp.c_hi)
        prev = None
        for k, (n, m, q) in enumerate(HEAVY_GRIDS):
            if prev is None and k == len(HEAVY_GRIDS) - 1:
                # an answer needs two successive resolved grids: after an unresolved one the last
                # grid (the costliest, ~70–100 ms) could only be solved in vain — deep in the ordered
                # phase at small ω, where none resolves, a third of the heavy points of a random sample
                break
            h = heavy_hcs(alpha, mu, scale, gas, zeta, n, m, q, where, dim)
            r = l1_solve(h)[0] if h.status == OK else None
            if r is not None and prev is not None:
                if r.status in (OK, SLOW_RELAXATION) and prev.status in (OK, SLOW_RELAXATION):
                    r.error = max(abs(r.dstar / prev.dstar - 1), abs(r.gamma / prev.gamma - 1))
                    if r.error <= tol:
                        r.fp = fp
                        return r
                    if best is None or r.error < best.error:
                        best = r
                elif r.status == NO_CE_SOLUTION and prev.status == NO_CE_SOLUTION and fp.status == NO_CE_SOLUTION:
                    r.fp = fp
                    return r          # two grids and the heavy-intruder method: no normal solution
            prev = r
    h = ExactHCS(fp_gamma, OK, fp.c, fp.phi1, fp.grid, dict(heavy=True, kramers_moyal=True, dim=dim))
    out = ExactDiffusion(fp_dstar, fp_gamma, fp.tau_v, fp.status, h, fp=fp)
    out.error = heavy_alone(fp, mu, dim)[2] if fp.status in (OK, SLOW_RELAXATION) else np.nan
    if best is not None and not best.error >= out.error:
        best.fp = fp
        return best
    return out


@np.errstate(under="ignore")
def diffusion_grid(alpha, mu, scale, gas, zeta, g, dim=3, slowest_mode=True):
    """One grid (with the HCS's own refinements), then, where it finds no normal solution, up to
    `refine` 1.4× finer grids: λ ≥ 0 on a grid whose Φ1 passed its checks is also what growing
    spurious collocation modes of L1 look like (complex pairs with Re λ > 0, heavy impurities at
    large ω: at α = 0.7, μ = 215.4, ω = 8.66, a point of the (μ, ω) stability map, the n = 40 and 48
    grids have them, n = 56 … 100 agree on τ_v = 44.84).  NO_CE_SOLUTION only where the last two grids both have no normal solution
    and agree on the slowest eigenvalue; where they disagree, or refine = 0, EXACT_UNRESOLVED.
    slowest_mode=False: a first grid with D* > 0 is returned without its slowest mode (`l1_solve`)."""
    if g.get("n") is None or g.get("m") is None:         # grid options as `exact.grid_options` leaves them
        g = first_grid(g, None)
    refine = g.get("refine", REFINE)
    n, m, q = g["n"], g["m"], g["q"]
    res = g.get("resolution", RESOLUTION)
    h = hcs_point(alpha, mu, scale, gas, zeta, n, m, q, g["scale"], g["cut"], refine, heavy=False, dim=dim,
                  resolution=res, predict=g.get("predict", False))
    r, lam = l1_solve(h, slowest_mode)
    if r.status != OK and not slowest_mode:
        r, lam = l1_solve(h)
    prev = None
    for _ in range(refine):
        if r.status != NO_CE_SOLUTION:
            return r
        prev = lam
        used = r.hcs.ops
        n, m, q = _finer(used["n"], used["m"], used["q"], 1.4, used["a"], dim)
        h = hcs_point(alpha, mu, scale, gas, zeta, n, m, q, g["scale"], g["cut"], 0, heavy=False, dim=dim,
                      resolution=res)
        r, lam = l1_solve(h)
    # without a second grid (refine=0) nothing confirms the growing mode
    if r.status == NO_CE_SOLUTION and (prev is None or
                                       not abs(lam - prev) <= 1e-2 * (abs(lam) + 1e-2 * r.hcs.ops["zeta"])):
        r.status = EXACT_UNRESOLVED
    return r


def l1_solve(h, slowest_mode=True):
    """(ExactDiffusion, λ) on the grid of the HCS h: D* of (D), the slowest l = 1 eigenvalue λ.
    slowest_mode=False: D* alone (λ and τ_v NaN; the status OK where D* > 0), for the coarser grid
    of a two-grid error estimate, whose slowest mode the finer grid's decides (`diffusion_point`)."""
    if h.status != OK:
        return ExactDiffusion(np.nan, np.nan, np.nan, h.status, h), np.nan
    L1 = h.ops["L1"]
    try:
        psi = np.linalg.solve(L1, h.c * h.phi1)
        lam = slowest(L1) if slowest_mode else -np.inf
    except np.linalg.LinAlgError:       # singular or non-finite L1: no answer on this grid
        return ExactDiffusion(np.nan, np.nan, np.nan, EXACT_UNRESOLVED, h), np.nan
    dstar = _dstar(h.grid, psi, h.ops.get("dim", 3))
    tau = -1.0 / lam if lam < 0 else np.inf
    status = OK
    if not lam < 0 or not dstar > 0:
        status, dstar = NO_CE_SOLUTION, np.nan
    elif tau > SLOW_TAU:
        status = SLOW_RELAXATION
    if not slowest_mode:
        tau, lam = np.nan, np.nan
    return ExactDiffusion(dstar, h.gamma, tau, status, h), lam


@lru_cache(maxsize=256)
def sonine_background(alpha22, dim=3):
    """(a2, …, a5, dilute ζ*) of the gas HCS at Sonine order HCS_MAX, as the tail-resolving
    solvers take a background (zeros above HCS_MAX); the first-Sonine gas of (2.15) where that
    solve has no solution.  dim = 2: the disks' gas (coefficients of L_k^(0))."""
    kernels = kernels_of(dim)
    coef, zeta, status = hcs_sonine.gas(np.array([alpha22]), HCS_MAX, dim)
    if status[0] == OK:
        a = [float(coef[0, k]) for k in range(1, HCS_MAX)] + [0.0] * (GAS_K - HCS_MAX)
        return (*a[:GAS_K - 1], float(zeta[0]))
    c2 = float(kernels.c2_hcs(alpha22))
    return (c2 / 2,) + (0.0,) * (GAS_K - 2) + (float(kernels.zeta_star_dilute(alpha22, c2)),)

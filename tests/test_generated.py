"""generated/ (the emitted NumPy kernels) and tracerdiff (the API over them) against independent references.

1. Accuracy: every kernel of derive.codegen.kernels() against a 50-digit mpmath evaluation of
   the same SymPy expressions, at 1200 seeded random points and on a grid of probes near
   α → 1 and at extreme θ.  The condition number of each value,
       κ = Σ_i |x_i ∂f/∂x_i| / |f|      (inputs x_i as the kernel receives them),
   is measured in mpmath (forward difference, relative step 1e-20 at 50 digits).  Criteria:
     - well conditioned (κ ≤ K_WELL = 100, so rounding the inputs alone moves f by ≤ 2.2e-14):
       relative error ≤ 1e-12;
     - ill conditioned (κ > K_WELL): excluded from the 1e-12 bound, but the error must still be
       explained by the conditioning: error ≤ LOSS_MAX·κ·eps (LOSS_MAX = 256);
     - digit loss: at every point the loss factor L = error/(max(κ, 1)·eps) ≤ LOSS_MAX — a form
       that loses more than ~2.4 digits beyond what the conditioning allows fails, however
       small the error is in absolute terms.
   κ is only evaluated where the error exceeds LOSS_MAX·eps (elsewhere every criterion holds
   whatever κ is), so the exclusions reported are the ones that mattered.
2. γ of temperature_ratio against mpmath.findroot (30+ digits) on the cooling condition (c11)
   built here from derive's SymPy expressions (Enskog form for φ > 0).
3. Physics limits, 4. failure regimes and bad input, 5. import isolation (no SymPy at import).

A summary (max errors per kernel, exclusions, γ agreement) is printed at the end of the module.
"""
import math
import os
import subprocess
import sys
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

import tracerdiff as td
from derive.emit import arg_name
from generated import _kernels as K
from tracerdiff.solvers import first_sonine
from tracerdiff.solvers.maxwellian import mu_c_estimate
from tracerdiff.validate import collision_scale, size_ratio

ROOT = Path(__file__).resolve().parent.parent
EPS = float(np.finfo(float).eps)
RTOL = 1e-12
K_WELL = 100.0
LOSS_MAX = 256.0
DPS = 50
N_RANDOM = 1200
SEED = 20240611
KERNEL_NAMES = sorted(n for n, f in vars(K).items()
                      if callable(f) and getattr(f, "__module__", None) == K.__name__)
NU_KERNELS = {"dstar_first", "dstar_second", "sonine_determinant"}
SUMMARY = {}


@pytest.fixture(scope="module", autouse=True)
def _summary():
    """The module's measured figures go to the shared report (tests/conftest.py)."""
    yield
    import conftest
    for k in sorted(SUMMARY):
        conftest.record(__name__, k.removeprefix("kernel:"), SUMMARY[k])


# --- the SymPy side (computed once) ---------------------------------------------------------

@pytest.fixture(scope="module")
def codegen():
    from derive import codegen
    return codegen


@pytest.fixture(scope="module")
def kernel_set(codegen):
    return {k.name: k for k in codegen.kernels()}


def test_every_emitted_kernel_is_covered(kernel_set):
    assert sorted(kernel_set) == KERNEL_NAMES
    for k in kernel_set.values():
        for e in tuple(k.exprs) + tuple(k.ref):
            assert not sp.sympify(e).atoms(sp.Float), f"{k.name}: float constants would cap the reference"


# --- parameter points -------------------------------------------------------------------------

def _loguniform(rng, lo, hi, n):
    return np.exp(rng.uniform(math.log(lo), math.log(hi), n))


def _with_nus(p):
    """Add the ν-symbol arguments: ν's from the nu_star kernel (×χ12), ζ from ζ*(α22, c2) (×χ22)."""
    chi12 = K.chi12(p["phi"], p["omega"])
    chi22 = K.chi22(p["phi"])
    nus = K.nu_star(p["theta"], p["mu"], p["alpha"], p["c2"], p["s12"])
    for name, v in zip(("nu_a", "nu_b", "nu_c", "nu_d"), nus):
        p[name] = chi12 * v
    p["zeta"] = chi22 * K.zeta_star_dilute(p["alpha22"], p["c2"])
    return p


def random_points(n=N_RANDOM, seed=SEED):
    rng = np.random.default_rng(seed)
    mu = _loguniform(rng, 1e-3, 1e3, n)
    gamma = _loguniform(rng, 0.2, 5.0, n)
    omega = _loguniform(rng, 0.1, 10.0, n)
    p = dict(mu=mu, gamma=gamma, theta=mu / gamma, mu21=1.0 / (1.0 + mu), omega=omega,
             s12=size_ratio(omega), alpha=rng.uniform(0.05, 1.0, n),
             alpha22=rng.uniform(0.05, 1.0, n), c1=rng.uniform(-0.3, 0.3, n),
             c2=rng.uniform(-0.3, 0.3, n), phi=rng.choice([0.0, 0.2, 0.4], n))
    return _with_nus(p)


PROBE_THETA = (1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3)
PROBE_ALPHA = (0.5, 1 - 1e-6, 1 - 1e-9, 1.0)
PROBE_GAMMA = (0.2, 1.0, 5.0)
PROBE_C2 = (-0.2, 0.1)


def probe_points():
    """θ ∈ {1e-3 … 1e3} × α = α22 ∈ {0.5, 1−1e-6, 1−1e-9, 1} × γ ∈ {0.2, 1, 5} × c2, μ = θγ."""
    rows = [(th, al, ga, cc) for th in PROBE_THETA for al in PROBE_ALPHA
            for ga in PROBE_GAMMA for cc in PROBE_C2]
    th, al, ga, cc = (np.array(c, dtype=float) for c in zip(*rows))
    n = th.size
    mu = th * ga
    omega = np.full(n, 1.6)
    p = dict(mu=mu, gamma=ga, theta=th, mu21=1.0 / (1.0 + mu), omega=omega, s12=size_ratio(omega),
             alpha=al, alpha22=al.copy(), c1=np.full(n, 0.2), c2=cc,
             phi=np.array([0.0, 0.2, 0.4])[np.arange(n) % 3])
    return _with_nus(p)


# --- kernel vs mpmath -------------------------------------------------------------------------

_CACHE = {}


def _mp_function(k):
    key = ("mpf", k.name)
    if key not in _CACHE:
        _CACHE[key] = sp.lambdify(k.args, list(k.ref), modules="mpmath", cse=True)
    return _CACHE[key]


def _kappa(f, xi):
    """Σ_i |x_i ∂f_j/∂x_i| / |f_j| for every output j, by forward differences in mpmath."""
    r0 = f(*xi)
    h = mp.mpf(10) ** -20
    s = [mp.mpf(0)] * len(r0)
    for a in range(len(xi)):
        if xi[a] == 0:
            continue
        y = list(xi)
        y[a] = xi[a] * (1 + h)
        r1 = f(*y)
        for j in range(len(r0)):
            s[j] += abs((r1[j] - r0[j]) / h)
    return [float(s[j] / abs(r0[j])) if r0[j] != 0 else math.inf for j in range(len(r0))]


def compare_kernel(codegen, k, points):
    """(err, kappa): arrays (n_outputs, n_points); kappa NaN where it was not needed."""
    names = [arg_name(a) for a in k.args]
    n = points["theta"].size
    X = [np.broadcast_to(np.asarray(points[nm], dtype=float), (n,)) for nm in names]
    with np.errstate(all="raise"):
        out = getattr(K, k.name)(*X)
    outs = out if isinstance(out, tuple) else (out,)
    outs = [np.broadcast_to(np.asarray(o, dtype=float), (n,)) for o in outs]
    assert len(outs) == len(k.ref)
    f = _mp_function(k)
    err = np.zeros((len(outs), n))
    kappa = np.full((len(outs), n), np.nan)
    with mp.workdps(DPS):
        for i in range(n):
            xi = [mp.mpf(float(x[i])) for x in X]
            ref = f(*xi)
            for j, r in enumerate(ref):
                o = float(outs[j][i])
                if not math.isfinite(o):
                    err[j, i] = math.inf
                elif r == 0:
                    err[j, i] = 0.0 if o == 0 else math.inf
                else:
                    err[j, i] = float(abs((mp.mpf(o) - r) / r))
            if np.any(err[:, i] > LOSS_MAX * EPS):
                kappa[:, i] = _kappa(f, xi)
    return err, kappa


def kernel_data(codegen, kernel_set, name, which):
    key = (name, which)
    if key not in _CACHE:
        pts = random_points() if which == "random" else probe_points()
        _CACHE[key] = (pts, *compare_kernel(codegen, kernel_set[name], pts))
    return _CACHE[key]


def _where(points, i, names):
    return ", ".join(f"{nm}={points[nm][i]:.6g}" for nm in names)


def _check_accuracy(points, err, kappa, names):
    """Failures of the 1e-12 / conditioning criteria, as messages."""
    bad = []
    for j in range(err.shape[0]):
        for i in np.nonzero(err[j] > RTOL)[0]:
            kap = kappa[j, i]
            if kap <= K_WELL or err[j, i] > LOSS_MAX * kap * EPS:
                bad.append(f"output {j}: err {err[j, i]:.3e}, kappa {kap:.3e} at {_where(points, i, names)}")
    return bad


def _loss(err, kappa):
    with np.errstate(invalid="ignore"):
        return np.where(np.isnan(kappa), 0.0, err / (np.maximum(np.nan_to_num(kappa, nan=1.0), 1.0) * EPS))


@pytest.mark.parametrize("name", KERNEL_NAMES)
def test_kernel_accuracy_random_points(codegen, kernel_set, name):
    """≥ 1000 random points over the physical domain: ≤ 1e-12 where κ ≤ 100, ≤ 256 κ eps elsewhere."""
    k = kernel_set[name]
    names = [arg_name(a) for a in k.args]
    pts, err, kappa = kernel_data(codegen, kernel_set, name, "random")
    assert err.shape[1] >= 1000
    excluded = np.nansum(kappa > K_WELL)
    well = ~(kappa > K_WELL)
    worst_well = float(np.max(np.where(well, err, 0.0)))
    SUMMARY[f"kernel:{name}|1random"] = (
        f"{name:<20s} random: max err {np.max(err):.2e}, max err (kappa<=100) {worst_well:.2e}, "
        f"{int(excluded)} pt-outputs with kappa>100 excluded from 1e-12, max L {np.max(_loss(err, kappa)):.0f}")
    bad = _check_accuracy(pts, err, kappa, names)
    assert not bad, f"{name}: {len(bad)} failures, e.g.\n" + "\n".join(bad[:8])


# c1_hcs used to be emitted as a ratio of expanded polynomials in θ, μ21, α (80-term numerator)
# and lost ~2.7 digits beyond its condition number at small θ (light impurities): L = 539 at
# θ = 0.01, μ = 0.05, α = 1, c2 = −0.2, and err 1.02e-12 at κ 95 at θ = 1e-3, μ = 0.001 (formerly the
# strict xfail C1_DIGIT_LOSS).  The expanded denominator has a double zero at a(1+θ) = 2, θ = 0
# that its terms cancel into; c1, ζ1 are now emitted in B = a(1+θ) − 2 computed from μ directly
# (derive.codegen.LET_B), where the denominator is 35B − 104θ + ... and nothing cancels.
@pytest.mark.parametrize("name", KERNEL_NAMES)
def test_kernel_no_digit_loss_near_elastic_and_extreme_theta(codegen, kernel_set, name):
    """Probes α = α22 → 1 (1−1e-6, 1−1e-9, 1) and θ from 1e-3 to 1e3 (plus the random points):
    no loss beyond the conditioning (L ≤ 256), and ≤ 1e-12 where κ ≤ 100 at the probes."""
    k = kernel_set[name]
    names = [arg_name(a) for a in k.args]
    pts, err, kappa = kernel_data(codegen, kernel_set, name, "probe")
    rpts, rerr, rkappa = kernel_data(codegen, kernel_set, name, "random")
    bad = _check_accuracy(pts, err, kappa, names)
    for p, e, kap, label in ((pts, err, kappa, "probe"), (rpts, rerr, rkappa, "random")):
        L = _loss(e, kap)
        for j in range(L.shape[0]):
            for i in np.nonzero(L[j] > LOSS_MAX)[0]:
                bad.append(f"{label} output {j}: L {L[j, i]:.0f} (err {e[j, i]:.3e}, kappa {kap[j, i]:.3e}) "
                           f"at {_where(p, i, names)}")
    SUMMARY[f"kernel:{name}|2probe"] = (
        f"{name:<20s} probes: max err {np.max(err):.2e}, max err (kappa<=100) "
        f"{float(np.max(np.where(~(kappa > K_WELL), err, 0.0))):.2e}, max L {np.max(_loss(err, kappa)):.0f}")
    assert not bad, f"{name}: {len(bad)} failures, e.g.\n" + "\n".join(bad[:8])


@pytest.mark.parametrize("name", KERNEL_NAMES)
def test_reference_is_converged(codegen, kernel_set, name):
    """The 50-digit mpmath reference agrees with an 80-digit one to 1e-30 (cse'd form included)."""
    k = kernel_set[name]
    names = [arg_name(a) for a in k.args]
    pts = random_points(12, seed=7)
    f = _mp_function(k)
    for i in range(12):
        with mp.workdps(DPS):
            r50 = f(*[mp.mpf(float(pts[nm][i])) for nm in names])
        with mp.workdps(80):
            r80 = f(*[mp.mpf(float(pts[nm][i])) for nm in names])
            for a, b in zip(r50, r80):
                assert abs(a - b) <= mp.mpf(10) ** -30 * abs(b), (name, i)


# --- 2. γ against mpmath.findroot on (c11) ----------------------------------------------------

@pytest.fixture(scope="module")
def cooling(kernel_set):
    """Residual χ12 s12² ζ1(θ) − χ22 ζ*(α22) of (c11) with c1 of (c10) and c2(α22) of (2.15)."""
    from derive import enskog
    from derive import symbols as S
    from derive.gas_hcs import gas_hcs
    from derive.impurity_hcs import impurity_hcs
    from derive.results import canonical
    imp, gas = impurity_hcs(), gas_hcs()
    cond = canonical(imp.cooling_condition, dilute=False)   # χ12 s12² (λ10+λ11c1+λ12c2) − χ22 ζ*
    assert {S.chi12, S.chi22} <= cond.free_symbols
    res = cond.xreplace({S.c1: canonical(imp.c1)}).xreplace({S.c2: gas.c2})
    assert res.free_symbols == {S.theta, S.mu21, S.alpha, S.alpha22, S.s12, S.chi12, S.chi22}
    f = sp.lambdify((S.theta, S.mu21, S.alpha, S.alpha22, S.s12, S.chi12, S.chi22), res,
                    modules="mpmath", cse=True)
    chi12 = sp.lambdify((S.phi, S.omega), enskog.chi12(), modules="mpmath")
    chi22 = sp.lambdify((S.phi,), enskog.chi22(), modules="mpmath")

    def gamma(alpha, mu, omega, alpha22, phi, dps=40, decades=(-18, 12)):
        with mp.workdps(dps):
            m, al, a22 = mp.mpf(mu), mp.mpf(alpha), mp.mpf(alpha22)
            m21, s12 = 1 / (1 + m), (1 + mp.mpf(omega)) / 2
            x12, x22 = chi12(mp.mpf(phi), mp.mpf(omega)), chi22(mp.mpf(phi))
            r = lambda th: f(th, m21, al, a22, s12, x12, x22)
            # Bracket: scan θ = μ 10^k; a sign change that is a pole of c1 fails `verify`.
            roots = []
            ks = [mp.mpf(k) / 2 for k in range(2 * decades[0], 2 * decades[1] + 1)]
            vals = [r(m * mp.mpf(10) ** k) for k in ks]
            for k0, k1, v0, v1 in zip(ks, ks[1:], vals, vals[1:]):
                if mp.sign(v0) != mp.sign(v1):
                    try:
                        th = mp.findroot(r, (m * mp.mpf(10) ** k0, m * mp.mpf(10) ** k1),
                                         solver="anderson", tol=mp.mpf(10) ** (-2 * dps + 10))
                    except ValueError:       # not a root (a pole), or did not converge
                        continue
                    th = mp.findroot(r, th, solver="secant", tol=mp.mpf(10) ** (-2 * dps + 10))
                    roots.append(m / th)
            return roots
    return gamma


def test_gamma_agrees_with_mpmath_findroot(cooling):
    rng = np.random.default_rng(SEED + 1)
    n = 50
    mu = _loguniform(rng, 1e-3, 1e3, n)
    omega = _loguniform(rng, 0.1, 10.0, n)
    al, a22 = rng.uniform(0.05, 1.0, n), rng.uniform(0.05, 1.0, n)
    phi = rng.choice([0.0, 0.2, 0.4], n)
    mu[:3], omega[:3], al[:3], a22[:3], phi[:3] = [1e-3, 1e3, 1.0], [0.1, 10, 1], [0.05, 0.05, 1], \
        [0.05, 0.05, 0.3], [0, 0.4, 0]          # corners: light/heavy at strong dissipation, α12 = 1
    near = np.array([(1 - 1e-6, 0.5, 1.0, 1 - 1e-6, 0.0), (1 - 1e-9, 20.0, 2.0, 1 - 1e-9, 0.0),
                     (1 - 1e-9, 3.0, 1.0, 0.5, 0.2), (1 - 1e-9, 1e-3, 1.0, 1 - 1e-9, 0.0),
                     (1 - 1e-6, 1e3, 0.1, 1 - 1e-6, 0.4)])           # α → 1 probes
    al, mu, omega, a22, phi = (np.concatenate([x, near[:, j]]) for j, x in enumerate((al, mu, omega, a22, phi)))
    n = al.size
    # the root of (c11) itself, also beyond the Santos–Dufty point (where the API says ORDERED_PHASE)
    with np.errstate(all="raise"):
        r = td.temperature_ratio(al, mu, omega, alpha22=a22, phi=phi, full_output=True, check_ordered=False)
    assert np.all(r.status == td.OK)
    worst, bad = 0.0, []
    for i in range(n):
        roots = cooling(al[i], mu[i], omega[i], a22[i], phi[i])
        assert len(roots) == 1, f"{len(roots)} roots at point {i}: {roots}"
        dev = abs(float(mp.mpf(float(r.gamma[i])) / roots[0] - 1))
        worst = max(worst, dev)
        if dev > 1e-13:
            bad.append((i, al[i], mu[i], omega[i], a22[i], phi[i], float(roots[0]), dev))
    SUMMARY[f"gamma vs mpmath findroot ({n} points)"] = f"max relative deviation {worst:.2e}"
    assert not bad, bad


EXTREME = [  # (α12, μ, ω, α22, φ): far corners of the input domain, γ from 1e-8 to 2e13
    (1e-3, 1e-6, 1.0, 0.5, 0.0), (0.9, 1e5, 3.0, 0.2, 0.0), (1e-4, 1e4, 0.01, 1e-4, 0.45),
    (1e-6, 1e-8, 1e3, 1e-6, 0.2), (1.0, 1e-8, 1.0, 0.5, 0.0), (0.5, 1e-4, 1e-3, 1.0, 0.0),
]


@pytest.mark.parametrize("point", EXTREME, ids=[str(p) for p in EXTREME])
def test_gamma_agrees_with_mpmath_findroot_at_extreme_points(cooling, point):
    """Beyond the 1e-3..1e3 domain: μ down to 1e-8 and up to 1e5, α down to 1e-6, φ = 0.45."""
    with np.errstate(all="raise"):
        r = td.temperature_ratio(point[0], point[1], point[2], alpha22=point[3], phi=point[4], full_output=True,
                                 check_ordered=False)           # the root of (c11), beyond μ_c too
    roots = cooling(*point, decades=(-20, 14))
    assert len(roots) == 1 and int(r.status) == td.OK, (roots, int(r.status))
    dev = abs(float(mp.mpf(float(r.gamma)) / roots[0] - 1))
    SUMMARY[f"gamma vs findroot at extreme point {point}"] = f"gamma {float(roots[0]):.6e}, deviation {dev:.1e}"
    assert dev <= 1e-13


HEAVY_NO_ROOT = (
    "NO_ROOT is spurious for very heavy impurities: gamma grows like mu^3 (theta = mu/gamma ~ mu^-2), "
    "so for mu >~ 2e4 (alpha = 0.3) the root lies below the bracket [mu 4^-20, mu 4^20] of "
    "_solve_theta; at alpha=0.3, mu=1e9, omega=1 mpmath finds the single root at theta/mu ~ 1e-25 "
    "(gamma ~ 8e25) while the API returns NaN with 'no physical root'.")


@pytest.fixture(scope="module")
def heavy_root(cooling):
    return cooling(0.3, 1e9, 1.0, 0.3, 0.0, decades=(-40, 12))


def test_heavy_impurity_cooling_condition_has_a_root(heavy_root):
    """(c11) at α = 0.3, μ = 1e9, ω = 1 has exactly one root, at θ/μ ~ 1e-25 (γ ∝ μ³)."""
    assert len(heavy_root) == 1
    assert 1e24 < heavy_root[0] < 1e27
    SUMMARY["heavy impurity alpha=0.3 mu=1e9: mpmath gamma"] = f"{float(heavy_root[0]):.6e}"


def test_heavy_impurity_root_beyond_the_bracket_is_found(heavy_root):
    """Formerly xfail (HEAVY_NO_ROOT): the bracket now reaches μ·4^-60."""
    roots = heavy_root
    r = td.temperature_ratio(0.3, 1e9, 1.0, full_output=True, check_ordered=False)   # (c11)'s root
    assert r.status == td.OK, f"status {int(r.status)} ({r.reasons}) but mpmath root gamma = {float(roots[0]):.6e}"
    assert abs(float(mp.mpf(float(r.gamma)) / roots[0] - 1)) <= 1e-13


# --- 3. physics -------------------------------------------------------------------------------

def test_mechanically_equivalent_particles():
    al = np.linspace(0.05, 1.0, 96)
    r = td.temperature_ratio(al, 1.0, 1.0, full_output=True)
    assert np.all(r.status == td.OK)
    assert np.max(np.abs(r.gamma - 1)) <= 1e-13
    assert np.max(np.abs(r.c1 - r.c2)) <= 1e-13
    c1 = td.c1(al, 1.0, 1.0)
    assert np.max(np.abs(c1 - td.c2(al))) <= 1e-13


def _elastic_check(mu, omega):
    # the closed forms themselves (the default accuracy check flags D[1] of light impurities, which
    # is 12 % from the exact D in the Lorentz limit)
    r1 = td.diffusion(1.0, mu, omega, order=1, check_accuracy=False, full_output=True)
    r2 = td.diffusion(1.0, mu, omega, order=2, check_accuracy=False, full_output=True)
    lam = td.Lambda(1.0, mu, omega)
    mason = (30 * mu**2 + 16 * mu + 13) / (30 * mu**2 + 16 * mu + 12)
    return dict(gamma=np.max(np.abs(r1.gamma - 1)), c1=np.max(np.abs(r1.c1)),
                D1=np.max(np.abs(r1.value / td.D0_1(mu, omega) - 1)),
                D2=np.max(np.abs(r2.value / td.D0_2(mu, omega) - 1)),
                Lambda=np.max(np.abs(lam / mason - 1)), status=np.all((r1.status == 0) & (r2.status == 0)))


def test_elastic_limit():
    """α12 = α22 = 1: γ = 1, c1 = c2 = 0, D[1] = D0[1], D[2] = D0[2], Λ = (3.23).  μ ≥ 0.1 here;
    the light impurities are the test below."""
    rng = np.random.default_rng(SEED + 2)
    mu, omega = _loguniform(rng, 0.1, 1e3, 200), _loguniform(rng, 0.1, 10, 200)
    d = _elastic_check(mu, omega)
    SUMMARY["elastic limit, mu in [0.1, 1e3]"] = {k: f"{v:.1e}" for k, v in d.items() if k != "status"}
    assert d["status"]
    assert td.c2(1.0) == 0 and td.zeta_star(1.0) == 0
    assert d["gamma"] <= 2 * EPS and d["c1"] <= 1e-15
    assert d["D1"] <= 1e-14 and d["D2"] <= 1e-14
    assert d["Lambda"] <= 1e-14


def test_elastic_limit_light_impurities():
    """Formerly the strict xfail ELASTIC_LIGHT (|γ−1| up to 3.0e-13, |c1| 1.1e-12, |Λ/(3.23)−1|
    2.2e-13 for μ in [1e-3, 1e-2], scaling like eps/μ: the kernels took μ21 = 1/(1+μ) and formed
    μ12 = 1 − μ21).  The kernels now take μ itself: at α12 = α22 = 1 the residual of (c11) vanishes
    exactly at θ = μ (B = 0, c2 = 0), so γ = 1 and c1 = 0 come out to the ulp, down to μ = 1e-8."""
    rng = np.random.default_rng(SEED + 3)
    mu, omega = _loguniform(rng, 1e-8, 1e-2, 200), _loguniform(rng, 0.1, 10, 200)
    mu[:2] = [1e-3, 1e-2]
    d = _elastic_check(mu, omega)
    SUMMARY["elastic limit, mu in [1e-8, 1e-2]"] = {k: f"{v:.1e}" for k, v in d.items() if k != "status"}
    assert d["status"]
    assert d["gamma"] <= 2 * EPS and d["c1"] <= 1e-15, d
    assert d["D1"] <= 4 * EPS and d["D2"] <= 8 * EPS, d
    assert d["Lambda"] <= 1e-14, d


def test_elastic_impurity_in_inelastic_gas_is_not_in_equipartition():
    mu = np.array([0.1, 0.5, 2.0, 10.0])
    gam = td.temperature_ratio(1.0, mu, 1.0, alpha22=0.8)
    assert np.all(np.abs(gam - 1) > 1e-3), gam
    assert abs(td.temperature_ratio(1.0, 1.0, 1.0, alpha22=0.8) - 1) > 1e-3   # α12 ≠ α22 breaks symmetry


def test_equipartition_path_skips_the_solver(monkeypatch):
    def boom(*a, **k):
        raise AssertionError("_solve_theta called on the equipartition path")
    monkeypatch.setattr(first_sonine, "solve_theta", boom)
    r = td.diffusion(np.array([0.3, 0.7, 0.9]), 2.0, 1.0, equipartition=True, full_output=True)
    assert np.all(r.gamma == 1.0) and np.all(r.status == td.OK)
    with pytest.raises(AssertionError, match="equipartition"):
        td.temperature_ratio(0.5, 2.0, 1.0)


def test_without_sonine_corrections_c1_c2_vanish():
    r = td.temperature_ratio([0.2, 0.6, 0.95], [0.3, 2.0, 8.0], 1.0, sonine_corrections=False, full_output=True)
    assert np.all(r.c1 == 0) and np.all(r.c2 == 0)
    d = td.diffusion([0.2, 0.6, 0.95], [0.3, 2.0, 8.0], 1.0, sonine_corrections=False, full_output=True)
    assert np.all(d.c1 == 0) and np.all(d.c2 == 0) and np.all(d.status == td.OK)
    # γ then solves λ10 = ζ*(c2=0)/s12²: check the residual directly.
    mu = np.array([0.3, 2.0, 8.0])
    th = mu / r.gamma
    res = K.zeta1_gaussian(th, mu, np.array([0.2, 0.6, 0.95]))[0] \
        - K.zeta_star_dilute(np.array([0.2, 0.6, 0.95]), 0.0)
    assert np.max(np.abs(res)) <= 1e-13


PUBLIC = {
    "temperature_ratio": lambda a, m: td.temperature_ratio(a, m, 1.5),
    "diffusion": lambda a, m: td.diffusion(a, m, 1.5),
    "diffusion1": lambda a, m: td.diffusion(a, m, 1.5, order=1),
    "diffusion_ratio": lambda a, m: td.diffusion_ratio(a, m, 1.5),
    "diffusion_ratio_elastic": lambda a, m: td.diffusion_ratio(a, m, 1.5, reference="elastic", phi=0.2),
    "c1": lambda a, m: td.c1(a, m, 1.5),
    "nu_star": lambda a, m: td.nu_star(a, m, 1.5)["nu_c"],
    "Lambda": lambda a, m: td.Lambda(a, m, 1.5),
    "c2": lambda a, m: td.c2(a),
    "zeta_star": lambda a, m: td.zeta_star(a, phi=0.1 * m / (1 + m)),
    "D0_1": lambda a, m: td.D0_1(m, a + 0.5),
    "D0_2": lambda a, m: td.D0_2(m, a + 0.5),
}


@pytest.mark.parametrize("name", sorted(PUBLIC))
def test_scalars_and_broadcasting(name):
    fn = PUBLIC[name]
    s = fn(0.7, 2.0)
    assert np.ndim(s) == 0 and isinstance(s, (float, np.floating)), type(s)
    assert np.isfinite(s)
    a = np.array([0.5, 0.7, 0.9]).reshape(3, 1)
    m = np.array([0.5, 1.0, 2.0, 4.0])
    out = np.asarray(fn(a, m))
    expect = (3, 1) if name == "c2" else (3, 4)
    assert out.shape == expect
    assert np.isclose(out[1, 2] if out.shape[1] > 1 else out[1, 0], s, rtol=1e-14)


def test_full_output_shapes():
    r = td.diffusion(np.full((3, 1), 0.6), np.array([0.5, 1.0, 2.0, 4.0]), 1.0, check_accuracy=False,
                     full_output=True)
    for x in (r.value, r.status, r.gamma, r.c1, r.c2, r.zeta_star, r.reasons):
        assert np.shape(x) == (3, 4)
    assert np.all(r.reasons == "ok")


# --- 4. failure regimes -----------------------------------------------------------------------

def _assert_failure(res, code, fragment):
    assert int(res.status) == code, (int(res.status), res.reasons)
    assert np.isnan(res.value)
    reason = str(res.reasons)
    assert reason == td.REASONS[code] and fragment in reason


def test_no_ce_solution_only_with_imposed_equipartition():
    """With the HCS γ, ν_a* − ζ*/2 stays positive up to μ = 1e3 (heavy-impurity asymptote
    (ν_a* − ζ*/2)/ζ* → 0.047, c1 → −0.457): NO_CE_SOLUTION never occurs on the HCS path (heavy
    impurities beyond the Santos–Dufty point are ORDERED_PHASE instead).  It does with γ = 1
    imposed: at α = 0.3, ω = 1, from μ ≈ 3.39 on (order 1 and 2)."""
    mu = np.logspace(-3, 3, 121)
    for al in (0.05, 0.3, 0.7):
        with np.errstate(all="raise"):
            d1 = td.diffusion(al, mu, 1.0, order=1, check_accuracy=False, full_output=True)
            nu = td.nu_star(al, mu, 1.0, check_ordered=False)    # the first-Sonine ν_a* itself, beyond μ_c too
        assert set(np.unique(d1.status).tolist()) <= {td.OK, td.ORDERED_PHASE}
        assert np.all(d1.status[mu < 1] == td.OK)
        margin = (nu["nu_a"] - d1.zeta_star / 2) / d1.zeta_star
        assert np.min(margin) > 0.04, np.min(margin)
    with np.errstate(all="raise"):
        _assert_failure(td.diffusion(0.3, 100.0, 1.0, order=1, equipartition=True, full_output=True),
                        td.NO_CE_SOLUTION, "Chapman-Enskog")
        _assert_failure(td.diffusion(0.3, 100.0, 1.0, order=2, equipartition=True, full_output=True),
                        td.NO_CE_SOLUTION, "Chapman-Enskog")
        assert int(td.diffusion(0.3, 3.3, 1.0, order=1, equipartition=True, full_output=True).status) == td.OK
        _assert_failure(td.diffusion(0.3, 3.5, 1.0, order=1, equipartition=True, full_output=True),
                        td.NO_CE_SOLUTION, "nu_a*")
    assert np.isnan(td.diffusion(0.3, 100.0, 1.0, equipartition=True))


def test_det_nonpositive_heavy_impurity_second_sonine():
    """Second Sonine: det (a11) ≤ 0 for heavy impurities at strong dissipation (α = 0.3, ω = 1:
    μ ≳ 9.1), beyond the Santos–Dufty point (μ_c ≈ 5 there): order 2 keeps DET_NONPOSITIVE (a
    structural failure keeps its code), order 1, whose number would be finite, is ORDERED_PHASE;
    the determinant of the kernels is ≤ 0 all the same, and the exact solver has a finite D."""
    with np.errstate(all="raise"):
        r = td.diffusion(0.3, 10.0, 1.0, full_output=True)
        _assert_failure(r, td.DET_NONPOSITIVE, "determinant")
        _assert_failure(td.diffusion(0.3, 10.0, 1.0, order=1, full_output=True), td.ORDERED_PHASE, "Santos-Dufty")
        nu = td.nu_star(0.3, 10.0, 1.0, check_ordered=False)     # beyond μ_c: the truncated system's ν's
        # the truncated system's reference state (the checked one is NaN beyond μ_c)
        ref = td.reference_state(0.3, 10.0, 1.0, check_ordered=False)
        det = td.kernels.sonine_determinant(nu["nu_a"], nu["nu_b"], nu["nu_c"], nu["nu_d"], ref.zeta_star, ref.gamma)
        assert det <= 0
        assert np.isnan(td.Lambda(0.3, 10.0, 1.0))
        assert np.isnan(td.diffusion_ratio(0.3, 10.0, 1.0))
    assert td.diffusion(0.3, 10.0, 1.0, order="exact") > 0


def test_d_nonpositive():
    """D[2] ≤ 0 with det > 0: small impurities at strong dissipation (α = 0.3, μ = 0.847, ω = 0.103,
    where c1 = 1.30), and with γ = 1 imposed (α = 0.3, μ = 3, ω = 1)."""
    with np.errstate(all="raise"):
        r = td.diffusion(0.3, 0.847, 0.103, full_output=True)
        _assert_failure(r, td.D_NONPOSITIVE, "D <= 0")
        assert r.c1 > 1.0
        assert int(td.diffusion(0.3, 0.847, 0.2, check_accuracy=False, full_output=True).status) == td.OK
        _assert_failure(td.diffusion(0.3, 3.0, 1.0, equipartition=True, full_output=True),
                        td.D_NONPOSITIVE, "D <= 0")


def test_no_root_status_contract():
    """The only NO_ROOT found (a scan of 1e6 points, α ∈ [1e-6, 1], μ ∈ [1e-8, 1e8], ω ∈ [1e-3, 1e3],
    φ ∈ {0, 0.2, 0.45}) was the heavy-impurity bracket limit; with the bracket at μ·4^-60 it is
    reached only for absurd masses (γ ∝ μ³: μ = 1e20 puts the root below the bracket).  The
    contract there: NaN, status NO_ROOT, the reason, and D NaN with the same status."""
    with np.errstate(all="raise"):
        r = td.temperature_ratio(0.3, 1e20, 1.0, full_output=True)
        _assert_failure(r, td.NO_ROOT, "no physical root")
        assert np.isnan(r.c1)
        d = td.diffusion(0.3, 1e20, 1.0, full_output=True)
        _assert_failure(d, td.NO_ROOT, "no physical root")


def _fake_kernels(monkeypatch, f, df, den=None):
    """Replace the residual (and c1's denominator) the γ solve sees by a synthetic one of
    (θ, μ): the solve passes each point's μ along, so μ can carry the point's root."""
    monkeypatch.setattr(td.kernels, "zeta1_hcs", lambda th, m, a, c: (f(th, m), df(th, m)))
    if den is not None:
        monkeypatch.setattr(td.kernels, "c1_denominator", lambda th, m, a: den(th, m))


def _solve(mu, **kw):
    mu = np.asarray(mu, dtype=float)
    one = np.ones_like(mu)
    return first_sonine.solve_theta(mu, 0.5 * one, 0.0 * one, 0.0 * one, True, **kw)


def test_solver_statuses_on_synthetic_residuals(monkeypatch):
    """The status logic of _solve_theta on residuals whose answer is known by construction
    (ζ1 − target > 0 left of a root is the convention): a root reached by Newton, a root behind
    a derivative of the wrong sign (found by the bracket search and bisection), a sign change
    through a pole (POLE), no sign change at all (NO_ROOT), too few iterations (NOT_CONVERGED).
    The starting value is the Gaussian guess for α = 0.5, target 0: θ0 = (0.5 + 2μ)/1.5."""
    r = np.array([1e-6, 0.3, 2.0, 5e4, 1e12])        # the roots, passed as μ
    with np.errstate(all="raise"):
        _fake_kernels(monkeypatch, lambda t, m: (m - t) * (1 + t), lambda t, m: m - 1 - 2 * t)
        th, st = _solve(r)
        assert np.all(st == td.OK) and np.max(np.abs(th / r - 1)) <= 4 * EPS, (th, st)
        _fake_kernels(monkeypatch, lambda t, m: m - t, lambda t, m: np.ones_like(t))     # wrong sign
        th, st = _solve(r)
        assert np.all(st == td.OK) and np.max(np.abs(th / r - 1)) <= 8 * EPS, (th, st)
        # Root 3μ: the solve looks for θ in [μ 4^-60, μ 4^60] only.
        _fake_kernels(monkeypatch, lambda t, m: 3 * m - t, lambda t, m: -np.ones_like(t))
        th, st = _solve(r)
        assert np.all(st == td.OK) and np.max(np.abs(th / (3 * r) - 1)) <= 4 * EPS, (th, st)
        # A pole at θ = 1.7 μ with the sign change of a root, and no root: POLE.
        p = lambda m: 1.7 * m
        _fake_kernels(monkeypatch, lambda t, m: 1 / (p(m) - t), lambda t, m: 1 / (p(m) - t) ** 2,
                      den=lambda t, m: p(m) - t)
        th, st = _solve(r)
        assert np.all(st == td.POLE) and np.all(np.isnan(th)), (th, st)
        _fake_kernels(monkeypatch, lambda t, m: 1 + t, lambda t, m: np.ones_like(t))
        th, st = _solve(r)
        assert np.all(st == td.NO_ROOT) and np.all(np.isnan(th)), (th, st)
        # Root beyond the window (θ = μ 4^61): NO_ROOT as well.
        _fake_kernels(monkeypatch, lambda t, m: m * 4.0**61 - t, lambda t, m: -np.ones_like(t))
        th, st = _solve(r)
        assert np.all(st == td.NO_ROOT), st
        _fake_kernels(monkeypatch, lambda t, m: 1e6 * m - t, lambda t, m: -1e-9 * np.ones_like(t))
        th, st = _solve(r, maxiter=3)
        assert np.all(st == td.NOT_CONVERGED) and np.all(np.isnan(th)), (th, st)


def test_solver_root_is_a_sign_change_of_the_residual():
    """Over 20000 domain points (α, α22 ∈ [0.01, 1], μ ∈ [1e-3, 1e3], ω ∈ [0.1, 10], φ ∈ {0, 0.2,
    0.4}, with and without Sonine corrections) the returned θ is a root of the emitted residual
    ζ1 − target to 1e-13: the residual is ≥ 0 at θ(1 − 1e-13) and ≤ 0 at θ(1 + 1e-13)."""
    rng = np.random.default_rng(SEED + 5)
    n = 20000
    al, a22 = rng.uniform(0.01, 1, n), rng.uniform(0.01, 1, n)
    mu, om = _loguniform(rng, 1e-3, 1e3, n), _loguniform(rng, 0.1, 10, n)
    phi = rng.choice([0.0, 0.2, 0.4], n)
    al[:50] = 1.0
    a22[:25] = 1.0
    for son in (True, False):
        with np.errstate(all="raise"):
            # the root of the emitted residual is the question, on both sides of μ_c
            r = td.temperature_ratio(al, mu, om, alpha22=a22, phi=phi, sonine_corrections=son, full_output=True,
                                     check_ordered=False)
        assert np.all(r.status == td.OK)
        th = mu / r.gamma
        target = r.zeta_star / collision_scale(om, phi)
        c2 = r.c2
        res = (lambda t: K.zeta1_hcs(t, mu, al, c2)[0] - target) if son else \
            (lambda t: K.zeta1_gaussian(t, mu, al)[0] - target)
        left, right = res(th * (1 - 1e-13)), res(th * (1 + 1e-13))
        bad = np.nonzero(~((left >= 0) & (right <= 0)))[0]
        assert bad.size == 0, [(al[i], mu[i], om[i], a22[i], phi[i], left[i], right[i]) for i in bad[:5]]


def test_physical_domain_has_no_solver_failures():
    """No NO_ROOT, POLE, NOT_CONVERGED or NO_CE_SOLUTION over the physical domain; every status
    is one of OK / DET_NONPOSITIVE / D_NONPOSITIVE / ORDERED_PHASE, and NaN exactly where
    status != OK.  Each point above the Maxwellian Santos–Dufty estimate costs one exact HCS
    check, so all but 0.5 % of the points are drawn below it (μ resampled under the estimate)."""
    rng = np.random.default_rng(SEED + 4)
    n = 12000
    al, a22 = rng.uniform(0.01, 1, n), rng.uniform(0.01, 1, n)
    mu, om = _loguniform(rng, 1e-3, 1e3, n), _loguniform(rng, 0.1, 10, n)
    phi = rng.choice([0.0, 0.2, 0.4], n)
    est = mu_c_estimate(al, a22, om, phi)
    keep = (mu < est) | (rng.random(n) < 0.005)
    mu = np.where(keep, mu, np.maximum(est, 1e-3) * rng.uniform(0.05, 1, n))
    counts = {}
    with np.errstate(all="raise"):
        for order in (1, 2):
            for son in (True, False):
                r = td.diffusion(al, mu, om, alpha22=a22, phi=phi, order=order, sonine_corrections=son,
                                 check_accuracy=False, full_output=True)
                assert set(np.unique(r.status).tolist()) <= {td.OK, td.DET_NONPOSITIVE, td.D_NONPOSITIVE,
                                                             td.ORDERED_PHASE}
                assert np.array_equal(np.isnan(r.value), r.status != td.OK)
                assert np.all(r.value[r.status == td.OK] > 0)
                counts[(order, son)] = {int(s): int(c) for s, c in zip(*np.unique(r.status, return_counts=True))}
                if order == 1:
                    assert set(np.unique(r.status).tolist()) <= {td.OK, td.ORDERED_PHASE}
    SUMMARY["status counts over 12000 domain points {(order, sonine): {status: n}}"] = counts


# --- bad input --------------------------------------------------------------------------------

BAD = [
    ("alpha", dict(alpha=0.0)), ("alpha", dict(alpha=1.5)), ("alpha", dict(alpha=float("nan"))),
    ("alpha", dict(alpha=float("inf"))), ("alpha", dict(alpha=-0.2)), ("alpha", dict(alpha=[0.5, 0.0])),
    ("alpha22", dict(alpha22=0.0)), ("alpha22", dict(alpha22=1.01)),
    ("mu", dict(mu=0.0)), ("mu", dict(mu=-1.0)), ("mu", dict(mu=float("nan"))),
    ("omega", dict(omega=0.0)), ("omega", dict(omega=-2.0)),
    ("phi", dict(phi=-0.1)), ("phi", dict(phi=0.5)), ("phi", dict(phi=float("inf"))),
]
# Not a real number at all: TypeError naming the argument (numeric strings and bools are not
# silently converted: "0.5" -> 0.5 and True -> 1.0 would be accepted by np.asarray(x, float)).
BAD_TYPE = [
    ("alpha", dict(alpha="abc")), ("mu", dict(mu="heavy")), ("omega", dict(omega=["x", 1.0])),
    ("alpha", dict(alpha=None)), ("alpha", dict(alpha="0.5")), ("mu", dict(mu="2")),
    ("omega", dict(omega=b"1.0")), ("alpha", dict(alpha=True)), ("mu", dict(mu=np.True_)),
    ("alpha", dict(alpha=[True, 0.5])), ("omega", dict(omega=np.array([1.0, 2.0]) > 1.5)),
    ("mu", dict(mu=2.0 + 0j)), ("alpha22", dict(alpha22="0.9")), ("alpha22", dict(alpha22=True)),
    ("phi", dict(phi="0.1")), ("phi", dict(phi=False)), ("omega", dict(omega=np.array(["1.0"]))),
]
GOOD = dict(alpha=0.7, mu=2.0, omega=1.0)
ENTRY_POINTS = ["temperature_ratio", "diffusion", "diffusion_ratio", "c1", "nu_star", "Lambda"]


def _call(fn, kw):
    kw = dict(kw)
    pos = (kw.pop("alpha"), kw.pop("mu"), kw.pop("omega"))
    return getattr(td, fn)(*pos, **kw)


@pytest.mark.parametrize("fn", ENTRY_POINTS)
@pytest.mark.parametrize("arg,bad", BAD, ids=[f"{a}={list(b.values())[0]!r}" for a, b in BAD])
def test_bad_input_raises_value_error_naming_the_argument(fn, arg, bad):
    with pytest.raises(ValueError, match=rf"\b{arg}\b"):
        _call(fn, dict(GOOD, **bad))


@pytest.mark.parametrize("fn", ENTRY_POINTS)
@pytest.mark.parametrize("arg,bad", BAD_TYPE, ids=[f"{a}={list(b.values())[0]!r}" for a, b in BAD_TYPE])
def test_non_numbers_raise_type_error_naming_the_argument(fn, arg, bad):
    with pytest.raises(TypeError, match=rf"\b{arg}\b"):
        _call(fn, dict(GOOD, **bad))


def test_numbers_of_every_real_kind_are_accepted():
    """ints, numpy ints and floats, lists and 0-d arrays are real numbers: same value as floats."""
    ref = td.diffusion(0.75, 2.0, 1.0)
    for args in [(0.75, 2, 1), (np.float32(0.75), np.int64(2), np.uint8(1)), ([0.75], [2.0], (1.0,)),
                 (np.array(0.75), np.array(2), 1.0)]:
        assert np.all(td.diffusion(*args) == ref), args


@pytest.mark.parametrize("call,arg", [
    (lambda: td.diffusion(0.7, 2.0, 1.0, order=11), "order"),
    (lambda: td.diffusion(0.7, 2.0, 1.0, order=0), "order"),
    (lambda: td.diffusion_ratio(0.7, 2.0, 1.0, order=11), "order"),
    (lambda: td.diffusion(0.7, 2.0, 1.0, order=True), "order"),
    (lambda: td.diffusion(0.7, 2.0, 1.0, order=2.0), "order"),
    (lambda: td.diffusion(0.7, 2.0, 1.0, order="2"), "order"),
    (lambda: td.diffusion_ratio(0.7, 2.0, 1.0, reference="foo"), "reference"),
    (lambda: td.c2(0.0), "alpha22"),
    (lambda: td.zeta_star(0.0), "alpha22"),
    (lambda: td.zeta_star(0.5, phi=0.5), "phi"),
    (lambda: td.D0_1(0.0, 1.0), "mu"),
    (lambda: td.D0_1(1.0, -1.0), "omega"),
    (lambda: td.D0_2(-1.0, 1.0), "mu"),
])
def test_bad_input_other_entry_points(call, arg):
    with pytest.raises(ValueError, match=rf"\b{arg}\b"):
        call()


@pytest.mark.parametrize("call,arg", [
    (lambda: td.c2("x"), "alpha22"), (lambda: td.c2(True), "alpha22"), (lambda: td.c2("0.5"), "alpha22"),
    (lambda: td.zeta_star("0.5"), "alpha22"), (lambda: td.zeta_star(0.5, phi="0"), "phi"),
    (lambda: td.D0_1("1", 1.0), "mu"), (lambda: td.D0_1(1.0, True), "omega"),
    (lambda: td.D0_2(1.0, "wide"), "omega"),
])
def test_non_numbers_other_entry_points(call, arg):
    with pytest.raises(TypeError, match=rf"\b{arg}\b"):
        call()


def test_lambda_is_d2_over_d1():
    """Λ is D[2]/D[1] by definition (3.19): no `order` keyword (TypeError naming it), and
    full_output gives the same Result as every function, its value the ratio of the two orders."""
    with pytest.raises(TypeError, match="order"):
        td.Lambda(0.7, 2.0, 1.0, order=2)
    r = td.Lambda(0.7, 2.0, 1.0, full_output=True)
    assert isinstance(r, td.Result) and r.status == td.OK
    want = td.diffusion(0.7, 2.0, 1.0, order=2) / td.diffusion(0.7, 2.0, 1.0, order=1)
    assert r.value == pytest.approx(want, rel=1e-14)


# --- 5. import isolation ----------------------------------------------------------------------

def test_import_does_not_pull_in_sympy():
    code = ("import tracerdiff, generated, sys; assert 'sympy' not in sys.modules; "
            "tracerdiff.diffusion(0.5, 2.0, 1.0); tracerdiff.diffusion_ratio(0.5, 2.0, 1.0, reference='elastic'); "
            "assert 'sympy' not in sys.modules, 'sympy imported lazily'")
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr

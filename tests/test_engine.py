"""The symbolic collision-moment engine (derive.collision, eqs. b7, b8, b11) against the
independent numerical reference of derive/reference/quadrature.py.

Every collision integral the derivation asks the engine for is checked at several
parameter points (θ from 0.05 to 20, μ21 from 0.01 to 0.99 with a = μ21(1+α), α from 0
to 1, c1 ≠ 0, c2 ≠ 0) to rtol 1e-10:

  ζ1 and c1 equations:  ψ = v², v⁴ with Φ1 = (2.18), Φ2 = (2.14), full and truncated;
  ν_a..ν_d (a3)-(a10):  ψ ∈ {v, S1}, Φ1 = f_{1,M}·{v, S1}, Φ2 = (2.14);
  gas–gas (2.13):       Φ1 = Φ2 = (2.14), θ = 1, a = (1+α22)/2, ψ = v², v⁴;
  general widths:       Φ2 = polynomial × e^{−β2 w²} with β2 ≠ 1.

The engine's SymPy result is evaluated exactly at rational parameter values (xreplace,
then evalf to 30 digits).  The quadrature's NumPy callables are lambdified from the
*polynomial factors* written out independently here (asserted equal to derive.sonine's
forms times their Gaussians), never from engine output.
"""
import os
import subprocess
import sys
from functools import lru_cache

import numpy as np
import pytest
import sympy as sp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from derive.reference.quadrature import (  # noqa: E402
    collision_moment_montecarlo,
    collision_moment_quadrature,
)

from derive import symbols as S  # noqa: E402
from derive.collision import UnsupportedIntegrand, collision_moment  # noqa: E402
from derive.sonine import maxwellian1, phi1, phi2  # noqa: E402

V, W = S.V, S.W
theta, a, c1, c2, alpha, alpha22 = S.theta, S.a, S.c1, S.c2, S.alpha, S.alpha22
beta2 = sp.Symbol("beta2", positive=True)   # general width of the second Gaussian

RTOL = 1e-10
DEVIATIONS = []          # (case id, relative deviation), for the summary printed at the end


def vsq(vec):
    return sum(c**2 for c in vec)


X1, X2 = vsq(V), vsq(W)
HALF5 = sp.Rational(5, 2)

# --- the polynomial factors, written out from (2.14), (2.18), (3.15)-(3.16) ------------------
# Φ1 = P1 e^{−θv²},  P1 = θ^{3/2}[1 + c1 B1],  B1 = (θ²v⁴ − 5θv² + 15/4)/4
B1 = (theta**2 * X1**2 - 5 * theta * X1 + sp.Rational(15, 4)) / 4
P1_SONINE = theta**sp.Rational(3, 2) * (1 + c1 * B1)
# Φ2 = P2 e^{−w²},  P2 = 1 + c2 B2,  B2 = (w⁴ − 5w² + 15/4)/4
B2 = (X2**2 - 5 * X2 + sp.Rational(15, 4)) / 4
P2_SONINE = 1 + c2 * B2
# the same gas polynomial in the first velocity (gas–gas collisions)
B2_V = B2.xreplace(dict(zip(W, V)))
P2_SONINE_V = 1 + c2 * B2_V
# S1(v) = (θv² − 5/2) v in reduced units, f_{1,M} = θ^{3/2} e^{−θv²}
S1 = (theta * X1 - HALF5) * V
FM = theta**sp.Rational(3, 2)
# width-β2 gas: Φ2 = β2^{3/2}[1 + c2 (β2²w⁴ − 5β2w² + 15/4)/4] e^{−β2 w²}
B2_BETA = (beta2**2 * X2**2 - 5 * beta2 * X2 + sp.Rational(15, 4)) / 4
P2_BETA = beta2**sp.Rational(3, 2) * (1 + c2 * B2_BETA)
PHI2_BETA = P2_BETA * sp.exp(-beta2 * X2)


def test_polynomial_factors_match_sonine_forms():
    """The hand-written polynomial factors are derive.sonine's distributions over their Gaussians."""
    assert sp.expand(P1_SONINE * sp.exp(-theta * X1) - phi1(V)) == 0
    assert sp.expand(P2_SONINE * sp.exp(-X2) - phi2(W)) == 0
    assert sp.expand(P2_SONINE_V * sp.exp(-X1) - phi2(V)) == 0
    assert sp.expand(FM * sp.exp(-theta * X1) - maxwellian1(V)) == 0


# --- engine calls, once per session -----------------------------------------------------------

LINEAR = ((c1, c2), 1)


@lru_cache(maxsize=None)
def engine(name):
    """The engine's exact moment for each physical case (the inputs as the derivation builds them)."""
    f1_vec_v = maxwellian1(V) * V
    f1_vec_s1 = maxwellian1(V) * S1
    calls = {
        "zeta1": lambda: collision_moment(X1, phi1(V), phi2(W), a=a),
        "zeta1_lin": lambda: collision_moment(X1, phi1(V), phi2(W), a=a, truncate=LINEAR),
        "c1eq": lambda: collision_moment(X1**2, phi1(V), phi2(W), a=a),
        "c1eq_lin": lambda: collision_moment(X1**2, phi1(V), phi2(W), a=a, truncate=LINEAR),
        "nu_a": lambda: collision_moment(V, f1_vec_v, phi2(W), a=a),
        "nu_b": lambda: collision_moment(V, f1_vec_s1, phi2(W), a=a),
        "nu_c": lambda: collision_moment(S1, f1_vec_v, phi2(W), a=a),
        "nu_d": lambda: collision_moment(S1, f1_vec_s1, phi2(W), a=a),
        "gas_v2": lambda: collision_moment(X1, phi2(V), phi2(W), a=a),
        "gas_v4": lambda: collision_moment(X1**2, phi2(V), phi2(W), a=a),
        "gas_v2_lin": lambda: collision_moment(X1, phi2(V), phi2(W), a=a, truncate=([c2], 1)),
        "gas_v4_lin": lambda: collision_moment(X1**2, phi2(V), phi2(W), a=a, truncate=([c2], 1)),
        "beta_v2": lambda: collision_moment(X1, phi1(V), PHI2_BETA, a=a),
        "beta_v4": lambda: collision_moment(X1**2, phi1(V), PHI2_BETA, a=a),
        "beta_nu_d": lambda: collision_moment(S1, f1_vec_s1, PHI2_BETA, a=a),
    }
    return calls[name]()


def value(expr, point):
    """Exact substitution of rational parameter values, then 30-digit evaluation."""
    num = sp.sympify(expr).xreplace(point).evalf(30)
    assert num.is_Number, f"free symbols left after substitution: {num.free_symbols}"
    return float(num)


def to_numpy(expr, point):
    """NumPy callable on arrays (..., 3) for a polynomial (scalar or 3-vector) in V or W."""
    if isinstance(expr, sp.MatrixBase):
        comps = [to_numpy(c, point) for c in expr]
        return lambda u: np.stack([np.broadcast_to(f(u), u.shape[:-1]) for f in comps], axis=-1)
    e = sp.sympify(expr).xreplace(point)
    vec = W if e.free_symbols & set(W) else V
    assert e.free_symbols <= set(vec), e.free_symbols
    f = sp.lambdify(list(vec), e, "numpy")
    return lambda u: np.broadcast_to(np.asarray(f(u[..., 0], u[..., 1], u[..., 2]), dtype=float),
                                     u.shape[:-1])


def quad(psi, p1, p2, point, *, n, n_psi, th=None, b2=1.0):
    th = float(point[theta]) if th is None else th
    return collision_moment_quadrature(to_numpy(psi, point), to_numpy(p1, point), to_numpy(p2, point),
                                       theta=th, a=float(point[a]), beta2=b2, n=n, n_psi=n_psi)


def assert_close(case, eng, ref, rtol=RTOL):
    dev = abs(eng - ref) / abs(ref)
    DEVIATIONS.append((case, dev))
    assert dev <= rtol, f"{case}: engine {eng!r} vs quadrature {ref!r} (rel. dev. {dev:.3e})"


@pytest.fixture(scope="module", autouse=True)
def _report_deviations():
    yield
    if DEVIATIONS:
        case, dev = max(DEVIATIONS, key=lambda t: t[1])
        print(f"\n[test_engine] {len(DEVIATIONS)} engine/quadrature comparisons, "
              f"max relative deviation {dev:.3e} ({case})")


# --- parameter points -------------------------------------------------------------------------

def R(x):
    return sp.Rational(str(x))


def impurity_point(th, m21, al, cc1, cc2):
    return {theta: R(th), a: R(m21) * (1 + R(al)), alpha: R(al), c1: R(cc1), c2: R(cc2)}


# θ ∈ [0.05, 20], μ21 ∈ [0.01, 0.99], α12 ∈ [0, 1]; c1, c2 of both signs and O(1), so that the
# Sonine corrections carry weight in the comparison.
POINTS = [
    pytest.param(impurity_point(0.05, 0.01, 0, 0.4, -0.3), id="th0.05-mu0.01-al0"),
    pytest.param(impurity_point(20, 0.99, 1, -0.25, 0.5), id="th20-mu0.99-al1"),
    pytest.param(impurity_point(0.05, 0.99, 0.5, 0.6, 0.2), id="th0.05-mu0.99-al0.5"),
    pytest.param(impurity_point(20, 0.01, 1, 0.3, -0.6), id="th20-mu0.01-al1"),
    pytest.param(impurity_point(1.3, 0.5, 0.7, -0.5, 0.35), id="th1.3-mu0.5-al0.7"),
    pytest.param(impurity_point(4, 0.25, 0, 0.8, 0.7), id="th4-mu0.25-al0"),
    pytest.param(impurity_point(0.3, 0.8, 0.9, -0.7, -0.4), id="th0.3-mu0.8-al0.9"),
]


# --- 1, 2: ζ1 (ψ = v²) and the c1 equation (ψ = v⁴) -------------------------------------------

SCALAR_MOMENTS = [pytest.param("zeta1", X1, 2, id="zeta1-v2"),
                  pytest.param("c1eq", X1**2, 4, id="c1eq-v4")]


@pytest.mark.parametrize("point", POINTS)
@pytest.mark.parametrize("name, psi, dpsi", SCALAR_MOMENTS)
def test_impurity_scalar_moment_full(name, psi, dpsi, point):
    """Full polynomial (bilinear in c1, c2) against the quadrature of the full integrand."""
    I = engine(name)
    assert I.free_symbols <= {theta, a, c1, c2}
    ref = quad(psi, P1_SONINE, P2_SONINE, point, n=8 + dpsi, n_psi=dpsi)
    assert_close(f"{name} full @ {point}", value(I, point), ref)


@pytest.mark.parametrize("point", POINTS)
@pytest.mark.parametrize("name, psi, dpsi", SCALAR_MOMENTS)
def test_impurity_scalar_moment_by_sonine_part(name, psi, dpsi, point):
    """truncate=((c1, c2), 1): the c-free, c1 and c2 coefficients each against the quadrature of
    the corresponding part of the integrand; the full result's c1·c2 coefficient likewise."""
    lin = engine(f"{name}_lin")
    full = engine(name)
    assert lin.free_symbols <= {theta, a, c1, c2}
    zero = {c1: 0, c2: 0}
    # linear in (c1, c2): its value is exactly e0 + c1 e1 + c2 e2 at any (c1, c2)
    e0 = lin.xreplace(zero)
    e1 = lin.xreplace({c1: 1, c2: 0}) - e0
    e2 = lin.xreplace({c1: 0, c2: 1}) - e0
    at = dict(point)
    assert abs(value(lin - e0 - c1 * e1 - c2 * e2, at)) <= 1e-25 * (1 + abs(value(e0, at)))
    # full − truncated = c1 c2 e12
    e12 = (full - lin).xreplace({c1: 1, c2: 1})
    assert abs(value(full - lin - c1 * c2 * e12, at)) <= 1e-25 * (1 + abs(value(e0, at)))

    fm = FM
    q00 = quad(psi, fm, sp.Integer(1), point, n=dpsi, n_psi=dpsi)
    q10 = quad(psi, fm * B1, sp.Integer(1), point, n=4 + dpsi, n_psi=dpsi)
    q01 = quad(psi, fm, B2, point, n=4 + dpsi, n_psi=dpsi)
    # The c1·c2 part is the worst-conditioned integrand of the file: at θ = 0.05 the
    # quadrature's own rounding is ~1e-10 (scatter over rule sizes n = 12..18 for ψ = v⁴ at
    # θ = 0.05, a = 0.01: |δ| ≤ 1.3e-10 around the engine value), versus ≤ 1e-12 elsewhere.
    q11 = quad(psi, fm * B1, B2, point, n=8 + dpsi, n_psi=dpsi)
    assert_close(f"{name} c^0 @ {point}", value(e0, point), q00)
    assert_close(f"{name} c1 @ {point}", value(e1, point), q10)
    assert_close(f"{name} c2 @ {point}", value(e2, point), q01)
    assert_close(f"{name} c1c2 @ {point}", value(e12, point), q11)
    # and the truncated moment at the point, against the quadrature's linear part
    assert_close(f"{name} linear @ {point}", value(lin, point),
                 q00 + float(point[c1]) * q10 + float(point[c2]) * q01)


# --- 3-6: ν_a..ν_d ----------------------------------------------------------------------------

NU_CASES = [
    pytest.param("nu_a", V, FM * V, 1, 1, id="nu_a"),
    pytest.param("nu_b", V, FM * S1, 1, 3, id="nu_b"),
    pytest.param("nu_c", S1, FM * V, 3, 1, id="nu_c"),
    pytest.param("nu_d", S1, FM * S1, 3, 3, id="nu_d"),
]


@pytest.mark.parametrize("point", POINTS)
@pytest.mark.parametrize("name, psi, p1, dpsi, dp1", NU_CASES)
def test_collision_frequency_moments(name, psi, p1, dpsi, dp1, point):
    I = engine(name)
    assert I.free_symbols <= {theta, a, c2}
    ref = quad(psi, p1, P2_SONINE, point, n=dpsi + dp1 + 4, n_psi=dpsi)
    assert_close(f"{name} @ {point}", value(I, point), ref)
    # the c2-free part separately (it dominates for small c2, the paper's regime)
    ref0 = quad(psi, p1, sp.Integer(1), point, n=dpsi + dp1, n_psi=dpsi)
    assert_close(f"{name} c2=0 @ {point}", value(I.xreplace({c2: 0}), point), ref0)


# --- 7: gas–gas collisions, θ = 1, both widths 1, a = (1+α22)/2 -------------------------------

def gas_point(al22, cc2):
    return {theta: sp.Integer(1), a: (1 + R(al22)) / 2, alpha22: R(al22), c2: R(cc2)}


GAS_POINTS = [
    pytest.param(gas_point(0, 0.45), id="al22_0"),
    pytest.param(gas_point(0.5, -0.6), id="al22_0.5"),
    pytest.param(gas_point(0.95, 0.8), id="al22_0.95"),
]
GAS_MOMENTS = [pytest.param("gas_v2", X1, 2, id="v2"), pytest.param("gas_v4", X1**2, 4, id="v4")]


@pytest.mark.parametrize("point", GAS_POINTS)
@pytest.mark.parametrize("name, psi, dpsi", GAS_MOMENTS)
def test_gas_gas_moments(name, psi, dpsi, point):
    full, lin = engine(name), engine(f"{name}_lin")
    assert full.free_symbols <= {a, c2} and lin.free_symbols <= {a, c2}
    ref = quad(psi, P2_SONINE_V, P2_SONINE, point, n=8 + dpsi, n_psi=dpsi)
    assert_close(f"{name} full @ {point}", value(full, point), ref)
    # truncate=([c2], 1): the c2-free and linear coefficients (c2 sits in both distributions)
    q0 = quad(psi, sp.Integer(1), sp.Integer(1), point, n=dpsi, n_psi=dpsi)
    q1 = (quad(psi, B2_V, sp.Integer(1), point, n=4 + dpsi, n_psi=dpsi)
          + quad(psi, sp.Integer(1), B2, point, n=4 + dpsi, n_psi=dpsi))
    e0 = lin.xreplace({c2: 0})
    e1 = lin.xreplace({c2: 1}) - e0
    assert_close(f"{name} c2^0 @ {point}", value(e0, point), q0)
    assert_close(f"{name} c2^1 @ {point}", value(e1, point), q1)
    assert abs(value(lin - e0 - c2 * e1, point)) <= 1e-25 * abs(q0)


def test_gas_gas_energy_conserved_when_elastic():
    """α22 = 1 (a = 1): the v² moment of like-particle collisions vanishes identically."""
    I = engine("gas_v2")
    assert sp.simplify(I.xreplace({a: 1})) == 0
    point = gas_point(1, 0.5)
    ref = quad(X1, P2_SONINE_V, P2_SONINE, point, n=10, n_psi=2)
    scale = abs(value(I, gas_point(0, 0.5)))
    assert abs(ref) < 1e-12 * scale


# --- 8: general Gaussian width of the second distribution --------------------------------------

def beta_point(b2, th, m21, al, cc1, cc2):
    pt = impurity_point(th, m21, al, cc1, cc2)
    pt[beta2] = R(b2)
    return pt


BETA_POINTS = [
    pytest.param(beta_point(0.25, 0.05, 0.9, 0.2, 0.5, -0.35), id="b0.25-th0.05"),
    pytest.param(beta_point(3.5, 20, 0.02, 0.8, -0.3, 0.45), id="b3.5-th20"),
    pytest.param(beta_point(0.6, 1.7, 0.5, 1, 0.7, 0.6), id="b0.6-th1.7"),
]
BETA_CASES = [
    pytest.param("beta_v2", X1, P1_SONINE, 2, 4, id="v2"),
    pytest.param("beta_v4", X1**2, P1_SONINE, 4, 4, id="v4"),
    pytest.param("beta_nu_d", S1, FM * S1, 3, 3, id="nu_d"),
]


@pytest.mark.parametrize("point", BETA_POINTS)
@pytest.mark.parametrize("name, psi, p1, dpsi, dp1", BETA_CASES)
def test_general_width(name, psi, p1, dpsi, dp1, point):
    I = engine(name)
    assert I.free_symbols <= {theta, a, c1, c2, beta2}
    ref = quad(psi, p1, P2_BETA, point, n=dpsi + dp1 + 4, n_psi=dpsi, b2=float(point[beta2]))
    assert_close(f"{name} @ {point}", value(I, point), ref)


def test_numeric_width_agrees_with_symbolic_width():
    """A rational β2 given directly to the engine gives the symbolic-β2 result at that value."""
    b = sp.Rational(7, 3)
    direct = collision_moment(X1, phi1(V), PHI2_BETA.xreplace({beta2: b}), a=a)
    point = impurity_point(2.5, 0.3, 0.4, 0.3, -0.2)
    sym = value(engine("beta_v2"), {**point, beta2: b})
    assert_close("beta_v2 numeric width", value(direct, point), sym, rtol=1e-14)
    ref = quad(X1, P1_SONINE, P2_BETA, {**point, beta2: b}, n=10, n_psi=2, b2=float(b))
    assert_close("beta_v2 numeric width vs quadrature", value(direct, point), ref)


# --- Monte Carlo, one vector case ---------------------------------------------------------------

def test_montecarlo_nu_a():
    """ν_a (ψ = v, Φ1 = f_{1,M} v, Φ2 with c2 ≠ 0) against plain Monte Carlo, 4 standard errors.
    (ν_a rather than ν_b..ν_d: the S1 weight makes their estimators ~10× noisier.)"""
    point = impurity_point(0.7, 0.6, 0.5, 0, 0.4)
    eng = value(engine("nu_a"), point)
    mean, err = collision_moment_montecarlo(
        to_numpy(V, point), to_numpy(FM * V, point), to_numpy(P2_SONINE, point),
        theta=float(point[theta]), a=float(point[a]), samples=2_000_000, seed=12345)
    assert err < 0.01 * abs(eng)          # the check has teeth
    assert abs(mean - eng) < 4 * err, (mean, err, eng)


# --- bad input ----------------------------------------------------------------------------------

GAUSS1 = sp.exp(-theta * X1)
vx, vy, vz = V


@pytest.mark.parametrize("psi, f1, match", [
    pytest.param(sp.exp(vx), GAUSS1, "polynomial", id="psi-exp"),
    pytest.param(sp.sqrt(X1), GAUSS1, "polynomial", id="psi-sqrt"),
    pytest.param(X1, sp.exp(-X1) + sp.exp(-2 * X1), "Gaussian", id="f1-two-gaussians"),
    pytest.param(X1, 1 + X1**2, "Gaussian", id="f1-no-gaussian"),
    pytest.param(X1, sp.exp(-vx**2), "form", id="f1-anisotropic-gaussian"),
    pytest.param(X1, sp.exp(+X1), "form", id="f1-growing-gaussian"),
    pytest.param(X1, vx * sp.exp(-sp.sqrt(X1)) * GAUSS1, "form", id="f1-extra-exponential"),
    pytest.param(V, GAUSS1, "3-vectors", id="vector-psi-scalar-f1"),
    pytest.param(X1, GAUSS1 * V, "3-vectors", id="scalar-psi-vector-f1"),
    pytest.param(vx, GAUSS1, "rotationally invariant", id="psi-vx-not-invariant"),
    pytest.param(X1, (1 + vz) * GAUSS1, "rotationally invariant", id="f1-not-invariant"),
    pytest.param(sp.Matrix([vx, vy]), GAUSS1 * sp.Matrix([vx, vy]), "shape", id="vector-wrong-shape"),
    pytest.param(sp.Matrix([[vx, vy, vz, vx]]), GAUSS1 * V, "shape", id="psi-wrong-shape"),
    pytest.param(V, GAUSS1 * sp.Matrix([vy, vz, vx]), "rotationally invariant", id="vector-permuted"),
])
def test_bad_input_raises(psi, f1, match):
    with pytest.raises(UnsupportedIntegrand, match=match):
        collision_moment(psi, f1, phi2(W), a=a)


def test_bad_second_distribution_raises():
    with pytest.raises(UnsupportedIntegrand, match="scalar"):
        collision_moment(V, maxwellian1(V) * V, sp.exp(-X2) * W, a=a)
    with pytest.raises(UnsupportedIntegrand, match="invariant"):
        collision_moment(X1, phi1(V), (1 + W[0]) * sp.exp(-X2), a=a)
    with pytest.raises(UnsupportedIntegrand, match="Gaussian"):
        collision_moment(X1, phi1(V), sp.exp(-X2) + sp.exp(-3 * X2), a=a)


def test_unsupported_integrand_is_value_error():
    assert issubclass(UnsupportedIntegrand, ValueError)


# --- determinism --------------------------------------------------------------------------------

def test_repeated_calls_identical():
    first = collision_moment(S1, maxwellian1(V) * S1, phi2(W), a=a)
    second = collision_moment(S1, maxwellian1(V) * S1, phi2(W), a=a)
    assert sp.srepr(first) == sp.srepr(second)
    assert sp.srepr(first) == sp.srepr(engine("nu_d"))


_SREPR_SCRIPT = """
import sympy as sp
from derive import symbols as S
from derive.collision import collision_moment
from derive.sonine import maxwellian1, phi2
V, W = S.V, S.W
S1 = (S.theta * sum(c**2 for c in V) - sp.Rational(5, 2)) * V
print(sp.srepr(collision_moment(S1, maxwellian1(V) * S1, phi2(W), a=S.a)))
"""


def test_independent_of_hash_seed():
    procs = []
    for seed in ("1", "2"):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        procs.append(subprocess.Popen([sys.executable, "-c", _SREPR_SCRIPT], env=env,
                                      stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True))
    outs = []
    for p in procs:
        out, err = p.communicate(timeout=120)
        assert p.returncode == 0, err
        outs.append(out.strip())
    assert outs[0] == outs[1]
    assert outs[0] == sp.srepr(engine("nu_d"))

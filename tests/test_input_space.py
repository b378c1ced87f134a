"""A property-based sweep over the public API's whole input space (Hypothesis).

Whatever the input — α, μ, ω, α22, φ anywhere on the float line (0, subnormal, 1e±300, the
largest double, ±inf, NaN, negative), arrays that do not broadcast, strings, None, bools where
numbers belong, every order, hcs_order, tolerance and flag — a public function does one of
three things and nothing else:

* returns a finite value with status OK (or SLOW_RELAXATION, whose value is kept);
* returns NaN with a non-OK status;
* raises ValueError or TypeError whose message names an argument of the call.

It runs under ``np.errstate(all="raise")`` with warnings as errors, so a floating-point
exception or a RuntimeWarning that escapes a public function fails the sweep too.  The
contract is the package's (README "Failure is explicit"); no expected number comes from the
code under test.  Deterministic (``derandomize=True``), sized to run in well under a minute:
the cheap models get many examples, the exact solver and order="auto" (seconds per point
where the solver refines) a few.
"""
from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, event, given, settings, strategies as st  # noqa: E402

import tracerdiff as td  # noqa: E402
from tracerdiff.solvers import exact as exact_solver  # noqa: E402
from tracerdiff.status import KEEPS_VALUE, OK  # noqa: E402

BIG = 1.7976931348623157e308
TINY = 5e-324
#: not in any argument's domain, or not a real number at all
BAD = [0.0, -0.0, -1.0, -1e-300, -BIG, 1.0 + 2.2e-16, 2.0, 1e300, math.inf, -math.inf, math.nan,
       "0.5", None, True, 1 + 0j, [0.5, "x"], [[0.5], [0.5, 0.6]], object()]

FAST = settings(derandomize=True, deadline=None, max_examples=400, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
SLOW = settings(FAST, max_examples=16)


def _log_uniform(lo, hi):
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: 10.0 ** e)


def _wide(lo, hi):
    """Mostly the physical range [lo, hi], often anywhere on (0, BIG] or an edge."""
    return st.one_of(_log_uniform(lo, hi), _log_uniform(lo, hi), _log_uniform(1e-300, 1e300),
                     st.sampled_from([TINY, 1e-300, 1e-30, 1e30, 1e300, BIG]))


#: the domain of each physical argument, edges included
VALID = {
    "alpha": st.one_of(st.floats(0.0, 1.0, exclude_min=True), st.sampled_from([1.0, 1.0, TINY, 1e-300, 1e-12])),
    "mu": _wide(1e-6, 1e6),
    "omega": _wide(1e-3, 1e3),
    "phi": st.one_of(st.just(0.0), st.floats(0.0, 0.5, exclude_max=True), st.sampled_from([TINY, 0.49999999999])),
}
VALID["alpha22"] = VALID["alpha"]


@st.composite
def value_of(draw, name):
    """A valid value of physical argument `name`: a float, or an array of 1, 2 or 3 of them
    (lengths 2 and 3 do not broadcast with each other), empty, or a (2, 1) column (which
    broadcasts with a row to a table)."""
    n = draw(st.sampled_from([0, 0, 0, 0, 1, 2, 3, "empty", "column"]))
    if n == 0:
        return draw(VALID[name])
    if n == "empty":
        return np.array([])
    if n == "column":
        return np.array([[draw(VALID[name])], [draw(VALID[name])]])
    return np.array([draw(VALID[name]) for _ in range(n)])


@st.composite
def call(draw, positional, keywords):
    """(args, kw): every argument valid; in one example of four, one of them (positional or
    keyword) replaced by a value outside its domain."""
    args = [draw(value_of(name)) for name in positional]
    kw = {}
    for name, strategy in keywords.items():
        if draw(st.booleans()):
            kw[name] = draw(strategy)
    if draw(st.integers(0, 3)) == 0:
        names = list(positional) + [k for k in keywords if k in VALID or k.endswith("rtol") or k == "order"]
        bad = draw(st.sampled_from(names))
        junk = draw(st.sampled_from(BAD))
        if bad in positional:
            args[positional.index(bad)] = junk
        else:
            kw[bad] = junk
    return args, kw


TOL = st.sampled_from([1e-3, 1e-6, 1e-10, 1e-300])
FLAG = st.sampled_from([True, False])


@st.composite
def sonine_keywords(draw, d_family=True):
    """A keyword set of the Sonine models that mostly applies together, and in one example of
    five has one keyword added whatever the others are (a combination the method would ignore
    must be refused naming it; more often than that, the conflicts would hide the numbers)."""
    hcs = draw(st.sampled_from([None, None, 1, 2, 3, 5, "auto"]))
    kw = {"alpha22": draw(value_of("alpha22")), "phi": draw(value_of("phi")), "check_ordered": draw(FLAG)}
    if hcs is not None:
        kw["hcs_order"] = hcs
    if hcs == "auto" and draw(st.booleans()):
        kw["hcs_rtol"] = draw(TOL)
    if hcs in (None, 1):
        kw["sonine_corrections"] = draw(FLAG)
        kw["equipartition"] = draw(FLAG)
    if d_family:
        order = draw(st.sampled_from([1, 2, 2, 3, 5, 10, "sonine"]))
        kw["order"] = order
        if order == "sonine":
            kw["rtol"] = draw(TOL)
        if not (order in (1, 2) and hcs in (None, 1)) and draw(st.booleans()):
            kw["float_rtol"] = draw(TOL)
    for k in [k for k in kw if draw(st.integers(0, 2)) == 0]:
        del kw[k]                   # and each one sometimes left at its default
    if draw(st.integers(0, 4)) == 0:
        extra = {"hcs_rtol": TOL, "rtol": TOL, "float_rtol": TOL, "sonine_corrections": FLAG, "equipartition": FLAG,
                 "check_ordered": FLAG,
                 # "exact" only where it is refused at once (a Sonine order of D on the exact HCS)
                 "hcs_order": st.sampled_from([1, 3, "auto"] + (["exact"] if d_family else []))}
        name = draw(st.sampled_from(sorted(extra)))
        kw[name] = draw(extra[name])
    return kw


def _names_in(msg, names):
    return any(re.search(rf"(?<![A-Za-z0-9_]){re.escape(n)}(?![A-Za-z0-9])", msg) for n in names)


def _call(fn, args, kw, arg_names):
    """fn(*args, **kw) under errstate raise and warnings-as-errors; None if it raised a
    ValueError/TypeError naming an argument (asserted), else what it returned."""
    with np.errstate(all="raise"), warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            out = fn(*args, **kw)
        except (ValueError, TypeError) as exc:
            names = list(arg_names) + [k for k in kw]
            assert _names_in(str(exc), names), f"{type(exc).__name__} names no argument of {names}: {exc}"
            event(f"{fn.__name__}: {type(exc).__name__}")
            return None
    event(f"{fn.__name__}: returned")
    return out


def _check_status(value, status, where=""):
    v = np.asarray(value, dtype=float)
    s = np.broadcast_to(np.asarray(status), v.shape)
    keeps = np.isin(s, KEEPS_VALUE)
    assert np.all(np.isfinite(v[keeps])), f"{where}: status OK with a non-finite value {v[keeps]}"
    assert np.all(np.isnan(v[~keeps])), f"{where}: non-OK status {s[~keeps]} with a value {v[~keeps]}"


def _check_result(r, where):
    assert isinstance(r, td.Result), where
    if isinstance(r.value, dict):
        for k, v in r.value.items():
            _check_status(v, r.status, f"{where}[{k}]")
    else:
        _check_status(r.value, r.status, where)
    ref = r.reference
    ok = np.asarray(ref.status) == OK
    assert np.all(np.isfinite(np.asarray(ref.gamma)[ok])), f"{where}: reference OK with non-finite gamma"
    # a value stands on its reference state: an answer on a failed state is not one
    keeps = np.isin(np.broadcast_to(np.asarray(r.status), np.shape(ok)), KEEPS_VALUE)
    assert np.all(ok[keeps]), f"{where}: a value with status {r.status} on a reference state with {ref.status}"


def _check_plain(x, where):
    v = np.asarray(x, dtype=float)
    assert not np.any(np.isinf(v)), f"{where}: infinite value {v}"


def _check(fn, args, kw, arg_names):
    out = _call(fn, args, kw, arg_names)
    where = f"{fn.__name__}{tuple(args)} {kw}"
    if out is None:
        return
    if isinstance(out, td.Result):
        _check_result(out, where)
    elif isinstance(out, td.ReferenceState):
        _check_status(out.gamma, out.status, where)
    elif isinstance(out, dict):
        for k, v in out.items():
            _check_plain(v, f"{where}[{k}]")
    else:
        _check_plain(out, where)


def _corrupt(draw, kw, names):
    """In one example of four, one keyword of `names` set outside its domain."""
    if names and draw(st.integers(0, 3)) == 0:
        kw[draw(st.sampled_from(sorted(names)))] = draw(st.sampled_from(BAD + [0, 11, "nonsense", 2.0, "2"]))
    return kw


# ----------------------------------------------------------------------------- the sweeps
PHYS = ("alpha", "mu", "omega")


@FAST
@given(st.data())
def test_sonine_models_and_reference_state(data):
    """diffusion, diffusion_ratio, Lambda at the Sonine orders, and the HCS quantities."""
    fn = data.draw(st.sampled_from([td.diffusion, td.diffusion, td.diffusion_ratio, td.Lambda, td.temperature_ratio,
                                    td.c1, td.nu_star, td.reference_state]))
    args, _ = data.draw(call(PHYS, {}))
    kw = data.draw(sonine_keywords(d_family=fn in (td.diffusion, td.diffusion_ratio)))
    if fn is td.nu_star:
        for k in ("hcs_order", "hcs_rtol", "equipartition"):
            kw.pop(k, None)
    if fn is td.c1:
        for k in ("sonine_corrections", "equipartition"):
            kw.pop(k, None)
    if fn is td.temperature_ratio:
        kw.pop("equipartition", None)
    if fn is td.diffusion_ratio:
        kw["reference"] = data.draw(st.sampled_from(["D0[1]", "elastic"]))
    kw = _corrupt(data.draw, kw, set(kw) - {"reference"})
    if fn is not td.reference_state:
        kw["full_output"] = data.draw(st.sampled_from([True, True, True, False]))
    _check(fn, args, kw, PHYS)


@FAST
@given(st.data())
def test_gas_and_elastic_functions(data):
    """c2, zeta_star (the gas alone), D0_1, D0_2 (closed forms)."""
    fn = data.draw(st.sampled_from([td.c2, td.zeta_star, td.D0_1, td.D0_2]))
    if fn in (td.c2, td.zeta_star):
        names = ("alpha22",)
        kw = {"hcs_order": data.draw(st.sampled_from([None, 1, 2, 5, "exact"]))}
        if fn is td.zeta_star:
            kw["phi"] = data.draw(value_of("phi"))
            if kw["hcs_order"] in (None, 1):
                kw["sonine_corrections"] = data.draw(FLAG)
        args, _ = data.draw(call(names, {}))
        if kw["hcs_order"] == "exact":        # the tail-resolved gas: one fixed point per α22
            args = [data.draw(VALID["alpha22"])]
        kw = _corrupt(data.draw, kw, set(kw))
    else:
        names = ("mu", "omega")
        (args, kw) = data.draw(call(names, {}))
    _check(fn, args, kw, names)


@SLOW
@given(st.data())
def test_exact_solver_and_auto(data):
    """order="exact" and "auto", hcs_order="exact", and the solver module's entry point; scalar
    points (a grid solve each), μ up to 1e3 and down to 1e-6 besides the extremes."""
    args = [data.draw(VALID["alpha"]),
            data.draw(st.one_of(_log_uniform(1e-6, 1e3), st.sampled_from([1e-300, 1e300, BIG]))),
            data.draw(st.one_of(_log_uniform(1e-2, 1e2), st.sampled_from([1e-300, 1e300])))]
    which = data.draw(st.sampled_from(["exact", "auto", "ratio", "hcs", "solver"]))
    kw = {"phi": data.draw(st.sampled_from([0.0, 0.0, 0.2]))}
    if which != "hcs" and data.draw(st.booleans()):
        kw["rtol"] = data.draw(st.sampled_from([1e-3, 1e-6]))
    if which in ("exact", "auto"):
        fn, kw["order"] = td.diffusion, which
    elif which == "ratio":
        fn, kw["order"] = td.diffusion_ratio, data.draw(st.sampled_from(["exact", "auto"]))
        kw["reference"] = "elastic"
    elif which == "hcs":
        fn, kw["hcs_order"] = td.temperature_ratio, "exact"
    else:
        fn = exact_solver.diffusion
        if data.draw(st.booleans()):
            kw["zeta"] = data.draw(st.sampled_from([0.3, 1e-300, 1e300]))
        if data.draw(st.booleans()):
            kw["gas"] = data.draw(st.sampled_from(["sonine", (0.01,), (0.0, 0.0, 0.0, 0.0)]))
    if data.draw(st.integers(0, 3)) == 0:       # one argument outside its domain
        bad = data.draw(st.sampled_from(["alpha", "mu", "omega", *kw]))
        junk = data.draw(st.sampled_from(BAD))
        if bad in PHYS:
            args[PHYS.index(bad)] = junk
        else:
            kw[bad] = junk
    kw["full_output"] = True
    out = _call(fn, args, kw, PHYS)
    if out is None:
        return
    if isinstance(out, dict):       # the solver module's dict of arrays
        _check_status(out["dstar"], out["status"], f"exact.diffusion{tuple(args)} {kw}")
    else:
        _check_result(out, f"{fn.__name__}{tuple(args)} {kw}")


@settings(FAST, max_examples=200)
@given(st.data())
def test_hard_disks(data):
    """dim=2 through the same public functions: the same three outcomes, plus NotImplementedError
    naming ``dim`` where a method has no 2-D form yet (never a 3-D number), and only there: D at
    the Sonine orders on the first Sonine HCS and the HCS orders 1 … 5 are available."""
    fn = data.draw(st.sampled_from([td.diffusion, td.diffusion_ratio, td.Lambda, td.temperature_ratio, td.c1,
                                    td.nu_star, td.reference_state, td.D0_1, td.D0_2]))
    if fn in (td.D0_1, td.D0_2):
        args, kw = data.draw(call(("mu", "omega"), {}))
        names = ("mu", "omega")
    else:
        args, _ = data.draw(call(PHYS, {}))
        kw = data.draw(sonine_keywords(d_family=fn in (td.diffusion, td.diffusion_ratio)))
        kw["phi"] = 0.0 if data.draw(st.booleans()) else kw.get("phi", 0.0)
        for k in {td.nu_star: ("hcs_order", "hcs_rtol", "equipartition"),
                  td.c1: ("sonine_corrections", "equipartition"),
                  td.temperature_ratio: ("equipartition",)}.get(fn, ()):
            kw.pop(k, None)
        if fn is td.diffusion_ratio:
            kw["reference"] = "D0[1]"
        if fn is not td.reference_state:
            kw["full_output"] = data.draw(st.sampled_from([True, False]))
        names = PHYS
    kw["dim"] = data.draw(st.sampled_from([2, 2, 2, 2, 3, 1, 2.0, "2", True]))
    # Available for disks (never NotImplementedError): the Sonine orders of D on the first Sonine
    # HCS (with either accuracy check), and the reference state at the Sonine HCS orders.
    disks = kw["dim"] == 2 and type(kw["dim"]) is int
    available = disks and (
        (fn in (td.diffusion, td.diffusion_ratio) and kw.get("order", 2) in (1, 2, 3, 5, 10, "sonine")
         and kw.get("hcs_order") in (None, 1))
        or (fn in (td.temperature_ratio, td.c1, td.reference_state) and kw.get("hcs_order") in (None, 1, 2, 3, 5)))
    try:
        _check(fn, args, kw, names)
    except NotImplementedError as exc:
        assert "dim" in str(exc), f"NotImplementedError names no dim: {exc}"
        assert not available, f"{fn.__name__}({kw}) is available for disks: {exc}"
        event(f"{fn.__name__}: NotImplementedError")


@settings(FAST, max_examples=120)
@given(st.data())
def test_hard_disks_physical_inputs_return_values(data):
    """The disks' sweep above spends its draws on the error branches; this one draws only
    physical points (α ∈ [0.05, 1], μ ∈ [1e-3, 1e3], ω ∈ [0.1, 10], φ ∈ [0, 0.3], arrays of up
    to 3 points) and the models disks have, so the value branch is exercised: the same oracle
    (a kept value stands on an OK state, NaN carries a non-OK status) and, for γ on the first
    Sonine HCS, a value at every point short of the ordered phase."""
    n = data.draw(st.integers(1, 3))
    pts = st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n)
    alpha = np.array(data.draw(pts))
    mu = 10.0 ** np.array(data.draw(st.lists(st.floats(-3, 3), min_size=n, max_size=n)))
    omega = 10.0 ** np.array(data.draw(st.lists(st.floats(-1, 1), min_size=n, max_size=n)))
    phi = data.draw(st.sampled_from([0.0, 0.1, 0.3]))
    fn = data.draw(st.sampled_from([td.diffusion, td.diffusion_ratio, td.temperature_ratio, td.c1, td.nu_star,
                                    td.Lambda, td.reference_state]))
    kw = dict(phi=phi, dim=2)
    if fn in (td.diffusion, td.diffusion_ratio):
        kw["order"] = data.draw(st.sampled_from([1, 2, 3, 5, 10, "sonine"]))
        kw["check_accuracy"] = data.draw(st.sampled_from([None, False, True]))
    if fn in (td.temperature_ratio, td.c1, td.reference_state):
        kw["hcs_order"] = data.draw(st.sampled_from([None, 1, 2, 3, 5]))
    if fn is not td.reference_state:
        kw["full_output"] = True
    where = f"{fn.__name__}({alpha}, {mu}, {omega}, {kw})"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")        # the ordered-phase / accuracy warnings of kept values
        out = fn(alpha, mu, omega, **kw)
    if isinstance(out, td.ReferenceState):
        _check_status(out.gamma, out.status, where)
        values = np.asarray(out.gamma)
    else:
        _check_result(out, where)
        values = np.asarray(out.value["nu_a"] if isinstance(out.value, dict) else out.value, dtype=float)
    if fn is td.temperature_ratio and kw["hcs_order"] in (None, 1):
        # the first Sonine HCS of disks has a root at every physical point of this range: NaN only
        # as the ordered-phase check's answer beyond μ_c
        st_ = np.broadcast_to(np.asarray(out.status), values.shape)
        assert np.all(np.isfinite(values) | (st_ == td.ORDERED_PHASE)), where
    event(f"{fn.__name__}: {'value' if np.any(np.isfinite(values)) else 'NaN'}")

"""The high-precision DSMC validation set: one command reruns it.

    python -m dsmc.validation                 # every point, resuming finished replicas
    python -m dsmc.validation --plan          # the points, their sizes and estimated cost
    python -m dsmc.validation --only normal   # or: transition, heavy, or a point name
    python -m dsmc.validation --scheduler local --workers 2     # on dask (extra [distributed])
    python -m dsmc.validation --dim 2         # the hard-disk set (docs/data/validation_2d/)
    python -m dsmc.validation --table --data DIR   # TABLE.md from the point files in DIR

Every replica is stored the moment it finishes (<runs>/<settings hash>/replica_KKK.npz, default
runs/validation/), so an interrupted campaign resumes where it stopped; after every point
docs/data/validation/<name>.json is rewritten from the replicas that exist (with `complete`
saying whether all are there).  Settings, seeds and per-replica values are in each file, so
anyone can recompute the means and errors.

Measured per point (mean ± standard error over independent replicas):
  gamma = T1/T;  zeta_star = ζ/ν0 from the energy loss per unit τ (3.21);
  a2, a3 of the gas and b2, b3 of the impurities: Sonine coefficients of
  f = f_M(x)[1 + Σ_k a_k L_k^{(1/2)}(x)], x = c²/(2⟨c²⟩/3) (each species by its own
  temperature), a2 = (3/5)⟨c⁴⟩/⟨c²⟩² − 1, a3 = 1 + 3a2 − (9/35)⟨c⁶⟩/⟨c²⟩³ (engine.py).  The
  paper's (2.14), (2.18) cumulants are c2 = 2 a2 and c1 = 2 b2;
  D_star from the MSD chord (3.28b) over [window/5, window], and D/D0[1];
  for the transition set also γ/μ, the impurity kurtosis excess of a Cartesian component
  (= 3 b2), the velocity decorrelation time ∫ C(τ)/C(0) dτ, the histogram of the scaled speed
  |c1|/√⟨c1²⟩, and D*(τ) = Δ MSD/(6 Δτ) at the longest lags with whether it still rises.

Sizes (from the Maxwellian estimates of dsmc.estimates, calibrated on the committed
docs/data runs): the relative variance of D* times N1 times the measured τ is ≈ 20 τ_v, that of
γ ≈ 5 τ_E, so s.e. 0.1 % on D* and 0.05 % on γ need ≈ 400 max(τ_v, τ_E) of τ in total at
N1 = 5·10⁴ (a2 ± 2·10⁻⁴ needs far less).  That total is split over 8 replicas.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np

from . import _cli, analysis, estimates, progress as _progress
from .distributed import client_for
from .store import ReplicaStore
from .theory import exact_values, theory_values
from .runner import ENGINE_VERSION, SCHEME, VERSION, Settings, run

#: the committed point files: docs/data/validation of the checkout this module lies in
#: (an installed copy without the checkout has none: --data names the folder)
OUT = Path(__file__).resolve().parent.parent / "docs" / "data" / "validation"
RUNS = Path("runs") / "validation"
#: the hard-disk (d = 2) set
OUT_2D = OUT.parent / "validation_2d"
RUNS_2D = Path("runs") / "validation_2d"

#: precision targets of the set: s.e. of γ and D* relative, of a2 absolute
TARGETS = {"gamma_rel": 5e-4, "D_star_rel": 1e-3, "a2_gas_abs": 2e-4}


@dataclasses.dataclass(frozen=True)
class Point:
    name: str
    alpha: float
    mu: float
    omega: float
    seed: int
    kind: str = "normal"              # or "transition"
    gas: int = 50_000
    impurities: int = 50_000
    replicas: int = 8
    dt: float = 0.1
    tau_total: float | None = None    # measured τ summed over replicas; None → 400 max(τ_v, τ_E)
    relax_tau: float | None = None    # relaxation per replica in τ; None → the run's default
    window: float | None = None       # MSD window in τ; None → the run's default
    extra_replicas: int = 0           # more replicas of the same length (replica k is unchanged)
    lag: float | None = None          # Green–Kubo lag cutoff in τ; None → the run's default (8 τ_v)
    dim: int = 3                      # 3: spheres; 2: disks

    def sizing(self) -> dict:
        d = self.dim
        rt = estimates.relaxation_times(self.alpha, self.mu, self.omega, self.alpha, dim=d)
        rate = estimates.collision_rate_gas(dim=d)
        tot = self.tau_total if self.tau_total is not None else max(100.0, 400.0 * max(rt["tau_v"], rt["tau_E"]))
        per = tot / self.replicas
        skip = self.window / 5 if self.window else max(1.0, 5.0 * rt["tau_v"])
        per = max(per, 1.6 * skip)            # the run needs ≥ 1.5 skips of plateau
        relax_tau = self.relax_tau if self.relax_tau is not None else max(5.0, 8 * rt["tau_v"], 8 * rt["tau_E"])
        # collisions per τ: gas–gas (rate) N2/2, impurity–gas β_d (σ12/σ2)^{d−1} ⟨|c1 − c2|⟩ N1
        per_tau = (0.5 * rate * self.gas
                   + estimates.collision_rate_impurity(rt["gamma"], self.mu, self.omega, dim=d) * self.impurities)
        coll = per_tau * (per + relax_tau) * self.n_replicas
        return {"tau_v_est": rt["tau_v"], "tau_E_est": rt["tau_E"], "gamma_est": rt["gamma"],
                "measure_tau_per_replica": per, "relax_tau_per_replica": relax_tau,
                "measure": per * rate, "relax": relax_tau * rate, "collisions_est": coll}

    @property
    def n_replicas(self) -> int:
        return self.replicas + self.extra_replicas

    def run_kwargs(self) -> dict:
        sz = self.sizing()
        return dict(alpha=self.alpha, mu=self.mu, omega=self.omega, gas=self.gas,
                    impurities=self.impurities, replicas=self.n_replicas, dt=self.dt, seed=self.seed,
                    measure=round(sz["measure"], 1), relax=round(sz["relax"], 1), window=self.window,
                    lag=self.lag, **({} if self.dim == 3 else {"dim": self.dim}))


def _normal(name, alpha, mu, omega, seed, **kw):
    return Point(name, alpha, mu, omega, seed, **kw)


#: ≥ 12 points: light (μ = 1/8, 1/4), equal (μ = 1), heavy (μ = 4, 8, 15); α 0.5…0.9; ω ½…2.
#: Ordered cheap first.
NORMAL = [
    _normal("light_mu0.125_om0.5_a0.9", 0.9, 0.125, 0.5, 1001),
    _normal("light_mu0.125_om0.5_a0.7", 0.7, 0.125, 0.5, 1002),
    # extra replicas where 8 left a target missed (a2 ± 3.0e-4 here, D* ± 0.13-0.16 % for the
    # heavy points): n ≈ n0 (s.e./target)², then ≈ 20 % more because an s.e. from ~10-20
    # replicas is itself uncertain by 1/√(2(n−1)) ≈ 20 % (the top-up of 16 Dec)
    _normal("light_mu0.125_om0.5_a0.5", 0.5, 0.125, 0.5, 1003, extra_replicas=10),
    _normal("light_mu0.25_om0.5_a0.9", 0.9, 0.25, 0.5, 1004),
    _normal("light_mu0.25_om0.5_a0.5", 0.5, 0.25, 0.5, 1005),
    _normal("light_mu0.25_om2_a0.7", 0.7, 0.25, 2.0, 1006, extra_replicas=10),
    # 12 replicas: with 8, s.e. of D* (slope) 0.11 % and of a2 2.1e-4, just above the targets;
    # replica k is the same whatever the count, so the first 8 are kept (same τ per replica)
    _normal("equal_mu1_om1_a0.9", 0.9, 1.0, 1.0, 1007, replicas=12,
            tau_total=12 / 8 * 400.0 * estimates.relaxation_times(0.9, 1.0, 1.0, 0.9)["tau_v"]),
    _normal("equal_mu1_om1_a0.7", 0.7, 1.0, 1.0, 1008),
    _normal("equal_mu1_om1_a0.5", 0.5, 1.0, 1.0, 1009),
    _normal("heavy_mu4_om1_a0.9", 0.9, 4.0, 1.0, 1010, dt=0.2, extra_replicas=8),
    _normal("heavy_mu8_om2_a0.8", 0.8, 8.0, 2.0, 1011, dt=0.2, extra_replicas=16),
    _normal("heavy_mu8_om2_a0.5", 0.5, 8.0, 2.0, 1012, dt=0.2, extra_replicas=10),
    _normal("heavy_mu4_om0.5_a0.7", 0.7, 4.0, 0.5, 1013, dt=0.2, extra_replicas=15),
    _normal("heavy_mu15_om1_a0.9", 0.9, 15.0, 1.0, 1014, dt=0.2, extra_replicas=4),
]

#: Across the Santos–Dufty transition: small systems (the quantities are single-particle
#: statistics, the gas is only the bath), long windows for the MSD slope at long lags.
TRANSITION = [
    Point(f"transition_mu{m:g}_om1_a{a:g}", a, float(m), 1.0, 2000 + i, kind="transition",
          gas=10_000, impurities=5_000, replicas=2, dt=0.5, tau_total=2 * 400.0, relax_tau=150.0,
          window=400.0)
    for i, (a, m) in enumerate([(0.9, 20), (0.9, 25), (0.9, 30), (0.9, 35), (0.9, 40),
                                (0.7, 6), (0.7, 8), (0.7, 10), (0.7, 12), (0.7, 15)])
]

#: The same beyond the transition with windows long enough for the MSD slope to level off
#: (velocity decorrelation ≈ 70 τ at μ = 30, α = 0.9): 1600 τ windows.
TRANSITION_LONG = [
    Point(f"transition_long_mu{m:g}_om1_a{a:g}", a, float(m), 1.0, 3000 + i, kind="transition",
          gas=10_000, impurities=5_000, replicas=2, dt=0.5, tau_total=2 * 1600.0, relax_tau=300.0,
          window=1600.0)
    for i, (a, m) in enumerate([(0.9, 20), (0.9, 30), (0.9, 40), (0.7, 10), (0.7, 15)])
]

#: Run order: value per cost on one shared core — one point of each kind first, then the rest
#: of the cheap ones, the transition set, and the costly heavy points last.
_FIRST = ("light_mu0.125_om0.5_a0.9", "light_mu0.125_om0.5_a0.7", "equal_mu1_om1_a0.9",
          "heavy_mu4_om1_a0.9", "transition_mu30_om1_a0.9", "equal_mu1_om1_a0.5",
          "transition_mu10_om1_a0.7", "light_mu0.25_om2_a0.7", "transition_mu40_om1_a0.9",
          "transition_mu20_om1_a0.9", "light_mu0.25_om0.5_a0.9")
_COSTLY = ("heavy_mu8_om2_a0.5", "heavy_mu4_om0.5_a0.7", "heavy_mu15_om1_a0.9")
_BY_NAME = {p.name: p for p in NORMAL + TRANSITION + TRANSITION_LONG}
POINTS = ([_BY_NAME[n] for n in _FIRST]
          + [p for p in NORMAL if p.name not in _FIRST + _COSTLY]
          + [p for p in TRANSITION if p.name not in _FIRST]
          + [_BY_NAME["heavy_mu4_om0.5_a0.7"]] + TRANSITION_LONG
          + [_BY_NAME[n] for n in _COSTLY if n != "heavy_mu4_om0.5_a0.7"])
assert len(POINTS) == len(_BY_NAME)


def _heavy(alpha, mu, omega, seed, *, impurities, replicas, dt, per_replica, lag, relax_tau=None):
    return Point(f"heavy_mu{mu:g}_om{omega:g}_a{alpha:g}", alpha, float(mu), float(omega), seed,
                 kind="heavy", gas=10_000, impurities=impurities, replicas=replicas, dt=dt,
                 tau_total=replicas * per_replica, relax_tau=relax_tau, window=per_replica, lag=lag)


#: Big intruders: the same-density line μ = ω³ (ω = 5, 7, 10) and μ = 100, ω = 1, α = 0.9.
#: One window per replica (time origins every lag/2 across it); D* is the Green–Kubo integral
#: to the lag cutoff plus the fitted exponential tail of the velocity autocorrelation
#: (analysis.gk_tail).  Sizes from pilot runs of the decorrelation time τ_c (ordered phase:
#: 814, 1790, 1830, 4400, 7700 τ at (α, μ, ω) = (0.85, 343, 7), (0.8, 343, 7), (0.9, 100, 1),
#: (0.9, 1000, 10), (0.8, 1000, 10)) and the exact solver's τ_v below the transition: lag ≈
#: 1.5 τ_c in the ordered phase (8 τ_v below it, where the MSD slope itself converges and
#: checks the tail method), windows ≥ 4 lags, N1·T ≈ 1.7·10⁵ τ_c for 0.6 % on D* where one
#: core-hour or two allows it.  Relaxation 400 τ in the ordered phase (the Maxwellian τ_v that
#: would set it is meaningless there; the energy relaxes in ≈ 5–25 τ).  Run order: the points
#: where the MSD converges (checks of the method) and the ordered points with a theory value
#: first, then by cost.
HEAVY = [
    _heavy(0.9, 125, 5, 4001, impurities=5000, replicas=8, dt=0.25, per_replica=300.0, lag=48.0),
    _heavy(0.8, 125, 5, 4002, impurities=2000, replicas=8, dt=1.0, per_replica=2000.0, lag=400.0),
    _heavy(0.85, 343, 7, 4003, impurities=6500, replicas=4, dt=1.0, per_replica=5600.0, lag=1300.0,
           relax_tau=400.0),
    _heavy(0.9, 100, 1, 4004, impurities=7000, replicas=4, dt=1.0, per_replica=11000.0, lag=2750.0,
           relax_tau=400.0),
    _heavy(0.95, 1000, 10, 4005, impurities=2000, replicas=8, dt=1.0, per_replica=840.0, lag=140.0),
    _heavy(0.9, 343, 7, 4006, impurities=2000, replicas=8, dt=1.0, per_replica=1000.0, lag=160.0),
    _heavy(0.95, 125, 5, 4007, impurities=5000, replicas=8, dt=0.2, per_replica=200.0, lag=32.0),
    _heavy(0.85, 125, 5, 4008, impurities=3000, replicas=8, dt=0.5, per_replica=600.0, lag=100.0),
    _heavy(0.95, 343, 7, 4009, impurities=3000, replicas=8, dt=0.4, per_replica=360.0, lag=60.0),
    _heavy(0.8, 343, 7, 4010, impurities=3200, replicas=4, dt=1.0, per_replica=10800.0, lag=2700.0,
           relax_tau=400.0),
    _heavy(0.9, 1000, 10, 4011, impurities=1560, replicas=4, dt=2.0, per_replica=26400.0, lag=6600.0,
           relax_tau=400.0),
    _heavy(0.8, 1000, 10, 4012, impurities=435, replicas=4, dt=2.0, per_replica=46000.0, lag=11500.0,
           relax_tau=400.0),
]
HEAVY_OUT = OUT / "heavy"
_BY_NAME.update({p.name: p for p in HEAVY})


def _disk(alpha, mu, omega, seed, **kw):
    return Point(f"{'light' if mu < 1 else 'equal' if mu == 1 else 'heavy'}_mu{mu:g}_om{omega:g}_a{alpha:g}",
                 alpha, float(mu), float(omega), seed, dim=2, **kw)


#: Hard disks (d = 2): light, equal, heavy, α 0.5…0.9, ω ½…2, then small systems at large μ
#: across the transition.  Sized for one shared, niced core within about an hour: 2·10⁴ gas
#: and 2·10⁴ impurities, 8 replicas, 400 max(τ_v, τ_E) of τ in total (at least 150 τ); the
#: cheap points first.
NORMAL_2D = [
    _disk(0.9, 1.0, 1.0, 5001, gas=20_000, impurities=20_000),
    _disk(0.7, 1.0, 1.0, 5002, gas=20_000, impurities=20_000),
    _disk(0.5, 1.0, 1.0, 5003, gas=20_000, impurities=20_000),
    _disk(0.9, 0.125, 0.5, 5004, gas=20_000, impurities=20_000),
    _disk(0.7, 0.25, 0.5, 5005, gas=20_000, impurities=20_000),
    _disk(0.7, 0.25, 2.0, 5006, gas=20_000, impurities=20_000),
    _disk(0.5, 0.125, 0.5, 5007, gas=20_000, impurities=20_000),
    _disk(0.9, 4.0, 1.0, 5008, gas=20_000, impurities=20_000, dt=0.2),
    _disk(0.7, 4.0, 0.5, 5009, gas=20_000, impurities=20_000, dt=0.2),
    _disk(0.8, 8.0, 2.0, 5010, gas=20_000, impurities=20_000, dt=0.2),
    _disk(0.5, 8.0, 2.0, 5011, gas=20_000, impurities=20_000, dt=0.2),
]


def _tau_budget(p: Point) -> float:
    """400 max(τ_v, τ_E) of τ in total (the 3-D set's rule), at least 150 τ."""
    rt = estimates.relaxation_times(p.alpha, p.mu, p.omega, p.alpha, dim=p.dim)
    return max(150.0, 400.0 * max(rt["tau_v"], rt["tau_E"]))


NORMAL_2D = [dataclasses.replace(p, tau_total=_tau_budget(p)) for p in NORMAL_2D]
#: top-up of 20 Dec: with 8 replicas the s.e. of D* (slope) was 0.15-0.35 % and of γ 0.04-0.07 %;
#: n ≈ 8 · 1.2 · max((s.e./1.5e-3)² for D*, (s.e./5e-4)² for γ) replicas in all, replica k unchanged
_EXTRA_2D = {"equal_mu1_om1_a0.5": 25, "equal_mu1_om1_a0.7": 22, "equal_mu1_om1_a0.9": 26,
             "heavy_mu4_om0.5_a0.7": 6, "heavy_mu4_om1_a0.9": 16, "heavy_mu8_om2_a0.5": 20,
             "heavy_mu8_om2_a0.8": 16, "light_mu0.125_om0.5_a0.5": 9, "light_mu0.125_om0.5_a0.9": 10,
             "light_mu0.25_om0.5_a0.7": 4, "light_mu0.25_om2_a0.7": 7}
NORMAL_2D = [dataclasses.replace(p, extra_replicas=_EXTRA_2D.get(p.name, 0)) for p in NORMAL_2D]
TRANSITION_2D = [
    Point(f"transition_mu{m:g}_om1_a{a:g}", a, float(m), 1.0, 6000 + i, kind="transition",
          gas=10_000, impurities=5_000, replicas=2, dt=0.5, tau_total=2 * 400.0, relax_tau=150.0,
          window=400.0, dim=2)
    for i, (a, m) in enumerate([(0.7, 8), (0.9, 20), (0.9, 40), (0.7, 15)])
]
POINTS_2D = NORMAL_2D + TRANSITION_2D


def registry(dim: int = 3) -> list[Point]:
    """The points of the set in d = dim dimensions, in run order."""
    return list(POINTS) if dim == 3 else list(POINTS_2D)


def _seeds(point: Point) -> dict:
    ss = np.random.SeedSequence(point.seed)
    return {"seed": point.seed, "replica_seeds": "numpy.random.SeedSequence(seed).spawn(replicas)[k]",
            "entropy": int(ss.entropy)}


def _se(x):
    x = np.asarray(x, float)
    return float(x.std(ddof=1) / math.sqrt(x.size)) if x.size > 1 else math.nan


def summarize(point: Point, res) -> dict:
    """The JSON record of a point from a RunResult (all replicas that exist)."""
    run_dir = Path(res.run_dir)
    store = ReplicaStore(run_dir, run_dir.name, point.seed)     # verified as the run verified them
    reps = []
    for k in range(point.n_replicas):
        r = store.load(k)
        if r is not None:
            reps.append((k, r))
    skip = res.schedule["skip_sweeps"]
    per = []
    for k, r in reps:
        sm = analysis.replica_summary(r, skip, point.dim)
        per.append({"replica": k, "engine": str(r.get("engine", "numpy")), "gamma": sm["gamma"],
                    "zeta_star": sm["zeta_star"], "a2_gas": sm["a2_gas"], "a3_gas": sm["a3_gas"],
                    "b2_imp": sm["a2_imp"], "b3_imp": sm["a3_imp"], "D_star": sm["D"],
                    "D_star_gk": sm["D_gk"], "cpu_s": float(r["wall_s"]),
                    "collisions": int(r["n_gg"] + r["n_ig"]),
                    "majorant_violations": int(r["majorant_violations"])})
    f = res.flat()
    out = {
        "name": point.name, "kind": point.kind, "complete": len(reps) == point.n_replicas,
        "replicas_done": len(reps), "replicas": point.n_replicas,
        "alpha": point.alpha, "mu": point.mu, "omega": point.omega,
        "gamma": res.gamma, "gamma_err": res.gamma_err,
        "zeta_star": res.zeta_star, "zeta_star_err": res.zeta_star_err,
        "a2_gas": res.a2_gas, "a2_gas_err": res.a2_gas_err,
        "a3_gas": res.a3_gas, "a3_gas_err": res.a3_gas_err,
        "b2_imp": res.a2_imp, "b2_imp_err": res.a2_imp_err,
        "b3_imp": res.a3_imp, "b3_imp_err": res.a3_imp_err,
        "c1_paper": 2 * res.a2_imp, "c1_paper_err": 2 * res.a2_imp_err,
        "c2_paper": 2 * res.a2_gas, "c2_paper_err": 2 * res.a2_gas_err,
        "D_star": f["D_star"], "D_star_err": f["D_star_err"],
        "D_star_raw": res.stats["D_star_raw"], "D_star_raw_err": res.stats["D_star_raw_err"],
        "D_over_D01": f["D_over_D01"], "D_over_D01_err": f["D_over_D01_err"],
        "D_star_gk": res.D_star_gk, "D_star_gk_err": res.D_star_gk_err, "D_reason": res.D_reason,
        # (3.28) at lag L: (1/6) d⟨|Δℓ|²⟩/dL = (1/3)⟨c(0)·Δℓ(0, L)⟩ by stationarity, averaged over
        # time origins every L/2 sweeps — the MSD slope itself, with far more origins than the
        # chord of (3.28b) from each window's start (same trajectories, lower variance)
        "D_star_slope": res.D_star_gk, "D_star_slope_err": res.D_star_gk_err,
        "D_star_slope_lag_tau": res.schedule["gk_lag_sweeps"] * res.schedule["dt"],
        "tau_v_measured": res.stats["tau_v_measured"], "error_method": res.error_method,
        "warnings": res.warnings,
        "normalisation": _normalisation(point.dim), "dim": point.dim,
        "theory_first_sonine": res.theory,
        "targets": TARGETS,
        "settings": dataclasses.asdict(Settings(**{k: v for k, v in point.run_kwargs().items()})),
        "schedule": res.schedule, "seeds": _seeds(point), "point": dataclasses.asdict(point),
        "per_replica": per, "cpu_s": float(sum(p["cpu_s"] for p in per)),
        "collisions": int(sum(p["collisions"] for p in per)),
        "majorant_violations": int(sum(p["majorant_violations"] for p in per)),
        "version": VERSION, "engine_version": ENGINE_VERSION, "scheme": SCHEME,
    }
    g, ge = res.gamma, res.gamma_err
    chord_ok = bool(f["D_star_err"] is not None and f["D_star"]
                    and f["D_star_err"] / f["D_star"] <= TARGETS["D_star_rel"])
    slope_ok = bool(math.isfinite(res.D_star_gk_err) and res.D_star_gk_err / res.D_star_gk <= TARGETS["D_star_rel"])
    out["meets_targets"] = {
        "gamma": bool(ge / g <= TARGETS["gamma_rel"]) if math.isfinite(ge) else False,
        "D_star": chord_ok or slope_ok, "D_star_chord": chord_ok, "D_star_slope": slope_ok,
        "a2_gas": bool(res.a2_gas_err <= TARGETS["a2_gas_abs"]) if math.isfinite(res.a2_gas_err) else False,
    }
    if point.kind == "transition":
        out.update(_transition(point, res, [r for _, r in reps]))
    if point.kind == "heavy" and len(reps) >= 3:
        out.update(_tail(analysis.gk_tail(analysis.gk_blocks([r for _, r in reps]))))
    return _clean(out)


def _tail(t: dict) -> dict:
    """D* as the t → ∞ Green–Kubo coefficient (`analysis.gk_tail`): the integral to the lag
    cutoff plus the fitted exponential tail of the velocity autocorrelation.  Beyond the
    Santos–Dufty point the MSD slope at reachable lags stays well below D* (the direction of a
    shell-bound intruder decorrelates over τ_c ~ 10³ τ), so this is the D* to compare there;
    `D_star_tail_consistent` says whether the fits over the two halves of the window agree
    (within 3σ), i.e. whether the tail is exponential as the method assumes."""
    agree = (math.isfinite(t["D_early"]) and math.isfinite(t["D_late"])
             and abs(t["D_early"] - t["D_late"]) <= 3 * math.hypot(t["D_early_err"], t["D_late_err"]))
    return {"D_star_tail": t["D"], "D_star_tail_err": t["D_err"], "D_star_tail_err_replicas": t["D_err_replicas"],
            "tau_c": t["tau_c"], "tau_c_err": t["tau_c_err"], "tail_share": t["tail_share"],
            "tail_cut_tau": t["t_cut"], "D_star_tail_early": t["D_early"], "D_star_tail_late": t["D_late"],
            "D_star_tail_consistent": bool(agree)}


def _normalisation(dim: int) -> str:
    if dim == 3:
        return ("f = f_M(x)[1 + sum_k a_k L_k^(1/2)(x)], x = c^2/(2<c^2>/3) per species; "
                "a2 = (3/5)<c^4>/<c^2>^2 - 1, a3 = 1 + 3 a2 - (9/35)<c^6>/<c^2>^3; "
                "paper (2.14)/(2.18): c2 = 2 a2 (gas), c1 = 2 b2 (impurity)")
    return ("hard disks, d = 2: f = f_M(x)[1 + sum_k a_k L_k^(0)(x)], x = c^2/<c^2> per species; "
            "a2 = (1/2)<c^4>/<c^2>^2 - 1, a3 = 1 + 3 a2 - (1/6)<c^6>/<c^2>^3; c2 = 2 a2, c1 = 2 b2; "
            "<|dl|^2> = 4 D* tau")


def _transition(point: Point, res, reps) -> dict:
    hist = np.sum([r["speed_hist"] for r in reps], axis=0)
    edges = reps[0]["speed_hist_edges"]
    dens = hist / (hist.sum() * np.diff(edges))
    s = res.series
    tm, D, De = s["tau_mid"], s["D_star"], s["D_star_err"]
    n = tm.size
    q = max(1, n // 10)
    last, half = slice(n - q, n), slice(n // 2 - q // 2, n // 2 + q - q // 2)
    d_last, d_half = float(D[last].mean()), float(D[half].mean())
    e_last = float(np.sqrt(np.mean(De[last] ** 2) / q))
    e_half = float(np.sqrt(np.mean(De[half] ** 2) / q))
    rising = bool(d_last - d_half > 3 * math.hypot(e_last, e_half))
    return {
        "gamma_over_mu": res.gamma / point.mu, "gamma_over_mu_err": res.gamma_err / point.mu,
        "kurtosis_excess_imp": 3 * res.a2_imp, "kurtosis_excess_imp_err": 3 * res.a2_imp_err,
        "velocity_decorrelation_time": res.stats["tau_v_measured"],
        "speed_hist_edges": edges, "speed_hist_density": dens,
        "msd_slope_longest_lag": d_last, "msd_slope_longest_lag_err": e_last,
        "msd_slope_half_lag": d_half, "msd_slope_half_lag_err": e_half,
        "longest_lag_tau": float(tm[-1]), "msd_slope_still_rising": rising,
    }


def _clean(v):
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if isinstance(v, np.ndarray):
        return [_clean(x) for x in v.tolist()]
    if isinstance(v, (np.floating, float)):
        v = float(v)
        return v if math.isfinite(v) else None
    if isinstance(v, np.integer):
        return int(v)
    return v


def select(only: str | None, dim: int = 3) -> list[Point]:
    base = registry(dim)
    if only is None:
        return base
    if only in ("normal", "transition"):
        return [p for p in base if p.kind == only]
    if only == "heavy" and dim == 3:
        return list(HEAVY)
    pts = [p for p in base + (HEAVY if dim == 3 else []) if p.name == only or p.name.startswith(only)]
    if not pts:
        raise ValueError(f"only: no point or kind named {only!r}")
    return pts


def run_points(points, *, out=OUT, runs=RUNS, engine="auto", workers=1, executor=None,
               scheduler=None, progress=True, max_new=None) -> list[dict]:
    """Run (or resume) the points; write each point's JSON as soon as its replicas are done."""
    out, runs = Path(out), Path(runs)
    out.mkdir(parents=True, exist_ok=True)
    if scheduler is not None:
        with client_for(scheduler, workers) as client:
            return run_points(points, out=out, runs=runs, engine=engine, executor=client,
                              progress=progress, max_new=max_new)
    recs = []
    bar = _progress.bar(len(points), desc="points", enabled=progress)
    try:
        for p in points:
            res = run(**p.run_kwargs(), engine=engine, workers=workers, executor=executor,
                      dir=runs, progress=progress, max_new=max_new)
            rec = summarize(p, res)          # no wall time of this call: a rerun rewrites the same file
            (out / f"{p.name}.json").write_text(json.dumps(rec, indent=1, sort_keys=True) + "\n")
            recs.append(rec)
            bar.update(1)
            bar.set_postfix_str(p.name)
    finally:
        bar.close()
    write_table(out, dim=points[0].dim if points else 3)
    return recs


def refresh(points, *, out=OUT, runs=RUNS) -> None:
    """Rewrite the point files from whatever replicas are stored (no new simulation)."""
    out = Path(out)
    for p in points:
        try:
            res = run(**p.run_kwargs(), dir=runs, max_new=0)
        except RuntimeError:          # no replica of this point yet
            continue
        (out / f"{p.name}.json").write_text(json.dumps(summarize(p, res), indent=1, sort_keys=True) + "\n")


def write_table(out=OUT, dim: int = 3) -> Path:
    """docs/data/validation/TABLE.md (validation_2d/ for dim=2) from every point file present,
    theory beside DSMC."""
    out = Path(out)
    rows = []
    for p in registry(dim):
        f = out / f"{p.name}.json"
        if f.exists():
            rows.append(json.loads(f.read_text()))

    def pm(d, k, digits=4, scale=1.0):
        v, e = d.get(k), d.get(k + "_err")
        if v is None:
            return "—"
        es = f"{e * scale:.{digits}f}" if e is not None else "?"
        return f"{v * scale:.{digits}f} ± {es}"

    # disks: the first-Sonine theory of the runtime in use when the table is written (like
    # `exact`), so a runtime that gains its 2-D theory fills the column without a rerun
    now = ({d["name"]: theory_values(d["alpha"], d["mu"], d["omega"], dim=dim) for d in rows}
           if dim != 3 else {})

    def th(d, k, digits=4):
        v = (now[d["name"]] if dim != 3 else (d.get("theory_first_sonine") or {})).get(k)
        return "—" if v is None else f"{v:.{digits}f}"

    exact = {d["name"]: exact_values(d["alpha"], d["mu"], d["omega"], **({} if dim == 3 else {"dim": dim}))
             for d in rows}   # the theory of the day

    def ex(d, k, digits=4):
        v = exact[d["name"]].get(k)
        return "—" if v is None else f"{v:.{digits}f}"

    title = ("# DSMC validation set (generated by `python -m dsmc.validation`; do not edit)" if dim == 3 else
             "# DSMC validation set, hard disks d = 2 (generated by `python -m dsmc.validation --dim 2`; "
             "do not edit)")
    lines = [title, "",
             "Mean ± standard error over independent replicas.  Sonine normalisation: "
             "f = f_M(x)[1 + Σ a_k L_k^(1/2)(x)], x = c²/(2⟨c²⟩/3) per species; a2, a3 gas; b2, b3 "
             "impurity; paper c2 = 2 a2, c1 = 2 b2.  `theory` = the runtime `tracerdiff` "
             "(first Sonine reference state, D second Sonine: the paper's); `exact` = its "
             "tail-resolving solver on the tail-resolved gas (order='exact', hcs_order='exact', "
             "computed when this table is written).  D* slope: (3.28) at lag L "
             "(D_star_slope_lag_tau), (1/3)⟨c(0)·Δℓ(0,L)⟩ over time origins every L/2; D* chord: "
             "the (3.28b) plateau from each window's origin, as in the paper." if dim == 3 else
             "Hard disks (d = 2), dilute.  Mean ± standard error over independent replicas.  Conventions: "
             "ν0 = n2σ2v0, v0 = √(2T/m2), τ = ∫ν0 dt, ⟨|Δℓ|²⟩ → 4D*τ, D* = n2σ2 D/v0.  Sonine "
             "normalisation: f = f_M(x)[1 + Σ a_k L_k^(0)(x)], x = c²/⟨c²⟩ per species; a2, a3 gas; "
             "b2, b3 impurity; c2 = 2 a2, c1 = 2 b2.  `theory`/`exact`: the runtime `tracerdiff` "
             "with dim=2 (— where it has no 2-D theory).  D* slope: (1/2)⟨c(0)·Δℓ(0,L)⟩ at lag L "
             "over time origins every L/2; D* chord: the MSD plateau from each window's origin.", "",
             "| point | reps | γ | γ theory | γ exact | ζ* | ζ* theory | ζ* exact | a2 gas | a2 theory | "
             "a2 exact | a3 gas | b2 imp | b2 theory | b2 exact | b3 imp | D* slope (3.28) | "
             "D* chord (3.28b) | D* theory | D* exact | targets γ/D*/a2 |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for d in rows:
        if d["kind"] != "normal":
            continue
        mt = d.get("meets_targets", {})
        flags = "/".join("✓" if mt.get(k) else "✗" for k in ("gamma", "D_star", "a2_gas"))
        lines.append(f"| {d['name']} | {d['replicas_done']}/{d['replicas']} | {pm(d, 'gamma', 5)} | "
                     f"{th(d, 'gamma', 5)} | {ex(d, 'gamma', 5)} | {pm(d, 'zeta_star', 5)} | "
                     f"{th(d, 'zeta_star', 5)} | {ex(d, 'zeta_star', 5)} | "
                     f"{pm(d, 'a2_gas', 5)} | {th(d, 'a2_gas', 5)} | {ex(d, 'a2_gas', 5)} | {pm(d, 'a3_gas', 5)} | "
                     f"{pm(d, 'b2_imp', 5)} | {th(d, 'a2_imp', 5)} | {ex(d, 'a2_imp', 5)} | {pm(d, 'b3_imp', 5)} | "
                     f"{pm(d, 'D_star_slope', 5)} | {pm(d, 'D_star_raw', 5)} | {th(d, 'D_star', 5)} | "
                     f"{ex(d, 'D_star', 5)} | {flags} |")
    tr = [d for d in rows if d["kind"] == "transition"]
    if tr:
        lines += ["", "## Across the Santos–Dufty transition", "",
                  "| point | reps | γ/μ | γ/μ exact | kurtosis excess (3 b2) | kurtosis exact | "
                  "τ decorrelation | τ_v exact | D*(longest lag) | lag τ | still rising | D* chord | D* exact |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for d in tr:
            lines.append(f"| {d['name']} | {d['replicas_done']}/{d['replicas']} | {pm(d, 'gamma_over_mu', 4)} | "
                         f"{ex(d, 'gamma_over_mu', 4)} | {pm(d, 'kurtosis_excess_imp', 4)} | "
                         f"{ex(d, 'kurtosis_excess_imp', 4)} | {d.get('velocity_decorrelation_time') or float('nan'):.3g} | "
                         f"{ex(d, 'tau_v', 1)} | {pm(d, 'msd_slope_longest_lag', 4)} | "
                         f"{d.get('longest_lag_tau') or float('nan'):.0f} | {d.get('msd_slope_still_rising')} | "
                         f"{pm(d, 'D_star_raw', 4)} | {ex(d, 'D_star', 4)} |")
    path = out / "TABLE.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def plan(points) -> str:
    rows = [f"{'point':<32} {'reps':>4} {'tau_v':>7} {'tau_E':>6} {'meas τ/rep':>10} {'relax τ':>8} "
            f"{'collisions':>11} {'h @1e6/s':>8}"]
    tot = 0.0
    for p in points:
        sz = p.sizing()
        tot += sz["collisions_est"]
        rows.append(f"{p.name:<32} {p.n_replicas:>4} {sz['tau_v_est']:7.2f} {sz['tau_E_est']:6.2f} "
                    f"{sz['measure_tau_per_replica']:10.1f} {sz['relax_tau_per_replica']:8.1f} "
                    f"{sz['collisions_est']:11.3g} {sz['collisions_est'] / 1e6 / 3600:8.2f}")
    rows.append(f"total {tot:.3g} collisions = {tot / 1e6 / 3600:.2f} core-hours at 1e6 collisions/s")
    return "\n".join(rows)


class NoDataError(Exception):
    """--table or --refresh found no point file to read."""


def _require_points(out, dim: int = 3) -> None:
    out = Path(out)
    if not any((out / f"{p.name}.json").is_file() for p in (POINTS if dim == 3 else POINTS_2D)):
        raise NoDataError(f"no validation point files (<point>.json) in {out}: give --data DIR, the folder "
                          f"docs/data/validation of a tracerdiff checkout, or run the set first")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m dsmc.validation", description=__doc__.split("\n")[0])
    ap.add_argument("--version", action="version", version=_cli.version_string("%(prog)s"))
    ap.add_argument("--only", default=None, help="'normal', 'transition', 'heavy' or a point name (prefix)")
    ap.add_argument("--dim", type=int, default=3, choices=(2, 3),
                    help=f"3: the hard-sphere set; 2: the hard-disk set (default out {OUT_2D}, runs {RUNS_2D})")
    ap.add_argument("--plan", action="store_true", help="print the points and their estimated cost")
    ap.add_argument("--out", default=None, help=f"result folder (default {OUT})")
    ap.add_argument("--runs", default=None, help=f"replica store (default {RUNS})")
    ap.add_argument("--engine", default="auto", choices=("auto", "numpy", "numba"))
    ap.add_argument("--workers", type=int, default=1, help="processes (default 1)")
    ap.add_argument("--scheduler", default=None, help="'local' or a dask scheduler address")
    ap.add_argument("--max-new", type=int, default=None, help="at most this many new replicas per point")
    ap.add_argument("--table", action="store_true",
                    help="only rewrite TABLE.md from the point files (in --data, default --out)")
    ap.add_argument("--data", default=None, metavar="DIR",
                    help="the folder of point files that --table reads and writes TABLE.md into (default: --out)")
    ap.add_argument("--refresh", action="store_true",
                    help="rewrite every point file from the stored replicas, running nothing new")
    ap.add_argument("--quiet", action="store_true", help="no progress bars")
    a = ap.parse_args(argv)
    if a.data is not None and not a.table:
        ap.error("--data is read by --table only (the results of a run go to --out)")
    if a.out is None:
        a.out = str(OUT if a.dim == 3 else OUT_2D)
    if a.runs is None:
        a.runs = str(RUNS if a.dim == 3 else RUNS_2D)
    try:
        pts = select(a.only, a.dim)
        if a.plan:
            print(plan(pts))
            return 0
        if a.table:
            data = a.out if a.data is None else a.data
            _require_points(data, a.dim)
            print(write_table(data, dim=a.dim))
            return 0
        if a.refresh:
            refresh(pts, out=a.out, runs=a.runs)
            print(write_table(a.out, dim=a.dim))
            return 0
        run_points(pts, out=a.out, runs=a.runs, engine=a.engine, workers=a.workers,
                   scheduler=a.scheduler, progress=not a.quiet, max_new=a.max_new)
    except (ValueError, NoDataError) as exc:
        sys.stderr.write(f"{ap.prog}: error: {exc}\n")     # one line, naming the argument
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("\ninterrupted: finished replicas are saved; rerun the same command to resume\n")
        return 130
    print(write_table(a.out, dim=a.dim))
    return 0


if __name__ == "__main__":
    sys.exit(main())

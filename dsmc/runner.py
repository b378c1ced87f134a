"""`dsmc.run(...)`: settings, run directories, resume, parallel replicas, the result object."""
from __future__ import annotations

import concurrent.futures as cf
import csv
import ctypes
import dataclasses
import hashlib
import json
import math
import os
import signal
import sys
import time
import uuid
from pathlib import Path

import numpy as np

from tracerdiff.solvers.maxwellian import mu_c_estimate

from . import analysis, estimates, progress as _progress, theory
from .distributed import check_address, client_for
from .engine import resolve_engine, run_replica
from .store import ReplicaFileError, ReplicaStore

VERSION = "1.0"
SCHEME = "exact-thinning"   # event-driven Poisson thinning, majorant 2·max|c| (see engine.py)
ENGINE_VERSION = 4          # bump when a change alters the numbers a seed produces


# ----------------------------------------------------------------------------- settings
@dataclasses.dataclass(frozen=True)
class Settings:
    """Everything that determines a run's numbers (workers, dir and executor do not)."""

    alpha: float                      # α12, impurity–gas
    mu: float                         # m1/m2
    omega: float                      # σ1/σ2
    alpha22: float | None = None      # gas–gas; None → α
    phi: float = 0.0                  # solid fraction (Enskog χ factors, (5.1)-(5.2))
    gas: int = 100_000
    impurities: int = 50_000
    replicas: int = 5
    relax: float | None = None        # collisions per gas particle; None → automatic
    measure: float | None = None      # collisions per gas particle; None → automatic
    seed: int = 1
    dt: float = 0.1                   # sweep length Δτ (unit reset / recording interval)
    batch_frac: float = 0.15          # candidates per batch / particles (speed only)
    safety: float = 1.05              # majorant G = safety · (max speed sum)
    init_gamma: float | None = None   # initial T1/T; None → Maxwellian estimate of γ
    groups: int = 8                   # impurity groups for within-replica errors
    window: float | None = None       # MSD window length in τ (skip = window/5); None → from τ_v
    lag: float | None = None          # Green–Kubo lag cutoff in τ; None → 8 τ_v (at most the window)
    dim: int = 3                      # 3: hard spheres (the paper); 2: hard disks

    def __post_init__(self):
        _validate(self)

    @property
    def a22(self) -> float:
        return self.alpha if self.alpha22 is None else self.alpha22

    def resolved(self) -> dict:
        """The concrete schedule: relaxation length, window, skip, GK cutoff (see module doc)."""
        rt = estimates.relaxation_times(self.alpha, self.mu, self.omega, self.a22, self.phi, self.dim)
        rate = estimates.collision_rate_gas(self.phi, self.dim)  # collisions per gas particle per τ
        tau_v, tau_E = rt["tau_v"], rt["tau_E"]
        # relax: ≥ 25 collisions per particle and 8 relaxation times of the slower of the
        # impurity's momentum (heavy: ∝ μ) and energy (light: ∝ 1/√μ) relaxation.
        relax = self.relax if self.relax is not None else math.ceil(rate * max(5.0, 8 * tau_v, 8 * tau_E))
        # window: skip ≥ 5 τ_v (and ≥ 1 τ ≈ 5 collisions, the paper's transient), then
        # ≥ 4 skips of plateau so the origin's noise is a minor part of the chord's.
        skip_tau = max(1.0, 5.0 * tau_v)
        win_tau = skip_tau + max(4.0 * skip_tau, 5.0)
        if self.window is not None:
            win_tau, skip_tau = self.window, self.window / 5.0
        if self.measure is None:
            n_windows = 2
        else:
            meas_tau = self.measure / rate
            if meas_tau < 1.5 * skip_tau:
                raise ValueError(
                    f"measure: {self.measure:g} collisions per particle is shorter than the plateau "
                    f"needs here (≥ {math.ceil(1.5 * skip_tau * rate)}: 1.5 × the plateau's start, "
                    f"{skip_tau:.3g} τ = " + ("window/5)" if self.window is not None else
                                             f"5 τ_v with the impurity velocity relaxation time τ_v ≈ {tau_v:.3g})"))
            n_windows = max(1, int(meas_tau // win_tau))
            if meas_tau < win_tau:
                win_tau = meas_tau
            else:
                win_tau = meas_tau / n_windows
        if self.relax is not None and self.relax < RELAX_MIN:
            raise ValueError(
                f"relax: {self.relax:g} collisions per particle is shorter than the gas's own transient "
                f"from the Maxwellian start (≥ {RELAX_MIN:g}, about 1 τ; the automatic relaxation is "
                f"≥ 8 impurity relaxation times)")
        if self.relax is None and self.mu + 1.0 > ORDERED_DEEP * (1.0 + float(mu_c_estimate(
                self.alpha, self.a22, self.omega, self.phi, dim=self.dim))):
            # deep beyond the Santos-Dufty point the Maxwellian τ_v is the small difference
            # ν_a* − ζ*/2 of two nearly equal rates and means nothing (it even falls with μ):
            # no automatic relaxation can be trusted there
            raise ValueError(
                f"relax: no automatic relaxation for a heavy impurity deep beyond the Santos-Dufty point "
                f"(μ = {self.mu:g} > {ORDERED_DEEP:g} × the Maxwellian μ_c + 1), where the velocity "
                f"decorrelates over 10³-10⁴ τ; give --relax (e.g. 400 τ worth of collisions) and --window/--lag")
        if relax > RELAX_MAX:
            raise ValueError(
                f"relax: {relax:.3g} collisions per particle " +
                (f"(automatic: 8 impurity relaxation times, τ_v ≈ {tau_v:.3g}, τ_E ≈ {tau_E:.3g}; a heavy "
                 f"impurity beyond the Santos-Dufty point hardly relaxes) " if self.relax is None else "") +
                f"is more than a run can do (≤ {RELAX_MAX:g}); give a shorter --relax")
        # dt is the recording interval: the plateau's start (skip) and the window are whole
        # numbers of sweeps, so a sweep longer than the skip would silently move both (and a
        # sweep of 1e9 τ is 1e9 collision times of work)
        if self.dt > skip_tau:
            raise ValueError(
                f"dt: a sweep of {self.dt:g} τ is longer than the plateau's start ({skip_tau:.3g} τ here: "
                f"window/5, by default 5 τ_v); dt is the recording interval, use dt ≤ {skip_tau:.3g}")
        ws = max(3, math.ceil(win_tau / self.dt))
        skip = min(max(1, round(skip_tau / self.dt)), ws - 2)
        if self.lag is not None and not self.dt <= self.lag <= win_tau:
            raise ValueError(f"lag: {self.lag:g} τ must lie between one sweep (dt = {self.dt:g}) and "
                             f"the window ({win_tau:.4g} τ)")
        nbytes = 8.0 * n_windows * (self.groups + 1) * (ws + 1)
        if nbytes > MAX_RECORD_BYTES:
            raise ValueError(f"window: {n_windows} window(s) of {ws} sweeps (dt = {self.dt:g}) would record "
                             f"{nbytes / 1e9:.3g} GB per replica; lengthen dt or shorten the window/measure")
        lag_tau = 8.0 * tau_v if self.lag is None else self.lag
        L = max(1, min(ws, math.ceil(lag_tau / self.dt)))
        init_gamma = self.init_gamma if self.init_gamma is not None else rt["gamma"]
        return {
            "mu": self.mu, "omega": self.omega, "alpha12": self.alpha, "alpha22": self.a22,
            "phi": self.phi, "n_gas": self.gas, "n_imp": self.impurities, "dt": self.dt,
            "relax": float(relax), "n_windows": n_windows, "window_sweeps": ws,
            "skip_sweeps": skip, "gk_lag_sweeps": L, "gk_stride": max(1, L // 2),
            "batch_frac": self.batch_frac, "safety": self.safety, "init_gamma": init_gamma,
            "n_groups": self.groups,
            "relax_sweeps_estimate": max(1, math.ceil(relax / rate / self.dt)),
            "tau_v_est": tau_v, "tau_E_est": tau_E, "gamma_est": rt["gamma"],
            "engine_version": ENGINE_VERSION, "scheme": SCHEME, "dim": self.dim,
        }

    def key(self) -> str:
        """Hash of the settings that change the numbers (not replicas: replica k is replica k)."""
        d = dataclasses.asdict(self)
        d.pop("replicas")
        for name in _HASH_NEUTRAL_IF_NONE:   # fields added later: unset, the old hash stays
            if d[name] is None:
                d.pop(name)
        for name, default in _HASH_NEUTRAL_IF_DEFAULT.items():   # likewise at their default
            if d[name] == default:
                d.pop(name)
        d["engine_version"] = ENGINE_VERSION
        blob = json.dumps(d, sort_keys=True, default=repr).encode()
        return hashlib.sha256(blob).hexdigest()[:16]


#: shortest relaxation, collisions per gas particle: the gas's own transient from the
#: Maxwellian start (about 1 τ, the paper's; cf. the skip in `Settings.resolved`)
RELAX_MIN = 5.0
#: longest relaxation, collisions per gas particle: 1e6 × 1e5 particles is ~10 h at the
#: compiled engine's speed; the automatic one reaches it only for μ ≳ 1e5 (elastic) or beyond
#: the Santos–Dufty point, where τ_v diverges
RELAX_MAX = 1e6
#: μ + 1 above this × (the Maxwellian μ_c + 1): deep in the ordered phase (the exact μ_c lies
#: 1.03-2.8 × above the estimate), where the automatic relaxation is refused
ORDERED_DEEP = 3.0
#: largest per-replica record of MSD windows (bytes): beyond it a window/dt is a typo
MAX_RECORD_BYTES = 2e9

#: settings added after data were stored under the hash: left at None they are not hashed
_HASH_NEUTRAL_IF_NONE = ("lag",)
#: settings added later that keep the old hash at their default: dim = 3 is hashed as before,
#: dim = 2 enters the hash, so replicas of disks and of spheres never share a directory
_HASH_NEUTRAL_IF_DEFAULT = {"dim": 3}


def _validate(s: Settings) -> None:
    def finite(name, x):
        if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
            raise ValueError(f"{name} must be a number, got {x!r}")
        if not math.isfinite(float(x)):
            raise ValueError(f"{name} must be finite, got {x!r}")

    for name in ("mu", "omega", "alpha", "phi", "dt", "batch_frac", "safety"):
        finite(name, getattr(s, name))
    for name in ("alpha22", "relax", "measure", "init_gamma", "window", "lag"):
        if getattr(s, name) is not None:
            finite(name, getattr(s, name))
    if not 0.0 < s.alpha <= 1.0:
        raise ValueError(f"alpha must lie in (0, 1], got {s.alpha!r}")
    if s.alpha22 is not None and not 0.0 < s.alpha22 <= 1.0:
        raise ValueError(f"alpha22 must lie in (0, 1], got {s.alpha22!r}")
    if s.mu <= 0:
        raise ValueError(f"mu must be positive, got {s.mu!r}")
    if s.omega <= 0:
        raise ValueError(f"omega must be positive, got {s.omega!r}")
    if isinstance(s.dim, bool) or not isinstance(s.dim, (int, np.integer)) or s.dim not in (2, 3):
        raise ValueError(f"dim must be 2 (hard disks) or 3 (hard spheres), got {s.dim!r}")
    if not 0.0 <= s.phi < 0.5:
        raise ValueError(f"phi must lie in [0, 0.5), got {s.phi!r}")
    if s.dim == 2 and s.phi != 0.0:
        raise ValueError(f"phi: the Enskog factors of disks are not implemented; dim=2 needs "
                         f"phi = 0, got {s.phi!r}")
    for name, lo in (("gas", 2), ("impurities", 1), ("replicas", 1), ("groups", 2)):
        v = getattr(s, name)
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
            raise ValueError(f"{name} must be an integer ≥ {lo}, got {v!r}")
    if s.impurities < s.groups:
        raise ValueError(f"impurities must be ≥ groups ({s.groups}), got {s.impurities!r}")
    if not isinstance(s.seed, (int, np.integer)) or isinstance(s.seed, bool) or s.seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {s.seed!r}")
    if s.relax is not None and s.relax < 0:
        raise ValueError(f"relax must be ≥ 0, got {s.relax!r}")
    if s.measure is not None and s.measure <= 0:
        raise ValueError(f"measure must be positive, got {s.measure!r}")
    if s.dt <= 0:
        raise ValueError(f"dt must be positive, got {s.dt!r}")
    if not 0 < s.batch_frac <= 1:
        raise ValueError(f"batch_frac must lie in (0, 1], got {s.batch_frac!r}")
    if s.safety < 1:
        raise ValueError(f"safety must be ≥ 1, got {s.safety!r}")
    if s.window is not None and s.window <= 0:
        raise ValueError(f"window must be positive, got {s.window!r}")
    if s.lag is not None and s.lag <= 0:
        raise ValueError(f"lag must be positive, got {s.lag!r}")
    if s.init_gamma is not None and s.init_gamma <= 0:
        raise ValueError(f"init_gamma must be positive, got {s.init_gamma!r}")


# ----------------------------------------------------------------------------- result
@dataclasses.dataclass
class RunResult:
    """What a run measured (mean ± standard error), what theory says, and how it was run."""

    gamma: float
    gamma_err: float
    a2_gas: float
    a2_gas_err: float
    a2_imp: float                 # b2 of the impurity: c1 = 2 b2 (engine.sonine_a2)
    a2_imp_err: float
    a3_gas: float
    a3_gas_err: float
    a3_imp: float                 # b3
    a3_imp_err: float
    zeta_star: float
    zeta_star_err: float
    D_star: float                 # NaN when no plateau (see D_reason)
    D_star_err: float
    D_over_D01: float
    D_over_D01_err: float
    D_star_gk: float              # Green–Kubo cross-check
    D_star_gk_err: float
    D_reason: str | None
    plateau_drift: float
    plateau_drift_err: float
    gamma_drift: float
    gamma_drift_err: float
    warnings: list
    error_method: str
    theory: dict
    settings: dict
    schedule: dict
    stats: dict
    series: dict = dataclasses.field(repr=False)
    run_dir: str = ""

    def flat(self) -> dict:
        """A flat JSON-able dict: results, theory (theory_*), settings, schedule and stats."""
        out = {}
        for f in dataclasses.fields(self):
            if f.name in ("theory", "settings", "schedule", "stats", "series"):
                continue
            if f.name == "warnings":
                out["warnings"] = "; ".join(self.warnings)
                continue
            out[f.name] = getattr(self, f.name)
        out["D_over_D01_gk"] = theory.d_ratio_from_dstar(self.D_star_gk, self.settings["mu"], self.settings["omega"],
                                                         dim=self.settings.get("dim", 3))
        for k, v in self.theory.items():
            if k == "notes":
                out["theory_notes"] = "; ".join(v)
            else:
                out[f"theory_{k}"] = v
        out.update(self.settings)
        out.update({k: v for k, v in self.schedule.items() if k not in out})
        # the automatic choices, as resolved (settings keep None for "automatic")
        out["relax_resolved"] = self.schedule["relax"]
        out["measure_resolved"] = (self.schedule["n_windows"] * self.schedule["window_sweeps"]
                                   * self.schedule["dt"] * estimates.collision_rate_gas(
                                       self.settings["phi"], self.settings.get("dim", 3)))
        out.update(self.stats)
        out["version"] = VERSION
        out["scheme"] = SCHEME
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else _plain(v)) for k, v in out.items()}

    def write_json(self, path) -> None:
        """The flat result object as JSON into path, or onto standard output for path '-'."""
        text = json.dumps(self.flat(), indent=1, sort_keys=True) + "\n"
        if str(path) == "-":
            sys.stdout.write(text)
            sys.stdout.flush()
        else:
            Path(path).write_text(text)

    def write_series(self, path) -> None:
        """CSV of D(τ) by (3.28b) (for Fig. 3) and the MSD; τ measured from the window origin."""
        s = self.series
        mu, om = self.settings["mu"], self.settings["omega"]
        fac = theory.d_ratio_from_dstar(1.0, mu, om, dim=self.settings.get("dim", 3))
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["tau", "D_star", "D_star_err", "D_over_D01", "D_over_D01_err"])
            for t, d, e in zip(s["tau_mid"], s["D_star"], s["D_star_err"]):
                w.writerow([f"{t:.6g}", f"{d:.6g}", f"{e:.3g}", f"{fac * d:.6g}", f"{fac * e:.3g}"])

    def summary(self) -> str:
        th = self.theory

        def fmt(name, val, err, tkey, digits=4):
            tv = th.get(tkey) if tkey else None
            tstr = f"{tv:.{digits}f}" if isinstance(tv, float) else "unavailable"
            if val is None or not math.isfinite(val):
                vstr = "NaN"
            else:
                vstr = f"{val:.{digits}f} ± {err:.{digits}f}" if math.isfinite(err) else f"{val:.{digits}f}"
            return f"  {name:<12} {vstr:<24} theory: {tstr}"

        st = self.settings
        lines = [f"DSMC HCS{' (hard disks, d = 2)' if st.get('dim', 3) == 2 else ''}  alpha={st['alpha']:g} mu={st['mu']:g} omega={st['omega']:g} "
                 f"alpha22={st['alpha22']:g} phi={st['phi']:g}  N2={st['gas']} N1={st['impurities']} "
                 f"replicas={st['replicas']} seed={st['seed']}",
                 fmt("gamma", self.gamma, self.gamma_err, "gamma"),
                 fmt("a2 gas", self.a2_gas, self.a2_gas_err, "a2_gas"),
                 fmt("a3 gas", self.a3_gas, self.a3_gas_err, None),
                 fmt("b2 imp", self.a2_imp, self.a2_imp_err, "a2_imp"),
                 fmt("b3 imp", self.a3_imp, self.a3_imp_err, None),
                 fmt("zeta*", self.zeta_star, self.zeta_star_err, "zeta_star"),
                 fmt("D*", self.D_star, self.D_star_err, "D_star"),
                 fmt("D/D0[1]", self.D_over_D01, self.D_over_D01_err, "D_over_D01"),
                 fmt("D* (GK)", self.D_star_gk, self.D_star_gk_err, None)]
        if self.D_reason:
            lines.append(f"  D: {self.D_reason}")
        for w in self.warnings:
            lines.append(f"  WARNING: {w}")
        s = self.stats
        lines.append(f"  errors: {self.error_method}; plateau drift {self.plateau_drift:+.2e} ± "
                     f"{self.plateau_drift_err:.1e}; majorant violations {s['majorant_violations']}")
        lines.append(f"  {s['collisions']:.3g} collisions, {s['collisions_per_s_core']:.3g} /s/core; "
                     f"relax {s['coll_relax']:.0f} + measure {s['coll_measure']:.0f} collisions/particle; "
                     f"tau_v {self.schedule['tau_v_est']:.3g} (theory) {s['tau_v_measured']:.3g} (VACF)")
        return "\n".join(lines)


def _plain(v):
    if isinstance(v, (np.floating,)):
        return float(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, np.ndarray):
        return v.tolist()
    return v


# ----------------------------------------------------------------------------- running
class RunInterrupted(KeyboardInterrupt):
    """SIGINT/SIGTERM during `run`: every worker is stopped; `kept` are the replica indices on disk."""

    def __init__(self, run_dir: str, kept: list[int], total: int):
        super().__init__(run_dir)
        self.run_dir, self.kept, self.total = run_dir, kept, total

    def message(self) -> str:
        ks = ", ".join(str(k) for k in self.kept) or "none"
        return (f"interrupted: {len(self.kept)} of {self.total} replicas are stored in {self.run_dir} "
                f"(replica {ks}); replicas in progress were discarded; rerun the same command to resume")


def _replica_task(cfg: dict, seed_seq):
    """Top-level (picklable) worker: one replica."""
    return run_replica(cfg, seed_seq)


def _pool_worker_init(parent_pid: int):
    """In a pool worker: leave SIGINT to the parent (it stops the pool), restore SIGTERM's
    default (fork copies the parent's handler), and on Linux die with the parent even if it is
    killed outright (PR_SET_PDEATHSIG), so no worker outlives its run."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)   # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent_pid:      # the parent died before prctl took effect
        os._exit(1)


def _stop_pool(pool: cf.ProcessPoolExecutor) -> None:
    """Terminate a process pool's workers now (shutdown(wait=True) would wait for replicas)."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    for pr in procs:
        try:
            pr.terminate()
        except Exception:
            pass
    pool.shutdown(wait=False, cancel_futures=True)
    for pr in procs:
        pr.join(timeout=5)
        if pr.is_alive():
            pr.kill()


def _is_dask_client(executor) -> bool:
    return type(executor).__module__.split(".")[0] == "distributed"


def run(alpha: float, mu: float, omega: float, *, alpha22: float | None = None, phi: float = 0.0,
        gas: int = 100_000, impurities: int = 50_000, replicas: int = 5, relax: float | None = None,
        measure: float | None = None, seed: int = 1, dt: float = 0.1, batch_frac: float = 0.15,
        safety: float = 1.05, init_gamma: float | None = None, groups: int = 8,
        window: float | None = None, lag: float | None = None, dim: int = 3, engine: str = "auto",
        workers: int = 1,
        executor=None, scheduler: str | None = None, dir: str | os.PathLike = "runs",
        progress: bool = False, max_new: int | None = None, with_theory: bool = True,
        strict: bool = False) -> RunResult:
    """Simulate `replicas` independent replicas of the HCS at (α, μ, ω) and combine them.

    Arguments follow the package's convention: α (= α12, and α22 unless given), μ = m1/m2,
    ω = σ1/σ2, then keywords.  dim: 3 (hard spheres, the paper's) or 2 (hard disks, dilute:
    phi = 0), with ν0 = n2 σ2^{d−1} v0, τ = ∫ν0 dt, ⟨|Δℓ|²⟩ → 2d D* τ, D* = n2 σ2^{d−1} D/v0.  Replica k uses SeedSequence(seed).spawn(replicas)[k], so its
    numbers do not depend on how many replicas are asked for, which ran first, or where.  Each
    finished replica is written to <dir>/<settings hash>/replica_KKK.npz the moment it
    arrives, with its seed, index, engine, the settings hash and a checksum (dsmc/store.py);
    rerunning the same call loads those instead of recomputing, after checking they are the
    replicas it would compute (a damaged or foreign file is reported and recomputed).
    Several processes may share one `dir`: each claims a replica before computing it, and
    waits for the replicas others have claimed.

    engine: 'auto' (numba when installed, else NumPy), 'numpy' or 'numba' — the same scheme,
        the same random numbers and the same collisions, values equal to rounding (engine.py),
        so not part of the settings hash.
    executor: where replicas run — None (in-process when workers == 1, else a process pool of
        `workers`), any concurrent.futures executor, or a dask `distributed.Client`.
    scheduler: instead of executor, 'local' (a LocalCluster of `workers` processes) or the
        address of a running dask scheduler (extra ``[distributed]``).
    max_new: cap on how many missing replicas this call computes (None: all, waiting for
        replicas other processes are computing); the result comes from the replicas that exist.
    with_theory: put the runtime's numbers beside the measurement (`dsmc.theory`).
    strict: refuse (ReplicaFileError) a stored replica file that is damaged, belongs to other
        settings/seed/index, or predates the recorded identity, instead of recomputing it.

    KeyboardInterrupt (and SIGTERM under ``python -m dsmc``) stops every worker and raises
    RunInterrupted, which says which replicas are stored.
    """
    if not isinstance(workers, (int, np.integer)) or isinstance(workers, bool) or workers < 1:
        raise ValueError(f"workers must be an integer ≥ 1, got {workers!r}")
    if executor is not None and scheduler is not None:
        raise ValueError("scheduler: give either executor or scheduler, not both")
    if max_new is not None and (isinstance(max_new, bool) or not isinstance(max_new, (int, np.integer))
                                or max_new < 0):
        raise ValueError(f"max_new must be None or an integer ≥ 0, got {max_new!r}")
    if not isinstance(strict, bool):
        raise TypeError(f"strict must be True or False, got {strict!r}")
    s = Settings(alpha=alpha, mu=mu, omega=omega, alpha22=alpha22, phi=phi, gas=gas,
                 impurities=impurities, replicas=replicas, relax=relax, measure=measure, seed=seed,
                 dt=dt, batch_frac=batch_frac, safety=safety, init_gamma=init_gamma, groups=groups,
                 window=window, lag=lag, dim=dim)
    cfg = s.resolved()                    # bad settings fail first, before any notice about numba
    key = s.key()
    run_dir = Path(dir) / key
    try:                                  # an unusable --dir too (its one line, then no notice)
        run_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"dir: cannot create the run directory {run_dir} ({exc.strerror or exc})") from None
    if engine != "auto":
        resolve_engine(engine)            # a clear error here, not in a worker
    elif scheduler is None and executor is None:
        engine = resolve_engine(engine)   # tell the user once if numba is missing
    cfg["engine"] = engine
    if scheduler is not None:
        check_address(scheduler)          # an unreachable scheduler fails here, before any work
    meta = dataclasses.asdict(s)
    meta.pop("replicas")
    _write_atomic(run_dir / "settings.json", json.dumps({"settings": meta, "schedule": cfg,
                                                          "version": VERSION}, indent=1, default=repr))
    store = ReplicaStore(run_dir, key, seed, strict=strict)
    seeds = np.random.SeedSequence(seed).spawn(replicas)
    reps: dict[int, dict] = {}
    for k in range(replicas):
        r = store.load(k)
        if r is not None:
            reps[k] = r
    loaded = len(reps)
    pending = [k for k in range(replicas) if k not in reps]
    t0 = time.monotonic()
    ran: list[int] = []
    if pending and max_new != 0:
        bar = _progress.bar(replicas, initial=loaded, desc="replicas", enabled=progress)
        job = _Job(cfg, seeds, store, reps, bar, key, pending, max_new, ran)
        try:
            if scheduler is not None:
                with client_for(scheduler, workers) as client:
                    job.run_on(client)
            elif executor is None and workers == 1:
                job.run_here(progress)
            elif executor is None:
                pool = cf.ProcessPoolExecutor(max_workers=min(workers, len(pending)),
                                              initializer=_pool_worker_init,
                                              initargs=(os.getpid(),))
                try:
                    job.run_on(pool, slots=min(workers, len(pending)))
                except BaseException:
                    _stop_pool(pool)
                    raise
                pool.shutdown(wait=True)
            else:
                job.run_on(executor)
        except KeyboardInterrupt as exc:
            store.release_all()
            raise RunInterrupted(str(run_dir), store.stored(), replicas) from exc
        finally:
            store.release_all()
            bar.close()
    if not reps:
        raise RuntimeError("no replica finished")
    wall = time.monotonic() - t0
    order = sorted(reps)
    res = _result(s, cfg, [reps[k] for k in order], loaded, len(ran), wall, str(run_dir),
                  with_theory=with_theory)
    res.warnings.extend(store.notes)
    if store.legacy_note():
        res.warnings.append(store.legacy_note())
    res.stats["replicas_legacy"] = len(store.legacy)
    res.stats["replicas_rejected"] = len(store.notes)
    res.stats["replicas_from_other_processes"] = len(reps) - loaded - len(ran)
    return res


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


class _Job:
    """The pending replicas of one call: claim each before it starts, store each as it arrives,
    then wait for those another process claimed (taking over a claim whose owner died)."""

    POLL_S = 0.2

    def __init__(self, cfg, seeds, store, reps, bar, key, pending, max_new, ran):
        self.cfg, self.seeds, self.store, self.reps, self.bar = cfg, seeds, store, reps, bar
        self.key, self.max_new, self.ran = key, max_new, ran
        self.todo = list(pending)
        self.others: set[int] = set()     # claimed by another live process

    def _budget_left(self) -> bool:
        return self.max_new is None or len(self.ran) < self.max_new

    def _next(self):
        """The next replica this process should compute (claimed), or None."""
        while self.todo and self._budget_left():
            k = self.todo.pop(0)
            if k in self.reps:
                continue
            r = self.store.load(k)            # finished by another process meanwhile
            if r is not None:
                self._arrived(k, r, mine=False)
                continue
            if self.store.claim(k):
                return k
            self.others.add(k)
        return None

    def _arrived(self, k, rep, mine):
        if k in self.reps:
            return
        self.reps[k] = rep
        if mine:
            self.store.save(k, rep, rep.get("engine", self.cfg["engine"]))
            self.ran.append(k)
        self.bar.update(1)

    def _check_others(self) -> bool:
        """Pick up replicas other processes finished; re-queue those whose owner died.
        True while some are still being computed elsewhere."""
        if self.max_new is not None:      # a capped call uses what exists, it does not wait
            self.others.clear()
            return False
        for k in sorted(self.others):
            r = self.store.load(k)
            if r is not None:
                self.others.discard(k)
                self._arrived(k, r, mine=False)
            elif self.store.claim_is_stale(k):
                self.others.discard(k)
                self.todo.append(k)
        return bool(self.others)

    def run_here(self, progress):
        while True:
            k = self._next()
            if k is None:
                if not self._check_others():
                    if not self.todo or not self._budget_left():
                        return
                    continue
                time.sleep(self.POLL_S)
                continue
            done = [0.0]

            def cb(f, done=done):
                self.bar.update(f - done[0])
                done[0] = f

            rep = run_replica(self.cfg, self.seeds[k], cb if progress else None)
            self.bar.update(-done[0])
            self._arrived(k, rep, mine=True)

    def run_on(self, ex, slots: int | None = None):
        """Keep `slots` replicas in flight on executor `ex` (a dask Client or concurrent.futures)."""
        dask = _is_dask_client(ex)
        if slots is None:
            if dask:
                slots = max(1, sum(ex.nthreads().values()))
            else:
                slots = getattr(ex, "_max_workers", None) or len(self.todo)
        inflight = {}
        try:
            while True:
                while len(inflight) < slots:
                    k = self._next()
                    if k is None:
                        break
                    if dask:
                        f = ex.submit(_replica_task, self.cfg, self.seeds[k],
                                      key=f"dsmc-{self.key}-replica-{k:03d}", pure=False)
                    else:
                        f = ex.submit(_replica_task, self.cfg, self.seeds[k])
                    inflight[f] = k
                for f in [f for f in inflight if f.done()]:
                    k = inflight.pop(f)
                    self._arrived(k, f.result(), mine=True)
                waiting = self._check_others()
                if not inflight and not waiting and not (self.todo and self._budget_left()):
                    return
                time.sleep(self.POLL_S)
        except BaseException:
            if dask:
                try:
                    ex.cancel(list(inflight))
                except Exception:
                    pass
            else:
                for f in inflight:
                    f.cancel()
            raise


def _result(s: Settings, cfg: dict, reps: list[dict], loaded: int, ran: int, wall: float,
            run_dir: str, with_theory: bool = True) -> RunResult:
    comb = analysis.combine(reps, cfg["skip_sweeps"], dim=s.dim)
    ser = analysis.series(reps, coarse=max(1, round(0.2 / cfg["dt"])), dim=s.dim)
    fac = theory.d_ratio_from_dstar(1.0, s.mu, s.omega, dim=s.dim)
    D, De = comb["D"], comb["D_err"]
    if comb["D_reason"]:
        D_out, De_out = math.nan, math.nan
    else:
        D_out, De_out = D, De
    th = theory.theory_values(s.alpha, s.mu, s.omega, alpha22=s.a22, phi=s.phi, dim=s.dim) if with_theory else {}
    n_coll = sum(r["n_gg"] + r["n_ig"] for r in reps)
    t_cpu = sum(r["wall_s"] for r in reps)
    stats = {
        "collisions": n_coll, "collisions_gas_gas": sum(r["n_gg"] for r in reps),
        "collisions_impurity_gas": sum(r["n_ig"] for r in reps),
        "candidates": sum(r["n_candidates"] for r in reps),
        "collisions_per_s_core": n_coll / t_cpu if t_cpu > 0 else math.nan,
        "replica_cpu_s": t_cpu, "wall_s_this_call": wall,
        "replicas_loaded": loaded, "replicas_run": ran, "replicas_used": len(reps),
        "majorant_violations": int(sum(r["majorant_violations"] for r in reps)),
        "coll_relax": float(np.mean([r["coll_relax"] for r in reps])),
        "coll_measure": float(np.mean([r["coll_total"] - r["coll_relax"] for r in reps])),
        "tau_relax": float(np.mean([r["tau_relax"] for r in reps])),
        "tau_measure": float(np.mean([r["tau_total"] - r["tau_relax"] for r in reps])),
        "tau_v_measured": analysis.vacf_time(ser["lag_tau"], ser["vacf"]),
        "D_star_raw": D, "D_star_raw_err": De,
    }
    settings = dataclasses.asdict(s)
    settings["alpha22"] = s.a22
    return RunResult(
        gamma=comb["gamma"], gamma_err=comb["gamma_err"], a2_gas=comb["a2_gas"], a2_gas_err=comb["a2_gas_err"],
        a2_imp=comb["a2_imp"], a2_imp_err=comb["a2_imp_err"], a3_gas=comb["a3_gas"],
        a3_gas_err=comb["a3_gas_err"], a3_imp=comb["a3_imp"], a3_imp_err=comb["a3_imp_err"], zeta_star=comb["zeta_star"],
        zeta_star_err=comb["zeta_star_err"], D_star=D_out, D_star_err=De_out,
        D_over_D01=fac * D_out, D_over_D01_err=fac * De_out, D_star_gk=comb["D_gk"],
        D_star_gk_err=comb["D_gk_err"], D_reason=comb["D_reason"], plateau_drift=comb["plateau_drift"],
        plateau_drift_err=comb["plateau_drift_err"], gamma_drift=comb["gamma_drift"],
        gamma_drift_err=comb["gamma_drift_err"], warnings=comb["warnings"],
        error_method=comb["error_method"], theory=th,
        settings=settings, schedule=cfg, stats=stats, series=ser, run_dir=run_dir)

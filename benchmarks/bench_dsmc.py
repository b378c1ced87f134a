"""Speed (and a few reference runs) of the DSMC tool.  Not a test: prints figures, writes CSVs.

    python benchmarks/bench_dsmc.py speed      compiled (numba) vs NumPy collisions/s/core side by
                                               side, compile time, profile, time to 0.5 % on D/D0[1]
    python benchmarks/bench_dsmc.py speed --quick   only the rates and the compile time
    python benchmarks/bench_dsmc.py speed --quick --against DIR   and the compiled engine of an
                                               older checkout (DIR/dsmc) before/after, side by side
    python benchmarks/bench_dsmc.py a2         gas a2(α) against c2/2 of (2.15)
    python benchmarks/bench_dsmc.py dt         Δτ halving: results at dt = 0.2, 0.1, 0.05
    python benchmarks/bench_dsmc.py relax      impurity relaxation times, heavy and light
    python benchmarks/bench_dsmc.py fig3       D/D0[1](τ) for Fig. 3 (μ = 2, ω = 1, α = 0.7, 0.8, 0.9)
    python benchmarks/bench_dsmc.py elastic    elastic self-diffusion D/D0[1]
    python benchmarks/bench_dsmc.py dim        disks (dim=2) vs spheres (dim=3): collisions/s/core
                                               of both engines at the same sizes and (α, μ, ω)

Outputs go to benchmarks/results/dsmc_*.csv; runs are cached under ./runs (resumable).
"""
from __future__ import annotations

import argparse
import cProfile
import csv
import io
import math
import pstats
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import dsmc  # noqa: E402
from dsmc import estimates  # noqa: E402
import tracerdiff as td  # noqa: E402
from dsmc.engine import HCSSimulation, run_replica  # noqa: E402

OUT = ROOT / "benchmarks" / "results"
PAPER = dict(gas=100_000, impurities=50_000, replicas=5)


def _write(name, header, rows):
    OUT.mkdir(parents=True, exist_ok=True)
    with open(OUT / name, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    print(f"wrote {OUT / name}")


def engine_rate(n_gas, n_imp, engine, mu=2.0, omega=1.0, alpha=0.9, min_coll=3e6, seed=1, dt=0.1, dim=3):
    """Accepted collisions per second of the bare engine on one core, after a warm-up sweep.

    Returns (per wall second, per CPU second of this process, sim): on a shared machine the CPU
    rate is the fairer figure (the wall rate counts time other processes held the core).
    """
    cfg = dict(n_gas=n_gas, n_imp=n_imp, mu=mu, omega=omega, alpha12=alpha, alpha22=alpha, phi=0.0,
               init_gamma=estimates.gamma_maxwellian(alpha, mu, omega, alpha, dim=dim), engine=engine,
               dim=dim)
    sim = HCSSimulation(cfg, np.random.default_rng(seed))     # numba compiles here, not timed
    sim.observe()
    sim.sweep(dt)
    n0 = sim.n_gg + sim.n_ig
    t, c = time.perf_counter(), time.process_time()
    while sim.n_gg + sim.n_ig - n0 < min_coll:
        sim.observe()
        sim.sweep(dt)
    w, cpu = time.perf_counter() - t, time.process_time() - c
    n = sim.n_gg + sim.n_ig - n0
    return n / w, n / cpu, sim


def compile_time():
    """Seconds to compile the numba kernels from scratch (cache removed) and to load the cache."""
    import subprocess
    code = ("import time; t = time.perf_counter(); from dsmc import _numba; _numba.sweep_kernel(); "
            "print(time.perf_counter() - t)")
    cache = ROOT / "dsmc" / "__pycache__"
    for f in cache.glob("_nbkernels*.nb*"):
        f.unlink()
    out = []
    for _ in range(2):                          # first: compile and write the cache; then: load it
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
        out.append(float(p.stdout.strip().splitlines()[-1]))
    return out


# a fresh process that imports dsmc from argv[1] and runs `engine_rate` (its source, below)
_RATE_MAIN = """
import sys, time
sys.path.insert(0, sys.argv[1])
import numpy as np
from dsmc import estimates
from dsmc.engine import HCSSimulation
{src}
print(engine_rate(int(sys.argv[2]), int(sys.argv[3]), "numba", min_coll=float(sys.argv[4]))[1])
"""


def against(old_root, sizes, repeats=5, min_coll=3e6):
    """Compiled-engine rate of an older checkout (old_root: a directory holding its dsmc/) and
    of this one, side by side: fresh processes alternating old/new, CPU-time rates, medians.
    `engine_rate` itself, run in a subprocess so that two versions of dsmc can be compared in
    one call; the ratio is the figure (both see the same load)."""
    import inspect
    import subprocess
    code = _RATE_MAIN.format(src=inspect.getsource(engine_rate))
    rows = []
    print(f"numba before/after: {old_root} (old) vs {ROOT} (new), {repeats} alternating runs each")
    for n2, n1 in sizes:
        res = {"old": [], "new": []}
        for _ in range(repeats):
            for k, root in (("old", old_root), ("new", ROOT)):
                p = subprocess.run([sys.executable, "-c", code, str(root), str(n2), str(n1), str(min_coll)],
                                   capture_output=True, text=True, cwd=root, check=True)
                res[k].append(float(p.stdout.split()[-1]))
        mo, mn = float(np.median(res["old"])), float(np.median(res["new"]))
        pr = np.array(res["new"]) / np.array(res["old"])
        print(f"{n2:7d} {n1:7d}  old {mo:10.3g}  new {mn:10.3g} /s/core (cpu)  ratio {mn / mo:.2f} "
              f"(paired: {' '.join(f'{x:.2f}' for x in pr)})")
        rows += [["numba_before_collisions_per_s_core", f"{mo:.4g}", f"N2={n2} N1={n1} median of {repeats} ({old_root})"],
                 ["numba_after_collisions_per_s_core", f"{mn:.4g}", f"N2={n2} N1={n1} median of {repeats}"],
                 ["numba_after_over_before", f"{mn / mo:.3g}", f"N2={n2} N1={n1} ratio of medians"]]
    return rows


def cmd_speed(a):
    rows = []
    from dsmc import _numba
    have_numba = _numba.available()
    if have_numba:
        t_compile, t_load = compile_time()
        print(f"numba: compile {t_compile:.1f} s from scratch, {t_load:.1f} s to load the cache "
              f"(both excluded from the rates; per process, once)")
        rows += [["numba_compile_s", f"{t_compile:.3g}", "fresh process, no cache (incl. numba import)"],
                 ["numba_cache_load_s", f"{t_load:.3g}", "fresh process, cache present"]]
    else:
        print("numba not installed (pip install 'tracerdiff[fast]'): NumPy rates only")
    print(f"{'N2':>7} {'N1':>7} {'engine':>6} {'wall /s':>10} {'cpu /s':>10}   ratio (cpu)")
    for n2, n1 in ((100_000, 50_000), (20_000, 20_000), (5_000, 2_000)):
        res = {}
        for eng in (("numpy", "numba") if have_numba else ("numpy",)):
            w, c, sim = engine_rate(n2, n1, eng, min_coll=3e6 if eng == "numba" else 1e6)
            res[eng] = c
            print(f"{n2:7d} {n1:7d} {eng:>6} {w:10.3g} {c:10.3g}"
                  + (f"   {c / res['numpy']:.2f}x" if eng == "numba" else "")
                  + f"   violations {sim.n_viol}")
            rows.append([f"{eng}_collisions_per_s_core", f"{c:.4g}", f"N2={n2} N1={n1} mu=2 alpha=0.9 (cpu time)"])
            rows.append([f"{eng}_collisions_per_s_wall", f"{w:.4g}", f"N2={n2} N1={n1}"])
        if have_numba:
            rows.append(["numba_over_numpy", f"{res['numba'] / res['numpy']:.3g}", f"N2={n2} N1={n1}"])
    if have_numba and a.against:
        rows += against(Path(a.against).resolve(), ((100_000, 50_000), (20_000, 20_000), (5_000, 2_000)))
    if a.quick:
        _write("dsmc_speed.csv", ["metric", "value", "note"], rows)
        return
    # where the NumPy path's time goes: profile its inner loop at the paper's sizes
    cfg = dict(n_gas=100_000, n_imp=50_000, mu=2.0, omega=1.0, alpha12=0.9, alpha22=0.9, phi=0.0,
               init_gamma=1.06, engine="numpy")
    sim = HCSSimulation(cfg, np.random.default_rng(2))
    pr = cProfile.Profile()
    pr.enable()
    for _ in range(10):
        sim.observe()
        sim.sweep(0.1)
    pr.disable()
    buf = io.StringIO()
    pstats.Stats(pr, stream=buf).sort_stats("tottime").print_stats(12)
    print(buf.getvalue())
    # the paper's setup, for real: D/D0[1] at mu=2, omega=1, alpha=0.9, 5 replicas, 2 workers
    t = time.perf_counter()
    r = dsmc.run(0.9, 2, 1, **PAPER, seed=1, workers=a.workers, dir=a.dir, progress=True)
    wall = time.perf_counter() - t
    rel = r.D_over_D01_err / r.D_over_D01
    print(r.summary())
    sched = r.schedule
    ran = r.stats["replicas_run"]
    cpu = r.stats["replica_cpu_s"]
    per_rep = cpu / len(reps) if (reps := range(r.stats["replicas_used"])) else math.nan
    # time needed for 0.5 %: the error of the plateau mean falls as 1/sqrt(measurement length);
    # the relaxation stage is a fixed cost.  Per-replica cost split from the schedule.
    t_rel = per_rep * r.stats["tau_relax"] / (r.stats["tau_relax"] + r.stats["tau_measure"])
    t_meas = per_rep - t_rel
    need = max(sched["window_sweeps"] / (sched["window_sweeps"] * sched["n_windows"]),
               (rel / 0.005) ** 2)               # fraction of this run's measurement needed
    t_needed = (t_rel + need * t_meas) * PAPER["replicas"] / a.workers
    how = "measured" if ran == PAPER["replicas"] else "from cached replicas (cpu time recorded)"
    print(f"paper setup: D/D0[1] = {r.D_over_D01:.4f} ± {r.D_over_D01_err:.4f} ({100 * rel:.2f} %), "
          f"wall {wall:.0f} s this call, {cpu:.0f} cpu-s in replicas ({how})")
    print(f"time to 0.5 %: {t_needed:.0f} s wall on {a.workers} cores "
          f"({'this run already below 0.5 %; window-limited' if rel < 0.005 else 'extrapolated ∝ 1/err²'})")
    rows += [["paper_D_over_D01", f"{r.D_over_D01:.5g}", "mu=2 omega=1 alpha=0.9 N2=1e5 N1=5e4 R=5"],
             ["paper_D_over_D01_rel_err", f"{rel:.3g}", how],
             ["paper_cpu_s", f"{cpu:.4g}", "sum over replicas"],
             ["paper_wall_s_2cores", f"{cpu / a.workers:.4g}", "cpu/2 (5 replicas on 2 workers)"],
             ["paper_collisions_per_s_core", f"{r.stats['collisions_per_s_core']:.4g}", "incl. measurement"],
             ["time_to_0.5pct_s_2cores", f"{t_needed:.4g}", "relax + needed fraction of measurement"]]
    _write("dsmc_speed.csv", ["metric", "value", "note"], rows)


def cmd_a2(a):
    rows = []
    for alpha in (0.5, 0.6, 0.7, 0.8, 0.9):
        r = dsmc.run(alpha, 1, 1, gas=50_000, impurities=64, replicas=4, relax=40, measure=200, seed=3,
                     workers=a.workers, dir=a.dir)
        th = 0.5 * td.c2(alpha)
        z = float(td.zeta_star(alpha))
        print(f"alpha={alpha}: a2 = {r.a2_gas:+.4f} ± {r.a2_gas_err:.4f}   c2/2 = {th:+.4f}   "
              f"zeta* = {r.zeta_star:.4f} ± {r.zeta_star_err:.4f} ((3.21): {z:.4f})")
        rows.append([alpha, f"{r.a2_gas:.5f}", f"{r.a2_gas_err:.5f}", f"{th:.5f}", f"{r.zeta_star:.5f}",
                     f"{r.zeta_star_err:.5f}", f"{z:.5f}"])
    _write("dsmc_a2.csv", ["alpha", "a2", "a2_err", "c2_over_2", "zeta_star", "zeta_star_err", "zeta_star_3.21"], rows)


def cmd_dt(a):
    rows = []
    for dt in (0.2, 0.1, 0.05):
        r = dsmc.run(0.8, 2, 1, gas=20_000, impurities=20_000, replicas=4, measure=150, seed=31, dt=dt,
                     workers=a.workers, dir=a.dir)
        print(f"dt={dt}: gamma {r.gamma:.4f}±{r.gamma_err:.4f}  a2 {r.a2_gas:+.4f}±{r.a2_gas_err:.4f}  "
              f"zeta* {r.zeta_star:.4f}±{r.zeta_star_err:.4f}  D/D0[1] {r.D_over_D01:.4f}±{r.D_over_D01_err:.4f}")
        rows.append([dt, r.gamma, r.gamma_err, r.a2_gas, r.a2_gas_err, r.zeta_star, r.zeta_star_err,
                     r.D_over_D01, r.D_over_D01_err])
    _write("dsmc_dt.csv", ["dt", "gamma", "gamma_err", "a2_gas", "a2_gas_err", "zeta_star", "zeta_star_err",
                           "D_over_D01", "D_over_D01_err"], rows)


def cmd_relax(a):
    """Start impurities at twice the estimated HCS γ and watch ln γ relax; VACF time from the run."""
    rows = []
    for mu, om, alpha in ((1 / 20, 1, 0.9), (1 / 20, 1, 1.0), (1 / 8, 0.5, 0.9), (2, 1, 0.9), (8, 2, 0.9),
                          (20, 1, 0.9)):
        rt = estimates.relaxation_times(alpha, mu, om, alpha)
        rate = estimates.collision_rate_gas()
        s = dsmc.Settings(mu=mu, omega=om, alpha=alpha, gas=5000, impurities=5000, replicas=1,
                          relax=rate * 10 * max(rt["tau_v"], rt["tau_E"], 1.0),
                          measure=rate * max(12 * rt["tau_v"], 8.0), init_gamma=2.0 * rt["gamma"])
        cfg = s.resolved()
        rep = run_replica(cfg, np.random.SeedSequence(1))
        tau, gam = rep["r_tau"], rep["r_gamma"]
        g_end = rep["m_gamma"].mean()
        dev = np.abs(np.log(gam / g_end))
        d0 = max(dev[0], 1e-12)
        # e-folding time of |ln γ − ln γ_HCS| from the relaxation record
        k = np.flatnonzero(dev < d0 / math.e)
        tE = float(tau[k[0]]) if k.size and d0 > 0.02 else math.nan
        from dsmc.analysis import vacf_time
        L = rep["gk_n"].size
        C = rep["gk_C"].mean(axis=0) / np.maximum(rep["gk_n"], 1)
        lag = rep["gk_tau"] / np.maximum(rep["gk_n"], 1)
        tv = vacf_time(lag, C / C[0]) if L > 1 else math.nan
        print(f"mu={mu:g} omega={om:g} alpha={alpha}: gamma_HCS={g_end:.3f} (est {rt['gamma']:.3f}); "
              f"tau_v {tv:.3f} (theory {rt['tau_v']:.3f}); tau_E {tE:.3f} (theory {rt['tau_E']:.3f}) "
              f"[tau units; x{rate:.2f} = collisions/particle]")
        rows.append([mu, om, alpha, g_end, rt["gamma"], tv, rt["tau_v"], tE, rt["tau_E"]])
    _write("dsmc_relaxation.csv", ["mu", "omega", "alpha", "gamma", "gamma_est", "tau_v", "tau_v_theory",
                                   "tau_E", "tau_E_theory"], rows)


def cmd_fig3(a):
    for alpha in (0.7, 0.8, 0.9):
        r = dsmc.run(alpha, 2, 1, **PAPER, seed=1, workers=a.workers, dir=a.dir, progress=True)
        print(r.summary())
        r.write_series(OUT / f"dsmc_fig3_alpha{alpha}.csv")


def cmd_elastic(a):
    r = dsmc.run(1, 1, 1, gas=50_000, impurities=50_000, replicas=6, measure=300, seed=101,
                 workers=a.workers, dir=a.dir, progress=True)
    print(r.summary())
    _write("dsmc_elastic.csv", ["D_over_D01", "err", "D_over_D01_gk", "target", "second_sonine"],
           [[r.D_over_D01, r.D_over_D01_err, dsmc.d_ratio_from_dstar(r.D_star_gk, 1, 1),
             1.0195, 59 / 58]])


def cmd_dim(a):
    """Cost per collision of disks against spheres: the same engine, sizes and (α, μ, ω); CPU
    seconds of this process (fair on a shared machine).  A disk collision skips one velocity
    component and the trigonometry of the sphere's direction; the candidate stream, the
    random row reads and the rejection rate (about the same: g/G) are the same."""
    rows = []
    for n_gas, n_imp in ((20_000, 20_000), (100_000, 50_000)):
        for engine in ("numba", "numpy"):
            rate = {}
            for dim in (3, 2):
                rate[dim] = engine_rate(n_gas, n_imp, engine, dim=dim,
                                        min_coll=3e6 if engine == "numba" else 1e6)[1]
            print(f"N2={n_gas} N1={n_imp} {engine:>5}: spheres {rate[3]:.3g}/s, disks {rate[2]:.3g}/s per CPU "
                  f"second; cost per collision disks/spheres = {rate[3] / rate[2]:.2f}")
            rows.append([n_gas, n_imp, engine, rate[3], rate[2], rate[3] / rate[2]])
    _write("dsmc_dim_speed.csv", ["n_gas", "n_imp", "engine", "coll_per_cpu_s_3d", "coll_per_cpu_s_2d",
                                  "cost_ratio_2d_over_3d"], rows)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("what", nargs="*", default=["speed"],
                   choices=["speed", "a2", "dt", "relax", "fig3", "elastic", "dim"])
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--quick", action="store_true", help="speed: only the engine rates and compile time")
    p.add_argument("--against", default=None,
                   help="speed: also time the compiled engine of an older checkout (a directory "
                        "holding its dsmc/, e.g. from `git archive`) side by side with this one")
    p.add_argument("--dir", default=str(ROOT / "runs"))
    a = p.parse_args(argv)
    for w in a.what:
        globals()[f"cmd_{w}"](a)


if __name__ == "__main__":
    main()

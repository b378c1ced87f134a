"""python -m dsmc: run the DSMC check at one point and print it beside the theory.

Arguments in the package's order: --alpha, --mu, --omega (then options), as dsmc.run(alpha, mu, omega).
"""
from __future__ import annotations

import argparse
import sys

from . import _cli
from .runner import RunInterrupted, run
from .store import ReplicaFileError


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m dsmc",
        description="DSMC of impurities in a granular gas in the HCS: gamma, zeta*, Sonine a2, a3 "
                    "(gas) and b2, b3 (impurities), D* and D/D0[1] with standard errors over "
                    "replicas, beside the theory of the runtime package tracerdiff.")
    p.add_argument("--version", action="version", version=_cli.version_string("%(prog)s"))
    p.add_argument("--alpha", type=float, required=True, help="impurity-gas restitution alpha12 (and alpha22 unless given)")
    p.add_argument("--mu", type=float, required=True, help="mass ratio m1/m2")
    p.add_argument("--omega", type=float, required=True, help="size ratio sigma1/sigma2")
    p.add_argument("--alpha22", type=float, default=None, help="gas-gas restitution (default: --alpha)")
    p.add_argument("--phi", type=float, default=0.0, help="solid fraction for the Enskog chi factors (5.1)-(5.2)")
    p.add_argument("--dim", type=int, default=3, choices=(2, 3),
                   help="3: hard spheres (default, the paper); 2: hard disks (dilute, phi = 0)")
    p.add_argument("--gas", type=int, default=100_000, help="gas particles (default 100000)")
    p.add_argument("--impurities", type=int, default=50_000, help="impurities (default 50000)")
    p.add_argument("--replicas", type=int, default=5, help="independent replicas (default 5)")
    p.add_argument("--relax", type=float, default=None, help="relaxation, collisions per gas particle (default: automatic)")
    p.add_argument("--measure", type=float, default=None, help="measurement, collisions per gas particle (default: automatic)")
    p.add_argument("--window", type=float, default=None, help="MSD window in tau (default: from the velocity relaxation time)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--dt", type=float, default=0.1, help="sweep length in tau (recording interval; not a time step)")
    p.add_argument("--engine", default="auto", choices=("auto", "numpy", "numba"),
                   help="auto: numba when installed (extra [fast]), else NumPy; same scheme and numbers")
    p.add_argument("--workers", type=int, default=2, help="parallel processes (default 2; with --scheduler local: cluster workers)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS|local",
                   help="run replicas on dask distributed: a scheduler address, or 'local' for a LocalCluster "
                        "of --workers processes (extra [distributed])")
    p.add_argument("--dir", default="runs", help="run directory root (default ./runs)")
    p.add_argument("--json", metavar="OUT.json", default=None, help="write the flat result object ('-': onto standard output, the summary then onto standard error)")
    p.add_argument("--series", metavar="OUT.csv", default=None, help="write D(tau) (3.28b) for Fig. 3")
    p.add_argument("--strict", action="store_true",
                   help="refuse a stored replica file that is damaged, from other settings/seed/index, or "
                        "without its recorded identity (default: report it and recompute)")
    p.add_argument("--quiet", action="store_true", help="no progress bar and no notice that numba is missing")
    return p


def main(argv=None) -> int:
    p = _parser()
    a = p.parse_args(argv)
    for flag, out in (("--json", a.json), ("--series", a.series)):
        why = _cli.unwritable(out)
        if why:                      # found now, not after the run
            sys.stderr.write(f"{p.prog}: error: {flag}: {why}\n")
            return 2
    _cli.install_signal_handlers()
    _cli.show_warnings_as_lines(p.prog, a.quiet)
    try:
        res = run(a.alpha, a.mu, a.omega, alpha22=a.alpha22, phi=a.phi, gas=a.gas,
                  impurities=a.impurities, replicas=a.replicas, relax=a.relax, measure=a.measure,
                  window=a.window, seed=a.seed, dt=a.dt, dim=a.dim, engine=a.engine, workers=a.workers,
                  scheduler=a.scheduler, dir=a.dir, progress=not a.quiet, strict=a.strict)
        _cli.finished()
    except ValueError as exc:
        sys.stderr.write(f"{p.prog}: error: {exc}\n")     # one line naming the argument
        return 2
    except ReplicaFileError as exc:
        sys.stderr.write(f"{p.prog}: error: {exc}\n")
        return 1
    except RunInterrupted as exc:
        sys.stderr.write(f"\n{p.prog}: {exc.message()}\n")
        return _cli.interrupted_status()
    except KeyboardInterrupt:
        sys.stderr.write(f"\n{p.prog}: interrupted before any replica started\n")
        return _cli.interrupted_status()
    if _cli.signalled():
        # the signal came as the last replica was stored and the redelivery found nothing left
        # to stop: the result is complete, and the exit status still says the run was signalled
        sys.stderr.write(f"{p.prog}: signalled after the last replica was stored: the result is complete\n")
    print(res.summary(), file=sys.stderr if a.json == "-" else sys.stdout)
    try:
        if a.json:
            res.write_json(a.json)
        if a.series:
            res.write_series(a.series)
    except OSError as exc:
        sys.stderr.write(f"{p.prog}: error: cannot write {exc.filename}: {exc.strerror} (the replicas are "
                         f"stored: rerun to write it)\n")
        return 1
    return _cli.interrupted_status() if _cli.signalled() else 0


if __name__ == "__main__":
    sys.exit(main())

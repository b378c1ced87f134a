"""`python -m derive`: derive, check against the paper, generate generated/, report.

`python -m derive --check` regenerates into a temporary folder and compares with the
committed generated/ (file names, then bytes); on a mismatch it prints a unified diff and
exits 1.  generated/ is emitted with the SymPy release `derive.SYMPY_PIN`: under another
release the printed text may differ everywhere, so `--check` then says so and exits 2
without a diff, and the default mode derives and reports but writes generated/ only with
--force (or into another folder with --out).

Writing replaces the emitted files and deletes only files that an earlier run emitted there
(those its manifest.json names) and this one no longer does: anything else in the folder is
left alone.  generated/ itself is written only in a source checkout; from an installed
package the default target would be the installed package, so that is refused (use --out).
"""
import argparse
import concurrent.futures
import difflib
import os
import sys
import tempfile
import time
from pathlib import Path

import sympy

from . import SEPARATE, SYMPY_PIN, __version__, source_checkout
from . import hcs_sonine
from .check import paper_check
from .codegen import MANIFEST, manifest_names, render_all, render_brownian, render_brownian_disks
from .diffusion import sonine_system
from .freegas import checks as freegas_checks
from .freegas2d import checks as freegas_checks_2d
from .brownian import checks as brownian_checks
from .brownian2d import checks as brownian_checks_2d
from .galerkin import derive_all, N_MAX
from .gas_hcs import gas_hcs
from .impurity_hcs import impurity_hcs
from .limits import limits

ROOT = Path(__file__).resolve().parent.parent
GENERATED = ROOT / "generated"


class Timer:
    def __init__(self):
        self.steps = []

    def run(self, name, fn, *args):
        t = time.perf_counter()
        out = fn(*args)
        self.steps.append((name, time.perf_counter() - t))
        print(f"  {name:<46s} {self.steps[-1][1]:7.2f} s", file=sys.stderr, flush=True)
        return out


def _brownian_part():
    """Step 7b and the file it emits, in one process (the longest independent piece of the
    derivation): (text of generated/_brownian.py, seconds)."""
    t = time.perf_counter()
    brownian_checks()
    return render_brownian(), time.perf_counter() - t


def _brownian_part_2d():
    """Step 7d (disks) and generated/_brownian_2d.py: (text, seconds)."""
    t = time.perf_counter()
    brownian_checks_2d()
    return render_brownian_disks(), time.perf_counter() - t


def _start_brownian():
    """Steps 7b and 7d in other processes while the other steps run here (pure functions of the
    derivation: the same text either way), or None on a one-core machine or where processes
    cannot be started; then they run in line."""
    if (os.cpu_count() or 1) < 2:
        return None, (None, None)
    try:
        pool = concurrent.futures.ProcessPoolExecutor(max_workers=2)
        return pool, (pool.submit(_brownian_part), pool.submit(_brownian_part_2d))
    except (OSError, NotImplementedError):
        return None, (None, None)


def build(timer):
    pool, futures = _start_brownian()
    try:
        return _build(timer, *futures)
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)


def _waited(timer, name, future, inline):
    """The text of a step run in another process (its time and the wait reported), or run here."""
    if future is None:
        return timer.run(name, lambda: inline()[0])
    t = time.perf_counter()
    text, seconds = future.result()
    timer.steps.append((name, time.perf_counter() - t))
    print(f"  {name:<46s} {seconds:7.2f} s in another process (waited {timer.steps[-1][1]:.2f} s)",
          file=sys.stderr, flush=True)
    return text


def _build(timer, brownian_future, brownian_future_2d=None):
    timer.run("step 2: gas HCS (zeta2*, c2)", gas_hcs)
    timer.run("step 3: impurity HCS (lambda, Omega, c1, c11)", impurity_hcs)
    timer.run(f"step 3b: HCS Sonine tables to order {hcs_sonine.HCS_MAX}", hcs_sonine.derive_all)
    timer.run(f"step 3c: D entries on the improved HCS (gas a3..a{hcs_sonine.HCS_MAX})", hcs_sonine.derive_d_entries)
    timer.run("step 4: Sonine system (nu_a..nu_d, a11, D[1], D[2])", sonine_system)
    per_order = timer.run(f"step 4b: N x N Sonine entries, N = 1..{N_MAX}", derive_all)
    print("    CPU s per new order: " + ", ".join(f"{n + 1}: {s:.2f}" for n, s in enumerate(per_order)),
          file=sys.stderr)
    timer.run("step 5: limits (3.22), (3.23), (3.28c), self-diffusion", limits)
    timer.run("disks (d = 2): gas HCS, impurity HCS, 2x2 system", lambda: (gas_hcs(2), impurity_hcs(2),
                                                                           sonine_system(2)))
    timer.run(f"disks (d = 2): N x N Sonine entries, N = 1..{N_MAX}", derive_all, N_MAX, 2)
    timer.run(f"disks (d = 2): HCS Sonine tables to order {hcs_sonine.HCS_MAX}", hcs_sonine.derive_all,
              hcs_sonine.HCS_MAX, 2)
    rows = timer.run("step 6: paper check", paper_check)
    timer.run("step 7: free-gas speed kernel (exact solver)", freegas_checks)
    timer.run("disks (d = 2): free-gas speed kernel (exact solver)", freegas_checks_2d)
    brownian = _waited(timer, "step 7b: Fokker-Planck limit (heavy intruder)", brownian_future, _brownian_part)
    brownian_2d = _waited(timer, "step 7d: disks (d = 2), heavy intruder", brownian_future_2d, _brownian_part_2d)
    files = timer.run("codegen: kernels + API", render_all, rows, brownian, brownian_2d)
    return rows, files


def write(files, folder):
    """Write `files` into `folder`; delete the files an earlier run emitted there (its
    manifest) that this run no longer emits, and nothing else."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    try:
        before = manifest_names((folder / MANIFEST).read_text(encoding="utf-8"))
    except OSError:
        before = set()
    for name, text in files.items():
        (folder / name).write_text(text, encoding="utf-8")
    for name in sorted(before - set(files) - set(SEPARATE)):
        old = folder / name
        if old.is_file() and not old.is_symlink():
            old.unlink()


def compare(files, folder):
    problems = []
    have = {p.name for p in folder.iterdir() if p.is_file() and p.name not in SEPARATE} if folder.exists() else set()
    want = set(files)
    for name in sorted(want - have):
        problems.append(f"missing from {folder}: {name}")
    for name in sorted(have - want):
        problems.append(f"not produced by the derivation (stale): {folder / name}")
    for name in sorted(want & have):
        old = (folder / name).read_text(encoding="utf-8")
        if old != files[name]:
            diff = difflib.unified_diff(old.splitlines(True), files[name].splitlines(True),
                                        fromfile=f"committed/{name}", tofile=f"regenerated/{name}")
            problems.append("".join(diff))
    return problems


def print_table(rows):
    w = max(len(r.quantity) for r in rows)
    print(f"{'equation':<9} {'quantity':<{w}}  status")
    for r in rows:
        print(f"{r.equation:<9} {r.quantity:<{w}}  {'agrees' if r.status == 'agrees' else 'DIFFERS'}")
    print()
    for r in rows:
        if r.status == "differs":
            print(f"({r.equation}) {r.quantity}: {r.detail}\n")
    n_diff = sum(r.status == "differs" for r in rows)
    print(f"{len(rows)} printed forms checked: {len(rows) - n_diff} agree, {n_diff} differ.")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m derive", description=__doc__.splitlines()[0])
    ap.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    ap.add_argument("--check", action="store_true",
                    help="regenerate into a temporary folder and diff against generated/ (or --out DIR)")
    ap.add_argument("--out", type=Path, default=None, metavar="DIR",
                    help=f"where to write (default generated/ of a source checkout). The emitted files "
                         f"are replaced; of the other files in DIR only those an earlier run emitted "
                         f"(listed in DIR/{MANIFEST}) and this one does not are deleted, nothing else")
    ap.add_argument("--force", action="store_true",
                    help=f"write generated/ even when the installed SymPy is not {SYMPY_PIN}")
    args = ap.parse_args(argv)
    if args.out is None:
        args.out = GENERATED
    if not args.check and not source_checkout(ROOT) and args.out.resolve() == GENERATED.resolve():
        print(f"{ap.prog}: error: {GENERATED} belongs to an installed package, not a source checkout; "
              f"not writing there. Use --out DIR to write the generated files elsewhere", file=sys.stderr)
        return 2
    pinned = sympy.__version__ == SYMPY_PIN
    if args.check and not pinned:
        print(f"cannot check generated/: it is emitted with SymPy {SYMPY_PIN} and SymPy "
              f"{sympy.__version__} is installed (its printing differs, so a diff would say nothing). "
              f"Install the pinned version: python -m pip install -e '.[test]'")
        return 2
    timer = Timer()
    t0 = time.perf_counter()
    print("derivation steps:", file=sys.stderr)
    rows, files = build(timer)
    if args.check:
        with tempfile.TemporaryDirectory() as tmp:
            write(files, Path(tmp))
            regenerated = {p.name: p.read_text(encoding="utf-8") for p in Path(tmp).iterdir()}
        problems = compare(regenerated, args.out)
        if problems:
            print("\n".join(problems))
            print("generated/ is out of date: run `python -m derive` and commit generated/.")
            return 1
        print(f"generated/ is up to date ({len(files)} files); {time.perf_counter() - t0:.1f} s")
        return 0
    print_table(rows)
    if not pinned and args.out == GENERATED and not args.force:
        print(f"\ngenerated/ left as committed: it is emitted with SymPy {SYMPY_PIN}, SymPy "
              f"{sympy.__version__} is installed (use --out DIR, or --force to overwrite); "
              f"total {time.perf_counter() - t0:.1f} s")
        return 0
    write(files, args.out)
    print(f"\nwrote {len(files)} files to {args.out}; total {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

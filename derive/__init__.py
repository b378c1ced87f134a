"""derive — the symbolic derivation behind generated/ (SymPy); run it with `python -m derive`.

SYMPY_PIN is the SymPy release that generated/ is emitted with: regeneration is byte-exact
only under it (printing and simplification differ between releases), so the `test` extra
installs exactly this version and `python -m derive --check` refuses to diff under another.

SEPARATE names the files of generated/ that numerical build steps emit (each checked by its own
test); `python -m derive` neither writes, deletes nor compares them.
"""
from importlib.metadata import PackageNotFoundError, version as _version
from pathlib import Path
import re
import sys

SYMPY_PIN = "1.14.0"

# The distribution's version, read from its metadata as tracerdiff.__version__ is (derive does
# not import tracerdiff: it must run where generated/ is missing or stale).
try:
    __version__ = _version("tracerdiff")
except PackageNotFoundError:        # a source tree that is not installed
    __version__ = "0+unknown"

# generated/ files built by separate, numerical steps (not by `python -m derive`, which leaves them
# alone and does not compare them): name -> the command that builds it
SEPARATE = {"_phase_table.py": "python -m derive.phase_table", "_phase_table_2d.py": "python -m derive.phase_table --dim 2",
            "_gas_table.py": "python -m derive.gas_table", "_exact_table.py": "python -m derive.exact_table",
            "_exact_table.npy": "python -m derive.exact_table", "_exact_table_errors.npy": "python -m derive.exact_table"}

ROOT = Path(__file__).resolve().parent.parent


def source_checkout(root: Path = ROOT) -> bool:
    """Whether `root` is a source tree of the project (its pyproject.toml beside derive/), not
    the site-packages folder of an installed (non-editable) package."""
    try:
        text = (root / "pyproject.toml").read_text(encoding="utf-8")
    except OSError:
        return False
    named = re.search(r"""^name\s*=\s*["']tracerdiff["']""", text, flags=re.M)
    return bool(named) and (root / "derive").is_dir()


def refuse_installed_target(prog: str, out: Path, default: Path, root: Path = ROOT) -> None:
    """Exit 2 with one line where a build step would write its default target inside an installed
    package (not a source checkout): the installed generated/ is not rewritten; --out says where."""
    if not source_checkout(root) and Path(out).resolve() == Path(default).resolve():
        print(f"{prog}: error: {default} belongs to an installed package, not a source checkout; "
              f"not writing there. Use --out FILE to write elsewhere", file=sys.stderr)
        raise SystemExit(2)

"""derive — the symbolic derivation behind generated/ (SymPy); run it with `python -m derive`.

SYMPY_PIN is the SymPy release that generated/ is emitted with: regeneration is byte-exact
only under it (printing and simplification differ between releases), so the `test` extra
installs exactly this version and `python -m derive --check` refuses to diff under another.

SEPARATE names the files of generated/ that numerical build steps emit (each checked by its own
test); `python -m derive` neither writes, deletes nor compares them.
"""
from importlib.metadata import PackageNotFoundError, version as _version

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
            "_gas_table.py": "python -m derive.gas_table"}

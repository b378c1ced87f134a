"""derive — the symbolic derivation behind generated/ (SymPy); run it with `python -m derive`.

SYMPY_PIN is the SymPy release that generated/ is emitted with: regeneration is byte-exact
only under it (printing and simplification differ between releases), so the `test` extra
installs exactly this version and `python -m derive --check` refuses to diff under another.
"""
SYMPY_PIN = "1.14.0"

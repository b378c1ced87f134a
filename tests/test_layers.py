"""The runtime's layers depend one way (README, Layout): validate/status → numerics → solvers →
reference → api → the package.  Read from the source with `ast`, so a new import that climbs a
layer, a function-local import that hides a cycle, or a private name taken from another module
fails here rather than in a maintainer's head."""

import ast
import pathlib
import subprocess
import sys

import pytest

from derive import SEPARATE

ROOT = pathlib.Path(__file__).resolve().parents[1]
PKG = ROOT / "tracerdiff"

# rank of each part: a module may import only parts of lower or equal rank (equal: within a layer)
RANK = {"validate": 0, "status": 0, "numerics": 1, "solvers": 2, "reference": 3, "api": 4, "__init__": 5}

# function-local imports that are deliberate: optional dependencies, and tables too large to
# parse on the paths that never use them (the reason stands next to each in the source)
LAZY = {("tracerdiff/solvers/galerkin.py", "generated._hcs_d_tables"),
        ("tracerdiff/solvers/exact_table.py", "generated._exact_table")}


def _modules():
    return sorted(p for p in PKG.rglob("*.py") if "__pycache__" not in p.parts)


def _part(path):
    rel = path.relative_to(PKG).parts
    return rel[0].removesuffix(".py")


def _resolve(path, node):
    """The absolute dotted name an ImportFrom refers to."""
    if node.level == 0:
        return node.module or ""
    pkg = list(path.relative_to(ROOT).with_suffix("").parts)
    pkg = pkg[:-1]                   # the package holding the module (or the __init__)
    base = pkg[:len(pkg) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _imports(path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            mod = _resolve(path, node)
            for a in node.names:
                yield node, mod, a.name
        elif isinstance(node, ast.Import):
            for a in node.names:
                yield node, a.name, None


def _target_part(mod, name):
    parts = mod.split(".")
    if parts[0] != "tracerdiff":
        return None
    if len(parts) == 1:
        return name if name in RANK else "__init__"
    return parts[1]


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(ROOT)))
def test_imports_go_down(path):
    here = _part(path)
    for node, mod, name in _imports(path):
        there = _target_part(mod, name)
        if there is None:
            continue
        assert RANK[there] <= RANK[here], f"{path.relative_to(ROOT)}:{node.lineno} imports {mod} ({there}) above {here}"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_private_names_across_modules(path):
    """`from x import _y` of a function or constant: the emitted modules of generated/ are named
    with an underscore but are that layer's public files, so module names are allowed."""
    for node, mod, name in _imports(path):
        if name and name.startswith("_") and not name.startswith("__") and mod != "generated":
            pytest.fail(f"{path.relative_to(ROOT)}:{node.lineno} imports the private {mod}.{name}")


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_function_local_imports(path):
    rel = str(path.relative_to(ROOT))
    tree = ast.parse(path.read_text())
    for fn in ast.walk(tree):
        if not isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        for node in ast.walk(fn):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                mods = ([_resolve(path, node)] if isinstance(node, ast.ImportFrom) else [a.name for a in node.names])
                full = {f"{m}.{a.name}" if isinstance(node, ast.ImportFrom) else m for m in mods for a in node.names}
                assert full & {m for f, m in LAZY if f == rel}, f"{rel}:{node.lineno} imports inside {fn.name}"


def test_the_layers_import_in_order():
    """Each layer imports without the ones above it (no cycle through a higher layer)."""
    # tracerdiff/__init__ imports the api: load the lower layers under an empty package instead
    code = ("import importlib.util, sys, types; "
            f"pkg = types.ModuleType('tracerdiff'); pkg.__path__ = [{str(PKG)!r}]; sys.modules['tracerdiff'] = pkg; "
            "import tracerdiff.reference, tracerdiff.solvers.exact; "
            "bad = [m for m in sys.modules if m.startswith('tracerdiff.api')]; assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


# The packages depend one way too: derive → generated → tracerdiff → dsmc (README, Layout).
# The emitted kernels need NumPy alone; the runtime never imports the derivation or the Monte
# Carlo; derive reaches the runtime only in its numerical build steps (derive.SEPARATE: the
# tables of exact solves), never in the symbolic path `python -m derive` runs.
PACKAGE_IMPORTS = {"generated": {"numpy", "math", "generated"},
                   "tracerdiff": None}          # None: anything but the packages named below
FORBIDDEN = {"tracerdiff": {"derive", "dsmc", "paper", "benchmarks"},
             "generated": {"derive", "tracerdiff", "dsmc"},
             "derive": {"dsmc"}}
# the build steps, read from derive.SEPARATE ("python -m derive.phase_table [--dim 2]" → derive/phase_table.py:
# the module after -m)
DERIVE_BUILD_STEPS = {"derive/" + (w := cmd.split())[w.index("-m") + 1].split(".", 1)[1].replace(".", "/") + ".py"
                      for cmd in SEPARATE.values()}


def _package_modules():
    for pkg in ("generated", "tracerdiff", "derive"):
        for p in sorted((ROOT / pkg).rglob("*.py")):
            if "__pycache__" not in p.parts:
                yield pkg, p


@pytest.mark.parametrize("pkg,path", list(_package_modules()), ids=lambda x: x if isinstance(x, str) else str(x.relative_to(ROOT)))
def test_packages_import_one_way(pkg, path):
    rel = str(path.relative_to(ROOT))
    for node, mod, _ in _imports(path):
        top = mod.split(".")[0]
        assert top not in FORBIDDEN[pkg], f"{rel}:{node.lineno} imports {mod}: {pkg}/ may not depend on {top}/"
        if PACKAGE_IMPORTS.get(pkg) is not None:
            assert top in PACKAGE_IMPORTS[pkg] or top == "__future__", f"{rel}:{node.lineno} imports {mod} (generated/ is NumPy only)"
        if pkg == "derive" and top == "tracerdiff":
            assert rel in DERIVE_BUILD_STEPS, f"{rel}:{node.lineno} imports the runtime outside derive's build steps"


def _is_module(mod, name):
    """Whether `from mod import name` names a module (a package's underscore module is its file)."""
    return (ROOT / mod.replace(".", "/") / f"{name}.py").exists()


@pytest.mark.parametrize("path", [p for pkg in ("derive", "dsmc") for p in sorted((ROOT / pkg).rglob("*.py"))
                                  if "__pycache__" not in p.parts], ids=lambda p: str(p.relative_to(ROOT)))
def test_no_private_names_across_modules_in_derive_and_dsmc(path):
    """As in the runtime: no `from x import _y` of a function or constant across derive/ and dsmc/
    modules (their underscore modules, e.g. dsmc._numba, are files, allowed)."""
    for node, mod, name in _imports(path):
        if name and name.startswith("_") and not name.startswith("__") and not _is_module(mod, name):
            pytest.fail(f"{path.relative_to(ROOT)}:{node.lineno} imports the private {mod}.{name}")

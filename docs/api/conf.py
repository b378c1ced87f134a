"""Sphinx configuration of the tracerdiff API reference (docs/api).

Build (needs the `docs` extra):

    python -m sphinx -W --keep-going -b html docs/api build/docs

The list of documented names is `tracerdiff.__all__`, read when the build starts: a public
function that is added or renamed needs no edit here.  Functions and classes get a page each
(autosummary + autodoc, docstrings parsed by numpydoc); the constants are tabulated with their
values, the status codes with the reason text of `tracerdiff.REASONS`.
"""
from __future__ import annotations

import inspect
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(ROOT))

import tracerdiff  # noqa: E402
from tracerdiff import status as _status  # noqa: E402

project = "tracerdiff"
author = "the tracerdiff authors"
try:
    from importlib.metadata import version as _version
    release = _version("tracerdiff")
except Exception:                       # not installed: building from a bare checkout
    release = ""
version = release

extensions = ["sphinx.ext.autodoc", "sphinx.ext.autosummary", "numpydoc"]
autosummary_generate = True
autosummary_imported_members = True
autodoc_typehints = "signature"
autodoc_member_order = "bysource"
numpydoc_show_class_members = False     # a dataclass's fields are its documented attributes
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
exclude_patterns = ["_build"]
templates_path = []
html_theme = "alabaster"
html_static_path = []
html_title = f"tracerdiff {release} API" if release else "tracerdiff API"
nitpicky = False


def _kind(name):
    obj = getattr(tracerdiff, name)
    if inspect.ismodule(obj):
        return "module"
    if inspect.isclass(obj) or callable(obj):
        return "callable"
    return "constant"


def _rst_literal(value) -> str:
    text = repr(value)
    return "``" + text.replace("``", "` `") + "``"


def _write_public_rst() -> None:
    """docs/api/_autogen/public.rst from tracerdiff.__all__ (written at every build, not committed)."""
    names = list(tracerdiff.__all__)
    callables = [n for n in names if _kind(n) == "callable"]
    modules = [n for n in names if _kind(n) == "module"]
    constants = [n for n in names if _kind(n) == "constant"]
    codes = [n for n in constants if isinstance(getattr(tracerdiff, n), int)
             and getattr(_status, n, None) == getattr(tracerdiff, n)
             and getattr(tracerdiff, n) in tracerdiff.REASONS]
    others = [n for n in constants if n not in codes]
    out = ["Public API", "==========", "",
           "Every name in ``tracerdiff.__all__``.", "",
           ".. currentmodule:: tracerdiff", "",
           "Functions and classes", "---------------------", "",
           ".. autosummary::", "   :toctree: generated", ""]
    out += [f"   {n}" for n in callables]
    out += [""]
    if modules:
        out += ["Modules", "-------", ""]
        for n in modules:
            mod = getattr(tracerdiff, n)
            summary = (inspect.getdoc(mod) or "").strip().split("\n\n")[0].replace("\n", " ")
            out += [f"``tracerdiff.{n}``", f"   The module ``{mod.__name__}``. {summary}", ""]
    if others:
        out += ["Constants", "---------", "", ".. list-table::", "   :header-rows: 1", "",
                "   * - name", "     - value"]
        for n in others:
            out += [f"   * - ``{n}``", f"     - {_rst_literal(getattr(tracerdiff, n))}"]
        out += [""]
    if codes:
        out += ["Status codes", "------------", "",
                "Every element of a vectorized call carries one of these codes in ``Result.status``; "
                "``Result.reasons`` gives the text.", "",
                ".. list-table::", "   :header-rows: 1", "   :widths: 25 8 67", "",
                "   * - name", "     - code", "     - reason (``tracerdiff.REASONS``)"]
        for n in sorted(codes, key=lambda n: getattr(tracerdiff, n)):
            code = getattr(tracerdiff, n)
            reason = tracerdiff.REASONS[code].replace("*", r"\*").replace("`", r"\`").replace("|", r"\|")
            out += [f"   * - ``{n}``", f"     - {code}", f"     - {reason}"]
        out += [""]
    target = HERE / "_autogen" / "public.rst"
    target.parent.mkdir(exist_ok=True)
    text = "\n".join(out)
    if not target.exists() or target.read_text() != text:   # unchanged file: no rebuild of everything
        target.write_text(text)


_write_public_rst()

_BAR = re.compile(r"(``.*?``|`[^`]*`)|\|")


def _escape_bars(app, what, name, obj, options, lines):
    """Escape the prose bars of absolute values, |D[N] − D[N−1]|, which docutils would read as
    substitution references; literal blocks, inline literals, tables and line blocks keep theirs."""
    literal_indent = None
    for i, line in enumerate(lines):
        stripped = line.lstrip()
        indent = len(line) - len(stripped)
        if literal_indent is not None:
            if not stripped or indent > literal_indent:
                continue
            literal_indent = None
        if stripped.startswith(("|", "+", ">>>", "...")):
            continue
        lines[i] = _BAR.sub(lambda m: m.group(1) or r"\|", line)
        if stripped.endswith("::"):
            literal_indent = indent


def setup(app):
    app.connect("autodoc-process-docstring", _escape_bars, priority=100)   # before numpydoc parses

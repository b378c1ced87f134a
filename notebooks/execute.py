"""Execute the derivation notebooks through a Jupyter kernel and write them as .ipynb.

The percent-format scripts `NN_*.py` are the source (paired with the .ipynb by jupytext:
`jupyter lab notebooks/` opens either as a notebook and keeps both in sync).  This script
runs each one top to bottom with nbclient and writes `NN_*.ipynb` with its outputs — the
derived expressions as math, the plots, the printed checks — which are committed so that a
reader sees them without running anything.  Needs the `notebooks` extra
(`pip install -e '.[notebooks]'`).

    python notebooks/execute.py            # all notebooks, full settings
    python notebooks/execute.py 02 05      # some of them
    python notebooks/execute.py --check    # execute in memory, compare with the committed .ipynb,
                                           # write nothing; exit 1 where they differ (what CI does)

What `--check` (and tests/test_notebooks.py) compares, cell by cell: the printed text (stdout,
all chunks of a cell joined), the text of every result and display (LaTeX where there is
some, else plain text); not images, stderr or timings.  Text must match exactly up to runs of
white space; numbers are compared as numbers: an integer exactly, a decimal number to within
RTOL relative or one unit in its last printed digit, whichever is larger (a rounding flip).
A line that reports a timing (`TIMING`) is compared without its numbers.
"""
from __future__ import annotations

import argparse
import hashlib
import os
import re
import sys
from decimal import Decimal
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
SOURCES = sorted(HERE.glob("[0-9][0-9]_*.py"))
KERNEL = {"display_name": "Python 3", "language": "python", "name": "python3"}
INLINE = "module://matplotlib_inline.backend_inline"   # the committed notebooks show their plots
RTOL = 1e-6
NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")
TIMING = re.compile(r"\bCPU\b|\bwall[- ]?(?:clock|time)\b|\b\d+(?:\.\d*)?\s?(?:s|ms|µs|us|seconds)\b")


def _require():
    try:
        import jupytext  # noqa: F401
        import nbclient  # noqa: F401
    except ImportError as exc:
        raise SystemExit(f"executing the notebooks needs jupytext, nbclient and ipykernel: "
                         f"python -m pip install -e '.[notebooks]' ({exc})")


def execute(source: Path, timeout: int = 900):
    """The notebook of `source`, executed (a nbformat NotebookNode with outputs)."""
    import jupytext
    from nbclient import NotebookClient
    nb = jupytext.read(source)
    nb.metadata["kernelspec"] = dict(KERNEL)
    # The kernel starts in notebooks/: without the checkout first on its path it would import
    # whatever tracerdiff is installed (another checkout's, an editable install elsewhere).
    path = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = str(ROOT) + (os.pathsep + path if path else "")
    try:
        NotebookClient(nb, timeout=timeout, kernel_name="python3",
                       resources={"metadata": {"path": str(source.parent)}}).execute()
    finally:
        if path is None:
            os.environ.pop("PYTHONPATH")
        else:
            os.environ["PYTHONPATH"] = path
    seen = {}
    for cell in nb.cells:                          # run-specific metadata would make every run a diff
        cell.metadata.pop("execution", None)
        # jupytext gives new random cell ids on every read: ids from the cell's text instead
        key = hashlib.sha1(f"{cell.cell_type}\n{cell.source}".encode()).hexdigest()[:8]
        seen[key] = seen.get(key, 0) + 1
        cell["id"] = key if seen[key] == 1 else f"{key}-{seen[key]}"
        if cell.cell_type == "code":               # how the kernel chunks a stream is timing too
            merged = []
            for o in cell.outputs:
                if (merged and o.output_type == "stream" and merged[-1].output_type == "stream"
                        and merged[-1].name == o.name):
                    merged[-1].text += o.text
                else:
                    merged.append(o)
            cell.outputs = merged
    nb.metadata.pop("widgets", None)
    return nb


def code_cells(nb) -> list[str]:
    return [c.source for c in nb.cells if c.cell_type == "code"]


def text_outputs(nb) -> list[tuple[str, list[str]]]:
    """Per code cell: (its stdout, the texts of its results and displays), images left out."""
    cells = []
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        out, rich = [], []
        for o in cell.get("outputs", []):
            kind = o.get("output_type")
            if kind == "stream" and o.get("name") == "stdout":
                out.append(o.get("text", ""))
            elif kind in ("execute_result", "display_data"):
                data = o.get("data", {})
                for mime in ("text/latex", "text/markdown", "text/plain"):
                    if mime in data:
                        rich.append(f"[{mime}] " + "".join(data[mime]))
                        break
            elif kind == "error":
                rich.append(f"[error] {o.get('ename')}: {o.get('evalue')}")
        cells.append(("".join(out), rich))
    return cells


def _tokens(text: str):
    """The text split into (words, numbers) with white space runs collapsed; timing lines
    keep their words only."""
    words, numbers = [], []
    for line in text.splitlines():
        parts = NUMBER.split(line)
        words.append(" ".join(" ".join(parts).split()))
        if not TIMING.search(line):
            numbers.extend(NUMBER.findall(line))
    return words, numbers


def _same_number(committed: str, fresh: str, rtol: float) -> bool:
    a, b = Decimal(committed), Decimal(fresh)
    if not any(ch in committed + fresh for ch in ".eE"):
        return a == b
    unit = Decimal(10) ** max(a.as_tuple().exponent, b.as_tuple().exponent)
    return abs(a - b) <= max(Decimal(rtol) * abs(a), unit)


def _text_differences(committed: str, fresh: str, rtol: float) -> str | None:
    (w0, n0), (w1, n1) = _tokens(committed), _tokens(fresh)
    if w0 != w1 or len(n0) != len(n1):
        return "text differs"
    bad = [(a, b) for a, b in zip(n0, n1) if not _same_number(a, b, rtol)]
    if bad:
        shown = ", ".join(f"{a} -> {b}" for a, b in bad[:6])
        return f"{len(bad)} number(s) differ: {shown}" + (" …" if len(bad) > 6 else "")
    return None


def compare(committed, fresh, rtol: float = RTOL) -> list[str]:
    """What differs between the text outputs of two executions of the same notebook, one line
    per cell that differs (empty: they agree; see the module docstring for the rule)."""
    a, b = text_outputs(committed), text_outputs(fresh)
    if len(a) != len(b):
        return [f"{len(a)} code cells committed, {len(b)} executed"]
    problems = []
    for n, ((out0, rich0), (out1, rich1)) in enumerate(zip(a, b), start=1):
        why = _text_differences(out0, out1, rtol)
        if why:
            problems.append(f"code cell {n}, printed output: {why}\n"
                            + _excerpt(out0, out1))
        if len(rich0) != len(rich1):
            problems.append(f"code cell {n}: {len(rich0)} results/displays committed, {len(rich1)} executed")
            continue
        for k, (r0, r1) in enumerate(zip(rich0, rich1), start=1):
            why = _text_differences(r0, r1, rtol)
            if why:
                problems.append(f"code cell {n}, display {k}: {why}\n" + _excerpt(r0, r1))
    return problems


def _excerpt(committed: str, fresh: str, width: int = 160) -> str:
    """The first line that differs, committed and fresh."""
    for x, y in zip(committed.splitlines() + [""], fresh.splitlines() + [""]):
        if x != y:
            return f"    committed: {x[:width]}\n    executed:  {y[:width]}"
    return ""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python notebooks/execute.py", description=__doc__.splitlines()[0])
    ap.add_argument("only", nargs="*", help="notebook number prefixes (default: all)")
    ap.add_argument("--check", action="store_true",
                    help="execute and compare with the committed .ipynb; write nothing")
    a = ap.parse_args(argv)
    _require()
    import jupytext
    os.environ.setdefault("MPLBACKEND", INLINE)
    stale = 0
    for src in SOURCES:
        if a.only and not any(src.name.startswith(k) for k in a.only):
            continue
        print(f"executing {src.name} …", file=sys.stderr, flush=True)
        nb = execute(src)
        ipynb = src.with_suffix(".ipynb")
        if a.check:
            problems = compare(jupytext.read(ipynb), nb) if ipynb.exists() else [f"{ipynb.name} is missing"]
            for p in problems:
                print(f"  {ipynb.name}: {p}", file=sys.stderr)
            stale += bool(problems)
        else:
            jupytext.write(nb, ipynb)
            print(f"  wrote {ipynb.name}", file=sys.stderr)
    if stale:
        print(f"{stale} notebook(s) differ from a fresh execution: run `python notebooks/execute.py` "
              "and commit the .ipynb", file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())

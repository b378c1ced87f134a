"""Execute the derivation notebooks through a Jupyter kernel and write them as .ipynb.

The percent-format scripts `NN_*.py` are the source (paired with the .ipynb by jupytext:
`jupyter lab notebooks/` opens either as a notebook and keeps both in sync).  This script
runs each one top to bottom with nbclient and writes `NN_*.ipynb` with its outputs — the
derived expressions as math, the plots, the printed checks — which are committed so that a
reader sees them without running anything.  Needs the `notebooks` extra
(`pip install -e '.[notebooks]'`).

    python notebooks/execute.py            # all notebooks, full settings
    python notebooks/execute.py 02 05      # some of them
    python notebooks/execute.py --check    # execute in memory only, write nothing (what CI does)
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
SOURCES = sorted(HERE.glob("[0-9][0-9]_*.py"))
KERNEL = {"display_name": "Python 3", "language": "python", "name": "python3"}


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
    NotebookClient(nb, timeout=timeout, kernel_name="python3",
                   resources={"metadata": {"path": str(source.parent)}}).execute()
    for cell in nb.cells:                          # run-specific metadata would make every run a diff
        cell.metadata.pop("execution", None)
    nb.metadata.pop("widgets", None)
    return nb


def code_cells(nb) -> list[str]:
    return [c.source for c in nb.cells if c.cell_type == "code"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python notebooks/execute.py", description=__doc__.splitlines()[0])
    ap.add_argument("only", nargs="*", help="notebook number prefixes (default: all)")
    ap.add_argument("--check", action="store_true", help="execute only; write nothing")
    a = ap.parse_args(argv)
    _require()
    import jupytext
    os.environ.setdefault("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    for src in SOURCES:
        if a.only and not any(src.name.startswith(k) for k in a.only):
            continue
        print(f"executing {src.name} …", file=sys.stderr, flush=True)
        nb = execute(src)
        if not a.check:
            jupytext.write(nb, src.with_suffix(".ipynb"))
            print(f"  wrote {src.with_suffix('.ipynb').name}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The derivation notebooks run top to bottom through a Jupyter kernel (nbclient), and the
committed, executed .ipynb beside each percent-format source is of that source.

Their own asserts check their key results (a failing assert is a failing cell here)."""
import os
import sys
from pathlib import Path

import pytest

NB = Path(__file__).resolve().parent.parent / "notebooks"
sys.path.insert(0, str(NB))
import execute  # noqa: E402

jupytext = pytest.importorskip("jupytext")
pytest.importorskip("nbclient")

SOURCES = execute.SOURCES


def test_there_are_notebooks():
    assert len(SOURCES) >= 5


@pytest.mark.parametrize("src", SOURCES, ids=[p.stem for p in SOURCES])
def test_notebook_executes_in_a_kernel(src, monkeypatch):
    monkeypatch.setenv("TRACERDIFF_QUICK", "1")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    nb = execute.execute(src, timeout=600)
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.get("output_type") == "error"]
    assert not errors


@pytest.mark.parametrize("src", SOURCES, ids=[p.stem for p in SOURCES])
def test_committed_ipynb_is_the_executed_source(src):
    """The .ipynb has the source's code cells and every code cell has run (outputs present
    where the source prints or displays)."""
    ipynb = src.with_suffix(".ipynb")
    assert ipynb.exists(), f"run `python notebooks/execute.py` and commit {ipynb.name}"
    committed = jupytext.read(ipynb)
    assert execute.code_cells(committed) == execute.code_cells(jupytext.read(src))
    ran = [c for c in committed.cells if c.cell_type == "code"]
    assert all(c.get("execution_count") for c in ran)
    assert any(o.get("output_type") == "display_data" for c in ran for o in c.get("outputs", [])) \
        or "display(" not in src.read_text()

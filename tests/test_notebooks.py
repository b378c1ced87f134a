"""The derivation notebooks run top to bottom through a Jupyter kernel (nbclient), and the
committed, executed .ipynb beside each percent-format source is of that source and shows
what a fresh execution prints.

Their own asserts check their key results (a failing assert is a failing cell here).  The
comparison of outputs is `execute.compare`: printed text and the text of results and displays,
numbers to `execute.RTOL` relative or one unit in the last printed digit; images, stderr and
timing lines excluded."""
import sys
from pathlib import Path

import pytest

NB = Path(__file__).resolve().parent.parent / "notebooks"
sys.path.insert(0, str(NB))
import execute  # noqa: E402

jupytext = pytest.importorskip("jupytext")
pytest.importorskip("nbclient")
pytest.importorskip("matplotlib_inline")

SOURCES = execute.SOURCES


def test_there_are_notebooks():
    assert len(SOURCES) >= 5


@pytest.mark.parametrize("src", SOURCES, ids=[p.stem for p in SOURCES])
def test_notebook_executes_and_shows_what_it_prints_today(src, monkeypatch):
    """A fresh execution (full settings, plots inline as committed) has no error and the same
    text outputs as the committed .ipynb."""
    ipynb = src.with_suffix(".ipynb")
    assert ipynb.exists(), f"run `python notebooks/execute.py` and commit {ipynb.name}"
    monkeypatch.setenv("MPLBACKEND", execute.INLINE)
    monkeypatch.delenv("TRACERDIFF_QUICK", raising=False)
    nb = execute.execute(src, timeout=600)
    errors = [f"{o.get('ename')}: {o.get('evalue')}" for c in nb.cells if c.cell_type == "code"
              for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors, errors
    problems = execute.compare(jupytext.read(ipynb), nb)
    assert not problems, (f"{ipynb.name} is stale (run `python notebooks/execute.py "
                          f"{src.name[:2]}` and commit it):\n" + "\n".join(problems))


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


def _nb(*cells):
    nbformat = pytest.importorskip("nbformat")
    nb = nbformat.v4.new_notebook()
    for stdout, plain in cells:
        c = nbformat.v4.new_code_cell("pass")
        c.outputs = [nbformat.v4.new_output("stream", name="stdout", text=stdout)]
        if plain is not None:
            c.outputs.append(nbformat.v4.new_output("display_data", data={"text/plain": plain, "image/png": "AAAA"}))
        nb.cells.append(c)
    return nb


def test_compare_rule():
    """The rule the comparison states, on hand-made outputs: the two stale notebooks' kinds of
    change are caught, a rounding flip in the last printed digit, images and timings are not."""
    base = _nb(("auto D* = 0.256306 by exact\n", "<Figure size 500x340 with 1 Axes>"),
               ("a2 DSMC -0.00054 ± 0.00005\nCPU s per order: [0.01, 0.03]  total 8.1\n", None))
    same = _nb(("auto D* =  0.256307 by exact\n", "<Figure size 500x340 with 1 Axes>"),
               ("a2 DSMC -0.00054 ± 0.00004\nCPU s per order: [0.02, 0.05]  total 12.2\n", None))
    assert execute.compare(base, same) == []
    assert execute.compare(base, _nb(("auto D* = 0.256439 by exact\n", "<Figure size 500x340 with 1 Axes>"),
                                     ("a2 DSMC -0.00054 ± 0.00005\nCPU s per order: [0.01, 0.03]  total 8.1\n",
                                      None)))
    stale06 = _nb(("auto D* = 0.256306 by exact\n", "<Figure size 500x340 with 1 Axes>"),
                  ("a2 DSMC -0.00061 ± 0.00003\nCPU s per order: [0.01, 0.03]  total 8.1\n", None))
    assert [p.split(":")[0] for p in execute.compare(base, stale06)] == ["code cell 2, printed output"]
    assert execute.compare(base, _nb(("auto D* = 0.256306 by sonine\n", "<Figure size 500x340 with 1 Axes>"),
                                     ("a2 DSMC -0.00054 ± 0.00005\n", None)))   # words; a missing line
    assert execute.compare(base, _nb(("auto D* = 0.256306 by exact\n", None),
                                     ("a2 DSMC -0.00054 ± 0.00005\nCPU s per order: [0.01, 0.03]  total 8.1\n",
                                      None)))                                   # a display lost
    assert execute.compare(_nb(("order 8\n", None)), _nb(("order 9\n", None)))   # integers exactly
    assert not execute.compare(_nb(("D* = 0.20370762291336383\n", None)), _nb(("D* = 0.20370762291336399\n", None)))

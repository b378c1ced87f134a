"""The API reference (docs/api, Sphinx) is built from the numpydoc docstrings of the names in
`tracerdiff.__all__`: every public function documents its parameters and what it returns.

The build runs here, with warnings as errors, as the README says to run it by hand
(`python -m sphinx -W --keep-going -b html docs/api build/docs`, the `docs` extra, which the
`test` extra includes); the checks below hold the docstrings to the sections it needs."""
import doctest
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

import tracerdiff

docscrape = pytest.importorskip("numpydoc.docscrape")
DOCS = Path(__file__).resolve().parent.parent / "docs" / "api"
PUBLIC = [n for n in tracerdiff.__all__ if inspect.isfunction(getattr(tracerdiff, n))]
CLASSES = [n for n in tracerdiff.__all__ if inspect.isclass(getattr(tracerdiff, n))]


def test_api_reference_builds_with_warnings_as_errors(tmp_path):
    """Sphinx (autodoc, autosummary, numpydoc) over tracerdiff.__all__: a docstring that does not
    parse, a broken cross-reference or a name that cannot be imported fails the build."""
    pytest.importorskip("sphinx")
    out = tmp_path / "html"
    run = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
                          "-d", str(tmp_path / "doctrees"), str(DOCS), str(out)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    pages = {p.stem for p in (out / "_autogen" / "generated").glob("tracerdiff.*.html")}
    missing = {f"tracerdiff.{n}" for n in PUBLIC + CLASSES} - pages
    assert not missing, f"no page for {sorted(missing)}"


def test_the_check_sees_the_public_functions():
    assert {"temperature_ratio", "diffusion"} <= set(PUBLIC)


@pytest.mark.parametrize("name", PUBLIC)
def test_public_function_has_parameters_and_returns_sections(name):
    obj = getattr(tracerdiff, name)
    doc = docscrape.FunctionDoc(obj)
    assert doc["Summary"], f"{name}: no one-line summary"
    assert doc["Parameters"], f"{name}: no Parameters section"
    assert doc["Returns"], f"{name}: no Returns section"
    # numpydoc allows "x, y : float" for several parameters at once
    documented = {n.strip().lstrip("*") for p in doc["Parameters"] for n in p.name.split(",")}
    signature = set(inspect.signature(obj).parameters)
    assert signature <= documented, f"{name}: parameters not documented: {sorted(signature - documented)}"
    assert documented <= signature, f"{name}: documented but not parameters: {sorted(documented - signature)}"


@pytest.mark.parametrize("name", CLASSES)
def test_public_class_documents_its_attributes(name):
    obj = getattr(tracerdiff, name)
    doc = docscrape.ClassDoc(obj, config={"show_class_members": False})
    assert doc["Summary"], f"{name}: no one-line summary"
    assert doc["Attributes"] or doc["Parameters"], f"{name}: no Attributes (or Parameters) section"


@pytest.mark.parametrize("name", PUBLIC)
def test_docstring_examples_run(name):
    """The Examples of every public function are doctests: what the reference page shows is what
    the function prints (its numbers are the closed forms named beside them)."""
    obj = getattr(tracerdiff, name)
    finder = doctest.DocTestFinder(recurse=False)
    tests = finder.find(obj, name, globs={})
    assert tests and tests[0].examples, f"{name}: no Examples"
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    out = []
    for t in tests:
        runner.run(t, out=out.append)
    assert runner.failures == 0, "".join(out)

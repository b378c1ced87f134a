"""The API reference (docs/api, Sphinx) is built from the numpydoc docstrings of the names in
`tracerdiff.__all__`: every public function documents its parameters and what it returns.

The Sphinx build itself runs in CI (`.ci/run`: `python -m sphinx -W --keep-going -b html
docs/api build/docs`); this checks the sections the reference needs."""
import inspect

import pytest

import tracerdiff

docscrape = pytest.importorskip("numpydoc.docscrape")

PUBLIC = [n for n in tracerdiff.__all__ if inspect.isfunction(getattr(tracerdiff, n))]
CLASSES = [n for n in tracerdiff.__all__ if inspect.isclass(getattr(tracerdiff, n))]
CONVERTING = pytest.mark.xfail(reason="docstrings being converted to numpydoc by the lead "
                                      "(remove this mark when they are)", strict=False)


def test_the_check_sees_the_public_functions():
    assert {"temperature_ratio", "diffusion"} <= set(PUBLIC)


@CONVERTING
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


@CONVERTING
@pytest.mark.parametrize("name", CLASSES)
def test_public_class_documents_its_attributes(name):
    obj = getattr(tracerdiff, name)
    doc = docscrape.ClassDoc(obj, config={"show_class_members": False})
    assert doc["Summary"], f"{name}: no one-line summary"
    assert doc["Attributes"] or doc["Parameters"], f"{name}: no Attributes (or Parameters) section"

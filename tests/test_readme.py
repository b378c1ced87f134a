"""The README's `>>>` examples are doctests: they run as `python -m doctest -o ELLIPSIS -o
NORMALIZE_WHITESPACE README.md` runs them (the whole file, one namespace, top to bottom) and
print what the README says.

Here the README is held to what the code prints; what the printed numbers are worth is settled
elsewhere, and was checked against independent evaluations when they were written (20 Dec):
γ and D*[1] at α = 0.9, μ = 2, ω = 1 against the paper's printed (c10), (c11), (b1), (3.20)
(derive/paper.py) solved in mpmath at 30 digits; D*[2] there and D*[4], D*[10] at α = 0.9,
μ = ω = 1 against derive/reference/mpsonine.py at 40 digits (to every printed digit); the
elastic D*[1] and D[2]/D[1] against (3.22) and (3.23), printed beside them in the README; the
order-5 HCS γ, c1 = 2 b2, c2 = 2 a2 at α = 0.7, μ = 1/8, ω = 1/2 against the 30-digit solution
of the moment equations of tests/test_hcs_sonine.py; D*[6] on that reference state and the
exact solver's D* at α = 0.7, μ = 12 against DSMC (docs/data/validation), within its error.
The tests of those references are test_generated, test_galerkin, test_hcs_sonine, test_exact.

Outputs are printed through float()/format, so NumPy's scalar repr (np.float64(…) in 2.x)
never appears in them (checked below).
"""
import doctest
import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parent.parent / "README.md"
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def _fences(text):
    """(language, body) of every fenced block."""
    return re.findall(r"^```(\w*)\n(.*?)^```", text, flags=re.S | re.M)


def test_readme_has_examples_and_they_are_python_blocks():
    text = README.read_text(encoding="utf-8")
    blocks = [(lang, body) for lang, body in _fences(text) if ">>>" in body]
    assert len(blocks) >= 3
    assert all(lang == "python" for lang, _ in blocks), "a >>> example outside a ```python block"
    outside = re.sub(r"^```\w*\n.*?^```", "", text, flags=re.S | re.M)
    assert ">>> " not in outside, "a >>> example outside a fenced block"


def test_readme_examples_pass_as_doctests():
    text = README.read_text(encoding="utf-8")
    test = doctest.DocTestParser().get_doctest(text, {"__name__": "README"}, "README.md", str(README), 0)
    assert len(test.examples) >= 15
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    out = []
    result = runner.run(test, out=out.append)
    assert result.failed == 0, "".join(out)


def test_no_expected_output_runs_into_a_fence():
    """An output line followed directly by ``` would make the fence part of the expected text
    (`python -m doctest README.md` then fails): a blank line must close every output."""
    text = README.read_text(encoding="utf-8")
    test = doctest.DocTestParser().get_doctest(text, {}, "README.md", str(README), 0)
    bad = [ex.source.strip() for ex in test.examples if "```" in ex.want]
    assert not bad, bad


@pytest.mark.parametrize("numpy_repr", ["np.float64(", "np.int16(", "array("])
def test_outputs_do_not_depend_on_the_numpy_repr(numpy_repr):
    """NumPy 2 prints scalars as np.float64(…), NumPy 1 as the bare number: print() or float()
    in the example, never the repr."""
    text = README.read_text(encoding="utf-8")
    test = doctest.DocTestParser().get_doctest(text, {}, "README.md", str(README), 0)
    assert not [ex.want for ex in test.examples if numpy_repr in ex.want]


def test_ci_runs_the_readme_set_up_commands():
    """.ci/run runs the README's two set-up commands verbatim (comments apart)."""
    text = README.read_text(encoding="utf-8")
    setup = text[text.index("## Set-up"):]
    block = _fences(setup)[0][1]
    commands = [line.split("#")[0].strip() for line in block.splitlines() if line.strip()]
    assert len(commands) == 2
    ci = (README.parent / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    for cmd in commands:
        assert cmd in [line.strip() for line in ci], cmd

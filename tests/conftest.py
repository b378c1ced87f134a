"""Shared test fixtures: `report`, a place for the accuracy figures a test measured.

A test that measures a number (an error against mpmath, a deviation from an exact sequence)
asserts its bound and may also record the figure in `report`; the figures are printed once
in the terminal summary (`pytest -q` shows them), so nothing that only prints is a test.
"""
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:           # the checkout's scripts (paper/, benchmarks/) import from here
    sys.path.insert(0, str(ROOT))

_REPORT = {}


def record(module, key, value):
    """Record a measured figure from outside a test function (a module fixture's teardown)."""
    _REPORT.setdefault(module, {})[key] = value


@pytest.fixture
def no_exact_table(monkeypatch):
    """order="auto" without its first rung, the exact table (solvers/exact_table.py): for the tests
    of the Sonine ladder and of the solver behind it, which the table would answer for."""
    from tracerdiff.solvers import exact_table
    monkeypatch.setattr(exact_table, "_TABLE", False)


@pytest.fixture
def report(request):
    """dict-like: report[key] = value records a measured figure under the test's module."""
    class _Section(dict):
        def __setitem__(self, key, value):
            _REPORT.setdefault(request.module.__name__, {})[key] = value
    return _Section()


def pytest_terminal_summary(terminalreporter):
    if not _REPORT:
        return
    terminalreporter.section("measured accuracy (recorded by the tests that assert it)")
    for module, rows in sorted(_REPORT.items()):
        terminalreporter.write_line(f"[{module}]")
        for k, v in rows.items():
            terminalreporter.write_line(f"  {k}: {v}")

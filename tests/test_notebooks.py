"""The derivation notebooks (plain-text percent format, open them with jupytext or any
editor) run headless from top to bottom; their own asserts check their key results."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).parent.parent / "notebooks").glob("[0-9][0-9]_*.py"))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs(path):
    env = dict(os.environ, MPLBACKEND="Agg", TRACERDIFF_QUICK="1")
    r = subprocess.run([sys.executable, str(path)], cwd=path.parent, env=env,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-4000:]

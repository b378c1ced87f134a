"""The four command lines as a user meets them: `--version`, an unknown `--only` name, `--json -`,
and `python -m dsmc.validation --table --data DIR` run outside the checkout."""
import json
import os
import shutil
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ENV = dict(os.environ, PYTHONPATH=str(ROOT), MPLBACKEND="Agg")   # the worktree's code, whatever is installed


def _run(args, cwd, **kw):
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True, cwd=cwd, env=ENV,
                          timeout=600, **kw)


def _installed_version():
    try:
        return metadata.version("tracerdiff")
    except metadata.PackageNotFoundError:
        return "0+unknown"


@pytest.mark.parametrize("module", ["derive", "dsmc", "dsmc.validation", "paper.figures"])
def test_version(module, tmp_path):
    """--version prints the program and the distribution's version (its metadata) and exits 0."""
    p = _run([module, "--version"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    first = p.stdout.split()
    assert first[:3] == ["python", "-m", module]
    assert first[3] == _installed_version()


@pytest.mark.parametrize("module, name", [("paper.figures", "fig99"), ("paper.campaign", "fig99"),
                                          ("dsmc.validation", "no_such_point")])
def test_unknown_only_exits_2_with_one_line(module, name, tmp_path):
    p = _run([module, "--only", name, "--out", str(tmp_path / "out")], cwd=tmp_path)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0] and "error" in lines[0], p.stderr
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())   # nothing written


def test_dsmc_json_dash_writes_stdout(tmp_path):
    """`--json -`: the result object on standard output (parseable as a whole), no file named '-'."""
    p = _run(["dsmc", "--mu", "2", "--omega", "1", "--alpha", "0.9", "--gas", "2000", "--impurities", "1000",
              "--replicas", "1", "--relax", "10", "--measure", "30", "--workers", "1", "--quiet",
              "--dir", str(tmp_path / "runs"), "--json", "-"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert 0.5 < d["gamma"] < 2.0
    assert "D/D0[1]" in p.stderr                    # the summary went to standard error
    assert not (tmp_path / "-").exists()


def test_validation_table_outside_the_checkout(tmp_path):
    """--table --data DIR from a folder that is not the checkout: TABLE.md in DIR, its row carrying
    the DSMC γ of the point file; an empty DIR gives a one-line error and exit 2."""
    name = "equal_mu1_om1_a0.9"
    data = tmp_path / "data"
    data.mkdir()
    shutil.copy(ROOT / "docs" / "data" / "validation" / f"{name}.json", data)
    rec = json.loads((data / f"{name}.json").read_text())
    p = _run(["dsmc.validation", "--table", "--data", str(data)], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    row = next(line for line in (data / "TABLE.md").read_text().splitlines() if line.startswith(f"| {name} |"))
    assert f"{rec['gamma']:.5f} ± {rec['gamma_err']:.5f}" in row
    empty = tmp_path / "empty"
    empty.mkdir()
    p = _run(["dsmc.validation", "--table", "--data", str(empty)], cwd=tmp_path)
    assert p.returncode == 2
    assert len(p.stderr.strip().splitlines()) == 1 and "--data" in p.stderr and "Traceback" not in p.stderr

"""python -m paper.figures: nine PNG + CSV pairs from committed data, theory columns = generated."""
import csv
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import tracerdiff as td

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def figdir(tmp_path_factory):
    out = tmp_path_factory.mktemp("figs")
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, "-m", "paper.figures", "--out", str(out)], cwd=ROOT, env=env,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-3000:]
    return out


def rows(figdir, name):
    with open(figdir / f"{name}.csv") as fh:
        return list(csv.DictReader(fh))


def theory(rs, series):
    sel = [r for r in rs if r["kind"] == "theory" and r["series"] == series]
    assert sel, series
    return sel


def test_nine_figures(figdir):
    for i in range(1, 10):
        png, csv_ = figdir / f"fig{i}.png", figdir / f"fig{i}.csv"
        assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"
        assert len(rows(figdir, f"fig{i}")) > 5


def _check(sel, fn, k=(0, 7, -1)):
    for i in k:
        r = sel[i]
        want = float(fn(float(r["alpha"]), float(r["mu"]), float(r["omega"]), float(r["phi"])))
        assert np.isclose(float(r["y"]), want, rtol=1e-8), r


def test_theory_values(figdir):
    _check(theory(rows(figdir, "fig1"), "theory μ=2, ω=1"), lambda a, m, w, p: td.temperature_ratio(a, m, w))
    _check(theory(rows(figdir, "fig2"), "(a) μ=1/8, ω=1/2"), lambda a, m, w, p: td.Lambda(a, m, w))
    f4 = rows(figdir, "fig4")
    _check(theory(f4, "D[1]/D0[1] (first Sonine)"), lambda a, m, w, p: td.diffusion_ratio(a, m, w, order=1))
    _check(theory(f4, "D[2]/D0[1] (second Sonine)"), lambda a, m, w, p: td.diffusion_ratio(a, m, w, order=2))
    _check(theory(f4, "D[2]/D0[1] with c1 = c2 = 0"),
           lambda a, m, w, p: td.diffusion_ratio(a, m, w, order=2, sonine_corrections=False))
    _check(theory(rows(figdir, "fig5"), "D[2]/D0[1]"), lambda a, m, w, p: td.diffusion_ratio(a, m, w))
    _check(theory(rows(figdir, "fig6"), "D[1]/D0[1]"), lambda a, m, w, p: td.diffusion_ratio(a, m, w, order=1))
    f7 = rows(figdir, "fig7")
    _check(theory(f7, "D[2](α)/D[2](1)"), lambda a, m, w, p: td.diffusion_ratio(a, m, w, reference="elastic"))
    _check(theory(f7, "D[1](α)/D[1](1) with T1 = T (γ = 1)"),
           lambda a, m, w, p: td.diffusion_ratio(a, m, w, order=1, reference="elastic", equipartition=True))
    _check(theory(rows(figdir, "fig9"), "D[1](α)/D[1](1)"),
           lambda a, m, w, p: td.diffusion_ratio(a, m, w, order=1, phi=p, reference="elastic"))


def test_dsmc_symbols_are_the_committed_data(figdir):
    import json
    from paper import campaign
    f1 = [r for r in rows(figdir, "fig1") if r["kind"] == "dsmc"]
    for r in f1:
        d = campaign.load(float(r["mu"]), float(r["omega"]), float(r["alpha"]))
        assert np.isclose(float(r["y"]), d["gamma"]) and np.isclose(float(r["y_err"]), d["gamma_err"])
    f7 = [r for r in rows(figdir, "fig7") if r["kind"] == "dsmc"]
    for r in f7:
        d, ref = campaign.load(8, 2, float(r["alpha"])), campaign.load(8, 2, 1.0)
        assert np.isclose(float(r["y"]), d["D_star"] / ref["D_star"])


def test_missing_data_is_said(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    empty = tmp_path / "nodata"
    empty.mkdir()
    r = subprocess.run([sys.executable, "-m", "paper.figures", "--out", str(tmp_path), "--data", str(empty),
                        "--only", "fig8"], cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-3000:]
    rs = rows(tmp_path, "fig8")
    assert rs and not [x for x in rs if x["kind"] == "dsmc"]
    assert len([x for x in rs if x["kind"] == "missing"]) == 6
    assert not list(empty.iterdir())          # nothing simulated, nothing written into the data dir

"""python -m paper.figures: nine PNG + CSV pairs (and Figs. 1, 8 for hard disks) from committed data,
theory columns = generated."""
import csv
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import tracerdiff as td

ROOT = Path(__file__).resolve().parent.parent


def _ratio(*args, **kw):
    """diffusion_ratio as the figures plot it: the truncated values, no accuracy flag."""
    return td.diffusion_ratio(*args, check_accuracy=False, **kw)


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
    _check(theory(f4, "D[1]/D0[1] (first Sonine)"), lambda a, m, w, p: _ratio(a, m, w, order=1))
    _check(theory(f4, "D[2]/D0[1] (second Sonine)"), lambda a, m, w, p: _ratio(a, m, w, order=2))
    _check(theory(f4, "D[2]/D0[1] with c1 = c2 = 0"),
           lambda a, m, w, p: _ratio(a, m, w, order=2, sonine_corrections=False))
    _check(theory(rows(figdir, "fig5"), "D[2]/D0[1]"), lambda a, m, w, p: _ratio(a, m, w))
    _check(theory(rows(figdir, "fig6"), "D[1]/D0[1]"), lambda a, m, w, p: _ratio(a, m, w, order=1))
    f7 = rows(figdir, "fig7")
    _check(theory(f7, "D[2](α)/D[2](1)"), lambda a, m, w, p: _ratio(a, m, w, reference="elastic"))
    _check(theory(f7, "D[1](α)/D[1](1) with T1 = T (γ = 1)"),
           lambda a, m, w, p: _ratio(a, m, w, order=1, reference="elastic", equipartition=True))
    _check(theory(rows(figdir, "fig9"), "D[1](α)/D[1](1)"),
           lambda a, m, w, p: _ratio(a, m, w, order=1, phi=p, reference="elastic"))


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


# --- Figs. 1 and 8 for hard disks (d = 2) beside spheres -----------------------------------------

def test_disk_figures_written(figdir):
    for name in ("fig1_disks", "fig8_disks"):
        png = figdir / f"{name}.png"
        assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"
        assert len(rows(figdir, name)) > 5


def test_disk_figures_are_one_at_alpha_one(figdir):
    # Closed forms at α = 1: the HCS is equipartition (γ = 1), and D(α)/D(1) is 1 by definition.
    f1, f8 = rows(figdir, "fig1_disks"), rows(figdir, "fig8_disks")
    series1 = [f"{k} μ={m}, ω={w}" for k in ("disks", "spheres") for m, w in (("2", "1"), ("0.25", "0.5"))]
    series8 = [f"{k} D[{n}](α)/D[{n}](1)" for k in ("disks", "spheres") for n in (1, 2)]
    for rs, names in ((f1, series1), (f8, series8)):
        for s in names:
            last = theory(rs, s)[-1]
            assert float(last["alpha"]) == 1.0 and float(last["y"]) == pytest.approx(1.0, abs=1e-12), s


def test_disk_figure_theory_values(figdir):
    f1, f8 = rows(figdir, "fig1_disks"), rows(figdir, "fig8_disks")
    _check(theory(f1, "disks μ=0.25, ω=0.5"), lambda a, m, w, p: td.temperature_ratio(a, m, w, dim=2))
    _check(theory(f1, "spheres μ=2, ω=1"), lambda a, m, w, p: td.temperature_ratio(a, m, w))
    _check(theory(f8, "disks D[2](α)/D[2](1)"),
           lambda a, m, w, p: _ratio(a, m, w, reference="elastic", dim=2))
    _check(theory(f8, "spheres D[1](α)/D[1](1)"),
           lambda a, m, w, p: _ratio(a, m, w, order=1, reference="elastic"))
    # disks and spheres differ away from α = 1 (the figure is not one curve drawn twice)
    d1, s1 = theory(f1, "disks μ=0.25, ω=0.5")[0], theory(f1, "spheres μ=0.25, ω=0.5")[0]
    assert abs(float(d1["y"]) - float(s1["y"])) > 0.05


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("mu, omega", [(1.0, 1.0), (0.125, 0.5), (4.0, 2.0)])
def test_elastic_first_sonine_closed_form(dim, mu, omega):
    # The elastic D*[1] that normalises Fig. 8 for disks: D[1] = T/(m1 ν_D) with the d-dimensional
    # collision integral, D* = d Γ(d/2)/(8 π^{(d−1)/2}) (σ2/σ12)^{d−1} √((1+μ)/μ); at μ = ω = 1,
    # d = 2 this is 1/(2√(2π)) (self-diffusion of disks), d = 3: 3/(16√π)·√2.
    want = (dim * math.gamma(dim / 2) / (8 * math.pi ** ((dim - 1) / 2)) * (2 / (1 + omega)) ** (dim - 1)
            * math.sqrt((1 + mu) / mu))
    # the closed form itself: D[1] of a light impurity (μ = 1/8) is flagged by the default accuracy check
    assert float(td.diffusion(1.0, mu, omega, order=1, dim=dim, check_accuracy=False)) == pytest.approx(want, rel=1e-12)
    if dim == 2 and mu == 1.0:
        assert want == pytest.approx(1 / (2 * math.sqrt(2 * math.pi)), rel=1e-14)


def test_disk_dsmc_symbols_are_the_validation_set(figdir):
    files = [json.loads(f.read_text()) for f in (ROOT / "docs" / "data" / "validation_2d").glob("*.json")]
    by_point = {(d["alpha"], d["mu"], d["omega"]): d for d in files if d.get("kind") == "normal"}
    f1 = [r for r in rows(figdir, "fig1_disks") if r["kind"] == "dsmc"]
    f8 = [r for r in rows(figdir, "fig8_disks") if r["kind"] == "dsmc"]
    assert len(f1) >= 1 and len(f8) >= 2
    for r in f1 + f8:
        a, m, w = float(r["alpha"]), float(r["mu"]), float(r["omega"])
        d = by_point[(a, m, w)]
        assert d["dim"] == 2
        if r in f1:
            assert np.isclose(float(r["y"]), d["gamma"]) and np.isclose(float(r["y_err"]), d["gamma_err"])
        else:
            ref = float(td.diffusion(1.0, m, w, order=2, dim=2))
            assert np.isclose(float(r["y"]), d["D_star"] / ref)
            assert np.isclose(float(r["y_err"]), d["D_star_err"] / ref)

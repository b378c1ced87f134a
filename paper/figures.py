"""Figs. 1–9 of Garzó & Montanero from `tracerdiff` and the committed DSMC data.

    MPLBACKEND=Agg python -m paper.figures [--rerun] [--out DIR] [--data DIR]

writes ``docs/figures/figN.png`` and beside each ``figN.csv`` holding every plotted number:

    series, kind, mu, omega, alpha, phi, x, y, y_err

kind is ``theory`` (a line), ``dsmc`` (a symbol, y_err its standard error) or ``missing``
(a DSMC file the figure wanted and did not find; also said in its title); x is the
abscissa of the figure (α, μ, ω or τ) and mu, omega, alpha, phi the full parameter point.

Theory: `tracerdiff` — D[1] dashed, D[2] solid; Fig. 4 dotted = D[2] with c1 = c2 = 0
(``sonine_corrections=False``); Fig. 7 dotted = D[1] with T1 = T (``equipartition=True``);
Figs. 7–9 are D(α)/D(1) with D(1) the elastic value in the same approximation
(``reference="elastic"``), the DSMC points D(α)/D(1) with D(1) the α = 1 run, error bars
combining both standard errors (independent seeds).  D0[1] is the *derived* elastic first
Sonine value: the printed (3.22)/(3.28c) has m1 where √(m1 m2) belongs (see
``generated/paper_check.json``), so D/D0[1] = (16√π/3)(σ12/σ2)² √μ12 D*.

Data are only read (``docs/data``, written by ``python -m paper.campaign``); a missing file
is named in the figure's legend/title and left out — nothing is simulated unless
``--rerun`` is given, which runs (or resumes) the campaign for the figures asked for first.

``fig1_disks``, ``fig8_disks``: Figs. 1 and 8 for hard disks (``dim=2``, solid) beside spheres
(dashed / grey), with the 2-D DSMC points of ``docs/data/validation_2d`` (``python -m
dsmc.validation --dim 2``) at the same (μ, ω).  That set has no α = 1 run, so in Fig. 8 the DSMC
D*(α) is divided by the theory's elastic D*[2](1) (its legend says so); ``--rerun`` does not
touch it.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys
from pathlib import Path

import numpy as np

from dsmc.estimates import DILUTE_COLLISION_RATE

os.environ.setdefault("MPLBACKEND", "Agg")

import tracerdiff as td  # noqa: E402

from . import campaign  # noqa: E402
from . import ratio  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "figures"
COLL_PER_TAU = DILUTE_COLLISION_RATE   # gas collisions per particle per unit τ (dilute Maxwellian)
D01_NOTE = "D0[1]: derived (√(m1m2) form; printed (3.22) has m1)"
FIELDS = ["series", "kind", "mu", "omega", "alpha", "phi", "x", "y", "y_err"]


def _f(v):
    return "nan" if v is None or not math.isfinite(float(v)) else f"{float(v):.10g}"


class Fig:
    """Collects rows for the CSV while plotting."""

    def __init__(self, name, data_dir):
        import matplotlib.pyplot as plt
        self.name, self.data_dir = name, Path(data_dir)
        self.fig, self.ax = plt.subplots(figsize=(6.4, 4.8), dpi=110)
        self.rows = []
        self.missing = []

    def theory(self, label, x, y, pts, style="-", color="k", lw=1.6):
        x, y = np.asarray(x, float), np.asarray(y, float)
        self.ax.plot(x, y, style, color=color, lw=lw, label=label)
        for xi, yi, p in zip(x, y, pts):
            self.rows.append([label, "theory", *map(_f, p), _f(xi), _f(yi), ""])

    def dsmc(self, label, x, y, err, pts, marker="o", color="k", filled=True):
        x, y, err = (np.asarray(v, float) for v in (x, y, err))
        if len(x):
            self.ax.errorbar(x, y, yerr=np.where(np.isfinite(err), err, 0.0), fmt=marker, color=color,
                             mfc=color if filled else "white", mec=color, ms=6, capsize=3, lw=1.0,
                             label=label, zorder=5)
        for xi, yi, ei, p in zip(x, y, err, pts):
            self.rows.append([label, "dsmc", *map(_f, p), _f(xi), _f(yi), _f(ei)])

    def load(self, mu, om, a, phi=0.0):
        d = campaign.load(mu, om, a, phi, self.data_dir)
        if d is None:
            self.missing.append(campaign.data_file(mu, om, a, phi, self.data_dir).name)
        return d

    def finish(self, out, title, xlabel, ylabel, caption, legend_loc="best"):
        ax = self.ax
        if self.missing:
            n = len(self.missing)
            title += f"\nDSMC DATA MISSING for {n} point(s) — not simulated, not shown"
            ax.plot([], [], " ", label=f"missing: {self.missing[0]}" + (f" (+{n - 1})" if n > 1 else ""))
        ax.set_title(title, fontsize=9.5)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc=legend_loc, framealpha=0.9)
        self.fig.text(0.01, 0.005, caption, fontsize=7, color="0.3", ha="left", va="bottom", wrap=True)
        self.fig.tight_layout(rect=(0, 0.05, 1, 1))
        for m in self.missing:
            self.rows.append([f"DSMC missing: {m}", "missing", "nan", "nan", "nan", "nan", "nan", "nan", ""])
        out = Path(out)
        self.fig.savefig(out / f"{self.name}.png")
        import matplotlib.pyplot as plt
        plt.close(self.fig)
        with open(out / f"{self.name}.csv", "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(FIELDS)
            w.writerows(self.rows)


AL = np.round(np.linspace(0.5, 1.0, 51), 4)


# ------------------------------------------------------------------------------ figures
def fig1(out, data):
    F = Fig("fig1", data)
    for (mu, om), filled, c in (((2.0, 1.0), False, "C0"), ((0.25, 0.5), True, "C3")):
        F.theory(f"theory μ={mu:g}, ω={om:g}", AL, td.temperature_ratio(AL, mu, om),
                 [(mu, om, a, 0) for a in AL], color=c)
        xs, ys, es, ps = [], [], [], []
        for a in campaign.ALPHAS:
            d = F.load(mu, om, a)
            if d:
                xs.append(a), ys.append(d["gamma"]), es.append(d["gamma_err"]), ps.append((mu, om, a, 0))
        F.dsmc(f"DSMC μ={mu:g}, ω={om:g}", xs, ys, es, ps, color=c, filled=filled)
    F.ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    F.finish(out, "Fig. 1  temperature ratio γ = T1/T in the HCS (α12 = α22 = α)", "α", "γ = T1/T",
             "Lines: tracerdiff.temperature_ratio ((c10)-(c11), c2 of (2.15)). Symbols: DSMC, ± 1 s.e. over replicas.")


def fig2(out, data):
    F = Fig("fig2", data)
    for (mu, om, lab), c in zip(((0.125, 0.5, "(a) μ=1/8, ω=1/2"), (125 / 64, 1.25, "(b) μ=125/64, ω=5/4"),
                                 (8.0, 2.0, "(c) μ=8, ω=2")), ("C3", "C2", "C0")):
        F.theory(lab, AL, td.Lambda(AL, mu, om), [(mu, om, a, 0) for a in AL], color=c)
    F.ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    F.finish(out, "Fig. 2  Λ = D[2]/D[1] (3.19), μ = ω³ (theory only)", "α", "Λ = D[2]/D[1]",
             "tracerdiff.Lambda; ν_c*, ν_d* from the derivation ((b4), (b5) are misprinted; see paper_check.json).")


def fig3(out, data):
    from .paper_numbers import plateau_entry
    F = Fig("fig3", data)
    ax = F.ax
    entries = []
    for a, c in zip((0.7, 0.8, 0.9), ("C3", "C2", "C0")):
        p = (2.0, 1.0, a, 0.0)
        d = F.load(*p[:3])
        sfile = campaign.series_file(2.0, 1.0, a, data)
        if d and sfile.exists():
            rows = list(csv.DictReader(open(sfile)))
            t = np.array([float(r["tau"]) for r in rows])
            y = np.array([float(r["D_over_D01"]) for r in rows])
            e = np.array([float(r["D_over_D01_err"]) for r in rows])
            ax.fill_between(t, y - e, y + e, color=c, alpha=0.25, lw=0)
            ax.plot(t, y, "-", color=c, lw=1.0, label=f"DSMC α={a:g} (±1 s.e. band)")
            for ti, yi, ei in zip(t, y, e):
                F.rows.append([f"DSMC D(τ)/D0[1] α={a:g}", "dsmc", *map(_f, p), _f(ti), _f(yi), _f(ei)])
            ax.axhspan(d["D_over_D01"] - d["D_over_D01_err"], d["D_over_D01"] + d["D_over_D01_err"],
                       color=c, alpha=0.15)
            F.rows.append([f"DSMC plateau α={a:g}", "dsmc", *map(_f, p), "nan", _f(d["D_over_D01"]),
                           _f(d["D_over_D01_err"])])
            te = plateau_entry(t, y, e, d["D_over_D01"], d["D_over_D01_err"])
            if te is not None:
                ax.axvline(te, color=c, ls=":", lw=1.0)
                entries.append(f"α={a:g}: τ≈{te:.2f}")
        elif d and not sfile.exists():
            F.missing.append(sfile.name)
        tmax = float(t.max()) if d and sfile.exists() else 10.0
        xs = np.array([0.0, tmax])
        v2 = float(ratio(a, 2, 1, order=2))
        v1 = float(ratio(a, 2, 1, order=1))
        F.theory(f"_D[2]/D0[1] α={a:g}", xs, [v2, v2], [p, p], color=c, lw=1.2)
        F.theory(f"_D[1]/D0[1] α={a:g}", xs, [v1, v1], [p, p], style="--", color=c, lw=1.0)
    ax.plot([], [], "-", color="k", lw=1.2, label="D[2]/D0[1] (theory)")
    ax.plot([], [], "--", color="k", lw=1.0, label="D[1]/D0[1] (theory)")
    ax.set_xlim(0, None)
    sec = ax.secondary_xaxis("top", functions=(lambda t: t * COLL_PER_TAU, lambda c: c / COLL_PER_TAU))
    sec.set_xlabel("collisions per gas particle (= 2√(2π) τ)", fontsize=8)
    F.rows = [[s.lstrip("_"), *r] for s, *r in F.rows]
    F.finish(out, "Fig. 3  D(τ)/D0[1] by (3.28b), μ=2, ω=1 (α = 0.7, 0.8, 0.9)\n"
             + ("plateau entry (dotted, within 3 s.e.): " + ", ".join(entries) if entries else ""),
             "τ (3.24) from the start of the measurement window", "D(τ)/D0[1]",
             f"Shaded bands: DSMC ± 1 s.e.; horizontal bands: plateau average. Lines: D[2] solid, D[1] dashed. {D01_NOTE}.",
             legend_loc="lower right")


def _d_over_d01(F, pts, xkey, label, color, marker="o"):
    xs, ys, es, ps = [], [], [], []
    for p in pts:
        d = F.load(*p)
        if d and d.get("D_over_D01") is not None:
            xs.append(p[xkey]), ys.append(d["D_over_D01"]), es.append(d["D_over_D01_err"]), ps.append(p)
    F.dsmc(label, xs, ys, es, ps, color=color, marker=marker)


def fig4(out, data):
    F = Fig("fig4", data)
    pts = [(1, 1, a, 0) for a in AL]
    F.theory("D[1]/D0[1] (first Sonine)", AL, ratio(AL, 1, 1, order=1), pts, style="--")
    F.theory("D[2]/D0[1] (second Sonine)", AL, ratio(AL, 1, 1, order=2), pts)
    F.theory("D[2]/D0[1] with c1 = c2 = 0", AL, ratio(AL, 1, 1, order=2, sonine_corrections=False),
             pts, style=":", lw=2.0)
    _d_over_d01(F, [(1.0, 1.0, a, 0.0) for a in campaign.ALPHAS], 2, "DSMC", "C3")
    F.finish(out, "Fig. 4  self-diffusion D/D0[1], μ = ω = 1", "α", "D/D0[1]",
             f"{D01_NOTE}; at μ=1 the printed and derived D0[1] coincide.")


def fig5(out, data):
    F = Fig("fig5", data)
    mus = np.round(np.geomspace(0.2, 5.0, 61), 6)
    pts = [(m, 1, 0.7, 0) for m in mus]
    F.theory("D[1]/D0[1]", mus, ratio(0.7, mus, 1, order=1), pts, style="--")
    F.theory("D[2]/D0[1]", mus, ratio(0.7, mus, 1, order=2), pts)
    _d_over_d01(F, [tuple(map(float, p)) for p in campaign.figure_points()["fig5"]], 0, "DSMC", "C3")
    F.ax.set_xscale("log")
    F.ax.set_xticks([0.25, 0.5, 1, 2, 4])
    F.ax.set_xticklabels(["1/4", "1/2", "1", "2", "4"])
    from matplotlib.ticker import NullFormatter
    F.ax.xaxis.set_minor_formatter(NullFormatter())
    F.finish(out, f"Fig. 5  D/D0[1] vs mass ratio, α = 0.7, ω = 1\n{D01_NOTE}", "μ = m1/m2", "D/D0[1]",
             "Printed (3.28c) prefactor μ12/√μ21 = √μ × the derived √μ12 (equal only at μ = 1). Symbols: DSMC ± 1 s.e.")


def fig6(out, data):
    F = Fig("fig6", data)
    oms = np.round(np.linspace(0.3, 2.2, 58), 6)
    pts = [(0.25, w, 0.7, 0) for w in oms]
    F.theory("D[1]/D0[1]", oms, ratio(0.7, 0.25, oms, order=1), pts, style="--")
    F.theory("D[2]/D0[1]", oms, ratio(0.7, 0.25, oms, order=2), pts)
    _d_over_d01(F, [tuple(map(float, p)) for p in campaign.figure_points()["fig6"]], 1, "DSMC", "C3")
    F.finish(out, f"Fig. 6  D/D0[1] vs size ratio, α = 0.7, μ = 1/4\n{D01_NOTE}", "ω = σ1/σ2", "D/D0[1]",
             "Lines: tracerdiff.diffusion_ratio(reference='D0[1]'). Symbols: DSMC ± 1 s.e.")


def _elastic_fig(name, out, data, mu, om, phi, title, extra=None):
    F = Fig(name, data)
    pts = [(mu, om, a, phi) for a in AL]
    F.theory("D[1](α)/D[1](1)", AL, ratio(AL, mu, om, order=1, phi=phi, reference="elastic"),
             pts, style="--")
    F.theory("D[2](α)/D[2](1)", AL, ratio(AL, mu, om, order=2, phi=phi, reference="elastic"), pts)
    if extra:
        extra(F, pts)
    ref = F.load(mu, om, 1.0, phi)
    xs, ys, es, ps = [], [], [], []
    for a in campaign.ALPHAS:
        d = F.load(mu, om, a, phi) if a != 1.0 else ref
        if d and ref and d.get("D_star") and ref.get("D_star"):
            if a == 1.0:
                q, e = 1.0, 0.0          # identically 1: the same run on both sides
            else:
                q, e = campaign.elastic_ratio(d, ref)
            xs.append(a), ys.append(q), es.append(e), ps.append((mu, om, a, phi))
    lab = "DSMC D(α)/D(1) (D(1): α=1 run)"
    if ref is None:
        lab = "DSMC: elastic α=1 run missing — no ratio"
    F.dsmc(lab, xs, ys, es, ps, color="C3")
    F.ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    F.finish(out, title, "α", "D(α)/D(1)",
             "D(1): elastic value in the same approximation (theory) / measured at α=1 (DSMC); "
             "error bars combine both s.e.")


def fig7(out, data):
    def eq(F, pts):
        F.theory("D[1](α)/D[1](1) with T1 = T (γ = 1)", AL,
                 ratio(AL, 8, 2, order=1, reference="elastic", equipartition=True),
                 pts, style=":", color="C0", lw=2.0)
    _elastic_fig("fig7", out, data, 8.0, 2.0, 0.0, "Fig. 7  D(α)/D(1), μ = 8, ω = 2", eq)


def fig8(out, data):
    _elastic_fig("fig8", out, data, 0.125, 0.5, 0.0, "Fig. 8  D(α)/D(1), μ = 1/8, ω = 1/2")


def fig9(out, data):
    _elastic_fig("fig9", out, data, 0.25, 0.5, 0.2,
                 "Fig. 9  D(α)/D(1), μ = 1/4, ω = 1/2, φ = 0.2 (Enskog χ of (5.1)-(5.2))")


# ------------------------------------------------------------------------------ hard disks (d = 2)
DATA_2D = ROOT / "docs" / "data" / "validation_2d"


def disk_points(mu, om, data_2d=DATA_2D):
    """The complete 2-D DSMC points (``python -m dsmc.validation --dim 2``) at this (μ, ω), by α."""
    out = {}
    for f in sorted(Path(data_2d).glob("*.json")):
        d = json.loads(f.read_text())
        if (d.get("dim") == 2 and d.get("complete") and d.get("kind") == "normal"
                and np.isclose(d["mu"], mu) and np.isclose(d["omega"], om)):
            out[float(d["alpha"])] = d
    return dict(sorted(out.items()))


def fig1_disks(out, data):
    F = Fig("fig1_disks", data)
    for (mu, om), filled, c in (((2.0, 1.0), False, "C0"), ((0.25, 0.5), True, "C3")):
        pts = [(mu, om, a, 0) for a in AL]
        F.theory(f"disks μ={mu:g}, ω={om:g}", AL, td.temperature_ratio(AL, mu, om, dim=2), pts, color=c)
        F.theory(f"spheres μ={mu:g}, ω={om:g}", AL, td.temperature_ratio(AL, mu, om), pts, style="--",
                 color=c, lw=1.0)
        ds = disk_points(mu, om)
        F.dsmc(f"DSMC disks μ={mu:g}, ω={om:g}", list(ds), [d["gamma"] for d in ds.values()],
               [d["gamma_err"] for d in ds.values()], [(mu, om, a, 0) for a in ds], color=c, filled=filled)
    F.ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    F.finish(out, "Fig. 1 for hard disks: γ = T1/T in the HCS, d = 2 (solid) beside d = 3 (dashed)", "α",
             "γ = T1/T", "Lines: tracerdiff.temperature_ratio(dim=2) / (dim=3), first Sonine HCS. "
             "Symbols: 2-D DSMC (docs/data/validation_2d), ± 1 s.e.; only points at these (μ, ω).")


def fig8_disks(out, data):
    mu, om = 0.125, 0.5
    F = Fig("fig8_disks", data)
    pts = [(mu, om, a, 0) for a in AL]
    for dim, c, lw in ((2, "k", 1.6), (3, "0.55", 1.0)):
        name = "disks" if dim == 2 else "spheres"
        F.theory(f"{name} D[1](α)/D[1](1)", AL,
                 ratio(AL, mu, om, order=1, reference="elastic", dim=dim), pts, style="--",
                 color=c, lw=lw)
        F.theory(f"{name} D[2](α)/D[2](1)", AL,
                 ratio(AL, mu, om, order=2, reference="elastic", dim=dim), pts, color=c, lw=lw)
    # validation_2d has no α = 1 run: the DSMC D*(α) is reduced by the theory's elastic D*[2](1),
    # which the label says (an elastic D* is the best-tested theory value: the D*[1] = 1/(2√(2π))
    # self-diffusion check and the Sonine series at α = 1).
    ds = disk_points(mu, om)
    ref = float(td.diffusion(1.0, mu, om, order=2, dim=2))
    F.dsmc("DSMC disks D*(α)/D*[2](1) (no α=1 run: D(1) from theory)", list(ds),
           [d["D_star"] / ref for d in ds.values()], [d["D_star_err"] / ref for d in ds.values()],
           [(mu, om, a, 0) for a in ds], color="C3")
    F.ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    F.finish(out, "Fig. 8 for hard disks: D(α)/D(1), μ = 1/8, ω = 1/2; d = 2 (black) beside d = 3 (grey)",
             "α", "D(α)/D(1)", "Lines: tracerdiff.diffusion_ratio(reference='elastic', dim=2 / 3); "
             "D[1] dashed, D[2] solid. Symbols: 2-D DSMC D* ± 1 s.e. over the theory's elastic D*[2].")


FIGURES = {f"fig{i}": fn for i, fn in enumerate((fig1, fig2, fig3, fig4, fig5, fig6, fig7, fig8, fig9), 1)}
FIGURES.update(fig1_disks=fig1_disks, fig8_disks=fig8_disks)


def make(out=OUT, data=campaign.DATA, only=None):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    made = []
    for name, fn in FIGURES.items():
        if only and name not in only:
            continue
        fn(out, data)
        made.append(out / f"{name}.png")
    return made


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m paper.figures", description="Figs. 1-9 (and Figs. 1, 8 for hard disks) from generated + docs/data")
    ap.add_argument("--version", action="version", version=f"%(prog)s {td.__version__}")
    ap.add_argument("--out", default=str(OUT))
    ap.add_argument("--data", default=str(campaign.DATA))
    ap.add_argument("--only", action="append", default=None, metavar="figN",
                    help=f"only this figure (repeatable): {', '.join(FIGURES)}")
    ap.add_argument("--rerun", action="store_true",
                    help="run (or resume) the DSMC campaign for these figures first (slow)")
    a = ap.parse_args(argv)
    unknown = [f for f in a.only or () if f not in FIGURES]
    if unknown:
        sys.stderr.write(f"{ap.prog}: error: --only: no figure named {', '.join(map(repr, unknown))} "
                         f"(choose from {', '.join(FIGURES)})\n")
        return 2
    if a.rerun:
        figs = [f for f in (a.only or campaign.figure_points()) if f in campaign.figure_points()]
        args = ["--out", a.data]
        for f in figs:
            args += ["--only", f]
        campaign.main(args)
    for p in make(a.out, a.data, a.only):
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The DSMC campaign behind the figures: ``python -m paper.campaign [--quick] [--only figN]``.

Every parameter point of the paper's Figs. 1 and 3–9 is simulated once, with the same
settings, and its flat result object (every setting, the resolved schedule, the seed and
the statistics, as written by ``RunResult.write_json``) is saved as

    docs/data/dsmc_<fig>_<params>.json        e.g. dsmc_fig1_mu2_om1_a0.9.json

where <fig> is the first figure that uses the point; points shared between figures are
run once (Fig. 1 μ=2 ↔ Figs. 3 and 5; Fig. 4 α=0.7 ↔ Fig. 5 μ=1; Fig. 1 μ=1/4 α=0.7 ↔
Fig. 6 ω=1/2; Fig. 5 μ=1/4 ↔ Fig. 6 ω=1).  Fig. 3 also gets the D(τ) series
(``dsmc_fig1_mu2_om1_a0.7_series.csv`` …, columns tau, D_star, D_star_err, D_over_D01,
D_over_D01_err, τ from the window origin).  ``docs/data/manifest.json`` lists, per figure,
the files it uses, plus the campaign settings and the wall time of each point.

Settings (the committed data): N2 = 2·10^4 gas particles, N1 = 10^4 impurities, 4
independent replicas per point, dt = 0.1, automatic relaxation and measurement windows
(``Settings.resolved``: relaxation ≥ 8 impurity relaxation times, skip 5 τ_v, so heavy
impurities — μ = 8 — get proportionally longer windows), seed = crc32 of the point's
parameters (distinct, reproducible streams per point, so the errors of D(α) and D(1) in
Figs. 7–9 are independent).  Replicas are cached under ``runs/campaign/<hash>/``; an
interrupted campaign resumes where it stopped.

``--quick``: N2 = 2000, N1 = 1000, 2 replicas, written to ``runs/campaign_quick_data``
(never over the committed files unless ``--out`` says so) — a smoke test of the pipeline.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
import zlib
from dataclasses import dataclass, field
from pathlib import Path

from dsmc import run

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "docs" / "data"
ALPHAS = (0.5, 0.6, 0.7, 0.8, 0.9, 1.0)

FULL = {"gas": 20_000, "impurities": 10_000, "replicas": 4, "dt": 0.1}
QUICK = {"gas": 2_000, "impurities": 1_000, "replicas": 2, "dt": 0.1}


@dataclass(frozen=True)
class Point:
    mu: float
    omega: float
    alpha: float
    phi: float = 0.0
    figs: tuple = field(default=(), compare=False)
    series: bool = field(default=False, compare=False)

    @property
    def params(self) -> str:
        s = f"mu{self.mu:g}_om{self.omega:g}_a{self.alpha:g}"
        return s + (f"_phi{self.phi:g}" if self.phi else "")

    @property
    def seed(self) -> int:
        return zlib.crc32(self.params.encode()) & 0x7FFFFFFF

    def stem(self) -> str:
        return f"dsmc_{self.figs[0]}_{self.params}"


def figure_points() -> dict[str, list[tuple]]:
    """Per figure, the (mu, omega, alpha, phi) it plots — in plotting order."""
    f = {
        "fig1": [(2, 1, a, 0.0) for a in ALPHAS] + [(0.25, 0.5, a, 0.0) for a in ALPHAS],
        "fig3": [(2, 1, a, 0.0) for a in (0.7, 0.8, 0.9)],
        "fig4": [(1, 1, a, 0.0) for a in ALPHAS],
        "fig5": [(m, 1, 0.7, 0.0) for m in (0.25, 0.5, 1, 2, 4)],
        "fig6": [(0.25, w, 0.7, 0.0) for w in (0.5, 1, 2)],
        "fig7": [(8, 2, a, 0.0) for a in ALPHAS],
        "fig8": [(0.125, 0.5, a, 0.0) for a in ALPHAS],
        "fig9": [(0.25, 0.5, a, 0.2) for a in ALPHAS],
    }
    return {k: [tuple(float(x) for x in p) for p in v] for k, v in f.items()}


# order of execution: the points the paper-number claims rest on first
RUN_ORDER = ("fig1", "fig3", "fig4", "fig5", "fig7", "fig8", "fig6", "fig9")


def points() -> list[Point]:
    """Unique points, each tagged with every figure that uses it, in run order."""
    fp = figure_points()
    users: dict[tuple, list[str]] = {}
    for fig in sorted(fp, key=lambda s: int(s[3:])):
        for p in fp[fig]:
            users.setdefault(p, []).append(fig)
    out, seen = [], set()
    for fig in RUN_ORDER:
        for p in fp[fig]:
            if p in seen:
                continue
            seen.add(p)
            out.append(Point(*p, figs=tuple(users[p]), series="fig3" in users[p]))
    return out


def data_file(mu, omega, alpha, phi=0.0, data_dir: Path | str = DATA) -> Path:
    """The committed JSON of a point (whichever figure owns it)."""
    key = (float(mu), float(omega), float(alpha), float(phi))
    for p in points():
        if (p.mu, p.omega, p.alpha, p.phi) == key:
            return Path(data_dir) / f"{p.stem()}.json"
    raise KeyError(f"no campaign point {key}")


def series_file(mu, omega, alpha, data_dir: Path | str = DATA) -> Path:
    return data_file(mu, omega, alpha, 0.0, data_dir).with_name(
        data_file(mu, omega, alpha, 0.0, data_dir).stem + "_series.csv")


def load(mu, omega, alpha, phi=0.0, data_dir: Path | str = DATA) -> dict | None:
    """The flat result dict of a point, or None when its file is not there."""
    p = data_file(mu, omega, alpha, phi, data_dir)
    return json.loads(p.read_text()) if p.exists() else None


def elastic_ratio(d: dict, ref: dict) -> tuple[float, float]:
    """D(α)/D(1) of Figs. 7-9 from two DSMC runs (each reduced by its own α = 1 run) and its
    standard error: the relative errors of independent runs (own seeds) add in quadrature."""
    q = d["D_star"] / ref["D_star"]
    return q, abs(q) * math.hypot(d["D_star_err"] / d["D_star"], ref["D_star_err"] / ref["D_star"])


def run_point(p: Point, sizes: dict, out: Path, runs_dir: Path, workers: int, progress: bool) -> dict:
    t0 = time.monotonic()
    res = run(alpha=p.alpha, mu=p.mu, omega=p.omega, phi=p.phi, seed=p.seed, workers=workers, dir=runs_dir,
              progress=progress, **sizes)
    wall = time.monotonic() - t0
    out.mkdir(parents=True, exist_ok=True)
    res.write_json(out / f"{p.stem()}.json")
    if p.series:
        res.write_series(out / f"{p.stem()}_series.csv")
    return {"file": f"{p.stem()}.json", "wall_s": round(wall, 1), "figs": list(p.figs),
            "D_over_D01": res.D_over_D01, "gamma": res.gamma}


def write_manifest(out: Path, sizes: dict, log: dict, workers: int, quick: bool) -> None:
    fp = figure_points()
    man = {
        "command": "python -m paper.campaign" + (" --quick" if quick else ""),
        "settings": dict(sizes, workers=workers, relax="automatic", measure="automatic",
                         seed="crc32 of the point's parameter string"),
        "figures": {fig: [data_file(*pt, data_dir=out).name for pt in pts] for fig, pts in fp.items()},
        "series": [series_file(*pt[:3], data_dir=out).name for pt in fp["fig3"]],
        "points": log,
        "wall_s_total_logged": round(sum(v["wall_s"] for v in log.values()), 1),
    }
    (out / "manifest.json").write_text(json.dumps(man, indent=1, sort_keys=True) + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m paper.campaign", description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="tiny sizes, into runs/campaign_quick_data")
    ap.add_argument("--only", action="append", default=None, metavar="figN",
                    help="only the points of this figure (repeatable)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default=None, help="output directory (default docs/data)")
    ap.add_argument("--runs", default=None, help="replica cache (default runs/campaign)")
    ap.add_argument("--list", action="store_true", help="print the points and exit")
    ap.add_argument("--progress", action="store_true")
    a = ap.parse_args(argv)
    sizes = QUICK if a.quick else FULL
    out = Path(a.out) if a.out else (ROOT / "runs" / "campaign_quick_data" if a.quick else DATA)
    runs_dir = Path(a.runs) if a.runs else ROOT / "runs" / ("campaign_quick" if a.quick else "campaign")
    pts = points()
    if a.only:
        bad = [f for f in a.only if f not in figure_points()]
        if bad:
            sys.stderr.write(f"{ap.prog}: error: --only: no figure named {', '.join(map(repr, bad))} "
                             f"(choose from {', '.join(sorted(figure_points()))})\n")
            return 2
        pts = [p for p in pts if set(p.figs) & set(a.only)]
    if a.list:
        for p in pts:
            print(p.stem(), p.figs, "seed", p.seed)
        return 0
    man_path = out / "manifest.json"
    log = json.loads(man_path.read_text())["points"] if man_path.exists() else {}
    t_all = time.monotonic()
    for i, p in enumerate(pts):
        t0 = time.monotonic()
        entry = run_point(p, sizes, out, runs_dir, a.workers, a.progress)
        if entry["wall_s"] > 1.0 or p.params not in log:     # keep the first real timing on resume
            log[p.params] = entry
        write_manifest(out, sizes, log, a.workers, a.quick)
        print(f"[{i + 1}/{len(pts)}] {p.stem()}  gamma={entry['gamma']:.4f}  "
              f"D/D0[1]={entry['D_over_D01']:.4f}  {time.monotonic() - t0:.0f}s  "
              f"(total {time.monotonic() - t_all:.0f}s)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""`python -m derive.exact_table`: the exact solver's γ, D*, τ_v as a checked table
(generated/_exact_table.py and generated/_exact_table.npy; tracerdiff/solvers/exact_table.py reads them).

A separate build step, not part of `python -m derive` (derive.SEPARATE): every node is a solve of
the exact solver at rtol NODE_RTOL, ~10⁵ of them, an hour on two cores.  The campaign keeps every
solved box in a cache folder (--cache; a rerun takes the boxes it finds there and solves only the
missing ones), so an interrupted build loses at most the batch in flight.

Adaptive bisection in the coordinates (u, σ, y) of solvers/exact_table.py: the domain starts as
INITIAL boxes; each box is interpolated at DEG (tensor Chebyshev points of the first kind) and
checked at CHECKS random points inside it (seeded by the box's name); its error (for the halving)
is the larger of twice the largest difference of ln D*, ln γ between the interpolant and the
solver at the checks and the size of its last Chebyshev order (`tail`), plus the largest solver
`.error` at its nodes and checks; the table states ERROR_MARGIN times that difference instead of
twice (a box's largest error lies between its checks).  A box above TARGET is halved along the axis whose
last two Chebyshev orders are largest, down to MAX_DEPTH halvings; a box whose μ range misses
[MU_LO, MU_HI] is not solved.  Leaves keep their error; the runtime answers from a leaf only where
that error is within the caller's rtol.
"""
import argparse
import math
import pickle
import sys
import time
import zlib
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from numpy.polynomial import chebyshev as C

from tracerdiff.solvers import exact_table as T

from . import refuse_installed_target

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "generated" / "_exact_table.py"
CACHE = ROOT / "runs" / "exact_table"

DEG = (6, 6, 8)
CHECKS = 6
TARGET = 3e-5
MAX_DEPTH = 14
NODE_RTOL = 1e-6
DEG_ALIGN = 24
ALIGN_CHECKS = 40
SEED = 20261224
INITIAL_Y = (T.Y_LO, -8.75, -4.0, -1.0, 0.0, 1.0, 4.0, T.Y_HI)
INITIAL_U = (T.U_LO, 0.5 * (T.U_LO + T.U_HI), T.U_HI)
INITIAL_SIGMA = (T.SIGMA_LO, 0.5 * (T.SIGMA_LO + T.SIGMA_HI), T.SIGMA_HI)
BATCH = 24                 # boxes solved (and cached) together
ERROR_MARGIN = 3.0         # the stated error: this × the largest checked difference (+ the solver's, the rounding)
SOLVER_DEPTH = 8           # a box whose solver errors exceed TARGET is halved only this deep (to localize them)
NAN_DEPTH = 4              # a box with a node the solver does not answer is halved only this deep
MAX_BOXES = 1200           # the campaign's budget of solved boxes


def align_values(alpha):
    """(H_F(0), H_R(0), ζ*) of the tail-resolved gas at α (solvers/brownian.py `zero_flux` at c = 0,
    from H at a = 1 and a = 1/2)."""
    from tracerdiff.solvers import brownian as B, exact as X
    gas, zeta = X.background(float(alpha), 0.0)
    c0 = np.array([0.0])
    M = B.moments(c0, gas)
    h1 = float(B.zero_flux(c0, 1.0, 1.0, 0.0, M)[3][0])
    h2 = float(B.zero_flux(c0, 0.5, 1.0, 0.0, M)[3][0])
    return h2 - h1, 2.0 * h1 - h2, float(zeta)


def fit_align(ex):
    a = T.ALPHA_LO + (T.ALPHA_HI - T.ALPHA_LO) * (T.chebyshev_nodes(DEG_ALIGN) + 1) / 2
    vals = np.array(list(ex.map(align_values, a)))
    V = C.chebvander(T.alpha_coordinate(a), DEG_ALIGN)
    coef = np.linalg.solve(V, vals)                               # (DEG_ALIGN + 1, 3)
    rng = np.random.default_rng(SEED)
    off = rng.uniform(T.ALPHA_LO, T.ALPHA_HI, ALIGN_CHECKS)
    true = np.array(list(ex.map(align_values, off)))
    fit = np.stack([C.chebval(T.alpha_coordinate(off), coef[:, k]) for k in range(3)], axis=1)
    err = float(np.max(np.abs(fit / true - 1)))
    return [coef[:, k].tolist() for k in range(3)], err


def solve(p):
    """(ln D*, ln γ, ln τ_v, status, .error, seconds) of the exact solver at (α, μ, ω)."""
    import tracerdiff as td
    alpha, mu, omega = p
    t = time.perf_counter()
    with np.errstate(all="ignore"):
        r = td.diffusion(alpha, mu, omega, order="exact", rtol=NODE_RTOL, full_output=True)
        out = (math.log(r.value) if r.value > 0 else math.nan,
               math.log(r.reference.gamma) if r.reference.gamma > 0 else math.nan,
               math.log(r.diagnostics["tau_v"]) if r.diagnostics.get("tau_v", 0) > 0 else math.nan,
               int(r.status), float(r.error))
    return out + (time.perf_counter() - t,)


def box_points(lo, hi, name):
    """The box's tensor nodes (DEG) and CHECKS random points, as local coordinates in [−1, 1]³."""
    g = np.meshgrid(*(T.chebyshev_nodes(d) for d in DEG), indexing="ij")
    nodes = np.stack([x.ravel() for x in g], axis=1)
    rng = np.random.default_rng([SEED, zlib.crc32(name.encode())])
    return nodes, rng.uniform(-1, 1, (CHECKS, 3))


def to_points(local, lo, hi, align):
    x = lo + (hi - lo) * (local + 1) / 2
    a, mu, om = T.point(x[:, 0], x[:, 1], x[:, 2], align)
    return list(zip(a.tolist(), mu.tolist(), om.tolist()))


def in_strip(lo, hi, align):
    """Whether the box's μ range meets [MU_LO, MU_HI] (t_c on a 5 × 5 net of its (u, σ) face)."""
    u, s = np.meshgrid(np.linspace(lo[0], hi[0], 5), np.linspace(lo[1], hi[1], 5))
    tc = T.center(-np.expm1(-u.ravel()), s.ravel(), align)
    return bool(np.max(hi[2] + tc) >= math.log(T.MU_LO) and np.min(lo[2] + tc) <= math.log(T.MU_HI))


def judge(box, vals):
    """Fit the box from its node values: its coefficients, the checked differences, the solver's
    largest error and the axis to halve (its error is `split_error`)."""
    n = int(np.prod([d + 1 for d in DEG]))
    v = np.array(vals)
    node, chk = v[:n], v[n:]
    shape = tuple(d + 1 for d in DEG)
    finite = np.all(np.isfinite(node[:, :3])) and np.all(np.isfinite(chk[:, :3]))
    box["time"] = float(v[:, 5].sum())
    box["status"] = sorted(set(int(s) for s in v[:, 3]))
    if not finite:
        box.update(coef=None, axis=int(np.argmax(np.array(box["hi"]) - np.array(box["lo"]))))
        return box
    coef = T.tensor_coefficients(np.stack([node[:, k].reshape(shape) for k in range(3)]))   # (3, I, J, K)
    _, checks = box_points(box["lo"], box["hi"], box["name"])
    fit = T.tensor_evaluate(np.broadcast_to(coef, (checks.shape[0],) + coef.shape), checks)
    diff = np.abs(fit - chk[:, :3])
    interp = float(np.max(diff[:, :2]))
    box.update(coef=coef, interp=interp, tau_error=float(np.max(diff[:, 2])), solver_error=float(np.max(v[:, 4])))
    tails = []
    for ax in range(3):
        sl = [slice(None)] * 4
        sl[ax + 1] = slice(DEG[ax] - 1, None)
        tails.append(float(np.max(np.abs(coef[tuple(sl)][:2]))))
    box["axis"] = int(np.argmax(tails))
    box["tails"] = tails
    return box


def tail(coef, rows=slice(0, 2)):
    """The root-mean-square size of the last Chebyshev order (the shell of coefficients with some
    index at its axis's degree), the larger of ln D* and ln γ (rows; 2: ln τ_v): where the series has converged the
    rest it leaves out is of that size (it tells what checks between nodes miss near a box's
    faces: on the seed-1904 sample the checks alone, 3×, covered the actual error at 97.8 % of the
    points, with the tail 99.9 %)."""
    c = np.asarray(coef, dtype=float)[rows]
    last = np.zeros(c.shape[1:], dtype=bool)
    last[-1, :, :] = last[:, -1, :] = last[:, :, -1] = True
    return float(np.sqrt(np.sum(c[:, last] ** 2, axis=1)).max())


def split_error(b):
    """A box's error for the halving: max(2 × the checked difference, `tail`) + the solver's."""
    return max(2.0 * b["interp"], tail(b["coef"])) + b["solver_error"]


def stated_error(b):
    """A leaf's stated error: max(ERROR_MARGIN × the checked difference, `tail`) + the solver's."""
    return max(ERROR_MARGIN * b["interp"], tail(b["coef"])) + b["solver_error"]


def wants_split(b):
    """Above TARGET (`split_error`) from its interpolation, where that is above the solver's own
    errors too (to MAX_DEPTH), or from the solver's own errors at its nodes (to SOLVER_DEPTH:
    where they are large, halving localizes them), or without an answer at a node (to NAN_DEPTH)."""
    if b["coef"] is None:
        return b["depth"] < NAN_DEPTH
    if split_error(b) <= TARGET:
        return False
    if max(2.0 * b["interp"], tail(b["coef"])) > max(0.5 * TARGET, b["solver_error"]):
        return b["depth"] < MAX_DEPTH
    return b["depth"] < SOLVER_DEPTH


def children(box):
    ax = box["axis"]
    lo, hi = list(box["lo"]), list(box["hi"])
    mid = 0.5 * (lo[ax] + hi[ax])
    a, b = dict(lo=lo[:], hi=hi[:]), dict(lo=lo[:], hi=hi[:])
    a["hi"][ax] = mid
    b["lo"][ax] = mid
    out = []
    for k, c in enumerate((a, b)):
        c.update(name=f"{box['name']}.{ax}{k}", depth=box["depth"] + 1)
        out.append(c)
    return out


def initial_boxes():
    out = []
    for i in range(len(INITIAL_U) - 1):
        for j in range(len(INITIAL_SIGMA) - 1):
            for k in range(len(INITIAL_Y) - 1):
                out.append(dict(name=f"b{i}{j}{k}", depth=0, lo=[INITIAL_U[i], INITIAL_SIGMA[j], INITIAL_Y[k]],
                                hi=[INITIAL_U[i + 1], INITIAL_SIGMA[j + 1], INITIAL_Y[k + 1]]))
    return out


def campaign(ex, align, cache, hours, max_boxes=MAX_BOXES, log=sys.stderr):
    """The adaptive bisection: (leaves, boxes solved, seconds)."""
    cache.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    pending = [b for b in initial_boxes() if in_strip(b["lo"], b["hi"], align)]
    leaves, solved = [], 0
    while pending:
        todo, done = [], []
        for b in pending:
            f = cache / f"{b['name']}.pkl"
            if f.exists():
                done.append(pickle.loads(f.read_bytes()))
            else:
                todo.append(b)
        for s in range(0, len(todo), BATCH):
            if time.time() - t0 > hours * 3600:
                raise SystemExit(f"exact_table: out of time with {len(todo) - s} boxes of this round unsolved "
                                 f"(the cache {cache} keeps the rest: run again)")
            batch = todo[s:s + BATCH]
            pts, sizes = [], []
            for b in batch:
                nodes, checks = box_points(b["lo"], b["hi"], b["name"])
                p = to_points(np.vstack([nodes, checks]), np.array(b["lo"]), np.array(b["hi"]), align)
                pts += p
                sizes.append(len(p))
            vals = list(ex.map(solve, pts, chunksize=16))
            k = 0
            for b, m in zip(batch, sizes):
                judge(b, vals[k:k + m])
                b["values"] = vals[k:k + m]
                k += m
                (cache / f"{b['name']}.pkl").write_bytes(pickle.dumps(b))
                done.append(b)
            print(f"  {len(done)}/{len(pending)} boxes of the round, {time.time() - t0:.0f} s", file=log, flush=True)
        solved += len(done)
        split = [b for b in done if wants_split(b)]
        kids = [[c for c in children(b) if in_strip(c["lo"], c["hi"], align)] for b in split]
        if solved + sum(map(len, kids)) > max_boxes:
            print(f"budget: {solved} boxes solved, the {len(split)} above TARGET stay leaves", file=log)
            split, kids = [], []
        leaves += [b for b in done if not any(b is s for s in split)]
        pending = [c for k in kids for c in k]
        print(f"round: {len(leaves)} leaves, {len(pending)} boxes next, {time.time() - t0:.0f} s", file=log, flush=True)
    return leaves, time.time() - t0


def load_boxes(cache):
    """The solved boxes of the cache by name."""
    return {f.stem: pickle.loads(f.read_bytes()) for f in sorted(cache.glob("b*.pkl"))}


def collect(boxes, align):
    """The bisection tree of the solved boxes: (roots, nodes, leaves).  A box is split in the tree
    where it wants splitting and its children in the strip are all solved; else it is a leaf
    (where its children are partly solved, the campaign stopped there).  nodes: (axis, middle, left,
    right, leaf) per tree node, axis −1 for a leaf, −2 for a child outside the strip (no answer)."""
    nodes, leaves = [], []

    def add(box):
        k = len(nodes)
        nodes.append(None)
        if box is None:
            nodes[k] = (-2, 0.0, -1, -1, -1)
            return k
        kids = children(box) if wants_split(box) else []
        live = [c for c in kids if in_strip(c["lo"], c["hi"], align)]
        if kids and all(c["name"] in boxes for c in live):
            sub = [add(boxes[c["name"]] if c["name"] in boxes else None) for c in kids]
            ax = box["axis"]
            nodes[k] = (ax, 0.5 * (box["lo"][ax] + box["hi"][ax]), sub[0], sub[1], -1)
        else:
            nodes[k] = (-1, 0.0, -1, -1, len(leaves))
            leaves.append(box)
        return k

    roots = []
    for b in initial_boxes():
        roots.append(add(boxes[b["name"]]) if b["name"] in boxes else add(None))
    return roots, nodes, leaves


def build(cache, align, align_err):
    """The table from the cache's boxes: a dict of what `render` writes."""
    boxes = load_boxes(cache)
    roots, nodes, leaves = collect(boxes, align)
    usable = [b for b in leaves if b["coef"] is not None]
    shape = (3,) + tuple(d + 1 for d in DEG)
    coef = np.zeros((len(leaves),) + shape)
    const = np.zeros((len(leaves), 3))
    error = np.full(len(leaves), math.inf)
    interp = np.full(len(leaves), math.inf)
    tau_error = np.full(len(leaves), math.inf)
    node_error = np.full((len(leaves),) + shape[1:], np.inf)
    n = int(np.prod(shape[1:]))
    for i, b in enumerate(leaves):
        if b["coef"] is None:
            continue
        node_error[i] = np.array(b["values"])[:n, 4].reshape(shape[1:])
        c = np.array(b["coef"], dtype=float)
        const[i] = c[:, 0, 0, 0]
        c[:, 0, 0, 0] = 0.0
        c32 = c.astype(np.float32)
        # storing the non-constant coefficients in float32: at most Σ|c − c32| off in ln D*, ln γ
        rounding = float(np.max(np.sum(np.abs(c - c32.astype(float)), axis=(1, 2, 3))[:2]))
        coef[i] = c32
        error[i] = stated_error(b) + rounding
        interp[i] = max(ERROR_MARGIN * b["interp"], tail(b["coef"])) + rounding
        tau_error[i] = max(ERROR_MARGIN * b["tau_error"], tail(b["coef"], slice(2, 3))) + rounding
    return dict(roots=roots, nodes=nodes, lo=[b["lo"] for b in leaves], hi=[b["hi"] for b in leaves], const=const,
                coef=coef.astype(np.float32), error=error, interp=interp, node_error=node_error.astype(np.float32),
                tau_error=tau_error, align=align, align_err=align_err,
                solves=sum(len(b["values"]) for b in boxes.values()), boxes=len(boxes), leaves=len(leaves),
                usable=len(usable), seconds=sum(b["time"] for b in boxes.values()))


def render(t):
    fl = lambda xs: "[" + ", ".join(repr(float(x)) for x in xs) + "]"
    rows = lambda m: "[\n" + "".join("    " + fl(r) + ",\n" for r in m) + "]"
    nodes = "[\n" + "".join(f"    ({a}, {float(m)!r}, {l}, {r}, {f}),\n" for a, m, l, r, f in t["nodes"]) + "]"
    ok = np.isfinite(t["error"])
    q = np.quantile(t["error"][ok], [0.5, 0.9, 1.0]) if ok.any() else [math.nan] * 3
    return f'''# Generated by `python -m derive.exact_table` (derive/exact_table.py). Do not edit: change derive/ and rebuild.
"""The exact solver's ln D*, ln γ, ln τ_v as a checked table (spheres, α22 = α12, φ = 0, the
tail-resolved gas): read by tracerdiff/solvers/exact_table.py, which says what the coordinates are.

{t["boxes"]} boxes solved ({t["solves"]} exact solves at rtol {NODE_RTOL:g}, {t["seconds"] / 3600:.1f} core-hours), {t["leaves"]}
leaves ({t["usable"]} with an answer).  Each leaf: a tensor Chebyshev interpolant of degree {DEG}
in its box [LO, HI] of (u, σ, y); CONST its constant terms (ln D*, ln γ, ln τ_v), the other
coefficients in _exact_table.npy (float32, leaf × quantity × i × j × k).  ERROR: the leaf's stated
relative error of D* and γ (the larger of {ERROR_MARGIN:g} × the largest difference from the solver at
{CHECKS} random points inside it and the r.m.s. size of its last Chebyshev order, plus the solver's
largest `.error` there and at the nodes, plus the float32 rounding);
median {q[0]:.1e}, 90 % {q[1]:.1e}, max {q[2]:.1e}; inf: no answer (a node the solver did not
answer).  INTERP_ERROR: its part that bounds the table against the solver (all but the solver's
`.error`); the runtime adds the solver's own `.error` at the 8 nodes around the point
(_exact_table_errors.npy, leaf × i × j × k: where the solver's error varies across a leaf, the
largest node's does not stand for all of it).  TAU_ERROR: of ln τ_v.  ALIGN: the Chebyshev coefficients in α of H_F(0), H_R(0), ζ*
(degree {DEG_ALIGN}, within {t["align_err"]:.1e} of direct values).  The tree: ROOTS the initial boxes
(INITIAL_U × INITIAL_SIGMA × INITIAL_Y, last index fastest), NODES (axis, middle, left, right,
leaf): axis −1 a leaf, −2 outside the strip of μ ∈ [MU_LO, MU_HI] (no answer).
"""
DEG = {DEG}
NODE_RTOL = {NODE_RTOL!r}
TARGET = {TARGET!r}
INITIAL_U = {fl(INITIAL_U)}
INITIAL_SIGMA = {fl(INITIAL_SIGMA)}
INITIAL_Y = {fl(INITIAL_Y)}
ALIGN = {rows(t["align"])}
ROOTS = {t["roots"]}
NODES = {nodes}
LO = {rows(t["lo"])}
HI = {rows(t["hi"])}
CONST = {rows(t["const"])}
ERROR = {fl(t["error"])}
INTERP_ERROR = {fl(t["interp"])}
TAU_ERROR = {fl(t["tau_error"])}
'''


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--cache", type=Path, default=CACHE)
    p.add_argument("--hours", type=float, default=3.0)
    p.add_argument("--max-boxes", type=int, default=MAX_BOXES)
    p.add_argument("--emit-only", action="store_true", help="write the table from the cache's boxes, no solves")
    p.add_argument("--out", type=Path, default=None, help="default: generated/_exact_table.py (and .npy beside it)")
    args = p.parse_args(argv)
    out = OUT if args.out is None else args.out
    refuse_installed_target(p.prog, out, OUT)
    with ProcessPoolExecutor(args.workers) as ex:
        f = args.cache / "align.pkl"
        if f.exists():
            align, align_err = pickle.loads(f.read_bytes())
        else:
            align, align_err = fit_align(ex)
            args.cache.mkdir(parents=True, exist_ok=True)
            f.write_bytes(pickle.dumps((align, align_err)))
        print(f"alignment: Chebyshev degree {DEG_ALIGN}, error {align_err:.1e}", file=sys.stderr)
        if not args.emit_only:
            leaves, wall = campaign(ex, align, args.cache, args.hours, args.max_boxes)
            print(f"{len(leaves)} leaves in {wall:.0f} s", file=sys.stderr)
    t = build(args.cache, align, align_err)
    out.write_text(render(t), encoding="utf-8")
    np.save(out.with_suffix(".npy"), t["coef"])
    np.save(out.with_name(out.stem + "_errors.npy"), t["node_error"])
    print(f"wrote {out} and {out.with_suffix('.npy')}: {t['leaves']} leaves", file=sys.stderr)


if __name__ == "__main__":
    main()

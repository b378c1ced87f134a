"""From replica arrays to numbers with honest error bars (standard errors over replicas).

D* is measured as the paper does, eq. (3.28b): in each measurement window the mean-square
displacement of the impurities from the window's origin gives D(τ) = Δ⟨|ℓ − ℓ0|²⟩/(2dΔτ), and
the plateau value is its average over [τ_skip, τ_W], i.e. the chord slope of the MSD over that
span, with (3.27) ⟨|ℓ(τ)−ℓ(0)|²⟩ → 2d D* τ (d = 3: the paper's 6 D* τ; d = 2 for disks: 4 D* τ).
The independent cross-check is Green–Kubo in scaled variables: because dℓ/dτ = c and the HCS
is stationary in τ, D* = (1/d)∫0^∞ ⟨c1(0)·c1(τ)⟩dτ, evaluated without quadrature error as
(1/d)⟨c1(0)·[ℓ(T) − ℓ(0)]⟩ at a cutoff T ≫ τ_v (the engine records it with the 1/d applied),
averaged over many time origins.

Errors: the standard error over independent replicas (≥ 4 of them); with fewer, pooled
impurity groups / time blocks (see `combine`) — said so in `error_method`.

Plateau test: the same chord slope over the first and the second half of [τ_skip, τ_W]; if
they differ by more than 4 standard errors of their difference, D is reported as NaN with the
reason (no plateau reached: lengthen the window with --measure or the skip).
"""
from __future__ import annotations

import math

import numpy as np

PLATEAU_SIGMAS = 4.0


def _mean_se(x: np.ndarray) -> tuple[float, float]:
    x = np.asarray(x, dtype=float)
    if x.size == 0:
        return math.nan, math.nan
    if x.size == 1:
        return float(x[0]), math.nan
    return float(x.mean()), float(x.std(ddof=1) / math.sqrt(x.size))


def _blocks(x: np.ndarray, nb: int = 8) -> np.ndarray:
    """Means of nb contiguous blocks of a time series (for single-replica errors)."""
    x = np.asarray(x, dtype=float)
    nb = min(nb, x.size)
    if nb == 0:
        return x
    return np.array([b.mean() for b in np.array_split(x, nb)])


def chord(tau: np.ndarray, msd: np.ndarray, k0: int, k1: int, dim: int = 3) -> np.ndarray:
    """D* from the MSD chord between sweep indices k0 < k1 (last axis): (3.28b) averaged, in
    d = dim dimensions (⟨|Δℓ|²⟩ = 2d D* τ)."""
    return (msd[..., k1] - msd[..., k0]) / ((2.0 * dim) * (tau[..., k1] - tau[..., k0]))


def replica_summary(rep: dict, skip_sweeps: int, dim: int = 3) -> dict:
    """Per-replica scalars: D (and its halves) per group, GK per group, moments, ζ*."""
    tau_w, msd_wg = rep["tau_w"], rep["msd_wg"]          # (W, S+1), (W, G, S+1)
    n_win, G, S1 = msd_wg.shape
    ks, kn = skip_sweeps, S1 - 1
    km = (ks + kn) // 2
    t = tau_w[:, None, :]
    D_g = chord(t, msd_wg, ks, kn, dim).mean(axis=0)       # (G,) averaged over windows
    D1_g = chord(t, msd_wg, ks, km, dim).mean(axis=0)
    D2_g = chord(t, msd_wg, km, kn, dim).mean(axis=0)
    L = rep["gk_n"].size - 1
    n_orig = rep["gk_n"][L]
    gk_g = rep["gk_I"][:, L] / n_orig if n_orig > 0 else np.full(G, np.nan)
    w = rep["group_size"] / rep["group_size"].sum()
    out = {
        "D_g": D_g, "D1_g": D1_g, "D2_g": D2_g, "gk_g": gk_g,
        "D": float(w @ D_g), "D1": float(w @ D1_g), "D2": float(w @ D2_g), "D_gk": float(w @ gk_g),
        "gamma": float(rep["m_gamma"].mean()), "a2_gas": float(rep["m_a2_gas"].mean()),
        "a2_imp": float(rep["m_a2_imp"].mean()),
        "a3_gas": float(rep["m_a3_gas"].mean()), "a3_imp": float(rep["m_a3_imp"].mean()),
        "a3_gas_b": _blocks(rep["m_a3_gas"]), "a3_imp_b": _blocks(rep["m_a3_imp"]),
        "zeta_star": float(rep["sweep_lnE"].sum() / rep["sweep_dtau"].sum()),
        "gamma_b": _blocks(rep["m_gamma"]), "a2_gas_b": _blocks(rep["m_a2_gas"]),
        "a2_imp_b": _blocks(rep["m_a2_imp"]),
        "zeta_b": _blocks(rep["sweep_lnE"]) / max(rep["sweep_dtau"].mean(), 1e-300),
    }
    return out


MIN_REPLICAS_FOR_REPLICA_SE = 4


def combine(reps: list[dict], skip_sweeps: int, dim: int = 3) -> dict:
    """Mean ± standard error of every measured quantity, plus the plateau test.

    With ≥ 4 replicas the error is the standard error over replicas.  With fewer, a standard
    error from 2 or 3 numbers is itself too uncertain to test against, so the samples are
    pooled: impurity groups of every replica for D (groups share only the gas), contiguous
    time blocks of every replica for γ, a2 and ζ*.  The plateau test always uses the pooled
    group differences (R × groups samples).
    """
    sums = [replica_summary(r, skip_sweeps, dim) for r in reps]
    R = len(sums)
    res = {}
    if R >= MIN_REPLICAS_FOR_REPLICA_SE:
        method = f"standard error over {R} independent replicas"
        for key in ("gamma", "a2_gas", "a2_imp", "a3_gas", "a3_imp", "zeta_star", "D", "D_gk"):
            res[key], res[key + "_err"] = _mean_se([s[key] for s in sums])
    else:
        method = (f"{R} replica(s): standard error over pooled impurity groups (D) and "
                  f"time blocks (gamma, a2, zeta*)")
        for key, blk in (("gamma", "gamma_b"), ("a2_gas", "a2_gas_b"), ("a2_imp", "a2_imp_b"),
                         ("a3_gas", "a3_gas_b"), ("a3_imp", "a3_imp_b"), ("zeta_star", "zeta_b")):
            res[key] = float(np.mean([s[key] for s in sums]))
            res[key + "_err"] = _mean_se(np.concatenate([s[blk] for s in sums]))[1]
        for key, grp in (("D", "D_g"), ("D_gk", "gk_g")):
            res[key] = float(np.mean([s[key] for s in sums]))
            res[key + "_err"] = _mean_se(np.concatenate([s[grp] for s in sums]))[1]
    diff = np.concatenate([s["D2_g"] - s["D1_g"] for s in sums])
    dmean, dse = _mean_se(diff)
    res["plateau_drift"], res["plateau_drift_err"] = dmean, dse
    reason = None
    if not math.isfinite(dse):
        reason = "cannot test the plateau (need ≥ 2 impurity groups)"
    elif abs(dmean) > PLATEAU_SIGMAS * dse:
        reason = (f"no plateau: D* drifts by {dmean:+.4g} ± {dse:.2g} between the halves of the "
                  f"window (> {PLATEAU_SIGMAS:g} σ); lengthen --measure / the window")
    res["D_reason"] = reason
    res["error_method"] = method
    # stationarity of γ (slow impurity energy relaxation, e.g. heavy impurities): compare the
    # halves of the measurement, blocks of each half giving the error
    d, v = [], []
    for r in reps:
        b = _blocks(r["m_gamma"], 8)
        if b.size < 8:
            continue
        d.append(b[4:].mean() - b[:4].mean())
        v.append(b[:4].var(ddof=1) / 4 + b[4:].var(ddof=1) / 4)
    warnings = []
    if d:
        gd, gse = float(np.mean(d)), float(math.sqrt(sum(v)) / len(v))
        res["gamma_drift"], res["gamma_drift_err"] = gd, gse
        if abs(gd) > PLATEAU_SIGMAS * gse:
            warnings.append(f"gamma drifts by {gd:+.3g} ± {gse:.2g} between the halves of the "
                            f"measurement: the impurity temperature is not stationary (relax longer)")
    else:
        res["gamma_drift"], res["gamma_drift_err"] = math.nan, math.nan
    res["warnings"] = warnings
    return res


def series(reps: list[dict], coarse: int, dim: int = 3) -> dict:
    """D*(τ) by (3.28b) on a grid of `coarse` sweeps, averaged over windows; error over replicas."""
    tau = np.mean([r["tau_w"].mean(axis=0) for r in reps], axis=0)
    msd_r = np.array([r["msd_wg"].mean(axis=(0, 1)) for r in reps])          # (R, S+1)
    S1 = tau.size
    idx = np.arange(0, S1, max(1, coarse))
    k0, k1 = idx[:-1], idx[1:]
    D_r = (msd_r[:, k1] - msd_r[:, k0]) / ((2.0 * dim) * (tau[k1] - tau[k0]))
    R = len(reps)
    if R >= MIN_REPLICAS_FOR_REPLICA_SE:
        D_err = D_r.std(axis=0, ddof=1) / math.sqrt(R)
        msd_err = msd_r.std(axis=0, ddof=1) / math.sqrt(R)
    else:
        g = np.concatenate([r["msd_wg"].mean(axis=0) for r in reps])          # (R·G, S+1)
        Dg = (g[:, k1] - g[:, k0]) / ((2.0 * dim) * (tau[k1] - tau[k0]))
        D_err = Dg.std(axis=0, ddof=1) / math.sqrt(g.shape[0])
        msd_err = g.std(axis=0, ddof=1) / math.sqrt(g.shape[0])
    # VACF, normalised, and the running Green–Kubo integral (1/d)∫0^T C
    gkC = np.array([r["gk_C"].mean(axis=0) / np.maximum(r["gk_n"], 1) for r in reps]).mean(axis=0)
    gkI = np.array([r["gk_I"].mean(axis=0) / np.maximum(r["gk_n"], 1) for r in reps]).mean(axis=0)
    gk_tau = np.array([r["gk_tau"] / np.maximum(r["gk_n"], 1) for r in reps]).mean(axis=0)
    return {
        "tau": tau, "msd": msd_r.mean(axis=0), "msd_err": msd_err,
        "tau_mid": 0.5 * (tau[k0] + tau[k1]), "D_star": D_r.mean(axis=0), "D_star_err": D_err,
        "lag_tau": gk_tau, "vacf": gkC / gkC[0] if gkC[0] else gkC, "gk_running": gkI,
    }


def vacf_time(lag_tau: np.ndarray, vacf: np.ndarray) -> float:
    """Measured velocity relaxation time: ∫ C(τ)/C(0) dτ (trapezoid) up to the cutoff."""
    if lag_tau.size < 2:
        return math.nan
    # the trapezoid rule as numpy.trapezoid forms it (NumPy ≥ 2 only; 1.x calls it trapz)
    return float(np.add.reduce(np.diff(lag_tau) * (vacf[1:] + vacf[:-1]) / 2.0))


# ----------------------------------------------------------------------------- Green–Kubo + tail
def gk_blocks(reps: list[dict]) -> dict:
    """The velocity autocorrelation of every impurity group of every replica, on the lag grid.

    C[b, m] = ⟨c1(0)·c1(t_m)⟩ and I[b, m] = (1/d)⟨c1(0)·[ℓ(t_m) − ℓ(0)]⟩ = (1/d)∫0^t_m C, averaged
    over the time origins of block b (group g of replica r, b = r·G + g); w[b] its impurity count;
    lag[m] the mean elapsed τ.  Groups are disjoint sets of impurities, so the blocks are
    independent samples (they share only the gas bath, an O(1/N2) correlation)."""
    C, I, w, lags = [], [], [], []
    for r in reps:
        n = np.maximum(r["gk_n"], 1)
        C.append(r["gk_C"] / n)
        I.append(r["gk_I"] / n)
        w.append(np.asarray(r["group_size"], float))
        lags.append(r["gk_tau"] / n)
    return {"lag": np.mean(lags, axis=0), "C": np.concatenate(C), "I": np.concatenate(I),
            "w": np.concatenate(w), "replica": np.repeat(np.arange(len(reps)), [x.size for x in w])}


def _tail_estimate(lag, C, I, m_cut, fit_lo, dim=3):
    """D* = I(t_c) + (1/d)∫_{t_c}^∞ A e^{−t/τ} dt from the mean C, I of some blocks; A, τ by
    weighted least squares of ln C on the lags in [fit_lo, t_c] (weights C², i.e. uniform
    absolute errors of C).  Returns (D, τ, A, I(t_c), tail) or NaNs when C ≤ 0 leaves < 3 lags."""
    k = np.flatnonzero((lag >= fit_lo) & (np.arange(lag.size) <= m_cut))
    k = k[C[k] > 0]
    if k.size < 3:
        return (math.nan,) * 5
    t, y, wt = lag[k], np.log(C[k]), C[k] ** 2
    W = wt.sum()
    tm, ym = (wt @ t) / W, (wt @ y) / W
    slope = (wt @ ((t - tm) * (y - ym))) / (wt @ ((t - tm) ** 2))
    if not slope < 0:
        return (math.nan,) * 5
    tau = -1.0 / slope
    A = math.exp(ym - slope * tm)
    tc = lag[m_cut]
    tail = A * tau * math.exp(-tc / tau) / float(dim)
    return I[m_cut] + tail, tau, A, I[m_cut], tail


def gk_tail(blocks: dict, t_cut: float | None = None, fit_from: float = 0.5, dim: int = 3) -> dict:
    """D* as the t → ∞ limit of the Green–Kubo integral: the integral to the cutoff t_c plus the
    exponential tail of the velocity autocorrelation fitted over [fit_from·t_c, t_c].

    Why: beyond the Santos–Dufty point the intruder's speed sits on a narrow shell and only its
    direction diffuses, so C(t) decays over 10³–10⁴ τ and the MSD slope at any reachable lag
    ((3.27): 6 D* t asymptotically; its slope at lag t is I(t)) is still well below D*.  Past the
    fast speed relaxation C(t) ∝ e^{−t/τ_c} (rotational diffusion of the direction), so the
    missing part is (1/d)C(t_c)τ_c (dim = d).

    blocks: from `gk_blocks`; t_cut: cutoff in τ (default the last lag).  Errors: delete-one
    jackknife over the blocks, fit included (`D_err`), and over whole replicas as a check
    (`D_err_replicas`).  Also returned: the truncated integral I(t_c) (the MSD slope at the
    cutoff) with its error, the tail's share, τ_c, A/C(0) (1 for a pure exponential), and D*
    with the fit over each half of the window (`D_early`: fit and cutoff at the window's middle;
    `D_late`: fit over the second half) — they agree when the tail is exponential.
    """
    lag, C, I, w = blocks["lag"], blocks["C"], blocks["I"], blocks["w"]
    m_cut = lag.size - 1 if t_cut is None else int(np.searchsorted(lag, t_cut, side="right") - 1)
    if m_cut < 3:
        raise ValueError(f"t_cut: {t_cut!r} leaves fewer than 4 lags")
    if not 0.0 <= fit_from < 1.0:
        raise ValueError(f"fit_from must lie in [0, 1), got {fit_from!r}")
    tc = float(lag[m_cut])
    m_mid = int(np.searchsorted(lag, 0.5 * (1.0 + fit_from) * tc, side="right") - 1)

    def est(sel):
        ws = w[sel]
        Cm, Im = (ws @ C[sel]) / ws.sum(), (ws @ I[sel]) / ws.sum()
        D, tau, A, Itc, tail = _tail_estimate(lag, Cm, Im, m_cut, fit_from * tc, dim)
        early = _tail_estimate(lag, Cm, Im, m_mid, fit_from * tc, dim)
        late = _tail_estimate(lag, Cm, Im, m_cut, lag[m_mid], dim)
        return np.array([D, tau, A / Cm[0], Itc, tail, early[0], early[1], late[0], late[1]])

    full = est(np.ones(w.size, bool))

    def jack(labels):
        u = np.unique(labels)
        if u.size < 3:
            return np.full(full.size, math.nan)
        v = np.array([est(labels != g) for g in u])
        return np.sqrt((u.size - 1) / u.size * np.sum((v - v.mean(axis=0)) ** 2, axis=0))

    err = jack(np.arange(w.size))
    err_rep = jack(blocks["replica"])
    D, tau, a, Itc, tail, De, te, Dl, tl = full
    return {"D": D, "D_err": err[0], "D_err_replicas": err_rep[0], "tau_c": tau, "tau_c_err": err[1],
            "A_over_C0": a, "t_cut": tc, "fit_from_tau": fit_from * tc, "I_cut": Itc, "I_cut_err": err[3],
            "tail": tail, "tail_share": tail / D if D else math.nan,
            "D_early": De, "D_early_err": err[5], "tau_early": te, "D_late": Dl, "D_late_err": err[7],
            "tau_late": tl, "blocks": int(w.size), "replicas": int(np.unique(blocks["replica"]).size)}

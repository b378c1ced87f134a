"""The DSMC engine: one replica of gas + impurities in the HCS, in scaled variables.

Model (Sec. II and IV).  N2 gas particles (species 2) collide among themselves with α22; N1
impurities (species 1) collide only with gas particles, with α12, and only the impurity's
velocity changes (the tracer limit of Sec. IV: no 1–1 collisions, f2 unaffected).  Homogeneous
state: no spatial grid, collision partners drawn from the whole population, impurity
positions ℓ integrated only to measure their displacement.

Dimension d = 3 (hard spheres, the paper) or d = 2 (hard disks, cfg["dim"]); everything below
holds in both with σ^{d−1} for σ² and the solid angle of S^{d−1} where it enters.

Units.  Lengths in units with n2 σ2^{d−1} = 1, so ℓ = (ν0/v0) r of (3.24) is just the position
(ν0 = n2 σ2^{d−1} v0).
Velocities in units in which the gas thermal speed v0 = √(2T/m2) is 1 at the start of every
*sweep*; at the end of each sweep all velocities (gas and impurities) are multiplied by the
factor that restores it.  That uniform rescaling is only a change of unit, so the HCS, which
cools forever, is simulated without drift or underflow, and the measured state is the
stationary one of (2.13) and (2.16).  The clock is the scaled time τ of (3.24), dτ = v0 dt,
accumulated exactly from the gas energy between collisions; dℓ/dτ = c.

Scheme: exact event-driven simulation of the N-particle master equation by thinning
(uniformisation).  Within a sweep the velocities only change at collisions, so the candidate
events form a Poisson process with the constant majorant rate

    R = χ22 β_d G22 N2/2 + χ12 β_d (σ12/σ2)^{d−1} G12 N1,

G22 ≥ |c_i − c_j| (gas pairs), G12 ≥ |c1 − c2| (impurity–gas), each pair drawn uniformly and
accepted with probability g/G (per-pair rate χ β_d g / N, i.e. χ22 β_d ⟨g⟩ collisions per gas
particle per unit τ — eq. (2.2) integrated over σ̂), with β_d = ∫dσ̂ Θ(σ̂·ĝ)(σ̂·ĝ) over the unit
sphere S^{d−1} = π^{(d−1)/2}/Γ((d+1)/2): β_3 = π (the disk of radius σ seen along ĝ), β_2 = 2
(the diameter 2σ a disk sweeps).  For disks in a Maxwellian gas this is, per particle,
β_2 n σ ⟨|v − v'|⟩ = 2nσ√(πT/m) (|v − v'| is Rayleigh-distributed with mean √(πT/m)), i.e.
√(2π) per unit τ (2√(2π) for spheres; dsmc.estimates).  Candidates are generated in batches
and processed in *rounds*: an event is executed once every earlier event of the batch that
shares a particle with it has been, so disjoint events are updated together in bulk yet
every event sees exactly the velocities it would see one at a time in time order.  There is
no time step: the sweep length Δτ only sets how often the unit is reset and observables are
recorded.  The one approximation is the majorant: G is set from the largest speeds at the
sweep start times a safety factor, and any candidate found with g > G (accepted with
probability 1) is counted in `majorant_violations` — reported, and zero in practice.

Random numbers: one key per sweep from the replica's generator, and for candidate j of the
sweep the six uniforms number 6j+1 … 6j+6 of the splitmix64 sequence from that key
(`candidate_uniforms`).  Tying every number to its candidate makes the trajectory independent
of the order in which events are processed, so the compiled path (dsmc/_numba.py, extra
[fast]: one candidate at a time in time order) and these NumPy rounds give the same numbers
for the same seed, up to floating-point rounding.  engine='auto' picks numba when installed.
"""
from __future__ import annotations

import math
import mmap
import time
import warnings

import numpy as np

from tracerdiff.validate import size_ratio

from . import _numba
from .collisions import transfer_from_uniforms
from .estimates import chi12, chi22, sphere_flux

ENGINES = ("numpy", "numba")


# The random numbers of a sweep: candidate j uses the six uniforms number 6j+1 … 6j+6 of the
# splitmix64 sequence started at the sweep's key (Steele, Lea & Flood 2014; it passes BigCrush).
# Counter-based, so the NumPy rounds (in bulk, out of time order) and the compiled loop (one
# candidate at a time) use the same numbers for the same candidate.  Slot 0 gives the waiting
# time −ln(1 − u), slots 1–5 the event type/partners, the acceptance and the direction.
SPLITMIX_GAMMA = 0x9E3779B97F4A7C15
SPLITMIX_M1 = 0xBF58476D1CE4E5B9
SPLITMIX_M2 = 0x94D049BB133111EB
UNIFORMS_PER_CANDIDATE = 6


def candidate_uniforms(key: int, j0: int, m: int) -> np.ndarray:
    """(m, 6) uniforms in [0, 1) of candidates j0 … j0+m−1 of the sweep with this key.

    Column k of row j is number 6(j0 + j) + k + 1 of the sequence; the array is laid out
    column-major (each slot contiguous), the order the NumPy rounds read it in.
    """
    k = UNIFORMS_PER_CANDIDATE
    z = np.empty((k, m), dtype=np.uint64)
    z[:] = np.arange(k * j0 + 1, k * (j0 + m) + 1, k, dtype=np.uint64)
    z += np.arange(k, dtype=np.uint64)[:, None]
    z *= np.uint64(SPLITMIX_GAMMA)                 # uint64 arithmetic wraps modulo 2⁶⁴
    z += np.uint64(key)
    z ^= z >> np.uint64(30)
    z *= np.uint64(SPLITMIX_M1)
    z ^= z >> np.uint64(27)
    z *= np.uint64(SPLITMIX_M2)
    z ^= z >> np.uint64(31)
    z >>= np.uint64(11)
    return (z.astype(np.float64) * (1.0 / 9007199254740992.0)).T


_WARNED = []


class NumbaMissingWarning(RuntimeWarning):
    """engine='auto' without numba: the NumPy engine runs (a notice; --quiet drops it)."""


def resolve_engine(engine: str) -> str:
    """'auto' → 'numba' when numba imports, else 'numpy' (with a warning, once per process);
    'numba' without numba is an error."""
    if engine == "auto":
        if _numba.available():
            return "numba"
        if not _WARNED:
            _WARNED.append(True)
            warnings.warn("numba is not installed: DSMC runs on the NumPy engine (the same scheme "
                          "and numbers, about 5x slower); pip install 'tracerdiff[fast]' for the "
                          "compiled one", NumbaMissingWarning, stacklevel=3)
        return "numpy"
    if engine not in ENGINES:
        raise ValueError(f"engine must be 'auto', 'numpy' or 'numba', got {engine!r}")
    if engine == "numba" and not _numba.available():
        raise ValueError("engine='numba' needs numba: pip install 'tracerdiff[fast]' "
                         "(or use engine='numpy', the same scheme, about 4x slower)")
    return engine


# Sonine coefficients of f = f_M(x)[1 + Σ_k a_k S_k(x)], S_k = L_k^{(d/2−1)} (associated Laguerre),
# x = c²/(2⟨c²⟩/d), i.e. each species scaled by its own temperature.  Orthogonality with weight
# x^{d/2−1} e^{−x} gives a_k = ⟨S_k⟩ / ⟨S_k²⟩_M, ⟨S_k²⟩_M = Γ(k + d/2)/(k! Γ(d/2)); with
# ⟨x⟩ = d/2 exactly this is
#   a2 = ⟨x²⟩/((d/2)(d/2+1)) − 1                    = d/(d+2) ⟨c⁴⟩/⟨c²⟩² − 1,
#   a3 = 1 + 3 a2 − ⟨x³⟩/((d/2)(d/2+1)(d/2+2))     = 1 + 3 a2 − d²/((d+2)(d+4)) ⟨c⁶⟩/⟨c²⟩³,
# i.e. at d = 3: (3/5), (9/35); at d = 2: (1/2), (1/6).
# The paper's (2.14) is [1 + (c2/4)(x² − 5x + 15/4)] = [1 + (c2/2) L_2^{(1/2)}(x)], so c2 = 2 a2
# for the gas and, by (2.18) with x = θ v*², c1 = 2 b2 for the impurity (b_k: the a_k of f1).
def sonine_a2(m2: float, m4: float, dim: int = 3) -> float:
    """a2 from ⟨c²⟩, ⟨c⁴⟩ in d = dim dimensions (normalisation above): c2 = 2 a2 of (2.14)."""
    return (dim / (dim + 2.0)) * m4 / (m2 * m2) - 1.0


def sonine_a3(m2: float, m4: float, m6: float, dim: int = 3) -> float:
    """a3 from ⟨c²⟩, ⟨c⁴⟩, ⟨c⁶⟩ in d = dim dimensions (normalisation in the comment above)."""
    k3 = float(dim * dim) / float((dim + 2) * (dim + 4))
    return 1.0 + 3.0 * sonine_a2(m2, m4, dim) - k3 * m6 / (m2 * m2 * m2)


_HUGE = 2 << 20          # bytes in a transparent huge page (x86-64, arm64 with 4 KiB base pages)


def particle_array(rows: int) -> np.ndarray:
    """Zeroed float64 (rows, 4) array for per-particle rows that collisions read at random.

    From 512 KiB up it lives in 2 MiB-aligned anonymous memory advised MADV_HUGEPAGE
    (Linux; elsewhere, or if refused, ordinary pages).  Why: the partners of a candidate are
    random rows, so with 4 KiB pages nearly every read at 1e5 particles misses the TLB (the
    velocity array alone spans ~1200 pages); with 2 MiB pages it spans 3.  The numbers are
    unchanged — only where the rows live.  Measured: the compiled engine 1.45x faster at
    1e5 gas + 5e4 impurities (benchmarks/bench_dsmc.py speed)."""
    n = 8 * 4 * int(rows)
    if n < _HUGE // 4 or not hasattr(mmap, "MADV_HUGEPAGE"):
        return np.zeros((rows, 4))               # fits in L2 and a few TLB entries anyway
    size = -(-n // _HUGE) * _HUGE                # whole huge pages
    mm = mmap.mmap(-1, size + _HUGE, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS)
    try:
        mm.madvise(mmap.MADV_HUGEPAGE)
    except OSError:
        pass                                   # THP disabled: ordinary pages, same numbers
    raw = np.frombuffer(mm, dtype=np.uint8)    # keeps mm alive; anonymous memory is zero
    off = -raw.__array_interface__["data"][0] % _HUGE
    return raw[off:off + n].view(np.float64).reshape(rows, 4)


class HCSSimulation:
    """State and dynamics of one replica.  `observe()` then `sweep(T)`, repeatedly."""

    def __init__(self, cfg: dict, rng: np.random.Generator):
        self.rng = rng
        self.N2 = N2 = int(cfg["n_gas"])
        self.N1 = N1 = int(cfg["n_imp"])
        mu, omega = float(cfg["mu"]), float(cfg["omega"])
        self.mu = mu
        a12, a22 = float(cfg["alpha12"]), float(cfg["alpha22"])
        phi = float(cfg["phi"])
        self.dim = d = int(cfg.get("dim", 3))
        if d not in (2, 3):
            raise ValueError(f"dim must be 2 or 3, got {cfg.get('dim')!r}")
        self.chi22, self.chi12 = chi22(phi, d), chi12(phi, omega, d)
        self.beta = sphere_flux(d)                     # β_d: π for spheres, 2 for disks
        self.s2 = size_ratio(omega) ** (d - 1)         # (σ12/σ2)^{d−1}
        self.f22 = 0.5 * (1.0 + a22)                   # μ(1+α22) with μ = 1/2
        self.q22 = 0.5 * (1.0 - a22 * a22)             # energy loss per (σ̂·g)²
        self.f12 = (1.0 + a12) / (1.0 + mu)            # μ21 (1+α12)
        self.safety = float(cfg.get("safety", 1.05))
        self.K = max(int(cfg.get("batch_min", 4096)), int(cfg.get("batch_frac", 0.15) * (N2 + N1)))
        self.n_groups = int(cfg.get("n_groups", 8))
        self.v0fac = 2.0 / (float(d) * N2)             # v0² = (2/d)⟨c²⟩ over the gas
        self.half_d = 0.5 * d                          # ⟨c²⟩ = d/2 when v0 = 1
        self.engine = resolve_engine(cfg.get("engine", "auto"))
        if self.engine == "numba":
            self._nb_sweep = _numba.sweep_kernel()
            self._nb_end = _numba.end_sweep_kernel()
            self._counts = np.zeros(5, dtype=np.int64)

        # velocities and speeds side by side, one 32-byte row per particle: a candidate's
        # pre-rejection reads |c_a|, |c_b| and an accepted one then finds c_a, c_b in the same
        # cache lines; huge pages keep these random reads from missing the TLB (particle_array).
        # Columns 0 … d−1 the velocity, column 3 the speed; for disks column 2 stays 0, so the
        # compiled kernel runs the same row arithmetic in both dimensions.
        self._c4 = particle_array(N2 + N1)
        c = self._c4[:, :d]
        gas = rng.standard_normal((N2, d)) * math.sqrt(0.5)
        gas -= gas.mean(axis=0)                        # total gas momentum zero, conserved
        c[:N2] = gas
        g0 = float(cfg["init_gamma"])
        c[N2:] = rng.standard_normal((N1, d)) * math.sqrt(g0 / (2.0 * mu))   # ⟨c1²⟩ = dγ/(2μ)
        self.c = c                                       # view of _c4
        s2 = np.einsum("ij,ij->i", c, c)
        lam2 = self.half_d * N2 / s2[:N2].sum()
        c *= math.sqrt(lam2)
        self._s2 = s2 * lam2                            # |c|² cache, valid at sweep starts
        # impurity position ℓ and the time of its last velocity change side by side, one
        # 32-byte row (a single cache line) per impurity: an accepted impurity collision reads
        # and writes both, at a random row
        self._el4 = particle_array(N1)
        self.ell = self._el4[:, :d]
        self.tlast = self._el4[:, 3]
        self.spd = self._c4[:, 3]                        # |c|, kept current at every collision
        self.spd[:] = np.sqrt(self._s2)
        self._mom = _moments(self._s2, N2)               # for observe(), refreshed every sweep
        self.stamp = np.full(N2 + N1, -1, dtype=np.int64)
        self.serial = 0
        self.group = np.arange(N1) % self.n_groups
        self.group_size = np.bincount(self.group, minlength=self.n_groups).astype(float)

        self.tau = 0.0
        self.n_gg = 0
        self.n_ig = 0
        self.n_cand = 0
        self.n_viol = 0
        self.n_rounds = 0
        self.n_batches = 0

    # ------------------------------------------------------------------ observation
    def observe(self) -> dict:
        """Moments of the state at a sweep boundary; also sets the majorants for the next sweep."""
        N2 = self.N2
        m2g, m4g, m6g, M2sq, m2i, m4i, m6i, M1sq = self._mom
        M2 = math.sqrt(M2sq)
        M1 = math.sqrt(M1sq)
        self.G22 = self.safety * 2.0 * M2
        self.G12 = self.safety * (M1 + M2)
        return {
            "tau": self.tau,
            "coll": 2.0 * self.n_gg / N2,
            "gamma": self.mu * m2i / m2g,                    # T1/T = μ⟨c1²⟩/⟨c2²⟩
            "a2_gas": sonine_a2(m2g, m4g, self.dim),
            "a2_imp": sonine_a2(m2i, m4i, self.dim),
            "a3_gas": sonine_a3(m2g, m4g, m6g, self.dim),
            "a3_imp": sonine_a3(m2i, m4i, m6i, self.dim),
        }

    # ------------------------------------------------------------------ dynamics
    def sweep(self, T: float) -> tuple[float, float]:
        """Advance the clock by T in the current unit (v0 = 1 at entry); returns (Δτ, ln E0/E1)."""
        N2, N1 = self.N2, self.N1
        R22 = 0.5 * N2 * self.chi22 * self.beta * self.G22
        R12 = N1 * self.chi12 * self.beta * self.s2 * self.G12
        R = R22 + R12
        p_imp = R12 / R
        E0 = self._mom[0] * N2
        E = E0
        t = 0.0
        dtau = 0.0
        K = self.K
        # one key per sweep from the replica's generator; every candidate's random numbers
        # are then a function of (key, candidate index) — see `candidate_uniforms`
        key = int(self.rng.integers(0, 2 ** 64, dtype=np.uint64))
        if self.engine == "numba":
            cnt = self._counts
            cnt[:] = 0
            dtau, E = self._nb_sweep(np.uint64(key), T, R, self._c4, self._el4, cnt,
                                     N2, N1, p_imp, self.G12, self.G22, self.f22, self.q22,
                                     self.f12, self.v0fac, E, self.dim)
            self.n_gg += int(cnt[0])
            self.n_ig += int(cnt[1])
            self.n_viol += int(cnt[2])
            self.n_cand += int(cnt[3])
            self.n_batches += 1
        else:
            j0 = 0
            while True:
                u = candidate_uniforms(key, j0, K)
                j0 += K
                times = t + np.cumsum(-np.log1p(-u[:, 0])) * (1.0 / R)
                n = int(np.searchsorted(times, T, side="right"))
                done = n < K
                if n:
                    t_end = T if done else float(times[-1])
                    d, E = self._numpy_batch(times[:n], u[:n], p_imp, t, t_end, E)
                    dtau += d
                    t = t_end
                else:
                    dtau += math.sqrt(self.v0fac * E) * (T - t)
                    t = T
                if done:
                    break
        # flush impurity positions to the sweep end, then change unit so that v0 = 1 again.
        # Collisions conserve the gas momentum only to rounding, and the unit change
        # multiplies it by e^{ζ*Δτ/2} every sweep: left alone, rounding noise grows into a
        # bulk flow that swallows the fixed energy after ~35/ζ* units of τ (seen at α = 0.9,
        # τ ≈ 230: γ → μ, a2_imp → −0.4).  A Galilean shift of every velocity removes it.
        if self.engine == "numba":
            E1 = self._nb_end(self._c4, self._el4, T, N2, self._s2, self._mom, self.half_d)
        else:
            self.ell += self.c[N2:] * (T - self.tlast)[:, None]
            self.tlast[:] = 0.0
            self.c -= self.c[:N2].mean(axis=0)
            s2 = np.einsum("ij,ij->i", self.c, self.c)
            E1 = float(s2[:N2].sum())
            lam2 = self.half_d * N2 / E1
            self.c *= math.sqrt(lam2)
            self._s2 = s2 * lam2
            self.spd[:] = np.sqrt(self._s2)
            self._mom = _moments(self._s2, N2)
        self.tau += dtau
        return dtau, math.log(E0 / E1)

    def _numpy_batch(self, times, u, p_imp, t, t_end, E):
        """Execute the candidates of one batch (NumPy rounds); return (Δτ over [t, t_end], E)."""
        g_idx, g_de = self._batch(times, u, p_imp)
        # τ = ∫ v0 dt with v0 piecewise constant between energy-losing collisions
        if g_idx.size:
            order = np.argsort(g_idx, kind="stable")
            tg = times[g_idx[order]]
            Es = E - np.concatenate(([0.0], np.cumsum(g_de[order])))
            bounds = np.concatenate(([t], tg, [t_end]))
            return float(np.dot(np.sqrt(self.v0fac * Es), np.diff(bounds))), float(Es[-1])
        return math.sqrt(self.v0fac * E) * (t_end - t), E

    def _batch(self, times: np.ndarray, u: np.ndarray, p_imp: float):
        """Decode the candidates of a batch and execute them in dependency rounds."""
        N2, N1 = self.N2, self.N1
        n = times.size
        r = u.T[1:]                  # (5, n): type/first partner, second partner, accept, direction
        x = r[0]
        imp = x < p_imp
        # one uniform gives the event type and, rescaled, the first partner a (gas row, or
        # impurity row N2 + i); b is a gas partner ≠ a; u decides acceptance
        ua = np.where(imp, x * (1.0 / p_imp), (x - p_imp) * (1.0 / (1.0 - p_imp)))
        a = (ua * np.where(imp, N1, N2)).astype(np.int64)
        np.minimum(a, np.where(imp, N1 - 1, N2 - 1), out=a)
        a += imp * N2
        b = (r[1] * np.where(imp, N2, N2 - 1)).astype(np.int64)
        np.minimum(b, N2 - 1, out=b)
        b += (~imp) & (b >= a)
        u = r[2] * np.where(imp, self.G12, self.G22)     # acceptance threshold u·G
        self.n_cand += n
        self.n_batches += 1

        # Rounds: an event is ready when it is the earliest remaining event of both its
        # particles.  "Earliest" via a stamp array: each round gives its events serial numbers
        # above every earlier stamp, decreasing in time, so a max-scatter leaves each
        # particle's earliest remaining event — no reset needed between rounds.
        stamp = self.stamp
        ga_idx, ga_de = [], []
        rem = None
        A, B = a, b
        m = n
        while m:
            serial = np.arange(self.serial + m - 1, self.serial - 1, -1)
            self.serial += m
            np.maximum.at(stamp, A, serial)
            np.maximum.at(stamp, B, serial)
            ready = (stamp[A] == serial) & (stamp[B] == serial)
            if rem is None:
                e = np.flatnonzero(ready)
            else:
                e = rem[ready]
            idx, de = self._execute(e, A[ready], B[ready], imp[e], u[e], times[e], r[3, e], r[4, e])
            if idx is not None:
                ga_idx.append(idx)
                ga_de.append(de)
            nr = ~ready
            rem = np.flatnonzero(nr) if rem is None else rem[nr]
            A, B = A[nr], B[nr]
            m = rem.size
            self.n_rounds += 1
        if ga_idx:
            return np.concatenate(ga_idx), np.concatenate(ga_de)
        return np.empty(0, dtype=np.int64), np.empty(0)

    def _execute(self, e, A, B, im, thr, te, w0, w1):
        """Accept/reject disjoint candidates e against current velocities; apply collisions."""
        spd = self.spd
        # cheap exact pre-rejection: g ≤ |c_a| + |c_b|, so u·G ≥ |c_a| + |c_b| means reject
        k0 = np.flatnonzero(thr < spd[A] + spd[B])
        if k0.size == 0:
            return None, None
        e, A, B, im, thr, te, w0, w1 = e[k0], A[k0], B[k0], im[k0], thr[k0], te[k0], w0[k0], w1[k0]
        c = self.c
        d = self.dim
        # rows of the contiguous (N, 4) array: np.take on the strided (N, d) view is ~5x slower
        ca = np.take(self._c4, A, axis=0)[:, :d]
        cb = np.take(self._c4, B, axis=0)[:, :d]
        g = ca - cb
        gn = np.sqrt(np.einsum("ij,ij->i", g, g))
        self.n_viol += int(np.count_nonzero(gn > np.where(im, self.G12, self.G22)))
        acc = np.flatnonzero(thr < gn)
        if acc.size == 0:
            return None, None
        p = transfer_from_uniforms(g[acc], gn[acc], w0[acc], w1[acc])   # (σ̂·g)σ̂, collisions.py
        imp_acc = im[acc]
        gi = np.flatnonzero(~imp_acc)
        ii = np.flatnonzero(imp_acc)
        out_idx = out_de = None
        if gi.size:
            k = acc[gi]
            pg = p[gi]
            d = self.f22 * pg
            na = ca[k] - d
            nb = cb[k] + d
            Ak, Bk = A[k], B[k]
            c[Ak] = na
            c[Bk] = nb
            spd[Ak] = np.sqrt(np.einsum("ij,ij->i", na, na))
            spd[Bk] = np.sqrt(np.einsum("ij,ij->i", nb, nb))
            self.n_gg += gi.size
            out_idx = e[k]
            out_de = self.q22 * np.einsum("ij,ij->i", pg, pg)
        if ii.size:
            k = acc[ii]
            Ak = A[k]
            i = Ak - self.N2
            t_k = te[k]
            cak = ca[k]
            # position: exact free flight since the impurity's last velocity change
            self.ell[i] += cak * (t_k - self.tlast[i])[:, None]
            self.tlast[i] = t_k
            na = cak - self.f12 * p[ii]
            c[Ak] = na
            spd[Ak] = np.sqrt(np.einsum("ij,ij->i", na, na))
            self.n_ig += ii.size
        return out_idx, out_de


def _moments(s2: np.ndarray, N2: int) -> np.ndarray:
    """⟨c²⟩, ⟨c⁴⟩, ⟨c⁶⟩, max c² of the gas, then of the impurities (the numba path: _numba.py)."""
    out = np.empty(8)
    for k, x in ((0, s2[:N2]), (4, s2[N2:])):
        x2 = x * x
        out[k:k + 4] = x.mean(), x2.mean(), (x2 * x).mean(), x.max()
    return out


#: bin edges of the impurity speed histogram, in x = |c1|/√⟨c1²⟩ (scaled by its own temperature)
HIST_EDGES = np.linspace(0.0, 4.0, 81)


def speed_histogram(s2: np.ndarray) -> np.ndarray:
    """Counts of x = |c|/√⟨c²⟩ in HIST_EDGES (speeds beyond the last edge go to the last bin)."""
    nb = HIST_EDGES.size - 1
    x = np.sqrt(s2 / s2.mean())
    k = np.minimum((x * (nb / HIST_EDGES[-1])).astype(np.int64), nb - 1)
    return np.bincount(k, minlength=nb).astype(float)


def run_replica(cfg: dict, seed, progress=None) -> dict:
    """Relax, then measure; return plain arrays/scalars (see `analysis` for their use).

    cfg: resolved settings (see runner.Settings.resolved).  seed: a SeedSequence (or int).
    progress: optional callable(fraction in [0, 1]).
    """
    rng = np.random.default_rng(seed)
    sim = HCSSimulation(cfg, rng)
    t_wall = time.perf_counter()          # after the constructor: numba's compile time excluded
    N2, N1, G = sim.N2, sim.N1, sim.n_groups
    dt = float(cfg["dt"])
    relax_coll = float(cfg["relax"])
    n_win, ws = int(cfg["n_windows"]), int(cfg["window_sweeps"])
    L, stride = int(cfg["gk_lag_sweeps"]), int(cfg["gk_stride"])
    est_relax_sweeps = max(1, int(cfg.get("relax_sweeps_estimate", 1)))
    total_est = est_relax_sweeps + n_win * ws

    relax_rec = []
    while True:
        obs = sim.observe()
        relax_rec.append(obs)
        if obs["coll"] >= relax_coll:
            break
        sim.sweep(dt)
        if progress:
            progress(min(0.999, len(relax_rec) / total_est))
    relax_sweeps = len(relax_rec) - 1
    coll_relax = relax_rec[-1]["coll"]
    tau_relax = relax_rec[-1]["tau"]
    total = relax_sweeps + n_win * ws

    grp, gsz = sim.group, sim.group_size
    tau_w = np.zeros((n_win, ws + 1))
    msd_wg = np.zeros((n_win, G, ws + 1))
    gk_I = np.zeros((G, L + 1))
    gk_C = np.zeros((G, L + 1))
    gk_n = np.zeros(L + 1)
    gk_tau = np.zeros(L + 1)
    moments = []
    hist = np.zeros(HIST_EDGES.size - 1)
    dtaus, lnEs = [], []
    for w in range(n_win):
        ell0 = sim.ell.copy()
        tau0 = sim.tau
        origins = []   # (k0, c1 copy, ell copy, tau)
        for k in range(ws + 1):
            if k > 0:
                dtau, lnE = sim.sweep(dt)
                dtaus.append(dtau)
                lnEs.append(lnE)
                if progress:
                    progress(min(0.999, (relax_sweeps + w * ws + k) / total))
            obs = sim.observe()
            if k < ws or w == n_win - 1:
                moments.append(obs)   # boundaries shared by windows are counted once
                hist += speed_histogram(sim._s2[N2:])
            tau_w[w, k] = sim.tau - tau0
            d = sim.ell - ell0
            msd_wg[w, :, k] = np.bincount(grp, weights=np.einsum("ij,ij->i", d, d), minlength=G) / gsz
            c1 = sim.c[N2:]
            if k % stride == 0 and k + L <= ws:
                origins.append((k, c1.copy(), sim.ell.copy(), sim.tau))
            keep = []
            for (k0, c0, l0, t0) in origins:
                m = k - k0
                gk_C[:, m] += np.bincount(grp, weights=np.einsum("ij,ij->i", c0, c1), minlength=G) / gsz
                gk_I[:, m] += np.bincount(grp, weights=np.einsum("ij,ij->i", c0, sim.ell - l0),
                                          minlength=G) / (float(sim.dim) * gsz)
                gk_n[m] += 1
                gk_tau[m] += sim.tau - t0
                if m < L:
                    keep.append((k0, c0, l0, t0))
            origins = keep

    wall = time.perf_counter() - t_wall
    if progress:
        progress(1.0)
    mom = {key: np.array([o[key] for o in moments])
           for key in ("tau", "gamma", "a2_gas", "a2_imp", "a3_gas", "a3_imp")}
    rel = {key: np.array([o[key] for o in relax_rec]) for key in ("tau", "coll", "gamma", "a2_gas", "a2_imp")}
    return {
        "tau_w": tau_w, "msd_wg": msd_wg,
        "gk_I": gk_I, "gk_C": gk_C, "gk_n": gk_n, "gk_tau": gk_tau,
        "group_size": gsz,
        "m_tau": mom["tau"], "m_gamma": mom["gamma"], "m_a2_gas": mom["a2_gas"], "m_a2_imp": mom["a2_imp"],
        "m_a3_gas": mom["a3_gas"], "m_a3_imp": mom["a3_imp"], "speed_hist": hist,
        "speed_hist_edges": HIST_EDGES, "engine": sim.engine,
        "sweep_dtau": np.array(dtaus), "sweep_lnE": np.array(lnEs),
        "r_tau": rel["tau"], "r_coll": rel["coll"], "r_gamma": rel["gamma"],
        "r_a2_gas": rel["a2_gas"], "r_a2_imp": rel["a2_imp"],
        "relax_sweeps": relax_sweeps, "coll_relax": coll_relax, "tau_relax": tau_relax,
        "tau_total": sim.tau, "coll_total": 2.0 * sim.n_gg / N2,
        "n_gg": sim.n_gg, "n_ig": sim.n_ig, "n_candidates": sim.n_cand,
        "majorant_violations": sim.n_viol, "n_rounds": sim.n_rounds, "n_batches": sim.n_batches,
        "wall_s": wall,
    }

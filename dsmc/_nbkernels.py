"""numba kernels of the compiled path (imported only by dsmc/_numba.py, when numba is installed).

Module-level functions so that numba's on-disk cache (cache=True) is used: a second process
loads them instead of compiling again.  See dsmc/_numba.py for what they do and why they give
the NumPy path's numbers.
"""
import math

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from .engine import SPLITMIX_GAMMA, SPLITMIX_M1, SPLITMIX_M2

GAM = np.uint64(SPLITMIX_GAMMA)
M1 = np.uint64(SPLITMIX_M1)
M2 = np.uint64(SPLITMIX_M2)
S30, S27, S31, S11 = np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(11)
TO_UNIT = 1.0 / 9007199254740992.0


@intrinsic
def prefetch(typingctx, arr, idx):
    """prefetch(array2d, row): a read hint for the row's cache line (llvm.prefetch)."""
    sig = types.void(arr, idx)

    def codegen(context, builder, signature, args):
        aryty = signature.args[0]
        ary = context.make_array(aryty)(context, builder, args[0])
        zero = context.get_constant(types.intp, 0)
        ptr = cgutils.get_item_pointer(context, builder, aryty, ary, [args[1], zero])
        i8p = ir.IntType(8).as_pointer()
        i32 = ir.IntType(32)
        fnty = ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "llvm.prefetch.p0")
        builder.call(fn, [builder.bitcast(ptr, i8p), ir.Constant(i32, 0), ir.Constant(i32, 3),
                          ir.Constant(i32, 1)])
        return context.get_dummy_value()

    return sig, codegen



@numba.njit(inline="always")
def uniform(state):
    z = state
    z = (z ^ (z >> S30)) * M1
    z = (z ^ (z >> S27)) * M2
    z = z ^ (z >> S31)
    return float(z >> S11) * TO_UNIT

#: candidates decoded per block by the vectorised `_fill` (their uniforms, partners and
#: thresholds), then executed one at a time; a power of 2, small enough to stay in L1
BLOCK = 512
#: how many candidates ahead the rows of c (and the impurity's el row) are prefetched
LOOK = 16


@numba.njit(inline="always")
def _fill(base0, n, p_imp, inv_p, inv_q, N1, N2, G12, G22, W, A, B, TH):
    """Candidates 0 … n−1 counted from the key state `base0`: W = 1 − u0 (the clock's factor),
    partners (A, B) and acceptance thresholds TH = u3·G, decoded exactly as
    engine.HCSSimulation._batch does.  No branches and no state: LLVM vectorises it (the
    splitmix64 multiplies in SIMD lanes), which is most of the per-candidate work."""
    step = GAM * np.uint64(6)
    n1f = float(N1)
    n2f = float(N2)
    n2m = float(N2 - 1)
    for j in range(n):
        base = base0 + np.uint64(j) * step
        W[j] = 1.0 - uniform(base + GAM)
        x = uniform(base + GAM * np.uint64(2))
        r1 = uniform(base + GAM * np.uint64(3))
        r2 = uniform(base + GAM * np.uint64(4))
        imp = x < p_imp
        # one uniform: event type, then rescaled, the first partner (impurity row N2 + i or a
        # gas row); b a gas partner ≠ a — the same float operations as the NumPy rounds
        ua = (x * inv_p) if imp else ((x - p_imp) * inv_q)
        a = min(int(ua * (n1f if imp else n2f)), (N1 - 1) if imp else (N2 - 1))
        b = min(int(r1 * (n2f if imp else n2m)), N2 - 1)
        A[j] = a + N2 if imp else a
        B[j] = b if (imp or b < a) else b + 1
        TH[j] = r2 * (G12 if imp else G22)


@numba.njit(cache=True, boundscheck=False)
def sweep(key, T, R, c, el, cnt, N2, N1, p_imp,
          G12, G22, f22, q22, f12, v0fac, E, dim):
    """One sweep of length T: c (N, 4) = velocity, |c| per particle; el (N1, 4) = impurity
    position ℓ and the time of its last velocity change; cnt += (gas–gas, impurity–gas,
    majorant violations, candidates).  Returns (Δτ, E at the end).  dim = 3 (spheres) or 2
    (disks: column 2 of c and el is 0 and stays 0, so only the direction of a collision
    differs — collisions.py)."""
    inv_R = 1.0 / R
    inv_p = 1.0 / p_imp
    inv_q = 1.0 / (1.0 - p_imp)
    two_pi = 2.0 * math.pi
    step = GAM * np.uint64(6)
    dtau = 0.0
    tprev = 0.0                 # time of the last gas–gas collision (v0 changes there)
    # The clock: S_j = Σ_{i≤j} −ln(1 − u_i,0) = S_fold − ln P_j with P_j the running product
    # of (1 − u), so a candidate costs a multiply, not a logarithm; the logarithm is taken
    # only at accepted events (which need their time) and when P nears underflow.
    # t_j > T  ⟺  P_j < exp(S_fold − R T).
    P = 1.0
    S_fold = 0.0
    RT = R * T
    P_end = math.exp(-RT)
    ncand = 0
    ngg = 0
    nig = 0
    nviol = 0
    v0 = math.sqrt(v0fac * E)   # gas thermal speed at the current energy
    W = np.empty(BLOCK)
    A = np.empty(BLOCK, dtype=np.int64)
    B = np.empty(BLOCK, dtype=np.int64)
    TH = np.empty(BLOCK)
    base0 = np.uint64(key)      # + (j+1)·6·GAM … : candidate j of the block, slot 0 …
    running = True
    while running:
        _fill(base0, BLOCK, p_imp, inv_p, inv_q, N1, N2, G12, G22, W, A, B, TH)
        for j in range(LOOK):
            prefetch(c, A[j])
            prefetch(c, B[j])
        for j in range(BLOCK):
            P *= W[j]
            if P < P_end:
                running = False
                break
            if P < 1e-280:
                S_fold -= math.log(P)
                P = 1.0
                P_end = math.exp(S_fold - RT)
            ncand += 1
            # the random rows several candidates ahead are fetched while this one is
            # processed, so their cache misses overlap; an impurity's el row too, which only
            # an accepted event reads (row 0, always cached, stands in for a gas candidate:
            # no branch)
            if j + LOOK < BLOCK:
                an = A[j + LOOK]
                prefetch(c, an)
                prefetch(c, B[j + LOOK])
                prefetch(el, an - N2 if an >= N2 else 0)
            a = A[j]
            b = B[j]
            thr = TH[j]
            # cheap exact pre-rejection: g ≤ |c_a| + |c_b|
            if not thr < c[a, 3] + c[b, 3]:
                continue
            imp = a >= N2
            G = G12 if imp else G22
            g0 = c[a, 0] - c[b, 0]
            g1 = c[a, 1] - c[b, 1]
            g2 = c[a, 2] - c[b, 2]
            gn = math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
            if gn > G:
                nviol += 1
            if not thr < gn:
                continue
            cb = base0 + np.uint64(j) * step
            tj = (S_fold - math.log(P)) * inv_R
            if dim == 3:
                z = 2.0 * uniform(cb + GAM * np.uint64(5)) - 1.0
                ph = two_pi * uniform(cb + GAM * np.uint64(6))
                rr = math.sqrt(max(0.0, 1.0 - z * z))
                p0 = 0.5 * (g0 - gn * (rr * math.cos(ph)))
                p1 = 0.5 * (g1 - gn * (rr * math.sin(ph)))
                p2 = 0.5 * (g2 - gn * z)
            else:
                # disks: s = sin θ uniform, (σ̂·g)σ̂ = (1 − s²) g + s√(1 − s²) g⊥
                sn = 2.0 * uniform(cb + GAM * np.uint64(5)) - 1.0
                cs = 1.0 - sn * sn
                sq = sn * math.sqrt(max(0.0, cs))
                p0 = cs * g0 - sq * g1
                p1 = cs * g1 + sq * g0
                p2 = 0.0
            if imp:
                i = a - N2
                dt = tj - el[i, 3]
                el[i, 0] += c[a, 0] * dt
                el[i, 1] += c[a, 1] * dt
                el[i, 2] += c[a, 2] * dt
                el[i, 3] = tj
                c[a, 0] -= f12 * p0
                c[a, 1] -= f12 * p1
                c[a, 2] -= f12 * p2
                c[a, 3] = math.sqrt(c[a, 0] * c[a, 0] + c[a, 1] * c[a, 1] + c[a, 2] * c[a, 2])
                nig += 1
            else:
                d0 = f22 * p0
                d1 = f22 * p1
                d2 = f22 * p2
                c[a, 0] -= d0
                c[a, 1] -= d1
                c[a, 2] -= d2
                c[b, 0] += d0
                c[b, 1] += d1
                c[b, 2] += d2
                c[a, 3] = math.sqrt(c[a, 0] * c[a, 0] + c[a, 1] * c[a, 1] + c[a, 2] * c[a, 2])
                c[b, 3] = math.sqrt(c[b, 0] * c[b, 0] + c[b, 1] * c[b, 1] + c[b, 2] * c[b, 2])
                # τ = ∫ v0 dt, v0 constant between energy-losing collisions
                dtau += v0 * (tj - tprev)
                tprev = tj
                E -= q22 * (p0 * p0 + p1 * p1 + p2 * p2)
                v0 = math.sqrt(v0fac * E)
                ngg += 1
        base0 += np.uint64(BLOCK) * step
    dtau += v0 * (T - tprev)
    cnt[0] += ngg
    cnt[1] += nig
    cnt[2] += nviol
    cnt[3] += ncand
    return dtau, E


@numba.njit(cache=True, boundscheck=False)
def end_sweep(c, el, T, N2, s2, mom, half_d):
    """Flush the impurity positions to T, remove the gas drift, rescale to v0 = 1 (⟨c²⟩ =
    half_d = d/2 over the gas); s2 = |c|², mom = the gas and impurity moments of
    engine._moments.  Returns the gas Σ|c|² before the rescaling.  Three passes over c (drift; shift and |c|²; rescale and moments); every sum
    runs over the particles in index order in a scalar accumulator, as the NumPy path's."""
    N = c.shape[0]
    for i in range(N2, N):
        k = i - N2
        dt = T - el[k, 3]
        el[k, 0] += c[i, 0] * dt
        el[k, 1] += c[i, 1] * dt
        el[k, 2] += c[i, 2] * dt
        el[k, 3] = 0.0
    u0 = 0.0
    u1 = 0.0
    u2 = 0.0
    for i in range(N2):
        u0 += c[i, 0]
        u1 += c[i, 1]
        u2 += c[i, 2]
    u0 /= N2
    u1 /= N2
    u2 /= N2
    E1 = 0.0
    for i in range(N):
        x0 = c[i, 0] - u0
        x1 = c[i, 1] - u1
        x2 = c[i, 2] - u2
        c[i, 0] = x0
        c[i, 1] = x1
        c[i, 2] = x2
        q = x0 * x0 + x1 * x1 + x2 * x2
        s2[i] = q
        if i < N2:
            E1 += q
    lam2 = half_d * N2 / E1
    lam = math.sqrt(lam2)
    for o, lo, hi in ((0, 0, N2), (4, N2, N)):
        m1 = 0.0
        m2 = 0.0
        m3 = 0.0
        mx = 0.0
        for i in range(lo, hi):
            c[i, 0] *= lam
            c[i, 1] *= lam
            c[i, 2] *= lam
            q = s2[i] * lam2
            s2[i] = q
            c[i, 3] = math.sqrt(q)
            q2 = q * q
            m1 += q
            m2 += q2
            m3 += q2 * q
            mx = max(mx, q)
        n = hi - lo
        mom[o] = m1 / n
        mom[o + 1] = m2 / n
        mom[o + 2] = m3 / n
        mom[o + 3] = mx
    return E1

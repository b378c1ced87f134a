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

LOOK = 8                    # candidates decoded ahead (a power of 2)

@numba.njit(inline="always")
def decode(base, p_imp, inv_p, inv_q, N1, N2):
    """Partners (a, b) of the candidate at `base`, exactly as engine.HCSSimulation._batch."""
    x = uniform(base + GAM * np.uint64(2))
    r1 = uniform(base + GAM * np.uint64(3))
    if x < p_imp:
        a = int((x * inv_p) * N1)
        if a > N1 - 1:
            a = N1 - 1
        a += N2
        b = int(r1 * N2)
        if b > N2 - 1:
            b = N2 - 1
    else:
        a = int(((x - p_imp) * inv_q) * N2)
        if a > N2 - 1:
            a = N2 - 1
        b = int(r1 * (N2 - 1))
        if b > N2 - 1:
            b = N2 - 1
        if b >= a:
            b += 1
    return a, b


@numba.njit(cache=True, boundscheck=False)
def sweep(key, T, R, c, ell, tlast, cnt, N2, N1, p_imp,
          G12, G22, f22, q22, f12, v0fac, E):
    inv_R = 1.0 / R
    inv_p = 1.0 / p_imp
    inv_q = 1.0 / (1.0 - p_imp)
    two_pi = 2.0 * math.pi
    step = GAM * np.uint64(6)
    base = np.uint64(key)       # + (k+1)·GAM: slot k of the current candidate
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
    # Software pipeline: the partners of candidate j + LOOK are decoded (and their rows
    # prefetched) while candidate j is processed, so the random reads of several
    # candidates are in flight together instead of one cache miss after another.
    ring_a = np.empty(LOOK, dtype=np.int64)
    ring_b = np.empty(LOOK, dtype=np.int64)
    ahead = np.uint64(key)
    for k in range(LOOK):
        ring_a[k], ring_b[k] = decode(ahead, p_imp, inv_p, inv_q, N1, N2)
        ahead += step
    slot = 0
    while True:
        P *= 1.0 - uniform(base + GAM)
        if P < P_end:
            break
        if P < 1e-280:
            S_fold -= math.log(P)
            P = 1.0
            P_end = math.exp(S_fold - RT)
        ncand += 1
        a = ring_a[slot]
        b = ring_b[slot]
        na, nb = decode(ahead, p_imp, inv_p, inv_q, N1, N2)
        ring_a[slot] = na
        ring_b[slot] = nb
        prefetch(c, na)
        prefetch(c, nb)
        ahead += step
        slot = (slot + 1) & (LOOK - 1)
        r2 = uniform(base + GAM * np.uint64(4))
        cb = base
        base += step
        imp = a >= N2
        G = G12 if imp else G22
        thr = r2 * G
        if not thr < c[a, 3] + c[b, 3]:
            continue
        g0 = c[a, 0] - c[b, 0]
        g1 = c[a, 1] - c[b, 1]
        g2 = c[a, 2] - c[b, 2]
        gn = math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
        if gn > G:
            cnt[2] += 1
        if not thr < gn:
            continue
        z = 2.0 * uniform(cb + GAM * np.uint64(5)) - 1.0
        ph = two_pi * uniform(cb + GAM * np.uint64(6))
        tj = (S_fold - math.log(P)) * inv_R
        rr = math.sqrt(max(0.0, 1.0 - z * z))
        p0 = 0.5 * (g0 - gn * (rr * math.cos(ph)))
        p1 = 0.5 * (g1 - gn * (rr * math.sin(ph)))
        p2 = 0.5 * (g2 - gn * z)
        if imp:
            i = a - N2
            dt = tj - tlast[i]
            ell[i, 0] += c[a, 0] * dt
            ell[i, 1] += c[a, 1] * dt
            ell[i, 2] += c[a, 2] * dt
            tlast[i] = tj
            c[a, 0] -= f12 * p0
            c[a, 1] -= f12 * p1
            c[a, 2] -= f12 * p2
            c[a, 3] = math.sqrt(c[a, 0] * c[a, 0] + c[a, 1] * c[a, 1] + c[a, 2] * c[a, 2])
            cnt[1] += 1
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
            dtau += math.sqrt(v0fac * E) * (tj - tprev)
            tprev = tj
            E -= q22 * (p0 * p0 + p1 * p1 + p2 * p2)
            cnt[0] += 1
    dtau += math.sqrt(v0fac * E) * (T - tprev)
    cnt[3] += ncand
    return dtau, E



@numba.njit(cache=True, boundscheck=False)
def end_sweep(c, ell, tlast, T, N2, s2, mom):
    N = c.shape[0]
    for i in range(N2, N):
        k = i - N2
        dt = T - tlast[k]
        ell[k, 0] += c[i, 0] * dt
        ell[k, 1] += c[i, 1] * dt
        ell[k, 2] += c[i, 2] * dt
        tlast[k] = 0.0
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
        c[i, 0] -= u0
        c[i, 1] -= u1
        c[i, 2] -= u2
        q = c[i, 0] * c[i, 0] + c[i, 1] * c[i, 1] + c[i, 2] * c[i, 2]
        s2[i] = q
        if i < N2:
            E1 += q
    lam2 = 1.5 * N2 / E1
    lam = math.sqrt(lam2)
    for k in range(8):
        mom[k] = 0.0
    for i in range(N):
        c[i, 0] *= lam
        c[i, 1] *= lam
        c[i, 2] *= lam
        q = s2[i] * lam2
        s2[i] = q
        c[i, 3] = math.sqrt(q)
        o = 0 if i < N2 else 4
        q2 = q * q
        mom[o] += q
        mom[o + 1] += q2
        mom[o + 2] += q2 * q
        if q > mom[o + 3]:
            mom[o + 3] = q
    for o, n in ((0, N2), (4, N - N2)):
        mom[o] /= n
        mom[o + 1] /= n
        mom[o + 2] /= n
    return E1


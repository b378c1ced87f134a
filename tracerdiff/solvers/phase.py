"""The ordered-phase check: is an impurity beyond the Santos–Dufty point μ_c?

Beyond μ_c the maximum of the impurity's speed distribution Φ1 leaves c = 0 (Santos & Dufty,
PRL 87, 254301 (2001)): no Sonine order around a Maxwellian at rest applies there.  The check
decides by the sign of Φ1''(0) of the tail-resolving solution (solvers/grid.py), only for points
that the Maxwellian estimate of μ_c cannot settle.
"""
import numpy as np

from generated import _kernels as kernels

from ..status import OK
from ..validate import collision_scale
from .grid import DEFAULT_GRID, hcs_point, sonine_background
from .maxwellian import mu_c_estimate

ORDERED_SURE = 3.0         # μ above this × the Maxwellian μ_c estimate: ordered without a solve


# The check of `ordered_phase` needs the sign of Φ1''(0), not γ to 1e-6: the default grid
# without its ordered-phase and resolution refinements (those only on an unresolved check).
CHECK_GRID = dict(DEFAULT_GRID)


def _is_ordered(alpha, mu, omega, alpha22, phi):
    g = CHECK_GRID
    # the order-5 Sonine gas: this decides the sign of Φ1''(0), which the gas's tail hardly
    # moves, and a tail-resolved gas solve per new α22 would cost more than the check
    *coef, z = sonine_background(alpha22)
    zeta = float(kernels.chi22(phi)) * z
    scale = float(collision_scale(omega, phi))
    with np.errstate(under="ignore"):        # the exponential tail underflows harmlessly
        h = hcs_point(alpha, mu, scale, coef, zeta, g["n"], g["m"], g["q"], g["scale"], g["cut"], refine=0)
        if h.status != OK:
            h = hcs_point(alpha, mu, scale, coef, zeta, g["n"], g["m"], g["q"], g["scale"], g["cut"])
    return h.status == OK and h.curvature0() > 0


def ordered_phase(alpha, mu, omega, alpha22, phi, margin=1.0, dim=3):
    """Boolean mask: the impurity is beyond the Santos–Dufty point (Φ1's maximum off c = 0,
    Φ1''(0) > 0 on the exact HCS).  Only points above `margin` × the Maxwellian estimate
    μ_c + 1 = χ12(1+α12)(1+ω)²/(√2 χ22 (1−α22²)) (`maxwellian.mu_c_estimate`) can be ordered: the exact μ_c lies
    between 1.026 and 1.92 × the estimate at every (α, ω) charted in benchmarks/bench_exact.py
    (results/mu_c.csv).
    Above ORDERED_SURE × the estimate (where the estimate is ≥ 1, the heavy-impurity regime it
    is made for) a point is taken as ordered without a solve; in between, one HCS solve decides,
    and points that share (α12, α22, ω, φ) and differ in μ (a scan) are ordered above one μ_c,
    so their boundary is found by bisection over the sorted μ's (log2 of their number of
    solves); arrays of equal shape.

    Hard disks (dim = 2): the tail-resolving HCS solve is not available in two dimensions, so
    every point above the Maxwellian estimate for disks is taken as ordered (conservative: NaN
    rather than a Sonine number past μ_c; in 3-D the exact μ_c lies above the estimate)."""
    al, mu_, om, al22, ph = (np.ravel(np.asarray(x, dtype=float)) for x in
                             np.broadcast_arrays(alpha, mu, omega, alpha22, phi))
    est = mu_c_estimate(al, al22, om, ph, dim=dim)
    if dim != 3:
        return (mu_ > est).reshape(np.broadcast(alpha, mu, omega, alpha22, phi).shape)
    sure = (est >= 1) & (mu_ > ORDERED_SURE * est)
    out = sure.copy()
    cand = np.nonzero((mu_ > margin * est) & ~sure)[0]
    groups = {}
    for i in cand:
        groups.setdefault((al[i], al22[i], om[i], ph[i]), []).append(i)
    for (a12, a22, w, p), idx in groups.items():
        idx = sorted(idx, key=lambda i: mu_[i])
        lo, hi = 0, len(idx)                 # first ordered position lies in [lo, hi]
        while lo < hi:
            mid = (lo + hi) // 2
            if _is_ordered(a12, float(mu_[idx[mid]]), w, a22, p):
                hi = mid
            else:
                lo = mid + 1
        out[idx[lo:]] = True
    return out.reshape(np.broadcast(alpha, mu, omega, alpha22, phi).shape)

"""The compiled path of the engine (optional extra ``[fast]``: numba).

The kernels (dsmc/_nbkernels.py) execute the candidates of one sweep of the thinning scheme
(engine.py module doc) one at a time in time order, after decoding them in vectorised blocks of
512 (their uniforms, partners and thresholds depend on the key alone, not on the state, so
decoding ahead changes nothing).  They use exactly the random numbers the
NumPy rounds use — the same six uniforms per candidate from the counter-based stream of
`engine.candidate_uniforms`, decoded the same way — so for one seed the two paths follow the
same trajectory, identical up to floating-point rounding (a few sums are taken in another
order, and the clock is summed as the logarithm of a product); the NumPy rounds are only a
way of doing this loop in bulk.

Import numba only through `available()` / `sweep_kernel()`: it is optional and slow to import.
"""
from __future__ import annotations

import time

import numpy as np

_KERNEL = None
_END = None
_COMPILE_S = None


def available() -> bool:
    """True when numba can be imported."""
    try:
        import numba  # noqa: F401
    except Exception:
        return False
    return True


def compile_seconds() -> float | None:
    """Wall time the first `sweep_kernel()` call spent compiling or loading its cache."""
    return _COMPILE_S


def sweep_kernel():
    """The compiled sweep function (compiled, or loaded from numba's cache, on first use)."""
    if _KERNEL is None:
        _load()
    return _KERNEL


def end_sweep_kernel():
    """Compiled end of a sweep: the same steps as the NumPy branch of HCSSimulation.sweep."""
    if _END is None:
        _load()
    return _END


def _load():
    global _KERNEL, _END, _COMPILE_S
    t0 = time.perf_counter()
    from . import _nbkernels as k        # imports numba (optional) and compiles: only when asked for
    # compile (or load from the on-disk cache) on tiny problems
    k.sweep(np.uint64(1), 0.0, 1.0, np.zeros((3, 4)), np.zeros((1, 4)),
            np.zeros(5, dtype=np.int64), 2, 1, 0.5, 1.0, 1.0, 0.9, 0.1, 0.6, 1.0, 3.0, 3)
    k.end_sweep(np.arange(12.0).reshape(3, 4), np.zeros((1, 4)), 1.0, 2, np.zeros(3), np.zeros(8), 1.5)
    _COMPILE_S = time.perf_counter() - t0
    _KERNEL, _END = k.sweep, k.end_sweep

"""One BLAS thread while the exact solver works on its small dense matrices.

The exact solver's linear algebra is dense n × n with n = 40 … 200 (eigenvalues, solves, the
batched products of the kernel contraction): too small for OpenBLAS's threads to gain, and on
a machine whose cores are busy its threads wait for each other — measured on 2 shared cores:
numpy.linalg.eigvals of a 131 × 131 matrix 73 ms with 2 threads, 13 ms with one; a heavy
impurity point (α, μ, ω) = (0.9, 50, 1) 2.5 s against 0.14 s (benchmarks/bench_exact_speed.py).
`one_thread()` sets the thread count of the OpenBLAS NumPy uses to 1 for its duration and
restores it after (process-wide: BLAS work of other Python threads in that window runs on one
thread too).  Where no OpenBLAS control is found (another BLAS, another platform) it does
nothing.  ONE_THREAD = False turns it off.
"""
import contextlib
import ctypes
import glob
import os
import threading
from functools import lru_cache

import numpy as np

ONE_THREAD = True
# (get, set) symbol pairs of NumPy's bundled scipy-openblas (ILP64, and LP64) and of a system OpenBLAS
_SYMBOLS = (("scipy_openblas_get_num_threads64_", "scipy_openblas_set_num_threads64_"),
            ("scipy_openblas_get_num_threads", "scipy_openblas_set_num_threads"),
            ("openblas_get_num_threads64_", "openblas_set_num_threads64_"),
            ("openblas_get_num_threads", "openblas_set_num_threads"))
_lock = threading.Lock()
_state = {"depth": 0, "saved": None}


def _candidates():
    """Paths of loaded OpenBLAS libraries (Linux: /proc/self/maps), else those NumPy's wheel ships."""
    paths = []
    try:
        with open("/proc/self/maps") as f:
            for line in f:
                p = line.split()[-1]
                if p.startswith("/") and "openblas" in os.path.basename(p).lower() and p not in paths:
                    paths.append(p)
    except OSError:
        pass
    base = os.path.dirname(np.__file__)
    for pattern in ("../numpy.libs/*openblas*", ".dylibs/*openblas*"):
        paths += sorted(p for p in glob.glob(os.path.join(base, pattern)) if p not in paths)
    return paths


@lru_cache(maxsize=1)
def controls():
    """(get, set) ctypes functions of the thread count of NumPy's OpenBLAS, or None."""
    for path in _candidates():
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for g, s in _SYMBOLS:
            get, put = getattr(lib, g, None), getattr(lib, s, None)
            if get is not None and put is not None:
                get.restype, get.argtypes = ctypes.c_int, []
                put.restype, put.argtypes = None, [ctypes.c_int]
                return get, put
    return None


@contextlib.contextmanager
def one_thread():
    """Run the block with one OpenBLAS thread (nested uses share the outermost setting)."""
    ctl = controls() if ONE_THREAD else None
    if ctl is None:
        yield
        return
    get, put = ctl
    with _lock:
        if _state["depth"] == 0:
            _state["saved"] = get()
            if _state["saved"] != 1:
                put(1)
        _state["depth"] += 1
    try:
        yield
    finally:
        with _lock:
            _state["depth"] -= 1
            if _state["depth"] == 0 and _state["saved"] not in (None, 1):
                put(_state["saved"])

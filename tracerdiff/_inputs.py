"""Input checking shared by every public function: a clear error naming the argument.

Out-of-domain input raises ValueError, input that is not a real number (strings, even
numeric ones, bools, complex, None, objects) TypeError.  NaN and inf are rejected.
"""
import numpy as np

def _type_error(name, x):
    return TypeError(f"{name} must be a real number or an array of real numbers (not a string, "
                     f"bool, complex or None), got {x!r}")


def _array(name, x):
    """x as a float array; TypeError naming the argument for strings, bools, complex, None,
    objects (a numeric string such as "0.5" is not silently converted), ValueError for NaN/inf."""
    if isinstance(x, (str, bytes, bool, np.bool_)) or x is None:
        raise _type_error(name, x)
    if isinstance(x, (list, tuple)):
        try:
            items = np.asarray(x, dtype=object).ravel()
        except ValueError:                     # ragged nesting
            raise _type_error(name, x) from None
        if any(isinstance(v, (str, bytes, bool, np.bool_)) or v is None for v in items):
            raise _type_error(name, x)
    try:
        a0 = np.asarray(x)
    except (TypeError, ValueError):
        raise _type_error(name, x) from None
    if a0.dtype.kind not in "iuf":
        raise _type_error(name, x)
    a = a0.astype(float, copy=False)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite (got NaN or inf)")
    return a


def _restitution(name, x):
    a = _array(name, x)
    if np.any((a <= 0) | (a > 1)):
        raise ValueError(f"{name} must lie in (0, 1], got {a[(a <= 0) | (a > 1)].ravel()[:3]}")
    return a


def _positive(name, x):
    a = _array(name, x)
    if np.any(a <= 0):
        raise ValueError(f"{name} must be > 0, got {a[a <= 0].ravel()[:3]}")
    return a


def _packing(phi):
    a = _array("phi", phi)
    if np.any((a < 0) | (a >= 0.5)):
        raise ValueError(f"phi (solid volume fraction) must lie in [0, 0.5), got {a.ravel()[:3]}")
    return a


def _inputs(alpha, mu, omega, alpha22, phi):
    al = _restitution("alpha", alpha)
    mu_ = _positive("mu", mu)
    om = _positive("omega", omega)
    al22 = al if alpha22 is None else _restitution("alpha22", alpha22)
    ph = _packing(phi)
    scalar = all(np.ndim(v) == 0 for v in (al, mu_, om, al22, ph))
    al, mu_, om, al22, ph = np.broadcast_arrays(al, mu_, om, al22, ph)
    return al, mu_, om, al22, ph, scalar


def _out(x, scalar):
    return x[()] if scalar else x


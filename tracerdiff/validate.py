"""Argument checking for every function of the package: a clear error naming the argument.

Out-of-domain input raises ValueError, input that is not a real number (strings, even numeric
ones, bools, complex, None, objects) TypeError; NaN is rejected everywhere, ±inf where a finite
number is required.  `points` turns the physical arguments of a call into a `Points` object:
flat float64 arrays of one length, the broadcast shape, and the derived scales every solver uses.
"""
from dataclasses import dataclass
from functools import cached_property
from numbers import Integral

import numpy as np

from generated import _kernels as kernels
from generated import _kernels_2d as kernels_2d

PHI_MAX = 0.5      # the Enskog factors (5.1), (5.2) of the package diverge at φ = 1 and lose meaning above random close packing


def size_ratio(omega):
    """σ12/σ2 = (1 + ω)/2, the impurity–gas contact distance over the gas diameter for spheres of
    diameters σ1 = ω σ2 and σ2 (floats, arrays and mpmath numbers alike).

    Parameters
    ----------
    omega : float or array_like
        Size ratio ω = σ1/σ2.

    Returns
    -------
    float or ndarray
        σ12/σ2.
    """
    return (1.0 + omega) / 2.0


def collision_scale(omega, phi=0.0, dim=3):
    """χ12 (σ12/σ2)^{d−1}, the impurity–gas collision rate over the gas–gas one at equal relative
    speeds (the factor of every impurity collision integral, (5.2)): (σ12/σ2)² for spheres,
    σ12/σ2 for disks.

    Parameters
    ----------
    omega : float or array_like
        Size ratio ω = σ1/σ2.
    phi : float or array_like, optional
        Solid volume fraction (χ12 of (5.2); 0: dilute, χ12 = 1); for disks the area fraction.
    dim : {3, 2}, optional
        Spheres (3) or hard disks (2).

    Returns
    -------
    float or ndarray
        χ12(φ, ω) ((1 + ω)/2)^{d−1} (inf, not OverflowError, beyond float range).
    """
    # in NumPy floats: Python float arithmetic raises OverflowError at ω ~ 1e155
    omega, phi = np.asarray(omega, dtype=np.float64), np.asarray(phi, dtype=np.float64)
    return (kernels_of(dim).chi12(phi, omega) * size_ratio(omega) ** (dim - 1))[()]


def _type_error(name, x):
    return TypeError(f"{name} must be a real number or an array of real numbers (not a string, "
                     f"bool, complex or None), got {x!r}")


def real_array(name, x, *, allow_inf=False):
    """x as a float64 array; TypeError naming the argument for strings, bools, complex, None and
    objects (a numeric string such as "0.5" is not silently converted), ValueError for NaN (and
    for ±inf unless allow_inf)."""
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
    bad = np.isnan(a) if allow_inf else ~np.isfinite(a)
    if np.any(bad):
        raise ValueError(f"{name} must be {'a number' if allow_inf else 'finite'} (got NaN{'' if allow_inf else ' or inf'})")
    return a


def restitution(name, x):
    """A coefficient of restitution: real, in (0, 1]."""
    a = real_array(name, x)
    if np.any((a <= 0) | (a > 1)):
        raise ValueError(f"{name} must lie in (0, 1], got {a[(a <= 0) | (a > 1)].ravel()[:3]}")
    return a


def positive(name, x):
    """A positive finite real (array)."""
    a = real_array(name, x)
    if np.any(a <= 0):
        raise ValueError(f"{name} must be > 0, got {a[a <= 0].ravel()[:3]}")
    return a


DIMS = (3, 2)


def dimension(dim):
    """The spatial dimension: 3 (hard spheres, the paper) or 2 (hard disks); TypeError for a
    non-integer, ValueError for any other integer."""
    if isinstance(dim, (bool, np.bool_)) or not isinstance(dim, Integral):
        raise TypeError(f"dim must be the integer 3 (spheres) or 2 (disks), got {dim!r}")
    if dim not in DIMS:
        raise ValueError(f"dim must be 3 (spheres) or 2 (disks), got {dim!r}")
    return int(dim)


def kernels_of(dim):
    """The emitted kernels of dimension dim: generated._kernels (spheres) or generated._kernels_2d
    (disks), the same names and arguments."""
    return kernels if dim == 3 else kernels_2d


def packing(phi):
    """The solid volume fraction φ ∈ [0, PHI_MAX)."""
    a = real_array("phi", phi)
    if np.any((a < 0) | (a >= PHI_MAX)):
        raise ValueError(f"phi (solid volume fraction) must lie in [0, {PHI_MAX}), got {a.ravel()[:3]}")
    return a


def tolerance(name, x):
    """A scalar relative tolerance: a positive finite real number (one for the whole call)."""
    if not isinstance(x, (str, bytes)) and x is not None and np.ndim(x) != 0:
        raise TypeError(f"{name} must be one number for the whole call, got an array of shape {np.shape(x)}")
    return float(positive(name, x))


def flag(name, x):
    """A boolean flag: True or False only (also numpy.bool_): a truthy string or None is an error."""
    if not isinstance(x, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {x!r}")
    return bool(x)


def count(name, x, minimum=1, maximum=None):
    """A scalar integer in [minimum, maximum] (grid sizes, orders): TypeError for arrays,
    floats, bools."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, Integral):
        raise TypeError(f"{name} must be an integer, got {x!r}")
    if x < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {x}")
    if maximum is not None and x > maximum:
        raise ValueError(f"{name} must be <= {maximum}, got {x}")
    return int(x)


def scalar_real(name, x, minimum=None, maximum=None):
    """A scalar finite real number, optionally > minimum and ≤ maximum (TypeError for arrays,
    strings, bools)."""
    if not isinstance(x, (str, bytes)) and x is not None and np.ndim(x) != 0:
        raise TypeError(f"{name} must be one number, got an array of shape {np.shape(x)}")
    v = float(real_array(name, x))
    if minimum is not None and not v > minimum:
        raise ValueError(f"{name} must be > {minimum}, got {x!r}")
    if maximum is not None and not v <= maximum:
        raise ValueError(f"{name} must be <= {maximum}, got {x!r}")
    return v


def broadcast_shape(**arrays):
    """The common shape of the named arrays; ValueError naming them (with their shapes) where
    they do not broadcast, instead of NumPy's positional "arg 0 … arg 1"."""
    try:
        return np.broadcast_shapes(*(np.shape(a) for a in arrays.values()))
    except ValueError:
        shapes = ", ".join(f"{k} {np.shape(v)}" for k, v in arrays.items() if np.ndim(v))
        raise ValueError(f"the arguments do not broadcast to one shape: {shapes}") from None


@dataclass(frozen=True, eq=False)
class Points:
    """The parameter points of a call, flat (n,) float64 arrays, and the call's shape.

    alpha = α12, mu = m1/m2, omega = σ1/σ2, alpha22 = α22, phi = solid fraction.  The derived
    scales are defined here once: s12 = σ12/σ2 = (1 + ω)/2, the Enskog factors χ22 (5.1),
    χ12 (5.2), scale = χ12 (σ12/σ2)² (the impurity–gas collision rate over the gas's), and
    a = (1 + α12)/(1 + μ) = μ21(1 + α12), the momentum transfer factor of (b8).  dim = 2 (hard
    disks): φ is the area fraction, χ's of Henderson / Jenkins–Mancini, scale = χ12 (σ12/σ2)^{d−1}."""
    alpha: np.ndarray
    mu: np.ndarray
    omega: np.ndarray
    alpha22: np.ndarray
    phi: np.ndarray
    shape: tuple = ()
    scalar: bool = True
    dim: int = 3

    @property
    def kernels(self):
        """The emitted kernels of the points' dimension (`kernels_of`)."""
        return kernels_of(self.dim)

    @property
    def size(self):
        return self.alpha.size

    @cached_property
    def s12(self):
        return size_ratio(self.omega)

    @cached_property
    def chi12(self):
        return self.kernels.chi12(self.phi, self.omega)

    @cached_property
    def chi22(self):
        return self.kernels.chi22(self.phi)

    @cached_property
    def scale(self):
        return collision_scale(self.omega, self.phi, self.dim)

    @cached_property
    def a(self):
        return (1.0 + self.alpha) / (1.0 + self.mu)

    def take(self, idx):
        """The points idx (flat indices) as a flat Points."""
        return Points(self.alpha[idx], self.mu[idx], self.omega[idx], self.alpha22[idx], self.phi[idx],
                      (np.size(idx),), False, self.dim)

    def out(self, x):
        """A flat (n, ...) array in the call's shape: a scalar for scalar input."""
        x = np.asarray(x)
        y = x.reshape(tuple(self.shape) + x.shape[1:])
        return y[()] if self.scalar and y.ndim == 0 else y

    def point(self, i):
        """(α12, μ, ω, α22, φ) of point i as floats."""
        return (float(self.alpha[i]), float(self.mu[i]), float(self.omega[i]), float(self.alpha22[i]),
                float(self.phi[i]))


def points(alpha, mu, omega, alpha22=None, phi=0.0, dim=3):
    """Check and broadcast the physical arguments of a call (errors name the argument)."""
    dim = dimension(dim)
    al = restitution("alpha", alpha)
    mu_ = positive("mu", mu)
    om = positive("omega", omega)
    al22 = al if alpha22 is None else restitution("alpha22", alpha22)
    ph = packing(phi)
    arrays = {"alpha": al, "mu": mu_, "omega": om, "alpha22": al22, "phi": ph}
    given = {k: v for k, v in arrays.items() if k != "alpha22" or alpha22 is not None}
    shape = broadcast_shape(**given)
    scalar = all(a.ndim == 0 for a in arrays.values())
    flat = [np.ascontiguousarray(np.broadcast_to(a, shape)).ravel() for a in arrays.values()]
    return Points(*flat, shape=tuple(shape), scalar=scalar, dim=dim)

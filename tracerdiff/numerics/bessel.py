"""The exponentially scaled modified Bessel functions e^{-z} I0(z), e^{-z} I1(z) (NumPy only).

NumPy has np.i0 alone, unscaled (it overflows beyond z ≈ 713).  Here both come from the integral
representation I_n(z) e^{-z} = π^{-1} ∫_0^π e^{z(cos θ − 1)} cos nθ dθ by the trapezoidal rule:
the integrand is even, 2π-periodic and entire, so the rule converges exponentially, its error
≈ e^{-K²/(2z)} for K panels below z (the Fourier modes of e^{z cos θ} beyond K): K = 24 + 9√z
panels give the float64 roundoff for every z ≥ 0 (checked against mpmath in tests/test_dim2.py).
The integrand is ≤ 1, so nothing overflows.
"""
import numpy as np

__all__ = ["i01e"]


def i01e(z):
    """(e^{-z} I0(z), e^{-z} I1(z)) for z ≥ 0 (any shape), to float64 roundoff."""
    z = np.asarray(z, dtype=float)
    flat = z.ravel()
    k = int(24 + 9 * np.sqrt(np.max(flat))) if flat.size else 1
    th = np.linspace(0.0, np.pi, k + 1)
    w = np.full(k + 1, 1.0 / k)
    w[0] = w[-1] = 0.5 / k
    e = np.exp(-2.0 * flat[:, None] * np.sin(0.5 * th) ** 2)      # cos θ − 1 without cancellation
    return (e @ w).reshape(z.shape), (e @ (w * np.cos(th))).reshape(z.shape)

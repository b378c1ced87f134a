"""Independent references for tests and benchmarks — one home for all of them.

quadrature   brute-force product quadrature (and Monte Carlo) of the collision integral
             (b7)-(b8): shares no code and no reduction trick with derive/collision.py.
mpsonine     the order-N Sonine system at high precision from the exact entries
             (MpSonine), and the exact elastic Lorentz-gas sequence (lorentz_sequence).
"""
from .mpsonine import MpSonine, lorentz_sequence, mp_sonine
from .quadrature import (DEFAULT_DEGREE, collision_moment_montecarlo, collision_moment_quadrature,
                         halfrange_gauss_rule, laguerre, quadrature_node_counts)

__all__ = ["MpSonine", "mp_sonine", "lorentz_sequence", "collision_moment_quadrature",
           "collision_moment_montecarlo", "halfrange_gauss_rule", "laguerre", "quadrature_node_counts",
           "DEFAULT_DEGREE"]

"""DSMC of impurities in a granular gas in the homogeneous cooling state (Garzó & Montanero).

NumPy only; numba (extra ``[fast]``) makes the same scheme ~4-5x faster, dask distributed
(extra ``[distributed]``) runs replicas on a cluster.  Public API:

    run(alpha, mu, omega, ..., dim=3) -> RunResult   replicas in parallel, resumable (runner.py);
                                                  dim=2: hard disks
    Settings                                      validated settings, schedule, hash
    d_ratio_from_dstar(D*, mu, omega)             D/D0[1] from D*, with the runtime's D0_1
    theory_values(alpha, mu, omega, ...)          the runtime's (tracerdiff) numbers
    collide_gas_gas, collide_impurity_gas         the collision rules (2.3) / Sec. IV

Command line: ``python -m dsmc --alpha 0.9 --mu 2 --omega 1 [--dim 2]``  (see ``--help``);
validation sets: ``python -m dsmc.validation [--dim 2]``.
"""
from .collisions import collide_gas_gas, collide_impurity_gas, random_unit_vectors, sigma_hat
from .runner import SCHEME, VERSION, RunResult, Settings, run
from .theory import d_ratio_from_dstar, theory_values

__version__ = VERSION
__all__ = [
    "run", "RunResult", "Settings", "SCHEME", "VERSION", "d_ratio_from_dstar", "theory_values",
    "collide_gas_gas", "collide_impurity_gas", "random_unit_vectors", "sigma_hat",
]

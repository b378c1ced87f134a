"""DSMC of impurities in a granular gas in the homogeneous cooling state (Garzó & Montanero).

NumPy only.  Public API:

    run(mu, omega, alpha, ...) -> RunResult      replicas in parallel, resumable (runner.py)
    Settings                                      validated settings, schedule, hash
    d_ratio_from_dstar(D*, mu, omega)             D/D0[1] from D* (derived form of (3.28c))
    theory_values(alpha, mu, omega, ...)          numbers from `generated`, when importable
    collide_gas_gas, collide_impurity_gas         the collision rules (2.3) / Sec. IV

Command line: ``python -m dsmc --mu 2 --omega 1 --alpha 0.9``  (see ``--help``).
"""
from .collisions import collide_gas_gas, collide_impurity_gas, random_unit_vectors, sigma_hat
from .runner import SCHEME, VERSION, RunResult, Settings, run
from .theory import (ELASTIC_SELF_DIFFUSION, a2_gas_sonine, c2_sonine, chi12, chi22, d_ratio_from_dstar,
                     relaxation_times, theory_values, zeta_star)

__version__ = VERSION
__all__ = [
    "run", "RunResult", "Settings", "SCHEME", "VERSION", "d_ratio_from_dstar", "theory_values",
    "collide_gas_gas", "collide_impurity_gas", "random_unit_vectors", "sigma_hat", "c2_sonine",
    "a2_gas_sonine", "zeta_star", "chi12", "chi22", "relaxation_times", "ELASTIC_SELF_DIFFUSION",
]

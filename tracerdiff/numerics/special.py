"""erf for arrays (NumPy has none): math.erf per element, for the emitted closed forms that
take erf(c) as an argument (generated/_freegas.py's loss rate, generated/_brownian.py's moments)."""
import math

import numpy as np

__all__ = ["erf"]

_ERF = np.frompyfunc(math.erf, 1, 1)


def erf(x):
    """erf(x) of a float array (any shape), as floats."""
    return _ERF(x).astype(float)

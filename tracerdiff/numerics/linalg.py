"""LU factors and solves of stacks of small matrices with the points last: A[i, j, n].

numpy.linalg.solve on stacks of 3×3 … 5×5 systems costs more per point than the rest of the
order-M HCS Newton step together; elimination over the point axis in NumPy does not.
"""
import numpy as np


def lu(A):
    """In-place LU factors (no pivoting) of a stack of small matrices, points last: A[i, j, n].

    Only for matrices whose elimination is safe without pivoting (e.g. dominated by their
    diagonals, as the HCS moment matrices are); a zero or non-finite pivot gives NaN, which
    the caller turns into a status."""
    m = A.shape[0]
    for k in range(m):
        for i in range(k + 1, m):
            A[i, k] /= A[k, k]
            A[i, k + 1:] -= A[i, k] * A[k, k + 1:]
    return A


def lu_solve(LU, r):
    """Solve A x = r with the `lu` factors of A; r[i, n] (overwritten)."""
    m = LU.shape[0]
    for i in range(1, m):
        r[i] -= np.einsum("jn,jn->n", LU[i, :i], r[:i])
    for i in range(m - 1, -1, -1):
        r[i] = (r[i] - np.einsum("jn,jn->n", LU[i, i + 1:], r[i + 1:])) / LU[i, i]
    return r


def lu_solve_transposed(LU, r):
    """Solve Aᵀ y = r with the `lu` factors of A (A = L U: Uᵀ z = r, then Lᵀ y = z)."""
    m = LU.shape[0]
    for i in range(m):
        r[i] = (r[i] - np.einsum("jn,jn->n", LU[:i, i], r[:i])) / LU[i, i]
    for i in range(m - 2, -1, -1):
        r[i] -= np.einsum("jn,jn->n", LU[i + 1:, i], r[i + 1:])
    return r

"""Layer 1 of the runtime: numerical building blocks without physics (NumPy only).

collocation  Gauss–Legendre nodes, barycentric interpolation and differentiation on a mapped
             speed grid (the tail-resolving solvers)
linalg       LU factors of stacks of small matrices, points last (the order-M HCS Newton)
chebyshev    piecewise Chebyshev interpolation tables, fitted and checked (the gas HCS)
powers       integer powers by products

Modules here import NumPy and each other only: nothing from `tracerdiff.solvers`, the
reference state or the API, and nothing from generated/.
"""

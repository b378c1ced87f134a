"""Layer 1 of the runtime: numerical building blocks without physics (NumPy only).

collocation  Gauss–Legendre nodes, barycentric interpolation and differentiation on a mapped
             speed grid (the tail-resolving solvers)
linalg       LU factors of stacks of small matrices, points last (the order-M HCS Newton)
chebyshev    piecewise Chebyshev interpolation tables, fitted and checked (the gas HCS)
powers       integer powers by products
tables       the emitted coefficient tables (layout of derive/tables.py): decoded once, their
             prefactors and entries evaluated (the solvers pass the generated module in)

Modules here import NumPy and each other only: nothing from `tracerdiff.solvers`, the
reference state or the API, and nothing from generated/.
"""

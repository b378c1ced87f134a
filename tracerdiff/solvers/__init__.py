"""Layer 2 of the runtime: the solvers of the kinetic equations, on flat arrays of points.

maxwellian       the Gaussian-HCS (Maxwellian) estimates: γ's starting root, μ_c, thermal speed
first_sonine     the paper's closed forms: c2 (2.15), γ from (c11), c1 (c10), D[1] (3.20), D[2] (3.19), ν*
hcs_sonine       the HCS to Sonine order M, gas and impurity (Newton on the emitted moment tables)
galerkin         the N×N Sonine system of (3.11): D[N] at a fixed or converged order
grid             the tail-resolving grid solver: the exact impurity HCS and D on a given gas
gas_fixed_point  the tail-resolved gas HCS (the exact method's background)
exact            the exact method: background choice, grid options, loops over points
santos_dufty     μ_c from the exact HCS: the root of Φ1''(0) in μ on fixed grids
phase            the Santos–Dufty (ordered-phase) check: the μ_c table lookup

Modules here import numerics, validate, status and generated/ only, and each other downward
in the order above; nothing from the reference state or the API.
"""

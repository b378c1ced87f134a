"""Physical symbols, declared once with their assumptions.

Positivity assumptions let SymPy turn square roots of products into products of
square roots, which is what keeps the closed forms in the shape the paper prints
((1+θ)^{1/2}, θ^{-1/2}, ...).
"""
import sympy as sp

# Reduced parameters of the tracer problem.
theta = sp.Symbol("theta", positive=True)      # θ = m1 T / (m2 T1) = μ/γ, after (2.18)
gamma = sp.Symbol("gamma", positive=True)      # γ = T1/T
mu = sp.Symbol("mu", positive=True)            # μ = m1/m2
omega = sp.Symbol("omega", positive=True)      # ω = σ1/σ2
alpha = sp.Symbol("alpha12", positive=True)    # α12, impurity–gas restitution
alpha22 = sp.Symbol("alpha22", positive=True)  # α22, gas–gas restitution
c1 = sp.Symbol("c1", real=True)                # impurity Sonine coefficient (2.18)
c2 = sp.Symbol("c2", real=True)                # gas Sonine coefficient (2.14)
phi = sp.Symbol("phi", nonnegative=True)       # solid volume fraction (5.1)-(5.2)

# Mass ratios μ12 = m1/(m1+m2), μ21 = m2/(m1+m2); they are functions of μ but the
# paper writes its forms in them, so they are kept as symbols where that helps.
mu12 = sp.Symbol("mu12", positive=True)
mu21 = sp.Symbol("mu21", positive=True)

# The collision-rule strength in v1'' = v1 - a (σ̂·g) σ̂ of (b8): a = μ21 (1+α12).
a = sp.Symbol("a", positive=True)

# Dimensional quantities, used only where the derivation needs them (the -ζT∂T
# term, the link between a1 and D, the elastic limit in physical units).
T = sp.Symbol("T", positive=True)
T1 = sp.Symbol("T1", positive=True)
m1 = sp.Symbol("m1", positive=True)
m2 = sp.Symbol("m2", positive=True)
n1 = sp.Symbol("n1", positive=True)
n2 = sp.Symbol("n2", positive=True)
sigma1 = sp.Symbol("sigma1", positive=True)
sigma2 = sp.Symbol("sigma2", positive=True)

# σ12/σ2 = (1+ω)/2, the only size dependence of the tracer problem; kept as a symbol
# in the derivation (the paper writes (σ12/σ2)²).
s12 = sp.Symbol("s12", positive=True)
sigma_ratio = (1 + omega) / 2

# Enskog pair correlations at contact (5.1)-(5.2): they multiply J22 and J12.  The
# dilute gas of the paper has χ = 1.
chi12 = sp.Symbol("chi12", positive=True)
chi22 = sp.Symbol("chi22", positive=True)

# Reduced velocity components: impurity v1* and gas v2*, velocities over v0 = sqrt(2T/m2).
V = sp.Matrix(sp.symbols("v_x v_y v_z", real=True))
W = sp.Matrix(sp.symbols("w_x w_y w_z", real=True))


def mass_ratios(mu_value=mu):
    """μ12 and μ21 as functions of μ = m1/m2."""
    return mu_value / (1 + mu_value), 1 / (1 + mu_value)


def in_mu(expr):
    """Replace μ12, μ21 and a by their expressions in μ and α12."""
    m12, m21 = mass_ratios()
    return expr.subs({a: m21 * (1 + alpha)}).subs({mu12: m12, mu21: m21})

# Symbols that stand for results of earlier steps, kept unevaluated where a later step only
# needs their name (every symbol of the derivation is declared here, once).
zeta_star = sp.Symbol("zeta_star")             # ζ* = ζ/ν0, (3.21), inside the Sonine system
zeta1 = sp.Symbol("zeta1")                     # ζ1 of the impurity, inside (c6) before (c1)-(c4)
nu_a, nu_b, nu_c, nu_d = sp.symbols("nu_a nu_b nu_c nu_d")   # ν_a* … ν_d* of (a3)-(a10), (b1)-(b12)
NU_SYMBOLS = (nu_a, nu_b, nu_c, nu_d)
a1_star, a2_star = sp.symbols("a1star a2star")  # a1*, a2* of (a11)
v0 = sp.Symbol("v0", positive=True)            # the gas thermal speed √(2T/m2), as a symbol (2.12), (2.17)
sigma12 = sp.Symbol("sigma12", positive=True)  # σ12 = (σ1+σ2)/2, in physical units (3.22)
U = sp.Matrix(sp.symbols("c_x c_y c_z", real=True))   # a second reduced impurity velocity
# B = μ21(1+α)(1+θ) − 2, the variable in which c1 (c10) and ζ1 (c1)-(c4) are emitted (codegen)
B = sp.Symbol("B")

# Free-gas (tail-resolving) tracer kernel, derive/freegas.py: the gas HCS as a Sonine form
# f2 = f_M [1 + Σ_{k=2}^{5} a_k S_k(c²)] (S_k = L_k^{(1/2)}; a2 = c2/2 of (2.14)), the impurity
# speeds c (after) and c' (before a collision), u = |v' − v|, w the gas velocity component
# along q̂ = (v' − v)/u, r the gas speed perpendicular to q̂, and E = erf(c) (NumPy has no
# erf: the runtime passes it in).
a2_gas, a3_gas, a4_gas, a5_gas = sp.symbols("a2 a3 a4 a5", real=True)
c_speed = sp.Symbol("c", positive=True)
cp_speed = sp.Symbol("cp", positive=True)
u_transfer = sp.Symbol("u", positive=True)
w_parallel = sp.Symbol("w", real=True)
r_perp = sp.Symbol("r", positive=True)
v_gas = sp.Symbol("v", positive=True)
erf_c = sp.Symbol("erf_c", positive=True)
# hard disks (derive/freegas2d.py): the scaled modified Bessel functions e^{-z} I0(z), e^{-z} I1(z)
# at z = c²/2, passed to the emitted loss rate (NumPy has np.i0 only, unscaled)
i0e_z = sp.Symbol("i0e", positive=True)
i1e_z = sp.Symbol("i1e", positive=True)

# Hard disks (d = 2): the same reduced velocities with two components (σ̂ = the last axis).
V2 = sp.Matrix(sp.symbols("v_x v_y", real=True))
W2 = sp.Matrix(sp.symbols("w_x w_y", real=True))
U2 = sp.Matrix(sp.symbols("c_x c_y", real=True))
VELOCITIES = {3: (V, W, U), 2: (V2, W2, U2)}


def velocities(dim):
    """(V, W, U) in d = dim dimensions (2 or 3); ValueError for any other dim."""
    if dim not in VELOCITIES:
        raise ValueError(f"dim must be 2 or 3, got {dim!r}")
    return VELOCITIES[dim]

"""The paper's printed closed forms, transcribed verbatim (misprints included), by equation.

Nothing here is used by the derivation: these are the forms the derivation is checked
against (`derive.check`) and the basis of the "printed formulas" benchmark baseline.
Conventions of the transcription:
- λ's and Ω's of Appendix C are divided by their common factor n2 σ12² v0;
- (σ12/σ2) is the symbol s12; μ12, μ21 as printed (μ12 + μ21 = 1 is applied when comparing);
- β = μ12 − μ21 θ (below (b5)); α = α12 in Appendices B, C.
"""
import sympy as sp

from . import symbols as S
s12, zeta_star, NU_SYMBOLS = S.s12, S.zeta_star, S.NU_SYMBOLS

th, al, al22, c1, c2 = S.theta, S.alpha, S.alpha22, S.c1, S.c2
m12, m21, g = S.mu12, S.mu21, S.gamma
beta = m12 - m21 * th
pi = sp.pi
R = sp.Rational

PRINTED = {}


def printed(quantity, equation):
    def deco(fn):
        PRINTED[(quantity, equation)] = fn
        return fn
    return deco


@printed("c2", "2.15")
def c2_printed():
    return 32 * (1 - al22) * (1 - 2 * al22**2) / (81 - 17 * al22 + 30 * al22**2 * (1 - al22))


@printed("zeta_star", "2.15bis")
def zeta2_printed():
    # (2.15bis) divided by ν0 = n2 σ2² v0; (3.21) prints the same reduced form.
    return R(2, 3) * sp.sqrt(2 * pi) * (1 - al22**2) * (1 + R(3, 32) * c2)


@printed("zeta_star", "3.21")
def zeta_star_printed():
    return R(2, 3) * sp.sqrt(2 * pi) * (1 - al22**2) * (1 + R(3, 32) * c2)


@printed("lambda10", "c2")
def lambda10():
    return R(8, 3) * sp.sqrt(pi) * m21 * ((1 + th) / th) ** R(1, 2) * (1 + al) * (
        1 - m21 / 2 * (1 + al) * (1 + th))


@printed("lambda11", "c3")
def lambda11():
    return R(1, 12) * sp.sqrt(pi) * m21 * (1 + th) ** R(-3, 2) / th ** R(1, 2) * (1 + al) * (
        2 * (3 + 4 * th) - 3 * m21 * (1 + al) * (1 + th))


@printed("lambda12", "c4")
def lambda12():
    return -R(1, 12) * sp.sqrt(pi) * m21 * ((1 + th) / th) ** R(-3, 2) * (1 + al) * (
        2 + 3 * m21 * (1 + al) * (1 + th))


@printed("c6 left side", "c6")
def c6_lhs():
    return -R(15, 2) * m12**2 / th**2 * S.zeta1 * (1 + c1 / 2)


@printed("Omega10", "c7")
def omega10():
    A = m21 * (1 + al) * (1 + th)
    return 2 * sp.sqrt(pi) * m12**2 * m21 * (1 + th) ** R(-1, 2) / th ** R(5, 2) * (1 + al) * (
        -2 * (6 + 5 * th) + A * (14 + 5 * th) - 8 * A**2 + 2 * A**3)


@printed("Omega11", "c8")
def omega11():
    A = m21 * (1 + al) * (1 + th)
    return sp.sqrt(pi) / 8 * m12**2 * m21 * (1 + th) ** R(-5, 2) / th ** R(5, 2) * (1 + al) * (
        -2 * (90 + 231 * th + 184 * th**2 + 40 * th**3) + 3 * A * (70 + 117 * th + 44 * th**2)
        - 24 * A**2 * (5 + 4 * th) + 30 * A**3)


@printed("Omega12", "c9")
def omega12():
    A = m21 * (1 + al) * (1 + th)
    return sp.sqrt(pi) / 8 * m12**2 * m21 * (1 + th) ** R(-5, 2) / th ** R(1, 2) * (1 + al) * (
        2 * (2 + 5 * th) + 3 * A * (2 + 5 * th) - 24 * A**2 + 30 * A**3)


@printed("c1", "c10")
def c1_printed():
    l10, l11, l12 = lambda10(), lambda11(), lambda12()
    o10, o11, o12 = omega10(), omega11(), omega12()
    return -(l10 + l12 * c2 + R(2, 15) * m12**-2 * th**2 * (o10 + o12 * c2)) / (
        l10 / 2 + l11 + R(2, 15) * m12**-2 * th**2 * o11)


@printed("cooling condition zeta1 - zeta2", "c11")
def c11():
    # λ's carry σ12², ζ2 carries σ2²: in units of ν0 = n2 σ2² v0.
    return s12**2 * (lambda10() + lambda11() * c1 + lambda12() * c2) - zeta2_printed()


@printed("nu_a", "b1")
def nu_a():
    return R(4, 3) * sp.sqrt(pi) * m21 * s12**2 * (1 + al) * ((1 + th) / th) ** R(1, 2) * (
        1 - c2 / 16 * (th / (1 + th)) ** 2)


@printed("A_c", "b4")
def A_c():
    return (5 * (1 + 2 * beta) + m21 * (1 + th) * (5 * (1 - al) - 2 * (7 * al - 11) * beta / th)
            + 18 * beta**2 / th + 2 * m21**2 * (2 * al**2 - 3 * al + 4) / th * (1 + th) ** 2
            - 5 / th * (1 + th)
            + c2 / 16 * th / (1 + th) ** 2 * (
                3 * th**2 * m21 * (1 + al) * (4 * m21 * (1 + al) - 5)
                + th * (2 * m12 * (7 * m21 * (1 + al) - 5)
                        + m21 * (-5 * (9 + 7 * al) + m21 * (38 + 62 * al + 24 * al**2)))
                - 15 + 54 * m12**2 - 20 * m21 * (3 + al)
                + 2 * m21**2 * (40 + 19 * al + 6 * al**2) + 2 * m12 * (m21 * (61 + 7 * al - 20))))


@printed("A_d", "b5")
def A_d():
    return (2 * m21**2 * ((1 + th) / th) ** 2 * (2 * al**2 - 3 * al + 4) * (8 + 5 * th)
            - m21 * (1 + th) * (2 * beta / th**2 * (8 + 5 * th) * (7 * al - 11)
                                + 2 / th * (29 * al - 37) - 25 * (1 - al))
            + 18 * beta**2 / th**2 * (8 + 5 * th) + 2 * beta / th * (25 + 66 * th)
            + 5 / th * (6 + 11 * th) - 5 * (1 + th) / th**2 * (6 + 5 * th)
            + c2 / 16 * (1 + th) ** -2 * (
                15 * th**3 * m21 * (1 + al) * (4 * m21 * (1 + al) - 5)
                + 2 * (45 + 540 * m12**2 + 16 * m21 * (al - 36)
                       + 4 * m21**2 * (134 + 5 * al + 6 * al**2)
                       - 4 * m12 * (148 + m21 * (7 * al - 263)))
                + th**2 * (-30 - m21 * (267 + 217 * al) + 14 * m21**2 * (17 + 29 * al + 12 * al**2)
                           + 10 * m12 * (7 * m21 * (1 + al) - 5))
                + th * (-315 + 270 * m12**2 - 2 * m21 * (55 * al + 57)
                        + m21**2 * (440 + 326 * al + 156 * al**2)
                        + 2 * m12 * (-2 + m21 * (7 * al + 277)))))


def nu_c_prefactor():
    return R(4, 15) * sp.sqrt(pi) * m21**2 / m12 * s12**2 * (1 + al) * (th**3 / (1 + th)) ** R(1, 2)


def nu_d_prefactor():
    return R(2, 15) * sp.sqrt(pi) * m21 * s12**2 * (1 + al) * (th / (1 + th)) ** R(3, 2)


@printed("nu_c", "b2")
def nu_c():
    return nu_c_prefactor() * A_c()


@printed("nu_d", "b3")
def nu_d():
    return nu_d_prefactor() * (A_d() - 5 * (1 + th) / th * A_c())


@printed("nu_b", "b12")
def nu_b():
    return R(2, 3) * sp.sqrt(pi) * m12 * s12**2 * (1 + al) * (th**3 * (1 + th)) ** R(-1, 2) * (
        1 + R(3, 16) * c2 * (th / (1 + th)) ** 2)


# --- Appendix A and Sec. III: the Sonine system and its solution, in the ν* symbols -----

NA, NB, NC, ND = NU_SYMBOLS


@printed("Sonine matrix", "a11")
def matrix_a11():
    return sp.Matrix([[NA - zeta_star / 2, NB], [NC - zeta_star / g, ND - R(3, 2) * zeta_star]])


@printed("Sonine right-hand side", "a11")
def rhs_a11():
    return -sp.Matrix([1, c1 / (2 * g)])


@printed("a1*[1]", "a6")
def a1_first():
    return -1 / (NA - zeta_star / 2)


@printed("Lambda = D[2]/D[1]", "3.19")
def Lambda():
    return (NA - zeta_star / 2) * (ND - R(3, 2) * zeta_star - c1 / (2 * g) * NB) / (
        (NA - zeta_star / 2) * (ND - R(3, 2) * zeta_star) - NB * (NC - zeta_star / g))


@printed("a1*[2]/a1*[1]", "a12")
def a12_ratio():
    return Lambda()


@printed("D[1]", "3.20")
def D1():
    nu0 = S.n2 * S.sigma2**2 * sp.sqrt(2 * S.T / S.m2)
    return S.n2 * S.T / (S.m1 * nu0) * g / (NA - zeta_star / 2)


@printed("D0[1]", "3.22")
def D0_first():
    sigma12 = s12 * S.sigma2
    return R(3, 8) * sp.sqrt((S.m1 + S.m2) * S.T) / (sp.sqrt(2 * pi) * sigma12**2 * S.m1)


@printed("Lambda(alpha=1) = D0[2]/D0[1]", "3.23")
def Lambda_elastic():
    return (30 * S.mu**2 + 16 * S.mu + 13) / (30 * S.mu**2 + 16 * S.mu + 12)


@printed("D/D0[1] in terms of D*", "3.28c")
def D_over_D01_factor():
    """(3.28c) divided by D*: D/D0[1] = (16√π/3)(σ12/σ2)² μ12/√μ21 · D*."""
    return R(16, 3) * sp.sqrt(pi) * s12**2 * m12 / sp.sqrt(m21)


@printed("f2 normalization prefactor", "2.12")
def f2_normalization():
    v0 = S.v0
    return S.n2 * pi ** R(-3, 2) * v0 ** R(-3, 2)


@printed("f1 normalization prefactor", "2.17")
def f1_normalization():
    v0 = S.v0
    return S.n1 * pi ** R(-3, 2) * v0 ** R(-3, 2)

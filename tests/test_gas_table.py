"""The tabulated gas background (generated/_gas_table.py, `python -m derive.gas_table`): against
direct gas fixed-point solves between the table's nodes, its stated errors, and the effect of its
error on D* (against the solver on gas_exact's background)."""
import numpy as np
import pytest

from generated import _gas_table as T
from tracerdiff.solvers import exact, grid
from tracerdiff.solvers.gas_fixed_point import gas_exact, gas_tabulated
from tracerdiff.status import OK
from tracerdiff.validate import collision_scale


@pytest.mark.parametrize("alpha22", [0.0731, 0.4142, 0.8867, 0.9931])
def test_gas_table_against_direct_solves_between_nodes(alpha22):
    """gas_exact (the tail-resolved fixed point, uncached) at α22 off the table's nodes: each a_k within
    twice the stated ERROR_A, ζ* within twice ERROR_G (relative)."""
    *a, z, code = gas_exact.__wrapped__(alpha22)
    *ta, tz, tcode = gas_tabulated(alpha22)
    assert code == OK and tcode == OK
    for k in range(4):
        assert abs(float(ta[k]) - a[k]) <= 2 * T.ERROR_A[k], k
    assert abs(float(tz) / z - 1) <= 2 * T.ERROR_G


def test_gas_table_states_small_errors_and_the_elastic_gas_exactly():
    # the table error is of the size of gas_exact's own tolerance noise (TOL = 1e-7), not larger
    assert max(T.ERROR_A) < 5e-7 and T.ERROR_G < 1e-6 and T.ERROR_ZETA < 1e-7
    assert tuple(float(v) for v in gas_tabulated(1.0)[:-1]) == (0.0,) * 5     # the Maxwellian, as gas_exact
    v = gas_tabulated(np.array([0.3, 0.6]))
    assert v[0].shape == (2,) and np.all(v[-1] == OK)


def test_background_is_the_table_for_spheres():
    """exact.background (what every exact solve of spheres stands on) is the table's value."""
    coef, z = exact.background(0.37, 0.0)
    *ta, tz, _ = gas_tabulated(0.37)
    assert coef == tuple(float(v) for v in ta) and z == float(tz)


def test_gas_table_effect_on_d_is_below_the_grid_error():
    """D* on the tabulated background against D* on gas_exact's: the difference (the table's error
    carried to D*) is far below the solver's rtol and its two-grid error estimate."""
    al, mu, om = 0.55, 1.7, 1.2
    s = float(collision_scale(om))
    *a, z, _ = gas_exact(al)
    ref = grid.diffusion_point(al, mu, s, tuple(a), z, dict(grid.DEFAULT_GRID), rtol=1e-6)
    coef, zt = exact.background(al, 0.0)
    tab = grid.diffusion_point(al, mu, s, coef, zt, dict(grid.DEFAULT_GRID), rtol=1e-6)
    assert ref.status == OK and tab.status == OK
    assert abs(tab.dstar / ref.dstar - 1) < 1e-7 and abs(tab.gamma / ref.gamma - 1) < 1e-7

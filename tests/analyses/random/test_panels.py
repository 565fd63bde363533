"""The Gauss–Kronrod rule against numpy's Gauss–Legendre and exact monomial integrals; knots."""

import numpy as np
from numpy.testing import assert_allclose

from mstmm.analyses.random.panels import gauss_kronrod_15, initial_knots


def test_gauss_kronrod_rule_is_exact_to_its_degrees_and_embeds_gauss_legendre():
    x, wk, wg = gauss_kronrod_15()
    gauss_x, gauss_w = np.polynomial.legendre.leggauss(7)
    assert_allclose(x[1::2], gauss_x, rtol=0, atol=1e-15)
    assert_allclose(wg[1::2], gauss_w, rtol=0, atol=1e-15)
    assert np.all(wg[0::2] == 0)
    exact = np.array([(1 - (-1) ** (k + 1)) / (k + 1) for k in range(30)])
    kron = np.array([wk @ x**k for k in range(30)])
    gauss = np.array([wg @ x**k for k in range(30)])
    assert_allclose(kron[:23], exact[:23], rtol=0, atol=2e-15)
    assert_allclose(gauss[:14], exact[:14], rtol=0, atol=2e-15)
    assert abs(kron[24] - exact[24]) > 1e-9  # the degrees are sharp
    assert abs(gauss[14] - exact[14]) > 1e-6


def test_initial_knots_cover_band_breakpoints_and_poles():
    knots = initial_knots((5.0, 700.0), [50.0, 900.0], [2.0, 10.0], [3.0, 20.0, 300.0],
                          levels=1)
    assert knots[0] == 5.0 and knots[-1] == 700.0 and np.all(np.diff(knots) > 0)
    for f in (20.0, 300.0, 49.0, 50.0, 51.0, 10.0, 640.0):
        assert f in knots
    assert not np.any(knots > 700.0) and 3.0 not in knots


def test_clustered_poles_share_their_knots_and_fixed_knots_stay():
    knots = initial_knots((10.0, 100.0), [50.0, 50.05, 70.0], [1.0, 1.0, 0.0], [50.01])
    # 50.05's knots lie within a quarter bandwidth of 50's; 50 yields to the breakpoint.
    assert knots.tolist() == [10.0, 20.0, 40.0, 49.5, 50.01, 50.5, 70.0, 80.0, 100.0]
    # A narrower pole keeps its knots next to a wider one's.
    knots = initial_knots((10.0, 100.0), [50.0, 50.05], [1.0, 0.01])
    assert {50.045, 50.05, 50.055} <= set(np.round(knots, 10)) and 50.0 not in knots

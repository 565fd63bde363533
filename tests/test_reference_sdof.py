"""The closed-form SDOF pulse responses of reference_sdof against a tight DOP853 integration."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from reference_sdof import SHAPES, base_acceleration, sdof_response


def integrated(pieces, frequency_hz, q, t):
    """solve_ivp piece by piece (restarting at every breakpoint), rtol 1e-12."""
    om, zeta = 2 * np.pi * frequency_hz, 1 / (2 * q)
    edges = sorted({p[0] for p in pieces} | {p[1] for p in pieces} | {t[-1]})
    state, out = np.zeros(2), np.zeros((len(t), 2))
    for lo, hi in zip(edges[:-1], edges[1:]):
        mid = (lo + hi) / 2
        active = [p for p in pieces if p[0] <= mid <= p[1]]

        def rhs(s, y, active=active):
            u = base_acceleration(active, np.array([s]))[0] if active else 0.0
            return [y[1], -u - 2 * zeta * om * y[1] - om**2 * y[0]]

        inside = (t >= lo) & (t <= hi)
        sol = solve_ivp(rhs, (lo, hi), state, method="DOP853", rtol=1e-12, atol=1e-18,
                        t_eval=np.unique(np.r_[t[inside], hi]))
        out[inside] = sol.y.T[np.searchsorted(sol.t, t[inside])]
        state = sol.y[:, -1]
    z, v = out.T
    return z, v, -(2 * zeta * om * v + om**2 * z)


@pytest.mark.parametrize("q", [10.0, 3.0])
@pytest.mark.parametrize("frequency_hz", [20.0, 90.0, 400.0])
@pytest.mark.parametrize("name", sorted(SHAPES))
def test_closed_form_matches_integration(name, frequency_hz, q):
    a, duration = 100.0, 0.011
    pieces = SHAPES[name](a, duration)
    t = np.linspace(0, duration + 2 / frequency_hz, 301)
    exact = sdof_response(pieces, frequency_hz, q, t)
    reference = integrated(pieces, frequency_hz, q, t)
    # DOP853 at rtol 1e-12 over a few hundred steps keeps about 1e-10 of the peak.
    for e, r in zip(exact, reference):
        assert_allclose(e, r, rtol=0, atol=1e-9 * np.max(np.abs(r)))
    assert abs(exact[2][0]) < 1e-12 * a   # from rest, ÿ(0) = −(2ζω ż + ω² z) = 0

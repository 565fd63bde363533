"""The vectorised search pieces against closed forms."""

import numpy as np
from numpy.testing import assert_allclose

from mstmm.analyses.modal._search_steps import _log_linear_root, _monotone


def test_log_linear_root_is_exact_on_its_model():
    """f = (r − x)·e^(α + βx): three samples give r back, even with β·width = ±8."""
    rng = np.random.default_rng(5)
    n = 200
    r = rng.uniform(0.05, 0.95, n)
    beta = rng.uniform(-8, 8, n)
    alpha = rng.uniform(-50, 50, n)
    x1, x2 = np.zeros(n), np.ones(n)
    x3 = np.where(rng.random(n) < 0.5, rng.uniform(-1, -0.1, n), rng.uniform(1.1, 2, n))

    def f(x):
        return (r - x) * np.exp(alpha + beta * x)
    start = 0.5 * np.ones(n)  # a poor start: Newton on the eliminated equation recovers
    found = _log_linear_root(x1, f(x1), x2, f(x2), x3, f(x3), start, iterations=30)
    ok = np.isfinite(found)
    assert ok.mean() > 0.9  # NaN only where Newton did not settle: the caller then uses IQI
    assert_allclose(found[ok], r[ok], rtol=0, atol=1e-10)


def test_monotone_counts_within_brackets():
    count = np.array([0, 2, 1, 3, 5, 4, 4, 6])
    bracket = np.array([0, 0, 0, 0, 1, 1, 1, 1])
    assert _monotone(count, bracket).tolist() == [0, 2, 2, 3, 5, 5, 5, 6]

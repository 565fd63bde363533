"""Random-line synthesis: Parseval against the Riemann sum of the PSD, Gaussian statistics,
repeatability, the inverse FFT against the direct sum of lines."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from mstmm.environments import RandomSpectrum
from mstmm.errors import InputError
from mstmm.environments.synthesis import random_lines, record_from_lines

PSD = RandomSpectrum([20, 80, 350, 2000], [0.01, 0.04, 0.04, 0.007])


def test_fixed_amplitudes_give_the_riemann_sum_in_every_record():
    duration, step = 4.0, 1 / 8192
    f, c = random_lines(PSD, duration, step, np.random.default_rng(0), amplitudes="fixed")
    a = record_from_lines(c, int(round(duration / step)))
    riemann = np.sum(PSD(f[1:-1])) / duration
    assert np.mean(a**2) == pytest.approx(riemann, rel=1e-12)
    assert riemann == pytest.approx(PSD.grms**2, rel=2e-3)   # lines 0.25 Hz apart


def test_gaussian_records():
    duration, step = 2.0, 1 / 8192
    n = int(round(duration / step))
    rng = np.random.default_rng(42)
    records = np.array([record_from_lines(random_lines(PSD, duration, step, rng)[1], n)
                        for _ in range(40)])
    mean_square = np.mean(records**2, axis=1)
    standard_error = mean_square.std(ddof=1) / np.sqrt(len(mean_square))
    assert abs(mean_square.mean() - PSD.grms**2) < 3 * standard_error
    x = records.ravel() / np.sqrt(mean_square.mean())
    assert np.mean(x**4) == pytest.approx(3.0, abs=0.05)       # Gaussian kurtosis
    again = random_lines(PSD, duration, step, np.random.default_rng(42))[1]
    assert_allclose(record_from_lines(again, n), records[0], rtol=0, atol=0)


def test_inverse_fft_is_the_sum_of_lines():
    rng = np.random.default_rng(1)
    lines = rng.standard_normal(6) + 1j * rng.standard_normal(6)
    n = 16
    k, j = np.arange(6), np.arange(n)
    direct = np.real(np.exp(2j * np.pi * np.outer(j, k) / n) @ lines)
    assert_allclose(record_from_lines(lines, n), direct, rtol=0, atol=1e-14)
    with pytest.raises(InputError, match="Nyquist index 2 must be zero"):
        record_from_lines(lines, 4)


def test_bad_synthesis_input():
    rng = np.random.default_rng(0)
    with pytest.raises(InputError, match="even number"):
        random_lines(PSD, 1.0, 0.3, rng)
    with pytest.raises(InputError, match="need a duration and a step > 0"):
        random_lines(PSD, -1.0, 0.001, rng)
    with pytest.raises(InputError, match="amplitudes: unknown amplitudes 'uniform'"):
        random_lines(PSD, 1.0, 0.001, rng, amplitudes="uniform")

"""Peak refinement: real peaks between grid points, inside the user's range, and no
bracket edge reported as a peak."""

import numpy as np

from mstmm.analyses.frequency.peaks import refine_frf_peaks


def _sdof(f0: float, zeta: float):
    return lambda f: 1 / np.abs(1 - (np.asarray(f) / f0) ** 2 + 2j * zeta * np.asarray(f) / f0)


def test_a_natural_frequency_the_response_does_not_show_gives_no_peak_on_its_bracket_edge():
    # A new user's case: the 33.4487 Hz mode seeded a bracket [23.4487, 43.4487] on a 10 Hz
    # grid where this response only falls; the edge 23.4487 Hz was reported as a peak.
    f0, zeta = 20.0, 0.02
    h = _sdof(f0, zeta)
    grid = np.arange(10.0, 101.0, 10.0)
    peaks = refine_frf_peaks(h, grid, h(grid), np.array([f0, 33.4487]))
    exact = f0 * np.sqrt(1 - 2 * zeta**2)
    assert len(peaks) == 1
    assert abs(peaks[0].frequency_hz / exact - 1) < 1e-6
    assert abs(peaks[0].magnitude * 2 * zeta * np.sqrt(1 - zeta**2) - 1) < 1e-9


def test_one_frequency_is_its_own_peak_and_nothing_outside_the_grid_is_reported():
    h = _sdof(22.0, 0.05)
    peaks = refine_frf_peaks(h, np.array([22.05]), h(np.array([22.05])), np.array([22.0]))
    assert [(p.frequency_hz, p.magnitude) for p in peaks] == [(22.05, float(h(22.05)))]


def test_a_maximum_on_the_grid_s_lower_end_stays_on_it():
    h = _sdof(5.0, 0.05)  # falling over the whole grid
    grid = np.linspace(10.0, 100.0, 19)
    peaks = refine_frf_peaks(h, grid, h(grid))
    assert len(peaks) == 1
    assert grid[0] <= peaks[0].frequency_hz < grid[0] * (1 + 1e-5)

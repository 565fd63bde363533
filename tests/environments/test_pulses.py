"""Classical pulses: values against their defining formulas, velocity and displacement against
adaptive quadrature of the acceleration, compensation ending at rest, bad input."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from mstmm.errors import InputError
from mstmm.environments.pulses import (PULSES, HalfSine, Haversine, InitialPeakSawtooth, Square,
                                       SustainedAcceleration, TerminalPeakSawtooth, Trapezoid,
                                       pulse_from_name)
from mstmm.errors import MstmmError

A, T = 250.0, 0.011

# The shapes written out again, independently of the piece tables.
FORMULAS = {
    "half-sine": lambda s: A * np.sin(np.pi * s / T),
    "haversine": lambda s: A * np.sin(np.pi * s / T) ** 2,
    "terminal-peak-sawtooth": lambda s: A * s / T,
    "initial-peak-sawtooth": lambda s: A * (1 - s / T),
    "trapezoid": lambda s: A * np.minimum(1, np.minimum(s / (0.1 * T), (T - s) / (0.1 * T))),
    "square": lambda s: A + 0 * s,
}
VELOCITY_CHANGE = {"half-sine": 2 * A * T / np.pi, "haversine": A * T / 2,
                   "terminal-peak-sawtooth": A * T / 2, "initial-peak-sawtooth": A * T / 2,
                   "trapezoid": A * 0.9 * T, "square": A * T}


NODES, WEIGHTS = np.polynomial.legendre.leggauss(40)


def quad(func, a, b, points, scale=None):
    """∫ func from a to b by 40-point Gauss–Legendre on each smooth piece between breakpoints
    (each piece is a polynomial of degree <= 2 or a sine over at most half a period, so the
    rule is exact to rounding)."""
    edges = np.unique(np.r_[a, np.asarray(points)[(points > a) & (points < b)], b])
    lo, hi = edges[:-1, None], edges[1:, None]
    s = (lo + hi) / 2 + (hi - lo) / 2 * NODES
    return float(np.sum((hi - lo) / 2 * WEIGHTS * func(s)))


@pytest.mark.parametrize("name", sorted(PULSES))
def test_values_match_the_formulas_and_vanish_outside(name):
    pulse = PULSES[name](A, T)
    s = np.linspace(0, T, 101)[1:-1]
    assert_allclose(pulse(s), FORMULAS[name](s), rtol=1e-13, atol=1e-12 * A)
    assert_allclose(pulse(np.array([-1e-9, T + 1e-9, 2 * T])), 0.0, atol=0)
    assert pulse.velocity_change == pytest.approx(VELOCITY_CHANGE[name], rel=1e-13)
    assert np.max(np.abs(pulse(np.linspace(0, T, 2001)))) == pytest.approx(A, rel=1e-6)


def test_jumps_take_the_peak():
    assert TerminalPeakSawtooth(A, T)(np.array(T)) == A
    assert InitialPeakSawtooth(A, T)(np.array(0.0)) == A
    assert Square(A, T)(np.array([0.0, T])).tolist() == [A, A]


@pytest.mark.parametrize("compensation", [None, 0.1, 0.25])
@pytest.mark.parametrize("name", sorted(PULSES))
def test_velocity_and_displacement_are_the_integrals(name, compensation):
    pulse = PULSES[name](A, T, compensation=compensation)
    points = pulse.breakpoints
    for t in np.r_[np.linspace(0, pulse.end, 7)[1:], pulse.end * 1.3]:
        inside = points[points < t]
        v = quad(lambda s: pulse(np.array(s)), 0, t, inside, A * T)
        d = quad(lambda s, t=t: (t - s) * pulse(np.array(s)), 0, t, inside, A * T * t)
        assert pulse.velocity(np.array([t]))[0] == pytest.approx(v, rel=1e-10, abs=1e-13 * A * T)
        assert pulse.displacement(np.array([t]))[0] == pytest.approx(
            d, rel=1e-10, abs=1e-13 * A * T * pulse.end)


@pytest.mark.parametrize("p", [0.05, 0.1, 0.5, 1.0])
@pytest.mark.parametrize("name", sorted(PULSES))
def test_compensation_ends_at_rest(name, p):
    pulse = PULSES[name](A, T, compensation=p)
    points = pulse.breakpoints
    end = pulse.end
    # Independent: ∫a and ∫(t_e − s) a over the whole support by quadrature.
    assert abs(quad(lambda s: pulse(np.array(s)), 0, end, points, A * T)) < 1e-11 * A * T
    assert abs(quad(lambda s: (end - s) * pulse(np.array(s)), 0, end, points,
                    A * T * end)) < 1e-11 * A * T * end
    later = np.array([end, end + 0.01, end + 1.0])
    assert_allclose(pulse.velocity(later), 0, atol=1e-13 * A * T)
    assert_allclose(pulse.displacement(later), 0, atol=1e-13 * A * T * end)
    assert pulse.velocity_change == pytest.approx(0, abs=1e-13 * A * T)
    # The pre- and post-pulses are half-sines of −pA; the main pulse is unchanged.
    t1 = pulse.main_start
    s = np.linspace(0, T, 51)[1:-1]
    assert_allclose(pulse(t1 + s), FORMULAS[name](s), rtol=1e-12, atol=1e-12 * A)
    assert pulse(np.array(t1 / 2)) == pytest.approx(-p * A, rel=1e-13)
    assert pulse(np.array((t1 + T + end) / 2)) == pytest.approx(-p * A, rel=1e-13)


def test_half_sine_compensation_is_symmetric():
    pulse = HalfSine(A, T, compensation=0.2)
    assert pulse.main_start == pytest.approx(T / 0.4, rel=1e-14)
    assert pulse.end - pulse.main_start - T == pytest.approx(T / 0.4, rel=1e-13)


def test_breakpoints():
    assert_allclose(Trapezoid(A, 0.01, rise=0.2, fall=0.3).breakpoints, [0, 0.002, 0.007, 0.01],
                    rtol=1e-14)
    assert_allclose(HalfSine(A, T).breakpoints, [0, T])
    assert_allclose(Square(A, T).breakpoints, [0, T])
    assert len(Haversine(A, T, compensation=0.1).breakpoints) == 4
    assert_allclose(Trapezoid(A, T, rise=0.0, fall=0.0)(np.linspace(0, T, 5)), A)


def test_from_g_and_names():
    pulse = pulse_from_name("half-sine", 30, 0.011)
    assert pulse.peak == 30 * 9.80665 and pulse.peak_g == pytest.approx(30, rel=1e-15)
    assert isinstance(pulse, HalfSine) and pulse.duration == 0.011
    trapezoid = pulse_from_name("trapezoid", 10, 0.02, rise=0.05, fall=0.2, compensation=0.1)
    assert (trapezoid.rise, trapezoid.fall, trapezoid.compensation) == (0.05, 0.2, 0.1)
    assert list(PULSES) == ["half-sine", "haversine", "terminal-peak-sawtooth",
                            "initial-peak-sawtooth", "trapezoid", "square"]


@pytest.mark.parametrize("peak, duration, key", [
    (0, 0.01, "peak"), (-5, 0.01, "peak"), (np.nan, 0.01, "peak"), (np.inf, 0.01, "peak"),
    (30, 0, "duration"), (30, -0.01, "duration"), (30, np.nan, "duration"),
    ("30", 0.01, "peak"), (True, 0.01, "peak")])
def test_bad_peak_or_duration(peak, duration, key):
    with pytest.raises(InputError, match=f"^{key}: must be a finite number > 0") as info:
        pulse_from_name("half-sine", peak, duration)
    assert isinstance(info.value, (MstmmError, ValueError)) and "\n" not in str(info.value)


def test_bad_names_and_options():
    with pytest.raises(InputError, match="unknown pulse 'sine'; use one of half-sine, "
                                         "haversine, .*, square$"):
        pulse_from_name("sine", 30, 0.011)
    with pytest.raises(InputError, match="half-sine takes no option 'rise'"):
        pulse_from_name("half-sine", 30, 0.011, rise=0.1)
    for p in (0, -0.1, 1.5, np.nan, True):
        with pytest.raises(InputError, match="compensation: must be a fraction"):
            HalfSine(A, T, compensation=p)
    with pytest.raises(InputError, match="rise: must be a fraction"):
        Trapezoid(A, T, rise=-0.1)
    with pytest.raises(InputError, match="rise: rise \\+ fall = 1.2 exceeds"):
        Trapezoid(A, T, rise=0.6, fall=0.6)


def test_sustained_acceleration():
    load = SustainedAcceleration(15, "base.z")
    assert load.axis == "z" and load.excite == "base.z"
    assert load.acceleration == 15 * 9.80665
    assert load.vector.tolist() == [0, 0, 15 * 9.80665, 0, 0, 0]
    assert load.peak == 15 * 9.80665 and load.breakpoints.tolist() == [0.0]
    assert load(np.array([-1.0, 0.0, 5.0])).tolist() == [0, 15 * 9.80665, 15 * 9.80665]
    assert SustainedAcceleration(-2, "x").vector[0] == -2 * 9.80665
    with pytest.raises(InputError, match="axis: unknown axis 'w'; use x, y or z"):
        SustainedAcceleration(15, "w")
    for bad in (0, np.nan, "15"):
        with pytest.raises(InputError, match="n_g: must be a finite non-zero"):
            SustainedAcceleration(bad, "y")

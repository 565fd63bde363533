"""SRS: the exact maximax against closed-form SDOF responses (tests/reference_sdof.py), the
low-frequency asymptote, pyyeti.srs on densely sampled input, octave spacing, the record-band
warning and required SRS checks."""

import warnings

import numpy as np
import pytest
import scipy.optimize
from numpy.testing import assert_allclose

from mstmm.errors import InputError
from mstmm.environments.pulses import PULSES
from mstmm.environments.records import RecordChannel
from mstmm.environments.srs import (RequiredSRS, octave_frequencies, sample_with_breakpoints,
                                    shock_response_spectrum, shock_response_spectrum_of,
                                    smallwood_coefficients, warn_above_record_band)
from mstmm.errors import MstmmWarning
from mstmm.time_axis import Time
from reference_sdof import SHAPES, sdof_response

A, T = 100.0, 0.01


def exact_extremes(pieces, f, q, end):
    """max and −min of the closed-form absolute acceleration over all t ≥ 0, from rest: a
    dense grid (400 points per cycle and at least 400 per piece), then a bounded scalar
    search on the closed form around the best samples, breakpoints included."""
    stop = end + 2.0 / f
    edges = np.unique(np.r_[[p[0] for p in pieces], [p[1] for p in pieces], stop])
    grid = np.unique(np.concatenate([np.linspace(a, b, max(400, int((b - a) * f * 400)) + 1)
                                     for a, b in zip(edges[:-1], edges[1:])]))
    y = sdof_response(pieces, f, q, grid)[2]
    out = []
    for sign in (1.0, -1.0):
        k = int(np.argmax(sign * y))
        best = sign * y[k]
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
        found = scipy.optimize.minimize_scalar(
            lambda t, sign=sign: -sign * sdof_response(pieces, f, q, np.array([t]))[2][0],
            bounds=(lo, hi), method="bounded", options={"xatol": 1e-15})
        out.append(max(best, -found.fun, 0.0))
    return tuple(out)


def record_pieces(values, dt):
    """A sampled record as closed-form pieces: linear between samples, from rest."""
    return [(k * dt, (k + 1) * dt, values[k], (values[k + 1] - values[k]) / dt, 0.0, 0.0, 0.0)
            for k in range(len(values) - 1)]


FREQUENCIES = np.array([7.0, 33.0, 100.0, 260.0, 604.0, 1500.0])


@pytest.mark.parametrize("q", [10.0, 4.0, 30.0])
def test_exact_maximax_for_a_record(q):
    """A record is linear between samples and zero outside (it jumps at both ends): its SRS
    is the exact maximax of the closed-form response, to rounding."""
    rng = np.random.default_rng(int(q))
    dt = 2e-4
    values = np.r_[rng.standard_normal(120) * 30, 12.0]    # ends away from zero: a jump
    pos, neg, maximax = shock_response_spectrum(values, dt, FREQUENCIES, q=q)
    pieces = record_pieces(values, dt)
    for i, f in enumerate(FREQUENCIES):
        hi, lo = exact_extremes(pieces, f, q, len(values) * dt)
        assert pos[i] == pytest.approx(hi, rel=1e-10, abs=1e-12 * hi)
        assert neg[i] == pytest.approx(lo, rel=1e-10, abs=1e-12 * lo)
        assert maximax[i] == max(pos[i], neg[i])


@pytest.mark.parametrize("name", sorted(PULSES))
def test_every_pulse_within_1e_4_of_the_exact_maximax(name):
    """The issue's requirement, measured far below it: linear pulses (jumps included) to
    1e-11, the sines to 1e-7 (their chords are within 1e-8 of the curve)."""
    pieces = SHAPES[name](A, T)
    pos, neg, maximax = shock_response_spectrum_of(PULSES[name](A, T), FREQUENCIES, q=10.0)
    tight = 1e-7 if name in ("half-sine", "haversine") else 1e-11
    for i, f in enumerate(FREQUENCIES):
        hi, lo = exact_extremes(pieces, f, 10.0, T)
        assert abs(pos[i] - hi) <= tight * maximax[i], (f, pos[i], hi)
        assert abs(neg[i] - lo) <= tight * maximax[i], (f, neg[i], lo)


@pytest.mark.parametrize("name", ["terminal-peak-sawtooth", "initial-peak-sawtooth", "square"])
def test_jumps_on_samples_are_exact_with_left_limits(name):
    """A pulse sampled on a grid that holds its jumps, with the left limits given, is the
    same piecewise-linear input: exact."""
    pulse = PULSES[name](A, T)
    dt = T / 50
    t = np.arange(81) * dt               # past the pulse's end
    left, right = pulse.limits(t)
    _, _, exact = shock_response_spectrum_of(pulse, FREQUENCIES)
    _, _, sampled = shock_response_spectrum(right, dt, FREQUENCIES, left=left)
    assert_allclose(sampled, exact, rtol=1e-12)
    # Without the left limits a jump after the first sample is a ramp over one step:
    # measurably wrong.  (The initial-peak sawtooth jumps at the first sample, from rest,
    # which samples alone express.)
    _, _, ramp = shock_response_spectrum(pulse(t), dt, FREQUENCIES)
    if name == "initial-peak-sawtooth":
        assert_allclose(ramp, exact, rtol=1e-12)
    else:
        assert np.max(np.abs(ramp / exact - 1)) > 1e-3


def test_sampling_of_a_callable_keeps_breakpoints_and_limits():
    pulse = PULSES["trapezoid"](A, T)
    t, right, left = sample_with_breakpoints(pulse)
    assert set(np.round(pulse.breakpoints, 12)) <= set(np.round(t, 12))
    assert len(t) == 4                   # linear pieces need no more samples
    square = PULSES["square"](A, T)
    t, right, left = sample_with_breakpoints(square, 0.0, 2 * T)
    assert t.tolist() == [0.0, T, 2 * T]
    assert right.tolist() == [A, 0.0, 0.0] and left.tolist()[1:] == [A, 0.0]
    sine = PULSES["haversine"](A, T)     # meets its chord at the mid-points when n = 2
    t, right, _ = sample_with_breakpoints(sine)
    mid = 0.5 * (t[1:] + t[:-1])
    assert np.max(np.abs(sine(mid) - 0.5 * (right[1:] + right[:-1]))) <= 1e-8 * A
    with pytest.raises(InputError, match="end_s"):
        sample_with_breakpoints(lambda t: t)


def test_low_frequency_asymptote():
    """Far below 1/T the pulse acts as an impulse ΔV: ÿ = ΔV × (impulse response of the
    absolute acceleration), whose peak tends to ω ΔV as Q grows."""
    dt = T / 400
    t = np.arange(401) * dt
    pulse = PULSES["half-sine"](A, T)
    f = np.array([0.02, 0.05, 0.1])
    for q, tol in ((10.0, 0.08), (1000.0, 2e-3)):   # the peak is ω ΔV (1 − O(1/Q))
        _, _, maximax = shock_response_spectrum(pulse(t), dt, f, q=q)
        assert_allclose(maximax, 2 * np.pi * f * pulse.velocity_change, rtol=tol)
    # ... and exactly (to the O((ωT)²) finite-duration effect) the impulse response's peak:
    # z(τ) = −ΔV e^{−ζωτ} sin(ω_d τ)/ω_d.
    q = 10.0
    zeta, om = 1 / (2 * q), 2 * np.pi * f[:, None]
    wd = om * np.sqrt(1 - zeta**2)
    tau = np.linspace(0, 1.5, 200001)[None, :] / f[:, None]
    z = -np.exp(-zeta * om * tau) * np.sin(wd * tau) / wd
    v = -np.exp(-zeta * om * tau) * (np.cos(wd * tau) - zeta * om / wd * np.sin(wd * tau))
    impulse_peak = np.max(np.abs(2 * zeta * om * v + om**2 * z), axis=1)
    _, _, maximax = shock_response_spectrum(pulse(t), dt, f, q=q, points_per_cycle=2000)
    assert_allclose(maximax, impulse_peak * pulse.velocity_change, rtol=1e-5)


def _pyyeti():
    saved = np.get_printoptions()
    module = pytest.importorskip("pyyeti.srs")
    np.set_printoptions(**saved)      # pyyeti sets legacy="1.13" printing on import
    return module


@pytest.mark.parametrize("name", ["half-sine", "haversine", "trapezoid"])
def test_against_pyyeti_on_the_pulse_sampled_at_2_mhz(name):
    """The issue's measurement: pyyeti.srs on the analytic pulse at 2 MHz (its peaks are read
    at samples, at most 1 − cos(π f / 1 MHz) low: 1.6e-10 at 3 kHz)."""
    pyyeti_srs = _pyyeti()
    sr, pulse = 2e6, PULSES[name](A, T)
    t = np.arange(int(round((T + 0.2) * sr)) + 1) / sr
    f = octave_frequencies(10, 3000, 3)
    theirs = pyyeti_srs.srs(pulse(t), sr, f, 10.0, peak="abs", time="total", rolloff=None,
                            parallel="no")
    _, _, ours = shock_response_spectrum_of(pulse, f)
    assert_allclose(ours, theirs, rtol=1e-6)


def test_against_pyyeti_on_a_record_upsampled():
    """pyyeti's ramp-invariant filter is exact at its samples; on the record linearly
    upsampled 8x (the same input) its sampled peaks lie below the exact maximax, and close
    (measured within 7.5e-4 at 8x).  Finer upsampling costs pyyeti
    digits: its coefficients cancel as ε/(ωh)², 1e-7 at 64x and 25 Hz.  The exact values
    themselves are checked against the closed form above."""
    pyyeti_srs = _pyyeti()
    rng = np.random.default_rng(12)
    sr, up = 20000.0, 8
    signals = rng.standard_normal((600, 2)) * np.array([1.0, 30.0])
    signals[[0, -1]] = 0.0               # pyyeti starts from rest and ramps at the ends
    fine = np.arange((len(signals) - 1) * up + 1) / up
    dense = np.stack([np.interp(fine, np.arange(len(signals)), signals[:, j])
                      for j in range(2)], axis=1)
    f = octave_frequencies(20, 2000, 6)
    for q in (10.0, 25.0, 3.0):
        ours = shock_response_spectrum(signals, 1 / sr, f, q=q)
        for peak, mine in (("pos", ours[0]), ("neg", ours[1]), ("abs", ours[2])):
            theirs = pyyeti_srs.srs(dense, up * sr, f, q, peak=peak, time="total",
                                    rolloff=None, parallel="no")
            assert np.all(mine >= theirs * (1 - 1e-9))
            assert np.all(mine <= theirs * (1 + 1e-3))


def test_smallwood_coefficients_are_pyyeti_s():
    pyyeti_srs = _pyyeti()
    f = octave_frequencies(20, 2000, 6)
    b, a = smallwood_coefficients(f, 1 / 20000.0, 10.0)
    for i in (0, len(f) - 1):
        yb, ya = pyyeti_srs.absacce(10.0, 1 / 20000.0, 2 * np.pi * f[i])
        assert_allclose(b[i], yb, rtol=1e-14)
        assert_allclose(a[i], ya, rtol=1e-14)


def test_a_record_warns_above_a_tenth_of_its_sample_rate():
    with pytest.warns(MstmmWarning, match=r"above a tenth of the sample rate.*1000 Hz"):
        warn_above_record_band(np.array([500.0, 1200.0]), 1e-4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warn_above_record_band(np.array([500.0, 1000.0]), 1e-4)


def test_a_record_channel_is_taken_on_its_own_samples():
    values = np.r_[0.0, 3.0, -2.0, 5.0]
    channel = RecordChannel(Time(1e-3, 4), values)
    assert_allclose(shock_response_spectrum_of(channel, FREQUENCIES)[2],
                    shock_response_spectrum(values, 1e-3, FREQUENCIES)[2], rtol=1e-14)
    left, right = channel.limits(np.array([0.0, 1e-3, 3e-3]))
    assert left.tolist() == [0.0, 3.0, 5.0] and right.tolist() == [0.0, 3.0, 0.0]


def test_one_and_several_signals_agree():
    dt = 1e-4
    x = PULSES["half-sine"](A, T)(np.arange(200) * dt)
    one = shock_response_spectrum(x, dt, FREQUENCIES)
    both = shock_response_spectrum(np.c_[x, -2 * x], dt, FREQUENCIES)
    assert one[0].shape == (len(FREQUENCIES),)
    assert both[0].shape == (len(FREQUENCIES), 2)
    assert_allclose(both[0][:, 0], one[0], rtol=0)
    assert_allclose(both[0][:, 1], 2 * one[1], rtol=1e-15)
    assert_allclose(both[1][:, 1], 2 * one[0], rtol=1e-15)


def test_octave_frequencies():
    f = octave_frequencies(10, 10000, 12)
    assert f[0] == 10 and len(f) == 120
    assert_allclose(f[1:] / f[:-1], 2 ** (1 / 12), rtol=1e-14)
    assert_allclose(octave_frequencies(100, 800, 3)[[0, 3, 6, 9]], [100, 200, 400, 800],
                    rtol=1e-14)
    with pytest.raises(InputError, match="octave: must be a positive integer"):
        octave_frequencies(10, 100, 0)
    with pytest.raises(InputError, match="need 0 < start <= stop"):
        octave_frequencies(100, 10)
    # Bounded: `srs --octave 1e7` and `shock --srs --octave 100000` asked for millions.
    with pytest.raises(InputError, match="octave: at most 100 frequencies per octave"):
        octave_frequencies(10, 100, 100000)
    with pytest.raises(InputError, match="octave: at most 100 frequencies per octave"):
        octave_frequencies(10, 100, 1e7)
    with pytest.raises(InputError, match="at most 10000: narrow the range"):
        octave_frequencies(1e-30, 1e4, 100)


@pytest.mark.parametrize("kwargs, match", [
    (dict(acceleration=np.array([0.0, np.nan])), "acceleration: sample 1 is not finite"),
    (dict(step_s=0.0), "step_s: must be a finite number > 0 s"),
    (dict(step_s=np.nan), "step_s: must be"),
    (dict(frequency_hz=np.array([0.0, 10.0])), "frequency_hz: natural frequencies must"),
    (dict(q=0.5), "q: must be a finite number > 0.5"),
    (dict(points_per_cycle=-1), "points_per_cycle: must be an integer >= 0"),
])
def test_bad_srs_input(kwargs, match):
    args = dict(acceleration=np.zeros(5), step_s=1e-3, frequency_hz=np.array([10.0]))
    with pytest.raises(InputError, match=match):
        shock_response_spectrum(**(args | kwargs))


def test_required_srs_interpolation_and_check():
    required = RequiredSRS([100, 1000, 4000], [20, 200, 200], tolerance_db=(3, 6))
    f = np.array([50.0, 100.0, 316.2277660168379, 2000.0, 5000.0])
    assert_allclose(required(f)[1:4], [20, 63.245553203367585, 200], rtol=1e-13)
    assert np.isnan(required(f)[[0, 4]]).all()
    values = np.array([1.0, 20 * 10 ** (-2.9 / 20), 70.0, 200 * 10 ** (6.5 / 20), 1.0])
    check = required.check(f, values)
    assert_allclose(check.frequency_hz, f[1:4])
    assert check.passed.tolist() == [True, True, False]
    assert_allclose(check.margin_db, [0.1, 3 + 20 * np.log10(70 / 63.245553203367585), -0.5],
                    rtol=1e-10)
    assert check.worst_margin_db == pytest.approx(-0.5, rel=1e-10)
    assert check.worst_frequency_hz == 2000.0 and not check.all_passed
    with pytest.raises(InputError, match="no SRS frequency lies inside"):
        required.check(np.array([10.0]), np.array([1.0]))


def test_required_srs_files(tmp_path):
    (tmp_path / "req.toml").write_text('name = "516 crash"\ntolerance_db = [1.5, 3]\n'
                                       'breakpoints = [[100, 10], [1000, 100]]\n')
    toml = RequiredSRS.read(tmp_path / "req.toml")
    assert toml.tolerance_db == (1.5, 3.0) and toml.name == "516 crash"
    (tmp_path / "req.csv").write_text("frequency_hz,g\n100,10\n1000,100\n")
    csv = RequiredSRS.read(tmp_path / "req.csv")
    assert_allclose(csv.level, [10, 100])
    assert csv.tolerance_db == (3.0, 3.0)
    assert RequiredSRS.from_rows([(100, 10), (1000, 100)]).frequency_hz.tolist() == [100, 1000]
    (tmp_path / "bad.csv").write_text("frequency_hz,g\n100,10\n1000,x\n")
    with pytest.raises(InputError, match="bad.csv: row 3: expected two numbers"):
        RequiredSRS.read(tmp_path / "bad.csv")
    (tmp_path / "head.csv").write_text("f,level\n100,10\n")
    with pytest.raises(InputError, match="line 1: the first line must be the header"):
        RequiredSRS.read(tmp_path / "head.csv")
    (tmp_path / "bin.csv").write_bytes(b"\xff\xfe\x00\x81")
    with pytest.raises(InputError, match="bin.csv: not a UTF-8 text file"):
        RequiredSRS.read(tmp_path / "bin.csv")
    with pytest.raises(InputError, match="tolerance_db: tolerances are magnitudes"):
        RequiredSRS([1, 2], [1, 1], tolerance_db=-3)
    with pytest.raises(InputError, match="strictly increasing"):
        RequiredSRS([2, 1], [1, 1])


@pytest.mark.parametrize("q", [0.6, 10.0, 50.0])
def test_residual_window_holds_the_extremes(q):
    """Following the free response for 1.5 damped periods gives the same SRS as for 20.
    (At very high Q the next cycle's peak, smaller by e^{−π/Q}, could beat a sampled peak
    missed by up to 1 − cos(π/20) = 1.2 %, the stated sampling error; Q ≤ 50 keeps clear.)"""
    dt = T / 200
    t = np.arange(201) * dt
    x = PULSES["half-sine"](A, T)(t)
    f = np.array([2.0, 20.0, 300.0])
    short = shock_response_spectrum(x, dt, f, q=q)
    long = shock_response_spectrum(x, dt, f, q=q, residual_periods=20.0)
    for a, b in zip(short, long):
        assert_allclose(a, b, rtol=0, atol=1e-12 * A)

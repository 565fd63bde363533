"""SRS: Smallwood's filter against exact SDOF responses (tests/reference_sdof.py), the
low-frequency asymptote, pyyeti.srs, octave spacing and required SRS checks."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from mstmm.errors import InputError
from mstmm.environments.pulses import PULSES
from mstmm.environments.srs import (RequiredSRS, octave_frequencies, shock_response_spectrum,
                                    smallwood_coefficients)
from reference_sdof import SHAPES, sdof_response

A, T = 100.0, 0.01


def exact_at_filter_samples(pieces, f, q, dt, n, ppc=20, residual_periods=1.5):
    """max/−min of the closed-form response at the instants where the filter is evaluated:
    t = −dt + (j + 1) h, h = dt/m (the response is zero before 0)."""
    m = max(1, int(np.ceil(ppc * f * dt))) if ppc else 1
    h = dt / m
    nres = int(np.ceil(residual_periods / (f * np.sqrt(1 - 1 / (4 * q * q)) * h)))
    total = m * (n + 1 + (nres + m - 1) // m)
    t = -dt + (np.arange(total) + 1) * h
    y = np.where(t >= 0, sdof_response(pieces, f, q, np.maximum(t, 0))[2], 0.0)
    return y.max(), -y.min()


def true_srs(pieces, f, q, end):
    """max/−min of the closed-form response on a very fine grid (4000 points per cycle)."""
    t = np.linspace(0, end + 2 / f, int((end + 2 / f) * f * 4000) + 2)
    y = sdof_response(pieces, f, q, t)[2]
    return y.max(), -y.min()


FREQUENCIES = np.array([7.0, 33.0, 100.0, 260.0, 1500.0])


@pytest.mark.parametrize("q", [10.0, 4.0, 30.0])
def test_exact_for_piecewise_linear_input(q):
    # The trapezoid's corners fall on samples, so the input is linear between samples and the
    # ramp-invariant filter is exact at every evaluation instant.
    dt = T / 200
    t = np.arange(201) * dt
    pulse = PULSES["trapezoid"](A, T)
    pos, neg, maximax = shock_response_spectrum(pulse(t), dt, FREQUENCIES, q=q)
    for i, f in enumerate(FREQUENCIES):
        hi, lo = exact_at_filter_samples(SHAPES["trapezoid"](A, T), f, q, dt, len(t))
        assert pos[i] == pytest.approx(hi, rel=1e-10)
        assert neg[i] == pytest.approx(lo, rel=1e-10)
        assert maximax[i] == max(pos[i], neg[i])


@pytest.mark.parametrize("name", ["half-sine", "haversine"])
def test_smooth_pulses_converge_to_the_exact_srs(name):
    """Linear interpolation of a smooth pulse errs by O(dt²) at the filter's instants: the
    error (relative to each frequency's maximax) drops 4x per halving, to 3e-6 at T/dt = 1000.
    Against the continuous-time extremes the peak sampling adds at most 1 − cos(π/p)."""
    pieces = SHAPES[name](A, T)
    errors = []
    for n in (250, 500, 1000):
        dt = T / n
        t = np.arange(n + 1) * dt
        pos, neg, maximax = shock_response_spectrum(PULSES[name](A, T)(t), dt, FREQUENCIES)
        exact = np.array([exact_at_filter_samples(pieces, f, 10, dt, len(t))
                          for f in FREQUENCIES])
        errors.append(np.max(np.abs(np.c_[pos, neg] - exact) / maximax[:, None]))
    assert errors[-1] < 3e-6
    assert 3.8 < errors[0] / errors[1] < 4.2 and 3.8 < errors[1] / errors[2] < 4.2
    p = 400
    pos, neg, maximax = shock_response_spectrum(PULSES[name](A, T)(t), dt, FREQUENCIES,
                                                points_per_cycle=p)
    exact = np.array([true_srs(pieces, f, 10, T) for f in FREQUENCIES])
    assert np.all(np.abs(np.c_[pos, neg] - exact) / maximax[:, None]
                  < 1 - np.cos(np.pi / p) + 3e-6)


@pytest.mark.parametrize("name", ["terminal-peak-sawtooth", "initial-peak-sawtooth", "square"])
def test_pulses_with_jumps_converge_to_the_exact_srs(name):
    """A jump becomes a ramp over one step: O(dt), halving per halving, 2e-3 at T/dt = 2000."""
    pieces = SHAPES[name](A, T)
    errors = []
    for n in (500, 1000, 2000):
        dt = T / n
        t = np.arange(n + 1) * dt
        pos, neg, _ = shock_response_spectrum(PULSES[name](A, T)(t), dt, FREQUENCIES[:4], q=10,
                                              points_per_cycle=400)
        exact = np.array([true_srs(pieces, f, 10, T) for f in FREQUENCIES[:4]])
        errors.append(np.max(np.abs(np.c_[pos, neg] - exact) / exact.max(axis=1)[:, None]))
    assert errors[-1] < 2e-3
    assert 1.6 < errors[0] / errors[1] < 2.4 and 1.6 < errors[1] / errors[2] < 2.4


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


def test_against_pyyeti():
    saved = np.get_printoptions()
    pyyeti_srs = pytest.importorskip("pyyeti.srs")
    np.set_printoptions(**saved)      # pyyeti sets legacy="1.13" printing on import
    rng = np.random.default_rng(12)
    sr = 20000.0
    signals = rng.standard_normal((3000, 2)) * np.array([1.0, 30.0])
    signals[-200:] *= np.linspace(1, 0, 200)[:, None]
    f = octave_frequencies(20, 2000, 6)
    for q in (10.0, 25.0, 3.0):
        ours = shock_response_spectrum(signals, 1 / sr, f, q=q, points_per_cycle=0)
        for peak, mine in (("pos", ours[0]), ("neg", ours[1]), ("abs", ours[2])):
            theirs = pyyeti_srs.srs(signals, sr, f, q, peak=peak, time="total", rolloff=None,
                                    parallel="no")
            assert_allclose(mine, theirs, rtol=1e-11)
    b, a = smallwood_coefficients(f, 1 / sr, 10.0)
    for i in (0, len(f) - 1):
        yb, ya = pyyeti_srs.absacce(10.0, 1 / sr, 2 * np.pi * f[i])
        assert_allclose(b[i], yb, rtol=1e-14)
        assert_allclose(a[i], ya, rtol=1e-14)


def test_one_and_several_signals_agree():
    dt = 1e-4
    x = PULSES["half-sine"](A, T)(np.arange(200) * dt)
    one = shock_response_spectrum(x, dt, FREQUENCIES)
    both = shock_response_spectrum(np.c_[x, -2 * x], dt, FREQUENCIES)
    assert one[0].shape == (5,) and both[0].shape == (5, 2)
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
    with pytest.raises(InputError, match="bin.csv: cannot read the required SRS"):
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

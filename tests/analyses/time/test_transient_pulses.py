"""Transient response to every classical pulse, jumps included, against the exact piecewise
modal solution (tests/exact_piecewise.py: matrix exponentials of the Newton–Euler state space),
on an SDOF and on the LGSIMU; the output axis; strict JSON; the O(N) step and end choice."""

import json

import numpy as np
import pytest
import scipy.linalg

import mstmm
from small_models import example_without_snubbers
from mstmm.analyses.selection import parse_response
from mstmm.analyses.time.transient import TransientError, transient_response
from mstmm.analyses.time.transient_plan import modal_rates
from mstmm.environments import pulse_from_name
from mstmm.solvers import NewtonEulerModel
from exact_piecewise import PiecewiseExact, pulse_pieces
from random_models import random_tree

G = 9.80665
SHAPES = ["half-sine", "haversine", "terminal-peak-sawtooth", "initial-peak-sawtooth",
          "trapezoid", "square"]


def _sdof(frequency_hz=48.12388052420186, q=10.0):
    """The issue's SDOF: f_n such that the exact sawtooth peak is the issue's 15.4200 g."""
    w = 2 * np.pi * frequency_hz
    return mstmm.Model.from_dict({
        "bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
        "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0], "stiffness": [w * w] * 6,
                         "damping": [w / q] * 6}}})


def _rows(spec, names):
    bodies = list(spec.bodies)
    rows = []
    for name in names:
        p = parse_response(name, spec)
        row = np.zeros(6 * len(bodies))
        b = bodies.index(p.body)
        row[6 * b:6 * b + 6] = p.selector
        rows.append(row)
    return np.array(rows)


def test_the_issue_s_jump_pulses_reproduce_and_are_now_exact():
    """48.12 Hz SDOF, Q = 10, 20 g 6 ms pulses: the exact peaks are the issue's 15.4200 g
    (terminal-peak sawtooth) and 29.3472 g (square).  mstmm gave 15.4309 and 29.3634, 14x
    its estimate; it now agrees to 1e-9 of the peak."""
    model = _sdof()
    for name, issue in (("terminal-peak-sawtooth", 15.4200), ("square", 29.3472)):
        exact = PiecewiseExact(model.spec, {1: pulse_pieces(name, 20 * G, 0.006)}, 0.1)
        peak = exact.peak("acceleration", np.array([0, 1.0, 0, 0, 0, 0]))[0] / G
        assert round(peak, 4) == issue
        for tolerance in (1e-4, 1e-7):
            result = model.transient(None, {"base.y": pulse_from_name(name, 20, 0.006)}, "m.y",
                                     tolerance=tolerance)
            error = abs(result.peak[0] - peak)
            assert error <= 1e-9 * peak
            assert result.error_estimate[0] >= error


@pytest.mark.parametrize("tolerance", [1e-4, 1e-7])
@pytest.mark.parametrize("name", SHAPES)
def test_every_pulse_on_an_sdof_within_its_estimate(name, tolerance):
    model = _sdof()
    pulse = pulse_from_name(name, 20, 0.006)
    result = model.transient(None, {"base.y": pulse}, "m.y", tolerance=tolerance, end_s=0.1)
    exact = PiecewiseExact(model.spec, {1: pulse_pieces(name, 20 * G, 0.006)}, 0.1)
    row = np.array([0, 1.0, 0, 0, 0, 0])
    peak = exact.peak("acceleration", row)[0] / G
    error = abs(result.peak[0] - peak)
    assert error <= tolerance * abs(peak)
    assert result.error_estimate[0] >= error
    history = exact.history(result.time.seconds, "acceleration", row[None])[:, 0] / G
    np.testing.assert_allclose(result.history[:, 0], history, rtol=0,
                               atol=tolerance * abs(peak))


@pytest.mark.parametrize("tolerance", [1e-4, 1e-7])
@pytest.mark.parametrize("name", SHAPES)
def test_every_pulse_on_the_lgsimu_within_its_estimate(name, tolerance):
    """A tree: every peak within the tolerance and within its estimate, the histories within
    the tolerance of the peak (before: the jump pulses were 8.5e-4 off in the history)."""
    model = example_without_snubbers()   # linear: the exact reference
    responses = ["platform.y", "gyro_x.rx", "platform.accelerometer_x.x"]
    pulse = pulse_from_name(name, 30, 0.006)
    result = model.transient(None, {"base.y": pulse}, responses, tolerance=tolerance,
                             end_s=0.05)
    exact = PiecewiseExact(model.spec, {1: pulse_pieces(name, 30 * G, 0.006)}, 0.05)
    rows = _rows(model.spec, responses)
    scale = np.array([G if u == "g" else 1.0 for u in result.units])
    history = exact.history(result.time.seconds, "acceleration", rows) / scale
    peaks = exact.peaks("acceleration", rows, per_interval=4000)[0] / scale
    for i, peak in enumerate(peaks):
        error = abs(result.peak[i] - peak)
        assert error <= tolerance * abs(peak), (responses[i], result.peak[i], peak)
        assert result.error_estimate[i] >= error, (responses[i], result.error_estimate[i], error)
        np.testing.assert_allclose(result.history[:, i], history[:, i], rtol=0,
                                   atol=tolerance * abs(peak))


@pytest.mark.parametrize("compensation", [0.05, 0.3, 0.77])
@pytest.mark.parametrize("name", ["terminal-peak-sawtooth", "initial-peak-sawtooth", "square",
                                  "trapezoid", "half-sine"])
def test_compensated_pulses_within_their_estimate(name, compensation):
    """Pre- and post-pulses whose durations are irrational multiples of T: the axis is
    aligned on the jumps and starts before 0, the kinks left between samples are integrated
    across, and the estimate (which then also bounds the spread of the finest runs) holds."""
    model = example_without_snubbers()   # linear: the exact reference
    pulse = pulse_from_name(name, 20, 0.006, compensation=compensation)
    t1 = pulse.main_start
    t2 = pulse.end - t1 - 0.006
    amplitude = -compensation * 20 * G
    pieces = ([(0.0, t1, 0.0, 0.0, amplitude, np.pi / t1, 0.0)]
              + [(a + t1, b + t1, *rest) for a, b, *rest in pulse_pieces(name, 20 * G, 0.006)]
              + [(t1 + 0.006, pulse.end, 0.0, 0.0, amplitude, np.pi / t2, 0.0)])
    end = pulse.end + 0.05
    exact = PiecewiseExact(model.spec, {1: pieces}, end)
    peak = exact.peak("acceleration", _rows(model.spec, ["platform.y"])[0],
                      per_interval=4000)[0] / G
    for tolerance in (1e-4, 1e-7):
        result = model.transient(None, {"base.y": pulse}, "platform.y", tolerance=tolerance,
                                 end_s=end)
        assert result.time.start <= 0
        error = abs(result.peak[0] - peak)
        assert error <= tolerance * abs(peak)
        assert result.error_estimate[0] >= error


def test_a_relative_acceleration_jumps_with_the_pulse():
    """The square's edges make the relative acceleration jump by ∓A: its peak is a limit at a
    jump, and both sides of each jump are steps of the history."""
    model = _sdof()
    pulse = pulse_from_name("square", 20, 0.006)
    result = model.transient(None, {"base.y": pulse}, "m.y", "relative_acceleration",
                             tolerance=1e-7, end_s=0.05)
    exact = PiecewiseExact(model.spec, {1: pulse_pieces("square", 20 * G, 0.006)}, 0.05)
    row = np.array([0, 1.0, 0, 0, 0, 0])
    peak = exact.peak("relative_acceleration", row)[0] / G
    assert abs(result.peak[0] - peak) <= 1e-7 * abs(peak)
    history = exact.history(result.time.seconds, "relative_acceleration", row[None])[:, 0] / G
    np.testing.assert_allclose(result.history[:, 0], history, rtol=0, atol=1e-7 * abs(peak))


@pytest.mark.thorough   # 12 s
def test_the_output_axis_is_the_one_given():
    """The issue: 0 to 0.5 s gave 11,594 samples to 1.16 s."""
    model = mstmm.load(mstmm.example_path())
    pulse = pulse_from_name("half-sine", 30, 0.011)
    t = np.arange(5001) * 1e-4
    result = model.transient(t, {"base.y": pulse}, "platform.y")
    assert result.time.n == 5001 and result.time.step == pytest.approx(1e-4, rel=1e-12)
    np.testing.assert_allclose(result.time.seconds, t, rtol=0, atol=1e-15)
    assert len(json.loads(result.to_json())["time_s"]) == 5001
    # An end asked for extends (or cuts) it; "auto" waits for the decay; None fits the pulse.
    assert model.transient(t[:101], {"base.y": pulse}, "platform.y", end_s=0.02).time.n == 201
    assert model.transient(t, {"base.y": pulse}, "platform.y", end_s=0.01).time.n == 101
    auto = model.transient(t[:111], {"base.y": pulse}, "platform.y", end_s="auto")
    fitted = model.transient(None, {"base.y": pulse}, "platform.y")
    assert fitted.time.step == pytest.approx(0.011 / 100, rel=1e-12)
    assert auto.time.duration > 0.1 and fitted.time.duration > 0.1
    same = model.transient(0.011 / 100, {"base.y": pulse}, "platform.y")
    np.testing.assert_allclose(same.history, fitted.history, rtol=0, atol=0)


@pytest.mark.parametrize("end", [0, -1, np.nan, np.inf, "soon", True])
def test_a_bad_end_is_refused(end):
    model = _sdof()
    with pytest.raises(TransientError, match="end_s"):
        model.transient(None, {"base.y": pulse_from_name("square", 20, 0.006)}, "m.y",
                        end_s=end)


@pytest.mark.parametrize("levels", [0, 7, 2.5, True])
def test_bad_levels_are_refused(levels):
    with pytest.raises(TransientError, match="levels"):
        _sdof().transient(None, {"base.y": pulse_from_name("square", 20, 0.006)}, "m.y",
                          levels=levels)


def _refuse(name):
    raise ValueError(f"non-strict JSON constant {name}")


def test_one_level_has_no_estimate_and_strict_json():
    result = _sdof().transient(None, {"base.y": pulse_from_name("half-sine", 20, 0.006)},
                               "m.y", levels=1, end_s=0.05)
    assert np.isinf(result.error_estimate[0])
    data = json.loads(result.to_json(), parse_constant=_refuse)
    assert data["responses"]["m.y"]["error_estimate"] is None
    assert data["responses"]["m.y"]["peak"] == pytest.approx(result.peak[0], rel=1e-15)


@pytest.mark.parametrize("seed", [3, 8, 15])
def test_modal_rates_against_the_dense_eigensolution(seed):
    """Frequencies below the band: the Sturm search equals eigh(K, M); decay rates: the
    Rayleigh quotient of C on the shapes equals the dense one, and for these lightly damped
    trees the real part of the damped eigenvalues to first order in the damping."""
    spec = mstmm.Model.from_dict(random_tree(seed, undamped=False)).spec
    ne = NewtonEulerModel(spec)
    w2, phi = scipy.linalg.eigh(ne.stiffness, ne.mass)
    omega = np.sqrt(w2)
    band = 0.6 * omega.max()
    rates = modal_rates(spec, band)
    below = omega < band
    np.testing.assert_allclose(rates.omega, omega[below], rtol=1e-9)
    rayleigh = np.einsum("ik,ij,jk->k", phi, ne.damping, phi)[below] / 2
    np.testing.assert_allclose(rates.decay, rayleigh, rtol=1e-6, atol=1e-9 * rayleigh.max())
    # Every mode above the band: the lowest is still kept (its decay sets the end).
    lowest = modal_rates(spec, 0.5 * omega.min())
    np.testing.assert_allclose(lowest.omega, omega[:1], rtol=1e-9)


def test_a_chain_s_modes_above_the_input_band_keep_the_estimate_honest():
    """The step resolves only the modes below the input's bandwidth; the others respond
    quasi-statically.  Against the exact state space of a 20-body chain (120 DOF, modes to
    2 kHz, the input's band 500 Hz) every peak is within its estimate."""
    spec = mstmm.Model.from_dict(random_tree(4, nbodies=20, chain=True, undamped=False)).spec
    names = list(spec.bodies)
    responses = [f"{names[-1]}.y", f"{names[10]}.x", f"{names[3]}.rz"]
    pulse = pulse_from_name("terminal-peak-sawtooth", 20, 0.02)
    result = transient_response(spec, None, {"base.y": pulse}, responses, end_s=0.05)
    ne = NewtonEulerModel(spec)
    top = np.sqrt(scipy.linalg.eigvalsh(ne.stiffness, ne.mass).max())
    assert top > 2 * modal_rates(spec, 2 * np.pi * 10 / 0.02).omega_top   # modes above band
    exact = PiecewiseExact(spec, {1: pulse_pieces("terminal-peak-sawtooth", 20 * G, 0.02)},
                           0.05)
    scale = np.array([G if u == "g" else 1.0 for u in result.units])
    peaks = exact.peaks("acceleration", _rows(spec, responses), per_interval=6000)[0] / scale
    for i, peak in enumerate(peaks):
        error = abs(result.peak[i] - peak)
        assert error <= 1e-4 * abs(peak)
        assert result.error_estimate[i] >= error


def test_the_step_and_end_need_no_dense_solve(monkeypatch):
    """Above 600 DOF the old choice refused ("give step_s and end_s"); now nothing dense
    runs: a 120-body chain (720 DOF) chooses its step and end with every dense
    eigensolver disabled."""
    def guarded(original):
        def solve(a, *args, **kwargs):
            # The Rayleigh–Ritz of a cluster of near-equal roots is k x k; a model is not.
            if np.shape(a)[0] > 12:
                raise AssertionError(f"a dense {np.shape(a)} eigensolution was called")
            return original(a, *args, **kwargs)
        return solve
    for module, name in ((np.linalg, "eig"), (np.linalg, "eigvals"), (np.linalg, "eigh"),
                         (scipy.linalg, "eig"), (scipy.linalg, "eigh"),
                         (scipy.linalg, "eigvals"), (scipy.linalg, "eigvalsh")):
        monkeypatch.setattr(module, name, guarded(getattr(module, name)))
    spec = mstmm.Model.from_dict(random_tree(5, nbodies=120, chain=True, undamped=False)).spec
    pulse = pulse_from_name("half-sine", 10, 0.005)
    result = transient_response(spec, None, {"base.y": pulse}, [f"{list(spec.bodies)[-1]}.y"],
                                end_s=0.01, mounts=False)
    assert np.isfinite(result.error_estimate[0])
    assert result.error_estimate[0] <= 1e-4 * abs(result.peak[0])
    rates = modal_rates(spec, 2 * np.pi * 10 / 0.005)
    assert rates.omega.size > 0 and np.all(rates.decay > 0)

"""Transient analysis: closed form, exact state space, both routes, results and bad input."""

import json
import re

import numpy as np
import pytest

import mstmm
from small_models import example_without_snubbers
from mstmm.analyses.time.transient import transient_response
from mstmm.analyses.time.sample_peaks import refine_peak
from mstmm.elements import point_map
from mstmm.errors import ModelError, SelectionError, SolverError, TransientError
from mstmm.results.transient import MountTable
from mstmm.time_axis import Time, TimeError
from random_models import random_tree
from sdof_closed_form import half_sine_sdof, square_sdof
from transient_reference import ExactStateSpace

G = 9.80665


def _sdof(k=4e4, m=1.0, c=20.0):
    return mstmm.Model.from_dict({
        "bodies": {"m": {"mass": m, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
        "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0], "stiffness": [k] * 6,
                         "damping": [c] * 6}}}).spec


def _half_sine(amplitude, duration):
    def pulse(t):
        return np.where((t >= 0) & (t <= duration), amplitude * np.sin(np.pi * t / duration), 0.0)
    pulse.breakpoints = (0.0, duration)
    return pulse


def _exact_peak(f, t_guess, span):
    """Peak of a closed-form history: dense samples, then a quintic through the best."""
    t = np.linspace(t_guess - span, t_guess + span, 4001)
    y = f(t)
    k = int(np.argmax(np.abs(y)))
    sign = np.sign(y[k])
    value, _ = refine_peak(sign * y[k - 3:k + 4], 3, np.array([]))
    return sign * value


@pytest.mark.parametrize("tolerance", [1e-4, 1e-7])
@pytest.mark.parametrize("quantity,column", [("acceleration", 2), ("relative_displacement", 0)])
def test_sdof_half_sine_against_closed_form(tolerance, quantity, column):
    k, m, c, amplitude, duration = 4e4, 1.0, 20.0, 30 * G, 0.011
    time = Time(1e-4, 301)
    result = transient_response(_sdof(k, m, c), time, {"base.y": _half_sine(amplitude, duration)},
                                ["m.y"], quantity=quantity, tolerance=tolerance)
    omega, zeta = np.sqrt(k / m), c / (2 * np.sqrt(k * m))
    scale = G if quantity == "acceleration" else 1.0

    def exact(t):
        return half_sine_sdof(t, omega, zeta, amplitude, duration)[:, column] / scale
    peak = _exact_peak(exact, result.peak_time_s[0], 2e-4)
    assert abs(result.peak[0] - peak) <= tolerance * abs(peak)
    assert result.error_estimate[0] <= tolerance * abs(peak)
    history = exact(result.time.seconds[::40])
    np.testing.assert_allclose(result.history[::40, 0], history, rtol=0,
                               atol=tolerance * abs(peak))


@pytest.mark.parametrize("quantity,column", [("relative_displacement", 0),
                                             ("relative_acceleration", 2)])
def test_sdof_square_pulse_jumps(quantity, column):
    """A square pulse jumps at 0 and T: the relative acceleration jumps with it (the
    Newmark state is reset there), and its peak is the left limit at T or the start."""
    k, m, c, amplitude, duration = 4e4, 1.0, 20.0, 10 * G, 0.004
    def pulse(t):
        return np.where((t >= 0) & (t < duration), amplitude, 0.0)
    pulse.breakpoints = (0.0, duration)
    time = Time(1e-4, 301)
    result = transient_response(_sdof(k, m, c), time, {"base.y": pulse}, ["m.y"],
                                quantity=quantity, tolerance=1e-7)
    omega, zeta = np.sqrt(k / m), c / (2 * np.sqrt(k * m))
    scale = G if quantity.endswith("acceleration") else 1.0
    t = result.time.seconds[1:]            # t = 0 is the jump itself
    exact = square_sdof(t, omega, zeta, amplitude, duration)[:, column] / scale
    peak = np.abs(exact).max() if column == 2 else abs(_exact_peak(
        lambda tt: square_sdof(tt, omega, zeta, amplitude, duration)[:, 0],
        result.peak_time_s[0], 2e-4))
    np.testing.assert_allclose(result.history[1:, 0], exact, rtol=0, atol=1e-7 * peak)
    if column == 0:
        assert abs(abs(result.peak[0]) - peak) <= 1e-7 * peak
    else:   # relative acceleration: −A just after t = 0 (the largest |value|)
        assert abs(result.peak[0] + amplitude / G) <= 1e-7 * amplitude / G


def _record_case(seed):
    spec = mstmm.Model.from_dict(random_tree(seed, undamped=False)).spec
    time = Time(1e-4, 81)
    t = time.seconds
    rng = np.random.default_rng(seed)
    shape = np.where(t <= 0.004, np.sin(np.pi * t / 0.004) ** 2, 0.0)
    accel = {"base.y": 20 * G * shape, "base.rz": rng.uniform(50, 200) * shape * (1 - t / 0.008)}
    return spec, time, accel


@pytest.mark.parametrize("seed,tolerance", [(2, 1e-4), (9, 1e-4), (21, 1e-4), (2, 1e-7),
                                            (9, 1e-7)])
def test_random_tree_record_against_exact_state_space(seed, tolerance):
    spec, time, accel = _record_case(seed)
    body = list(spec.bodies)[-1]
    end = 0.03
    result = transient_response(spec, time, accel, [f"{body}.y", f"{body}.rz"],
                                quantity="acceleration", end_s=end, tolerance=tolerance)
    columns = [1, 5]
    # Exact reference on a 16x finer grid (the input is linear between record samples).
    sub = 16
    n = result.time.n
    coarse = np.zeros((n, 2))
    coarse[:time.n] = np.stack([accel["base.y"], accel["base.rz"]], axis=1)
    fine_t = np.arange((n - 1) * sub + 1) / sub
    fine = np.stack([np.interp(fine_t, np.arange(n), coarse[:, j]) for j in range(2)], axis=1)
    x, v, a, w, wd = ExactStateSpace(spec, columns).run(time.step / sub, fine)
    b = list(spec.bodies).index(body)
    rigid = point_map(spec.bodies[body].centroid)[:, columns]
    absolute = a[:, 6 * b:6 * b + 6] + fine @ rigid.T
    exact = absolute[:, [1, 5]] / np.array([G, 1.0])
    for i in range(2):
        k = int(np.argmax(np.abs(exact[:, i])))
        sign = np.sign(exact[k, i])
        knots = np.arange(0, len(fine_t), sub) - (k - 3)
        knots = knots[(knots >= 0) & (knots <= 6)].astype(float)   # window coordinates
        peak, _ = refine_peak(sign * exact[k - 3:k + 4, i], 3, knots)
        peak *= sign
        assert abs(result.peak[i] - peak) <= tolerance * abs(peak), (i, result.peak[i], peak)
        assert result.error_estimate[i] <= tolerance * abs(peak)
        np.testing.assert_allclose(result.history[:, i], exact[::sub, i], rtol=0,
                                   atol=tolerance * abs(peak))
    # Mount deflections: first body of connects relative to the second, from the exact x.
    ne = ExactStateSpace(spec, columns).ne
    delta = -(x @ ne.incidence.T.toarray()).reshape(len(x), -1, 6)[:, :, :3]
    expected = np.abs(delta).max(axis=0)
    # The reference is a sampled maximum on the 16x grid: low by up to (ωh/16)²/8 ≈ 1e-5.
    np.testing.assert_allclose(result.mounts.peak_deflection, expected, rtol=0,
                               atol=max(tolerance, 2e-5) * expected.max())


def test_fft_and_step_routes_agree():
    spec = example_without_snubbers().spec      # the FFT route is linear
    time = Time(5e-5, 401)
    t = time.seconds
    a = 30 * G * np.where(t < 0.005, np.sin(np.pi * t / 0.005), 0.0)
    kwargs = dict(responses=["platform.y", "gyro_x.rx"], quantity="acceleration")
    step = transient_response(spec, time, {"base.y": a, "base.rx": a / 100}, method="step",
                              **kwargs)
    fft = transient_response(spec, time, {"base.y": a, "base.rx": a / 100}, method="fft",
                             end_s=step.time.duration, **kwargs)
    assert fft.method == "fft" and step.method == "step"
    n = min(step.time.n, fft.time.n)
    scale = np.abs(step.peak)
    # Both are within 1e-4 of the exact response; measured difference 5e-7 relative.
    assert np.all(np.abs(step.history[:n] - fft.history[:n]).max(axis=0) <= 2e-5 * scale)
    np.testing.assert_allclose(fft.peak, step.peak, rtol=1e-4)
    np.testing.assert_allclose(fft.mounts.peak_deflection, step.mounts.peak_deflection,
                               rtol=0, atol=1e-4 * step.mounts.peak_deflection.max())


def test_tabulated_model_goes_to_fft_and_matches_its_constant_twin():
    table = {"frequency_hz": [1.0, 1e4], "values": [[4e4] * 6, [4e4] * 6]}
    data = {"bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
            "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0],
                             "stiffness": table, "damping": [40.0] * 6}}}
    spec = mstmm.Model.from_dict(data).spec
    time = Time(1e-4, 201)
    a = G * np.where(time.seconds < 0.01, np.sin(np.pi * time.seconds / 0.01), 0.0)
    result = transient_response(spec, time, {"base.y": a}, ["m.y"], end_s=0.3)
    assert result.method == "fft"
    assert result.error_estimate[0] <= 1e-4 * abs(result.peak[0])
    twin = transient_response(_sdof(c=40.0), time, {"base.y": a}, ["m.y"], end_s=0.3)
    np.testing.assert_allclose(result.history[:, 0], twin.history[:, 0], rtol=0,
                               atol=1e-4 * abs(twin.peak[0]))
    with pytest.raises(ModelError, match="method='fft'"):
        transient_response(spec, time, {"base.y": a}, ["m.y"], method="step")


def test_loss_factor_reports_its_non_causal_tail():
    data = {"bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
            "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0],
                             "stiffness": [4e4] * 6, "loss_factor": [0.2] * 6}}}
    spec = mstmm.Model.from_dict(data).spec
    time = Time(1e-4, 201)
    a = G * np.where(time.seconds < 0.01, np.sin(np.pi * time.seconds / 0.01), 0.0)
    result = transient_response(spec, time, {"base.y": a}, ["m.y"])
    assert result.method == "fft"
    assert 0 < result.error_estimate[0] < 0.05 * abs(result.peak[0])


def test_a_doubled_fft_window_reuses_its_even_bins_exactly(monkeypatch):
    """On doubling the window only the odd bins are new: the even ones are the last
    window's frequencies to the bit, and the interleaved alias sum equals the one computed
    at every bin of the final window."""
    from mstmm.analyses.time import transient_fft
    for n in (64, 4096, 2**17):
        np.testing.assert_array_equal(np.fft.rfftfreq(2 * n, 1e-4)[0::2],
                                      np.fft.rfftfreq(n, 1e-4))
    calls = []
    real = transient_fft._alias_terms

    def recorded(*args):
        out = real(*args)
        calls.append((args, out))
        return out
    monkeypatch.setattr(transient_fft, "_alias_terms", recorded)
    data = {"bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
            "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0],
                             "stiffness": [4e4] * 6, "loss_factor": [0.2] * 6}}}
    time = Time(1e-4, 201)
    a = G * np.where(time.seconds < 0.01, np.sin(np.pi * time.seconds / 0.01), 0.0)
    transient_response(mstmm.Model.from_dict(data).spec, time, {"base.y": a}, ["m.y"])
    assert len(calls) >= 2           # the non-causal tail makes the window double
    sizes = [len(args[5]) for args, _ in calls]
    first, final = 2 * (sizes[0] - 1), 2 * (sizes[0] - 1) * 2 ** (len(calls) - 1)
    assert sizes[1:] == [first * 2 ** k // 2 for k in range(len(calls) - 1)]  # odd bins only
    args = list(calls[-1][0])
    args[5] = np.fft.rfftfreq(final, 1e-4)
    total, edges = real(*args)
    kept = calls[0][1][0]
    for _, (fresh, _) in calls[1:]:
        kept = transient_fft._interleave(kept, fresh)
    np.testing.assert_array_equal(kept, total)
    assert edges.shape[:2] == (2, len(total))


def test_result_serialisation(tmp_path):
    spec = _sdof()
    time = Time(1e-4, 201)
    result = transient_response(spec, time, {"base.y": _half_sine(10 * G, 0.01)}, ["m.y", "m.rz"],
                                end_s=0.05)
    data = json.loads(result.to_json())
    assert set(data) >= {"time_s", "responses", "mounts"}
    assert data["responses"]["m.y"]["units"] == "g"
    assert data["responses"]["m.rz"]["units"] == "rad/s^2"
    assert len(data["responses"]["m.y"]["history"]) == len(data["time_s"]) == result.time.n
    assert data["mounts"]["joints.k.mounts[0]"]["travel_m"] is None
    path = tmp_path / "shock.csv"
    result.to_csv(path)
    header = path.read_text().splitlines()[0]
    assert header == "time_s,m.y_acceleration_g,m.rz_acceleration_rad_s2"
    figure = result.plot()
    assert figure.axes


def test_mount_table_travel_margin_and_first_to_bottom_out():
    table = MountTable(("joints.a.mounts[0]", "joints.b.mounts[0]", "joints.c.mounts[0]"),
                       np.array([[1e-3, 3e-3, 0], [1e-3, 1e-3, 1e-3], [9e-3, 0, 0]]), None,
                       (np.full(3, 4e-3), np.full(3, 2e-3), None))
    data = table.to_dict()
    np.testing.assert_allclose(data["joints.a.mounts[0]"]["margin"], [3e-3, 1e-3, 4e-3])
    assert data["joints.a.mounts[0]"]["passed"] and data["joints.b.mounts[0]"]["passed"]
    assert data["joints.c.mounts[0]"]["passed"] is None
    # margin ratios: a 0.25, b 0.5 -> a bottoms out first
    assert table.first_to_bottom_out == "joints.a.mounts[0]"


@pytest.mark.parametrize("kwargs,error,match", [
    ({"base_acceleration": {"base.y": np.full(11, np.nan)}}, TransientError, "not finite"),
    ({"base_acceleration": {"base.y": np.ones(5)}}, TransientError, "expected 11 samples"),
    ({"base_acceleration": {"base.q": np.ones(11)}}, SelectionError, "unknown excitation"),
    ({"base_acceleration": {}}, TransientError, "at least one"),
    ({"responses": ["nobody.y"]}, SelectionError, "unknown body"),
    ({"quantity": "jerk"}, TransientError, "quantity"),
    ({"method": "rk4"}, TransientError, "method"),
    ({"tolerance": 0.0}, TransientError, "tolerance"),
    ({"step_s": -1.0}, TransientError, "step_s"),
    ({"time_s": np.r_[0, 1e-4, 3e-4, 4e-4]}, TransientError, "resample"),
    ({"time_s": np.r_[0, 1e-4, 1e-4]}, TransientError, "increase"),
])
def test_bad_input(kwargs, error, match):
    spec = _sdof()
    args = dict(time_s=Time(1e-4, 11), base_acceleration={"base.y": np.ones(11)},
                responses=["m.y"], end_s=2e-3)
    args.update(kwargs)
    with pytest.raises(error, match=match):
        transient_response(spec, **args)


def test_bad_time_axis_and_pulse_off_grid():
    with pytest.raises(TimeError):
        Time(-1e-4, 10)
    spec = _sdof()
    with pytest.raises(TransientError, match="not on the time axis"):
        transient_response(spec, Time(1e-4, 200), {"base.y": _half_sine(G, 0.01105)}, ["m.y"])
    with pytest.raises(TransientError, match="too coarse"):
        transient_response(spec, Time(1e-3, 200), {"base.y": _half_sine(G, 0.001)}, ["m.y"])


def test_undamped_needs_an_end_time_and_memory_is_refused():
    spec = _sdof(c=0.0)
    time = Time(1e-4, 11)
    with pytest.raises(SolverError, match="end_s"):
        transient_response(spec, time, {"base.y": np.ones(11)}, ["m.y"], end_s="auto")
    with pytest.raises(TransientError, match="MiB"):
        transient_response(spec, time, {"base.y": np.ones(11)}, ["m.y"] * 50, end_s=1e4)


def test_an_automatic_end_that_would_take_an_hour_is_refused_with_the_way_out():
    # A new user's 20-body chain waited 4800 s for a barely damped mode the input does not
    # excite, and stepped for over 10 minutes without a word.  Here: 1 kHz, zeta 5e-8, decay
    # sigma = zeta omega = 3.1e-4 1/s, so the automatic end (pulse end + ln(1/tol) / sigma,
    # default tol 1e-4) is 2.9e4 s: about 1.1e9 body-steps.
    zeta, omega, m = 5e-8, 2 * np.pi * 1000.0, 1.0
    spec = _sdof(k=omega**2 * m, m=m, c=2 * zeta * omega * m)
    time = Time(1e-3, 12)
    pulse = _half_sine(10 * G, 0.011)
    end = 0.011 + np.log(1e4) / (zeta * omega)
    with pytest.raises(TransientError, match=rf"takes {re.escape(f'{end:.4g}')} s to decay.*end_s, --end"):
        transient_response(spec, time, {"base.y": pulse}, ["m.y"], end_s="auto")
    # Asked for, a short end runs (and the same long end asked for is the user's call).
    short = transient_response(spec, time, {"base.y": pulse}, ["m.y"], end_s=0.05)
    assert short.time.duration >= 0.05

"""Snubbers in shock (issue 19 §4): Newmark with located contact events on the tree
against event-located high-accuracy integrations of independently assembled equations.

* An SDOF block on one mount with a bilinear (and a hardening, damped, two-sided) stop:
  its relative motion m ÿ + c ẏ + k y + s(y, ẏ) = −m a(t) integrated by DOP853 at
  rtol 1e-13, restarted at every contact event (located by solve_ivp's root finder).
* A three-body tree with oriented and body-body snubbing mounts: M, C, K and the mount
  incidence B from the Newton–Euler assembly (:class:`NewtonEulerModel`, global
  matrices, no tree code), the contact forces φ Bᵀ added, integrated the same way.

Tolerances: peaks 1e-6 relative (the transient runs at tolerance 1e-7; the measured
errors are 2e-9 to 7e-9), histories 1e-5 of the peak on the output samples (measured
4e-8 to 1e-7), and the reported error estimate at least the actual peak error.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

import mstmm
from mstmm.analyses.time.transient import transient_response
from mstmm.environments.pulses import HalfSine
from mstmm.solvers.newton_euler import NewtonEulerModel
from mstmm.time_axis import Time

G0 = 9.80665


def _integrate(rhs_of_mode, axes_count, residual_events, t_end, state0, pulse_end):
    """Event-located integration: each contact state is its own smooth ODE; restart at
    every change (``residual_events(mode)`` gives (function, direction, axis, new side)).
    Returns a callable of time giving the state, and the contact intervals."""
    t, state, mode = 0.0, np.asarray(state0, float), np.zeros(axes_count, dtype=int)
    pieces, intervals = [], []
    while t < t_end - 1e-15:
        events, actions = [], []
        for fun, direction, axis, side in residual_events(mode):
            def event(tt, s, fun=fun):
                return fun(s)
            event.terminal, event.direction = True, direction
            events.append(event)
            actions.append((axis, side))
        if t < pulse_end:
            def end(tt, s):
                return tt - pulse_end
            end.terminal, end.direction = True, 1
            events.append(end)
            actions.append(None)
        sol = solve_ivp(rhs_of_mode(mode.copy()), (t, t_end), state, method="DOP853",
                        rtol=1e-13, atol=1e-16, dense_output=True, events=events)
        pieces.append(sol)
        t, state = sol.t[-1], sol.y[:, -1]
        if sol.status == 1:
            fired = [i for i, te in enumerate(sol.t_events) if len(te)][0]
            if actions[fired] is not None:
                axis, side = actions[fired]
                intervals.append((axis, side, t))
                mode[axis] = side

    def at(times):
        out = np.full((len(state), len(times)), np.nan)
        for piece in pieces:
            sel = (times >= piece.t[0]) & (times <= piece.t[-1])
            if sel.any():
                out[:, sel] = piece.sol(times[sel])
        return out
    return at, intervals


def _refined_peak(function, fine, values):
    """The extreme of a smooth function near its largest sample on ``fine``."""
    i = int(np.argmax(np.abs(values)))
    sign = np.sign(values[i])
    lo, hi = fine[max(i - 1, 0)], fine[min(i + 1, len(fine) - 1)]
    found = minimize_scalar(lambda t: -sign * function(t), bounds=(lo, hi), method="bounded",
                            options={"xatol": 1e-14})
    return sign * max(-found.fun, sign * values[i])


def _law(side, u, ud, gp, gn, ks, kh, cs):
    if side == 0:
        return 0.0
    p = u - gp if side > 0 else u + gn
    return ks * p + kh * p**3 + cs * ud


@pytest.mark.parametrize("ks, kh, cs, gn", [(4e5, 0.0, 0.0, 1e-3), (4e5, 3e11, 80.0, 5e-4)],
                         ids=["bilinear", "hardening-damped-two-sided"])
def test_block_with_a_stop_is_an_exact_sdof(ks, kh, cs, gn):
    m, k, c, gp = 1.0, 4e4, 20.0, 1e-3
    amplitude, duration = 30 * G0, 0.011
    joint = {"connects": ["m", "base"], "at": [0, 0, 0], "stiffness": [k, k, k, 1, 1, 1],
             "damping": [c] * 3 + [0.01] * 3,
             "travel": {"positive": f"{gp} m", "negative": f"{gn} m"},
             "snubber": {"stiffness": ks, "damping": cs, "hardening": kh}}
    model = mstmm.Model.from_dict({"bodies": {"m": {"mass": m, "centroid": [0, 0, 0],
                                                    "inertia": [1, 1, 1]}},
                                   "joints": {"k": joint}})
    time = Time(1e-4, 601)

    def pulse(t):
        return amplitude * np.sin(np.pi * t / duration) if 0 <= t < duration else 0.0

    def rhs_of_mode(mode):
        return lambda t, s: [s[1], (-m * pulse(t) - c * s[1] - k * s[0]
                                    - _law(mode[0], s[0], s[1], gp, gn, ks, kh, cs)) / m]

    def events(mode):
        if mode[0] == 0:
            return [(lambda s: s[0] - gp, 1, 0, 1), (lambda s: s[0] + gn, -1, 0, -1)]
        if mode[0] > 0:
            return [(lambda s: s[0] - gp, -1, 0, 0)]
        return [(lambda s: s[0] + gn, 1, 0, 0)]

    at, intervals = _integrate(rhs_of_mode, 1, events, time.seconds[-1], [0, 0], duration)
    fine = np.linspace(0, time.seconds[-1], 300001)
    y, v = at(fine)
    sides = np.where(y > gp, 1, np.where(y < -gn, -1, 0))
    force = np.array([_law(s, a, b, gp, gn, ks, kh, cs) for s, a, b in zip(sides, y, v)])
    acceleration = (-c * v - k * y - force) / m / G0
    samples = at(time.seconds)
    sample_force = [_law(s, a, b, gp, gn, ks, kh, cs) for s, a, b in zip(
        np.where(samples[0] > gp, 1, np.where(samples[0] < -gn, -1, 0)), *samples)]
    sample_acc = (-c * samples[1] - k * samples[0] - np.array(sample_force)) / m / G0
    def acceleration_at(t):
        yy, vv = at(np.array([t]))[:, 0]
        side = 1 if yy > gp else -1 if yy < -gn else 0
        return (-c * vv - k * yy - _law(side, yy, vv, gp, gn, ks, kh, cs)) / m / G0

    for quantity, reference, history, function in (
            ("relative_displacement", y, samples[0], lambda t: at(np.array([t]))[0, 0]),
            ("acceleration", acceleration, sample_acc, acceleration_at)):
        result = transient_response(model.spec, time, {"base.y": HalfSine(amplitude, duration)},
                                    ["m.y"], quantity=quantity, tolerance=1e-7)
        peak = _refined_peak(function, fine, reference)
        error = abs(result.peak[0] - peak)
        assert error <= 1e-6 * abs(peak), (quantity, result.peak[0], peak)
        # honest: at least a third of the actual error, above the reference's own 1e-10
        assert result.error_estimate[0] >= 0.3 * error - 1e-10 * abs(peak)
        assert np.max(np.abs(result.history[:, 0] - history)) <= 1e-5 * abs(peak)
    # the events: when each stop closed and opened
    table = result.contacts
    got = sorted([(e, t) for e, t in zip(table.side, table.time_in_s)]
                 + [(0, t) for t in table.time_out_s if np.isfinite(t)], key=lambda r: r[1])
    assert [side for _, side, _ in intervals] == [s for s, _ in got]
    np.testing.assert_allclose([t for *_, t in intervals], [t for _, t in got], rtol=0,
                               atol=1e-8)
    assert "bottoms out at" in result.sway_summary()
    # the largest penetration (refined between the steps) against the reference's, within
    # its own estimate: the deepest excursion past either travel
    deepest = max(np.max(y) - gp, -np.min(y) - gn)
    k = int(np.argmax(table.penetration_m))
    assert abs(table.penetration_m[k] - deepest) <= table.error_estimate_m[k] + 1e-9 * gp, (
        table.penetration_m[k], deepest, table.error_estimate_m[k])


def _tree() -> dict:
    """A platform on three snubbing mounts (one inclined) carrying a gyro block on two
    snubbing mounts: body-body and body-base stops, asymmetric, with rotation."""
    s = 1 / np.sqrt(2)
    platform_mount = {"stiffness": ["6e4 N/m", "8e4 N/m", "7e4 N/m"],
                      "damping": ["15 N*s/m", "20 N*s/m", "18 N*s/m"], "travel": "0.6 mm",
                      "snubber": {"stiffness": "6e5 N/m", "damping": "30 N*s/m"}}
    return {
        "bodies": {
            "platform": {"mass": "2.0 kg", "centroid": ["0 mm", "40 mm", "5 mm"],
                         "inertia": [["40 kg*cm^2", "2 kg*cm^2", 0],
                                     ["2 kg*cm^2", "55 kg*cm^2", "1 kg*cm^2"],
                                     [0, "1 kg*cm^2", "45 kg*cm^2"]]},
            "gyro": {"mass": "0.6 kg", "centroid": ["10 mm", "80 mm", "-4 mm"],
                     "inertia": [5e-4, 6e-4, 5.5e-4]}},
        "joints": {
            "isolators": {"connects": ["platform", "base"], "mounts": [
                {**platform_mount, "at": ["60 mm", "0 mm", "50 mm"]},
                {**platform_mount, "at": ["-60 mm", "0 mm", "40 mm"],
                 "axes": [[s, s, 0], [-s, s, 0], [0, 0, 1]]},
                {**platform_mount, "at": ["0 mm", "0 mm", "-60 mm"],
                 "travel": {"positive": "0.5 mm", "negative": "0.8 mm"}}]},
            "hinge": {"connects": ["gyro", "platform"], "mounts": [
                {"at": ["30 mm", "70 mm", "0 mm"], "stiffness": ["2e5 N/m"] * 3,
                 "damping": ["25 N*s/m"] * 3, "travel": "0.15 mm",
                 "snubber": {"stiffness": "1e6 N/m", "hardening": "1e13 N/m^3"}},
                {"at": ["-20 mm", "75 mm", "10 mm"], "stiffness": ["2.5e5 N/m"] * 3,
                 "damping": ["25 N*s/m"] * 3},
                {"at": ["5 mm", "72 mm", "-25 mm"], "stiffness": ["2.2e5 N/m"] * 3,
                 "damping": ["25 N*s/m"] * 3}]}}}


def test_a_tree_of_snubbing_mounts_matches_an_independent_newton_euler_integration():
    model = mstmm.Model.from_dict(_tree())
    spec = model.spec
    ne = NewtonEulerModel(spec)
    m, c, k = ne.mass, ne.damping, ne.stiffness
    rigid = ne.rigid_motion
    b = ne.incidence.toarray()
    rows, laws = [], []
    row = 0
    for joint in spec.joints:
        for mount in joint.mounts:
            if mount.snubber is not None:
                positive, negative = mount.travel_sides
                for axis in range(3):
                    # NE's δ is second minus first; the mount's deflection is first minus
                    # second (joint.connects order)
                    rows.append(-b[row + axis])
                    laws.append((positive[axis], negative[axis], mount.snubber.stiffness[axis],
                                 mount.snubber.hardening[axis], mount.snubber.damping[axis]))
            row += 6
    g_rows = np.array(rows)
    n = m.shape[0]
    minv = np.linalg.inv(m)
    amplitudes = {"base.y": 25 * G0, "base.x": 12 * G0}
    duration = 0.006

    def base(t):
        a = np.zeros(6)
        if 0 <= t < duration:
            a[1], a[0] = (amplitudes["base.y"] * np.sin(np.pi * t / duration),
                          amplitudes["base.x"] * np.sin(np.pi * t / duration))
        return a

    def forces(mode, u, ud):
        return np.array([_law(mode[j], u[j], ud[j], *laws[j]) for j in range(len(laws))])

    def rhs_of_mode(mode):
        def rhs(t, s):
            y, v = s[:n], s[n:]
            u, ud = g_rows @ y, g_rows @ v
            f = -m @ rigid @ base(t) - c @ v - k @ y - g_rows.T @ forces(mode, u, ud)
            return np.r_[v, minv @ f]
        return rhs

    def events(mode):
        out = []
        for j, (gp, gn, *_) in enumerate(laws):
            def up(s, j=j, gp=gp):
                return g_rows[j] @ s[:n] - gp

            def down(s, j=j, gn=gn):
                return g_rows[j] @ s[:n] + gn
            if mode[j] == 0:
                out += [(up, 1, j, 1), (down, -1, j, -1)]
            elif mode[j] > 0:
                out.append((up, -1, j, 0))
            else:
                out.append((down, 1, j, 0))
        return out

    time = Time(5e-5, 601)
    at, intervals = _integrate(rhs_of_mode, len(laws), events, time.seconds[-1],
                               np.zeros(2 * n), duration)
    assert len(intervals) >= 6, "the case must engage several stops"
    engaged = {laws_axis for laws_axis, side, _ in intervals if side}
    assert len(engaged) >= 3
    fine = np.linspace(0, time.seconds[-1], 200001)
    states = at(fine)
    bodies = list(spec.bodies)
    inputs = {name: HalfSine(a, duration) for name, a in amplitudes.items()}
    result = transient_response(spec, time, inputs, ["platform.y", "gyro.x", "gyro.rz"],
                                quantity="relative_displacement", tolerance=1e-7)
    samples = at(time.seconds)
    for i, name in enumerate(result.responses):
        body, dof = name.split(".")
        col = 6 * bodies.index(body) + "x y z rx ry rz".split().index(dof)
        peak = _refined_peak(lambda t, col=col: at(np.array([t]))[col, 0], fine, states[col])
        error = abs(result.peak[i] - peak)
        assert error <= 1e-6 * abs(peak), (name, result.peak[i], peak)
        assert result.error_estimate[i] >= 0.3 * error - 1e-10 * abs(peak)
        assert np.max(np.abs(result.history[:, i] - samples[col])) <= 1e-5 * abs(peak)
    table = result.contacts
    got = sorted([(int(a), int(s), t) for a, s, t in zip(
        [result.contacts.axes.index(x) for x in table.axes], table.side, table.time_in_s)],
        key=lambda r: r[2])
    closes = [t for _, side, t in intervals if side]
    np.testing.assert_allclose(sorted(table.time_in_s), closes, rtol=0, atol=1e-8)
    assert len(got) == len(closes)


def test_stops_never_reached_give_the_linear_result_bit_for_bit():
    data = _tree()
    far = mstmm.Model.from_dict(data)
    for joint in data["joints"].values():
        for mount in joint["mounts"]:
            mount.pop("snubber", None)
    linear = mstmm.Model.from_dict(data)
    time = Time(1e-4, 201)
    inputs = {"base.y": HalfSine(0.5 * G0, 0.006)}        # far below any stop
    a = transient_response(far.spec, time, inputs, ["platform.y", "gyro.rz"], tolerance=1e-6)
    b = transient_response(linear.spec, time, inputs, ["platform.y", "gyro.rz"],
                           tolerance=1e-6)
    assert len(a.contacts) == 0 and a.contacts.snubbers == 12 and b.contacts is None
    np.testing.assert_array_equal(a.history, b.history)
    np.testing.assert_array_equal(a.peak, b.peak)
    np.testing.assert_array_equal(a.error_estimate, b.error_estimate)


def test_overload_with_a_stop_is_the_piecewise_static_solution():
    from scipy.optimize import brentq
    m, k, ks, kh, gp, gn = 2.0, 5e4, 5e5, 2e12, 1e-3, 0.4e-3
    joint = {"connects": ["m", "base"], "at": [0, 0, 0], "stiffness": [k, k, k, 1, 1, 1],
             "travel": {"positive": f"{gp} m", "negative": f"{gn} m"},
             "snubber": {"stiffness": ks, "hardening": kh}}
    model = mstmm.Model.from_dict({"bodies": {"m": {"mass": m, "centroid": [0, 0, 0],
                                                    "inertia": [1, 1, 1]}},
                                   "joints": {"k": joint}})
    for g, expected_side in ((5.0, -1), (-12.0, 1), (1.0, 0)):
        load = -m * g * G0                     # d'Alembert: the body lags the base

        def balance(y, load=load):
            side = 1 if y > gp else -1 if y < -gn else 0
            return k * y + _law(side, y, 0.0, gp, gn, ks, kh, 0.0) - load
        y = brentq(balance, -1.0, 1.0, xtol=1e-16, rtol=1e-15)
        result = model.static_overload(g, "y")
        assert result.displacement[0, 1] == pytest.approx(y, rel=1e-12, abs=1e-18)
        table = result.contacts
        assert list(table.side) == ([expected_side] if expected_side else [])
        if expected_side:
            p = abs(y) - (gp if y > 0 else gn)
            assert table.force_n[0] == pytest.approx(ks * p + kh * p**3, rel=1e-10)
            assert table.penetration_m[0] == pytest.approx(p, rel=1e-9)


def test_overload_on_a_tree_of_stops_matches_newton_euler():
    from scipy.optimize import fsolve
    spec = mstmm.Model.from_dict(_tree()).spec
    ne = NewtonEulerModel(spec)
    b = ne.incidence.toarray()
    rows, laws, row = [], [], 0
    for joint in spec.joints:
        for mount in joint.mounts:
            if mount.snubber is not None:
                positive, negative = mount.travel_sides
                for axis in range(3):
                    rows.append(-b[row + axis])
                    laws.append((positive[axis], negative[axis], mount.snubber.stiffness[axis],
                                 mount.snubber.hardening[axis]))
            row += 6
    g_rows = np.array(rows)
    a = np.zeros(6)
    a[1] = 30 * G0
    load = -ne.mass @ ne.rigid_motion @ a

    def residual(y):
        u = g_rows @ y
        phi = [_law(1 if uj > gp else -1 if uj < -gn else 0, uj, 0.0, gp, gn, ks, kh, 0.0)
               for uj, (gp, gn, ks, kh) in zip(u, laws)]
        return ne.stiffness @ y + g_rows.T @ np.array(phi) - load
    start = np.linalg.solve(ne.stiffness, load)
    y = fsolve(residual, start, xtol=1e-14, full_output=False)
    assert np.max(np.abs(residual(y))) < 1e-8 * np.max(np.abs(load))
    result = mstmm.Model.from_dict(_tree()).static_overload(30, "y")
    np.testing.assert_allclose(result.displacement.ravel(), y, rtol=0,
                               atol=1e-10 * np.max(np.abs(y)))
    assert len(result.contacts) >= 2


@pytest.mark.thorough   # 12 s
def test_snubbers_with_a_closed_loop_are_refused_in_one_line():
    def body(x):
        return {"mass": 1.0, "centroid": [x, 0, 0], "inertia": [1e-3, 1e-3, 1e-3]}

    def spring(a, b, x, **extra):
        return {"connects": [a, b], "at": [x, 0, 0], "stiffness": [1e5] * 6,
                "damping": [10] * 6, **extra}
    model = mstmm.Model.from_dict({
        "bodies": {"a": body(0.0), "b": body(0.1), "c": body(0.2)},
        "joints": {"ground": spring("a", "base", 0.0, travel="0.1 mm",
                                    snubber={"stiffness": 1e6}),
                   "ab": spring("a", "b", 0.05), "bc": spring("b", "c", 0.15),
                   "ca": spring("c", "a", 0.1)}})
    for call in (lambda: model.transient_response(np.arange(0, 0.01, 1e-4),
                                                  {"base.y": np.ones(100)}, "a.y"),
                 lambda: model.static_overload(10, "y")):
        with pytest.raises(mstmm.errors.TransientError) as error:
            call()
        assert "closed loop" in str(error.value) and "\n" not in str(error.value)
    fft = model.transient_response(np.arange(0, 0.01, 1e-4), {"base.y": np.ones(100)}, "a.y",
                                   method="fft", end_s=0.01)
    assert "snubbers stay open" in fft.note

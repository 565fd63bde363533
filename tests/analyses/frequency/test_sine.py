"""Sine response against a time-domain simulation of the Newton–Euler equations."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

import mstmm

def damped_pair():
    """Two bodies on well-damped mounts, so that a short simulation reaches the steady
    state (the fit below would see any leftover transient)."""
    mounts = [{"at": [x, 0.0, z], "stiffness": [4e4, 1.2e5, 4.5e4], "damping": [60, 150, 60]}
              for x, z in ((0.06, 0.05), (-0.05, 0.06), (-0.06, -0.04), (0.05, -0.06))]
    return mstmm.Model.from_dict({
        "bodies": {
            "b1": {"mass": 2.0, "centroid": [0.01, 0.04, -0.01],
                   "inertia": [[8e-3, 3e-4, 0], [3e-4, 1.1e-2, 2e-4], [0, 2e-4, 9e-3]]},
            "b2": {"mass": 0.8, "centroid": [0.03, 0.1, 0.02], "inertia": [2e-3, 2.5e-3, 3e-3]}},
        "joints": {
            "lower": {"connects": ["b1", "base"], "mounts": mounts},
            "upper": {"connects": ["b2", "b1"], "at": [0.02, 0.08, 0.0],
                      "stiffness": [2e5, 3e5, 2.5e5, 300, 400, 350],
                      "damping": [150, 200, 180, 0.3, 0.4, 0.35]}}})


@pytest.mark.parametrize("kind, amplitude", [pytest.param("displacement", "0.3 mm",
                                                          marks=pytest.mark.thorough),  # 21 s
                                             ("acceleration", "2 g")])
def test_steady_state_amplitude_and_phase(kind, amplitude):
    model = damped_pair()
    assert model.natural_frequencies(1000).max() < 300
    f = 37.0
    sine = mstmm.SineInput.parse(str(f), amplitude)
    assert sine.kind == kind
    result = mstmm.sine_response(model, sine, ["b1.y", "b2.rx"], quantity="acceleration")
    # March M x'' + C x' + K x = (K_b + C_b d/dt) w with w = W sin(Ωt) until steady.
    ne = model.newton_euler
    omega = 2 * np.pi * f
    w_amp = sine.displacement[0]
    minv = np.linalg.inv(ne.mass)
    n = ne.mass.shape[0]

    def rhs(t, y):
        x, v = y[:n], y[n:]
        w = np.zeros(6)
        wd = np.zeros(6)
        w[1], wd[1] = w_amp * np.sin(omega * t), w_amp * omega * np.cos(omega * t)
        force = ne.base_stiffness @ w + ne.base_damping @ wd - ne.stiffness @ x - ne.damping @ v
        return np.r_[v, minv @ force]

    periods = 120  # the slowest transient has decayed by more than 1e-8 by then
    t_end = periods / f
    t = np.linspace(t_end - 5 / f, t_end, 400)
    sol = solve_ivp(rhs, (0, t_end), np.zeros(2 * n), method="DOP853", rtol=1e-10,
                    atol=1e-14, t_eval=t)
    index = list(model.spec.bodies)
    for k, (body, dof) in enumerate((("b1", 1), ("b2", 3))):
        i = 6 * index.index(body) + dof
        accel = np.array([rhs(tt, yy)[n + i] for tt, yy in zip(sol.t, sol.y.T)])
        # Fit a sin(Ωt) + b cos(Ωt): amplitude and phase relative to the input.
        basis = np.column_stack([np.sin(omega * sol.t), np.cos(omega * sol.t)])
        (a, b), *_ = np.linalg.lstsq(basis, accel, rcond=None)
        amplitude_sim = np.hypot(a, b)
        phase_sim = np.degrees(np.arctan2(b, a))
        if kind == "acceleration":  # phase is measured from the input acceleration
            phase_sim = (phase_sim + 180 + 180) % 360 - 180
        # Translational accelerations are reported in g (as the inputs are), rotations in SI.
        reported = result.amplitude[0, k] * (9.80665 if result.units[k] == "g" else 1.0)
        assert result.units[k] == ("g" if dof < 3 else "rad/s^2")
        assert amplitude_sim == pytest.approx(reported, rel=1e-5)
        assert ((phase_sim - result.phase_deg[0, k] + 180) % 360 - 180) == pytest.approx(0,
                                                                                        abs=1e-3)


def test_acceleration_amplitude_is_displacement_times_omega_squared():
    model = mstmm.load(mstmm.example_path())
    by_disp = mstmm.sine_response(model, mstmm.SineInput.parse("10:500:20", "0.2 mm"),
                                  "platform.y", "displacement")
    by_acc = mstmm.sine_response(model, mstmm.SineInput.parse("10:500:20", "0.2 mm"),
                                 "platform.y", "acceleration")
    omega = by_disp.frequency.omega
    assert by_acc.units == ("g",) and by_disp.units == ("m",)
    assert_allclose(by_acc.amplitude[:, 0] * 9.80665, by_disp.amplitude[:, 0] * omega**2,
                    rtol=1e-13)

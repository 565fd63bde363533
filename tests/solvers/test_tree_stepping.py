"""Newmark on the tree against the exact (matrix-exponential) Newton–Euler state space."""

import numpy as np
import pytest

import mstmm
from mstmm.analyses.time.transient import mount_signals
from mstmm.errors import ModelError
from mstmm.solvers import NewtonEulerModel
from mstmm.solvers.transient import SignalSet, TreeStepper
from random_models import random_tree
from transient_reference import ExactStateSpace


def _all_dofs(stepper, spec):
    """Every body's 6 relative displacements, velocities and accelerations, file order."""
    names, body, sel = [], [], []
    for q in range(3):
        for bname in spec.bodies:
            for i in range(6):
                names.append(f"{bname}.{i}.{q}")
                body.append([stepper.position(bname), -1])
                s = np.zeros((2, 6))
                s[0, i] = 1.0
                sel.append(s)
    n = len(names)
    return SignalSet(tuple(names), np.array(body), np.array(sel), np.repeat(np.arange(3), n // 3),
                     np.zeros((n, 6)))


def _pulse(nsteps, h, columns, seed):
    rng = np.random.default_rng(seed)
    t = np.arange(nsteps + 1) * h
    shape = np.where(t < 0.004, np.sin(np.pi * t / 0.004), 0.0)
    return shape[:, None] * rng.uniform(50, 300, len(columns))[None, :]


def _run(spec, h, nsteps, columns, accel, every=1):
    stepper = TreeStepper(spec)
    signals = _all_dofs(stepper, spec)
    fine = np.arange(nsteps * every + 1) / every   # input linear between the coarse samples
    samples = np.stack([np.interp(fine, np.arange(nsteps + 1), accel[:, j])
                        for j in range(len(columns))], axis=1)

    def forcing(a, b):
        return samples[a:b], np.zeros((b - a, len(columns)))
    run = stepper.run(h / every, nsteps * every, columns, forcing, signals,
                      np.arange(len(signals)), every)
    n = 6 * len(spec.bodies)
    return [run.history[:, k * n:(k + 1) * n] for k in range(3)]


@pytest.mark.parametrize("seed", [1, 4, 7, 12])
def test_second_order_convergence_to_exact_state_space(seed):
    spec = mstmm.Model.from_dict(random_tree(seed)).spec
    columns = [0, 1, 5]
    h, nsteps = 2e-4, 100
    accel = _pulse(nsteps, h, columns, seed)
    exact = ExactStateSpace(spec, columns).run(h, accel)[:3]
    errors = []
    for every in (4, 8, 16):
        got = _run(spec, h, nsteps, columns, accel, every)
        errors.append([np.abs(g - e).max() / np.abs(e).max() for g, e in zip(got, exact)])
    errors = np.array(errors)
    order = np.log2(errors[:-1] / errors[1:])
    # Average acceleration is exactly second order (no odd terms): observed 1.99..2.01.
    np.testing.assert_allclose(order, 2.0, atol=0.05)


def test_richardson_of_three_levels_is_sixth_order():
    spec = mstmm.Model.from_dict(random_tree(5)).spec
    columns = [1]
    h, nsteps = 2e-4, 100
    accel = _pulse(nsteps, h, columns, 5)
    exact = ExactStateSpace(spec, columns).run(h, accel)[0]

    def romberg(every):
        x = [_run(spec, h, nsteps, columns, accel, every * 2**k)[0] for k in range(3)]
        r1 = [(4 * x[k + 1] - x[k]) / 3 for k in range(2)]
        return (16 * r1[1] - r1[0]) / 15

    e1, e2 = (np.abs(romberg(e) - exact).max() / np.abs(exact).max() for e in (2, 4))
    assert e2 < 1e-8
    assert np.log2(e1 / e2) > 5.0


def test_mount_deflection_is_first_relative_to_second():
    spec = mstmm.Model.from_dict(random_tree(3)).spec
    stepper = TreeStepper(spec)
    signals, mounts = mount_signals(spec, stepper)
    ne = NewtonEulerModel(spec)
    x = np.random.default_rng(0).normal(size=(len(spec.bodies), 6))
    xp = x[stepper.data.index]
    got = np.array([sum(signals.selector[s, t] @ xp[signals.body[s, t]] for t in range(2)
                        if signals.body[s, t] >= 0) for s in range(len(signals))])
    expected = -(ne.incidence @ x.ravel()).reshape(-1, 6)[:, :3].ravel()
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12)


def test_loss_factor_is_refused():
    spec = mstmm.Model.from_dict({
        "bodies": {"m": {"mass": 1.0, "centroid": [0, 0, 0], "inertia": [1, 1, 1]}},
        "joints": {"k": {"connects": ["base", "m"], "at": [0, 0, 0], "stiffness": [1e4] * 6,
                         "loss_factor": [0.1] * 6}}}).spec
    with pytest.raises(ModelError, match="method='fft'"):
        TreeStepper(spec)

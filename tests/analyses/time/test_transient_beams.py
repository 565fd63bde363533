"""Flexible beams in the time domain: static overload against closed forms, the FFT route's
load against an independent finite-element model, and the refusals.

The FE reference (`beam_fe`, consistent mass, cubic Hermite bending) is assembled here with
the tip body and a spring-damper joint; its time response is the exact discrete solution of
its state space for the same piecewise-linear input as the FFT route (ramp-invariant
`expm`), so what separates the two is the FE mesh (measured: FE converges as h³ on this
model, 2.5e-5, 3.1e-6, 4.4e-7 relative at 8, 16, 32 elements, towards mstmm's value).
"""

import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sl
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.beam_loads import beam_inertial_loads
from mstmm.elements import point_map
from mstmm.errors import ModelError, TransientError
from mstmm.solvers import RiccatiSolver
from mstmm.time_axis import Time

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from beam_fe import rigid_map, welded_beam  # noqa: E402

L, D, E, NU, RHO = 0.1, 0.006, 70e9, 0.33, 2700.0
AREA, INERTIA = np.pi * D**2 / 4, np.pi * D**4 / 64
TIP_C, TIP_M, TIP_I = np.array([L, 0.0, 0.0]), 0.05, np.diag([2e-6, 3e-6, 4e-6])
KJ = np.array([1e3, 1e3, 1e3, 1.0, 1.0, 1.0])
CJ = np.array([3.0, 3.0, 3.0, 2e-3, 2e-3, 2e-3])
G = 9.80665


def _beam(connects, theory="euler-bernoulli"):
    return {"connects": connects, "from": [0, 0, 0], "to": [L, 0, 0], "E": E, "nu": NU,
            "density": RHO, "section": {"shape": "circle", "diameter": D}, "theory": theory}


def _cantilever(tip_mass: bool, joint: bool = False, theory="euler-bernoulli") -> mstmm.Model:
    data: dict = {"bodies": {}, "beams": {"arm": _beam(["base", "tip" if tip_mass else
                                                        "free"], theory)}}
    if tip_mass:
        data["bodies"]["tip"] = {"mass": TIP_M, "centroid": TIP_C.tolist(),
                                 "inertia": TIP_I.tolist()}
    if joint:
        data["joints"] = {"damper": {"connects": ["tip", "base"], "at": [L, 0, 0],
                                     "stiffness": KJ.tolist(), "damping": CJ.tolist()}}
    return mstmm.Model.from_dict(data)


@pytest.mark.parametrize("theory", ["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("tip_mass", [False, True])
def test_overload_of_a_cantilever_under_its_own_weight_is_exact(tip_mass, theory):
    model = _cantilever(tip_mass, theory=theory)
    xi = np.array([0.1, 0.25, 0.5, 0.8, 1.0])
    names = [f"beams.arm[{v}].z" for v in xi] + [f"beams.arm[{v}].ry" for v in xi]
    result = model.static_overload(3.0, "z", names)
    q, ei, x = RHO * AREA * 3 * G, E * INERTIA, xi * L
    p = TIP_M * 3 * G if tip_mass else 0.0
    # base accelerating along +z: the beam lags, deflects along -z (θy = -w')
    w = -(q * x**2 * (6 * L**2 - 4 * L * x + x**2) / (24 * ei) + p * x**2 * (3 * L - x) / (6 * ei))
    # (the section's rotation ψ = ∫M/EI in both theories; Timoshenko adds the shear
    # deflection ∫Q/κGA, κ Cowper's for a circle)
    slope = -(q * x * (3 * L**2 - 3 * L * x + x**2) / (6 * ei) + p * x * (2 * L - x) / (2 * ei))
    kga = 6 * (1 + NU) / (7 + 6 * NU) * E / (2 * (1 + NU)) * AREA
    shear = -(q * (L * x - x**2 / 2) + p * x) / kga if theory == "timoshenko" else 0.0
    w = w + shear
    assert_allclose(result.response_values[:5], w, rtol=1e-12)
    assert_allclose(result.response_values[5:], -slope, rtol=1e-12)
    tip = result.displacement[result.bodies.index("tip" if tip_mass else "arm:to")]
    assert_allclose(tip[2], w[-1], rtol=1e-12)
    assert result.to_dict()["responses"][names[2]] == pytest.approx(w[2], rel=1e-12)


def _fe(n):
    """(K, M, C, R) of the FE model, clamped DOFs removed, R the base z translation."""
    props = (E, E / (2 * (1 + NU)), RHO, AREA, INERTIA, INERTIA, 2 * INERTIA)
    K, M = welded_beam(np.zeros(3), np.array([L, 0, 0]), np.eye(3), n, props, None, TIP_C)
    M[-6:, -6:] += np.block([[TIP_M * np.eye(3), np.zeros((3, 3))], [np.zeros((3, 3)), TIP_I]])
    lever = rigid_map(np.array([L, 0, 0]) - TIP_C)
    K[-6:, -6:] += lever.T @ np.diag(KJ) @ lever
    C = np.zeros_like(K)
    C[-6:, -6:] += lever.T @ np.diag(CJ) @ lever
    K, M, C = K[6:, 6:], M[6:, 6:], C[6:, 6:]
    R = np.zeros(len(K))
    R[2::6] = 1.0
    return K, M, C, R


def test_the_beams_inertial_load_gives_the_fe_limit():
    """Tip relative displacement per unit base acceleration, 0 Hz to past the 3rd mode."""
    model = _cantilever(True, joint=True)
    omega = 2 * np.pi * np.array([0.0, 10.0, 83.4, 300.0, 1000.0])
    mass = np.array([b.mass_matrix for b in model.spec.bodies.values()])
    rigid = np.array([point_map(b.centroid)[:, [2]] for b in model.spec.bodies.values()])
    loads = -mass @ rigid + beam_inertial_loads(model.spec, omega, [2])
    got = RiccatiSolver(model.spec).load_response(omega, loads)[:, 0, 2, 0]
    fe = []
    for n in (16, 32):
        K, M, C, R = _fe(n)
        fe.append(np.array([np.linalg.solve(K - w * w * M + 1j * w * C, -M @ R)[-4]
                            for w in omega]))
    # FE converges as h³ here: its error at 32 elements is about 1/7 of the 16-32 change
    assert np.all(np.abs(got - fe[1]) < 0.25 * np.abs(fe[1] - fe[0]))
    assert np.all(np.abs(got / fe[1] - 1) < 6e-7)


def _fe_history(n, a, h):
    K, M, C, R = _fe(n)
    nd = len(K)
    minv = np.linalg.inv(M)
    aug = np.zeros((2 * nd + 2, 2 * nd + 2))
    aug[:nd, nd:2 * nd] = np.eye(nd)
    aug[nd:2 * nd, :nd], aug[nd:2 * nd, nd:2 * nd] = -minv @ K, -minv @ C
    aug[nd:2 * nd, 2 * nd] = -R
    aug[2 * nd, 2 * nd + 1] = 1 / h          # the input linear over each step
    ex = sl.expm(aug * h)
    phi, g0, g1 = ex[:2 * nd, :2 * nd], ex[:2 * nd, 2 * nd], ex[:2 * nd, 2 * nd + 1]
    z, out = np.zeros(2 * nd), np.zeros((len(a), 2))
    middle = 6 * (n // 2 - 1)
    for k in range(len(a)):
        if k:
            z = phi @ z + g0 * a[k - 1] + g1 * (a[k] - a[k - 1])
        out[k] = z[nd - 4], z[middle + 2]
    return out


def test_half_sine_shock_of_a_cantilever_with_a_tip_mass_against_fe():
    model = _cantilever(True, joint=True)
    h, n = 1e-4, 301
    t = np.arange(n) * h
    a = 100 * G * np.where(t < 4e-3, np.sin(np.pi * t / 4e-3), 0.0)
    result = model.transient(Time(h, n), {"base.z": a / G}, ["tip.z", "beams.arm[0.5].z"],
                             "relative_displacement", tolerance=1e-7)
    assert result.method == "fft"
    coarse, fine = _fe_history(16, a, h), _fe_history(32, a, h)
    peak = np.abs(fine).max(axis=0)
    change = np.abs(fine - coarse).max(axis=0) / peak          # 1.4e-5 measured
    error = np.abs(result.history - fine).max(axis=0) / peak    # 1.4e-5 measured
    assert np.all(change < 3e-5)
    assert np.all(error < 2 * change)
    assert np.all(result.error_estimate < 1e-6 * np.abs(result.peak))
    # the mount (the joint at the tip) moves with the tip
    assert result.mounts.peak_deflection[0, 2] == pytest.approx(abs(result.peak[0]), rel=1e-9)


def test_time_stepping_refuses_beams_in_one_line():
    model = _cantilever(True, joint=True)
    with pytest.raises(ModelError, match=r"time stepping \(method='step'\) does not take "
                                         r"flexible beams \(arm\); use method='fft'"):
        model.transient(Time(1e-4, 11), {"base.z": np.ones(11)}, ["tip.z"], method="step")


def test_snubbers_with_beams_are_refused():
    model = mstmm.Model.from_dict({
        "bodies": {"tip": {"mass": TIP_M, "centroid": TIP_C.tolist(),
                           "inertia": TIP_I.tolist()}},
        "joints": {"damper": {"connects": ["tip", "base"], "at": [L, 0, 0],
                              "stiffness": KJ.tolist(), "damping": CJ.tolist(),
                              "travel": "1 mm", "snubber": {"stiffness": "1e6 N/m"}}},
        "beams": {"arm": _beam(["base", "tip"])}})
    assert model.spec.has_snubbers and model.spec.beams
    with pytest.raises(TransientError, match="flexible beams .arm.*method='fft'"):
        model.transient(Time(1e-4, 11), {"base.z": np.ones(11)}, ["tip.z"])
    with pytest.raises(ModelError, match="snubbers does not take flexible beams"):
        model.static_overload(5, "z")


def test_a_nearly_undamped_beam_is_refused_before_minutes_of_solving():
    # (found by a helper: an undamped whip on a damped body rang for > 10 minutes of FFT)
    model = _cantilever(True, joint=True)
    data = model.spec
    import dataclasses
    faint = dataclasses.replace(data, beams=tuple(dataclasses.replace(b, loss_factor=1e-7)
                                                  for b in data.beams))
    joints = tuple(dataclasses.replace(j, mounts=tuple(dataclasses.replace(
        m, damping=m.damping * 1e-6) for m in j.mounts)) for j in faint.joints)
    faint = mstmm.Model(dataclasses.replace(faint, joints=joints))
    with pytest.raises(TransientError, match=r"decays at .* not by the end time: give a "
                       r"coarser output step \(dt, now 0.0001 s; --dt\) or more damping "
                       r"\(now beams.arm.loss_factor = 1e-07;"):
        faint.transient(Time(1e-4, 11), {"base.z": np.ones(11)}, ["tip.z"])

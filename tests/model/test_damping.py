"""damping_ratio on mounts and springs (issue 10 item 14), checked against the complex
eigenvalues of the Newton–Euler (M, C, K) model and against the rule computed by hand."""

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

import mstmm
from mstmm.errors import ModelError
from mstmm.solvers import NewtonEulerModel


def _modal_damping(spec) -> tuple[np.ndarray, np.ndarray]:
    """(ω_n, ζ) of every mode from the eigenvalues λ of the first-order form."""
    ne = NewtonEulerModel(spec)
    m, c, k = ne.mass, ne.damping, ne.stiffness
    n = len(m)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    lam = scipy.linalg.eigvals(a)
    lam = lam[lam.imag > 0]
    lam = lam[np.argsort(np.abs(lam))]
    return np.abs(lam), -lam.real / np.abs(lam)


def _body(inertia=(2e-3, 3e-3, 4e-3)):
    return {"mass": 1.7, "centroid": [0.01, 0.02, 0.03], "inertia": list(inertia)}


def test_single_dof_body_on_a_mount_has_exactly_that_modal_damping():
    # Mount at the centroid, principal axes along x, y, z: six uncoupled 1-DOF modes.
    data = {"bodies": {"imu": _body()},
            "joints": {"mount": {"connects": ["base", "imu"], "at": [0.01, 0.02, 0.03],
                                 "stiffness": ["2e5 N/m", "3e5 N/m", "5e5 N/m", 40, 60, 90],
                                 "damping_ratio": 0.03}}}
    spec = mstmm.Model.from_dict(data).spec
    _, zeta = _modal_damping(spec)
    assert_allclose(zeta, 0.03, rtol=1e-10)
    mount = spec.joints[0].mounts[0]
    assert_allclose(mount.damping, 2 * 0.03 * np.sqrt(
        np.array([2e5, 3e5, 5e5, 40, 60, 90]) * [1.7, 1.7, 1.7, 2e-3, 3e-3, 4e-3]), rtol=1e-14)
    assert_allclose(mount.damping_ratio, 0.03, rtol=0)


def test_one_ratio_per_dof():
    ratios = [0.01, 0.02, 0.03, 0.04, 0.05, 0.06]
    data = {"bodies": {"imu": _body((5e-3, 5e-3, 5e-3))},
            "joints": {"mount": {"connects": ["imu", "base"], "at": [0.01, 0.02, 0.03],
                                 "stiffness": [1e5, 2e5, 3e5, 10, 20, 30],
                                 "damping_ratio": ratios}}}
    omega, zeta = _modal_damping(mstmm.Model.from_dict(data).spec)
    # |λ| of a damped 1-DOF mode is its undamped ω_n = sqrt(k/m).
    expected_omega = np.sqrt(np.array([1e5 / 1.7, 2e5 / 1.7, 3e5 / 1.7, 10 / 5e-3, 20 / 5e-3,
                                       30 / 5e-3]))
    order = np.argsort(expected_omega)
    assert_allclose(omega, expected_omega[order], rtol=1e-10)
    assert_allclose(zeta, np.array(ratios)[order], rtol=1e-10)


def test_isolator_group_shares_the_load_and_damps_translation_modes_exactly():
    # Four isotropic mounts in the centroid's plane, symmetric: translations uncouple.  With
    # c_i = 2ζ k_i sqrt(M/Σk) the damping is stiffness-proportional, C = β K with
    # β = 2ζ sqrt(M/Σk), so mode j has ζ_j = β ω_j / 2 (translations: exactly ζ).
    c = np.array([0.01, 0.02, 0.03])
    at = [c + [0.05, 0.04, 0], c + [-0.05, 0.04, 0], c + [-0.05, -0.04, 0], c + [0.05, -0.04, 0]]
    ks = [1.5e5, 1.5e5, 1.5e5, 1.5e5]
    data = {"bodies": {"imu": _body()},
            "joints": {"iso": {"connects": ["imu", "base"], "mounts": [
                {"at": p.tolist(), "stiffness": [k, k, k], "damping_ratio": 0.05}
                for p, k in zip(at, ks)]}}}
    spec = mstmm.Model.from_dict(data).spec
    omega, zeta = _modal_damping(spec)
    beta = 2 * 0.05 * np.sqrt(1.7 / sum(ks))
    assert_allclose(zeta, beta * omega / 2, rtol=1e-10)
    translation = np.sqrt(sum(ks) / 1.7)
    assert np.sum(np.isclose(omega, translation, rtol=1e-10)) == 3
    assert_allclose(zeta[np.isclose(omega, translation, rtol=1e-10)], 0.05, rtol=1e-10)


def _chain_data(ratio_on: str) -> dict:
    data = {"bodies": {"a": {"mass": 2.0, "centroid": [0, 0, 0.1], "inertia": [1e-2, 2e-2, 3e-2]},
                       "b": {"mass": 0.5, "centroid": [0.1, 0, 0.2],
                             "inertia": [1e-3, 2e-3, 2.5e-3]}},
            "joints": {"lower": {"connects": ["base", "a"], "at": [0, 0, 0],
                                 "stiffness": [1e5, 1e5, 2e5, 300, 300, 400]},
                       "upper": {"connects": ["a", "b"], "at": [0.05, 0, 0.15],
                                 "stiffness": [4e4, 4e4, 8e4, 50, 60, 70]}}}
    data["joints"][ratio_on]["damping_ratio"] = 0.04
    return data


def test_a_joint_to_the_base_carries_everything_above_it():
    spec = mstmm.Model.from_dict(_chain_data("lower")).spec
    mount = spec.joints[0].mounts[0]
    m = 2.5
    # Inertia of a + b about the spring point p = 0, by the parallel-axis theorem, by hand.
    ra, rb = np.array([0, 0, 0.1]), np.array([0.1, 0, 0.2])
    inertia = (np.diag([1e-2, 2e-2, 3e-2]) + 2.0 * (ra @ ra * np.eye(3) - np.outer(ra, ra))
               + np.diag([1e-3, 2e-3, 2.5e-3]) + 0.5 * (rb @ rb * np.eye(3) - np.outer(rb, rb)))
    load = np.r_[m, m, m, np.diag(inertia)]
    k = np.array([1e5, 1e5, 2e5, 300, 300, 400])
    assert_allclose(mount.damping, 2 * 0.04 * np.sqrt(k * load), rtol=1e-14)
    assert np.all(spec.joints[1].mounts[0].damping == 0)


def test_a_joint_between_bodies_carries_the_far_side_only():
    spec = mstmm.Model.from_dict(_chain_data("upper")).spec
    rb = np.array([0.1, 0, 0.2]) - [0.05, 0, 0.15]
    inertia = np.diag([1e-3, 2e-3, 2.5e-3]) + 0.5 * (rb @ rb * np.eye(3) - np.outer(rb, rb))
    k = np.array([4e4, 4e4, 8e4, 50, 60, 70])
    assert_allclose(spec.joints[1].mounts[0].damping,
                    2 * 0.04 * np.sqrt(k * np.r_[0.5, 0.5, 0.5, np.diag(inertia)]), rtol=1e-14)


def test_a_loop_through_the_base_uses_the_search_and_refuses_only_ambiguous_joints():
    data = _chain_data("upper")
    data["joints"]["upper"].pop("damping_ratio")
    data["bodies"]["c"] = {"mass": 0.3, "centroid": [0, 0.1, 0.2], "inertia": [1e-3] * 3}
    data["joints"]["second_base"] = {"connects": ["b", "base"], "at": [0.1, 0, 0],
                                     "stiffness": [1e5] * 6}
    data["joints"]["leaf"] = {"connects": ["c", "a"], "at": [0, 0.1, 0.2],
                              "stiffness": [1e4] * 6, "damping_ratio": 0.02}
    spec = mstmm.Model.from_dict(data).spec
    leaf = next(j for j in spec.joints if j.name == "leaf").mounts[0]
    assert_allclose(leaf.damping[:3], 2 * 0.02 * np.sqrt(1e4 * 0.3), rtol=1e-14)
    data["joints"]["lower"]["damping_ratio"] = 0.03  # a also reaches the base through b
    with pytest.raises(ModelError, match=r"joints\.lower: damping_ratio needs the load this "
                                         r"joint carries, but .* also reach the base"):
        mstmm.Model.from_dict(data)


@pytest.mark.parametrize("extra, fragment", [
    ({"damping": [1, 1, 1, 0, 0, 0], "damping_ratio": 0.03}, "give either damping .* or "
                                                               "damping_ratio"),
    ({"damping_ratio": -0.1}, "a damping ratio must be >= 0"),
    ({"damping_ratio": [0.1, 0.2]}, "expected one damping ratio .* or 6 values"),
    ({"damping_ratio": "3 kg"}, "has dimension"),
    ({"damping_ratio": float("nan")}, "not a finite number"),
])
def test_bad_damping_ratios(extra, fragment):
    data = {"bodies": {"imu": _body()},
            "joints": {"mount": {"connects": ["base", "imu"], "at": [0, 0, 0],
                                 "stiffness": [1e5] * 6, **extra}}}
    with pytest.raises(ModelError, match=r"joints\.mount\.damping_ratio.*" + fragment):
        mstmm.Model.from_dict(data)


def test_scaling_a_joint_keeps_its_recorded_ratio_consistent():
    from mstmm.model import scale_joint
    spec = mstmm.Model.from_dict(_chain_data("lower")).spec
    scaled = scale_joint(spec, "lower", stiffness=4.0, damping=3.0)
    mount, before = scaled.joints[0].mounts[0], spec.joints[0].mounts[0]
    assert_allclose(mount.damping_ratio, 0.04 * 3.0 / 2.0, rtol=1e-15)
    # The recorded ratio is still c / (2 sqrt(k m_eff)) with the same carried load.
    assert_allclose(mount.damping / (2 * np.sqrt(mount.stiffness)),
                    mount.damping_ratio * before.damping / (2 * 0.04 * np.sqrt(before.stiffness)),
                    rtol=1e-14)


def _platform_with_imu(bracket):
    """An isolated platform carrying an IMU, by a beam or by a rigid stand-in (from the
    trial: the isolators' damping_ratio left out what hangs on them through a beam)."""
    mounts = [{"at": [x, y, -0.02], "stiffness": [1e5, 1e5, 2e5], "damping_ratio": 0.05}
              for x in (-0.06, 0.06) for y in (-0.06, 0.06)]
    data = {"bodies": {"platform": {"mass": 1.2, "centroid": [0, 0, 0],
                                    "inertia": [2e-3, 2e-3, 3.5e-3]},
                       "imu": {"mass": 0.25, "centroid": [0, 0, 0.09],
                               "inertia": [6.67e-5] * 3}},
            "joints": {"isolators": {"connects": ["platform", "base"], "mounts": mounts}}}
    beam = {"connects": ["platform", "imu"], "from": [0, 0, 0.01], "to": [0, 0, 0.09],
            "E": 7e10, "nu": 0.33, "density": 2700.0, "y_axis": [1, 0, 0],
            "section": {"shape": "rectangle", "width": 0.02, "height": 0.02}}
    if bracket == "beam":
        data["beams"] = {"bracket": beam}
    else:
        # the beam's mass as a rigid rod (ρAL at its midpoint, ρAL³/12 + ρIL across, ρIp L
        # along), welded by stiff joints: the load the isolators carry is the same
        m, L, a = 2700.0 * 4e-4 * 0.08, 0.08, 0.02
        i_section = a**4 / 12
        across = m * L**2 / 12 + 2700.0 * i_section * L
        data["bodies"]["rod"] = {"mass": m, "centroid": [0, 0, 0.05],
                                 "inertia": [across, across, 2700.0 * 2 * i_section * L]}
        stiff = {"stiffness": [1e9] * 6}
        data["joints"]["a"] = {"connects": ["rod", "platform"], "at": [0, 0, 0.01], **stiff}
        data["joints"]["b"] = {"connects": ["imu", "rod"], "at": [0, 0, 0.09], **stiff}
    return mstmm.Model.from_dict(data)


def test_a_joint_carries_the_bodies_and_beams_hanging_on_it():
    with_beam, rigid = _platform_with_imu("beam"), _platform_with_imu("rigid")
    for a, b in zip(with_beam.spec.joints[0].mounts, rigid.spec.joints[0].mounts):
        assert_allclose(a.damping, b.damping, rtol=1e-13)
    carried = with_beam.isolator_stiffness()["isolators"].carried_mass_kg
    assert carried == pytest.approx(1.2 + 0.25 + 2700.0 * 4e-4 * 0.08, rel=1e-14)

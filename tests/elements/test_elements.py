"""Element transfer matrices against the equations they come from, written out directly."""

import numpy as np
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

from mstmm.elements import IsolatorGroup, RigidBody, SpringDamper, point_map, skew
from mstmm.model import Body, Mount

RNG = np.random.default_rng(4)
OMEGA = np.array([3.0, 250.0, 9000.0])


def random_body():
    rot = Rotation.random(random_state=RNG).as_matrix()
    inertia = rot @ np.diag([2e-3, 3e-3, 4e-3]) @ rot.T
    return Body("b", 1.7, RNG.normal(size=3) * 0.1, inertia)


def test_rigid_body_obeys_newton_and_euler():
    body = random_body()
    inputs = [RNG.normal(size=3) * 0.1 for _ in range(3)]
    output = RNG.normal(size=3) * 0.1
    element = RigidBody(body, inputs, output)
    z_in = [RNG.normal(size=12) + 1j * RNG.normal(size=12) for _ in inputs]
    # Auxiliary inputs share the body's motion (the geometric equations hold).
    for k in (1, 2):
        z_in[k][:6] = point_map(inputs[k] - inputs[0]) @ z_in[0][:6]
        assert_allclose(element.geometric_matrix(k) @ z_in[0] - z_in[k][:6], 0, atol=1e-15)
    u = element.transfer_matrix(OMEGA)
    for f, w in enumerate(OMEGA):
        z_out = u[f] @ z_in[0] + sum(element.auxiliary_transfer_matrix(k) @ z_in[k]
                                     for k in (1, 2))
        r_i, theta = z_in[0][:3], z_in[0][3:6]
        r_c = r_i + np.cross(theta, body.centroid - inputs[0])
        assert_allclose(z_out[:3], r_i + np.cross(theta, output - inputs[0]), rtol=1e-13)
        assert_allclose(z_out[3:6], theta, rtol=1e-13)
        force_in = sum(z[9:12] for z in z_in)
        assert_allclose(-body.mass * w**2 * r_c, force_in - z_out[9:12], rtol=1e-11)
        moment = sum(z[6:9] + np.cross(p - body.centroid, z[9:12]) for z, p in zip(z_in, inputs))
        moment = moment - z_out[6:9] - np.cross(output - body.centroid, z_out[9:12])
        assert_allclose(-w**2 * body.inertia @ theta, moment, rtol=1e-11,
                        atol=1e-12 * np.abs(moment).max())


def test_isolator_group_stiffness_is_the_sum_of_mount_wrenches():
    mounts = [Mount(RNG.normal(size=3) * 0.1, np.r_[RNG.uniform(1e4, 1e5, 3), 0, 0, 0],
                    np.r_[RNG.uniform(1, 10, 3), 0, 0, 0]) for _ in range(4)]
    reference = RNG.normal(size=3) * 0.05
    group = IsolatorGroup(mounts, reference)
    motion = RNG.normal(size=6)  # relative motion [dr, dθ] of the two bodies at the reference
    z = group.impedance(OMEGA)
    for f, w in enumerate(OMEGA):
        force, moment = np.zeros(3, complex), np.zeros(3, complex)
        for m in mounts:
            offset = m.at - reference
            stretch = motion[:3] + np.cross(motion[3:], offset)
            f_i = (m.stiffness[:3] + 1j * w * m.damping[:3]) * stretch
            force += f_i
            moment += np.cross(offset, f_i)
        assert_allclose(z[f] @ motion, np.r_[force, moment], rtol=1e-12)


def test_isolator_group_transfer_matrix_is_its_flexibility():
    mounts = [Mount(RNG.normal(size=3) * 0.1, np.r_[RNG.uniform(1e4, 1e5, 3), 0, 0, 0],
                    np.zeros(6)) for _ in range(3)]
    group = IsolatorGroup(mounts, np.zeros(3))
    u = group.transfer_matrix(OMEGA)
    z_in = RNG.normal(size=12)
    for f in range(len(OMEGA)):
        z_out = u[f] @ z_in
        assert_allclose(z_out[6:], z_in[6:])  # a massless element passes its wrench on
        stretch = z_in[:6] - z_out[:6]
        assert_allclose(group.stiffness @ stretch, np.r_[z_in[9:12], z_in[6:9]], rtol=1e-10)


def test_spring_damper_blocks():
    k = np.array([1e5, 2e5, 3e5, 10, 20, 30.0])
    c = np.array([1, 2, 3, 0.1, 0.2, 0.3])
    u = SpringDamper(Mount(np.zeros(3), k, c)).transfer_matrix(OMEGA)
    expected = np.broadcast_to(np.eye(12, dtype=complex), u.shape).copy()
    for i in range(3):
        expected[:, i, 9 + i] = -1 / (k[i] + 1j * OMEGA * c[i])
        expected[:, 3 + i, 6 + i] = -1 / (k[3 + i] + 1j * OMEGA * c[3 + i])
    assert_allclose(u, expected, rtol=1e-14, atol=1e-20)


def test_skew_and_point_map():
    r, v = RNG.normal(size=3), RNG.normal(size=3)
    assert_allclose(skew(r) @ v, np.cross(r, v), rtol=1e-15)
    motion = RNG.normal(size=6)
    assert_allclose((point_map(r) @ motion)[:3], motion[:3] + np.cross(motion[3:], r))

"""3D model view: inertia-equivalent boxes, small-rotation kinematics, springs, the base plate,
and the plotly / matplotlib figures built from them."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

import mstmm
from mstmm.plots._geometry import (MIN_SIDE_FRACTION, MODE_SCALE_FRACTION, displaced,
                                   display_unit, inertia_box, mode_scale, model_geometry,
                                   mount_ends)
from mstmm.plots.model3d import model_figure, model_png, model_static_figure, write_model_html
from random_models import random_inertia


@pytest.fixture(scope="module")
def example():
    return mstmm.load(mstmm.example_path())


@pytest.mark.parametrize("seed", range(5))
def test_box_has_the_bodys_mass_and_principal_moments(seed):
    rng = np.random.default_rng(seed)
    mass = rng.uniform(0.1, 5.0)
    inertia = np.array(random_inertia(rng, 1e-3))
    box = inertia_box(mass, np.zeros(3), inertia)
    a, b, c = box.sides
    # A homogeneous box's moments about its own axes, written out here.
    moments = mass / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    assert not box.clipped
    assert_allclose(moments, np.linalg.eigvalsh(inertia), rtol=1e-12)
    # Its axes carry the box's inertia tensor onto the body's, and are right-handed.
    assert_allclose(box.axes @ np.diag(moments) @ box.axes.T, inertia, rtol=0,
                    atol=1e-12 * np.abs(inertia).max())
    assert np.linalg.det(box.axes) == pytest.approx(1.0, abs=1e-12)


def test_rod_like_inertia_is_clipped_to_a_visible_box():
    box = inertia_box(2.0, np.zeros(3), np.diag([1e-12, 0.5, 0.5]))
    assert box.clipped
    assert box.sides.min() == pytest.approx(MIN_SIDE_FRACTION * box.sides.max(), rel=1e-12)
    assert box.sides.max() == pytest.approx(np.sqrt(6 * (0.5 + 0.5) / 2.0), rel=1e-9)
    # A tensor that breaks the triangle inequality still gives a finite box.
    broken = inertia_box(1.0, np.zeros(3), np.diag([3.0, 1.0, 1.0]))
    assert broken.clipped and np.all(np.isfinite(broken.sides)) and broken.sides.min() > 0


def test_small_rotation_kinematics():
    rng = np.random.default_rng(1)
    points, centre, motion = rng.normal(size=(8, 3)), rng.normal(size=3), rng.normal(size=6)
    expected = points + motion[:3] + np.array([np.cross(motion[3:], p - centre) for p in points])
    assert_allclose(displaced(points, centre, motion), expected, rtol=1e-14)
    # To first order in θ it is the exact rigid rotation about the centroid.
    small = 1e-6 * motion
    rotation = Rotation.from_rotvec(small[3:]).as_matrix()
    exact = centre + small[:3] + (points - centre) @ rotation.T
    assert_allclose(displaced(points, centre, small), exact, rtol=0, atol=1e-11)


def test_example_geometry(example):
    geometry = model_geometry(example.spec)
    assert geometry.bodies == tuple(example.spec.bodies)
    assert_allclose(geometry.normal, [0, 1, 0])  # the base mounts lie in y = 0
    assert_allclose(geometry.plate[:, 1], 0.0, atol=1e-15)
    corners = geometry.corners.reshape(-1, 3)
    for axis in (0, 2):  # the plate covers the model's footprint
        assert geometry.plate[:, axis].min() < corners[:, axis].min()
        assert geometry.plate[:, axis].max() > corners[:, axis].max()
    centroids = np.array([b.centroid for b in example.spec.bodies.values()])
    assert_allclose(geometry.corners.mean(axis=1), centroids, rtol=0, atol=1e-15)
    assert display_unit(geometry) == ("mm", 1e3)
    assert len(geometry.mounts) == 3 + 4 + 4
    assert geometry.mounts[-1].label == "joints.foundation_isolators.mounts[3]"


def test_springs_follow_their_bodies_and_end_on_the_base_plate(example):
    geometry = model_geometry(example.spec)
    rng = np.random.default_rng(7)
    motion = 1e-3 * rng.normal(size=(len(geometry.bodies), 6))
    ends = mount_ends(geometry, motion)
    still = mount_ends(geometry)
    names = list(geometry.bodies)
    for k, mount in enumerate(geometry.mounts):
        for side, (centre_slot, point_slot) in enumerate(((0, 1), (3, 2))):
            name = mount.connects[side]
            if name == "base":
                foot = ends[k, centre_slot]
                assert foot @ geometry.normal == pytest.approx(0.0, abs=1e-15)
                assert_allclose(np.cross(mount.at - foot, geometry.normal), 0, atol=1e-15)
                assert_allclose(ends[k, point_slot], mount.at, rtol=0, atol=0)
                continue
            b = names.index(name)
            c = example.spec.bodies[name].centroid
            u, theta = motion[b, :3], motion[b, 3:]
            assert_allclose(ends[k, centre_slot], c + u, rtol=0, atol=1e-15)
            assert_allclose(ends[k, point_slot], mount.at + u + np.cross(theta, mount.at - c),
                            rtol=0, atol=1e-15)
            assert_allclose(still[k, point_slot], mount.at, rtol=0, atol=0)
    # Batched over leading axes.
    assert_allclose(mount_ends(geometry, np.stack([motion, -motion]))[1],
                    mount_ends(geometry, -motion), rtol=0, atol=0)


def test_mode_scale_makes_the_largest_displacement_a_tenth_of_the_model(example):
    geometry = model_geometry(example.spec)
    shape = example.mode_shapes(60).shapes[4]
    scale = mode_scale(geometry, shape)
    largest = 0.0
    for b, name in enumerate(geometry.bodies):
        c = example.spec.bodies[name].centroid
        points = list(geometry.corners[b]) + [m.at for m in geometry.mounts
                                              if name in m.connects]
        for p in points:
            largest = max(largest, np.linalg.norm(scale * (shape[b, :3]
                                                            + np.cross(shape[b, 3:], p - c))))
    assert largest == pytest.approx(MODE_SCALE_FRACTION * geometry.size, rel=1e-12)


def test_model_figure(example):
    fig = model_figure(example.spec)
    names = [t.name for t in fig.data]
    assert names == ["bodies (inertia-equivalent boxes)", "box edges", "springs",
                     "joints and mounts", "named points", "body names", "base"]
    bodies = fig.data[0]
    assert len(bodies.x) == 8 * 5 and len(bodies.i) == 12 * 5
    geometry = model_geometry(example.spec)
    assert_allclose(np.c_[bodies.x, bodies.y, bodies.z], geometry.corners.reshape(-1, 3) * 1e3,
                    rtol=1e-15)
    mounts = fig.data[3]
    assert len(mounts.x) == 11
    assert "joints.gyro_x_hinge" in mounts.hovertext[0] and "N/m" in mounts.hovertext[0]
    assert "9e+06, 1.1e+07, 8.5e+06] N/m" in mounts.hovertext[0]
    assert "N·m/rad" in mounts.hovertext[0] and "N·m/rad" not in mounts.hovertext[-1]
    assert "platform.accelerometer_x" in fig.data[4].text
    assert fig.layout.scene.xaxis.title.text == "x [mm]"
    assert fig.layout.scene.aspectmode == "data"
    assert fig.layout.scene.camera.up.y == 1


def test_html_and_png(tmp_path, example):
    import matplotlib.pyplot as plt
    before = plt.get_fignums()
    page = write_model_html(example.spec, tmp_path / "view" / "model.html")
    assert page.read_text().lower().startswith("<!doctype html>")
    png = model_png(example.spec, tmp_path / "model.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    fig = model_static_figure(example.spec)
    assert {t.get_text() for t in fig.legends[0].get_texts()} >= set(example.spec.bodies)
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("x [mm]", "y [mm]", "z [mm]")
    assert plt.get_fignums() == before  # no pyplot state


def test_large_models_are_drawn_in_metres():
    model = mstmm.Model.from_dict({
        "bodies": {"hull": {"mass": 5e4, "centroid": [0, 3, 0],
                            "inertia": [4e5, 9e5, 8e5]}},
        "joints": {"mounts": {"connects": ["hull", "base"], "mounts": [
            {"at": [x, 0, z], "stiffness": [1e7, 1e7, 1e7]}
            for x, z in ((-4, -2), (4, -2), (4, 2), (-4, 2))]}}})
    geometry = model_geometry(model.spec)
    assert display_unit(geometry) == ("m", 1.0)
    assert model_figure(model.spec).layout.scene.xaxis.title.text == "x [m]"


def test_a_single_spring_below_the_body_puts_the_plate_under_it():
    model = mstmm.Model.from_dict({
        "bodies": {"mass": {"mass": 1.0, "centroid": [0, 0, 0.2], "inertia": [1e-3] * 3}},
        "joints": {"spring": {"connects": ["base", "mass"], "at": [0, 0, 0],
                              "stiffness": [1e4] * 6}}})
    geometry = model_geometry(model.spec)
    assert_allclose(geometry.normal, [0, 0, 1])
    assert_allclose(geometry.plate[:, 2], 0.0, atol=1e-15)
    assert model_figure(model.spec).layout.scene.camera.up.z == 1

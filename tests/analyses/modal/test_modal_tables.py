"""Modal tables (energy shares, effective masses) against closed forms and an eigh(K, M)
assembled here, mount by mount, from the model data."""

import json

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.modal.tables import modal_tables
from mstmm.analyses.modal.modes import ModeShapes
from random_models import random_tree


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def lever(point, centre):
    out = np.eye(6)
    out[:3, 3:] = -skew(np.asarray(point) - np.asarray(centre))
    return out


def reference_tables(spec, max_hz):
    """Everything from scratch: K from the mounts (along their own axes), eigh(K, M),
    energies and Γ by loops."""
    names = list(spec.bodies)
    n = 6 * len(names)
    mass = scipy.linalg.block_diag(*[b.mass_matrix for b in spec.bodies.values()])
    stiffness = np.zeros((n, n))
    mounts = []  # (incidence rows 6 x n, stiffness 6)
    for joint in spec.joints:
        for mount in joint.mounts:
            b = np.zeros((6, n))
            for sign, name in zip((-1.0, 1.0), joint.connects):
                if name != "base":
                    i = names.index(name)
                    b[:, 6 * i:6 * i + 6] = sign * lever(mount.at, spec.bodies[name].centroid)
            # an oriented mount (the example's inclined isolators) deflects along its axes
            axes = np.eye(3) if mount.axes is None else mount.axes
            b = scipy.linalg.block_diag(axes, axes) @ b
            stiffness += b.T @ np.diag(mount.stiffness) @ b
            mounts.append((b, mount.stiffness))
    lam, vectors = scipy.linalg.eigh(stiffness, mass)
    hz = np.sqrt(lam) / (2 * np.pi)
    keep = hz < max_hz
    rigid = np.vstack([lever(b.centroid, np.zeros(3)) for b in spec.bodies.values()])
    rigid_mass = rigid.T @ mass @ rigid
    out = []
    for f, phi in zip(hz[keep], vectors[:, keep].T):
        kinetic = phi * (mass @ phi)
        strain = np.array([np.sum(k * (b @ phi) ** 2) for b, k in mounts])
        gamma = phi @ mass @ rigid
        out.append({"frequency_hz": f, "kinetic": kinetic.reshape(-1, 6) / kinetic.sum(),
                    "strain": strain / strain.sum(),
                    "fraction": gamma**2 / np.diag(rigid_mass), "shape": phi.reshape(-1, 6)})
    return out


@pytest.fixture(scope="module")
def example():
    return mstmm.load(mstmm.example_path())


@pytest.mark.parametrize("method", ["mstmm", "newton-euler"])
def test_example_agrees_with_eigh_assembled_here(example, method):
    tables = modal_tables(example.spec, example.mode_shapes(1e5, method=method))
    reference = reference_tables(example.spec, 1e5)
    assert len(tables.frequencies_hz) == len(reference) == 30
    assert_allclose(tables.frequencies_hz, [r["frequency_hz"] for r in reference],
                    rtol=1e-9, atol=0)
    # Quadratic quantities of unit-normalised shapes: 1e-9 absolute on shares of order 1.
    assert_allclose(tables.kinetic_energy, [r["kinetic"] for r in reference], rtol=0, atol=1e-9)
    assert_allclose(tables.strain_energy_by_element, [r["strain"] for r in reference],
                    rtol=0, atol=1e-9)
    assert_allclose(tables.effective_mass_fraction, [r["fraction"] for r in reference],
                    rtol=0, atol=1e-9)
    assert_allclose(tables.rayleigh_ratio, 1.0, rtol=1e-9)
    # Isolator groups: the platform's 4 mounts, then the foundation's 4.
    strain = np.array([r["strain"] for r in reference])
    assert tables.joints[3:] == ("joints.platform_isolators", "joints.foundation_isolators")
    assert_allclose(tables.strain_energy_by_joint,
                    np.c_[strain[:, :3], strain[:, 3:7].sum(axis=1), strain[:, 7:].sum(axis=1)],
                    rtol=0, atol=1e-9)


def test_shares_sum_to_one_and_effective_masses_to_the_rigid_body(example):
    tables = modal_tables(example.spec, example.mode_shapes(1e5))
    assert_allclose(tables.kinetic_energy.sum(axis=(1, 2)), 1.0, rtol=1e-12)
    assert_allclose(tables.strain_energy.sum(axis=(1, 2)), 1.0, rtol=1e-12)
    assert_allclose(tables.cumulative_effective_mass_fraction[-1], 1.0, rtol=1e-9)
    # The effective masses themselves add up to the total mass and the inertia about the origin.
    bodies = example.spec.bodies.values()
    total = sum(b.mass for b in bodies)
    inertia = sum(b.inertia + b.mass * (b.centroid @ b.centroid * np.eye(3)
                                        - np.outer(b.centroid, b.centroid)) for b in bodies)
    assert_allclose(tables.effective_mass.sum(axis=0)[:3], total, rtol=1e-9)
    assert_allclose(tables.effective_mass.sum(axis=0)[3:], np.diag(inertia), rtol=1e-9)
    assert_allclose(tables.rigid_mass[3:, 3:], inertia, rtol=1e-12)


def test_a_partial_band_captures_less_than_everything(example):
    tables = modal_tables(example.spec, example.mode_shapes(200))
    full = modal_tables(example.spec, example.mode_shapes(1e5))
    n = len(tables.frequencies_hz)
    assert 0 < n < len(full.frequencies_hz)
    cumulative = tables.cumulative_effective_mass_fraction
    assert np.all(np.diff(cumulative, axis=0) >= 0)
    # The stiff gyro-hinge modes above 200 Hz carry what is missing (about 1e-7 of each).
    missing = full.effective_mass_fraction[n:].sum(axis=0)
    assert np.all(missing > 1e-9)
    assert_allclose(1 - cumulative[-1], missing, rtol=1e-6, atol=1e-14)


def test_random_trees_agree_with_eigh():
    for seed in (3, 11, 2024):
        model = mstmm.Model.from_dict(random_tree(seed, undamped=True))
        reference = reference_tables(model.spec, 1e4)
        hz = np.array([r["frequency_hz"] for r in reference])
        # Seeds chosen without near-double modes, whose shapes within a pair are not unique.
        assert np.min(np.diff(hz) / hz[1:]) > 1e-3
        tables = modal_tables(model.spec, model.mode_shapes(1e4))
        assert_allclose(tables.kinetic_energy, [r["kinetic"] for r in reference],
                        rtol=0, atol=1e-8)
        assert_allclose(tables.strain_energy_by_element, [r["strain"] for r in reference],
                        rtol=0, atol=1e-8)
        assert_allclose(tables.effective_mass_fraction, [r["fraction"] for r in reference],
                        rtol=0, atol=1e-8)


@given(seed=st.integers(0, 2**32 - 1))
def test_every_random_tree_sums_to_its_rigid_body_over_all_modes(seed):
    model = mstmm.Model.from_dict(random_tree(seed))
    tables = modal_tables(model.spec, model.mode_shapes(np.inf, method="newton-euler"))
    assert len(tables.frequencies_hz) == 6 * len(model.spec.bodies)
    assert_allclose(tables.cumulative_effective_mass_fraction[-1], 1.0, rtol=1e-9)
    assert_allclose(tables.rayleigh_ratio, 1.0, rtol=1e-8)
    assert np.all(tables.strain_energy >= 0)


def offset_body(height=0.5, mass=2.0, inertia=(0.5, 0.4, 0.3)):
    return {"bodies": {"box": {"mass": mass, "centroid": [0, height, 0],
                               "inertia": list(inertia)}},
            "joints": {"spring": {"connects": ["base", "box"], "at": [0, height, 0],
                                  "stiffness": [1e4, 2e4, 3e4, 4e4, 5e4, 6e4]}}}


def test_single_body_off_the_origin_closed_form():
    """A spring at the centroid decouples the 6 DOF; base rotations about the origin see the
    lever h: mode x carries m h² of the rz inertia Jzz + m h², mode z m h² of rx."""
    h, m, j = 0.5, 2.0, np.array([0.5, 0.4, 0.3])
    model = mstmm.Model.from_dict(offset_body(h, m, tuple(j)))
    tables = modal_tables(model.spec, model.mode_shapes(1e3))
    k = np.array([1e4, 2e4, 3e4, 4e4, 5e4, 6e4])
    assert_allclose(tables.frequencies_hz,
                    np.sqrt(k / np.r_[m, m, m, j]) / (2 * np.pi), rtol=1e-12)
    assert tables.dominant == ("box.x", "box.y", "box.z", "box.rx", "box.ry", "box.rz")
    assert_allclose(tables.decoupling, 1.0, rtol=1e-12)
    assert tables.elements == ("joints.spring",)
    rotational = j + m * h**2 * np.array([1, 0, 1])
    expected = np.zeros((6, 6))
    expected[[0, 1, 2], [0, 1, 2]] = 1.0
    expected[0, 5] = m * h**2 / rotational[2]  # mode x drives base rz
    expected[2, 3] = m * h**2 / rotational[0]  # mode z drives base rx
    expected[3, 3], expected[4, 4], expected[5, 5] = j / rotational
    assert_allclose(tables.effective_mass_fraction, expected, rtol=0, atol=1e-12)
    assert_allclose(tables.cumulative_effective_mass_fraction[-1], 1.0, rtol=1e-12)


def two_mass_chain(m1=2.0, m2=1.0, k1=(5e3, 3e3, 7e3, 11, 13, 17), k2=(2e3, 1e3, 4e3, 3, 5, 6)):
    # Coincident centroids and springs at the origin: six independent 2-DOF chains.
    inertia = [0.01, 0.02, 0.03]
    return {"bodies": {"lower": {"mass": m1, "centroid": [0, 0, 0], "inertia": inertia},
                       "upper": {"mass": m2, "centroid": [0, 0, 0], "inertia": inertia}},
            "joints": {"k1": {"connects": ["base", "lower"], "at": [0, 0, 0],
                              "stiffness": list(k1)},
                       "k2": {"connects": ["lower", "upper"], "at": [0, 0, 0],
                              "stiffness": list(k2)}}}


def test_two_mass_chain_closed_form():
    m1, m2, k1, k2 = 2.0, 1.0, 3e3, 1e3  # the y chain
    model = mstmm.Model.from_dict(two_mass_chain(m1, m2))
    tables = modal_tables(model.spec, model.mode_shapes(1e3))
    # (k1 + k2 − λ m1)(k2 − λ m2) = k2²: a quadratic in λ.
    a, b, c = m1 * m2, -((k1 + k2) * m2 + k2 * m1), k1 * k2
    for lam in ((-b - np.sqrt(b * b - 4 * a * c)) / (2 * a),
                (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)):
        mode = np.argmin(np.abs(tables.frequencies_hz - np.sqrt(lam) / (2 * np.pi)))
        assert_allclose(tables.frequencies_hz[mode], np.sqrt(lam) / (2 * np.pi), rtol=1e-12)
        x1, x2 = 1.0, k2 / (k2 - lam * m2)
        kinetic = np.array([m1 * x1**2, m2 * x2**2])
        strain = np.array([k1 * x1**2, k2 * (x2 - x1) ** 2])
        gamma2 = (m1 * x1 + m2 * x2) ** 2 / (m1 * x1**2 + m2 * x2**2)
        assert tables.dominant_direction[mode] == "y"
        assert_allclose(tables.kinetic_energy[mode, :, 1], kinetic / kinetic.sum(), atol=1e-12)
        assert_allclose(tables.kinetic_energy_by_body[mode], kinetic / kinetic.sum(),
                        atol=1e-12)
        assert_allclose(tables.strain_energy_by_element[mode], strain / strain.sum(),
                        atol=1e-12)
        assert_allclose(tables.effective_mass[mode], [0, gamma2, 0, 0, 0, 0], atol=1e-12)
        assert_allclose(tables.effective_mass_fraction[mode, 1], gamma2 / (m1 + m2), atol=1e-12)
        assert tables.decoupling[mode] == pytest.approx(kinetic.max() / kinetic.sum(),
                                                        abs=1e-12)


def test_outputs(tmp_path, example):
    tables = modal_tables(example.spec, example.mode_shapes(100))
    data = json.loads(tables.to_json())
    first = data["modes"][0]
    assert set(first["effective_mass_fraction"]) == {"x", "y", "z", "rx", "ry", "rz"}
    assert set(first["kinetic_energy_share"]) == set(example.spec.bodies)
    assert "joints.platform_isolators.mounts[3]" in first["strain_energy_share"]
    assert sum(first["strain_energy_share_by_joint"].values()) == pytest.approx(1, abs=1e-12)
    assert first["dominant"] == tables.dominant[0] and "." in first["dominant"]
    assert first["frequency_hz"] == tables.frequencies_hz[0]
    tables.to_csv(tmp_path / "modes.csv")
    lines = (tmp_path / "modes.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert header[:2] == ["mode [1]", "frequency [Hz]"]
    assert "effective_mass.rz [kg*m^2]" in header and "effective_mass.y [kg]" in header
    assert "strain_energy_share.joints.platform_isolators [1]" in header
    assert header.count("strain_energy_share.joints.gyro_x_hinge [1]") == 1
    assert len(set(header)) == len(header)
    assert len(lines) == 1 + len(tables.frequencies_hz)
    row = dict(zip(header, map(float, lines[1].split(","))))
    assert row["frequency [Hz]"] == tables.frequencies_hz[0]  # repr round-trips
    for kind in ("summary", "effective_mass", "kinetic_energy", "strain_energy"):
        head, rows = tables.to_table(kind)
        assert len(rows) == len(tables.frequencies_hz)
        assert all(len(r) == len(head) for r in rows)
    with pytest.raises(mstmm.SelectionError, match="to_table: unknown kind 'energy'"):
        tables.to_table("energy")


def test_shapes_of_another_model_are_refused(example):
    other = mstmm.Model.from_dict(offset_body())
    with pytest.raises(mstmm.SelectionError, match="differ from the model's bodies"):
        modal_tables(example.spec, other.mode_shapes(100))


def test_frequency_dependent_mounts_use_the_stiffness_at_the_mode():
    data = offset_body(0.0)
    stiffness = [1e4, 2e4, 3e4, 4e4, 5e4, 6e4]
    data["joints"]["spring"]["stiffness"] = {
        "frequency_hz": [1.0, 1000.0], "values": [stiffness, [4 * k for k in stiffness]]}
    model = mstmm.Model.from_dict(data)
    shapes = model.mode_shapes(1e3)
    tables = modal_tables(model.spec, shapes)
    assert_allclose(tables.rayleigh_ratio, 1.0, rtol=1e-9)


def test_a_zero_frequency_mode_is_refused():
    model = mstmm.Model.from_dict(offset_body())
    shapes = model.mode_shapes(1e3)
    zero = ModeShapes(np.r_[0.0, shapes.frequencies_hz[1:]],
                      np.concatenate([np.zeros((1, 1, 6)), shapes.shapes[1:]]), shapes.bodies)
    with pytest.raises(mstmm.SolverError, match="mode 1 .* strains no mount"):
        modal_tables(model.spec, zero)


def test_effective_mass_plot(example):
    import matplotlib.pyplot as plt
    before = plt.get_fignums()
    tables = modal_tables(example.spec, example.mode_shapes(100))
    fig = tables.plot()
    bars, cumulative = fig.axes[:2]
    n = len(tables.frequencies_hz)
    heights = np.array([p.get_height() for p in bars.patches]).reshape(6, n).T
    assert_allclose(heights, 100 * tables.effective_mass_fraction, rtol=1e-12)
    lines = np.array([line.get_ydata() for line in cumulative.get_lines()]).T
    assert_allclose(lines, 100 * tables.cumulative_effective_mass_fraction, rtol=1e-12)
    assert bars.get_ylabel() == "effective mass [%]"
    assert plt.get_fignums() == before

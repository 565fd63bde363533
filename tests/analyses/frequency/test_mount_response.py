"""Mount deflections and forces against Newton–Euler and a single-DOF closed form."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import mstmm
from mstmm.analyses.frequency.mount_response import mount_names
from mstmm.analyses.selection import MountPoint, parse_mount_response, parse_response
from mstmm.errors import SelectionError
from mstmm.model.spec import DOFS
from mstmm.solvers import NewtonEulerModel

from random_models import random_tree

FREQ = np.geomspace(2.0, 2000.0, 37)


def _reference(spec, excite):
    """δ of every mount DOF from Newton–Euler: first body minus second, −(B x − B_base w)."""
    ne = NewtonEulerModel(spec)
    column = DOFS.index(excite.split(".")[1])
    x = ne.base_response(2 * np.pi * FREQ)[..., column].reshape(len(FREQ), -1)
    delta = -(x @ ne.incidence.toarray().T - ne.base_incidence[:, column])  # (nf, 6 nmounts)
    return ne, delta


def _mount_rows(spec):
    """(name, row in the NE incidence) of every mount DOF, NE mount order."""
    out, row = [], 0
    for joint in spec.joints:
        for i in range(len(joint.mounts)):
            stem = f"joints.{joint.name}" + (f".mounts[{i}]" if len(joint.mounts) > 1 else "")
            out += [(f"{stem}.{d}", row + k) for k, d in enumerate(DOFS)]
            row += 6
    return out


@pytest.mark.parametrize("excite", ["base.y", "base.x", "base.rz"])
def test_example_deflection_and_force_match_newton_euler(excite):
    model = mstmm.load(mstmm.example_path())
    ne, delta = _reference(model.spec, excite)
    rows = _mount_rows(model.spec)
    names = [n for n, _ in rows]
    index = [r for _, r in rows]
    got = model.frf(FREQ, excite, names, quantity="displacement")
    scale = np.abs(delta[:, index]).max(axis=0)  # per response, so rotations are not drowned
    assert_allclose(got, delta[:, index], rtol=1e-9, atol=1e-12 * scale.max())
    assert np.all(np.abs(got - delta[:, index]) <= 1e-9 * scale + 1e-300)
    # Force: the mount's k + iΩc (no loss factor in the example) times δ.
    c = np.concatenate([m.damping for m in ne.mounts])
    coeff = ne.mount_stiffness[None, :] + 1j * (2 * np.pi * FREQ)[:, None] * c[None, :]
    force = model.frf(FREQ, excite, names, quantity="force")
    expected = coeff[:, index] * delta[:, index]
    fscale = np.abs(expected).max(axis=0)
    assert np.all(np.abs(force - expected) <= 1e-9 * fscale + 1e-300)


@pytest.mark.parametrize("seed", [3, 11, 27])
def test_random_trees_undamped_force_is_diag_k_delta(seed):
    data = random_tree(seed, undamped=True)
    model = mstmm.Model.from_dict(data)
    ne, delta = _reference(model.spec, "base.z")
    names = [n for n, _ in _mount_rows(model.spec)]
    got = model.frf(FREQ, "base.z", names)
    scale = np.abs(delta).max(axis=0)
    live = scale > 0
    assert np.all(np.abs(got - delta)[:, live] <= 1e-9 * scale[live])
    force = model.frf(FREQ, "base.z", names, quantity="force")
    expected = ne.mount_stiffness[None, :] * delta
    fscale = np.abs(expected).max(axis=0)
    ok = fscale > 0
    assert np.all(np.abs(force - expected)[:, ok] <= 1e-9 * fscale[ok])
    assert np.all(force[:, ~ok] == 0)


def _sdof(connects, loss=0.0):
    return mstmm.Model.from_dict({
        "bodies": {"mass": {"mass": 2.0, "centroid": [0.01, 0.02, 0.0],
                            "inertia": [1e-3, 1e-3, 1e-3]}},
        "joints": {"spring": {"connects": connects, "at": [0.01, 0.02, 0.0],
                              "stiffness": [8e4, 9e4, 1e5, 50.0, 60.0, 70.0],
                              "damping": [40.0, 30.0, 20.0, 0.01, 0.01, 0.01],
                              "loss_factor": [loss] * 6}}})


@pytest.mark.parametrize("connects, sign", [(["mass", "base"], 1.0), (["base", "mass"], -1.0)])
def test_single_dof_closed_form(connects, sign):
    """A mass on a spring at its centroid: x/w = k*/(k* − mΩ²), so δ = x − w = mΩ²/(k* − mΩ²)
    with k* = k(1 + iη) + iΩc."""
    model = _sdof(connects, loss=0.05)
    omega = 2 * np.pi * FREQ
    k = 1e5 * (1 + 0.05j) + 1j * omega * 20.0
    delta = 2.0 * omega**2 / (k - 2.0 * omega**2)
    got = model.frf(FREQ, "base.z", "joints.spring.z")
    assert_allclose(got, sign * delta, rtol=1e-10)
    assert_allclose(model.frf(FREQ, "base.z", "joints.spring.z", quantity="force"),
                    sign * k * delta, rtol=1e-10)
    # The relative acceleration is (iΩ)² δ; per unit base acceleration it divides by −Ω².
    assert_allclose(model.frf(FREQ, "base.z", "joints.spring.z", quantity="acceleration",
                              per="acceleration"), sign * delta, rtol=1e-10)


def test_units_and_sine_random_flow():
    model = _sdof(["mass", "base"])
    frf = model.frequency_response(FREQ, "base.z", ["joints.spring.z", "joints.spring.rz"],
                                   quantity="force")
    assert frf.units == ("N/m", "N*m/m")  # per unit base.z displacement
    from mstmm.analyses.frequency.sine import sine_response
    from mstmm.environments import SineInput
    result = sine_response(model, SineInput.parse("10:100:5", "1 mm", "base.z"), "joints.spring.z",
                           "force")
    omega = 2 * np.pi * result.frequency.hz
    k = 1e5 + 1j * omega * 20.0
    assert result.units == ("N",)
    assert_allclose(result.amplitude[:, 0], 1e-3 * np.abs(k * 2 * omega**2 / (k - 2 * omega**2)),
                    rtol=1e-10)


def test_random_rms_of_deflection_matches_direct_integral():
    from mstmm.analyses.random.response import random_response
    from mstmm.environments import RandomSpectrum
    model = _sdof(["mass", "base"])
    psd = RandomSpectrum([20.0, 2000.0], [0.04, 0.04])
    result = random_response(model, {"base.z": psd}, ["joints.spring.z"], "displacement")
    f = np.geomspace(20.0, 2000.0, 400001)
    omega = 2 * np.pi * f
    k = 1e5 + 1j * omega * 20.0
    delta_per_acc = 2.0 / (k - 2.0 * omega**2)  # δ per unit base acceleration (m per m/s²)
    g = np.abs(delta_per_acc) ** 2 * 0.04 * 9.80665**2
    rms = np.sqrt(np.sum(0.5 * (g[1:] + g[:-1]) * np.diff(f)))
    assert result.units == ("m",)
    assert_allclose(result.rms[0], rms, rtol=1e-6)  # trapezoid on 4e5 log points
    assert_allclose(result.three_sigma[0], 3 * result.rms[0], rtol=1e-12)


def test_selectors():
    spec = mstmm.load(mstmm.example_path()).spec
    p = parse_response("joints.platform_isolators.mounts[2].y", spec)
    assert isinstance(p, MountPoint) and p.mount == 2 and p.dof == 1
    assert p.bodies == ("platform", "foundation")
    assert parse_response("platform.y", spec).body == "platform"
    assert parse_mount_response("joints.gyro_x_hinge.rz", spec).dof == 5
    for bad, words in [("joints.platform_isolators.y", "has 4 mounts"),
                       ("joints.nope.mounts[0].x", "unknown joint"),
                       ("joints.platform_isolators.mounts[9].x", "no mount [9]"),
                       ("joints.platform_isolators.mounts[0].q", "unknown DOF"),
                       ("joints.platform_isolators", "cannot read")]:
        with pytest.raises(SelectionError, match=words.replace("[", r"\[").replace("]", r"\]")):
            parse_response(bad, spec)
    with pytest.raises(SelectionError, match="force"):
        mstmm.load(mstmm.example_path()).frf([10.0], "base.y", "platform.y", quantity="force")
    names = mount_names(spec)
    assert "joints.gyro_x_hinge.rz" in names and "joints.platform_isolators.mounts[3].z" in names
    assert "joints.platform_isolators.mounts[3].rz" not in names

"""Declared ``damping_ratio`` survives studies (issue 18 §3).

Every study point is compared with the direct analysis of the model file with the point's
values written into it (text edited here, then read by ``mstmm.load`` or ``mstmm frf``),
never with the study code path: peak transmissibility by the Newton–Euler solver, refined
by scipy, and the damping against the conversion rule worked by hand.
"""

from __future__ import annotations

import json
import textwrap

import numpy as np
import pytest
import scipy.optimize
from numpy.testing import assert_allclose
from typer.testing import CliRunner

import mstmm
from mstmm.cli import app
from mstmm.solvers import NewtonEulerModel
from mstmm.studies import Study, read_study
from mstmm.studies.derived import ratio_damping
from mstmm.studies.parameters import apply_values, resolve_leaves

runner = CliRunner()

#: Positions of the inner mounts (m) and of the outer ones.
INNER_AT = [(0.03, 0.03), (-0.03, 0.03), (-0.03, -0.03), (0.03, -0.03)]
OUTER_AT = [(0.06, 0.06), (-0.06, 0.06), (-0.06, -0.06), (0.06, -0.06)]


def model_text(inner_kz=4e5, inner_ratio=0.04, sensor_mass=0.9, outer_k=2e5, inner_dx=0.0,
               sensor_izz=12e-4) -> str:
    """A two-stage IMU, every mount declared with damping_ratio; SI numbers written with
    17 significant digits, so that a value written here is the value a study sets."""
    def g(x):
        return f"{x:.17g}"

    def mounts(at, z, k, ratio, dx=0.0):
        return "\n".join(f"  {{ at = [{g(x + dx)}, {g(y)}, {g(z)}], stiffness = [{g(k[0])}, "
                         f"{g(k[1])}, {g(k[2])}], damping_ratio = {g(ratio)} }},"
                         for x, y in at)
    return textwrap.dedent(f"""\
        title = "two-stage IMU"
        [bodies.frame]
        mass = 2.4
        centroid = [0.0, 0.0, 0.04]
        inertia = [6e-3, 6e-3, 9e-3]
        [bodies.sensor]
        mass = {g(sensor_mass)}
        centroid = [0.002, -0.001, 0.07]
        inertia = [9e-4, 1e-3, {g(sensor_izz)}]
        [joints.outer]
        connects = ["base", "frame"]
        mounts = [
        """) + mounts(OUTER_AT, 0.0, (8e4, 8e4, outer_k), 0.06) + textwrap.dedent("""
        ]
        [joints.inner]
        connects = ["frame", "sensor"]
        mounts = [
        """) + mounts(INNER_AT, 0.055, (1.5e5, 1.5e5, inner_kz), inner_ratio,
                      inner_dx) + "\n]\n"


def _study(tmp_path, parameters: str, sampling: str = "", metrics: str = "") -> Study:
    (tmp_path / "imu.toml").write_text(model_text(), encoding="utf-8")
    study = tmp_path / "study.toml"
    study.write_text('model = "imu.toml"\n' + textwrap.dedent(sampling) + textwrap.dedent(
        parameters) + textwrap.dedent(metrics or """
        [[metrics]]
        kind = "peak_transmissibility"
        response = "sensor.z"
        excite = "base.z"
        """), encoding="utf-8")
    return read_study(study)


def _edited(tmp_path, name, **values):
    path = tmp_path / f"{name}.toml"
    path.write_text(model_text(**values), encoding="utf-8")
    return path


def _peak_newton_euler(spec, lo=1.0, hi=2000.0) -> float:
    """Largest |sensor.z / base.z| of the dense Newton–Euler model, refined by scipy."""
    ne = NewtonEulerModel(spec)
    body = list(spec.bodies).index("sensor")

    def magnitude(f):
        return float(np.abs(ne.base_response(np.array([2 * np.pi * f]))[0, body, 2, 2]))
    grid = np.geomspace(lo, hi, 4000)
    values = np.abs(ne.base_response(2 * np.pi * grid)[:, body, 2, 2])
    k = int(np.argmax(values))
    best = scipy.optimize.minimize_scalar(lambda f: -magnitude(f), bounds=(grid[k - 1],
                                          grid[k + 1]), method="bounded",
                                          options={"xatol": 1e-9})
    return -best.fun


def test_inner_stiffness_sweep_equals_the_edited_file(tmp_path):
    """The issue's case: inner kz × 0.5 and × 2 gave 5.644 / 10.078 against 7.672 / 8.630."""
    study = _study(tmp_path, """
        [[parameters]]
        name = "inner_kz"
        path = "joints.inner.mounts[*].stiffness[2]"
        mode = "scale"
        values = [0.5, 1.0, 2.0]
    """)
    result = study.run(workers=1)
    got = result.peak_transmissibility.values
    for factor, value in zip([0.5, 1.0, 2.0], got):
        edited = _edited(tmp_path, f"k{factor}", inner_kz=4e5 * factor)
        expected = _peak_newton_euler(mstmm.load(edited).spec)
        assert_allclose(value, expected, rtol=1e-6)
        cli = runner.invoke(app, ["frf", str(edited), "--excite", "base.z", "--response",
                                  "sensor.z", "--json"])
        assert cli.exit_code == 0, cli.output
        peak = max(p["magnitude"] for p in json.loads(cli.stdout)["peaks"]["sensor.z"])
        assert_allclose(value, peak, rtol=1e-6)
    # A real change: with the damping held as loaded the two ends differ by far more.
    held = _held_damping_peaks(study)
    assert abs(held[0] / got[0] - 1) > 0.01 and abs(held[2] / got[2] - 1) > 1e-3


def _held_damping_peaks(study):
    from mstmm.studies import evaluate_points
    out = evaluate_points(study.model, study.parameters, study.design, study.metrics,
                          derive_damping=False)
    return out.values["peak_transmissibility"]


def test_damping_follows_the_closed_form_rule_at_every_point(tmp_path):
    """c_i = 2 ζ k_i √(M / Σk) for the z DOF of each group (M the carried mass), and the
    point's model equals the edited file's, mount by mount."""
    study = _study(tmp_path, """
        [[parameters]]
        name = "kz"
        path = "joints.inner.mounts[*].stiffness[2]"
        mode = "scale"
        distribution = {kind = "uniform", low = 0.3, high = 3.0}
        [[parameters]]
        name = "m"
        path = "bodies.sensor.mass"
        distribution = {kind = "normal", mean = 0.9, std = 0.05}
        [[parameters]]
        name = "zeta"
        path = "joints.inner.mounts[*].damping_ratio"
        distribution = {kind = "uniform", low = 0.01, high = 0.2}
        [[parameters]]
        name = "outer_kz"
        path = "joints.outer.mounts[*].stiffness[2]"
        distribution = {kind = "uniform", low = 1e5, high = 4e5}
    """, sampling='[sampling]\nmethod = "lhs"\nsamples = 6\nseed = 3\n')
    leaves = resolve_leaves(study.model, study.parameters, study.design)
    derived = ratio_damping(study.model, leaves)
    for p, (kz, m, zeta, outer_kz) in enumerate(study.design):
        point = apply_values(study.model, leaves, p, derived)
        edited = mstmm.load(_edited(tmp_path, f"p{p}", inner_kz=4e5 * kz, sensor_mass=m,
                                    inner_ratio=zeta, outer_k=outer_kz)).spec
        inner = 2 * zeta * 4e5 * kz * np.sqrt(m / (4 * 4e5 * kz))
        outer = 2 * 0.06 * outer_kz * np.sqrt((2.4 + m) / (4 * outer_kz))
        for a, b in zip(point.joints, edited.joints):
            for ma, mb in zip(a.mounts, b.mounts):
                assert_allclose(ma.damping, mb.damping, rtol=1e-12)
                assert_allclose(ma.damping_ratio, mb.damping_ratio, rtol=1e-15)
        assert_allclose([mt.damping[2] for mt in point.joints[1].mounts], inner, rtol=1e-12)
        assert_allclose([mt.damping[2] for mt in point.joints[0].mounts], outer, rtol=1e-12)
    result = study.run(workers=1)
    for p in (0, 5):
        kz, m, zeta, outer_kz = study.design[p]
        expected = _peak_newton_euler(mstmm.load(tmp_path / f"p{p}.toml").spec)
        assert_allclose(result.peak_transmissibility.values[p], expected, rtol=1e-6)


def test_positions_and_inertia_move_the_rotational_damping(tmp_path):
    """An offset of the mount positions and a change of inertia change the rocking loads
    (6-value mounts are not needed: the yaw load is read through Izz about the mean mount
    position); the point's model equals the edited file's."""
    study = _study(tmp_path, """
        [[parameters]]
        name = "dx"
        path = "joints.inner.mounts[*].at[0]"
        mode = "offset"
        values = ["-4 mm", "5 mm"]
        [[parameters]]
        name = "izz"
        path = "bodies.sensor.inertia[2][2]"
        mode = "scale"
        values = [0.5, 1.5]
    """)
    leaves = resolve_leaves(study.model, study.parameters, study.design)
    derived = ratio_damping(study.model, leaves)
    # The sensor's inertia is carried by both groups; the inner positions move only theirs.
    assert set(derived) == {(j, k) for j in ("inner", "outer") for k in range(4)}
    positions = {key: v for key, v in leaves.items() if key[0] == "mount"}
    assert set(ratio_damping(study.model, positions)) == {("inner", k) for k in range(4)}
    for p, (dx, izz) in enumerate(study.design):
        point = apply_values(study.model, leaves, p, derived)
        edited = mstmm.load(_edited(tmp_path, f"p{p}", inner_dx=dx,
                                    sensor_izz=12e-4 * izz)).spec
        for a, b in zip(point.joints, edited.joints):
            assert_allclose(a.reference, b.reference, rtol=1e-12, atol=1e-15)
            for ma, mb in zip(a.mounts, b.mounts):
                assert_allclose(ma.damping, mb.damping, rtol=1e-12)
    result = study.run(workers=1)
    expected = _peak_newton_euler(mstmm.load(tmp_path / "p3.toml").spec)
    assert_allclose(result.peak_transmissibility.values[3], expected, rtol=1e-6)


def test_damping_of_a_ratio_mount_is_refused_with_the_ratio_path(tmp_path):
    with pytest.raises(mstmm.ModelError, match="damping_ratio") as exc:
        _study(tmp_path, """
            [[parameters]]
            path = "joints.inner.mounts[*].damping[2]"
            mode = "scale"
            values = [0.5, 2.0]
        """)
    assert exc.value.path == "parameters[0].path"
    assert "'joints.inner.mounts[*].damping_ratio[2]'" in str(exc.value)


def test_ratio_of_a_damping_mount_is_refused(tmp_path):
    with pytest.raises(mstmm.ModelError, match="gives damping") as exc:
        Study.from_dict({"model": str(mstmm.example_path()), "parameters": [
            {"path": "joints.platform_isolators.mounts[0].damping_ratio", "mode": "scale",
             "values": [1.0]}], "metrics": [{"kind": "natural_frequencies", "first": 1}]})
    assert exc.value.path == "parameters[0].path"


def test_negative_or_infinite_ratio_is_refused_before_anything_runs(tmp_path):
    for values, message, path in (("[-0.01]", "negative", "parameters[0]"),
                                  ("[inf]", "finite", "parameters[0].values[0]")):
        with pytest.raises(mstmm.ModelError, match=message) as exc:
            _study(tmp_path, f"""
                [[parameters]]
                path = "joints.inner.mounts[*].damping_ratio"
                values = {values}
            """)
        assert exc.value.path == path

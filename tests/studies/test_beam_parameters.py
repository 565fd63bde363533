"""Study parameters on beams (``beams.NAME.FIELD``) against closed forms and edited files.

The first bending frequency of a cantilever, ω₁ = β₁² √(E I / (ρ A L⁴)) with β₁ the first
root of 1 + cos β cosh β = 0 (found here by brentq), scales as √E and, for a rectangle
bending across its height h (I/A = h²/12), as h.
"""

import json

import numpy as np
import pytest
import xarray as xr
from scipy.optimize import brentq
from typer.testing import CliRunner

from mstmm.cli import app
from mstmm.errors import ModelError
from mstmm.model.schema import parse_model
from mstmm.studies import Study
from mstmm.studies.derived import ratio_damping
from mstmm.studies.parameters import Parameter, apply_values, resolve_leaves

LENGTH, WIDTH, HEIGHT, RHO = 0.08, 0.012, 0.002, 2700.0
BETA1 = brentq(lambda b: 1 + np.cos(b) * np.cosh(b), 1.0, 3.0, xtol=1e-15)

MODEL = f"""
title = "cantilever bracket"
[bodies]
[beams.bracket]
connects = ["base", "free"]
from = [0, 0, 0]
to = ["{LENGTH * 1e3:g} mm", 0, 0]
E = "70 GPa"
nu = 0.33
density = "{RHO:g} kg/m^3"
section = {{shape = "rectangle", width = "{WIDTH * 1e3:g} mm", height = "{HEIGHT * 1e3:g} mm"}}
"""


def first_bending_hz(E, h):
    """Closed form: the cantilever's first bending frequency across its height h."""
    return BETA1**2 / LENGTH**2 * np.sqrt(E * h**2 / (12 * RHO)) / (2 * np.pi)


@pytest.fixture
def model_file(tmp_path):
    path = tmp_path / "bracket.toml"
    path.write_text(MODEL)
    return path


def _study(model_file, path, values, first=1):
    return Study.from_dict({"model": str(model_file),
                            "parameters": [{"name": "p", "path": path, "values": values}],
                            "metrics": [{"kind": "natural_frequencies", "first": first}]})


def test_a_sweep_of_E_follows_the_square_root_scaling(model_file):
    moduli = [40e9, 70e9, 120e9]
    result = _study(model_file, "beams.bracket.E", moduli).run(workers=1)
    hz = result["natural_frequency_hz"].values[:, 0]
    np.testing.assert_allclose(hz, first_bending_hz(np.array(moduli), HEIGHT), rtol=1e-9)
    np.testing.assert_allclose(hz / hz[1], np.sqrt(np.array(moduli) / 70e9), rtol=1e-9)
    assert result["p"].attrs["units"] == "Pa"


def test_a_sweep_of_the_section_height_follows_the_thickness(model_file):
    heights = [1.5e-3, 2e-3, 3e-3]
    result = _study(model_file, "beams.bracket.section.height", heights).run(workers=1)
    hz = result["natural_frequency_hz"].values[:, 0]
    np.testing.assert_allclose(hz, first_bending_hz(70e9, np.array(heights)), rtol=1e-9)


def test_a_point_equals_the_edited_model_file(model_file):
    # G follows E where the file gives nu; a size recomputes area, Iy, Iz and J; an end
    # point moves the beam (its section keeps its local y)
    spec = parse_model_file(model_file)
    cases = [("beams.bracket.E", 1e11, {"E": "100 GPa"}),
             ("beams.bracket.nu", 0.3, {"nu": 0.3}),
             ("beams.bracket.section.width", 0.01, {"section": {
                 "shape": "rectangle", "width": "10 mm", "height": "2 mm"}}),
             ("beams.bracket.from[1]", 0.01, {"from": [0, "10 mm", 0]}),
             ("beams.bracket.density", 7800.0, {"density": "7800 kg/m^3"}),
             ("beams.bracket.loss_factor", 0.01, {"loss_factor": 0.01})]
    for path, value, edit in cases:
        parameter = Parameter("p", path).resolve(spec, "parameters[0]")
        moved = apply_values(spec, resolve_leaves(spec, [parameter], np.array([[value]])), 0)
        text = MODEL
        edited = parse_model_text(text, edit)
        for field in ("E", "G", "density", "area", "Iy", "Iz", "J", "loss_factor"):
            assert getattr(moved.beams[0], field) == pytest.approx(
                getattr(edited.beams[0], field), rel=1e-15), (path, field)
        np.testing.assert_allclose(moved.beams[0].start, edited.beams[0].start, rtol=0, atol=0)
        np.testing.assert_allclose(moved.beams[0].axes, edited.beams[0].axes, atol=1e-15)


def test_explicit_section_values_and_G_stay_as_given(model_file):
    spec = parse_model_text(MODEL, {"G": "25 GPa", "nu": None, "area": "30 mm^2"})
    parameter = Parameter("p", "beams.bracket.section.height").resolve(spec, "parameters[0]")
    moved = apply_values(spec, resolve_leaves(spec, [parameter], np.array([[0.003]])), 0)
    assert moved.beams[0].area == spec.beams[0].area        # given beside the helper
    assert moved.beams[0].Iy == pytest.approx(WIDTH * 0.003**3 / 12, rel=1e-15)
    parameter = Parameter("p", "beams.bracket.E").resolve(spec, "parameters[0]")
    moved = apply_values(spec, resolve_leaves(spec, [parameter], np.array([[1e11]])), 0)
    assert moved.beams[0].G == spec.beams[0].G == 25e9       # G given: it stays


@pytest.mark.parametrize("path, message", [
    ("beams.arm.E", "unknown beam 'arm'"),
    ("beams.bracket.stiffness", "a beam parameter is one of"),
    ("beams.bracket.section.diameter", "its rectangle has width, height"),
    ("beams.bracket.area", "takes area from its rectangle section"),
    ("beams.bracket.E[0]", "E takes no index"),
    ("beams.bracket.from[3]", "index [3]"),
])
def test_bad_beam_paths_are_one_line_errors_naming_the_key(model_file, path, message):
    spec = parse_model_file(model_file)
    with pytest.raises(ModelError) as caught:
        Parameter("p", path).resolve(spec, "parameters[0]")
    assert message in str(caught.value) and "\n" not in str(caught.value)
    assert caught.value.path == "parameters[0].path" and path in str(caught.value)


@pytest.mark.parametrize("path, value, message", [
    ("beams.bracket.E", -1.0, "beams.bracket.E non-positive"),
    ("beams.bracket.nu", 0.6, "beams.bracket.nu outside (-1, 0.5) at 1 of 1 points (point 0: 0.6);"),
    ("beams.bracket.loss_factor", 1.5, "outside [0, 1)"),
    ("beams.bracket.from[0]", LENGTH, "from and to the same point"),
])
def test_impossible_values_are_refused_before_anything_runs(model_file, path, value,
                                                            message):
    spec = parse_model_file(model_file)
    parameter = Parameter("p", path).resolve(spec, "parameters[0]")
    with pytest.raises(ModelError) as caught:
        resolve_leaves(spec, [parameter], np.array([[value]]), ["parameters[0]"])
    assert message in str(caught.value) and "\n" not in str(caught.value)
    assert caught.value.path == "parameters[0]"


def test_a_free_end_and_a_beam_given_G_refuse_their_keys(model_file):
    spec = parse_model_file(model_file)
    with pytest.raises(ModelError, match="that end is free"):
        Parameter("p", "beams.bracket.to[0]").resolve(spec, "parameters[0]")
    Parameter("p", "beams.bracket.from[0]").resolve(spec, "parameters[0]")   # the base end
    with pytest.raises(ModelError, match="gives G, not nu"):
        Parameter("p", "beams.bracket.nu").resolve(parse_model_text(
            MODEL, {"G": "26 GPa", "nu": None}), "parameters[0]")


def test_the_cli_sweep_of_a_beam_modulus(model_file, tmp_path):
    study = tmp_path / "study.toml"
    study.write_text(f"""
model = "{model_file.name}"
[[parameters]]
name = "modulus"
path = "beams.bracket.E"
mode = "scale"
values = [0.5, 1.0, 2.0]
[[metrics]]
kind = "natural_frequencies"
first = 1
""")
    out = tmp_path / "out.nc"
    result = CliRunner().invoke(app, ["sweep", str(study), "-o", str(out), "--workers", "1",
                                      "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["failed_points"] == 0
    with xr.open_dataset(out) as data:
        hz = data["natural_frequency_hz"].values[:, 0]
    np.testing.assert_allclose(hz, first_bending_hz(70e9 * np.array([0.5, 1.0, 2.0]), HEIGHT),
                               rtol=1e-9)
    bad = tmp_path / "bad.toml"
    bad.write_text(study.read_text().replace("beams.bracket.E", "beams.bracket.Youngs"))
    result = CliRunner().invoke(app, ["sweep", str(bad), "-o", str(tmp_path / "b.nc"),
                                      "--workers", "1"])
    assert result.exit_code != 0
    assert "parameters[0].path" in result.output and "beams.bracket.Youngs" in result.output


# -- helpers -----------------------------------------------------------------------------

def parse_model_file(path):
    return parse_model_text(path.read_text(), {})


def parse_model_text(text, edit):
    """The model of ``text`` with the beam's keys in ``edit`` replaced (None: removed)."""
    import tomllib
    data = tomllib.loads(text)
    beam = data["beams"]["bracket"]
    for key, value in edit.items():
        if value is None:
            beam.pop(key, None)
        else:
            beam[key] = value
    return parse_model(data)


def test_a_timoshenko_tube_keeps_cowpers_shear_coefficient_for_its_new_sizes(model_file):
    # Cowper's κ of a tube depends on the diameter ratio and ν: a study point that moves
    # the inner diameter or ν equals the edited file; a given κ is a parameter of its own
    tube = {"shape": "tube", "outer_diameter": "10 mm", "inner_diameter": "6 mm"}
    text = model_file.read_text().replace(
        'section = {shape = "rectangle", width = "12 mm", height = "2 mm"}',
        'theory = "timoshenko"\n'
        'section = {shape = "tube", outer_diameter = "10 mm", inner_diameter = "6 mm"}')
    spec = parse_model_text(text, {})
    for path, value, edit in (
            ("beams.bracket.section.inner_diameter", 0.008,
             {"section": {**tube, "inner_diameter": "8 mm"}}),
            ("beams.bracket.nu", 0.25, {"nu": 0.25})):
        parameter = Parameter("p", path).resolve(spec, "parameters[0]")
        moved = apply_values(spec, resolve_leaves(spec, [parameter], np.array([[value]])), 0)
        edited = parse_model_text(text, edit)
        assert moved.beams[0].shear_coefficient == pytest.approx(
            edited.beams[0].shear_coefficient, rel=1e-15)
        assert moved.beams[0].shear_coefficient != spec.beams[0].shear_coefficient
    parameter = Parameter("p", "beams.bracket.shear_coefficient").resolve(spec, "p")
    moved = apply_values(spec, resolve_leaves(spec, [parameter], np.array([[0.7]])), 0)
    assert moved.beams[0].shear_coefficient == 0.7
    with pytest.raises(ModelError, match="Euler–Bernoulli, which has no shear coefficient"):
        Parameter("p", "beams.bracket.shear_coefficient").resolve(
            parse_model_file(model_file), "p")


def test_ratio_damping_follows_a_moved_beams_mass():
    # isolators with damping_ratio carry the platform, the bracket and the IMU on it: a
    # study point that makes the bracket heavier or longer derives their damping as the
    # edited file does
    import tomllib
    text = """
[bodies.platform]
mass = 1.2
centroid = [0, 0, 0]
inertia = [2e-3, 2e-3, 3.5e-3]
[bodies.imu]
mass = 0.25
centroid = [0, 0, 0.09]
inertia = [6.67e-5, 6.67e-5, 6.67e-5]
[joints.isolators]
connects = ["platform", "base"]
mounts = [{at = [0.06, 0.06, -0.02], stiffness = [1e5, 1e5, 2e5], damping_ratio = 0.05},
          {at = [-0.06, 0.06, -0.02], stiffness = [1e5, 1e5, 2e5], damping_ratio = 0.05},
          {at = [0.06, -0.06, -0.02], stiffness = [1e5, 1e5, 2e5], damping_ratio = 0.05}]
[beams.bracket]
connects = ["platform", "imu"]
from = [0, 0, 0.01]
to = [0, 0, 0.09]
E = 7e10
nu = 0.33
density = 2700.0
y_axis = [1, 0, 0]
section = {shape = "rectangle", width = 0.02, height = 0.02}
"""
    spec = parse_model(tomllib.loads(text))
    for path, value, edit in (("beams.bracket.density", 7800.0, {"density": 7800.0}),
                              ("beams.bracket.section.width", 0.03, {"section": {
                                  "shape": "rectangle", "width": 0.03, "height": 0.02}}),
                              ("beams.bracket.from[0]", 0.02, {"from": [0.02, 0, 0.01]})):
        parameter = Parameter("p", path).resolve(spec, "parameters[0]")
        leaves = resolve_leaves(spec, [parameter], np.array([[value]]))
        moved = apply_values(spec, leaves, 0, ratio_damping(spec, leaves))
        data = tomllib.loads(text)
        data["beams"]["bracket"].update(edit)
        edited = parse_model(data)
        for a, b in zip(moved.joints[0].mounts, edited.joints[0].mounts):
            np.testing.assert_allclose(a.damping, b.damping, rtol=1e-13, err_msg=path)
        assert not np.allclose(moved.joints[0].mounts[0].damping,
                               spec.joints[0].mounts[0].damping, rtol=1e-6)

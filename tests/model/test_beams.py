"""[beams.NAME] in model files: units, shape helpers, axes, and one-line errors."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from mstmm.errors import ModelError
from mstmm.model.schema import parse_model

BODY = {"mass": 0.2, "centroid": [0.1, 0, 0], "inertia": [1e-4, 1e-4, 1e-4]}


def _model(**beam):
    table = {"connects": ["base", "imu"], "from": [0, 0, 0], "to": ["100 mm", 0, 0],
             "E": "70 GPa", "G": "26 GPa", "density": "2700 kg/m^3", "area": "48 mm^2",
             "Iy": "64 mm^4", "Iz": "576 mm^4", "J": "200 mm^4"}
    table.update(beam)
    table = {k: v for k, v in table.items() if v is not None}
    return {"bodies": {"imu": BODY}, "beams": {"bracket": table}}


def test_units_and_values():
    beam, = parse_model(_model()).beams
    assert (beam.E, beam.G, beam.density) == (70e9, 26e9, 2700.0)
    assert_allclose([beam.area, beam.Iy, beam.Iz, beam.J], [48e-6, 64e-12, 576e-12, 200e-12])
    assert_allclose(beam.end, [0.1, 0, 0])
    assert beam.connects == ("base", "imu") and beam.free == (False, False)
    # default axes: x along the beam, y = global z × x
    assert_allclose(beam.axes, [[1, 0, 0], [0, 1, 0], [0, 0, 1]], atol=1e-15)


def test_nu_instead_of_g_and_the_shape_helpers():
    beam, = parse_model(_model(G=None, nu=0.25)).beams
    assert beam.G == pytest.approx(70e9 / 2.5, rel=1e-15)
    circle = dict(area=None, Iy=None, Iz=None, J=None,
                  section={"shape": "circle", "diameter": "10 mm"})
    beam, = parse_model(_model(**circle)).beams
    d = 0.01
    assert_allclose([beam.area, beam.Iy, beam.Iz, beam.J],
                    [np.pi * d**2 / 4, np.pi * d**4 / 64, np.pi * d**4 / 64, np.pi * d**4 / 32])
    tube = dict(circle, section={"shape": "tube", "outer_diameter": "10 mm",
                                 "inner_diameter": "8 mm"})
    beam, = parse_model(_model(**tube)).beams
    assert beam.J == pytest.approx(np.pi * (1e-2**4 - 8e-3**4) / 32, rel=1e-14)
    rect = dict(circle, section={"shape": "rectangle", "width": "12 mm", "height": "4 mm"},
                J="100 mm^4")   # an explicit value replaces the helper's
    beam, = parse_model(_model(**rect)).beams
    assert_allclose([beam.area, beam.Iy, beam.Iz, beam.J],
                    [48e-6, 0.012 * 0.004**3 / 12, 0.004 * 0.012**3 / 12, 100e-12])
    # Saint-Venant's exact series for a rectangle a x b (b ≤ a), against Roark's fit
    for a, b in ((1.0, 1.0), (3.0, 1.0), (1.0, 10.0)):
        long, short = max(a, b), min(a, b)
        n = np.arange(1, 200, 2)
        exact = long * short**3 / 3 * (1 - 192 / np.pi**5 * short / long
                                       * np.sum(np.tanh(n * np.pi * long / (2 * short)) / n**5))
        shape = dict(circle, section={"shape": "rectangle", "width": a, "height": b})
        assert parse_model(_model(**shape)).beams[0].J == pytest.approx(exact, rel=5e-3)


def test_timoshenko_shear_coefficient_given_or_cowpers():
    beam, = parse_model(_model(theory="timoshenko", shear_coefficient=0.8)).beams
    assert (beam.theory, beam.shear_coefficient) == ("timoshenko", 0.8)
    assert parse_model(_model()).beams[0].shear_coefficient is None
    # Cowper (1966), written out with ν = E/(2G) − 1 = 0.346
    nu = 70 / 52 - 1
    for section, expected in (
            ({"shape": "rectangle", "width": "12 mm", "height": "4 mm"},
             10 * (1 + nu) / (12 + 11 * nu)),
            ({"shape": "circle", "diameter": "6 mm"}, 6 * (1 + nu) / (7 + 6 * nu)),
            ({"shape": "tube", "outer_diameter": "10 mm", "inner_diameter": "8 mm"},
             6 * (1 + nu) * 1.64**2 / ((7 + 6 * nu) * 1.64**2 + (20 + 12 * nu) * 0.64))):
        beam, = parse_model(_model(theory="timoshenko", area=None, Iy=None, Iz=None, J=None,
                                   section=section)).beams
        assert beam.shear_coefficient == pytest.approx(expected, rel=1e-14)


def test_y_axis_is_projected_and_free_ends_are_massless_nodes():
    spec = parse_model(_model(to=[0.1, 0.1, 0], y_axis=[0, 0, 1], connects=["imu", "free"]))
    beam, = spec.beams
    assert_allclose(beam.axes[1], [0, 0, 1], atol=1e-15)
    assert_allclose(beam.axes[2], np.cross(beam.axes[0], beam.axes[1]))
    assert beam.connects == ("imu", "bracket:to") and beam.free == (False, True)
    node = spec.bodies["bracket:to"]
    assert node.mass == 0 and not node.inertia.any()
    assert_allclose(node.centroid, [0.1, 0.1, 0])


@pytest.mark.parametrize("change, path, words", [
    (dict(E="70 N"), "beams.bracket.E", "pressure"),
    (dict(E=-1.0), "beams.bracket.E", "positive"),
    (dict(nu=0.3), "beams.bracket", "G or Poisson's ratio nu, not both"),
    (dict(G=None), "beams.bracket", "nu (one of them)"),
    (dict(G=None, nu=0.7), "beams.bracket.nu", "(-1, 0.5)"),
    (dict(J=None), "beams.bracket", "missing section property J"),
    (dict(section={"shape": "hexagon"}), "beams.bracket.section.shape", "rectangle"),
    (dict(section={"shape": "rectangle", "width": "12 mm"}), "beams.bracket.section.height",
     'section = {shape = "rectangle", width = "12 mm", height = "5 mm"}'),
    (dict(section={"shape": "tube", "outer_diameter": 1, "inner_diameter": 2}),
     "beams.bracket.section.inner_diameter", "smaller"),
    (dict(connects=["base", "imuu"]), "beams.bracket.connects[1]", "did you mean 'imu'"),
    (dict(connects=["free", "free"]), "beams.bracket.connects", "two free ends"),
    (dict(connects=["base", "base"]), "beams.bracket.connects", "both ends on the base"),
    (dict(to=[0, 0, 0]), "beams.bracket.to", "positive length"),
    (dict(y_axis=[2, 0, 0]), "beams.bracket.y_axis", "parallel"),
    (dict(theory="bernoulli"), "beams.bracket.theory", "euler-bernoulli"),
    (dict(theory="timoshenko"), "beams.bracket", "needs the section's shear_coefficient"),
    (dict(theory="timoshenko", shear_coefficient=2.0), "beams.bracket.shear_coefficient",
     "(0, 1.5]"),
    (dict(shear_coefficient=0.85), "beams.bracket.shear_coefficient", "timoshenko\" only"),
    (dict(colour="red"), "beams.bracket.colour", "unknown key"),
    (dict(Iy="64 mm^3"), "beams.bracket.Iy", "second moment"),
])
def test_errors_name_the_key_path(change, path, words):
    with pytest.raises(ModelError) as info:
        parse_model(_model(**change))
    message = str(info.value)
    assert message.startswith(path + ":") and words in message and "\n" not in message


def test_a_model_of_beams_needs_no_joints_and_no_bodies():
    data = {"bodies": {}, "beams": {"arm": {
        "connects": ["base", "free"], "from": [0, 0, 0], "to": [0.3, 0, 0], "E": 7e10,
        "nu": 0.3, "density": 2700, "section": {"shape": "circle", "diameter": "6 mm"}}}}
    spec = parse_model(data)
    assert list(spec.bodies) == ["arm:to"] and spec.joints == ()
    del data["bodies"]                      # (nor the [bodies] table: a new-user trial)
    assert list(parse_model(data).bodies) == ["arm:to"]
    with pytest.raises(ModelError, match="missing key 'joints'"):
        parse_model({"bodies": {"imu": BODY}})


def test_a_timoshenko_beam_built_in_python_needs_its_shear_coefficient():
    import dataclasses

    from mstmm.elements.beam import BeamElement
    beam, = parse_model(_model()).beams
    with pytest.raises(ModelError, match="beams.bracket.shear_coefficient: a Timoshenko"):
        BeamElement(dataclasses.replace(beam, theory="timoshenko"))

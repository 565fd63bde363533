import pytest

from mstmm.errors import ModelError
from mstmm.units import to_si


@pytest.mark.parametrize("text, dimension, si", [
    ("250 N/mm", "stiffness", 250e3), ("12 kg*cm^2", "inertia", 12e-4), ("0.2 mm", "length", 2e-4),
    ("5 g", "acceleration", 5 * 9.80665), ("40 N*m/rad", "rotational_stiffness", 40.0),
    ("20 ms", "time", 0.02), ("3 N*s/mm", "damping", 3e3), ("500 gram", "mass", 0.5),
])
def test_units_convert_to_si(text, dimension, si):
    assert to_si(text, dimension) == pytest.approx(si, rel=1e-15)


def test_wrong_dimension_is_named():
    with pytest.raises(ModelError, match=r"x\.y: '250 N' has dimension .* needs"):
        to_si("250 N", "stiffness", "x.y")


def test_booleans_are_not_numbers():
    with pytest.raises(ModelError, match="boolean"):
        to_si(True, "mass")

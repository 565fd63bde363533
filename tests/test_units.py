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


# -- issue 10: units read by meaning, bounded, g by dimension -------------------------------

import time  # noqa: E402

import numpy as np  # noqa: E402

import mstmm  # noqa: E402
from mstmm.units import (  # noqa: E402
    G_RULE, MAX_MAGNITUDE, STANDARD_GRAVITY, parse_quantity, quantity_unit, unit_suffix)


@pytest.mark.parametrize("text", ["10**10**10 kg", "10 kg**10**10", "1 kg^(10**10)",
                                  "9" * 120 + " kg", "1 m" + "*m" * 60])
def test_hostile_unit_strings_fail_fast(text):
    start = time.perf_counter()
    with pytest.raises(ModelError, match=r"bodies\.b\.mass: "):
        to_si(text, "mass", "bodies.b.mass")
    assert time.perf_counter() - start < 0.5  # generous: a tower would never return


def test_hostile_unit_string_in_a_model_is_a_model_error():
    data = {"bodies": {"b": {"mass": "10**10**10 kg", "centroid": [0, 0, 0],
                             "inertia": [1, 1, 1]}},
            "joints": {"s": {"connects": ["base", "b"], "at": [0, 0, 0], "stiffness": [1e4] * 6}}}
    with pytest.raises(ModelError, match=r"bodies\.b\.mass: cannot read '10\*\*10\*\*10 kg'"):
        mstmm.Model.from_dict(data)


@pytest.mark.parametrize("value, fragment", [
    (float("inf"), "not a finite number"), (float("nan"), "not a finite number"),
    ("1e999 kg", "out of range"), ("inf kg", "not a finite number"),
    (10**400, "far out of range"), (int("9" * 400), "far out of range"),
    (1e300, "out of range: values must be at most 1e\\+15"),
    ("1e300 kg", "out of range"), ("2e15 kg", "out of range")])
def test_non_finite_and_huge_values_are_refused_with_the_bound(value, fragment):
    with pytest.raises(ModelError, match=r"bodies\.b\.mass: .*" + fragment):
        to_si(value, "mass", "bodies.b.mass")


def test_the_bound_itself_is_accepted():
    assert to_si(MAX_MAGNITUDE, "stiffness") == 1e15
    assert to_si("1e12 kg", "mass") == 1e12


@pytest.mark.parametrize("text, dimension, si", [
    ("3012.5 g", "mass", 3.0125), ("12 g*cm^2", "inertia", 12e-7), ("5 g", "acceleration",
                                                                    5 * STANDARD_GRAVITY),
    ("2 g0", "acceleration", 2 * STANDARD_GRAVITY), ("9.81 m/s^2", "acceleration", 9.81),
    ("3 gram", "mass", 3e-3), ("250 g/mm", "damping", None), ("3 N s/mm", "damping", 3e3),
    ("200 1/s", "frequency", 200.0), ("5 m s^-2", "acceleration", 5.0), ("3 %", "dimensionless",
                                                                          0.03)])
def test_g_is_resolved_by_the_expected_dimension(text, dimension, si):
    if si is None:  # g/mm as a damping: no reading of g gives kg/s, so it is refused
        with pytest.raises(ModelError, match="reading g as gram"):
            to_si(text, dimension)
        return
    assert to_si(text, dimension) == pytest.approx(si, rel=1e-15)


def test_a_model_in_grams_is_read_as_grams():
    data = {"bodies": {"b": {"mass": "3012.5 g", "centroid": [0, 0, 0],
                             "inertia": ["30 g*cm^2", "40 g*cm^2", "50 g*cm^2"]}},
            "joints": {"s": {"connects": ["base", "b"], "at": [0, 0, 0], "stiffness": [1e4] * 6}}}
    body = mstmm.Model.from_dict(data).spec.bodies["b"]
    assert body.mass == 3.0125
    assert body.inertia[2, 2] == pytest.approx(50e-7, rel=1e-15)


def test_an_unresolvable_g_states_the_rule():
    with pytest.raises(ModelError, match="a lone 'g' is the gram where a mass") as info:
        to_si("5 g", "length", "joints.j.at[0]")
    assert G_RULE in str(info.value)


def test_a_unitless_string_needs_units_except_when_dimensionless():
    with pytest.raises(ModelError, match="'3' has no units; write them, e.g. '12 kg'"):
        to_si("3", "mass")
    assert to_si("0.25", "dimensionless") == 0.25


@pytest.mark.parametrize("text, si, dimension", [
    ("5 g", 5 * STANDARD_GRAVITY, "acceleration"), ("0.2 mm", 2e-4, "length"),
    ("2 g0", 2 * STANDARD_GRAVITY, "acceleration"), ("0 mm", 0.0, "length")])
def test_parse_quantity_returns_the_matching_dimension(text, si, dimension):
    value, matched = parse_quantity(text, ("length", "acceleration"), "--amplitude")
    assert matched == dimension
    assert value == pytest.approx(si, rel=1e-15)


@pytest.mark.parametrize("text, fragment", [
    ("2", "'2' has no units; write the units, e.g. '25 mm' or '5 g'"),
    ("-5 g", "is negative"), ("nan g", "not a finite number"), ("inf mm", "not a finite"),
    ("1e999 mm", "out of range"), ("5 s", "has dimension"), ("10**10**10 mm", "too large")])
def test_parse_quantity_refuses(text, fragment):
    with pytest.raises(ModelError, match=r"^--amplitude: .*" + fragment):
        parse_quantity(text, ("length", "acceleration"), "--amplitude")


def test_parse_quantity_refuses_a_g_that_is_both_mass_and_acceleration():
    with pytest.raises(ModelError, match=r"'5 g' is ambiguous here, a mass \(g read as gram\) "
                                         r"or an acceleration "):
        parse_quantity("5 g", ("mass", "acceleration"), "--x")


def test_parse_quantity_refuses_a_number():
    with pytest.raises(ModelError, match="expected a quantity with units"):
        parse_quantity(2.0, ("length",), "--amplitude")


@pytest.mark.parametrize("rotation, quantity, unit", [
    (False, "displacement", "m"), (False, "velocity", "m/s"), (False, "acceleration", "g"),
    (True, "displacement", "rad"), (True, "velocity", "rad/s"), (True, "acceleration", "rad/s^2"),
    (False, "force", "N"), (True, "force", "N*m")])
def test_quantity_unit(rotation, quantity, unit):
    assert quantity_unit(rotation, quantity) == unit


def test_quantity_unit_refuses_unknown():
    with pytest.raises(mstmm.errors.SelectionError, match="unknown quantity 'jerk'"):
        quantity_unit(False, "jerk")


@pytest.mark.parametrize("unit, suffix", [
    ("g", "g"), ("m", "m"), ("rad/s^2", "rad_per_s2"), ("m/s", "m_per_s"),
    ("(m/s^2)/m", "m_per_s2_per_m"), ("g^2/Hz", "g2_per_hz"), ("deg/h", "deg_per_h"),
    ("N*m", "N_m"), ("", ""), ("1", "ratio")])
def test_unit_suffix(unit, suffix):
    assert unit_suffix(unit) == suffix


def test_a_middle_dot_multiplies():
    assert to_si("3 N·s/mm", "damping") == 3e3


@pytest.mark.parametrize("text, si, dimension", [
    ("0.01 rad", 0.01, "angle"), ("0.5 deg", 0.5 * np.pi / 180, "angle"),
    ("50 rad/s^2", 50.0, "angular_acceleration"), ("2 mrad", 2e-3, "angle")])
def test_rotational_amplitudes(text, si, dimension):
    value, matched = parse_quantity(text, ("angle", "angular_acceleration"), "--amplitude")
    assert (matched, value) == (dimension, pytest.approx(si, rel=1e-15))


@pytest.mark.parametrize("text, fragment", [
    ("5 g", "has dimension"), ("0.2 mm", "has dimension"), ("5 %", "is not an angle")])
def test_translational_amplitudes_on_a_rotation_are_refused(text, fragment):
    with pytest.raises(ModelError, match=fragment):
        parse_quantity(text, ("angle", "angular_acceleration"), "--amplitude")


@pytest.mark.parametrize("text", ["6.283 rad/s", "60 rpm", "1 cycle/s"])
def test_an_angular_frequency_is_not_a_frequency_in_hz(text):
    with pytest.raises(ModelError, match="is an angular frequency; give a frequency in Hz"):
        to_si(text, "frequency", "tables.frequency_hz[0]")
    assert to_si("1.5 kHz", "frequency") == 1500.0


@pytest.mark.parametrize("text", ["2 kg*", "2 *kg", "2 kg**", "2 kg//m", "2 (kg*)", "2 ()",
                                  "2 kg^", "2 ((kg)", "2 kg)("])
def test_malformed_unit_expressions_are_model_errors(text):
    with pytest.raises(ModelError, match=r"bodies\.b\.mass: cannot read"):
        to_si(text, "mass", "bodies.b.mass")


def _fresh_cache(monkeypatch, value):
    from mstmm.units import pint_cache
    monkeypatch.setenv(pint_cache.CACHE_ENV, value)
    pint_cache._disk_cache.cache_clear()
    pint_cache.unit_answer.cache_clear()
    return pint_cache


def test_the_unit_cache_is_where_the_environment_says_and_holds_the_answers(monkeypatch,
                                                                             tmp_path):
    import json
    target = tmp_path / "sub" / "units.json"
    cache = _fresh_cache(monkeypatch, str(target))
    assert cache.cache_path() == target
    assert to_si("3 N*s/mm", "damping") == pytest.approx(3000.0, rel=1e-15)
    stored = json.loads(target.read_text())
    factor, dimensionality, radians = stored["N * s / mm"]
    assert (factor, radians) == (1000.0, 0.0) and "[mass]" in dimensionality
    # a second process-like start reads the answer from disk, without pint's registry
    cache._disk_cache.cache_clear()
    cache.unit_answer.cache_clear()
    cache.unit_registry.cache_clear()
    assert to_si("3 N*s/mm", "damping") == pytest.approx(3000.0, rel=1e-15)
    assert cache.unit_registry.cache_info().currsize == 0


@pytest.mark.parametrize("off", ["off", "0", ""])
def test_the_unit_cache_can_be_turned_off(monkeypatch, tmp_path, off):
    cache = _fresh_cache(monkeypatch, off)
    assert cache.cache_path() is None
    assert to_si("2 mm", "length") == pytest.approx(2e-3, rel=1e-15)
    assert not list(tmp_path.iterdir())


def test_a_corrupt_or_foreign_unit_cache_is_ignored(monkeypatch, tmp_path):
    target = tmp_path / "units.json"
    target.write_text('{"millimeter": [5.0, "[length]", 0.0], "x": "junk"')   # truncated
    _fresh_cache(monkeypatch, str(target))
    assert to_si("2 mm", "length") == pytest.approx(2e-3, rel=1e-15)


def test_the_default_unit_cache_is_keyed_by_pint_its_definitions_and_the_code(monkeypatch):
    monkeypatch.delenv("MSTMM_UNIT_CACHE")
    from mstmm.units import pint_cache
    key = pint_cache._cache_key()
    assert pint_cache.cache_path().name == f"units-{key}.json"
    import hashlib
    import importlib.metadata
    import importlib.util
    from pathlib import Path
    digest = hashlib.sha256(importlib.metadata.version("pint").encode())
    digest.update((Path(importlib.util.find_spec("pint").origin).parent
                   / "default_en.txt").read_bytes())
    digest.update(Path(pint_cache.__file__).read_bytes())
    assert key == digest.hexdigest()[:16]


def test_every_dimension_names_its_si_unit():
    """Messages print SI values with SI_UNITS: one of each is 1 in SI (pint's reading)."""
    from mstmm.units.constants import DIMENSIONS, SI_UNITS
    assert set(SI_UNITS) == set(DIMENSIONS)
    for dimension, unit in SI_UNITS.items():
        if unit:
            assert to_si(f"1 {unit}", dimension) == pytest.approx(1.0, rel=1e-15), dimension

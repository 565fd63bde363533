"""The model writer round-trips everything a mount can declare (issue 19): temperature
tables (1-D and 2-D with frequency, ``hold``), ``reference_temperature``, frequency tables,
``damping_ratio``, travel and oriented mounts (``axes``, ``axis``).

Load -> write -> load must give the same model, compared field by field with exact
equality.  The one exception is an oriented mount's axes: reading ``axes`` projects the
rows onto the nearest rotation (polar decomposition, :mod:`mstmm.model.orientation`), which
re-rounds an already orthonormal matrix by a few ulps, so they are compared to 1e-15; and
the damping derived from a ``damping_ratio`` depends on the group's global stiffness, hence
on those axes, so it is compared to 1e-15 relative (the difference seen is 1 ulp).
"""

import dataclasses

import numpy as np
import pytest

import mstmm
from mstmm.model import parse_model
from mstmm.model.schema import load_toml_text
from mstmm.model.writer import model_to_dict, model_to_toml

T = [-40, 20, 70]
K = [[4e5, 4e5, 6e5], [2e5, 2e5, 3e5], [1.2e5, 1.2e5, 1.8e5]]
ETA = [[0.3] * 3, [0.15] * 3, [0.08] * 3]
HZ = [10, 100, 1000]
K2 = [[[k * s for k in row] for s in (1.0, 1.3, 1.7)] for row in K]     # [T][f][dof]
ETA2 = [[[e * s for e in row] for s in (1.0, 0.9, 0.8)] for row in ETA]


def _model() -> dict:
    corners = [[0.05, 0.05, 0], [-0.05, 0.05, 0], [-0.05, -0.05, 0], [0.05, -0.05, 0]]
    c, s = np.cos(0.4), np.sin(0.4)
    return {
        "title": "round trip",
        "reference_temperature": "20 degC",
        "operating_temperatures": ["70 degC", "-40 degC", "293.15 K"],
        "bodies": {
            "plate": {"mass": "1.2 kg", "centroid": [0, 0, 0.02], "inertia": [2e-3, 2e-3, 3e-3],
                      "points": {"acc": [0.01, 0, 0.03]}},
            "gyro": {"mass": 0.3, "centroid": [0, 0, 0.05],
                     "inertia": [[4e-4, 1e-5, 0], [1e-5, 5e-4, 0], [0, 0, 6e-4]]}},
        "joints": {
            "iso": {"connects": ["base", "plate"], "mounts": [
                {"at": corners[0], "stiffness": {"temperature_c": T, "values": K, "hold": True},
                 "loss_factor": {"temperature_c": T, "values": ETA}, "travel": "4 mm",
                 "axes": [[1, 0, 0], [0, c, s], [0, -s, c]]},
                {"at": corners[1], "stiffness": {"temperature_c": T, "frequency_hz": HZ,
                                                 "values": K2},
                 "loss_factor": {"temperature_c": T, "frequency_hz": HZ, "values": ETA2},
                 "axis": [0, 1, 1],
                 "travel": {"axial": "3 mm", "radial": "5 mm"}},
                {"at": corners[2], "stiffness": {"temperature_c": T, "values": K},
                 "damping": {"temperature_c": [-40, 70], "values": [[30.0] * 3, [5.0] * 3]}},
                {"at": corners[3], "stiffness": {"temperature_c": T, "values": K},
                 "damping_ratio": 0.04}]},
            "spring": {"connects": ["plate", "gyro"], "at": [0, 0, 0.04],
                       "stiffness": {"frequency_hz": HZ,
                                     "values": [[3e6] * 6, [3.5e6] * 6, [4e6] * 6]},
                       "loss_factor": [0.05] * 6, "damping": [2.0] * 6}}}


def _same(a, b, path: str) -> None:
    """Exact equality of two spec objects, recursively; axes to 1e-15 (module notes)."""
    if dataclasses.is_dataclass(a):
        assert type(a) is type(b), path
        derived = getattr(a, "damping_ratio", None) is not None
        for f in dataclasses.fields(a):
            if derived and f.name == "damping":
                np.testing.assert_allclose(a.damping, b.damping, rtol=1e-15, atol=0,
                                           err_msg=f"{path}.damping")
            elif f.name != "source":
                _same(getattr(a, f.name), getattr(b, f.name), f"{path}.{f.name}")
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.shape == b.shape, path
        if path.endswith(".axes"):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-15, err_msg=path)
        else:
            np.testing.assert_array_equal(a, b, err_msg=path)
    elif hasattr(a, "keys"):     # dict, mappingproxy
        assert list(a.keys()) == list(b.keys()), path
        for key in a:
            _same(a[key], b[key], f"{path}[{key!r}]")
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _same(x, y, f"{path}[{i}]")
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


@pytest.mark.parametrize("temperature", [None, "-40 degC", "5 degC", "70 degC"])
def test_load_write_load_gives_the_same_model(temperature):
    spec = parse_model(_model(), temperature=temperature)
    assert spec.temperature_dependent
    # through the dict and through TOML text
    again = parse_model(model_to_dict(spec), temperature=temperature)
    _same(spec, again, "spec")
    text = model_to_toml(spec, header="written back")
    _same(spec, parse_model(load_toml_text(text, "again.toml"), temperature=temperature), "spec")
    assert again.reference_temperature_c == 20.0
    assert again.operating_temperatures_c == (-40.0, 20.0, 70.0)
    assert again.temperature_c == (20.0 if temperature is None else spec.temperature_c)


def test_the_written_model_still_varies_with_temperature():
    """Written at 20 degC, read back at -40 degC: the tables' -40 degC values, and damping
    re-derived from the ratio at the -40 degC stiffness (not frozen at 20 degC)."""
    written = model_to_dict(parse_model(_model()))
    cold = parse_model(written, temperature="-40 degC")
    direct = parse_model(_model(), temperature="-40 degC")
    _same(direct, cold, "spec")
    mounts = cold.joints[0].mounts
    np.testing.assert_array_equal(mounts[0].stiffness[:3], K[0])
    np.testing.assert_array_equal(mounts[2].damping[:3], [30.0] * 3)
    warm = parse_model(written).joints[0].mounts[3]
    # the ratio was written, not the 20 degC damping: at -40 degC it gives another damping
    assert not np.array_equal(warm.damping, mounts[3].damping)
    assert warm.damping_ratio is not None and mounts[3].damping_ratio is not None


def test_the_bundled_example_round_trips():
    spec = mstmm.load(mstmm.example_path()).spec
    _same(spec, parse_model(model_to_dict(spec)), "spec")


def test_beams_round_trip_and_their_free_ends_stay_free():
    beam = {"from": [0, 0, 0], "to": ["80 mm", 0, "10 mm"], "E": "70 GPa", "nu": 0.33,
            "density": "2700 kg/m^3", "y_axis": [0, 0.3, 1], "loss_factor": 0.002,
            "section": {"shape": "rectangle", "width": "12 mm", "height": "5 mm"}}
    data = {"bodies": {"imu": {"mass": 0.2, "centroid": [0.1, 0, 0.01],
                               "inertia": [1e-4, 1e-4, 1e-4]}},
            "beams": {"arm": {**beam, "connects": ["base", "free"], "theory": "timoshenko"},
                      "link": {**beam, "from": ["80 mm", 0, "10 mm"], "to": [0.1, 0, 0.01],
                               "connects": ["arm:to", "imu"]}}}
    spec = parse_model(data)
    again = parse_model(model_to_dict(spec))
    assert list(again.bodies) == list(spec.bodies)        # the free node comes back as one
    for a, b in zip(spec.beams, again.beams):
        for field in ("connects", "free", "E", "G", "density", "area", "Iy", "Iz", "J",
                      "theory", "shear_coefficient", "loss_factor"):
            assert getattr(a, field) == getattr(b, field), field
        np.testing.assert_allclose(b.axes, a.axes, rtol=0, atol=1e-15)
        np.testing.assert_allclose([b.start, b.end], [a.start, a.end], rtol=0, atol=0)

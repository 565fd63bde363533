"""One API (issue 17, item 1): every function in ``mstmm.__all__`` is the `Model` method of
the same name, with the model first, the same arguments and the same return."""

import dataclasses
import inspect
import json

import numpy as np
import pytest

import mstmm
from mstmm.api import Model
from mstmm.api.functions import FUNCTIONS
from mstmm.environments import HalfSine, RandomSpectrum, SineInput

from small_models import TWO_BODIES

PSD = RandomSpectrum.from_slopes(20.0, 0.004, [(80.0, 3.0), (350.0, 0.0), (2000.0, -6.0)])
SINE = SineInput.parse("10:500:30", "1 g", log=True)
F = np.geomspace(5, 500, 40)

#: Arguments after the model, for every free function.
CALLS = {
    "frequency_response": ((F, "base.y", ["plate.y", "gyro.z"]), {"quantity": "acceleration"}),
    "frf": ((F, "base.z", "plate.z"), {}),
    "natural_frequencies": ((400.0,), {}),
    "mode_count": (([10.0, 100.0, 400.0],), {}),
    "mode_shapes": ((400.0,), {}),
    "modal_tables": ((400.0,), {}),
    "sine_response": ((SINE, ["plate.y", "plate.acc.z"]), {}),
    "random_response": (({"base.y": PSD}, "plate.y"), {}),
    "random_rms": (({"base.y": PSD}, ["plate.y", "gyro.y"]), {}),
    "attitude_error_sine": ((SINE, "plate", 0.01), {"algorithm": "two-sample"}),
    "attitude_error_random": (({"base.y": PSD}, "plate", 0.01), {}),
    "transient_response": ((np.arange(0, 0.03, 2e-4), {"base.y": HalfSine.from_g(20, 0.006)},
                            "plate.y"), {"end_s": 0.03}),
    "static_overload": ((12.0, "y"), {}),
    "modal_damping": ((400.0,), {}),
    "isolator_stiffness": ((), {}),
}


@pytest.fixture(scope="module")
def model():
    return Model.from_dict(TWO_BODIES)


def test_every_free_function_is_listed_here_and_exported():
    assert set(FUNCTIONS) == set(CALLS)
    assert set(FUNCTIONS) <= set(mstmm.__all__)
    for name in FUNCTIONS:
        assert getattr(mstmm, name) is FUNCTIONS[name]


def _plain(value):
    if hasattr(value, "to_json"):
        return json.loads(value.to_json())
    if isinstance(value, dict):      # modal_damping, isolator_stiffness: dicts of arrays
        return {k: _plain(v) for k, v in value.items()}
    if dataclasses.is_dataclass(value):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, (str, tuple)) or value is None:
        return value
    return np.asarray(value)


def _assert_same(a, b):
    if isinstance(a, dict):
        assert a.keys() == b.keys()      # (an empty field, such as no extra responses, too)
        for key in a:
            _assert_same(a[key], b[key])
    elif isinstance(a, np.ndarray):
        np.testing.assert_array_equal(a, b)
    else:
        assert a == b


@pytest.mark.parametrize("name", sorted(CALLS))
def test_the_free_function_equals_the_method(name, model):
    args, kwargs = CALLS[name]
    free = getattr(mstmm, name)(model, *args, **kwargs)
    method = getattr(model, name)(*args, **kwargs)
    assert type(free) is type(method)
    assert not isinstance(_plain(free), dict) or _plain(free)   # not vacuous
    _assert_same(_plain(free), _plain(method))


@pytest.mark.parametrize("name", sorted(CALLS))
def test_the_signature_is_the_methods_with_the_model_first(name):
    function, method = FUNCTIONS[name], getattr(Model, name)
    free = list(inspect.signature(function).parameters.values())
    bound = list(inspect.signature(method).parameters.values())
    assert free[0].name == "model" and bound[0].name == "self"
    assert free[1:] == bound[1:]
    assert f"model.{name}" in function.__doc__


@pytest.mark.parametrize("name", sorted(CALLS))
def test_a_spec_instead_of_a_model_gets_a_clear_type_error(name, model):
    with pytest.raises(TypeError, match=f"mstmm.{name} takes a Model first"):
        getattr(mstmm, name)(model.spec, *CALLS[name][0])


def test_a_string_response_and_a_one_element_list_give_the_same_result(model):
    # The response rule: results keep the response axis; only frf drops it for a string.
    for name in ("frequency_response", "sine_response", "random_response", "random_rms",
                 "transient_response"):
        args, kwargs = CALLS[name]
        position = 2 if name == "frequency_response" else (1 if name != "transient_response"
                                                           else 2)
        one = list(args)
        one[position] = "plate.y"
        listed = list(args)
        listed[position] = ["plate.y"]
        a = getattr(model, name)(*one, **kwargs)
        b = getattr(model, name)(*listed, **kwargs)
        assert json.loads(a.to_json()) == json.loads(b.to_json()), name
    assert model.frf(F, "base.y", "plate.y").shape == (len(F),)
    assert model.frf(F, "base.y", ["plate.y"]).shape == (len(F), 1)
    assert model.frf(F, "base.y", ["plate.y"], squeeze=True).shape == (len(F),)
    assert model.frf(F, "base.y", "plate.y", squeeze=False).shape == (len(F), 1)


def test_acceleration_frfs_default_to_the_transmissibility_as_on_the_command_line(model):
    # |T| = |H_acc per displacement| / Ω²: the CLI's default per for --quantity acceleration.
    omega = 2 * np.pi * F
    per_displacement = model.frf(F, "base.y", "plate.y", quantity="acceleration",
                                 per="displacement")
    transmissibility = model.frf(F, "base.y", "plate.y", quantity="acceleration")
    np.testing.assert_allclose(np.abs(transmissibility), np.abs(per_displacement) / omega**2,
                               rtol=1e-12)
    np.testing.assert_allclose(np.abs(model.frf([1e-3], "base.y", "plate.y",
                                                quantity="acceleration")), 1.0, rtol=1e-6)

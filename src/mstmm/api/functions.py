"""The free functions of :mod:`mstmm`: each is the `Model` method of the same name.

``mstmm.NAME(model, *args, **kwargs)`` is ``model.NAME(*args, **kwargs)``: the same
arguments, units and return (the methods are the API; see `Model`).  The lower-level
functions that take a `ModelSpec` and a solver live in :mod:`mstmm.analyses`.

Examples
--------
>>> import mstmm
>>> model = mstmm.load(mstmm.example_path())
>>> f = mstmm.natural_frequencies(model, 30)
>>> bool((f == model.natural_frequencies(30)).all())
True
"""

from __future__ import annotations

import inspect
from typing import Any, Callable

from . import Model

__all__ = ["FUNCTIONS", "attitude_error_random", "attitude_error_sine", "frequency_response",
           "frf", "isolator_stiffness", "modal_damping", "modal_tables", "mode_count", "mode_shapes", "natural_frequencies",
           "random_response", "random_rms", "sine_response", "static_overload",
           "transient_response"]


def _free(method: Callable[..., Any]) -> Callable[..., Any]:
    """The free function of ``Model.<method>``: the model first, then the method's arguments."""
    name = method.__name__
    parameters = list(inspect.signature(method).parameters.values())[1:]   # without self
    model_parameter = inspect.Parameter("model", inspect.Parameter.POSITIONAL_OR_KEYWORD,
                                        annotation="Model")

    def function(model: Model, *args: Any, **kwargs: Any) -> Any:
        if not isinstance(model, Model):
            raise TypeError(
                f"mstmm.{name} takes a Model first (mstmm.load('model.toml') or "
                f"mstmm.Model.from_dict(...)), got {type(model).__name__}; functions on a "
                f"ModelSpec and a solver are in mstmm.analyses")
        return getattr(model, name)(*args, **kwargs)

    function.__name__ = function.__qualname__ = name
    function.__module__ = "mstmm"
    function.__doc__ = (f"``mstmm.{name}(model, ...)`` is ``model.{name}(...)`` "
                        f"(:meth:`mstmm.Model.{name}`).\n\n" + inspect.cleandoc(method.__doc__ or ""))
    function.__signature__ = inspect.signature(method).replace(   # type: ignore[attr-defined]
        parameters=[model_parameter, *parameters])
    function.__wrapped_method__ = method   # type: ignore[attr-defined]
    return function


frequency_response = _free(Model.frequency_response)
frf = _free(Model.frf)
natural_frequencies = _free(Model.natural_frequencies)
mode_count = _free(Model.mode_count)
mode_shapes = _free(Model.mode_shapes)
modal_tables = _free(Model.modal_tables)
sine_response = _free(Model.sine_response)
random_response = _free(Model.random_response)
random_rms = _free(Model.random_rms)
attitude_error_sine = _free(Model.attitude_error_sine)
attitude_error_random = _free(Model.attitude_error_random)
transient_response = _free(Model.transient_response)
static_overload = _free(Model.static_overload)
modal_damping = _free(Model.modal_damping)
isolator_stiffness = _free(Model.isolator_stiffness)

#: Every free function, by name.
FUNCTIONS = {f.__name__: f for f in (
    frequency_response, frf, natural_frequencies, mode_count, mode_shapes, modal_tables,
    sine_response, random_response, random_rms, attitude_error_sine, attitude_error_random,
    transient_response, static_overload, modal_damping, isolator_stiffness)}

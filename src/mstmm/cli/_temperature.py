"""``--temperature``: every analysis command evaluates the model at one temperature."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Optional

import typer

from ._output import errors, note_after

__all__ = ["TemperatureOpt", "load_model"]

TemperatureOpt = typer.Option(
    None, "--temperature", help="Evaluate the mounts' temperature tables (temperature_c) at "
    "this temperature, with its unit: \"-40 degC\", \"233.15 K\", \"-40 degF\"; by default "
    "the model's reference_temperature. No effect on a model without temperature tables.")


def load_model(path: Path, temperature: Optional[str], linear: bool = False,
               **options: Any):
    """The model of ``path`` at ``temperature`` (``mstmm.load(path, temperature=...)``).

    A temperature without a unit is refused naming ``--temperature``; one given to a model
    without temperature tables is accepted and a one-line note on stderr says it changes
    nothing.  ``linear``: the command is a frequency-domain analysis, which keeps the
    snubbers open; a note on stderr says so when the model has any.
    """
    from ..api import load
    from ..units.temperature import temperature_c
    if temperature is not None:
        temperature_c(temperature, "--temperature")   # refused here, naming the option
    model = load(path, temperature=temperature, **options)
    if temperature is not None and not model.spec.temperature_dependent:
        errors.print(f"note: --temperature {temperature} has no effect: {path} has no "
                     "temperature tables (temperature_c)", soft_wrap=True)
    if linear and model.spec.has_snubbers:
        count = sum(m.snubber is not None for j in model.spec.joints for m in j.mounts)
        note_after(f"frequency-domain analyses use the linear model: the snubbers of {count} "
                   "mount(s) stay open (they act in shock and overload)")
    return model

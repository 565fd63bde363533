"""The model at a temperature: :meth:`Model.at_temperature` (a mixin of `Model`)."""

from __future__ import annotations

from typing import Any

from ..errors import ModelError
from ..model import ModelSpec, spec_at_temperature

__all__ = ["AtTemperature"]


class AtTemperature:
    """:meth:`at_temperature` and :attr:`temperature_c` of `Model`."""

    spec: ModelSpec
    root: str | None
    kernels: str

    def __init__(self, *args: Any, **kwargs: Any) -> None:  # pragma: no cover - a mixin
        raise TypeError("AtTemperature is a mixin of Model")

    @property
    def temperature_c(self) -> float | None:
        """The temperature (degC) the model is evaluated at; None if none was given."""
        return self.spec.temperature_c

    def at_temperature(self, temperature: str) -> Any:
        """The model at another temperature: ``model.at_temperature("70 degC")``.

        Every temperature table is interpolated at ``temperature`` and its values written
        into the mounts (damping from ``damping_ratio`` re-derived), so every analysis,
        the time domain included, sees them.  A model without temperature tables is
        returned unchanged but for its ``temperature_c``.

        Raises
        ------
        ModelError
            For a temperature without a unit, or outside a table without ``hold``.
        """
        from ..units.temperature import temperature_c
        t_c = temperature_c(temperature, "temperature")
        try:
            spec = spec_at_temperature(self.spec, t_c)
        except ModelError as exc:
            raise (exc.with_source(self.spec.source) if self.spec.source and not exc.source
                   else exc) from None
        return type(self)(spec, root=self.root, kernels=self.kernels)

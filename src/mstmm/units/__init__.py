"""Units: the only part of mstmm that talks to pint.

Model files hold SI numbers or strings with units (``"250 N/mm"``).
:func:`to_si` turns either into a float in SI units after checking the
dimension, so that nothing past the model layer ever sees pint.

- `.constants`: standard gravity, deg/h, the magnitude bound, the dimensions;
- `.grammar`: the strict grammar of quantity strings (:func:`to_si`,
  :func:`parse_quantity`);
- `.labels`: the unit of a response quantity and its CSV header form;
- `.pint_cache`: pint's registry and the on-disk cache of its answers
  (``MSTMM_UNIT_CACHE``).
"""

from __future__ import annotations

from .constants import DEG_PER_H, DIMENSIONS, G_RULE, MAX_MAGNITUDE, STANDARD_GRAVITY
from .grammar import parse_quantity, to_si
from .labels import quantity_unit, unit_scale, unit_suffix
from .pint_cache import unit_registry

__all__ = ["DEG_PER_H", "DIMENSIONS", "G_RULE", "MAX_MAGNITUDE", "STANDARD_GRAVITY",
           "parse_quantity", "quantity_unit", "to_si", "unit_registry", "unit_scale",
           "unit_suffix"]

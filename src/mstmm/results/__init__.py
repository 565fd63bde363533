"""Result objects: small frozen dataclasses that carry their axis (frequency or time),
their labels and units, with thin ``plot()``, ``to_csv()`` and ``to_json()``.

One module per result kind.
"""

from .frf import FrequencyResponse

__all__ = ["FrequencyResponse"]

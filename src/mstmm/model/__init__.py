"""Model layer: schema, units and validation of model files (no numerics)."""

from .schema import parse_model, read_model_file
from .spec import BASE, DOFS, Body, Joint, ModelSpec, Mount, Table, TemperatureTable
from .temperature import spec_at_temperature
from .variants import scale_joint

__all__ = ["BASE", "DOFS", "Body", "Joint", "ModelSpec", "Mount", "Table", "TemperatureTable",
           "parse_model", "read_model_file", "scale_joint", "spec_at_temperature"]

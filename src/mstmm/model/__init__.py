"""Model layer: schema, units and validation of model files (no numerics)."""

from .schema import parse_model, read_model_file
from .spec import BASE, DOFS, Body, Joint, ModelSpec, Mount, Table
from .variants import scale_joint

__all__ = ["BASE", "DOFS", "Body", "Joint", "ModelSpec", "Mount", "Table", "parse_model",
           "read_model_file", "scale_joint"]

"""Write a model back to TOML (SI numbers), e.g. a tuned design."""

from __future__ import annotations

from typing import Any

import tomli_w

from .spec import ModelSpec, Mount

__all__ = ["model_to_dict", "model_to_toml"]


def model_to_dict(spec: ModelSpec) -> dict[str, Any]:
    """The model as a dictionary with the model file's structure, SI numbers.

    Examples
    --------
    >>> import mstmm
    >>> from mstmm.model import parse_model
    >>> spec = mstmm.load(mstmm.example_path()).spec
    >>> again = parse_model(model_to_dict(spec))
    >>> bool((again.joints[3].mounts[1].stiffness == spec.joints[3].mounts[1].stiffness).all())
    True
    """
    bodies = {}
    for name, body in spec.bodies.items():
        bodies[name] = {"mass": body.mass, "centroid": body.centroid.tolist(),
                        "inertia": body.inertia.tolist()}
        if body.points:
            bodies[name]["points"] = {k: v.tolist() for k, v in body.points.items()}
    joints = {j.name: {"connects": list(j.connects), "mounts": [_mount(m) for m in j.mounts]}
              for j in spec.joints}
    out: dict[str, Any] = {"title": spec.title} if spec.title else {}
    out.update(bodies=bodies, joints=joints)
    return out


def model_to_toml(spec: ModelSpec, header: str = "") -> str:
    """TOML text of :func:`model_to_dict`, after ``header`` written as comments."""
    comments = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return comments + tomli_w.dumps(model_to_dict(spec))


def _mount(mount: Mount) -> dict[str, Any]:
    out: dict[str, Any] = {"at": mount.at.tolist(), "stiffness": mount.stiffness.tolist(),
                           "damping": mount.damping.tolist()}
    if mount.stiffness_table is not None:
        out["stiffness"] = {"frequency_hz": mount.stiffness_table.frequency_hz.tolist(),
                            "values": mount.stiffness_table.values.tolist()}
    if mount.loss_factor_table is not None:
        out["loss_factor"] = {"frequency_hz": mount.loss_factor_table.frequency_hz.tolist(),
                              "values": mount.loss_factor_table.values.tolist()}
    elif mount.loss_factor.any():
        out["loss_factor"] = mount.loss_factor.tolist()
    if mount.travel is not None:
        out["travel"] = mount.travel.tolist()
    return out

"""Element library: one class per element, transfer matrices stacked over frequency."""

from .base import Element
from .isolator_group import IsolatorGroup, SpringDamper, static_stiffness_is_singular
from .kinematics import inverse_point_map, point_map, skew
from .rigid_body import RigidBody

__all__ = ["Element", "IsolatorGroup", "RigidBody", "SpringDamper", "inverse_point_map",
           "point_map", "skew", "static_stiffness_is_singular"]

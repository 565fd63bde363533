"""Physical constants and the dimensions a quantity can have (the names every layer shares)."""

from __future__ import annotations

__all__ = ["DEG_PER_H", "DIMENSIONS", "G_RULE", "MAX_MAGNITUDE", "SI_UNITS", "STANDARD_GRAVITY"]

#: Standard gravity, m/s² (the "g" of accelerations; CGPM 1901).
STANDARD_GRAVITY = 9.80665


#: Degrees per hour in one rad/s (attitude error rates are reported in °/h).
DEG_PER_H = 180.0 / 3.141592653589793 * 3600.0


#: Largest magnitude accepted for any value, in SI units.  It is physically generous (a 1e15 kg
#: body, a 1e15 N/m spring) and keeps every product the solvers form far from overflow.
MAX_MAGNITUDE = 1e15


#: How a lone ``g`` is read; quoted in the messages where it cannot be resolved.
G_RULE = ("a lone 'g' is the gram where a mass (or a unit containing a mass, such as "
          "'g*cm^2') is expected and standard gravity (9.80665 m/s^2) where an acceleration is "
          "expected; write 'gram' or 'g0' (or '9.81 m/s^2') to say which")


# Dimension name -> (pint dimensionality expression, example for messages).
# Radians are dimensionless in pint, so rotational quantities are checked
# as their SI equivalents (N*m/rad == N*m); an "angle" must name an angle unit
# (rad, deg, mrad, ...) and a "frequency" must not (see _fits).
DIMENSIONS: dict[str, tuple[str, str]] = {
    "mass": ("[mass]", "12 kg"),
    "length": ("[length]", "25 mm"),
    "inertia": ("[mass] * [length] ** 2", "12 kg*cm^2"),
    "stiffness": ("[mass] / [time] ** 2", "250 N/mm"),
    "rotational_stiffness": ("[mass] * [length] ** 2 / [time] ** 2", "40 N*m/rad"),
    "damping": ("[mass] / [time]", "30 N*s/m"),
    "cubic_stiffness": ("[mass] / [length] ** 2 / [time] ** 2", "1e12 N/m^3"),
    "rotational_damping": ("[mass] * [length] ** 2 / [time]", "0.1 N*m*s/rad"),
    "frequency": ("1 / [time]", "200 Hz"),
    "time": ("[time]", "20 ms"),
    "acceleration": ("[length] / [time] ** 2", "5 g"),
    "velocity": ("[length] / [time]", "0.1 m/s"),
    "angular_velocity": ("1 / [time]", "0.1 rad/s"),
    "angle": ("[]", "0.01 rad"),
    "angular_acceleration": ("1 / [time] ** 2", "50 rad/s^2"),
    "dimensionless": ("[]", "0.1"),
    # beams (mstmm.model.beams)
    "pressure": ("[mass] / [length] / [time] ** 2", "210 GPa"),
    "density": ("[mass] / [length] ** 3", "7850 kg/m^3"),
    "area": ("[length] ** 2", "12 mm^2"),
    "second_moment": ("[length] ** 4", "40 mm^4"),
}

#: The SI unit a value of each dimension is held in (how messages print an SI value).
SI_UNITS: dict[str, str] = {
    "mass": "kg", "length": "m", "inertia": "kg*m^2", "stiffness": "N/m",
    "rotational_stiffness": "N*m/rad", "damping": "N*s/m", "cubic_stiffness": "N/m^3",
    "rotational_damping": "N*m*s/rad", "frequency": "Hz", "time": "s",
    "acceleration": "m/s^2", "velocity": "m/s", "angular_velocity": "rad/s", "angle": "rad",
    "angular_acceleration": "rad/s^2", "dimensionless": "", "pressure": "Pa",
    "density": "kg/m^3", "area": "m^2", "second_moment": "m^4",
}

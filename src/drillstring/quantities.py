"""Pydantic field types that accept a number (SI) or a string with a unit.

Use them in any case-file model::

    class Bit(FrozenModel):
        diameter: Length          # "152.4 mm", "6 in" or 0.1524
        wob: Force                # "40 kN", "16 t"

The value is converted once, when the model is validated, and stored as an SI float.
"""
from __future__ import annotations

import logging
import math
from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, ConfigDict, ValidationInfo

from .units import parse_quantity

__all__ = [
    "FrozenModel", "quantity", "Length", "Angle", "Force", "Mass", "Density", "LinearMass",
    "Pressure", "AngularVelocity", "Velocity", "Curvature", "Time", "Torque", "Stiffness",
    "Damping", "Inertia", "Number",
]


class FrozenModel(BaseModel):
    """Base of every case model: immutable, no unknown keys, validated on assignment."""

    model_config = ConfigDict(frozen=True, extra="forbid", arbitrary_types_allowed=True)


log = logging.getLogger(__name__)

# kinds whose SI unit a user rarely means when writing a bare number: warned (the value is kept,
# SI being the documented rule): SI unit, the unit people mean, SI → that unit
_UNLIKELY_BARE = {
    "angular_velocity": ("rad/s", "rpm", 30 / math.pi),
    "curvature": ("rad/m", "deg/30 m", 30 * 180 / math.pi),
}


def quantity(kind: str) -> BeforeValidator:
    """A validator converting numbers/strings with units of ``kind`` to SI floats."""

    def _convert(value: Any, info: ValidationInfo) -> Any:
        if value is None:
            return value
        # only for what a user wrote in a case file (re-validated cases and JSON copies are SI)
        from_file = bool(info.context and info.context.get("user_file"))
        if (kind in _UNLIKELY_BARE and from_file and isinstance(value, (int, float))
                and not isinstance(value, bool) and value):
            unit, shown, factor = _UNLIKELY_BARE[kind]
            log.warning("%s = %g is a bare number, read as SI %s (%.4g %s); write the unit if you meant %g %s",
                        info.field_name or "value", value, unit, value * factor, shown, value, shown)
        return parse_quantity(value, kind, field=info.field_name or "value")

    return BeforeValidator(_convert)


Length = Annotated[float, quantity("length")]
Angle = Annotated[float, quantity("angle")]
Force = Annotated[float, quantity("force")]
Mass = Annotated[float, quantity("mass")]
Density = Annotated[float, quantity("density")]
LinearMass = Annotated[float, quantity("linear_mass")]
Pressure = Annotated[float, quantity("pressure")]
AngularVelocity = Annotated[float, quantity("angular_velocity")]
Velocity = Annotated[float, quantity("velocity")]
Curvature = Annotated[float, quantity("curvature")]
Time = Annotated[float, quantity("time")]
Torque = Annotated[float, quantity("torque")]
Stiffness = Annotated[float, quantity("stiffness")]
Damping = Annotated[float, quantity("damping")]
Inertia = Annotated[float, quantity("inertia")]
Number = Annotated[float, quantity("dimensionless")]

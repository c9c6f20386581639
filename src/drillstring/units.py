"""Units at the boundary: parse ``"6 in"``, ``"30 klbf"``, ``"3 deg/30 m"`` into SI floats.

Everything inside the package is SI (m, kg, s, N, Pa, rad). Values written in case files may
carry a unit as a string; they are converted once, here, with pint. A bare number is SI.

Oilfield conventions added to pint's registry:

* ``t`` / ``tf`` / ``tonne_force`` — tonne-force (1000 kgf), as the papers write WOB ("16 t").
  Mass in tonnes is written ``tonne``.
* ``sg`` — specific gravity of a fluid, 1 sg = 1000 kg/m³ (water at 4 °C).
* ``ppf`` — pounds per foot (linear mass), used in pipe names ("19.5 ppf").
* ``ppg`` — pounds per US gallon (mud density).
* ``rpm`` / ``r/min`` — revolutions per minute (converted to rad/s).
* dogleg rates such as ``"3 deg/30 m"`` or ``"2 deg/100 ft"`` convert to rad/m.
"""
from __future__ import annotations

import functools
import math
import re

import pint

from .errors import UnitError

__all__ = ["ureg", "parse_quantity", "to_si", "DIMENSIONS"]


@functools.lru_cache(maxsize=1)
def _registry() -> pint.UnitRegistry:
    reg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    # 't' is tonne (mass) in pint; the drilling papers mean tonne-force. Redefine explicitly.
    reg.define("tonne_force = 1000 * kilogram_force = tf")
    reg.define("sg = 1000 * kilogram / meter ** 3")
    reg.define("ppf = pound / foot")
    reg.define("ppg = pound / gallon")
    reg.define("rpm = revolution / minute")
    return reg


ureg = _registry()

# Name of each physical kind → pint dimensionality and a description used in messages.
DIMENSIONS: dict[str, tuple[str, str]] = {
    "length": ("[length]", "a length such as '152.4 mm', '6 in' or '30 ft'"),
    "angle": ("", "an angle such as '30 deg' or '0.5 rad'"),
    "force": ("[force]", "a force such as '40 kN', '30 klbf' or '16 t' (tonne-force)"),
    "mass": ("[mass]", "a mass such as '2 tonne' or '500 kg'"),
    "density": ("[mass] / [length] ** 3", "a density such as '1.2 sg', '1200 kg/m3' or '10 ppg'"),
    "linear_mass": ("[mass] / [length]", "a mass per length such as '19.5 ppf' or '29 kg/m'"),
    "pressure": ("[pressure]", "a pressure or modulus such as '207 GPa' or '30 ksi'"),
    "angular_velocity": ("1 / [time]", "a rotary speed such as '60 rpm' or '6.28 rad/s'"),
    "velocity": ("[length] / [time]", "a speed such as '0.1 m/s' or '1000 ft/h'"),
    "curvature": ("1 / [length]", "a dogleg rate such as '3 deg/30 m' or '2 deg/100 ft'"),
    "time": ("[time]", "a time such as '1.5 ms' or '10 s'"),
    "torque": ("[force] * [length]", "a torque such as '10 kN*m' or '8000 ft*lbf'"),
    "stiffness": ("[force] / [length]", "a stiffness such as '5e6 N/m'"),
    "damping": ("[force] * [time] / [length]", "a damping coefficient such as '1e3 N*s/m'"),
    "inertia": ("[mass] * [length] ** 2", "a mass moment of inertia such as '2900 kg*m^2'"),
    "dimensionless": ("", "a plain number"),
}

_DEG_PER_LEN = re.compile(r"^\s*([-+0-9.eE]+)\s*(deg|°|degree|degrees)\s*/\s*([0-9.]+)\s*([a-zA-Z]+)\s*$")


def _preprocess(text: str) -> str:
    # "3 deg/30 m" means 3 degrees per 30 metres; pint would read it as (3 deg / 30) * m.
    m = _DEG_PER_LEN.match(text)
    if m:
        value, _, length, unit = m.groups()
        return f"{value} deg / ({length} {unit})"
    text = text.replace("°", " deg").replace("r/min", "rpm")
    # a bare 't' (tonne-force) must not be read as pint's tonne (mass)
    text = re.sub(r"(?<![A-Za-z_])t(?![A-Za-z_])", "tonne_force", text)
    text = text.replace("m3", "m**3").replace("^", "**")
    return text


def parse_quantity(value: object, kind: str, field: str = "value") -> float:
    """Convert ``value`` to an SI float of the given physical ``kind``.

    Parameters
    ----------
    value:
        A number (taken as SI) or a string with a unit (``"6 in"``).
    kind:
        A key of :data:`DIMENSIONS` (``"length"``, ``"force"``, ...).
    field:
        Name of the field, for the error message.

    Returns
    -------
    float
        The value in SI base units (angles in rad, rotary speed in rad/s, curvature in rad/m).

    Raises
    ------
    UnitError
        If the unit is unknown or has the wrong dimension.
    """
    if kind not in DIMENSIONS:
        raise KeyError(f"unknown quantity kind {kind!r}")
    dim, description = DIMENSIONS[kind]
    if isinstance(value, bool):
        raise UnitError(field, value, f"expected {description}")
    if isinstance(value, (int, float)):
        if not math.isfinite(float(value)):
            raise UnitError(field, value, f"expected a finite number ({description})")
        return float(value)
    if not isinstance(value, str):
        raise UnitError(field, value, f"expected {description}")
    try:
        q = ureg.Quantity(_preprocess(value))
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError, AttributeError,
            TypeError, ValueError, SyntaxError, AssertionError) as exc:
        raise UnitError(field, value, f"unknown unit or bad number ({exc}); expected {description}") from None
    if not isinstance(q, pint.Quantity):  # a plain number in a string
        return float(q)
    expected = ureg.Quantity(1, "radian").dimensionality if kind == "angle" else None
    if kind in ("angle", "dimensionless"):
        ok = q.dimensionless or q.dimensionality == expected
    else:
        ok = q.check(dim)
    if not ok:
        raise UnitError(field, value, f"unit has dimension {q.dimensionality}, expected {description}")
    si = q.to_base_units()
    if kind == "angle":
        return float(q.to("radian").magnitude)
    return float(si.magnitude)


def to_si(value: object, kind: str, field: str = "value") -> float:
    """Alias of :func:`parse_quantity`."""
    return parse_quantity(value, kind, field)

"""Drill-string components as written in a case, and their derived section properties.

A component is given by its kind and dimensions, or by a catalogue name plus overrides::

    [[string.component]]
    kind = "drill_pipe"
    catalogue = "5 in DP 19.5 ppf"
    length = "fill"            # fill the rest of the string to surface

Kinds and their own fields:

=================  ==========================================================================
``bit``            ``od`` is the bit (gauge) diameter; ``length`` short (default 0.3 m)
``drill_collar``   plain collar; ``nonmag_collar`` the same with its own material
``heavy_weight``   HWDP with tool joints (``tool_joint_od`` …)
``drill_pipe``     with ``tool_joint_od``, ``tool_joint_id``, ``tool_joint_length``, ``joint_length``
``stabilizer``     ``blade_od`` (contact diameter), ``blade_length`` (default: whole length)
``mwd``            measurement-while-drilling collar
``motor``          positive-displacement motor: ``bend_angle`` (at most 4°), ``bend_position``
                   (distance of the bend above the motor's bottom, within the motor; required
                   with a bend), and its rotor speed relative to the housing, either
                   ``motor_speed`` (e.g. ``"180 rpm"``) or ``speed_ratio`` (rotor revolutions per
                   volume of mud, e.g. ``"0.5 rev/L"`` or ``"0.17 rev/gal"``) times the case's
                   ``operation.flow_rate`` (see :mod:`drillstring.string.motor`)
``sub`` / ``pipe`` generic tubular
=================  ==========================================================================

Material: ``E`` and either ``G`` or ``nu`` (the third is derived, G = E / (2 (1 + ν))), and
``rho``; steel by default (E 207 GPa, ν 0.3, ρ 7850 kg/m³). ``eccentricity`` is the mass
eccentricity (m) of seed 000 eq. 3.
"""
from __future__ import annotations

import math
import re
from typing import Annotated, Literal, Optional, Union

from pydantic import BeforeValidator, ValidationInfo, model_validator

from ..errors import CaseError, UnitError
from ..quantities import (Angle, AngularVelocity, Density, FrozenModel, Length, LinearMass, Number, Pressure)
from ..units import ureg

__all__ = ["ComponentSpec", "COMPONENT_KINDS", "STEEL", "FlowRate", "SpeedRatio", "MAX_BEND_DEG"]

#: Largest bend of a bent housing accepted (deg): adjustable PDM housings go to about 3–4°.
MAX_BEND_DEG = 4.0


def _pint_quantity(dim: str, description: str) -> BeforeValidator:
    """A validator for kinds the shared unit table does not list (flow rate, rev per volume)."""

    def _convert(value, info: ValidationInfo):
        field = info.field_name or "value"
        if value is None or (isinstance(value, (int, float)) and not isinstance(value, bool)):
            return value if value is None else float(value)
        if not isinstance(value, str):
            raise UnitError(field, value, f"expected {description}")
        text = re.sub(r"\brev\b", "revolution", value).replace("gpm", "gallon/minute").replace("m3", "m**3")
        try:
            q = ureg.Quantity(text)
        except Exception as exc:   # pint raises several unrelated types for bad text
            raise UnitError(field, value, f"unknown unit or bad number ({exc}); expected {description}") from None
        if not hasattr(q, "check") or not q.check(dim):
            raise UnitError(field, value, f"expected {description}")
        return float(q.to_base_units().magnitude)

    return BeforeValidator(_convert)


#: Volumetric flow rate (m³/s): "30 L/s", "475 gallon/minute", "1.8 m3/min".
FlowRate = Annotated[float, _pint_quantity("[length] ** 3 / [time]", "a flow rate such as '30 L/s' or '475 gpm'")]
#: Rotor speed per flow rate (rad/m³): "0.5 rev/L", "0.17 rev/gal".
SpeedRatio = Annotated[float, _pint_quantity("1 / [length] ** 3",
                                             "rotor revolutions per volume such as '0.5 rev/L' or '0.17 rev/gal'")]

COMPONENT_KINDS = ("bit", "drill_collar", "nonmag_collar", "heavy_weight", "drill_pipe",
                   "stabilizer", "mwd", "motor", "sub", "pipe")

#: Default material (steel), SI.
STEEL = {"E": 207e9, "nu": 0.3, "rho": 7850.0}


class ComponentSpec(FrozenModel):
    """One component of the string as given in the case (all values SI after validation)."""

    kind: Literal["bit", "drill_collar", "nonmag_collar", "heavy_weight", "drill_pipe",
                  "stabilizer", "mwd", "motor", "sub", "pipe"]
    name: str = ""
    catalogue: Optional[str] = None
    od: Optional[Length] = None
    id: Length = 0.0
    length: Union[Length, Literal["fill"]] = 0.0
    E: Optional[Pressure] = None
    G: Optional[Pressure] = None
    nu: Optional[Number] = None
    rho: Optional[Density] = None
    linear_mass: Optional[LinearMass] = None
    eccentricity: Length = 0.0
    # tool joints (drill pipe, heavy weight)
    tool_joint_od: Optional[Length] = None
    tool_joint_id: Optional[Length] = None
    tool_joint_length: Optional[Length] = None
    joint_length: Optional[Length] = None
    # stabilizer
    blade_od: Optional[Length] = None
    blade_length: Optional[Length] = None
    # motor
    bend_angle: Angle = 0.0
    bend_position: Optional[Length] = None
    motor_speed: Optional[AngularVelocity] = None   # rotor relative to the housing, rad/s
    speed_ratio: Optional[SpeedRatio] = None        # rotor speed per flow rate, rad/m³

    @model_validator(mode="before")
    @classmethod
    def _fill_from_catalogue(cls, data):
        if isinstance(data, dict) and data.get("catalogue"):
            from .catalogue import lookup

            entry = lookup(data["catalogue"], field="catalogue")
            if "kind" in data and data["kind"] != entry.get("kind", data["kind"]):
                raise ValueError(f"catalogue entry {data['catalogue']!r} is a {entry.get('kind')}, "
                                 f"not a {data['kind']}")
            data = {**entry, **data}
        return data

    @model_validator(mode="after")
    def _check(self):
        k = self.kind
        if self.od is None:
            raise ValueError("od is required (or a catalogue entry that gives it)")
        if self.od <= 0:
            raise ValueError(f"od = {self.od!r} m: must be > 0")
        if self.id < 0:
            raise ValueError(f"id = {self.id!r} m: must be ≥ 0")
        if self.id >= self.od:
            raise ValueError(f"id = {self.id:g} m must be smaller than od = {self.od:g} m")
        if self.length != "fill" and self.length < 0:
            raise ValueError(f"length = {self.length!r} m: must be ≥ 0 (or \"fill\")")
        if self.length != "fill" and self.length == 0 and k != "bit":
            raise ValueError("length must be > 0 (or \"fill\" to reach surface)")
        if self.eccentricity < 0:
            raise ValueError(f"eccentricity = {self.eccentricity!r} m: must be ≥ 0")
        if self.bend_angle != 0.0 and k != "motor":
            raise ValueError(f"bend_angle = {math.degrees(self.bend_angle):g}° is only allowed on a motor, not a {k}")
        if not 0.0 <= self.bend_angle <= math.radians(MAX_BEND_DEG) + 1e-12:
            raise CaseError("bend_angle", f"{math.degrees(self.bend_angle):g} deg",
                            f"a bend of 0–{MAX_BEND_DEG:g}° (turn the toolface for another direction)")
        if k == "motor":
            self._check_motor()
        else:
            for name in ("motor_speed", "speed_ratio"):
                if getattr(self, name) is not None:
                    raise CaseError(name, getattr(self, name), f"only on a motor, not a {k}")
        if k == "stabilizer":
            if self.blade_od is None:
                raise ValueError("a stabilizer needs blade_od")
            if self.blade_od < self.od:
                raise ValueError(f"blade_od = {self.blade_od:g} m is smaller than the body od = {self.od:g} m")
        if self.tool_joint_od is not None and self.tool_joint_od < self.od:
            raise ValueError(f"tool_joint_od = {self.tool_joint_od:g} m is smaller than od = {self.od:g} m")
        for name in ("E", "G", "rho", "linear_mass", "joint_length", "tool_joint_length"):
            v = getattr(self, name)
            if v is not None and v <= 0:
                raise ValueError(f"{name} = {v!r}: must be > 0")
        if self.nu is not None and not -1.0 < self.nu < 0.5:
            raise ValueError(f"nu = {self.nu!r}: Poisson's ratio must be within (−1, 0.5)")
        if self.E is not None and self.G is not None and self.nu is not None:
            nu = self.E / (2 * self.G) - 1
            if abs(nu - self.nu) > 0.02:
                raise ValueError(f"E, G and nu disagree (E/(2G) − 1 = {nu:.3f}, nu = {self.nu:g}); give two of them")
        return self

    def _check_motor(self):
        L = self.length
        if self.bend_position is not None:
            if L == "fill" or not 0 < self.bend_position < L:
                raise CaseError("bend_position", f"{self.bend_position:g} m",
                                f"inside the motor, 0–{L if L == 'fill' else f'{L:g}'} m above its bottom "
                                "(bends at its very ends are kinks of the neighbours)")
        elif self.bend_angle:
            raise CaseError("bend_position", None, "the distance of the bend above the motor's bottom "
                            f"(the motor has a bend of {math.degrees(self.bend_angle):g}°)")
        if self.motor_speed is not None and self.speed_ratio is not None:
            raise CaseError("speed_ratio", self.speed_ratio, "either motor_speed or speed_ratio, not both")
        if self.speed_ratio is not None and not self.speed_ratio > 0:
            raise CaseError("speed_ratio", f"{self.speed_ratio * 1e-3 / (2 * math.pi):g} rev/L",
                            "> 0 rotor revolutions per volume of mud")
        if self.motor_speed is not None and not self.motor_speed > 0:
            raise CaseError("motor_speed", f"{self.motor_speed * 30 / math.pi:g} rpm", "> 0 rpm")

    def rotor_speed(self, flow_rate: float | None) -> float | None:
        """Rotor speed relative to the housing (rad/s) of a motor: ``motor_speed``, or
        ``speed_ratio`` (rad/m³) × ``flow_rate`` (m³/s); None when neither is known."""
        if self.motor_speed is not None:
            return float(self.motor_speed)
        if self.speed_ratio is not None and flow_rate is not None:
            return float(self.speed_ratio * flow_rate)
        return None

    # --------------------------------------------------------------- derived values (SI)
    @property
    def material(self) -> tuple[float, float, float]:
        """(E, G, rho) with defaults for steel and the missing modulus derived."""
        E = self.E if self.E is not None else STEEL["E"]
        if self.G is not None:
            G = self.G
        else:
            nu = self.nu if self.nu is not None else STEEL["nu"]
            G = E / (2.0 * (1.0 + nu))
        rho = self.rho if self.rho is not None else STEEL["rho"]
        return E, G, rho

    @property
    def contact_od(self) -> float:
        """Largest diameter that can touch the wall (blade, tool joint or body), m."""
        if self.kind == "stabilizer":
            return float(self.blade_od)
        if self.tool_joint_od is not None:
            return float(self.tool_joint_od)
        return float(self.od)

    @property
    def area(self) -> float:
        return math.pi / 4.0 * (self.od ** 2 - self.id ** 2)

    @property
    def inertia(self) -> float:
        """Second moment of area of the body, m⁴."""
        return math.pi / 64.0 * (self.od ** 4 - self.id ** 4)

    @property
    def computed_linear_mass(self) -> float:
        """Mass per length (kg/m): given, or body plus tool joints averaged over a joint."""
        if self.linear_mass is not None:
            return float(self.linear_mass)
        _, _, rho = self.material
        m = rho * self.area
        if self.tool_joint_od is not None and self.tool_joint_length and self.joint_length:
            tj_id = self.tool_joint_id if self.tool_joint_id is not None else self.id
            extra = math.pi / 4.0 * (self.tool_joint_od ** 2 - tj_id ** 2) - self.area
            m += rho * extra * self.tool_joint_length / self.joint_length
        return m

    def label(self) -> str:
        return self.name or (self.catalogue or self.kind.replace("_", " "))

"""The ``[riser]`` table of a case: the marine riser as a structure of its own.

The riser runs from the tensioner ring (MD 0, the top of the case's ``kind = "riser"`` hole
section) to the subsea wellhead at the seabed. Its length and bore default to that hole
section (one source of truth: the bore the string touches is the riser's ID); the water depth
is ``[sea].water_depth``, so the top ``length − water_depth`` metres are in air.

* top tension: ``top_tension`` (a force) or ``top_tension_factor`` × the riser's weight in
  air (seed 003 §2.1: "the upper tension and gravity are roughly equal": factor 1.0, the
  default); stroke-dependent with ``tensioner_stiffness`` k_t: T = T₀ + k_t (u_top − u_vessel)
  (u down positive: the tension grows as the tensioner strokes out);
* ``top_joint`` / ``bottom_joint``: ``"free"`` (ball joint), ``"fixed"`` or a rotational
  stiffness (``"100 kN*m/rad"``, a flex joint). Seed 003 Table 2: universal joint at the
  platform (free), fixed at the wellhead;
* the vessel at the top: a mean offset and a surge (sinusoidal, along ``[sea].direction``),
  and a heave (seen through the tensioner stiffness only: an ideal tensioner, k_t = 0, keeps
  the tension whatever the heave);
* internal mud (``mud_density``, default the case's ``[mud]``), buoyancy of the submerged part
  (effective weight (ρ_s A_s + ρ_m A_i − ρ_w A_o) g), added mass C_a ρ_w A_o.
"""
from __future__ import annotations

from typing import Literal, Optional, Union

from pydantic import model_validator

from ..errors import CaseError
from ..quantities import Angle, Density, FrozenModel, Length, Number, Pressure, Stiffness, Time, Torque, Force
from ..sea.spec import SeaSpec, parse_table

__all__ = ["RiserSpec", "VesselSpec", "riser_setup"]

Joint = Union[Literal["free", "fixed"], Torque]


class VesselSpec(FrozenModel):
    offset: Length = 0.0
    offset_direction: Angle = 0.0
    surge_amplitude: Length = 0.0
    surge_period: Time = 10.0
    heave_amplitude: Length = 0.0
    heave_period: Time = 10.0


class RiserSpec(FrozenModel):
    length: Optional[Length] = None          # default: bottom of the riser hole section
    od: Length
    id: Optional[Length] = None              # default: diameter of the riser hole section
    E: Pressure = 210e9
    nu: Number = 0.29                        # seed 003 Table 1
    density: Density = 7850.0
    top_tension: Optional[Force] = None
    top_tension_factor: Optional[Number] = None
    tensioner_stiffness: Stiffness = 0.0
    top_joint: Joint = "free"
    bottom_joint: Joint = "fixed"
    mud_density: Optional[Density] = None
    added_mass_coefficient: Number = 1.0
    element_length: Length = 5.0
    damping_ratio: Number = 0.02
    vessel: VesselSpec = VesselSpec()
    duration: Time = 30.0
    time_step: Time = 0.02

    @model_validator(mode="after")
    def _check(self):
        if self.top_tension is not None and self.top_tension_factor is not None:
            raise CaseError("top_tension", self.top_tension, "give top_tension or top_tension_factor, not both")
        for name in ("od", "element_length", "E", "density", "duration", "time_step"):
            if not getattr(self, name) > 0:
                raise CaseError(name, getattr(self, name), "> 0")
        if self.top_tension is not None and self.top_tension < 0:
            raise CaseError("top_tension", self.top_tension, "a tension >= 0 N (the tensioner pulls)")
        if self.top_tension_factor is not None and self.top_tension_factor < 0:
            raise CaseError("top_tension_factor", self.top_tension_factor, ">= 0 (times the riser's weight in air)")
        if self.tensioner_stiffness < 0:
            raise CaseError("tensioner_stiffness", self.tensioner_stiffness, ">= 0 N/m")
        if not 0 <= self.damping_ratio < 1:
            raise CaseError("damping_ratio", self.damping_ratio, "a structural damping ratio in [0, 1)")
        if self.added_mass_coefficient < 0:
            raise CaseError("added_mass_coefficient", self.added_mass_coefficient, ">= 0")
        for name in ("top_joint", "bottom_joint"):
            v = getattr(self, name)
            if not isinstance(v, str) and v < 0:
                raise CaseError(name, v, "'free', 'fixed' or a rotational stiffness >= 0 N*m/rad")
        return self


def riser_setup(case) -> tuple[RiserSpec, SeaSpec]:
    """Validate ``case.riser`` and ``case.sea`` together with the case's riser hole section.

    Fills length and ID from the riser hole section, checks the water depth against the
    riser (the wellhead is at the seabed: a water depth beyond the riser is refused) and the
    bore against the string's hole.
    """
    if case.riser is None:
        raise CaseError("riser", None, "a [riser] table (od, top tension, joints) for a riser model")
    if case.sea is None:
        raise CaseError("sea", None, "a [sea] table (water_depth at least) for a riser model")
    riser = parse_table(RiserSpec, case.riser, "riser")
    sea = parse_table(SeaSpec, case.sea, "sea")
    secs = [s for s in case.hole().sections if s.kind == "riser"]
    fill = {}
    if secs:
        bore_length = secs[-1].md_bottom - secs[0].md_top
        if riser.length is None:
            fill["length"] = bore_length
        elif abs(riser.length - bore_length) > 1e-6:
            raise CaseError("riser.length", riser.length, f"the length of the riser hole section, {bore_length:g} m "
                                                          "(or omit riser.length)")
        if riser.id is None:
            fill["id"] = secs[0].diameter
        elif abs(riser.id - secs[0].diameter) > 1e-6:
            raise CaseError("riser.id", riser.id, f"the bore of the riser hole section, {secs[0].diameter * 1e3:g} mm "
                                                  "(or omit riser.id)")
    elif riser.length is None or riser.id is None:
        raise CaseError("riser.length", riser.length, "a length and id, or a hole section of kind 'riser'")
    if fill:
        riser = riser.model_copy(update=fill)
    if not riser.od > riser.id > 0:
        raise CaseError("riser.id", riser.id, f"a bore > 0 and smaller than the od {riser.od * 1e3:g} mm")
    if sea.water_depth > riser.length:
        raise CaseError("sea.water_depth", sea.water_depth,
                        f"at most the riser length {riser.length:g} m (the riser reaches from the tensioner above "
                        "the water to the wellhead on the seabed)")
    return riser, sea

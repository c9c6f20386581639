"""Input parameters of the lumped 8-DOF model (seed 001, Table 1), validated, in SI.

Every field accepts a number (SI) or a string with a unit (``"60 deg"``, ``"40 kN"``,
``"60 rpm"``). The defaults are Table 1 of the paper except where Table 1 is self-contradictory
or silent; each such choice is stated in the field's description and in
``examples/pz5_2d/README.md``.

Validation (raises :class:`~drillstring.errors.CaseError` naming field, value and what is
allowed): clearances > 0, inclination in (0°, 89°] (the model puts the string on the low side
of an inclined hole, 0° has none; the WOB is carried by the axial weight below the neutral
point, which vanishes at 90°), diameters ordered, positive moduli and stiffnesses,
friction coefficients with static ≥ dynamic, and a WOB large enough for the neutral point to
be above the BHA (checked in :func:`drillstring.lumped.derive.derive`, which knows the buoyed
BHA weight, and by :meth:`LumpedParameters.check_neutral_point`).
"""
from __future__ import annotations

import math

from pydantic import Field, ValidationError, model_validator

from ..quantities import (
    Angle, AngularVelocity, Density, Force, FrozenModel, Length, Number, Pressure,
    Stiffness, Velocity,
)
from ..errors import CaseError

__all__ = ["LumpedParameters", "lumped_parameters"]


class LumpedParameters(FrozenModel):
    """Parameters of the lumped model: the string below the neutral point (body 1) and the BHA
    (body 2), each an eccentric rotor in an inclined hole (seed 001, Table 1; SI units)."""

    # --- geometry and materials (Table 1) ---
    eccentricity_string: Length = Field(0.0127, description="e1, mass eccentricity of body 1 (m). Table 1 gives one 'e'; used for both bodies.")
    eccentricity_bha: Length = Field(0.0127, description="e2, mass eccentricity of body 2 (m).")
    youngs_modulus: Pressure = Field(210e9, description="E (Pa)")
    shear_modulus: Pressure = Field(78e9, description="G (Pa)")
    gravity: Number = Field(9.8, description="g (m/s^2), Table 1 value")
    inclination: Angle = Field(math.radians(60.0), description="alpha, hole inclination from vertical (rad)")
    string_od: Length = Field(0.1016, description="D1, drill-pipe body OD (m)")
    string_id: Length = Field(0.0932, description="d1, drill-pipe bore (m)")
    bha_od: Length = Field(0.1016, description="D2, BHA body OD used for mass, stiffness and fluid forces (m). "
                                              "Table 1 lists 0.1016 m, the same as the pipe; kept as printed.")
    bha_id: Length = Field(0.0932, description="d2, BHA bore (m)")
    bha_length: Length = Field(45.0, description="l2, BHA length (m)")
    bit_radius: Length = Field(0.1651, description="R, bit radius = hole radius (m)")
    clearance_string: Length = Field(0.09625, description="s1, radial gap string-wall (m); contact radius of body 1 = R - s1")
    clearance_bha: Length = Field(0.0571, description="s2, radial gap BHA-wall (m); contact radius of body 2 = R - s2")
    clearance_stabilizer: Length = Field(0.02, description="s, radial gap stabilizer-wall (m); switch of eqs. 12/13")
    steel_density: Density = Field(7850.0, description="rho (kg/m^3)")
    mud_density: Density = Field(1500.0, description="rho_f (kg/m^3)")
    # --- contact, friction and bit (Table 1) ---
    wall_stiffness: Stiffness = Field(5e7, description="k_w (N/m). Table 1 prints 5x10^1 N/m, which cannot hold "
                                                       "the string's weight (penetration of km); read as 5x10^7.")
    wall_damping_ratio: Number = Field(0.0, description="viscous damping of the wall contact as a ratio of critical "
                                                        "(k_w with the body's lateral mass); the paper has none (0)")
    static_friction: Number = Field(0.45, description="mu_e, static wall friction")
    dynamic_friction: Number = Field(0.35, description="mu_d, dynamic wall friction")
    bit_friction: Number = Field(0.35, description="u, bit-rock friction (dynamic level); its static level is "
                                                   "u * mu_e / mu_d")
    stribeck_velocity: Velocity = Field(0.05, description="sliding speed over which friction falls from static to "
                                                          "dynamic (m/s); not in Table 1")
    regularization_velocity: Velocity = Field(0.002, description="sliding speed of the smooth sign tanh(v/v_r) (m/s); "
                                                                 "numerical, results checked for independence")
    formation_stiffness: Stiffness = Field(4e6, description="k_f (N/m)")
    formation_amplitude: Length = Field(0.001, description="eta, amplitude of the bottom-hole surface "
                                                           "eta*sin(n_bit*phi2) (m)")
    bit_coefficient: Number = Field(1.0, description="n_bit, lobes of the bottom-hole surface per revolution "
                                                     "(1 for a PDC-type bit, 3 for a tricone)")
    # --- fluid (Table 1) ---
    added_mass_coefficient: Number = Field(1.7, description="C_a, lateral added-mass coefficient")
    drag_coefficient: Number = Field(1.0, description="C_d, lateral drag coefficient (Morison)")
    # --- torsion and axial ---
    torsional_damping: Number = Field(0.0378, description="c, Table 1 'coefficient c' in N*s/rad = N*m*s/rad per metre "
                                                          "of string (plain number, SI): distributed torsional damping, "
                                                          "lumped as c_t = c*L_up (top drive-body 1) and c_td = c*l1 "
                                                          "(body 1-BHA)")
    axial_damping_ratio: Number = Field(0.05, description="c_z as a ratio of critical damping of the axial spring k_z "
                                                          "carrying m1; not in Table 1 (assumed 5 %)")
    # --- operation ---
    top_drive_speed: AngularVelocity = Field(2 * math.pi, description="omega_t (rad/s)")
    wob: Force = Field(40e3, description="static weight on bit (N); sets the length below the neutral point")
    bit_depth: Length = Field(3500.0, description="measured depth of the bit (m); sets the length of the string "
                                                  "above the neutral point (torsional spring k_t). Not in the paper; 3500 m as in the "
                                                  "example case examples/pz5_2d.")
    string_mass_point: Number = Field(0.5, description="ld2/l1: where body 1's mass point lies between the neutral "
                                                       "point (0) and the stabilizer (1)")
    bha_mass_point: Number = Field(0.5, description="ld4/l2: where body 2's mass point lies between the bit (0) "
                                                    "and the stabilizer (1)")

    def __init__(self, **data: object) -> None:
        # pydantic wraps ValueErrors (CaseError is one) in ValidationError; give the typed error back
        try:
            super().__init__(**data)
        except ValidationError as exc:
            raise _case_error(exc) from None

    def replace(self, **changes: object) -> "LumpedParameters":
        """A validated copy with some fields changed (``model_copy`` would skip validation)."""
        return LumpedParameters(**{**self.model_dump(), **changes})

    @model_validator(mode="after")
    def _check(self) -> "LumpedParameters":
        positive = ("youngs_modulus", "shear_modulus", "gravity", "string_od", "bha_od", "bha_length",
                    "bit_radius", "clearance_string", "clearance_bha", "clearance_stabilizer",
                    "steel_density", "wall_stiffness", "formation_stiffness", "stribeck_velocity",
                    "regularization_velocity", "bit_coefficient", "wob", "bit_depth")
        for name in positive:
            v = getattr(self, name)
            if not v > 0:
                raise CaseError(f"lumped.{name}", v, "must be > 0")
        nonneg = ("eccentricity_string", "eccentricity_bha", "string_id", "bha_id", "mud_density",
                  "wall_damping_ratio", "static_friction", "dynamic_friction", "bit_friction",
                  "formation_amplitude", "added_mass_coefficient", "drag_coefficient",
                  "torsional_damping", "axial_damping_ratio", "top_drive_speed")
        for name in nonneg:
            v = getattr(self, name)
            if not v >= 0:
                raise CaseError(f"lumped.{name}", v, "must be >= 0")
        if not 0.0 < self.inclination <= math.radians(89.0) + 1e-12:
            raise CaseError("lumped.inclination", f"{math.degrees(self.inclination):g} deg",
                            "must be in (0, 89] deg: the model rests the string on the low side of an "
                            "inclined hole (0 deg has none) and carries the WOB by the axial weight below "
                            "the neutral point (none in a horizontal hole)")
        for od, bore in (("string_od", "string_id"), ("bha_od", "bha_id")):
            if not getattr(self, bore) < getattr(self, od):
                raise CaseError(f"lumped.{bore}", getattr(self, bore), f"must be < lumped.{od} = {getattr(self, od)} m")
        for gap in ("clearance_string", "clearance_bha", "clearance_stabilizer"):
            if not getattr(self, gap) < self.bit_radius:
                raise CaseError(f"lumped.{gap}", getattr(self, gap), f"must be < bit_radius = {self.bit_radius} m")
        if self.static_friction < self.dynamic_friction:
            raise CaseError("lumped.static_friction", self.static_friction,
                            f"must be >= dynamic_friction = {self.dynamic_friction}")
        if self.mud_density >= self.steel_density:
            raise CaseError("lumped.mud_density", self.mud_density,
                            f"must be < steel_density = {self.steel_density} kg/m3 (the string must sink)")
        for name in ("string_mass_point", "bha_mass_point"):
            v = getattr(self, name)
            if not 0.0 <= v < 1.0:
                raise CaseError(f"lumped.{name}", v, "must be in [0, 1)")
        self.check_neutral_point()
        return self

    # buoyed axial weight of the BHA per metre (N/m); the WOB must exceed this times l2
    def bha_axial_weight(self) -> float:
        """Buoyed weight of the BHA along the hole axis, W2 = rho A2 g (1 - rho_f/rho) cos(alpha) l2 (N)."""
        a2 = math.pi / 4 * (self.bha_od**2 - self.bha_id**2)
        buoy = 1.0 - self.mud_density / self.steel_density
        return self.steel_density * a2 * self.gravity * buoy * math.cos(self.inclination) * self.bha_length

    def check_neutral_point(self) -> None:
        """Raise CaseError unless the neutral point lies above the BHA (WOB > buoyed BHA axial weight)
        and below the surface (string between neutral point and BHA shorter than bit depth)."""
        w2 = self.bha_axial_weight()
        if not self.wob > w2:
            raise CaseError("lumped.wob", f"{self.wob / 1e3:g} kN",
                            f"must exceed the buoyed axial weight of the BHA, {w2 / 1e3:.3g} kN, so that the "
                            "neutral point is above the BHA (the model assumes it)")
        a1 = math.pi / 4 * (self.string_od**2 - self.string_id**2)
        buoy = 1.0 - self.mud_density / self.steel_density
        w1 = self.steel_density * a1 * self.gravity * buoy * math.cos(self.inclination)
        l1 = (self.wob - w2) / w1
        if not l1 + self.bha_length < self.bit_depth:
            raise CaseError("lumped.wob", f"{self.wob / 1e3:g} kN",
                            f"puts the neutral point {l1 + self.bha_length:.0f} m above the bit, above the "
                            f"surface (bit_depth = {self.bit_depth:g} m)")


def _case_error(exc: ValidationError) -> CaseError:
    err = exc.errors()[0]
    loc = ".".join(str(p) for p in err.get("loc", ()))
    field = f"lumped.{loc}" if loc else "lumped"
    inner = (err.get("ctx") or {}).get("error")
    if isinstance(inner, CaseError):
        # our own check (field already named) or a unit error from a quantity field
        return CaseError(inner.field if inner.field.startswith("lumped") else field, inner.value, inner.allowed)
    return CaseError(field, err.get("input"), err.get("msg", "invalid"))


def lumped_parameters(table: dict, file: str | None = None) -> LumpedParameters:
    """Build :class:`LumpedParameters` from a ``[lumped]`` TOML table; errors name the file."""
    try:
        return LumpedParameters(**table)
    except CaseError as exc:
        raise (exc.with_file(file) if file else exc) from None

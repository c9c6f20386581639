"""The case: a frozen, validated, SI description of a well, a string and how it is run.

A case is read from TOML (:func:`drillstring.case.load_case`) or built in Python from the
same models. Derived objects (trajectory, hole, placed string) are built once, on demand, by
:meth:`Case.trajectory`, :meth:`Case.hole` and :meth:`Case.drillstring`; consistency checks
that need them (string longer than the well, a component larger than its hole, hole sections
not covering the string) run when the case is validated.
"""
from __future__ import annotations

import logging
from pathlib import Path
from typing import Annotated, Literal, Optional

from pydantic import ValidationError, AfterValidator, ConfigDict, Field, PrivateAttr, ValidationInfo, field_validator, model_validator

from ..errors import CaseError
from .limits import check_derived, check_limits
from .pydantic_errors import from_validation_error
from ..string.components import ComponentSpec, FlowRate
from ..string.motor import check_motors
from ..string.drillstring import DrillString
from ..well.hole import Hole, HoleSection
from ..well.plan import Segment, WellPlan
from ..well.trajectory import Trajectory
from ..quantities import (Angle, AngularVelocity, Curvature, Density, Force, FrozenModel, Length,
                         Number, Pressure, Stiffness, Torque, Velocity)

__all__ = ["Case", "WellSpec", "SurveyStation", "PlanSpec", "SegmentSpec", "TieIn", "HoleSpec", "RockSpec",
           "MudSpec", "StringSpec", "OperationSpec", "MeshSpec", "MeshZone"]

log = logging.getLogger(__name__)


def _check_friction(v: float) -> float:
    if not 0 <= v <= 2:
        raise ValueError(f"friction = {v!r}: friction coefficient must be within 0–2")
    return v


#: A friction coefficient (holes and operation share the range check).
Friction = Annotated[Number, AfterValidator(_check_friction)]


class SurveyStation(FrozenModel):
    md: Length
    inc: Angle
    azi: Angle


class TieIn(FrozenModel):
    """Position of the first survey station (default: the wellhead)."""

    tvd: Length = 0.0
    north: Length = 0.0
    east: Length = 0.0


class SegmentSpec(FrozenModel):
    kind: Literal["vertical", "hold", "build", "turn", "build_turn"]
    length: Optional[Length] = None
    to_md: Optional[Length] = None
    build_rate: Curvature = 0.0
    turn_rate: Curvature = 0.0
    to_inc: Optional[Angle] = None
    to_azi: Optional[Angle] = None
    inc: Optional[Angle] = None


class PlanSpec(FrozenModel):
    azimuth: Angle = 0.0
    station_step: Length = 10.0
    td: Optional[Length] = None
    segment: list[SegmentSpec]

    def to_plan(self) -> WellPlan:
        segs = tuple(Segment(**s.model_dump()) for s in self.segment)
        return WellPlan(segs, azimuth=self.azimuth, td=self.td, station_step=self.station_step)


class WellSpec(FrozenModel):
    """Exactly one of ``survey`` (inline stations), ``survey_file`` (delimited text, LAS 2.0 or
    WITSML 1.4.1 trajectory; see :mod:`drillstring.well.survey_file`) or ``plan``.
    ``survey_units``: units of survey-file columns that name none (``"ft"`` for MD, or a table
    ``{md = "ft", inc = "deg", azi = "deg"}``); a file whose MD has no unit is refused without it."""

    name: str = ""
    survey: Optional[list[SurveyStation]] = None
    survey_file: Optional[str] = None
    survey_units: Optional[str | dict[str, str]] = None
    plan: Optional[PlanSpec] = None
    tie_in: TieIn = TieIn()

    @model_validator(mode="after")
    def _one_source(self):
        given = [n for n in ("survey", "survey_file", "plan") if getattr(self, n) is not None]
        if len(given) != 1:
            raise ValueError(f"give exactly one of survey, survey_file or plan (got {given or 'none'})")
        return self


class RockSpec(FrozenModel):
    """The rock of a hole section's wall, for the wellbore-stability analysis (seed 002 §2.2)."""

    lithology: str = ""
    strength: Pressure  # [σ] of eq. 7
    clay_thickness: Length = 0.0  # δ of eq. 10 (the string's reach into the wall's soft layer)
    # eq. 7's factors for 0, 100 and 10 000 collisions: F_N = factor × [σ] × S
    fatigue_factors: tuple[Number, Number, Number] = (0.855, 0.85 * 0.8625, 0.85 * 0.75)

    @field_validator("strength")
    @classmethod
    def _strength(cls, v):
        if not 0 < v <= 1e9:
            raise ValueError(f"strength = {v / 1e6!r} MPa: rock strength must be within 0–1000 MPa")
        return v

    @field_validator("clay_thickness")
    @classmethod
    def _clay(cls, v):
        if not 0 <= v <= 0.05:
            raise ValueError(f"clay_thickness = {v * 1e3!r} mm: must be within 0–50 mm")
        return v

    @field_validator("fatigue_factors")
    @classmethod
    def _fatigue(cls, v):
        if not all(0 < f <= 1 for f in v) or not v[0] >= v[1] >= v[2]:
            raise ValueError(f"fatigue_factors = {list(v)!r}: each in (0, 1], not increasing with the collisions")
        return v


class HoleSpec(FrozenModel):
    kind: Literal["riser", "casing", "liner", "open_hole"] = "open_hole"
    name: str = ""
    md_top: Length = 0.0
    md_bottom: Optional[Length] = None  # default: TD
    diameter: Length
    friction: Optional[Friction] = None  # default: operation.friction
    contact_stiffness: Stiffness = 1.0e7
    restitution: Number = 0.5
    # wall law (fem.contact): "smooth" (C¹ onset, the wall cannot pull) or "seed002" (eq. 1 as
    # written: a linear spring-dashpot from first touch, restitution exact)
    contact_law: Literal["smooth", "seed002"] = "smooth"
    rock: Optional[RockSpec] = None  # for `drillstring stability`

    @field_validator("diameter")
    @classmethod
    def _positive(cls, v):
        if v <= 0:
            raise ValueError(f"diameter = {v!r} m: must be > 0")
        return v

    @field_validator("contact_stiffness")
    @classmethod
    def _stiff(cls, v):
        if v <= 0:
            raise ValueError(f"contact_stiffness = {v!r} N/m: must be > 0")
        return v

    @field_validator("restitution")
    @classmethod
    def _rest(cls, v):
        if not 0 < v <= 1:
            raise ValueError(f"restitution = {v!r}: coefficient of restitution must be in (0, 1]")
        return v


class MudSpec(FrozenModel):
    """Drilling fluid. ``density`` 0 for gas/air drilling (buoyancy negligible)."""

    density: Density = 0.0
    added_mass_coefficient: Number = 1.7  # C_a, seed 001 Table 1
    drag_coefficient: Number = 1.0  # C_d, seed 001 Table 1

    @field_validator("density")
    @classmethod
    def _density(cls, v):
        if not 0 <= v <= 3000:
            raise ValueError(f"density = {v!r} kg/m3: must be within 0–3000 kg/m3")
        return v


class StringSpec(FrozenModel):
    reaches_surface: bool = True
    component: list[ComponentSpec]

    @model_validator(mode="after")
    def _bit_first(self):
        kinds = [c.kind for c in self.component]
        if "bit" in kinds[1:]:
            raise ValueError("the bit must be the first component (components are listed bit first)")
        return self


class OperationSpec(FrozenModel):
    """How the string is run. Signs: WOB compressive positive; RPM clockwise from above."""

    wob: Force = 0.0
    rpm: AngularVelocity = 0.0
    hook_speed: Velocity = 0.0  # + pulling out (up), − running in
    torque_on_bit: Torque = 0.0
    bit_depth: Optional[Length] = None  # default: TD
    friction: Friction = 0.25
    flow_rate: Optional[FlowRate] = None  # mud through the string (a motor's speed_ratio needs it)
    mode: Literal["drilling", "off_bottom", "tripping_out", "tripping_in", "sliding", "back_reaming"] = "drilling"

    @field_validator("wob", "torque_on_bit")
    @classmethod
    def _nonneg(cls, v, info):
        if v < 0:
            raise ValueError(f"{info.field_name} = {v!r}: must be ≥ 0")
        return v


class MeshZone(FrozenModel):
    md_top: Length
    md_bottom: Length
    element_length: Length


class MeshSpec(FrozenModel):
    """Element lengths: per MD zone (seed 000: 8.5 m vertical, 6 m deflecting/horizontal),
    a default elsewhere, and a shorter length in the BHA (everything below the last drill pipe)."""

    element_length: Length = 6.0
    bha_element_length: Length = 1.0
    zone: list[MeshZone] = Field(default_factory=list)

    @model_validator(mode="after")
    def _positive(self):
        for name in ("element_length", "bha_element_length"):
            if getattr(self, name) <= 0:
                raise ValueError(f"{name} = {getattr(self, name)!r} m: must be > 0")
        for k, z in enumerate(self.zone):
            if z.element_length <= 0:
                raise ValueError(f"zone[{k}].element_length = {z.element_length!r} m: must be > 0")
            if z.md_bottom <= z.md_top:
                raise ValueError(f"zone[{k}]: md_bottom {z.md_bottom:g} m must exceed md_top {z.md_top:g} m")
        return self


class Case(FrozenModel):
    """A whole case. Build in Python or with :func:`drillstring.case.load_case`."""

    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True)

    name: str
    description: str = ""
    source: str = ""  # which seed and table the case follows
    model: Literal["fem", "lumped", "torsion"] = "fem"
    display_units: Literal["si", "field"] = "si"  # tables, CSVs, figures, report (CLI --units overrides)
    g: float = 9.80665
    well: WellSpec
    hole_sections: list[HoleSpec] = Field(alias="hole")  # [[hole]] in TOML
    mud: MudSpec = MudSpec()
    string: StringSpec
    operation: OperationSpec = OperationSpec()
    mesh: MeshSpec = MeshSpec()
    lumped: Optional[dict] = None  # validated by drillstring.lumped.params (model = "lumped")
    simulation: Optional[dict] = None  # validated by drillstring.transient.spec (model = "fem")
    torsion: Optional[dict] = None  # validated by drillstring.torsion.spec (model = "torsion")
    sweep: Optional[dict] = None  # [sweep] limits of the operating-window map (drillstring.sweep.maps); not hashed
    sea: Optional[dict] = None  # validated by drillstring.sea.spec (riser in the sea, seed 003)
    riser: Optional[dict] = None  # validated by drillstring.riser.spec

    _base_dir: Path = PrivateAttr(default_factory=Path.cwd)
    _cache: dict = PrivateAttr(default_factory=dict)

    @model_validator(mode="after")
    def _consistent(self, info: ValidationInfo):
        if info.context and "base_dir" in info.context:
            self._base_dir = Path(info.context["base_dir"])
        check_limits(self)      # plausibility of every numeric field (case.limits)
        # build the derived objects now so that inconsistent input fails at load time
        self.drillstring()
        check_motors(self)
        check_derived(self)     # survey depths, dogleg severity, eccentricity within the clearance
        return self

    def replace(self, **changes) -> "Case":
        """A new, re-validated case with top-level or dotted fields replaced.

        ``case.replace(**{"operation.wob": 60e3, "mud.density": 1200.0})``; list items by
        index, e.g. ``"hole.0.friction"``. Derived objects are rebuilt for the new case.

        Friction precedence: a hole section's own ``friction`` wins over ``operation.friction``
        (which is only the default of sections without one). Replacing ``operation.friction``
        on a case whose sections carry their own logs a warning naming them; the key
        ``friction`` sets one coefficient everywhere (the operation's and every section's).

        Raises :class:`CaseError` for a key that names no field (a typo) and for a value the
        case refuses.
        """
        data = self.model_dump(by_alias=True)
        for key, value in changes.items():
            if key == "friction":
                data["operation"]["friction"] = value
                for h in data["hole"]:
                    h["friction"] = value
                continue
            parts = key.split(".")
            if parts[0] == "hole_sections":
                parts[0] = "hole"
            free = parts[0] in ("simulation", "lumped", "torsion")   # free tables, checked by their models
            target = data
            for depth, p in enumerate(parts):
                last = depth == len(parts) - 1
                if isinstance(target, list):
                    if not (p.lstrip("-").isdigit() and -len(target) <= int(p) < len(target)):
                        raise CaseError(f"replace({key!r})", value,
                                        f"{'.'.join(parts[:depth]) or 'case'} has items 0–{len(target) - 1}")
                    p = int(p)
                elif not isinstance(target, dict) or (p not in target and not free):
                    here = ".".join(parts[:depth]) or "case"
                    fields = sorted(target) if isinstance(target, dict) else []
                    raise CaseError(f"replace({key!r})", value,
                                    f"no field {p!r} in {here}" + (f"; fields are {', '.join(fields)}" if fields else ""))
                if last:
                    target[p] = value
                else:
                    if free and isinstance(target, dict) and target.get(p) is None:
                        target[p] = {}
                    target = target[p]
        if "operation.friction" in changes and "friction" not in changes:
            own = [f"hole.{k} ({h.name or h.kind}: {h.friction:g})" for k, h in enumerate(self.hole_sections)
                   if h.friction is not None and f"hole.{k}.friction" not in changes]
            if own:
                log.warning("replace: operation.friction = %s applies only to hole sections without their own "
                            "friction; %s keep theirs (use the key 'friction' to set every section)",
                            changes["operation.friction"], ", ".join(own))
        try:
            return Case.model_validate(data, context={"base_dir": str(self._base_dir)})
        except ValidationError as exc:
            raise from_validation_error(exc, data, None) from None

    # ------------------------------------------------------------------ derived objects
    def _cached(self, key, build):
        if key not in self._cache:
            self._cache[key] = build()
        return self._cache[key]

    def trajectory(self) -> Trajectory:
        """The well path (minimum curvature)."""
        return self._cached("trajectory", self._build_trajectory)

    def _build_trajectory(self) -> Trajectory:
        w = self.well
        tie = (w.tie_in.north, w.tie_in.east, w.tie_in.tvd)
        if w.plan is not None:
            md, inc, azi = w.plan.to_plan().stations()
            return Trajectory(md, inc, azi, tie, field="well.plan")
        if w.survey is not None:
            st = w.survey
            return Trajectory([s.md for s in st], [s.inc for s in st], [s.azi for s in st], tie, field="well.survey")
        path = Path(w.survey_file)
        if not path.is_absolute():
            path = self._base_dir / path
        from ..well.survey_file import read_survey   # csv/LAS/WITSML readers (xml): only for survey files
        md, inc, azi = read_survey(path, w.survey_units)
        return Trajectory(md, inc, azi, tie, field=f"well.survey_file ({path.name})")

    @property
    def td(self) -> float:
        return self.trajectory().td

    @property
    def bit_depth(self) -> float:
        bd = self.operation.bit_depth
        return self.td if bd is None else bd

    @property
    def friction(self) -> float:
        return self.operation.friction

    def hole(self) -> Hole:
        """The hole sections, defaults filled in (bottom of the last section = TD)."""
        return self._cached("hole", self._build_hole)

    def _build_hole(self) -> Hole:
        td = self.td
        secs = []
        for k, h in enumerate(self.hole_sections):
            bottom = td if h.md_bottom is None else h.md_bottom
            secs.append(HoleSection(h.kind, h.md_top, bottom, h.diameter,
                                    self.operation.friction if h.friction is None else h.friction,
                                    h.contact_stiffness, h.restitution, h.name))
        return Hole(secs)

    def drillstring(self) -> DrillString:
        """The string placed with its bit at the bit depth, checked against well and hole."""
        return self._cached("drillstring", self._build_drillstring)

    def _build_drillstring(self) -> DrillString:
        traj = self.trajectory()
        bit_md = self.bit_depth
        if bit_md > traj.td + 1e-6:
            raise CaseError("operation.bit_depth", bit_md, f"beyond TD of the well ({traj.td:g} m)")
        top = traj.top if self.string.reaches_surface else 0.0
        if self.string.reaches_surface and traj.top > 1e-9:
            raise CaseError("well", f"survey starts at MD {traj.top:g} m",
                            "a string that reaches surface needs a survey from MD 0; set "
                            "string.reaches_surface = false for a BHA-only model")
        ds = DrillString(self.string.component, bit_md, reaches_surface=self.string.reaches_surface, top_md=top)
        if ds.top_md < traj.top - 1e-6:
            raise CaseError("string.component", f"{ds.length:.2f} m in all",
                            f"the string reaches above the first survey station (MD {traj.top:g} m)")
        hole = self.hole()
        lo, hi = hole.sections[0].md_top, hole.td
        if ds.top_md < lo - 1e-6 or ds.bit_md > hi + 1e-6:
            raise CaseError("hole", f"{lo:g}–{hi:g} m",
                            f"the hole sections must cover the string ({ds.top_md:g}–{ds.bit_md:g} m)")
        ds.check_fits(hole)
        return ds

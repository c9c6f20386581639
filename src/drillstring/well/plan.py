"""Well-plan generator: the shapes the papers vary, turned into survey stations.

A plan is a list of segments from a start point (normally the wellhead, vertical):

* ``hold`` — constant inclination and azimuth (``vertical`` is a hold at 0°);
* ``build`` — inclination changes at a constant rate (°/30 m; negative to drop);
* ``turn`` — azimuth changes at a constant rate;
* ``build_turn`` — both at once.

Each segment ends at the first of: its ``length``, its end depth ``to_md``, or the target
angle (``to_inc`` / ``to_azi``) being reached; the whole plan may be cut at ``td``. A constant
build at fixed azimuth is a circular arc, exactly what minimum curvature represents, so the
stations reproduce it exactly; every segment is sampled every ``station_step``.

Seed 000's study needs the deflecting section's curvature varied (1–12°/30 m) while the
rest of the well stays as designed: :func:`replace_build_rate` changes the rate of one segment
and keeps the kick-off, target inclination and total depth.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import CaseError
from .trajectory import Trajectory

__all__ = ["Segment", "WellPlan", "replace_build_rate"]

_KINDS = ("hold", "vertical", "build", "turn", "build_turn")


@dataclass(frozen=True)
class Segment:
    """One plan segment (SI: m, rad, rad/m). See the module docstring for end conditions."""

    kind: str
    length: float | None = None
    to_md: float | None = None
    build_rate: float = 0.0
    turn_rate: float = 0.0
    to_inc: float | None = None
    to_azi: float | None = None
    inc: float | None = None  # hold segments: start a hold at this inclination (a kink if it differs)

    def __post_init__(self) -> None:
        if self.kind not in _KINDS:
            raise CaseError("well.plan.segments.kind", self.kind, f"must be one of {', '.join(_KINDS)}")
        if self.kind in ("build", "build_turn") and self.build_rate == 0.0:
            raise CaseError("well.plan.segments.build_rate", 0.0, "a build segment needs a non-zero rate")
        if self.kind in ("turn", "build_turn") and self.turn_rate == 0.0:
            raise CaseError("well.plan.segments.turn_rate", 0.0, "a turn segment needs a non-zero rate")
        if self.length is not None and self.length <= 0:
            raise CaseError("well.plan.segments.length", self.length, "must be > 0")
        ends = (self.length, self.to_md, self.to_inc, self.to_azi)
        if all(e is None for e in ends):
            raise CaseError("well.plan.segments", self.kind, "a segment needs length, to_md, to_inc or to_azi")


@dataclass(frozen=True)
class WellPlan:
    """A sequence of segments from a start point; :meth:`trajectory` gives the survey."""

    segments: tuple[Segment, ...]
    azimuth: float = 0.0  # rad, initial azimuth (direction of the first build)
    start_md: float = 0.0
    start_inc: float = 0.0
    td: float | None = None
    station_step: float = 10.0  # m

    def stations(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Survey stations (md m, inc rad, azi rad) of the plan."""
        if self.station_step <= 0:
            raise CaseError("well.plan.station_step", self.station_step, "must be > 0")
        md, inc, azi = self.start_md, self.start_inc, self.azimuth
        out_md, out_inc, out_azi = [md], [inc], [azi]
        for k, seg in enumerate(self.segments):
            if self.td is not None and md >= self.td - 1e-9:
                break
            if seg.kind in ("hold", "vertical") and seg.inc is not None and abs(seg.inc - inc) > 0:
                inc = seg.inc
                out_inc[-1] = inc
            b = seg.build_rate if seg.kind in ("build", "build_turn") else 0.0
            tr = seg.turn_rate if seg.kind in ("turn", "build_turn") else 0.0
            lengths = []
            if seg.length is not None:
                lengths.append(seg.length)
            if seg.to_md is not None:
                lengths.append(seg.to_md - md)
            if seg.to_inc is not None and b != 0.0:
                lengths.append((seg.to_inc - inc) / b)
            if seg.to_azi is not None and tr != 0.0:
                lengths.append(np.angle(np.exp(1j * (seg.to_azi - azi))) / tr)
            if self.td is not None:
                lengths.append(self.td - md)
            L = min(lengths) if lengths else 0.0
            if L <= 0:
                raise CaseError(f"well.plan.segments[{k}]", seg.kind,
                                f"segment has no length left (starts at MD {md:g} m, inc "
                                f"{np.degrees(inc):.2f}°); check to_md/to_inc against the previous segments")
            # stations every station_step (a hold or fixed-azimuth build is exact anyway)
            n = max(1, int(np.ceil(L / self.station_step - 1e-9)))
            s = np.linspace(0.0, L, n + 1)[1:]
            out_md.extend(md + s)
            out_inc.extend(inc + b * s)
            out_azi.extend(azi + tr * s)
            md, inc, azi = md + L, inc + b * L, azi + tr * L
            if inc < -1e-12 or inc > np.pi + 1e-12:
                raise CaseError(f"well.plan.segments[{k}]", np.degrees(inc), "inclination must stay within 0–180°")
        return np.asarray(out_md), np.clip(np.asarray(out_inc), 0.0, np.pi), np.mod(np.asarray(out_azi), 2 * np.pi)

    def trajectory(self) -> Trajectory:
        md, inc, azi = self.stations()
        return Trajectory(md, inc, azi, field="well.plan")


def replace_build_rate(plan: WellPlan, rate: float, index: int | None = None) -> WellPlan:
    """Return ``plan`` with the build rate (rad/m) of one build segment replaced.

    ``index`` selects the segment; by default the first build segment. The segment keeps its
    target inclination, its ``to_md``/``length`` limits are dropped so the build runs until the
    target is reached, and later segments keep their own end conditions, so the kick-off and TD
    stay as designed and the build section lengthens or shortens with the rate.
    """
    segs = list(plan.segments)
    if index is None:
        builds = [i for i, s in enumerate(segs) if s.kind in ("build", "build_turn")]
        if not builds:
            raise CaseError("well.plan.segments", "no build", "the plan has no build segment to vary")
        index = builds[0]
    seg = segs[index]
    if seg.to_inc is None:
        segs[index] = replace(seg, build_rate=rate)
    else:
        segs[index] = replace(seg, build_rate=rate, length=None, to_md=None)
    return replace(plan, segments=tuple(segs))

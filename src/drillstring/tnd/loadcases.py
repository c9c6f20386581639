"""Load cases of a torque-and-drag check: what happens at the bit and how the pipe moves.

A load case is the force and torque at the bit plus the pipe's velocity at the wall: a hook
speed ``v`` (m/s, positive up) and a rotary speed ``omega`` (rad/s). Friction opposes the
sliding velocity ``(v, omega r)``, so it is split between the axial and the tangential
direction by the ratio of hook speed to pipe surface speed
(:func:`~drillstring.tnd.softstring.friction_split`). The classic cases are its limits:

==================== ========= ============ ====== =====================================
name                 F at bit  T at bit     v      omega
==================== ========= ============ ====== =====================================
pick_up              0         0            +1     0        (tripping out)
slack_off            0         0            -1     0        (tripping in)
rotating_off_bottom  0         0            0      rpm
rotary_drilling      -WOB      TOB          0      rpm      (ROP << pipe surface speed)
sliding              -WOB      TOB          -1     0        (motor; string does not turn)
back_reaming         0         0            +v     rpm      (pulling out while rotating)
==================== ========= ============ ====== =====================================

For pure tripping only the sign of ``v`` matters (written here as +/-1 m/s). In sliding the
motor's reactive torque (TOB) is carried to surface without friction torque, since the string
does not rotate (static friction torque is left out). Back-reaming uses the case's hook speed
(``trip_speed``) and rotary speed, so it lies between pick-up and rotating off bottom.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import CaseError

__all__ = ["LoadCase", "standard_load_cases", "combined", "LOAD_CASE_NAMES"]

LOAD_CASE_NAMES = ("pick_up", "slack_off", "rotating_off_bottom", "rotary_drilling", "sliding", "back_reaming")


@dataclass(frozen=True)
class LoadCase:
    """One load case (SI).

    ``wob`` (N, compression at the bit, >= 0), ``tob`` torque on bit (N*m), ``hook_speed``
    (m/s, + up), ``rpm`` rotary speed (rad/s, >= 0).
    """

    name: str
    wob: float = 0.0
    tob: float = 0.0
    hook_speed: float = 0.0
    rpm: float = 0.0

    def __post_init__(self) -> None:
        for field, value in (("wob", self.wob), ("tob", self.tob), ("hook_speed", self.hook_speed),
                             ("rpm", self.rpm)):
            if not np.isfinite(value):
                raise CaseError(f"load_case.{self.name}.{field}", value, "must be a finite number")
        if self.wob < 0:
            raise CaseError(f"load_case.{self.name}.wob", self.wob, "WOB is a compression at the bit, >= 0 N")
        if self.rpm < 0:
            raise CaseError(f"load_case.{self.name}.rpm", self.rpm, "rotary speed must be >= 0 (clockwise from above)")

    @property
    def bit_force(self) -> float:
        """Axial force at the bit, tension positive (N)."""
        return -self.wob

    @property
    def rotating(self) -> bool:
        return self.rpm > 0.0

    @property
    def moving(self) -> bool:
        return self.hook_speed != 0.0 or self.rpm > 0.0


def combined(name: str, hook_speed: float, rpm: float, wob: float = 0.0, tob: float = 0.0) -> LoadCase:
    """Axial motion and rotation together (friction split by speed ratio)."""
    return LoadCase(name, wob=wob, tob=tob, hook_speed=hook_speed, rpm=rpm)


def standard_load_cases(wob: float = 0.0, tob: float = 0.0, rpm: float = 2 * np.pi,
                        trip_speed: float = 0.3) -> tuple[LoadCase, ...]:
    """The six load cases of the module table.

    Parameters
    ----------
    wob, tob:
        Weight (N) and torque (N*m) on bit for rotary drilling and sliding.
    rpm:
        Rotary speed (rad/s) for the rotating cases; its value matters only in back-reaming
        (default 60 rpm).
    trip_speed:
        Hook speed (m/s, > 0) of back-reaming (default 0.3 m/s, ~1000 m/h).
    """
    if rpm <= 0:
        raise CaseError("operation.rpm", rpm, "rotating load cases need a rotary speed > 0")
    if trip_speed <= 0:
        raise CaseError("operation.hook_speed", trip_speed, "back-reaming needs a hook speed > 0 m/s")
    return (
        LoadCase("pick_up", hook_speed=1.0),
        LoadCase("slack_off", hook_speed=-1.0),
        LoadCase("rotating_off_bottom", rpm=rpm),
        LoadCase("rotary_drilling", wob=wob, tob=tob, rpm=rpm),
        LoadCase("sliding", wob=wob, tob=tob, hook_speed=-1.0),
        LoadCase("back_reaming", hook_speed=trip_speed, rpm=rpm),
    )

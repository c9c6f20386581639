"""The positive-displacement motors of a case: where the bend is, how fast the rotor turns.

A PDM's stator is the housing, part of the string; its rotor drives the bit. The rotor turns
relative to the housing at ``motor_speed`` or ``speed_ratio`` × ``operation.flow_rate``; the
bit turns at the string's rotary speed plus that (fully rotary drilling, seed 004 §2.3:
VR1 = 60 rpm at the top, VR2 = 180 rpm in the motor), or at the rotor speed alone when the
string slides (housing held at a toolface). The rotor's torque on the bit comes back on the
housing as the reactive torque, equal and opposite: the string above the motor carries the
torque on bit whether it rotates or slides.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import CaseError

__all__ = ["Motor", "motors_of", "check_motors", "bit_speed"]


@dataclass(frozen=True)
class Motor:
    """A motor placed in the well (SI): its component index, bend, rotor speed relative to the housing."""

    index: int
    name: str
    md_top: float
    md_bottom: float
    bend_angle: float           # rad
    md_bend: float | None       # MD of the bend (m), None without a bend
    rotor_speed: float          # rad/s, rotor relative to the housing


def check_motors(case) -> None:
    """Every motor of the case has a rotor speed (its own ``motor_speed`` or a speed ratio with
    ``operation.flow_rate``); raises :class:`CaseError` naming the component otherwise."""
    motors_of(case)


def motors_of(case) -> list[Motor]:
    """The motors of the case, bit first."""
    out = []
    flow = getattr(case.operation, "flow_rate", None)
    for k, p in enumerate(case.drillstring().components):
        if p.kind != "motor":
            continue
        spec = getattr(p, "spec", p)
        w = spec.rotor_speed(flow) if hasattr(spec, "rotor_speed") else None
        if w is None:
            given = "speed_ratio without operation.flow_rate" if getattr(spec, "speed_ratio", None) else None
            raise CaseError(f"string.component[{k}].motor_speed", given,
                            "a motor needs its rotor speed: motor_speed (e.g. '180 rpm'), or speed_ratio "
                            "(e.g. '0.5 rev/L') with operation.flow_rate (e.g. '30 L/s')")
        bp = getattr(spec, "bend_position", None)
        md_b = None if bp is None else p.md_bottom - bp
        out.append(Motor(k, p.name or "motor", p.md_top, p.md_bottom, float(getattr(spec, "bend_angle", 0.0)),
                         md_b, float(w)))
    return out


def bit_speed(string_speed: float, motor: Motor | None, sliding: bool = False) -> float:
    """Bit rotary speed (rad/s): the string's plus the rotor's; the rotor's alone when sliding."""
    rotor = 0.0 if motor is None else motor.rotor_speed
    return rotor if sliding else string_speed + rotor


def rpm(w: float) -> float:
    """rad/s → rev/min (for messages)."""
    return w * 30.0 / math.pi

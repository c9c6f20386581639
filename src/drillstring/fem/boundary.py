"""End conditions of the string (seed 000 eqs. 9–11) as fixed DOFs, prescribed motions, loads.

Top (node 0): lateral displacements and bending rotations fixed; axially either a fixed hook
position (the hook load is the reaction) or an applied hook load; torsionally a fixed angle or
an imposed spin speed Ω (θx = Ω t, for transient runs). Bit (last node): lateral displacement
fixed (bit diameter = hole diameter); the bit may tilt (default) or be clamped as seed 000
eq. 11 writes it; axially a WOB (compressive force on the bit), free (off bottom) or a rock
spring. A BHA model cut at the neutral point is the same with the top free axially and loaded
by the axial force found there.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable


from ..errors import CaseError

U, V, W, TX, TY, TZ = range(6)


@dataclass(frozen=True)
class Prescribed:
    """A DOF whose motion is imposed: ``motion(t) -> (value, rate, acceleration)``."""

    dof: int
    motion: Callable[[float], tuple[float, float, float]]


def constant_speed(omega: float, ramp: float = 0.0) -> Callable[[float], tuple[float, float, float]]:
    """Spin angle of a speed ramped linearly from 0 to ``omega`` (rad/s) over ``ramp`` s, then held."""
    def motion(t: float) -> tuple[float, float, float]:
        if ramp > 0.0 and t < ramp:
            return 0.5 * omega * t**2 / ramp, omega * t / ramp, omega / ramp
        return omega * (t - 0.5 * ramp), omega, 0.0
    return motion


@dataclass(frozen=True)
class EndConditions:
    """Drilling end conditions; forces in N (WOB compressive positive), speeds in rad/s."""

    top_axial: str = "fixed"        # "fixed" hook position | "force" hook load
    hook_load: float = 0.0
    top_torsion: str = "fixed"      # "fixed" angle | "speed" imposed Ω (transient)
    top_speed: float = 0.0
    speed_ramp: float = 0.0
    bit_axial: str = "free"         # "free" off bottom | "force" WOB | "spring" rock
    wob: float = 0.0
    rock_stiffness: float = 0.0
    bit_tilt: str = "free"          # "free" | "fixed" (seed 000 eq. 11)
    torque_on_bit: float = 0.0

    def __post_init__(self):
        allowed = {"top_axial": ("fixed", "force"), "top_torsion": ("fixed", "speed"),
                   "bit_axial": ("free", "force", "spring"), "bit_tilt": ("free", "fixed")}
        for name, ok in allowed.items():
            if getattr(self, name) not in ok:
                raise CaseError(f"boundary.{name}", getattr(self, name), f"one of {ok}")
        if self.bit_axial == "spring" and not self.rock_stiffness > 0:
            raise CaseError("boundary.rock_stiffness", self.rock_stiffness, "> 0 N/m for a rock spring")
        if self.wob < 0:
            raise CaseError("boundary.wob", self.wob, ">= 0 N (compression on the bit)")


@dataclass(frozen=True)
class Supports:
    """What the model needs: fixed DOFs, prescribed DOFs, nodal loads and grounded springs (full numbering)."""

    fixed: tuple[int, ...] = ()
    prescribed: tuple[Prescribed, ...] = ()
    loads: dict[int, float] = field(default_factory=dict)
    springs: dict[int, float] = field(default_factory=dict)


def drilling_supports(n_nodes: int, ec: EndConditions) -> Supports:
    """Translate :class:`EndConditions` into :class:`Supports` for a string of ``n_nodes`` nodes.

    Node 0 is the top, node n−1 the bit; axis t points down-hole, so a hook load pulls along −t
    and the WOB pushes the bit along −t.
    """
    top = 0
    bit = 6 * (n_nodes - 1)
    fixed = [top + V, top + W, top + TY, top + TZ, bit + V, bit + W]
    loads: dict[int, float] = {}
    springs: dict[int, float] = {}
    prescribed: list[Prescribed] = []
    if ec.top_axial == "fixed":
        fixed.append(top + U)
    else:
        loads[top + U] = -ec.hook_load
    if ec.top_torsion == "fixed":
        fixed.append(top + TX)
    else:
        prescribed.append(Prescribed(top + TX, constant_speed(ec.top_speed, ec.speed_ramp)))
    if ec.bit_tilt == "fixed":
        fixed += [bit + TY, bit + TZ]
    if ec.bit_axial == "force":
        loads[bit + U] = -ec.wob
    elif ec.bit_axial == "spring":
        springs[bit + U] = ec.rock_stiffness
    if ec.torque_on_bit:
        loads[bit + TX] = loads.get(bit + TX, 0.0) - ec.torque_on_bit
    return Supports(tuple(sorted(set(fixed))), tuple(prescribed), loads, springs)

"""Top boundary of the torsional model: an imposed surface speed, or a top drive with inertia and a
PI speed controller (with an optional motor torque limit).

The speed set point ramps from 0 to the target either as a first-order lag (time constant T, the
filter used by Aarsnes & Shor) or linearly over T. The PI integral of the speed error is the angle
lag Phi_sp(t) - phi_0, known in closed form, so the controller needs no extra state; the law and
its smooth torque limit are :func:`drillstring.controls.pi_torque`, shared with the FE transient.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from drillstring.errors import CaseError



@dataclass(frozen=True)
class SpeedRamp:
    """Set point omega_sp(t) (rad/s) from 0 to ``target`` with ``time_constant`` (s)."""

    target: float
    time_constant: float = 1.0
    kind: Literal["exponential", "linear"] = "exponential"

    def __post_init__(self):
        if not np.isfinite(self.target):
            raise CaseError("top_drive.rpm", self.target, "a finite speed")
        if not (self.time_constant >= 0.0 and np.isfinite(self.time_constant)):
            raise CaseError("top_drive.ramp_time", self.time_constant, "a finite time >= 0 s")
        if self.kind not in ("exponential", "linear"):
            raise CaseError("top_drive.ramp", self.kind, "'exponential' or 'linear'")

    def omega(self, t: float) -> float:
        T, w = self.time_constant, self.target
        if T == 0.0:
            return w
        if self.kind == "exponential":
            return w * (1.0 - np.exp(-t / T))
        return w * min(t / T, 1.0)

    def angle(self, t: float) -> float:
        """Integral of omega_sp from 0 to t (rad)."""
        T, w = self.time_constant, self.target
        if T == 0.0:
            return w * t
        if self.kind == "exponential":
            return w * (t - T * (1.0 - np.exp(-t / T)))
        return w * t * t / (2.0 * T) if t < T else w * (t - 0.5 * T)

    def accel(self, t: float) -> float:
        T, w = self.time_constant, self.target
        if T == 0.0:
            return 0.0
        if self.kind == "exponential":
            return w / T * np.exp(-t / T)
        return w / T if t < T else 0.0


@dataclass(frozen=True)
class ImposedSpeed:
    """The surface node follows the set point exactly (an ideal, infinitely stiff drive)."""

    ramp: SpeedRamp


@dataclass(frozen=True)
class PITopDrive:
    """Top drive: inertia (kg*m^2) driven by tau = kp (omega_sp - omega) + ki (Phi_sp - phi).

    kp in N*m*s/rad, ki in N*m/rad, torque_limit in N*m (inf: none).
    """

    inertia: float
    kp: float
    ki: float
    ramp: SpeedRamp
    torque_limit: float = field(default=np.inf)

    def __post_init__(self):
        if not (self.inertia > 0.0 and np.isfinite(self.inertia)):
            raise CaseError("top_drive.inertia", self.inertia, "a finite inertia > 0 kg*m^2")
        for name in ("kp", "ki"):
            if not (getattr(self, name) >= 0.0 and np.isfinite(getattr(self, name))):
                raise CaseError(f"top_drive.{name}", getattr(self, name), "a finite gain >= 0")
        if not self.torque_limit > 0.0:
            raise CaseError("top_drive.torque_limit", self.torque_limit, "a torque > 0 N*m")

    def motor_torque(self, t: float, phi: float, omega: float):
        """Motor torque (N*m) and its derivatives with respect to phi and omega."""
        # imported here: the law is compiled (numba), and `check` of a torsion case builds this
        # drive without running it (after the first step the import is a dict lookup)
        from drillstring.controls import pi_torque
        return pi_torque(self.ramp.omega(t), self.ramp.angle(t), omega, phi, self.kp, self.ki,
                         self.torque_limit)

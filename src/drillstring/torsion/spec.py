"""The case's ``[torsion]`` table: the off-bottom torsional model run from a case file.

Example (Aarsnes & Shor 2018, Well B; ``examples/torsion_well_b/case.toml``)::

    model = "torsion"
    [torsion]
    f_rat = 0.65                 # kinetic / static friction ratio
    omega_c = "1.5 rad/s"        # stick threshold speed
    viscous_rate = 0.0897        # 1/s: viscous torque rho J rate omega per metre
    max_element = "25 m"
    duration = "60 s"
    dt = "10 ms"
    [torsion.top_drive]
    model = "pi"                 # "imposed" (ideal speed) or "pi" (inertia + PI controller)
    inertia = "2900 kg*m^2"
    kp = 38e3                    # N*m*s/rad
    ki = 100e3                   # N*m/rad
    ramp_time = "1 s"

The static friction coefficient comes from the hole sections, the target speed from
``operation.rpm``.
"""
from __future__ import annotations

import math
from typing import Literal, Optional

from pydantic import ValidationError

from ..errors import CaseError
from ..quantities import AngularVelocity, FrozenModel, Inertia, Length, Number, Time, Torque
from .friction import SoftStringFriction
from .topdrive import ImposedSpeed, PITopDrive, SpeedRamp

__all__ = ["TorsionSpec", "TopDriveSpec", "torsion_spec"]


class TopDriveSpec(FrozenModel):
    model: Literal["imposed", "pi"] = "imposed"
    inertia: Inertia = 2900.0
    kp: Number = 38e3
    ki: Number = 100e3
    torque_limit: Optional[Torque] = None
    ramp_time: Time = 1.0
    ramp: Literal["exponential", "linear"] = "exponential"


class TorsionSpec(FrozenModel):
    f_rat: Number = 0.65
    omega_c: AngularVelocity = 1.5
    width: Optional[AngularVelocity] = None
    omega_reg: Optional[AngularVelocity] = None
    shape: Literal["threshold", "stribeck"] = "threshold"
    viscous_rate: Number = 0.0
    max_element: Length = 25.0
    mass: Literal["consistent", "lumped"] = "consistent"
    duration: Time = 60.0
    dt: Time = 0.01
    profile_interval: Time = 0.5
    top_drive: TopDriveSpec = TopDriveSpec()

    def friction(self, mu: float = 0.3) -> SoftStringFriction:
        """The friction law (its mu is replaced by the hole's coefficients along MD)."""
        return SoftStringFriction(mu, self.f_rat, self.omega_c, self.width, self.omega_reg, self.shape)

    def top(self, rpm: float) -> ImposedSpeed | PITopDrive:
        td = self.top_drive
        ramp = SpeedRamp(rpm, td.ramp_time, td.ramp)
        if td.model == "imposed":
            return ImposedSpeed(ramp)
        return PITopDrive(td.inertia, td.kp, td.ki, ramp,
                          math.inf if td.torque_limit is None else td.torque_limit)


def torsion_spec(case) -> TorsionSpec:
    """Validate ``case.torsion`` (a dict from the case file), errors named ``torsion.<field>``."""
    try:
        spec = TorsionSpec.model_validate(case.torsion or {})
    except ValidationError as exc:
        err = exc.errors(include_url=False)[0]
        field = "torsion." + ".".join(str(p) for p in err["loc"])
        ctx = (err.get("ctx") or {}).get("error")
        if isinstance(ctx, CaseError):
            raise CaseError(field, ctx.value, ctx.allowed) from None
        raise CaseError(field, err.get("input"), err["msg"].removeprefix("Value error, ")) from None
    for name in ("duration", "dt", "max_element", "profile_interval"):
        if getattr(spec, name) <= 0:
            raise CaseError(f"torsion.{name}", getattr(spec, name), "must be > 0")
    if spec.dt > spec.duration:
        raise CaseError("torsion.dt", spec.dt, f"must not exceed the duration {spec.duration:g} s")
    return spec

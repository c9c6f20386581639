"""The ``[sea]`` table of a case: water depth, waves, current, wind, Morison coefficients.

Two load modes (``loads``):

* ``"physical"``: the riser in the sea as it is — waves (``wave.model`` ``airy``, ``stream``
  (raschii) or ``jonswap`` (wavespectra)) and the current profile through Morison's equation
  with the riser's relative velocity, wind drag on the part above the water line.
* ``"paper"``: seed 003's own load, §2.1 eq. 5: the wind (eqs. 1–2), wave (eq. 3, its largest
  value over a cycle) and current (eq. 4) per metre, added into an amplitude A(z) and applied as
  A(z) sin ωt with ω = 2π/T along ``direction``: no relative velocity, no hydrodynamic damping.

The wavelength is never an input of the kinematics: both modes take it from the dispersion
relation of the period and depth (14.05 m at T = 3 s in deep water). A ``wave.length`` in the
case is checked against it: the paper's 3 m at 3 s contradicts it and is refused, with the
dispersion value in the message.
"""
from __future__ import annotations

from typing import Literal, Optional

from pydantic import Field, ValidationError, model_validator

from ..errors import CaseError
from ..quantities import Angle, Density, FrozenModel, Length, Number, Time, Velocity

__all__ = ["SeaSpec", "WaveSpec", "CurrentSpec", "WindSpec", "MorisonSpec", "parse_table"]


class WaveSpec(FrozenModel):
    """``model``: none | airy | stream | jonswap; height H (Hs for jonswap), period T (T_p)."""

    model: Literal["none", "airy", "stream", "jonswap"] = "airy"
    height: Length = 0.0
    period: Time = 10.0
    length: Optional[Length] = None      # checked against the dispersion relation, never used
    order: int = 10                      # stream function: Fourier terms
    gamma: Number = 3.3                  # jonswap peak enhancement
    components: int = 200                # jonswap: number of Airy components
    seed: int = 1                        # jonswap: random phases

    @model_validator(mode="after")
    def _check(self):
        if self.order < 1:
            raise CaseError("order", self.order, "an integer >= 1 (Fourier terms of the stream function)")
        if self.length is not None and not self.length > 0:
            raise CaseError("length", self.length, "a wavelength > 0 m")
        return self


class CurrentSpec(FrozenModel):
    surface: Velocity = 0.0
    seabed: Velocity = 0.0
    profile: Literal["uniform", "linear", "power"] = "uniform"
    exponent: Number = 1.0 / 7.0

    @model_validator(mode="after")
    def _check(self):
        if not self.exponent > 0:
            raise CaseError("exponent", self.exponent, "> 0 (power-law profile U_s ((z + h)/h)^exponent)")
        return self


class WindSpec(FrozenModel):
    """Seed 003 eqs. 1–2: K₁ wind load coefficient, K₂ height coefficient, α = ½ρ_air (N·s²/m⁴)."""

    speed: Velocity = 0.0
    k1: Number = 0.5
    k2: Number = 1.0
    alpha: Number = 0.613


class MorisonSpec(FrozenModel):
    """Drag and inertia coefficients of the riser (C_m = 1 + C_a; DNV-RP-C205 for a smooth cylinder
    at the post-critical Reynolds numbers of a 0.5 m riser in a 1.5 m/s current: C_d ≈ 0.65–1.0;
    1.2 is the common riser-analysis value with marine growth and strakes absent)."""

    cd: Number = 1.2
    cm: Number = 2.0

    @model_validator(mode="after")
    def _check(self):
        for name in ("cd", "cm"):
            if not getattr(self, name) >= 0:
                raise CaseError(name, getattr(self, name), ">= 0")
        return self


class SeaSpec(FrozenModel):
    water_depth: Length
    density: Density = 1025.0
    loads: Literal["physical", "paper"] = "physical"
    direction: Angle = 0.0              # azimuth the waves, current and wind travel towards (from north)
    wave: WaveSpec = WaveSpec(model="none")
    current: CurrentSpec = CurrentSpec()
    wind: WindSpec = WindSpec()
    morison: MorisonSpec = MorisonSpec()
    extra: dict = Field(default_factory=dict, exclude=True)


def _fail(prefix: str, exc: ValidationError):
    err = exc.errors(include_url=False)[0]
    ctx = (err.get("ctx") or {}).get("error")
    loc = ".".join(str(p) for p in err["loc"] if not str(p).startswith("function-"))
    if isinstance(ctx, CaseError):
        field = f"{loc}.{ctx.field}" if loc and not loc.endswith(ctx.field) else (loc or ctx.field)
        return CaseError(f"{prefix}.{field}", ctx.value, ctx.allowed)
    msg = err["msg"].removeprefix("Value error, ")
    if err["type"] == "extra_forbidden":
        msg = f"unknown field (see the [{prefix}] table in docs/case-file.md)"
    elif err["type"] == "missing":
        msg = "required field is missing"
    return CaseError(f"{prefix}.{loc}", err.get("input"), msg)


def parse_table(model, data, prefix: str):
    """Validate a case table (dict) into ``model``; errors name ``<prefix>.<field>``."""
    try:
        return model.model_validate(data or {})
    except ValidationError as exc:
        raise _fail(prefix, exc) from None
    except CaseError as exc:
        field = exc.field if exc.field.startswith(prefix + ".") else f"{prefix}.{exc.field}"
        raise CaseError(field, exc.value, exc.allowed) from None

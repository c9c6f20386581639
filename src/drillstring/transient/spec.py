"""The ``[simulation]`` table of a case: what a transient run of the whole string does.

Everything is converted to SI when the table is validated (the unit types of
:mod:`drillstring.case.quantities`). :func:`simulation_spec` validates ``case.simulation`` and
the checks that need the case (monitor MDs inside the string, a time step the chosen
integrator can take is checked by :func:`drillstring.transient.run.prepare`, which knows the
model); every error is a :class:`~drillstring.errors.CaseError` naming ``simulation.<field>``.

Run kinds (``run``):

* ``drilling`` — bit on bottom against the rock law; the top either at a constant hook load
  (``axial.top = "hook_load"``, default: the hook load that gives ``operation.wob`` in the
  static equilibrium) or at a hook position moving at ``axial.hook_speed`` (``"position"``,
  drilling at constant hook speed; the hook load then follows from the first element's
  stretch, seed 000 eq. 9);
* ``off_bottom`` — bit free, top held at the hook position, string rotating;
* ``tripping_out`` / ``tripping_in`` — bit free, hook moving up / down at ``axial.hook_speed``
  (magnitude; default 0.3 m/s), with or without rotation (``top_drive.rpm`` may be 0).
"""
from __future__ import annotations

import logging
from typing import Literal, Optional

from pydantic import Field, ValidationError, model_validator

from ..quantities import (AngularVelocity, Damping, Force, FrozenModel, Inertia, Length,
                               Number, Stiffness, Time, Torque, Velocity)
from ..errors import CaseError
from ..operations import DEFAULT_TRIP_SPEED, axial_speed, case_mode

__all__ = ["SimulationSpec", "TopDriveSpec", "AxialSpec", "BitSpec", "MonitorSpec", "OutputSpec",
           "DampingSpec", "simulation_spec", "INTEGRATORS"]

log = logging.getLogger(__name__)

INTEGRATORS = ("generalized_alpha", "newmark", "hht", "central_difference")


class TopDriveSpec(FrozenModel):
    """Rotation at the top.

    ``model = "imposed"``: the top spins at a speed ramped linearly from the initial speed to
    ``rpm`` over ``ramp_time`` (the top node's θx is prescribed). ``model = "pi"``: a top drive
    of inertia ``inertia`` driven by a PI speed controller, τ = τ₀ + k_p (Ω_sp − θ̇) +
    k_i (∫Ω_sp dt − θ), smoothly saturated at ``torque_limit``; τ₀ is the static surface torque
    so the run starts in balance. Defaults: inertia 2900 kg·m² (Aarsnes & Shor 2018, Well B,
    validation §6); k_p, k_i are a stiff controller (engineering choice: k_p = 50 kN·m·s/rad
    makes the drive nearly a speed source for a pipe of torsional impedance J√(Gρ) ≈ 1 kN·m·s);
    torque limit 30 kN·m (a common top-drive rating for 4 in pipe).
    """

    model: Literal["imposed", "pi"] = "imposed"
    rpm: Optional[AngularVelocity] = None      # default: operation.rpm
    ramp_time: Time = 0.0                      # 0: start in steady rotation at rpm
    start_rotating: bool = True                # start from the static state rotating at rpm
    inertia: Inertia = 2900.0
    kp: float = 5.0e4                          # N·m·s/rad
    ki: float = 2.0e4                          # N·m/rad
    torque_limit: Torque = 3.0e4

    @model_validator(mode="after")
    def _check(self):
        if self.ramp_time < 0:
            raise CaseError("ramp_time", self.ramp_time, "a time >= 0 s")
        if self.model == "pi":
            for name in ("inertia", "kp", "torque_limit"):
                if not getattr(self, name) > 0:
                    raise CaseError(name, getattr(self, name), "> 0 for a PI top drive")
            if self.ki < 0:
                raise CaseError("ki", self.ki, ">= 0")
        return self


class AxialSpec(FrozenModel):
    """Axial condition at the top.

    ``top = "hook_load"``: a constant force ``hook_load`` pulls the top node up (default: the
    static hook load that gives ``operation.wob``). ``top = "position"``: the hook holds the
    top node and moves it at ``hook_speed`` (+ up / pulling out, − down / running in); the hook
    load is the first element's stretch times EA/l₀ (seed 000 eq. 9). A hook speed with a
    constant hook load is contradictory and refused.

    ``start_sliding`` (drilling at a constant hook load, rate-independent bit): start in steady
    sliding, the static state with the wall friction of the string sliding down at the rock's
    ``bit.rop`` and every node moving at that speed; the default hook load is then that state's
    (the static FE's ``sliding`` load case for the WOB). Default False: the static state at rest,
    without axial wall friction, as a rotating string is (its friction is almost all
    tangential); a sliding run started there must first mobilize the friction dynamically, and a
    hook load held below that state's drops the string at t = 0 (issue 17: at 12 °/30 m the
    vertical pipe falls onto the kick-off and buckles into the wall).
    """

    top: Optional[Literal["hook_load", "position"]] = None   # default from the run kind
    hook_load: Optional[Force] = None
    hook_speed: Optional[Velocity] = None
    speed_ramp_time: Time = 0.0
    start_sliding: bool = False

    @model_validator(mode="after")
    def _check(self):
        if self.top == "hook_load" and self.hook_speed is not None:
            raise CaseError("hook_speed", self.hook_speed,
                            "not with axial.top = 'hook_load': a constant hook load leaves the hook "
                            "free to move; use axial.top = 'position' to impose a hook speed")
        if self.top == "position" and self.hook_load is not None:
            raise CaseError("hook_load", self.hook_load,
                            "not with axial.top = 'position': the hook load then follows from the "
                            "first element's stretch (seed 000 eq. 9)")
        if self.hook_load is not None and self.hook_load < 0:
            raise CaseError("hook_load", self.hook_load, ">= 0 N (tension)")
        if self.speed_ramp_time < 0:
            raise CaseError("speed_ramp_time", self.speed_ramp_time, ">= 0 s")
        return self


class BitSpec(FrozenModel):
    """Bit–rock interaction (only for ``run = "drilling"``). Parameters and their sources:

    Axial (both laws): the rock is a spring ``rock_stiffness`` with a dashpot ``rock_damping``
    acting only while the bit penetrates, so the bit can lift off (bit bounce). Default
    k = 4×10⁶ N/m (seed 001 Table 1, formation stiffness k_f); damping 2×10⁴ N·s/m
    (engineering choice: a damping ratio of ≈ 0.1 of the BHA-on-rock oscillator). The rock
    surface advances at ``rop`` (default 10 m/h, typical of gas drilling).

    ``law = "rate_independent"``: TOB = μ_b WOB R_b · [r + (1 − r) e^(−|ω|/ω_c)] · tanh(ω/ω_reg),
    R_b the bit radius (from the case's bit), μ_b = ``mu_bit`` (default 0.6, the middle of the
    μγ range 0.4–0.8 reported for PDC bits by Detournay, Richard & Shepherd 2008),
    r = ``weakening_ratio`` (default 0.78 = μ_d/μ_s = 0.35/0.45, seed 001 Table 1),
    ω_c = ``omega_c`` (default 1 rad/s) and ω_reg = ``omega_reg`` (default 0.05 rad/s).

    ``law = "rgd"``: Richard, Germay & Detournay (2007): depth of cut d = N (x(t) − x(t − t_N)),
    t_N the time the bit took to turn 2π/N (from the spin history; the regenerative delay);
    WOB = ζ ε a d + W_f and TOB = ε a² d / 2 + μγ a W_f / 2 for d > 0, zero when d ≤ 0 (the bit
    has lost contact with the rock); W_f = σ a l_f ramps in over the first ``d_smooth`` of cut.
    Defaults (Richard et al. 2007, their numerical example): N = 4 blades, ε = 60 MPa, ζ = 0.6,
    σ = 60 MPa, l_f = 1.2 mm (total wear-flat length), μγ = 0.6; a = R_b from the case.
    """

    law: Literal["none", "rate_independent", "rgd"] = "rate_independent"
    rock_stiffness: Stiffness = 4.0e6
    rock_damping: Damping = 2.0e4
    rop: Velocity = 10.0 / 3600.0
    contact_smoothing: Length = 1.0e-4
    mu_bit: Number = 0.6
    weakening_ratio: Number = 0.35 / 0.45
    omega_c: AngularVelocity = 1.0
    omega_reg: AngularVelocity = 0.05
    blades: int = 4
    epsilon: float = 60e6        # Pa, intrinsic specific energy
    zeta: Number = 0.6
    sigma: float = 60e6          # Pa, contact stress under the wear flats
    wear_flat: Length = 1.2e-3
    mu_gamma: Number = 0.6
    d_smooth: Length = 2.0e-5
    history: Time = 5.0          # s of bit position history kept for the delay

    @model_validator(mode="after")
    def _check(self):
        for name in ("rock_stiffness", "contact_smoothing", "omega_c", "omega_reg", "epsilon", "d_smooth",
                     "history"):
            if not getattr(self, name) > 0:
                raise CaseError(name, getattr(self, name), "> 0")
        for name in ("rock_damping", "rop", "mu_bit", "sigma", "wear_flat", "mu_gamma", "zeta"):
            if getattr(self, name) < 0:
                raise CaseError(name, getattr(self, name), ">= 0")
        if not 0 <= self.weakening_ratio <= 1:
            raise CaseError("weakening_ratio", self.weakening_ratio, "within 0–1 (kinetic/static)")
        if self.blades < 1:
            raise CaseError("blades", self.blades, "an integer >= 1")
        return self


class MonitorSpec(FrozenModel):
    """Monitor nodes by MD (nearest node) and/or by node number (0 = top)."""

    md: list[Length] = Field(default_factory=list)
    nodes: list[int] = Field(default_factory=list)
    stabilizers: bool = True    # add the stabilizer blade-centre nodes


class OutputSpec(FrozenModel):
    """Sampling of the results file. ``monitor_interval`` 0: every step."""

    monitor_interval: Time = 0.0
    snapshot_interval: Time = 0.1
    checkpoint_interval: Time = 5.0   # ~15 ms each, and the next step refactorizes
    profile_start: Time = 0.0     # profiles (means, maxima, impacts) from this time on
    # samples buffered before a write (at most 8 MiB per group; also written at every checkpoint,
    # so by default a results segment per checkpoint, written by the store's own thread)
    flush_every: int = 100_000

    @model_validator(mode="after")
    def _check(self):
        for name in ("monitor_interval", "profile_start"):
            if getattr(self, name) < 0:
                raise CaseError(name, getattr(self, name), ">= 0 s")
        for name in ("snapshot_interval", "checkpoint_interval"):
            if not getattr(self, name) > 0:
                raise CaseError(name, getattr(self, name), "> 0 s")
        if self.flush_every < 1:
            raise CaseError("flush_every", self.flush_every, ">= 1")
        return self


class DampingSpec(FrozenModel):
    """Rayleigh damping C = α M + β K₀ (seed 000 section 5 names Rayleigh damping, no values).

    Defaults: β = 2×10⁻⁴ s gives 1 % of critical at 16 Hz and more above (kills the axial and
    torsional high-frequency ringing the paper does not resolve); α = 0 because mass-proportional
    damping brakes rigid-body motion: α M v is a torque α J Ω on a spinning string and top drive
    (900 N·m on a 2900 kg·m² drive at 60 rpm with α = 0.05 1/s) and a drag α m V on a string
    tripped at V. Low lateral modes are damped by the wall contact and friction instead.
    """

    alpha: float = 0.0
    beta: float = 2.0e-4

    @model_validator(mode="after")
    def _check(self):
        if self.alpha < 0 or self.beta < 0:
            raise CaseError("alpha/beta", (self.alpha, self.beta), ">= 0")
        return self


class SimulationSpec(FrozenModel):
    """The ``[simulation]`` table. See the module docstring and the nested tables."""

    run: Literal["drilling", "off_bottom", "tripping_out", "tripping_in"] = "drilling"
    duration: Time = 10.0
    dt: Time = 1.5e-3                   # seed 000 section 3.2
    integrator: Literal["generalized_alpha", "newmark", "hht", "central_difference"] = "generalized_alpha"
    rho_inf: Number = 0.8
    newton_tol: Number = 1e-4           # residual test (relative); displacement test (seed 000 eq. 16) at 1e-2 of it
    newton_max_iter: int = 15
    friction_v_reg: Velocity = 1.0e-2   # regularization speed of wall friction
    # wall friction: the hole's μ is the kinetic coefficient; the static one is μ_s = ratio·μ,
    # falling to μ along a Stribeck curve exp(−(S/v_s)²) in the sliding speed S (fem.contact);
    # seed 001 Table 1: 0.45/0.35 = 1.286. 1: Coulomb friction (the default, as seed 000)
    friction_static_ratio: Number = 1.0
    friction_stribeck_speed: Velocity = 0.1
    wob: Optional[Force] = None         # default: operation.wob
    unbalance: Optional[Length] = None  # mass eccentricity applied to every element (default: components')
    top_drive: TopDriveSpec = TopDriveSpec()
    axial: AxialSpec = AxialSpec()
    bit: BitSpec = BitSpec()
    monitor: MonitorSpec = MonitorSpec()
    output: OutputSpec = OutputSpec()
    damping: DampingSpec = DampingSpec()

    @model_validator(mode="after")
    def _check(self):
        if not self.duration > 0:
            raise CaseError("duration", self.duration, "> 0 s")
        if not self.dt > 0:
            raise CaseError("dt", self.dt, "> 0 s")
        if self.dt > self.duration:
            raise CaseError("dt", self.dt, f"<= duration ({self.duration:g} s)")
        if not 0 <= self.rho_inf <= 1:
            raise CaseError("rho_inf", self.rho_inf, "within 0–1")
        if self.integrator == "hht" and self.rho_inf < 0.5:
            raise CaseError("rho_inf", self.rho_inf, "within 0.5–1 for HHT-α")
        if not self.newton_tol > 0:
            raise CaseError("newton_tol", self.newton_tol, "> 0")
        if self.newton_max_iter < 1:
            raise CaseError("newton_max_iter", self.newton_max_iter, ">= 1")
        if not self.friction_v_reg > 0:
            raise CaseError("friction_v_reg", self.friction_v_reg, "> 0 m/s")
        if not self.friction_static_ratio >= 1:
            raise CaseError("friction_static_ratio", self.friction_static_ratio, ">= 1 (static over kinetic friction)")
        if not self.friction_stribeck_speed > 0:
            raise CaseError("friction_stribeck_speed", self.friction_stribeck_speed, "> 0 m/s")
        if self.run != "drilling" and self.axial.top == "hook_load" and self.run.startswith("tripping"):
            raise CaseError("axial.top", "hook_load", "tripping runs move the hook: use 'position'")
        if self.wob is not None and self.wob < 0:
            raise CaseError("wob", self.wob, ">= 0 N")
        if self.axial.start_sliding and not (self.run == "drilling" and self.top_axial == "hook_load"
                                             and self.bit.law == "rate_independent"):
            raise CaseError("axial.start_sliding", True,
                            "only for run = 'drilling' at a constant hook load (axial.top = 'hook_load') with "
                            "bit.law = 'rate_independent' (its rop is the steady sliding speed)")
        return self

    # derived choices -----------------------------------------------------------------------
    @property
    def top_axial(self) -> str:
        if self.axial.top is not None:
            return self.axial.top
        if self.run == "drilling" and self.axial.hook_speed is None:
            return "hook_load"
        return "position"

    @property
    def hook_velocity(self) -> float:
        """Hook velocity along the hole axis, m/s (+ down-hole), from the run kind."""
        if self.top_axial != "position":
            return 0.0
        speed = self.axial.hook_speed
        trip = abs(DEFAULT_TRIP_SPEED if speed is None else speed)
        if self.run == "tripping_out":       # pulling out: hook speed + up
            return axial_speed(trip)
        if self.run == "tripping_in":
            return axial_speed(-trip)
        # drilling at constant hook speed: + up in the case convention, + down-hole in the model's
        return 0.0 if speed is None else axial_speed(speed)


def _prefix(exc: CaseError, prefix: str) -> CaseError:
    field = exc.field if exc.field.startswith(prefix) else f"{prefix}{exc.field}"
    return CaseError(field, exc.value, exc.allowed, file=exc.file)


def simulation_spec(case) -> SimulationSpec:
    """Validate ``case.simulation`` (a dict or None) into a :class:`SimulationSpec`.

    Checks that need the case: monitor MDs and node numbers inside the string. Errors name
    ``simulation.<field>``.
    """
    data = dict(case.simulation or {})
    # operation.mode is the run's default: one statement of how the string is run
    mode = case_mode(case)
    runs = ("drilling", "off_bottom", "tripping_out", "tripping_in")
    if "run" not in data:
        if mode not in runs:
            raise CaseError("operation.mode", mode, f"the transient runs {', '.join(runs)}: set simulation.run")
        data["run"] = mode
    elif data["run"] != mode:
        log.warning("simulation.run = %r differs from operation.mode = %r: the transient runs %r",
                    data["run"], mode, data["run"])
    try:
        spec = SimulationSpec.model_validate(data)
    except ValidationError as exc:
        err = exc.errors(include_url=False)[0]
        ctx = (err.get("ctx") or {}).get("error")
        loc = ".".join(str(p) for p in err["loc"] if not str(p).startswith("function-"))
        if isinstance(ctx, CaseError):
            field = f"{loc}.{ctx.field}" if loc and not loc.endswith(ctx.field) else (loc or ctx.field)
            raise CaseError(f"simulation.{field}", ctx.value, ctx.allowed) from None
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = "unknown field (see the [simulation] table in examples/jinqian_511_7_h1/simulation_table.toml)"
        raise CaseError(f"simulation.{loc}", err.get("input"), msg) from None
    except CaseError as exc:
        raise _prefix(exc, "simulation.") from None
    ds = case.drillstring()
    for k, md in enumerate(spec.monitor.md):
        if not ds.top_md - 1e-9 <= md <= ds.bit_md + 1e-9:
            raise CaseError(f"simulation.monitor.md[{k}]", md,
                            f"an MD on the string, {ds.top_md:g}–{ds.bit_md:g} m")
    return spec

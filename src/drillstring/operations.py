"""Operations: what the string does, in one vocabulary for every model.

The soft string (:mod:`drillstring.tnd`), the static FE and the modal analysis
(:mod:`drillstring.fem.analysis`) and the transient (:mod:`drillstring.transient`) all read the
case's ``[operation]`` through this module, so a load case means the same to each of them.

Sign conventions (docs/TND.md, "Operations"; the same as the case file's):

* ``hook_speed`` (m/s): **+ up** (pulling out of hole), − down (running in), as
  ``[operation].hook_speed`` and every :class:`LoadCase` write it;
* ``axial_speed`` (m/s): the pipe's velocity along the hole's down-hole tangent ``t``, the
  axis the FE's ``u`` and the transient's hook velocity use: **+ down-hole**, so
  ``axial_speed = -hook_speed`` (:func:`axial_speed`, :attr:`LoadCase.axial_speed`); this is
  the one place the sign flips;
* ``wob`` (N): compression of the rock on the bit, >= 0; the axial force at the bit, tension
  positive, is ``bit_force = -wob``;
* ``tob`` (N*m): torque of the rock on the bit, resisting the rotation, >= 0;
* ``rpm`` (rad/s): rotary speed, >= 0, clockwise seen from above (positive about ``t``);
* ``g`` (m/s^2): the case's ``g`` (:func:`gravity`), for every weight of every model.

A load case is the force and torque at the bit plus the pipe's velocity at the wall: a hook
speed ``v`` and a rotary speed ``omega``. Friction opposes the sliding velocity
``(v, omega r)``, so it is split between the axial and the tangential direction by the ratio of
hook speed to pipe surface speed (:func:`drillstring.tnd.softstring.friction_split`; the FE's
contact law does the same through the kinematic velocity). The classic cases are its limits:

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

from .errors import CaseError

__all__ = ["LoadCase", "standard_load_cases", "combined", "LOAD_CASE_NAMES", "DEFAULT_TRIP_SPEED",
           "DEFAULT_RPM", "G_STANDARD", "axial_speed", "gravity", "case_load_cases", "rotating_case",
           "case_wob", "case_tob", "case_rpm", "rotating_rpm", "case_hook_speed", "case_mode", "BitLoad", "bit_load",
           "TransientOperation", "transient_operation"]

LOAD_CASE_NAMES = ("pick_up", "slack_off", "rotating_off_bottom", "rotary_drilling", "sliding", "back_reaming")

DEFAULT_TRIP_SPEED = 0.3   # m/s, back-reaming hook speed when the case gives none (~1000 m/h)
DEFAULT_RPM = 2 * np.pi    # rad/s (60 rpm), rotating cases when the case gives none
G_STANDARD = 9.80665       # m/s^2, the case's default g


def axial_speed(hook_speed: float) -> float:
    """Pipe velocity along the down-hole tangent (m/s, + down-hole) of a hook speed (m/s, + up)."""
    return -float(hook_speed)


def gravity(case) -> float:
    """The case's gravitational acceleration (m/s^2): ``case.g``, standard gravity without one."""
    g = float(getattr(case, "g", G_STANDARD))
    if not g > 0:
        raise CaseError("g", g, "> 0 m/s2")
    return g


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
    def axial_speed(self) -> float:
        """Pipe velocity along the down-hole tangent (m/s, + down-hole): ``-hook_speed``."""
        return axial_speed(self.hook_speed)

    @property
    def rotating(self) -> bool:
        return self.rpm > 0.0

    @property
    def moving(self) -> bool:
        return self.hook_speed != 0.0 or self.rpm > 0.0


def combined(name: str, hook_speed: float, rpm: float, wob: float = 0.0, tob: float = 0.0) -> LoadCase:
    """Axial motion and rotation together (friction split by speed ratio)."""
    return LoadCase(name, wob=wob, tob=tob, hook_speed=hook_speed, rpm=rpm)


def standard_load_cases(wob: float = 0.0, tob: float = 0.0, rpm: float = DEFAULT_RPM,
                        trip_speed: float = DEFAULT_TRIP_SPEED) -> tuple[LoadCase, ...]:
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


# ---- the case's [operation], read in one place -------------------------------------------------
def case_wob(case) -> float:
    """The case's weight on bit (N, compression at the bit, >= 0; 0 without one)."""
    return float(getattr(case.operation, "wob", 0.0) or 0.0)


def case_tob(case) -> float:
    """The case's torque on bit (N*m, resisting the rotation, >= 0; 0 without one)."""
    return float(getattr(case.operation, "torque_on_bit", 0.0) or 0.0)


def case_rpm(case) -> float:
    """The case's rotary speed (rad/s, >= 0): 0 when the case gives none (the string does not
    turn: the transient, the torsional and the lumped models then start and stay at rest)."""
    return float(getattr(case.operation, "rpm", 0.0) or 0.0)


def rotating_rpm(case) -> float:
    """The rotary speed of a *rotating* state (rad/s, > 0): the case's, 60 rpm (:data:`DEFAULT_RPM`)
    when it gives none (rotating load cases, the modal analysis, the steering sweep)."""
    rpm = case_rpm(case)
    return rpm if rpm > 0 else DEFAULT_RPM


def case_mode(case) -> str:
    """The case's ``operation.mode`` (how the string is run; the transient's default run kind)."""
    return str(getattr(case.operation, "mode", "drilling") or "drilling")


def case_hook_speed(case) -> float:
    """The case's hook speed (m/s, **+ up**, as the case file writes it; 0 without one)."""
    return float(getattr(case.operation, "hook_speed", 0.0) or 0.0)


def _operation(case):
    speed = abs(case_hook_speed(case))
    return case_wob(case), case_tob(case), rotating_rpm(case), speed if speed > 0 else DEFAULT_TRIP_SPEED


def case_load_cases(case) -> tuple[LoadCase, ...]:
    """The standard load cases with the case's WOB, torque on bit, rpm and hook speed (its
    magnitude: back-reaming pulls out); 60 rpm and 0.3 m/s where the case gives none."""
    wob, tob, rpm, trip = _operation(case)
    return standard_load_cases(wob=wob, tob=tob, rpm=rpm, trip_speed=trip)


def rotating_case(case) -> LoadCase:
    """The case's rotating state: rotary drilling with its WOB and TOB, or rotating off bottom
    when it has no WOB (the state the modal analysis linearizes about)."""
    wob, tob, rpm, _ = _operation(case)
    if wob > 0:
        return LoadCase("rotary_drilling", wob=wob, tob=tob, rpm=rpm)
    return LoadCase("rotating_off_bottom", tob=tob, rpm=rpm)


# ---- the steering model's and the transient's loads -------------------------------------------
@dataclass(frozen=True)
class BitLoad:
    """The load a static bit-force model (``post.steering``, ``post.build_tendency``) puts on the
    string: ``wob`` (N, >= 0), ``tob`` (N*m), ``spin`` (rad/s, > 0: the string's speed, which
    only sets the friction direction when rotating)."""

    wob: float
    tob: float
    spin: float


def bit_load(case, wob: float | None = None, rpm: float | None = None) -> BitLoad:
    """The case's WOB, TOB and rotating speed (:func:`rotating_rpm`), each replaced where given."""
    w = case_wob(case) if wob is None else float(wob)
    if not (np.isfinite(w) and w >= 0):
        raise CaseError("operation.wob", w, "a weight on bit >= 0 N (compression at the bit)")
    spin = rotating_rpm(case) if rpm is None else float(rpm)
    if not (np.isfinite(spin) and spin > 0):
        raise CaseError("operation.rpm", spin, "a rotary speed > 0 rad/s for a rotating state")
    return BitLoad(w, case_tob(case), spin)


@dataclass(frozen=True)
class TransientOperation:
    """What a transient run does with the string (SI; axial velocities **+ down-hole**, the
    model's axis: :func:`axial_speed` turns the case's + up hook speeds).

    ``drilling``: the bit on the rock (run ``drilling`` with a bit law); ``wob`` (N): the WOB the
    static state carries (0 off bottom); ``omega`` / ``omega0`` (rad/s): the top's steady speed
    and its speed at t = 0; ``v_hook`` / ``v_hook0`` (m/s): the hook's steady axial velocity and
    the string's axial velocity at t = 0, which also sets the direction of the static state's wall
    friction.
    """

    drilling: bool
    wob: float
    omega: float
    omega0: float
    v_hook: float
    v_hook0: float


def transient_operation(case, spec) -> TransientOperation:
    """The operation of a transient run from the case and its validated ``[simulation]`` table
    (``drillstring.transient.spec.SimulationSpec``): the table's values where it gives them, the
    case's ``[operation]`` (:func:`case_wob`, :func:`case_rpm`) otherwise.

    * rotation: ``top_drive.rpm`` or the case's rpm; at t = 0 that speed when
      ``top_drive.start_rotating``, else at rest;
    * WOB: ``simulation.wob`` or the case's, when drilling; 0 off bottom and tripping;
    * axial: the hook velocity of the run kind (``SimulationSpec.hook_velocity``, + down-hole),
      at t = 0 too unless it is ramped (``axial.speed_ramp_time``). Drilling at a constant hook
      load with ``axial.start_sliding``: the string starts sliding down at the rock's ROP (the
      steady state of drilling without rotation: the static state then carries the sliding wall
      friction, as the static FE's ``sliding`` load case), otherwise at rest (no axial friction).
    """
    td = spec.top_drive
    omega = case_rpm(case) if td.rpm is None else float(td.rpm)
    omega0 = omega if td.start_rotating else 0.0
    v_hook = spec.hook_velocity
    v_hook0 = v_hook if spec.axial.speed_ramp_time == 0 else 0.0
    drilling = spec.run == "drilling" and spec.bit.law != "none"
    wob = (case_wob(case) if spec.wob is None else float(spec.wob)) if drilling else 0.0
    if drilling and getattr(spec.axial, "start_sliding", False):
        v_hook0 = float(spec.bit.rop)      # + down-hole: the rock face's advance
    return TransientOperation(drilling, wob, omega, omega0, v_hook, v_hook0)

"""From a case to the FE models of a transient run (an adapter over :mod:`drillstring.fem`).

Sections and wall contact come from :mod:`drillstring.fem.build` (one construction for the
static, modal and transient models); here are the run's own end conditions, which
``fem.build.fe_model`` does not offer (top drive inertia, prescribed hook and spin motions, bit
terms), the mesh and the monitor nodes.

Spin in curved hole: the FE model carries the spin θx as a scalar along the string
(``fem.geometry.spin_decoupled``), so a string spun through thousands of radians in a bend does
not bend spuriously; ``tests/transient/test_spin_in_bend.py`` guards this for the transient.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from ..errors import CaseError
from ..fem.boundary import Prescribed, Supports
from ..fem.model import PointMass
from ..mesh import build_mesh
from .bitrock import RateIndependentBit, RGDBit
from .monitors import mesh_of, monitor_nodes  # noqa: F401  (here too for run, figures, report, sweep)

log = logging.getLogger(__name__)

U, V, W, TX, TY, TZ = range(6)


@dataclass(frozen=True)
class TopBottom:
    """End conditions of one model (full DOF numbering; node 0 top, last node bit)."""

    top_axial: str          # "fixed" | "load" | "prescribed"
    top_torsion: str        # "fixed" | "prescribed" | "free"
    hook_load: float = 0.0
    wob: float = 0.0        # static load on the bit (compressive)
    tob: float = 0.0        # static torque on the bit (resisting rotation)
    axial_motion: object = None
    spin_motion: object = None


def supports_of(n_nodes: int, tb: TopBottom) -> Supports:
    top, bit = 0, 6 * (n_nodes - 1)
    fixed = [top + V, top + W, top + TY, top + TZ, bit + V, bit + W]
    loads: dict[int, float] = {}
    pres: list[Prescribed] = []
    if tb.top_axial == "fixed":
        fixed.append(top + U)
    elif tb.top_axial == "load":
        loads[top + U] = -tb.hook_load
    else:
        pres.append(Prescribed(top + U, tb.axial_motion))
    if tb.top_torsion == "fixed":
        fixed.append(top + TX)
    elif tb.top_torsion == "prescribed":
        pres.append(Prescribed(top + TX, tb.spin_motion))
    if tb.wob:
        loads[bit + U] = -tb.wob
    if tb.tob:
        loads[bit + TX] = -tb.tob
    return Supports(tuple(sorted(set(fixed))), tuple(pres), loads, {})


def point_masses_top(inertia: float) -> list[PointMass]:
    return [PointMass(0, 0.0, 0.0, inertia)] if inertia > 0 else []


def rotor_speed_of(case) -> float:
    """Rotor speed (rad/s, relative to the housing) of the case's lowest motor, 0 without one."""
    from ..string.motor import motors_of
    m = motors_of(case)
    return m[0].rotor_speed if m else 0.0


class RotorBit(RateIndependentBit):
    """The rate-independent bit law driven by a motor: the bit turns at the housing's spin (the bit
    node's θ̇x, the string) plus the rotor's speed, so the law's velocity weakening sees the bit's
    own speed; its torque acts on the bit node and reaches the string through the housing: the
    reactive torque, equal and opposite to the rotor's torque on the bit (seed 004 §2.3: VR1 on
    the string, VR2 in the motor)."""

    def __init__(self, *args, rotor_speed: float = 0.0, **kw):
        super().__init__(*args, **kw)
        self.rotor = float(rotor_speed)

    def wob_tob(self, t, u, ud, om):
        return super().wob_tob(t, u, ud, om + self.rotor)

    @property
    def compiled_law(self):
        # the fused kernel's law has no rotor term: hide it, so that the run takes the general path
        raise AttributeError("compiled_law")


class RotorRGDBit(RGDBit):
    """The RGD depth-of-cut law driven by a motor: the bit's angle is the housing's (the bit node's
    θx) plus the rotor's, φ = θx + Ω_r (t − t0), Ω_r constant relative to the housing (set by the
    flow), so the blade history and its delay 2π/N follow the bit's total rotation (delay
    2π/(N (θ̇x + Ω_r))) and the torque's regularization sees θ̇x + Ω_r. W and T act on the bit
    node as for :class:`RotorBit`: T on θx is the housing's reactive torque (rotor inertia
    neglected, so the rotor passes the bit's torque to the stator unchanged)."""

    def __init__(self, *args, rotor_speed: float = 0.0, t0: float = 0.0, **kw):
        super().__init__(*args, **kw)
        self.rotor = float(rotor_speed)
        self.t0 = float(t0)

    def bit_angle(self, t, q_full):
        return super().bit_angle(t, q_full) + self.rotor * (t - self.t0)

    def wob_tob(self, d, om):
        return super().wob_tob(d, om + self.rotor)

    def seed_history(self, t0, x0, phi0, omega0, depth):
        """As :meth:`RGDBit.seed_history` with the housing's angle ``phi0`` and spin ``omega0``:
        the history is filled on the bit's total angle and speed."""
        super().seed_history(t0, x0, phi0 + self.rotor * (t0 - self.t0), omega0 + self.rotor, depth)


def rgd_bit_of(n_nodes: int, b, radius: float, dt: float, rotor_speed: float = 0.0) -> RGDBit:
    """The RGD bit term of a run from its ``simulation.bit`` spec ``b`` (bit radius m, step s):
    :class:`RotorRGDBit` when a motor turns the bit (``rotor_speed`` rad/s ≠ 0), else :class:`RGDBit`."""
    args = (n_nodes, b.blades, radius, b.epsilon, b.zeta, b.sigma, b.wear_flat, b.mu_gamma, b.omega_reg,
            b.d_smooth, b.history, dt)
    return RotorRGDBit(*args, rotor_speed=rotor_speed) if rotor_speed else RGDBit(*args)


__all__ = ["TopBottom", "supports_of", "mesh_of", "rotor_speed_of", "RotorBit", "RotorRGDBit", "rgd_bit_of",
           "monitor_nodes", "point_masses_top", "build_mesh"]

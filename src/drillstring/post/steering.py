"""Steering force of a bent-housing motor BHA over one revolution (seed 004, eqs. 10–14).

In fully rotary drilling the housing, and with it the bend, turns with the string, so the
bit's side force sweeps round the hole once per revolution; what steers the well is its mean.
Here the side force is the force of the bit *on the formation* in the hole frame at the bit
(minus the FE reaction that holds the bit's face on the hole axis and minus the wall contact
on the bit's gauge above its face, :func:`drillstring.fem.analysis.bit_reaction`): ``build`` along the high side
(+ builds, − drops), ``walk`` along the right side (+ walks right).

Eq. 10 splits the side force |F_i| at angle ω_i (from the high side towards the right side)
into F_yi = |F_i| cos ω_i (build) and F_xi = |F_i| sin ω_i (walk); eq. 11 sums them over the
n samples of one revolution; eq. 12 gives the mean build-up and drop-off forces, which we read
as the means over all n samples of the positive and of the negative build components
(F_sα+ = Σ max(F_y, 0)/n, F_sα− = Σ max(−F_y, 0)/n, both ≥ 0; the paper's §5.3–5.5 numbers
satisfy F_s ≈ F_sα+ − F_sα−, which this reading reproduces, while eq. 12 as printed would give
two equal and opposite numbers); eq. 13 is the resultant F_s = |Σ F|/n and eq. 14 its direction
α_s = atan2(Σ F_x, Σ F_y), in [0°, 360°) from the high side.

:func:`static_sweep` gives the samples from the static FE at N toolfaces of the bend, equally
spaced over one revolution (a quasi-static revolution: rotating friction, no inertia).
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from ..errors import CaseError
from ..fem.analysis import bit_reaction
from ..fem.build import FEOptions, bit_loads, fe_model
from ..fem.static import StaticOptions, kinematic_velocity, solve_static
from ..operations import bit_load

log = logging.getLogger(__name__)

__all__ = ["SideForces", "SteeringSummary", "decompose", "summarize", "static_sweep", "toolfaces"]


@dataclass(frozen=True)
class SideForces:
    """Bit side force samples over one revolution (N; angles rad).

    ``toolface``: the bend's toolface of each sample (from the high side towards the right
    side); ``build``, ``walk``: the force of the bit on the formation along the high side and
    the right side of the hole at the bit (face and gauge together); ``axial``: the rock's axial
    push on the bit (N, −WOB); ``face``: (n, 2) build and walk of the face alone (the FE's
    support reaction), which differs from the whole when the bit's gauge touches above its face.
    """

    toolface: np.ndarray
    build: np.ndarray
    walk: np.ndarray
    axial: np.ndarray | None = None
    face: np.ndarray | None = None

    @property
    def side_force(self) -> np.ndarray:
        """|F_i| (N)."""
        return np.hypot(self.build, self.walk)

    @property
    def direction(self) -> np.ndarray:
        """ω_i, the side force's own angle from the high side (rad, [0, 2π))."""
        return np.mod(np.arctan2(self.walk, self.build), 2 * np.pi)


@dataclass(frozen=True)
class SteeringSummary:
    """Eqs. 11–14 over the n samples of one revolution (N; direction in rad, [0, 2π))."""

    n: int
    build_total: float        # F_sα = Σ F_yi (eq. 11)
    walk_total: float         # F_sφ = Σ F_xi (eq. 11)
    build_mean: float         # F_sα+ (eq. 12), ≥ 0
    drop_mean: float          # F_sα− (eq. 12), ≥ 0
    resultant: float          # F_s (eq. 13)
    direction: float          # α_s (eq. 14)
    side_min: float
    side_max: float
    side_mean: float

    @property
    def build_resultant(self) -> float:
        """F_sα / n: the mean build (+) or drop (−) force (N)."""
        return self.build_total / self.n

    @property
    def walk_resultant(self) -> float:
        """F_sφ / n: the mean walk force, + right (N)."""
        return self.walk_total / self.n


def decompose(side_force, omega):
    """Eq. 10: (F_x, F_y) = |F| (sin ω, cos ω): azimuth (walk) and build components (N)."""
    side_force = np.asarray(side_force, float)
    omega = np.asarray(omega, float)
    return side_force * np.sin(omega), side_force * np.cos(omega)


def summarize(forces: SideForces) -> SteeringSummary:
    """Eqs. 11–14 of samples equally spaced over one revolution (see the module docstring)."""
    n = int(np.size(forces.build))
    if n < 1:
        raise CaseError("steering.samples", n, "at least one side-force sample")
    F = forces.side_force
    fx, fy = decompose(F, forces.direction)                 # eq. 10
    s_a, s_p = float(np.sum(fy)), float(np.sum(fx))         # eq. 11
    build = float(np.sum(np.maximum(fy, 0.0))) / n          # eq. 12
    drop = float(np.sum(np.maximum(-fy, 0.0))) / n
    res = math.hypot(s_a, s_p) / n                          # eq. 13
    direction = math.atan2(s_p, s_a) % (2 * math.pi)        # eq. 14, in the right quadrant
    return SteeringSummary(n, s_a, s_p, build, drop, res, direction, float(F.min()), float(F.max()),
                           float(F.mean()))


def toolfaces(n: int) -> np.ndarray:
    """n toolfaces equally spaced over one revolution, 0 first, 2π left out (it is 0 again)."""
    if int(n) != n or n < 1:
        raise CaseError("--toolfaces", n, "a whole number of toolfaces >= 1 (e.g. 36)")
    return 2 * np.pi * np.arange(int(n)) / int(n)


def static_sweep(case, n: int | np.ndarray = 36, rpm: float | None = None, wob: float | None = None,
                 options: FEOptions = FEOptions(), static_options: StaticOptions = StaticOptions(),
                 sliding: bool = False, model=None) -> SideForces:
    """Bit side force from the static FE with the bend at each of ``n`` toolfaces (or the given array, rad).

    ``wob`` (N) and ``rpm`` (rad/s, the string's: the friction direction) default to the case's
    (60 rpm if the case has none); ``sliding``: the string does not turn (friction from a slow
    down-hole slide instead). The case must hold a bent housing, unless a straight BHA is meant
    (then every sample is the same, which the tests use). The previous toolface's equilibrium
    starts the next one.
    """
    tf = toolfaces(n) if np.ndim(n) == 0 else np.asarray(n, float)
    load = bit_load(case, wob, rpm)      # operations: the case's WOB, TOB and rotating speed
    if model is None:
        model, _, _ = fe_model(case, options=options)
    model.set_loads(bit_loads(model, load.wob, load.tob))
    # sliding: friction along the hole (a slow slide down-hole, 1 mm/s; only its direction counts)
    v = kinematic_velocity(model, 1e-3, 0.0) if sliding else kinematic_velocity(model, 0.0, load.spin)
    out = np.zeros((tf.size, 3))
    face = np.zeros((tf.size, 3))
    q = None
    for i, t in enumerate(tf):
        model.set_toolface(t)
        st = solve_static(model, v, q0=q, options=static_options)
        q = st.q
        out[i] = bit_reaction(model, st)
        face[i] = bit_reaction(model, st, face_only=True)
    log.info("steering: %d toolfaces, side force %.1f–%.1f kN", tf.size,
             np.hypot(out[:, 1], out[:, 2]).min() / 1e3, np.hypot(out[:, 1], out[:, 2]).max() / 1e3)
    # the bit pushes the formation opposite to the reaction that holds it on the axis
    return SideForces(tf, -out[:, 1], -out[:, 2], out[:, 0], -face[:, 1:3])

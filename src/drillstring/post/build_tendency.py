"""Build tendency of a BHA: the hole curvature at which the bit stops pushing sideways.

A BHA drills, to first order, the hole curvature at which the side force of its bit in the
plane of interest vanishes: the equilibrium build rate (what BHA programs report, °/30 m). We
find it by placing the case's string in a circular-arc hole through the bit (the bit's own
inclination and azimuth, curving in the plane of the toolface ``tf``: towards the high side
for tf = 0, i.e. building; a negative curvature drops) and solving for the curvature κ at which
the bit force along that direction is zero:

* ``sliding``: the housing held at the toolface tf, friction along the hole;
* ``rotating``: the bend swept over one revolution (N toolfaces, rotating friction), the mean
  build force (F_sα / n of seed 004 eq. 11) in the vertical plane (tf = 0).

The check is the three-point geometry of a rigid bent BHA (:func:`three_point_build_rate`): the
circle through three points held on the hole axis, here the bit and two stabilizers (or the
bend itself as the middle point), with the bend between the bit and the first stabilizer.
"""
from __future__ import annotations

import logging
import math

import numpy as np
from scipy.optimize import brentq

from ..errors import CaseError, ConvergenceError
from ..fem.analysis import bit_reaction
from ..fem.build import FEOptions, bit_loads, fe_model
from ..fem.static import StaticOptions, kinematic_velocity, solve_static
from ..operations import bit_load
from ..well.trajectory import RAD_PER_M_TO_DEG_PER_30M
from .steering import static_sweep, summarize

log = logging.getLogger(__name__)

__all__ = ["arc_case", "build_force", "equilibrium_build_rate", "three_point_build_rate",
           "bent_bha_three_point", "RAD_PER_M_TO_DEG_PER_30M"]


def arc_case(case, curvature: float, toolface: float = 0.0, step: float = 2.0):
    """The case with its well replaced by a circular arc of ``curvature`` (rad/m, + towards
    ``toolface`` from the high side at the bit) ending at the bit with the bit's own direction.

    The arc is sampled every ``step`` m from above the string's top to the bit; minimum
    curvature between points of one arc is that arc, so the hole is the arc exactly.
    """
    ds = case.drillstring()
    traj = case.trajectory()
    md_b = ds.bit_md
    p = traj.at(np.array([md_b]))
    t0, h0, r0 = p.tangent[0], p.high_side[0], p.right_side[0]
    n = math.cos(toolface) * h0 + math.sin(toolface) * r0
    top = ds.top_md - 2 * step
    s = np.unique(np.concatenate([np.arange(0.0, md_b - top, step), [md_b - top]]))   # distance above the bit
    k = float(curvature)
    # walking up-hole from the bit the tangent turns away from n: t(s) = t0 cos κs − n sin κs
    t = np.cos(k * s)[:, None] * t0 - np.sin(k * s)[:, None] * n
    inc = np.degrees(np.arccos(np.clip(t[:, 2], -1.0, 1.0)))
    azi = np.degrees(np.arctan2(t[:, 1], t[:, 0])) % 360.0
    md = md_b - s
    order = np.argsort(md)
    survey = [{"md": float(md[i]), "inc": f"{inc[i]:.12g} deg", "azi": f"{azi[i]:.12g} deg"} for i in order]
    return case.replace(well={"name": f"arc {k * RAD_PER_M_TO_DEG_PER_30M:.3g} deg/30 m", "survey": survey,
                              "survey_file": None, "plan": None,
                              "tie_in": {"tvd": 0.0, "north": 0.0, "east": 0.0}})


def build_force(case, curvature: float, mode: str = "sliding", toolface: float = 0.0, n: int = 12,
                options: FEOptions = FEOptions(), static_options: StaticOptions = StaticOptions()) -> float:
    """Bit force on the formation (N) along the direction ``toolface`` at the bit, in an arc hole of
    ``curvature`` (rad/m) curving that way: sliding at the toolface, or its mean over one revolution."""
    c = arc_case(case, curvature, toolface if mode == "sliding" else 0.0)
    if mode == "rotating":
        return summarize(static_sweep(c, n, options=options, static_options=static_options)).build_resultant
    if mode != "sliding":
        raise CaseError("build_tendency.mode", mode, "'sliding' or 'rotating'")
    model, _, _ = fe_model(c, options=FEOptions(**{**options.__dict__, "toolface": float(toolface)}))
    load = bit_load(c)
    model.set_loads(bit_loads(model, load.wob, load.tob))
    st = solve_static(model, kinematic_velocity(model, 1e-3, 0.0), options=static_options)
    f = -bit_reaction(model, st)              # the bit on the formation
    return float(f[1] * math.cos(toolface) + f[2] * math.sin(toolface))


def equilibrium_build_rate(case, mode: str = "sliding", toolface: float = 0.0, n: int = 12,
                           limit: float = 30.0 / RAD_PER_M_TO_DEG_PER_30M, options: FEOptions = FEOptions(),
                           xtol: float = 1e-3 / RAD_PER_M_TO_DEG_PER_30M) -> float:
    """The curvature (rad/m; + builds towards the toolface, − drops) at which the bit's side force
    along the toolface vanishes; searched within ±``limit`` (default 30°/30 m) to ``xtol``
    (default 0.001°/30 m). Raises :class:`ConvergenceError` when no sign change is found there."""
    f = lambda k: build_force(case, k, mode, toolface, n, options)
    f0 = f(0.0)
    # bracket: walk out from a straight hole in the direction the force points
    sgn = 1.0 if f0 > 0 else -1.0
    a, fa = 0.0, f0
    b = sgn * limit / 16
    while True:
        fb = f(b)
        if fa * fb <= 0:
            break
        if abs(b) >= limit:
            raise ConvergenceError(f"build tendency: the bit side force keeps its sign ({fb:.3g} N) up to "
                                   f"{b * RAD_PER_M_TO_DEG_PER_30M:.3g}°/30 m")
        a, fa, b = b, fb, sgn * min(2 * abs(b), limit)
    lo, hi = sorted((a, b))
    k = brentq(f, lo, hi, xtol=xtol)
    log.info("build tendency (%s, toolface %.0f°): %.3f°/30 m", mode, math.degrees(toolface),
             k * RAD_PER_M_TO_DEG_PER_30M)
    return float(k)


def three_point_build_rate(L1: float, L2: float, gamma: float, L3: float | None = None) -> float:
    """Curvature (rad/m) of the circle through three points of a rigid bent BHA held on the hole axis.

    The bit, a bend of ``gamma`` (rad) ``L1`` above it, and ``L2`` above the bend the first
    stabilizer. With ``L3``: a second stabilizer ``L3`` above the first, straight in line with
    the upper part, and the circle goes through the bit and both stabilizers; without: through
    the bit, the bend and the stabilizer (κ = 2 sin γ / |bit–stabilizer|, ≈ 2γ/(L1 + L2)).
    """
    if not (L1 > 0 and L2 > 0 and gamma >= 0):
        raise CaseError("three_point", (L1, L2, gamma), "L1, L2 > 0 m and a bend angle >= 0")
    A = np.array([0.0, 0.0])
    B = np.array([L1, 0.0])
    u = np.array([math.cos(gamma), math.sin(gamma)])
    C = B + L2 * u
    P = [A, B, C] if L3 is None else [A, C, C + L3 * u]
    return _circumcurvature(*P)


def _circumcurvature(a, b, c) -> float:
    """1/R of the circle through three points (0 for collinear points)."""
    ab, bc, ca = np.linalg.norm(b - a), np.linalg.norm(c - b), np.linalg.norm(a - c)
    cross = (b - a)[0] * (c - a)[1] - (b - a)[1] * (c - a)[0]
    return float(2.0 * abs(cross) / (ab * bc * ca))


def bent_bha_three_point(case) -> dict:
    """L1 (bit to bend), L2 (bend to the first stabilizer's centre), L3 (to the second's, or None)
    and the bend angle of the case's first motor, and the three-point curvatures (rad/m)."""
    ds = case.drillstring()
    motor = next((p for p in ds.components if p.kind == "motor" and p.bend_angle), None)
    if motor is None:
        raise CaseError("string.component", "no bent motor", "a motor with bend_angle > 0")
    md_bend = motor.md_bottom - motor.bend_position
    stabs = [0.5 * (p.md_top + p.md_bottom) for p in ds.components if p.kind == "stabilizer" and p.md_bottom < md_bend]
    if not stabs:
        raise CaseError("string.component", "no stabilizer above the bend", "a stabilizer above the motor's bend")
    L1 = ds.bit_md - md_bend
    L2 = md_bend - stabs[0]
    L3 = stabs[0] - stabs[1] if len(stabs) > 1 else None
    out = {"L1": L1, "L2": L2, "L3": L3, "gamma": motor.bend_angle,
           "bit_bend_stabilizer": three_point_build_rate(L1, L2, motor.bend_angle)}
    if L3 is not None:
        out["bit_two_stabilizers"] = three_point_build_rate(L1, L2, motor.bend_angle, L3)
    return out

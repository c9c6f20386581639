"""The travel range of the transient FE's small-displacement kinematics (issue 17).

The FE's nodes are material points whose axial unknown u (m) runs along their node's tangent
*fixed in space* (:mod:`drillstring.fem.geometry`), and the wall and the pre-bend stay at the
reference MD. A translation u along a build of curvature κ is then, to first order, a rotation
of the build by u·κ about its centre of curvature: the model sees kinks of u·κ at the kick-off
and at the end of the build, and the hook load drifts with the distance travelled (tripping out
it rises) although the physical string barely changes (the soft string of the same material
string shifted by u: +0.06 kN/m in the Jinqian well). Measured
(examples/jinqian_511_7_h1/study_travel.py, README § 1 "Hook-load creep with travel"): the
drift follows distance, not time, it is zero in a straight inclined hole, and it reaches 1 % of
the tripping drag at u·κ_max = 0.0033–0.0059 rad in five wells (3.97–12 °/30 m builds,
0.5–2.3 m of travel). :func:`warn_long_travel` warns when a run's planned travel is beyond that.
"""
from __future__ import annotations

import logging

import numpy as np

log = logging.getLogger(__name__)

# rad: u·κ_max at which the measured creep reached 1 % of the tripping drag (0.0033–0.0059 rad
# in the five wells of the module docstring; the smallest, rounded down)
KINK_LIMIT = 0.003


def max_curvature(node_frames, node_md) -> float:
    """Largest hole curvature between neighbouring nodes (1/m): the angle between their
    tangents (first rows of ``node_frames`` (nn,3,3)) over their MD distance (m)."""
    t = np.asarray(node_frames, float)[:, 0]
    ds = np.diff(np.asarray(node_md, float))
    if ds.size == 0:
        return 0.0
    # the angle from atan2(|t1×t2|, t1·t2): accurate for small and large angles alike
    ang = np.arctan2(np.linalg.norm(np.cross(t[:-1], t[1:]), axis=1), np.sum(t[:-1] * t[1:], axis=1))
    return float(np.max(ang / np.maximum(ds, 1e-12)))


def planned_speed(spec) -> float:
    """Speed (m/s) at which the string travels along the hole in the run: the hook speed where the
    hook moves, the rock's ROP where a hook-load drilling run slides with it, else 0."""
    if spec.top_axial == "position":
        return abs(float(spec.hook_velocity))
    if spec.run == "drilling":
        return abs(float(spec.bit.rop))
    return 0.0


def warn_long_travel(mesh, spec) -> float:
    """Log a warning when the run's planned travel (speed × duration) times the hole's largest
    curvature exceeds :data:`KINK_LIMIT`; return the travel limit (m, inf in a straight hole)."""
    kappa = max_curvature(mesh.node_frames, mesh.node_md)
    limit = KINK_LIMIT / kappa if kappa > 0 else np.inf
    travel = planned_speed(spec) * float(spec.duration)
    if travel > limit:
        log.warning("the string travels %.2f m along the hole in this run (%.3g m/s for %g s); past %.2f m "
                    "(%.3g rad / the hole's largest curvature %.3g deg/30 m) the FE's small-displacement "
                    "kinematics (nodes moving along fixed tangents) make the hook load drift by more than "
                    "1 %% of the drag (issue 17: tripping out at 12 deg/30 m it rises ~3 kN per metre); "
                    "shorten the run or read its results over the first %.2f m", travel, planned_speed(spec),
                    float(spec.duration), limit, KINK_LIMIT, np.degrees(kappa) * 30.0, limit)
    return limit

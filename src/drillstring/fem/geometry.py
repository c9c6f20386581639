"""Along-the-hole geometry: chord frames, node-to-element transformations, pre-bend.

Formulation (chosen for a string that spins through unbounded angles while its lateral motion
stays small, ≤ the radial clearance):

* Nodes sit on the hole axis at MD s_i, each with the hole's local frame (t, h, r) (rows, in
  global [N, E, TVD]). A node's six DOFs are measured in that frame: u along t, v along h,
  w along r, and rotations θx, θy, θz about t, h, r. The frames are fixed in space, so the
  unknowns are small displacements *relative to the hole axis* (rotordynamics style): the spin
  angle θx enters only through its differences along the string (linear torsion) and through
  terms that rotate with it (unbalance, bent housing), so it is never limited to small angles.
* Each element is straight along the chord between its nodes, with its own frame
  (chord tangent first). Its local displacements are d = T q + d_geom − d_free, where T holds
  the 3×3 blocks Q = R_e R_iᵀ (node frame → chord frame) for the translations, and for the
  rotations the same block with the spin axis kept apart (see :func:`spin_decoupled`), d_geom the rotation vectors that
  turn the chord frame into each node frame (the hole's curvature over the element), and
  d_free the stress-free end rotations of the string relative to its chord (zero for straight
  pipe, the bend for a bent housing). A straight pipe lying on a curved hole axis (q = 0) is
  therefore bent by exactly the hole curvature: its element end rotations are ∓κL/2 and its
  moment EIκ.
* The axial (torsional) component of d_geom is dropped: the high-side frame twists with the
  well path's azimuth change, but a string laid into the hole is not twisted by that choice
  of frame; θx is measured relative to the node frames, and the stress-free twist is zero.
"""
from __future__ import annotations

import numpy as np


def chord_frames(node_xyz, node_frames):
    """Chord frames (ne,3,3) with rows [e1 chord tangent, e2, e3] and chord lengths (ne,).

    e2 is the mean of the end high-side vectors made orthogonal to e1, so in a plane build
    the chord frame's second axis is the high side, like the node frames.
    """
    x = np.asarray(node_xyz, float)
    F = np.asarray(node_frames, float)
    d = x[1:] - x[:-1]
    L = np.linalg.norm(d, axis=1)
    e1 = d / L[:, None]
    h = F[:-1, 1] + F[1:, 1]
    e2 = h - np.sum(h * e1, axis=1)[:, None] * e1
    e2 /= np.linalg.norm(e2, axis=1)[:, None]
    e3 = np.cross(e1, e2)
    return np.stack([e1, e2, e3], axis=1), L


def rotation_log(Q):
    """Rotation vectors (…,3) of rotation matrices Q (…,3,3) (axis × angle, angle < π)."""
    Q = np.asarray(Q, float)
    tr = np.trace(Q, axis1=-2, axis2=-1)
    c = np.clip((tr - 1.0) / 2.0, -1.0, 1.0)
    ang = np.arccos(c)
    vee = 0.5 * np.stack([Q[..., 2, 1] - Q[..., 1, 2], Q[..., 0, 2] - Q[..., 2, 0],
                          Q[..., 1, 0] - Q[..., 0, 1]], axis=-1)
    s = np.sin(ang)
    # θ/sin θ → 1 + θ²/6 near zero: the limit of a straight hole is handled explicitly
    fac = np.where(ang > 1e-6, ang / np.where(s > 1e-12, s, 1.0), 1.0 + ang**2 / 6.0)
    return vee * fac[..., None]


def transformations(node_frames, elem_frames):
    """Blocks Q_a, Q_b (ne,3,3) mapping node-frame vectors of the element's ends to chord frame."""
    F = np.asarray(node_frames, float)
    Re = np.asarray(elem_frames, float)
    Qa = np.einsum("eij,ekj->eik", Re, F[:-1])
    Qb = np.einsum("eij,ekj->eik", Re, F[1:])
    return Qa, Qb


def spin_decoupled(Q):
    """Rotation block with the spin axis kept apart: diag(1, R₂(ψ)), ψ the frames' relative roll.

    A rotation vector would mix the node's spin θx into the chord's bending rotations by the
    frame angle (θx·κL/2), so a string twisted through many turns in a bend would bend
    spuriously by θx·κ. A round pipe spun about its own axis does not bend, so the spin is
    carried as a scalar along the string and only the lateral rotations are turned into the
    chord frame. The price is the moment T·κL per node that a torque T exerts when the axis
    turns (a binormal shear T·κ, ~10 N for 5 kN·m in a 3°/30 m build), which is dropped, as
    soft-string and rotordynamics models do.
    """
    psi = np.arctan2(Q[:, 2, 1] - Q[:, 1, 2], Q[:, 1, 1] + Q[:, 2, 2])
    R = np.zeros_like(Q)
    R[:, 0, 0] = 1.0
    R[:, 1, 1] = R[:, 2, 2] = np.cos(psi)
    R[:, 2, 1] = np.sin(psi)
    R[:, 1, 2] = -np.sin(psi)
    return R


def transformation_matrix(Qa, Qb):
    """T (ne,12,12) = blockdiag(Qa, Ra, Qb, Rb): translations by Q, rotations spin-decoupled."""
    ne = Qa.shape[0]
    T = np.zeros((ne, 12, 12))
    for k, Q in enumerate((Qa, spin_decoupled(Qa), Qb, spin_decoupled(Qb))):
        T[:, 3 * k:3 * k + 3, 3 * k:3 * k + 3] = Q
    return T


def geometric_offsets(Qa, Qb):
    """d_geom (ne,12): chord-frame end rotations of the node frames (torsion part dropped)."""
    ne = Qa.shape[0]
    d = np.zeros((ne, 12))
    ra = rotation_log(Qa)
    rb = rotation_log(Qb)
    d[:, 4:6] = ra[:, 1:]
    d[:, 10:12] = rb[:, 1:]
    return d


def straight_line(md, inc=np.pi / 2, azi=0.0):
    """Node positions and frames of a straight hole (for tests and simple rotors).

    inc, azi in rad; the high side of a vertical hole points north, as the foundation defines.
    """
    md = np.asarray(md, float)
    t = np.array([np.sin(inc) * np.cos(azi), np.sin(inc) * np.sin(azi), np.cos(inc)])
    if np.sin(inc) < 1e-12:
        h = np.array([1.0, 0.0, 0.0])
    else:
        h = np.array([-np.cos(inc) * np.cos(azi), -np.cos(inc) * np.sin(azi), np.sin(inc)])
        h = -h if h[2] > 0 else h   # high side points up (−TVD)
    r = np.cross(t, h)
    xyz = md[:, None] * t[None, :]
    F = np.broadcast_to(np.stack([t, h, r]), (md.size, 3, 3)).copy()
    return xyz, F


def plane_arc_well(md, kop, build_rate, inc_max=np.pi / 2, azi=0.0):
    """Vertical to ``kop``, constant build at ``build_rate`` (rad/m) to ``inc_max``, then hold.

    Returns node positions (n,3) and frames (n,3,3) at the given MDs; an exact circular-arc
    trajectory used by the tests (the foundation's minimum-curvature trajectory gives the same
    for a constant build).
    """
    md = np.asarray(md, float)
    s_end = kop + inc_max / build_rate
    inc = np.clip((md - kop) * build_rate, 0.0, inc_max)
    R = 1.0 / build_rate
    # horizontal displacement and TVD along the path, piecewise exact
    sb = np.clip(md - kop, 0.0, s_end - kop)
    hd = R * (1.0 - np.cos(sb / R))
    tvd = np.minimum(md, kop) + R * np.sin(sb / R)
    sh = np.clip(md - s_end, 0.0, None)
    hd = hd + sh * np.sin(inc_max)
    tvd = tvd + sh * np.cos(inc_max)
    ca, sa = np.cos(azi), np.sin(azi)
    xyz = np.stack([hd * ca, hd * sa, tvd], axis=1)
    t = np.stack([np.sin(inc) * ca, np.sin(inc) * sa, np.cos(inc)], axis=1)
    h = np.stack([-np.cos(inc) * ca, -np.cos(inc) * sa, np.sin(inc)], axis=1)
    h = -h   # (−cos i cos a, −cos i sin a, +sin i) points down; the high side points up
    vertical = np.sin(inc) < 1e-12
    h[vertical] = np.array([1.0, 0.0, 0.0])   # vertical hole: high side points north
    r = np.cross(t, h)
    return xyz, np.stack([t, h, r], axis=1)

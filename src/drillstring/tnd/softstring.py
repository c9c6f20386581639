"""Soft-string torque and drag kernel (Johancsik, Friesen & Dawson, SPE 11380, 1984), in 3-D.

The string is a cable lying on the wall of the hole: no bending stiffness, contact all along.
Stations run from surface (index 0) to the bit (index n-1); element ``k`` joins stations
``k`` and ``k+1``. The recursion goes from the bit up. For element ``k`` with the axial force
``F_l`` (tension positive, N) at its lower end:

    N_k   = | F_l * beta_k * b_k + W_k * (e_z - (e_z . t_k) t_k) |          (N)
    F_u   = F_l + w_k * dTVD_k + s_ax,k * mu_k * N_k                         (N)
    T_u   = T_l + c_tq,k * mu_k * N_k * r_k                                  (N*m)

where ``W_k = w_k L_k`` is the buoyed weight of the element, ``t_k`` its mean tangent,
``beta_k`` its dogleg angle and ``b_k`` the unit vector of ``t_lower - t_upper`` (the direction
the tangent turns as one goes down-hole, towards the centre of curvature). ``w_k dTVD_k`` is the
axial weight component integrated exactly along the minimum-curvature arc, so the frictionless
hook load is exactly the buoyed weight times TVD. The friction split ``s_ax`` (signed: +1 when
the pipe moves up, so friction pulls down and adds to the hook load) and ``c_tq`` come from the
direction of the sliding velocity (see :func:`friction_split`).

Tangent vectors carry inclination and azimuth together, so azimuth changes through north
(359 deg -> 1 deg) need no special handling.

With ``helical_ei`` given, the extra wall force of a helically buckled pipe (Mitchell:
``r_c F^2 / (4 E I)`` per length, ``r_c`` radial clearance) is added to ``N`` where the
compression at the element's lower end exceeds its helical limit.

The recursion is explicit in the force at the lower end of each element (as in Johancsik's
paper), so it is first-order accurate in the station spacing; ``tests/tnd`` measures the rate.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["integrate", "integrate_cases", "friction_split", "element_geometry"]


@njit(cache=True)
def _geometry(tangent, scale, dvec, mean):
    """Per element: dogleg scale ``beta / |t_l - t_u|``, ``d = t_l - t_u`` and the unit mean
    tangent. Constant for a station grid, so computed once per grid (:func:`element_geometry`)."""
    for k in range(tangent.shape[0] - 1):
        tu0, tu1, tu2 = tangent[k, 0], tangent[k, 1], tangent[k, 2]
        tl0, tl1, tl2 = tangent[k + 1, 0], tangent[k + 1, 1], tangent[k + 1, 2]
        # dogleg: tangent change lower - upper; its length is 2 sin(beta/2), scale to beta
        d0, d1, d2 = tl0 - tu0, tl1 - tu1, tl2 - tu2
        chord = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        m0, m1, m2 = tu0 + tl0, tu1 + tl1, tu2 + tl2
        mn = math.sqrt(m0 * m0 + m1 * m1 + m2 * m2)
        sc = 0.0
        if chord > 1e-14:
            # beta = 2 atan2(|t_l - t_u|, |t_l + t_u|), accurate up to 180 deg (as well.trajectory)
            sc = 2.0 * math.atan2(chord, mn) / chord
        scale[k] = sc
        dvec[k, 0], dvec[k, 1], dvec[k, 2] = d0, d1, d2
        # mean tangent (unit): the arc's chord direction; an exactly reversed element (mn = 0,
        # refused by the trajectory, reachable only with hand-made tangents) has none: the
        # upper tangent stands in, so the result stays finite
        if mn > 0.0:
            mean[k, 0], mean[k, 1], mean[k, 2] = m0 / mn, m1 / mn, m2 / mn
        else:
            mean[k, 0], mean[k, 1], mean[k, 2] = tu0, tu1, tu2


@njit(cache=True)
def _split(hook_speed, rpm, r_torque, s_ax, c_tq):
    """Friction split of :func:`friction_split` into ``s_ax``, ``c_tq`` (one implementation)."""
    for k in range(r_torque.shape[0]):
        vt = abs(rpm) * r_torque[k]
        speed = math.hypot(hook_speed, vt)
        if speed > 0.0:
            s_ax[k] = hook_speed / speed
            c_tq[k] = vt / speed
        else:
            s_ax[k] = 0.0
            c_tq[k] = 0.0


@njit(cache=True)
def _march(scale, dvec, mean, seg_len, dtvd, w, mu, r_torque, s_ax, c_tq, f_bit, t_bit,
           helical_limit, clearance, ei, use_helical, force, torque, normal, extra):
    """The recursion of the module docstring, bit to surface, into the output rows."""
    n = force.shape[0]
    force[n - 1] = f_bit
    torque[n - 1] = t_bit
    for k in range(n - 2, -1, -1):
        sc = scale[k]
        d0, d1, d2 = dvec[k, 0], dvec[k, 1], dvec[k, 2]
        m0, m1, m2 = mean[k, 0], mean[k, 1], mean[k, 2]
        wk = w[k] * seg_len[k]
        # gravity normal to the mean tangent: W (e_z - (e_z.t) t)
        g0 = -wk * m2 * m0
        g1 = -wk * m2 * m1
        g2 = wk - wk * m2 * m2
        fl = force[k + 1]
        n0 = fl * sc * d0 + g0
        n1 = fl * sc * d1 + g1
        n2 = fl * sc * d2 + g2
        nk = math.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
        ex = 0.0
        if use_helical and -fl > helical_limit[k]:
            ex = clearance[k] * fl * fl / (4.0 * ei[k]) * seg_len[k]
            nk += ex
        extra[k] = ex
        normal[k] = nk
        force[k] = fl + w[k] * dtvd[k] + s_ax[k] * mu[k] * nk
        torque[k] = torque[k + 1] + c_tq[k] * mu[k] * nk * r_torque[k]


@njit(cache=True)
def _integrate(tangent, seg_len, dtvd, w, mu, r_torque, s_ax, c_tq, f_bit, t_bit,
               helical_limit, clearance, ei, use_helical):
    n = tangent.shape[0]
    ne = n - 1
    scale = np.empty(ne)
    dvec = np.empty((ne, 3))
    mean = np.empty((ne, 3))
    _geometry(tangent, scale, dvec, mean)
    force = np.empty(n)
    torque = np.empty(n)
    normal = np.empty(ne)
    extra = np.empty(ne)
    _march(scale, dvec, mean, seg_len, dtvd, w, mu, r_torque, s_ax, c_tq, f_bit, t_bit,
           helical_limit, clearance, ei, use_helical, force, torque, normal, extra)
    return force, torque, normal, extra


@njit(cache=True)
def _integrate_cases(scale, dvec, mean, seg_len, dtvd, w, mu, r_torque, f_bit, t_bit, hook_speed, rpm,
                     helical_limit, clearance, ei, use_helical):
    nc = f_bit.shape[0]
    ne = seg_len.shape[0]
    force = np.empty((nc, ne + 1))
    torque = np.empty((nc, ne + 1))
    normal = np.empty((nc, ne))
    extra = np.empty((nc, ne))
    s_ax = np.empty(ne)
    c_tq = np.empty(ne)
    for c in range(nc):
        _split(hook_speed[c], rpm[c], r_torque, s_ax, c_tq)
        _march(scale, dvec, mean, seg_len, dtvd, w, mu, r_torque, s_ax, c_tq, f_bit[c], t_bit[c],
               helical_limit, clearance, ei, use_helical, force[c], torque[c], normal[c], extra[c])
    return force, torque, normal, extra


def element_geometry(tangent: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Dogleg scale (n-1,), tangent change ``t_lower - t_upper`` (n-1, 3) and unit mean tangent
    (n-1, 3) of the elements between the (n, 3) unit ``tangent`` vectors: what the recursion
    needs of the grid's geometry, computed once per station grid."""
    tangent = np.ascontiguousarray(tangent, dtype=float)
    ne = tangent.shape[0] - 1
    scale, dvec, mean = np.empty(ne), np.empty((ne, 3)), np.empty((ne, 3))
    _geometry(tangent, scale, dvec, mean)
    return scale, dvec, mean


def friction_split(hook_speed: float, rpm: float, r_torque: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split of the friction between the axial and the tangential direction.

    Friction opposes the sliding velocity of the pipe surface on the wall, whose components are
    the hook speed ``v`` (m/s, positive when the pipe moves up) and the surface speed
    ``omega * r`` (m/s) of the pipe at its torque radius.

    Parameters
    ----------
    hook_speed:
        Axial pipe speed (m/s), positive up (tripping out).
    rpm:
        Rotary speed (rad/s), >= 0.
    r_torque:
        Torque radius per element (m).

    Returns
    -------
    s_ax, c_tq:
        Signed axial share (+1 pure pick-up, -1 pure slack-off, 0 pure rotation) and the
        tangential share (0..1) per element; ``s_ax**2 + c_tq**2 = 1`` unless both speeds
        are zero (static: no friction mobilised, both zero).
    """
    r = np.asarray(r_torque, dtype=float)
    flat = np.ascontiguousarray(r.ravel())
    s_ax, c_tq = np.empty(flat.size), np.empty(flat.size)
    _split(float(hook_speed), float(rpm), flat, s_ax, c_tq)
    return s_ax.reshape(r.shape), c_tq.reshape(r.shape)


def integrate(tangent: np.ndarray, md: np.ndarray, tvd: np.ndarray, w: np.ndarray, mu: np.ndarray,
              r_torque: np.ndarray, s_ax: np.ndarray, c_tq: np.ndarray, f_bit: float, t_bit: float,
              helical_limit: np.ndarray | None = None, clearance: np.ndarray | None = None,
              ei: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Integrate axial force and torque from the bit (last station) to surface (first).

    Parameters
    ----------
    tangent:
        (n, 3) unit tangents at the stations, global [N, E, TVD], down-hole.
    md, tvd:
        (n,) measured and true vertical depth of the stations (m), increasing MD.
    w, mu, r_torque:
        (n-1,) buoyed weight per length (N/m), friction coefficient and torque radius (m)
        per element.
    s_ax, c_tq:
        (n-1,) friction split (see :func:`friction_split`).
    f_bit, t_bit:
        Axial force at the bit (N, tension positive: ``-WOB``) and torque at the bit (N*m).
    helical_limit, clearance, ei:
        (n-1,) helical buckling load (N, positive compression), radial clearance (m) and
        bending stiffness E*I (N*m^2); when all three are given the Mitchell helical wall force
        is added to the normal force.

    Returns
    -------
    force, torque:
        (n,) axial force (N) and torque (N*m) at the stations.
    normal:
        (n-1,) wall contact force of each element (N), helical contact included.
    extra:
        (n-1,) the helical-buckling part of ``normal`` (N).
    """
    tangent = np.ascontiguousarray(tangent, dtype=float)
    seg_len = np.diff(np.asarray(md, dtype=float))
    dtvd = np.diff(np.asarray(tvd, dtype=float))
    ne = seg_len.size
    use_helical = helical_limit is not None and clearance is not None and ei is not None
    if not use_helical:
        helical_limit = np.zeros(ne)
        clearance = np.zeros(ne)
        ei = np.ones(ne)
    # w dTVD/L is the arc-averaged cos(inc); pass w and dTVD separately (exact for min curvature)
    return _integrate(tangent, seg_len, dtvd, _f(w, ne), _f(mu, ne), _f(r_torque, ne), _f(s_ax, ne),
                      _f(c_tq, ne), float(f_bit), float(t_bit), _f(helical_limit, ne),
                      _f(clearance, ne), _f(ei, ne), bool(use_helical))


def integrate_cases(geometry, seg_len: np.ndarray, dtvd: np.ndarray, w: np.ndarray, mu: np.ndarray,
                    r_torque: np.ndarray, f_bit, t_bit, hook_speed, rpm, helical_limit: np.ndarray | None = None,
                    clearance: np.ndarray | None = None, ei: np.ndarray | None = None):
    """:func:`integrate` for several load cases in one compiled call, the friction split of each
    (:func:`friction_split`) computed inside.

    ``geometry`` is :func:`element_geometry` of the grid; ``seg_len``, ``dtvd`` the (n-1,) element
    lengths and TVD changes (m); ``f_bit``, ``t_bit``, ``hook_speed``, ``rpm`` (n_cases,) per load
    case. Returns ``force``, ``torque`` (n_cases, n) and ``normal``, ``extra`` (n_cases, n-1).
    """
    scale, dvec, mean = geometry
    ne = scale.size
    use_helical = helical_limit is not None and clearance is not None and ei is not None
    if not use_helical:
        helical_limit, clearance, ei = np.zeros(ne), np.zeros(ne), np.ones(ne)

    def cases(a):
        return np.ascontiguousarray(np.asarray(a, dtype=float).ravel())

    return _integrate_cases(scale, dvec, mean, _f(seg_len, ne), _f(dtvd, ne), _f(w, ne), _f(mu, ne),
                            _f(r_torque, ne), cases(f_bit), cases(t_bit), cases(hook_speed), cases(rpm),
                            _f(helical_limit, ne), _f(clearance, ne), _f(ei, ne), bool(use_helical))


def _f(a, ne: int) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    if a.shape == (ne,) and a.flags.c_contiguous:   # the common case, without broadcast_to's cost
        return a
    return np.ascontiguousarray(np.broadcast_to(a, (ne,)))

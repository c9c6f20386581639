r"""Equations of motion of the lumped 8-DOF model (seed 001, eqs. 1-13), compiled with numba.

Generalized coordinates ``q = [z1, x1, y1, phi1, z2, x2, y2, phi2]``; state ``y = [q, qdot]``.
Frame (the paper's, made explicit): origin on the hole axis, ``x`` towards the high side, ``y``
to the right side, ``z`` down-hole along the axis, so (x, y, z) is right-handed and ``phi``
positive is clockwise seen from above (the rotation of the top drive).

Derivation (Lagrange, eq. 11), with the paper's gaps and typos resolved as follows:

1. *Centres of mass* (eq. 1): ``G_i = (x_i + e_i cos phi_i, y_i + e_i sin phi_i)``; the paper's
   ``e`` in G2 is ``e2``.
2. *Kinetic energy* (eq. 2): ``T = 1/2 m_i |dG_i/dt|^2 + 1/2 J_i phidot_i^2 + 1/2 m_i zdot_i^2``
   (the paper's ``G dG`` means ``|dG/dt|^2``). The mud carried sideways (bore mud + added
   mass, :mod:`.derive`) adds ``1/2 (M_i - m_i)(xdot_i^2 + ydot_i^2)``, with M_i the lateral mass.
   Per body this gives the 3x3 mass matrix of (x, y, phi)::

       [[ M_i,              0,               -m_i e_i sin phi ],
        [ 0,                M_i,              m_i e_i cos phi ],
        [ -m_i e_i sin phi, m_i e_i cos phi,  J_i + m_i e_i^2 ]]

   and the centripetal terms ``m_i e_i phidot^2 (cos phi, sin phi)`` of eqs. 12/13.
3. *Gravity* (eq. 3): with alpha the inclination *from vertical* (the drilling convention and
   the case files'), the lateral component is ``g sin alpha`` towards -x and the axial one
   ``g cos alpha`` towards +z. The paper writes cos/sin the other way round, which would put
   the full weight sideways in a vertical hole; we follow the physics. Weight acts at G_i,
   buoyancy at the geometric centre: ``V = m_i g sin(a) (x_i + e_i cos phi_i)
   - rho_f V_i g sin(a) x_i - m_i g beta cos(a) z_i``. (The paper's ``x - e sin phi`` disagrees
   with its own eq. 1.) The axial weight below the neutral point carries the bit, so the static
   bit force is the WOB.
4. *Strain energy* (eq. 4): ``1/2 k_r1 (phi1-phi2)^2 + 1/2 k_t (phi_t-phi1)^2
   + 1/2 k_z (z1-z2)^2`` (the paper drops the 1/2 of the axial term; eq. 12 shows it is meant),
   ``phi_t = omega_t t``.
5. *Bending, eqs. 5-8*: while the stabilizer is free (``x2^2 + y2^2 < s^2``)
   ``V3 = 1/2 k_l1 |r1 - eps1 r2|^2`` and ``V4 = 1/2 k_l2 (1 - eps4)^2 |r2|^2``; the ``k_t1`` of
   eq. 7 is the lateral stiffness ``k_l1`` (as in eq. 12). Once it touches (``>= s^2``) both
   vanish, eq. 13: the elastic restoring force then goes through the stabilizer into the wall.
   The switch is kept as the paper writes it (a jump of a force that is tiny next to the
   weight, see the README); the adaptive integrator rejects the step that straddles it.
6. *Dissipation* (eq. 10): torsional ``c_t (omega_t - phidot1)`` and ``c_td (phidot1 - phidot2)``
   (from Table 1's c per metre, :mod:`.derive`),
   axial ``c_z``; the paper's linear lateral ``c_l1, c_l2`` (never given) are replaced by the
   Morison drag ``-c_drag |v| v`` from C_d and rho_f.
7. *Generalized forces* (never written in the paper):

   - Wall contact of body i (radius ``r = |(x_i, y_i)|``, clearance s_i, contact radius
     ``r_c = R - s_i``): penetration ``delta = r - s_i``; normal force
     ``F_n = max(0, k_w delta + c_w rdot)`` towards the axis. The material point that touches
     the wall slides with ``v_s = r thetadot + r_c phidot`` (whirl plus spin; v_s = 0 is pure
     rolling, i.e. backward whirl at ``thetadot = -r_c phidot / r``). Friction
     ``F_t = -mu(v_s) F_n`` acts along ``e_theta = (-sin theta, cos theta)`` at the contact
     point, so it also gives the torque ``F_t r_c`` on phi_i.
   - Friction law (static mu_e, dynamic mu_d, smooth): ``mu(v) = [mu_d + (mu_e - mu_d)
     exp(-|v|/v_S)] tanh(v/v_r)``; ``v_r`` is a numerical regularization, small against the
     sliding speeds (the result is checked for independence of it and of the tolerance).
   - Bit-formation: the bottom-hole surface is ``z_f = eta sin(n_bit phi2)`` (n_bit lobes per
     revolution; eta of Table 1 is its amplitude), the bit force ``F_b = k_f max(0, z2 - z_f)``
     pushes body 2 up-hole; ``F_b = 0`` is bit bounce. Being the gradient of
     ``1/2 k_f max(0, z2 - z_f)^2``, the contact also acts on phi2 with the cam torque
     ``F_b eta n_bit cos(n_bit phi2)`` (the paper is silent; tens of N m here). The bit torque ``T_b = mu_b(R phidot2)
     F_b R`` opposes rotation, with mu_b the friction law scaled so that its dynamic level is
     the bit friction coefficient u of Table 1.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .derive import Derived
from .params import LumpedParameters

__all__ = ["NDOF", "NSTATE", "DOF_NAMES", "pack", "rhs", "forces", "FORCE_NAMES", "dopri5"]

NDOF = 8
NSTATE = 16
DOF_NAMES = ("z1", "x1", "y1", "phi1", "z2", "x2", "y2", "phi2")
FORCE_NAMES = ("normal_force1", "normal_force2", "friction_torque1", "friction_torque2",
               "bit_force", "bit_torque", "top_drive_torque", "slip_velocity1", "slip_velocity2")

# indices of the packed parameter vector
(P_M1, P_M2, P_LM1, P_LM2, P_J1, P_J2, P_E1, P_E2, P_G, P_BETA, P_SA, P_CA,
 P_KT, P_CT, P_KR, P_CTD, P_KZ, P_CZ, P_KL1, P_KL2, P_EPS1, P_EPS4, P_SSTAB,
 P_S1, P_S2, P_RC1, P_RC2, P_KW, P_CW1, P_CW2, P_CD1, P_CD2,
 P_MUS, P_MUD, P_VS, P_VR, P_MUB, P_MUBS, P_KF, P_ETA, P_NBIT, P_R, P_WT) = range(43)
NPAR = 43


def pack(p: LumpedParameters, d: Derived) -> np.ndarray:
    """Parameter vector read by the compiled kernels (SI)."""
    v = np.zeros(NPAR)
    v[P_M1], v[P_M2] = d.m1, d.m2
    v[P_LM1], v[P_LM2] = d.lateral_mass1, d.lateral_mass2
    v[P_J1], v[P_J2] = d.J1, d.J2
    v[P_E1], v[P_E2] = p.eccentricity_string, p.eccentricity_bha
    v[P_G], v[P_BETA] = p.gravity, d.buoyancy
    v[P_SA], v[P_CA] = math.sin(p.inclination), math.cos(p.inclination)
    v[P_KT], v[P_CT] = d.k_t, d.c_t
    v[P_KR], v[P_CTD] = d.k_r1, d.c_td
    v[P_KZ], v[P_CZ] = d.k_z, d.c_z
    v[P_KL1], v[P_KL2] = d.k_l1, d.k_l2
    v[P_EPS1], v[P_EPS4] = p.string_mass_point, p.bha_mass_point
    v[P_SSTAB] = p.clearance_stabilizer
    v[P_S1], v[P_S2] = p.clearance_string, p.clearance_bha
    v[P_RC1], v[P_RC2] = d.contact_radius1, d.contact_radius2
    v[P_KW], v[P_CW1], v[P_CW2] = p.wall_stiffness, d.c_wall1, d.c_wall2
    v[P_CD1], v[P_CD2] = d.c_drag1, d.c_drag2
    v[P_MUS], v[P_MUD] = p.static_friction, p.dynamic_friction
    v[P_VS], v[P_VR] = p.stribeck_velocity, p.regularization_velocity
    v[P_MUB] = p.bit_friction
    # static level of the bit friction: same static/dynamic ratio as at the wall
    v[P_MUBS] = p.bit_friction * (p.static_friction / p.dynamic_friction if p.dynamic_friction > 0 else 1.0)
    v[P_KF], v[P_ETA], v[P_NBIT], v[P_R] = p.formation_stiffness, p.formation_amplitude, p.bit_coefficient, p.bit_radius
    v[P_WT] = p.top_drive_speed
    return v


@njit(cache=True)
def friction_coefficient(v, mu_s, mu_d, v_s, v_r):
    """Smooth static/dynamic Coulomb law mu(v) (signed, dimensionless)."""
    return (mu_d + (mu_s - mu_d) * math.exp(-abs(v) / v_s)) * math.tanh(v / v_r)


@njit(cache=True)
def _wall(x, y, xd, yd, phid, s, rc, kw, cw, mu_s, mu_d, v_s, v_r):
    """Wall contact of one body: returns (Fx, Fy, torque, F_n, v_slip)."""
    r = math.sqrt(x * x + y * y)
    if r <= s or r == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    nx = x / r
    ny = y / r
    rdot = nx * xd + ny * yd
    fn = kw * (r - s) + cw * rdot
    if fn <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    # tangential speed of the centre r*thetadot, plus the spin of the surface at the contact point
    vslip = nx * yd - ny * xd + rc * phid
    ft = -friction_coefficient(vslip, mu_s, mu_d, v_s, v_r) * fn
    fx = -fn * nx - ft * ny
    fy = -fn * ny + ft * nx
    return fx, fy, ft * rc, fn, vslip


@njit(cache=True)
def _body_accel(M, m, e, J, phi, phid, qx, qy, qphi):
    """Solve the 3x3 (x, y, phi) mass matrix of one eccentric rotor in closed form."""
    s = math.sin(phi)
    c = math.cos(phi)
    a = m * e
    bx = qx + a * phid * phid * c
    by = qy + a * phid * phid * s
    # eliminate xdd, ydd: (J + m e^2 - a^2/M) phidd = Q_phi + a (s bx - c by)/M  (> 0 always)
    phidd = (qphi + a * (s * bx - c * by) / M) / (J + m * e * e - a * a / M)
    xdd = (bx + a * s * phidd) / M
    ydd = (by - a * c * phidd) / M
    return xdd, ydd, phidd


@njit(cache=True)
def _generalized(t, y, p, out):
    """Generalized forces of eqs. 12/13 (all but inertia) and the diagnostic forces."""
    z1, x1, y1, ph1, z2, x2, y2, ph2 = y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7]
    z1d, x1d, y1d, ph1d, z2d, x2d, y2d, ph2d = y[8], y[9], y[10], y[11], y[12], y[13], y[14], y[15]
    g = p[P_G]
    sa = p[P_SA]
    ca = p[P_CA]
    gb = g * p[P_BETA]
    m1 = p[P_M1]
    m2 = p[P_M2]
    Q = np.zeros(8)
    # gravity: buoyed weight on the axis, full weight at the eccentric centre of mass
    Q[0] = m1 * gb * ca
    Q[4] = m2 * gb * ca
    Q[1] = -m1 * gb * sa
    Q[5] = -m2 * gb * sa
    Q[3] = m1 * g * sa * p[P_E1] * math.sin(ph1)
    Q[7] = m2 * g * sa * p[P_E2] * math.sin(ph2)
    # axial spring and damper between the bodies
    fz = p[P_KZ] * (z1 - z2) + p[P_CZ] * (z1d - z2d)
    Q[0] -= fz
    Q[4] += fz
    # torsion: top drive spring/damper on body 1, string spring/damper between 1 and 2
    wt = p[P_WT]
    ttd = p[P_KT] * (wt * t - ph1) + p[P_CT] * (wt - ph1d)
    tr = p[P_KR] * (ph1 - ph2) + p[P_CTD] * (ph1d - ph2d)
    Q[3] += ttd - tr
    Q[7] += tr
    # bending (eq. 12) only while the stabilizer is off the wall (eq. 13 otherwise)
    if x2 * x2 + y2 * y2 < p[P_SSTAB] * p[P_SSTAB]:
        eps1 = p[P_EPS1]
        k2 = p[P_KL2] * (1.0 - p[P_EPS4]) ** 2
        dx = x1 - eps1 * x2
        dy = y1 - eps1 * y2
        Q[1] -= p[P_KL1] * dx
        Q[2] -= p[P_KL1] * dy
        Q[5] += eps1 * p[P_KL1] * dx - k2 * x2
        Q[6] += eps1 * p[P_KL1] * dy - k2 * y2
    # Morison drag of the mud
    v1 = math.sqrt(x1d * x1d + y1d * y1d)
    v2 = math.sqrt(x2d * x2d + y2d * y2d)
    Q[1] -= p[P_CD1] * v1 * x1d
    Q[2] -= p[P_CD1] * v1 * y1d
    Q[5] -= p[P_CD2] * v2 * x2d
    Q[6] -= p[P_CD2] * v2 * y2d
    # wall contact with friction
    mus = p[P_MUS]
    mud = p[P_MUD]
    vs = p[P_VS]
    vr = p[P_VR]
    fx, fy, tq1, fn1, vs1 = _wall(x1, y1, x1d, y1d, ph1d, p[P_S1], p[P_RC1], p[P_KW], p[P_CW1],
                                  mus, mud, vs, vr)
    Q[1] += fx
    Q[2] += fy
    Q[3] += tq1
    fx, fy, tq2, fn2, vs2 = _wall(x2, y2, x2d, y2d, ph2d, p[P_S2], p[P_RC2], p[P_KW], p[P_CW2],
                                  mus, mud, vs, vr)
    Q[5] += fx
    Q[6] += fy
    Q[7] += tq2
    # bit-formation: surface eta sin(n phi2), one-sided spring, friction torque on the bit
    nb = p[P_NBIT]
    pen = z2 - p[P_ETA] * math.sin(nb * ph2)
    fb = p[P_KF] * pen if pen > 0.0 else 0.0
    R = p[P_R]
    mub = p[P_MUB]
    tb = 0.0
    if fb > 0.0:
        tb = friction_coefficient(R * ph2d, p[P_MUBS], mub, vs, vr) * fb * R
    Q[4] -= fb
    # cam torque of the wavy bottom, -d/dphi2 of 1/2 k_f pen^2, plus the friction torque
    Q[7] += fb * p[P_ETA] * nb * math.cos(nb * ph2) - tb
    out[0] = fn1
    out[1] = fn2
    out[2] = tq1
    out[3] = tq2
    out[4] = fb
    out[5] = tb
    out[6] = ttd
    out[7] = vs1
    out[8] = vs2
    return Q


@njit(cache=True)
def rhs(t, y, p):
    """dy/dt of the 16-state system (eqs. 12/13 solved for the accelerations)."""
    diag = np.empty(9)
    Q = _generalized(t, y, p, diag)
    dy = np.empty(16)
    for i in range(8):
        dy[i] = y[8 + i]
    dy[8] = Q[0] / p[P_M1]
    dy[12] = Q[4] / p[P_M2]
    xdd, ydd, phdd = _body_accel(p[P_LM1], p[P_M1], p[P_E1], p[P_J1], y[3], y[11], Q[1], Q[2], Q[3])
    dy[9], dy[10], dy[11] = xdd, ydd, phdd
    xdd, ydd, phdd = _body_accel(p[P_LM2], p[P_M2], p[P_E2], p[P_J2], y[7], y[15], Q[5], Q[6], Q[7])
    dy[13], dy[14], dy[15] = xdd, ydd, phdd
    return dy


@njit(cache=True)
def forces(t, Y, p):
    """Diagnostic forces (columns :data:`FORCE_NAMES`) along a sampled trajectory Y (n, 16)."""
    n = Y.shape[0]
    out = np.empty((n, 9))
    for k in range(n):
        _generalized(t[k], Y[k], p, out[k])
    return out


# Dormand-Prince 5(4) tableau
_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
_A = np.zeros((7, 7))
_A[1, 0] = 1 / 5
_A[2, :2] = [3 / 40, 9 / 40]
_A[3, :3] = [44 / 45, -56 / 15, 32 / 9]
_A[4, :4] = [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729]
_A[5, :5] = [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656]
_A[6, :6] = [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84]
_B = _A[6].copy()  # 5th order weights (FSAL)
_E = _B - np.array([5179 / 57600, 0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40])



@njit(cache=True)
def dopri5(y0, t_out, p, rtol, atol, max_steps):
    """Adaptive Dormand-Prince 5(4) integration of :func:`rhs` with output at ``t_out``.

    Returns (Y, accepted, rejected, ok). See :mod:`.solver` for the step control.
    """
    A = _A
    C = _C
    E = _E
    n = y0.size
    nout = t_out.size
    Y = np.empty((nout, n))
    Y[0] = y0
    y = y0.copy()
    t = t_out[0]
    K = np.empty((7, n))
    K[0] = rhs(t, y, p)
    h = 1e-5
    acc = 0
    rej = 0
    ytmp = np.empty(n)
    for j in range(1, nout):
        tend = t_out[j]
        while t < tend:
            if acc + rej > max_steps:
                return Y[:j], acc, rej, False
            last = False
            hs = h
            if t + hs >= tend:
                hs = tend - t
                last = True
            for s in range(1, 7):
                for i in range(n):
                    acc_i = y[i]
                    for k in range(s):
                        acc_i += hs * A[s, k] * K[k, i]
                    ytmp[i] = acc_i
                K[s] = rhs(t + C[s] * hs, ytmp, p)
            # ytmp now holds the 5th-order solution (row 6 of A = B, FSAL)
            err = 0.0
            for i in range(n):
                ei = 0.0
                for k in range(7):
                    ei += E[k] * K[k, i]
                sc = atol + rtol * max(abs(y[i]), abs(ytmp[i]))
                ei = hs * ei / sc
                err += ei * ei
            err = math.sqrt(err / n)
            if err <= 1.0:
                t = tend if last else t + hs
                y[:] = ytmp
                K[0] = K[6]
                acc += 1
                fac = 5.0 if err == 0.0 else min(5.0, max(0.2, 0.9 * err ** -0.2))
                hn = hs * fac
                # a step shortened to hit an output time must not shrink the natural step
                h = max(h, hn) if last else hn
            else:
                rej += 1
                h = hs * max(0.2, 0.9 * err ** -0.2)
            if h < 1e-14:
                return Y[:j], acc, rej, False
        Y[j] = y
    return Y, acc, rej, True



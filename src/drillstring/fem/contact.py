"""Wall contact and friction kernels (shared by static and transient analyses).

Contact law, after seed 002 eqs. 1–6: at a node whose lateral offset ρ = |(v, w)| from the hole
axis exceeds the radial clearance c = (D_hole − D_contact)/2, the wall pushes back with

    F_n = k δ + c_d δ̇,   δ = ρ − c,   F_n ≥ 0 (the wall cannot pull),

along −n, n = (v, w)/ρ. The elastic part is smoothed over the first δ_s of penetration
(F = kδ²/(2δ_s) for δ < δ_s, continuous slope) and the damping fades in over the same depth,
so Newton sees a C¹ law and the force does not jump at impact.

Damping from a coefficient of restitution e (seed 002 eqs. 2–3 give c_f = −ln e/π, a
dimensionless factor): it is read here as the damping ratio of the contact oscillator,
ζ = −ln e/√(π² + ln² e) (the exact restitution of a linear spring–dashpot impact; → −ln e/π
for e → 1), so c_d = 2ζ√(k m), m the node's lateral mass.

Friction (eqs. 4–6): F_f = μ F_n opposing the sliding velocity of the string's contact point
on the wall, V_s = u̇ t + (e_φ·(v̇, ẇ) + R_c θ̇x) e_φ, e_φ = t × n, R_c the contact radius of the
string; friction torque M_x = R_c F_fφ (seed 002 writes d_o/2; the lever is the radius of the
string where it touches the wall). Near V_s = 0 the direction is regularized,
V_s/√(|V_s|² + v_reg²), the usual smooth Coulomb model; static analyses pass an imposed
kinematic velocity (tripping speed, surface rotation) so the same kernel gives the stiff-string
drag and torque. The coefficient falls from its static value μ_s to the kinetic μ along a
smooth Stribeck curve in the regularized sliding speed S = √(|V_s|² + v_reg²),

    μ(S) = μ + (μ_s − μ) exp(−(S/v_s)²),

(seed 001 Table 1 gives μ_s = 0.45, μ = 0.35); μ_s = μ is plain Coulomb friction.

The kernel works on one 4-vector per contact node, (u, v, w, θx) in the node frame, and returns
the force *on the string* with its exact Jacobians, so the residual −f and tangent −∂f are
consistent (checked against finite differences in the tests).
"""
from __future__ import annotations

import numpy as np
from numba import njit


def damping_ratio(restitution):
    """Damping ratio ζ of a linear spring–dashpot impact with coefficient of restitution e ∈ (0, 1]."""
    e = np.asarray(restitution, float)
    le = np.log(e)
    return -le / np.sqrt(np.pi**2 + le**2)


@njit(cache=True)
def contact_kernel(x, xd, clearance, radius, k, cd, mu, v_reg, delta_s, mu_s, v_s, pull=None):
    """Contact and friction forces on the string at each node.

    x, xd: (n,4) positions and velocities (u, v, w, θx) in node frames (m, rad, m/s, rad/s).
    clearance, radius, k, cd, mu, v_reg, delta_s, mu_s, v_s: (n,) radial clearance (m), contact
    radius (m), wall stiffness (N/m), damping (N·s/m), kinetic friction coefficient,
    regularization speed (m/s), smoothing depth (m, 0: sharp onset), static friction
    coefficient, Stribeck speed (m/s), pull (1: the dashpot may pull while δ > 0, eq. 1 as
    written; 0: F_n ≥ 0).
    Returns f (n,4) [axial friction N, lateral force N (2), friction torque N·m], dfdx and
    dfdxd (n,4,4), and the normal force F_n (n,).
    """
    n = x.shape[0]
    pl = np.zeros(n) if pull is None else pull
    f = np.zeros((n, 4))
    Jq = np.zeros((n, 4, 4))
    Jv = np.zeros((n, 4, 4))
    Fn_out = np.zeros(n)
    for i in range(n):
        Fn_out[i] = contact_node(x[i, 1], x[i, 2], xd[i, 0], xd[i, 1], xd[i, 2], xd[i, 3],
                                 clearance[i], radius[i], k[i], cd[i], mu[i], v_reg[i], delta_s[i],
                                 mu_s[i], v_s[i], pl[i], f[i], Jq[i], Jv[i], True)
    return f, Jq, Jv, Fn_out


@njit(cache=True, error_model="numpy")
def contact_pass(qf, vf, cidx, cpar, fc, Fn, f):
    """The law of :func:`contact_node` at the nodes ``cidx`` without Jacobians, for residuals:
    fc (nc,4) and Fn (nc,) receive the force on the string and the normal force (zero off the
    wall), and f (full) has −fc subtracted on (u, v, w, θx) of each node (f −= force on the string
    is how the residual takes it). cpar (nc,10): clearance, radius, k, c_d, μ, v_reg, δ_s, μ_s, v_s,
    pull (the arguments of :func:`contact_node`).

    Written without branches per node (selects instead), in structure-of-arrays sweeps and with
    numpy's error model (no division checks: every denominator is kept positive): whether a
    node touches the wall changes from step to step, and the branchy per-node form spent most
    of its time on mispredicted branches (3–4× slower). Nodes clearly off the wall are left
    out of the law's sweeps by a branch-free compaction: where max(v² + w², 1e-300) ≤ c², the
    sweep's own ρ = √max(v² + w², 1e-300) ≤ √fl(c²) = c (correctly rounded square root), so
    δ ≤ 0 and the law's force is zero: those nodes get exactly 0 (the full sweep gave ±0).
    """
    nc = cidx.shape[0]
    contact_pass_into(qf, vf, cidx, cpar, fc, Fn, f, np.empty(nc, np.int64), np.empty((3, nc)))


@njit(cache=True, error_model="numpy")
def contact_pass_into(qf, vf, cidx, cpar, fc, Fn, f, act, xn):
    """:func:`contact_pass` with its scratch from the caller: act (nc,) int64, xn (3,nc) (a
    caller that evaluates many residuals allocates them once)."""
    na = contact_law_into(qf, vf, cidx, cpar, fc, Fn, act, xn)
    for k in range(na):              # f −= the force on the string, at the nodes the law ran at
        m = act[k]
        o = 6 * cidx[m]
        f[o] -= fc[m, 0]
        f[o + 1] -= fc[m, 1]
        f[o + 2] -= fc[m, 2]
        f[o + 3] -= fc[m, 3]


@njit(cache=True, error_model="numpy")
def contact_law_into(qf, vf, cidx, cpar, fc, Fn, act, xn):
    """The law of :func:`contact_pass_into` alone: fc, Fn (zero where the law did not run, which
    is exactly its result there) and the number na of nodes it ran at, act[:na]. A caller that
    takes −fc into its forces itself (``kernels.reduced_forces_into``) subtracts fc at every
    contact node: at the others fc is +0.0, and x − (+0.0) is x for every x, −0.0 included."""
    nc = cidx.shape[0]
    npar = cpar.shape[1]
    has_pull = npar > 9              # a 9-column cpar: the wall cannot pull
    # act: the nodes that may touch the wall, in order; xn: their v, w; then ρ, n1, n2 (rows 2, 0, 1)
    na = 0
    stribeck = False
    for m in range(nc):
        o = 6 * cidx[m]
        p1, p2, c = qf[o + 1], qf[o + 2], cpar[m, 0]
        act[na] = m
        xn[0, na] = p1
        xn[1, na] = p2
        na += max(p1 * p1 + p2 * p2, 1e-300) > c * c     # no branch: stores and a conditional count
        stribeck |= cpar[m, 7] != cpar[m, 4]
    Fn[:] = 0.0
    fc[:, :] = 0.0
    _normals(xn, na)
    # The rest of the law, node by node (its parameters read in place: gathering them into
    # rows for a vector sweep cost more than the sweep saved; the square root and divisions
    # of the normal are the part that pays).
    for k in range(na):
        m = act[k]
        o = 6 * cidx[m]
        n1, n2, rho = xn[0, k], xn[1, k], xn[2, k]
        va, v1, v2, om = vf[o], vf[o + 1], vf[o + 2], vf[o + 3]
        c, R, ks, cd, mu, vreg, ds = cpar[m, 0], cpar[m, 1], cpar[m, 2], cpar[m, 3], cpar[m, 4], cpar[m, 5], cpar[m, 6]
        delta = rho - c
        dl = max(delta, 0.0)
        if dl >= ds:         # nearly every node on the wall: a predictable branch without divisions
            Fe = ks * (dl - 0.5 * ds)
            s = 1.0
        else:
            Fe = ks * dl * dl / (2.0 * ds)
            s = dl / ds          # ds > 0 (WallContact checks it)
        F = Fe + cd * s * (n1 * v1 + n2 * v2)
        pull = has_pull and cpar[m, min(9, npar - 1)] != 0.0
        F = F if (delta > 0.0 and (F > 0.0 or pull)) else 0.0
        Fp = max(F, 0.0)            # friction from the pressing part only
        Vp = -n2 * v1 + n1 * v2 + R * om          # circumferential sliding speed, e = (−n2, n1)
        S = max(np.sqrt(va * va + Vp * Vp + vreg * vreg), 1e-300)   # > 0 off the wall at rest too
        b = -Fp / S
        if stribeck:    # μ(S) = μ + (μ_s − μ) exp(−(S/v_s)²) at every node once one node has it
            z = S / cpar[m, 8]
            mu += (cpar[m, 7] - cpar[m, 4]) * np.exp(-z * z)
        a = mu * b
        fp = a * Vp
        Fn[m] = F
        f0, f1, f2, f3 = a * va, -F * n1 - fp * n2, -F * n2 + fp * n1, R * fp
        fc[m, 0], fc[m, 1], fc[m, 2], fc[m, 3] = f0, f1, f2, f3
    return na


@njit(cache=True, error_model="numpy")
def _normals(xn, na):
    """ρ = √max(v² + w², 1e-300) and the unit normal (v, w)/ρ of :func:`contact_pass`'s first
    na nodes, in place: rows (v, w, ·) become (n1, n2, ρ). A sweep of its own over contiguous
    rows, so it vectorizes (the square root and the two divisions, 4 nodes at a time)."""
    for k in range(na):
        p1, p2 = xn[0, k], xn[1, k]
        rho = np.sqrt(max(p1 * p1 + p2 * p2, 1e-300))
        xn[0, k] = p1 / rho
        xn[1, k] = p2 / rho
        xn[2, k] = rho


@njit(cache=True)
def contact_node(x1, x2, xd0, xd1, xd2, xd3, clearance, radius, k, cd, mu, v_reg, delta_s, mu_s, v_s, pull, f, Jq,
                 Jv, jac):
    """One node of :func:`contact_kernel`: F_n (0 when not in contact: f, Jq, Jv untouched).

    The one implementation of the wall law (the residual sweep :func:`contact_pass` is tested
    against it in every regime). ``delta_s`` 0: sharp onset; ``pull`` ≠ 0: F_n may be negative
    while δ > 0 (the dashpot pulls on a separating string, seed 002 eq. 1 as written); friction
    then acts on the pressing part max(F_n, 0) only.

    In contact f (4,) is overwritten with the force and, if ``jac``, Jq and Jv (4,4) with its
    Jacobians (the residual alone needs no Jacobians).
    """
    p1 = x1
    p2 = x2
    rho2 = p1 * p1 + p2 * p2
    if rho2 <= clearance * clearance:      # off the wall (most nodes): no square root
        return 0.0
    rho = np.sqrt(rho2)
    delta = rho - clearance
    if delta <= 0.0:
        return 0.0
    n1 = p1 / rho
    n2 = p2 / rho
    V1 = xd1
    V2 = xd2
    ds = delta_s
    if delta >= ds:
        Fe = k * (delta - 0.5 * ds)
        dFe = k
        s = 1.0
        dsd = 0.0
    else:
        Fe = k * delta * delta / (2.0 * ds)
        dFe = k * delta / ds
        s = delta / ds
        dsd = 1.0 / ds
    ddot = n1 * V1 + n2 * V2
    Fn = Fe + cd * s * ddot
    if Fn <= 0.0 and pull == 0.0:
        return 0.0
    # normal force −Fn n
    f[0] = 0.0
    f[1] = -Fn * n1
    f[2] = -Fn * n2
    f[3] = 0.0
    # friction: circumferential direction e = t × n = (−n2, n1)
    e1 = -n2
    e2 = n1
    R = radius
    Va = xd0
    Vp = e1 * V1 + e2 * V2 + R * xd3
    S2 = Va * Va + Vp * Vp + v_reg * v_reg
    S = np.sqrt(S2)
    ga = Va / S
    gp = Vp / S
    m = mu              # Stribeck μ(S) and dμ/dS (module docstring)
    dm = 0.0
    if mu_s != mu:
        z = S / v_s
        ez = np.exp(-z * z)
        m = mu + (mu_s - mu) * ez
        dm = -2.0 * (mu_s - mu) * z / v_s * ez
    fric = Fn > 0.0 and (mu > 0.0 or mu_s > 0.0)    # a pulling dashpot (Fn < 0) gives no friction
    fa = -m * Fn * ga if fric else 0.0
    fp = -m * Fn * gp if fric else 0.0
    if fric:
        f[0] += fa
        f[1] += fp * e1
        f[2] += fp * e2
        f[3] += R * fp
    if not jac:
        return Fn
    Jq[:, :] = 0.0
    Jv[:, :] = 0.0
    # P = (I − n nᵀ)/ρ = ∂n/∂x
    P11 = (1.0 - n1 * n1) / rho
    P12 = -n1 * n2 / rho
    P22 = (1.0 - n2 * n2) / rho
    # ∂Fn/∂x (lateral) and ∂Fn/∂V
    PV1 = P11 * V1 + P12 * V2
    PV2 = P12 * V1 + P22 * V2
    a = dFe + cd * dsd * ddot
    dFx1 = a * n1 + cd * s * PV1
    dFx2 = a * n2 + cd * s * PV2
    dFv1 = cd * s * n1
    dFv2 = cd * s * n2
    Jq[1, 1] += -n1 * dFx1 - Fn * P11
    Jq[1, 2] += -n1 * dFx2 - Fn * P12
    Jq[2, 1] += -n2 * dFx1 - Fn * P12
    Jq[2, 2] += -n2 * dFx2 - Fn * P22
    Jv[1, 1] += -n1 * dFv1
    Jv[1, 2] += -n1 * dFv2
    Jv[2, 1] += -n2 * dFv1
    Jv[2, 2] += -n2 * dFv2
    if not fric:
        return Fn
    # ∂e/∂x = Rot P, Rot = [[0,−1],[1,0]]
    de11 = -P12
    de12 = -P22
    de21 = P11
    de22 = P12
    # ∂Vφ/∂x = (∂e/∂x)ᵀ V
    dVpx1 = de11 * V1 + de21 * V2
    dVpx2 = de12 * V1 + de22 * V2
    S3 = S2 * S
    dga_dVa = (Vp * Vp + v_reg * v_reg) / S3
    dga_dVp = -Va * Vp / S3
    dgp_dVp = (Va * Va + v_reg * v_reg) / S3
    dgp_dVa = dga_dVp
    # derivatives of fa, fp w.r.t. lateral position (x1, x2)
    dfa_x1 = -m * (ga * dFx1 + Fn * dga_dVp * dVpx1)
    dfa_x2 = -m * (ga * dFx2 + Fn * dga_dVp * dVpx2)
    dfp_x1 = -m * (gp * dFx1 + Fn * dgp_dVp * dVpx1)
    dfp_x2 = -m * (gp * dFx2 + Fn * dgp_dVp * dVpx2)
    # w.r.t. velocities (u̇, V1, V2, ω)
    dfa_v0 = -m * Fn * dga_dVa
    dfa_v1 = -m * (ga * dFv1 + Fn * dga_dVp * e1)
    dfa_v2 = -m * (ga * dFv2 + Fn * dga_dVp * e2)
    dfa_v3 = -m * Fn * dga_dVp * R
    dfp_v0 = -m * Fn * dgp_dVa
    dfp_v1 = -m * (gp * dFv1 + Fn * dgp_dVp * e1)
    dfp_v2 = -m * (gp * dFv2 + Fn * dgp_dVp * e2)
    dfp_v3 = -m * Fn * dgp_dVp * R
    if dm != 0.0:       # μ(S): dS/dVa = ga, dS/dVp = gp
        for_a, for_p = -dm * Fn * ga, -dm * Fn * gp
        dfa_x1 += for_a * gp * dVpx1
        dfa_x2 += for_a * gp * dVpx2
        dfp_x1 += for_p * gp * dVpx1
        dfp_x2 += for_p * gp * dVpx2
        dfa_v0 += for_a * ga
        dfp_v0 += for_p * ga
        dfa_v1 += for_a * gp * e1
        dfp_v1 += for_p * gp * e1
        dfa_v2 += for_a * gp * e2
        dfp_v2 += for_p * gp * e2
        dfa_v3 += for_a * gp * R
        dfp_v3 += for_p * gp * R
    Jq[0, 1] += dfa_x1
    Jq[0, 2] += dfa_x2
    Jq[1, 1] += e1 * dfp_x1 + fp * de11
    Jq[1, 2] += e1 * dfp_x2 + fp * de12
    Jq[2, 1] += e2 * dfp_x1 + fp * de21
    Jq[2, 2] += e2 * dfp_x2 + fp * de22
    Jq[3, 1] += R * dfp_x1
    Jq[3, 2] += R * dfp_x2
    Jv[0, 0] += dfa_v0
    Jv[0, 1] += dfa_v1
    Jv[0, 2] += dfa_v2
    Jv[0, 3] += dfa_v3
    Jv[1, 0] += e1 * dfp_v0
    Jv[1, 1] += e1 * dfp_v1
    Jv[1, 2] += e1 * dfp_v2
    Jv[1, 3] += e1 * dfp_v3
    Jv[2, 0] += e2 * dfp_v0
    Jv[2, 1] += e2 * dfp_v1
    Jv[2, 2] += e2 * dfp_v2
    Jv[2, 3] += e2 * dfp_v3
    Jv[3, 0] += R * dfp_v0
    Jv[3, 1] += R * dfp_v1
    Jv[3, 2] += R * dfp_v2
    Jv[3, 3] += R * dfp_v3
    return Fn

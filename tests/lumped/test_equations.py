"""The compiled right-hand side against an independent Lagrangian, closed forms and signs."""
import math

import numpy as np
import pytest

from drillstring.lumped import LumpedParameters, derive
from drillstring.lumped.equations import _body_accel, forces, pack, rhs
from drillstring.lumped.solver import SolverOptions, integrate


def test_eccentric_rotor_mass_matrix_solve():
    rng = np.random.default_rng(1)
    for _ in range(20):
        M, m, e, J, phi, phid, qx, qy, qp = rng.uniform(0.1, 3.0, 9)
        A = np.array([[M, 0, -m * e * math.sin(phi)], [0, M, m * e * math.cos(phi)],
                      [-m * e * math.sin(phi), m * e * math.cos(phi), J + m * e * e]])
        b = np.array([qx + m * e * phid**2 * math.cos(phi), qy + m * e * phid**2 * math.sin(phi), qp])
        np.testing.assert_allclose(_body_accel(M, m, e, J, phi, phid, qx, qy, qp), np.linalg.solve(A, b),
                                   rtol=1e-10)


def _energy(Y, p, d):
    """T + V written from the Lagrangian (eqs. 2-9), independently of the compiled code."""
    z1, x1, y1, f1, z2, x2, y2, f2 = Y[:, :8].T
    z1d, x1d, y1d, f1d, z2d, x2d, y2d, f2d = Y[:, 8:].T
    sa, ca = math.sin(p.inclination), math.cos(p.inclination)
    e1, e2, g = p.eccentricity_string, p.eccentricity_bha, p.gravity
    T = (0.5 * d.m1 * ((x1d - e1 * f1d * np.sin(f1))**2 + (y1d + e1 * f1d * np.cos(f1))**2)
         + 0.5 * d.m2 * ((x2d - e2 * f2d * np.sin(f2))**2 + (y2d + e2 * f2d * np.cos(f2))**2)
         + 0.5 * (d.lateral_mass1 - d.m1) * (x1d**2 + y1d**2) + 0.5 * (d.lateral_mass2 - d.m2) * (x2d**2 + y2d**2)
         + 0.5 * d.J1 * f1d**2 + 0.5 * d.J2 * f2d**2 + 0.5 * d.m1 * z1d**2 + 0.5 * d.m2 * z2d**2)
    V = (d.m1 * g * sa * (x1 + e1 * np.cos(f1)) + d.m2 * g * sa * (x2 + e2 * np.cos(f2))
         - (1 - d.buoyancy) * g * sa * (d.m1 * x1 + d.m2 * x2)
         - d.buoyancy * g * ca * (d.m1 * z1 + d.m2 * z2)
         + 0.5 * d.k_t * f1**2 + 0.5 * d.k_r1 * (f1 - f2)**2 + 0.5 * d.k_z * (z1 - z2)**2
         + 0.5 * d.k_l1 * ((x1 - 0.5 * x2)**2 + (y1 - 0.5 * y2)**2) + 0.5 * d.k_l2 * 0.25 * (x2**2 + y2**2)
         + 0.5 * p.wall_stiffness * (np.maximum(0, np.hypot(x1, y1) - p.clearance_string)**2
                                     + np.maximum(0, np.hypot(x2, y2) - p.clearance_bha)**2)
         + 0.5 * p.formation_stiffness
         * np.maximum(0, z2 - p.formation_amplitude * np.sin(p.bit_coefficient * f2))**2)
    return T + V


def test_energy_is_conserved_without_dissipation():
    """No friction, damping, drag or top-drive motion: the equations must conserve T + V.
    The stabilizer gap is set beyond reach so the bending switch (a jump of V, eq. 12 -> 13)
    never fires; wall and bit contacts are one-sided springs (conservative), the bit on a wavy
    bottom (eta = 5 mm) so that the cam torque is exercised.
    Tolerance 1e-6 of the energy exchanged: the integrator runs at rtol 1e-10."""
    p = LumpedParameters(mud_density=1500.0, drag_coefficient=0.0, static_friction=0.0, dynamic_friction=0.0,
                         bit_friction=0.0, torsional_damping=0.0, axial_damping_ratio=0.0,
                         wall_damping_ratio=0.0, top_drive_speed=0.0, formation_amplitude=0.005,
                         clearance_stabilizer=0.16)
    d = derive(p)
    y0 = np.zeros(16)
    y0[[3, 7]] = 0.3
    y0[[11, 15]] = [6.0, 9.0]
    y0[13] = 0.2
    sol = integrate(pack(p, d), 3.0, y0, SolverOptions(rtol=1e-10, atol=1e-12, dt_out=1e-3))
    E = _energy(sol.y, p, d)
    scale = np.ptp(0.5 * d.m2 * sol.y[:, 12]**2) + np.ptp(0.5 * d.J2 * sol.y[:, 15]**2) + 1.0
    assert np.max(np.abs(E - E[0])) < 1e-6 * max(scale, np.ptp(0.5 * d.lateral_mass1 * sol.y[:, 9]**2))
    # the bodies did hit the wall and the bit left the bottom: the contact terms were exercised
    assert np.hypot(sol.y[:, 5], sol.y[:, 6]).max() > p.clearance_bha
    assert sol.y[:, 4].max() > 0


def test_static_equilibrium_on_the_low_side():
    """State at the closed-form static position (no rotation, top drive at rest): bit force
    = WOB, body on the low side pressed into the wall by its buoyed lateral weight, axial
    spring carrying m1. All accelerations must vanish. (Flat bottom: on a wavy one the cam
    torque would turn the bit.)"""
    p = LumpedParameters(top_drive_speed=0.0, formation_amplitude=0.0)
    d = derive(p)
    g, sa, ca = p.gravity * d.buoyancy, math.sin(p.inclination), math.cos(p.inclination)
    y = np.zeros(16)
    y[4] = p.wob / p.formation_stiffness
    y[0] = y[4] + d.m1 * g * ca / d.k_z
    y[1] = -(p.clearance_string + d.m1 * g * sa / p.wall_stiffness)
    y[5] = -(p.clearance_bha + d.m2 * g * sa / p.wall_stiffness)
    # phi = 0 and pi put the eccentric mass on the line of gravity: no gravity torque
    dy = rhs(0.0, y, pack(p, d))
    np.testing.assert_allclose(dy[8:], 0.0, atol=1e-9)
    F = forces(np.zeros(1), y[None, :], pack(p, d))[0]
    assert F[4] == pytest.approx(p.wob, rel=1e-12)


def test_wall_friction_opposes_sliding_and_rolling_is_free():
    p = LumpedParameters(top_drive_speed=0.0)
    d = derive(p)
    pv = pack(p, d)
    y = np.zeros(16)
    y[4] = p.wob / p.formation_stiffness
    y[0] = y[4] + d.m1 * p.gravity * d.buoyancy * math.cos(p.inclination) / d.k_z
    y[1] = -(p.clearance_string + 0.002)
    y[11] = 20.0  # clockwise spin on the low side; slip 1.4 m/s >> Stribeck speed, so mu = mu_d
    F = forces(np.zeros(1), y[None, :], pv)[0]
    fn = p.wall_stiffness * 0.002
    assert F[0] == pytest.approx(fn)
    assert F[2] == pytest.approx(-p.dynamic_friction * fn * d.contact_radius1, rel=1e-6)  # torque opposes spin
    assert rhs(0.0, y, pv)[10] > 0  # friction drags the body up the right side (y > 0)
    # pure rolling: r*thetadot = -r_c*phidot -> no slip, no friction
    # at theta = pi, r*thetadot = -ydot, so rolling means ydot = r_c*phidot
    y[10] = d.contact_radius1 * y[11]
    F = forces(np.zeros(1), y[None, :], pv)[0]
    assert F[7] == pytest.approx(0.0, abs=1e-12) and F[2] == pytest.approx(0.0, abs=1e-9)


def test_bit_lift_off_and_bit_torque():
    p = LumpedParameters(top_drive_speed=0.0)
    pv = pack(p, derive(p))
    y = np.zeros(16)
    y[4] = -1e-3  # bit above the bottom: bounce, no force, no torque
    y[15] = 5.0
    F = forces(np.zeros(1), y[None, :], pv)[0]
    assert F[4] == 0.0 and F[5] == 0.0
    y[4] = 0.01
    F = forces(np.zeros(1), y[None, :], pv)[0]
    assert F[4] == pytest.approx(p.formation_stiffness * 0.01)
    # sliding fast: dynamic bit friction u F_b R opposing the rotation (torque enters with a minus)
    assert F[5] == pytest.approx(p.bit_friction * F[4] * p.bit_radius, rel=1e-6)
    # the surface eta*sin(n*phi2) lifts the contact point by eta at phi2 = pi/(2 n)
    y[4] = p.formation_amplitude
    y[7] = math.pi / 2
    assert forces(np.zeros(1), y[None, :], pv)[0][4] == pytest.approx(0.0, abs=1e-9)


def test_stabilizer_contact_switches_off_bending():
    """Eq. 12 while x2^2 + y2^2 < s^2: body 2 feels eps1 k_l1 (x1 - eps1 x2) - k_l2 (1-eps4)^2 x2;
    eq. 13 beyond: no bending force. Dry hole (no added mass), phi2 = 0 so the eccentric
    coupling acts along y only, bit loaded to equilibrium: the x2 force is weight + bending."""
    p = LumpedParameters(top_drive_speed=0.0, mud_density=0.0)
    d = derive(p)
    pv = pack(p, d)

    def lateral_accel(x1, x2):
        y = np.zeros(16)
        y[4] = p.wob / p.formation_stiffness
        y[0] = y[4] + d.m1 * p.gravity * math.cos(p.inclination) / d.k_z
        y[1], y[5] = x1, x2
        return rhs(0.0, y, pv)[13] * d.lateral_mass2

    inside, outside = 0.5 * p.clearance_stabilizer, 1.5 * p.clearance_stabilizer
    g2 = -d.m2 * p.gravity * math.sin(p.inclination)  # body 2's lateral weight (dry)
    k2 = d.k_l2 * (1 - p.bha_mass_point) ** 2
    assert lateral_accel(0.0, -inside) == pytest.approx(g2 + 0.5 * d.k_l1 * (0.5 * inside) + k2 * inside, rel=1e-9)
    assert lateral_accel(0.0, -outside) == pytest.approx(g2, rel=1e-12)

"""Derived lumped constants against closed forms."""
import math

import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.optimize import brentq

from drillstring.lumped import LumpedParameters, derive


def test_neutral_point_balance():
    # the axial buoyed weight below the neutral point equals the WOB (definition of the NP)
    for wob in (40e3, 60e3, 100e3):
        d = derive(LumpedParameters(wob=wob))
        assert d.weight_axial == pytest.approx(wob, rel=1e-12)


def test_length_below_neutral_point_by_hand():
    beta = 1 - 1500 / 7850
    a = math.pi / 4 * (0.1016**2 - 0.0932**2)
    w = 7850 * a * 9.8 * beta * math.cos(math.radians(60))  # N/m along the hole, pipe = BHA in Table 1
    d = derive(LumpedParameters())
    assert d.l1 == pytest.approx(40e3 / w - 45.0, rel=1e-12)
    assert d.upper_length == pytest.approx(3500 - 45 - d.l1)


def test_span_stiffness_mid_span_is_48EI_over_l3():
    p = LumpedParameters()
    d = derive(p)
    EI = p.youngs_modulus * math.pi / 64 * (p.bha_od**4 - p.bha_id**4)
    assert d.k_l2 == pytest.approx(48 * EI / p.bha_length**3, rel=1e-12)


def _fixed_free_tip_inertia(rho, G, Ip, L, Ib):
    """First torsional frequency (Hz) of a uniform shaft fixed at the top with an inertia Ib at
    the free end: x tan x = rho Ip L / Ib, x = omega L / c (validation README, section 4)."""
    r = rho * Ip * L / Ib
    x = brentq(lambda x: x * math.tan(x) - r, 1e-9, math.pi / 2 - 1e-12)
    return x * math.sqrt(G / rho) / L / (2 * math.pi)


def test_reference_formula_reproduces_validation_case():
    # README section 4: 5 in x 4.276 in pipe, 3000 m, I_b = 600 kg m^2 -> 0.10691 Hz (5 digits printed)
    Ip = math.pi / 32 * (0.127**4 - 0.10861**4)
    f = _fixed_free_tip_inertia(7850, 79.3e9, Ip, 3000.0, 600.0)
    assert f == pytest.approx(0.10691, abs=1e-5)


def test_torsional_lumping_against_continuous_shaft():
    """The two-inertia torsional model (k_t, J1 with the Rayleigh share, k_r1, J2) against the
    exact first mode of the same pipe, top drive to bit, with the BHA inertia at the end.
    Tolerance 8 %: lumping l1 (28 % of the shaft here) into one point is a first-order
    approximation; measured -6.3 % for the base case."""
    p = LumpedParameters()
    d = derive(p)
    K = np.array([[d.k_t + d.k_r1, -d.k_r1], [-d.k_r1, d.k_r1]])
    M = np.diag([d.J1 + d.m1 * p.eccentricity_string**2, d.J2 + d.m2 * p.eccentricity_bha**2])
    f_lumped = math.sqrt(eigh(K, M, eigvals_only=True)[0]) / (2 * math.pi)
    Ip = math.pi / 32 * (p.string_od**4 - p.string_id**4)
    f_exact = _fixed_free_tip_inertia(p.steel_density, p.shear_modulus, Ip, p.bit_depth - p.bha_length,
                                      d.J2 + d.m2 * p.eccentricity_bha**2)
    assert f_lumped == pytest.approx(f_exact, rel=0.08)


def test_fluid_terms():
    p = LumpedParameters()
    d = derive(p)
    # added mass C_a rho_f pi D^2/4 plus the bore mud, per metre
    per_m = 1500 * math.pi / 4 * (1.7 * 0.1016**2 + 0.0932**2)
    assert d.lateral_mass2 - d.m2 == pytest.approx(per_m * 45.0, rel=1e-12)
    assert d.c_drag2 == pytest.approx(0.5 * 1500 * 1.0 * 0.1016 * 45.0, rel=1e-12)
    dry = derive(LumpedParameters(mud_density=0.0))
    assert dry.lateral_mass1 == dry.m1 and dry.c_drag1 == 0.0 and dry.buoyancy == 1.0

"""Vertical buckling: which boundary conditions give Lubinski's 1.94 (EI w²)^(1/3) (issue 17).

The FE's linearized buckling of a string hanging in a vertical hole (bit held on the hole axis,
free to tilt; top held laterally and clamped) is compared with an independent finite-difference
solve of the same beam-column equation, EI y'''' − ((w x − F) y')' = 0 (x up from the bit, F the
WOB), lengths in units of (EI/w)^(1/3) (17.7 m for 5 in pipe in 1.2 SG mud):

* bit pinned (y = y'' = 0), top held at Λ = L/m (y = y' = 0): f(Λ) = F/(w m) falls slowly with
  the length: 1.94 at Λ = 8.36, 1.65 at 30 (500 m of 5 in pipe), 1.45 at 184 (3000 m), towards
  1.0188 as Λ → ∞, like 1/ln Λ (f ≈ 1.019 + 2.2/ln Λ). The lateral reaction at the bit makes
  y' ~ 1/x far above it (y' solves an Airy equation with a constant right-hand side), so the
  held top keeps mattering;
* no lateral reaction at the bit (top free laterally): y' = Ai(x − f) exactly and y''(0) = 0 gives
  Ai'(−f) = 0, f = 1.01879 at any length beyond a few m;
* bit clamped (y' = 0, seed 000 eq. 11): 3.07 at Λ = 56.5 (1000 m), towards Ai's zero 2.338.

So Lubinski's 1.94 is the pinned-bit value of a string held laterally 8.36 units (148 m of 5 in pipe) above the bit
(his power series were summed over a finite length; Cebeci et al., SPE-194974-MS 2019, note via
Cunha 2004 that they fail for long strings). The T&D keeps 1.94 and states these conditions
(``tnd.buckling``); the FE answers the conditions it is given.
"""
import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.optimize import brentq
from scipy.special import ai_zeros

from drillstring.fem.boundary import EndConditions, Supports, drilling_supports
from drillstring.fem.buckling import buckling_load
from drillstring.fem.geometry import straight_line
from drillstring.fem.model import FEModel, Sections
from drillstring.fem.static import solve_static
from drillstring.tnd.buckling import LUBINSKI_HELD_LENGTH, vertical_sinusoidal

from fem_helpers import E_STEEL, G_STEEL, ID, OD, RHO_STEEL

MUD = 1200.0


def ode_coefficient(lam, bottom="pinned", top="held", per=40):
    """f = F_cr/(w m) of y'''' − ((ξ − f) y')' = 0 on [0, Λ] by finite differences (energy form:
    ∫ y''² + ξ y'² = f ∫ y'²), second order in the grid step 1/per."""
    n = int(np.ceil(lam * per))
    h = lam / n
    x = np.linspace(0.0, lam, n + 1)
    D2 = sp.diags([np.ones(n - 1), -2 * np.ones(n - 1), np.ones(n - 1)], [0, 1, 2], shape=(n - 1, n + 1)) / h**2
    D1 = sp.diags([-np.ones(n), np.ones(n)], [0, 1], shape=(n, n + 1)) / h
    xm = 0.5 * (x[:-1] + x[1:])
    K = (h * D2.T @ D2 + h * D1.T @ sp.diags(xm) @ D1).tocsc()
    G = (h * D1.T @ D1).tocsc()
    keep = np.ones(n + 1, bool)
    keep[0] = False                      # the bit on the hole axis
    if bottom == "clamped":
        keep[1] = False
    if top == "held":
        keep[[-1, -2]] = False           # top on the axis and vertical
    K, G = K[keep][:, keep], G[keep][:, keep]
    return float(spla.eigsh(K, k=1, M=G, sigma=0.0, which="LM")[0][0])


def fe_coefficient(length, h=2.0, top="held", bit_tilt="free"):
    """FE buckling load of a 5 in pipe hanging in a vertical hole, in units of (EI w²)^(1/3)
    (w buoyed in 1.2 SG mud, as the T&D's), and the length in m = (EI/w)^(1/3)."""
    md = np.arange(0.0, length + h / 2, h)
    nn = md.size
    xyz, F = straight_line(md, 0.0)
    sec = Sections.from_pipe(OD, ID, E_STEEL, G_STEEL, RHO_STEEL, mud_density=MUD, n=nn - 1)
    if top == "held":
        sup = drilling_supports(nn, EndConditions(bit_tilt=bit_tilt))
    else:   # top free laterally: only its axial position and spin held
        b = 6 * (nn - 1)
        sup = Supports(fixed=(0, 3, b + 1, b + 2))
    # no wall: a straight string in a vertical hole touches nothing before onset
    m = FEModel(xyz, F, sec, sup, node_md=md)
    F_cr, _ = buckling_load(m, solve_static(m))
    ei, w = E_STEEL * sec.I[0], sec.weight[0]
    unit = np.cbrt(ei / w)
    # buoyed weight, as the T&D's (string.buoyed_weight): ρ A g (1 − ρ_mud/ρ)
    assert w == pytest.approx(RHO_STEEL * sec.A[0] * 9.80665 * (1 - MUD / RHO_STEEL), rel=1e-12)
    return F_cr[0] / np.cbrt(ei * w * w), length / unit, unit


@pytest.mark.parametrize("length", [500.0, 3000.0])
def test_fe_matches_the_ode_with_the_same_conditions(length):
    f_fe, lam, _ = fe_coefficient(length)
    f_ode = ode_coefficient(lam)
    # 2e-3: 2 m elements are 0.12 m-units; the FD grid 1/40 unit (both second order)
    assert f_fe == pytest.approx(f_ode, rel=2e-3)
    # the 1.45–1.65 for 500–3000 m: the held top at finite length, not an FE error
    assert 1.40 < f_fe < 1.70


def test_lubinski_194_is_the_pinned_bit_held_at_8_units():
    # the length at which bit pinned + top held gives 1.94
    lam = brentq(lambda L: ode_coefficient(L) - 1.94, 6.0, 12.0, xtol=1e-3)
    assert lam == pytest.approx(LUBINSKI_HELD_LENGTH, abs=0.05)
    # the FE with those conditions (5 in pipe, 1.2 SG: a unit is 17.7 m) gives Lubinski's value
    unit = fe_coefficient(100.0)[2]
    f_fe, _, _ = fe_coefficient(lam * unit, h=0.25)
    # 3e-3: 0.25 m elements (0.015 units) and the 1e-3 bracket on the length
    assert f_fe == pytest.approx(1.94, rel=3e-3)
    # and the T&D's limit is that value, with the FE's buoyed weight
    sec = Sections.from_pipe(OD, ID, E_STEEL, G_STEEL, RHO_STEEL, mud_density=MUD, n=1)
    ei, w = E_STEEL * sec.I[0], sec.weight[0]
    assert vertical_sinusoidal(ei, w) == pytest.approx(f_fe * np.cbrt(ei * w * w), rel=3e-3)


def test_long_string_tends_to_the_airy_limit():
    # held top: f falls monotonically with length towards Ai'(−f) = 0 ...
    airy = -ai_zeros(1)[1][0]                    # 1.018793
    lams = (30.0, 184.0, 1000.0)
    f = [ode_coefficient(lam, per=10) for lam in lams]
    assert f[0] > f[1] > f[2] > airy
    # like 1/ln Λ (the bit's reaction C shrinks as 1/ln Λ, module docstring): (f − 1.019) ln Λ is
    # 2.22 at 184 and 2.25 at 1000 units (2.20 at 100, 2.26 at 3000): within 3 %
    rate = [(fi - airy) * np.log(lam) for fi, lam in zip(f[1:], lams[1:])]
    assert rate[1] == pytest.approx(rate[0], rel=0.03)
    # ... and with no lateral reaction at the bit (top free) the FE is that limit at any length
    e2, e1 = (fe_coefficient(1000.0, h=h, top="free")[0] - airy for h in (2.0, 1.0))
    # measured 1.0e-3 and 2.5e-4 above the exact Airy zero with 2 m and 1 m elements: second
    # order (ratio 4 within 10 %), so the FE converges to it
    assert 0 < e1 < 5e-4
    assert e2 / e1 == pytest.approx(4.0, rel=0.1)


def test_clamped_bit_tends_to_the_airy_zero():
    # seed 000's clamped bit (eq. 11): the FE against the ODE with y'(0) = 0, both well above
    # the pinned value, tending to Ai(−f) = 0, f = 2.338
    f_fe, lam, _ = fe_coefficient(1000.0, bit_tilt="fixed")
    # the FD's clamp (y₁ = 0) is first order: Richardson-extrapolate two grids (3.0809, 3.0747 → 3.0685)
    f_ode = 2 * ode_coefficient(lam, bottom="clamped", per=80) - ode_coefficient(lam, bottom="clamped", per=40)
    assert f_fe == pytest.approx(f_ode, rel=1e-3)
    assert f_fe > -ai_zeros(1)[0][0]

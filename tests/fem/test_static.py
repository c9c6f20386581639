"""Static equilibrium with contact: stiff-string hook loads, bending in a build, buckling onset."""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.fem.boundary import EndConditions, Prescribed, Supports, drilling_supports
from drillstring.fem.buckling import buckling_load
from drillstring.fem.geometry import plane_arc_well, straight_line
from drillstring.fem.model import FEModel, Sections, WallContact
from drillstring.fem.profiles import section_forces, stresses
from drillstring.fem.static import kinematic_velocity, solve_static

from fem_helpers import E_STEEL, G_STEEL, ID, OD, RHO_STEEL

HOLE = 0.2159   # 8.5 in
BUILD = np.radians(3.0) / 30.0


def contact(nn, mu, k=1e7):
    return WallContact(np.full(nn, (HOLE - OD) / 2), np.full(nn, OD / 2), np.full(nn, k),
                       np.full(nn, 0.5), np.full(nn, mu))


@pytest.fixture(scope="module")
def reference_well():
    """Validation §2: 1000 m vertical, 3°/30 m to 90°, 1000 m horizontal; 5 in pipe, 1.2 SG, μ 0.25."""
    md = np.arange(0.0, 2900.0 + 5.0, 10.0)
    xyz, F = plane_arc_well(md, 1000.0, BUILD)
    nn = md.size
    sec = Sections.from_pipe(OD, ID, E_STEEL, G_STEEL, RHO_STEEL, mud_density=1200.0, n=nn - 1)
    return FEModel(xyz, F, sec, drilling_supports(nn, EndConditions()), contact=contact(nn, 0.25), node_md=md)


@pytest.mark.parametrize("mode,axial,spin,exact", [
    ("pick-up", -1.0, 0.0, 432.94e3),
    ("slack-off", 1.0, 0.0, 245.51e3),
    ("rotating", 0.0, 1.0, 349.07e3),
])
def test_hook_loads_match_soft_string(reference_well, mode, axial, spin, exact):
    m = reference_well
    st = solve_static(m, kinematic_velocity(m, axial, spin))
    hook = -st.reactions[0]          # the top holds the string up-hole (−t)
    # README §2 exact soft string; stiff-string FE within 2 % (the bound). Measured:
    # −0.12 % pick-up, +0.16 % slack-off, −0.01 % rotating: the bending stiffness lets the pipe
    # cut the corner at the ends of the build, where the side force is concentrated instead of
    # spread as T·κ, and 10 m elements integrate the drag a little differently from the ODE
    assert hook == pytest.approx(exact, rel=0.02)
    assert hook == pytest.approx(exact, rel=0.003)
    if mode == "rotating":
        # surface torque of the rotating string = Σ μ F_n r over the contacts, as soft string says
        Fn = m.contact_normal(st.q_full)
        assert st.reactions[3] == pytest.approx(0.25 * Fn.sum() * OD / 2, rel=1e-3)
        assert st.reactions[3] > 0   # the top drive must turn the string against friction


def test_bending_stress_in_constant_build(reference_well):
    m = reference_well
    st = solve_static(m, kinematic_velocity(m, -1.0, 0.0))
    sf = section_forces(m, st.q_full)
    sb = sf["bending_moment"] * (OD / 2) / m.sec.I     # mean over each element
    mid = 0.5 * (m.node_md[:-1] + m.node_md[1:])
    # In pick-up the tension holds the pipe on the high side of the upper build and the weight
    # brings it to the low side of the lower build (T κ = w sin α near 1480 m), where it
    # crosses the hole over ~60 m; the windows keep 80 m away from that crossing and from
    # the ends of the build (1000 m, 1900 m), where the curvature changes
    q = st.q_full.reshape(-1, 6)
    c = (HOLE - OD) / 2
    expected = E_STEEL * BUILD * OD / 2       # 22.9 MPa
    for lo, hi, side in ((1100.0, 1380.0, 1.0), (1590.0, 1800.0, -1.0)):
        nodes = (m.node_md >= lo) & (m.node_md <= hi)
        assert np.all(side * q[nodes, 1] > c)       # on the wall, high (+h) or low (−h) side
        inside = (mid > lo) & (mid < hi)
        # on the wall the pipe takes the hole's curvature; the chord polygon bends each
        # element by its arc angle exactly (0.1 %: offsets vary slowly with the contact force)
        assert sb[inside] == pytest.approx(expected, rel=1e-3)
    # between the node contacts the 10 m spans also carry their own weight: the end stresses
    # differ from the mean by about the span moment qL²/12 (q ≤ 222 N/m, 1.85 kN·m ≈ 20 MPa)
        ends = stresses(m, sf)["bending_stress"][inside]
        span = 222 * 100 / 12 * (OD / 2) / m.sec.I[0]
        assert np.all(np.abs(ends - expected) < span)
    # the straight sections carry (almost) no bending away from the build and from the bit,
    # where the pipe climbs off the low side to the bit held on the hole axis
    assert np.all(sb[(mid < 800) | ((mid > 2200) & (mid < 2800))] < 0.02 * expected)
    # axial force: tension decreasing down-hole in pick-up, zero at the free bit
    N = sf["axial_force"]
    # element 0 is read at its middle, 5 m below the hook: half an element's weight less
    assert N[0] == pytest.approx(-st.reactions[0] - m.sec.weight[0] * 5.0, rel=1e-6)
    assert abs(N[-1]) < m.sec.weight[-1] * 10.0


def lying_pipe(inc_deg, length=100.0, h=1.0):
    md = np.arange(0.0, length + h / 2, h)
    nn = md.size
    xyz, F = straight_line(md, np.radians(inc_deg))
    sec = Sections.from_pipe(OD, ID, E_STEEL, G_STEEL, RHO_STEEL, mud_density=1200.0, n=nn - 1, g=9.81)
    c = (HOLE - OD) / 2
    b = 6 * (nn - 1)
    # the ends are pinned on the low side (v = −c), where the pipe lies, not on the hole axis:
    # an end climbing from the axis to the wall is an unsupported span that buckles first
    low = tuple(Prescribed(d, lambda t: (-c, 0.0, 0.0)) for d in (1, b + 1))
    sup = Supports(fixed=(0, 2, 3, b + 2), prescribed=low)
    return FEModel(xyz, F, sec, sup, contact=contact(nn, 0.0, k=1e8), node_md=md), sec, c


@pytest.mark.parametrize("inc,tol", [
    (90.0, 1e-3),   # uniform axial force: only the discrete number of half-waves (12.5 m in 100 m)
    (60.0, 0.05),   # the weight along the hole leaves a tension gradient DP's local formula ignores (+2.7 %)
])
def test_sinusoidal_onset_dawson_paslay(inc, tol):
    m, sec, c = lying_pipe(inc)
    st = solve_static(m)
    # the pipe rests on the low side: every interior node in contact
    assert np.all(m.contact_normal(st.q_full)[1:-1] > 0)
    F, phi = buckling_load(m, st)
    EI = E_STEEL * sec.I[0]
    dp = 2 * np.sqrt(EI * sec.weight[0] * np.sin(np.radians(inc)) / c)
    if inc == 90.0:
        assert dp == pytest.approx(156.72e3, rel=1e-4)   # README §3 value
    assert F[0] == pytest.approx(dp, rel=tol)
    # the buckle is a sideways (circumferential, w) sinusoid, not a lift towards the high side
    red = m.asm.reduced_index
    nodes = np.arange(m.n_nodes)
    w = phi[red[nodes * 6 + 2][red[nodes * 6 + 2] >= 0], 0]
    v = phi[red[nodes * 6 + 1][red[nodes * 6 + 1] >= 0], 0]
    assert np.linalg.norm(w) > 100 * np.linalg.norm(v)


def short_bend(od, id_, hole, T=200e3, h=0.5):
    """A 10°/30 m bend 30 m long between two straight sections; weightless pipe under tension T."""
    import dataclasses
    k = np.radians(10.0) / 30.0
    md = np.arange(0.0, 150.0 + h / 2, h)
    nn = md.size
    xyz, F = plane_arc_well(md, 60.0, k, inc_max=np.radians(10.0))
    sec = Sections.from_pipe(od, id_, E_STEEL, G_STEEL, RHO_STEEL, n=nn - 1)
    sec = dataclasses.replace(sec, weight=0 * sec.weight)
    con = WallContact(np.full(nn, (hole - od) / 2), np.full(nn, od / 2), np.full(nn, 1e8),
                      np.full(nn, 0.5), np.full(nn, 0.0))
    b = 6 * (nn - 1)
    m = FEModel(xyz, F, sec, Supports(fixed=(0, 1, 2, 3, 4, 5, b + 1, b + 2), loads={b: T}),
                contact=con, node_md=md)
    st = solve_static(m)
    return m, st, m.contact_normal(st.q_full), T * k * h


def test_side_forces_flexible_pipe_vs_stiff_collar_in_a_dogleg():
    # drill pipe: it follows the wall and the side force is the soft-string T κ per length
    m, st, Fn, soft_node = short_bend(OD, ID, HOLE)
    md = m.node_md
    mid = (md > 70) & (md < 80)
    assert Fn[mid] == pytest.approx(soft_node, rel=5e-3)    # penalty/chord effects ~1e-4
    assert Fn.sum() == pytest.approx(200e3 * np.radians(10.0), rel=0.01)
    entry_dp = md[Fn > 0].min()
    # 8 in × 3 in collar in 12¼ in hole: λ = √(EI/T) ≈ 9 m ≫ its clearance, so (stiff-string
    # theory) it bridges the start of the bend, presses on the outer wall beyond both ends
    # of the bend, and the wall carries more than T·Δα in total (extra bending reactions)
    m, st, Fn, soft_node = short_bend(0.2032, 0.0762, 0.3111)
    v = st.q_full.reshape(-1, 6)[:, 1]
    on = Fn > 0
    assert md[on & (md > 55) & (md < 95)].min() > entry_dp + 3.0
    outer = on & ((md < 60) | (md > 90))
    assert np.any(outer & (md < 60)) and np.any(outer & (md > 90))
    assert np.all(v[outer] < 0) and np.all(v[on & ~outer] > 0)   # high side is inside the build
    assert Fn.sum() > 1.1 * 200e3 * np.radians(10.0)


def test_cantilever_under_its_weight_is_exact_at_the_nodes():
    # horizontal cantilever, consistent gravity loads: cubic Timoshenko elements reproduce
    # δ = wL⁴/(8EI) + wL²/(2κGA) at the nodes exactly, and the pipe sags to the low side (−h)
    L, n = 12.0, 4
    md = np.linspace(0.0, L, n + 1)
    xyz, F = straight_line(md, np.radians(90.0))
    sec = Sections.from_pipe(OD, ID, E_STEEL, G_STEEL, RHO_STEEL, n=n)
    m = FEModel(xyz, F, sec, Supports(fixed=tuple(range(6))), geometric="none")
    st = solve_static(m)
    w = sec.weight[0]
    exact = w * L**4 / (8 * E_STEEL * sec.I[0]) + w * L**2 / (2 * sec.kappa[0] * G_STEEL * sec.A[0])
    tip = st.q_full.reshape(-1, 6)[-1]
    assert tip[1] == pytest.approx(-exact, rel=1e-9)
    assert abs(tip[2]) < 1e-12 and abs(tip[0]) < 1e-12
    # the support carries the whole weight and its moment
    assert st.reactions[1] == pytest.approx(w * L, rel=1e-12)

"""Rotating torque, FE against soft string (issue 17): the FE is below the soft string because
a rotating pipe climbs the wall.

On the wall the pipe carries its side load S (weight across the hole plus T·κ) by the wall's
normal force N and the friction μN, which for a turning pipe acts around the hole. The two are
perpendicular, so N·√(1 + μ²) = S and the pipe settles at atan(μ) up the wall from where S
pushes it. Johancsik's soft string sets N = S (no climb). Hence, with the same weight and
well, the FE's normal-force sum times √(1 + μ²) is the soft string's, and the FE's torque
Σ μ N r is the soft string's over √(1 + μ²): −3.0 % at μ = 0.25, −4.2 % at μ = 0.3. Hook
loads agree (the climb changes no axial force: friction is all circumferential).

On the Jinqian case (μ 0.3, rotating off bottom) the FE torque measured −0.7 % against the soft
string: its drill pipe matches after the factor (+0.5 % in the build, −0.9 % in the hold), but
its stiff BHA (heavy-weight pipe, collars, stabilizer, the last 311 m) presses the wall 6.3 %
harder than the soft string's side load, as a stiff collar does in a dogleg
(tests/fem/test_static.py); the two effects nearly cancel there.

"""
import numpy as np
import pytest

from drillstring.fem.boundary import EndConditions, drilling_supports
from drillstring.fem.geometry import plane_arc_well
from drillstring.fem.model import FEModel, Sections, WallContact
from drillstring.fem.static import kinematic_velocity, solve_static
from drillstring.tnd.analysis import evaluate
from drillstring.operations import LoadCase
from drillstring.tnd.stations import StationModel

from tnd_wells import BUILD, ID, OD, RHO_MUD, RHO_STEEL, jbuild_well

E, G = 207e9, 79.3e9
HOLE = 0.2159


def both_models(mu, h=10.0):
    """Validation §2 well (1000 m vertical, 3°/30 m to 90°, 1000 m horizontal), 5 in pipe in
    1.2 SG mud: the FE rotating off bottom and the soft string with the FE's buoyed weight."""
    md = np.arange(0.0, 2900.0 + h / 2, h)
    xyz, F = plane_arc_well(md, 1000.0, BUILD)
    nn = md.size
    sec = Sections.from_pipe(OD, ID, E, G, RHO_STEEL, mud_density=RHO_MUD, n=nn - 1)
    con = WallContact(np.full(nn, (HOLE - OD) / 2), np.full(nn, OD / 2), np.full(nn, 1e7),
                      np.full(nn, 0.5), np.full(nn, mu))
    fe = FEModel(xyz, F, sec, drilling_supports(nn, EndConditions()), contact=con, node_md=md)
    rot = LoadCase("rotating_off_bottom", rpm=1.0)
    st = solve_static(fe, kinematic_velocity(fe, rot.axial_speed, rot.rpm))
    s_md, inc, azi, tvd = jbuild_well(1.0)
    soft = evaluate(StationModel.from_arrays(s_md, inc, azi, tvd, w=sec.weight[0], mu=mu, r_torque=OD / 2),
                    (rot,), helical_contact=False)[rot.name]
    return fe, st, soft, sec.weight[0]


@pytest.mark.parametrize("mu", [0.25, 0.5])
def test_fe_normal_force_is_the_soft_strings_over_sqrt_1_plus_mu2(mu):
    fe, st, soft, w = both_models(mu)
    k = np.sqrt(1.0 + mu * mu)
    fn = fe.contact_normal(st.q_full)
    # whole well: measured FE·k/soft = 0.9963 at both μ (0.9962 with 5 m elements): the 0.4 %
    # left is the stiff pipe's corner at the ends of the build, where the side load is
    # concentrated instead of spread as T·κ; without the factor the gap is 3–11 %
    assert fn.sum() * k == pytest.approx(soft.normal.sum(), rel=0.006)
    assert abs(fn.sum() - soft.normal.sum()) / soft.normal.sum() > 0.02
    # horizontal leg away from both ends: S = w per length exactly, N = w/k per length
    md = fe.node_md
    hor = (md > 2100.0) & (md < 2800.0)
    assert np.mean(fn[hor]) / 10.0 == pytest.approx(w / k, rel=1e-3)    # 10 m per node; 1e-3: penalty
    # the pipe sits atan(μ) up the wall from the low side (offsets v along h, w along r)
    q = st.q_full.reshape(-1, 6)
    angle = np.arctan2(np.abs(q[hor, 2]), -q[hor, 1])
    assert np.max(np.abs(angle - np.arctan(mu))) < 1e-4          # rad; friction regularization
    # torque: Σ μ N r in both models, so the FE's is the soft string's over k
    assert st.reactions[3] == pytest.approx(soft.surface_torque / k, rel=0.006)
    # the hook load is not touched by the climb (rotating: no axial friction)
    assert -st.reactions[0] == pytest.approx(soft.hook_load, rel=1e-3)

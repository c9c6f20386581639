"""The moving wall: the one contact law in the string's position relative to the wall."""
import numpy as np
import pytest

from drillstring.fem.boundary import Supports
from drillstring.fem.geometry import straight_line
from drillstring.fem.model import FEModel, Sections, WallContact
from drillstring.integrators import GeneralizedAlpha, NewtonOptions
from drillstring.riser.coupling import (FixedWall, MovingWallContact, RiserWall, contact_params,
                                        interpolation_matrix)
from drillstring.transient.problem import FEProblem

OD, ID, HOLE = 0.127, 0.108, 0.2159
CLEAR = (HOLE - OD) / 2


def _pipe(n=6, length=10.0, contact=True, extra=(), mu=0.3, push=0.0):
    md = np.linspace(0.0, length, n)
    xyz, F = straight_line(md, inc=0.0)                    # vertical: h north, r east
    sec = Sections.from_pipe(OD, ID, 210e9, 81e9, 7850.0, n=n - 1)
    sec = Sections(**{**sec.__dict__, "weight": np.zeros(n - 1)})   # no gravity: only the wall acts
    wc = WallContact(np.full(n, CLEAR), np.full(n, OD / 2), np.full(n, 1e7), np.full(n, 0.5), np.full(n, mu),
                     v_reg=1e-3, delta_s=2e-4) if contact else None
    # top: axial and spin held; laterally free (a free body), optionally pushed south at every node
    sup = Supports(fixed=(0, 3), loads={6 * i + 1: -push for i in range(n)} if push else {})
    return FEModel(xyz, F, sec, sup, contact=wc, extra_terms=extra, node_md=md)


class _Wall:
    """A wall translating north at speed V from t = 0 (and east at speed Ve)."""

    def __init__(self, V=0.0, Ve=0.0, o0=(0.0, 0.0)):
        self.V, self.Ve, self.o0 = V, Ve, np.asarray(o0, float)

    def __call__(self, t, md):
        n = np.size(md)
        o = self.o0 + np.array([self.V * t, self.Ve * t])
        return np.tile(o, (n, 1)), np.tile([self.V, self.Ve], (n, 1))


def test_zero_offset_is_the_fixed_wall_law():
    fixed = _pipe()
    nodes = fixed.contact_nodes
    term = MovingWallContact(nodes, fixed.node_md[nodes], contact_params(fixed, nodes), FixedWall())
    rng = np.random.default_rng(2)
    q = np.zeros(fixed.n_nodes * 6)
    v = rng.normal(size=q.size)
    q.reshape(-1, 6)[:, 1:3] = (CLEAR + 1e-3) * np.stack([np.cos(np.arange(6)), np.sin(np.arange(6))], 1)
    f_fixed, Bq, Bv, Fn = fixed.contact_force(q, v)
    f, Jq, Jv, Fn2 = term.forces(0.0, q, v)
    # the same compiled kernel with the same parameters: equal to the last bit
    np.testing.assert_array_equal(f, f_fixed.reshape(-1, 6)[nodes, :4])
    np.testing.assert_array_equal(Jq, Bq[nodes, :4, :4])
    np.testing.assert_array_equal(Fn2, Fn)


def test_a_shifted_wall_is_the_same_law_in_relative_coordinates():
    fixed = _pipe()
    nodes = fixed.contact_nodes
    o = np.array([0.03, -0.02])
    od = np.array([0.4, 0.1])
    term = MovingWallContact(nodes, fixed.node_md[nodes], contact_params(fixed, nodes),
                             lambda t, md: (np.tile(o, (np.size(md), 1)), np.tile(od, (np.size(md), 1))))
    rng = np.random.default_rng(5)
    rel = np.zeros(fixed.n_nodes * 6)
    rel.reshape(-1, 6)[:, 1:3] = (CLEAR + 5e-4) * np.stack([np.cos(np.arange(6.)), np.sin(np.arange(6.))], 1)
    vrel = rng.normal(size=rel.size) * 0.1
    q, v = rel.copy(), vrel.copy()
    q.reshape(-1, 6)[:, 1:3] += o
    v.reshape(-1, 6)[:, 1:3] += od
    f_rel = fixed.contact_force(rel, vrel)[0].reshape(-1, 6)[nodes, :4]
    np.testing.assert_allclose(term.forces(0.0, q, v)[0], f_rel, rtol=1e-12, atol=1e-9)


def test_friction_opposes_the_velocity_relative_to_the_moving_wall():
    m = _pipe(mu=0.3)
    nodes = m.contact_nodes
    V = 0.5     # the wall slides east under a string pressed north onto it, the string at rest
    term = MovingWallContact(nodes, m.node_md[nodes], contact_params(m, nodes), _Wall(Ve=V))
    q = np.zeros(m.n_nodes * 6)
    q.reshape(-1, 6)[:, 1] = CLEAR + 1e-3                  # 1 mm into the wall, north
    v = np.zeros_like(q)
    f, _, _, Fn = term.forces(0.0, q, v)
    assert np.all(Fn > 0)
    # normal force pushes the string south (back into the hole); relative sliding velocity of the
    # string on the wall is −V east, so friction on the string points east, μ F_n (regularized)
    np.testing.assert_allclose(f[:, 1], -Fn, rtol=1e-12)
    np.testing.assert_allclose(f[:, 2], 0.3 * Fn * V / np.hypot(V, 1e-3), rtol=1e-10)
    # e_φ = t × n = east here: the friction torque R f_φ turns the string clockwise from above
    np.testing.assert_allclose(f[:, 3], OD / 2 * f[:, 2], rtol=1e-12)
    # the same wall at rest, the string sliding east at V: friction reverses (it only sees V_rel)
    term0 = MovingWallContact(nodes, m.node_md[nodes], contact_params(m, nodes), FixedWall())
    v.reshape(-1, 6)[:, 2] = -V
    np.testing.assert_allclose(term0.forces(0.0, q, v)[0], f, rtol=1e-12)


def test_a_string_at_rest_is_pushed_with_a_wall_moving_sideways():
    base = _pipe()
    nodes = base.contact_nodes
    V = 0.2                                  # m/s north
    wall = _Wall(V=V)
    term = MovingWallContact(nodes, base.node_md[nodes], contact_params(base, nodes), wall)
    P = 500.0                                # N per node, south: keeps the string on the wall
    m = _pipe(contact=False, extra=[term], push=P)
    solver = GeneralizedAlpha.chung_hulbert(0.8, newton=NewtonOptions(atol_r=1e-6))
    prob = FEProblem(m)
    s = solver.init(prob, 0.0, np.zeros(m.n), np.zeros(m.n))
    dt, t_end = 1e-3, 1.0
    for _ in range(int(t_end / dt)):
        s, _ = solver.step(prob, s, dt)
    qf, vf, _ = m.expand(s.q, s.t, s.v)
    lat = qf.reshape(-1, 6)[:, 1]
    vel = vf.reshape(-1, 6)[:, 1]
    # the load presses the string on the wall's south side; the wall reached it after c/V = 0.22 s
    # (plus the time the load took to bring it there) and has carried it since: the same speed,
    # one clearance behind the wall's axis less the penetration that carries the load: in the
    # law's smoothed onset (P/k < δ_s/2) k δ²/(2 δ_s) = P, δ = √(2 δ_s P/k) (the impact's bounces,
    # restitution 0.5, have died out: velocity measured to 1e-6 of V)
    np.testing.assert_allclose(vel, V, rtol=1e-4)
    np.testing.assert_allclose(lat, V * t_end - CLEAR - np.sqrt(2 * 2e-4 * P / 1e7), atol=1e-8)
    assert np.all(np.abs(qf.reshape(-1, 6)[:, 2]) < 1e-9)      # nothing east


def test_riser_wall_interpolates_along_md_and_in_time():
    wall = RiserWall(np.array([0.0, 10.0, 20.0]))
    d0 = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
    d1 = 3 * d0
    wall.set_interval(0.0, d0, np.zeros((3, 2)), 2.0, d1, np.ones((3, 2)))
    o, od = wall(1.0, np.array([5.0, 10.0, 15.0]))
    np.testing.assert_allclose(o[:, 0], [1.0, 2.0, 1.0])
    np.testing.assert_allclose(od, 0.5)
    W = interpolation_matrix(np.array([0.0, 10.0, 20.0]), np.array([5.0, 12.5]))
    np.testing.assert_allclose(W.sum(axis=1), 1.0)                 # a partition of unity
    f = np.array([2.0, 4.0])
    assert (W.T @ f).sum() == pytest.approx(f.sum())               # forces conserved by Wᵀ


def test_many_dof_force_entries_reach_the_residual_like_a_full_vector():
    # FEModel takes a term's force_entries with many DOFs as one vectorized scatter: the residual
    # must equal the one from the same term's full-size evaluate (repeated DOFs accumulate)
    base = _pipe()
    nodes = base.contact_nodes
    term = MovingWallContact(nodes, base.node_md[nodes], contact_params(base, nodes), _Wall(V=0.3, Ve=-0.1))

    class FullOnly:
        def evaluate(self, t, q, v):
            return term.evaluate(t, q, v)

    a = _pipe(contact=False, extra=[term])
    b = _pipe(contact=False, extra=[FullOnly()])
    rng = np.random.default_rng(9)
    q = rng.normal(size=a.n) * 0.05
    v = rng.normal(size=a.n)
    assert len(term.force_entries(0.4, *a.expand(q, 0.4, v)[:2])[0]) > 8
    ra, rb = a.residual(0.4, q, v), b.residual(0.4, q, v)
    assert np.any(ra != a.residual(0.4, q * 0, v * 0))          # the wall acts at this state
    np.testing.assert_allclose(ra, rb, rtol=1e-13, atol=1e-9)

"""The compiled residual / tangent / band paths of FEModel against the plain numpy formulation.

The reference below is the model's equations written out with dense node-frame element blocks
(Tᵀ K T, einsum over elements) and full sparse matrices, as the model computed them before the
fused kernels; the fast paths must agree with it to round-off.
"""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.fem import elements as el
from drillstring.fem.boundary import EndConditions, drilling_supports
from drillstring.fem.model import Bend, FEModel, PointMass
from drillstring.integrators.linalg import BlockTridiagonal, Factorization

from fem_helpers import bent_test_string

RAYLEIGH = (0.1, 1e-4)
DISK = PointMass(5, 40.0, Id=2.0, Ip=3.0)


def build(geometric="state", lumped=False, bends=True, extra=()):
    md, xyz, F, sec, con = bent_test_string()
    nn = md.size
    sup = drilling_supports(nn, EndConditions(top_torsion="speed", top_speed=6.0, speed_ramp=1.0,
                                              bit_axial="spring", rock_stiffness=5e7, torque_on_bit=800.0))
    P = np.linspace(-2e4, 8e4, nn - 1) if geometric == "fixed" else None
    return FEModel(xyz, F, sec, sup, contact=con, fluid_density=1200.0, drag_coefficient=1.0,
                   rayleigh=RAYLEIGH, node_md=md, point_masses=[DISK], lumped=lumped, geometric=geometric,
                   axial_force=P, bends=[Bend(9, np.radians(1.5), 0.3)] if bends else (), extra_terms=extra)


def node_blocks(m):
    Mn = np.zeros((m.n_nodes, 6, 6))
    Gn = np.zeros((m.n_nodes, 6, 6))
    Kn = np.zeros((m.n_nodes, 6, 6))
    Mn[DISK.node, [0, 1, 2], [0, 1, 2]] = DISK.mass
    Mn[DISK.node, 3, 3] = DISK.Ip
    Mn[DISK.node, [4, 5], [4, 5]] = DISK.Id
    Gn[DISK.node, 4, 5], Gn[DISK.node, 5, 4] = DISK.Ip, -DISK.Ip
    for dof, k in m.supports.springs.items():
        Kn[dof // 6, dof % 6, dof % 6] += k
    return Mn, Gn, Kn


def reference_internal(m, qf, scale=1.0):
    qe = m.asm.gather(qf)
    KGe = el.geometric_stiffness(m.L)
    dmis = m.d_geom - m.d_free
    fe = np.einsum("eij,ej->ei", m.K0n, qe) + scale * m.f0
    P = {"state": np.einsum("ej,ej->e", m.axial_row, qe), "fixed": m.axial_force, "none": None}[m.geometric]
    if P is not None:
        fG = np.einsum("eji,ej->ei", m.T, np.einsum("eij,ej->ei", KGe, dmis))
        fe += P[:, None] * (np.einsum("eij,ej->ei", m.KGn, qe) + scale * fG)
    for b, (fb, _) in zip(m.bends, m._bend_terms(qf, P, scale)):
        fe[b.element] += fb
    f = m.asm.elem_vector(fe)
    for dof, k in m.supports.springs.items():
        f[dof] += k * qf[dof]
    return f


def reference_residual(m, t, q, v):
    qf, vf, af = m.expand(q, t, v)
    Mn, Gn, Kn = node_blocks(m)
    a, b = RAYLEIGH
    C0 = m.asm.full_matrix(a * m.Mn + b * m.K0n, a * Mn + b * Kn)
    r = reference_internal(m, qf) + C0 @ vf - m.gravity_full - m.loads_full
    ve = m.asm.gather(vf)
    spin = 0.5 * (ve[:, 3] + ve[:, 9])
    r += m.asm.elem_vector(spin[:, None] * np.einsum("eij,ej->ei", m.Gn, ve))
    vn = vf.reshape(-1, 6)
    r += (vn[:, 3:4] * np.einsum("nij,nj->ni", Gn, vn)).ravel()
    r -= m.contact_force(qf, vf)[0]
    qn = qf.reshape(-1, 6)
    c, s = np.cos(qn[:, 3] + m.beta), np.sin(qn[:, 3] + m.beta)
    fu = np.zeros_like(qn)
    fu[:, 1], fu[:, 2] = m.me * vn[:, 3] ** 2 * c, m.me * vn[:, 3] ** 2 * s
    V = vn[:, 1:3]
    sV = np.sqrt((V ** 2).sum(1) + 1e-8)
    fu[:, 1:3] -= m.drag[:, None] * sV[:, None] * V
    r -= fu.ravel()
    r += m.asm.full_matrix(m.Mn, Mn) @ af
    for term in m.extra_terms:
        r -= term.evaluate(t, qf, vf)[0]
    return r[m.free]


def state(m, seed=3):
    rng = np.random.default_rng(seed)
    q = rng.normal(scale=0.01, size=m.n)
    q[m.asm.reduced_index[np.arange(m.n_nodes) * 6 + 3][1:]] += 7.0   # spun well past small angles
    v = rng.normal(scale=0.5, size=m.n)
    return q, v


def _scale(x):
    return np.abs(x).max()


@pytest.mark.parametrize("geometric,lumped", [("state", False), ("fixed", True), ("none", False)])
def test_residual_matches_reference(geometric, lumped):
    m = build(geometric, lumped)
    q, v = state(m)
    for t in (0.3, 2.0):      # inside and after the spin ramp (prescribed acceleration on and off)
        r = m.residual(t, q, v)
        ref = reference_residual(m, t, q, v)
        assert np.abs(r - ref).max() < 1e-12 * _scale(ref)
    a = np.random.default_rng(4).normal(size=m.n)
    r2, ma = m.residual_inertia(0.3, q, v, a)
    assert np.array_equal(r2, m.residual(0.3, q, v))
    Ma = m.mass() @ a
    assert np.abs(ma - Ma).max() < 1e-12 * _scale(Ma)
    qf, _, _ = m.expand(q, 0.3, v)
    f, _, _ = m.internal_force(qf, scale=0.6)
    fref = reference_internal(m, qf, 0.6)
    assert np.abs(f - fref).max() < 1e-12 * _scale(fref)


@pytest.mark.parametrize("geometric", ["state", "fixed", "none"])
def test_tangent_matches_finite_differences_of_reference(geometric):
    m = build(geometric)
    q, v = state(m, 5)
    K, C = (X.toarray() for X in m.tangent(0.3, q, v))
    h = 1e-7
    for j in range(m.n):
        e = np.zeros(m.n)
        e[j] = h
        kj = (reference_residual(m, 0.3, q + e, v) - reference_residual(m, 0.3, q - e, v)) / (2 * h)
        cj = (reference_residual(m, 0.3, q, v + e) - reference_residual(m, 0.3, q, v - e)) / (2 * h)
        assert np.abs(K[:, j] - kj).max() < 1e-6 * _scale(K)
        assert np.abs(C[:, j] - cj).max() < 1e-6 * _scale(C)


@pytest.mark.parametrize("bends", [True, False])   # through CSR data / straight into the node blocks
def test_iteration_matrix_is_the_block_sum_and_solves(bends):
    from drillstring.transient.bitrock import RateIndependentBit
    nn = 13
    bit = RateIndependentBit(nn, 1e8, 1e4, 0.005, -1e-4, 0.8, 0.08, 0.5, 2.0, 0.1, 1e-4)
    m = build(extra=[bit], bends=bends)
    q, v = state(m, 7)
    cM, cC, cK = 1.7e6, 1.1e3, 0.55
    S = m.iteration_matrix(0.3, q, v, cM, cC, cK)
    assert isinstance(S, BlockTridiagonal)
    K, C = m.tangent(0.3, q, v)
    ref = (cM * m.mass() + cC * C + cK * K).toarray()
    assert np.abs(S.tocsc().toarray() - ref).max() < 1e-12 * _scale(ref)
    b = np.random.default_rng(1).normal(size=m.n)
    x = Factorization(S).solve(b)
    assert np.abs(x - np.linalg.solve(ref, b)).max() < 1e-10 * _scale(np.linalg.solve(ref, b))
    # an unsafe elimination (a zero pivot block's neighbour) is handed to SuperLU
    S.D[3] *= 1e-12
    bad = S.tocsc().toarray()
    x = Factorization(S).solve(b)
    assert np.abs(bad @ x - b).max() < 1e-6 * _scale(b)


def test_contact_node_forces_match_contact_force_cached_or_not():
    m = build()
    q, v = state(m, 9)
    qf, vf, _ = m.expand(q, 0.3, v)
    f_full, _, _, Fn_ref = m.contact_force(qf, vf)
    ref = f_full.reshape(-1, 6)[m.contact_nodes, :4]
    assert np.any(Fn_ref > 0)
    # the residual's branch-free sweep and the law with Jacobians: the same law, summed in
    # another order (round-off only)
    close = lambda a, b: np.abs(a - b).max() <= 1e-12 * np.abs(b).max()   # noqa: E731
    fc0, Fn0 = m.contact_node_forces(qf, vf)        # computed
    assert close(fc0, ref) and close(Fn0, Fn_ref)
    m.residual(0.3, q, v)
    fc, Fn = m.contact_node_forces(qf, vf)          # from the residual at the same state: the same numbers
    assert np.array_equal(fc, fc0) and np.array_equal(Fn, Fn0)
    fc, Fn = m.contact_node_forces(qf * 1.01, vf)   # another state: computed afresh
    f2 = m.contact_force(qf * 1.01, vf)[0].reshape(-1, 6)[m.contact_nodes, :4]
    assert close(fc, f2) and not np.allclose(fc, fc0)


class _FarCoupling:
    """An extra term tying the top node's axial DOF to the bit's: outside the node blocks."""

    def __init__(self, n_nodes, k=3e6):
        self.nf, self.i, self.j, self.k = 6 * n_nodes, 6, 6 * (n_nodes - 1), k

    def evaluate(self, t, q_full, v_full):
        import scipy.sparse as sp
        f = np.zeros(self.nf)
        f[self.i] = -self.k * q_full[self.j]
        K = sp.csr_matrix(([-self.k], ([self.i], [self.j])), shape=(self.nf, self.nf))
        return f, K, None


def test_iteration_matrix_falls_back_to_sparse_for_far_couplings():
    m = build(extra=[_FarCoupling(13)])
    q, v = state(m, 11)
    cM, cC, cK = 1.7e6, 1.1e3, 0.55
    S = m.iteration_matrix(0.3, q, v, cM, cC, cK)
    K, C = m.tangent(0.3, q, v)
    ref = (cM * m.mass() + cC * C + cK * K).toarray()
    assert not isinstance(S, BlockTridiagonal)
    assert np.abs(S.toarray() - ref).max() < 1e-12 * _scale(ref)


def test_extrapolated_predictor_same_solution_fewer_iterations():
    from drillstring.errors import CaseError
    from drillstring.integrators import GeneralizedAlpha, NewtonOptions
    from drillstring.transient.problem import FEProblem
    with pytest.raises(CaseError, match="predictor"):
        GeneralizedAlpha.chung_hulbert(0.8, predictor="quadratic")
    m = build(bends=False)
    prob = FEProblem(m)
    newton = NewtonOptions(rtol_q=1e-10, atol_q=1e-12, rtol_r=1e-8, atol_r=1e-6)
    out = {}
    for pred in ("constant", "extrapolated"):
        solver = GeneralizedAlpha.chung_hulbert(0.8, newton=newton, predictor=pred)
        s = solver.init(prob, 0.0, np.zeros(m.n), np.zeros(m.n))
        n_it = 0
        for _ in range(60):
            s, st = solver.step(prob, s, 2e-3)
            n_it += st.n_iter
        out[pred] = (s.q, n_it)
    (q0, n0), (q1, n1) = out["constant"], out["extrapolated"]
    assert n1 <= n0
    assert np.abs(q1 - q0).max() < 1e-6 * np.abs(q0).max()


@pytest.mark.parametrize("lumped", [False, True])
@pytest.mark.parametrize("geometric", ["state", "fixed", "none"])
def test_lane_element_pass_matches_the_pattern_pass(lumped, geometric):
    """The dynamic element pass over lanes (fem._lanes, from the compact data) gives the
    sparse-pattern kernel's forces (same matrices, other summation order: round-off only), with
    and without inertia, for an element count that leaves the last chunk of lanes partial."""
    from drillstring.fem import kernels as K
    m = build(bends=False, lumped=lumped, geometric=geometric)
    assert m.n_elements % K.LANES != 0                    # a partial last chunk is exercised
    md = m.kernel_args
    assert md.lanes.size == -(-m.n_elements // K.LANES) * K.NROW * K.LANES
    q, v = state(m, 11)
    a = np.random.default_rng(12).normal(size=m.n)
    qf, vf, af = m.expand(q, 0.3, v, a)
    for acc in (af, np.zeros(0)):
        out = []
        for lanes in (True, False):
            f, fm, P = np.zeros(qf.size), np.zeros(qf.size), np.empty(m.n_elements)
            if lanes:
                K.element_pass_lanes(qf, vf, acc, m._geo, md.lanes, 0.3, 2e-4, f, fm, P)
            else:
                K.element_pass(qf, vf, acc, True, 1.0, m._geo, m._Pfix, m._Tb, m._dmis, m._EAL, m._rp, m._col,
                               m._ev, m._grp, m._gcol, m._gv, 0.3, 2e-4, f, fm, P)
            out.append((f, fm if acc.size else np.zeros(0), P))
        for x, y in zip(*out):
            assert x.size == 0 or np.abs(x - y).max() <= 1e-13 * _scale(x)


def test_lane_kernel_is_the_generators_output():
    """fem/_lanes.py is generated (python -m drillstring.fem.lanes_gen): the committed file is the
    generator's output, and the generator's copy of the compact layout is the kernels' one."""
    from pathlib import Path
    from drillstring.fem import kernels as K
    from drillstring.fem import lanes_gen as G
    assert Path(G.TARGET).read_text(encoding="utf-8") == G.source()
    assert (G.PLANE_Y, G.PLANE_Z, G.SIGN_Z, G.UPPER, G.BARS) == (K.PLANE_Y, K.PLANE_Z, K._SIGN_Z, K._UPPER, K._BARS)
    rows = sorted(G.ROWS.values())
    assert rows[0][0] == 0 and all(a + n == b for (a, n), (b, _) in zip(rows, rows[1:]))
    assert sum(n for _, n in rows) == G.NROW


def test_compact_element_data_only_for_its_structure():
    from drillstring.fem.kernels import compact_element_data
    L = np.full(3, 2.0)
    phi = el.shear_parameter(L, 2.1e11, 8e10, 3e-3, 5e-6, 0.5)
    K0 = el.stiffness(L, 2.1e11, 8e10, 3e-3, 5e-6, 1e-5, 0.5)
    KG = el.geometric_stiffness(L)
    M = el.mass(L, 24.0, 30.0, 0.04, 0.08, phi)
    G = el.gyroscopic(L, 0.08, phi)
    assert compact_element_data(K0, KG, M, G) is not None
    K0c = K0.copy()
    K0c[:, 0, 1] = K0c[:, 1, 0] = 1e3        # an axial–lateral coupling: not a plane or a bar
    assert compact_element_data(K0c, KG, M, G) is None
    Mz = M.copy()
    Mz[:, 2, 2] *= 1.01                      # unequal bending planes
    assert compact_element_data(K0, KG, Mz, G) is None


def test_fused_newton_evaluation_matches_the_general_path():
    """The one-call Newton iterate (transient.fused) against kinematics + force_inertia + balance,
    with a rate-independent bit and a PI top drive on a free top spin."""
    from drillstring.integrators.generalized_alpha import balance, kinematics
    from drillstring.transient.bitrock import RateIndependentBit
    from drillstring.transient.build import TopBottom, supports_of
    from drillstring.transient.problem import FEProblem
    from drillstring.transient.topdrive import PITopDrive
    md, xyz, F, sec, con = bent_test_string()
    nn = md.size
    bit = RateIndependentBit(nn, 1e8, 1e4, 0.005, -1e-4, 0.8, 0.08, 0.5, 2.0, 0.1, 1e-4)
    td = PITopDrive(nn, 0.0, 6.0, 1.0, 2e3, 5e3, 8e3, tau0=500.0)
    m = FEModel(xyz, F, sec, supports_of(nn, TopBottom("load", "free", hook_load=2e4)), contact=con,
                point_masses=[PointMass(0, 0.0, 0.0, 50.0)], rayleigh=RAYLEIGH, node_md=md, extra_terms=[bit, td])
    fused, general = FEProblem(m), FEProblem(m, fused=False)
    assert fused.balance is not None and general.balance is None
    rng = np.random.default_rng(5)
    q, v = state(m, 6)
    x, c0, vt = rng.normal(scale=1e-4, size=(3, m.n))
    Ma_n, f_n = rng.normal(scale=10.0, size=(2, m.n))
    t, bh2, gh, cm, cf = 0.4, 3e-7, 8e-4, 0.6, 0.55
    a, vv, qq = kinematics(x, c0, q, vt, bh2, gh)
    bit.x_r0 = m.expand(qq, t, vv)[0][bit.iu] - bit.rop * (t - bit.t0) - 2e-3   # the bit 2 mm into the rock
    got = fused.balance(t, x, c0, q, vt, bh2, gh, Ma_n, f_n, cm, cf)
    g, Ma = general.force_inertia(t, qq, vv, a)
    R, nR, ref = balance(Ma, Ma_n, g, f_n, cm, cf)
    want = (R, nR, ref, g, a, vv, qq, Ma)
    for x1, x2 in zip(got, want):
        assert np.all(np.abs(np.asarray(x1) - x2) <= 1e-12 * max(_scale(np.atleast_1d(x2)), 1e-300))
    assert bit.last[0] > 1e5 and abs(bit.last[1]) > 0 and abs(td.last) > 0    # both laws act
    # a bent housing is outside the fused kernel: the general path is taken
    assert FEProblem(build(bends=True)).balance is None


def test_fused_full_state_is_the_expanded_state():
    """The full q, v, a the run's observer takes from the fused evaluation equal model.expand's."""
    from drillstring.integrators import GeneralizedAlpha
    from drillstring.transient.problem import FEProblem
    m = build(bends=False)
    prob = FEProblem(m)
    solver = GeneralizedAlpha.chung_hulbert(0.8)
    s = solver.init(prob, 0.0, np.zeros(m.n), np.zeros(m.n))
    for _ in range(3):
        s, _ = solver.step(prob, s, 2e-3)
    got = prob.full_state(s.t, s.q, s.v, s.a)
    assert got[0] is prob._balance.last[2]            # taken, not recomputed
    for x, y in zip(got, m.expand(s.q, s.t, s.v, s.a)):
        assert np.abs(x - y).max() <= 1e-14 * max(np.abs(y).max(), 1.0)


def test_contact_pass_is_the_contact_law():
    """The branch-free residual sweep (fem.contact.contact_pass) against the per-node law with
    Jacobians (contact_kernel): off the wall, in the smoothing zone, beyond it, pulling away (F_n < 0
    → 0), with and without friction."""
    from drillstring.fem.contact import contact_kernel, contact_pass
    rng = np.random.default_rng(21)
    n = 400
    c = np.full(n, 0.02)
    rho = c + rng.choice([-1e-3, 2e-4, 5e-4, 3e-3], n) * rng.uniform(0.2, 1.0, n)
    ang = rng.uniform(-np.pi, np.pi, n)
    x = np.zeros((n, 4))
    x[:, 1], x[:, 2] = rho * np.cos(ang), rho * np.sin(ang)
    xd = rng.normal(scale=[0.2, 0.5, 0.5, 6.0], size=(n, 4))
    mu = np.where(np.arange(n) % 3 == 0, 0.0, 0.35)
    par = (c, np.full(n, 0.06), np.full(n, 1e7), np.full(n, 2e4), mu, np.full(n, 0.01), np.full(n, 1e-3),
           np.where(np.arange(n) % 2 == 0, 1.3, 1.0) * mu, np.full(n, 0.2))     # Stribeck on half of them
    f_ref, _, _, Fn_ref = contact_kernel(x, xd, *par)
    qf, vf = np.zeros(6 * n), np.zeros(6 * n)
    qf.reshape(-1, 6)[:, :4], vf.reshape(-1, 6)[:, :4] = x, xd
    fc, Fn, f = np.zeros((n, 4)), np.zeros(n), np.zeros(6 * n)
    contact_pass(qf, vf, np.arange(n), np.ascontiguousarray(np.stack(par, axis=1)), fc, Fn, f)
    assert 50 < np.count_nonzero(Fn_ref) < n - 50 and np.any((rho > c) & (Fn_ref == 0))   # every regime met
    assert np.abs(Fn - Fn_ref).max() <= 1e-12 * Fn_ref.max()
    assert np.abs(fc - f_ref).max() <= 1e-12 * np.abs(f_ref).max()
    assert np.array_equal(f.reshape(-1, 6)[:, :4], -fc) and not f.reshape(-1, 6)[:, 4:].any()


def test_contact_pass_skips_only_nodes_off_the_wall():
    """contact_pass leaves out of its sweeps the nodes with max(v² + w², 1e-300) ≤ c² (exactly zero
    force there); at and next to the wall (ρ² = c² exactly, one ulp beyond, ρ = c in floating point
    with ρ² just above c²) and for a tiny clearance it gives the per-node law's result, pressing
    or pulling away, with friction."""
    from drillstring.fem.contact import contact_kernel, contact_pass
    c0 = 0.02
    pts = [(c0, 0.0), (np.nextafter(c0, 1.0), 0.0), (0.0, -c0), (c0 * np.cos(0.7), c0 * np.sin(0.7)),
           (np.nextafter(c0 * np.cos(0.7), 1.0), c0 * np.sin(0.7)), (0.6 * c0, 0.8 * c0), (0.0, 0.0),
           (1e-9, 0.0), (c0 + 1e-6, 0.0), (0.0, c0 + 3e-3)]
    n = 2 * len(pts)
    x = np.zeros((n, 4))
    x[:, 1:3] = pts + pts
    c = np.r_[np.full(len(pts), c0), np.full(len(pts), 1e-160)]        # second half: a tiny clearance
    xd = np.random.default_rng(4).normal(scale=[0.2, 5.0, 5.0, 6.0], size=(n, 4))
    par = (c, np.full(n, 0.06), np.full(n, 1e7), np.full(n, 2e4), np.full(n, 0.35), np.full(n, 0.01),
           np.full(n, 1e-3), np.full(n, 0.45), np.full(n, 0.2), np.zeros(n))
    f_ref, _, _, Fn_ref = contact_kernel(x, xd, *par)
    qf, vf = np.zeros(6 * n), np.zeros(6 * n)
    qf.reshape(-1, 6)[:, :4], vf.reshape(-1, 6)[:, :4] = x, xd
    fc, Fn, f = np.full((n, 4), 7.0), np.full(n, 7.0), np.zeros(6 * n)   # stale values must be overwritten
    contact_pass(qf, vf, np.arange(n), np.ascontiguousarray(np.stack(par, axis=1)), fc, Fn, f)
    off = np.maximum((x[:, 1:3] ** 2).sum(axis=1), 1e-300) <= c * c
    assert off.sum() >= 6 and (~off).sum() >= 6
    assert np.all(Fn[off] == 0) and np.all(fc[off] == 0) and np.all(Fn_ref[off] == 0)
    on = ~off & (c > 1e-100)            # the tiny clearance: the sweep's ρ floor gives it a 1e-150 m gap
    assert np.any(Fn_ref[on] > 0)
    assert np.abs(Fn - Fn_ref)[on].max() <= 1e-12 * Fn_ref.max()     # round-off: the same arithmetic
    assert np.abs(fc - f_ref)[on].max() <= 1e-12 * np.abs(f_ref).max()
    assert np.array_equal(f.reshape(-1, 6)[:, :4], -fc)


def test_fused_and_general_paths_take_the_same_steps():
    """30 steps of generalized-α through the one-call iterate and through the general path
    (kinematics + force_inertia + balance), with the top spin prescribed on a ramp (M_fp a_p
    acts) and a rate-independent bit: the same Newton iterations, the same states up to
    round-off."""
    from drillstring.integrators import GeneralizedAlpha, NewtonOptions
    from drillstring.transient.bitrock import RateIndependentBit
    from drillstring.transient.problem import FEProblem
    bit = RateIndependentBit(13, 1e8, 1e4, 0.005, -1e-4, 0.8, 0.08, 0.5, 2.0, 0.1, 1e-4)
    m = build(bends=False, extra=[bit])
    solver = GeneralizedAlpha.chung_hulbert(0.8, newton=NewtonOptions(rtol_r=1e-6, atol_r=1e-6),
                                            predictor="extrapolated")
    runs = {}
    for fused in (True, False):
        prob = FEProblem(m, fused=fused)
        assert (prob.balance is not None) == fused
        s = solver.init(prob, 0.0, np.zeros(m.n), np.zeros(m.n))
        its = []
        for _ in range(30):
            s, st = solver.step(prob, s, 2e-3)
            its.append(st.n_iter)
        runs[fused] = (s, its)
    (s1, it1), (s0, it0) = runs[True], runs[False]
    assert it1 == it0 and sum(it1) > 30
    assert np.abs(s1.v[m.asm.reduced_index[3::6][1:]]).max() > 0.1       # the string spins up
    for x1, x0 in ((s1.q, s0.q), (s1.v, s0.v), (s1.a, s0.a)):
        assert np.abs(x1 - x0).max() <= 1e-10 * np.abs(x0).max()


def test_loads_changed_after_construction_reach_the_compiled_residual():
    m = build(bends=False)
    q, v = state(m, 2)
    r0 = m.residual(0.3, q, v)
    bit_u = 6 * (m.n_nodes - 1)
    m.set_loads({bit_u: -5e4})
    r1 = m.residual(0.3, q, v)
    assert (r0 - r1)[m.asm.reduced_index[bit_u]] == pytest.approx(-5e4, rel=1e-12)


def test_friction_regularization_must_be_positive():
    from drillstring.errors import CaseError
    from drillstring.fem.model import WallContact
    with pytest.raises(CaseError, match="v_reg"):
        WallContact(np.full(3, 0.02), np.full(3, 0.06), np.full(3, 1e6), np.full(3, 0.5), np.full(3, 0.3), v_reg=0.0)


def test_compiled_end_forces_of_the_sampler_match_the_model():
    """The run's per-step sampler (transient.run._end_forces on FEModel.end_force_operator) gives
    element_end_forces' tension, torque and bending moment; a bent element gets no operator."""
    from drillstring.transient.run import _end_forces
    m = build(bends=False)
    q, v = state(m, 13)
    qf, _, _ = m.expand(q, 0.3, v)
    elems = np.array([0, 4, 9, 11])
    s = m.element_end_forces(qf, elements=elems)
    P, T, Mb = (np.empty(elems.size) for _ in range(3))
    _end_forces(qf, *m.end_force_operator(elems), P, T, Mb)
    scale = np.abs(s).max()
    assert np.abs(P - s[:, 6]).max() <= 1e-12 * scale
    assert np.abs(T + s[:, 9]).max() <= 1e-12 * scale
    assert np.abs(Mb - np.hypot(s[:, 10], s[:, 11])).max() <= 1e-12 * scale
    assert build(bends=True).end_force_operator(np.array([8, 9])) is None


@pytest.mark.parametrize("pull", [True, False])     # a 10-column cpar (pull flags) / 9 columns
def test_contact_pass_on_shuffled_gapped_nodes(pull):
    """contact_pass on contact nodes in no order and with gaps (its compaction and the vector
    sweep of the normals keep each node's own values): the per-node law's forces at those nodes,
    −force added to f there and nothing elsewhere."""
    from drillstring.fem.contact import contact_kernel, contact_pass
    rng = np.random.default_rng(8)
    nn, n = 60, 25
    cidx = rng.permutation(nn)[:n].astype(np.int64)
    c = rng.uniform(0.01, 0.03, n)
    rho = c * rng.choice([0.5, 1.0 + 1e-7, 1.01, 1.2], n)
    ang = rng.uniform(-np.pi, np.pi, n)
    qf, vf = rng.normal(scale=1e-3, size=6 * nn), rng.normal(scale=0.3, size=6 * nn)
    qf[6 * cidx + 1], qf[6 * cidx + 2] = rho * np.cos(ang), rho * np.sin(ang)
    x, xd = qf.reshape(-1, 6)[cidx, :4].copy(), vf.reshape(-1, 6)[cidx, :4].copy()
    mu = np.where(np.arange(n) % 4 == 0, 0.0, 0.3)
    par = [c, np.full(n, 0.06), np.full(n, 1e7), np.full(n, 2e4), mu, np.full(n, 0.01), np.full(n, 1e-3),
           np.where(np.arange(n) % 2 == 0, 1.4, 1.0) * mu, np.full(n, 0.2)]
    if pull:
        par.append((np.arange(n) % 3 == 0).astype(float))
    f_ref, _, _, Fn_ref = contact_kernel(x, xd, *par)
    assert 5 < np.count_nonzero(Fn_ref) < n - 5 and (not pull or np.any(Fn_ref < 0))   # on and off the wall
    f0 = rng.normal(size=6 * nn)
    fc, Fn, f = np.full((n, 4), 7.0), np.full(n, 7.0), f0.copy()
    contact_pass(qf, vf, cidx, np.ascontiguousarray(np.stack(par, axis=1)), fc, Fn, f)
    # round-off only: the sweep and the per-node law do the same arithmetic in other code
    assert np.abs(Fn - Fn_ref).max() <= 1e-12 * np.abs(Fn_ref).max()
    assert np.abs(fc - f_ref).max() <= 1e-12 * np.abs(f_ref).max()
    df = (f - f0).reshape(-1, 6)
    assert np.array_equal(f.reshape(-1, 6)[cidx, :4], f0.reshape(-1, 6)[cidx, :4] - fc)
    rest = np.ones(nn, bool)
    rest[cidx] = False
    assert not df[rest].any() and not df[:, 4:].any()

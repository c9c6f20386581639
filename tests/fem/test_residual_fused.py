"""The residual's one-pass node assembly (kernels.reduced_forces_into) against the passes it
replaces (dynamic_forces_into, then reduce_forces): the same bits in every entry."""
import numpy as np
import pytest

from drillstring.fem import kernels as K
from drillstring.fem.model import FEModel, PointMass
from drillstring.transient.build import TopBottom, supports_of

from fem_helpers import bent_test_string
from test_fast_kernels import RAYLEIGH, state


def _model(drag=False, mass=False):
    md, xyz, F, sec, con = bent_test_string()
    nn = md.size
    return FEModel(xyz, F, sec, supports_of(nn, TopBottom("load", "free", hook_load=2e4)), contact=con,
                   fluid_density=1200.0, drag_coefficient=1.0 if drag else 0.0, rayleigh=RAYLEIGH, node_md=md,
                   point_masses=[PointMass(5, 40.0, Id=2.0, Ip=3.0)] if mass else ())


def _bits(x):
    return np.ascontiguousarray(x).view(np.int64)


def _both(m, qf, vf, af, pa):
    md = m.kernel_args
    n, nf, nc = m.n, qf.size, md.cidx.size
    Mfp = md.Mfp if pa.size else np.zeros((0, n))
    md = md._replace(Mfp=Mfp)
    ws = K.forces_workspace(md, nf, True)
    ws[1][:] = np.nan                          # fm: left alone by the one-pass assembly
    got = [np.full(n, np.nan), np.full(n, np.nan), np.full((nc, 4), np.nan), np.full(nc, np.nan)]
    K.reduced_forces_into(qf, vf, af, md, pa, got[0], got[1], got[2], got[3], ws)
    f, fm, P, out, act, xn, _, _, _ = K.forces_workspace(md, nf, True)
    fc, Fn = np.empty((nc, 4)), np.empty(nc)
    K.dynamic_forces_into(qf, vf, af, md, f, fm, P, fc, Fn, out, act, xn)
    g, Ma = np.empty(n), np.empty(n)
    K.reduce_forces(f, fm, md.grav, md.loads, md.Mfp, pa, md.runs, g, Ma)
    return got, [g, Ma, fc, Fn], ws[1]


@pytest.mark.parametrize("seed", range(6))
def test_one_pass_assembly_is_the_passes_bit_for_bit(seed):
    """Nodes off the wall, in the smoothing zone and pressed (some with F_n ≤ 0), unbalance at
    every node, spun well past small angles; entries of exactly ±0 in the lane kernel's output
    come from a state at rest. Compared as bits (−0.0 ≠ +0.0)."""
    m = _model()
    md = m.kernel_args
    assert md.lanes.size and not md.sdof.size and not md.dcoef.size and not md.bnode.size   # the one-pass path
    assert np.array_equal(np.asarray(m.asm.reduced_index)[m._free_idx], np.arange(m.n))
    rng = np.random.default_rng(seed)
    q, v = state(m, seed)
    if seed == 0:
        q[:], v[:] = 0.0, 0.0                  # at rest: element forces ±0, contact off
    a = rng.normal(size=m.n)
    lat = rng.uniform(0.0, 0.03, m.n_nodes)    # clearance 0.02: off, smoothing zone (δ_s 1 mm), pressed
    ang = rng.uniform(0, 2 * np.pi, m.n_nodes)
    qf, vf, af = m.expand(q, 0.3, v, a)
    qf[1::6], qf[2::6] = lat * np.cos(ang), lat * np.sin(ang)
    for pa in (np.zeros(0), np.array([0.0]), np.array([3.5])):
        got, want, f_ws = _both(m, qf, vf, af, pa)
        for x, y in zip(got, want):
            assert np.array_equal(_bits(x), _bits(y))
        assert np.isnan(f_ws).all()            # the one-pass path was taken
    assert (want[3] > 0).any() and (want[3] == 0).any()
    nodek = K.forces_workspace(md, qf.size, True)[8]
    assert (nodek >= 0).any() and (nodek < 0).any()    # nodes with fixed DOFs take the indexed stores


def test_run_index_is_the_runs():
    free = np.array([0, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 19, 20, 21, 22, 23, 24])
    ridx, nodek = K.run_index(K.free_runs(free), 30)
    want = -np.ones(30, np.int64)
    want[free] = np.arange(free.size)
    assert ridx.tolist() == want.tolist()
    assert nodek.tolist() == [-1, 1, 7, -1, -1]


@pytest.mark.parametrize("drag,mass", [(True, False), (False, True)])
def test_models_outside_the_one_pass_path_take_the_passes(drag, mass):
    m = _model(drag=drag, mass=mass)
    q, v = state(m, 4)
    qf, vf, af = m.expand(q, 0.3, v, np.random.default_rng(4).normal(size=m.n))
    got, want, f_ws = _both(m, qf, vf, af, np.zeros(0))
    for x, y in zip(got, want):
        assert np.array_equal(_bits(x), _bits(y))
    assert not np.isnan(f_ws).any()


def test_contact_slots_only_for_increasing_nodes():
    assert K.contact_slots(np.array([1, 3, 4]), 6).tolist() == [-1, 0, -1, 1, 2, -1]
    assert K.contact_slots(np.array([3, 1]), 6).size == 0
    assert K.contact_slots(np.array([1, 1]), 6).size == 0
    assert K.contact_slots(np.array([6]), 6).size == 0


def test_refactorizations_finite_check_is_isfinite_all():
    """transient.fused._all_finite (an integer max over the bits) against np.isfinite(...).all():
    inf, −inf, NaN of either sign, the largest and smallest doubles, ±0 at random places."""
    from drillstring.transient.fused import _all_finite
    rng = np.random.default_rng(0)
    for shape in [(5, 6, 6), (0, 6, 6), (1, 6, 6), (37, 6, 6)]:
        X = rng.standard_normal(shape) * 10.0 ** rng.integers(-300, 300, shape)
        assert _all_finite(X) == np.isfinite(X).all()
        for bad in (np.inf, -np.inf, np.nan, -np.nan, 1.7976931348623157e308, 5e-324, -0.0, 0.0):
            if X.size:
                Y = X.copy()
                Y.flat[rng.integers(X.size)] = bad
                assert _all_finite(Y) == np.isfinite(Y).all()

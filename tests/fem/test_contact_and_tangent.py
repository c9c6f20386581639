"""Contact kernel and model tangents against finite differences; contact law on its own."""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.errors import CaseError
from drillstring.fem.boundary import EndConditions, drilling_supports
from drillstring.fem.contact import contact_kernel, damping_ratio
from drillstring.fem.model import Bend, FEModel, WallContact

from fem_helpers import bent_test_string


def kernel_args(n, mu=0.3, cd=50.0, static_ratio=1.0, v_s=0.1):
    return (np.full(n, 0.02), np.full(n, 0.06), np.full(n, 1e6), np.full(n, cd), np.full(n, mu),
            np.full(n, 0.05), np.full(n, 1e-3), np.full(n, static_ratio * mu), np.full(n, v_s))


def test_contact_law_values():
    # a node 1 mm into the wall, at rest: F_n = k(δ − δs/2) along −n, friction absent (no sliding)
    x = np.array([[0.0, 0.021 * 0.6, 0.021 * 0.8, 0.0]])
    f, _, _, Fn = contact_kernel(x, np.zeros((1, 4)), *kernel_args(1))
    assert Fn[0] == pytest.approx(1e6 * (0.001 - 0.0005), rel=1e-12)
    assert f[0, 1:3] == pytest.approx(-Fn[0] * np.array([0.6, 0.8]), rel=1e-12)
    assert f[0, 0] == 0.0 and abs(f[0, 3]) < 1e-12
    # inside the clearance: nothing
    f, *_ = contact_kernel(np.array([[0.0, 0.019, 0.0, 0.0]]), np.ones((1, 4)), *kernel_args(1))
    assert not np.any(f)
    # pure spin far above v_reg: friction force μF_n against the surface motion, torque −μF_n R
    xd = np.array([[0.0, 0.0, 0.0, 100.0]])
    f, _, _, Fn = contact_kernel(x, xd, *kernel_args(1))
    e = np.array([-0.8, 0.6])           # t × n
    ft = f[0, 1:3] + Fn[0] * np.array([0.6, 0.8])
    reg = 6.0 / np.sqrt(6.0**2 + 0.05**2)   # surface speed Rθ̇ = 6 m/s, v_reg = 0.05 m/s
    assert ft @ e == pytest.approx(-0.3 * Fn[0] * reg, rel=1e-12)
    assert f[0, 3] == pytest.approx(-0.3 * Fn[0] * reg * 0.06, rel=1e-12)
    # pure axial sliding: axial drag μF_n
    f, _, _, Fn = contact_kernel(x, np.array([[-2.0, 0, 0, 0]]), *kernel_args(1))
    assert f[0, 0] == pytest.approx(0.3 * Fn[0] * 2.0 / np.sqrt(4.0 + 0.05**2), rel=1e-12)


def test_restitution_damping_ratio():
    # a linear spring–dashpot impact with ζ rebounds with e = exp(−πζ/√(1−ζ²))
    for e in (0.2, 0.5, 0.9):
        z = damping_ratio(e)
        assert np.exp(-np.pi * z / np.sqrt(1 - z**2)) == pytest.approx(e, rel=1e-12)
    # seed 002 eq. 3 (c_f = −ln e/π) is its small-damping limit
    assert damping_ratio(0.99) == pytest.approx(-np.log(0.99) / np.pi, rel=1e-4)


@pytest.mark.parametrize("static_ratio", [1.0, 1.3])    # Coulomb; seed 001's μ_s/μ with the Stribeck fall
def test_contact_jacobians_match_finite_differences(static_ratio):
    rng = np.random.default_rng(1)
    n = 40
    ang = rng.uniform(0, 2 * np.pi, n)
    rad = rng.uniform(0.0195, 0.0215, n)     # around the smoothing zone and beyond
    x = np.stack([rng.normal(size=n), rad * np.cos(ang), rad * np.sin(ang), rng.normal(size=n)], 1)
    xd = rng.normal(scale=0.2, size=(n, 4))   # sliding speeds around v_s = 0.1 m/s: the Stribeck slope acts
    args = kernel_args(n, static_ratio=static_ratio)
    f, Jq, Jv, _ = contact_kernel(x, xd, *args)
    h = 1e-8
    for j in range(4):
        dx = np.zeros_like(x); dx[:, j] = h
        fq = (contact_kernel(x + dx, xd, *args)[0] - contact_kernel(x - dx, xd, *args)[0]) / (2 * h)
        fv = (contact_kernel(x, xd + dx, *args)[0] - contact_kernel(x, xd - dx, *args)[0]) / (2 * h)
        # central differences: truncation ~h²·f''' and round-off ~1e-16·|f|/h ≈ 1e-5 of the scale
        scale = np.abs(Jq).max() + np.abs(Jv).max()
        assert np.abs(fq - Jq[:, :, j]).max() < 1e-5 * scale
        assert np.abs(fv - Jv[:, :, j]).max() < 1e-5 * scale


def small_model(**kw):
    md, xyz, F, sec, con = bent_test_string()
    nn = md.size
    sup = drilling_supports(nn, EndConditions(bit_axial="force", wob=20e3))
    return FEModel(xyz, F, sec, sup, contact=con, fluid_density=1200.0, drag_coefficient=1.0,
                   rayleigh=(0.1, 1e-4), node_md=md, bends=[Bend(9, np.radians(1.5), 0.3)], **kw)


@pytest.mark.parametrize("geometric", ["state", "none"])
def test_model_tangent_matches_finite_differences(geometric):
    m = small_model(geometric=geometric)
    rng = np.random.default_rng(3)
    q = rng.normal(scale=0.01, size=m.n)
    q[m.asm.reduced_index[np.arange(m.n_nodes) * 6 + 3][1:]] += 7.0   # spun well past small angles
    v = rng.normal(scale=0.5, size=m.n)
    K, C = m.tangent(0.3, q, v)
    K, C = K.toarray(), C.toarray()
    h = 1e-7
    Kfd = np.zeros_like(K)
    Cfd = np.zeros_like(C)
    for j in range(m.n):
        e = np.zeros(m.n); e[j] = h
        Kfd[:, j] = (m.residual(0.3, q + e, v) - m.residual(0.3, q - e, v)) / (2 * h)
        Cfd[:, j] = (m.residual(0.3, q, v + e) - m.residual(0.3, q, v - e)) / (2 * h)
    # the stiffness spans EA/L ~ 1e9: compare to that scale (round-off ~1e-16·|r|/h)
    assert np.abs(K - Kfd).max() < 1e-6 * np.abs(K).max()
    assert np.abs(C - Cfd).max() < 1e-6 * np.abs(C).max()
    # the static tangent too (friction direction from a kinematic velocity, load factor 0.7)
    vk = np.zeros(m.n_nodes * 6); vk[0::6] = -0.4; vk[3::6] = 3.0
    Ks = m.static_tangent(q, vk, 0.7).toarray()
    Ksfd = np.zeros_like(Ks)
    for j in range(m.n):
        e = np.zeros(m.n); e[j] = h
        Ksfd[:, j] = (m.static_residual(q + e, vk, 0.7) - m.static_residual(q - e, vk, 0.7)) / (2 * h)
    assert np.abs(Ks - Ksfd).max() < 1e-6 * np.abs(Ks).max()


def test_bad_contact_input_raises():
    with pytest.raises(CaseError, match="contact_stiffness"):
        WallContact(np.full(3, 0.02), np.full(3, 0.06), np.array([1e6, 0.0, 1e6]), np.full(3, 0.5), np.full(3, 0.3))
    with pytest.raises(CaseError, match="restitution"):
        WallContact(np.full(3, 0.02), np.full(3, 0.06), np.full(3, 1e6), np.full(3, 1.5), np.full(3, 0.3))
    with pytest.raises(CaseError, match="contact_od"):
        WallContact(np.full(3, -0.01), np.full(3, 0.06), np.full(3, 1e6), np.full(3, 0.5), np.full(3, 0.3))


def test_stribeck_friction_from_static_to_kinetic():
    """μ(S) = μ + (μ_s − μ) exp(−(S/v_s)²) in the regularized sliding speed S = √(V² + v_reg²):
    seed 001's μ_s = 0.45 at break-away, μ = 0.35 once sliding well above v_s."""
    x = np.array([[0.0, 0.021 * 0.6, 0.021 * 0.8, 0.0]])          # 1 mm into the wall
    args = kernel_args(1, mu=0.35, static_ratio=0.45 / 0.35, v_s=0.1)
    coef = {}
    for V in (1e-3, 0.05, 0.1, 0.3, 5.0):                           # axial sliding speeds (m/s)
        f, _, _, Fn = contact_kernel(x, np.array([[-V, 0, 0, 0]]), *args)
        S = np.hypot(V, 0.05)                                       # v_reg = 0.05 m/s
        coef[V] = f[0, 0] / (Fn[0] * V / S)                         # the coefficient the law used
        assert coef[V] == pytest.approx(0.35 + 0.10 * np.exp(-(S / 0.1) ** 2), rel=1e-12)
    assert coef[1e-3] > 0.42 and coef[5.0] == pytest.approx(0.35, abs=1e-12)
    assert all(coef[a] > coef[b] for a, b in ((1e-3, 0.05), (0.05, 0.1), (0.1, 0.3), (0.3, 5.0)))

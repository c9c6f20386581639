"""Static FE equilibrium of a string slid with WOB until its vertical pipe buckles (issue 17).

The well: vertical to 300 m, 8 °/30 m build to 70°, hold to 600 m, 152.4 mm hole, collars,
HWDP and drill pipe, no buoyancy. Sliding at 55 kN the soft string puts the neutral point at
166 m MD: 134 m of vertical drill pipe carry up to 30 kN of compression, five times Lubinski's
vertical buckling load 1.94 (EI w²)^(1/3) ≈ 6 kN, so the straight pipe is a saddle and the
string must go to the wall. Newton with the half-clearance step cap stalled here (and the load
ramp from the soft-string guess with it: "no convergence at load factor 0.066"); the
pseudo-transient continuation of :mod:`drillstring.fem.static` converges.

Stability (:mod:`drillstring.fem.stability`): the measure is the inertia of K_lin(P, contact
springs), which has the negative eigenvalues of the model's own (non-symmetric) tangent; the
symmetric part of that tangent has spurious ones. Wall contact acts at nodes, so a drill-pipe
element longer than √(12 EI/|P|) has no stable state: the test well uses 7.5 m drill-pipe
elements (−P L²/EI ≤ 5.3 at 55 kN, a margin of 2.3 on 12), and the case's first mesh (15 m,
up to 20.5) is kept to check that the solver flags the saddle it can only find there.
"""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.case import case_from_dict
from drillstring.fem.build import bit_loads, fe_model
from drillstring.fem.modal import negative_eigenvalues
from drillstring.fem.stability import linearized_stiffness, overlong_elements, span_load_ratio
from drillstring.fem.static import StaticOptions, _mesh_hint, _norm, kinematic_velocity, solve_static
from drillstring.tnd import evaluate_case

WOB = 55e3


def _well(element_length="7.5 m"):
    return case_from_dict({
        "name": "sliding buckling test well",
        "well": {"plan": {"azimuth": "0 deg", "station_step": "10 m", "td": "600 m",
                          "segment": [{"kind": "vertical", "to_md": "300 m"},
                                      {"kind": "build", "build_rate": "8 deg/30 m", "to_inc": "70 deg"},
                                      {"kind": "hold", "to_md": "600 m"}]}},
        "hole": [{"kind": "open_hole", "md_top": "0 m", "diameter": "152.4 mm", "friction": 0.3}],
        "mud": {"density": "0 kg/m3"},
        "string": {"component": [
            {"kind": "bit", "od": "152.4 mm", "length": "0.3 m"},
            {"kind": "drill_collar", "od": "120 mm", "id": "57.2 mm", "length": "27 m"},
            {"kind": "heavy_weight", "catalogue": "4 in HWDP", "length": "90 m"},
            {"kind": "drill_pipe", "catalogue": "4 in DP 14 ppf", "length": "fill"}]},
        "operation": {"wob": "55 kN", "rpm": "60 rpm", "friction": 0.3},
        "mesh": {"element_length": element_length, "bha_element_length": "3 m"},
    })


@pytest.fixture(scope="module")
def solved():
    case = _well()
    model, _, _ = fe_model(case)
    model.set_loads({})
    ref = solve_static(model, kinematic_velocity(model, 0.0, 2 * np.pi))    # rotating off bottom: no axial friction
    model.set_loads(bit_loads(model, WOB, 0.0))
    v = kinematic_velocity(model, 1.0, 0.0)                                   # slid down-hole
    st = solve_static(model, v)
    return case, model, ref, st, v


def test_sliding_past_buckling_converges(solved):
    case, model, ref, st, v = solved
    scale = _norm(model.gravity_full + model.loads_full) + _norm(model.f0) + 1.0
    assert st.residual_norm <= StaticOptions().tol * scale
    # the compressed vertical pipe has buckled onto the wall: between the neutral point and the
    # kick-off most nodes lie at the clearance (the straight saddle has them on the axis)
    qn = st.q_full.reshape(-1, 6)
    rad = np.hypot(qn[:, 1], qn[:, 2])
    clr = np.full(model.n_nodes, np.nan)
    clr[model.contact_nodes] = model.contact_clearance
    zone = (model.node_md > 200.0) & (model.node_md < 295.0)
    assert np.mean(rad[zone] > 0.9 * clr[zone]) > 0.5
    # and its axial force there is compression beyond Lubinski's load (the buckled state)
    P = model.axial_forces(st.q_full)
    assert P[np.searchsorted(model.node_md, 280.0)] < -15e3


def test_buckled_state_is_stable(solved):
    """The converged buckled string is a minimum, not a saddle: K_lin has no negative eigenvalue
    (counted exactly by Sylvester's law), and no element carries its span's Euler load."""
    case, model, ref, st, v = solved
    assert st.unstable_modes == 0
    assert negative_eigenvalues(linearized_stiffness(model, st.q_full).tocsc()) == 0
    assert np.max(span_load_ratio(model, st.q_full)) < 0.5      # the mesh's margin of 2 (docstring)


def test_too_coarse_mesh_gives_a_flagged_saddle():
    """15 m drill-pipe elements: the compression exceeds 12 EI/L² in the lower vertical pipe and the
    build, no stable state exists on that mesh, and the equilibrium the solver finds is reported as a
    saddle. Its negative eigenvalues are the real negative eigenvalues of the model's own tangent J
    (the linearized dynamics M q̈ + J q = 0 about it diverge), with friction and without; the
    symmetric part ½(J + Jᵀ) has more negative pivots (its lateral Schur complement loses
    ¼ k g gᵀ, see fem.stability), which is why it is not the measure."""
    import scipy.linalg as sla

    model, _, _ = fe_model(_well("15 m"))
    model.set_loads(bit_loads(model, WOB, 0.0))
    v = kinematic_velocity(model, 1.0, 0.0)
    st = solve_static(model, v)
    scale = _norm(model.gravity_full + model.loads_full) + _norm(model.f0) + 1.0
    assert st.residual_norm <= StaticOptions().tol * scale
    assert st.unstable_modes > 0
    top, bottom, length = overlong_elements(model, st.q_full)
    # from the lower vertical drill pipe into the build (measured: 293–573 m MD), where 12 EI/L² < |P|
    assert top < 300.0 < bottom and length < 12.0
    assert "no stable state exists on this mesh" in _mesh_hint(model, st.q)    # what a ConvergenceError adds
    M = model.mass().toarray()
    for vk in (np.zeros_like(v), v):                  # frictionless, and sliding (μ ∂N/∂q in the axial rows)
        J = model.static_tangent(st.q, vk, 1.0).toarray()
        w = sla.eigvals(J, M)
        # real parts below −1e-6 s⁻²: the smallest stable ω² is 0.07 s⁻², the unstable ones −35 … −4 s⁻²
        assert np.sum(w.real < -1e-6) == st.unstable_modes
        assert negative_eigenvalues(0.5 * (J + J.T)) > st.unstable_modes


def test_sliding_drag_is_the_wall_friction(solved):
    """Reading 2 of seed 000's lowering friction, H_ref − H − WOB, equals Σ of the wall friction."""
    case, model, ref, st, v = solved
    fc = model.contact_force(st.q_full, v)[0].reshape(-1, 6)
    friction = float(np.sum(np.abs(fc[:, 0])))                # axial friction on the string, N
    h_ref, h = -ref.reactions[0], -st.reactions[0]
    # 3 %: the bending shear of the buckled pipe and of the collars in the build carries that
    # much of the axial balance (the soft string's identity is exact)
    assert h_ref - h - WOB == pytest.approx(friction, rel=0.03)
    # the soft string lacks the buckled pipe's wall force: the FE slides with more drag, by
    # less than 10 % of the hook load here (3.3 kN of 37.4 kN measured)
    ss = evaluate_case(case)["sliding"].hook_load
    assert h < ss
    assert h == pytest.approx(ss, rel=0.10)


def test_unstable_step_follows_the_most_negative_mode():
    """The saddle of the 15 m mesh is left along the mode of its most negative ω² (of K_lin(P,
    contact springs) against M: the negative ones are as many as K_lin's negative pivots), found
    by shift-invert at σ = 0, with the sign fixed by the node that moves most: it moves by +its
    radial clearance whatever sign the eigensolver returns."""
    import scipy.linalg as sla

    from drillstring.fem.buckling import contact_springs
    from drillstring.fem.static import _lateral_index, _unstable_step

    model, _, _ = fe_model(_well("15 m"))
    model.set_loads(bit_loads(model, WOB, 0.0))
    st = solve_static(model, kinematic_velocity(model, 1.0, 0.0))
    n_neg, step = _unstable_step(model, st.q)
    qf = model.expand(st.q, 0.0)[0]
    K = model.linear_stiffness(model.axial_forces(qf), contact_springs(model, qf)).toarray()
    M = model.mass().toarray()
    w2, phi = sla.eigh(K, M)
    assert n_neg == st.unstable_modes == np.sum(w2 < 0) > 0
    ref = phi[:, 0]
    cos = ref @ M @ step / np.sqrt((ref @ M @ ref) * (step @ M @ step))
    # the dense and the Lanczos eigenvector of a simple eigenvalue agree to ~1e-8 (ARPACK's
    # tolerance is machine precision; the gap to the next ω² is measured in s⁻² here)
    assert abs(abs(cos) - 1.0) < 1e-8
    lat, clr = _lateral_index(model)
    j = int(np.argmax(np.abs(step[lat])))
    assert step[lat][j] == pytest.approx(clr[j], rel=1e-12)     # +clearance: the sign rule

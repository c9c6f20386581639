"""Every bundled example solves statically; FE vs soft string; Jinqian modes; results round-trip."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drillstring.case import load_case
from drillstring.errors import CaseError
from drillstring.fem.analysis import default_load_cases, modal_analysis, static_analysis
from drillstring.fem.build import check_mesh, fe_model
from drillstring.fem.results import ModalResult, StaticResult
from drillstring.tnd import evaluate_case

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
NAMES = ["jinqian_511_7_h1", "pz5_2d", "wellbore_stability_dacite", "deepwater_riser", "bent_motor_well_b"]


def case_of(name):
    return load_case(EXAMPLES / name / "case.toml")


@pytest.fixture(scope="module")
def jinqian():
    case = case_of("jinqian_511_7_h1")
    return case, static_analysis(case)


@pytest.mark.parametrize("name", NAMES[1:])
def test_every_example_solves_statically(name):
    case = case_of(name)
    lcs = [lc for lc in default_load_cases(case) if lc.name in ("pick_up", "rotating_off_bottom", "rotary_drilling")]
    res = static_analysis(case, load_cases=lcs)
    assert np.all(np.isfinite(res.hook_load)) and np.all(res.iterations < 250)
    # pick-up drag pulls harder than rotating off bottom; a WOB takes load off the hook
    i = {n: k for k, n in enumerate(res.load_cases)}
    assert res.hook_load[i["pick_up"]] >= res.hook_load[i["rotating_off_bottom"]] - 1.0
    if case.operation.wob > 0:
        drop = res.hook_load[i["rotating_off_bottom"]] - res.hook_load[i["rotary_drilling"]]
        # axial friction is absent while rotating, so the hook loses (nearly) the whole WOB
        assert drop == pytest.approx(case.operation.wob, rel=0.05)


def test_jinqian_fe_vs_soft_string(jinqian):
    case, res = jinqian
    assert res.attrs["nodes"] > 400          # ≈ 420 nodes: the seed's 6 m / 8.5 m elements
    soft = evaluate_case(case)
    for k, name in enumerate(res.load_cases):
        # a low-dogleg well: stiff and soft string agree within 2 % (issue 4). Measured: +0.4 %
        # pick-up, −0.9 % slack-off, −1.2 % sliding (the pipe's stiffness concentrates the side
        # force where the curvature changes), < 0.3 % while rotating
        assert res.hook_load[k] == pytest.approx(soft[name].hook_load, rel=0.02), name
        if soft[name].surface_torque > 0:
            assert res.surface_torque[k] == pytest.approx(soft[name].surface_torque, rel=0.02), name
    # torque in the string: largest at surface, zero at the bit when there is no TOB
    k = res.load_cases.index("rotating_off_bottom")
    T = res.elem["torque"][k]
    assert T[0] == pytest.approx(res.surface_torque[k], rel=0.01) and abs(T[-1]) < 0.01 * T[0]


def test_static_result_round_trip(jinqian, tmp_path):
    _, res = jinqian
    back = StaticResult.load(res.save(tmp_path / "static.nc"))
    assert back.load_cases == res.load_cases
    assert np.array_equal(back.hook_load, res.hook_load)
    assert np.array_equal(back.node["contact_force"], res.node["contact_force"])
    assert back.attrs["case"] == res.attrs["case"]


def test_jinqian_first_20_modes_and_round_trip(tmp_path):
    case = case_of("jinqian_511_7_h1")
    res = modal_analysis(case, n_modes=20, rpm=[0.0, 60.0, 120.0])
    f = res.frequency
    assert f.shape == (3, 20) and np.all(np.diff(f[0]) >= 0) and f[0, 0] > 0
    # the lowest lateral modes are string modes of the 1400 m vertical section in tension:
    # f ≈ n √(T/m)/(2L) with T ≈ 430–460 kN at the top and ≈ 130 kN at the KOP (from the statics),
    # m ≈ 23 kg/m → 0.03–0.06 Hz
    assert 0.02 < f[0, 0] < 0.07 and res.kind[0, 0] == "lateral"
    assert "torsional" in set(res.kind[0]) or "axial" in set(res.kind[0])
    back = ModalResult.load(res.save(tmp_path / "modal.nc"))
    assert np.array_equal(back.frequency, res.frequency) and back.critical == res.critical


def test_stabilizer_between_nodes_is_rejected():
    case = case_of("jinqian_511_7_h1")
    _, mesh, _ = fe_model(case)
    ds = case.drillstring()
    k = next(i for i, p in enumerate(ds.components) if p.kind == "stabilizer")
    p = ds.components[k]
    keep = ~((mesh.node_md >= p.md_top - 1e-6) & (mesh.node_md <= p.md_bottom + 1e-6))

    class Thin:     # the same mesh without the nodes on the stabilizer
        node_md = mesh.node_md[keep]

    with pytest.raises(CaseError, match="stabilizer"):
        check_mesh(case, Thin)


def test_bent_housing_pushes_the_bit_towards_its_toolface():
    from drillstring.fem.build import FEOptions, bit_loads
    from drillstring.fem.static import kinematic_velocity, solve_static
    case = case_of("bent_motor_well_b")
    side = {}
    for tf in (0.0, np.pi / 2, np.pi):
        m, _, _ = fe_model(case, options=FEOptions(toolface=tf))
        m.set_loads(bit_loads(m, case.operation.wob, 0.0))
        st = solve_static(m, kinematic_velocity(m, 0.0, 0.0))
        b = 6 * (m.n_nodes - 1)
        side[tf] = -st.reactions[b + 1: b + 3]     # force of the bit on the rock, (h, r)
    # bend to the high side (toolface 0) → the bit pushes the rock up (+h): a build-up force;
    # toolface 180° reverses it; the weight adds the same small drop force to both (~1 kN)
    assert side[0.0][0] > 10e3 and side[np.pi][0] < -10e3
    grav = 0.5 * (side[0.0][0] + side[np.pi][0])
    assert abs(grav) < 0.05 * side[0.0][0]
    # toolface 90° (right): the same force turned to +r
    assert side[np.pi / 2][1] == pytest.approx(side[0.0][0] - grav, rel=0.05)

"""One operation vocabulary (issue 17): the soft string, the static FE, the modal set-up and
the transient read a case's operation through ``drillstring.operations``, the same way."""
import numpy as np
import pytest

from drillstring import operations
from drillstring.case import load_case
from drillstring.fem.analysis import default_load_cases, static_analysis
from drillstring.fem.build import FEOptions, fe_model
from drillstring.operations import LoadCase
from drillstring.tnd import evaluate_case
from drillstring.tnd.adapter import case_load_cases as tnd_load_cases
from drillstring.transient.spec import SimulationSpec

CASE = """
name = "operations check"
source = "validation README section 2 (a short J well)"
[well.plan]
azimuth = "30 deg"
station_step = "30 m"
td = "900 m"
[[well.plan.segment]]
kind = "vertical"
to_md = "300 m"
[[well.plan.segment]]
kind = "build"
build_rate = "4 deg/30 m"
to_inc = "40 deg"
[[well.plan.segment]]
kind = "hold"
to_md = "900 m"
[[hole]]
kind = "open_hole"
md_top = "0 m"
diameter = "8.5 in"
friction = 0.25
[mud]
density = "1200 kg/m3"
[string]
[[string.component]]
kind = "bit"
od = "8.5 in"
length = "0.3 m"
[[string.component]]
kind = "drill_collar"
od = "6.5 in"
id = "2.8125 in"
length = "60 m"
[[string.component]]
kind = "drill_pipe"
catalogue = "5 in DP 19.5 ppf"
length = "fill"
[operation]
wob = "40 kN"
rpm = "80 rpm"
hook_speed = "-0.2 m/s"
torque_on_bit = "2 kN*m"
[mesh]
element_length = "10 m"
bha_element_length = "5 m"
"""


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    path = tmp_path_factory.mktemp("ops") / "case.toml"
    path.write_text(CASE)
    return load_case(path)


def test_every_model_builds_the_same_load_cases(case):
    ops = operations.case_load_cases(case)
    assert default_load_cases(case) == ops == tnd_load_cases(case)
    by = {lc.name: lc for lc in ops}
    assert by["rotary_drilling"].wob == pytest.approx(40e3) and by["sliding"].wob == pytest.approx(40e3)
    assert by["rotary_drilling"].tob == pytest.approx(2e3)
    assert by["rotary_drilling"].rpm == pytest.approx(80 * 2 * np.pi / 60)
    # back-reaming pulls out at the case's hook speed magnitude (the case's −0.2 m/s runs in)
    assert by["back_reaming"].hook_speed == pytest.approx(0.2)
    # the FE model's own end conditions carry the same WOB and TOB as the operation's rotating state
    _, _, ec = fe_model(case, options=FEOptions())
    rot = operations.rotating_case(case)
    assert (ec.wob, ec.torque_on_bit, ec.bit_axial) == (rot.wob, rot.tob, "force")


def test_fem_does_not_import_tnd():
    # every import statement of the fem package, at any level (a fresh interpreter would take
    # ~20 s on the shared machine): none names drillstring.tnd
    import ast
    from pathlib import Path
    import drillstring.fem
    bad = []
    for path in Path(drillstring.fem.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                mod = "." * node.level + (node.module or "")
                if mod.startswith("..tnd") or mod.startswith("drillstring.tnd"):
                    bad.append(f"{path.name}: {mod}")
            elif isinstance(node, ast.Import):
                bad += [f"{path.name}: {a.name}" for a in node.names if a.name.startswith("drillstring.tnd")]
    assert bad == []
    assert (Path(drillstring.fem.__file__).parent / "analysis.py").read_text().count("..operations") == 1


def test_hook_speed_sign_is_read_the_same_way(case):
    # + up in the case and in every load case; + down-hole along the FE's axis: the one flip
    assert LoadCase("pick_up", hook_speed=1.0).axial_speed == -1.0
    assert operations.axial_speed(-0.2) == 0.2
    # the transient: tripping out moves the hook up (− down-hole), a drilling hook speed of the
    # case's sign (+ up) is turned by the same function
    assert SimulationSpec(run="tripping_out", axial={"hook_speed": 0.3}).hook_velocity == operations.axial_speed(0.3) < 0
    assert SimulationSpec(run="tripping_in", axial={"hook_speed": 0.3}).hook_velocity == operations.axial_speed(-0.3) > 0
    assert SimulationSpec(run="drilling", axial={"top": "position", "hook_speed": -0.01}).hook_velocity == 0.01
    # the FE and the soft string, given the same load cases, put the drag on the same side
    lcs = [lc for lc in operations.case_load_cases(case) if lc.name in ("pick_up", "slack_off", "rotating_off_bottom",
                                                                       "rotary_drilling")]
    fe = static_analysis(case, load_cases=lcs)
    soft = evaluate_case(case, cases=lcs)
    h = dict(zip(fe.load_cases, fe.hook_load))
    assert h["pick_up"] > h["rotating_off_bottom"] > h["slack_off"]
    for lc in lcs:
        # 2 %: the README's bound for FE against soft string hook loads (stiff collars, 10 m elements)
        assert h[lc.name] == pytest.approx(soft[lc.name].hook_load, rel=0.02), lc.name
    # the WOB enters both as the same bit force: drilling takes it off the rotating hook load
    for drop in (h["rotating_off_bottom"] - h["rotary_drilling"],
                 soft["rotating_off_bottom"].hook_load - soft["rotary_drilling"].hook_load):
        assert drop == pytest.approx(40e3, rel=1e-3)   # rotating: no axial friction, the WOB itself


def test_tnd_result_states_its_vertical_buckling_conditions(case):
    from drillstring.tnd.buckling import VERTICAL_CONDITIONS
    res = evaluate_case(case, cases=[LoadCase("rotating_off_bottom", rpm=1.0)])
    assert res.attrs["vertical_buckling"] == VERTICAL_CONDITIONS
    assert "pinned" in VERTICAL_CONDITIONS and "8.36" in VERTICAL_CONDITIONS


def test_g_from_the_case_in_every_model(case):
    lc = [LoadCase("rotating_off_bottom", rpm=1.0)]
    light = case.replace(g=9.0)
    ratio = 9.0 / operations.G_STANDARD
    # soft string: rotating hook load = buoyed weight × TVD, proportional to g (it ignored case.g)
    assert evaluate_case(light, cases=lc)["rotating_off_bottom"].hook_load == pytest.approx(
        ratio * evaluate_case(case, cases=lc)["rotating_off_bottom"].hook_load, rel=1e-12)
    # FE: every weight from the case's g too
    m1, m0 = fe_model(light)[0], fe_model(case)[0]
    assert np.allclose(m1.sec.weight, ratio * m0.sec.weight, rtol=1e-12)

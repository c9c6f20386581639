"""One operation vocabulary (issue 17): every model reads the case's WOB, rpm and hook-speed sign
through ``drillstring.operations``, so one case means the same load to each of them.

Covered here: the transient (``transient_operation``, what ``transient.run.prepare`` uses), the
steering / build-tendency static model (``bit_load``), the lumped model (``lumped_from_case``)
and the torsional model (``torsion.build.model_from_case``); the soft string, the static FE and the
modal set-up are checked in ``tests/tnd/test_consistency_operations.py``.
"""
from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import drillstring
from drillstring import operations
from drillstring.case import case_from_dict
from drillstring.errors import CaseError
from drillstring.lumped.from_case import lumped_from_case
from drillstring.operations import LoadCase, axial_speed, bit_load, transient_operation
from drillstring.torsion.build import model_from_case
from drillstring.transient.spec import SimulationSpec, simulation_spec

RPM = 2 * np.pi / 60


def _case(operation, simulation=None):
    """A short J well (vertical 150 m, 8 °/30 m build, hold to 420 m) with the given [operation]."""
    d = {
        "name": "operations models",
        "well": {"plan": {"azimuth": "0 deg", "station_step": "10 m", "td": "420 m",
                          "segment": [{"kind": "vertical", "to_md": "150 m"},
                                      {"kind": "build", "build_rate": "8 deg/30 m", "to_inc": "70 deg"},
                                      {"kind": "hold", "to_md": "420 m"}]}},
        "hole": [{"kind": "open_hole", "md_top": "0 m", "diameter": "152.4 mm", "friction": 0.3}],
        "mud": {"density": "0 kg/m3"},
        "string": {"component": [
            {"kind": "bit", "od": "152.4 mm", "length": "0.3 m"},
            {"kind": "drill_collar", "od": "120 mm", "id": "57.2 mm", "length": "27 m"},
            {"kind": "heavy_weight", "catalogue": "4 in HWDP", "length": "90 m"},
            {"kind": "drill_pipe", "catalogue": "4 in DP 14 ppf", "length": "fill"}]},
        "operation": operation,
        "mesh": {"element_length": "10 m", "bha_element_length": "3 m"},
    }
    if simulation is not None:
        d["simulation"] = simulation
    return case_from_dict(d)


OP = {"wob": "40 kN", "rpm": "80 rpm", "hook_speed": "-0.2 m/s", "torque_on_bit": "2 kN*m"}


@pytest.fixture(scope="module")
def case():
    return _case(OP)


def test_every_model_reads_the_same_wob_and_rpm(case):
    wob, rpm, tob = 40e3, 80 * RPM, 2e3
    assert (operations.case_wob(case), operations.case_rpm(case), operations.case_tob(case)) == pytest.approx(
        (wob, rpm, tob), rel=1e-12)
    # the load cases of the soft string / static FE (tests/tnd/test_consistency_operations.py)
    drill = {lc.name: lc for lc in operations.case_load_cases(case)}["rotary_drilling"]
    # the transient (drilling: the case's WOB and rpm, rotating from t = 0)
    tr = transient_operation(case, simulation_spec(case))
    # the steering / build-tendency static model
    st = bit_load(case)
    # the lumped model and the torsional model
    lp = lumped_from_case(case, use_case_string=True)
    tm = model_from_case(case)
    for w in (drill.wob, tr.wob, st.wob, lp.wob):
        assert w == wob
    for r in (drill.rpm, tr.omega, tr.omega0, st.spin, lp.top_drive_speed, tm.top.ramp.target):
        assert r == rpm
    assert st.tob == drill.tob == tob


def test_defaults_without_an_operation():
    bare = _case({"wob": "10 kN"})     # no rpm, torque on bit or hook speed (the lumped model needs a WOB)
    # rotating states (load cases, modal, steering) turn at 60 rpm; the time-domain models stay at rest
    assert operations.rotating_rpm(bare) == bit_load(bare).spin == operations.DEFAULT_RPM
    assert operations.rotating_case(bare).rpm == operations.DEFAULT_RPM
    tr = transient_operation(bare, simulation_spec(bare))
    assert (tr.wob, tr.omega, tr.v_hook, tr.v_hook0) == (10e3, 0.0, 0.0, 0.0)
    assert lumped_from_case(bare, use_case_string=True).top_drive_speed == 0.0 == model_from_case(bare).top.ramp.target
    assert operations.case_tob(_case({})) == operations.case_wob(_case({})) == operations.case_hook_speed(bare) == 0.0
    # the steering model's overrides are checked where they enter
    assert bit_load(bare, wob=20e3, rpm=3.0) == operations.BitLoad(20e3, 0.0, 3.0)
    with pytest.raises(CaseError, match="operation.wob"):
        bit_load(bare, wob=-1.0)
    with pytest.raises(CaseError, match="operation.rpm"):
        bit_load(bare, rpm=0.0)


def test_hook_speed_sign_is_one_convention(case):
    # the case writes + up (−0.2 m/s: running in); every model's axis is + down-hole
    assert operations.case_hook_speed(case) == pytest.approx(-0.2)
    down = axial_speed(operations.case_hook_speed(case))
    assert down == pytest.approx(0.2)
    assert LoadCase("slack_off", hook_speed=-0.2).axial_speed == down
    # the transient's tripping run of the same speed (its table gives the magnitude) moves down-hole at it
    spec = SimulationSpec(run="tripping_in", axial={"hook_speed": 0.2})
    assert transient_operation(case, spec).v_hook == pytest.approx(down)
    assert transient_operation(case, spec).wob == 0.0          # the bit off bottom
    spec = SimulationSpec(run="tripping_out", axial={"hook_speed": 0.2})
    assert transient_operation(case, spec).v_hook == pytest.approx(-down)
    # drilling at a hook position moving at the case's signed hook speed
    spec = SimulationSpec(run="drilling", axial={"top": "position", "hook_speed": -0.2})
    assert transient_operation(case, spec).v_hook == pytest.approx(down)


def test_transient_table_overrides_and_starts(case):
    sim = SimulationSpec(run="drilling", wob=25e3, top_drive={"rpm": 3.0, "start_rotating": False})
    tr = transient_operation(case, sim)
    assert (tr.drilling, tr.wob, tr.omega, tr.omega0, tr.v_hook0) == (True, 25e3, 3.0, 0.0, 0.0)
    # a ramped hook speed starts at rest
    sim = SimulationSpec(run="tripping_in", axial={"hook_speed": 0.3, "speed_ramp_time": 1.0})
    assert (transient_operation(case, sim).v_hook, transient_operation(case, sim).v_hook0) == (0.3, 0.0)
    # no bit law: nothing on the bit
    assert transient_operation(case, SimulationSpec(run="drilling", bit={"law": "none"})).wob == 0.0
    # drilling at a hook load, starting in steady sliding: the string moves down-hole at the ROP
    sim = SimulationSpec(run="drilling", axial={"start_sliding": True}, bit={"rop": 0.01})
    tr = transient_operation(case, sim)
    assert (tr.v_hook, tr.v_hook0, tr.wob) == (0.0, 0.01, 40e3)
    for bad in ({"run": "tripping_in", "axial": {"start_sliding": True}},
                {"run": "drilling", "axial": {"start_sliding": True, "top": "position"}},
                {"run": "drilling", "axial": {"start_sliding": True}, "bit": {"law": "rgd"}}):
        with pytest.raises(CaseError, match="start_sliding"):
            simulation_spec(case.replace(simulation=bad))


def test_models_do_not_read_the_operation_table_themselves():
    # every model reads the case's [operation] (WOB, rpm, TOB, hook speed, mode) through
    # drillstring.operations only (the report and CLI tables print the case as written)
    root = Path(drillstring.__file__).parent
    models = ["transient/run.py", "transient/spec.py", "post/steering.py", "post/build_tendency.py",
              "lumped/from_case.py", "torsion/build.py", "torsion/run_case.py", "fem/analysis.py",
              "tnd/adapter.py", "sweep/analyses.py", "commands/steer.py", "field/calibrate.py"]
    bad = []
    for rel in models:
        tree = ast.parse((root / rel).read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr == "operation":   # case.operation, any use
                bad.append(f"{rel}:{node.lineno}")
    assert bad == []

"""Tripping drag under both readings of seed 000's "lifting / lowering friction" (issue 17).

Reading 1: bit off bottom, free end, hook moving (tripping out / in). Reading 2: bit on bottom
(seed 000 eq. 11) with a constant hook load at the top (eq. 9-10), the string not turning,
the hook-load shortfall counted as friction. Which of lifting and lowering is larger depends on
the reading and on the WOB (examples/jinqian_511_7_h1/README.md), so no ordering is asserted.
What holds in every reading is the axial balance of the whole string: along the string the wall
force has no axial part except its friction, so the drag read at the hook equals the sum of the
wall friction forces,

    lifting:  H_out − H_ref           = Σ F_f,
    lowering: H_ref − H_in            = Σ F_f          (bit off bottom),
    lowering: H_ref − H_slide − WOB   = Σ F_f          (bit on bottom),

with H_ref the hook load of the same string at rest off bottom (no friction). For the soft
string it is exact (dT/ds = w cos α ± μN, the w cos α part is H_ref); in the stiff FE string the
bending shear carries a small axial share in the build, see the tolerance below.
"""
from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from drillstring.tnd import evaluate_case
from drillstring.transient import postprocess as pp
from drillstring.transient import run_transient

from transient_cases import short_well

MON = {"md": [100, 250, 380]}
BASE = {"duration": "0.3 s", "monitor": MON, "unbalance": None, "top_drive": {"rpm": 0.0},
        "output": {"snapshot_interval": "0.1 s"}}
T_FROM = 0.1   # s: after the start-up transient of the 0.3 s runs


def _run(tmp_path, name, sim, t_from=T_FROM):
    path = run_transient(short_well(dict(BASE, **sim)), tmp_path / f"{name}.nc")
    ds = xr.open_dataset(path)
    out = {"hook": pp.mean_hook_load(ds, t_from), "friction": pp.whole_well_friction(ds),
           "wob": float(ds["wob"].sel(time=slice(t_from, None)).mean())}
    ds.close()
    return out


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("tripping")
    r = {"ref": _run(tmp, "ref", {"run": "off_bottom"}),
         "out": _run(tmp, "out", {"run": "tripping_out"}),
         "in": _run(tmp, "in", {"run": "tripping_in"}),
         # bit on bottom, 20 kN, constant hook load, the string sliding down at the rock's ROP
         # from the start (axial.start_sliding: the static state carries the sliding friction),
         # with the case's rock dashpot
         "slide": _run(tmp, "slide", SLIDE)}
    return r


# reading 2: 0.05 m/s rock face, friction regularized at 1e-4 m/s (fully mobilized: 0.05/√(0.05² + 1e-8))
SLIDE = {"run": "drilling", "wob": "20 kN", "axial": {"start_sliding": True}, "bit": {"rop": "0.05 m/s"},
         "friction_v_reg": "1e-4 m/s"}


def _history(tmp_path, name, sim):
    path = run_transient(short_well(dict(BASE, **sim)), tmp_path / f"{name}.nc")
    with xr.open_dataset(path) as ds:
        return {k: ds[k].values for k in ("time", "wob", "hook_load", "hook_position", "bit_axial_velocity")} | {
            "prepare": ds.attrs["prepare_json"]}


def test_drag_equals_wall_friction_in_both_readings(runs):
    ref, out, inn, sl = runs["ref"], runs["out"], runs["in"], runs["slide"]
    lifting = out["hook"] - ref["hook"]
    lowering_free = ref["hook"] - inn["hook"]
    lowering_on_bottom = ref["hook"] - sl["hook"] - sl["wob"]
    # 3 % of the drag (and 0.3 kN for the partly mobilized friction of the slow on-bottom run):
    # the stiff string's bending shear in the 8 °/30 m build carries that much axial force
    # (the whole Jinqian well: < 2 kN of 130 kN)
    assert lifting == pytest.approx(out["friction"], rel=0.03)
    assert lowering_free == pytest.approx(inn["friction"], rel=0.03)
    assert lowering_on_bottom == pytest.approx(sl["friction"], rel=0.03, abs=300.0)
    assert sl["friction"] > 0.0
    assert sl["wob"] == pytest.approx(20e3, rel=0.01)    # started in steady sliding: the WOB stays (below)


def test_sliding_start_is_steady_and_a_start_at_rest_is_not(tmp_path):
    """Reading 2 started in steady sliding stays there; started at rest (no axial wall friction in
    the static state) with the same hook load held, the string first has to mobilize its friction:
    the bit leaves the receding rock, the string falls and hits it (issue 17: at 12 °/30 m on the
    whole Jinqian well the fall buckles the vertical pipe into the wall at the kick-off)."""
    import json
    steady = _history(tmp_path, "steady", SLIDE)
    hook = json.loads(steady["prepare"])["hook_load_static"]
    t, w = steady["time"], steady["wob"]
    # 1 %: what moves is the regularized friction's small slope and the Newmark start; a rest start
    # swings the WOB by its own size (below)
    assert np.abs(w / 20e3 - 1.0).max() < 0.01
    # every node slides at the ROP: the hook (+ down-hole) and the bit move 0.05 m/s
    assert (steady["hook_position"][-1] - steady["hook_position"][0]) / (t[-1] - t[0]) == pytest.approx(0.05, rel=0.01)
    assert steady["bit_axial_velocity"][t > 0.1].mean() == pytest.approx(0.05, rel=0.01)
    # the same hook load held from the state at rest: the WOB leaves the target by more than itself
    rest = _history(tmp_path, "rest", {**SLIDE, "axial": {"hook_load": hook}})
    assert json.loads(rest["prepare"])["hook_load_static"] > hook + 1e3    # at rest: no friction to carry
    assert np.ptp(rest["wob"]) > 20e3


def test_off_bottom_drag_matches_soft_string(runs):
    ref, out, inn = runs["ref"], runs["out"], runs["in"]
    fe = pp.drag(ref["hook"], out["hook"], inn["hook"])
    rows = {r["load_case"]: r for r in evaluate_case(short_well(None)).summary_rows()}
    ss = pp.drag(rows["rotating_off_bottom"]["hook_load_N"], rows["pick_up"]["hook_load_N"],
                 rows["slack_off"]["hook_load_N"])
    # stiff (FE) against soft string (Johancsik, validated in tests/tnd): 20 %, the bending
    # stiffness of the collars and HWDP in the 8°/30 m build adds wall force the soft string lacks
    assert fe["lifting"] == pytest.approx(ss["lifting"], rel=0.2)
    assert fe["lowering"] == pytest.approx(ss["lowering"], rel=0.2)
    # the soft string's closed form of the build: pulling out the tension presses the string to
    # the inner wall, N = |T κ − w sin α|; the drag difference between the two is the T κ part
    assert np.sign(fe["lifting"] - fe["lowering"]) == np.sign(ss["lifting"] - ss["lowering"])

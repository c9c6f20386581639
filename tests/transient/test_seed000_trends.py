"""Seed 000 (Jinqian 511-7-H1) trends in short versions, on a short well of the same hole and
string (vertical 150 m, build, hold at 70°; 0.3 s of simulated time from the static state).

What the short runs can show and the paper reports (its Figs. 4–7): contact pattern (vertical
nodes free, inclined nodes on the low side, the stabilizer moving less than the pipe above it),
friction growing with curvature and with the friction coefficient, friction torque growing with
WOB. The tripping drags (both readings of "lifting / lowering friction") are checked in
test_tripping_readings.py: see examples/jinqian_511_7_h1/README.md for which reading orders
lifting and lowering the paper's way.
"""
from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from drillstring.transient import postprocess as pp
from drillstring.transient import run_transient

from transient_cases import short_well

MON = {"md": [100, 250, 380, 400]}
BASE = {"run": "drilling", "duration": "0.3 s", "monitor": MON, "unbalance": "2 mm",
        "output": {"snapshot_interval": "0.1 s"}}


def _run(tmp_path, name, sim=None, **kw):
    path = run_transient(short_well(dict(BASE, **(sim or {})), **kw), tmp_path / f"{name}.nc")
    return xr.open_dataset(path)


def test_contact_pattern_vertical_free_inclined_low_side_stabilizer_moves_least(tmp_path):
    ds = _run(tmp_path, "base")
    lm = pp.lateral_motion(ds)
    labels = pp.monitor_labels(ds)
    i_vert, i_hold, i_stab = labels.index("MD 100 m"), labels.index("MD 380 m"), labels.index("stabilizer")
    i_above = labels.index("MD 400 m")          # drill collar 10 m above the stabilizer
    assert lm["contact_fraction"][i_vert] == 0.0
    assert lm["contact_fraction"][i_hold] == 1.0
    # on the low side: v (high side) negative, offset about the radial clearance of the tool joint
    assert lm["v_mean"][i_hold] < -0.9 * lm["radial_mean"][i_hold]
    # stabilizer clearance (152.4 − 146.1)/2 = 3.15 mm against 16.2 mm for the collar above
    assert lm["radial_max"][i_stab] < 0.5 * lm["radial_max"][i_above]
    assert lm["radial_max"][i_stab] <= 3.15e-3 * 1.05   # wall penetration of a few per cent only
    ds.close()


def test_friction_grows_with_curvature_and_friction_coefficient(tmp_path):
    f = {}
    for name, kw in (("b2", {"build_rate": "2 deg/30 m"}), ("b12", {"build_rate": "12 deg/30 m"}),
                     ("m15", {"friction": 0.15}), ("m50", {"friction": 0.5})):
        with _run(tmp_path, name, **kw) as ds:
            f[name] = pp.whole_well_friction(ds)
    assert f["b12"] > 2.0 * f["b2"]          # seed 000 Fig. 5a: friction rises with curvature
    # Coulomb: F_f = μ F_n with F_n set by weight and curvature, so ≈ proportional to μ; 15 %
    # allows the shift of the contact points that the circumferential friction causes
    assert f["m50"] / f["m15"] == pytest.approx(0.5 / 0.15, rel=0.15)


def test_friction_torque_grows_with_wob(tmp_path):
    tq = {}
    for wob in ("10 kN", "50 kN"):
        with _run(tmp_path, wob.replace(" ", ""), {"wob": wob}) as ds:
            tq[wob] = float(ds["friction_torque_mean"].sum())
    # seed 000 Fig. 7: more WOB, more bending of the compressed lower string, more wall torque
    assert tq["50 kN"] > 1.2 * tq["10 kN"]


def test_lateral_motion_grows_with_rpm(tmp_path):
    rng = {}
    for rpm in ("30 rpm", "60 rpm"):
        with _run(tmp_path, rpm.replace(" ", ""), {"duration": "0.6 s", "top_drive": {"rpm": rpm}}) as ds:
            lm = pp.lateral_motion(ds, t_from=0.2)
            labels = pp.monitor_labels(ds)
            rng[rpm] = {lab: np.hypot(lm["v_range"][j], lm["w_range"][j]) for j, lab in enumerate(labels)}
    # seed 000 Fig. 4: the range of lateral motion rises from 30 to 60 r/min. The unbalance force
    # m e Ω² quadruples; a node held on the wall by gravity responds about in proportion, so the
    # range must at least double at the inclined nodes and the stabilizer
    for lab in ("MD 380 m", "MD 400 m", "stabilizer"):
        assert rng["60 rpm"][lab] > 2.0 * rng["30 rpm"][lab], lab

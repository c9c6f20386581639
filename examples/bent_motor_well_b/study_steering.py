"""Seed 004 §4–5 with the static FE: bit side force over one revolution and the resultant
steering force of the well-B bent-motor BHA (C4.6), its sensitivity to the model's assumptions,
and the paper's studies C4.7–C4.11 (WOB, inclination, bend angle, stabilizer distance and OD),
each beside the paper's number. Also the build tendency (equilibrium build rate, sliding and
rotating) against the three-point geometry.

    python examples/bent_motor_well_b/study_steering.py [--toolfaces 36]

About a minute on one core. The numbers are copied into README.md.
"""
from __future__ import annotations

import argparse
import copy
import math
import time
from pathlib import Path

import numpy as np

from drillstring.case import load_case
from drillstring.fem.build import fe_model
from drillstring.post.build_tendency import RAD_PER_M_TO_DEG_PER_30M, bent_bha_three_point, equilibrium_build_rate
from drillstring.post.steering import SideForces, static_sweep, summarize

HERE = Path(__file__).resolve().parent
KN = 1e-3


def with_string(case, edit):
    """A copy of ``case`` whose string component list (dicts, SI) is changed by ``edit(list)``."""
    s = copy.deepcopy(case.model_dump(by_alias=True)["string"])
    edit(s["component"])
    return case.replace(string=s)


def point_bit(case, body_od=0.172):
    """The bit as the classic BHA model's pinned point, its 0.40 m body above it at ``body_od``
    (default 172 mm: the shank and bit box; only a PDC bit's short gauge pads are full gauge)."""
    def edit(c):
        body = {"kind": "sub", "name": "bit body (shank, box)", "od": body_od, "id": 0.0, "length": c[0]["length"]}
        c[0] = {**c[0], "length": 0.0}
        c.insert(1, body)
    return with_string(case, edit)


def component(c, kind):
    return next(i for i, p in enumerate(c) if p["kind"] == kind)


def set_field(kind, name, value):
    def edit(c):
        c[component(c, kind)][name] = value
    return edit


def stabilizer_distance(d):
    """Stabilizer centre ``d`` m above the bit face: a pony collar (165 mm) below it for a longer
    distance, a shorter motor above the bend for a shorter one."""
    def edit(c):
        i_m, i_s = component(c, "motor"), component(c, "stabilizer")
        below = sum(p["length"] for p in c[:i_s]) + c[i_s]["length"] / 2
        extra = d - below
        if extra >= 0.05:
            c.insert(i_s, {"kind": "drill_collar", "name": "pony collar", "od": 0.165, "id": 0.0714, "length": extra})
        elif extra < -0.05:
            c[i_m]["length"] += extra
    return edit


def straight_at(case, inc_deg):
    """The case in a straight hole at ``inc_deg`` (the bit's azimuth)."""
    traj = case.trajectory()
    azi = math.degrees(float(traj.at(np.array([case.bit_depth])).azi[0]))
    ds = case.drillstring()
    survey = [{"md": ds.top_md - 10.0, "inc": f"{inc_deg} deg", "azi": f"{azi} deg"},
              {"md": ds.bit_md, "inc": f"{inc_deg} deg", "azi": f"{azi} deg"}]
    return case.replace(well={"survey": survey, "survey_file": None, "plan": None,
                              "tie_in": {"tvd": 0.0, "north": 0.0, "east": 0.0}})


def axial_weight(case):
    """Buoyed weight of the BHA along the hole (N): the bit's extra compression when the WOB is
    applied at the BHA's top (seed 004 §2.3) instead of at the bit."""
    model, _, _ = fe_model(case)
    return float(np.sum(model.gravity_full[0::6]))      # axial DOFs point down-hole


def sweep(case, n, wob=None, face=False):
    f = static_sweep(case, n, wob=wob)
    if face:
        f = SideForces(f.toolface, f.face[:, 0], f.face[:, 1])
    return summarize(f)


def row(label, s, paper=""):
    return (f"| {label} | {s.side_min * KN:.2f}–{s.side_max * KN:.2f} | {s.side_mean * KN:.2f} | "
            f"{s.build_mean * KN:.3f} | {s.drop_mean * KN:.3f} | {s.resultant * KN:.3f} | "
            f"{math.degrees(s.direction):.1f} | {paper} |")


HEAD = ("| case | side force kN | mean kN | build-up kN | drop-off kN | resultant kN | direction ° | paper |\n"
        "|---|---|---|---|---|---|---|---|")


def main(n=36):
    t0 = time.perf_counter()
    base = load_case(HERE / "case.toml")
    pb = point_bit(base)
    print(f"## C4.6 well B, WOB 50 kN, 60 rpm, static FE over {n} toolfaces\n")
    print(HEAD)
    print(row("Table 2 bit (0.40 m full gauge), whole bit", sweep(base, n),
              "20.01–30.73 kN, mean 23.08; F_s 1.08 kN at 289.3°"))
    print(row("Table 2 bit, face reaction only (the old ~42 kN)", sweep(base, n, face=True), ""))
    print(row("point bit + 0.40 m body at 172 mm", sweep(pb, n), ""))

    print("\n## Sensitivity of the side force to the model's assumptions (point bit unless said)\n")
    print(HEAD)
    for under in (0.5e-3, 2e-3, 5e-3):
        od = 0.2159 - 2 * under
        print(row(f"bit body at {od * 1e3:.1f} mm ({under * 1e3:g} mm radial gap 0.4 m above the face)",
                  sweep(point_bit(base, od), n), ""))
    w_ax = axial_weight(pb)
    print(row(f"WOB applied at the BHA top (bit sees 50 + {w_ax * KN:.1f} kN)", sweep(pb, n, wob=50e3 + w_ax), ""))
    print(row("Table 2 bit, WOB at the BHA top", sweep(base, n, wob=50e3 + axial_weight(base)), ""))
    for od in (0.2159, 0.206):
        print(row(f"stabilizer blades {od * 1e3:.1f} mm", sweep(with_string(pb, set_field("stabilizer", "blade_od", od)), n), ""))
    hole = copy.deepcopy(pb.model_dump(by_alias=True)["hole"])
    hole[0]["diameter"] = 0.2225
    print(row("hole 222.5 mm (3 % over gauge), bit 215.9 mm", sweep(pb.replace(hole=hole), n), ""))
    print(row("no mud (no buoyancy)", sweep(pb.replace(**{"mud.density": 0.0}), n), ""))
    print(row("nearly weightless (g = 0.1 m/s²)", sweep(pb.replace(g=0.1), n), ""))
    for bp in (1.0, 2.5):
        print(row(f"bend {bp} m above the motor's bottom (1.5 assumed)", sweep(with_string(pb, set_field("motor", "bend_position", bp)), n), ""))
    print(row("motor housing solid (Table 2 gives no ID; 100 mm assumed)", sweep(with_string(pb, set_field("motor", "id", 0.0)), n), ""))
    print(row("motor housing ID 135 mm", sweep(with_string(pb, set_field("motor", "id", 0.135)), n), ""))
    print(row("HWDP 60 m (text) instead of 100 m (Table 2): top boundary", sweep(with_string(pb, set_field("heavy_weight", "length", 60.0)), n), ""))
    print(row("HWDP 200 m", sweep(with_string(pb, set_field("heavy_weight", "length", 200.0)), n), ""))

    print("\n## C4.7–C4.11 (point bit)\n")
    print(HEAD)
    for wob, paper in ((50e3, "F_s 1.767 kN"), (100e3, "F_s 5.650 kN")):
        print(row(f"C4.7 WOB {wob * KN:.0f} kN", sweep(pb, n, wob=wob), paper))
    for inc, paper in ((0, "4.367"), (30, "2.520 (minimum)"), (60, ""), (90, "6.856")):
        print(row(f"C4.8 straight hole at {inc}°", sweep(straight_at(pb, inc), n), f"F_s {paper} kN" if paper else ""))
    for b, paper in ((0.75, "4.463 / 3.595 / 0.868"), (1.0, ""), (1.25, ""), (1.5, "16.702 / 10.53 / 6.172")):
        c = with_string(pb, set_field("motor", "bend_angle", math.radians(b)))
        print(row(f"C4.9 bend {b}°", sweep(c, n), f"build/drop/F_s {paper} kN" if paper else ""))
    for d, paper in ((9.0, "11.983 / 9.734 / 2.249"), (12.0, ""), (15.0, "25.177 / 13.420 / 11.758")):
        print(row(f"C4.10 stabilizer {d:g} m above the bit", sweep(with_string(pb, stabilizer_distance(d)), n),
                  f"build/drop/F_s {paper} kN" if paper else ""))
    for od, paper in ((0.206, "12.901 / 7.602 / 5.300"), (0.208, ""), (0.210, ""), (0.212, "10.660 / 8.701 / 1.959")):
        print(row(f"C4.11 stabilizer OD {od * 1e3:.0f} mm", sweep(with_string(pb, set_field("stabilizer", "blade_od", od)), n),
                  f"build/drop/F_s {paper} kN" if paper else ""))

    print("\n## Build tendency (equilibrium build rate, °/30 m; + builds) and three-point geometry\n")
    g = bent_bha_three_point(pb)
    print(f"three-point, bit–bend–stabilizer (L1 {g['L1']:.2f} m, L2 {g['L2']:.2f} m, γ "
          f"{math.degrees(g['gamma']):.2f}°): {g['bit_bend_stabilizer'] * RAD_PER_M_TO_DEG_PER_30M:.2f}°/30 m")
    for label, c in (("point bit", pb), ("Table 2 bit", base)):
        ks = equilibrium_build_rate(c, "sliding") * RAD_PER_M_TO_DEG_PER_30M
        kr = equilibrium_build_rate(c, "rotating", n=12) * RAD_PER_M_TO_DEG_PER_30M
        print(f"{label}: sliding at toolface 0: {ks:.2f}°/30 m; rotating (60 rpm): {kr:.3f}°/30 m")
    print("well B measured (Table 3, rotary intervals): 0.041–0.707°/30 m overall angle, mean 0.195")
    print(f"\n({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--toolfaces", type=int, default=36)
    main(ap.parse_args().toolfaces)

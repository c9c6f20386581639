"""Seed 004 §3 (C4.1–C4.5): fully rotary drilling (the bent-housing PDM BHA of well B, string at
60 rpm, rotor at 180 rpm below the bend) against conventional rotary drilling (the same BHA with
the motor replaced by a plain 172 mm collar: the paper's multi-stabilizer BHA is not given), FE
transients at WOB 50 kN in the well-B hole (26.8° at the bit), and the dynamic steering force
over whole revolutions of the fully rotary run.

    python examples/bent_motor_well_b/study_transient.py [--duration 5]

About a minute per second simulated for both runs together on one loaded core. Prints each
quantity beside the paper's. Results files under out/well_b_transient/.
"""
from __future__ import annotations

import argparse
import copy
import dataclasses
import sys
import math
import time
from pathlib import Path

import numpy as np
import xarray as xr

from drillstring.case import load_case
from drillstring.post.steering_transient import BitSideForceObserver, summarize_run
from drillstring.transient.run import prepare, run_transient

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))          # study_steering.point_bit
MONITOR_MD = [0.5, 5.0, 10.05, 15.0, 30.0, 60.0, 100.0]     # m above the bit: motor, stabilizer, NMDC, HWDP


def with_simulation(case, duration):
    ds = case.drillstring()
    sim = {"run": "drilling", "duration": f"{duration} s",
           "monitor": {"md": [ds.bit_md - d for d in MONITOR_MD], "stabilizers": True},
           "output": {"snapshot_interval": f"{duration} s"}}
    return case.replace(simulation=sim)


def conventional(case):
    """The motor replaced by a 172 mm collar of its length and bore: no bend, no rotor."""
    s = copy.deepcopy(case.model_dump(by_alias=True)["string"])
    i = next(k for k, p in enumerate(s["component"]) if p["kind"] == "motor")
    m = s["component"][i]
    s["component"][i] = {"kind": "drill_collar", "name": "172 mm collar (in place of the motor)",
                         "od": m["od"], "id": m["id"], "length": m["length"]}
    return case.replace(string=s)


def impacts(ds, nodes):
    """(collisions, largest peak N, mean peak N) over the given nodes."""
    n = ds["collision_count"].values[nodes]
    mx = ds["collision_force_max"].values[nodes]
    mean = ds["collision_force_mean"].values[nodes]
    tot = float(n.sum())
    return tot, float(mx.max()) if mx.size else 0.0, float((mean * n).sum() / tot) if tot else 0.0


def first_impact(ds, md):
    """(time, peak force of that contact) of the first wall contact of the monitor nearest ``md``."""
    j = int(np.argmin(np.abs(ds["monitor_md"].values - md)))
    c = ds["contact_force"].values[:, j]
    t = ds["time"].values
    k = np.nonzero(c > 0)[0]
    return (float(t[k[0]]), float(c[k[0]:k[0] + 20].max())) if k.size else (math.nan, 0.0)


def from_centre(prep):
    """The run started with the string on the hole axis, straight along it (seed 004 §2.1: "the BHA
    is located in the center of the borehole at the initial moment"), instead of its static state."""
    m = prep.model
    qf, _, _ = m.expand(prep.q0)
    q = qf.reshape(-1, 6)
    q[:, 1:3] = 0.0          # lateral offsets
    q[:, 4:6] = 0.0          # bending rotations
    return dataclasses.replace(prep, q0=qf[m.free])


def run(case, name, out_dir, centre=False):
    prep = prepare(case)
    if centre:
        prep = from_centre(prep)
    obs = [BitSideForceObserver(prep)] if prep.model.bends else []
    t0 = time.perf_counter()
    path = run_transient(case, out_dir / f"{name}.nc", prepared=prep, observers=obs)
    wall = time.perf_counter() - t0
    ds = xr.open_dataset(path, engine="h5netcdf").load()
    md = ds["node_md"].values
    comps = case.drillstring().components
    stab = [c for c in comps if c.kind == "stabilizer"][0]
    hw = [c for c in comps if c.kind == "heavy_weight"][0]
    sn = np.nonzero((md >= stab.md_top - 1e-6) & (md <= stab.md_bottom + 1e-6))[0]
    hn = np.nonzero((md >= hw.md_top) & (md < hw.md_bottom - 1e-6))[0][1:]      # not the held top node
    r = {"wall_s": wall, "stab": impacts(ds, sn), "pipe": impacts(ds, hn), "first": first_impact(ds, 0.5 * (stab.md_top + stab.md_bottom))}
    r["acc_axial"] = float(np.abs(ds["acc_axial_g"].values).max())
    r["acc_lateral"] = float(np.abs(ds["acc_lateral_g"].values).max())
    r["acc_lateral_p99"] = float(np.percentile(np.abs(ds["acc_lateral_g"].values), 99))
    r["wob"] = (float(ds["wob"].min()), float(ds["wob"].max()), float(ds["wob"].mean()))
    tq = ds["tob"].values
    r["tob"] = (float(tq.min()), float(tq.max()), float(tq.mean()))
    st = ds["surface_torque"].values
    r["torque_top"] = (float(st.min()), float(st.max()), float(st.mean()))
    r["stress"] = float(ds["stress_eq"].max())
    r["path"] = path
    return r


def main(duration=5.0, centre=False):
    out_dir = Path("out") / "well_b_transient"
    out_dir.mkdir(parents=True, exist_ok=True)
    base = with_simulation(load_case(HERE / "case.toml"), duration)
    from study_steering import point_bit
    res = {"fully rotary": run(base, "fully_rotary", out_dir), "conventional": run(conventional(base), "conventional", out_dir),
           "fully rotary, point bit": run(point_bit(base), "fully_rotary_point_bit", out_dir)}
    if centre:
        res["fully rotary, from the hole centre"] = run(base, "fully_rotary_centre", out_dir, centre=True)
    paper = {"fully rotary": dict(stab="51 impacts, first 0.14 s at 5.50 kN, max 98.5 kN, mean 35.23 kN",
                                  pipe="56 impacts, max 96.71 kN, mean 22.90 kN", acc="axial ±2 g, lateral ±10 g (peak 23.1 g)",
                                  wob="max 298.4 kN (~6× WOB)", tq="0–39.63 kN·m, mean 15.16"),
             "conventional": dict(stab="32 impacts, first 0.12 s at 10.03 kN, max 46.77 kN, mean 30.42 kN",
                                  pipe="22 impacts, max 57.75 kN, mean 18.25 kN", acc="smaller than fully rotary",
                                  wob="max 253.8 kN (~5× WOB)", tq="0–35.01 kN·m, mean 12.63")}
    paper["fully rotary, point bit"] = paper["fully rotary, from the hole centre"] = paper["fully rotary"]
    print(f"## C4.1–C4.5, {duration:g} s at WOB 50 kN, string 60 rpm (fully rotary: rotor 180 rpm below the bend)\n")
    print("| quantity | " + " | ".join(f"{k} (ours) | {k} (paper)" for k in res) + " |")
    print("|---" * (1 + 2 * len(res)) + "|")

    def line(label, fmt, key):
        print(f"| {label} | " + " | ".join(f"{fmt(res[k])} | {paper[k][key]}" for k in res) + " |")

    line("C4.1 stabilizer impacts (count, first, max, mean)",
         lambda r: f"{r['stab'][0]:.0f}, first at the centre node "
                   + (f"{r['first'][0]:.3f} s ({r['first'][1] / 1e3:.2f} kN)" if r['first'][0] == r['first'][0] else "none")
                   + ", "
                   f"max {r['stab'][1] / 1e3:.1f} kN, mean {r['stab'][2] / 1e3:.1f} kN", "stab")
    line("C4.1 HWDP impacts (count, max, mean)",
         lambda r: f"{r['pipe'][0]:.0f}, max {r['pipe'][1] / 1e3:.1f} kN, mean {r['pipe'][2] / 1e3:.1f} kN", "pipe")
    line("C4.2 accelerations (max |axial|, max |lateral|, 99th pct lateral), g",
         lambda r: f"{r['acc_axial']:.2f}, {r['acc_lateral']:.2f}, {r['acc_lateral_p99']:.2f}", "acc")
    line("C4.3 WOB min / max / mean, kN",
         lambda r: f"{r['wob'][0] / 1e3:.1f} / {r['wob'][1] / 1e3:.1f} / {r['wob'][2] / 1e3:.1f}", "wob")
    line("C4.5 torque on bit min / max / mean, kN·m",
         lambda r: f"{r['tob'][0] / 1e3:.2f} / {r['tob'][1] / 1e3:.2f} / {r['tob'][2] / 1e3:.2f}", "tq")
    line("C4.5 torque at the BHA top min / max / mean, kN·m",
         lambda r: f"{r['torque_top'][0] / 1e3:.2f} / {r['torque_top'][1] / 1e3:.2f} / {r['torque_top'][2] / 1e3:.2f}", "tq")
    print("| C4.5 max equivalent stress at the monitors, MPa | " +
          " | ".join(f"{res[k]['stress'] / 1e6:.0f} | (Fig. 9, no number)" for k in res) + " |")
    print("\n(wall time: " + ", ".join(f"{k} {res[k]['wall_s']:.0f} s" for k in res) + ")")
    for k in [k for k in res if k.startswith("fully rotary")]:
        f, s, n = summarize_run(res[k]["path"])
        print(f"\ndynamic steering force, {k}, {n} whole revolutions ({f.build.size} samples): side force "
              f"{s.side_min / 1e3:.2f}–{s.side_max / 1e3:.2f} kN (mean {s.side_mean / 1e3:.2f}), build-up "
              f"{s.build_mean / 1e3:.3f}, drop-off {s.drop_mean / 1e3:.3f}, F_s {s.resultant / 1e3:.3f} kN at "
              f"{math.degrees(s.direction):.1f}° (paper: 20.01–30.73 kN, F_s 1.08 kN at 289.3°)")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=5.0)
    ap.add_argument("--centre", action="store_true", help="also a fully rotary run started on the hole axis")
    a = ap.parse_args()
    main(a.duration, a.centre)

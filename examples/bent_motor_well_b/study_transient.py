"""Seed 004 §3 (C4.1–C4.5): fully rotary drilling (the bent-housing PDM BHA of well B, string at
60 rpm, rotor at 180 rpm below the bend) against conventional rotary drilling (the same BHA with
the motor replaced by a plain 172 mm collar: the paper's multi-stabilizer BHA is not given), FE
transients at WOB 50 kN in the well-B hole (26.8° at the bit), and the dynamic steering force
over whole revolutions of the fully rotary run.

    python examples/bent_motor_well_b/study_transient.py [--duration 5]
    python examples/bent_motor_well_b/study_transient.py --bit rgd [--duration 2]

``--bit rgd``: C4.4, the drilling footage, with the depth-of-cut bit law (Richard–Germay–
Detournay, blade delay on the bit's angle = string + rotor): fully rotary, conventional, and the
fully rotary run with the rotor at 90 and 360 rpm (what sets the step period); bit advance vs
time and WOB in out/well_b_transient/footage.png.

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
from drillstring.errors import CaseError
from drillstring.post.steering_transient import (BitFootageObserver, BitSideForceObserver, dominant_period, footage_of_run,
                                                 summarize_run)
from drillstring.transient.run import prepare, run_transient

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))          # study_steering.point_bit
MONITOR_MD = [0.5, 5.0, 10.05, 15.0, 30.0, 60.0, 100.0]     # m above the bit: motor, stabilizer, NMDC, HWDP


def with_simulation(case, duration, bit=None):
    ds = case.drillstring()
    sim = {"run": "drilling", "duration": f"{duration} s",
           "monitor": {"md": [ds.bit_md - d for d in MONITOR_MD if ds.bit_md - d > min(c.md_top for c in ds.components)],
                       "stabilizers": True},
           "output": {"snapshot_interval": f"{duration} s"}}
    if bit == "rgd":   # the spec's RGD defaults (Richard et al. 2007: 4 blades, ε = 60 MPa, ...); 1 s of history ≫ the delay
        sim["bit"] = {"law": "rgd", "history": "1 s"}
    return case.replace(simulation=sim)


def with_rotor(case, rpm):
    """The case with its motor's rotor at ``rpm`` (relative to the housing)."""
    s = copy.deepcopy(case.model_dump(by_alias=True)["string"])
    m = next(p for p in s["component"] if p["kind"] == "motor")
    m.update(motor_speed=f"{rpm} rpm", speed_ratio=None)
    return case.replace(string=s)


def with_hwdp(case, length_m):
    """The case with its HWDP ``length_m`` long (the modelled string's top: the torsional period)."""
    s = copy.deepcopy(case.model_dump(by_alias=True)["string"])
    next(p for p in s["component"] if p["kind"] == "heavy_weight")["length"] = f"{length_m} m"
    return case.replace(string=s)


def prepare_rgd(case):
    """:func:`prepare`; where transient/run.py still refuses the RGD law with a motor (a tree from
    before its owner took ``rgd_bit_of``), the same construction: the run prepared with the plain RGD
    bit, which is then replaced by :class:`RotorRGDBit`, seeded as prepare seeds it. Exact for a run
    that starts rotating: the static TOB is the law's at the saturated tanh, rotor or not."""
    try:
        return prepare(case)
    except CaseError as exc:
        if exc.field != "simulation.bit.law":
            raise
    import drillstring.transient.run as tr
    from drillstring.transient.build import rgd_bit_of, rotor_speed_of
    rotor = rotor_speed_of(case)
    tr.rotor_speed_of = lambda c: 0.0
    try:
        prep = tr.prepare(case)
    finally:
        tr.rotor_speed_of = rotor_speed_of
    assert prep.spec.top_drive.start_rotating and prep.spec.top_drive.ramp_time == 0
    nn, b = prep.model.n_nodes, prep.spec.bit
    bit = rgd_bit_of(nn, b, prep.info["bit_radius"], prep.spec.dt, rotor)
    qf, _, _ = prep.model.expand(prep.q0)
    bit.seed_history(0.0, qf[6 * (nn - 1)], qf[6 * (nn - 1) + 3], prep.info["omega"], bit.depth_for(prep.info["wob_target"]))
    prep.model.extra_terms = tuple(bit if t is prep.bit else t for t in prep.model.extra_terms)
    prep.bit = bit
    return prep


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
    prep = prepare_rgd(case)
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


def natural_periods(prep):
    """(axial, torsional) lowest natural periods (s) of the run's string from its axial (u) and spin
    (θx) DOFs alone: axial with the top as the run holds it and the bit on the RGD law's rock
    stiffness ∂W/∂u = N ζ ε a (beyond the wear-flat ramp), torsional with the top's spin imposed
    and the bit free (the law's torque does not depend on the angle)."""
    import scipy.linalg as sla
    m = prep.model
    K, M = m.linear_stiffness().toarray(), m.mass().toarray()
    nn, b = m.n_nodes, prep.spec.bit
    pos = np.cumsum(m.free) - 1                  # full DOF → row of the free-DOF matrices
    out = []
    for comp in (0, 3):
        full = np.arange(comp, 6 * nn, 6)
        idx = pos[full[m.free[full]]]            # held or prescribed DOFs (the top's spin) left out
        Kc, Mc = K[np.ix_(idx, idx)].copy(), M[np.ix_(idx, idx)]
        if comp == 0:
            Kc[-1, -1] += b.blades * b.zeta * b.epsilon * prep.info["bit_radius"]
        w2 = sla.eigh(Kc, Mc, eigvals_only=True)
        w2 = w2[w2 > 1e-6 * w2.max()]
        out.append(2 * np.pi / np.sqrt(w2.min()))
    return tuple(out)


def main_rgd(duration=2.0):
    """C4.4: the drilling footage with the depth-of-cut law (module docstring)."""
    out_dir = Path("out") / "well_b_transient"
    out_dir.mkdir(parents=True, exist_ok=True)
    raw = load_case(HERE / "case.toml")
    base = with_simulation(raw, duration, bit="rgd")
    cases = {"fully rotary (rotor 180 rpm)": (base, "rgd_fully_rotary"),
             "conventional (no motor)": (conventional(base), "rgd_conventional"),
             "fully rotary, rotor 90 rpm": (with_rotor(base, 90), "rgd_rotor_90"),
             "fully rotary, rotor 360 rpm": (with_rotor(base, 360), "rgd_rotor_360"),
             # the text's 60 m of HWDP (§2.2; Table 2 and the case: 100 m): the model's top sets the torsion
             "fully rotary, HWDP 60 m (§2.2 text)": (with_simulation(with_hwdp(raw, 60), duration, "rgd"), "rgd_fully_rotary_hwdp60"),
             "conventional, HWDP 60 m (§2.2 text)": (with_simulation(with_hwdp(conventional(raw), 60), duration, "rgd"),
                                         "rgd_conventional_hwdp60")}
    t0 = 0.25 * duration                       # start-up left out of the periods
    rows = {}
    for label, (case, name) in cases.items():
        prep = prepare_rgd(case)
        pa, pt = natural_periods(prep)
        tic = time.perf_counter()
        path = run_transient(case, out_dir / f"{name}.nc", prepared=prep, observers=[BitFootageObserver(prep)])
        fo = footage_of_run(path, t0)
        fo.update(wall=time.perf_counter() - tic, axial=pa, torsional=pt, blades=prep.spec.bit.blades,
                  depth_steady=prep.bit.depth_for(prep.info["wob_target"]))      # steady cut per revolution at 50 kN
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            fo["spin_period"] = dominant_period(ds["time"].values[ds["time"].values >= t0],
                                                ds["bit_spin"].values[ds["time"].values >= t0])
        rows[label] = fo
    paper = {"fully rotary (rotor 180 rpm)": "8 cycles in 1–2 s: 0.125 s; max axial load 298.4 kN",
             "conventional (no motor)": "6 cycles in 1–2 s: 0.167 s; max axial load 253.8 kN"}
    print(f"## C4.4 drilling footage, RGD law (N = {rows[next(iter(rows))]['blades']} blades, spec defaults), "
          f"{duration:g} s, periods after {t0:g} s\n")
    print("| run | bit speed, rpm | ROP, m/h (steady law) | WOB period, s | bit axial velocity period, s | blade delay 2π/(NΩ), s "
          "| axial natural period, s | torsional natural period, s | bit spin period, s | WOB min / max / mean, kN "
          "| advance per WOB period, mm | paper |")
    print("|---" * 12 + "|")
    for label, r in rows.items():
        om = r["bit_speed"]
        tau = 2 * np.pi / (r["blades"] * om) if om > 0 else math.nan
        w = r["wob"]
        print(f"| {label} | {om * 30 / np.pi:.1f} | {r['rop'] * 3600:.1f} ({r['depth_steady'] * om / (2 * np.pi) * 3600:.1f}) | "
              f"{r['period_wob']:.4f} | "
              f"{r['period_velocity']:.4f} | {tau:.4f} | {r['axial']:.4f} | {r['torsional']:.4f} | "
              f"{r['spin_period']:.4f} | {w.min() / 1e3:.1f} / {w.max() / 1e3:.1f} / {w.mean() / 1e3:.1f} | "
              f"{r['step'] * 1e3:.3f} | {paper.get(label, '')} |")
    if any(r["rop"] < 0 for r in rows.values()):
        print("\nA negative ROP: bit bounce, in which the one-delay law's bottom (the previous blade's "
              "passage) follows a lifted bit up; the real bottom is the deepest passage (README, C4.4).")
    print("\n(wall time: " + ", ".join(f"{k} {r['wall']:.0f} s" for k, r in rows.items()) + ")")
    footage_figure(rows, out_dir / "footage.png")
    print(f"figure: {out_dir / 'footage.png'}")
    return rows


def footage_figure(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for k, (label, r) in enumerate(rows.items()):
        a1.plot(r["time"], r["advance"] * 1e3, lw=1, label=label)
        if k < 2:              # the paper's two runs only (its Fig. 7): the others crowd the panel
            a2.plot(r["time"], r["wob"] / 1e3, lw=0.9, label=label, color=f"C{k}")
    a1.invert_yaxis()          # depth down
    a1.set_ylabel("bit advance, mm (down)")
    a1.set_title("Well B, RGD bit: drilling footage (after the start-up)")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a2.set_ylabel("WOB of the bit law, kN")
    a2.legend(fontsize=8)
    a2.set_xlabel("time, s")
    a2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--centre", action="store_true", help="also a fully rotary run started on the hole axis")
    ap.add_argument("--bit", choices=("rate_independent", "rgd"), default="rate_independent",
                    help="rgd: C4.4, the drilling footage with the depth-of-cut law (default duration 2 s)")
    ap.add_argument("--duration", type=float, default=None)
    a = ap.parse_args()
    if a.bit == "rgd":
        main_rgd(a.duration or 2.0)
    else:
        main(a.duration or 5.0, a.centre)

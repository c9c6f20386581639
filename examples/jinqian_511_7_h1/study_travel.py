"""Issue 17: the transient FE's hook load creeps with the distance the string travels; why.

Tripping out at 0.3 m/s at 12 °/30 m the whole-well hook load rises ~3 kN per metre of travel
(S17b's 8 s runs). Three candidate causes are separated here:

(a) physics: the string's parts move between well sections (collars from the hold into the
    build, drill pipe out of the hole). The soft string of the same material string (bit
    ``d`` higher, the pipe above the rotary table still hanging on the hook: the case's drill
    pipe fills to surface, so the FE-equivalent is H_tnd(bit − d) + w_top·d) gives that slope;
(b) the FE's kinematics: nodes are material points whose u (metres) runs along their node's
    *fixed* tangent (fem/geometry.py: small displacements about the hole axis). A translation
    u along a circular arc is, to first order, a rotation of the arc by u·κ about its centre, so
    the model sees kinks of u·κ at the kick-off and at the end of the build (tension P across a
    kink presses the string on the wall with P·u·κ) while the wall and the pre-bend stay at
    the reference MD. That scales with κ and vanishes in a straight (inclined) hole;
(c) an approach to steady state (the axial friction building up): that follows time, not
    distance, and its rate decays.

Runs on a small test well (vertical 200 m, build, hold to 600 m; seconds each), varying the
speed at the same distance (distance or time?), the build rate (0 = straight inclined hole at
60°), the element length, and the direction; the Jinqian 8 s runs of study_readings.py
(out/jinqian_readings, whole well) are read if present. Writes transient_study/travel.csv::

    PYTHONPATH=src python examples/jinqian_511_7_h1/study_travel.py [--no-jinqian]
"""
from __future__ import annotations

import argparse
import csv
import logging
import sys
from pathlib import Path

import numpy as np
import xarray as xr

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from drillstring.case import case_from_dict, load_case  # noqa: E402
from drillstring.tnd import evaluate_case  # noqa: E402
from drillstring.transient import postprocess as pp  # noqa: E402
from drillstring.transient import run_transient  # noqa: E402

OUT = HERE / "transient_study"
RUNS = HERE.parents[1] / "out" / "jinqian_travel"
JQ_RUNS = HERE.parents[1] / "out" / "jinqian_readings"   # study_readings.py's 8 s runs
args_reuse = False
COLS = ["well", "build_deg30", "element_m", "run", "speed_m_s", "duration_s", "travel_m", "drag_kN",
        "creep_early_kN_m", "creep_late_kN_m", "creep_fe_kN_m", "creep_soft_kN_m", "hook_change_kN",
        "travel_1pct_m"]


def test_well(build_deg30, element="10 m", inc="60 deg"):
    """Vertical 200 m, build at ``build_deg30`` (°/30 m) to ``inc``, hold to 600 m MD; 0: a
    straight hole at ``inc`` from surface (no curvature anywhere). Jinqian's string and hole."""
    if build_deg30 > 0:
        well = {"plan": {"azimuth": "0 deg", "station_step": "10 m", "td": "600 m",
                         "segment": [{"kind": "vertical", "to_md": "200 m"},
                                     {"kind": "build", "build_rate": f"{build_deg30} deg/30 m", "to_inc": inc},
                                     {"kind": "hold", "to_md": "600 m"}]}}
    else:
        a = float(inc.split()[0])
        well = {"survey": [{"md": "0 m", "inc": f"{a} deg", "azi": "0 deg"},
                           {"md": "600 m", "inc": f"{a} deg", "azi": "0 deg"}]}
    return case_from_dict({
        "name": "travel test well", "well": well,
        "hole": [{"kind": "open_hole", "md_top": "0 m", "diameter": "152.4 mm", "friction": 0.3}],
        "mud": {"density": "0 kg/m3"},
        "string": {"component": [
            {"kind": "bit", "od": "152.4 mm", "length": "0.3 m"},
            {"kind": "drill_collar", "od": "120 mm", "id": "57.2 mm", "length": "27.8 m"},
            {"kind": "heavy_weight", "catalogue": "4 in HWDP", "length": "90 m"},
            {"kind": "drill_pipe", "catalogue": "4 in DP 14 ppf", "length": "fill"}]},
        "operation": {"wob": "0 kN", "rpm": "0 rpm", "friction": 0.3},
        "mesh": {"element_length": element, "bha_element_length": "3 m"}})


def soft_creep(case, kind, d=2.0):
    """dH/d(travel) (N/m) of the same material string from the soft string: the bit ``d``
    higher, the string's top pipe (d of it) above the rotary table still hanging on the hook
    (no buoyancy: the cases' mud is nitrogen). Sign: + when the hook load grows as the string
    goes the run's way (up for tripping out, down for tripping in: then the bit is below TD,
    so the slope is taken upward and its sign turned)."""
    lc = {"tripping_out": "pick_up", "tripping_in": "slack_off"}[kind]
    bit = case.bit_depth
    h0 = evaluate_case(case)[lc].hook_load
    h1 = evaluate_case(case.replace(**{"operation.bit_depth": f"{bit - d} m"}))[lc].hook_load
    ds = case.drillstring()
    w_top = float(ds.buoyed_weight(np.array([ds.top_md + 0.5]), case.mud.density)[0])
    dh_up = (h1 - h0) / d + w_top      # hook load per metre the string goes UP
    return dh_up if kind == "tripping_out" else -dh_up


def analyse(path, kind, speed):
    """Hook-load creep (N per metre of travel) from a run's hook-load history."""
    with xr.open_dataset(path) as ds:
        t = ds["time"].values
        h = ds["hook_load"].values
        x = ds["hook_position"].values
        dur = float(t[-1])

    def slope(a, b):
        m = (t >= a) & (t <= b)
        return float(np.polyfit(t[m], h[m], 1)[0]) / speed

    a0 = 0.2 * dur      # past the start-up (the runs start in steady motion)
    mid = 0.6 * dur
    early, late, whole = slope(a0, mid), slope(mid, dur), slope(a0, dur)
    m0 = (t >= a0) & (t <= a0 + 0.05 * dur)
    m1 = t >= 0.95 * dur
    return {"duration_s": dur, "travel_m": float(abs(x[-1] - x[0])),
            "creep_early_kN_m": early / 1e3, "creep_late_kN_m": late / 1e3, "creep_fe_kN_m": whole / 1e3,
            "hook_change_kN": float(h[m1].mean() - h[m0].mean()) / 1e3}


def fe_run(case, name, kind, speed, duration, element):
    RUNS.mkdir(parents=True, exist_ok=True)
    sim = {"run": kind, "duration": f"{duration} s", "monitor": {"md": [100, 300, 500]}, "unbalance": None,
           "top_drive": {"rpm": 0.0}, "axial": {"hook_speed": f"{speed} m/s"},
           "output": {"snapshot_interval": f"{duration / 4} s"}}
    # the reference (at rest, no friction) does not change with time: 1 s of it
    ref, p = RUNS / f"{name}_ref.nc", RUNS / f"{name}.nc"
    if not (args_reuse and ref.exists() and p.exists()):    # --reuse: read the runs already made
        ref = run_transient(case.replace(simulation=dict(sim, run="off_bottom", axial={}, duration="1 s")), ref)
        p = run_transient(case.replace(simulation=sim), p)
    with xr.open_dataset(ref) as ds:
        h_ref = pp.mean_hook_load(ds, 0.2)
    with xr.open_dataset(p) as ds:
        drag = abs(pp.mean_hook_load(ds, 0.2 * duration) - h_ref)
    return p, drag


def small_well_rows(rows):
    plan = [  # build °/30 m, element, run, speed m/s, duration s
        (12.0, "10 m", "tripping_out", 0.3, 4.0),
        (0.0, "10 m", "tripping_out", 0.3, 4.0),      # straight inclined hole: κ = 0
        (12.0, "10 m", "tripping_out", 0.15, 8.0),    # same 1.2 m at half speed: distance or time?
        (6.0, "10 m", "tripping_out", 0.3, 4.0),      # half the curvature
        (12.0, "5 m", "tripping_out", 0.3, 4.0),      # mesh
        (12.0, "10 m", "tripping_in", 0.3, 4.0),
        (12.0, "10 m", "tripping_out", 0.3, 8.0),     # twice the travel: does the rate decay?
    ]
    for rate, elem, kind, speed, dur in plan:
        case = test_well(rate, elem)
        name = f"tw{rate:g}_{elem.split()[0]}_{kind}_{speed:g}_{dur:g}"
        p, drag = fe_run(case, name, kind, speed, dur, elem)
        r = analyse(p, kind, speed)
        soft = soft_creep(case, kind)
        row = {"well": "test 600 m", "build_deg30": rate, "element_m": float(elem.split()[0]), "run": kind,
               "speed_m_s": speed, "drag_kN": drag / 1e3, "creep_soft_kN_m": soft / 1e3}
        row.update({k: v for k, v in r.items() if not k.startswith("_")})
        creep = abs(r["creep_fe_kN_m"] * 1e3 - 0.0)
        row["travel_1pct_m"] = 0.01 * drag / creep if creep > 0 else np.inf
        logging.info("%s: drag %.2f kN, creep %.3f kN/m (early %.3f, late %.3f), soft string %.3f kN/m", name,
                     drag / 1e3, r["creep_fe_kN_m"], r["creep_early_kN_m"], r["creep_late_kN_m"], soft / 1e3)
        rows.append(row)
        write(rows)
    return rows


def jinqian_rows():
    sys.path.insert(0, str(HERE))
    from study_transient import with_build_rate
    case0 = load_case(HERE / "case.toml")
    rows = []
    for tag, rate in (("dls12", 12.0), ("dls3.96683", 3.9668344)):
        ref = JQ_RUNS / f"{tag}_off_bottom.nc"
        if not ref.exists():
            logging.warning("%s missing: run study_readings.py first (8 s whole-well runs)", ref)
            continue
        with xr.open_dataset(ref) as ds:
            h_ref = pp.mean_hook_load(ds, 4.0)
        case = with_build_rate(case0, rate)
        for kind in ("tripping_out", "tripping_in"):
            p = JQ_RUNS / f"{tag}_{kind}.nc"
            r = analyse(p, kind, 0.3)
            with xr.open_dataset(p) as ds:
                drag = abs(pp.mean_hook_load(ds, 4.0) - h_ref)
            soft = soft_creep(case, kind)
            row = {"well": "Jinqian", "build_deg30": rate, "element_m": 8.5, "run": kind, "speed_m_s": 0.3,
                   "drag_kN": drag / 1e3, "creep_soft_kN_m": soft / 1e3}
            row.update({k: v for k, v in r.items() if not k.startswith("_")})
            row["travel_1pct_m"] = 0.01 * drag / abs(r["creep_fe_kN_m"] * 1e3)
            logging.info("Jinqian %s %s: drag %.1f kN, creep %.3f kN/m (early %.3f, late %.3f), soft %.3f kN/m",
                         tag, kind, drag / 1e3, r["creep_fe_kN_m"], r["creep_early_kN_m"], r["creep_late_kN_m"],
                         soft / 1e3)
            rows.append(row)
    return rows


def jinqian_half_speed(rows):
    """The 12 °/30 m whole well tripping out at 0.15 m/s for 16 s against the 0.3 m/s run of 8 s
    (study_readings.py's): the same 2.4 m, creep fitted over 0.5–2.4 m of travel (a long window:
    the hook load carries the string's axial oscillation, period ~3 s)."""
    from study_transient import MON, with_build_rate
    case = with_build_rate(load_case(HERE / "case.toml"), 12.0)
    RUNS.mkdir(parents=True, exist_ok=True)
    p = RUNS / "jq12_tripping_out_0.15_16.nc"
    if not (args_reuse and p.exists()):
        sim = {"run": "tripping_out", "duration": "16 s", "monitor": MON, "unbalance": None, "top_drive": {"rpm": 0.0},
               "axial": {"hook_speed": "0.15 m/s"}, "output": {"profile_start": 8.0, "snapshot_interval": "1 s"}}
        p = run_transient(case.replace(simulation=sim), p)
    with xr.open_dataset(JQ_RUNS / "dls12_off_bottom.nc") as ds:
        h_ref = pp.mean_hook_load(ds, 4.0)
    out = {}
    for name, path, speed in (("0.15 m/s", p, 0.15), ("0.3 m/s", JQ_RUNS / "dls12_tripping_out.nc", 0.3)):
        with xr.open_dataset(path) as ds:
            t, h = ds["time"].values, ds["hook_load"].values
        x = speed * t
        m = x >= 0.5
        c = np.polyfit(x[m], h[m], 1)
        out[name] = (float(c[0]), float(c[1] - h_ref))
        rows.append({"well": "Jinqian", "build_deg30": 12.0, "element_m": 8.5, "run": "tripping_out",
                     "speed_m_s": speed, "duration_s": float(t[-1]), "travel_m": float(x[-1]),
                     "drag_kN": out[name][1] / 1e3, "creep_fe_kN_m": out[name][0] / 1e3})
    logging.info("Jinqian 12 deg/30 m over 0.5-2.4 m of travel: creep %.3f kN/m at 0.15 m/s, %.3f kN/m at "
                 "0.3 m/s; lifting drag at zero travel %.1f / %.1f kN", out["0.15 m/s"][0] / 1e3,
                 out["0.3 m/s"][0] / 1e3, out["0.15 m/s"][1] / 1e3, out["0.3 m/s"][1] / 1e3)
    write(rows)


def kinks(path, kop, eob, rate_deg30, mu=0.3):
    """Where the creep comes from, from a run's snapshots (first full one to the last): the
    contact-force change at the kick-off and end-of-build nodes against P·u·κ (the kink of a
    build rotated by u·κ), the change summed over the build's interior nodes, μ·ΣΔN over the
    whole string against the hook-load change."""
    with xr.open_dataset(path) as ds:
        md, cf, P, u = (ds[k].values for k in ("node_md", "snap_contact_force", "snap_axial_force", "snap_u"))
        st = ds["snapshot_time"].values
        hook = ds["hook_load"].interp(time=st).values
    i0, i1 = 1, -1
    du, kap = abs(u[i1, 0] - u[i0, 0]), np.radians(rate_deg30) / 30.0
    msg = [f"{path.name}: travel {du:.2f} m"]
    for m in (kop, eob):
        j = int(np.argmin(abs(md - m)))
        msg.append(f"ΔN at {md[j]:.0f} m {(cf[i1, j] - cf[i0, j]) / 1e3:+.2f} kN (P·u·κ {P[i1, j] * du * kap / 1e3:.2f})")
    inner = (md > kop + 1) & (md < eob - 3)
    d = cf[i1] - cf[i0]
    msg.append(f"build interior ΣΔN {d[inner].sum() / 1e3:+.2f} kN ({100 * d[inner].sum() / cf[i0, inner].sum():.1f} %)")
    msg.append(f"μ·ΣΔN {mu * d.sum() / 1e3:+.2f} kN against ΔH {(hook[i1] - hook[i0]) / 1e3:+.2f} kN")
    # the string's global force balance: the gravity loads are constant, so ΔH is the change of
    # the wall forces' downward (TVD) resultant; wall push along −(v h + w r)/ρ, friction μN along
    # +t (down-hole) while the string is pulled out
    from study_transient import with_build_rate
    from drillstring.transient.build import mesh_of
    F = mesh_of(with_build_rate(load_case(HERE / "case.toml"), rate_deg30)).node_frames
    with xr.open_dataset(path) as ds:
        v, w = ds["snap_v"].values, ds["snap_w"].values
    rho = np.where(np.hypot(v, w) > 0, np.hypot(v, w), 1.0)

    def down(k):
        push = -(v[k, :, None] * F[:, 1] + w[k, :, None] * F[:, 2]) / rho[k, :, None]
        return cf[k] * push[:, 2], mu * cf[k] * F[:, 0, 2]
    (n0, f0), (n1, f1) = down(i0), down(i1)
    msg2 = f"ΔH from the wall forces' vertical resultant: normal {(n1 - n0).sum() / 1e3:+.2f} kN (build " \
           f"{(n1 - n0)[(md > kop + 1) & (md < eob + 10)].sum() / 1e3:+.2f}), friction {(f1 - f0).sum() / 1e3:+.2f} kN"
    logging.info("; ".join(msg) + "; " + msg2)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-jinqian", action="store_true", help="skip reading the whole-well runs")
    ap.add_argument("--no-small", action="store_true", help="skip the test-well runs")
    ap.add_argument("--half-speed", action="store_true", help="also the whole-well 0.15 m/s, 16 s run")
    ap.add_argument("--reuse", action="store_true", help="read test-well runs already in out/jinqian_travel")
    args = ap.parse_args(argv)
    global args_reuse
    args_reuse = args.reuse
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    logging.getLogger("drillstring").setLevel(logging.WARNING)
    rows = [] if args.no_jinqian else jinqian_rows()
    if not args.no_jinqian:
        for tag, rate, eob in (("dls12", 12.0, 1598.3), ("dls3.96683", 3.9668344, 2000.0)):
            if (JQ_RUNS / f"{tag}_tripping_out.nc").exists():
                kinks(JQ_RUNS / f"{tag}_tripping_out.nc", 1400.0, eob, rate)
    write(rows)
    if not args.no_small:
        small_well_rows(rows)
    if args.half_speed:
        jinqian_half_speed(rows)
    print((OUT / "travel.csv").read_text())


def write(rows):
    OUT.mkdir(exist_ok=True)
    with open(OUT / "travel.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})


if __name__ == "__main__":
    main()

"""Seed 000's transient study of Jinqian 511-7-H1 with the whole-string FE model (Figs. 4–8).

    PYTHONPATH=src python examples/jinqian_511_7_h1/study_transient.py [--duration 3] [--quick]

Runs, each from the static equilibrium, at seed 000's element lengths and time step (1.5 ms):

* lateral motion and friction torque at the monitor nodes vs RPM (30, 40, 50, 60 r/min at 30 kN)
  and vs WOB (10, 30, 50, 70 kN at 60 r/min) — Figs. 4, 7, 8;
* whole-well friction vs the deflecting section's curvature (1, 4, 7, 10, 12 °/30 m, the
  build rate of the plan replaced with ``replace_build_rate``) — Fig. 5a — and vs the friction
  coefficient (0.15 … 0.5) — Fig. 6a;
* tripping out and in (0.3 m/s, no rotation) against the static off-bottom hook load at each
  curvature and friction coefficient: lifting and lowering drag — Figs. 5b, 6b — next to the
  soft-string model (drillstring.tnd) and the static stiff-string FE (drillstring.fem.analysis).

Writes ``transient_study/*.png`` and ``transient_study/table.csv`` (one row per run) and
``transient_study/summary.json``; TRANSIENT.md quotes the numbers.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import logging
import sys
import time
from pathlib import Path

import numpy as np
import xarray as xr

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "src"))

from drillstring.case import load_case  # noqa: E402
from drillstring.errors import DrillstringError  # noqa: E402
from drillstring.fem.analysis import static_analysis  # noqa: E402
from drillstring.tnd import evaluate_case  # noqa: E402
from drillstring.plots.style import plt, save  # noqa: E402
from drillstring.transient import postprocess as pp  # noqa: E402
from drillstring.transient import run_transient  # noqa: E402
from drillstring.well.plan import replace_build_rate  # noqa: E402

OUT = HERE / "transient_study"
RUNS = HERE.parents[1] / "out" / "jinqian_transient_study"   # the netCDF files (git-ignored)
DEG30 = np.pi / 180 / 30
MON = {"md": [1360, 1730, 1900, 2330, 2690]}   # seed 000 nodes 160, 220, 280, 320, 380 (+ stabilizer, 395)


def with_build_rate(case, rate_deg30):
    plan = replace_build_rate(case.well.plan.to_plan(), rate_deg30 * DEG30)
    segs = [{k: v for k, v in dataclasses.asdict(s).items() if v is not None} for s in plan.segments]
    return case.replace(**{"well.plan.segment": segs})


def run(case, name, sim, rows, t_from):
    path = RUNS / f"{name}.nc"
    t0 = time.perf_counter()
    run_transient(case.replace(simulation=sim), path)
    wall = time.perf_counter() - t0
    ds = xr.open_dataset(path)
    lm = pp.lateral_motion(ds, t_from)
    ft = pp.friction_torque_at_monitors(ds, t_from)
    row = {"run": name, "wall_s": round(wall, 1), "hook_load_kN": pp.mean_hook_load(ds, t_from) / 1e3,
           "whole_well_friction_kN": pp.whole_well_friction(ds) / 1e3,
           **{f"friction_{s}_kN": v / 1e3 for s, v in zip(("vertical", "deflecting", "horizontal"),
                                                         pp.section_friction(ds))},
           "surface_torque_kNm": float(ds["surface_torque"].sel(time=slice(t_from, None)).mean()) / 1e3,
           "wob_kN": float(ds["wob"].sel(time=slice(t_from, None)).mean()) / 1e3,
           "bit_stick_slip": pp.stick_slip(ds, t_from)["bit"]}
    for j, lab in enumerate(pp.monitor_labels(ds)):
        key = lab.replace("MD ", "").replace(" m", "m").replace(" ", "_")
        row[f"v_range_mm@{key}"] = lm["v_range"][j] * 1e3
        row[f"w_range_mm@{key}"] = lm["w_range"][j] * 1e3
        row[f"radial_max_mm@{key}"] = lm["radial_max"][j] * 1e3
        row[f"contact_frac@{key}"] = lm["contact_fraction"][j]
        row[f"Tf_mean_Nm@{key}"] = ft["mean"][j]
        row[f"Tf_range_Nm@{key}"] = ft["range"][j]
    rows.append(row)
    logging.info("%s: %.1f s wall, friction %.1f kN, hook %.1f kN", name, wall, row["whole_well_friction_kN"],
                 row["hook_load_kN"])
    return ds, row


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=3.0, help="simulated time of a drilling run (s)")
    ap.add_argument("--trip", type=float, default=1.5, help="simulated time of a tripping run (s)")
    ap.add_argument("--quick", action="store_true", help="fewer points per sweep")
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    for name in ("drillstring", "pint"):
        logging.getLogger(name).setLevel(logging.WARNING)
    RUNS.mkdir(parents=True, exist_ok=True)
    base = load_case(HERE / "case.toml")
    rows: list[dict] = []
    T, tf = args.duration, min(1.0, args.duration / 3)
    drill = {"run": "drilling", "duration": T, "unbalance": "2 mm", "monitor": MON,
             "output": {"profile_start": tf, "snapshot_interval": "0.5 s"}}
    rpm_list = (30, 60) if args.quick else (30, 40, 50, 60)
    wob_list = (10, 70) if args.quick else (10, 30, 50, 70)
    dls_list = (1, 10) if args.quick else (1, 4, 7, 10, 12)
    mu_list = (0.15, 0.5) if args.quick else (0.15, 0.2, 0.3, 0.4, 0.5)
    res: dict = {"rpm": {}, "wob": {}, "dls": {}, "mu": {}, "trip_dls": {}, "trip_mu": {}}
    for rpm in rpm_list:
        ds, row = run(base, f"rpm{rpm}", dict(drill, top_drive={"rpm": f"{rpm} rpm"}), rows, tf)
        res["rpm"][rpm] = (ds, row)
    for wob in wob_list:
        ds, row = run(base, f"wob{wob}", dict(drill, wob=f"{wob} kN"), rows, tf)
        res["wob"][wob] = (ds, row)
    for dls in dls_list:
        ds, row = run(with_build_rate(base, dls), f"dls{dls}", drill, rows, tf)
        res["dls"][dls] = row
    for mu in mu_list:
        c = base.replace(**{"hole.0.friction": mu, "operation.friction": mu})
        ds, row = run(c, f"mu{mu}", drill, rows, tf)
        res["mu"][mu] = row
    trip = {"duration": args.trip, "monitor": MON, "top_drive": {"rpm": 0.0},
            "output": {"profile_start": args.trip / 3, "snapshot_interval": "0.5 s"}}
    def trips(case, tag):
        out = {}
        for kind in ("off_bottom", "tripping_out", "tripping_in"):
            ds, row = run(case, f"{tag}_{kind}", dict(trip, run=kind), rows, args.trip / 3)
            out[kind] = row
        d = pp.drag(out["off_bottom"]["hook_load_kN"], out["tripping_out"]["hook_load_kN"],
                    out["tripping_in"]["hook_load_kN"])
        ss = {r["load_case"]: r["hook_load_N"] / 1e3 for r in evaluate_case(case).summary_rows()}
        try:
            st = static_analysis(case)
            fe = {n: h / 1e3 for n, h in zip(st.load_cases, st.hook_load)}
        except (DrillstringError, ValueError) as exc:   # the static stiff-string comparison is optional
            logging.warning("static stiff-string analysis failed for %s: %s", tag, exc)
            fe = {}
        return {"fe_transient": {"lifting_drag_kN": d["lifting"], "lowering_drag_kN": d["lowering"],
                                 "friction_out_kN": out["tripping_out"]["whole_well_friction_kN"],
                                 "friction_in_kN": out["tripping_in"]["whole_well_friction_kN"],
                                 "hook_off_bottom_kN": out["off_bottom"]["hook_load_kN"],
                                 "hook_out_kN": out["tripping_out"]["hook_load_kN"],
                                 "hook_in_kN": out["tripping_in"]["hook_load_kN"]},
                "soft_string": {"lifting_drag_kN": ss["pick_up"] - ss["rotating_off_bottom"],
                                "lowering_drag_kN": ss["rotating_off_bottom"] - ss["slack_off"]},
                "static_stiff_string": ({"lifting_drag_kN": fe["pick_up"] - fe["rotating_off_bottom"],
                                         "lowering_drag_kN": fe["rotating_off_bottom"] - fe["slack_off"]}
                                        if {"pick_up", "slack_off", "rotating_off_bottom"} <= set(fe) else {})}

    for dls in ((1, 12) if args.quick else (1, 4, 7, 10, 12)):
        res["trip_dls"][dls] = trips(with_build_rate(base, dls), f"trip_dls{dls}")
    for mu in ((0.15, 0.4) if args.quick else (0.15, 0.3, 0.4)):
        c = base.replace(**{"hole.0.friction": mu, "operation.friction": mu})
        res["trip_mu"][mu] = trips(c, f"trip_mu{mu}")

    keys = sorted({k for r in rows for k in r}, key=lambda k: (k != "run", k))
    with (OUT / "table.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
    summary = {"whole_well_friction_vs_dls_kN": {d: r["whole_well_friction_kN"] for d, r in res["dls"].items()},
               "whole_well_friction_vs_mu_kN": {m: r["whole_well_friction_kN"] for m, r in res["mu"].items()},
               "tripping_vs_dls": res["trip_dls"], "tripping_vs_mu": res["trip_mu"],
               "rpm_rows": {k: v[1] for k, v in res["rpm"].items()},
               "wob_rows": {k: v[1] for k, v in res["wob"].items()}}
    (OUT / "summary.json").write_text(json.dumps(summary, indent=1, default=float))
    figures(res)
    logging.info("wrote %s", OUT)


def figures(res):
    # Fig. 4: orbits at the monitors, 30 vs 60 rpm and 10 vs 70 kN
    for key, sel in (("rpm", (min(res["rpm"]), max(res["rpm"]))), ("wob", (min(res["wob"]), max(res["wob"])))):
        ds0 = res[key][sel[0]][0]
        labels = pp.monitor_labels(ds0)
        fig, axes = plt.subplots(2, 3, figsize=(12, 8))
        for j, ax in enumerate(axes.flat[:ds0.sizes["monitor"]]):
            for s in sel:
                ds = res[key][s][0]
                late = ds["time"].values >= ds["time"].values[-1] / 3
                ax.plot(ds["w"].values[late, j] * 1e3, ds["v"].values[late, j] * 1e3, lw=0.6,
                        label=f"{s} {'r/min' if key == 'rpm' else 'kN'}")
            ax.set_title(labels[j], fontsize=9)
            ax.set_aspect("equal", adjustable="datalim")
            ax.set_xlabel("right side w (mm)")
            ax.set_ylabel("high side v (mm)")
        axes.flat[0].legend(fontsize=8)
        fig.suptitle(f"Lateral motion at the monitor nodes vs {key.upper()} (seed 000 Fig. 4)")
        save(fig, OUT / f"fig4_orbits_{key}.png")
    # Figs. 7/8: friction torque at the monitors vs WOB and RPM
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for ax, key, unit in ((axes[0], "wob", "kN"), (axes[1], "rpm", "r/min")):
        xs = sorted(res[key])
        labels = pp.monitor_labels(res[key][xs[0]][0])
        for j, lab in enumerate(labels):
            ax.plot(xs, [pp.friction_torque_at_monitors(res[key][x][0])["mean"][j] for x in xs], "o-", label=lab)
        ax.set_xlabel(f"{key.upper()} ({unit})")
        ax.set_ylabel("mean friction torque at node (N·m)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("Friction torque vs WOB and RPM (seed 000 Figs. 7–8)")
    save(fig, OUT / "fig7_8_friction_torque.png")
    # Fig. 5/6: whole-well friction vs curvature and friction coefficient, drag lifting/lowering
    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    d = sorted(res["dls"])
    axes[0, 0].plot(d, [res["dls"][x]["whole_well_friction_kN"] for x in d], "o-", label="this model")
    axes[0, 0].plot([1, 10], [125, 170], "ks", label="seed 000 (1 and 10 °/30 m)")
    axes[0, 0].set_xlabel("deflecting-section curvature (°/30 m)")
    axes[0, 0].set_ylabel("whole-well friction (kN)")
    m = sorted(res["mu"])
    axes[0, 1].plot(m, [res["mu"][x]["whole_well_friction_kN"] for x in m], "o-")
    axes[0, 1].set_xlabel("friction coefficient")
    axes[0, 1].set_ylabel("whole-well friction (kN)")
    for ax, key, xl in ((axes[1, 0], "trip_dls", "curvature (°/30 m)"), (axes[1, 1], "trip_mu", "friction coefficient")):
        xs = sorted(res[key])
        for model, style in (("fe_transient", "o-"), ("soft_string", "s--"), ("static_stiff_string", "^:")):
            if all(res[key][x][model] for x in xs):
                ax.plot(xs, [res[key][x][model]["lifting_drag_kN"] for x in xs], style, color="C0",
                        label=f"lifting, {model}")
                ax.plot(xs, [res[key][x][model]["lowering_drag_kN"] for x in xs], style, color="C3",
                        label=f"lowering, {model}")
        ax.set_xlabel(xl)
        ax.set_ylabel("drag (kN)")
    if 12 in res["trip_dls"]:
        axes[1, 0].plot([12, 12], [225, 283], "k*", ms=10, label="seed 000: 225 / 283 kN at 12 °/30 m")
    axes[1, 0].legend(fontsize=7)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    fig.suptitle("Friction vs curvature and friction coefficient; tripping drag (seed 000 Figs. 5–6)")
    save(fig, OUT / "fig5_6_friction_drag.png")


if __name__ == "__main__":
    main()

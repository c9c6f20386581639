"""Seed 000's "lifting vs lowering friction" under both readings, three models (issue 17).

    PYTHONPATH=src python examples/jinqian_511_7_h1/study_readings.py [--rates 12 3.9668] [--wob 30 50 70]
                                                                      [--no-transient] [--no-static]

Definitions (one per reading; H_ref is the hook load of the same string at rest off bottom,
the string's axial weight, since wall friction then has no axial part):

* lifting friction                        = H_pick-up − H_ref          (bit off bottom, hook moving up);
* lowering friction, reading 1 (free end) = H_ref − H_slack-off         (bit off bottom, hook moving down);
* lowering friction, reading 2 (eq. 11)   = H_ref − H_sliding − WOB     (bit on the rock, WOB at the bit,
  constant hook load at the top, the string lowered without rotation: the hook-load shortfall
  that the WOB does not explain), and the whole shortfall H_ref − H_sliding beside it.

Models: the soft string (``drillstring.tnd``, 1 m stations), the static stiff string
(``drillstring.fem.analysis.static_analysis``, the pick-up / slack-off / sliding load cases)
and the transient FE (``run_transient``): tripping out / in at 0.3 m/s from the off-bottom
state (reading 1, the runs of ``study_transient.py``), and for reading 2 a drilling run
without rotation at a constant hook load, the rock face moving down at 0.05 m/s, started in
steady sliding (``simulation.axial.start_sliding``: the static state of the transient model with
the wall friction of the string sliding at that speed, every node moving at it; the hook load
held is that state's, so the WOB is the target); the means over the second half of the run are
measured, and the friction is H_ref − H − WOB(mean), beside Σ of the wall friction. Friction
regularization 1e-4 m/s in these runs (the case's 0.01 m/s would mobilize only 27 % of μN at the
case's ROP of 2.8 mm/s), the case's rock dashpot (2e4 N·s/m). The rock dashpot's mean force over
the window, c (mean bit speed − ROP), is printed: steady sliding loads only the rock spring.

Before issue 17's fix these runs started from the static state at rest (no axial wall friction)
with the soft string's sliding hook load held: a step of 121–148 kN on the hook at t = 0. The
string fell until the friction was mobilized, the bit left the receding rock and hit it again
(WOB up to 257 kN), and at 12 °/30 m the vertical pipe, compressed to 230 kN (2.5× its steady
80 kN), buckled into the wall at the kick-off and the run stopped at 0.96 s; at 3.97 °/30 m a
1e6 N·s/m rock dashpot (50× the case's) was needed to settle it within 8 s (README.md).

Writes ``transient_study/readings.csv`` (``--csv``) and prints the table README.md quotes.
"""
from __future__ import annotations

import argparse
import csv
import json
import logging
import sys
import time
from pathlib import Path

import numpy as np
import xarray as xr

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "src"))
sys.path.insert(0, str(HERE))

from drillstring.case import load_case  # noqa: E402
from drillstring.errors import DrillstringError  # noqa: E402
from drillstring.fem.analysis import static_analysis  # noqa: E402
from drillstring.fem.build import fe_model  # noqa: E402
from drillstring.fem.stability import SPAN_EULER, element_length_limit  # noqa: E402
from drillstring.tnd import evaluate_case  # noqa: E402
from drillstring.tnd.loadcases import LoadCase  # noqa: E402
from drillstring.transient import postprocess as pp  # noqa: E402
from drillstring.transient import run_transient  # noqa: E402
from study_transient import MON, with_build_rate  # noqa: E402

OUT = HERE / "transient_study"
RUNS = HERE.parents[1] / "out" / "jinqian_readings"
PAPER = {"lifting_12": 225.0, "lowering_12": 283.0}   # seed 000 section 4.2, kN
V_REG = 1e-4   # m/s: the friction regularization speed of the on-bottom runs (see the docstring)
ROP = 0.05     # m/s: the rock face speed of the on-bottom runs (see the docstring)


def soft(case, wobs):
    r0 = evaluate_case(case)
    ref = r0["rotating_off_bottom"].hook_load
    out = {"ref": ref, "lift": r0["pick_up"].hook_load - ref, "low1": ref - r0["slack_off"].hook_load}
    for w in wobs:
        h = evaluate_case(case.replace(**{"operation.wob": f"{w} kN"}))["sliding"].hook_load
        out[f"hook_slide{w}"] = h
        out[f"low2_{w}"] = ref - h - w * 1e3
    return out


def buckling_mesh(case, wob):
    """The case with its compressed pipe meshed finer where sliding at ``wob`` (N) would put more
    compression on an element than 12 EI/L², the Euler load of a span held at both nodes (wall
    contact acts at nodes: no stable state exists on such a mesh, ``drillstring.fem.stability``),
    or None when no element does. Compression from the soft string; the zone runs from its
    neutral point to the bottom of the last such element, with the case's length there halved
    until the span load is twice the compression (the margin of ``element_length_limit``)."""
    model, _, _ = fe_model(case)
    res = evaluate_case(case.replace(**{"operation.wob": f"{wob / 1e3:g} kN"}))
    force = np.asarray(res["sliding"].force)
    T = np.interp(0.5 * (model.node_md[:-1] + model.node_md[1:]), res.md, force)
    EI = model.sec.E * model.sec.I
    over = np.flatnonzero(-T * model.L**2 > SPAN_EULER * EI)
    if not over.size:
        return None
    L = float(model.L[over].max())
    while np.any(L > element_length_limit(EI[over], -T[over])):
        L /= 2.0
    top = float(np.floor(np.asarray(res.md)[force < 0].min()))
    bottom = float(np.ceil(model.node_md[over[-1] + 1]))
    zones = [{"md_top": f"{z.md_top} m", "md_bottom": f"{z.md_bottom} m", "element_length": f"{z.element_length} m"}
             for z in case.mesh.zone] + [{"md_top": f"{top} m", "md_bottom": f"{bottom} m", "element_length": f"{L:.4g} m"}]
    logging.info("static: sliding at %.0f kN needs elements of %.4g m between %.0f and %.0f m MD (the case's "
                 "%.4g m carry up to %.3g × their span Euler load)", wob / 1e3, L, top, bottom,
                 float(model.L[over].max()), float(np.max(-T[over] * model.L[over]**2 / (SPAN_EULER * EI[over]))))
    return case.replace(**{"mesh.zone": zones})


def _static_hooks(case, lcs):
    out = {}
    for lc in lcs:    # one at a time: a case that does not converge leaves the others
        t0 = time.perf_counter()
        try:
            st = static_analysis(case, load_cases=[lc])
            out[lc.name] = float(st.hook_load[0])
            logging.info("static %s: %.2f kN (%d iterations, %.0f s, %d unknowns)", lc.name, out[lc.name] / 1e3,
                         int(st.iterations[0]), time.perf_counter() - t0, st.attrs["unknowns"])
        except DrillstringError as exc:
            logging.warning("static %s did not converge: %s", lc.name, exc)
    return out


def static(case, wobs):
    ref_lc = LoadCase("rotating_off_bottom", rpm=2 * np.pi)
    slide = {w: LoadCase(f"sliding{w}", wob=w * 1e3, hook_speed=-1.0) for w in wobs}
    fine = {w: buckling_mesh(case, w * 1e3) for w in wobs}
    out = _static_hooks(case, [ref_lc, LoadCase("pick_up", hook_speed=1.0), LoadCase("slack_off", hook_speed=-1.0)]
                        + [slide[w] for w in wobs if fine[w] is None])
    res = {}
    ref = out.get("rotating_off_bottom")
    if ref is not None:
        res["ref"] = ref
        if "pick_up" in out:
            res["lift"] = out["pick_up"] - ref
        if "slack_off" in out:
            res["low1"] = ref - out["slack_off"]
    for w in wobs:
        if fine[w] is None:
            if ref is not None and f"sliding{w}" in out:
                res[f"low2_{w}"] = ref - out[f"sliding{w}"] - w * 1e3
        else:      # on the refined mesh, with that mesh's H_ref
            o = _static_hooks(fine[w], [ref_lc, slide[w]])
            if len(o) == 2:
                res[f"low2_{w}"] = o["rotating_off_bottom"] - o[f"sliding{w}"] - w * 1e3
    return res


def transient(case, tag, wobs, duration):
    RUNS.mkdir(parents=True, exist_ok=True)
    base = {"duration": duration, "monitor": MON, "unbalance": None, "top_drive": {"rpm": 0.0},
            "output": {"profile_start": duration / 2, "snapshot_interval": "0.5 s"}}
    hl = {}
    for kind in ("off_bottom", "tripping_out", "tripping_in"):
        p = run_transient(case.replace(simulation=dict(base, run=kind)), RUNS / f"{tag}_{kind}.nc")
        with xr.open_dataset(p) as ds:
            hl[kind] = pp.mean_hook_load(ds, duration / 2)
    ref = hl["off_bottom"]
    res = {"ref": ref, "lift": hl["tripping_out"] - ref, "low1": ref - hl["tripping_in"]}
    for w in wobs:
        sim = dict(base, run="drilling", wob=f"{w} kN", axial={"top": "hook_load", "start_sliding": True},
                   bit={"rop": f"{ROP} m/s"}, friction_v_reg=f"{V_REG} m/s")
        t0 = time.perf_counter()
        # where the case's mesh has no stable sliding state (compression past 12 EI/L² of its
        # elements), the static model's refined mesh, with that mesh's own H_ref
        c_w, ref_w, suffix = buckling_mesh(case, w * 1e3), ref, ""
        try:
            if c_w is None:
                c_w = case
            else:
                suffix = "_fine"
                p = run_transient(c_w.replace(simulation=dict(base, run="off_bottom")),
                                  RUNS / f"{tag}_off_bottom_fine{w}.nc")
                with xr.open_dataset(p) as ds:
                    ref_w = pp.mean_hook_load(ds, duration / 2)
            p = run_transient(c_w.replace(simulation=sim), RUNS / f"{tag}_slide{w}{suffix}.nc")
        except DrillstringError as exc:   # e.g. a static sliding state that does not converge
            logging.warning("transient %s sliding %d kN stopped: %s", tag, w, exc)
            continue
        with xr.open_dataset(p) as ds:
            late = ds.sel(time=slice(duration / 2, None))
            wob = float(late["wob"].mean())
            h = pp.mean_hook_load(ds, duration / 2)
            c = json.loads(ds.attrs["simulation_json"])["bit"]["rock_damping"]
            res[f"low2_{w}"] = ref_w - h - wob
            res[f"nodes_{w}"] = int(ds.sizes["node"])
            res[f"wob_{w}"] = wob
            res[f"wob_range_{w}"] = float(late["wob"].max() - late["wob"].min())
            res[f"dashpot_{w}"] = c * float(late["bit_axial_velocity"].mean() - ROP)
            res[f"sumf_{w}"] = pp.whole_well_friction(ds)
        logging.info("transient %s sliding %d kN (%.0f s): WOB %.2f kN (range %.2f, rock dashpot mean %.3f kN), "
                     "friction %.1f kN (Σ wall %.1f kN)", tag, w, time.perf_counter() - t0, wob / 1e3,
                     res[f"wob_range_{w}"] / 1e3, res[f"dashpot_{w}"] / 1e3, res[f"low2_{w}"] / 1e3,
                     res[f"sumf_{w}"] / 1e3)
    return res


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rates", type=float, nargs="*", default=[12.0, 3.9668344], help="build rates, deg/30 m")
    ap.add_argument("--wob", type=int, nargs="*", default=[30, 50, 70], help="WOB of reading 2, kN")
    ap.add_argument("--duration", type=float, default=8.0, help="simulated time per transient run (s)")
    ap.add_argument("--no-transient", action="store_true")
    ap.add_argument("--no-static", action="store_true")
    ap.add_argument("--csv", default="readings.csv", help="file name in transient_study/")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    for name in ("drillstring", "pint"):
        logging.getLogger(name).setLevel(logging.WARNING)
    base = load_case(HERE / "case.toml")
    rows = []
    for rate in args.rates:
        case = with_build_rate(base, rate)
        tag = f"dls{rate:g}"
        models = {"soft string": soft(case, args.wob)}
        if not args.no_static:
            models["static FE"] = static(case, args.wob)
        if not args.no_transient:
            models["transient FE"] = transient(case, tag, args.wob, args.duration)
        for model, r in models.items():
            row = {"build_deg_per_30m": round(rate, 3), "model": model,
                   "lifting_kN": r.get("lift", np.nan) / 1e3, "lowering_free_end_kN": r.get("low1", np.nan) / 1e3}
            for w in args.wob:
                row[f"lowering_on_bottom_{w}kN_kN"] = r.get(f"low2_{w}", np.nan) / 1e3
                # H_ref − H: the friction plus the WOB the run carries (the target WOB in the static models)
                row[f"shortfall_on_bottom_{w}kN_kN"] = ((r[f"low2_{w}"] + r.get(f"wob_{w}", w * 1e3)) / 1e3
                                                       if f"low2_{w}" in r else np.nan)
                if f"wob_{w}" in r:
                    row[f"wob_settled_{w}kN_kN"] = r[f"wob_{w}"] / 1e3
                    row[f"wob_range_{w}kN_kN"] = r[f"wob_range_{w}"] / 1e3          # max − min over the window
                    row[f"rock_dashpot_mean_{w}kN_kN"] = r[f"dashpot_{w}"] / 1e3    # c (mean bit speed − ROP)
                    row[f"sum_wall_friction_{w}kN_kN"] = r[f"sumf_{w}"] / 1e3
                    row[f"nodes_{w}kN"] = r[f"nodes_{w}"]    # 420: the case's mesh; more: buckling_mesh's
            rows.append(row)
    OUT.mkdir(parents=True, exist_ok=True)
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with (OUT / args.csv).open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
    wl = args.wob
    print("lifting / lowering friction (kN); reading 1: bit off bottom, free end; reading 2: bit on bottom "
          "(eq. 11), friction = H_ref − H − WOB [whole shortfall H_ref − H]")
    print(f"{'build':>7} {'model':14} {'lifting':>8} {'low. r1':>8} " + " ".join(f"{'r2 @' + str(x) + ' kN':>16}" for x in wl))
    for r in rows:
        cells = " ".join(f"{r[f'lowering_on_bottom_{x}kN_kN']:7.1f} [{r[f'shortfall_on_bottom_{x}kN_kN']:6.1f}]" for x in wl)
        print(f"{r['build_deg_per_30m']:7.3g} {r['model']:14} {r['lifting_kN']:8.1f} {r['lowering_free_end_kN']:8.1f} {cells}")
    print(f"{12:7d} {'seed 000':14} {PAPER['lifting_12']:8.1f} {PAPER['lowering_12']:8.1f}   (reading not stated)")
    print(f"wrote {OUT / args.csv}")


if __name__ == "__main__":
    main()

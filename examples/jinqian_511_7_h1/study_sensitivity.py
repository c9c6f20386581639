"""Which modelling assumption drives which of seed 000's magnitudes (issue 17, "Magnitudes").

    PYTHONPATH=src python examples/jinqian_511_7_h1/study_sensitivity.py [--duration 2] [--only base60 ub0_60 ...]

Short whole-well drilling runs of the Jinqian case (from the static state, seed 000's 1.5 ms
step), each changing ONE assumption of the bundled case against the base (2 mm unbalance on
every element, Rayleigh β = 2e-4 s, wall-friction regularization speed 0.01 m/s, 30 kN,
60 r/min):

* ``base30`` … ``base60`` the RPM trend of the base;
* ``ub0`` no unbalance, ``ub6`` 6 mm (30–60 r/min), ``ub12.7`` 12.7 mm (seed 001's BHA value) on every element;
* ``beta2e-5`` ten times less stiffness-proportional damping;
* ``vreg1e-3`` ten times smaller friction regularization speed;
* ``wob10`` / ``wob70`` the WOB trend, with and without unbalance.

Each run appends one JSON line to ``transient_study/sensitivity.jsonl`` (kept between calls, so
the design can be run piecewise; a name already there is skipped unless ``--force``) and the
whole file is rewritten as ``transient_study/sensitivity.csv``. Per run: whole-well friction
(Σ of the time-mean wall friction force per node), and at each monitor node the fluctuation
(max − min) of the node's wall friction torque and of the string's internal torque, the range
of lateral motion √(Δv² + Δw²), the largest |v| and radial displacement, the fractions of forward/backward whirl and the share of the
twelve 30° sectors of the hole the node visits (12/12: circular whirl round the hole).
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

from drillstring.case import load_case  # noqa: E402
from drillstring.transient import postprocess as pp  # noqa: E402
from drillstring.transient import run_transient  # noqa: E402

OUT = HERE / "transient_study"
RUNS = HERE.parents[1] / "out" / "jinqian_sensitivity"   # the netCDF files (git-ignored)
MON = {"md": [1360, 1730, 1900, 2330, 2690]}   # seed 000 nodes 160, 220, 280, 320, 380 (+ stabilizer)

BASE = {"unbalance": "2 mm", "damping": {"alpha": 0.0, "beta": 2e-4}, "friction_v_reg": "0.01 m/s",
        "wob": "30 kN", "rpm": "60 rpm"}
#: name -> the changes against BASE (one assumption at a time)
DESIGN = {
    "base60": {}, "base30": {"rpm": "30 rpm"}, "base40": {"rpm": "40 rpm"}, "base50": {"rpm": "50 rpm"},
    "ub0_60": {"unbalance": "0 mm"}, "ub0_30": {"unbalance": "0 mm", "rpm": "30 rpm"},
    "beta2e-5_60": {"damping": {"alpha": 0.0, "beta": 2e-5}},
    "beta2e-5_30": {"damping": {"alpha": 0.0, "beta": 2e-5}, "rpm": "30 rpm"},
    "vreg1e-3_60": {"friction_v_reg": "0.001 m/s"},
    "wob10_60": {"wob": "10 kN"}, "wob70_60": {"wob": "70 kN"},
    "wob10_ub0_60": {"wob": "10 kN", "unbalance": "0 mm"}, "wob70_ub0_60": {"wob": "70 kN", "unbalance": "0 mm"},
    "ub12.7_60": {"unbalance": "12.7 mm"}, "ub12.7_30": {"unbalance": "12.7 mm", "rpm": "30 rpm"},
    "vreg1e-3_30": {"friction_v_reg": "0.001 m/s", "rpm": "30 rpm"},
    # the eccentricity that brings the string's torque fluctuation to seed 000's Fig. 8 level
    "ub6_30": {"unbalance": "6 mm", "rpm": "30 rpm"}, "ub6_40": {"unbalance": "6 mm", "rpm": "40 rpm"},
    "ub6_50": {"unbalance": "6 mm", "rpm": "50 rpm"}, "ub6_60": {"unbalance": "6 mm"},
}


def simulation(changes: dict, duration: float) -> dict:
    p = dict(BASE, **changes)
    return {"run": "drilling", "duration": duration, "dt": "1.5 ms", "unbalance": p["unbalance"],
            "friction_v_reg": p["friction_v_reg"], "wob": p["wob"], "damping": p["damping"],
            "top_drive": {"model": "imposed", "rpm": p["rpm"], "ramp_time": "0 s"},
            "monitor": MON, "output": {"profile_start": duration / 3, "snapshot_interval": "0.5 s"}}


def sectors_visited(v, w, n: int = 12) -> float:
    """Share of the n equal angular sectors round the hole axis that (v, w) passes through."""
    ang = np.mod(np.arctan2(w, v), 2 * np.pi)
    return float(np.unique(np.floor(ang / (2 * np.pi / n)).astype(int)).size / n)


def measure(ds: xr.Dataset, t_from: float) -> dict:
    d = ds.isel(time=np.nonzero(ds["time"].values >= t_from)[0])
    lm = pp.lateral_motion(ds, t_from)
    ft = pp.friction_torque_at_monitors(ds, t_from)
    wh = pp.whirl(ds, t_from)
    row = {"whole_well_friction_kN": pp.whole_well_friction(ds) / 1e3,
           "surface_torque_mean_kNm": float(d["surface_torque"].mean()) / 1e3,
           "surface_torque_range_kNm": float(d["surface_torque"].max() - d["surface_torque"].min()) / 1e3,
           "wob_mean_kN": float(d["wob"].mean()) / 1e3}
    for j, lab in enumerate(pp.monitor_labels(ds)):
        key = lab.replace("MD ", "").replace(" m", "m").replace(" ", "_")
        tq = d["torque"].values[:, j]
        row[f"lat_range_mm@{key}"] = float(np.hypot(lm["v_range"][j], lm["w_range"][j])) * 1e3
        row[f"v_absmax_mm@{key}"] = float(np.abs(d["v"].values[:, j]).max()) * 1e3
        row[f"radial_max_mm@{key}"] = float(lm["radial_max"][j]) * 1e3
        row[f"Tf_range_Nm@{key}"] = float(ft["range"][j])
        row[f"Tf_mean_Nm@{key}"] = float(ft["mean"][j])
        row[f"T_internal_range_Nm@{key}"] = float(tq.max() - tq.min())
        row[f"contact_frac@{key}"] = float(lm["contact_fraction"][j])
        row[f"fwd_whirl@{key}"] = float(wh["forward_fraction"][j])
        row[f"bwd_whirl@{key}"] = float(wh["backward_fraction"][j])
        row[f"sectors@{key}"] = sectors_visited(d["v"].values[:, j], d["w"].values[:, j])
    return row


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=3.0, help="simulated time per run (s)")
    ap.add_argument("--only", nargs="*", default=None, help="names from DESIGN (default: all)")
    ap.add_argument("--force", action="store_true", help="rerun names already in the JSON lines")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    for name in ("drillstring", "pint"):
        logging.getLogger(name).setLevel(logging.WARNING)
    RUNS.mkdir(parents=True, exist_ok=True)
    OUT.mkdir(parents=True, exist_ok=True)
    jl = OUT / "sensitivity.jsonl"
    done = {json.loads(x)["run"] for x in jl.read_text().splitlines() if x.strip()} if jl.exists() else set()
    base = load_case(HERE / "case.toml")
    for name in (args.only or list(DESIGN)):
        if name in done and not args.force:
            continue
        sim = simulation(DESIGN[name], args.duration)
        path = RUNS / f"{name}.nc"
        t0 = time.perf_counter()
        run_transient(base.replace(simulation=sim), path)
        wall = time.perf_counter() - t0
        with xr.open_dataset(path) as ds:
            row = {"run": name, "duration_s": args.duration, "wall_s": round(wall, 1),
                   **{k: (v if not isinstance(v, dict) else json.dumps(v)) for k, v in dict(BASE, **DESIGN[name]).items()},
                   **measure(ds, args.duration / 3)}
        with jl.open("a") as fh:
            fh.write(json.dumps(row) + "\n")
        logging.info("%s: %.0f s wall, friction %.1f kN", name, wall, row["whole_well_friction_kN"])
    rows = [json.loads(x) for x in jl.read_text().splitlines() if x.strip()] if jl.exists() else []
    if rows:
        keys = list(dict.fromkeys(k for r in rows for k in r))
        with (OUT / "sensitivity.csv").open("w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=keys)
            w.writeheader()
            for r in rows:
                w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
        logging.info("wrote %s", OUT / "sensitivity.csv")


if __name__ == "__main__":
    main()

"""Seed 003's studies in the coupled riser-string model, shortened: C3.2 (60 rpm at 12/16/20/30 t)
and C3.3 (8 t at 40/60/80/100 rpm), and the orbits of C3.1/C3.6 from the base case.

    python examples/deepwater_riser/study_riser.py [--duration S] [--out DIR]

Each case runs ``--duration`` seconds (default 3 s; the paper runs 30 s, at the coupled model's
real-time factor of about 0.04 on one core that is ~12 min a case) and reports the largest
string-riser and BHA-hole contact forces, the impacts per metre on the riser and the hole, the
riser's displacement envelope, the bit-speed spread and the coupling iterations; the table goes
to ``study_riser.csv``, the figures of the base case to ``base/``.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import xarray as xr

from drillstring.case import load_case
from drillstring.riser.coupled import prepare_coupled
from drillstring.riser.figures import _clearance, coupled_figures
from drillstring.transient import run_transient

HERE = Path(__file__).resolve().parent
TONNE_F = 9.80665e3


def run_one(case, out: Path, duration: float) -> dict:
    prep, obs = prepare_coupled(case, duration=duration)
    t0 = time.perf_counter()
    path = run_transient(case, out, prepared=prep, observers=obs)
    wall = time.perf_counter() - t0
    ds = xr.open_dataset(path)
    nmd = ds["node_md"].values
    L = float(ds.attrs["riser_length_m"])
    hole = (nmd >= L) & (_clearance(ds, nmd) > 1e-3)     # the bit runs at the hole's size: not an impact site
    bha = hole & (nmd > nmd[-1] - 150.0)
    it = np.asarray(obs[0].solver.iterations)
    spin = ds["bit_spin"].values * 30 / np.pi
    row = {"wob_t": case.operation.wob / TONNE_F, "rpm": case.operation.rpm * 30 / np.pi,
           "riser_force_max_kN": float(ds["riser_contact_force_max"].max()) / 1e3,
           "hole_force_max_kN": float(ds["contact_force_max"].values[hole].max()) / 1e3,
           "bha_force_max_kN": float(ds["contact_force_max"].values[bha].max()) / 1e3,
           "riser_impacts_per_m": float(ds["riser_impacts_per_m"].mean()),
           "hole_impacts_per_m": float(ds["impacts_per_m"].values[hole].mean()),
           "riser_envelope_m": float(ds["riser_envelope"].max()),
           "bit_rpm_p5": float(np.percentile(spin, 5)), "bit_rpm_p95": float(np.percentile(spin, 95)),
           "coupling_iterations_mean": float(it.mean()), "coupling_iterations_max": int(it.max()),
           "rtf": duration / wall}
    ds.close()
    return row


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=3.0)
    ap.add_argument("--out", type=Path, default=Path("out/deepwater_riser_study"))
    ap.add_argument("--only", choices=("base", "wob", "rpm", "all"), default="all")
    a = ap.parse_args()
    base = load_case(HERE / "case.toml")
    cases = []
    if a.only in ("base", "all"):
        cases.append(("base", base))
    if a.only in ("wob", "all"):
        cases += [(f"wob{w}", base.replace(**{"operation.wob": w * TONNE_F})) for w in (12, 16, 20, 30)]
    if a.only in ("rpm", "all"):
        cases += [(f"rpm{r}", base.replace(**{"operation.wob": 8 * TONNE_F, "operation.rpm": r * np.pi / 30}))
                  for r in (40, 60, 80, 100)]
    rows = []
    for name, case in cases:
        out = a.out / name / "run.nc"
        row = {"case": name, **run_one(case, out, a.duration)}
        rows.append(row)
        print(json.dumps(row), flush=True)
        if name == "base":
            with xr.open_dataset(out) as ds:
                coupled_figures(ds, a.out / "base", base.name)
    import csv
    a.out.mkdir(parents=True, exist_ok=True)
    with (a.out / "study_riser.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()

"""Seed 003's operating-parameter grid on the deep-water riser case: WOB 4–24 t × 40–120 rpm (30 cases).

Hai, He & Xue (Machines 2024) §3.3 / Fig. 13 run 30 transient simulations, WOB 4, 8, 12, 16, 20,
24 t × rotary speed 40, 60, 80, 100, 120 rpm, and read the BHA–wellbore impact force off each
to pick a WOB × rpm combination for smooth drilling. This script runs the same grid with
``drillstring.sweep`` (a local Dask cluster, one process per core) on ``case.toml`` as it is,
then draws the operating-window maps (``drillstring map``) and prints the impact-force table
beside the paper's trends (the BHA's impact force rises with rpm; WOB has a weak effect).

    python examples/deepwater_riser/study_grid.py                     # 30 cases x 2 s simulated
    python examples/deepwater_riser/study_grid.py --duration 30       # the paper's 30 s per case
    python examples/deepwater_riser/study_grid.py --unbalance "2 mm"  # a mass eccentricity on every element
    python examples/deepwater_riser/study_grid.py --resume            # continue an interrupted study

The case's ``[sea]`` and ``[riser]`` tables make each run the string inside the moving riser
(as ``drillstring run`` does). ``--unbalance`` is not in the paper: it adds a mass eccentricity
(``simulation.unbalance``), a second excitation to compare with. See GRID.md for the figures
measured and what they do and do not show.
"""
from __future__ import annotations

import argparse
import importlib
import logging
import math
import time
from pathlib import Path

import numpy as np

from drillstring.case import load_case
from drillstring.sweep import run_sweep
from drillstring.sweep.dataset import display_values
from drillstring.sweep.grid import apply_values
from drillstring.sweep.maps import default_limits, plot_maps, safe_window

HERE = Path(__file__).resolve().parent
#: The paper's grid (§3.3): 6 WOB values x 5 rotary speeds.
GRID = ["operation.wob=4t:24t:6", "operation.rpm=40rpm:120rpm:5"]
QUICK = ["operation.wob=4t,24t", "operation.rpm=40rpm,120rpm"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=2.0, help="simulated seconds per case (paper: 30)")
    ap.add_argument("--unbalance", default=None, help="simulation.unbalance for every element, e.g. '2 mm'")
    ap.add_argument("--workers", type=int, default=None, help="local worker processes (default: one per core)")
    ap.add_argument("--scheduler", default=None, help="address of a running dask scheduler")
    ap.add_argument("-o", "--out", type=Path, default=None, help="sweep directory")
    ap.add_argument("--resume", action="store_true", help="keep the finished cases in --out")
    ap.add_argument("--quick", action="store_true", help="the four corners only (a smoke run)")
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING)
    importlib.import_module("distributed")   # its import sets its loggers' levels: quieten them after it
    logging.getLogger("distributed").setLevel(logging.ERROR)

    case = load_case(HERE / "case.toml")
    tag = f"{args.duration:g}s" + (f"_unb{args.unbalance.replace(' ', '')}" if args.unbalance else "")
    if args.unbalance:
        case = apply_values(case, {"simulation.unbalance": args.unbalance})
    out = args.out or Path("out") / "deepwater_riser" / f"study_grid_{tag}{'_quick' if args.quick else ''}"
    t0 = time.perf_counter()

    def progress(done, total, rec):
        if rec is not None:
            el = time.perf_counter() - t0
            print(f"  {done}/{total} {rec['changes']} {rec['status']} ({rec.get('wall_time_s', 0):.1f} s on its "
                  f"worker; {el:.0f} s elapsed)", flush=True)

    ds = run_sweep(case, QUICK if args.quick else GRID, "run", out=out, resume=args.resume,
                   options={"duration": args.duration}, workers=args.workers, scheduler=args.scheduler,
                   progress=progress)
    wall = time.perf_counter() - t0
    wob = display_values(ds, "operation.wob")
    rpm = display_values(ds, "operation.rpm")
    print(f"\n{ds.attrs['cases_ok']} ok, {ds.attrs['cases_failed']} failed in {wall:.0f} s wall "
          f"({args.duration:g} s simulated per case; sweep directory {out})")
    for metric, scale, unit in (("bha_impact_force_max_N", 1e-3, "kN"), ("impact_force_max_N", 1e-3, "kN"),
                                ("riser_impact_force_max_N", 1e-3, "kN"), ("stick_slip_severity", 1.0, ""),
                                ("lateral_acc_max_g", 1.0, "g"), ("whirl_direction", 1.0, "")):
        if not np.isfinite(ds[metric].values).any():
            continue
        v = ds[metric].values * scale
        print(f"\n{metric} ({unit or '1'}); rows WOB (t), columns rpm")
        print("   WOB " + "".join(f"{r:>10.0f}" for r in rpm))
        for i, w in enumerate(wob):
            print(f"{w:6.0f} " + "".join(f"{x:10.4g}" for x in v[i]))
    f = ds["bha_impact_force_max_N"].values
    if np.isfinite(f).all() and f.shape[1] > 1:
        # the paper's trend: impact force rises with rpm; WOB matters less
        d_rpm = np.nanmean(f[:, -1] - f[:, 0])
        d_wob = np.nanmean(f[-1, :] - f[0, :])
        print(f"\nmean change of the BHA impact force, {rpm[0]:g} -> {rpm[-1]:g} rpm: {d_rpm / 1e3:+.3g} kN; "
              f"{wob[0]:g} -> {wob[-1]:g} t: {d_wob / 1e3:+.3g} kN")
    limits = default_limits(list(ds.data_vars))
    inside, _ = safe_window(ds, limits)
    wanted = ("bha_impact_force_max_N", "impact_force_max_N", "riser_impact_force_max_N", "stick_slip_severity", "lateral_acc_max_g", "lateral_acc_mean_g",
              "whirl_direction", "whirl_frequency_Hz", "surface_torque_mean_N_m", "stress_eq_max_Pa")
    varies = lambda m: np.isfinite(ds[m].values).any() and np.nanmax(ds[m].values) > np.nanmin(ds[m].values)  # noqa: E731
    flat = [m for m in wanted if not varies(m)]
    if flat:
        print(f"\nthe same in every case (no map drawn): {', '.join(flat)}")
    paths = plot_maps(ds, out / "maps", limits, metrics=[m for m in wanted if varies(m)])
    print(f"\n{int(inside.sum())} of {inside.size} cases inside the default safe window "
          f"({'; '.join(lim.label for lim in limits)}); figures: {', '.join(p.name for p in paths)} in {out / 'maps'}")
    per_case = np.nanmean(ds["wall_time_s"].values)
    print(f"mean wall time per case on its worker: {per_case:.1f} s "
          f"({args.duration / per_case if per_case > 0 and math.isfinite(per_case) else float('nan'):.3f}x real time "
          "including the model's preparation)")


if __name__ == "__main__":
    main()

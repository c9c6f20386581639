"""Why reading 2 (sliding on bottom at a held hook load) stopped at 12 °/30 m, measured (issue 17).

    PYTHONPATH=src python examples/jinqian_511_7_h1/study_reading2_start.py [--only rest rest_dt4 rest_fine steady]

Four runs of the whole well at 12 °/30 m, 30 kN WOB, no rotation, the rock face moving down at
0.05 m/s, friction regularization 1e-4 m/s, the case's rock dashpot:

* ``rest``: the start the study used before: the static state at rest (no axial wall friction)
  with the soft string's sliding hook load (236.6 kN) held from t = 0;
* ``rest_dt4``: the same at dt/4 (0.375 ms): is it the time step (or the contact stiffness at
  an impact)?
* ``rest_fine``: the same with 2 m elements over 900–1600 m MD: is it the mesh?
* ``steady``: the fix, ``simulation.axial.start_sliding`` (the static state sliding at the ROP,
  its own hook load held).

Prints, per run, where it stopped (if it did) and the extremes over the run at the nodes around
the kick-off (1394–1412 m) and at 1360 m: the compression, the radial position (the clearance
there is ≈ 14.3 mm) and the wall force, and the WOB. README.md quotes them. About 2 min CPU.
"""
from __future__ import annotations

import argparse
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
from drillstring.tnd import evaluate_case  # noqa: E402
from drillstring.transient import run_transient  # noqa: E402
from study_transient import with_build_rate  # noqa: E402

RUNS = HERE.parents[1] / "out" / "jinqian_reading2_start"
MON = [1360, 1394, 1400, 1406, 1412]      # MD (m): the vertical pipe above and the nodes at the kick-off
DURATION = 1.3                            # s: past the stop at ≈ 0.96 s


def runs(case, hook_soft):
    base = {"run": "drilling", "duration": DURATION, "wob": "30 kN", "unbalance": None, "top_drive": {"rpm": 0.0},
            "monitor": {"md": MON}, "bit": {"rop": "0.05 m/s"}, "friction_v_reg": "1e-4 m/s",
            "output": {"profile_start": DURATION / 2, "snapshot_interval": "0.1 s"}}
    rest = dict(base, axial={"top": "hook_load", "hook_load": hook_soft})
    fine = case.replace(**{"mesh.zone": [{"md_top": "0 m", "md_bottom": "900 m", "element_length": "8.5 m"},
                                         {"md_top": "900 m", "md_bottom": "1600 m", "element_length": "2 m"}]})
    return {"rest": (case, rest), "rest_dt4": (case, dict(rest, dt="0.375 ms")), "rest_fine": (fine, rest),
            "steady": (case, dict(base, axial={"top": "hook_load", "start_sliding": True}))}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", default=None, help="run names (default: all four)")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    for name in ("drillstring", "pint"):
        logging.getLogger(name).setLevel(logging.ERROR)
    case = with_build_rate(load_case(HERE / "case.toml"), 12.0)
    hook_soft = float(evaluate_case(case.replace(**{"operation.wob": "30 kN"}))["sliding"].hook_load)
    RUNS.mkdir(parents=True, exist_ok=True)
    print(f"soft string sliding hook load at 30 kN: {hook_soft / 1e3:.1f} kN")
    print(f"{'run':10} {'stopped':>9} {'static H':>9} {'max compr.':>11} {'max radial':>11} {'max wall F':>11} "
          f"{'WOB range':>13}   (kN, mm; nodes at {MON[0]}–{MON[-1]} m)")
    for name, (c, sim) in runs(case, hook_soft).items():
        if args.only and name not in args.only:
            continue
        out = RUNS / f"{name}.nc"
        t0 = time.process_time()
        stopped = "—"
        try:
            run_transient(c.replace(simulation=sim), out)
        except DrillstringError as exc:
            msg = str(exc)
            stopped = msg.split("run stopped at t = ")[1].split(":")[0] if "run stopped at t = " in msg else "error"
            logging.warning("%s: %s", name, msg)
        with xr.open_dataset(out) as ds:
            hs = json.loads(ds.attrs["prepare_json"])["hook_load_static"]
            P = -ds["axial_force"].values.min() / 1e3
            r = ds["radial"].values.max() * 1e3
            fc = ds["contact_force"].values.max() / 1e3
            w = ds["wob"].values / 1e3
        print(f"{name:10} {stopped:>9} {hs / 1e3:9.1f} {P:11.1f} {r:11.1f} {fc:11.1f} {w.min():6.1f}–{w.max():6.1f}"
              f"   ({time.process_time() - t0:.0f} s CPU)")


if __name__ == "__main__":
    main()

"""Benchmark of the soft-string torque and drag on the Jinqian 511-7-H1 case.

    PYTHONPATH=src python benchmarks/bench_tnd.py [--spacing 30]

Prints the cost of one full T&D evaluation in a warm process (``evaluate_case``: the case's
stations, built once per case and spacing, and six load cases in one compiled call), of the six
load cases on prebuilt stations, of building the stations, and of a broomstick chart of 100 bit
depths x 4 friction coefficients (four load cases each); then, in a fresh interpreter, what the
first evaluation of a process costs (numba's start-up and the kernels' cache load). Timings are
best and median of ``--repeat`` runs; on a shared machine compare them within one run.
"""
from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from drillstring.case import load_case
from drillstring.tnd import broomstick_case, evaluate, evaluate_case
from drillstring.tnd.adapter import case_load_cases, case_stations

CASE = Path(__file__).resolve().parents[1] / "examples" / "jinqian_511_7_h1" / "case.toml"


def timeit(fn, repeat: int) -> tuple[float, float]:
    fn()  # warm-up: JIT / cache
    t = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return min(t), statistics.median(t)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--spacing", type=float, default=30.0, help="station spacing (m)")
    ap.add_argument("--repeat", type=int, default=200)
    args = ap.parse_args()
    case = load_case(CASE)
    model = case_stations(case, spacing=args.spacing)
    cases = case_load_cases(case)
    print(f"Jinqian 511-7-H1: {model.md.size} stations ({args.spacing:g} m), {len(cases)} load cases")
    best, med = timeit(lambda: evaluate_case(case, spacing=args.spacing), args.repeat)
    print(f"evaluate_case, warm (cached stations + 6 load cases): best {best * 1e3:.3f} ms, median {med * 1e3:.3f} ms")
    best, med = timeit(lambda: evaluate(model, cases), args.repeat)
    print(f"6 load cases on prebuilt stations:                    best {best * 1e3:.3f} ms, median {med * 1e3:.3f} ms"
          f"  ({best / len(cases) * 1e6 / model.md.size * 1e3:.1f} ns per station per load case)")
    best, med = timeit(lambda: evaluate(case_stations(case, spacing=args.spacing), cases), max(3, args.repeat // 10))
    print(f"stations built anew + 6 load cases (no cache):         best {best * 1e3:.3f} ms, median {med * 1e3:.3f} ms")
    depths = np.linspace(400.0, case.td, 100)
    best, med = timeit(lambda: broomstick_case(case, bit_depths=depths, frictions=(0.15, 0.25, 0.35, 0.5),
                                               spacing=args.spacing), max(3, args.repeat // 5))
    print(f"broomstick 100 depths x 4 frictions x 4 cases:         best {best:.3f} s, median {med:.3f} s")
    first = ("import time; from drillstring.case import load_case; from drillstring.tnd import evaluate_case; "
             f"c = load_case({str(CASE)!r}); t = time.perf_counter(); evaluate_case(c, spacing={args.spacing!r}); "
             "t1 = time.perf_counter(); import numba, numba.core.registry; print(t1 - t)")
    runs = sorted(float(subprocess.run([sys.executable, "-c", first], capture_output=True, text=True,
                                       check=True).stdout) for _ in range(3))
    print(f"first evaluation in a fresh process (numba start-up, cache load): median of 3 {runs[1]:.3f} s")


if __name__ == "__main__":
    main()

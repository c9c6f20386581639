"""Benchmark of the soft-string torque and drag on the Jinqian 511-7-H1 case.

    PYTHONPATH=src python benchmarks/bench_tnd.py [--spacing 1.0]

Prints the cost of one full T&D evaluation (stations from the case + six load cases), of the
six load cases on prebuilt stations, and of a broomstick chart of 100 bit depths x 4 friction
coefficients (four load cases each). The first call (numba compilation / cache load) is not timed.
"""
from __future__ import annotations

import argparse
import statistics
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
    ap.add_argument("--spacing", type=float, default=1.0, help="station spacing (m)")
    ap.add_argument("--repeat", type=int, default=20)
    args = ap.parse_args()
    case = load_case(CASE)
    model = case_stations(case, spacing=args.spacing)
    cases = case_load_cases(case)
    print(f"Jinqian 511-7-H1: {model.md.size} stations ({args.spacing:g} m), {len(cases)} load cases")
    best, med = timeit(lambda: evaluate_case(case, spacing=args.spacing), args.repeat)
    print(f"full evaluation (case -> stations -> 6 load cases): best {best * 1e3:.2f} ms, median {med * 1e3:.2f} ms")
    best, med = timeit(lambda: evaluate(model, cases), args.repeat)
    print(f"6 load cases on prebuilt stations:                 best {best * 1e3:.2f} ms, median {med * 1e3:.2f} ms"
          f"  ({best / len(cases) * 1e6 / model.md.size * 1e3:.1f} ns per station per load case)")
    depths = np.linspace(400.0, case.td, 100)
    best, med = timeit(lambda: broomstick_case(case, bit_depths=depths, frictions=(0.15, 0.25, 0.35, 0.5),
                                               spacing=args.spacing), max(3, args.repeat // 5))
    print(f"broomstick 100 depths x 4 frictions x 4 cases:      best {best:.3f} s, median {med:.3f} s")


if __name__ == "__main__":
    main()

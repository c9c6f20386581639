"""Benchmark of the lumped 8-DOF model (seed 001): wall time of a 20 s base-case simulation.

    PYTHONPATH=src python benchmarks/bench_lumped.py [--t-end 20] [--repeat 3]

Prints the compile/warm-up time, the best wall time of ``repeat`` runs, the real-time factor
(simulated seconds per wall second), steps and cost per step, for the base case (40 kN) and
the heaviest WOB of the study (100 kN, more sticking, so smaller stable steps).
"""
from __future__ import annotations

import argparse
import time

from drillstring.lumped import LumpedParameters, run_lumped


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    t0 = time.perf_counter()
    run_lumped(LumpedParameters(), 0.05)
    print(f"warm-up (numba compile or cache load): {time.perf_counter() - t0:.2f} s")
    for wob in ("40 kN", "100 kN"):
        best = None
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            ds = run_lumped(LumpedParameters(wob=wob), args.t_end)
            wall = time.perf_counter() - t0
            best = wall if best is None or wall < best else best
        steps = ds.attrs["solver_steps_accepted"] + ds.attrs["solver_steps_rejected"]
        print(f"WOB {wob:>6}: {args.t_end:g} s simulated in {best:.2f} s wall "
              f"(real-time factor {args.t_end / best:.1f}), {steps} steps, "
              f"{1e6 * ds.attrs['wall_time_s'] / steps:.2f} us/step (integration only)")


if __name__ == "__main__":
    main()

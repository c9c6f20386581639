"""Benchmark of the transient FE run: the Jinqian 511-7-H1 case (seed 000), dt = 1.5 ms.

    PYTHONPATH=src python benchmarks/bench_transient.py [--duration 10] [--no-profile] [--repeat 3]

Prints the mesh size, the time to prepare (mesh + static equilibrium), the real-time factor
(simulated seconds per wall second) of the whole ``run_transient`` call (results file created,
written and closed) and of its time-stepping loop alone, the cost per step and per Newton
iteration, the share of the model's residual / tangent evaluations, and a cProfile summary of
where the time goes. Runs on one core (set OMP/MKL/OPENBLAS threads to 1 before numpy loads).
``--repeat N`` runs N times and reports each and the best: shared machines are noisy (±10 %
from run to run here), and the best run is the one least disturbed.
"""
from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import cProfile  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import pstats  # noqa: E402
import resource  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import xarray as xr  # noqa: E402

from drillstring.case import load_case  # noqa: E402
from drillstring.transient import prepare, run_transient  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "examples" / "jinqian_511_7_h1" / "case.toml"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=10.0, help="simulated time (s)")
    ap.add_argument("--dt", type=float, default=1.5e-3)
    ap.add_argument("--no-profile", action="store_true")
    ap.add_argument("--repeat", type=int, default=1, help="runs (without the profiler after the first)")
    args = ap.parse_args()
    best = None
    for k in range(max(1, args.repeat)):
        res = run_once(args, profile=not args.no_profile and k == 0, verbose=k == 0)
        print(f"run {k + 1}: real-time factor {res[0]:.2f}x ({res[1]:.2f}x in the stepping loop), "
              f"{res[2] * 1e3:.3f} ms per step")
        best = res if best is None or res[0] > best[0] else best
    if args.repeat > 1:
        print(f"best of {args.repeat}: real-time factor {best[0]:.2f}x ({best[1]:.2f}x in the stepping loop), "
              f"{best[2] * 1e3:.3f} ms per step")


def run_once(args, profile, verbose):
    """One benchmark run; returns (real-time factor, loop real-time factor, wall s per step)."""
    sim = {"run": "drilling", "duration": args.duration, "dt": args.dt, "unbalance": "2 mm",
           "monitor": {"md": [1360, 1730, 1900, 2330, 2690]}, "output": {"snapshot_interval": "0.5 s"}}
    case = load_case(CASE).replace(simulation=sim)
    t0 = time.perf_counter()
    prep = prepare(case)
    t_prep = time.perf_counter() - t0
    if verbose:
        print(f"case: {case.name}; {prep.model.n_nodes} nodes, {prep.model.n_elements} elements, "
              f"{prep.model.n} unknowns; dt = {args.dt * 1e3:g} ms, {args.duration:g} s simulated")
        print(f"prepare (mesh, static equilibrium, models): {t_prep:.2f} s")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench.nc"
        prof = cProfile.Profile()
        rss = []     # peak resident memory (MiB) as the run goes: flat if nothing accumulates

        def progress(info):
            rss.append((info["t"], resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024))

        t0 = time.perf_counter()
        if not profile:
            run_transient(case, out, prepared=prep, progress=progress)
        else:
            prof.enable()
            run_transient(case, out, prepared=prep, progress=progress)
            prof.disable()
        wall = time.perf_counter() - t0
        with xr.open_dataset(out) as ds:
            summ = json.loads(ds.attrs["run_summary_json"])
    steps = summ["steps"]
    nit = summ["newton_iterations"]
    pb = prep.problem
    if not verbose:
        return args.duration / wall, summ["real_time_factor"], wall / steps
    print(f"wall {wall:.2f} s for {steps} steps: real-time factor {args.duration / wall:.2f}x, "
          f"{summ['real_time_factor']:.2f}x in the stepping loop ({'with' if profile else 'without'} the profiler)")
    print(f"cost per step {wall / steps * 1e3:.3f} ms; Newton iterations {nit:.0f} "
          f"({nit / steps:.2f} per step), cost per Newton iteration {wall / max(nit, 1) * 1e3:.3f} ms; "
          f"{summ['factorizations']:.0f} factorizations, {summ['rejected_substeps']:.0f} rejected substeps")
    obs = summ.get("observer_wall_s")
    if obs is not None:   # the observers (monitors, snapshots, profiles, ...) inside the stepping loop
        print(f"observers: {obs / steps * 1e3:.3f} ms per step, "
              f"{obs / (args.duration / summ['real_time_factor']) * 100:.1f} % of the stepping loop")
    if summ.get("observer_cpu_s") is not None:   # CPU time: not inflated by other processes on a shared machine
        print(f"observers (CPU time): {summ['observer_cpu_s'] / steps * 1e3:.3f} ms per step, "
              f"{summ['observer_cpu_s'] / summ['loop_cpu_s'] * 100:.1f} % of the stepping loop's CPU time")
    print(f"model residuals: {pb.n_force} calls, {pb.t_force:.2f} s ({pb.t_force / wall * 100:.0f} %); "
          f"tangents: {pb.n_tangent} calls, {pb.t_tangent:.2f} s")
    if rss:
        k = max(0, len(rss) // 4 - 1)
        print(f"peak memory {rss[k][1]:.0f} MiB at t = {rss[k][0]:.2f} s, {rss[-1][1]:.0f} MiB at the end")
    if profile:
        s = io.StringIO()
        pstats.Stats(prof, stream=s).sort_stats("tottime").print_stats(18)
        print("\ncProfile, sorted by own time (top 18):")
        print("\n".join(s.getvalue().splitlines()[4:]))
    return args.duration / wall, summ["real_time_factor"], wall / steps


if __name__ == "__main__":
    main()

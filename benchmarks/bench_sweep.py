"""Benchmark of a sweep: the same 8-case transient grid on 1 and on 2 local Dask workers.

    python benchmarks/bench_sweep.py [--duration 1.0] [--workers 1,2] [--out DIR]

Grid: the deep-water riser case (seed 003), WOB 4, 8, 12, 16 t × 60, 100 rpm, analysis ``run``
(``--duration`` simulated seconds per case). For each worker count a fresh ``LocalCluster``
(processes, one thread each) is started and warmed (every worker loads the compiled kernels and
runs one short case, not timed); then the sweep is timed into a fresh directory.

Printed: wall time, throughput (cases/s) and the ratio of the 2-worker to the 1-worker
throughput; the scheduling overhead per case, (n_workers × (last record − first submission) −
Σ worker time of the cases) / cases, i.e. what is not the analysis itself (submission, pickling
the case, waiting for a free worker, the record's atomic write); the same over the whole call
(planning and validating the cases, the manifest, the summary files); and a micro-benchmark of the round trip of a no-op task that
carries a case (Dask's own cost per case). Also the machine (cores, load average before and
after): on a shared machine the ratio measures the share of the cores this run got, so rerun it
on an idle one for the clean figure.
"""
from __future__ import annotations

import argparse
import os
import platform
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from drillstring import __version__
from drillstring.case import load_case
from drillstring.sweep import run_sweep
from drillstring.sweep.execute import local_client, run_case

CASE = Path(__file__).resolve().parents[1] / "examples" / "deepwater_riser" / "case.toml"
GRID = ["operation.wob=4t,8t,12t,16t", "operation.rpm=60rpm,100rpm"]


def _warm(case, d: str) -> int:
    """Run one very short case on this worker (loads numba's cache, builds the first model)."""
    run_case(case, "run", {"duration": 0.01}, d, f"warm{os.getpid()}", "warm", 1)
    return os.getpid()


def _noop(case) -> int:
    return len(case.name)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=1.0, help="simulated seconds per case")
    ap.add_argument("--workers", default="1,2", help="worker counts to compare")
    ap.add_argument("--out", type=Path, default=None, help="folder for the sweep directories (default: a temp dir)")
    ap.add_argument("--noop", type=int, default=200, help="tasks of the no-op round-trip micro-benchmark")
    args = ap.parse_args()
    import logging

    import dask
    import distributed
    logging.getLogger("distributed").setLevel(logging.ERROR)   # after its import, which sets it

    counts = [int(x) for x in args.workers.split(",")]
    case = load_case(CASE)
    base = args.out or Path(tempfile.mkdtemp(prefix="bench-sweep-"))
    print(f"drillstring {__version__}, dask {dask.__version__}, distributed {distributed.__version__}, "
          f"python {platform.python_version()}, {os.cpu_count()} cores; load average {os.getloadavg()}")
    print(f"grid: {' x '.join(GRID)} (8 cases), analysis run, {args.duration:g} s simulated per case")
    results = {}
    for n in counts:
        client = local_client(n)
        try:
            warm_dir = str(base / f"warm_{n}")
            pids = client.run(_warm, case, warm_dir)    # every worker, not timed
            # the no-op round trip: submission, the case pickled to a worker and back, gathering
            t0 = time.perf_counter()
            futs = client.map(_noop, [case] * args.noop, pure=False)
            client.gather(futs)
            noop = (time.perf_counter() - t0) / args.noop
            del futs
            out = base / f"sweep_{n}"
            shutil.rmtree(out, ignore_errors=True)
            load0 = os.getloadavg()
            marks = []   # progress calls: the first right before submission, the last after the last record
            t0 = time.perf_counter()
            ds = run_sweep(case, GRID, "run", client=client, out=out, options={"duration": args.duration},
                           progress=lambda d, n, r: marks.append(time.perf_counter()))
            wall = time.perf_counter() - t0
            window = marks[-1] - marks[0]
            load1 = os.getloadavg()
        finally:
            cluster = client.cluster
            client.close()
            cluster.close()
        work = float(np.nansum(ds["wall_time_s"].values))
        cases = int(ds.attrs["cases_ok"])
        overhead = (n * wall - work) / max(cases, 1)
        sched = (n * window - work) / max(cases, 1)
        results[n] = dict(wall=wall, thr=cases / wall, work=work, overhead=overhead, noop=noop, ok=cases)
        print(f"\n{n} worker(s) (pids {sorted(pids.values())}): {cases}/8 ok in {wall:.2f} s wall, "
              f"{cases / wall:.4f} cases/s; worker time {work:.2f} s ({work / max(cases, 1):.2f} s per case)")
        print(f"  scheduling overhead per case {sched * 1e3:.0f} ms ((n × (last record − first submission) − worker "
              f"time) / cases); with planning, manifest and summary {overhead * 1e3:.0f} ms ((n × wall − worker time) "
              f"/ cases); no-op task round trip {noop * 1e3:.1f} ms")
        print(f"  load average before {load0}, after {load1}")
    if 1 in results and 2 in results:
        r = results[2]["thr"] / results[1]["thr"]
        print(f"\nthroughput ratio 2 / 1 workers: {r:.2f} (ideal 2.0 on 2 idle cores)")
    print(f"\nsweep directories under {base}; rerun on an idle machine with the same command "
          f"for the clean figure: python benchmarks/bench_sweep.py --duration {args.duration:g}")


if __name__ == "__main__":
    main()

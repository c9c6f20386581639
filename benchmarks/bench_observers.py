"""What the observers and the results store cost per step of the Jinqian benchmark (issue 10).

    PYTHONPATH=src python benchmarks/bench_observers.py [--duration 3] [--repeat 3]

The case and settings are ``bench_transient.py``'s (Jinqian 511-7-H1, dt = 1.5 ms, five monitor
nodes, snapshots every 0.5 s). In-process timers, in the run's own process:

* each observer's per-step call (``Observers.step``: the contact scatter, then every observer;
  a batch of steps through ``Observers.step_batch`` when the loop hands batches);
* the results store's work: the segment writes (HDF5, fsync, SHA-256, manifest) wherever they
  run: in the loop's thread (synchronous flushes) and in the store's writer thread (its CPU
  time: on a machine with no spare core it is taken from the loop, so it is counted too);
* the stepping loop's wall time per step (``run_summary_json``), the reference.

It prints, per run, µs per step of each part and the share of a step; with ``--repeat N`` the
median of N runs (shared machines: one run can be disturbed).
"""
from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import statistics  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import xarray as xr  # noqa: E402

from drillstring.case import load_case  # noqa: E402
from drillstring.transient import output, prepare, run_transient  # noqa: E402
from drillstring.transient import observe  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "examples" / "jinqian_511_7_h1" / "case.toml"


class Timers:
    """Accumulated seconds per named part (wall time of the calling thread)."""

    def __init__(self):
        self.t = {}

    def add(self, name, dt):
        self.t[name] = self.t.get(name, 0.0) + dt


def instrument(timers: Timers):
    """Wrap the observers' calls and the store's segment writes with timers; returns an undo."""
    undo = []

    def wrap(cls, meth, label):
        orig = getattr(cls, meth)

        def timed(self, *a, **kw):
            t0 = time.perf_counter()
            try:
                return orig(self, *a, **kw)
            finally:
                timers.add(label(self) if callable(label) else label, time.perf_counter() - t0)

        setattr(cls, meth, timed)
        undo.append((cls, meth, orig))

    state = {"in": None}     # where the loop thread is: in the observer call, closing, or elsewhere

    def flag(cls, meth, value):
        orig = getattr(cls, meth)

        def flagged(self, *a, **kw):
            state["in"] = value
            try:
                return orig(self, *a, **kw)
            finally:
                state["in"] = None

        setattr(cls, meth, flagged)
        undo.append((cls, meth, orig))

    # the whole observer call of a step (contact scatter + every observer + buffered appends)
    for meth in ("step", "step_batch"):
        if hasattr(observe.Observers, meth):
            wrap(observe.Observers, meth, "observers (total, loop thread)")
            flag(observe.Observers, meth, "obs")
    flag(output.ResultWriter, "close", "close")
    for cls in (observe.Monitors, observe.Snapshots, observe.Profiles, observe.CollisionObserver):
        for meth in ("step", "observe_batch"):
            if meth in cls.__dict__:
                wrap(cls, meth, f"  {cls.name}")
    # the store: a segment written, in whichever thread writes it
    seg = "_write_segment" if hasattr(output.ResultWriter, "_write_segment") else "flush"
    orig_seg = getattr(output.ResultWriter, seg)

    def timed_seg(self, *a, **kw):
        import threading
        t0, c0 = time.perf_counter(), time.thread_time()
        try:
            return orig_seg(self, *a, **kw)
        finally:
            if threading.current_thread() is not threading.main_thread():
                where = "writer thread"
            else:
                where = {"obs": "loop thread, in the observer call", "close": "loop thread, closing",
                         None: "loop thread, at checkpoints"}[state["in"]]
            timers.add(f"store segment writes ({where}, wall)", time.perf_counter() - t0)
            timers.add(f"store segment writes ({where}, CPU)", time.thread_time() - c0)
            timers.add(f"store segments ({where})", 1.0)

    setattr(output.ResultWriter, seg, timed_seg)
    undo.append((output.ResultWriter, seg, orig_seg))

    def restore():
        for cls, meth, orig in reversed(undo):
            setattr(cls, meth, orig)
    return restore


def run_once(duration: float, dt: float) -> dict:
    sim = {"run": "drilling", "duration": duration, "dt": dt, "unbalance": "2 mm",
           "monitor": {"md": [1360, 1730, 1900, 2330, 2690]}, "output": {"snapshot_interval": "0.5 s"}}
    case = load_case(CASE).replace(simulation=sim)
    prep = prepare(case)
    timers = Timers()
    restore = instrument(timers)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "bench.nc"
            run_transient(case, out, prepared=prep)
            with xr.open_dataset(out) as ds:
                summ = json.loads(ds.attrs["run_summary_json"])
    finally:
        restore()
    steps = summ["steps"]
    res = {"steps": steps, "loop per step": summ["wall_time_s"] / steps}
    for k, v in timers.t.items():
        res[k] = v if k.startswith("store segments") else v / steps
    obs = res.get("observers (total, loop thread)", 0.0)
    # the store's work in the loop's thread: inside the observers' total (flushes from append) and
    # at checkpoints; in the writer thread: its CPU time (taken from the loop when no core is spare)
    ck = res.get("store segment writes (loop thread, at checkpoints, wall)", 0.0)
    writer_cpu = res.get("store segment writes (writer thread, CPU)", 0.0)
    res["observers + store"] = obs + ck + writer_cpu
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=3.0, help="simulated time (s)")
    ap.add_argument("--dt", type=float, default=1.5e-3)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    runs = []
    for k in range(max(1, args.repeat)):
        r = run_once(args.duration, args.dt)
        runs.append(r)
        print(f"run {k + 1}: {r['steps']} steps, loop {r['loop per step'] * 1e6:.0f} µs/step, observers + store "
              f"{r['observers + store'] * 1e6:.1f} µs/step = {r['observers + store'] / r['loop per step'] * 100:.1f} %")
    keys = [k for k in runs[0] if k != "steps"]
    print(f"\nmedian of {len(runs)} runs (µs per step; % of the stepping loop's step):")
    loop = statistics.median(r["loop per step"] for r in runs)
    for k in keys:
        vals = [r.get(k, 0.0) for r in runs]
        m = statistics.median(vals)
        if k.startswith("store segments"):
            print(f"  {k:48s} {m:8.0f} segments")
        else:
            print(f"  {k:48s} {m * 1e6:8.1f} µs  {m / loop * 100:5.1f} %")
    share = statistics.median(r["observers + store"] / r["loop per step"] for r in runs)
    print(f"observers + store: median share {share * 100:.1f} % of a step")


if __name__ == "__main__":
    main()

"""What the observers and the results store cost per step of the Jinqian benchmark (issue 10).

    PYTHONPATH=src python benchmarks/bench_observers.py [--duration 3] [--repeat 3]

The case and settings are ``bench_transient.py``'s (Jinqian 511-7-H1, dt = 1.5 ms, five monitor
nodes, snapshots every 0.5 s). In-process timers, in the run's own process:

* each observer's per-step call (``Observers.step``: the contact scatter, then every observer;
  a batch of steps through ``Observers.step_batch`` when the loop hands batches: there the
  standard observers read the contact kernel's forces themselves, and "observers (total)" less
  the four observers is what the batch costs besides them: argument checks, the BatchState);
* the results store's work: the segment writes (HDF5, fsync, SHA-256, manifest) wherever they
  run: in the loop's thread (synchronous flushes) and in the store's writer thread (its CPU
  time: on a machine with no spare core it is taken from the loop, so it is counted too);
* the stepping loop's wall time per step (``run_summary_json``), the reference;
* a replay of the run's first ``--replay`` accepted states through the standard observers (an
  in-memory writer), one step at a time (``Observers.step``, what today's loop calls) and in
  batches of ``--batch`` steps (``Observers.step_batch``, what a compiled loop calls): µs per
  step of each in the same process.

"observers + store" adds the observers' calls, the time the loop waits at checkpoints for the
segments to be durable, and the writer thread's CPU time (an upper bound: a segment the loop
waited for counts twice).

It prints, per run, µs per step of each part and the share of a step; with ``--repeat N`` the
median of N runs and, beside it, the least of them (shared machines: other processes only add
time, and CPU time grows when the other core is busy, so the least is the steadier figure).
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
    inside = set()       # labels being timed (no double count of nested calls)

    def wrap(cls, meth, label):
        orig = getattr(cls, meth)

        def timed(self, *a, **kw):
            name = label(self) if callable(label) else label
            if name in inside:            # observe_batch calling step: counted once, by the outer call
                return orig(self, *a, **kw)
            inside.add(name)
            t0, c0 = time.perf_counter(), time.thread_time()
            try:
                return orig(self, *a, **kw)
            finally:
                timers.add(name + " [wall]", time.perf_counter() - t0)
                timers.add(name + " [CPU]", time.thread_time() - c0)
                inside.discard(name)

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
    # the bench's own recorder (states kept for the replay) runs among the observers: timed apart,
    # and taken off the observers' total
    for meth in ("step", "observe_batch"):
        wrap(Recorder, meth, "bench recorder (taken off the total)")
    # a flush the loop waits for (the checkpoints': the segments must be durable before it)
    orig_flush = output.ResultWriter.flush

    def timed_flush(self, *a, **kw):
        t0 = time.perf_counter()
        try:
            return orig_flush(self, *a, **kw)
        finally:
            if state["in"] is None and kw.get("wait", True):
                timers.add("store flush at checkpoints (loop thread waits, wall)", time.perf_counter() - t0)

    output.ResultWriter.flush = timed_flush
    undo.append((output.ResultWriter, "flush", orig_flush))
    wrap(observe.Observers, "state", "  the state: contact forces fetched (per step)")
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


class Recorder(observe.Observer):
    """Keeps the first n accepted states and what a batch would carry."""

    name = "bench_recorder"

    def __init__(self, prep, n):
        self.prep, self.n, self.rec = prep, n, []
        self._terms = observe.Observers(prep, []).terms_now

    def step(self, s, writer):
        import numpy as np
        if len(self.rec) < self.n:
            fc, fn = self.prep.model.contact_node_forces(s.qf, s.vf)
            self.rec.append((s.k, s.t, s.qf.copy(), s.vf.copy(), s.af.copy(), s.n_iter, s.n_substeps,
                             self._terms() if s.terms is None else np.array(s.terms), fc, fn))


class NullWriter:
    def append(self, *a):
        pass

    def append_rows(self, *a):
        pass

    def put(self, *a):
        pass


def replay(prep, rec, batch: int) -> tuple[float, float]:
    """µs per step of the standard observers over the recorded states: per step, batched."""
    import numpy as np
    cols = list(zip(*rec))
    k, t = np.array(cols[0]), np.array(cols[1])
    qf, vf, af = (np.array(c) for c in cols[2:5])
    nit, nsub, terms, fc, fn = (np.array(c) for c in cols[5:10])
    w = NullWriter()
    out = []
    for mode in ("step", "batch", "step", "batch"):      # twice each, the second counts (warm)
        obs = observe.Observers(prep, observe.default_observers(prep))
        t0 = time.thread_time()
        if mode == "step":
            for i in range(t.size):
                prep.model.note_contact(qf[i], vf[i], fc[i], fn[i])   # as the step's last residual left it
                obs.step(w, int(k[i]), float(t[i]), qf[i], vf[i], af[i], int(nit[i]), int(nsub[i]), terms=terms[i])
        else:
            for a in range(0, t.size, batch):
                sl = slice(a, a + batch)
                obs.step_batch(w, k[sl], t[sl], qf[sl], vf[sl], af[sl], nit[sl], nsub[sl], terms[sl], (fc[sl], fn[sl]))
        out.append((time.thread_time() - t0) / t.size)
    return out[2], out[3]


def run_once(duration: float, dt: float, n_replay: int = 0, batch: int = 100) -> dict:
    sim = {"run": "drilling", "duration": duration, "dt": dt, "unbalance": "2 mm",
           "monitor": {"md": [1360, 1730, 1900, 2330, 2690]}, "output": {"snapshot_interval": "0.5 s"}}
    case = load_case(CASE).replace(simulation=sim)
    prep = prepare(case)
    timers = Timers()
    restore = instrument(timers)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "bench.nc"
            rec = Recorder(prep, n_replay)
            run_transient(case, out, prepared=prep, observers=[rec] if n_replay else None)
            with xr.open_dataset(out) as ds:
                summ = json.loads(ds.attrs["run_summary_json"])
    finally:
        restore()
    steps = summ["steps"]
    res = {"steps": steps, "loop per step [wall]": summ["wall_time_s"] / steps,
           "loop per step [CPU, all threads]": summ["loop_cpu_s"] / steps}
    for k, v in timers.t.items():
        res[k] = v if k.startswith("store segments") else v / steps
    # the store's work in the loop's thread: inside the observers' total (flushes from append) and
    # at checkpoints; in the writer thread: its CPU time (taken from the loop when no core is spare)
    for kind in ("wall", "CPU"):
        rec_t = res.pop(f"bench recorder (taken off the total) [{kind}]", 0.0)
        key = f"observers (total, loop thread) [{kind}]"
        if key in res:
            res[key] -= rec_t
    ck = res.get("store flush at checkpoints (loop thread waits, wall)", 0.0)
    writer_cpu = res.get("store segment writes (writer thread, CPU)", 0.0)
    res["observers + store [wall]"] = res.get("observers (total, loop thread) [wall]", 0.0) + ck + writer_cpu
    res["observers + store [CPU]"] = res.get("observers (total, loop thread) [CPU]", 0.0) + writer_cpu
    res["share [wall]"] = res["observers + store [wall]"] / res["loop per step [wall]"]
    res["share [CPU]"] = res["observers + store [CPU]"] / res["loop per step [CPU, all threads]"]
    if n_replay:
        res["replay: observers one step at a time"], res[f"replay: observers in batches of {batch}"] = \
            replay(prep, rec.rec, batch)
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=3.0, help="simulated time (s)")
    ap.add_argument("--dt", type=float, default=1.5e-3)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--replay", type=int, default=1000, help="states replayed through the observers (0: none)")
    ap.add_argument("--batch", type=int, default=100, help="steps per batch in the replay")
    args = ap.parse_args()
    runs = []
    for k in range(max(1, args.repeat)):
        r = run_once(args.duration, args.dt, args.replay, args.batch)
        runs.append(r)
        print(f"run {k + 1}: {r['steps']} steps, loop {r['loop per step [wall]'] * 1e6:.0f} µs/step wall, "
              f"{r['loop per step [CPU, all threads]'] * 1e6:.0f} µs CPU; observers + store "
              f"{r['observers + store [CPU]'] * 1e6:.1f} µs CPU = {r['share [CPU]'] * 100:.1f} % "
              f"({r['share [wall]'] * 100:.1f} % in wall time)")
    keys = [k for k in runs[0] if k != "steps"]
    print(f"\nmedian of {len(runs)} runs (per step; % of the stepping loop's step, CPU time for [CPU] rows; "
          f"least of the runs in brackets); load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}:")
    loop = {"wall": statistics.median(r["loop per step [wall]"] for r in runs),
            "CPU": statistics.median(r["loop per step [CPU, all threads]"] for r in runs)}
    for k in sorted(keys, key=lambda x: (x.startswith("replay"), x.startswith("share"), x)):
        m = statistics.median(r.get(k, 0.0) for r in runs)
        lo = min(r.get(k, 0.0) for r in runs)
        if k.startswith("store segments"):
            print(f"  {k:58s} {m:8.0f} segments")
        elif k.startswith("share"):
            print(f"  {k:58s} {m * 100:8.1f} %")
        else:
            ref = loop["wall"] if "wall" in k else loop["CPU"]
            print(f"  {k:58s} {m * 1e6:8.1f} µs  {m / ref * 100:5.1f} %   ({lo * 1e6:.1f})")


if __name__ == "__main__":
    main()

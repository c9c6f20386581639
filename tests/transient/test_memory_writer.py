"""Memory over a run: nothing accumulates per step, and the results writer holds a bounded amount
however far its thread falls behind the loop.

What may grow with a run is on disk (the store's segments); in memory only the manifest's one
record per segment (about 1 KiB) grows, at checkpoints, not at steps.
"""
from __future__ import annotations

import gc
import time
import tracemalloc

import numpy as np

from drillstring.transient import output, prepare, run_transient
from drillstring.transient.observe import Observer
from drillstring.transient.output import MAX_PENDING, ResultWriter, Variable, open_results

from transient_cases import short_well

# the manifest's record of one segment (file, SHA-256, rows, groups, puts), measured 1.05-1.35 KiB
# on this case; allowed 2 KiB
SEGMENT_RECORD = 2048
# containers' over-allocation steps (the manifest's list, dicts) and numpy's small-array cache:
# measured within 2 KiB of the records alone on this case
SLACK = 16 * 1024


class _TracedAtCheckpoints(Observer):
    """Traced memory (tracemalloc) at every checkpoint, with the writer's thread done and
    unreachable cycles collected: what the run holds there, without what is only in flight."""

    name = "memory_probe"

    def __init__(self):
        self.at = []

    def write(self, writer):
        writer.flush()         # every segment handed over written: no job in flight
        gc.collect()
        self.at.append(tracemalloc.get_traced_memory()[0])


def _run(tmp_path, duration):
    sim = {"run": "drilling", "duration": f"{duration} s", "dt": "1 ms", "monitor": {"md": [120, 250, 400]},
           "output": {"checkpoint_interval": "0.25 s", "snapshot_interval": "0.02 s"}}
    case = short_well(sim)
    prep = prepare(case)
    probe = _TracedAtCheckpoints()
    run_transient(case, tmp_path / f"run{duration}.nc", prepared=prep, observers=[probe])
    return np.array(probe.at, float)


def test_memory_does_not_grow_with_the_run(tmp_path):
    _run(tmp_path, 0.1)               # compiled code loaded, first-call caches filled
    tracemalloc.start(1)
    try:
        short = _run(tmp_path, 1.0)   # 1000 steps, 4 checkpoints
        long = _run(tmp_path, 3.0)    # 3000 steps, 12 checkpoints
    finally:
        tracemalloc.stop()
    # from the second checkpoint on (the first fills the writer's second buffer)
    g_short, g_long = short[-1] - short[1], long[-1] - long[1]
    extra = (long.size - short.size) * SEGMENT_RECORD
    # 2000 steps more: an accumulation of 16 B per step (a float kept in a list per step is 32 B)
    # would be 31 KiB more than the manifest's records and the slack allow
    assert g_long - g_short <= extra + SLACK, (g_short, g_long, long - long[1])
    assert g_long <= (long.size - 2) * SEGMENT_RECORD + SLACK, long - long[1]


DIMS = {"time": None, "node": 3}
VARS = [("mon", Variable("time", ("time",), "s", "time")),
        ("mon", Variable("x", ("time", "node"), "m", "x at the nodes"))]


def test_writer_memory_is_bounded_when_its_thread_lags(tmp_path, monkeypatch):
    """A writer thread slower than the loop (as when the compiled batches hold the GIL): the loop
    waits for it rather than making a new row buffer per segment and queueing without end."""
    real = ResultWriter._write_segment
    depth = []

    def slow(self, *args):
        depth.append(self._queue.qsize())
        time.sleep(0.02)     # 20 ms per segment; the loop below hands one over every few µs
        real(self, *args)

    monkeypatch.setattr(ResultWriter, "_write_segment", slow)
    w = ResultWriter(tmp_path / "run.nc", dims=DIMS, variables=VARS, flush_every=100_000, run_id="r1")
    seen = []                # every buffer the loop filled (kept alive: identities stay distinct)
    rows = np.arange(100 * 4, dtype=float).reshape(100, 4)
    for i in range(30):
        w.append_rows("mon", "time", rows + 1000 * i)
        buf = w._rows[("mon", "time")]
        if not any(buf is b for b in seen):
            seen.append(buf)
        w.flush(wait=False)  # a segment per "checkpoint"
    w.close(complete=True)
    assert len(seen) <= 2, len(seen)                 # the group's two buffers, reused
    assert max(depth) <= MAX_PENDING, max(depth)
    ds = open_results(tmp_path / "run.nc")
    want = np.concatenate([rows + 1000 * i for i in range(30)])
    np.testing.assert_array_equal(ds["time"].values, want[:, 0])     # every row, in order
    np.testing.assert_array_equal(ds["x"].values, want[:, 1:])
    # a segment per flush; the close changed only the attributes (kept in the manifest)
    assert len(output.read_manifest(output.store_path(tmp_path / "run.nc"))["segments"]) == 30

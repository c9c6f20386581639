"""The results store's writer thread: segments handed over while the run goes on are written in
order, a checkpoint handed over after them is written after them (it never names rows that are
not durable), the data are what was handed over, and a failed write is raised, not lost."""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.transient import output
from drillstring.transient.output import ResultWriter, Variable, load_checkpoint, open_results

DIMS = {"time": None, "node": 3}
VARS = [("mon", Variable("time", ("time",), "s", "time")),
        ("mon", Variable("x", ("time", "node"), "m", "x at the nodes")),
        ("prof", Variable("peak", ("node",), "N", "a whole variable"))]


def _writer(path, **kw):
    return ResultWriter(path, dims=DIMS, variables=VARS, flush_every=7, run_id="r1", **kw)


def _row(i):
    return np.array([i * 0.1, i, 2.0 * i, 3.0 * i])


@pytest.mark.parametrize("background", [True, False])
def test_rows_and_whole_variables_as_handed_over(tmp_path, background):
    w = _writer(tmp_path / "run.nc", background=background)
    for i in range(10):
        w.append("mon", "time", _row(i))               # 7 rows: a segment by the cap
    w.append_rows("mon", "time", np.array([_row(i) for i in range(10, 25)]))   # across two caps
    w.put("peak", [1.0, 2.0, 3.0])
    w.close(complete=True)
    ds = open_results(tmp_path / "run.nc")
    np.testing.assert_array_equal(ds["time"].values, np.arange(25) * 0.1)
    np.testing.assert_array_equal(ds["x"].values, np.array([_row(i)[1:] for i in range(25)]))
    np.testing.assert_array_equal(ds["peak"].values, [1.0, 2.0, 3.0])
    assert ds.attrs["complete"] == 1
    m = output.read_manifest(output.store_path(tmp_path / "run.nc"))
    assert [s["rows"]["time"] for s in m["segments"]] == [7, 7, 7, 4]   # caps of 7, the rest at close


def test_a_checkpoint_is_written_after_the_segments_it_counts(tmp_path, monkeypatch):
    order = []
    commit = output.commit_file

    def recording(tmp, final):
        order.append(final.name)
        return commit(tmp, final)

    monkeypatch.setattr(output, "commit_file", recording)
    out = tmp_path / "run.nc"
    w = _writer(out)
    for i in range(12):
        w.append("mon", "time", _row(i))
    w.flush(wait=False)                                  # hand over: counts include the rows
    state = np.arange(5.0)
    data = {"counts": dict(w.counts), "state": {"q": state}}
    w.checkpoint(data)
    state[:] = -1.0                                      # the run goes on changing its arrays
    w.append("mon", "time", _row(12))
    w.close()
    ck = load_checkpoint(out)
    assert ck["counts"]["time"] == 12
    np.testing.assert_array_equal(ck["state"]["q"], np.arange(5.0))   # what was handed over
    # the order on disk: both segments and the manifest naming them, then the checkpoint
    i = order.index(output.checkpoint_path(out).name)
    assert order[:i].count("seg-000001.h5") == 1 and order[:i].count("seg-000002.h5") == 1
    assert order[i - 1] == output.MANIFEST and "seg-000003.h5" not in order[:i]
    # and a resume at the checkpoint's counts reopens the store there
    w2 = ResultWriter(out, dims=DIMS, variables=VARS, flush_every=7, run_id="r1", resume_counts=ck["counts"])
    w2.close()
    assert open_results(out).sizes["time"] == 12


def test_a_failed_segment_write_is_raised_and_nothing_after_it_written(tmp_path, monkeypatch):
    out = tmp_path / "run.nc"
    w = _writer(out)
    real = output.h5py.File
    calls = [0]

    def failing(path, mode="r", *a, **kw):
        if mode == "w":
            calls[0] += 1
            if calls[0] == 2:
                raise OSError(28, "No space left on device")
        return real(path, mode, *a, **kw)

    monkeypatch.setattr(output.h5py, "File", failing)
    for i in range(14):                                # two segments by the cap, the second fails
        w.append("mon", "time", _row(i))
    with pytest.raises(OSError, match="No space"):
        w.flush()
    for i in range(14, 21):
        w.append("mon", "time", _row(i))
    monkeypatch.setattr(output.h5py, "File", real)
    w.close()
    m = output.read_manifest(output.store_path(out))
    assert [s["file"] for s in m["segments"]] == ["seg-000001.h5"]   # none after the missing one

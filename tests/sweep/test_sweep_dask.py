"""Sweeps on a real 2-worker dask LocalCluster (processes, no mocks): equality with the cases run
one by one, failures recorded and retried, a worker killed mid-sweep, resume, the CLI and maps."""
import json
import os
import signal
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from drillstring.case import case_hash, load_case
from drillstring.errors import CaseError
from drillstring.sweep import run_sweep
from drillstring.sweep.analyses import get_analysis
from drillstring.sweep.grid import apply_values
from drillstring.sweep.summaries import tnd_metrics
from drillstring.tnd import evaluate_case

distributed = pytest.importorskip("distributed")

ROOT = Path(__file__).resolve().parents[2]
JINQIAN = ROOT / "examples" / "jinqian_511_7_h1" / "case.toml"


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=50)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def case():
    return load_case(JINQIAN)


@pytest.fixture(scope="module")
def friction_sweep(client, case, tmp_path_factory):
    out = tmp_path_factory.mktemp("mu")
    ds = run_sweep(case, {"hole.0.friction": [0.15, 0.25, 0.35]}, "tnd", client=client, out=out)
    return out, ds


def test_tnd_sweep_equals_the_cases_run_one_by_one(case, friction_sweep):
    out, ds = friction_sweep
    assert ds.sizes == {"hole.0.friction": 3} and list(ds["status"].values) == ["ok"] * 3
    names = list(get_analysis("tnd").metrics)
    for i, mu in enumerate((0.15, 0.25, 0.35)):
        one = apply_values(case, {"hole.0.friction": mu})
        ref = tnd_metrics(evaluate_case(one))
        got = {k: float(ds[k].values[i]) for k in names}
        # bit-identical: the same code on the same validated case (NaN-aware equality for drag
        # of off-bottom cases, which is NaN by definition when its reference is missing)
        assert got.keys() == ref.keys()
        for k in names:
            assert (got[k] == ref[k]) or (np.isnan(got[k]) and np.isnan(ref[k])), k
        assert ds["case_hash"].values[i] == case_hash(one)
        assert (out / ds["result_file"].values[i]).stat().st_size > 0   # the full result file is kept
    # friction raises pick-up and lowers slack-off hook loads (Johancsik): a trend, not a number
    assert np.all(np.diff(ds["hook_load_pick_up_N"].values) > 0)
    assert np.all(np.diff(ds["hook_load_slack_off_N"].values) < 0)
    back = xr.open_dataset(out / "summary.nc", engine="h5netcdf")
    assert float(back["hook_load_pick_up_N"][1]) == float(ds["hook_load_pick_up_N"][1])
    assert (out / "summary.csv").read_text().startswith("hole.0.friction,hook_load_pick_up_N")


def test_a_failing_case_is_recorded_with_its_error_retried_once_and_the_others_finish(client, case, tmp_path):
    # 200 t is more WOB than the string's buoyed weight can give: soft string refuses it (CaseError)
    ds = run_sweep(case, ["operation.wob=2t,200t"], "tnd", client=client, out=tmp_path)
    assert list(ds["status"].values) == ["ok", "failed"]
    assert list(ds["attempts"].values) == [1, 2]
    assert "CaseError" in str(ds["error"].values[1]) and "at most" in str(ds["error"].values[1])
    assert np.isnan(ds["hook_load_pick_up_N"].values[1]) and np.isfinite(ds["hook_load_pick_up_N"].values[0])
    rec = json.loads(next(p for p in (tmp_path / "cases").glob("*.json")
                          if json.loads(p.read_text())["status"] == "failed").read_text())
    assert rec["error_type"] == "CaseError" and "Traceback" in rec["traceback"]


def test_resume_skips_finished_cases_and_reruns_the_rest(client, case, friction_sweep, tmp_path):
    src, ds0 = friction_sweep
    import shutil
    out = tmp_path / "mu"
    shutil.copytree(src, out)
    with pytest.raises(CaseError, match="--resume"):   # never overwrite a sweep silently
        run_sweep(case, {"hole.0.friction": [0.15, 0.25, 0.35]}, "tnd", client=client, out=out)
    recs = sorted((out / "cases").glob("*.json"))
    stamps = {p.name: p.stat().st_mtime_ns for p in recs}
    recs[0].unlink()                                   # one case lost
    seen = []
    ds = run_sweep(case, {"hole.0.friction": [0.15, 0.25, 0.35, 0.45]}, "tnd", client=client, out=out,
                   resume=True, progress=lambda d, n, r: seen.append((d, n, r is not None)))
    assert seen[0] == (2, 4, False) and seen[-1][0] == 4 and len(seen) == 3   # 2 kept, 2 run
    for p in recs[1:]:
        assert p.stat().st_mtime_ns == stamps[p.name]                     # kept records untouched
    assert list(ds["status"].values) == ["ok"] * 4
    for k in ("hook_load_pick_up_N", "surface_torque_rotary_drilling_N_m"):
        assert np.array_equal(ds[k].values[:3], ds0[k].values)


def test_a_killed_worker_loses_no_other_case(client, case, tmp_path):
    pids = client.run(os.getpid)                       # worker address -> process id
    killed = {}

    def progress(done, total, rec):
        if rec is None or killed:
            return
        busy = {w: keys for w, keys in client.processing().items() if keys}
        victim = next((w for w in busy if pids.get(w) != rec.get("pid")), None) or next(iter(busy), None)
        if victim:
            killed["pid"], killed["keys"] = pids[victim], list(busy[victim])
            os.kill(pids[victim], signal.SIGKILL)

    # 0.2 m stations make each case long enough (about a second) to be killed mid-case
    ds = run_sweep(case, ["hole.0.friction=0.1:0.4:4"], "tnd", client=client, out=tmp_path,
                   options={"spacing": 0.2}, progress=progress)
    assert killed, "no worker was busy when the first case came back"
    assert list(ds["status"].values) == ["ok"] * 4      # the sweep completed
    recs = [json.loads(p.read_text()) for p in (tmp_path / "cases").glob("*.json")]
    assert killed["pid"] not in {r["pid"] for r in recs}  # what ran on the killed worker was rerun elsewhere
    assert all(r["status"] == "ok" for r in recs) and len(recs) == 4
    deadline = time.time() + 20                          # the nanny restarts the worker for the next tests
    while len(client.scheduler_info()["workers"]) < 2 and time.time() < deadline:
        time.sleep(0.2)


def test_cli_sweep_on_the_cluster_and_map(client, friction_sweep, tmp_path):
    import typer
    from typer.testing import CliRunner

    from drillstring.commands import map as map_command
    from drillstring.commands import sweep as sweep_command
    app = typer.Typer()   # the two commands as the CLI registers them, without importing every other one
    sweep_command.register(app)
    map_command.register(app)
    addr = client.scheduler.address
    out = tmp_path / "grid"
    r = CliRunner().invoke(app, ["sweep", str(JINQIAN), "--vary", "hole.0.friction=0.2,0.3", "--vary",
                                 "operation.wob=2t,6t", "-a", "tnd", "--scheduler", addr, "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert "4 ok" in r.output
    ds = xr.open_dataset(out / "summary.nc", engine="h5netcdf").load()
    assert ds["hook_load_pick_up_N"].dims == ("hole.0.friction", "operation.wob")
    assert ds["operation.wob"].attrs["display_unit"] == "t"
    lim = float(ds["hook_load_slack_off_N"].values.mean())
    r = CliRunner().invoke(app, ["map", str(out), "--limit", f"hook_load_slack_off_N>={lim / 1e3}kN",
                                 "--metric", "hook_load_pick_up_N", "--metric", "hook_load_slack_off_N"])
    assert r.exit_code == 0, r.output
    maps = out / "maps"
    assert (maps / "safe_window.png").stat().st_size > 0 and (maps / "map_hook_load_pick_up_N.png").stat().st_size > 0
    rows = (maps / "safe_window.csv").read_text().splitlines()[1:]
    safe = [row.endswith("yes") for row in rows]
    assert safe == list((ds["hook_load_slack_off_N"].values >= lim).ravel())
    r = CliRunner().invoke(app, ["sweep", str(JINQIAN), "--vary", "operation.wob=2t", "-a", "nope", "-o", str(out)])
    assert r.exit_code != 0 and "--analysis" in str(r.exception or r.output)

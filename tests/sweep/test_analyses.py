"""The per-case analyses: registry, plugins, and the transient record against the results file."""
import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from drillstring.case import load_case
from drillstring.errors import CaseError
from drillstring.sweep import AnalysisUnavailable, analysis_names, get_analysis
from drillstring.sweep.analyses import PLUGINS, check_options
from drillstring.sweep.execute import run_case
from drillstring.sweep.grid import apply_values
from drillstring.transient.postprocess import stick_slip_severity

ROOT = Path(__file__).resolve().parents[2]
RISER = ROOT / "examples" / "deepwater_riser" / "case.toml"


def test_the_registry_names_the_built_in_and_plugin_analyses():
    names = analysis_names()
    for n in ("tnd", "static", "modal", "run", "stability", "steer"):
        assert n in names
    with pytest.raises(CaseError) as e:
        get_analysis("nope")
    assert e.value.field == "--analysis" and "tnd" in str(e.value)
    with pytest.raises(CaseError, match="duration"):
        check_options(get_analysis("tnd"), {"duration": 1.0})


@pytest.mark.parametrize("name", sorted(PLUGINS))
def test_a_plugin_is_used_when_its_module_exists_and_refused_by_name_when_not(name):
    module = PLUGINS[name]
    try:
        present = importlib.util.find_spec(module) is not None
    except ModuleNotFoundError:
        present = False
    if present:
        an = get_analysis(name)
        assert an.name == name and an.metrics
    else:
        with pytest.raises(AnalysisUnavailable) as e:
            get_analysis(name)
        assert module in str(e.value) and e.value.field == "--analysis"


def test_a_transient_record_matches_its_results_file(tmp_path):
    # the riser case's string alone (no sea, no moving riser: a small, quick FE model)
    case = apply_values(load_case(RISER).replace(sea=None, riser=None), {"operation.rpm": "90 rpm"})
    rec = run_case(case, "run", {"duration": 0.06, "discard": 0.5}, str(tmp_path), "k", "h", 1)
    assert rec["status"] == "ok", rec.get("traceback")
    path = tmp_path / rec["result_file"]
    assert not list(tmp_path.glob("cases/.*tmp*"))   # renamed into place, nothing left behind
    assert not path.with_name(path.name + ".ckpt.npz").exists()
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        t = ds["time"].values
        keep = t >= 0.5 * t[-1] - 1e-12
        m = rec["metrics"]
        assert set(m) == set(get_analysis("run").metrics)
        # the record is the results file's own numbers over the kept window (no tolerance: same floats)
        assert m["stick_slip_severity"] == stick_slip_severity(ds["bit_spin"].values[keep])
        assert m["hook_load_mean_N"] == float(np.mean(ds["hook_load"].values[keep]))
        assert m["lateral_acc_max_g"] == float(np.max(np.abs(ds["acc_lateral_g"].values[keep])))
        assert m["impact_force_max_N"] == float(np.max(ds["contact_force_max"].values))
        assert m["surface_torque_max_N_m"] == float(np.max(ds["surface_torque"].values[keep]))
    # the imposed top speed reaches the bit: mean bit spin near 90 rpm, so the severity is small
    assert 0 <= m["stick_slip_severity"] < 0.5
    assert math.isfinite(m["stress_eq_max_Pa"]) and m["stress_eq_max_Pa"] > 0


def test_run_refuses_a_non_fe_case(tmp_path):
    case = load_case(ROOT / "examples" / "torsion_well_b" / "case.toml")
    rec = run_case(case, "run", {"duration": 0.01}, str(tmp_path), "k", "h", 1)
    assert rec["status"] == "failed" and rec["error_type"] == "CaseError" and "model" in rec["error"]


def test_stability_refuses_a_case_without_rock_before_running(tmp_path):
    pytest.importorskip("drillstring.post.stability")
    rec = run_case(load_case(RISER), "stability", {"duration": 0.01}, str(tmp_path), "k", "h", 1)
    assert rec["status"] == "failed" and rec["error_type"] == "CaseError" and "rock" in rec["error"]
    assert rec["wall_time_s"] < 30   # refused from the case, without the transient (seconds, not a run)
    assert not list((tmp_path / "cases").iterdir())   # nothing left behind

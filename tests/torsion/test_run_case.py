"""The torsional model run from a case file (model = "torsion"): Well B of the validation set."""
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr

from drillstring.case import load_case
from drillstring.errors import CaseError
from drillstring.torsion import run_case, torsion_spec

CASE = Path(__file__).resolve().parents[2] / "examples" / "torsion_well_b" / "case.toml"


def test_case_run_reproduces_the_breakoff_torque(tmp_path):
    case = load_case(CASE)
    path = run_case(case, tmp_path / "tq.nc", duration=12.0)
    ds = xr.open_dataset(path, engine="h5netcdf")
    a = ds.attrs
    assert a["model"] == "torsion" and a["drillstring_version"] and "Well B" in a["case_json"]
    assert ds["surface_torque"].attrs["units"] == "N m"   # UDUNITS (CF), one spelling everywhere
    # validation README §6: break-off torque within 5 % of τ_m = ∫ μ g sin α ρ A r_o dx
    assert a["breakoff_torque_N_m"] == pytest.approx(a["tau_m_estimate_N_m"], rel=0.05)
    assert 19.5e3 < a["tau_m_estimate_N_m"] < 20.2e3  # 20.08 kN·m from the data (19.5 published, averaged BHA)
    # minimum after break-off near τ_m (1 − 2(1 − f_rat)); 0.1 τ_m as in tests/torsion/test_well_b.py
    assert abs(a["min_torque_after_breakoff_N_m"] - a["min_torque_estimate_N_m"]) < 0.1 * a["tau_m_estimate_N_m"]


def test_bad_torsion_table_names_the_field():
    case = load_case(CASE)
    bad = case.replace(**{"torsion.f_rat": 1.5})
    with pytest.raises(CaseError, match=r"f_rat"):
        run_case(bad, Path("/nonexistent/never-written.nc"))
    with pytest.raises(CaseError, match=r"torsion.dt"):
        torsion_spec(case.replace(**{"torsion.dt": "2 minutes"}))


def test_cli_run_and_plot(tmp_path):
    out = tmp_path / "r.nc"
    r = subprocess.run([sys.executable, "-m", "drillstring.cli", "run", str(CASE), "--out", str(out),
                        "--duration", "3"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    r = subprocess.run([sys.executable, "-m", "drillstring.cli", "plot", str(out), "--out", str(tmp_path)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    assert (tmp_path / "torque_speed.png").exists() and (tmp_path / "speed_profile.png").exists()

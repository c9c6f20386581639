"""Bad input gets a clear error naming simulation.<field>; the results file describes itself."""
from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

import drillstring
from drillstring.errors import CaseError
from drillstring.transient import prepare, run_transient, simulation_spec

from transient_cases import short_well


def test_hook_speed_with_constant_hook_load_is_refused():
    case = short_well({"axial": {"top": "hook_load", "hook_speed": "0.3 m/s"}})
    with pytest.raises(CaseError) as e:
        simulation_spec(case)
    assert e.value.field == "simulation.axial.hook_speed"
    assert "hook_load" in str(e.value)


def test_monitor_md_outside_the_string_is_refused():
    case = short_well({"monitor": {"md": [100.0, 5000.0]}})
    with pytest.raises(CaseError) as e:
        simulation_spec(case)
    assert e.value.field == "simulation.monitor.md[1]"
    assert e.value.value == 5000.0


def test_unknown_field_and_bad_unit_name_the_field():
    with pytest.raises(CaseError) as e:
        simulation_spec(short_well({"time_step": "1 ms"}))
    assert e.value.field == "simulation.time_step"
    with pytest.raises(CaseError) as e:
        simulation_spec(short_well({"dt": "3 m"}))
    assert e.value.field.startswith("simulation.dt")


def test_time_step_above_central_difference_limit_is_refused():
    # explicit integration of a steel string with 3 m BHA elements: the axial wave crosses an
    # element in 3 m / 5100 m/s ≈ 0.6 ms, so 1.5 ms (seed 000's step) is far above 2/ω_max
    case = short_well({"integrator": "central_difference", "dt": "1.5 ms", "duration": "0.01 s"})
    with pytest.raises(CaseError) as e:
        prepare(case)
    assert e.value.field == "simulation.dt"
    assert "central-difference" in str(e.value)


def test_results_file_carries_case_version_units(tmp_path):
    case = short_well({"run": "off_bottom", "duration": "0.03 s", "monitor": {"md": [100, 300]},
                       "output": {"flush_every": 7}})
    path = run_transient(case, tmp_path / "r.nc")
    with xr.open_dataset(path) as ds:
        assert ds.attrs["drillstring_version"] == drillstring.__version__
        assert json.loads(ds.attrs["case_json"])["name"] == case.name
        assert json.loads(ds.attrs["simulation_json"])["run"] == "off_bottom"
        assert "SI" in ds.attrs["units_convention"]
        assert ds["hook_load"].attrs["units"] == "N"
        assert ds["acc_lateral_g"].attrs["units"] == "9.80665 m s-2"   # g0 in UDUNITS (CF)
        assert ds.sizes["time"] == 21           # initial sample + 20 steps of 1.5 ms
        assert ds.attrs["complete"] == 1
        np.testing.assert_allclose(ds["time"].values[-1], 0.03, rtol=1e-12)
        md = ds["monitor_md"].values
        # nearest nodes of a 10 m mesh: within half an element of the requested MDs
        assert np.min(np.abs(md - 100.0)) <= 5.0 and np.min(np.abs(md - 300.0)) <= 5.0


def test_example_tables_validate_and_the_example_runs(tmp_path):
    import tomllib
    from pathlib import Path

    from drillstring.case import load_case
    from drillstring.transient.spec import SimulationSpec
    ex = Path(__file__).resolve().parents[2] / "examples" / "jinqian_511_7_h1"
    table = tomllib.loads((ex / "simulation_table.toml").read_text())["simulation"]
    spec = SimulationSpec.model_validate(table)
    assert spec.dt == pytest.approx(1.5e-3) and spec.monitor.md[0] == pytest.approx(1360.0)
    case = load_case(ex / "case.toml")  # the example carries its [simulation] table
    path = run_transient(case, tmp_path / "j.nc", duration=0.015)    # 10 steps of the full string
    with xr.open_dataset(path) as ds:
        assert ds.sizes["time"] == 11 and ds.sizes["node"] == 420
        # the run starts in balance: hook load within 0.5 % of the static one over 10 steps
        assert np.ptp(ds["hook_load"].values) < 5e-3 * ds["hook_load"].values[0]


def test_results_file_equals_the_store_it_was_written_from(tmp_path):
    """The results file a run writes when it ends is its store, consolidated: a run stopped
    part-way (store kept) read through the store and through the file gives the same data.
    (Replaces the test of the single-file writer's private h5netcdf resize path, which the
    segment store no longer has.)"""
    from drillstring.transient.output import open_results, store_path

    sim = {"run": "off_bottom", "duration": "0.03 s", "monitor": {"md": [100, 300]},
           "output": {"flush_every": 7, "checkpoint_interval": "0.015 s"}}
    out = run_transient(short_well(sim), tmp_path / "part.nc", max_steps=13)
    assert store_path(out).is_dir()
    via_store = open_results(out)
    with xr.open_dataset(out) as via_file:
        assert via_store.sizes == via_file.sizes
        for name in via_file.data_vars:
            np.testing.assert_array_equal(via_store[name].values, via_file[name].values, err_msg=name)

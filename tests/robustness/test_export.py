"""`drillstring export` writes one netCDF file from the store a killed run leaves behind."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import xarray as xr
from typer.testing import CliRunner

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "transient"))
from transient_cases import short_well  # noqa: E402

from drillstring.cli import app  # noqa: E402
from drillstring.transient import run_transient  # noqa: E402
from drillstring.transient.output import open_results, store_path  # noqa: E402


def test_export_from_a_store_alone(tmp_path):
    sim = {"run": "off_bottom", "duration": "0.03 s", "monitor": {"md": [100, 300]},
           "output": {"flush_every": 5, "checkpoint_interval": "0.015 s"}}
    out = run_transient(short_well(sim), tmp_path / "run.nc", max_steps=12)
    out.unlink()                      # as after SIGKILL: only the store is there
    assert store_path(out).is_dir()
    res = CliRunner().invoke(app, ["export", str(out), "--to", "netcdf"])
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        assert ds.sizes["time"] == 13      # the initial sample and 12 steps, all flushed at the stop
        ref = open_results(out)            # the store, read directly
        for name in ds.variables:
            np.testing.assert_array_equal(ds[name].values, ref[name].values, err_msg=name)
    res = CliRunner().invoke(app, ["export", str(out), "--to", "zarr"])
    assert res.exit_code != 0 and "netcdf" in str(res.exception)

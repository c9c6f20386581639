"""The results file is written with h5py alone (transient.output.write_netcdf4): the same file,
as xarray reads it, as xarray's own to_netcdf of the store's dataset writes."""
from __future__ import annotations

import h5py
import numpy as np
import pytest
import xarray as xr

from drillstring.cf import netcdf_encoding
from drillstring.transient import run_transient
from drillstring.transient.output import store_dataset, store_path

from transient_cases import short_well

# 0.02 s: no snapshot after the first, the profiles empty (profile_start after the end): the
# zero-size and one-row dimensions; and a PI top drive
SIM = {"run": "drilling", "duration": "0.02 s", "bit": {"law": "rate_independent"}, "unbalance": "2 mm",
       "monitor": {"md": [120, 250]}, "top_drive": {"model": "pi"},
       "output": {"snapshot_interval": "0.5 s", "profile_start": "1 s"}}


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_results_file_is_the_one_xarray_writes(tmp_path):
    out = tmp_path / "run.nc"
    run_transient(short_well(SIM), out)
    ds = store_dataset(store_path(out))
    ref = tmp_path / "xarray.nc"
    ds.to_netcdf(ref, engine="h5netcdf", encoding=netcdf_encoding(ds, fletcher32=True))
    with xr.open_dataset(out) as a, xr.open_dataset(ref) as b:
        assert a.identical(b)              # values, dimensions, coordinates, attributes
        assert "monitor_label" in a.coords and str(a["monitor_label"].values[0]).startswith("MD")
        for name in a.variables:           # the same storage: checksums, dtypes
            assert a[name].encoding.get("fletcher32") == b[name].encoding.get("fletcher32"), name
            assert a[name].encoding.get("dtype") == b[name].encoding.get("dtype"), name
    with h5py.File(out) as a, h5py.File(ref) as b:
        assert set(a) == set(b)
        for name in a:                     # netCDF-4 conventions: the same attributes in the same order
            assert list(a[name].attrs) == list(b[name].attrs), name
            assert a[name].shape == b[name].shape and a[name].dtype == b[name].dtype, name
            for k in a[name].attrs:
                if k not in ("DIMENSION_LIST", "REFERENCE_LIST"):
                    np.testing.assert_array_equal(a[name].attrs[k], b[name].attrs[k], err_msg=f"{name}.{k}")
        assert sorted(a.attrs) == sorted(b.attrs)
        assert a["time"].attrs["NAME"] == b"time" and a["node"].attrs["NAME"] == b["node"].attrs["NAME"]

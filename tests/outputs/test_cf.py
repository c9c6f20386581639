"""Every result Dataset passes the CF check (cf_check.py); CSVs follow the one header style."""
import csv

import numpy as np
import pytest

import output_cases as oc
from cf_check import assert_cf, check


def test_static_dataset_is_cf():
    ds = oc.static().to_dataset()
    assert_cf(ds)
    # contact force per length: the nodal force over the node's share of the string (N/m)
    q = ds["contact_force_per_length"]
    assert q.attrs["units"] == "N/m"
    lt = np.gradient(ds["node_md"].values)    # interior nodes: half of each neighbouring element
    np.testing.assert_allclose(q.values[:, 1:-1] * lt[1:-1], ds["contact_force"].values[:, 1:-1], rtol=1e-12)


def test_modal_dataset_is_cf_with_modes_and_critical_speeds_as_variables(tmp_path):
    res = oc.modal()
    ds = res.to_dataset()
    assert_cf(ds)
    assert ds["mode"].values[0] == 1 and ds["rpm"].attrs["units"] == "min-1"
    assert "critical_speeds" not in ds.attrs
    assert ds.sizes["critical"] == len(res.critical)
    back = type(res).load(res.save(tmp_path / "m.nc"))
    # each critical speed a record (order, mode, kind, whirl, rpm, frequency_hz): the floats go
    # through float64 variables, exact up to representation (pytest.approx refuses nested records)
    assert len(back.critical) == len(res.critical)
    for b, r in zip(back.critical, res.critical):
        assert b.keys() == r.keys()
        for k, v in r.items():
            assert b[k] == (pytest.approx(v, rel=1e-12) if isinstance(v, float) else v), k
    np.testing.assert_allclose(back.bha_energy, res.bha_energy)


def test_tnd_and_broomstick_datasets_are_cf():
    ds = oc.tnd().to_dataset()
    assert_cf(ds)
    assert ds["tvd"].attrs["standard_name"] == "depth" and ds["tvd"].attrs["positive"] == "down"
    assert set(ds["buckling"].attrs["flag_meanings"].split()) == {"none", "sinusoidal", "helical"}
    assert_cf(oc.broomstick().to_dataset())


def test_lumped_dataset_is_cf():
    assert_cf(oc.lumped())


def test_torsion_dataset_is_cf():
    assert_cf(oc.torsion())


def test_transient_file_is_cf():
    assert_cf(oc.transient())


def test_the_check_finds_what_the_issue_named():
    import xarray as xr
    ds = xr.Dataset({"acc": ("t", [1.0], {"units": "g", "long_name": "acceleration"}),
                     "torque": ("t", [1.0], {"units": "N*m"}),
                     "speed": ("t", [1.0], {"units": "rev/min", "long_name": "spin"})},
                    attrs={"Conventions": "CF-1.6", "critical_speeds": "[{\"rpm\": 2.9}]"})
    found = "\n".join(check(ds))
    for what in ("CF-1.10", "acc: acceleration", "torque: no long_name", "speed: units 'rev/min'",
                 "critical_speeds: JSON"):
        assert what in found, what


def test_csv_headers_are_dataset_names_with_units(tmp_path):
    res = oc.tnd()
    ds = res.to_dataset()
    with res.to_csv(tmp_path / "tnd.csv").open() as fh:
        head = next(csv.reader(fh))
        row = next(csv.reader(fh))
    for h in head:
        name = h.split(" [")[0]
        assert name in ds.variables, h
        unit = ds[name].attrs.get("units")
        assert h == (f"{name} [{unit}]" if unit not in (None, "1") else name)
    # values rounded to 6 significant digits (drillstring.cf.CSV_DIGITS)
    assert all(len(v.replace("-", "").replace(".", "").split("e")[0].lstrip("0")) <= 6 for v in row[1:-1])

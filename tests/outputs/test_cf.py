"""Every result Dataset passes the CF check (cf_check.py); CSVs follow the one header style."""
import csv

import numpy as np
import pytest

import output_cases as oc
from cf_check import assert_cf, check
from drillstring.cf import header, parse_header, unit_token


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
    ds = oc.transient()
    assert_cf(ds)
    # monitor names are a text coordinate along monitor, not a JSON attribute
    assert "monitor_labels" not in ds.attrs
    lab = ds["monitor_label"]
    assert lab.dims == ("monitor",) and "monitor_label" in ds.coords and lab.attrs["long_name"]
    assert all(isinstance(x, str) and x for x in lab.values.tolist())
    from drillstring.transient.postprocess import monitor_labels
    assert monitor_labels(ds) == lab.values.tolist()
    # a file written before (the JSON attribute) still reads
    old = ds.drop_vars("monitor_label").assign_attrs(monitor_labels='["a", "b"]').isel(monitor=slice(0, 2))
    assert monitor_labels(old) == ["a", "b"]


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
        name, unit = parse_header(h)
        if name not in ds.variables:          # a name ending with its own token is not suffixed twice
            name, unit = h, None
        assert name in ds.variables, h
        assert h == header(name, ds[name].attrs.get("units")), h
    assert head[:4] == ["load_case", "md_m", "tvd_m", "inclination_deg"]
    assert "torque_N_m" in head and "normal_force_per_length_N_per_m" in head
    # values rounded to 6 significant digits (drillstring.cf.CSV_DIGITS)
    assert all(len(v.replace("-", "").replace(".", "").split("e")[0].lstrip("0")) <= 6 for v in row[1:-1])


@pytest.mark.parametrize("units, token", [
    ("m", "m"), ("N", "N"), ("N m", "N_m"), ("N/m", "N_per_m"), ("N m/m", "N_m_per_m"), ("m2", "m2"),
    ("kg m-3", "kg_per_m3"), ("degree", "deg"), ("degree/(30 m)", "deg_per_30m"), ("min-1", "rpm"),
    ("rad/s", "rad_per_s"), ("m s-2", "m_per_s2"), ("9.80665 m s-2", "g0"), ("Hz", "Hz"), ("1", ""),
    (None, "")])
def test_unit_tokens(units, token):
    # the spelling docs/outputs.md documents; the contract columns of issues 10 and 12 follow it
    assert unit_token(units) == token
    if token:
        assert parse_header(header("x", units)) == ("x", units)


def test_contract_columns_are_the_one_style():
    # stability.csv (issue 10) and steering.csv (issue 12) name these columns
    assert header("max_collision_force", "N") == "max_collision_force_N"
    assert header("contact_area", "m2") == "contact_area_m2"
    assert header("collisions_per_m", "m-1") == "collisions_per_m"     # not suffixed twice
    assert header("toolface", "degree") == "toolface_deg"
    assert parse_header("distance_from_bit_m") == ("distance_from_bit", "m")
    assert parse_header("component") == ("component", None)


def test_measured_csv_in_both_header_styles(tmp_path):
    from drillstring.post.compare import G, read_measured
    rows = ["0,1,9.80665", "0.01,2,0", "0.02,3,0"]
    a = tmp_path / "a.csv"
    a.write_text("\n".join(["time_s,radial_g,tangential_m_per_s2"] + rows))
    b = tmp_path / "b.csv"
    b.write_text("\n".join(["time [s],radial [g],tangential [m/s2]"] + rows))
    ma, mb = read_measured(a), read_measured(b)
    assert set(ma.channels) == set(mb.channels) == {"radial", "tangential"}
    np.testing.assert_array_equal(ma.channels["radial"], mb.channels["radial"])
    assert ma.channels["radial"][0] == G and ma.channels["tangential"][0] == 9.80665

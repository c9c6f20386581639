"""Result dataset, netCDF round trip, post-processing closed forms, figures."""
import json

import numpy as np
import pytest

from drillstring import __version__
from drillstring.lumped import LumpedParameters, load, parameters_of, plot_lumped, plot_study, run_lumped, save
from drillstring.lumped.postprocess import stick_slip_severity, whirl_angle, whirl_velocity


@pytest.fixture(scope="module")
def short():
    return run_lumped(LumpedParameters(wob="60 kN"), 2.0, dt_out=5e-3)


def test_dataset_is_self_describing(short):
    ds = short
    assert ds.sizes["time"] == 401 and float(ds.time[-1]) == pytest.approx(2.0)
    for name in ("z1", "x1", "y1", "phi1", "z2", "x2", "y2", "phi2", "phidot2", "r1", "r2",
                 "whirl_velocity1", "theta2", "bit_force", "normal_force1"):
        assert name in ds and "units" in ds[name].attrs
    assert ds.attrs["model"] == "lumped" and ds.attrs["drillstring_version"] == __version__
    assert ds.attrs["wob"] == 60e3
    assert json.loads(ds.attrs["parameters_json"])["wob"] == 60e3
    assert ds.attrs["derived_weight_axial"] == pytest.approx(60e3)


def test_netcdf_round_trip(short, tmp_path):
    path = save(short, tmp_path / "r.nc")
    back = load(path)
    np.testing.assert_array_equal(back["x2"].values, short["x2"].values)
    assert parameters_of(back) == parameters_of(short)


def test_whirl_of_a_circular_orbit():
    t = np.linspace(0, 2, 2001)
    w = -11.9  # backward whirl, rad/s
    x, y = 0.05 * np.cos(w * t + 1), 0.05 * np.sin(w * t + 1)
    xd, yd = -0.05 * w * np.sin(w * t + 1), 0.05 * w * np.cos(w * t + 1)
    np.testing.assert_allclose(whirl_velocity(x, y, xd, yd), w, rtol=1e-12)
    np.testing.assert_allclose(np.diff(whirl_angle(x, y)), w * (t[1] - t[0]), rtol=1e-9)
    assert whirl_velocity(np.zeros(3), np.zeros(3), np.ones(3), np.ones(3)).tolist() == [0, 0, 0]


def test_stick_slip_severity_of_a_sinusoid():
    t = np.linspace(0, 10, 100001)
    assert stick_slip_severity(6.0 + 3.0 * np.sin(2 * np.pi * t)) == pytest.approx(0.5, rel=1e-6)


def test_figures_are_written(short, tmp_path):
    paths = plot_lumped(short, tmp_path)
    paths += plot_study([short, short], ["a", "b"], tmp_path, name="wob")
    assert [p.name for p in paths] == ["lumped_string.png", "lumped_bha.png", "wob_string.png", "wob_bha.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)

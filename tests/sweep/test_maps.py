"""Operating-window limits: parsing with units, the combined window, limits from the case."""
import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from drillstring.errors import CaseError
from drillstring.sweep.maps import Limit, case_limits, default_limits, parse_limit, plot_maps, safe_window


def _ds(tmp_path=None):
    wob = np.array([4.0, 8.0, 12.0]) * 9806.65
    rpm = np.array([40.0, 80.0]) * 2 * np.pi / 60
    ds = xr.Dataset(coords={"operation.wob": ("operation.wob", wob, {"display_unit": "t", "display_factor": 9806.65}),
                            "operation.rpm": ("operation.rpm", rpm, {"display_unit": "rpm",
                                                                     "display_factor": 2 * np.pi / 60})})
    dims = ("operation.wob", "operation.rpm")
    ds["stick_slip_severity"] = (dims, np.array([[0.9, 0.3], [0.6, 0.2], [0.4, np.nan]]), {"units": "1"})
    ds["impact_force_max_N"] = (dims, np.array([[5e3, 30e3], [4e3, 25e3], [3e3, 1e3]]), {"units": "N"})
    ds["status"] = (dims, np.array([["ok", "ok"], ["ok", "ok"], ["ok", "failed"]]))
    ds.attrs.update(case_name="t", analysis="run", zip=0, sweep_dir=str(tmp_path),
                    base_case_json=json.dumps({"sweep": {"limits": {"impact_force_max_N": "<= 20 kN"}}}))
    return ds


def test_limits_parse_with_units_in_the_metrics_own_terms():
    lim = parse_limit("impact_force_max_N<=20kN")
    assert lim.value == 20e3 and lim.upper
    assert parse_limit("critical_speed_margin>=0.1").upper is False
    assert parse_limit("stick_slip_severity=0.5") == Limit("stick_slip_severity", 0.5, True, lim.text.replace(
        "impact_force_max_N", "stick_slip_severity").replace("20kN", "0.5"))
    with pytest.raises(CaseError, match="no metric"):
        parse_limit("nope<=1", ["stick_slip_severity"])
    with pytest.raises(CaseError, match="plain number"):
        parse_limit("stick_slip_severity<=5 kN")
    with pytest.raises(CaseError, match="METRIC<=VALUE"):
        parse_limit("stick_slip_severity")


def test_the_safe_window_meets_every_limit_and_leaves_out_failed_cases(tmp_path):
    ds = _ds(tmp_path)
    lims = default_limits(list(ds.data_vars)) + case_limits(ds)
    assert [lim.metric for lim in lims] == ["stick_slip_severity", "impact_force_max_N"]
    inside, per = safe_window(ds, lims)
    # severity <= 0.5 and impact <= 20 kN, case by case; the failed case is outside
    assert inside.tolist() == [[False, False], [False, False], [True, False]]
    assert per[lims[0].label].tolist() == [[False, True], [False, True], [True, False]]
    paths = plot_maps(ds, tmp_path, lims)
    assert {p.name for p in paths} == {"map_stick_slip_severity.png", "map_impact_force_max_N.png", "safe_window.png"}
    assert all(p.stat().st_size > 5000 for p in paths)


def test_maps_in_field_units(tmp_path, monkeypatch):
    """--units field: a force metric's colour bar in klbf (exact lbf), its limit contour at the
    same force; other metrics unchanged."""
    import matplotlib
    from matplotlib.figure import Figure

    from drillstring.display_units import display_units
    figs = {}
    monkeypatch.setattr(Figure, "savefig", lambda self, p, *a, **k: figs.__setitem__(Path(p).name, self))
    monkeypatch.setattr(matplotlib.pyplot, "close", lambda *a, **k: None)
    ds = _ds(tmp_path)
    lims = case_limits(ds)
    plot_maps(ds, tmp_path, lims, units=display_units("field"))
    fig = figs["map_impact_force_max_N.png"]
    cbar = [ax for ax in fig.axes if ax.get_label() == "<colorbar>"][0]
    assert cbar.get_ylabel() == "impact_force_max (klbf)"
    mesh = fig.axes[0].collections[0]
    lbf = 4.4482216152605               # N, exact (0.45359237 kg × 9.80665 m/s²)
    assert np.nanmax(mesh.get_array()) == pytest.approx(30e3 / lbf / 1e3, rel=1e-12)
    levels = [c.levels[0] for c in fig.axes[0].collections[1:] if hasattr(c, "levels")]
    assert levels == pytest.approx([20e3 / lbf / 1e3], rel=1e-12)
    assert [ax for ax in figs["map_stick_slip_severity.png"].axes
            if ax.get_label() == "<colorbar>"][0].get_ylabel() == "stick_slip_severity"

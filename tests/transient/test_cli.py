"""`drillstring run` and `drillstring plot` on a small case file; --resume continues a run."""
from __future__ import annotations

import xarray as xr
from typer.testing import CliRunner

from drillstring.cli import app

CASE = """
name = "cli collar"
[well]
survey = [{md = 0.0, inc = 0.0, azi = 0.0}, {md = 12.0, inc = 0.0, azi = 0.0}]
[[hole]]
kind = "open_hole"
diameter = "200 mm"
friction = 0.3
[string]
[[string.component]]
kind = "bit"
od = "152.4 mm"
length = "0.3 m"
[[string.component]]
kind = "drill_collar"
od = "120 mm"
id = "57.2 mm"
length = "fill"
[operation]
wob = "10 kN"
rpm = "60 rpm"
[mesh]
element_length = "1 m"
bha_element_length = "1 m"
[simulation]
run = "drilling"
duration = "0.03 s"
unbalance = "5 mm"
[simulation.output]
checkpoint_interval = "0.015 s"
"""


def test_run_plot_and_resume(tmp_path):
    case = tmp_path / "case.toml"
    case.write_text(CASE)
    out = tmp_path / "r.nc"
    runner = CliRunner()
    res = runner.invoke(app, ["run", str(case), "--out", str(out)])
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        assert ds.sizes["time"] == 21 and ds.attrs["complete"] == 1
    # resume with a longer duration continues from the last checkpoint (t = 0.03 s)
    res = runner.invoke(app, ["run", str(case), "--out", str(out), "--resume", "--duration", "0.045"])
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        assert ds.sizes["time"] == 31
        assert abs(float(ds["time"][-1]) - 0.045) < 1e-12
    res = runner.invoke(app, ["plot", str(out), "--out", str(tmp_path / "figs")])
    assert res.exit_code == 0, res.output
    for name in ("orbits.png", "monitors.png", "profiles.png", "surface.png"):
        assert (tmp_path / "figs" / name).stat().st_size > 10_000


def test_resume_without_checkpoint_is_an_error(tmp_path):
    case = tmp_path / "case.toml"
    case.write_text(CASE)
    res = CliRunner().invoke(app, ["run", str(case), "--out", str(tmp_path / "none.nc"), "--resume"])
    assert res.exit_code != 0
    assert "checkpoint" in str(res.exception) or "checkpoint" in res.output

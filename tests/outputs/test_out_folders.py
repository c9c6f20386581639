"""Default output folders out/<case-name>/<analysis>/, never another case's; the CSV style."""
import csv

from typer.testing import CliRunner

import output_cases as oc
from drillstring.cli import app


def test_default_folder_per_case_and_another_case_refused(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    riser = oc.EX / "deepwater_riser" / "case.toml"
    r = CliRunner().invoke(app, ["well", str(riser)])
    assert r.exit_code == 0, r.output
    folder = tmp_path / "out" / "deep-water-riser-and-drill-string"
    assert (folder / "well" / "trajectory.csv").exists()
    with (folder / "well" / "trajectory.csv").open() as fh:
        head = next(csv.reader(fh))
    assert head[:2] == ["md_m", "inclination_deg"]
    # the same case again is fine; another case file into that folder is refused in one line
    assert CliRunner().invoke(app, ["well", str(riser)]).exit_code == 0
    other = CliRunner().invoke(app, ["well", str(oc.EX / "jinqian_511_7_h1" / "case.toml"), "--out", str(folder)])
    assert other.exit_code != 0
    assert "another case file" in str(other.exception) + other.output


def test_bha_modes_of_a_bha_with_stabilizer_contact():
    res = oc.modal("bent_motor_well_b")
    assert res.physical and res.bha_modes is not None
    f = res.bha_modes["frequency"]
    assert f.size >= 3 and (f > 0).all() and (f[1:] >= f[:-1]).all()
    ds = res.to_dataset()
    assert ds["bha_frequency"].attrs["units"] == "Hz" and ds["bha_mode"].values[0] == 1

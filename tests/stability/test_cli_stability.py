"""`drillstring stability` end to end on a small case, the exact columns of stability.csv, the
figures, `--from` a results file, and the typed errors for bad input."""
from __future__ import annotations

import csv

import pytest
from typer.testing import CliRunner

from drillstring.cli import app
from drillstring.case import load_case
from drillstring.errors import CaseError
from drillstring.post.layout import with_centralizers
from drillstring.post.stability import COLUMNS

CASE = """
name = "stability collar"
[well]
survey = [{md = 0.0, inc = 0.0, azi = 0.0}, {md = 80.0, inc = 0.0, azi = 0.0}]
[[hole]]
kind = "open_hole"
diameter = "250 mm"
friction = 0.3
contact_stiffness = "2e8 N/m"
restitution = 0.6
contact_law = "seed002"
[hole.rock]
lithology = "dacite"
strength = "STRENGTH"
clay_thickness = "0.004 mm"
[string]
[[string.component]]
kind = "bit"
od = "250 mm"
length = "0.3 m"
[[string.component]]
kind = "drill_collar"
od = "203.2 mm"
id = "71.4 mm"
length = "30 m"
[[string.component]]
kind = "drill_pipe"
od = "149.2 mm"
id = "129.9 mm"
length = "fill"
[operation]
wob = "60 kN"
rpm = "80 rpm"
[mesh]
element_length = "4 m"
bha_element_length = "2 m"
[simulation]
run = "drilling"
duration = "0.04 s"
unbalance = "20 mm"
"""


def _main(monkeypatch, capsys, args):
    """The console script in-process: (exit code, stderr) — typed errors become one line, exit 2."""
    import sys

    from drillstring.cli import main
    monkeypatch.setattr(sys, "argv", ["drillstring", *args])
    with pytest.raises(SystemExit) as e:
        main()
    return e.value.code, capsys.readouterr().err


def _case(tmp_path, strength="79.5 MPa", name="case.toml"):
    p = tmp_path / name
    p.write_text(CASE.replace("STRENGTH", strength))
    return p


def test_stability_runs_and_writes_the_table_and_figures(tmp_path):
    case = _case(tmp_path)
    out = tmp_path / "st"
    r = CliRunner().invoke(app, ["stability", str(case), "--duration", "0.04", "-o", str(out)])
    assert r.exit_code == 0, r.output
    with (out / "stability.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert tuple(rows[0])[:len(COLUMNS)] == COLUMNS           # the columns, in order
    assert len(rows) > 10
    for name in ("stability_collisions.png", "stability_instability.png", "dangerous_intervals.csv"):
        assert (out / name).stat().st_size > 0
    # damaging force of a drill-pipe node by hand: 0.855 [σ] S, S from eqs. 8-11
    from drillstring.post.contact_area import contact_area
    dp = [r for r in rows if r["component"] == "drill pipe"][2]
    S = float(contact_area(0.25, 0.1492, 4e-6))
    assert float(dp["contact_area_m2"]) == pytest.approx(S, rel=1e-5)
    assert float(dp["damaging_force_N"]) == pytest.approx(0.855 * 79.5e6 * S, rel=1e-5)
    # --from the results file of that run gives the same table
    out2 = tmp_path / "st2"
    r2 = CliRunner().invoke(app, ["stability", str(case), "--from", str(out / "stability_transient.nc"),
                                  "-o", str(out2)])
    assert r2.exit_code == 0, r2.output
    assert (out2 / "stability.csv").read_text() == (out / "stability.csv").read_text()


@pytest.mark.parametrize("args, field", [
    (["--from", "CASEFILE"], "--from"),           # not a transient result
    (["--from", "NOFILE"], "--from"),
    (["--rop", "5 kg"], "--rop"),
])
def test_bad_command_input_is_one_line_naming_the_field(tmp_path, monkeypatch, capsys, args, field):
    case = _case(tmp_path)
    args = [str(case) if a == "CASEFILE" else str(tmp_path / "none.nc") if a == "NOFILE" else a for a in args]
    code, err = _main(monkeypatch, capsys, ["stability", str(case), *args, "-o", str(tmp_path / "o")])
    assert code == 2 and field in err and "Traceback" not in err, err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("strength", ["2000 MPa", "-5 MPa"])
def test_rock_out_of_physical_range_names_the_field(tmp_path, monkeypatch, capsys, strength):
    code, err = _main(monkeypatch, capsys, ["stability", str(_case(tmp_path, strength)), "-o", str(tmp_path / "o")])
    assert code == 2 and "rock.strength" in err and "Traceback" not in err, err


@pytest.mark.parametrize("line, field", [('clay_thickness = "0.004 mm"', 'clay_thickness = "80 mm"'),
                                         ('lithology = "dacite"', 'fatigue_factors = [0.6, 0.8, 0.5]')])
def test_clay_and_fatigue_out_of_range_name_the_field(tmp_path, monkeypatch, capsys, line, field):
    p = tmp_path / "bad.toml"
    text = CASE.replace("STRENGTH", "79.5 MPa")
    p.write_text(text.replace(line, field if "clay" in field else line + "\n" + field))
    code, err = _main(monkeypatch, capsys, ["stability", str(p), "-o", str(tmp_path / "o")])
    name = field.split(" =")[0]
    assert code == 2 and f"rock.{name}" in err and "Traceback" not in err, err


def test_case_without_rock_names_the_hole_section(tmp_path, monkeypatch, capsys):
    p = tmp_path / "norock.toml"
    text = CASE.replace("STRENGTH", "79.5 MPa")
    a, b = text.index("[hole.rock]"), text.index("[string]")
    p.write_text(text[:a] + text[b:])
    code, err = _main(monkeypatch, capsys, ["stability", str(p), "-o", str(tmp_path / "o")])
    assert code == 2 and "hole[0].rock" in err, err


def test_centralizer_outside_the_string_is_a_typed_error(tmp_path):
    case = load_case(_case(tmp_path))
    with pytest.raises(CaseError, match=r"centralizer\[0\].distance_from_bit"):
        with_centralizers(case, [(120.0, 0.25)])               # beyond the 30 m of collars
    with pytest.raises(CaseError, match=r"centralizer\[1\].od"):
        with_centralizers(case, [(10.0, 0.25), (20.0, 0.26)])   # larger than the hole
    moved = with_centralizers(case, [(10.55, 0.249)])
    st = [p for p in moved.drillstring().components if p.kind == "stabilizer"]
    assert len(st) == 1 and st[0].contact_od == pytest.approx(0.249)
    assert moved.drillstring().bit_md - (st[0].md_top + st[0].md_bottom) / 2 == pytest.approx(10.55)

"""Field display units, --units and --version on the CLI, Case.replace, results as DataFrames."""
from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drillstring.case import load_case
from drillstring.cli import app
from drillstring.display_units import QUANTITIES, display_units
from drillstring.errors import CaseError
from drillstring.units import parse_quantity

CASE = Path(__file__).resolve().parents[1] / "report" / "small_case.toml"

# exact definitions (NIST SP 811): ft = 0.3048 m, in = 0.0254 m, lbf = 4.4482216152605 N,
# US gallon = 3.785411784e-3 m3, lb = 0.45359237 kg, psi = lbf/in2
FT, IN, LBF, GAL, LB = 0.3048, 0.0254, 4.4482216152605, 3.785411784e-3, 0.45359237


@pytest.mark.parametrize("quantity, si, shown", [
    ("depth", 1000 * FT, 1000.0),
    ("diameter", 8.5 * IN, 8.5),
    ("force", 30e3 * LBF, 30.0),                                  # klbf
    ("torque", 8000 * FT * LBF, 8000.0),                          # ft·lbf
    ("density", 10 * LB / GAL, 10.0),                             # ppg
    ("dls", np.radians(2.0) / (100 * FT), 2.0),                   # °/100 ft
    ("force_per_length", 100 * LBF / FT, 100.0),
    ("stress", 30e3 * LBF / IN ** 2, 30.0),                       # ksi
    ("velocity", 90 * FT / 60, 90.0),                             # ft/min
])
def test_field_factors_against_exact_definitions(quantity, si, shown):
    u = display_units("field")
    # 1e-12: exact definitions on both sides, floating point only
    assert u(si, quantity) == pytest.approx(shown, rel=1e-12)


def test_si_display_and_round_trip_through_case_units():
    s, f = display_units("si"), display_units("field")
    assert s(parse_quantity("3 deg/30 m", "curvature"), "dls") == pytest.approx(3.0, rel=1e-12)
    assert s(parse_quantity("60 rpm", "angular_velocity"), "rotary_speed") == pytest.approx(60.0, rel=1e-12)
    # what a case file reads in field units shows back as written
    for text, kind, q in (("12.5 ppg", "density", "density"), ("35 klbf", "force", "force"),
                          ("3 deg/100 ft", "curvature", "dls"), ("8-1/2 in", "length", "diameter")):
        value = float(text.split()[0]) if "-" not in text.split()[0] else 8.5
        assert f(parse_quantity(text, kind), q) == pytest.approx(value, rel=1e-12), text
    assert f.label("hook load", "force") == "hook load (klbf)"
    assert f.column("md", "depth") == "md_ft"
    assert set(QUANTITIES) >= {"depth", "diameter", "force", "torque", "density", "dls"}
    with pytest.raises(CaseError, match="--units"):
        display_units("imperial")


def test_case_default_and_option():
    case = load_case(CASE)
    assert case.display_units == "field"
    assert display_units(None, case).system == "field"
    assert display_units("si", case).system == "si"      # the option wins over the case


def test_version():
    r = CliRunner().invoke(app, ["--version"])
    assert r.exit_code == 0 and r.output.startswith("drillstring ")


def test_tnd_table_in_field_units(tmp_path):
    r = CliRunner().invoke(app, ["tnd", str(CASE), "--out", str(tmp_path), "--depths", "0", "--units", "field"])
    assert r.exit_code == 0, r.output
    assert "klbf" in r.output and "ft·lbf" in r.output and "kN" not in r.output
    header = (tmp_path / "tnd_summary.csv").read_text().splitlines()[0]
    assert "hook_load_klbf" in header and "surface_torque_ft_lbf" in header and "md_ft" not in header


def test_replace_typo_and_bad_value_are_case_errors():
    case = load_case(CASE)
    with pytest.raises(CaseError, match="no field 'wobb' in operation"):
        case.replace(**{"operation.wobb": 1.0})
    with pytest.raises(CaseError, match="hole has items 0–1"):
        case.replace(**{"hole.5.friction": 0.1})
    with pytest.raises(CaseError, match="friction"):
        case.replace(**{"operation.friction": 5.0})
    with pytest.raises(CaseError, match="force"):
        case.replace(**{"operation.wob": "3 kg"})


def test_replace_friction_precedence(caplog):
    case = load_case(CASE)        # casing friction 0.2 of its own, open hole from operation (0.3)
    with caplog.at_level(logging.WARNING, logger="drillstring"):
        c2 = case.replace(**{"operation.friction": 0.25})
    assert [s.friction for s in c2.hole().sections] == [0.2, 0.25]
    assert "keep theirs" in caplog.text and "hole.0" in caplog.text
    c3 = case.replace(friction=0.15)
    assert [s.friction for s in c3.hole().sections] == [0.15, 0.15] and c3.operation.friction == 0.15


def test_results_as_dataframes():
    from drillstring.tnd import broomstick_case, evaluate_case
    case = load_case(CASE)
    res = evaluate_case(case)
    df = res.to_dataframe()
    assert list(df.index.names) == ["load_case", "md"]
    ds = res.to_dataset()
    name = [v for v in df.columns if ds[v].dims == ("load_case", "md")][0]
    np.testing.assert_array_equal(df[name].to_numpy(), ds[name].values.ravel())
    summary = res.to_dataframe("load_case")
    assert len(summary) == len(res.names)
    b = broomstick_case(case, n_depths=4, frictions=[0.2, 0.3])
    assert len(b.to_dataframe()) == 2 * len(b.cases) * 4
    with pytest.raises(ValueError, match="tables are over"):
        res.to_dataframe(("nope",))


def test_bare_rpm_in_a_case_file_is_warned(tmp_path, caplog):
    text = CASE.read_text().replace('rpm = "60 rpm"', "rpm = 60")
    assert "rpm = 60\n" in text
    p = tmp_path / "case.toml"
    p.write_text(text)
    with caplog.at_level(logging.WARNING, logger="drillstring"):
        case = load_case(p)
    # a bare number is SI (rad/s): kept, but the reader is told what it became
    assert case.operation.rpm == 60.0
    assert "rpm = 60 is a bare number, read as SI rad/s (573 rpm)" in caplog.text
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="drillstring"):
        load_case(CASE)
        case.replace(**{"operation.rpm": 6.0})      # Python API values are SI: no warning
    assert "bare number" not in caplog.text


def test_plot_of_a_non_transient_file_is_one_line(tmp_path):
    import xarray as xr
    p = tmp_path / "odd.nc"
    xr.Dataset({"a": ("x", np.arange(3.0))}).to_netcdf(p, engine="h5netcdf")
    r = CliRunner().invoke(app, ["plot", str(p)])
    assert r.exit_code != 0 and isinstance(r.exception, CaseError) and "not a results file" in str(r.exception)


def test_operation_mode_is_the_transient_run_default(caplog):
    from drillstring.transient.spec import simulation_spec
    case = load_case(CASE)
    sim = {k: v for k, v in case.simulation.items() if k != "run"}
    base = case.replace(simulation=sim)
    assert simulation_spec(base.replace(**{"operation.mode": "off_bottom"})).run == "off_bottom"
    with pytest.raises(CaseError, match="operation.mode"):
        simulation_spec(base.replace(**{"operation.mode": "sliding"}))
    # an explicit simulation.run wins, and the disagreement is said
    with caplog.at_level(logging.WARNING, logger="drillstring"):
        assert simulation_spec(case.replace(**{"operation.mode": "off_bottom"})).run == "drilling"
    assert "differs from operation.mode" in caplog.text


def test_csv_rows_in_field_units():
    rows = [{"load_case": "pick_up", "hook_load_N": 30e3 * LBF, "surface_torque_N_m": 8000 * FT * LBF,
             "md_m": 1000 * FT, "od_mm": 8.5 * IN * 1e3, "dls_deg_per_30m": 3.0, "iterations": 7}]
    out = display_units("field").csv_rows(rows)[0]
    # exact definitions on both sides (1e-12); the 30 m → 100 ft rate: 3°/30 m × 30.48/30
    assert out["hook_load_klbf"] == pytest.approx(30.0, rel=1e-12)
    assert out["surface_torque_ft_lbf"] == pytest.approx(8000.0, rel=1e-12)
    assert out["md_ft"] == pytest.approx(1000.0, rel=1e-12)
    assert out["od_in"] == pytest.approx(8.5, rel=1e-12)
    assert out["dls_deg_per_100ft"] == pytest.approx(3.0 * 30.48 / 30.0, rel=1e-12)
    assert out["load_case"] == "pick_up" and out["iterations"] == 7
    assert display_units("si").csv_rows(rows) == rows
    # the bracket style is still read on input
    assert display_units("field").csv_rows([{"md [m]": 1000 * FT}])[0]["md_ft"] == pytest.approx(1000.0, rel=1e-12)

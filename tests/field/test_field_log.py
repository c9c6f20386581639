"""Reading rig logs: units from the header (CSV, second header row, LAS 2.0) and bad input refused
with typed errors that name the column (issue 18)."""
import numpy as np
import pytest

from drillstring.errors import CaseError, UnitError
from drillstring.field import check_depths, read_log

LBF = 4.4482216152605        # N, exact by definition of the pound-force
FT = 0.3048                  # m, exact


def _write(tmp_path, text, name="log.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_csv_units_in_header_are_converted_to_si(tmp_path):
    p = _write(tmp_path, "time [min], Bit Depth (ft), hook_load [klbf], torque [kft.lbf], block_speed [ft/min], "
                         "rpm [rpm], wob [t]\n"
                         "0, 1000, 150, 10, 60, 0, 0\n"
                         "0.5, 1010, 151, 11, -60, 80, 2\n")
    lg = read_log(p)
    # exact unit definitions: only float rounding of the conversion factors remains
    assert lg.time == pytest.approx([0.0, 30.0], rel=1e-12)
    assert lg.bit_depth == pytest.approx([1000 * FT, 1010 * FT], rel=1e-12)
    assert lg.hook_load == pytest.approx([150e3 * LBF, 151e3 * LBF], rel=1e-12)
    assert lg.surface_torque == pytest.approx([10e3 * FT * LBF, 11e3 * FT * LBF], rel=1e-12)
    assert lg.block_speed == pytest.approx([60 * FT / 60, -60 * FT / 60], rel=1e-12)
    assert lg.rpm == pytest.approx([0.0, 80 * 2 * np.pi / 60], rel=1e-12)
    assert lg.wob == pytest.approx([0.0, 2 * 9806.65], rel=1e-12)      # tonne-force, as the papers write WOB
    assert lg.headers["bit_depth"] == "Bit Depth (ft)"


def test_csv_second_header_row_and_semicolons_with_decimal_commas(tmp_path):
    p = _write(tmp_path, "time;depth;hkld\ns;m;kN\n0;1500,5;800,25\n1;1500,7;801\n")
    lg = read_log(p)
    assert lg.bit_depth == pytest.approx([1500.5, 1500.7])     # a plain 'depth' column is the bit depth
    assert lg.hook_load == pytest.approx([800.25e3, 801e3])


def test_las_log(tmp_path):
    las = """~Version
VERS. 2.0 :
WRAP. NO :
~Well
NULL. -999.25 :
~Curve
TIME .S :
DBTM .M : bit depth
HKLD .KLB : hook load
TQA .KN.M : surface torque
~ASCII
0 1000.0 150.0 5.0
1 1000.5 -999.25 5.5
"""
    lg = read_log(_write(tmp_path, las, "trip.las"))
    assert lg.bit_depth == pytest.approx([1000.0, 1000.5])
    assert lg.hook_load[0] == pytest.approx(150e3 * LBF, rel=1e-12)
    assert np.isnan(lg.hook_load[1])                      # LAS NULL is a gap
    assert lg.surface_torque == pytest.approx([5e3, 5.5e3])


def test_log_without_depth_is_refused(tmp_path):
    p = _write(tmp_path, "time [s], hook_load [kN]\n0, 100\n1, 101\n")
    with pytest.raises(CaseError, match="bit depth") as exc:
        read_log(p)
    assert "log.csv: columns" in exc.value.field


def test_missing_unit_names_the_column(tmp_path):
    p = _write(tmp_path, "time [s], bit_depth [m], hook_load\n0, 1000, 100\n1, 1001, 101\n")
    with pytest.raises(UnitError, match="no unit") as exc:
        read_log(p)
    assert "'hook_load'" in exc.value.field


def test_unknown_unit_names_the_column(tmp_path):
    p = _write(tmp_path, "time [s], bit_depth [m], hook_load [kg/s]\n0, 1000, 100\n1, 1001, 101\n")
    with pytest.raises(UnitError) as exc:
        read_log(p)
    assert "'hook_load [kg/s]'" in exc.value.field


def test_non_monotone_time_names_column_and_line(tmp_path):
    p = _write(tmp_path, "time [s], bit_depth [m], hook_load [kN]\n0, 1000, 100\n2, 1001, 101\n1, 1002, 102\n")
    with pytest.raises(CaseError, match="time must increase") as exc:
        read_log(p)
    assert "'time [s]'" in exc.value.field and "line 4" in exc.value.field
    assert exc.value.value == "1 s"                 # the value as the file wrote it


def test_depth_beyond_td_names_column_and_value_in_file_units(tmp_path):
    p = _write(tmp_path, "time [s], bit_depth [ft], hook_load [kN]\n0, 9000, 100\n1, 9900, 101\n")
    lg = read_log(p)
    with pytest.raises(CaseError, match="beyond the well's TD") as exc:
        check_depths(lg, td=3000.0)                  # 9900 ft = 3017.5 m
    assert "'bit_depth [ft]'" in exc.value.field and "line 3" in exc.value.field
    assert exc.value.value == "9900 ft"


def test_text_in_a_number_column_names_column_and_line(tmp_path):
    p = _write(tmp_path, "time [s], bit_depth [m], hook_load [kN]\n0, 1000, 100\n1, 1001, abc\n")
    with pytest.raises(CaseError, match="expected a number") as exc:
        read_log(p)
    assert "'hook_load [kN]', line 3" in exc.value.field


def test_cli_refuses_bad_log_in_one_line(tmp_path, monkeypatch, capsys):
    import sys

    from drillstring.cli import main
    from field_synth import CASE
    p = _write(tmp_path, "time [s], bit_depth [m], hook_load\n0, 1000, 100\n1, 1001, 101\n")
    monkeypatch.setattr(sys, "argv", ["drillstring", "calibrate", str(CASE), str(p), "-o", str(tmp_path / "o")])
    with pytest.raises(SystemExit) as exc:
        main()
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert "hook_load" in err and "no unit" in err


def test_name_unit_headers_as_the_package_writes_them(tmp_path):
    p = _write(tmp_path, "time_s,bit_depth_ft,hook_load_klbf,surface_torque_ft_lbf,rpm\n0,1000,150,9000,0\n"
                         "1,1001,151,9100,60\n")
    lg = read_log(p)
    assert lg.bit_depth == pytest.approx([1000 * FT, 1001 * FT], rel=1e-12)
    assert lg.hook_load[0] == pytest.approx(150e3 * LBF, rel=1e-12)
    assert lg.surface_torque[1] == pytest.approx(9100 * FT * LBF, rel=1e-12)
    assert lg.rpm[1] == pytest.approx(2 * np.pi, rel=1e-12)      # 'rpm' is its own unit

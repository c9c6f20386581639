"""WITSML 1.4.1 log XML in (issue 18): a slice of the bundled synthetic log read as WITSML equals
the same samples read from the CSV; depth- and date-time-indexed logs in oilfield units; typed
errors naming the curve."""
import datetime as dt
import re

import numpy as np
import pytest

from drillstring.errors import CaseError, UnitError
from drillstring.field import read_log
from drillstring.field.witsml import write_witsml_log

from field_synth import ROOT

CSV = ROOT / "examples" / "field_calibration" / "field_log_synthetic.csv"
FIXTURE = ROOT / "tests" / "field" / "data" / "field_log_slice_witsml.xml"
SLICE = slice(9990, 10440)          # examples/field_calibration/make_witsml_slice.py
CHANNELS = ("time", "bit_depth", "hook_load", "surface_torque", "block_speed", "rpm", "wob")


@pytest.fixture(scope="module")
def csv_slice():
    lg = read_log(CSV)
    keep = np.zeros(lg.n, bool)
    keep[SLICE] = True
    return lg.select(keep)


def test_witsml_fixture_equals_the_csv_reading_of_the_same_samples(csv_slice):
    xml = read_log(FIXTURE)
    assert xml.n == csv_slice.n == 450
    for ch in CHANNELS:
        # the fixture holds the CSV's decimals (10 significant digits of 6-digit values): bit for bit
        np.testing.assert_array_equal(getattr(xml, ch), getattr(csv_slice, ch), err_msg=ch)
    assert xml.headers["hook_load"] == "HKLD" and xml.units["surface_torque"] == "kN.m"


def test_fixture_is_what_the_script_writes(csv_slice, tmp_path):
    out = write_witsml_log(csv_slice, tmp_path / "slice.xml", name="field_log_synthetic.csv samples 9990-10439")
    assert out.read_text() == FIXTURE.read_text()


def test_classification_of_the_witsml_slice_equals_the_csv(csv_slice):
    from drillstring.field import classify
    a, b = classify(read_log(FIXTURE)), classify(csv_slice)
    assert list(a.names()) == list(b.names()) and np.array_equal(a.keep, b.keep)
    assert set(a.names()) >= {"slack_off", "pick_up", "rotating_off_bottom", "rotary_drilling", "in_slips"}


def test_date_time_index_in_field_units(csv_slice, tmp_path):
    start = dt.datetime(2026, 12, 15, 1, 0, 0, tzinfo=dt.timezone.utc)
    path = write_witsml_log(csv_slice, tmp_path / "dt.xml", units="field", start=start)
    text = path.read_text()
    assert "<indexType>date time</indexType>" in text and "klbf" in text and "kft.lbf" in text
    lg = read_log(path)
    # date-times become seconds from the first sample (the CSV's times start at 9990 s)
    np.testing.assert_array_equal(lg.time, csv_slice.time - csv_slice.time[0])
    for ch in ("bit_depth", "hook_load", "surface_torque", "block_speed", "wob"):
        # written in ft, klbf, kft·lbf, ft/min to 10 digits and converted back: 1e-9 relative is that rounding
        np.testing.assert_allclose(getattr(lg, ch), getattr(csv_slice, ch), rtol=1e-9, atol=1e-12, err_msg=ch)


def test_depth_index(csv_slice, tmp_path):
    # the first trip-out stand of the slice: bit depth decreasing while picking up
    lg = read_log(CSV)
    k0 = int(np.argmax(lg.bit_depth)) + 60          # 2950 m, moving up at 0.76 m/s
    seg = np.zeros(lg.n, bool)
    seg[k0:k0 + 13] = True
    part = lg.select(seg)
    assert np.all(np.diff(part.bit_depth) < 0)
    lg_x = read_log(write_witsml_log(part, tmp_path / "md.xml", index="depth"))
    assert "measured depth" in (tmp_path / "md.xml").read_text()
    for ch in CHANNELS:
        np.testing.assert_array_equal(getattr(lg_x, ch), getattr(part, ch), err_msg=ch)


def _edit(tmp_path, pattern, repl, count=1):
    text = FIXTURE.read_text()
    new, n = re.subn(pattern, repl, text, count=count)
    assert n, pattern
    path = tmp_path / "bad.xml"
    path.write_text(new)
    return path


def test_missing_index_curve_names_it(tmp_path):
    path = _edit(tmp_path, r"<indexCurve>TIME</indexCurve>", "<indexCurve>DEPT</indexCurve>")
    with pytest.raises(CaseError, match=r"index curve 'DEPT'.*TIME,DBTM,HKLD"):
        read_log(path)


def test_unknown_unit_names_the_curve(tmp_path):
    path = _edit(tmp_path, r"<unit>kN</unit>", "<unit>bananas</unit>")       # the first kN: HKLD's
    path.write_text(path.read_text().replace("<unitList>s,m,kN,", "<unitList>s,m,bananas,"))
    with pytest.raises(UnitError, match=r"curve 'HKLD'.*bananas"):
        read_log(path)


def test_unit_list_and_curve_info_disagreeing_names_the_curve(tmp_path):
    path = _edit(tmp_path, r"<unitList>s,m,kN,", "<unitList>s,m,klbf,")
    with pytest.raises(CaseError, match=r"curve 'HKLD'.*klbf.*disagree"):
        read_log(path)


def test_row_with_a_value_missing_names_the_curve_and_line(tmp_path):
    path = _edit(tmp_path, r"<data>9995,([^<]*),[^,<]*</data>", r"<data>9995,\1</data>")
    with pytest.raises(CaseError, match=r"<data> row 6, line \d+.*curve 'SWOB' and after have no value"):
        read_log(path)


def test_text_in_a_number_curve_names_curve_and_line(tmp_path):
    path = _edit(tmp_path, r"<data>9993,2938.5,[^,]*,", "<data>9993,2938.5,lots,")
    with pytest.raises(CaseError, match=r"curve 'HKLD', <data> row 4, line \d+"):
        read_log(path)


def test_null_values_are_gaps_and_time_must_increase(tmp_path):
    path = _edit(tmp_path, r"<data>9993,2938.5,[^,]*,", "<data>9993,2938.5,-999.25,")
    lg = read_log(path)
    assert np.isnan(lg.hook_load[3]) and np.isfinite(lg.hook_load[[2, 4]]).all()
    path = _edit(tmp_path, r"<data>9993,", "<data>9991,")
    with pytest.raises(CaseError, match=r"curve 'TIME', line \d+"):
        read_log(path)


def test_a_trajectory_is_not_a_log(tmp_path):
    path = tmp_path / "traj.xml"
    path.write_text('<trajectorys xmlns="http://www.witsml.org/schemas/1series" version="1.4.1.1"><trajectory>'
                    '<trajectoryStation><md uom="m">0</md><incl uom="dega">0</incl><azi uom="dega">0</azi>'
                    '</trajectoryStation></trajectory></trajectorys>')
    with pytest.raises(CaseError, match="no WITSML <log>.*trajectory"):
        read_log(path)
    path.write_text('<!DOCTYPE x [<!ENTITY a "b">]><logs/>')
    with pytest.raises(CaseError, match="DOCTYPE"):
        read_log(path)

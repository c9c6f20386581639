"""Survey files beyond comma CSV: delimiters, a units row, usft, LAS 2.0, WITSML 1.4.1, refusals.

Every format is written here from ISCWSA test well #2 (feet, a turn through north; the file in
tests/data/surveys with its reference TVD) and read back; the trajectory must reproduce the
reference TVD as the CSV reader does (0.05 ft: the well's angles are printed rounded).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drillstring.case import case_from_dict
from drillstring.errors import CaseError
from drillstring.well.survey_file import read_survey
from drillstring.well.trajectory import Trajectory

DATA = Path(__file__).resolve().parents[1] / "data" / "surveys"
FT = 0.3048                      # international foot, exact
USFT = 1200 / 3937               # US survey foot, exact


@pytest.fixture(scope="module")
def well2():
    ref = np.genfromtxt(DATA / "iscwsa2_wellpath_md_inc_azi_tvd.csv", delimiter=",", names=True)
    return ref


def _check_tvd(md, inc, azi, ref, foot=FT):
    tvd = Trajectory(md, inc, azi).tvd / foot
    # 0.05 ft: the angles of ISCWSA well #2 are printed rounded (tests/foundation)
    assert np.max(np.abs(tvd - ref["tvd"])) < 0.05


def _rows(ref, fmt="{:g}"):
    return [(fmt.format(a), fmt.format(b), fmt.format(c)) for a, b, c in zip(ref["md"], ref["inc_deg"], ref["azi_deg"])]


def test_semicolon_decimal_comma_units_row(tmp_path, well2):
    lines = ["MD;Inc;Azi", "ft;deg;deg"] + [";".join(r).replace(".", ",") for r in _rows(well2, "{:.4f}")]
    p = tmp_path / "s.txt"
    p.write_text("\n".join(lines))
    _check_tvd(*read_survey(p), well2)


def test_tab_units_in_header(tmp_path, well2):
    lines = ["Measured Depth (ft)\tInclination (deg)\tAzimuth Grid (deg)"] + ["\t".join(r) for r in _rows(well2)]
    p = tmp_path / "s.tsv"
    p.write_text("\n".join(lines))
    _check_tvd(*read_survey(p), well2)


def test_whitespace_units_row_in_brackets(tmp_path, well2):
    lines = ["# exported by a survey tool", "MD   INC   AZI", "(ft) (deg) (deg)"] + ["  ".join(r) for r in _rows(well2)]
    p = tmp_path / "s.dat"
    p.write_text("\n".join(lines))
    _check_tvd(*read_survey(p), well2)


def test_us_survey_foot(tmp_path, well2):
    p = tmp_path / "s.csv"
    p.write_text("\n".join(["md_usft,inc_deg,azi_deg"] + [",".join(r) for r in _rows(well2)]))
    md, inc, azi = read_survey(p)
    # 1 usft = 1200/3937 m: 2 ppm longer than the foot (0.02 ft over 10 000 ft)
    np.testing.assert_allclose(md, well2["md"] * USFT, rtol=1e-12)
    _check_tvd(md, inc, azi, well2, foot=USFT)


def test_header_without_unit_refused_unless_survey_units(tmp_path, well2):
    p = tmp_path / "s.csv"
    p.write_text("\n".join(["md,inc,azi"] + [",".join(r) for r in _rows(well2)]))
    with pytest.raises(CaseError, match="no unit"):
        read_survey(p)
    _check_tvd(*read_survey(p, "ft"), well2)
    _check_tvd(*read_survey(p, {"md": "ft", "inc": "deg"}), well2)
    # a given unit that contradicts the file's is refused, not silently chosen
    q = tmp_path / "t.csv"
    q.write_text("\n".join(["md (m),inc,azi"] + [",".join(r) for r in _rows(well2)]))
    with pytest.raises(CaseError, match="survey_units"):
        read_survey(q, "ft")
    with pytest.raises(CaseError, match="keys are md, inc, azi"):
        read_survey(p, {"depth": "ft"})


def _las(ref, depth_unit="F") -> str:
    head = f"""~VERSION INFORMATION
 VERS.   2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0
 WRAP.    NO : ONE LINE PER DEPTH STEP
~WELL INFORMATION
 STRT.{depth_unit}  0.0 : START DEPTH
 STOP.{depth_unit}  {ref['md'][-1]:.1f} : STOP DEPTH
 STEP.{depth_unit}  0.0 : STEP
 NULL.    -999.25 : NULL VALUE
 WELL.    ISCWSA 2 : WELL
~CURVE INFORMATION
 DEPT.{depth_unit}      : MEASURED DEPTH
 INC .DEG    : INCLINATION
 AZI .DEG    : AZIMUTH
~ASCII
"""
    return head + "\n".join(f"{a:.4f} {b:.4f} {c:.4f}" for a, b, c in zip(ref["md"], ref["inc_deg"], ref["azi_deg"]))


def test_las_deviation_survey(tmp_path, well2):
    p = tmp_path / "dev.las"
    p.write_text(_las(well2))
    _check_tvd(*read_survey(p), well2)
    # the same in metres
    q = tmp_path / "dev_m.las"
    m = well2.copy()
    m["md"] = well2["md"] * FT
    q.write_text(_las(m, "M"))
    md, *_ = read_survey(q)
    np.testing.assert_allclose(md, well2["md"] * FT, atol=1e-4)   # 4 decimals written


def _witsml(ref, uom="ft") -> str:
    st = "".join(f"""
   <trajectoryStation uid="s{k}"><typeTrajStation>unknown</typeTrajStation>
    <md uom="{uom}">{a:.4f}</md><incl uom="dega">{b:.4f}</incl><azi uom="dega">{c:.4f}</azi></trajectoryStation>"""
                 for k, (a, b, c) in enumerate(zip(ref["md"], ref["inc_deg"], ref["azi_deg"])))
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<trajectorys xmlns="http://www.witsml.org/schemas/1series" version="1.4.1.1">
 <trajectory uidWell="w1" uidWellbore="wb1" uid="t1">
  <nameWell>ISCWSA 2</nameWell><nameWellbore>ISCWSA 2</nameWellbore><name>definitive</name>{st}
 </trajectory>
</trajectorys>"""


def test_witsml_141_trajectory(tmp_path, well2):
    p = tmp_path / "traj.xml"
    p.write_text(_witsml(well2))
    _check_tvd(*read_survey(p), well2)
    # stations out of order are sorted by MD
    text = _witsml(well2)
    a, b = text.index('<trajectoryStation uid="s1"'), text.index('<trajectoryStation uid="s2"')
    c = text.index('<trajectoryStation uid="s3"')
    swapped = text[:a] + text[b:c] + text[a:b] + text[c:]
    p.write_text(swapped)
    _check_tvd(*read_survey(p), well2)


def test_witsml_refusals(tmp_path, well2):
    p = tmp_path / "bad.xml"
    p.write_text('<?xml version="1.0"?><!DOCTYPE x [<!ENTITY a "aaaa">]><trajectorys/>')
    with pytest.raises(CaseError, match="DOCTYPE"):
        read_survey(p)
    p.write_text(_witsml(well2).replace(' uom="ft"', "", 1))
    with pytest.raises(CaseError, match="uom"):
        read_survey(p)
    p.write_text("<trajectorys><trajectory>")
    with pytest.raises(CaseError, match="XML"):
        read_survey(p)


def test_case_reads_survey_units(tmp_path, well2):
    p = tmp_path / "s.csv"
    p.write_text("\n".join(["md,inc,azi"] + [",".join(r) for r in _rows(well2)]))
    base = {"name": "x", "well": {"survey_file": "s.csv"},
            "hole": [{"diameter": "8-1/2 in"}],
            "string": {"component": [{"kind": "bit", "od": "8-1/2 in"},
                                     {"kind": "drill_collar", "od": "6-1/2 in", "id": "2-13/16 in", "length": "90 ft"}],
                       "reaches_surface": False}}
    with pytest.raises(CaseError, match="survey_units"):
        case_from_dict(base, base_dir=tmp_path)
    base["well"]["survey_units"] = "ft"
    case = case_from_dict(base, base_dir=tmp_path)
    assert case.td == pytest.approx(well2["md"][-1] * FT)
    # fractional inches: 8-1/2 in = 0.2159 m, 2-13/16 in = 71.4375 mm
    assert case.hole().sections[0].diameter == pytest.approx(0.2159, abs=1e-12)
    assert case.drillstring().components[1].id == pytest.approx(0.0714375, abs=1e-12)

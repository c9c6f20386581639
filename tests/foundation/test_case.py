"""Case files: units, the Python API, and every class of bad input with its message."""
import re
import textwrap
from pathlib import Path

import numpy as np
import pytest

from drillstring.case import case_from_dict, load_case
from drillstring.errors import CaseError
from drillstring.units import parse_quantity

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*/case.toml"))

BASE = textwrap.dedent('''
    name = "test well"
    [well]
    survey = [
      { md = "0 m", inc = "0 deg", azi = "0 deg" },
      { md = "1000 m", inc = "0 deg", azi = "0 deg" },
      { md = "2000 m", inc = "60 deg", azi = "10 deg" },
    ]
    [[hole]]
    diameter = "8.5 in"
    [string]
    [[string.component]]
    kind = "bit"
    od = "8.5 in"
    [[string.component]]
    kind = "drill_collar"
    od = "6.5 in"
    id = "2.8125 in"
    length = "90 m"
    [[string.component]]
    kind = "stabilizer"
    od = "6.5 in"
    id = "2.8125 in"
    blade_od = "8.375 in"
    length = "1.5 m"
    [[string.component]]
    kind = "drill_pipe"
    catalogue = "5 in DP 19.5 ppf"
    length = "fill"
    [operation]
    wob = "16 t"
    rpm = "60 rpm"
''')


def _write(tmp_path, text, name="case.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def _bad(tmp_path, old, new):
    assert old in BASE, old
    return _write(tmp_path, BASE.replace(old, new, 1))


def test_units_of_the_papers():
    assert parse_quantity("152.4 mm", "length") == pytest.approx(0.1524)
    assert parse_quantity("6 in", "length") == pytest.approx(0.1524)
    assert parse_quantity("30 klbf", "force") == pytest.approx(133446.6, rel=1e-6)
    assert parse_quantity("16 t", "force") == pytest.approx(16 * 1000 * 9.80665)  # tonne-force
    assert parse_quantity("60 rpm", "angular_velocity") == pytest.approx(2 * np.pi)
    assert parse_quantity("3 deg/30 m", "curvature") == pytest.approx(np.radians(3) / 30)
    assert parse_quantity("2 deg/100 ft", "curvature") == pytest.approx(np.radians(2) / 30.48)
    assert parse_quantity("1.2 sg", "density") == pytest.approx(1200.0)
    assert parse_quantity("1200 kg/m3", "density") == pytest.approx(1200.0)
    assert parse_quantity("10 ppg", "density") == pytest.approx(1198.26, rel=1e-4)
    assert parse_quantity("19.5 ppf", "linear_mass") == pytest.approx(29.02, rel=1e-3)
    assert parse_quantity(0.25, "length") == 0.25  # bare numbers are SI


def test_load_base_case_and_values(tmp_path):
    case = load_case(_write(tmp_path, BASE))
    assert case.operation.wob == pytest.approx(156906.5, rel=1e-6)
    assert case.operation.rpm == pytest.approx(2 * np.pi)
    ds = case.drillstring()
    assert ds.bit_md == pytest.approx(2000.0)
    assert ds.top_md == pytest.approx(0.0, abs=1e-9)
    dp = ds.components[-1]
    assert dp.length == pytest.approx(2000 - 0.0 - 90 - 1.5)  # bit has length 0 by default
    assert dp.tool_joint_od == pytest.approx(6.625 * 0.0254)


def test_python_api_builds_the_same_case(tmp_path):
    import tomllib

    data = tomllib.loads(BASE)
    c1 = case_from_dict(data)
    c2 = load_case(_write(tmp_path, BASE))
    assert c1.model_dump() == c2.model_dump()
    c3 = c1.replace(**{"operation.wob": 50e3, "mud.density": 1200.0})
    assert c3.operation.wob == 50e3 and c3.mud.density == 1200.0
    assert c1.operation.wob != 50e3  # frozen original untouched


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.parent.name for p in EXAMPLES])
def test_every_example_loads_and_says_its_source(path):
    case = load_case(path)
    if case.source.startswith("synthetic"):
        # a synthetic example (no published data exists for it) names the issue that specifies it
        assert re.search(r"\(issue \d+\)", case.source)
        return
    # one example per seed, plus external validation cases that name their section
    assert re.search(r"seed 00[0-4]|validation README section \d", case.source)
    assert "Table" in case.source or "section" in case.source


# ---------------------------------------------------------------- bad input, one test per class
def _raises(path, field, *words):
    with pytest.raises(CaseError) as exc:
        load_case(path)
    msg = str(exc.value)
    assert str(path) in msg, msg  # names the file
    assert field in msg, msg      # names the field
    for w in words:
        assert w in msg, msg      # names the value and what is allowed
    return exc.value


def test_unknown_unit(tmp_path):
    p = _bad(tmp_path, 'od = "6.5 in"', 'od = "6.5 zorks"')
    _raises(p, "string.component[1].od", "6.5 zorks", "unknown unit")


def test_unit_of_the_wrong_dimension(tmp_path):
    p = _bad(tmp_path, 'wob = "16 t"', 'wob = "16 m"')
    e = _raises(p, "operation.wob", "16 m", "expected a force")
    assert isinstance(e, CaseError)


def test_negative_length(tmp_path):
    p = _bad(tmp_path, 'length = "90 m"', 'length = "-90 m"')
    _raises(p, "string.component[1]", "-90", "must be ≥ 0")


def test_md_that_does_not_increase(tmp_path):
    p = _bad(tmp_path, '{ md = "2000 m"', '{ md = "900 m"')
    _raises(p, "well.survey[2].md", "900", "must increase")


def test_inclination_outside_0_180(tmp_path):
    p = _bad(tmp_path, 'inc = "60 deg"', 'inc = "190 deg"')
    _raises(p, "well.survey[2].inc", "190", "0–180°")


def test_component_larger_than_the_hole(tmp_path):
    p = _bad(tmp_path, 'blade_od = "8.375 in"', 'blade_od = "8.75 in"')
    _raises(p, "string.component[2].blade_od", "larger than the hole", "222.2 mm", "215.9 mm")


def test_string_longer_than_the_well(tmp_path):
    p = _bad(tmp_path, 'length = "fill"', 'length = "2500 m"')
    _raises(p, "string.component", "longer than the well")


def test_bit_depth_beyond_td(tmp_path):
    p = _bad(tmp_path, 'rpm = "60 rpm"', 'rpm = "60 rpm"\nbit_depth = "2500 m"')
    _raises(p, "operation.bit_depth", "2500", "beyond TD")


def test_bend_angle_on_a_collar(tmp_path):
    p = _bad(tmp_path, 'length = "90 m"', 'length = "90 m"\nbend_angle = "1.5 deg"')
    _raises(p, "string.component[1]", "bend_angle", "only allowed on a motor")


def test_unknown_field_and_missing_field(tmp_path):
    p = _bad(tmp_path, 'wob = "16 t"', 'wob = "16 t"\nweight_on_bit = "1 t"')
    _raises(p, "operation.weight_on_bit", "unknown field")
    p = _bad(tmp_path, 'diameter = "8.5 in"', 'friction = 0.2')
    _raises(p, "hole[0].diameter", "required")


def test_bad_catalogue_name_and_negative_friction(tmp_path):
    p = _bad(tmp_path, '"5 in DP 19.5 ppf"', '"5 in DP 99 ppf"')
    _raises(p, "catalogue", "not in the catalogue")
    p = _bad(tmp_path, 'rpm = "60 rpm"', 'rpm = "60 rpm"\nfriction = -0.1')
    _raises(p, "operation.friction", "-0.1", "within 0–2")


def test_not_toml(tmp_path):
    p = _write(tmp_path, "name = [unclosed")
    _raises(p, "toml", "not valid TOML")

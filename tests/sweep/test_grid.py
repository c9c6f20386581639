"""Grids: --vary lists and ranges with units, product and zip, typed errors for bad specs."""
import math
from pathlib import Path

import pytest

from drillstring.case import load_case
from drillstring.errors import CaseError
from drillstring.sweep.grid import Grid, apply_values, field_value, parse_vary

ROOT = Path(__file__).resolve().parents[2]
RISER = ROOT / "examples" / "deepwater_riser" / "case.toml"
TF = 9806.65          # N per tonne-force (exact by definition)
RPM = 2 * math.pi / 60


@pytest.fixture(scope="module")
def case():
    return load_case(RISER)


def test_list_with_units_is_converted_by_the_case(case):
    a = parse_vary(case, "operation.wob=4t,8t,12t")
    assert a.field == "operation.wob" and a.unit == "t"
    assert a.si == pytest.approx((4 * TF, 8 * TF, 12 * TF), rel=1e-15)   # one conversion, float round-off only
    assert a.display == pytest.approx((4.0, 8.0, 12.0), rel=1e-15)


def test_range_is_n_points_inclusive_in_the_unit_of_start(case):
    a = parse_vary(case, "operation.rpm=40rpm:120rpm:5")
    assert a.display == pytest.approx((40, 60, 80, 100, 120), rel=1e-14)
    assert a.si == pytest.approx(tuple(r * RPM for r in (40, 60, 80, 100, 120)), rel=1e-14)
    step = parse_vary(case, "operation.rpm=40rpm:120rpm:20rpm")
    assert step.si == pytest.approx(a.si, rel=1e-14)
    mixed = parse_vary(case, "operation.wob=4t:39.2266kN:2")     # STOP in another unit
    assert mixed.display == pytest.approx((4.0, 4.0), rel=1e-9)


def test_plain_numbers_and_list_items(case):
    a = parse_vary(case, "hole.1.friction=0.1:0.4:4")
    assert a.si == (0.1, 0.2, 0.3, 0.4)       # 12 significant digits remove linspace's 0.30000000000000004
    assert field_value(apply_values(case, {"hole.1.friction": 0.35}), "hole.1.friction") == 0.35


def test_open_table_fields_are_created_and_read_through_their_model(case):
    bare = case.replace(simulation=None)
    a = parse_vary(bare, "simulation.duration=0.1s,200ms")
    assert a.si == pytest.approx((0.1, 0.2), rel=1e-15)


def test_product_and_zip(case):
    g = Grid.build(case, ["operation.wob=4t:24t:6", "operation.rpm=40rpm:120rpm:5"])
    assert g.shape == (6, 5) and len(g) == 30 and g.dims == ("operation.wob", "operation.rpm")
    pts = list(g.points())
    assert len(pts) == 30 and pts[7].index == (1, 2) and pts[7].changes == {"operation.wob": "8 t",
                                                                           "operation.rpm": "80 rpm"}
    z = Grid.build(case, ["operation.wob=4t,8t", "operation.rpm=40rpm,60rpm"], zip=True)
    assert z.shape == (2,) and z.dims == ("case",)
    assert [p.changes for p in z.points()][1] == {"operation.wob": "8t", "operation.rpm": "60rpm"}
    assert Grid.from_dict(g.to_dict()) == g


@pytest.mark.parametrize("spec, field, words", [
    ("operation.wobb=4t", "--vary", "not a field"),
    ("operation.wob=4 kg", "operation.wob", "expected a force"),
    ("operation.wob=-4t", "operation.wob", "must be ≥ 0"),
    ("operation.wob", "--vary", "FIELD=VALUES"),
    ("operation.rpm=40rpm:120rpm", "--vary", "START:STOP:N"),
    ("operation.rpm=40rpm:120rpm:0", "--vary", "≥ 1"),
    ("operation.rpm=120rpm:40rpm:20rpm", "--vary", "towards STOP"),
    ("hole.7.friction=0.2", "--vary", "not a field"),
])
def test_bad_specs_are_typed_errors_naming_field_and_value(case, spec, field, words):
    with pytest.raises(CaseError) as e:
        parse_vary(case, spec)
    assert e.value.field == field and words in str(e.value)


def test_zip_needs_equal_lengths_and_fields_vary_once(case):
    with pytest.raises(CaseError, match="equal lengths"):
        Grid.build(case, ["operation.wob=4t,8t", "operation.rpm=40rpm"], zip=True)
    with pytest.raises(CaseError, match="varied once"):
        Grid.build(case, ["operation.wob=4t", "operation.wob=8t"])

"""The quick path of :func:`drillstring.units.parse_quantity` ("number unit" without pint) gives
bit for bit what pint gives, for every unit of its table and every quantity in the bundled cases."""
from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest

from drillstring import units
from drillstring.errors import UnitError

ROOT = Path(__file__).resolve().parents[2]
# plain decimals, exponents, integers, zero, values of the bundled cases: every spelling the quick
# path accepts (its regular expression) in a few magnitudes
NUMBERS = ("1", "0", "0.0", "71.4", "19.5", "0.3", "2844", "1.5e2", "4e6", "2E-3", "3.", ".5", "215.9",
           "0.09625", "1234567.891", "16", "60", "7850")


def _pint(text: str, kind: str) -> float:
    return units._parse_pint(text, kind, "value", units.DIMENSIONS[kind][1])


@pytest.mark.parametrize("kind", sorted(units._FAST))
def test_every_quick_unit_equals_pint_exactly(kind):
    for unit in units._FAST[kind]:
        for number in NUMBERS + tuple("-" + n for n in NUMBERS if float(n) != 0.0):
            text = f"{number} {unit}"
            assert units._fast(text, kind) is not None, text
            # exact equality: the quick path must not change a case's values (or its hash)
            assert units.parse_quantity(text, kind) == _pint(text, kind), text


def test_quick_dogleg_rates_equal_pint_exactly():
    for number in NUMBERS[:-3] + ("3.9668344", "-2.5"):
        for per in ("30 m", "100 ft", "10 m", "1 m", "0.5 ft"):
            text = f"{number} deg/{per}"
            if float(number) != 0.0:
                assert units._fast(text, "curvature") is not None, text
            assert units.parse_quantity(text, "curvature") == _pint(text, "curvature"), text


def test_signed_zero_and_odd_spellings_go_through_pint():
    for text in ("-0 m", "-0.0 m", "+5 m", "05 m", " 6 in", "6  in", "6in", "٣ m", "3 deg/0 m", "0 deg/30 m"):
        assert units._fast(text, "curvature" if "deg/" in text else "length") is None, text


def _strings(node):
    if isinstance(node, dict):
        for v in node.values():
            yield from _strings(v)
    elif isinstance(node, list):
        for v in node:
            yield from _strings(v)
    elif isinstance(node, str):
        yield node


def test_bundled_case_quantities_equal_pint_exactly():
    seen = 0
    for path in sorted(ROOT.glob("examples/*/*.toml")):
        for text in _strings(tomllib.loads(path.read_text())):
            for kind in units._FAST:
                if units._fast(text, kind) is not None:
                    assert units.parse_quantity(text, kind) == _pint(text, kind), (path.name, text)
                    seen += 1
    assert seen > 100   # the examples are written in these units: the test covers them


def test_what_the_quick_path_leaves_to_pint_still_works_and_fails_the_same():
    assert units.parse_quantity("3 deg/30 m", "curvature") == _pint("3 deg/30 m", "curvature")
    assert units.parse_quantity("8-1/2 in", "length") == pytest.approx(0.2159, rel=1e-15)
    assert units.parse_quantity("-5 m", "length") == -5.0
    for bad, kind in (("6 in", "force"), ("1e999 m", "length"), ("5 furlongs_per_fortnightx", "length")):
        with pytest.raises(UnitError):
            units.parse_quantity(bad, kind)
    # the table's units are read by pint too (no entry that only the quick path knows)
    for kind, table in units._FAST.items():
        for unit in table:
            assert re.fullmatch(r"\S+", unit)
            _pint(f"1 {unit}", kind)


def test_display_factors_without_pint_equal_pint_exactly():
    from drillstring import display_units as du
    for (si_unit, unit), factor in du._SI_FACTORS.items():
        pint_factor = float((units.ureg.Quantity(1.0, si_unit) / units.ureg.Quantity(unit)).to("dimensionless").magnitude)
        assert factor == pint_factor, (si_unit, unit)
        assert du._factor.__wrapped__(si_unit, unit) == factor

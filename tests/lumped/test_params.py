"""Validation of the lumped-model inputs (seed 001, Table 1) and the adapter from a case."""
import math
from pathlib import Path

import pytest

from drillstring.errors import CaseError
from drillstring.lumped import LumpedParameters, lumped_parameters
from drillstring.lumped.from_case import lumped_from_case, string_fields_from_case

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "pz5_2d"


def test_defaults_are_table_1():
    p = LumpedParameters()
    assert p.inclination == pytest.approx(math.radians(60))
    assert p.top_drive_speed == pytest.approx(2 * math.pi)
    assert (p.clearance_string, p.clearance_bha, p.clearance_stabilizer) == (0.09625, 0.0571, 0.02)
    assert (p.formation_stiffness, p.bit_radius, p.wob) == (4e6, 0.1651, 40e3)


def test_units_are_parsed():
    p = LumpedParameters(wob="100 kN", inclination="30 deg", top_drive_speed="120 rpm", clearance_bha="57.1 mm")
    assert p.wob == pytest.approx(1e5)
    assert p.inclination == pytest.approx(math.pi / 6)
    assert p.top_drive_speed == pytest.approx(4 * math.pi)
    assert p.clearance_bha == pytest.approx(0.0571)


@pytest.mark.parametrize("field, value, words", [
    ("clearance_string", 0.0, "> 0"),
    ("clearance_bha", "-1 mm", "> 0"),
    ("clearance_stabilizer", 0.0, "> 0"),
    ("inclination", "0 deg", "(0, 89]"),
    ("inclination", "90 deg", "(0, 89]"),
    ("inclination", "95 deg", "(0, 89]"),
    ("wob", "1 kN", "neutral point"),
    ("wob", "3 kg", "force"),
    ("static_friction", 0.2, "dynamic_friction"),
])
def test_bad_parameters_raise_case_error(field, value, words):
    with pytest.raises(CaseError) as err:
        LumpedParameters(**{field: value})
    assert err.value.field == f"lumped.{field}"
    assert words in str(err.value)


def test_wob_limit_is_the_buoyed_bha_weight():
    # W2 = rho A2 g (1 - rho_f/rho) cos(alpha) l2, computed here by hand from Table 1
    a2 = math.pi / 4 * (0.1016**2 - 0.0932**2)
    w2 = 7850 * a2 * 9.8 * (1 - 1500 / 7850) * 0.5 * 45
    LumpedParameters(wob=w2 * 1.001)
    with pytest.raises(CaseError, match="neutral point"):
        LumpedParameters(wob=w2 * 0.999)


def test_unknown_key_and_file_named():
    with pytest.raises(CaseError) as err:
        lumped_parameters({"wobb": "40 kN"}, file="case.toml")
    assert err.value.field == "lumped.wobb" and err.value.file == "case.toml"


def test_replace_revalidates():
    p = LumpedParameters()
    assert p.replace(wob="60 kN").wob == 60e3
    with pytest.raises(CaseError):
        p.replace(clearance_bha=0.0)


def test_lumped_table_file_validates():
    import tomllib
    table = tomllib.loads((EXAMPLE / "lumped_table.toml").read_text())["lumped"]
    p = lumped_parameters(table)
    assert p.wall_stiffness == 5e7 and p.wob == 40e3


def test_from_case_example():
    case_file = EXAMPLE / "case.toml"
    from drillstring.case import load_case
    case = load_case(case_file)
    p = lumped_from_case(case)
    assert p.inclination == pytest.approx(math.radians(60), abs=1e-9)
    assert p.bit_radius == pytest.approx(0.1651)
    assert p.wob == pytest.approx(case.operation.wob)
    # the case's 8.5 in collars weigh more along the hole than the 40 kN WOB carries
    fields = string_fields_from_case(case)
    assert fields["clearance_bha"] == pytest.approx(0.05715, abs=1e-6)
    with pytest.raises(CaseError, match="neutral point"):
        lumped_from_case(case, use_case_string=True)

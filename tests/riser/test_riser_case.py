"""The [riser] and [sea] tables of the bundled deep-water case, and their typed errors."""
from pathlib import Path

import pytest

from drillstring.case import load_case
from drillstring.errors import CaseError
from drillstring.riser.spec import riser_setup

CASE = Path(__file__).resolve().parents[2] / "examples" / "deepwater_riser" / "case.toml"


def test_example_tables_follow_the_riser_hole_section():
    case = load_case(CASE)
    riser, sea = riser_setup(case)
    assert riser.length == pytest.approx(300.0) and riser.id == pytest.approx(0.48)   # Table 1, from [[hole]]
    assert sea.loads == "paper" and sea.wave.period == pytest.approx(3.0)


@pytest.mark.parametrize("field,value,match", [
    ("sea.water_depth", "400 m", "sea.water_depth"),                  # deeper than the riser reaches
    ("riser.top_tension_factor", -0.5, "riser.top_tension_factor"),
    ("riser.id", "470 mm", "riser.id"),                               # not the bore the string sees
    ("riser.bottom_joint", "hinged", "riser.bottom_joint"),
    ("sea.wave.model", "cnoidal", "sea.wave.model"),
    ("riser.length", "250 m", "riser.length"),                        # not the riser hole section's
    ("sea.current.exponent", -0.2, "sea.current.exponent"),
    ("sea.morison.cd", -1.0, "sea.morison.cd"),
    ("sea.wave.order", 0, "sea.wave.order"),
])
def test_bad_riser_and_sea_input_is_a_case_error(field, value, match):
    case = load_case(CASE)
    table, *path = field.split(".")
    data = dict(getattr(case, table))
    d = data
    for p in path[:-1]:
        d[p] = dict(d[p])
        d = d[p]
    d[path[-1]] = value
    case = case.replace(**{table: data})
    with pytest.raises(CaseError, match=match):
        riser_setup(case)


def test_riser_command_writes_its_tables_and_figures(tmp_path):
    from typer.testing import CliRunner

    from drillstring.cli import app
    r = CliRunner().invoke(app, ["riser", str(CASE), "--out", str(tmp_path), "--duration", "0.2", "--dt", "0.05"])
    assert r.exit_code == 0, r.output
    for name in ("riser_profile.csv", "riser_modes.csv", "riser_time.csv", "riser_envelope.png", "riser_time.png",
                 "riser_modes.png"):
        assert (tmp_path / name).stat().st_size > 0
    head = (tmp_path / "riser_profile.csv").read_text().splitlines()[0]
    assert head.startswith("md_m,elevation_m,static_north_m")   # name_unit (drillstring.cf.header)
    # the modes the command reports are the riser's: 0.0685 Hz first (README)
    modes = (tmp_path / "riser_modes.csv").read_text().splitlines()
    assert abs(float(modes[1].split(",")[1]) - 0.0685) < 5e-4

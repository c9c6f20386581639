"""The measured points on the broomstick charts (PNG and HTML report) and the calibrate command on
the bundled synthetic log (issue 18)."""
import numpy as np
import pytest
from typer.testing import CliRunner

from field_synth import CASE, ROOT

LOG = ROOT / "examples" / "field_calibration" / "field_log_synthetic.csv"


@pytest.fixture(scope="module")
def measured(trip):
    from drillstring.field import classify
    from drillstring.field.figures import measured_points
    return measured_points(classify(trip.log), trip.log)


@pytest.fixture(scope="module")
def broom(field_case):
    from drillstring.tnd import broomstick_case
    return broomstick_case(field_case, frictions=(0.2, 0.3), n_depths=6, spacing=30.0)


def test_measured_points_by_load_case(trip, measured):
    assert set(measured) == {"pick_up", "slack_off", "rotating_off_bottom"}
    for depth, hook, torque in measured.values():
        assert depth.shape == hook.shape == torque.shape and depth.size > 100
    # pick-up is heavier than slack-off at the same depth: the points are the right way round
    assert np.median(measured["pick_up"][1]) > np.median(measured["slack_off"][1])


def test_png_broomstick_draws_the_log(broom, measured):
    from drillstring.tnd import plot_broomstick
    fig = plot_broomstick(broom, "t", measured=measured)
    dots = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_marker() == "." and ln.get_xdata().size > 100]
    assert len(dots) == 4        # hook load of three load cases and the rotating torque
    plain = plot_broomstick(broom, "t")
    assert not [ln for ax in plain.axes for ln in ax.get_lines() if ln.get_marker() == "."]


def test_html_broomstick_draws_the_log(broom, measured, field_case):
    from drillstring.display_units import display_units
    from drillstring.report.figures import broomstick_figure
    fig = broomstick_figure(broom, display_units("si", field_case), title="t", measured=measured)
    names = [tr.name for tr in fig.data if tr.mode == "markers"]
    assert names == ["pick up, measured", "slack off, measured", "rotating off bottom, measured",
                     "rotating off bottom, measured"]


def test_calibrate_command_on_the_bundled_log(tmp_path):
    from drillstring.case import load_case
    from drillstring.cli import app
    out = tmp_path / "cal"
    r = CliRunner().invoke(app, ["calibrate", str(CASE), str(LOG), "--sections", "cased,open", "-o", str(out),
                                 "--spacing", "10"])
    assert r.exit_code == 0, r.output
    for name in ("calibration.csv", "residuals.csv", "residuals_by_depth.csv", "classified.csv", "calibration.png",
                 "calibrated_case.toml"):
        assert (out / name).is_file(), name
    new = load_case(out / "calibrated_case.toml")
    # the log was made with 0.20 / 0.30 at 1 m stations; at 10 m the fit is within 5e-4 (the study's figure)
    assert [h.friction for h in new.hole_sections] == pytest.approx([0.20, 0.30], abs=1e-3)
    head = (out / "calibration.csv").read_text().splitlines()[0]
    assert head.split(",")[:3] == ["parameter", "sections", "families"] and "lo95" in head
    assert "bit_depth_m" in (out / "residuals.csv").read_text().splitlines()[0]

"""Robust loss (``--loss soft_l1|huber``) and display units of ``drillstring calibrate`` (issue 18).

A tight spot (25 kN overpull and set-down while the bit is at 2400–2460 m, in the open hole)
pulls a least-squares fit of the open-hole factor by several 1e-3; the robust fits stay at the
true factor, and their M-estimator sandwich intervals still cover it on plain noise.
"""
import csv
from dataclasses import replace

import numpy as np
import pytest
from typer.testing import CliRunner

from drillstring.errors import CaseError
from drillstring.field import calibrate
from drillstring.field.synthetic import write_log_csv

from field_synth import CASE, FIT_GRID, SPACING


@pytest.fixture(scope="module")
def tight(trip):
    clean = dict(trip.clean)
    at = (clean["depth"] >= 2400.0) & (clean["depth"] <= 2460.0)
    hook = clean["hook"].copy()
    hook[at & (trip.truth == "pick_up")] += 25e3
    hook[at & (trip.truth == "slack_off")] -= 25e3
    clean["hook"] = hook
    return replace(trip, clean=clean)


@pytest.mark.parametrize("seed", [3, 4])
def test_robust_fit_is_closer_to_the_true_factors_than_least_squares_at_a_tight_spot(field_case, trip, tight, seed):
    lg = tight.with_noise(seed, hook_noise=3e3, torque_noise=0.3e3)
    fits = {loss: calibrate(field_case, lg, spacing=SPACING, grid_step=FIT_GRID, loss=loss).values
            for loss in ("linear", "soft_l1", "huber")}
    true = trip.frictions["open"]
    err_lin = abs(fits["linear"]["open"] - true)
    # measured: least squares 3.5e-3 / 4.7e-3 off (seeds 3 / 4), robust 1e-4 to 4e-4: the tight spot
    # is 60 m of 1300 m of open hole at ~8 noise levels; least squares cannot be near the truth
    assert err_lin > 2e-3, fits
    for loss in ("soft_l1", "huber"):
        err = abs(fits[loss]["open"] - true)
        assert err < 0.3 * err_lin, (loss, fits)
        # the cased factor is not disturbed beyond its noise (std about 1.3e-3 with the tight spot)
        assert abs(fits[loss]["cased"] - trip.frictions["cased"]) < 3e-3, (loss, fits)


def test_robust_interval_holds_the_true_factor_at_the_tight_spot(field_case, trip, tight):
    lg = tight.with_noise(3, hook_noise=3e3, torque_noise=0.3e3)
    cal = calibrate(field_case, lg, spacing=SPACING, grid_step=FIT_GRID, loss="soft_l1")
    for p in cal.parameters:
        assert p.lo95 <= trip.frictions[p.name] <= p.hi95, p
    # the tight spot is still flagged: the robust noise scale is the rig's, not inflated by it
    flagged = {(r["load_case"], r["depth_top_m"]) for r in cal.depth_bins() if r["departure"]}
    assert {(c, d) for c in ("pick_up", "slack_off") for d in (2400.0, 2430.0)} <= flagged


def test_robust_intervals_cover_on_plain_noise(field_case, trip):
    """Sandwich intervals of the M-estimator: 15 seeds x 2 factors x 2 losses at 3 kN / 0.3 kN·m."""
    model, inside, z = None, [], []
    for seed in range(15):
        lg = trip.with_noise(100 + seed, hook_noise=3e3, torque_noise=0.3e3)
        for loss in ("soft_l1", "huber"):
            cal = calibrate(field_case, lg, spacing=SPACING, grid_step=FIT_GRID, model=model, loss=loss)
            model = cal.model
            for p in cal.parameters:
                inside.append(p.lo95 <= trip.frictions[p.name] <= p.hi95)
                z.append((p.value - trip.frictions[p.name]) / p.std)
    # 60 intervals (pairs share noise) at a true 95 %: below 85 % with probability < 1 %
    assert np.mean(inside) >= 0.85, np.mean(inside)
    assert 0.7 < np.sqrt(np.mean(np.square(z))) < 1.4


def test_robust_on_clean_noise_agrees_with_least_squares(field_case, trip):
    lg = trip.with_noise(3, hook_noise=3e3, torque_noise=0.3e3)
    lin = calibrate(field_case, lg, spacing=SPACING, grid_step=FIT_GRID)
    rob = calibrate(field_case, lg, spacing=SPACING, grid_step=FIT_GRID, loss="huber")
    for a, b in zip(lin.parameters, rob.parameters):
        # on normal noise Huber's estimate differs from least squares by a fraction of a std error
        assert abs(a.value - b.value) < 0.5 * a.std, (a, b)
        assert 0.8 < b.std / a.std < 1.3          # ~96 % efficiency: intervals a little wider, not narrower


def test_unknown_loss_is_refused(field_case, trip):
    with pytest.raises(CaseError, match="--loss"):
        calibrate(field_case, trip.log, spacing=SPACING, grid_step=FIT_GRID, loss="cauchy_bad")


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_units_field_tables_and_figure(field_case, trip, tmp_path):
    from drillstring.cli import app
    from drillstring.field import read_log
    log = write_log_csv(trip.log, tmp_path / "trip.csv")
    out = tmp_path / "field"
    r = CliRunner().invoke(app, ["calibrate", str(CASE), str(log), "-o", str(out), "--spacing", str(SPACING),
                                 "--grid-step", str(FIT_GRID), "--units", "field", "--loss", "huber",
                                 "--no-write-case"])
    assert r.exit_code == 0, r.output
    assert "klbf" in r.output and "ft·lbf" in r.output
    # the same fit in SI, in process (same file, options and loss: the same numbers)
    cal = calibrate(field_case, read_log(log), spacing=SPACING, grid_step=FIT_GRID, loss="huber")
    si, fi = cal.residual_rows(), _rows(out / "residuals.csv")
    assert len(si) == len(fi)
    assert list(fi[0]) == ["sample", "load_case", "bit_depth_ft", "hook_load_measured_klbf", "hook_load_model_klbf",
                           "hook_load_residual_klbf", "surface_torque_measured_ft_lbf", "surface_torque_model_ft_lbf",
                           "surface_torque_residual_ft_lbf"]
    ft, klbf, ftlbf = 0.3048, 4448.2216152605, 1.3558179483314004       # exact definitions (NIST SP 811)
    for a, b in zip(si[:50], fi[:50]):
        # the table carries 6 significant digits: 1e-5 relative is its rounding, nothing else
        assert float(b["bit_depth_ft"]) == pytest.approx(a["bit_depth_m"] / ft, rel=1e-5)
        assert float(b["hook_load_model_klbf"]) == pytest.approx(a["hook_load_model_N"] / klbf, rel=1e-5)
    rot = [(a, b) for a, b in zip(si, fi) if a["load_case"] == "rotating_off_bottom"][:20]
    assert rot
    for a, b in rot:
        assert float(b["surface_torque_measured_ft_lbf"]) == pytest.approx(a["surface_torque_measured_N_m"] / ftlbf,
                                                                           rel=1e-5)
    bins = _rows(out / "residuals_by_depth.csv")[0]
    assert {"depth_top_ft", "depth_bottom_ft", "mean_residual_klbf", "std_error_ft_lbf"} <= set(bins)
    # friction factors are dimensionless: the same numbers as in SI
    table = {row["parameter"]: row for row in _rows(out / "calibration.csv")}
    for p in cal.parameters:
        assert float(table[p.name]["friction"]) == pytest.approx(p.value, rel=1e-5)
        assert float(table[p.name]["hi95"]) == pytest.approx(p.hi95, rel=1e-5)
    assert "bit_depth_ft" in _rows(out / "classified.csv")[0]
    assert (out / "calibration.png").is_file()


def test_units_field_figure_axes(field_case, trip):
    from drillstring.display_units import display_units
    from drillstring.field.figures import plot_calibration
    cal = calibrate(field_case, trip.log, spacing=SPACING, grid_step=FIT_GRID)
    fig = plot_calibration(cal, units=display_units("field"))
    ax_h, ax_t, ax_r, ax_q = fig.axes[:4]
    assert ax_h.get_xlabel() == "hook load (klbf)" and ax_t.get_xlabel() == "surface torque (ft·lbf)"
    assert ax_r.get_xlabel().endswith("(klbf)") and ax_q.get_xlabel().endswith("(ft·lbf)")
    assert ax_h.get_ylabel() == "bit depth, MD (ft)"
    lo, hi = ax_h.get_ylim()
    assert lo > hi                                    # depth down
    fig.canvas.draw()
    ticks = [float(t.get_text().replace("−", "-").replace(",", "")) for t in ax_h.get_yticklabels() if t.get_text()]
    # tick labels are feet: the trip reaches ~3000 m = 9843 ft
    assert max(ticks) > 9000.0

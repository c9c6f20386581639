"""Friction factors of two hole sections recovered from synthetic logs (issue 18).

The checks: the fitted factors lie within their reported 95 % intervals in at least 90 % of
seeded trials at several noise levels; the model on a depth grid is the tnd model; the fitted
factors are written back into a valid case file; a two-section fit of 3000 samples is fast.
"""
import time

import numpy as np
import pytest

from drillstring.errors import CaseError
from drillstring.field import ModelGrid, calibrate, resolve_sections
from drillstring.tnd import LoadCase, evaluate
from drillstring.tnd.adapter import case_stations

from field_synth import CASE, FIT_GRID, ROOT, SPACING

# hook-load noise (N) and torque noise (N*m): a quiet, a typical and a noisy rig sensor; each half
# white and half correlated over 5 s (heave, filters), plus a 5 % stick-slip oscillation of the torque
NOISE = [(1e3, 0.1e3), (3e3, 0.3e3), (10e3, 1e3)]
TRIALS = 17     # per noise level: 51 trials, 102 intervals


def test_known_factors_within_their_95_percent_intervals_in_90_percent_of_trials(field_case, trip):
    model, inside, z = None, [], []
    for hook_noise, torque_noise in NOISE:
        for seed in range(TRIALS):
            lg = trip.with_noise(seed, hook_noise=hook_noise, torque_noise=torque_noise)
            cal = calibrate(field_case, lg, sections="cased,open", spacing=SPACING, grid_step=FIT_GRID, model=model)
            model = cal.model                     # same trip, same grid: the stations are built once
            for p in cal.parameters:
                true = trip.frictions[p.name]
                inside.append(p.lo95 <= true <= p.hi95)
                z.append((p.value - true) / p.std)
    rate = np.mean(inside)
    # the bound; 102 intervals at a true 95 % fall below 90 % with probability < 2 %
    assert rate >= 0.90, f"{rate:.3f} of {len(inside)} intervals hold the true factor"
    # and the intervals are not simply wide: the errors in standard errors scatter about as a unit normal
    assert 0.7 < np.sqrt(np.mean(np.square(z))) < 1.3


def test_recovers_both_sections_on_the_bundled_synthetic_log(field_case):
    """The shipped log (1 m stations, 3 kN noise) fitted at the command's default 5 m stations."""
    from drillstring.field import read_log
    lg = read_log(ROOT / "examples" / "field_calibration" / "field_log_synthetic.csv")
    cal = calibrate(field_case, lg, sections="cased,open", spacing=5.0)
    got = {p.name: p for p in cal.parameters}
    for name, true in (("cased", 0.20), ("open", 0.30)):
        assert got[name].lo95 <= true <= got[name].hi95, got[name]
        assert got[name].hi95 - got[name].lo95 < 0.01       # the log pins each factor to better than ±0.005


def test_the_fit_does_not_depend_on_the_case_s_starting_factors(tmp_path):
    """A planning case with other factors (0.25 cased, 0.15 open) ends at the same optimum: the
    bundled case carries the true factors, and the fit must not merely stay where it started."""
    from drillstring.case import load_case
    from drillstring.field import read_log
    text = CASE.read_text(encoding="utf-8")
    guess = text.replace("friction = 0.20\n", "friction = 0.25\n", 1).replace("friction = 0.30\n", "friction = 0.15\n", 1)
    assert guess != text
    (tmp_path / "case.toml").write_text(guess, encoding="utf-8")
    case = load_case(tmp_path / "case.toml")
    assert [h.friction for h in case.hole_sections][:2] == [0.25, 0.15]
    lg = read_log(ROOT / "examples" / "field_calibration" / "field_log_synthetic.csv")
    got = {p.name: p for p in calibrate(case, lg, sections="cased,open", spacing=5.0).parameters}
    for name, true in (("cased", 0.20), ("open", 0.30)):
        assert got[name].lo95 <= true <= got[name].hi95, got[name]


def test_grid_model_is_the_tnd_model(field_case):
    """Per-section friction on the grid equals tnd.evaluate with the same friction per element."""
    groups = resolve_sections(field_case, "cased,open")
    cases = [LoadCase("pick_up", hook_speed=1.0), LoadCase("slack_off", hook_speed=-1.0),
             LoadCase("rotating_off_bottom", rpm=8.0)]
    depths = np.array([1400.0, 2600.0])
    grid = ModelGrid(field_case, depths, groups, cases, spacing=SPACING)
    hook, torque = grid.evaluate(np.tile([0.17, 0.33], (3, 1)))
    hole = field_case.hole()
    for k, d in enumerate(depths):
        st = case_stations(field_case, spacing=SPACING, bit_depth=d)
        mid = 0.5 * (st.md[:-1] + st.md[1:])
        mu = np.where(hole.at(mid).section == 0, 0.17, 0.33)
        res = evaluate(st.with_friction(mu), cases, check_wob=False)
        for j, c in enumerate(cases):
            # the same kernel on the same stations: equal to rounding
            assert hook[j, k] == pytest.approx(res[c.name].hook_load, rel=1e-12)
            assert torque[j, k] == pytest.approx(res[c.name].surface_torque, rel=1e-12, abs=1e-9)


def test_two_section_calibration_of_3000_samples_is_fast(field_case, trip):
    lg = trip.with_noise(0, hook_noise=3e3, torque_noise=0.3e3)
    lg = lg.select(np.arange(lg.n) < 3000)
    calibrate(field_case, lg, spacing=10.0, grid_step=30.0)          # numba caches loaded, pint warm
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        cal = calibrate(field_case, lg, sections="cased,open", spacing=10.0, grid_step=30.0)
        times.append(time.perf_counter() - t0)
    assert cal.parameters[0].determined and cal.parameters[1].determined
    # the issue asks < 2 s; measured ~0.4 s alone on this machine. The bound is 2 s times 2 for a
    # CI runner whose 2 cores are shared with other test processes (median of three)
    assert np.median(times) < 4.0, times


def test_writes_the_fitted_factors_back_into_a_valid_case(field_case, trip, tmp_path):
    from drillstring.case import load_case
    from drillstring.field.writeback import write_case
    out = write_case(CASE, tmp_path / "sub" / "calibrated.toml", {0: 0.2123, 1: 0.3456})
    new = load_case(out)
    assert [h.friction for h in new.hole_sections] == [0.2123, 0.3456]
    assert new.td == field_case.td and new.name == field_case.name
    assert "calibrated" in out.read_text()


def test_sections_and_families(field_case, trip):
    lg = trip.with_noise(1, hook_noise=3e3, torque_noise=0.3e3)
    one = calibrate(field_case, lg, sections="all", spacing=SPACING, grid_step=FIT_GRID)
    assert [p.name for p in one.parameters] == ["all"]
    # a single factor lies between the two true ones
    assert 0.2 < one.parameters[0].value < 0.3
    fam = calibrate(field_case, lg, sections="cased,open", by_family=True, spacing=SPACING, grid_step=FIT_GRID)
    assert [p.name for p in fam.parameters] == ["cased.trip", "cased.rotating", "open.trip", "open.rotating"]
    for p in fam.parameters:       # the synthetic log has one factor per section for every operation
        assert p.lo95 - 3 * p.std <= trip.frictions[p.name.split(".")[0]] <= p.hi95 + 3 * p.std
    with pytest.raises(CaseError, match="--sections"):
        calibrate(field_case, lg, sections="cased,bogus", spacing=SPACING, grid_step=FIT_GRID)
    with pytest.raises(CaseError, match="--families"):
        calibrate(field_case, lg, families=("sliding",), spacing=SPACING, grid_step=FIT_GRID)


def test_bootstrap_interval_agrees_with_the_jacobian_interval(field_case, trip):
    from drillstring.field.calibrate import bootstrap
    lg = trip.with_noise(2, hook_noise=3e3, torque_noise=0.3e3)
    cal = calibrate(field_case, lg, spacing=SPACING, grid_step=FIT_GRID)
    b = bootstrap(field_case, cal, n=20, seed=1)
    for k, p in enumerate(cal.parameters):
        spread = np.std(b["values"][:, k])
        # 20 resamples estimate a standard deviation to about ±16 %; a factor 2 either way is a wrong method
        assert 0.5 * p.std < spread < 2.0 * p.std, (p.name, spread, p.std)


def test_a_tight_spot_shows_as_a_departure_by_depth(field_case, trip):
    """25 kN overpull (and set-down) while the bit is at 2400–2460 m: flagged there, nowhere else."""
    from dataclasses import replace
    clean = dict(trip.clean)
    at = (clean["depth"] >= 2400.0) & (clean["depth"] <= 2460.0)
    hook = clean["hook"].copy()
    hook[at & (trip.truth == "pick_up")] += 25e3
    hook[at & (trip.truth == "slack_off")] -= 25e3
    clean["hook"] = hook
    lg = replace(trip, clean=clean).with_noise(3, hook_noise=3e3, torque_noise=0.3e3)
    cal = calibrate(field_case, lg, spacing=SPACING, grid_step=FIT_GRID)
    flagged = {(r["load_case"], r["depth_top_m"]) for r in cal.depth_bins() if r["departure"]}
    assert flagged == {(c, d) for c in ("pick_up", "slack_off") for d in (2400.0, 2430.0)}

"""Load-case classification of a synthetic trip log with connections, and the filter (issue 18)."""
import numpy as np
import pytest

from drillstring.errors import CaseError
from drillstring.field import Rules, classify


def test_classification_of_a_trip_with_connections_is_99_percent_right(trip):
    cls = classify(trip.log)
    names = cls.names()
    # the log has every operation of a trip: slips/connections, pick-up, slack-off, rotating, drilling
    assert {"in_slips", "pick_up", "slack_off", "rotating_off_bottom", "rotary_drilling", "stationary"} \
        <= set(trip.truth)
    right = np.mean(names == trip.truth)
    assert right >= 0.99, f"{right:.4f} of {trip.log.n} samples right"    # the bound


def test_filter_drops_connection_and_acceleration_artefacts(trip):
    cls = classify(trip.log)
    # of the samples the fit keeps, at most 1 % carry an artefact (inertia, break-out, slips);
    # the generator flags every excess above 1 % of the drag, so a few tail samples are flagged but harmless
    kept_bad = np.sum(cls.keep & trip.artefact) / np.sum(cls.keep)
    assert kept_bad <= 0.01, kept_bad
    assert np.all(cls.reason[cls.keep] == "")
    assert set(cls.reason[~cls.keep]) <= {"in_slips", "stationary", "rotary_drilling", "settling", "accelerating",
                                          "gap", "missing", "sliding", "back_reaming", "reaming_in"}


def test_rules_are_visible_and_overridable(trip):
    r = Rules.from_mapping({"slips_hook_load": "1000 kN", "settle_time": "2 s", "max_acceleration": "0.2 m/s2"})
    assert r.slips_hook_load == pytest.approx(1e6)
    assert r.max_acceleration == pytest.approx(0.2)
    # everything below 1000 kN now counts as in slips: nothing of this string is lighter
    assert np.all(classify(trip.log, r).names() == "in_slips")
    assert [row[0] for row in Rules().describe()] == ["slips_hook_load", "moving_speed", "rotating_rpm",
                                                      "on_bottom_wob", "max_acceleration", "settle_time", "min_run"]
    with pytest.raises(CaseError, match="rules are"):
        Rules.from_mapping({"slip_load": "10 kN"})
    with pytest.raises(CaseError):
        Rules.from_mapping({"slips_hook_load": "10 m"})      # not a force


def test_block_speed_from_bit_depth_when_the_log_has_none(trip):
    from dataclasses import replace
    lg = replace(trip.log, block_speed=None)
    names = classify(lg).names()
    # the rate of the bit depth is the block speed while off slips; a little worse at the turning points
    assert np.mean(names == trip.truth) >= 0.98

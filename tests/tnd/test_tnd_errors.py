"""Bad input raises a typed error naming the field, the value and what is allowed."""
from __future__ import annotations

import numpy as np
import pytest

from drillstring.errors import CaseError
from drillstring.tnd.analysis import evaluate, max_wob
from drillstring.tnd.loadcases import LoadCase, standard_load_cases
from drillstring.tnd.stations import StationModel

from tnd_wells import jbuild_well


def model(mu=0.25):
    md, inc, azi, tvd = jbuild_well(10.0)
    return StationModel.from_arrays(md, inc, azi, tvd, w=220.0, mu=mu, r_torque=0.07)


def test_negative_friction():
    with pytest.raises(CaseError, match=r"friction.*-0\.1.*>= 0"):
        model(mu=-0.1)
    with pytest.raises(CaseError, match="friction"):
        model().with_friction([-1.0] + [0.2] * (model().n_elements - 1))


def test_wob_beyond_what_the_string_can_deliver():
    m = model()
    wmax = max_wob(m)
    assert wmax == pytest.approx(220.0 * m.tvd[-1])
    evaluate(m, [LoadCase("dr", wob=0.99 * wmax, rpm=6.0)])      # just below: fine
    with pytest.raises(CaseError, match=r"operation\.wob.*at most"):
        evaluate(m, [LoadCase("dr", wob=1.01 * wmax, rpm=6.0)])


def test_negative_wob_rpm_and_bad_options():
    with pytest.raises(CaseError, match="wob"):
        LoadCase("x", wob=-1.0)
    with pytest.raises(CaseError, match="rpm"):
        LoadCase("x", rpm=-1.0)
    with pytest.raises(CaseError, match="hook_speed"):
        standard_load_cases(trip_speed=0.0)
    with pytest.raises(CaseError, match="unique"):
        evaluate(model(), [LoadCase("a"), LoadCase("a")])


def test_sliding_lockup_is_flagged_not_raised():
    m = model(mu=0.6)
    res = evaluate(m, [LoadCase("sl", wob=0.9 * max_wob(m), hook_speed=-1.0)])
    assert res["sl"].lockup and res["sl"].hook_load <= 0 or not np.isfinite(res["sl"].hook_load)

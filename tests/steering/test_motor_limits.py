"""Plausibility limits of the motor fields (case/limits.py): a real PDM loads, an absurd one is
refused with a typed error naming the field."""
from __future__ import annotations

import math

import pytest

from drillstring.case.loader import case_from_dict
from drillstring.errors import CaseError
from drillstring.string.motor import motors_of


def _case(make_case, flow="30 L/s", **motor):
    data = make_case().model_dump(by_alias=True)
    data["string"]["component"][1].update(motor)
    data["operation"]["flow_rate"] = flow
    return case_from_dict(data)


@pytest.mark.parametrize("ratio, flow, rpm", [("0.5 rev/L", "30 L/s", 900.0),            # 0.5 rev/L × 30 L/s
                                              ("0.17 rev/gal", "475 gpm", 80.75),       # 0.17 × 475 rev/min
                                              ("0.05 rev/gal", "100 gpm", 5.0)])        # a slow, large motor
def test_a_real_motor_loads(make_case, ratio, flow, rpm):
    m = motors_of(_case(make_case, flow, motor_speed=None, speed_ratio=ratio))[0]
    # rpm = ratio × flow, in the same volume unit (rev/gal × gal/min); 1e-9: unit conversion round-off
    assert m.rotor_speed * 30 / math.pi == pytest.approx(rpm, rel=1e-9)


@pytest.mark.parametrize("field, motor, flow", [
    ("speed_ratio", dict(motor_speed=None, speed_ratio="500 rev/L"), "30 L/s"),     # 3.1e6 rad/m³
    ("speed_ratio", dict(motor_speed=None, speed_ratio="1e-5 rev/L"), "30 L/s"),
    ("motor_speed", dict(motor_speed="5000 rpm"), "30 L/s"),
    ("flow_rate", dict(motor_speed=None, speed_ratio="0.5 rev/L"), "5 m**3/s"),
])
def test_an_absurd_motor_is_refused(make_case, field, motor, flow):
    with pytest.raises(CaseError) as e:
        _case(make_case, flow, **motor)
    assert field in e.value.field and "plausible range" in str(e.value)

"""The motor in the string model: rotor speed and the typed errors of bad motor input."""
from __future__ import annotations

import math

import pytest

from drillstring.errors import CaseError
from drillstring.string.motor import bit_speed, motors_of


def test_rotor_speed_from_motor_speed_or_speed_ratio_and_flow(make_case):
    m = motors_of(make_case())[0]
    assert m.rotor_speed == pytest.approx(180 * math.pi / 30)
    assert math.degrees(m.bend_angle) == pytest.approx(1.25)
    data = make_case().model_dump(by_alias=True)
    # 0.01 rev/L (63 rad/m³) is a slow motor: kept inside the case limits' range for this field
    data["string"]["component"][1].update(motor_speed=None, speed_ratio="0.01 rev/L")
    data["operation"]["flow_rate"] = "30 L/s"
    from drillstring.case.loader import case_from_dict
    m2 = motors_of(case_from_dict(data))[0]
    assert m2.rotor_speed == pytest.approx(0.01 * 30 * 2 * math.pi)          # 0.3 rev/s
    # fully rotary: string + rotor (seed 004: 60 + 180 rpm); sliding: the rotor alone
    assert bit_speed(2 * math.pi, m) * 30 / math.pi == pytest.approx(240.0)
    assert bit_speed(2 * math.pi, m, sliding=True) * 30 / math.pi == pytest.approx(180.0)


def _motor_error(make_case, match, **motor):
    from drillstring.case.loader import case_from_dict
    data = make_case().model_dump(by_alias=True)
    data["string"]["component"][1].update(motor)
    with pytest.raises(CaseError, match=match) as e:
        case_from_dict(data)
    return str(e.value)


def test_bad_motor_input_is_a_typed_error(make_case):
    msg = _motor_error(make_case, "bend_angle", bend_angle="4.5 deg")
    assert "4.5 deg" in msg and "0–4°" in msg
    assert "bend_position" in _motor_error(make_case, "inside the motor", bend_position="7.5 m")
    assert "bend_position" in _motor_error(make_case, "bend_position", bend_position=None)
    msg = _motor_error(make_case, "speed_ratio", motor_speed=None, speed_ratio="-0.2 rev/L")
    assert "-0.2" in msg
    msg = _motor_error(make_case, "motor_speed", motor_speed=None)
    assert "string.component[1].motor_speed" in msg and "flow_rate" in msg
    # a speed ratio without the flow rate that it multiplies
    assert "speed_ratio without operation.flow_rate" in _motor_error(make_case, "motor_speed", motor_speed=None,
                                                                       speed_ratio="0.01 rev/L")
    assert "either" in _motor_error(make_case, "either", speed_ratio="0.01 rev/L")
    assert "rev" in _motor_error(make_case, "speed_ratio", motor_speed=None, speed_ratio="0.5 m")

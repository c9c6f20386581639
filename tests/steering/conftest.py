"""Small synthetic BHAs for the steering tests (case dicts, validated like a case file)."""
from __future__ import annotations

import copy

import pytest

from drillstring.case.loader import case_from_dict


def bha_case(inc_deg=30.0, bend_deg=1.25, wob="50 kN", rpm="60 rpm", survey=None, hole="215.9 mm",
             components=None, mud="1.2 sg", friction=0.25, td=300.0, motor_speed="180 rpm"):
    """A BHA-only case in a straight hole at ``inc_deg`` (azimuth 0) unless ``survey`` is given:
    bit, bent motor (bend 1.5 m above its bottom), 208 mm stabilizer, collars; top 39 m above the bit."""
    if survey is None:
        survey = [{"md": 0.0, "inc": f"{inc_deg} deg", "azi": "0 deg"}, {"md": td, "inc": f"{inc_deg} deg", "azi": "0 deg"}]
    motor = {"kind": "motor", "od": "172 mm", "id": "100 mm", "length": "7.0 m", "bend_angle": f"{bend_deg} deg",
             "bend_position": "1.5 m", "motor_speed": motor_speed}
    if components is None:
        components = [{"kind": "bit", "od": "215.9 mm", "length": "0.3 m"}, motor,
                      {"kind": "stabilizer", "od": "172 mm", "id": "71.4 mm", "blade_od": "208 mm", "length": "1.0 m"},
                      {"kind": "nonmag_collar", "od": "165 mm", "id": "71.4 mm", "length": "9.0 m"},
                      {"kind": "drill_collar", "od": "165 mm", "id": "71.4 mm", "length": "21.7 m"}]
    data = {"name": "steering test BHA", "well": {"survey": survey},
            "hole": [{"kind": "open_hole", "md_top": "0 m", "diameter": hole, "friction": friction}],
            "mud": {"density": mud}, "string": {"reaches_surface": False, "component": copy.deepcopy(components)},
            "operation": {"wob": wob, "rpm": rpm, "friction": friction},
            "mesh": {"element_length": "1 m", "bha_element_length": "0.5 m"}}
    return case_from_dict(data)


@pytest.fixture
def make_case():
    return bha_case

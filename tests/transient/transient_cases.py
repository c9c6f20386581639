"""Small cases for the transient tests (plain dicts, validated with case_from_dict)."""
from __future__ import annotations

import copy

from drillstring.case import case_from_dict


def short_well(simulation=None, build_rate="8 deg/30 m", friction=0.3, wob="20 kN", rpm="60 rpm",
               element_length="10 m"):
    """Vertical 150 m, build to 70°, hold to 420 m MD; 152.4 mm hole; a Jinqian-like string."""
    return case_from_dict(short_well_dict(simulation, build_rate, friction, wob, rpm, element_length))


def short_well_dict(simulation=None, build_rate="8 deg/30 m", friction=0.3, wob="20 kN", rpm="60 rpm",
                    element_length="10 m", name="short transient test well"):
    """:func:`short_well`'s case as a fresh plain dict (the tests of other folders start from it)."""
    d = {
        "name": name,
        "well": {"plan": {"azimuth": "0 deg", "station_step": "10 m", "td": "420 m",
                          "segment": [{"kind": "vertical", "to_md": "150 m"},
                                      {"kind": "build", "build_rate": build_rate, "to_inc": "70 deg"},
                                      {"kind": "hold", "to_md": "420 m"}]}},
        "hole": [{"kind": "open_hole", "md_top": "0 m", "diameter": "152.4 mm", "friction": friction}],
        "mud": {"density": "0 kg/m3"},
        "string": {"component": [
            {"kind": "bit", "od": "152.4 mm", "length": "0.3 m"},
            {"kind": "drill_collar", "od": "120 mm", "id": "57.2 mm", "length": "9.19 m"},
            {"kind": "stabilizer", "od": "120 mm", "id": "57.2 mm", "blade_od": "146.1 mm", "length": "1.05 m"},
            {"kind": "drill_collar", "od": "120 mm", "id": "57.2 mm", "length": "17.58 m"},
            {"kind": "heavy_weight", "catalogue": "4 in HWDP", "length": "90 m"},
            {"kind": "drill_pipe", "catalogue": "4 in DP 14 ppf", "length": "fill"}]},
        "operation": {"wob": wob, "rpm": rpm, "friction": friction},
        "mesh": {"element_length": element_length, "bha_element_length": "3 m"},
    }
    if simulation is not None:
        d["simulation"] = copy.deepcopy(simulation)
    return d


def vertical_collar(simulation, length=12.0, hole="400 mm", element="1 m"):
    """A drill collar hanging in a wide vertical hole (no wall contact): a rotor on its own."""
    d = {
        "name": "vertical collar",
        "well": {"survey": [{"md": 0.0, "inc": 0.0, "azi": 0.0}, {"md": length, "inc": 0.0, "azi": 0.0}]},
        "hole": [{"kind": "open_hole", "md_top": "0 m", "diameter": hole, "friction": 0.0}],
        "mud": {"density": "0 kg/m3"},
        "string": {"component": [
            {"kind": "bit", "od": "120 mm", "length": "0.3 m"},
            {"kind": "drill_collar", "od": "120 mm", "id": "57.2 mm", "length": "fill"}]},
        "operation": {"wob": "0 kN", "rpm": "60 rpm"},
        "mesh": {"element_length": element, "bha_element_length": element},
        "simulation": copy.deepcopy(simulation),
    }
    return case_from_dict(d)

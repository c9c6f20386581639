"""Well B of Aarsnes & Shor (2018) (validation README section 6) as a torsional model."""
import json
from pathlib import Path

import numpy as np

from drillstring.torsion import PITopDrive, SoftStringFriction, SpeedRamp, model_from_segments

DATA = json.loads((Path(__file__).parents[1] / "data" / "torsion_well_b.json").read_text())


def well_b_segments():
    """Segment table top-down: the pipe, then the four BHA sections scaled to the 230 m BHA."""
    bha = DATA["bha"]
    scale = bha["total_length"] / sum(bha["lengths"])
    lengths = [DATA["md"] - bha["total_length"]] + [L * scale for L in bha["lengths"]]
    od = [DATA["pipe"]["od"]] + bha["od"]
    id_ = [DATA["pipe"]["id"]] + bha["id"]
    G = [DATA["pipe"]["G"]] + [bha["G"]] * 4
    return np.array(lengths), np.array(od), np.array(id_), np.array(G)


def well_b_model(f_rat=None, rpm=None, max_element=25.0, viscous=True):
    lengths, od, id_, G = well_b_segments()
    friction = SoftStringFriction(DATA["mu"], DATA["f_rat"] if f_rat is None else f_rat,
                                  DATA["omega_c"])
    ramp = SpeedRamp((DATA["rpm"] if rpm is None else rpm) * np.pi / 30.0,
                     DATA["setpoint_time_constant"])
    top = PITopDrive(DATA["top_drive_inertia"], DATA["pi_kp"], DATA["pi_ki"], ramp)
    return model_from_segments(lengths, od, id_, G, DATA["rho"], DATA["inclination_md"],
                               np.radians(DATA["inclination_deg"]), friction, top,
                               max_element=max_element,
                               viscous_rate=DATA["viscous_rate"] if viscous else 0.0)

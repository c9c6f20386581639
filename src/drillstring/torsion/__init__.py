"""Off-bottom torsional dynamics of the whole string (soft-string friction, top drive).

Build a model from plain arrays with ``string_from_arrays`` + ``TorsionModel`` (or from a case with
``model_from_case``; ``model_from_segments`` for segment tables), run it with ``simulate`` and analyse with the functions of
``drillstring.torsion.analysis``.
"""
from drillstring.torsion.build import model_from_case, model_from_segments
from drillstring.torsion.friction import SoftStringFriction, friction_torque, static_capacity_per_metre
from drillstring.torsion.model import TorsionModel, TorsionString, segment_nodes, string_from_arrays
from drillstring.torsion.simulate import TorsionResult, simulate
from drillstring.torsion.topdrive import ImposedSpeed, PITopDrive, SpeedRamp
from drillstring.torsion.spec import TorsionSpec, torsion_spec
from drillstring.torsion.run_case import run_case

__all__ = ["ImposedSpeed", "PITopDrive", "SoftStringFriction", "SpeedRamp", "TorsionModel",
           "TorsionResult", "TorsionSpec", "TorsionString", "run_case", "torsion_spec", "friction_torque", "model_from_case",
           "model_from_segments", "segment_nodes", "simulate",
           "static_capacity_per_metre", "string_from_arrays"]

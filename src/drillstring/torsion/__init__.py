"""Off-bottom torsional dynamics of the whole string (soft-string friction, top drive).

Build a model from plain arrays with ``string_from_arrays`` + ``TorsionModel`` (or from a case with
``model_from_case``; ``model_from_segments`` for segment tables), run it with ``simulate`` and analyse with the functions of
``drillstring.torsion.analysis``.
"""
# names imported on first use (drillstring._lazy): `import drillstring.torsion.spec` (what
# `drillstring check` needs) pulls in neither the simulation nor its analysis (scipy, xarray)
from .._lazy import exports

__getattr__, __dir__, __all__ = exports(__name__, {
    **dict.fromkeys(["model_from_case", "model_from_segments"], ".build"),
    **dict.fromkeys(["SoftStringFriction", "friction_torque", "static_capacity_per_metre"], ".friction"),
    **dict.fromkeys(["TorsionModel", "TorsionString", "segment_nodes", "string_from_arrays"], ".model"),
    **dict.fromkeys(["TorsionResult", "simulate"], ".simulate"),
    **dict.fromkeys(["ImposedSpeed", "PITopDrive", "SpeedRamp"], ".topdrive"),
    **dict.fromkeys(["TorsionSpec", "torsion_spec"], ".spec"),
    "run_case": ".run_case",
})

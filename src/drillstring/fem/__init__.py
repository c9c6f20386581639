"""Finite-element drill string: Timoshenko beams along the hole, wall contact, statics, modes.

Layers (each a small module with one job):

* :mod:`.elements` element matrices (12 DOF Timoshenko: K, K_G, M, G), :mod:`.section` pipe sections;
* :mod:`.geometry` the along-the-hole formulation (node frames, chords, spin-decoupled rotations);
* :mod:`.assembly` banded-pattern CSR assembly, :mod:`.kernels` its compiled scatter;
* :mod:`.loads` gravity/buoyancy, unbalance, fluid; :mod:`.contact` the wall contact and friction kernel;
* :mod:`.boundary` end conditions; :mod:`.model` :class:`FEModel` with the integrator interface
  ``mass()``, ``residual(t, q, v)``, ``tangent(t, q, v) -> (K, C)``;
* :mod:`.static` Newton with line search and load stepping, :mod:`.buckling` the onset of buckling,
  :mod:`.modal` modes, Campbell diagram, critical speeds;
* :mod:`.build` from a case, :mod:`.analysis` the two analyses of a case, :mod:`.results` typed results,
  :mod:`.profiles` section forces and stresses, :mod:`.figures` plots.
"""
# names imported on first use (drillstring._lazy): `import drillstring.fem.boundary` stays light
from .._lazy import exports

__getattr__, __dir__, __all__ = exports(__name__, {
    **dict.fromkeys(["EndConditions", "Prescribed", "Supports", "constant_speed", "drilling_supports"], ".boundary"),
    **dict.fromkeys(["Bend", "FEModel", "PointMass", "Sections", "WallContact"], ".model"),
    **dict.fromkeys(["Campbell", "Modes", "campbell", "critical_speeds", "solve_modes"], ".modal"),
    **dict.fromkeys(["ModalResult", "StaticResult"], ".results"),
    **dict.fromkeys(["StaticOptions", "StaticState", "kinematic_velocity", "solve_static"], ".static"),
})

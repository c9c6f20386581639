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
from .boundary import EndConditions, Prescribed, Supports, constant_speed, drilling_supports
from .model import Bend, FEModel, PointMass, Sections, WallContact
from .modal import Campbell, Modes, campbell, critical_speeds, solve_modes
from .results import ModalResult, StaticResult
from .static import StaticOptions, StaticState, kinematic_velocity, solve_static

__all__ = ["FEModel", "Sections", "WallContact", "PointMass", "Bend", "Supports", "Prescribed",
           "EndConditions", "drilling_supports", "constant_speed", "solve_static", "StaticOptions",
           "StaticState", "kinematic_velocity", "solve_modes", "Modes", "campbell", "Campbell",
           "critical_speeds", "StaticResult", "ModalResult"]

"""A string spinning as a rigid body in a build section carries no spurious bending.

The transient run spins the string through Ω t (hundreds of radians in a few seconds); if the
spin angle leaked into the chord's bending rotations (θx·sin(κL/2) per element end), the
internal forces would grow with time. Against the exact answer: a uniform θx of any size
leaves every internal force unchanged (a round pipe turned about its own axis is not bent).
"""
import numpy as np

from drillstring.fem.boundary import Supports
from drillstring.fem.geometry import plane_arc_well
from drillstring.fem.model import FEModel, Sections


def test_uniform_spin_in_a_build_leaves_internal_forces_unchanged():
    md = np.linspace(0, 600, 101)
    xyz, F = plane_arc_well(md, 100.0, np.radians(4 / 30))
    sec = Sections.from_pipe(0.1016, 0.085, 207e9, 79.3e9, 7850.0, n=100)
    m = FEModel(xyz, F, sec, Supports(), geometric="none")
    q = np.zeros(101 * 6)
    f0, _, _ = m.internal_force(q)
    q[3::6] = 500.0          # 80 turns
    f1, _, _ = m.internal_force(q)
    # round-off of forces of order EIκ/L ≈ 2 kN·m: 1e-6 N is ~1e-9 relative
    np.testing.assert_allclose(f1, f0, atol=1e-6)

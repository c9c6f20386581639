"""Shared constants for the FE tests: the 5 in × 4.276 in drill pipe of validation §2–4."""
OD, ID = 0.127, 0.108610
E_STEEL, G_STEEL, RHO_STEEL = 207e9, 79.3e9, 7850.0


def bent_test_string():
    """A 120 m, 12-element pipe in a 10°/30 m build, in mud, with wall contact everywhere:
    (md, xyz, frames, sections, contact) for the contact/tangent and fast-kernel tests."""
    import numpy as np

    from drillstring.fem.geometry import plane_arc_well
    from drillstring.fem.model import Sections, WallContact

    md = np.linspace(0.0, 120.0, 13)
    xyz, F = plane_arc_well(md, 20.0, np.radians(10) / 30)
    nn = md.size
    sec = Sections.from_pipe(OD, ID, E_STEEL, G_STEEL, RHO_STEEL, mud_density=1200.0,
                             added_mass_coefficient=1.7, eccentricity=0.005, n=nn - 1)
    con = WallContact(np.full(nn, 0.02), np.full(nn, OD / 2), np.full(nn, 1e6), np.full(nn, 0.5),
                      np.full(nn, 0.3), v_reg=0.05, delta_s=1e-3)
    return md, xyz, F, sec, con

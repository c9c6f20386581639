"""Element matrices of the 2-node, 12-DOF Timoshenko beam (element frame).

Degrees of freedom per node, in the element frame x (axis), y, z::

    0 u   axial        3 θx  torsion (spin)
    1 v   lateral y    4 θy  bending rotation about y  (θy = −dw/dx in the Euler limit)
    2 w   lateral z    5 θz  bending rotation about z  (θz = +dv/dx in the Euler limit)

Node a holds DOFs 0–5, node b DOFs 6–11. Each bending plane is written once, as the 4×4
matrix of the x–y plane acting on (v_a, θz_a, v_b, θz_b); the x–z plane is the same matrix
seen through S = diag(1, −1, 1, −1) on (w_a, θy_a, w_b, θy_b), because (w, −θy) plays the
role of (v, θz). The literals follow Friswell, Penny, Garvey & Lees, *Dynamics of Rotating
Machines* (2010), §5.4–5.5 (Timoshenko shaft element, Φ = 12EI/(κGAL²)); with Φ = 0 they are
the Euler–Bernoulli matrices. Every function is vectorized over elements: inputs are arrays
of shape (ne,) and outputs (ne, 12, 12).
"""
from __future__ import annotations

import numpy as np

PLANE_Y = np.array([1, 5, 7, 11])   # (v_a, θz_a, v_b, θz_b)
PLANE_Z = np.array([2, 4, 8, 10])   # (w_a, θy_a, w_b, θy_b)
AXIAL = np.array([0, 6])
TORSION = np.array([3, 9])
_S = np.array([1.0, -1.0, 1.0, -1.0])


def shear_parameter(L, E, G, A, I, kappa):
    """Φ = 12 E I / (κ G A L²) (dimensionless); 0 gives the Euler–Bernoulli element."""
    return 12.0 * E * I / (kappa * G * A * L**2)


def _stack(rows, n):
    """Turn a nested list of (ne,) arrays / scalars into an (ne, k, k) array."""
    return np.stack([np.stack([np.broadcast_to(c, (n,)) for c in r], axis=-1) for r in rows], axis=-2)


def _embed(plane_y, plane_z=None, axial=None, torsion=None):
    """Place per-plane (ne,4,4) and (ne,2,2) blocks into (ne,12,12) element matrices."""
    n = plane_y.shape[0]
    out = np.zeros((n, 12, 12))
    out[:, PLANE_Y[:, None], PLANE_Y[None, :]] = plane_y
    pz = plane_y * np.outer(_S, _S) if plane_z is None else plane_z
    out[:, PLANE_Z[:, None], PLANE_Z[None, :]] = pz
    if axial is not None:
        out[:, AXIAL[:, None], AXIAL[None, :]] = axial
    if torsion is not None:
        out[:, TORSION[:, None], TORSION[None, :]] = torsion
    return out


def _bar(c, kind):
    """2×2 bar blocks: 'k' → c[[1,−1],[−1,1]], 'm' → c/6 [[2,1],[1,2]], 'l' → c/2 I."""
    n = c.shape[0]
    if kind == "k":
        base = np.array([[1.0, -1.0], [-1.0, 1.0]])
    elif kind == "m":
        base = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6.0
    else:
        base = np.eye(2) / 2.0
    return c[:, None, None] * np.broadcast_to(base, (n, 2, 2))


def stiffness(L, E, G, A, I, J, kappa):
    """Linear elastic stiffness K_e (N/m, N, N·m per rad) of a Timoshenko element."""
    L, E, G, A, I, J, kappa = np.broadcast_arrays(*(np.asarray(x, float) for x in (L, E, G, A, I, J, kappa)))
    n = L.shape[0]
    phi = shear_parameter(L, E, G, A, I, kappa)
    c = E * I / ((1.0 + phi) * L**3)
    kb = c[:, None, None] * _stack([
        [ 12.0,        6*L,              -12.0,        6*L            ],
        [ 6*L,         (4 + phi)*L**2,   -6*L,         (2 - phi)*L**2 ],
        [-12.0,       -6*L,               12.0,       -6*L            ],
        [ 6*L,         (2 - phi)*L**2,   -6*L,         (4 + phi)*L**2 ],
    ], n)
    return _embed(kb, axial=_bar(E * A / L, "k"), torsion=_bar(G * J / L, "k"))


def geometric_stiffness(L):
    """Geometric stiffness per newton of axial tension (Euler–Bernoulli shape functions).

    K_G = (1/(30 L)) [[36, 3L, −36, 3L], [3L, 4L², −3L, −L²], ...] per bending plane, from
    ½ ∫ P (v'² + w'²) dx; multiply by the element's axial force P (tension > 0). Shear
    corrections to K_G are O(Φ) and Φ < 1e-3 for drill pipe and collars on metre elements.
    """
    L = np.atleast_1d(np.asarray(L, float))
    n = L.shape[0]
    kg = (1.0 / (30.0 * L))[:, None, None] * _stack([
        [ 36.0,   3*L,      -36.0,   3*L     ],
        [ 3*L,    4*L**2,   -3*L,   -L**2    ],
        [-36.0,  -3*L,       36.0,  -3*L     ],
        [ 3*L,   -L**2,     -3*L,    4*L**2  ],
    ], n)
    return _embed(kg)


def _translational_plane(L, m, phi):
    """Consistent translational mass of one bending plane (Friswell eq. 5.118 form)."""
    n = L.shape[0]
    m1 = 13/35 + 7*phi/10 + phi**2/3
    m2 = 11/210 + 11*phi/120 + phi**2/24
    m3 = 9/70 + 3*phi/10 + phi**2/6
    m4 = 13/420 + 3*phi/40 + phi**2/24
    m5 = 1/105 + phi/60 + phi**2/120
    m6 = 1/140 + phi/60 + phi**2/120
    c = m * L / (1.0 + phi)**2
    return c[:, None, None] * _stack([
        [ m1,       m2*L,      m3,      -m4*L     ],
        [ m2*L,     m5*L**2,   m4*L,    -m6*L**2  ],
        [ m3,       m4*L,      m1,      -m2*L     ],
        [-m4*L,    -m6*L**2,  -m2*L,     m5*L**2  ],
    ], n)


def _rotary_plane(L, r, phi):
    """Consistent rotary-inertia matrix of one bending plane; r = ρI per length (kg·m)."""
    n = L.shape[0]
    a = (3 - 15*phi) * L
    b = (4 + 5*phi + 10*phi**2) * L**2
    d = (-1 - 5*phi + 5*phi**2) * L**2
    c = r / (30.0 * L * (1.0 + phi)**2)
    return c[:, None, None] * _stack([
        [ 36.0,   a,    -36.0,   a  ],
        [ a,      b,    -a,      d  ],
        [-36.0,  -a,     36.0,  -a  ],
        [ a,      d,    -a,      b  ],
    ], n)


def mass(L, m_axial, m_lateral, rho_I, rho_J, phi, lumped=False):
    """Element mass matrix (kg, kg·m²).

    m_axial, m_lateral: mass per length for axial and lateral motion (kg/m; lateral may hold
    fluid added mass); rho_I: diametral rotary inertia per length ρI (kg·m); rho_J: polar
    inertia per length ρJ (kg·m). ``lumped`` gives half of each to either node (translation
    and rotation, no coupling), the usual diagonal lumping.
    """
    L, m_axial, m_lateral, rho_I, rho_J, phi = np.broadcast_arrays(
        *(np.asarray(x, float) for x in (L, m_axial, m_lateral, rho_I, rho_J, phi)))
    if lumped:
        n = L.shape[0]
        z = np.zeros(n)
        plane = _stack([
            [m_lateral*L/2, z,              z,              z             ],
            [z,             rho_I*L/2,      z,              z             ],
            [z,             z,              m_lateral*L/2,  z             ],
            [z,             z,              z,              rho_I*L/2     ],
        ], n)
        return _embed(plane, axial=_bar(m_axial * L, "l"), torsion=_bar(rho_J * L, "l"))
    plane = _translational_plane(L, m_lateral, phi) + _rotary_plane(L, rho_I, phi)
    return _embed(plane, axial=_bar(m_axial * L, "m"), torsion=_bar(rho_J * L, "m"))


def gyroscopic(L, rho_J, phi):
    """Gyroscopic matrix per rad/s of spin, G_e (kg·m²), skew-symmetric.

    From the kinetic energy −Ω ρJ ∫ θ̇z θy dx of a shaft spinning at Ω about +x (angular
    momentum ρJ Ω along the tilted axis (1, θz, −θy)), which gives the moments
    M_y = … + ρJ Ω θ̇z and M_z = … − ρJ Ω θ̇y. The coupling between planes is the rotary
    interpolation integral ∫ N_θyᵀ N_θz = −S R, R the rotary matrix per unit ρI; ρJ = 2ρI
    for a circular tube, so G has the familiar 36/(15L) leading entry.
    """
    L, rho_J, phi = np.broadcast_arrays(*(np.asarray(x, float) for x in (L, rho_J, phi)))
    R = _rotary_plane(L, np.ones_like(L), phi)          # ∫ N_θᵀ N_θ per unit ρI
    B = -_S[None, :, None] * R                          # ∫ N_θyᵀ N_θz  (rows plane z, cols plane y)
    n = L.shape[0]
    out = np.zeros((n, 12, 12))
    blk = rho_J[:, None, None] * B
    out[:, PLANE_Z[:, None], PLANE_Y[None, :]] = blk
    out[:, PLANE_Y[:, None], PLANE_Z[None, :]] = -np.transpose(blk, (0, 2, 1))
    return out

"""Contact area of the string against the wall from the surround angle (seed 002 eqs. 8–11).

The string (diameter d_i) pressed into the wall of a hole of diameter d_o whose soft surface
layer (clay, mud cake) is δ thick touches it along an arc: the chord of the two circles of
diameters d_i and d_o − δ whose centres are the ring gap Δ = (d_o − d_i)/2 apart (eq. 11),

    l = 2 √( ½[(d_o − δ)²/4 + d_i²/4] − [(d_o − δ)²/4 − d_i²/4]² / (4Δ²) − Δ²/4 )   (eq. 10)

(the half-chord of two intersecting circles), the surround angle α = arcsin(l/d_i) in degrees
(eq. 9), and over a length L of string the area S = (π d_i α/360) L (eq. 8; the paper takes
π = 3.14, kept as an argument). L is 1 m here: S is the area a metre of string presses on,
the area of the force per metre of eq. 12.

Limits handled explicitly: δ = 0 (circles tangent: l = 0, S = 0, a point contact that no
finite force can be spread over — refused by the stability analysis); a string that reaches
the softened wall all round (Δ ≤ δ/2, e.g. a packed-hole centralizer as large as the bit):
the whole circumference, α = 360°.
"""
from __future__ import annotations

import numpy as np


def chord_length(d_hole, d_string, clay):
    """Chord l (m) of the contact arc, eqs. 10–11 (arrays broadcast). 0 where the circles do not
    overlap; nan where the string reaches the wall all round (Δ ≤ δ/2)."""
    do, di, dl = (np.asarray(a, float) for a in np.broadcast_arrays(d_hole, d_string, clay))
    gap = (do - di) / 2.0                                        # Δ, eq. 11
    a2, b2 = (do - dl) ** 2 / 4.0, di ** 2 / 4.0
    full = gap <= dl / 2.0
    g = np.where(full, 1.0, gap)                                 # no division by Δ = 0
    arg = 0.5 * (a2 + b2) - (a2 - b2) ** 2 / (4.0 * g * g) - g * g / 4.0
    return np.where(full, np.nan, 2.0 * np.sqrt(np.maximum(arg, 0.0)))


def surround_angle(d_hole, d_string, clay):
    """Surround angle α (degrees), eq. 9; 360 where the string reaches the wall all round."""
    l = chord_length(d_hole, d_string, clay)
    di = np.broadcast_to(np.asarray(d_string, float), l.shape)
    a = np.degrees(np.arcsin(np.clip(np.nan_to_num(l) / di, 0.0, 1.0)))
    return np.where(np.isnan(l), 360.0, a)


def contact_area(d_hole, d_string, clay, length=1.0, pi=np.pi):
    """Contact area S (m²) of ``length`` (m) of string, eq. 8 (``pi`` = 3.14 for the paper's arithmetic)."""
    a = surround_angle(d_hole, d_string, clay)
    return pi * np.asarray(d_string, float) * a / 360.0 * length


__all__ = ["chord_length", "surround_angle", "contact_area"]

"""Critical compressive loads of pipe in a hole (buckling onset), as positive compression (N).

Symbols: ``ei`` bending stiffness E*I (N*m^2), ``w`` buoyed weight per length (N/m), ``inc``
inclination (rad), ``clearance`` radial clearance r = (hole - pipe OD)/2 (m), ``build`` the
build rate d(inc)/ds (rad/m, > 0 where the hole builds).

Formulas and sources:

* sinusoidal, straight inclined hole (Dawson & Paslay 1984): ``2 sqrt(EI w sin(inc) / r)``;
* helical, straight inclined hole (Chen, Lin & Cheatham 1990): ``2 sqrt(2) sqrt(EI w sin(inc) / r)``;
  option (Wu & Juvkam-Wold 1993): ``2 (2 sqrt(2) - 1) sqrt(EI w sin(inc) / r)``;
* vertical hole, sinusoidal (Lubinski 1950): ``1.94 (EI w^2)^(1/3)``; helical
  (Wu & Juvkam-Wold 1993): ``5.55 (EI w^2)^(1/3)``. Conditions of the 1.94 (checked against
  the FE and an independent solve of EI y'''' - ((w x - F) y')' = 0 in
  ``tests/fem/test_buckling_bc.py``; lengths in units of (EI/w)^(1/3), w buoyed, as here):
  the bit held on the hole axis and free to tilt (pinned), no wall contact before onset, and the
  string held laterally (on the axis, vertical) ``LUBINSKI_HELD_LENGTH`` = 8.36 units above the
  bit (148 m for 5 in drill pipe in 1.2 SG mud). The value depends on that length because the
  bit's lateral reaction makes the slope decay only like 1/x above it: held at 30 units (500 m of
  that pipe) the onset is 1.65, at 184 units (3000 m) 1.45, tending like 1/ln L (1.019 +
  2.2/ln(L/unit)) to 1.019 (Ai'(-f) = 0), the value of a string with no lateral reaction at the
  bit at any length; a clamped bit (seed 000 eq. 11) gives more (3.07 at 56.5 units, tending to
  Ai's zero 2.338). The FE buckling solve (:func:`drillstring.fem.buckling.buckling_load`) answers
  the conditions of its model and so gives 1.45-1.65 for a 500-3000 m string held at the hook;
  1.94 is the classic screening value, kept here, not a lower bound for long strings
  (``VERTICAL_CONDITIONS`` goes into every T&D result's attributes);
* curved hole, building (Mitchell 1999, "A buckling criterion for constant-curvature
  wellbores", SPE J. 4(4)): ``(4 EI / (r R)) [1 + sqrt(1 + r R^2 w sin(inc) / (4 EI))]`` with
  ``R = 1/build``. It tends to Dawson-Paslay as R -> infinity. In a building section compression
  pushes the pipe to the low side, with gravity, so the limit rises. For the helical limit in a
  building section we scale Mitchell's sinusoidal value by the straight-hole helical/sinusoidal
  ratio (sqrt(2) for Chen et al., 2 sqrt(2) - 1 for Wu & Juvkam-Wold) -- an engineering choice,
  not a published formula.

Along a well :func:`limits` takes, per element, the larger of the inclined (or curved) value and
the vertical-hole value (the inclined formula tends to zero as the hole becomes vertical, where
the Lubinski limit holds). Drop and pure-turn sections use the straight-hole formula. Where the
clearance is zero or negative (stabilisers, bit) the pipe cannot buckle: the limit is infinite.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

__all__ = ["LUBINSKI_HELD_LENGTH", "VERTICAL_CONDITIONS", "HelicalModel", "sinusoidal_dawson_paslay", "helical_straight", "vertical_sinusoidal",
           "vertical_helical", "sinusoidal_curved_mitchell", "BucklingLimits", "limits"]

SQRT2 = float(np.sqrt(2.0))

#: Length (in units (EI/w)^(1/3)) above a pinned bit at which a vertical string held laterally
#: buckles at Lubinski's 1.94 (EI w^2)^(1/3) (module docstring; tests/fem/test_buckling_bc.py).
LUBINSKI_HELD_LENGTH = 8.36

#: The conditions of the vertical-hole limit, stated in every T&D result.
VERTICAL_CONDITIONS = ("Lubinski 1950, 1.94 (EI w^2)^(1/3), w buoyed: bit pinned on the hole axis, no wall "
                       "contact before onset, string held laterally 8.36 (EI/w)^(1/3) above the bit; held only "
                       "far above (at the hook) the linear onset is lower: 1.65 at 30, 1.45 at 184 units, "
                       "-> 1.019 for an infinitely long string")


class HelicalModel(str, enum.Enum):
    """Which straight-hole helical buckling criterion to use."""

    CHEN = "chen"                    # Chen, Lin & Cheatham 1990
    WU_JUVKAM_WOLD = "wu_juvkam_wold"  # Wu & Juvkam-Wold 1993

    @property
    def factor(self) -> float:
        """Helical / sinusoidal ratio in a straight inclined hole."""
        return SQRT2 if self is HelicalModel.CHEN else 2.0 * SQRT2 - 1.0


def _root(ei, w, inc, clearance):
    ei, w, inc, r = (np.asarray(a, dtype=float) for a in (ei, w, inc, clearance))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(r > 0.0, np.sqrt(ei * w * np.abs(np.sin(inc)) / r), np.inf)


def sinusoidal_dawson_paslay(ei, w, inc, clearance):
    """Dawson & Paslay (1984) sinusoidal buckling load in a straight inclined hole (N)."""
    return 2.0 * _root(ei, w, inc, clearance)


def helical_straight(ei, w, inc, clearance, model: HelicalModel = HelicalModel.CHEN):
    """Helical buckling load in a straight inclined hole (N): Chen et al. or Wu & Juvkam-Wold."""
    return 2.0 * HelicalModel(model).factor * _root(ei, w, inc, clearance)


def vertical_sinusoidal(ei, w):
    """Lubinski's vertical-hole buckling load 1.94 (EI w^2)^(1/3) (N), under the conditions of
    ``VERTICAL_CONDITIONS`` (module docstring)."""
    return 1.94 * np.cbrt(np.asarray(ei, dtype=float) * np.asarray(w, dtype=float) ** 2)


def vertical_helical(ei, w):
    """Wu & Juvkam-Wold's vertical-hole helical buckling load 5.55 (EI w^2)^(1/3) (N)."""
    return 5.55 * np.cbrt(np.asarray(ei, dtype=float) * np.asarray(w, dtype=float) ** 2)


def sinusoidal_curved_mitchell(ei, w, inc, clearance, build):
    """Mitchell (1999) sinusoidal buckling load in a building hole of radius 1/build (N).

    Falls back to Dawson & Paslay where ``build <= 0``.
    """
    ei, w, inc, r, b = (np.asarray(a, dtype=float) for a in (ei, w, inc, clearance, build))
    straight = sinusoidal_dawson_paslay(ei, w, inc, r)
    with np.errstate(divide="ignore", invalid="ignore"):
        radius = np.where(b > 0.0, 1.0 / np.where(b > 0.0, b, 1.0), np.inf)
        a = 4.0 * ei / (r * radius)
        curved = a * (1.0 + np.sqrt(1.0 + r * radius**2 * w * np.abs(np.sin(inc)) / (4.0 * ei)))
    return np.where((b > 0.0) & (r > 0.0), curved, straight)


@dataclass(frozen=True)
class BucklingLimits:
    """Critical compressive loads per element (N, positive compression)."""

    sinusoidal: np.ndarray
    helical: np.ndarray


def limits(ei, w, inc, clearance, build, model: HelicalModel = HelicalModel.CHEN) -> BucklingLimits:
    """Sinusoidal and helical limits along the string (per element).

    ``max(inclined or curved-hole value, vertical-hole value)``; see the module docstring.
    """
    model = HelicalModel(model)
    sin_incl = sinusoidal_curved_mitchell(ei, w, inc, clearance, build)
    clearance = np.asarray(clearance, dtype=float)
    sin_v = np.where(clearance > 0.0, vertical_sinusoidal(ei, w), np.inf)
    hel_v = np.where(clearance > 0.0, vertical_helical(ei, w), np.inf)
    sinus = np.maximum(sin_incl, sin_v)
    helical = np.maximum(model.factor * sin_incl, hel_v)
    return BucklingLimits(sinusoidal=sinus, helical=helical)

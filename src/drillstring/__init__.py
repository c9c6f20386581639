"""drillstring: mechanics of a drill string in a well.

Conventions (kept everywhere in the package):

* SI inside: m, kg, s, N, Pa, rad. Units appear only at the boundary (case files), see
  :mod:`drillstring.units`.
* Global frame: origin at the wellhead, X north, Y east, Z down (TVD). Measured depth (MD)
  ``s`` runs along the hole from the wellhead.
* Local frame at every point of the hole: tangent ``t`` (down-hole), high-side ``h`` and
  right-side ``r = t × h``; in vertical hole ``h`` points north (toolface reference).
* Signs: tension positive; WOB is the compressive force at the bit, positive; RPM positive
  clockwise seen from above; friction opposes the relative sliding velocity.
"""
import logging

__version__ = "0.1.0"

logging.getLogger(__name__).addHandler(logging.NullHandler())

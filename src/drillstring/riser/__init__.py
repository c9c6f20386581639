"""The marine riser as its own FE structure in the sea (seed 003 §2.1): ``spec`` (the ``[riser]``
case table), ``model`` (the riser on the string's beam element), ``loads`` (Morison, wind and the
paper's F = A sin ωt as extra terms), ``analysis`` (static, modal, time response)."""
from .analysis import RiserResponse, riser_from_case, riser_modes, riser_static, riser_transient
from .model import Riser, build_riser
from .spec import RiserSpec, riser_setup

__all__ = ["Riser", "RiserResponse", "RiserSpec", "build_riser", "riser_from_case", "riser_modes", "riser_setup",
           "riser_static", "riser_transient"]

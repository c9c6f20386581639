"""The sea around a riser: waves, current, wind and Morison loads (seed 003 §2.1).

``waves`` (Airy with the dispersion relation, stream-function waves through raschii, a JONSWAP
irregular sea through wavespectra), ``loads`` (current profile, wind, Morison with the relative
velocity), ``spec`` (the ``[sea]`` case table), ``environment`` (the sea as one object).
"""
from .environment import Sea, sea_from_spec
from .loads import Current, current_drag, morison, morison_peak, wind_force_per_length
from .spec import SeaSpec
from .waves import AiryWave, CalmSea, IrregularSea, StreamWave, wavenumber

__all__ = ["AiryWave", "CalmSea", "Current", "IrregularSea", "Sea", "SeaSpec", "StreamWave", "current_drag",
           "morison", "morison_peak", "sea_from_spec", "wavenumber", "wind_force_per_length"]

"""Re-export of :mod:`drillstring.quantities` (the unit-bearing pydantic field types).

They live outside this package so that :mod:`drillstring.string` can use them without
importing the case package (which itself imports the string package).
"""
from ..quantities import *  # noqa: F401,F403
from ..quantities import __all__  # noqa: F401

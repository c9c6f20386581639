"""Case files: TOML → frozen, validated, SI objects. See :mod:`drillstring.case.schema`."""
from .hashing import case_hash
from .loader import case_from_dict, load_case
from .schema import Case

__all__ = ["Case", "load_case", "case_from_dict", "case_hash"]

"""Display units: SI values shown in SI or oilfield ("field") units, for tables, CSVs and figures.

Everything inside the package stays SI; this is the one place that turns an SI value into the
number and unit a reader sees. Two systems:

========================  =============  ==============
quantity (key)            ``si``         ``field``
========================  =============  ==============
``depth`` (MD, TVD, N/E)  m              ft
``length`` (components)   m              ft
``diameter``              mm             in
``displacement``          mm             in
``force``                 kN             klbf
``torque``                kN·m           ft·lbf
``force_per_length``      N/m            lbf/ft
``torque_per_length``     N·m/m          ft·lbf/ft
``density``               kg/m³          ppg
``linear_mass``           kg/m           lb/ft
``dls``                   °/30 m         °/100 ft
``stress``                MPa            ksi
``velocity`` (hook)       m/s            ft/min
``rop``                   m/h            ft/h
``angle``                 °              °
``rotary_speed``          rpm            rpm
``frequency``             Hz             Hz
``time``                  s              s
========================  =============  ==============

The factors come from the pint registry of :mod:`drillstring.units` (the same definitions that
read case files), so ``"10 ppg"`` read in and shown back is 10 ppg.

Use::

    from drillstring.display_units import display_units
    u = display_units("field")          # or display_units(None, case): the case's default
    u(traj.md, "depth")                 # array in ft
    u.label("MD", "depth")              # 'MD (ft)'   — axis labels and table headers
    u.column("md", "depth")             # 'md_ft'     — CSV column names (name_unit style)

CSV files are written in SI with the Dataset's units (``hook_load_N``, :func:`drillstring.cf.header`);
:meth:`DisplayUnits.csv_rows` / :meth:`DisplayUnits.convert_csv` turn such columns into the
field units (``hook_load_klbf``, ``md_ft``, ``dls_deg_per_100ft``).
"""
from __future__ import annotations

import functools
import re
from dataclasses import dataclass

import numpy as np

from .errors import CaseError
from .units import ureg

__all__ = ["SYSTEMS", "QUANTITIES", "CSV_UNITS", "DisplayUnits", "display_units", "resolve_system"]

SYSTEMS = ("si", "field")

# key → (pint unit of the SI value, (si label, pint unit, csv suffix), (field label, pint unit, csv suffix))
QUANTITIES: dict[str, tuple[str, tuple[str, str, str], tuple[str, str, str]]] = {
    "depth": ("m", ("m", "m", "m"), ("ft", "ft", "ft")),
    "length": ("m", ("m", "m", "m"), ("ft", "ft", "ft")),
    "diameter": ("m", ("mm", "mm", "mm"), ("in", "inch", "in")),
    "displacement": ("m", ("mm", "mm", "mm"), ("in", "inch", "in")),
    "force": ("N", ("kN", "kN", "kN"), ("klbf", "kilolbf", "klbf")),
    "torque": ("N*m", ("kN·m", "kN*m", "kN_m"), ("ft·lbf", "ft*lbf", "ft_lbf")),
    "force_per_length": ("N/m", ("N/m", "N/m", "N_per_m"), ("lbf/ft", "lbf/ft", "lbf_per_ft")),
    "torque_per_length": ("N*m/m", ("N·m/m", "N*m/m", "N_m_per_m"), ("ft·lbf/ft", "ft*lbf/ft", "ft_lbf_per_ft")),
    "density": ("kg/m**3", ("kg/m³", "kg/m**3", "kg_per_m3"), ("ppg", "ppg", "ppg")),
    "linear_mass": ("kg/m", ("kg/m", "kg/m", "kg_per_m"), ("lb/ft", "lb/ft", "lb_per_ft")),
    "dls": ("rad/m", ("°/30 m", "deg/(30 m)", "deg_per_30m"), ("°/100 ft", "deg/(100 ft)", "deg_per_100ft")),
    "stress": ("Pa", ("MPa", "MPa", "MPa"), ("ksi", "ksi", "ksi")),
    "velocity": ("m/s", ("m/s", "m/s", "m_per_s"), ("ft/min", "ft/min", "ft_per_min")),
    "rop": ("m/s", ("m/h", "m/hour", "m_per_h"), ("ft/h", "ft/hour", "ft_per_h")),
    "angle": ("rad", ("°", "deg", "deg"), ("°", "deg", "deg")),
    "rotary_speed": ("rad/s", ("rpm", "rpm", "rpm"), ("rpm", "rpm", "rpm")),
    "frequency": ("Hz", ("Hz", "Hz", "Hz"), ("Hz", "Hz", "Hz")),
    "time": ("s", ("s", "s", "s"), ("s", "s", "s")),
}


#: CSV column units (UDUNITS spelling, as the package writes them) → display quantity
CSV_UNITS = {"m": "depth", "mm": "diameter", "N": "force", "N m": "torque", "N/m": "force_per_length",
             "Pa": "stress", "kg/m": "linear_mass", "kg m-3": "density", "kg/m3": "density",
             "degree/(30 m)": "dls", "rad/m": "dls", "m/s": "velocity"}


def _pint_unit(unit: str) -> str:
    """A UDUNITS spelling as pint reads it ("N m" → "N*m", "kg m-3" → "kg*m**-3")."""
    return re.sub(r"([A-Za-z])(-?\d+)", r"\1**\2", unit.replace(" ", "*")) if "(" not in unit else unit


#: pint's factors of the SI display units, so that showing a case in SI needs no pint import
#: (tests/foundation/test_units_fast.py checks each against pint, bit for bit)
_SI_FACTORS = {("m", "m"): 1.0, ("m", "mm"): 1000.0, ("N", "kN"): 0.001, ("N*m", "kN*m"): 0.001,
               ("N/m", "N/m"): 1.0, ("N*m/m", "N*m/m"): 1.0, ("kg/m**3", "kg/m**3"): 1.0, ("kg/m", "kg/m"): 1.0,
               ("rad/m", "deg/(30 m)"): 1718.8733853924696, ("Pa", "MPa"): 1e-06, ("m/s", "m/s"): 1.0,
               ("m/s", "m/hour"): 3600.0, ("rad", "deg"): 57.29577951308232, ("rad/s", "rpm"): 9.549296585513721,
               ("Hz", "Hz"): 1.0, ("s", "s"): 1.0}


@functools.lru_cache(maxsize=None)
def _factor(si_unit: str, unit: str) -> float:
    """Multiplier from an SI value to ``unit`` (every quantity above is a pure scale)."""
    if (si_unit, unit) in _SI_FACTORS:
        return _SI_FACTORS[si_unit, unit]
    # unit may carry a number ("deg/(30 m)"): divide quantities rather than convert units
    return float((ureg.Quantity(1.0, si_unit) / ureg.Quantity(unit)).to("dimensionless").magnitude)


def resolve_system(system: str | None, case=None) -> str:
    """The display system: ``system`` if given, else the case's ``display_units``, else ``"si"``.

    Raises :class:`CaseError` for anything but ``"si"`` or ``"field"``.
    """
    if system is None:
        system = getattr(case, "display_units", None) or "si"
    s = str(system).strip().lower()
    if s not in SYSTEMS:
        raise CaseError("--units" if case is None or system is not None else "display_units", system,
                        "'si' or 'field' (ft, in, klbf, ft·lbf, ppg, °/100 ft)")
    return s


@dataclass(frozen=True)
class DisplayUnits:
    """Converts SI values for display in ``system`` (``"si"`` or ``"field"``)."""

    system: str = "si"

    def __post_init__(self):
        if self.system not in SYSTEMS:
            raise CaseError("--units", self.system, "'si' or 'field'")

    def _entry(self, quantity: str) -> tuple[str, str, str, str]:
        try:
            si_unit, si, field = QUANTITIES[quantity]
        except KeyError:
            raise KeyError(f"unknown display quantity {quantity!r}; one of {sorted(QUANTITIES)}") from None
        label, unit, suffix = si if self.system == "si" else field
        return si_unit, label, unit, suffix

    def factor(self, quantity: str) -> float:
        """Multiplier from the SI value of ``quantity`` to its display unit."""
        si_unit, _, unit, _ = self._entry(quantity)
        return _factor(si_unit, unit)

    def __call__(self, value, quantity: str):
        """``value`` (SI; number or array) in the display unit of ``quantity``."""
        f = self.factor(quantity)
        if np.isscalar(value):
            return float(value) * f
        return np.asarray(value, float) * f

    def unit(self, quantity: str) -> str:
        """The display unit's label, e.g. ``'klbf'`` or ``'°/100 ft'``."""
        return self._entry(quantity)[1]

    def label(self, name: str, quantity: str) -> str:
        """An axis label or table header: ``'hook load (klbf)'``."""
        return f"{name} ({self.unit(quantity)})"

    def column(self, name: str, quantity: str) -> str:
        """A CSV column name in the ``name_unit`` style: ``'hook_load_klbf'``."""
        return f"{name}_{self._entry(quantity)[3]}"

    def csv_rows(self, rows):
        """CSV rows keyed ``name_unit`` (the package's CSV header style, SI; ``name [unit]`` is
        read too) in this system: columns whose unit is one of :data:`CSV_UNITS` are converted
        and renamed (``hook_load_N`` → ``hook_load_klbf``); others pass unchanged. SI rows come
        back as they are when the system is ``"si"``."""
        if self.system == "si":
            return list(rows)
        plan = {}
        out = []
        for r in rows:
            new = {}
            for k, v in r.items():
                if k not in plan:
                    plan[k] = self._csv_plan(k)
                spec = plan[k]
                if spec is None or not isinstance(v, (int, float)) or isinstance(v, bool):
                    new[spec[0] if spec else k] = v
                else:
                    name, to_si, q = spec
                    new[name] = self(v * to_si, q)
            out.append(new)
        return out

    def convert_csv(self, path, digits: int = 6):
        """Rewrite the CSV file at ``path`` (``name_unit`` headers, SI) in this system, floats
        to ``digits`` significant digits; nothing is done for ``"si"``. Returns the path."""
        import csv
        if self.system == "si":
            return path

        def num(text):
            try:
                return float(text)
            except ValueError:
                return text
        with open(path, newline="") as fh:
            rows = [{k: num(v) for k, v in r.items()} for r in csv.DictReader(fh)]
        if not rows:
            return path
        rows = self.csv_rows(rows)
        with open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows({k: (f"{v:.{digits}g}" if isinstance(v, float) else v) for k, v in r.items()} for r in rows)
        return path

    def _csv_plan(self, key: str):
        from .cf import parse_header
        name, unit = parse_header(key)
        if unit is None or unit.strip() not in CSV_UNITS:
            return None
        unit = unit.strip()
        q = CSV_UNITS[unit]
        si_unit = QUANTITIES[q][0]
        to_si = float((ureg.Quantity(_pint_unit(unit)) / ureg.Quantity(1.0, si_unit)).to("dimensionless").magnitude)
        return self.column(name, q), to_si, q

    def format(self, value, quantity: str, digits: int = 1) -> str:
        """``'8.75 in'``: a value with its unit, for messages and summaries."""
        return f"{self(value, quantity):.{digits}f} {self.unit(quantity)}"


def display_units(system: str | None = "si", case=None) -> DisplayUnits:
    """A :class:`DisplayUnits` for ``system``, or the case's default when ``system`` is None."""
    return DisplayUnits(resolve_system(system, case))

"""Units at the boundary: parse ``"6 in"``, ``"30 klbf"``, ``"3 deg/30 m"`` into SI floats.

Everything inside the package is SI (m, kg, s, N, Pa, rad). Values written in case files may
carry a unit as a string; they are converted once, here, with pint. A bare number is SI.

Oilfield conventions added to pint's registry:

* ``t`` / ``tf`` / ``tonne_force`` — tonne-force (1000 kgf), as the papers write WOB ("16 t").
  Mass in tonnes is written ``tonne``.
* ``sg`` — specific gravity of a fluid, 1 sg = 1000 kg/m³ (water at 4 °C).
* ``ppf`` — pounds per foot (linear mass), used in pipe names ("19.5 ppf").
* ``ppg`` — pounds per US gallon (mud density).
* ``rpm`` / ``r/min`` — revolutions per minute (converted to rad/s).
* ``usft`` / ``ftUS`` — US survey foot (1200/3937 m).
* fractional inches as drillers write them: ``"8-1/2 in"``, ``"8 1/2 in"``, ``'12-1/4"'``.
* dogleg rates such as ``"3 deg/30 m"`` or ``"2 deg/100 ft"`` convert to rad/m.
"""
from __future__ import annotations

import functools
import math
import re
import sys

from .errors import UnitError

__all__ = ["ureg", "parse_quantity", "to_si", "DIMENSIONS"]


def _import_pint():
    """``import pint``, without the dask integration pint imports when dask is installed
    (0.3–0.5 s of the start-up; the package never hands dask arrays to pint)."""
    if "pint" in sys.modules or "dask" in sys.modules:
        import pint
        return pint
    sys.modules["dask"] = None           # pint.compat: find_spec("dask") is None -> HAS_DASK False
    try:
        import pint
    finally:
        del sys.modules["dask"]          # dask itself stays importable for xarray
    return pint


@functools.lru_cache(maxsize=1)
def _registry() -> pint.UnitRegistry:
    pint = _import_pint()
    reg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True, on_redefinition="ignore")
    # 't' is tonne (mass) in pint; the drilling papers mean tonne-force. Redefine explicitly.
    reg.define("tonne_force = 1000 * kilogram_force = tf")
    reg.define("sg = 1000 * kilogram / meter ** 3")
    reg.define("ppf = pound / foot")
    reg.define("ppg = pound / gallon")
    reg.define("rpm = revolution / minute")
    # US survey foot (surveys on US state-plane grids): 1200/3937 m, 2 ppm longer than the foot
    reg.define("usft = 1200 / 3937 * meter = _ = ftUS = US_survey_foot")
    return reg


class _Registry:
    """:data:`ureg`: the pint registry, built on first use. pint's import and registry cost about
    a second of every start-up, and the common quantities of a case file need neither (_FAST)."""

    def __getattr__(self, name: str):
        return getattr(_registry(), name)

    def __call__(self, *args, **kwargs):     # ureg("6 in"), as pint's registry
        return _registry()(*args, **kwargs)

    def __repr__(self) -> str:
        return f"<lazy {_registry()!r}>"


ureg = _Registry()

# Name of each physical kind → pint dimensionality and a description used in messages.
DIMENSIONS: dict[str, tuple[str, str]] = {
    "length": ("[length]", "a length such as '152.4 mm', '6 in' or '30 ft'"),
    "angle": ("", "an angle such as '30 deg' or '0.5 rad'"),
    "force": ("[force]", "a force such as '40 kN', '30 klbf' or '16 t' (tonne-force)"),
    "mass": ("[mass]", "a mass such as '2 tonne' or '500 kg'"),
    "density": ("[mass] / [length] ** 3", "a density such as '1.2 sg', '1200 kg/m3' or '10 ppg'"),
    "linear_mass": ("[mass] / [length]", "a mass per length such as '19.5 ppf' or '29 kg/m'"),
    "pressure": ("[pressure]", "a pressure or modulus such as '207 GPa' or '30 ksi'"),
    "angular_velocity": ("1 / [time]", "a rotary speed such as '60 rpm' or '6.28 rad/s'"),
    "velocity": ("[length] / [time]", "a speed such as '0.1 m/s' or '1000 ft/h'"),
    "curvature": ("1 / [length]", "a dogleg rate such as '3 deg/30 m' or '2 deg/100 ft'"),
    "time": ("[time]", "a time such as '1.5 ms' or '10 s'"),
    "torque": ("[force] * [length]", "a torque such as '10 kN*m' or '8000 ft*lbf'"),
    "stiffness": ("[force] / [length]", "a stiffness such as '5e6 N/m'"),
    "damping": ("[force] * [time] / [length]", "a damping coefficient such as '1e3 N*s/m'"),
    "inertia": ("[mass] * [length] ** 2", "a mass moment of inertia such as '2900 kg*m^2'"),
    "dimensionless": ("", "a plain number"),
}

#: "number unit" with one of these units (as written in case files) is ``number * factor``:
#: exactly what pint computes (``Quantity(x, unit).to_base_units()`` is ``x`` times the unit's
#: factor; tests/foundation/test_units_fast.py checks every entry against pint, bit for bit),
#: without importing pint. Everything else goes through pint.
_FAST: dict[str, dict[str, float]] = {
    "length": {"m": 1.0, "mm": 0.001, "cm": 0.01, "km": 1000.0, "in": 0.0254, "inch": 0.0254,
               "ft": 0.30479999999999996},
    "angle": {"deg": 0.017453292519943295, "rad": 1.0, "degree": 0.017453292519943295,
              "degrees": 0.017453292519943295},
    "force": {"N": 1.0, "kN": 1000.0, "MN": 1000000.0, "lbf": 4.4482216152605005, "klbf": 4448.221615260501,
              "t": 9806.65, "tf": 9806.65, "kgf": 9.80665},
    "mass": {"kg": 1.0, "tonne": 1000.0},
    "density": {"kg/m3": 1.0, "sg": 1000.0, "ppg": 119.82642731689667},
    "linear_mass": {"kg/m": 1.0, "ppf": 1.488163943569554, "lb/ft": 1.488163943569554},
    "pressure": {"Pa": 1.0, "kPa": 1000.0, "MPa": 1000000.0, "GPa": 1000000000.0, "psi": 6894.7572931683635,
                 "ksi": 6894757.293168363, "bar": 100000.0},
    "angular_velocity": {"rpm": 0.10471975511965977, "rad/s": 1.0},
    "velocity": {"m/s": 1.0, "m/h": 0.0002777777777777778, "m/min": 0.016666666666666666,
                 "ft/h": 8.466666666666666e-05, "ft/min": 0.0050799999999999994},
    "curvature": {"rad/m": 1.0},
    "time": {"s": 1.0, "ms": 0.001, "min": 60.0, "h": 3600.0},
    "torque": {"N*m": 1.0, "kN*m": 1000.0, "ft*lbf": 1.3558179483314001},
    "stiffness": {"N/m": 1.0, "kN/m": 1000.0},
    "damping": {"N*s/m": 1.0, "kN*s/m": 1000.0},
    "inertia": {"kg*m^2": 1.0, "kg*m**2": 1.0},
}
#: a decimal number (ASCII digits, no leading zeros: what pint's tokenizer reads the same way), one
#: space and a unit; a "-" only on a non-zero number (pint's sign of a negative zero varies); bare
#: numbers and other spellings go through pint
_NUMBER = r"-?(?:(?:0|[1-9][0-9]{0,19})(?:\.[0-9]{0,20})?(?:[eE][-+]?[0-9]{1,3})?|\.[0-9]{1,20})"
_FAST_TEXT = re.compile(rf"^({_NUMBER}) (\S+)$")
#: dogleg rates "3 deg/30 m", "2 deg/100 ft": pint reads ``(x deg) / (n m)``, i.e. ``(x / n)`` times
#: the factor of deg/m (deg/ft)
_FAST_DLS = re.compile(rf"^({_NUMBER}) deg/({_NUMBER}) (m|ft)$")
_FAST_DLS_FACTOR = {"m": 0.017453292519943295, "ft": 0.0572614583987641}


def _fast(value: str, kind: str) -> float | None:
    """SI value of ``value`` by the table above, or None where pint must read it."""
    if kind == "curvature":
        m = _FAST_DLS.match(value)
        if m and float(m.group(1)) != 0.0 and float(m.group(2)) > 0.0:
            si = float(m.group(1)) / float(m.group(2)) * _FAST_DLS_FACTOR[m.group(3)]
            return si if math.isfinite(si) and si != 0.0 else None
    m = _FAST_TEXT.match(value)
    if m is None or m.group(2) not in _FAST.get(kind, ()):
        return None
    x = float(m.group(1))
    si = x * _FAST[kind][m.group(2)]
    if not math.isfinite(si) or (x == 0.0 and m.group(1).startswith("-")):
        return None
    return si

_DEG_PER_LEN = re.compile(r"^\s*([-+0-9.eE]+)\s*(deg|°|degree|degrees)\s*/\s*([0-9.]+)\s*([a-zA-Z]+)\s*$")


# fractional inches as drillers write them: "8-1/2 in", "8 1/2 in", "12-1/4\"", "3/4 in"
_FRACTION_IN = re.compile(r'^\s*(?:(\d+)\s*[- ]\s*)?(\d+)\s*/\s*(\d+)\s*(in|inch|inches|")\s*$')
_INCH_MARK = re.compile(r'^\s*([-+]?[0-9.]+(?:[eE][-+]?\d+)?)\s*"\s*$')


def _preprocess(text: str) -> str:
    # "8-1/2 in" is 8.5 in; pint would read "1/2 in" as 1/(2 in)
    m = _FRACTION_IN.match(text)
    if m and int(m.group(3)) > 0:
        whole, num, den = int(m.group(1) or 0), int(m.group(2)), int(m.group(3))
        return f"{whole + num / den!r} inch"
    m = _INCH_MARK.match(text)
    if m:
        return f"{m.group(1)} inch"
    # "3 deg/30 m" means 3 degrees per 30 metres; pint would read it as (3 deg / 30) * m.
    m = _DEG_PER_LEN.match(text)
    if m:
        value, _, length, unit = m.groups()
        return f"{value} deg / ({length} {unit})"
    text = text.replace("°", " deg").replace("r/min", "rpm")
    # a bare 't' (tonne-force) must not be read as pint's tonne (mass)
    text = re.sub(r"(?<![A-Za-z_])t(?![A-Za-z_])", "tonne_force", text)
    text = text.replace("m3", "m**3").replace("^", "**")
    return text


#: Longest quantity string accepted (characters). A case-file quantity is a number and a short
#: unit ("3.9668344 deg/30 m" is 18); the bound keeps pint's parser (recursive, and a Python
#: evaluator underneath) away from megabyte expressions and thousands of nested parentheses.
MAX_TEXT = 120
#: Deepest parenthesis nesting accepted in a unit expression ("kg/(m*s)" is 1).
MAX_DEPTH = 3
#: Largest exponent magnitude in a unit expression (m**3, 1/s**2; nothing physical needs more).
MAX_EXPONENT = 6
#: Most digits in one number ("1" * 400 would be an exact 400-digit integer to pint).
MAX_DIGITS = 25

_TOKEN = re.compile(r"\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|(?P<name>[A-Za-z_µμ][A-Za-z_0-9µμ]*)"
                    r"|(?P<op>\*\*|[-+*/()]))")


def _guard(text: str, original: str, field: str, description: str) -> None:
    """Refuse what pint must not see: long or odd text, deep nesting, big exponents or numbers.

    ``text`` is the preprocessed expression, ``original`` what the user wrote (for the message).
    """
    def bad(why: str):
        raise UnitError(field, original, f"{why}; expected {description}")

    if len(original) > MAX_TEXT or len(text) > 2 * MAX_TEXT:
        bad(f"a quantity is at most {MAX_TEXT} characters")
    if re.match(r"\s*[-+]?\s*(nan|inf)", text, re.IGNORECASE):
        bad("the number must be finite")
    if not re.match(r"\s*[-+]?\(*\s*(\d|\.\d)", text):
        bad("a quantity starts with a number")
    pos, depth, prev_op = 0, 0, None
    while pos < len(text):
        if text[pos:].strip() == "":
            break
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            ch = text[pos:].lstrip()[:1]
            bad(f"unexpected character {ch!r} (code {ord(ch)})" if ch else "unexpected end")
        pos = m.end()
        num, name, op = m.group("num"), m.group("name"), m.group("op")
        if num is not None:
            mantissa = re.split(r"[eE]", num)[0]
            if sum(c.isdigit() for c in mantissa) > MAX_DIGITS:
                bad(f"a number has more than {MAX_DIGITS} digits")
            if not math.isfinite(float(num)):
                bad("the number is out of range (not finite)")
            if prev_op == "**" and abs(float(num)) > MAX_EXPONENT:
                bad(f"exponents are limited to ±{MAX_EXPONENT}")
        elif name is not None and name.lower() in ("nan", "inf", "infinity"):
            bad("the number must be finite")
        elif op == "(":
            depth += 1
            if depth > MAX_DEPTH:
                bad(f"at most {MAX_DEPTH} nested parentheses")
        elif op == ")":
            depth -= 1
        elif op == "**":
            if prev_op == "**exp":
                bad("chained exponents (a**b**c) are not allowed")
        if prev_op == "**" and num is None and op not in ("-", "+"):
            bad("an exponent must be a plain number")
        if op == "**":
            prev_op = "**"
        elif prev_op == "**" and op in ("-", "+"):
            prev_op = "**"      # a signed exponent: the number follows
        elif prev_op == "**" and num is not None:
            prev_op = "**exp"
        elif prev_op == "**exp" and op != "**":
            prev_op = op
        else:
            prev_op = op


def parse_quantity(value: object, kind: str, field: str = "value") -> float:
    """Convert ``value`` to an SI float of the given physical ``kind``.

    Parameters
    ----------
    value:
        A number (taken as SI) or a string with a unit (``"6 in"``).
    kind:
        A key of :data:`DIMENSIONS` (``"length"``, ``"force"``, ...).
    field:
        Name of the field, for the error message.

    Returns
    -------
    float
        The value in SI base units (angles in rad, rotary speed in rad/s, curvature in rad/m).

    Raises
    ------
    UnitError
        If the unit is unknown or has the wrong dimension, the value is not finite (``"nan m"``,
        ``"1e999 mm"``, ``"1/0 mm"``), or the text is too long, too deeply nested or carries
        exponents or numbers beyond the bounds above (checked before pint parses it).
    """
    if kind not in DIMENSIONS:
        raise KeyError(f"unknown quantity kind {kind!r}")
    dim, description = DIMENSIONS[kind]
    if isinstance(value, bool):
        raise UnitError(field, value, f"expected {description}")
    if isinstance(value, (int, float)):
        if not math.isfinite(float(value)):
            raise UnitError(field, value, f"expected a finite number ({description})")
        return float(value)
    if not isinstance(value, str):
        raise UnitError(field, value, f"expected {description}")
    si = _fast(value, kind)
    if si is not None:
        return si
    return _parse_pint(value, kind, field, description)


def _parse_pint(value: str, kind: str, field: str, description: str) -> float:
    """:func:`parse_quantity` of a string through pint (any unit pint reads)."""
    dim = DIMENSIONS[kind][0]
    text = _preprocess(value)
    _guard(text, value, field, description)     # before pint: "fill" and the like need no pint
    pint = _import_pint()
    ureg = _registry()
    try:
        q = ureg.Quantity(text)
    except Exception as exc:   # user text: pint raises many kinds (undefined unit, syntax, zero division …)
        why = str(exc).splitlines()[0][:120] if str(exc) else type(exc).__name__
        raise UnitError(field, value, f"unknown unit or bad number ({why}); expected {description}") from None
    if not isinstance(q, pint.Quantity):  # a plain number in a string
        if not math.isfinite(float(q)):
            raise UnitError(field, value, f"expected a finite number ({description})")
        return float(q)
    expected = ureg.Quantity(1, "radian").dimensionality if kind == "angle" else None
    if kind in ("angle", "dimensionless"):
        ok = q.dimensionless or q.dimensionality == expected
    else:
        ok = q.check(dim)
    if not ok:
        raise UnitError(field, value, f"unit has dimension {q.dimensionality}, expected {description}")
    try:
        si = float(q.to("radian").magnitude) if kind == "angle" else float(q.to_base_units().magnitude)
    except (OverflowError, ZeroDivisionError, TypeError, ValueError) as exc:
        raise UnitError(field, value, f"cannot be converted ({exc}); expected {description}") from None
    if not math.isfinite(si):
        raise UnitError(field, value, f"expected a finite value ({description})")
    return si


def to_si(value: object, kind: str, field: str = "value") -> float:
    """Alias of :func:`parse_quantity`."""
    return parse_quantity(value, kind, field)

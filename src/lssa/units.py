"""The unit system of lssa, and parsing of quantities at the boundary.

Inside the library every number is in **mm, N, MPa (N/mm²), s** and radians, so that
pressure × area is a force with no factor. Strings with units ("125 kPa", "1.25 bar",
"18 psi", "40 mm", "10 deg", "3.5 kg") are parsed here, and nowhere else.

The common case, one number and one unit of :data:`FAST_UNITS` ("125 kPa", "0.5in", "10 deg"),
is read without pint (whose import and registry take longer than numpy's import): the factors
in :data:`FAST_UNITS` are pint's own conversion factors, and the value is ``number × factor`` as
pint computes it, so the result is the same float (a test compares the two over many strings).
Anything else ("1.5 N/mm**2", "3 ft + 2 in", a misspelt unit) goes to pint.

>>> parse("125 kPa", "pressure")
0.125
>>> parse("10 deg", "angle")  # doctest: +ELLIPSIS
0.17453...
>>> parse_load("3.5 kg")  # a mass hung on the actuator weighs m g
34.323275
>>> convert(0.125, "pressure", "kPa")
125.0
>>> to_internal(125.0, "pressure", "kPa")
0.125
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from typing import TYPE_CHECKING

from .errors import InputError

if TYPE_CHECKING:  # pragma: no cover
    import pint

__all__ = [
    "UNITS",
    "PARSER",
    "FAST_UNITS",
    "STANDARD_GRAVITY",
    "parse",
    "parse_load",
    "factor",
    "convert",
    "to_internal",
    "registry",
    "suggest_unit",
    "misspellings",
    "is_bare",
    "split_number",
    "in_unit",
    "is_unit",
    "same_unit",
]

#: The distribution that parses units beyond :data:`FAST_UNITS` (its version is recorded with results).
PARSER = "pint"

#: Standard gravity [m/s²] (CGPM 1901), used to turn a hung mass into a load.
STANDARD_GRAVITY = 9.80665

#: The internal unit of each kind of quantity.
UNITS: dict[str, str] = {
    "length": "mm",
    "area": "mm**2",
    "volume": "mm**3",
    "force": "N",
    "pressure": "MPa",
    "stress": "MPa",
    "stiffness": "N/mm",
    "angle": "rad",
    "time": "s",
    "mass": "tonne",
    "mass flow": "tonne/s",
    "energy": "N*mm",
    "velocity": "mm/s",
    "dimensionless": "dimensionless",
}

_PRESSURE = {
    "Pa": 1e-06,
    "hPa": 9.999999999999999e-05,
    "kPa": 0.001,
    "MPa": 1.0,
    "GPa": 1000.0,
    "bar": 0.09999999999999999,
    "mbar": 9.999999999999999e-05,
    "psi": 0.0068947572931683625,
    "ksi": 6.894757293168363,
    "atm": 0.101325,
    "pascal": 1e-06,
    "kilopascal": 0.001,
    "megapascal": 1.0,
    "gigapascal": 1000.0,
}

#: Units read without pint: kind -> unit -> pint's factor to the internal unit of the kind
#: (``pint.Quantity(1.0, unit).to(UNITS[kind]).magnitude``, pint 0.25; a test checks each).
FAST_UNITS: dict[str, dict[str, float]] = {
    "length": {
        "nm": 1.0000000000000002e-06,
        "um": 0.001,
        "µm": 0.001,
        "μm": 0.001,
        "mm": 1.0,
        "cm": 10.0,
        "dm": 100.0,
        "m": 1000.0,
        "km": 1000000.0,
        "in": 25.4,
        "inch": 25.4,
        "ft": 304.79999999999995,
        "foot": 304.79999999999995,
        "millimeter": 1.0,
        "millimetre": 1.0,
        "centimeter": 10.0,
        "centimetre": 10.0,
        "meter": 1000.0,
        "metre": 1000.0,
        "micrometer": 0.001,
        "micron": 0.001,
    },
    "pressure": _PRESSURE,
    "stress": _PRESSURE,
    "force": {
        "mN": 0.001,
        "N": 1.0,
        "kN": 1000.0,
        "MN": 1000000.0,
        "lbf": 4.4482216152605005,
        "kgf": 9.80665,
        "newton": 1.0,
        "kilonewton": 1000.0,
    },
    "angle": {
        "rad": 1.0,
        "mrad": 0.001,
        "deg": 0.017453292519943295,
        "degree": 0.017453292519943295,
        "degrees": 0.017453292519943295,
        "°": 0.017453292519943295,
        "radian": 1.0,
        "radians": 1.0,
    },
    "time": {
        "ms": 0.001,
        "s": 1.0,
        "sec": 1.0,
        "second": 1.0,
        "seconds": 1.0,
        "min": 60.0,
        "minute": 60.0,
        "h": 3600.0,
        "hour": 3600.0,
    },
    "mass": {
        "mg": 1e-09,
        "g": 1e-06,
        "kg": 0.001,
        "t": 1.0,
        "tonne": 1.0,
        "lb": 0.00045359237000000004,
        "gram": 1e-06,
        "kilogram": 0.001,
        "pound": 0.00045359237000000004,
    },
    "volume": {
        "mm**3": 1.0,
        "cm**3": 1000.0,
        "ml": 1000.0000000000002,
        "l": 1000000.0000000001,
        "liter": 1000000.0000000001,
        "litre": 1000000.0000000001,
    },
    "energy": {"mJ": 1.0, "J": 1000.0, "kJ": 1000000.0, "joule": 1000.0},
    "mass flow": {"g/s": 1e-06, "kg/s": 0.001},
}
#: A hung mass in these units weighs ``(m × g) × factor`` N (pint's factor of unit·m/s² to N).
_WEIGHT = {
    "mg": 1e-06,
    "g": 0.001,
    "kg": 1.0,
    "t": 1000.0,
    "tonne": 1000.0,
    "lb": 0.4535923700000001,
    "gram": 0.001,
    "kilogram": 1.0,
    "pound": 0.4535923700000001,
}
# One plain decimal number (no leading zeros: pint reads '007' as 0), then a unit or nothing.
_FAST = re.compile(
    r"\s*([+-]?(?:0|[1-9]\d*)(?:\.\d*)?(?:[eE][+-]?\d+)?|[+-]?\.\d+(?:[eE][+-]?\d+)?)\s*([^\W\d_]+|°)?\s*\Z"
)


@lru_cache(maxsize=1)
def registry() -> "pint.UnitRegistry":
    """The shared pint registry (created on first use: pint is slow to import)."""
    import pint

    return pint.UnitRegistry(autoconvert_offset_to_baseunit=True)


def _kind_unit(kind: str) -> str:
    try:
        return UNITS[kind]
    except KeyError:
        raise InputError(f"unknown kind of quantity {kind!r}; expected one of {', '.join(UNITS)}") from None


def _fast(text, kind: str, default_unit: str | None) -> float | None:
    """`text` in the internal unit of `kind` when it is one number and one unit of FAST_UNITS, else None."""
    if isinstance(text, bool):
        return None
    if isinstance(text, (int, float)):
        number, unit = float(text), None
    elif isinstance(text, str):
        match = _FAST.match(text)
        if match is None:
            return None
        number, unit = _number(match.group(1)), match.group(2)
    else:
        return None
    if not math.isfinite(number):
        return None
    if kind == "dimensionless":
        return float(number) if unit is None else None
    if unit is None:
        unit = default_unit
    table = FAST_UNITS.get(kind, {})
    if unit not in table:
        return None
    return number * table[unit]


def _number(text: str) -> float | int:
    """The number as pint's parser makes it: an int for an integer literal, else a float."""
    return int(text) if text.lstrip("+-").isdigit() else float(text)


def _quantity(text: str | float | int, where: str | None, kind: str | None = None):
    import tokenize

    import pint

    ureg = registry()
    if isinstance(text, bool):
        raise InputError(f"expected a number with a unit, got {text!r}", where=where)
    if isinstance(text, (int, float)):
        quantity = ureg.Quantity(float(text), "dimensionless")
        if not math.isfinite(float(text)):
            raise InputError(f"{text!r} is not a finite number", where=where)
        return quantity
    if not isinstance(text, str) or not text.strip():
        raise InputError(f"expected a number with a unit such as '125 kPa', got {text!r}", where=where)
    try:
        quantity = ureg.Quantity(text.strip())
    except pint.errors.UndefinedUnitError as exc:
        raise InputError(
            f"cannot read {text!r} as a quantity ({_reason(exc)}{_hint(exc, kind)})", where=where
        ) from None
    # What pint's expression parser raises for text that is not an expression ('1 +', '(', '1 / 0'):
    # the user's text cannot be read; anything else is a fault here and propagates.
    except (
        pint.errors.PintError,
        tokenize.TokenError,
        SyntaxError,
        AssertionError,
        ArithmeticError,
        ValueError,
        TypeError,
    ) as exc:
        raise InputError(f"cannot read {text!r} as a quantity ({_reason(exc)})", where=where) from None
    if not isinstance(quantity, ureg.Quantity):  # a bare number
        quantity = ureg.Quantity(float(quantity), "dimensionless")
    if not math.isfinite(float(quantity.magnitude)):
        raise InputError(f"{text!r} is not a finite number", where=where)
    return quantity


def _reason(exc: Exception) -> str:
    return str(exc).strip().splitlines()[0] if str(exc).strip() else "not a number followed by a unit"


def suggest_unit(name: str, kind: str | None = None) -> str | None:
    """A unit of :data:`FAST_UNITS` that `name` is likely a misspelling of ('kpa' -> 'kPa'), or None.

    >>> suggest_unit("kpa"), suggest_unit("Mpa", "pressure"), suggest_unit("milimeter"), suggest_unit("banana")
    ('kPa', 'MPa', 'millimeter', None)
    """
    import difflib

    kinds = [kind] if kind in FAST_UNITS else []
    kinds += [k for k in FAST_UNITS if k not in kinds]
    for k in kinds:  # the same letters in another case first, in the kind asked for first
        for unit in FAST_UNITS[k]:
            if unit.lower() == name.lower() and unit != name:
                return unit
    for k in kinds:
        close = difflib.get_close_matches(name, list(FAST_UNITS[k]), n=1, cutoff=0.8)
        if close and len(name) > 2:
            return close[0]
    return None


def misspellings(text: str, kind: str | None = None) -> str:
    """Suggestions for the misspelt unit names in `text` ("; Bar: did you mean bar?"), or "".

    >>> misspellings("1.5 dm3/(s*Bar)")
    '; Bar: did you mean bar?'
    """
    hints = [
        f"{name}: did you mean {s}?"
        for name in re.findall(r"[^\W\d_]+", str(text))
        if (s := suggest_unit(name, kind)) and s != name
    ]
    return "; " + "; ".join(hints) if hints else ""


def _hint(exc, kind: str | None) -> str:
    names = getattr(exc, "unit_names", ())
    names = [names] if isinstance(names, str) else list(names)
    hints = [f"{n}: did you mean {s}?" for n in names if (s := suggest_unit(n, kind))]
    return "; " + "; ".join(hints) if hints else ""


def parse(
    text: str | float | int, kind: str, *, where: str | None = None, default_unit: str | None = None
) -> float:
    """Read a quantity and return its value in the unit system.

    Parameters
    ----------
    text : str or float
        A number with a unit, e.g. ``"125 kPa"``. A bare number is taken in `default_unit`,
        and is an error when no default unit is given (except for dimensionless kinds).
    kind : str
        The kind of quantity expected, a key of :data:`UNITS` (``"pressure"``, ``"length"`` ...).
    where : str, optional
        Where the text came from (file and key), for the error message.
    default_unit : str, optional
        The unit of a bare number.

    Returns
    -------
    float
        The value in the internal unit of `kind` (mm, N, MPa, rad ...).

    Raises
    ------
    InputError
        If the text is not a quantity, or has the wrong dimension ("125 mm" for a pressure); a
        misspelt unit gets a suggestion ("kpa: did you mean kPa?").
    """
    target = _kind_unit(kind)
    fast = _fast(text, kind, default_unit)
    return fast if fast is not None else _parse_pint(text, kind, target, where, default_unit)


def _parse_pint(text, kind: str, target: str, where: str | None, default_unit: str | None) -> float:
    """:func:`parse` through pint (anything the fast path does not read)."""
    import pint

    quantity = _quantity(text, where, kind)
    ureg = registry()
    if quantity.dimensionless and quantity.units == ureg.dimensionless and kind != "dimensionless":
        if default_unit is None:
            raise InputError(
                f"{text!r} has no unit; give one, e.g. '{text} {_example_unit(kind)}'", where=where
            )
        quantity = ureg.Quantity(quantity.magnitude, default_unit)
    try:
        value = float(quantity.to(target).magnitude)
    except pint.errors.DimensionalityError:
        raise InputError(
            f"expected a {kind} (like {_example_unit(kind)}), got {text!r} ({_dimension_name(quantity)})",
            where=where,
        ) from None
    return value


def parse_load(text: str | float, *, where: str | None = None) -> float:
    """Read an axial load: a force ("34 N") or a hung mass ("3.5 kg", weighed with g = 9.80665 m/s²). [N]"""
    if isinstance(text, str) and (match := _FAST.match(text)) and match.group(2) in _WEIGHT:
        number = _number(match.group(1))
        if math.isfinite(number):
            return (number * STANDARD_GRAVITY) * _WEIGHT[match.group(2)]
    if isinstance(text, str) and (match := _FAST.match(text)) and match.group(2) in FAST_UNITS["force"]:
        return parse(text, "force", where=where)
    quantity = _quantity(text, where, "force")
    ureg = registry()
    if quantity.check("[mass]"):
        return float((quantity * ureg.Quantity(STANDARD_GRAVITY, "m/s**2")).to("N").magnitude)
    return parse(text, "force", where=where)


def is_bare(text) -> bool:
    """True for a number without a unit: an int or float, or a string that is only a number.

    >>> is_bare(1.5), is_bare(" 125 "), is_bare("125 kPa"), is_bare(True)
    (True, True, False, False)
    """
    if isinstance(text, bool):
        return False
    if isinstance(text, (int, float)):
        return True
    try:
        float(str(text))
    except ValueError:
        return False
    return True


def split_number(text: str) -> tuple[str, str]:
    """`text` as its leading number and the unit after it ("" for a bare number).

    >>> split_number(" 125kPa"), split_number("1e3 mm"), split_number("40")
    (('125', 'kPa'), ('1e3', 'mm'), ('40', ''))
    """
    stripped = text.strip()
    i = 0
    while i < len(stripped) and (stripped[i].isdigit() or stripped[i] in "+-.eE"):
        i += 1
    return stripped[:i].strip(), stripped[i:].strip()


# "dm3" as catalogues write it is "dm**3" to pint: a power after a unit's letters (not after a
# number's exponent, "1e3")
_POWER = re.compile(r"(?<![\d.])([A-Za-z]+)([23])\b")


def in_unit(text: str | float, unit: str, *, where: str | None = None) -> float:
    """The number `text` is in `unit`, for a unit :data:`UNITS` has no kind for ("dm3/(s*bar)", "N*s/mm").

    Catalogue spellings of powers ("dm3" for dm³) are read as powers; `text` must have the
    dimension of `unit`.

    >>> in_unit("1.5 l/(s*bar)", "dm3/(s*bar)"), in_unit("20 N*s/m", "N*s/mm")
    (1.5, 0.02)

    Raises
    ------
    InputError
        If `text` is not a quantity of the dimension of `unit` (misspelt units get a suggestion).
    """
    spelled = _POWER.sub(r"\1**\2", str(text).strip())
    target = _POWER.sub(r"\1**\2", unit)
    try:
        return parse(f"({spelled}) / ({target})", "dimensionless", where=where)
    except InputError:
        raise InputError(
            f"{text!r} is not in {unit} or a unit like it{misspellings(str(text))}", where=where
        ) from None


@lru_cache(maxsize=512)
def is_unit(text: str) -> bool:
    """Whether `text` is the name of a unit pint knows ("kPa", "N/mm²", "µm"); False for anything else.

    >>> is_unit("kPa"), is_unit("N/mm²"), is_unit("µm"), is_unit("Load")
    (True, True, True, False)
    """
    written = text.strip().replace("µ", "u").replace("μ", "u").replace("²", "**2").replace("³", "**3")
    if not written:
        return False
    try:
        registry().parse_units(written)
    except Exception:  # noqa: BLE001 (pint and its expression parser raise several kinds)
        return False
    return True


def same_unit(a: str, b: str) -> bool:
    """Whether units `a` and `b` are the same unit ("kPa" and "kilopascal"); False if either is not one.

    >>> same_unit("kPa", "kilopascal"), same_unit("N", "kN"), same_unit("mm", "banana")
    (True, False, False)
    """
    if a.strip() == b.strip():
        return True
    try:
        ureg = registry()
        return abs(float(ureg.Quantity(1.0, a).to(b).magnitude) - 1.0) < 1e-9
    except Exception:  # noqa: BLE001 (pint raises several kinds for a text that is not a unit)
        return False


def factor(unit: str, kind: str, *, where: str | None = None) -> float:
    """Multiplier that turns a value in `unit` into the internal unit of `kind`.

    A unit of :data:`FAST_UNITS` is a table look-up (no pint, no parsing).

    >>> factor("kN", "force")
    1000.0
    >>> factor("psi", "pressure")  # doctest: +ELLIPSIS
    0.006894757...
    """
    fast = FAST_UNITS.get(kind, {}).get(unit)
    return fast if fast is not None else parse(f"1 {unit}", kind, where=where)


def _scale(value, f: float, inverse: bool):
    """`value` × `f` (or ÷ `f` when `inverse`), through the exact integer where ``1/f`` is one.

    1 kPa is 0.001 MPa, but 0.001 is not exact in binary: ``p * 1000.0`` and ``v / 1000.0`` are the
    correctly rounded conversions, ``p / 0.001`` and ``v * 0.001`` may differ from them in the last bit.
    """
    if 0.0 < f < 1.0:
        n = 1.0 / f
        if n == round(n) and 1.0 / n == f:
            return value * n if inverse else value / n
    return value / f if inverse else value * f


def convert(value, kind: str, unit: str):
    """Express `value` (internal unit of `kind`, float or array) in `unit`.

    >>> convert(0.125, "pressure", "kPa"), convert(0.0035, "mass", "kg"), convert(2.0, "time", "ms")
    (125.0, 3.5, 2000.0)
    """
    return _scale(value, factor(unit, kind), inverse=True)


def to_internal(value, kind: str, unit: str):
    """The inverse of :func:`convert`: `value` (float or array) in `unit`, in the internal unit of `kind`.

    >>> to_internal(125.0, "pressure", "kPa"), to_internal(3.5, "mass", "kg"), to_internal(40.0, "length", "m")
    (0.125, 0.0035, 40000.0)
    """
    return _scale(value, factor(unit, kind), inverse=False)


def _example_unit(kind: str) -> str:
    return {"pressure": "kPa", "stress": "MPa", "length": "mm", "force": "N", "angle": "deg"}.get(
        kind, UNITS.get(kind, "")
    )


def _dimension_name(quantity) -> str:
    dims = {
        "[length]": "a length",
        "[mass] / [length] / [time] ** 2": "a pressure",
        "[length] * [mass] / [time] ** 2": "a force",
        "[mass]": "a mass",
        "[length] ** 2": "an area",
        "[time]": "a time",
        "dimensionless": "dimensionless",
    }
    dim = str(quantity.dimensionality)
    return dims.get(dim, f"dimension {dim}")

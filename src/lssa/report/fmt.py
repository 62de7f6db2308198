"""How numbers and units read on the page: 4 significant figures, one typesetting of units.

Full precision stays in ``results.json`` and the CSV files; the page shows at most four
significant figures (:func:`number`), never ``nan``/``None`` (a missing value says why,
:data:`MISSING`), never ``-0``, and units with superscripts (``mm²``, ``N/mm³``, :func:`unit`).

>>> number(111.992), number(32.9409), number(9.80665), number(-1e-13)
('112', '32.94', '9.807', '0')
>>> number(-13099.4) == "\u221213\u2009100"  # a real minus, a thin space
True
>>> number(4.1481e-4), number(5000), number(float("nan"))
('4.148 × 10⁻⁴', '5000', '–')
>>> unit("N/mm**3"), unit("mm^2"), unit("mm2")
('N/mm³', 'mm²', 'mm²')
"""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

__all__ = ["number", "unit", "MISSING", "SIGNIFICANT", "is_number"]

#: Significant figures on the page.
SIGNIFICANT = 4
#: What a cell holds where a value does not exist (the caption or a note says why).
MISSING = "–"
_MINUS = "\u2212"
_SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def is_number(value: Any) -> bool:
    """A real number (not a bool)."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_)
    )


def number(value: Any, significant: int = SIGNIFICANT, *, missing: str = MISSING) -> str:
    """A number as the page shows it: `significant` figures, a real minus sign, no ``-0``.

    Trailing zeros are dropped (112.0 -> 112); integers up to 9999 are shown as they are; |x| >= 10⁴ is rounded and grouped with thin spaces;
    |x| < 10⁻³ in powers of ten, |x| < 10⁻⁹ as 0. NaN, None and infinities give `missing`.
    """
    if value is None or not is_number(value):
        return missing if value is None else str(value)
    v = float(value)
    if not math.isfinite(v):
        return missing
    if isinstance(value, (int, np.integer)) and abs(v) < 10_000:
        return (_MINUS if v < 0 else "") + str(abs(int(value)))
    if abs(v) < 1e-9:  # rounding noise of a zero (|x| < 10⁻⁹ in mm, N, MPa): never "-0"
        return "0"
    rounded = float(f"{v:.{significant - 1}e}")
    if rounded == 0:
        return "0"
    exponent = math.floor(math.log10(abs(rounded)))
    sign = _MINUS if rounded < 0 else ""
    a = abs(rounded)
    if exponent < -3:
        mantissa = f"{a / 10**exponent:.{significant - 1}f}".rstrip("0").rstrip(".")
        return f"{sign}{mantissa} × 10{str(exponent).translate(_SUPERSCRIPT)}"
    if exponent >= 4:
        text = f"{round(a):,d}".replace(",", "\u2009")
        return sign + text
    decimals = max(significant - 1 - exponent, 0)
    text = f"{a:.{decimals}f}"
    if "." in text:  # 112.0 -> 112, 0.1250 -> 0.125: the figures that carry information
        text = text.rstrip("0").rstrip(".")
    if float(text) == 0:
        return "0"
    return sign + text


_UNIT_POWER = re.compile(r"(?:\*\*|\^)?(-?\d)(?![\d.])")


def unit(text: str) -> str:
    """A unit written one way: ``mm^2``, ``mm**2`` and ``mm2`` all become ``mm²``; ``-`` stays."""
    if text in {"", "-", "1"}:
        return "–" if text == "-" else text
    out = re.sub(
        r"([A-Za-zμ°])(?:\*\*|\^)?(-?\d)", lambda m: m.group(1) + m.group(2).translate(_SUPERSCRIPT), text
    )
    return out.replace("*", "·")

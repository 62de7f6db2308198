"""How numbers, units and parameter names read on the page: 4 significant figures, one typesetting
of units, each parameter by its symbol (:func:`symbols`), a fit's message tidied (:func:`tidy`).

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

__all__ = [
    "number",
    "unit",
    "symbols",
    "tidy",
    "MISSING",
    "SIGNIFICANT",
    "GEOMETRY_SYMBOLS",
    "PARAMETER_SYMBOLS",
    "is_number",
]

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


#: The design's geometry parameters: (symbol, quantity) as the page writes them (the paper's Fig. 3).
GEOMETRY_SYMBOLS = {
    "cap_outer_radius": ("R_{1o}", "cap outer radius"),
    "cap_inner_radius": ("R_{1i}", "cap inner radius"),
    "outer_wall_radius": ("R_{2i}", "external wall radius (inner)"),
    "inner_wall_radius": ("R_{3i}", "internal wall radius"),
    "fold_length": ("S", "fold wall length"),
    "fold_angle": ("θ_0", "fold angle at rest (from the horizontal)"),
    "fold_walls": ("n", "fold wall segments in series"),
}

#: The page's symbol of each parameter a fit or table names (no snake_case on the page).
PARAMETER_SYMBOLS = {name: symbol for name, (symbol, _) in GEOMETRY_SYMBOLS.items()} | {
    "stiffness_scale": "s",
    "contact_extension": "y_c",
}


def symbols(text: str) -> str:
    """`text` with each parameter name written as its symbol (``fold_length`` -> ``$S$``)."""
    pattern = r"(?<![\w$])(" + "|".join(map(re.escape, PARAMETER_SYMBOLS)) + r")(?![\w$])"
    return re.sub(pattern, lambda m: f"${PARAMETER_SYMBOLS[m.group(1)]}$", str(text))


def tidy(text: str) -> str:
    """A message from a fit or solver as the page shows it: numbers to 4 figures, no 'nan', parameters
    by their symbols."""
    # "25.89 ± nan mm": the value keeps its unit, the missing standard error is said
    text = re.sub(
        r"±\s*nan\b\s*(mm|N|rad|-)?",
        lambda m: (f"{m.group(1)} " if m.group(1) not in (None, "-") else "") + "(no standard error)",
        str(text),
    )
    text = re.sub(r"\bnan\b", "–", text)

    def repl(m):
        s = m.group(0)
        try:
            v = float(s)
        except ValueError:
            return s
        return number(v)

    text = re.sub(r"(?<![\w.])-?\d+\.\d{4,}(?:e[+-]?\d+)?|(?<![\w.])-?\d+(?:\.\d+)?e[+-]?\d+", repl, text)
    text = re.sub(r"(\d) -(?=;|\)|$|:|,)", r"\1", text)  # a dimensionless value's '-' unit
    return symbols(
        text.replace("<=", "≤").replace(">=", "≥").replace("N/mm^2", "N/mm²").replace("N/mm^3", "N/mm³")
    )

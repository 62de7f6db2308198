"""How lssa writes JSON, the one policy every writer uses (the CLI's ``--format json``, ``results.json``).

A number that is not finite is spelt out as the string ``"NaN"``, ``"inf"`` or ``"-inf"``, never
``null`` (which reads as "missing") and never the bare ``NaN``/``Infinity`` tokens that Python's
:mod:`json` writes by default (not JSON: strict parsers refuse them). numpy scalars and arrays become
plain numbers and lists; anything else that JSON has no type for (a path, a dataclass) becomes its text.

>>> dumps({"rms [N]": float("nan"), "limit [mm]": float("inf"), "n": 3}, indent=None)
'{"rms [N]": "NaN", "limit [mm]": "inf", "n": 3}'
>>> import numpy as np
>>> jsonable(np.array([1.5, -np.inf]))
[1.5, '-inf']
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

__all__ = ["jsonable", "dumps", "NON_FINITE"]

#: What a non-finite float is written as.
NON_FINITE = {"nan": "NaN", "inf": "inf", "-inf": "-inf"}


def _float(value: float) -> float | str:
    if math.isfinite(value):
        return value
    return NON_FINITE["nan"] if math.isnan(value) else NON_FINITE["inf" if value > 0 else "-inf"]


def jsonable(value: Any) -> Any:
    """`value` as plain JSON data: NaN and infinities as "NaN", "inf", "-inf"; numpy as Python numbers.

    Parameters
    ----------
    value : object
        Mappings (keys become text), lists and tuples, numpy scalars and arrays, numbers, text,
        booleans and None are kept in shape; anything else becomes ``str(value)``.

    Returns
    -------
    object
        Data :func:`json.dumps` writes with ``allow_nan=False``.
    """
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, int):
        return value
    if isinstance(value, float):
        return _float(value)
    if hasattr(value, "tolist") and hasattr(value, "dtype"):  # numpy scalars and arrays
        return jsonable(value.tolist())
    return str(value)


def dumps(value: Any, *, indent: int | None = 2) -> str:
    """`value` as JSON text by the policy of :func:`jsonable` (no trailing newline).

    Parameters
    ----------
    value : object
        What to write (see :func:`jsonable`).
    indent : int or None
        Indentation of nested levels; None for one line.

    Returns
    -------
    str
        The JSON text (UTF-8 characters kept, not escaped).
    """
    return json.dumps(jsonable(value), indent=indent, allow_nan=False, ensure_ascii=False)
